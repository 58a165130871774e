//! Denavit–Hartenberg descriptions, standard (distal) and modified (Craig, proximal).
//!
//! A row holds `(α, a, d, θ)` and the joint type. Which of θ or d is the joint variable follows from the type;
//! the other value is a constant, and the row's θ (or d) of the variable acts as the joint *offset* (the paper's
//! "θ2 + 90°").
//!
//! * **Standard** (eq. 1 of the paper as printed): `ⁱ⁻¹Hᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)`; joint i moves about
//!   `z_{i−1}`.
//! * **Modified** (Craig): `ⁱ⁻¹Hᵢ = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θᵢ) Tz(dᵢ)`; joint i moves about `zᵢ`. In a
//!   modified table, row i carries `α_{i−1}` and `a_{i−1}`, as the column headers of the paper's Tables 1 and 2 do.
//!
//! [`ModelBuilder::add_dh_chain`] turns rows into joints so that forward kinematics of the resulting
//! [`Model`] equals the chained product of [`dh_transform`] over the rows (eq. 2); each row's D-H
//! link frame is named after the link: in the standard convention it is a [`FrameKind::Fixed`] frame at the
//! link's distal end, and the link's body frame (at its joint) is named `<link>_proximal`; in the modified
//! convention the D-H link frame is the body frame itself. Every name stays unique.

use alloc::string::String;
use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::math::{JointIndex, Real, Vector3};
use crate::model::{FrameKind, JointDrive, JointKind, JointLimits, JointSpec, Model, ModelBuilder};
use crate::spatial::{Inertia, SE3};

/// Which D-H convention a table uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DhConvention {
    /// Standard (distal) D-H: `Rz(θ) Tz(d) Tx(a) Rx(α)` — eq. 1 of the paper.
    Standard,
    /// Modified (Craig) D-H: `Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ) Tz(d)`.
    Modified,
}

/// Whether a row's joint turns (θ variable) or slides (d variable).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DhJointType {
    /// θ is the variable.
    Revolute,
    /// d is the variable.
    Prismatic,
}

/// One row of a D-H table, with the joint and link it creates.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DhRow {
    /// Joint name.
    pub name: String,
    /// Twist α (rad): `αᵢ` (standard) or `α_{i−1}` (modified).
    pub alpha: Real,
    /// Length a (m): `aᵢ` (standard) or `a_{i−1}` (modified).
    pub a: Real,
    /// Offset d (m); the joint's offset when prismatic.
    pub d: Real,
    /// Angle θ (rad); the joint's offset when revolute.
    pub theta: Real,
    /// Joint type.
    pub joint: DhJointType,
    /// Joint limits.
    pub limits: JointLimits,
    /// Name of the link the joint moves; its D-H frame gets this name too (standard convention: the body
    /// frame at the joint is then `<link>_proximal`).
    pub link: String,
    /// The link's inertia expressed in its D-H link frame.
    pub inertia: Inertia,
    /// The joint's drive: armature, friction, gear ([`JointDrive::none`] by default). serde: optional.
    #[cfg_attr(feature = "serde", serde(default))]
    pub drive: JointDrive,
    /// The joint moves the other way: the row's angle is `θ − q` (revolute) or its offset `d − q`
    /// (prismatic) instead of `θ + q`, `d + q`, as Robotics Toolbox's `flip` (its Jaco and Mico). The model's
    /// joint then turns about `−z` with offset `−θ` (`−d`). serde: optional (false).
    #[cfg_attr(feature = "serde", serde(default))]
    pub flip: bool,
}

