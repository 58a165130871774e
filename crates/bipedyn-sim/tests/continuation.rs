//! Continuation in the slope: Garcia et al.'s period doubling, period-2 gaits, bifurcation diagrams.

use bipedyn_sim::continuation::*;
use bipedyn_sim::math::SVec;
use bipedyn_sim::stride::*;
use bipedyn_sim::walkers::*;

#[test]
fn simplest_walker_period_doubles_near_gamma_0_015() {
    let w = SimplestWalker::new(SimplestParams::default()).unwrap();
    let o = ContinuationOptions {
        gamma_start: 0.009,
        gamma_end: 0.017,
        points: 17,
        ..Default::default()
    };
    let mut calls = 0;
    let br = continue_in_slope(&w, &w.guess(), &o, &mut |_, _| calls += 1).unwrap();
    assert_eq!(calls, 17);
    assert!(br.lost.is_none(), "{:?}", br.lost);
    assert_eq!(br.points.len(), 17);
    // Garcia et al. 1998: the long-period gait is stable for 0 < γ < 0.015, then period-doubles
    let pd: Vec<_> = br
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", br.bifurcations);
    assert!((pd[0].gamma - 0.01509).abs() < 5e-5, "{:?}", pd[0]);
    for p in &br.points {
        let expect = if p.gamma < pd[0].gamma {
            Stability::Stable
        } else {
            Stability::Unstable
        };
        assert_eq!(p.gait.stability, expect, "γ = {}", p.gamma);
    }
    // stance angle grows with slope (Garcia's scaling θ* ∝ γ^(1/3))
    assert!(br
        .points
        .windows(2)
        .all(|q| q[1].gait.x[0] > q[0].gait.x[0]));
}

