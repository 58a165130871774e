//! Bad sizes, bad values and cancellation (issue 11 items 3, 5, 6, 9, 10): typed errors, never an abort, a
//! silent cut or a wrong verdict.

use std::sync::atomic::{AtomicBool, Ordering};

use bipedyn_sim::continuation::{bifurcation_diagram, DiagramOptions};
use bipedyn_sim::control::HipPd;
use bipedyn_sim::hybrid::Output;
use bipedyn_sim::interrupt::Interrupt;
use bipedyn_sim::math::SVec;
use bipedyn_sim::stride::*;
use bipedyn_sim::walkers::*;
use bipedyn_sim::Error;

fn simplest() -> (SimplestWalker, SVec<4>) {
    let w = SimplestWalker::new(SimplestParams { gamma: 0.009 }).unwrap();
    let g = fixed_point(
        &w,
        &w.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap();
    (w, g.x)
}

static STOP: AtomicBool = AtomicBool::new(false);

#[test]
fn a_raised_interrupt_stops_a_long_walk_promptly() {
    let (w, x) = simplest();
    let mut opts = StrideOptions::default();
    opts.ode.interrupt = Interrupt::on(&STOP);
    let start = std::time::Instant::now();
    let r = std::thread::scope(|s| {
        let h = s.spawn(|| walk(&w, &x, 100_000_000, Output::None, &opts));
        std::thread::sleep(std::time::Duration::from_millis(50));
        STOP.store(true, Ordering::Relaxed);
        h.join().unwrap()
    });
    STOP.store(false, Ordering::Relaxed);
    assert!(matches!(r, Err(Error::Interrupted { .. })), "{r:?}");
    assert!(start.elapsed().as_secs_f64() < 1.0);
    // The same options without the flag raised walk normally.
    assert!(walk(&w, &x, 2, Output::None, &opts).is_ok());
}

#[test]
fn a_huge_record_is_a_typed_error_not_an_abort() {
    let (w, x) = simplest();
    let o = DiagramOptions {
        gammas: vec![0.009],
        transient: 0,
        record: usize::MAX / 2,
        ..DiagramOptions::default()
    };
    let r = bifurcation_diagram(&w, &x, &o, &mut |_, _| {});
    assert!(
        matches!(
            r,
            Err(Error::TooLarge {
                what: "DiagramOptions.record",
                ..
            })
        ),
        "{r:?}"
    );
}

#[test]
fn a_nan_period_tolerance_is_refused() {
    let (w, x) = simplest();
    let o = DiagramOptions {
        gammas: vec![0.009],
        transient: 5,
        record: 8,
        period_tol: f64::NAN,
        ..DiagramOptions::default()
    };
    let r = bifurcation_diagram(&w, &x, &o, &mut |_, _| {});
    assert!(
        matches!(&r, Err(Error::InvalidParameter { name, .. }) if name == "DiagramOptions.period_tol"),
        "{r:?}"
    );
}

#[test]
fn a_walk_sampled_finely_is_complete_or_an_error() {
    // Output::Every stores no list of times: 100 steps at dt = 1e-3 give every sample up to the end.
    let (w, x) = simplest();
    let walk = walk(&w, &x, 100, Output::Every(1e-3), &StrideOptions::default()).unwrap();
    let t = &walk.trajectory.t;
    let t_end = walk.steps.last().unwrap().t_strike;
    let gaps = t.windows(2).map(|p| p[1] - p[0]).fold(0.0, f64::max);
    assert!(gaps <= 1e-3 + 1e-12, "largest gap {gaps}");
    assert!(t_end - t.last().unwrap() < 1e-3);
    assert!(t_end > 300.0);
}

#[test]
fn a_rimless_wheel_uphill_has_no_gait_and_says_so() {
    let r = RimlessWheel::new(RimlessParams {
        gamma: -0.5,
        ..RimlessParams::default()
    })
    .unwrap();
    let e = r.fixed_point_closed_form().unwrap_err();
    assert!(matches!(&e, Error::InvalidParameter { name, .. } if name == "RimlessParams.gamma"));
    let e = fixed_point(
        &r,
        &r.guess(),
        &FixedPointOptions::default(),
        &StrideOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, .. } if name == "RimlessParams.gamma"),
        "{e:?}"
    );
    assert!(r.guess().iter().all(|v| v.is_finite()));
}

#[test]
fn a_difference_step_below_the_integrator_accuracy_is_refused() {
    let (w, x) = simplest();
    let opts = StrideOptions::default();
    let e = stride_jacobian(
        &w,
        &x,
        1,
        JacobianMethod::CentralDifference { h: 1e-12 },
        &opts,
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { value, .. } if value == 1e-12),
        "{e:?}"
    );
    // At the bound, with tighter tolerances, the step is accepted.
    assert!(stride_jacobian(
        &w,
        &x,
        1,
        JacobianMethod::CentralDifference { h: 2e-7 },
        &opts
    )
    .is_ok());
    let tight = StrideOptions::with_tol(1e-12);
    let r = stride_jacobian(
        &w,
        &x,
        1,
        JacobianMethod::CentralDifference { h: 2e-9 },
        &tight,
    );
    assert!(r.is_ok(), "{r:?}");
}

#[test]
fn hip_pd_torque_checks_its_phase_and_state() {
    let c = HipPd::default();
    let x = SVec::<4>::new(0.2, -0.1, 0.4, 0.0);
    assert!(c.torque_checked(0, &x).unwrap() != 0.0);
    assert_eq!(c.torque_checked(1, &x).unwrap(), 0.0);
    assert!(
        matches!(c.torque_checked(7, &x), Err(Error::InvalidParameter { value, .. }) if value == 7.0)
    );
    let nan = SVec::<4>::new(0.2, f64::NAN, 0.4, 0.0);
    assert!(matches!(
        c.torque_checked(0, &nan),
        Err(Error::NonFinite { index: 1, .. })
    ));
}

#[test]
fn an_energy_that_overflows_is_an_error() {
    let (w, x) = simplest();
    assert!(energy_checked(&w, &x).unwrap().unwrap().is_finite());
    let huge = SVec::<4>::from_element(1.9e154);
    assert!(matches!(
        energy_checked(&w, &huge),
        Err(Error::NonFinite { what: "energy", .. })
    ));
}
