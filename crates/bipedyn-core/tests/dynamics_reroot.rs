//! Re-rooting at a sole, the free-flyer helper and configuration-space integration (issue 3, item 8).
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::{DVector, Vector3};
use bipedyn_core::model::biped11::{biped11, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::testing::{
    random_configuration, random_tree, random_vector, RandomTreeOptions, SplitMix64,
};
use bipedyn_core::*;

#[test]
fn reroot_at_sole_keeps_relative_placements_and_com() {
    let model = biped11();
    let mut rng = SplitMix64::new(40);
    for sole in [LEFT_SOLE, RIGHT_SOLE] {
        let f = model.frame_id(sole).unwrap();
        let (rooted, map) = reroot(&model, f, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        assert_eq!(rooted.nq(), model.nq());
        assert_eq!(rooted.njoints(), model.njoints());
        let mut d0 = Data::new(&model);
        let mut d1 = Data::new(&rooted);
        for _ in 0..50 {
            let q = random_configuration(&model, &mut rng);
            let mut q1 = vec![0.0; q.len()];
            map.map_q(&q, &mut q1).unwrap();
            let mut back = vec![0.0; q.len()];
            map.unmap_q(&q1, &mut back).unwrap();
            assert_eq!(back, q);
            forward_kinematics(&model, &mut d0, &q).unwrap();
            forward_kinematics(&rooted, &mut d1, &q1).unwrap();
            let sole_old = d0.frame_placements[f];
            let inv = sole_old.inverse();
            // Every body: same placement relative to the sole.
            for b in 0..model.njoints() {
                let expected = inv * d0.joint_placements[b];
                let got = d1.joint_placements[map.body_joint[b]] * map.body_offset[b];
                assert!(expected.max_abs_diff(&got) < 1e-12, "body {b}");
            }
            // Every operational/fixed frame by name.
            for (k, fr) in model.frames().iter().enumerate() {
                if matches!(fr.kind, FrameKind::Operational | FrameKind::Fixed) {
                    let k1 = rooted
                        .frames()
                        .iter()
                        .position(|g| g.name == fr.name && g.kind == fr.kind)
                        .unwrap();
                    let expected = inv * d0.frame_placements[k];
                    assert!(
                        expected.max_abs_diff(&d1.frame_placements[k1]) < 1e-12,
                        "{}",
                        fr.name
                    );
                }
            }
            // The new root sits at the sole.
            let k1 = rooted.frame_id(sole).unwrap();
            assert!(d1.frame_placements[k1].max_abs_diff(&SE3::identity()) < 1e-12);
            // Same total centre of mass.
            let c0 = center_of_mass(&model, &mut d0, &q).unwrap();
            let c1 = center_of_mass(&rooted, &mut d1, &q1).unwrap();
            assert!((inv.act_point(&c0) - c1).norm() < 1e-12);
            assert!((model.total_mass() - rooted.total_mass()).abs() < 1e-12);
        }
    }
}

#[test]
fn rerooted_dynamics_are_consistent_and_gravity_matches_statics() {
    // Stance on the left sole with the sole level: the gravity torques of the re-rooted model hold the biped
    // up. Check them against the potential energy of the re-rooted model by finite differences, and check
    // that the joint torque of a joint is what it transmits: at q, τ = ∂P/∂q in both orderings.
    let model = biped11();
    let f = model.frame_id(LEFT_SOLE).unwrap();
    let (rooted, map) = reroot(&model, f, Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let mut d1 = Data::new(&rooted);
    let mut rng = SplitMix64::new(41);
    let q = random_configuration(&model, &mut rng);
    let mut q1 = vec![0.0; q.len()];
    map.map_q(&q, &mut q1).unwrap();
    let g = gravity_torques(&rooted, &mut d1, &q1).unwrap().clone();
    for k in 0..q1.len() {
        let h = 1e-6;
        let (mut qp, mut qm) = (q1.clone(), q1.clone());
        qp[k] += h;
        qm[k] -= h;
        let fd = (potential_energy(&rooted, &mut d1, &qp).unwrap()
            - potential_energy(&rooted, &mut d1, &qm).unwrap())
            / (2.0 * h);
        assert!((fd - g[k]).abs() < 1e-6 * g.amax().max(1.0));
    }
    // ABA inverts RNEA on the re-rooted tree too.
    let v = random_vector(11, 2.0, &mut rng);
    let a = random_vector(11, 2.0, &mut rng);
    let tau: Vec<f64> = rnea(&rooted, &mut d1, &q1, &v, &a)
        .unwrap()
        .iter()
        .copied()
        .collect();
    let ddq = aba(&rooted, &mut d1, &q1, &v, &tau).unwrap();
    assert!((ddq - DVector::from_column_slice(&a)).amax() < 1e-9);
}

#[test]
fn integrate_and_difference_are_inverse_and_consistent_with_jacobians() {
    let model = random_tree(
        50,
        &RandomTreeOptions {
            joints: 6,
            free_flyer: true,
            ..Default::default()
        },
    );
    let mut rng = SplitMix64::new(51);
    let mut data = Data::new(&model);
    let nv = model.nv();
    for _ in 0..20 {
        let q0 = random_configuration(&model, &mut rng);
        let v = random_vector(nv, 1.0, &mut rng);
        let mut q1 = vec![0.0; model.nq()];
        integrate(&model, &q0, &v, 0.7, &mut q1).unwrap();
        let mut d = vec![0.0; nv];
        difference(&model, &q0, &q1, &mut d).unwrap();
        for k in 0..nv {
            assert!((d[k] - 0.7 * v[k]).abs() < 1e-10, "difference[{k}]");
        }
        // The body-frame twist convention matches the Jacobian: d/dt FK along integrate = J v.
        let frame = model.frames().len() - 1;
        let j = frame_jacobian(&model, &mut data, &q0, frame, ReferenceFrame::World)
            .unwrap()
            .clone();
        let h = 1e-6;
        let (mut qp, mut qm) = (vec![0.0; model.nq()], vec![0.0; model.nq()]);
        integrate(&model, &q0, &v, h, &mut qp).unwrap();
        integrate(&model, &q0, &v, -h, &mut qm).unwrap();
        let pp = frame_placement(&model, &mut data, &qp, frame).unwrap();
        let pm = frame_placement(&model, &mut data, &qm, frame).unwrap();
        let fd_v = (pp.translation - pm.translation) / (2.0 * h);
        let jv = &j * DVector::from_column_slice(&v);
        for r in 0..3 {
            assert!((fd_v[r] - jv[r]).abs() < 1e-6);
        }
    }
}

#[test]
fn floating_base_passive_motion_conserves_energy() {
    // A free-floating random tree without gravity: kinetic energy is conserved. RK4 on the Lie group with
    // stage configurations q0 ⊕ c·dt·v (good to third order here, enough with a small step).
    let model = add_free_flyer(
        &random_tree(
            60,
            &RandomTreeOptions {
                joints: 5,
                ..Default::default()
            },
        ),
        "root_joint",
    )
    .unwrap()
    .with_gravity(Vector3::zeros())
    .unwrap();
    assert!(model.has_free_flyer());
    let nv = model.nv();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(61);
    let mut q = random_configuration(&model, &mut rng);
    let mut v = random_vector(nv, 0.5, &mut rng);
    let e0 = kinetic_energy(&model, &mut data, &q, &v).unwrap();
    let tau = vec![0.0; nv];
    let dt = 1e-3;
    let mut qs = vec![0.0; model.nq()];
    for _ in 0..2000 {
        let k1v: Vec<f64> = aba(&model, &mut data, &q, &v, &tau)
            .unwrap()
            .iter()
            .copied()
            .collect();
        let v2: Vec<f64> = (0..nv).map(|i| v[i] + 0.5 * dt * k1v[i]).collect();
        integrate(&model, &q, &v, 0.5 * dt, &mut qs).unwrap();
        let k2v: Vec<f64> = aba(&model, &mut data, &qs, &v2, &tau)
            .unwrap()
            .iter()
            .copied()
            .collect();
        let v3: Vec<f64> = (0..nv).map(|i| v[i] + 0.5 * dt * k2v[i]).collect();
        integrate(&model, &q, &v2, 0.5 * dt, &mut qs).unwrap();
        let k3v: Vec<f64> = aba(&model, &mut data, &qs, &v3, &tau)
            .unwrap()
            .iter()
            .copied()
            .collect();
        let v4: Vec<f64> = (0..nv).map(|i| v[i] + dt * k3v[i]).collect();
        integrate(&model, &q, &v3, dt, &mut qs).unwrap();
        let k4v: Vec<f64> = aba(&model, &mut data, &qs, &v4, &tau)
            .unwrap()
            .iter()
            .copied()
            .collect();
        let vbar: Vec<f64> = (0..nv)
            .map(|i| (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]) / 6.0)
            .collect();
        let mut qn = vec![0.0; model.nq()];
        integrate(&model, &q, &vbar, dt, &mut qn).unwrap();
        for i in 0..nv {
            v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        q = qn;
    }
    let e1 = kinetic_energy(&model, &mut data, &q, &v).unwrap();
    assert!((e1 - e0).abs() <= 1e-6 * e0, "energy {e0} → {e1}");
}

#[test]
fn reroot_random_trees_with_prismatic_joints_at_any_body() {
    let model = random_tree(
        70,
        &RandomTreeOptions {
            joints: 12,
            prismatic_probability: 0.4,
            ..Default::default()
        },
    );
    let mut rng = SplitMix64::new(71);
    // Every body frame, the root's included (then only the root frame changes).
    for (f, fr) in model.frames().iter().enumerate() {
        if fr.kind != FrameKind::Body {
            continue;
        }
        let (rooted, map) = reroot(&model, f, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        let mut d0 = Data::new(&model);
        let mut d1 = Data::new(&rooted);
        for _ in 0..10 {
            let q = random_configuration(&model, &mut rng);
            let mut q1 = vec![0.0; q.len()];
            map.map_q(&q, &mut q1).unwrap();
            forward_kinematics(&model, &mut d0, &q).unwrap();
            forward_kinematics(&rooted, &mut d1, &q1).unwrap();
            let inv = d0.frame_placements[f].inverse();
            for b in 0..model.njoints() {
                let expected = inv * d0.joint_placements[b];
                let got = d1.joint_placements[map.body_joint[b]] * map.body_offset[b];
                assert!(expected.max_abs_diff(&got) < 1e-11, "frame {f}, body {b}");
            }
            assert!((model.total_mass() - rooted.total_mass()).abs() < 1e-12);
        }
    }
}

#[test]
fn floating_base_mass_matrix_derivatives_match_finite_differences_along_the_dofs() {
    let model = random_tree(
        80,
        &RandomTreeOptions {
            joints: 7,
            free_flyer: true,
            ..Default::default()
        },
    );
    let nv = model.nv();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(81);
    for _ in 0..3 {
        let q = random_configuration(&model, &mut rng);
        let dd = mass_matrix_derivatives(&model, &mut data, &q)
            .unwrap()
            .to_vec();
        let h = 1e-5;
        for k in 0..nv {
            let mut e = vec![0.0; nv];
            e[k] = 1.0;
            let (mut qp, mut qm) = (vec![0.0; model.nq()], vec![0.0; model.nq()]);
            integrate(&model, &q, &e, h, &mut qp).unwrap();
            integrate(&model, &q, &e, -h, &mut qm).unwrap();
            let dp = crba(&model, &mut data, &qp).unwrap().clone();
            let dm = crba(&model, &mut data, &qm).unwrap().clone();
            let fd = (dp - dm) / (2.0 * h);
            for i in 0..nv {
                for j in 0..nv {
                    let a = dd[(k * nv + i) * nv + j];
                    assert!(
                        (a - fd[(i, j)]).abs() < 1e-6,
                        "dD[{k}][{i}][{j}] {a} vs {}",
                        fd[(i, j)]
                    );
                    if k < 6 {
                        assert!(a.abs() < 1e-12, "D does not depend on the base pose");
                    }
                }
            }
        }
    }
}
