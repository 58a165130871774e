//! The hybrid runner (`hybrid::run`): its checks of the start, and the end it reports for each way a run
//! ends (time reached, the last section jump, a stop), built in one place.

use bipedyn_sim::event::{Direction, EventOptions, GuardSpec};
use bipedyn_sim::hybrid::{run, HybridSystem, NoObserver, RunSpec, StopReason, Transition};
use bipedyn_sim::math::SVec;
use bipedyn_sim::ode::{Integrator, Method, OdeOptions};
use bipedyn_sim::Error;

/// A ball dropped on the floor, x = [height, velocity]: each bounce (restitution 0.5) is a section jump
/// into the next mode; the reset of mode `stop_in` stops the run instead; `bad_reset` makes the first bounce
/// produce a NaN velocity.
struct Ball {
    stop_in: u8,
    bad_reset: bool,
}

impl HybridSystem<2> for Ball {
    type Mode = u8;
    type Stop = &'static str;
    fn rhs(&self, _m: u8, _t: f64, x: &SVec<2>) -> SVec<2> {
        SVec::<2>::new(x[1], -1.0)
    }
    fn guard_count(&self, _m: u8) -> usize {
        1
    }
    fn guard_spec(&self, _m: u8, _i: usize) -> GuardSpec {
        GuardSpec {
            name: "floor",
            direction: Direction::Falling,
            terminal: true,
        }
    }
    fn guard(&self, _m: u8, _i: usize, _t: f64, x: &SVec<2>) -> f64 {
        x[0]
    }
    fn reset(&self, m: u8, _i: usize, _t: f64, x: &SVec<2>) -> Transition<u8, &'static str, 2> {
        if m == self.stop_in {
            return Transition::Stop("caught");
        }
        let v = if self.bad_reset {
            f64::NAN
        } else {
            -0.5 * x[1]
        };
        Transition::Jump {
            mode: m + 1,
            x: SVec::<2>::new(0.0, v),
            section: true,
        }
    }
}

const BALL: Ball = Ball {
    stop_in: u8::MAX,
    bad_reset: false,
};

fn integ() -> Integrator<SVec<2>> {
    Integrator::new(OdeOptions::new(Method::Dop853, 1e-12, 1e-12)).unwrap()
}

fn spec(events: &EventOptions, t_end: f64, max_sections: usize) -> RunSpec<'_, u8, SVec<2>> {
    RunSpec {
        mode: 0,
        t0: 0.0,
        y0: SVec::<2>::new(1.0, 0.0),
        t_end,
        events,
        max_sections,
    }
}

// Dropped from 1: first impact at √2 with speed √2, then flights of 2·√2·0.5^k.
const T1: f64 = std::f64::consts::SQRT_2;

#[test]
fn each_end_reports_its_time_state_mode_and_counts() {
    let ev = EventOptions::default();
    // the last section jump: the state after it, the state before it
    let end = run(&BALL, &spec(&ev, 100.0, 2), &mut integ(), &mut NoObserver).unwrap();
    assert_eq!(end.reason, StopReason::SectionsDone);
    let t2 = T1 + 2.0 * T1 * 0.5;
    assert!((end.t - t2).abs() < 1e-10, "{}", end.t);
    assert_eq!((end.mode, end.sections, end.events), (2, 2, 2));
    assert!((end.y[1] - 0.25 * T1).abs() < 1e-10 && end.y[0] == 0.0);
    assert!((end.y_before_section[1] + 0.5 * T1).abs() < 1e-10);
    assert!(end.stats.steps > 0);

    // the end time: the integrator's last state, in the mode it was in
    let end = run(&BALL, &spec(&ev, 2.0, 0), &mut integ(), &mut NoObserver).unwrap();
    assert_eq!(end.reason, StopReason::TimeReached);
    assert_eq!((end.t, end.mode, end.sections, end.events), (2.0, 1, 1, 1));
    let dt = 2.0 - T1;
    assert!((end.y[0] - (0.5 * T1 * dt - 0.5 * dt * dt)).abs() < 1e-10);
    assert!((end.y_before_section[1] + T1).abs() < 1e-10);

    // a stop: the state at the crossing, before any reset, in the mode of the crossing
    let caught = Ball {
        stop_in: 1,
        bad_reset: false,
    };
    let end = run(&caught, &spec(&ev, 100.0, 0), &mut integ(), &mut NoObserver).unwrap();
    assert_eq!(end.reason, StopReason::Stopped("caught"));
    assert!((end.t - t2).abs() < 1e-10);
    assert_eq!((end.mode, end.sections, end.events), (1, 1, 2));
    assert!(end.y[0].abs() < 1e-10 && (end.y[1] + 0.5 * T1).abs() < 1e-10);
}

#[test]
fn a_bad_start_or_reset_is_a_typed_error_naming_the_value() {
    let ev = EventOptions::default();
    let mut s = spec(&ev, 10.0, 0);
    s.t0 = f64::NAN;
    let e = run(&BALL, &s, &mut integ(), &mut NoObserver).unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { ref name, .. } if name == "t0"),
        "{e}"
    );

    let mut s = spec(&ev, 10.0, 0);
    s.y0 = SVec::<2>::new(1.0, f64::INFINITY);
    let e = run(&BALL, &s, &mut integ(), &mut NoObserver).unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { what: "initial state", index: 1, value } if value == f64::INFINITY),
        "{e}"
    );

    let e = run(&BALL, &spec(&ev, 0.0, 0), &mut integ(), &mut NoObserver).unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { ref name, .. } if name == "t_end"),
        "{e}"
    );

    let bad = Ball {
        stop_in: u8::MAX,
        bad_reset: true,
    };
    let e = run(&bad, &spec(&ev, 10.0, 0), &mut integ(), &mut NoObserver).unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { what: "post-reset state", index: 1, value } if value.is_nan()),
        "{e}"
    );
}
