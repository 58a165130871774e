//! Sample models shared by the URDF round-trip and serde tests: built with `ModelBuilder` and D-H chains
//! (standard and modified, with offsets and a prismatic row), branching, operational frames, non-trivial
//! inertias and every kind of limit.
#![allow(dead_code)]

use bipedyn_core::math::{Matrix3, Vector3};
use bipedyn_core::model::dh::{DhConvention, DhRow};
use bipedyn_core::{
    FrameKind, Inertia, JointKind, JointLimits, JointSpec, Model, ModelBuilder, SE3,
};
use core::f64::consts::FRAC_PI_2;

/// A rigid body with a centre of mass off the origin and a full (rotated) inertia tensor.
pub fn body(mass: f64, com: [f64; 3], moments: [f64; 3], rpy: [f64; 3]) -> Inertia {
    let r = SE3::from_rpy_xyz(rpy, [0.0; 3]).rotation;
    let d = Matrix3::from_diagonal(&Vector3::new(moments[0], moments[1], moments[2]));
    Inertia::new(
        mass,
        Vector3::new(com[0], com[1], com[2]),
        r * d * r.transpose(),
    )
}

fn limits(lower: f64, upper: f64, velocity: f64, effort: f64) -> JointLimits {
    JointLimits {
        lower,
        upper,
        velocity,
        effort,
    }
}

/// A two-legged tree with an arm. With `finite_only`, every limited joint has finite speed and effort limits
/// (URDF 1.0 can write it); otherwise some limits are infinite or one-sided (URDF 1.2 is needed).
pub fn tree_model(finite_only: bool) -> Model {
    let inf = f64::INFINITY;
    let (v_inf, e_inf) = if finite_only { (6.0, 80.0) } else { (inf, inf) };
    let mut b = ModelBuilder::new(
        "sample_tree",
        "torso",
        body(8.0, [0.01, -0.02, 0.2], [0.3, 0.25, 0.1], [0.1, -0.2, 0.3]),
    );
    let waist = b.add_joint(
        JointSpec::revolute(
            "waist",
            0,
            SE3::from_rpy_xyz([0.1, 0.2, 0.3], [0.0, 0.0, -0.1]),
            Vector3::new(0.2, 0.1, 1.0),
        )
        .with_offset(0.3)
        .with_limits(limits(-0.5, 0.7, 3.0, 40.0))
        .with_link(
            "pelvis",
            body(3.0, [0.0, 0.01, -0.05], [0.05, 0.04, 0.06], [0.0, 0.4, 0.0]),
        ),
    );
    let left = [
        DhRow::revolute("l_hip", FRAC_PI_2, 0.0, 0.05, FRAC_PI_2)
            .with_limits(limits(-1.0, 1.2, 5.0, 100.0))
            .with_link(
                "l_thigh",
                body(4.0, [0.2, 0.0, 0.01], [0.01, 0.08, 0.08], [0.0, 0.0, 0.2]),
            ),
        DhRow::revolute("l_knee", 0.0, 0.42, 0.0, -0.2)
            .with_limits(limits(0.0, 2.3, v_inf, 90.0))
            .with_link(
                "l_shank",
                body(2.5, [0.18, 0.01, 0.0], [0.006, 0.05, 0.05], [0.3, 0.0, 0.0]),
            ),
        DhRow::prismatic("l_shock", -FRAC_PI_2, 0.1, 0.05, 0.3)
            .with_limits(limits(-0.02, 0.03, 0.5, e_inf))
            .with_link(
                "l_foot",
                body(
                    0.9,
                    [0.03, 0.0, -0.02],
                    [0.002, 0.004, 0.005],
                    [0.0, 0.0, 0.0],
                ),
            ),
    ];
    let l = b
        .add_dh_chain(
            DhConvention::Standard,
            waist,
            SE3::from_translation(Vector3::new(0.0, 0.1, -0.05)),
            &left,
        )
        .unwrap();
    let right = [
        DhRow::revolute("r_hip", 0.2, 0.01, 0.05, -FRAC_PI_2)
            .with_limits(limits(-1.0, 1.2, 5.0, 100.0))
            .with_link(
                "r_thigh",
                body(4.0, [0.2, 0.0, 0.0], [0.01, 0.08, 0.08], [0.0, 0.0, -0.2]),
            ),
        DhRow::revolute("r_knee", FRAC_PI_2, 0.42, 0.0, 0.1)
            .with_limits(if finite_only {
                limits(-2.3, 0.0, 5.0, 90.0)
            } else {
                limits(-inf, 0.0, 5.0, 90.0)
            })
            .with_link(
                "r_shank",
                body(2.5, [0.18, 0.0, 0.0], [0.006, 0.05, 0.05], [0.0, -0.3, 0.0]),
            ),
    ];
    let r = b
        .add_dh_chain(
            DhConvention::Modified,
            waist,
            SE3::from_rpy_xyz([0.0, 0.0, 0.05], [0.0, -0.1, -0.05]),
            &right,
        )
        .unwrap();
    // A continuous arm joint (unlimited) and a prismatic slider with an infinite range.
    let arm = b.add_joint(
        JointSpec::revolute(
            "arm",
            0,
            SE3::from_rpy_xyz([FRAC_PI_2, 0.0, 0.0], [0.0, 0.25, 0.3]),
            Vector3::new(0.0, 1.0, 0.0),
        )
        .with_offset(-0.4)
        .with_link(
            "upper_arm",
            body(1.5, [0.0, 0.0, -0.15], [0.02, 0.02, 0.003], [0.0, 0.1, 0.0]),
        ),
    );
    if !finite_only {
        b.add_joint(
            JointSpec::prismatic(
                "gripper_slide",
                arm,
                SE3::from_translation(Vector3::new(0.0, 0.0, -0.3)),
                Vector3::new(1.0, 1.0, 0.0),
            )
            .with_offset(0.02)
            .with_link(
                "gripper",
                body(0.3, [0.01, 0.0, 0.0], [1e-4, 2e-4, 2e-4], [0.0; 3]),
            ),
        );
    }
    b.add_frame(
        "l_sole",
        *l.joints.last().unwrap(),
        SE3::from_rpy_xyz([0.0, -0.3, 0.0], [0.05, 0.0, -0.04]),
        FrameKind::Operational,
    );
    b.add_frame(
        "r_sole",
        *r.joints.last().unwrap(),
        SE3::from_translation(Vector3::new(0.4, 0.0, 0.0)),
        FrameKind::Operational,
    );
    b.add_frame(
        "head_camera",
        0,
        SE3::from_rpy_xyz([0.0, FRAC_PI_2, 0.0], [0.1, 0.0, 0.5]),
        FrameKind::Operational,
    );
    b.build().unwrap()
}

