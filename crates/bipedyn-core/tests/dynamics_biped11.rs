//! Dynamics of the paper's 11-DOF biped (issue 3, "Tests").
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::algorithm::cholesky::cholesky_in_place;
use bipedyn_core::math::{DMatrix, DVector};
use bipedyn_core::model::biped11::biped11;
use bipedyn_core::testing::{random_configuration, random_vector, tol, SplitMix64};
use bipedyn_core::*;

fn max_abs(m: &DMatrix) -> f64 {
    m.iter().fold(0.0f64, |a, &b| a.max(b.abs()))
}

#[test]
fn biped11_mass_matrix_spd_on_10000_configurations() {
    let model = biped11();
    assert_eq!(model.nv(), 11);
    let mut data = Data::new(&model);
    let mut l = DMatrix::zeros(11, 11);
    let mut rng = SplitMix64::new(100);
    for _ in 0..10_000 {
        let q = random_configuration(&model, &mut rng);
        let d = crba(&model, &mut data, &q).unwrap();
        assert_eq!(d, &d.transpose(), "D(q) symmetric");
        cholesky_in_place(d, &mut l).expect("D(q) positive definite");
    }
}

#[test]
fn biped11_algorithms_agree() {
    let model = biped11();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(101);
    for _ in 0..200 {
        let q = random_configuration(&model, &mut rng);
        let v = random_vector(11, 3.0, &mut rng);
        let a = random_vector(11, 5.0, &mut rng);
        let reference = mass_matrix_reference(&model, &mut data, &q).unwrap();
        let d = crba(&model, &mut data, &q).unwrap().clone();
        assert_close!(d, reference, tol::MACHINE.scaled(max_abs(&reference)));
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let g = gravity_torques(&model, &mut data, &q).unwrap().clone();
        let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap().clone();
        let cc = coriolis_matrix_from_christoffel(&model, &mut data, &q, &v)
            .unwrap()
            .clone();
        let (vv, av) = (
            DVector::from_column_slice(&v),
            DVector::from_column_slice(&a),
        );
        let scale = tau.amax().max(1.0);
        assert_close!(tau, &d * &av + &c * &vv + &g, tol::ALGORITHM.scaled(scale));
        assert_close!(tau, &d * &av + &cc * &vv + &g, tol::ALGORITHM.scaled(scale));
        let t: Vec<f64> = tau.iter().copied().collect();
        let ddq = aba(&model, &mut data, &q, &v, &t).unwrap().clone();
        assert!((&ddq - &av).amax() <= 1e-10 * av.amax());
        let ddq2 = forward_dynamics_cholesky(&model, &mut data, &q, &v, &t)
            .unwrap()
            .clone();
        assert!((&ddq2 - &ddq).amax() <= 1e-10 * av.amax());
        let ddot = mass_matrix_time_derivative(&model, &mut data, &q, &v)
            .unwrap()
            .clone();
        for cm in [&c, &cc] {
            let n = &ddot - cm * 2.0;
            let zero = DMatrix::zeros(11, 11);
            assert_close!(
                &n + n.transpose(),
                zero,
                tol::ALGORITHM.scaled(max_abs(&ddot))
            );
        }
    }
}

#[test]
fn biped11_christoffel_matches_finite_differences() {
    let model = biped11();
    let n = 11;
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(102);
    for _ in 0..5 {
        let q = random_configuration(&model, &mut rng);
        let chr = christoffel_symbols(&model, &mut data, &q).unwrap().to_vec();
        let dd = data.dmass_dq.clone();
        let h = 1e-5;
        let mut fd = Vec::new();
        for k in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += h;
            qm[k] -= h;
            let dp = crba(&model, &mut data, &qp).unwrap().clone();
            let dm = crba(&model, &mut data, &qm).unwrap().clone();
            fd.push((dp - dm) / (2.0 * h));
        }
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    assert_close!(dd[(k * n + i) * n + j], fd[k][(i, j)], tol::FD.scaled(1.0));
                    let c = 0.5 * (fd[i][(k, j)] + fd[j][(k, i)] - fd[k][(i, j)]);
                    assert_close!(chr[(i * n + j) * n + k], c, tol::FD.scaled(1.0));
                }
            }
        }
    }
}

/// Classical RK4 on (q, q̇) with ABA accelerations and τ = 0.
fn rk4_step(model: &Model, data: &mut Data, q: &mut [f64], v: &mut [f64], dt: f64) {
    let n = q.len();
    let tau = [0.0; 11];
    let acc = |data: &mut Data, q: &[f64], v: &[f64]| -> Vec<f64> {
        aba(model, data, q, v, &tau)
            .unwrap()
            .iter()
            .copied()
            .collect()
    };
    let k1v = acc(data, q, v);
    let k1q = v.to_vec();
    let q2: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * k1q[i]).collect();
    let v2: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * dt * k1v[i]).collect();
    let k2v = acc(data, &q2, &v2);
    let q3: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * v2[i]).collect();
    let v3: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * dt * k2v[i]).collect();
    let k3v = acc(data, &q3, &v3);
    let q4: Vec<f64> = (0..n).map(|i| q[i] + dt * v3[i]).collect();
    let v4: Vec<f64> = (0..n).map(|i| v[i] + dt * k3v[i]).collect();
    let k4v = acc(data, &q4, &v4);
    for i in 0..n {
        q[i] += dt / 6.0 * (k1q[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
        v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
    }
}

#[test]
fn biped11_passive_motion_conserves_energy_for_5_seconds() {
    let model = biped11();
    let mut data = Data::new(&model);
    let mut rng = SplitMix64::new(103);
    let mut q = random_configuration(&model, &mut rng);
    let mut v = random_vector(11, 1.0, &mut rng);
    let e0 = mechanical_energy(&model, &mut data, &q, &v).unwrap();
    // RK4 with dt = 0.5 ms: the drift measured is ~6e-10 of the energy exchanged (16 J here), so the
    // 1e-8 bound has a margin of more than 10 while the test stays quick in debug builds.
    let dt: f64 = 5e-4;
    let steps = (5.0 / dt).round() as usize;
    let mut worst: f64 = 0.0;
    let mut k_max = data.kinetic_energy;
    for s in 0..steps {
        rk4_step(&model, &mut data, &mut q, &mut v, dt);
        if s % 100 == 0 || s == steps - 1 {
            let e = mechanical_energy(&model, &mut data, &q, &v).unwrap();
            worst = worst.max((e - e0).abs());
            k_max = k_max.max(data.kinetic_energy);
        }
    }
    // Relative to the energy exchanged during the motion (the largest kinetic energy reached), which does not
    // depend on where the potential energy is zero.
    let scale = k_max;
    assert!(scale > 1.0, "the biped moves: K_max = {scale} J");
    eprintln!("energy drift {:e} of K_max = {scale:e} J", worst / scale);
    assert!(
        worst / scale <= 1e-8,
        "energy drift {worst:e} J of {scale:e} J"
    );
}