impl DhRow {
    /// A revolute row with unlimited range and a massless link named `<name>_link`.
    pub fn revolute(name: &str, alpha: Real, a: Real, d: Real, theta_offset: Real) -> Self {
        Self {
            name: String::from(name),
            alpha,
            a,
            d,
            theta: theta_offset,
            joint: DhJointType::Revolute,
            limits: JointLimits::unlimited(),
            link: alloc::format!("{name}_link"),
            inertia: Inertia::zero(),
            drive: JointDrive::none(),
            flip: false,
        }
    }
    /// A prismatic row (see [`DhRow::revolute`]).
    pub fn prismatic(name: &str, alpha: Real, a: Real, d_offset: Real, theta: Real) -> Self {
        Self {
            joint: DhJointType::Prismatic,
            d: d_offset,
            theta,
            ..Self::revolute(name, alpha, a, 0.0, 0.0)
        }
    }
    /// Sets the limits.
    pub fn with_limits(mut self, limits: JointLimits) -> Self {
        self.limits = limits;
        self
    }
    /// Sets the link name and inertia (in the D-H link frame).
    pub fn with_link(mut self, link: &str, inertia: Inertia) -> Self {
        self.link = String::from(link);
        self.inertia = inertia;
        self
    }
    /// Makes the joint move the other way ([`DhRow::flip`]).
    pub fn with_flip(mut self, flip: bool) -> Self {
        self.flip = flip;
        self
    }
    /// Sets the joint's drive (armature, friction, gear; [`JointDrive::from_motor`] converts Robotics
    /// Toolbox's motor-side `Jm, G, B, Tc`).
    pub fn with_drive(mut self, drive: JointDrive) -> Self {
        self.drive = drive;
        self
    }
    fn check(&self) -> Result<()> {
        for (what, x) in [
            ("alpha", self.alpha),
            ("a", self.a),
            ("d", self.d),
            ("theta", self.theta),
        ] {
            if !x.is_finite() {
                return Err(Error::InvalidParameter {
                    name: alloc::format!("{}.{what}", self.name),
                    value: x,
                    reason: "D-H parameters must be finite",
                });
            }
        }
        Ok(())
    }
    /// The row's transform `ⁱ⁻¹Hᵢ` for joint variable `q` (added to θ or d; subtracted if [`DhRow::flip`]).
    pub fn transform(&self, convention: DhConvention, q: Real) -> SE3 {
        let q = if self.flip { -q } else { q };
        let (theta, d) = match self.joint {
            DhJointType::Revolute => (self.theta + q, self.d),
            DhJointType::Prismatic => (self.theta, self.d + q),
        };
        dh_transform(convention, self.alpha, self.a, d, theta)
    }
}

/// The homogeneous transform of one D-H row, written out entry by entry.
///
/// * Standard — eq. 1 of the paper:
///   ```text
///   | cθ  −sθ cα   sθ sα   a cθ |
///   | sθ   cθ cα  −cθ sα   a sθ |
///   | 0     sα      cα      d   |
///   ```
/// * Modified (Craig):
///   ```text
///   | cθ      −sθ      0     a     |
///   | sθ cα    cθ cα  −sα   −sα d  |
///   | sθ sα    cθ sα   cα    cα d  |
///   ```
pub fn dh_transform(convention: DhConvention, alpha: Real, a: Real, d: Real, theta: Real) -> SE3 {
    use crate::math::{Matrix3, Vector3};
    let (st, ct) = crate::math::sin_cos(theta);
    let (sa, ca) = crate::math::sin_cos(alpha);
    match convention {
        DhConvention::Standard => SE3::new(
            Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            Vector3::new(a * ct, a * st, d),
        ),
        DhConvention::Modified => SE3::new(
            Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            Vector3::new(a, -sa * d, ca * d),
        ),
    }
}

/// The result of [`ModelBuilder::add_dh_chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct DhChain {
    /// The joint created for each row.
    pub joints: Vec<JointIndex>,
    /// For each row, the placement of its D-H link frame `Fᵢ` in its joint's frame.
    pub link_frames: Vec<SE3>,
}