#[test]
fn period_two_gait_after_the_doubling_and_the_diagram() {
    let w = SimplestWalker::new(SimplestParams::default()).unwrap();
    let gammas: Vec<f64> = (0..=10).map(|k| 0.0140 + 0.0002 * k as f64).collect();
    let d = DiagramOptions {
        gammas: gammas.clone(),
        transient: 400,
        record: 32,
        ..Default::default()
    };
    // start on the period-one gait at the first slope (the simplest walker's basin is small)
    let w0 = w.with_slope(gammas[0]).unwrap();
    let x0 = fixed_point(
        &w0,
        &w0.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap()
    .x;
    let cols = bifurcation_diagram(&w, &x0, &d, &mut |_, _| {}).unwrap();
    for c in &cols {
        assert!(c.fell.is_none(), "γ = {}", c.gamma);
        let expect = if c.gamma < 0.01509 { 1 } else { 2 };
        assert_eq!(
            c.period,
            Some(expect),
            "γ = {}: {:?}",
            c.gamma,
            &c.stance_angles[..4]
        );
    }
    // Newton on the 2-step map from the attractor at γ = 0.0156 gives a stable period-2 gait whose two
    // steps differ
    let w2 = w.with_slope(0.0156).unwrap();
    let col = cols
        .iter()
        .find(|c| (c.gamma - 0.0156).abs() < 1e-12)
        .unwrap();
    let th = col.stance_angles[0];
    let guess = walk_to_attractor(&w2, th);
    let g2 = fixed_point(
        &w2,
        &guess,
        &FixedPointOptions {
            period: 2,
            ..Default::default()
        },
        &StrideOptions::default(),
    )
    .unwrap();
    assert_eq!(g2.stability, Stability::Stable, "{:?}", g2.eigenvalues);
    let s1 = stride(&w2, &g2.x, &StrideOptions::default())
        .unwrap()
        .into_step("t")
        .unwrap();
    assert!(
        (s1.x[0] - g2.x[0]).abs() > 1e-3,
        "the two steps of a period-2 gait differ"
    );
    // while the period-1 gait there is unstable with an eigenvalue below -1
    let g1 = fixed_point(
        &w2,
        &guess,
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    assert!(g1.eigenvalues[0].re < -1.0 && g1.eigenvalues[0].im == 0.0);
}

fn walk_to_attractor(w: &SimplestWalker, _th: f64) -> SVec<4> {
    let w1 = w.with_slope(0.0150).unwrap();
    let mut x = fixed_point(
        &w1,
        &w1.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap()
    .x;
    for _ in 0..400 {
        x = stride(w, &x, &StrideOptions::default())
            .unwrap()
            .into_step("transient")
            .unwrap()
            .x;
    }
    x
}

#[test]
fn period_detection() {
    assert_eq!(detect_period(&[1.0, 1.0, 1.0, 1.0], 1e-9, 4), Some(1));
    assert_eq!(
        detect_period(&[1.0, 2.0, 1.0, 2.0, 1.0, 2.0], 1e-9, 4),
        Some(2)
    );
    assert_eq!(
        detect_period(&[1.0, 2.0, 3.0, 4.0, 1.5, 2.5], 1e-9, 3),
        None
    );
}

fn period_one_at(w: &SimplestWalker, gamma: f64) -> SVec<4> {
    let wg = w.with_slope(gamma).unwrap();
    fixed_point(
        &wg,
        &wg.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap()
    .x
}

#[test]
fn slow_convergence_next_to_the_period_doubling_is_not_chaos() {
    // Issue 10 item 6: just past the period doubling (γ = 0.01509) the orbit leaves the period-one gait
    // slowly; 40 strides of transient find no period, which is not chaos: the largest Lyapunov exponent is
    // about ln |μ| of the period-one multiplier (−1.0069 at 0.01512).
    let w = SimplestWalker::new(SimplestParams::default()).unwrap();
    let x0 = period_one_at(&w, 0.0150);
    let d = DiagramOptions {
        gammas: vec![0.0150, 0.01512],
        transient: 40,
        record: 32,
        ..Default::default()
    };
    let cols = bifurcation_diagram(&w, &x0, &d, &mut |_, _| {}).unwrap();
    assert_eq!(cols[0].attractor, Attractor::Periodic(1));
    assert_eq!(cols[1].period, None);
    match cols[1].attractor {
        Attractor::NotConverged { lyapunov } => {
            assert!(lyapunov.abs() < 0.02, "{lyapunov}")
        }
        other => panic!("γ = 0.01512: {other}"),
    }
    assert!(format!("{}", cols[1].attractor).starts_with("not converged"));
    // With a long transient the same slope shows its period 2.
    let long = DiagramOptions {
        transient: 600,
        ..d
    };
    let cols = bifurcation_diagram(&w, &x0, &long, &mut |_, _| {}).unwrap();
    assert_eq!(
        cols[1].attractor,
        Attractor::Periodic(2),
        "{}",
        cols[1].attractor
    );
}

#[test]
fn chaotic_slope_has_a_positive_lyapunov_exponent() {
    let w = SimplestWalker::new(SimplestParams::default()).unwrap();
    let x0 = period_one_at(&w, 0.0150);
    // Up the cascade (each slope starts from the previous attractor) to γ = 0.0188, past the accumulation
    // of the period doublings (Garcia et al. 1998: chaos from about 0.0186).
    let gammas = vec![0.0150, 0.0160, 0.0170, 0.0178, 0.0182, 0.0185, 0.0188];
    let d = DiagramOptions {
        gammas,
        transient: 200,
        record: 32,
        ..Default::default()
    };
    let cols = bifurcation_diagram(&w, &x0, &d, &mut |_, _| {}).unwrap();
    assert_eq!(cols[1].attractor, Attractor::Periodic(2));
    let last = cols.last().unwrap();
    match last.attractor {
        Attractor::Chaotic { lyapunov } => assert!(lyapunov > 0.05, "{lyapunov}"),
        other => panic!("γ = 0.0188: {other}"),
    }
    // The exponent of a converged period-2 gait is negative: half the log of its 2-step spectral radius.
    let w2 = w.with_slope(0.0160).unwrap();
    let mut x = x0;
    for c in &cols[..2] {
        let wc = w.with_slope(c.gamma).unwrap();
        for _ in 0..300 {
            x = stride(&wc, &x, &StrideOptions::default())
                .unwrap()
                .into_step("t")
                .unwrap()
                .x;
        }
    }
    let g2 = fixed_point(
        &w2,
        &x,
        &FixedPointOptions {
            period: 2,
            ..Default::default()
        },
        &StrideOptions::default(),
    )
    .unwrap();
    let rho = g2.eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let lyap = largest_lyapunov_exponent(&w2, &g2.x, 200, &StrideOptions::default()).unwrap();
    assert!(
        lyap < 0.0 && (lyap - 0.5 * rho.ln()).abs() < 0.02,
        "{lyap} vs {}",
        0.5 * rho.ln()
    );
}
