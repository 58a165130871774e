//! Walking models: published gaits, conservation laws, cross-model agreement, Jacobians, falls, validation.

use bipedyn_sim::control::HipPd;
use bipedyn_sim::hybrid::{EventAction, HybridSystem, Output, Transition};
use bipedyn_sim::math::SVec;
use bipedyn_sim::stride::*;
use bipedyn_sim::walkers::*;

/// Garcia et al. (1998), γ = 0.009, to 14 digits as in Garcia's program that produced the paper.
const GARCIA_LONG: (f64, f64) = (0.20031090049483, -0.19983247291764);
const GARCIA_SHORT: (f64, f64) = (0.19393736960624, -0.20386692731962);

fn on_section(th: f64, thd: f64) -> SVec<4> {
    SVec::<4>::new(th, thd, 2.0 * th, thd * (1.0 - (2.0 * th).cos()))
}

fn simplest() -> SimplestWalker {
    SimplestWalker::new(SimplestParams::default()).unwrap()
}

#[test]
fn simplest_long_period_gait_matches_garcia_1998() {
    let w = simplest();
    // from the scaling-law guess, not from the published value
    let g = fixed_point(
        &w,
        &w.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert!(
        (g.x[0] - GARCIA_LONG.0).abs() < 2e-10,
        "theta* = {}",
        g.x[0]
    );
    assert!(
        (g.x[1] - GARCIA_LONG.1).abs() < 2e-10,
        "theta_dot* = {}",
        g.x[1]
    );
    assert_eq!(g.stability, Stability::Stable);
    // Published eigenvalues -0.19 ± 0.56i (Garcia's program prints -0.19120868949940 ± 0.55633363687106i; our
    // variational, finite-difference and independent scipy computations all give -0.190100 ± 0.557599i, so we
    // check the published values to the two decimals on which all agree).
    let l = g.eigenvalues[0];
    assert!(
        (l.re + 0.19).abs() < 5e-3 && (l.im.abs() - 0.56).abs() < 5e-3,
        "{l}"
    );
    assert!(
        (l.re + 0.1900998).abs() < 1e-6 && (l.im.abs() - 0.5575988).abs() < 1e-6,
        "{l}"
    );
    assert!(g.eigenvalues[2].norm() < 1e-8 && g.eigenvalues[3].norm() < 1e-8);
    // step time (cross-checked against scipy's DOP853 in benches/scipy_stride.py: 3.882463755447)
    assert!(
        (g.period_time - 3.882463755).abs() < 1e-8,
        "{}",
        g.period_time
    );
    assert!((g.period_length - 2.0 * GARCIA_LONG.0.sin()).abs() < 1e-9);
}

#[test]
fn simplest_short_period_gait_matches_garcia_1998() {
    let w = simplest();
    let guess = on_section(0.194, -0.204);
    let g = fixed_point(
        &w,
        &guess,
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert!(
        (g.x[0] - GARCIA_SHORT.0).abs() < 5e-10,
        "theta* = {}",
        g.x[0]
    );
    assert!(
        (g.x[1] - GARCIA_SHORT.1).abs() < 5e-10,
        "theta_dot* = {}",
        g.x[1]
    );
    assert_eq!(g.stability, Stability::Unstable);
    // published: 4.000, 0.459
    assert!(
        (g.eigenvalues[0].re - 4.000).abs() < 5e-3 && g.eigenvalues[0].im == 0.0,
        "{:?}",
        g.eigenvalues
    );
    assert!(
        (g.eigenvalues[1].re - 0.459).abs() < 1e-3,
        "{:?}",
        g.eigenvalues
    );
}

#[test]
fn stride_map_returns_its_fixed_point_to_1e10() {
    let opts = StrideOptions::default();
    let w = simplest();
    let g = fixed_point(&w, &w.guess(), &FixedPointOptions::default(), &opts).unwrap();
    let s = stride(&w, &g.x, &opts).unwrap().into_step("test").unwrap();
    assert!((s.x - g.x).amax() < 1e-10, "{}", (s.x - g.x).amax());
    let b = PassiveBiped::passive(BipedParams::default()).unwrap();
    let gb = fixed_point(&b, &b.guess(), &FixedPointOptions::default(), &opts).unwrap();
    let sb = stride(&b, &gb.x, &opts).unwrap().into_step("test").unwrap();
    assert!((sb.x - gb.x).amax() < 1e-10, "{}", (sb.x - gb.x).amax());
    // two strides of a period-one gait: the period-2 map also returns it
    let m = stride_n(&w, &g.x, 2, &opts).unwrap();
    assert_eq!(m.steps, 2);
    assert!((m.last.step().unwrap().x - g.x).amax() < 1e-10);
}

fn check_jacobians<W: Walker<N>, const N: usize>(w: &W, x: &SVec<N>, what: &str) {
    let opts = StrideOptions::with_tol(1e-12);
    let jf = stride_jacobian(
        w,
        x,
        1,
        JacobianMethod::CentralDifference { h: 1e-5 },
        &opts,
    )
    .unwrap();
    let jv = stride_jacobian(w, x, 1, JacobianMethod::Variational, &opts).unwrap();
    let scale = jf.amax().max(1.0);
    assert!(
        (jf - jv).amax() / scale < 1e-6,
        "{what}: FD\n{jf}\nvariational\n{jv}"
    );
}

#[test]
fn finite_difference_and_variational_jacobians_agree() {
    let w = simplest();
    check_jacobians(&w, &on_section(GARCIA_LONG.0, GARCIA_LONG.1), "simplest");
    let b = PassiveBiped::passive(BipedParams::default()).unwrap();
    check_jacobians(
        &b,
        &SVec::<4>::new(0.2, -0.2, 0.4, -0.016),
        "biped, paper slope",
    );
    // round feet, offsets, inertia: every term of the generated code
    let (b2, x2) = general_gait();
    check_jacobians(&b2, &x2, "biped, general");
    // powered: the PD torque and the HipSwing→HipFree switch (saltation inside the stride)
    let pw = PoweredBiped::paper_flat_ground().unwrap();
    let gp = fixed_point(
        &pw,
        &pw.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    check_jacobians(&pw, &gp.x, "powered biped");
    let r = RimlessWheel::new(RimlessParams::default()).unwrap();
    check_jacobians(&r, &r.fixed_point_closed_form().unwrap().0, "rimless wheel");
}

/// A gait of a biped using every parameter, reached by homotopy from the paper's slope case.
fn general_gait() -> (PassiveBiped, SVec<4>) {
    let a = BipedParams::default();
    let z = BipedParams {
        M: 200.0,
        m: 1.0,
        I: 0.02,
        l: 1.0,
        c: 0.8,
        w: 0.005,
        r: 0.1,
        d: 0.05,
        gamma: 0.012,
        ..BipedParams::default()
    };
    let opts = StrideOptions::default();
    let b0 = PassiveBiped::passive(a).unwrap();
    let mut x = fixed_point(&b0, &b0.guess(), &FixedPointOptions::default(), &opts)
        .unwrap()
        .x;
    let mix = |u: f64, v: f64, s: f64| u + (v - u) * s;
    let mut b = b0;
    for k in 1..=10 {
        let s = k as f64 / 10.0;
        let p = BipedParams {
            M: mix(a.M, z.M, s),
            I: mix(a.I, z.I, s),
            c: mix(a.c, z.c, s),
            w: mix(a.w, z.w, s),
            r: mix(a.r, z.r, s),
            d: mix(a.d, z.d, s),
            gamma: mix(a.gamma, z.gamma, s),
            ..a
        };
        b = PassiveBiped::passive(p).unwrap();
        x = fixed_point(&b, &x, &FixedPointOptions::default(), &opts)
            .unwrap()
            .x;
    }
    (b, x)
}

fn energy_drift<W: Walker<4>>(w: &W, x0: &SVec<4>) -> f64 {
    let opts = StrideOptions::with_tol(1e-13);
    let walk = walk(w, x0, 1, Output::Steps, &opts).unwrap();
    let e0 = w.energy(x0).unwrap();
    let tr = &walk.trajectory;
    let t_strike = tr
        .events
        .iter()
        .find(|e| e.action == EventAction::Jumped)
        .map(|e| e.t)
        .unwrap_or(f64::INFINITY);
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for (t, x) in tr.t.iter().zip(&tr.x) {
        if *t < t_strike {
            worst = worst.max(((w.energy(x).unwrap() - e0) / e0).abs());
            n += 1;
        }
    }
    assert!(n > 5, "too few samples ({n})");
    worst
}

#[test]
fn energy_is_conserved_along_a_passive_swing() {
    let b = PassiveBiped::passive(BipedParams::default()).unwrap();
    let d = energy_drift(&b, &SVec::<4>::new(0.2, -0.2, 0.4, -0.016));
    assert!(d < 1e-10, "paper slope: {d:e}");
    let (b2, x2) = general_gait();
    let d2 = energy_drift(&b2, &x2);
    assert!(d2 < 1e-10, "general biped: {d2:e}");
    let c = CompassGait::new(CompassParams::default()).unwrap();
    let d3 = energy_drift(&c, &SVec::<4>::new(0.2, -1.0, 0.4, -0.5));
    assert!(d3 < 1e-10, "compass: {d3:e}");
    let s = simplest();
    let d4 = energy_drift(&s, &on_section(GARCIA_LONG.0, GARCIA_LONG.1));
    assert!(d4 < 1e-10, "simplest (hip energy): {d4:e}");
}

/// Independent kinematics of the general biped (written from the geometry, not from the generated code):
/// returns (positions, velocities, angular velocities) of [hip, stance CoM, swing CoM] for stance foot centre
/// at (bx - r q1, r).
#[allow(clippy::type_complexity)]
fn kin(
    p: &BipedParams,
    q1: f64,
    qp: f64,
    u1: f64,
    up: f64,
    bx: f64,
) -> ([[f64; 2]; 3], [[f64; 2]; 3], [f64; 2]) {
    let ld = p.l + p.d;
    let up_dir = |a: f64| [-a.sin(), a.cos()];
    let d_up = |a: f64, da: f64| [-a.cos() * da, -a.sin() * da];
    let fw = |a: f64| [a.cos(), a.sin()];
    let d_fw = |a: f64, da: f64| [-a.sin() * da, a.cos() * da];
    let c1 = [bx - p.r * q1, p.r];
    let vc1 = [-p.r * u1, 0.0];
    let e1 = up_dir(q1);
    let de1 = d_up(q1, u1);
    let h = [c1[0] + ld * e1[0], c1[1] + ld * e1[1]];
    let vh = [vc1[0] + ld * de1[0], vc1[1] + ld * de1[1]];
    let f1 = fw(q1);
    let df1 = d_fw(q1, u1);
    let g1 = [
        h[0] - p.c * e1[0] + p.w * f1[0],
        h[1] - p.c * e1[1] + p.w * f1[1],
    ];
    let vg1 = [
        vh[0] - p.c * de1[0] + p.w * df1[0],
        vh[1] - p.c * de1[1] + p.w * df1[1],
    ];
    let e2 = up_dir(qp);
    let de2 = d_up(qp, up);
    let f2 = fw(qp);
    let df2 = d_fw(qp, up);
    let g2 = [
        h[0] - p.c * e2[0] + p.w * f2[0],
        h[1] - p.c * e2[1] + p.w * f2[1],
    ];
    let vg2 = [
        vh[0] - p.c * de2[0] + p.w * df2[0],
        vh[1] - p.c * de2[1] + p.w * df2[1],
    ];
    ([h, g1, g2], [vh, vg1, vg2], [u1, up])
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[test]
fn angular_momentum_is_conserved_across_heel_strike() {
    let p = BipedParams {
        M: 1.3,
        m: 0.5,
        I: 0.02,
        l: 1.0,
        c: 0.45,
        w: 0.04,
        r: 0.2,
        d: 0.07,
        gamma: 0.02,
        ..BipedParams::default()
    };
    let b = PassiveBiped::passive(p).unwrap();
    let ld = p.l + p.d;
    for (q1, u1, u3) in [(-0.2, -0.25, 0.1), (-0.3, -0.4, -0.3), (-0.15, -0.1, 0.5)] {
        let xm = SVec::<4>::new(q1, u1, 2.0 * q1, u3); // swing foot on the ground: q3 = 2 q1
        assert!(b.foot_height(&xm).abs() < 1e-14);
        let (xp, _) = b.heel_strike(&xm);
        let (qp, up) = (xm[0] - xm[2], xm[1] - xm[3]);
        // pre-impact: stance foot centre at (-r q1, r); new contact point below the swing foot centre
        let (pos, vel, om) = kin(&p, xm[0], qp, xm[1], up, 0.0);
        let hip = pos[0];
        let contact = [hip[0] + ld * qp.sin(), 0.0];
        let masses = [p.M, p.m, p.m];
        let rel = |a: [f64; 2], o: [f64; 2]| [a[0] - o[0], a[1] - o[1]];
        let l_pre: f64 = (0..3)
            .map(|i| {
                cross(
                    rel(pos[i], contact),
                    [masses[i] * vel[i][0], masses[i] * vel[i][1]],
                )
            })
            .sum::<f64>()
            + p.I * (om[0] + om[1]);
        let trail_pre = cross(rel(pos[1], hip), [p.m * vel[1][0], p.m * vel[1][1]]) + p.I * om[0];
        // post-impact: new stance angle ψ⁻, new swing angle q1⁻; place the new stance foot centre at the old
        // swing foot centre
        let (qp2, up2) = (xp[0] - xp[2], xp[1] - xp[3]);
        let bx = (contact[0]) + p.r * xp[0];
        let (pos2, vel2, om2) = kin(&p, xp[0], qp2, xp[1], up2, bx);
        for i in 0..2 {
            assert!(
                (pos2[0][i] - hip[i]).abs() < 1e-12,
                "hip must not move at impact"
            );
        }
        let l_post: f64 = (0..3)
            .map(|i| {
                cross(
                    rel(pos2[i], contact),
                    [masses[i] * vel2[i][0], masses[i] * vel2[i][1]],
                )
            })
            .sum::<f64>()
            + p.I * (om2[0] + om2[1]);
        let trail_post =
            cross(rel(pos2[2], pos2[0]), [p.m * vel2[2][0], p.m * vel2[2][1]]) + p.I * om2[1];
        assert!(
            (l_pre - l_post).abs() < 1e-12 * l_pre.abs().max(1.0),
            "about the contact: {l_pre} vs {l_post}"
        );
        assert!(
            (trail_pre - trail_post).abs() < 1e-12 * trail_pre.abs().max(1.0),
            "trailing leg about the hip: {trail_pre} vs {trail_post}"
        );
        // and the crate's own momentum functions agree with the independent ones
        assert!(
            (b.angular_momentum_about_swing_contact(&xm) - l_pre).abs()
                < 1e-12 * l_pre.abs().max(1.0)
        );
        assert!(
            (b.angular_momentum_after(&xm, &xp) - l_post).abs() < 1e-12 * l_post.abs().max(1.0)
        );
    }
}

#[test]
fn general_biped_approaches_the_simplest_walker_as_hip_mass_dominates() {
    let opts = StrideOptions::default();
    let mut errs = Vec::new();
    for ratio in [1e2, 1e3, 1e4, 1e5] {
        let p = BipedParams {
            M: ratio,
            m: 1.0,
            ..BipedParams::default()
        };
        let b = PassiveBiped::passive(p).unwrap();
        let g = fixed_point(&b, &b.guess(), &FixedPointOptions::default(), &opts).unwrap();
        let e = (g.x[0] - GARCIA_LONG.0)
            .abs()
            .max((g.x[1] - GARCIA_LONG.1).abs());
        errs.push(e);
    }
    // the deviation is O(m/M)
    for k in 1..errs.len() {
        assert!(errs[k] < errs[k - 1] / 5.0, "{errs:?}");
    }
    assert!(errs[3] < 1e-5, "{errs:?}");
}

#[test]
fn compass_gait_matches_the_general_biped() {
    let cp = CompassParams::default();
    let c = CompassGait::new(cp).unwrap();
    let bp = BipedParams {
        M: cp.m_h,
        m: cp.m,
        I: 0.0,
        l: cp.a + cp.b,
        c: cp.b,
        w: 0.0,
        r: 0.0,
        d: 0.0,
        g: cp.g,
        gamma: cp.gamma,
        scuff_angle: cp.scuff_angle,
    };
    let b = PassiveBiped::passive(bp).unwrap();
    let opts = StrideOptions::with_tol(1e-12);
    let x0 = SVec::<4>::new(0.25, -1.1, 0.5, -0.3);
    let sc = stride(&c, &x0, &opts)
        .unwrap()
        .into_step("compass")
        .unwrap();
    let sb = stride(&b, &x0, &opts).unwrap().into_step("biped").unwrap();
    assert!((sc.x - sb.x).amax() < 1e-9, "{} vs {}", sc.x, sb.x);
    assert!((sc.step_time - sb.step_time).abs() < 1e-9);
    assert!((sc.step_length - sb.step_length).abs() < 1e-9);
    // the compass gait walks: Goswami et al.'s nominal walker has a stable period-one gait at 3°
    let g = fixed_point(
        &c,
        &sc.x,
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert_eq!(g.stability, Stability::Stable, "{:?}", g.eigenvalues);
}

#[test]
fn rimless_wheel_matches_its_closed_form() {
    for (n, gamma) in [(10u32, 0.08), (6, 0.2), (16, 0.03)] {
        let r = RimlessWheel::new(RimlessParams {
            spokes: n,
            gamma,
            ..RimlessParams::default()
        })
        .unwrap();
        let (x_star, lambda) = r.fixed_point_closed_form().unwrap();
        let g = fixed_point(
            &r,
            &r.guess(),
            &FixedPointOptions::default(),
            &StrideOptions::with_tol(1e-12),
        )
        .unwrap();
        assert!((g.x - x_star).amax() < 1e-10, "{} vs {}", g.x, x_star);
        assert!(
            (g.eigenvalues[0].re - lambda).abs() < 1e-8,
            "{:?} vs {lambda}",
            g.eigenvalues
        );
        assert!(g.eigenvalues[1].norm() < 1e-8);
        // step time against the energy integral, by Simpson's rule (independent of the integrator)
        let a = r.params().alpha();
        let e = 0.5 * x_star[1] * x_star[1] + (a - gamma).cos();
        let f = |th: f64| 1.0 / (2.0 * (e - (th - gamma).cos())).sqrt();
        let m = 20_000;
        let hh = 2.0 * a / m as f64;
        let mut s = f(-a) + f(a);
        for k in 1..m {
            s += f(-a + k as f64 * hh) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        let t_quad = s * hh / 3.0;
        assert!(
            (g.period_time - t_quad).abs() < 1e-9,
            "{} vs {t_quad}",
            g.period_time
        );
    }
}

#[test]
fn powered_walker_default_gait_is_stable() {
    let pw = PoweredBiped::paper_flat_ground().unwrap();
    assert_eq!(pw.params().gamma, 0.0);
    let g = fixed_point(
        &pw,
        &pw.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert_eq!(g.stability, Stability::Stable, "{:?}", g.eigenvalues);
    assert!(g.period_length > 0.3 && g.period_time > 1.0, "{g:?}");
    // The defaults are the paper's law with positive gains (P = 0.1, D = 0.5, q3_ref = 0).
    assert_eq!(
        pw.controller(),
        &HipPd {
            p: 0.1,
            d: 0.5,
            q3_ref: 0.0
        }
    );
    assert!((g.x[0] - 0.165057141585).abs() < 1e-8, "{:?}", g.x);
    assert!((g.period_time - 2.5254831546).abs() < 1e-7, "{g:?}");
    // the state machine switches once per step: HipSwing → HipFree → heel strike
    let w = walk(&pw, &g.x, 3, Output::None, &StrideOptions::default()).unwrap();
    let names: Vec<&str> = w
        .trajectory
        .events
        .iter()
        .filter(|e| e.action == EventAction::Jumped)
        .map(|e| e.name)
        .collect();
    assert_eq!(names, ["controller phase switch", "heel strike"].repeat(3));
    let phases: Vec<u8> = w.trajectory.modes.iter().map(|m| m.1.phase).collect();
    assert_eq!(phases, [0, 1, 0, 1, 0, 1, 0]);
}

#[test]
fn the_paper_pd_law_is_what_the_controller_computes() {
    let c = HipPd {
        p: 2.0,
        d: 0.5,
        q3_ref: -0.3,
    };
    let bp = BipedParams::flat_ground();
    let x = SVec::<4>::new(0.1, -0.4, 0.2, -1.0);
    use bipedyn_sim::control::Controller;
    // The paper's T_h = −P (q3 − q3_ref) − D u1; the generalised force of q3 is −T_h (Cornell convention).
    let t_h = -2.0 * (0.2 + 0.3) - 0.5 * -0.4;
    assert_eq!(c.torque(0, &x, 0.0, &bp), -t_h);
    assert_eq!(c.torque(1, &x, 0.0, &bp), 0.0);
}

#[test]
fn paper_gains_with_the_paper_sign_walk() {
    // Issue 10 item 2: positive gains stabilise in the paper's convention (with the old sign these fell,
    // the swing foot below the ground at t ≈ 2.11); and the pushing controller with negative gains walks
    // too, with the gait the defaults gave before the sign change.
    let pw = PoweredBiped::new(
        BipedParams::flat_ground(),
        HipPd {
            p: 0.1,
            d: 0.5,
            q3_ref: 0.0,
        },
    )
    .unwrap();
    let g = fixed_point(
        &pw,
        &pw.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert_eq!(g.stability, Stability::Stable, "{:?}", g.eigenvalues);
    assert!((g.x[0] - 0.165057141585).abs() < 1e-8, "{:?}", g.x);
    assert!((g.period_time - 2.5254831546).abs() < 1e-7, "{g:?}");
    let w = walk(&pw, &g.x, 5, Output::None, &StrideOptions::default()).unwrap();
    assert!(w.fall.is_none() && w.steps.len() == 5, "{:?}", w.fall);
    let push = PoweredBiped::new(
        BipedParams::flat_ground(),
        HipPd {
            p: -0.2,
            d: -0.4,
            q3_ref: -0.4,
        },
    )
    .unwrap();
    let g = fixed_point(
        &push,
        &push.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert_eq!(g.stability, Stability::Stable, "{:?}", g.eigenvalues);
    assert!((g.x[0] - 0.188227006102).abs() < 1e-8, "{:?}", g.x);
    assert!((g.period_time - 2.5805000511).abs() < 1e-7, "{g:?}");
}

#[test]
fn falls_are_typed_outcomes() {
    let opts = StrideOptions::default();
    let w = simplest();
    // too slow to vault over the stance leg: falls back until the hip reaches the ground
    let out = stride(&w, &on_section(0.2, -0.05), &opts).unwrap();
    assert!(
        matches!(
            out,
            StrideOutcome::Fall(Fall {
                kind: FallKind::StanceLegHorizontal,
                ..
            })
        ),
        "{out:?}"
    );
    // no heel strike within the time bound
    let short = StrideOptions { t_max: 0.5, ..opts };
    let out = stride(&w, &on_section(0.2, -0.2), &short).unwrap();
    assert!(
        matches!(
            out,
            StrideOutcome::Fall(Fall {
                kind: FallKind::NoHeelStrike,
                ..
            })
        ),
        "{out:?}"
    );
    // the swing leg barely swings: its foot is still below the ground when the scuffing allowance ends
    let b = PassiveBiped::passive(BipedParams::default()).unwrap();
    let out = stride(&b, &SVec::<4>::new(0.2, -0.2, 0.4, 0.2), &opts).unwrap();
    assert!(
        matches!(
            out,
            StrideOutcome::Fall(Fall {
                kind: FallKind::SwingFootBelowGround,
                ..
            })
        ),
        "{out:?}"
    );
    // the rimless wheel cannot vault over its spoke and rolls back
    let r = RimlessWheel::new(RimlessParams::default()).unwrap();
    let out = stride(&r, &SVec::<2>::new(r.params().alpha(), -0.05), &opts).unwrap();
    assert!(
        matches!(
            out,
            StrideOutcome::Fall(Fall {
                kind: FallKind::RolledBack,
                ..
            })
        ),
        "{out:?}"
    );
    // a fall makes fixed points fail with a typed error, not a panic
    let e = fixed_point(
        &w,
        &on_section(0.2, -0.05),
        &FixedPointOptions::default(),
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e, bipedyn_sim::Error::Fell { .. }), "{e:?}");
}

#[test]
fn a_trailing_foot_pushed_into_the_ground_means_double_stance() {
    let b = PassiveBiped::passive(BipedParams::flat_ground()).unwrap();
    // search pre-impact states on the guard surface for one whose trailing foot would be pushed into the ground
    let mut found = None;
    'search: for i in 0..40 {
        for j in 0..40 {
            let q1 = -0.05 - 0.01 * i as f64;
            let x = SVec::<4>::new(q1, -0.05 * j as f64, 2.0 * q1, 2.0 - 0.1 * j as f64);
            let (_, lift) = b.heel_strike(&x);
            if lift < -1e-6 {
                found = Some(x);
                break 'search;
            }
        }
    }
    let x = found.expect("no double-stance state found");
    match b.reset(WalkMode::SINGLE, 0, 0.0, &x) {
        Transition::Jump {
            mode,
            x: xp,
            section,
        } => {
            assert_eq!(mode, WalkMode::DOUBLE);
            assert!(section);
            assert_eq!((xp[1], xp[3]), (0.0, 0.0));
        }
        t => panic!("{t:?}"),
    }
    // in double stance nothing moves
    assert_eq!(b.rhs(WalkMode::DOUBLE, 0.0, &x), SVec::<4>::zeros());
}

#[test]
fn walking_records_steps_modes_and_events() {
    let w = simplest();
    let opts = StrideOptions::default();
    let g = fixed_point(&w, &w.guess(), &FixedPointOptions::default(), &opts).unwrap();
    let walk = walk(&w, &g.x, 5, Output::Steps, &opts).unwrap();
    assert_eq!(walk.steps.len(), 5);
    assert!(walk.fall.is_none());
    for s in &walk.steps {
        assert!((s.step_time - g.period_time).abs() < 1e-8);
        assert!((s.x - g.x).amax() < 1e-9);
    }
    // one mid-stance crossing of φ = 2θ (wrong direction, not an event) and one heel strike per step
    let strikes = walk
        .trajectory
        .events
        .iter()
        .filter(|e| e.action == EventAction::Jumped)
        .count();
    assert_eq!(strikes, 5);
    assert_eq!(walk.trajectory.modes.len(), 6);
    // times are increasing
    assert!(walk.trajectory.t.windows(2).all(|p| p[0] <= p[1]));
}

#[test]
fn invalid_parameters_are_refused_by_name() {
    let msg = |r: Result<PassiveBiped, bipedyn_sim::Error>| r.unwrap_err().to_string();
    assert!(msg(PassiveBiped::passive(BipedParams {
        m: -1.0,
        ..BipedParams::default()
    }))
    .contains("BipedParams.m"));
    assert!(msg(PassiveBiped::passive(BipedParams {
        l: 0.0,
        ..BipedParams::default()
    }))
    .contains("BipedParams.l"));
    assert!(msg(PassiveBiped::passive(BipedParams {
        M: f64::NAN,
        ..BipedParams::default()
    }))
    .contains("BipedParams.M"));
    assert!(msg(PassiveBiped::passive(BipedParams {
        r: -0.1,
        ..BipedParams::default()
    }))
    .contains("BipedParams.r"));
    assert!(msg(PassiveBiped::passive(BipedParams {
        g: 0.0,
        ..BipedParams::default()
    }))
    .contains("BipedParams.g"));
    assert!(SimplestWalker::new(SimplestParams { gamma: 2.0 })
        .unwrap_err()
        .to_string()
        .contains("gamma"));
    assert!(RimlessWheel::new(RimlessParams {
        spokes: 2,
        ..RimlessParams::default()
    })
    .unwrap_err()
    .to_string()
    .contains("spokes"));
    assert!(CompassGait::new(CompassParams {
        b: 0.0,
        ..CompassParams::default()
    })
    .unwrap_err()
    .to_string()
    .contains("CompassParams.b"));
    assert!(PoweredBiped::new(
        BipedParams::flat_ground(),
        HipPd {
            p: f64::INFINITY,
            ..HipPd::default()
        }
    )
    .unwrap_err()
    .to_string()
    .contains("HipPd.p"));
    let w = simplest();
    let bad = StrideOptions {
        t_max: 0.0,
        ..StrideOptions::default()
    };
    assert!(
        fixed_point(&w, &w.guess(), &FixedPointOptions::default(), &bad)
            .unwrap_err()
            .to_string()
            .contains("t_max")
    );
    assert!(stride(
        &w,
        &SVec::<4>::new(f64::NAN, 0.0, 0.0, 0.0),
        &StrideOptions::default()
    )
    .is_err());
}

#[cfg(feature = "serde")]
#[test]
fn parameters_round_trip_through_json_with_defaults() {
    let p: BipedParams = serde_json::from_str(r#"{"M": 2.0, "gamma": 0.01}"#).unwrap();
    assert_eq!(p.M, 2.0);
    assert_eq!(p.m, BipedParams::default().m);
    let s = serde_json::to_string(&BipedParams::flat_ground()).unwrap();
    assert_eq!(
        serde_json::from_str::<BipedParams>(&s).unwrap(),
        BipedParams::flat_ground()
    );
}

#[test]
fn every_integrator_drives_the_stride_map() {
    use bipedyn_sim::ode::Method;
    let w = simplest();
    let x = on_section(GARCIA_LONG.0, GARCIA_LONG.1);
    let reference = stride(&w, &x, &StrideOptions::with_tol(1e-12))
        .unwrap()
        .into_step("ref")
        .unwrap();
    for (m, tol) in [
        (Method::Dop853, 1e-9),
        (Method::Dopri5, 1e-8),
        (Method::Rk4 { h: 2e-3 }, 1e-9),
    ] {
        let mut o = StrideOptions::with_tol(1e-10);
        o.ode.method = m;
        let s = stride(&w, &x, &o).unwrap().into_step("integrator").unwrap();
        assert!(
            (s.x - reference.x).amax() < tol,
            "{m:?}: {}",
            (s.x - reference.x).amax()
        );
        assert!((s.step_time - reference.step_time).abs() < tol, "{m:?}");
        assert!(s.stats.rhs_evals > 0 && s.stats.steps > 0);
    }
}

#[test]
fn walker_trait_methods_wrap_the_free_functions() {
    let w = simplest();
    let o = StrideOptions::default();
    let x = on_section(GARCIA_LONG.0, GARCIA_LONG.1);
    assert_eq!(w.dim(), 4);
    assert_eq!(
        Walker::stride(&w, &x, &o).unwrap(),
        stride(&w, &x, &o).unwrap()
    );
    let g = w
        .gait(&w.guess(), &FixedPointOptions::default(), &o)
        .unwrap();
    assert_eq!(
        w.simulate(&g.x, 3, Output::None, &o).unwrap().steps.len(),
        3
    );
}