/// A floating-base model: a massless `universe`, a free-flyer `root_joint` carrying the pelvis, two joints.
pub fn free_flyer_model() -> Model {
    let mut b = ModelBuilder::new("floating", "universe", Inertia::zero());
    let ff = b.add_joint(JointSpec {
        name: "root_joint".into(),
        kind: JointKind::FreeFlyer,
        parent: 0,
        placement: SE3::identity(),
        offset: 0.0,
        limits: JointLimits::unlimited(),
        link: "pelvis".into(),
        inertia: body(5.0, [0.0, 0.0, 0.05], [0.1, 0.08, 0.06], [0.2, 0.0, 0.0]),
        drive: Default::default(),
    });
    let hip = b.add_joint(
        JointSpec::revolute(
            "hip",
            ff,
            SE3::from_rpy_xyz([0.0, 0.0, 0.2], [0.0, 0.1, -0.1]),
            Vector3::new(0.0, 1.0, 0.0),
        )
        .with_offset(0.15)
        .with_limits(limits(-1.0, 1.0, 4.0, 60.0))
        .with_link(
            "thigh",
            body(3.0, [0.0, 0.0, -0.2], [0.05, 0.05, 0.01], [0.0; 3]),
        ),
    );
    b.add_joint(
        JointSpec::revolute(
            "knee",
            hip,
            SE3::from_translation(Vector3::new(0.0, 0.0, -0.4)),
            Vector3::new(0.0, 1.0, 0.0),
        )
        .with_limits(limits(0.0, 2.0, 4.0, 60.0))
        .with_link(
            "shank",
            body(2.0, [0.0, 0.0, -0.2], [0.03, 0.03, 0.005], [0.0; 3]),
        ),
    );
    b.add_frame(
        "sole",
        3,
        SE3::from_translation(Vector3::new(0.0, 0.0, -0.42)),
        FrameKind::Operational,
    );
    b.build().unwrap()
}

/// Test configurations from the one random source of the tests (`testing::SplitMix64`).
pub struct Rng(bipedyn_core::testing::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(bipedyn_core::testing::SplitMix64::new(seed))
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }
    /// A random configuration of `model`: joints within ±2 (or their limits), unit quaternions for
    /// free-flyers.
    pub fn configuration(&mut self, model: &Model) -> Vec<f64> {
        let mut q = vec![0.0; model.nq()];
        for j in &model.joints()[1..] {
            match j.kind {
                JointKind::FreeFlyer => {
                    for k in 0..3 {
                        q[j.idx_q + k] = self.uniform(-1.0, 1.0);
                    }
                    let mut n = 0.0;
                    for k in 3..7 {
                        q[j.idx_q + k] = self.uniform(-1.0, 1.0);
                        n += q[j.idx_q + k] * q[j.idx_q + k];
                    }
                    for k in 3..7 {
                        q[j.idx_q + k] /= n.sqrt();
                    }
                }
                _ => {
                    let lo = model.lower_limits()[j.idx_q].max(-2.0);
                    let hi = model.upper_limits()[j.idx_q].min(2.0);
                    q[j.idx_q] = self.uniform(lo, hi);
                }
            }
        }
        q
    }
}
