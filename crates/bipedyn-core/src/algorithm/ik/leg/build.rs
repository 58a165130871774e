//! Reading the leg from a model: [`LegIk::new`], [`LegIk::from_params`], [`LegIk::from_chain`] and the
//! structural checks (module docs, "Geometry").

use super::*;

/// Closest points of the lines `p1 + t u` and `p2 + s v` (unit directions, not parallel).
fn closest_points(p1: &Vector3, u: &Vector3, p2: &Vector3, v: &Vector3) -> (Vector3, Vector3) {
    let w0 = p1 - p2;
    let b = u.dot(v);
    let d = u.dot(&w0);
    let e = v.dot(&w0);
    let den = 1.0 - b * b;
    let t = (b * e - d) / den;
    let s = (e - b * d) / den;
    (p1 + u * t, p2 + v * s)
}

/// The structure checks of [`LegIk::from_chain`] that need no placement: every joint revolute, each leg
/// joint the child of the one before (the first of the waist), the sole frame on the ankle roll body.
/// Returns the joints' axes in their own frames, the waist's first.
fn chain_axes(
    model: &Model,
    side: LegSide,
    waist: JointIndex,
    leg: &[JointIndex; 5],
    sole: FrameIndex,
) -> Result<[Vector3; 6]> {
    let axis_of = |j: JointIndex| -> Result<Vector3> {
        match model.joint(j)?.kind {
            JointKind::Revolute { axis } => Ok(axis),
            _ => Err(invalid(
                side,
                &format!("joint '{}' is not revolute", model.joints()[j].name),
            )),
        }
    };
    let mut axes = [axis_of(waist)?; 6];
    let mut parent = waist;
    for (k, &j) in leg.iter().enumerate() {
        axes[k + 1] = axis_of(j)?;
        if model.joints()[j].parent != parent {
            return Err(invalid(
                side,
                &format!(
                    "joint '{}' is not the child of '{}'",
                    model.joints()[j].name,
                    model.joints()[parent].name
                ),
            ));
        }
        parent = j;
    }
    let sole_frame = model.frame(sole)?;
    if sole_frame.parent != leg[4] {
        return Err(invalid(
            side,
            &format!(
                "the sole frame '{}' is not on the ankle roll body",
                sole_frame.name
            ),
        ));
    }
    Ok(axes)
}

/// The leg at the neutral configuration, in the torso frame (the waist's parent joint).
struct ZeroPose {
    /// The waist axis and a point on it.
    waist_axis: Vector3,
    waist_point: Vector3,
    /// Origins and axes of the five leg joints.
    o: [Vector3; 5],
    a: [Vector3; 5],
    /// The sole frame.
    s0: SE3,
}

/// The [`ZeroPose`] of the chain whose local axes `chain_axes` returned.
fn zero_pose(
    model: &Model,
    waist: JointIndex,
    leg: &[JointIndex; 5],
    sole: FrameIndex,
    axes: &[Vector3; 6],
) -> Result<ZeroPose> {
    let mut data = Data::new(model);
    crate::forward_kinematics(model, &mut data, &model.neutral())?;
    let torso = data.joint_placements[model.joints()[waist].parent].inverse();
    let placement = |j: JointIndex| torso * data.joint_placements[j];
    let w = placement(waist);
    let mut o = [Vector3::zeros(); 5];
    let mut a = [Vector3::zeros(); 5];
    for k in 0..5 {
        let m = placement(leg[k]);
        o[k] = m.translation;
        a[k] = m.rotation * axes[k + 1];
    }
    Ok(ZeroPose {
        waist_axis: w.rotation * axes[0],
        waist_point: w.translation,
        o,
        a,
        s0: torso * data.frame_placements[sole],
    })
}

impl LegIk {
    /// The leg `side` of a biped11 model (joints and frames named as in [`biped11`]).
    pub fn new(model: &Model, side: LegSide) -> Result<Self> {
        let (first, sole) = match side {
            LegSide::Left => (biped11::LEFT_LEG, biped11::LEFT_SOLE),
            LegSide::Right => (biped11::RIGHT_LEG, biped11::RIGHT_SOLE),
        };
        let waist = model.joint_id(biped11::JOINT_NAMES[0])?;
        let mut leg = [0; 5];
        for (k, j) in leg.iter_mut().enumerate() {
            *j = model.joint_id(biped11::JOINT_NAMES[first + k])?;
        }
        Self::from_chain(model, side, waist, leg, model.frame_id(sole)?)
    }

    /// The leg `side` of the biped11 model built from `params`.
    pub fn from_params(params: &Biped11Params, side: LegSide) -> Result<Self> {
        Self::new(&params.build()?, side)
    }

