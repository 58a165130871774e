//! Contact geometry: the floor plane, named contact points on frames, the corners of biped11's soles and
//! of a box.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use bipedyn_core::math::{Matrix3, Real, Vector3};
use bipedyn_core::model::biped11::{Biped11Params, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::{Inertia, Model, ModelBuilder};

use super::{ContactError, ContactResult};

/// The floor: the plane through `point` with unit upward `normal` (world frame, m). The signed distance of a
/// point `p` is `n · (p − point)`, negative inside the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floor {
    /// Unit normal, pointing out of the floor.
    pub normal: Vector3,
    /// A point of the plane (m).
    pub point: Vector3,
}

impl Floor {
    /// The horizontal floor `z = height` (m), normal `+z`.
    pub fn flat(height: Real) -> ContactResult<Floor> {
        bipedyn_core::check::finite("Floor.height", height).map_err(ContactError::from_check)?;
        Ok(Floor {
            normal: Vector3::z(),
            point: Vector3::new(0.0, 0.0, height),
        })
    }

    /// The plane through `point` with normal along `normal` (any length > 0; normalised), for a slope.
    pub fn new(normal: Vector3, point: Vector3) -> ContactResult<Floor> {
        for k in 0..3 {
            bipedyn_core::check::finite(&format!("Floor.normal[{k}]"), normal[k])
                .map_err(ContactError::from_check)?;
            bipedyn_core::check::finite(&format!("Floor.point[{k}]"), point[k])
                .map_err(ContactError::from_check)?;
        }
        let n = normal.norm();
        if n.is_nan() || n <= 1e-12 {
            return Err(ContactError::InvalidParameter {
                name: String::from("Floor.normal"),
                value: n,
                reason: "the normal must have a length > 1e-12",
            });
        }
        Ok(Floor {
            normal: normal / n,
            point,
        })
    }

    /// A floor through the origin sloped down toward `+x` by `angle` (rad, |angle| < π/2): normal
    /// `(sin a, 0, cos a)`.
    pub fn slope_x(angle: Real) -> ContactResult<Floor> {
        bipedyn_core::check::finite("Floor.angle", angle).map_err(ContactError::from_check)?;
        if angle.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(ContactError::InvalidParameter {
                name: String::from("Floor.angle"),
                value: angle,
                reason: "a slope must be steeper than −π/2 and less steep than π/2",
            });
        }
        Floor::new(
            Vector3::new(angle.sin(), 0.0, angle.cos()),
            Vector3::zeros(),
        )
    }

    /// Signed distance of the world point `p` (m).
    #[inline]
    pub fn distance(&self, p: &Vector3) -> Real {
        self.normal.dot(&(p - self.point))
    }
}

/// A contact point: a point fixed on a frame of the model (frame coordinates, m), named `frame.corner` in
/// errors and reports.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPointSpec {
    /// The frame the point is fixed on (a frame name of the model).
    pub frame: String,
    /// The point's own name (e.g. `"toe_left"`).
    pub corner: String,
    /// The point in the frame's coordinates (m).
    pub position: Vector3,
}

impl ContactPointSpec {
    /// A point named `corner` at `position` (m) on frame `frame`.
    pub fn new(frame: &str, corner: &str, position: Vector3) -> Self {
        ContactPointSpec {
            frame: String::from(frame),
            corner: String::from(corner),
            position,
        }
    }

    /// `frame.corner`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.frame, self.corner)
    }
}

/// The four corners of each sole of biped11 (8 points, left sole first): `x` from `−heel_to_ankle` (heel) to
/// `foot_length − heel_to_ankle` (toe), `y = ±foot_width / 2`, `z = 0` in the sole frames
/// ([`LEFT_SOLE`], [`RIGHT_SOLE`]; x forward, z up at q = 0). Names `heel_left`, `heel_right`, `toe_left`,
/// `toe_right` (left/right of the foot seen from above, facing forward).
pub fn sole_contact_points(params: &Biped11Params) -> Vec<ContactPointSpec> {
    let heel = -params.heel_to_ankle;
    let toe = params.foot_length - params.heel_to_ankle;
    let w = 0.5 * params.foot_width;
    let mut out = Vec::with_capacity(8);
    for frame in [LEFT_SOLE, RIGHT_SOLE] {
        for (corner, x, y) in [
            ("heel_left", heel, w),
            ("heel_right", heel, -w),
            ("toe_left", toe, w),
            ("toe_right", toe, -w),
        ] {
            out.push(ContactPointSpec::new(
                frame,
                corner,
                Vector3::new(x, y, 0.0),
            ));
        }
    }
    out
}

/// Name of the body (and frame) of [`box_model`].
pub const BOX_FRAME: &str = "box";

/// A free-flying homogeneous box of `mass` (kg) and edge lengths `size` (m, x y z), centre of mass at its
/// frame's origin: a single body `box` on a free-flyer `root_joint`, gravity `(0, 0, −9.80665)`.
pub fn box_model(mass: Real, size: [Real; 3]) -> ContactResult<Model> {
    bipedyn_core::check::positive("box.mass", mass).map_err(ContactError::from_check)?;
    for (k, s) in size.iter().enumerate() {
        bipedyn_core::check::positive(&format!("box.size[{k}]"), *s)
            .map_err(ContactError::from_check)?;
    }
    let [a, b, c] = size;
    let i = Matrix3::from_diagonal(&Vector3::new(
        mass * (b * b + c * c) / 12.0,
        mass * (a * a + c * c) / 12.0,
        mass * (a * a + b * b) / 12.0,
    ));
    let fixed = ModelBuilder::new(
        BOX_FRAME,
        BOX_FRAME,
        Inertia::new(mass, Vector3::zeros(), i),
    )
    .build()?;
    Ok(bipedyn_core::add_free_flyer(&fixed, "root_joint")?)
}

/// The eight corners of a box of edge lengths `size` (m) centred on frame [`BOX_FRAME`], named by the signs
/// of their coordinates (`"+x+y-z"`, …).
pub fn box_contact_points(size: [Real; 3]) -> Vec<ContactPointSpec> {
    let mut out = Vec::with_capacity(8);
    for sz in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sx in [-1.0, 1.0] {
                let s = |x: Real| if x > 0.0 { '+' } else { '-' };
                let name = format!("{}x{}y{}z", s(sx), s(sy), s(sz));
                out.push(ContactPointSpec::new(
                    BOX_FRAME,
                    &name,
                    Vector3::new(0.5 * sx * size[0], 0.5 * sy * size[1], 0.5 * sz * size[2]),
                ));
            }
        }
    }
    out
}
