//! Dynamics algorithms checked against each other and against finite differences (issue 3, "Tests").
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::algorithm::cholesky::cholesky_in_place;
use bipedyn_core::math::{DMatrix, DVector};
use bipedyn_core::testing::{
    humanoid_tree, random_configuration, random_tree, random_vector, tol, RandomTreeOptions,
    SplitMix64,
};
use bipedyn_core::*;

fn models() -> Vec<Model> {
    vec![
        random_tree(1, &RandomTreeOptions::default()),
        random_tree(
            2,
            &RandomTreeOptions {
                joints: 8,
                chain: true,
                ..Default::default()
            },
        ),
        random_tree(
            3,
            &RandomTreeOptions {
                joints: 12,
                free_flyer: true,
                ..Default::default()
            },
        ),
        humanoid_tree(4),
    ]
}

fn max_abs(m: &DMatrix) -> f64 {
    m.iter().fold(0.0f64, |a, &b| a.max(b.abs()))
}

#[test]
fn crba_equals_eq14_reference() {
    let mut rng = SplitMix64::new(10);
    for model in models() {
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng);
            let reference = mass_matrix_reference(&model, &mut data, &q).unwrap();
            let d = crba(&model, &mut data, &q).unwrap().clone();
            assert_close!(
                d,
                reference,
                tol::MACHINE.scaled(max_abs(&reference)),
                "{}",
                model.name()
            );
        }
    }
}

#[test]
fn mass_matrix_symmetric_positive_definite_random_20_joint_tree() {
    let model = random_tree(
        20,
        &RandomTreeOptions {
            joints: 20,
            ..Default::default()
        },
    );
    let mut data = Data::new(&model);
    let mut l = DMatrix::zeros(model.nv(), model.nv());
    let mut rng = SplitMix64::new(11);
    for _ in 0..10_000 {
        let q = random_configuration(&model, &mut rng);
        let d = crba(&model, &mut data, &q).unwrap();
        assert_eq!(d, &d.transpose());
        cholesky_in_place(d, &mut l).expect("D(q) positive definite");
    }
}

#[test]
fn rnea_equals_d_qdd_plus_c_qd_plus_g() {
    let mut rng = SplitMix64::new(12);
    for model in models() {
        let nv = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng);
            let v = random_vector(nv, 2.0, &mut rng);
            let a = random_vector(nv, 3.0, &mut rng);
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let d = crba(&model, &mut data, &q).unwrap().clone();
            let g = gravity_torques(&model, &mut data, &q).unwrap().clone();
            let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap().clone();
            let (vv, av) = (
                DVector::from_column_slice(&v),
                DVector::from_column_slice(&a),
            );
            let lagrange = &d * &av + &c * &vv + &g;
            let scaled = tol::ALGORITHM.scaled(tau.amax());
            assert_close!(tau, lagrange, scaled, "{}", model.name());
            // Nonlinear effects and gravity shortcuts.
            let nle = nonlinear_effects(&model, &mut data, &q, &v)
                .unwrap()
                .clone();
            assert_close!(nle, &c * &vv + &g, scaled);
            let zero = vec![0.0; nv];
            let g2 = rnea(&model, &mut data, &q, &zero, &zero).unwrap().clone();
            assert_close!(g2, g, tol::ALGORITHM.scaled(g.amax()));
            if !model.has_free_flyer() {
                let cc = coriolis_matrix_from_christoffel(&model, &mut data, &q, &v)
                    .unwrap()
                    .clone();
                assert_close!(&cc * &vv, &c * &vv, scaled, "{}", model.name());
            }
        }
    }
}

#[test]
fn aba_inverts_rnea_and_equals_cholesky() {
    let mut rng = SplitMix64::new(13);
    for model in models() {
        let nv = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng);
            let v = random_vector(nv, 2.0, &mut rng);
            let a = random_vector(nv, 3.0, &mut rng);
            let tau: Vec<f64> = rnea(&model, &mut data, &q, &v, &a)
                .unwrap()
                .iter()
                .copied()
                .collect();
            let ddq = aba(&model, &mut data, &q, &v, &tau).unwrap().clone();
            let av = DVector::from_column_slice(&a);
            let scaled = tol::ALGORITHM.scaled(av.amax());
            assert_close!(ddq, av, scaled, "{}", model.name());
            let ddq2 = forward_dynamics_cholesky(&model, &mut data, &q, &v, &tau)
                .unwrap()
                .clone();
            assert_close!(ddq2, ddq, scaled);
        }
    }
}

