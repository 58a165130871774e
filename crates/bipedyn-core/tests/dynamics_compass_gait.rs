//! The compass-gait biped as a 2-link planar D-H chain with the stance foot at the base reproduces the
//! published closed-form equations of single support.
//!
//! Source: A. Goswami, B. Thuilot, B. Espiau, "Compass-like biped robot — Part I: Stability and bifurcation
//! of passive gaits", INRIA research report RR-2996, 1996, and "A study of the passive gait of a compass-like
//! biped robot: symmetry and chaos", Int. J. Robotics Research 17(12), 1998. With θ = (θ_ns, θ_s) the swing
//! and stance leg angles from the vertical, leg length l = a + b, leg point masses m at distance a from the
//! foot (b from the hip) and hip mass m_H, single support reads M(θ) θ̈ + N(θ, θ̇) θ̇ + g(θ) = 0 with
//!
//! ```text
//! M = [ m b²                 −m l b cos(θs − θns) ]     N = [ 0                          m l b sin(θs − θns) θ̇s ]
//!     [ −m l b cos(θs − θns)  (m_H + m) l² + m a² ]         [ −m l b sin(θs − θns) θ̇ns   0                     ]
//! g = [ m b g sin θns ;  −(m_H l + m a + m l) g sin θs ]
//! ```
//!
//! (the same matrices appear in Drake's `CompassGaitStancePlant` and Tedrake's "Underactuated Robotics"
//! notes). Both angles are those of the foot→hip direction of each leg from the upward vertical, positive
//! the same way. N is exactly the Christoffel-symbol matrix of eq. 23/25.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::{DMatrix, Vector3};
use bipedyn_core::model::dh::{DhConvention, DhRow};
use bipedyn_core::testing::SplitMix64;
use bipedyn_core::*;
use std::f64::consts::PI;

struct Params {
    m: f64,
    mh: f64,
    a: f64,
    b: f64,
    g: f64,
}

/// Stance foot at the base (D-H frame 0: x horizontal forward, y up, z out of the plane), joint 1 at the
/// foot, joint 2 at the hip; link 1 (stance leg) carries m at a from the foot and m_H at the hip, link 2
/// (swing leg) m at b from the hip. Standard D-H rows (θ, d = 0, a = l, α = 0). Gravity −y.
fn compass_model(p: &Params) -> Model {
    let l = p.a + p.b;
    let stance = Inertia::point_mass(p.m, Vector3::new(-p.b, 0.0, 0.0))
        .combined(&Inertia::point_mass(p.mh, Vector3::zeros()));
    let swing = Inertia::point_mass(p.m, Vector3::new(-p.a, 0.0, 0.0));
    let rows = [
        DhRow::revolute("stance", 0.0, l, 0.0, 0.0).with_link("stance_leg", stance),
        DhRow::revolute("swing", 0.0, l, 0.0, 0.0).with_link("swing_leg", swing),
    ];
    let mut b = ModelBuilder::new("compass", "ground", Inertia::zero());
    b.gravity = Vector3::new(0.0, -p.g, 0.0);
    b.add_dh_chain(DhConvention::Standard, 0, SE3::identity(), &rows)
        .unwrap();
    b.build().unwrap()
}

/// θ = (θns, θs) → D-H q: q1 = π/2 − θs, q2 = θs − θns − π; so q̇ = A θ̇ with A = [[0, −1], [−1, 1]].
fn to_dh(th: [f64; 2]) -> [f64; 2] {
    [PI / 2.0 - th[1], th[1] - th[0] - PI]
}
fn a_matrix() -> DMatrix {
    DMatrix::from_row_slice(2, 2, &[0.0, -1.0, -1.0, 1.0])
}

#[test]
fn compass_gait_dh_chain_reproduces_goswami_m_n_g() {
    let mut rng = SplitMix64::new(5);
    for _ in 0..20 {
        let p = Params {
            m: rng.uniform(1.0, 10.0),
            mh: rng.uniform(1.0, 20.0),
            a: rng.uniform(0.2, 0.8),
            b: rng.uniform(0.2, 0.8),
            g: 9.81,
        };
        let l = p.a + p.b;
        let model = compass_model(&p);
        let mut data = Data::new(&model);
        let th = [rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8)];
        let thd = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let q = to_dh(th);
        let am = a_matrix();
        let qd = &am * DMatrix::from_row_slice(2, 1, &thd);
        let qd = [qd[0], qd[1]];
        // Closed form.
        let (ns, s) = (th[0], th[1]);
        let c = (s - ns).cos();
        let sn = (s - ns).sin();
        let m_ref = DMatrix::from_row_slice(
            2,
            2,
            &[
                p.m * p.b * p.b,
                -p.m * l * p.b * c,
                -p.m * l * p.b * c,
                (p.mh + p.m) * l * l + p.m * p.a * p.a,
            ],
        );
        let n_ref = DMatrix::from_row_slice(
            2,
            2,
            &[
                0.0,
                p.m * l * p.b * sn * thd[1],
                -p.m * l * p.b * sn * thd[0],
                0.0,
            ],
        );
        let g_ref = [
            p.m * p.b * p.g * ns.sin(),
            -(p.mh * l + p.m * p.a + p.m * l) * p.g * s.sin(),
        ];
        // bipedyn in D-H coordinates, mapped to θ: M_θ = Aᵀ D A, N_θ = Aᵀ C A, g_θ = Aᵀ g.
        let d = crba(&model, &mut data, &q).unwrap().clone();
        let cm = coriolis_matrix_from_christoffel(&model, &mut data, &q, &qd)
            .unwrap()
            .clone();
        let cf = coriolis_matrix(&model, &mut data, &q, &qd).unwrap().clone();
        let g = gravity_torques(&model, &mut data, &q).unwrap().clone();
        let m_th = am.transpose() * &d * &am;
        let n_th = am.transpose() * &cm * &am;
        let g_th = am.transpose() * &g;
        let tol = 1e-12 * (p.mh + 2.0 * p.m) * l * l * 10.0;
        assert!((&m_th - &m_ref).amax() <= tol, "M {m_th} vs {m_ref}");
        assert!((&n_th - &n_ref).amax() <= tol, "N {n_th} vs {n_ref}");
        assert!((g_th[0] - g_ref[0]).abs() <= tol && (g_th[1] - g_ref[1]).abs() <= tol);
        // The fast Coriolis matrix gives the same C θ̇ (it may differ as a matrix).
        let thv = DMatrix::from_row_slice(2, 1, &thd);
        let n_fast = am.transpose() * &cf * &am;
        assert!((&n_fast * &thv - &n_ref * &thv).amax() <= tol);
        // In the D-H (relative) coordinates the chain of point masses has a Coriolis term at the stance
        // joint, −2 m l b sin(q2) q̇1 q̇2 (the Christoffel terms C_121 + C_211; the swing mass sits b from the
        // hip, so l_c2 = b), that eq. 26 drops although no body has any rotational inertia, let alone products
        // of inertia.
        let zero = [0.0, 0.0];
        let t26 = simplified_torques_eq26(&model, &mut data, &q, &qd, &zero)
            .unwrap()
            .clone();
        let exact = rnea(&model, &mut data, &q, &qd, &zero).unwrap().clone();
        let coriolis_1 = -2.0 * p.m * l * p.b * q[1].sin() * qd[0] * qd[1];
        assert!(
            ((exact[0] - t26[0]) - coriolis_1).abs() <= tol * 10.0,
            "{} vs {coriolis_1}",
            exact[0] - t26[0]
        );
        assert!((exact[1] - t26[1]).abs() <= tol * 10.0);
    }
}
