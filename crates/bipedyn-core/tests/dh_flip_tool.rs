//! D-H tables as Robotics Toolbox users have them (issue 20): per-joint `flip` and a tool transform.
//! Forward kinematics of the `tool` frame equals `base · Π rowᵢ.transform(qᵢ) · tool` (eq. 2, each row's
//! transform with `θ − q` for flipped rows, written out independently in `DhRow::transform`), and a flipped
//! joint is the unflipped one at `−q`, dynamics included.

use bipedyn_core::model::dh::{chain_model, chain_model_with_tool, DhConvention, DhRow};
use bipedyn_core::testing::{random_vector, tol, SplitMix64};
use bipedyn_core::*;

fn rows(flip: [bool; 4]) -> Vec<DhRow> {
    let body = |m: f64| {
        Inertia::new(
            m,
            math::Vector3::new(0.05, -0.02, 0.03),
            math::Matrix3::from_diagonal(&math::Vector3::new(0.02, 0.03, 0.04)),
        )
    };
    vec![
        DhRow::revolute("a", 0.4, 0.2, 0.1, 0.3)
            .with_flip(flip[0])
            .with_link("la", body(1.0)),
        DhRow::prismatic("b", -0.7, 0.1, 0.25, 0.2)
            .with_flip(flip[1])
            .with_link("lb", body(0.8)),
        DhRow::revolute("c", 1.2, 0.3, -0.05, -0.4)
            .with_flip(flip[2])
            .with_link("lc", body(0.6)),
        DhRow::revolute("d", 0.0, 0.15, 0.0, 0.1)
            .with_flip(flip[3])
            .with_link("ld", body(0.4)),
    ]
}

#[test]
fn flipped_rows_and_the_tool_frame_follow_the_row_product() {
    let base = SE3::from_rpy_xyz([0.1, -0.2, 0.3], [0.0, 0.1, 0.4]);
    let tool = SE3::from_rpy_xyz([0.3, 0.0, -0.5], [0.0, 0.0, 0.12]);
    let mut rng = SplitMix64::new(5);
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        for flip in [
            [false; 4],
            [true, false, true, false],
            [false, true, false, true],
            [true; 4],
        ] {
            let rows = rows(flip);
            let m = chain_model_with_tool("rtb", convention, base, &rows, tool).unwrap();
            let mut d = Data::new(&m);
            let tool_frame = m.frame_id("tool").unwrap();
            for _ in 0..20 {
                let q = random_vector(4, 1.5, &mut rng);
                forward_kinematics(&m, &mut d, &q).unwrap();
                let mut h = base;
                for (r, &qk) in rows.iter().zip(&q) {
                    h = h * r.transform(convention, qk);
                }
                let expect = h * tool;
                assert!(d.frame_placements[tool_frame].max_abs_diff(&expect) < 1e-13);
            }
        }
    }
}

#[test]
fn a_flipped_joint_is_the_unflipped_one_at_minus_q() {
    let mut rng = SplitMix64::new(6);
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        let flip = [true, true, false, true];
        let mf = chain_model("f", convention, SE3::identity(), &rows(flip)).unwrap();
        let m0 = chain_model("n", convention, SE3::identity(), &rows([false; 4])).unwrap();
        let (mut df, mut d0) = (Data::new(&mf), Data::new(&m0));
        let sign: Vec<f64> = flip.iter().map(|&f| if f { -1.0 } else { 1.0 }).collect();
        let neg = |x: &[f64]| -> Vec<f64> { x.iter().zip(&sign).map(|(a, s)| a * s).collect() };
        for _ in 0..10 {
            let (q, v, a) = (
                random_vector(4, 1.5, &mut rng),
                random_vector(4, 1.0, &mut rng),
                random_vector(4, 1.0, &mut rng),
            );
            let tf = rnea(&mf, &mut df, &q, &v, &a).unwrap().clone();
            let t0 = rnea(&m0, &mut d0, &neg(&q), &neg(&v), &neg(&a))
                .unwrap()
                .clone();
            // τ on a flipped joint is the negated τ of the unflipped one.
            assert_close!(tf, neg(t0.as_slice()), tol::ALGORITHM.scaled(t0.amax()));
            let gf = gravity_torques(&mf, &mut df, &q).unwrap().clone();
            let g0 = gravity_torques(&m0, &mut d0, &neg(&q)).unwrap().clone();
            assert_close!(gf, neg(g0.as_slice()), tol::ALGORITHM.scaled(g0.amax()));
        }
    }
}

#[test]
fn a_tool_that_is_not_rigid_is_refused() {
    let mut tool = SE3::identity();
    tool.rotation[(0, 0)] = 2.0;
    assert!(matches!(
        chain_model_with_tool(
            "t",
            DhConvention::Standard,
            SE3::identity(),
            &rows([false; 4]),
            tool
        ),
        Err(Error::InvalidModel { .. })
    ));
}