/// Central differences of D along coordinate k (fixed-base models only: q = coordinates).
fn fd_dmass(model: &Model, data: &mut Data, q: &[f64], k: usize, h: f64) -> DMatrix {
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    qp[k] += h;
    qm[k] -= h;
    let dp = crba(model, data, &qp).unwrap().clone();
    let dm = crba(model, data, &qm).unwrap().clone();
    (dp - dm) / (2.0 * h)
}

#[test]
fn analytic_dmass_and_christoffel_match_finite_differences() {
    let mut rng = SplitMix64::new(14);
    for model in models().into_iter().filter(|m| !m.has_free_flyer()) {
        let nv = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..5 {
            let q = random_configuration(&model, &mut rng);
            let dd = mass_matrix_derivatives(&model, &mut data, &q)
                .unwrap()
                .to_vec();
            let chr = christoffel_symbols(&model, &mut data, &q).unwrap().to_vec();
            let mut fd = Vec::with_capacity(nv);
            for k in 0..nv {
                let f = fd_dmass(&model, &mut data, &q, k, 1e-5);
                for i in 0..nv {
                    for j in 0..nv {
                        let a = dd[(k * nv + i) * nv + j];
                        assert_close!(
                            a,
                            f[(i, j)],
                            tol::FD.scaled(1.0),
                            "{} dD[{k}][{i}][{j}]",
                            model.name()
                        );
                    }
                }
                fd.push(f);
            }
            for i in 0..nv {
                for j in 0..nv {
                    for k in 0..nv {
                        let c = 0.5 * (fd[i][(k, j)] + fd[j][(k, i)] - fd[k][(i, j)]);
                        let a = chr[(i * nv + j) * nv + k];
                        assert_close!(a, c, tol::FD.scaled(1.0), "C_{i}{j}{k}");
                    }
                }
            }
        }
    }
}

#[test]
fn ddot_minus_two_c_is_skew() {
    let mut rng = SplitMix64::new(15);
    for model in models() {
        let nv = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng);
            let v = random_vector(nv, 2.0, &mut rng);
            let ddot = mass_matrix_time_derivative(&model, &mut data, &q, &v)
                .unwrap()
                .clone();
            let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap().clone();
            let n = &ddot - &c * 2.0;
            let zero = DMatrix::zeros(nv, nv);
            let scaled = tol::ALGORITHM.scaled(max_abs(&ddot));
            assert_close!(&n + n.transpose(), zero, scaled, "{}", model.name());
            if !model.has_free_flyer() {
                let cc = coriolis_matrix_from_christoffel(&model, &mut data, &q, &v)
                    .unwrap()
                    .clone();
                let n = &ddot - &cc * 2.0;
                assert_close!(&n + n.transpose(), zero, scaled);
                // Ḋ against finite differences of D along v.
                let h = 1e-6;
                let qp: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + h * b).collect();
                let qm: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a - h * b).collect();
                let dp = crba(&model, &mut data, &qp).unwrap().clone();
                let dm = crba(&model, &mut data, &qm).unwrap().clone();
                let fd = (dp - dm) / (2.0 * h);
                assert_close!(fd, ddot, tol::FD.scaled(max_abs(&ddot)));
            }
        }
    }
}

#[test]
fn energies_match_mass_matrix_and_gravity() {
    let mut rng = SplitMix64::new(16);
    for model in models() {
        let nv = model.nv();
        let mut data = Data::new(&model);
        for _ in 0..10 {
            let q = random_configuration(&model, &mut rng);
            let v = random_vector(nv, 2.0, &mut rng);
            let k = kinetic_energy(&model, &mut data, &q, &v).unwrap();
            let d = crba(&model, &mut data, &q).unwrap().clone();
            let vv = DVector::from_column_slice(&v);
            let k2 = 0.5 * vv.dot(&(&d * &vv));
            assert_close!(k, k2, tol::MACHINE);
            if !model.has_free_flyer() {
                let g = gravity_torques(&model, &mut data, &q).unwrap().clone();
                for i in 0..nv {
                    let h = 1e-6;
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[i] += h;
                    qm[i] -= h;
                    let pp = potential_energy(&model, &mut data, &qp).unwrap();
                    let pm = potential_energy(&model, &mut data, &qm).unwrap();
                    let fd = (pp - pm) / (2.0 * h);
                    assert_close!(fd, g[i], tol::FD.scaled(g.amax()), "g[{i}]");
                }
            }
        }
    }
}
