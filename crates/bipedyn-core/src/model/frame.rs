//! Named frames attached to joints.

use alloc::string::String;

use crate::math::JointIndex;
use crate::spatial::SE3;

/// What a frame marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FrameKind {
    /// The frame of a joint (identity placement on that joint).
    Joint,
    /// The frame of a body (link); for URDF links merged through fixed joints it sits where the link was.
    Body,
    /// A frame that came from a fixed joint, or a D-H link frame.
    Fixed,
    /// A user frame (end effector, sole, sensor).
    Operational,
}

/// A frame rigidly attached to a joint's body.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Frame {
    /// Frame name.
    pub name: String,
    /// The joint whose body carries the frame (0 = the root body).
    pub parent: JointIndex,
    /// Placement of the frame in the parent joint's frame (`jointMframe`).
    pub placement: SE3,
    /// What the frame marks.
    pub kind: FrameKind,
}

impl FrameKind {
    /// `"joint"`, `"body"`, `"fixed"` or `"operational"`.
    pub fn label(self) -> &'static str {
        match self {
            FrameKind::Joint => "joint",
            FrameKind::Body => "body",
            FrameKind::Fixed => "fixed",
            FrameKind::Operational => "operational",
        }
    }
}
