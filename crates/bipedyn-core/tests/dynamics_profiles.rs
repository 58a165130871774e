//! The eq. 26 approximation and joint torque profiles (issue 3, items 5 and 7).
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::DVector;
use bipedyn_core::model::biped11::{biped11, Biped11Params};
use bipedyn_core::testing::{random_configuration, random_vector, SplitMix64};
use bipedyn_core::*;

/// A smooth motion of biped11: q_k(t) = A_k sin(ω_k t + φ_k) with exact derivatives.
fn sine_motion(
    model: &Model,
    n: usize,
    dt: f64,
    amp: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let nv = model.nv();
    let mut rng = SplitMix64::new(70);
    let amps = random_vector(nv, amp, &mut rng);
    let w: Vec<f64> = (0..nv).map(|_| rng.uniform(2.0, 8.0)).collect();
    let ph: Vec<f64> = (0..nv).map(|_| rng.uniform(0.0, 6.0)).collect();
    let (mut t, mut q, mut v, mut a) = (vec![], vec![], vec![], vec![]);
    for s in 0..n {
        let ts = s as f64 * dt;
        t.push(ts);
        for k in 0..nv {
            let x = w[k] * ts + ph[k];
            q.push(amps[k] * x.sin());
            v.push(amps[k] * w[k] * x.cos());
            a.push(-amps[k] * w[k] * w[k] * x.sin());
        }
    }
    (t, q, v, a)
}

#[test]
fn eq26_keeps_exactly_the_centrifugal_terms() {
    // Σᵢ C_iik q̇ᵢ² is what each joint moving alone produces: Σᵢ [nle(q, q̇ᵢ eᵢ) − g(q)].
    let model = biped11();
    let nv = model.nv();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(71);
    for _ in 0..20 {
        let q = random_configuration(&model, &mut rng);
        let v = random_vector(nv, 3.0, &mut rng);
        let a = random_vector(nv, 3.0, &mut rng);
        let t26 = simplified_torques_eq26(&model, &mut data, &q, &v, &a)
            .unwrap()
            .clone();
        let d = crba(&model, &mut data, &q).unwrap().clone();
        let g = gravity_torques(&model, &mut data, &q).unwrap().clone();
        let mut expected = &d * DVector::from_column_slice(&a) + &g;
        for i in 0..nv {
            let mut vi = vec![0.0; nv];
            vi[i] = v[i];
            let n = nonlinear_effects(&model, &mut data, &q, &vi)
                .unwrap()
                .clone();
            expected += n - &g;
        }
        assert!((&t26 - &expected).amax() <= 1e-10 * expected.amax().max(1.0));
    }
}

#[test]
fn eq26_deviation_reports_the_dropped_coriolis_terms() {
    let model = biped11();
    let mut data = Data::new(&model);
    let (t, q, v, a) = sine_motion(&model, 200, 0.005, 0.5);
    let traj = JointTrajectory::new(&model, t, q, v, a).unwrap();
    let rep = eq26_deviation(&model, &mut data, &traj).unwrap();
    assert_eq!(rep.samples, 200);
    // Recompute the worst error independently: exact minus eq. 26 = Σ_{i≠j} C_ijk q̇ᵢ q̇ⱼ.
    let nv = model.nv();
    let mut worst = vec![0.0f64; nv];
    for s in 0..traj.len() {
        let chr = christoffel_symbols(&model, &mut data, traj.q(s))
            .unwrap()
            .to_vec();
        let vs = traj.v(s);
        for k in 0..nv {
            let mut c = 0.0;
            for i in 0..nv {
                for j in 0..nv {
                    if i != j {
                        c += chr[(i * nv + j) * nv + k] * vs[i] * vs[j];
                    }
                }
            }
            worst[k] = worst[k].max(c.abs());
        }
    }
    for k in 0..nv {
        assert!(
            (rep.max_abs_error[k] - worst[k]).abs() <= 1e-9 * worst[k].max(1.0),
            "dof {k}"
        );
    }
    assert!(rep.overall_max_abs_error > 0.0);
    assert!(rep.overall_relative_error > 0.0 && rep.overall_relative_error < 10.0);
}