    /// A leg given by its joints: the waist, the five leg joints in chain order (hip roll, hip pitch, knee,
    /// ankle pitch, ankle roll) and the sole frame. Targets are expressed in the frame of the waist's parent
    /// joint (the torso). Checks the structure of the module docs and names what is wrong.
    pub fn from_chain(
        model: &Model,
        side: LegSide,
        waist: JointIndex,
        leg: [JointIndex; 5],
        sole: FrameIndex,
    ) -> Result<Self> {
        let axes = chain_axes(model, side, waist, &leg, sole)?;
        let ZeroPose {
            waist_axis,
            waist_point,
            o,
            a,
            s0,
        } = zero_pose(model, waist, &leg, sole, &axes)?;
        let tol = STRUCTURE_TOLERANCE;
        if abs(a[0].dot(&a[1])) > tol {
            return Err(invalid(
                side,
                "hip roll and hip pitch axes are not perpendicular",
            ));
        }
        let (h_roll, h) = closest_points(&o[0], &a[0], &o[1], &a[1]);
        if (h - h_roll).norm() > tol {
            return Err(invalid(
                side,
                "hip roll and hip pitch axes do not intersect",
            ));
        }
        let b_y = a[1];
        let mut signs = [0.0; 5];
        signs[1] = 1.0;
        for k in [2, 3] {
            if a[k].cross(&b_y).norm() > tol {
                return Err(invalid(
                    side,
                    "knee or ankle pitch axis not parallel to the hip pitch axis",
                ));
            }
            signs[k] = if a[k].dot(&b_y) > 0.0 { 1.0 } else { -1.0 };
        }
        let foot = |p: &Vector3, o: &Vector3, a: &Vector3| o + a * a.dot(&(p - o));
        let knee = foot(&h, &o[2], &a[2]);
        let thigh = (h - knee).norm();
        if thigh <= tol {
            return Err(invalid(side, "zero thigh length"));
        }
        let b_z = (h - knee) / thigh;
        let b_x = b_y.cross(&b_z);
        if abs(abs(a[0].dot(&b_x)) - 1.0) > tol {
            return Err(invalid(
                side,
                "hip roll axis not perpendicular to the thigh at q = 0",
            ));
        }
        signs[0] = if a[0].dot(&b_x) > 0.0 { 1.0 } else { -1.0 };
        let ankle = foot(&knee, &o[3], &a[3]);
        let shank = (knee - ankle).norm();
        if shank <= tol || ((knee - ankle) / shank - b_z).norm() > tol {
            return Err(invalid(
                side,
                "the shank is not aligned with the thigh at q = 0",
            ));
        }
        if abs(abs(a[4].dot(&b_x)) - 1.0) > tol {
            return Err(invalid(
                side,
                "ankle roll axis not parallel to the hip roll axis",
            ));
        }
        signs[4] = if a[4].dot(&b_x) > 0.0 { 1.0 } else { -1.0 };
        if (foot(&ankle, &o[4], &a[4]) - ankle).norm() > tol {
            return Err(invalid(
                side,
                "ankle pitch and ankle roll axes do not intersect",
            ));
        }
        if (s0.rotation.column(2) - b_z).norm() > tol {
            return Err(invalid(
                side,
                "the sole normal is not along the leg at q = 0",
            ));
        }
        let ankle_in_sole = s0.inverse().act_point(&ankle);
        if abs(ankle_in_sole.x) > tol || abs(ankle_in_sole.y) > tol {
            return Err(invalid(side, "the ankle centre is not on the sole normal"));
        }
        let basis = Matrix3::from_columns(&[b_x, b_y, b_z]);
        let mut lower = [0.0; 5];
        let mut upper = [0.0; 5];
        let mut idx_q = [0; 5];
        for k in 0..5 {
            let i = model.joints()[leg[k]].idx_q;
            idx_q[k] = i;
            lower[k] = model.lower_limits()[i];
            upper[k] = model.upper_limits()[i];
        }
        Ok(Self {
            side,
            waist_axis,
            waist_point,
            hip: h,
            basis,
            r0t_basis: s0.rotation.transpose() * basis,
            thigh,
            shank,
            inv_2l4l5: 1.0 / (2.0 * thigh * shank),
            ankle_height: ankle_in_sole.z,
            signs,
            lower,
            upper,
            waist_idx_q: model.joints()[waist].idx_q,
            idx_q,
            position_tolerance: super::SOLVE_TOLERANCE,
            orientation_tolerance: super::SOLVE_TOLERANCE,
        })
    }
}