impl ModelBuilder {
    /// Appends a serial D-H chain to joint `parent`, whose D-H frame `F₀` sits at `base` in `parent`'s joint
    /// frame. Returns the joints and, for each row, where its link frame sits on its joint — pass
    /// `(joints[k], link_frames[k])` as `(parent, base)` to branch another chain from row k (the paper's torso
    /// joint θ1, shared by both legs). Each row's link frame can be found by the link's name.
    ///
    /// Joint placement: standard rows move about `z_{i−1}`, so joint i sits at `F_{i−1}` (`Tz(d)` folded in for
    /// revolute rows) and `Fᵢ = Jᵢ · Tx(aᵢ) Rx(αᵢ)`; modified rows move about `zᵢ`, so
    /// `Jᵢ = F_{i−1} Rx(α_{i−1}) Tx(a_{i−1}) Tz(dᵢ) = Fᵢ` at zero motion.
    pub fn add_dh_chain(
        &mut self,
        convention: DhConvention,
        parent: JointIndex,
        base: SE3,
        rows: &[DhRow],
    ) -> Result<DhChain> {
        let z = Vector3::z();
        let mut chain = DhChain {
            joints: Vec::with_capacity(rows.len()),
            link_frames: Vec::with_capacity(rows.len()),
        };
        let mut parent = parent;
        // Placement of F_{i-1} in the current parent joint's frame.
        let mut prev_frame = base;
        for row in rows {
            row.check()?;
            let (kind, offset, fixed_before, link_in_joint) = match (convention, row.joint) {
                (DhConvention::Standard, DhJointType::Revolute) => (
                    JointKind::Revolute { axis: z },
                    row.theta,
                    SE3::trans_z(row.d),
                    SE3::trans_x(row.a) * SE3::rot_x(row.alpha),
                ),
                (DhConvention::Standard, DhJointType::Prismatic) => (
                    JointKind::Prismatic { axis: z },
                    row.d,
                    SE3::rot_z(row.theta),
                    SE3::trans_x(row.a) * SE3::rot_x(row.alpha),
                ),
                (DhConvention::Modified, DhJointType::Revolute) => (
                    JointKind::Revolute { axis: z },
                    row.theta,
                    SE3::rot_x(row.alpha) * SE3::trans_x(row.a) * SE3::trans_z(row.d),
                    SE3::identity(),
                ),
                (DhConvention::Modified, DhJointType::Prismatic) => (
                    JointKind::Prismatic { axis: z },
                    row.d,
                    SE3::rot_x(row.alpha) * SE3::trans_x(row.a) * SE3::rot_z(row.theta),
                    SE3::identity(),
                ),
            };
            // A flipped joint: the row's variable is `offset − q`, i.e. a motion about −z by `q − offset`.
            let (kind, offset) = match (row.flip, kind) {
                (true, JointKind::Revolute { axis }) => {
                    (JointKind::Revolute { axis: -axis }, -offset)
                }
                (true, JointKind::Prismatic { axis }) => {
                    (JointKind::Prismatic { axis: -axis }, -offset)
                }
                (_, kind) => (kind, offset),
            };
            // Frame names are unique: in the standard convention the link's D-H frame `Fᵢ` (its distal end)
            // takes the link's name, and the model's body frame of the link, at the joint, is
            // `<link>_proximal`. In the modified convention they are one frame, named after the link.
            let link = match convention {
                DhConvention::Standard => alloc::format!("{}_proximal", row.link),
                DhConvention::Modified => row.link.clone(),
            };
            let spec = JointSpec {
                name: row.name.clone(),
                kind,
                parent,
                placement: prev_frame * fixed_before,
                offset,
                limits: row.limits,
                link,
                inertia: row.inertia.transformed(&link_in_joint),
                drive: row.drive,
            };
            let j = self.add_joint(spec);
            // In the modified convention the link frame is the joint frame, which the model already names
            // after the link (its body frame); a second frame would only duplicate it.
            if convention == DhConvention::Standard {
                self.add_frame(&row.link, j, link_in_joint, FrameKind::Fixed);
            }
            chain.joints.push(j);
            chain.link_frames.push(link_in_joint);
            parent = j;
            prev_frame = link_in_joint;
        }
        Ok(chain)
    }
}

/// A serial robot from one D-H table: root link `base` (massless), the chain's D-H frame `F₀` at `base` in it,
/// one joint per row, and an [`FrameKind::Operational`] frame named `tool` at the end of the chain (the last
/// row's link frame `Fₙ`), so that the end effector has a name whatever the rows are called. A row named
/// `tool` or `base` is refused as a duplicate frame name.
pub fn chain_model(
    name: &str,
    convention: DhConvention,
    base: SE3,
    rows: &[DhRow],
) -> Result<Model> {
    chain_model_with_tool(name, convention, base, rows, SE3::identity())
}

/// [`chain_model`] with a tool (end-effector) transform: the `tool` frame is at `Fₙ · tool` (Robotics
/// Toolbox's `robot.tool`), so that its pose is `base · ⁰Hₙ(q) · tool`. Errors as [`ModelBuilder::build`]
/// for a tool placement that is not a finite rigid transform.
pub fn chain_model_with_tool(
    name: &str,
    convention: DhConvention,
    base: SE3,
    rows: &[DhRow],
    tool: SE3,
) -> Result<Model> {
    chain_builder(name, convention, base, rows, tool)?.build()
}

/// [`chain_model_with_tool`] in lenient mode ([`ModelBuilder::build_lenient`]): links whose inertia is not
/// physically consistent (as published for Robotics Toolbox's Puma560, Stanford, UR10 and P8) are kept as given
/// and listed in the warnings instead of refused.
pub fn chain_model_lenient(
    name: &str,
    convention: DhConvention,
    base: SE3,
    rows: &[DhRow],
    tool: SE3,
) -> Result<(Model, Vec<String>)> {
    chain_builder(name, convention, base, rows, tool)?.build_lenient()
}

/// The builder of [`chain_model_with_tool`] and [`chain_model_lenient`].
fn chain_builder(
    name: &str,
    convention: DhConvention,
    base: SE3,
    rows: &[DhRow],
    tool: SE3,
) -> Result<ModelBuilder> {
    let mut b = ModelBuilder::new(name, "base", Inertia::zero());
    let chain = b.add_dh_chain(convention, 0, base, rows)?;
    let (joint, at) = match (chain.joints.last(), chain.link_frames.last()) {
        (Some(&j), Some(&f)) => (j, f),
        _ => (0, base),
    };
    b.add_frame("tool", joint, at * tool, FrameKind::Operational);
    Ok(b)
}