#[test]
fn spline_trajectory_torques_converge_to_exact_ones() {
    let model = biped11();
    let mut data = Data::new(&model);
    let (t, q, v, a) = sine_motion(&model, 401, 0.0025, 0.3);
    let exact = JointTrajectory::new(&model, t.clone(), q.clone(), v, a).unwrap();
    let splined = JointTrajectory::from_positions(&model, t, q).unwrap();
    let p_exact = torque_profile(&model, &mut data, &exact).unwrap();
    let p_spline = torque_profile(&model, &mut data, &splined).unwrap();
    let scale = p_exact.torque.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = p_exact
        .torque
        .iter()
        .zip(&p_spline.torque)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    // Not-a-knot cubic spline: O(h²) accelerations; with h = 2.5 ms and ω ≤ 8 rad/s the error is ~1e-3.
    assert!(err <= 1e-2 * scale, "spline torque error {err} of {scale}");
    // Powers are τ q̇.
    for s in 0..exact.len() {
        for k in 0..model.nv() {
            let p = p_exact.power_at(s)[k];
            assert!((p - p_exact.torque_at(s)[k] * exact.v(s)[k]).abs() < 1e-12);
        }
    }
}

#[test]
fn torque_profile_reports_which_joint_exceeds_what_and_when() {
    // The small servo biped (1.5 N·m, 5.2 rad/s servos) swinging its legs fast exceeds its speed limits, and
    // its peaks are reported against the limits.
    let model = Biped11Params::servo_robot().build().unwrap();
    let mut data = Data::new(&model);
    let (t, q, v, a) = sine_motion(&model, 300, 0.002, 1.2);
    let traj = JointTrajectory::new(&model, t, q, v.clone(), a).unwrap();
    let prof = torque_profile(&model, &mut data, &traj).unwrap();
    assert_eq!(prof.peaks.len(), 11);
    let nv = 11;
    for k in 0..nv {
        let peak = &prof.peaks[k];
        let max_t = (0..traj.len())
            .map(|s| prof.torque_at(s)[k].abs())
            .fold(0.0, f64::max);
        let max_v = (0..traj.len())
            .map(|s| v[s * nv + k].abs())
            .fold(0.0, f64::max);
        assert_eq!(peak.max_abs_torque, max_t);
        assert_eq!(peak.max_abs_speed, max_v);
        let over_speed = max_v > model.velocity_limits()[k];
        let reported = prof
            .violations
            .iter()
            .find(|x| x.dof == k && x.kind == LimitKind::Speed);
        assert_eq!(over_speed, reported.is_some(), "dof {k}");
        if let Some(r) = reported {
            assert_eq!(r.peak, max_v);
            assert!(r.first_time <= r.peak_time && r.peak_time <= r.last_time);
            let count = (0..traj.len())
                .filter(|&s| v[s * nv + k].abs() > model.velocity_limits()[k])
                .count();
            assert_eq!(r.samples, count);
        }
    }
    assert!(!prof.within_limits());
    let text = prof.summary();
    assert!(text.contains("EXCEEDED"));
    assert!(text.contains("left_knee"));
    // A slow motion stays within every limit.
    let (t, q, v, a) = sine_motion(&model, 100, 0.01, 0.05);
    let slow = JointTrajectory::new(&model, t, q, v, a).unwrap();
    let p = torque_profile(&model, &mut data, &slow).unwrap();
    assert!(p.within_limits(), "{}", p.summary());
}

#[test]
fn trajectory_inputs_are_checked() {
    let model = biped11();
    let bad_len = JointTrajectory::new(
        &model,
        vec![0.0, 1.0],
        vec![0.0; 21],
        vec![0.0; 22],
        vec![0.0; 22],
    );
    assert!(matches!(bad_len, Err(Error::SizeMismatch { .. })));
    let mut q = vec![0.0; 22];
    q[3] = f64::NAN;
    let nan = JointTrajectory::new(&model, vec![0.0, 1.0], q, vec![0.0; 22], vec![0.0; 22]);
    assert!(matches!(nan, Err(Error::NonFinite { .. })));
    let back = JointTrajectory::new(
        &model,
        vec![1.0, 0.0],
        vec![0.0; 22],
        vec![0.0; 22],
        vec![0.0; 22],
    );
    assert!(matches!(back, Err(Error::InvalidParameter { .. })));
    let short = JointTrajectory::from_positions(&model, vec![0.0, 1.0, 2.0], vec![0.0; 33]);
    assert!(matches!(short, Err(Error::InvalidParameter { .. })));
    let other = biped11()
        .with_gravity(bipedyn_core::math::Vector3::zeros())
        .unwrap();
    let ok = JointTrajectory::new(
        &other,
        vec![0.0],
        vec![0.0; 11],
        vec![0.0; 11],
        vec![0.0; 11],
    )
    .unwrap();
    let mut data = Data::new(&model);
    assert!(torque_profile(&model, &mut data, &ok).is_ok());
    let small = bipedyn_core::testing::random_tree(1, &Default::default());
    let mut d2 = Data::new(&small);
    assert!(matches!(
        torque_profile(&small, &mut d2, &ok),
        Err(Error::SizeMismatch { .. })
    ));
}
