//! The streaming gait planner (`gait::stream`): agreement with the batch planner, no allocation per tick,
//! bounded work, typed errors, no panic on random footsteps.

use bipedyn_core::gait::plan::{Support, WalkParams};
use bipedyn_core::gait::stream::{
    PlannerPhase, StreamError, StreamOptions, StreamingPlanner, AGREEMENT, MAX_COM_ITERATIONS,
};
use bipedyn_core::gait::{GaitPlanner, GaitSample};
use bipedyn_core::math::Real;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::testing::{count_allocations, CountingAllocator, SplitMix64};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

/// The largest differences of a streamed walk from the batch plan.
#[derive(Debug, Default)]
struct Diff {
    q: Real,
    qd: Real,
    qdd: Real,
    torso: Real,
    torso_velocity: Real,
    torso_acceleration: Real,
}

fn max_abs(a: &[Real], b: &[Real]) -> Real {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, Real::max)
}

fn compare(s: &GaitSample, b: &GaitSample, d: &mut Diff) {
    assert_eq!(s.time, b.time);
    assert_eq!(s.support, b.support, "support at t = {}", b.time);
    assert_eq!(s.left_sole, b.left_sole, "left sole at t = {}", b.time);
    assert_eq!(s.right_sole, b.right_sole, "right sole at t = {}", b.time);
    assert_eq!(s.zmp_reference, b.zmp_reference, "ZMP at t = {}", b.time);
    assert_eq!(s.torso.rotation, b.torso.rotation);
    d.q = d.q.max(max_abs(&s.q, &b.q));
    d.qd = d.qd.max(max_abs(&s.qd, &b.qd));
    d.qdd = d.qdd.max(max_abs(&s.qdd, &b.qdd));
    d.torso = d.torso.max(max_abs(
        s.torso.translation.as_slice(),
        b.torso.translation.as_slice(),
    ));
    d.torso_velocity = d
        .torso_velocity
        .max(max_abs(&s.torso_velocity, &b.torso_velocity));
    d.torso_acceleration = d
        .torso_acceleration
        .max(max_abs(&s.torso_acceleration, &b.torso_acceleration));
}

/// The last samples of a batch plan, compared apart (its spline's end condition).
const TAIL: usize = 10;

/// A planner with the batch plan's footsteps queued and a stop requested.
fn stream_of(biped: &Biped11Params, params: &WalkParams, steps: &[[Real; 2]]) -> StreamingPlanner {
    let options = StreamOptions {
        queue_capacity: steps.len().max(1),
        ..StreamOptions::default()
    };
    let mut s = StreamingPlanner::new(biped, params, &options).unwrap();
    for p in steps {
        s.push_step(*p).unwrap();
    }
    s.stop().unwrap();
    s
}

#[test]
fn streamed_walks_agree_with_the_batch_plans() {
    for biped in [Biped11Params::default(), Biped11Params::servo_robot()] {
        let params = WalkParams::for_biped(&biped);
        let mut batch = GaitPlanner::new(&biped).unwrap();
        let walk = batch.plan(&params).unwrap();
        let plan = &walk.plan;
        // The swings of the plan but the closing one (the stream adds that on the stop request).
        let steps: Vec<[Real; 2]> = plan.task.footsteps[2..2 + params.steps]
            .iter()
            .map(|f| f.position)
            .collect();
        let mut stream = stream_of(&biped, &params, &steps);
        let (mut d, mut tail) = (Diff::default(), Diff::default());
        for i in 0..plan.len() {
            let s = stream.next().unwrap();
            let b = plan.sample(i).unwrap();
            // The batch spline's natural end condition (q̈ = 0 at the last sample, where the joints still
            // settle by a few 1e-6 rad/s) shapes its last samples: compared apart.
            let tail_part = i + TAIL >= plan.len();
            compare(&s, &b, if tail_part { &mut tail } else { &mut d });
        }
        eprintln!(
            "{}: {} samples, max |Δq| {:.2e} rad, |Δq̇| {:.2e} rad/s, |Δq̈| {:.2e} rad/s², torso {:.2e} m, \
             {:.2e} m/s, {:.2e} m/s²; the last {TAIL} samples: |Δq̇| {:.2e}, |Δq̈| {:.2e}; {:?}",
            biped.name,
            plan.len(),
            d.q,
            d.qd,
            d.qdd,
            d.torso,
            d.torso_velocity,
            d.torso_acceleration,
            tail.qd,
            tail.qdd,
            stream.stats()
        );
        assert!(d.q <= AGREEMENT.q, "{}: q {:e}", biped.name, d.q);
        assert!(d.qd <= AGREEMENT.qd, "{}: qd {:e}", biped.name, d.qd);
        assert!(d.qdd <= AGREEMENT.qdd, "{}: qdd {:e}", biped.name, d.qdd);
        assert!(
            d.torso <= AGREEMENT.torso,
            "{}: torso {:e}",
            biped.name,
            d.torso
        );
        assert!(d.torso_velocity <= AGREEMENT.qd && d.torso_acceleration <= AGREEMENT.qdd);
        // At the end: the angles as everywhere, the derivatives within the batch spline's end effect.
        assert!(
            tail.q <= AGREEMENT.q && tail.torso <= AGREEMENT.torso,
            "{tail:?}"
        );
        assert!(
            tail.qd <= 10.0 * AGREEMENT.qd && tail.qdd <= 10.0 * AGREEMENT.qdd,
            "{tail:?}"
        );
        // Then standing where the walk ended, for as long as asked, the CoM settling (the batch plan ends
        // while it still moves by a few 1e-4 rad in the joints).
        let last = plan.sample(plan.len() - 1).unwrap();
        assert_eq!(stream.phase(), PlannerPhase::Standing);
        let mut s = last;
        for _ in 0..1000 {
            s = stream.next().unwrap();
            assert_eq!(s.support, Support::Double);
            assert_eq!(
                (s.left_sole, s.right_sole),
                (last.left_sole, last.right_sole)
            );
            assert!(max_abs(&s.q, &last.q) < 1e-3, "{:?} vs {:?}", s.q, last.q);
        }
        assert!(
            max_abs(&s.qd, &[0.0; 11]) < 1e-5,
            "still moving: {:?}",
            s.qd
        );
        let st = stream.stats();
        assert!(st.max_evaluations <= 2 * MAX_COM_ITERATIONS);
        assert!(st.worst_com_error < 1e-9);
    }
}

/// The footprints of a straight walk: `n` steps of `length`, alternating from the right foot.
fn straight_steps(biped: &Biped11Params, n: usize, length: Real, from_x: Real) -> Vec<[Real; 2]> {
    (1..=n)
        .map(|k| {
            let y = if k % 2 == 1 { -biped.l7 } else { biped.l2 };
            [from_x + k as Real * length, y]
        })
        .collect()
}

#[test]
fn the_online_spline_is_the_batch_spline_of_the_streamed_angles() {
    // The stream's velocities and accelerations against the batch planner's natural cubic spline through
    // the streamed angles themselves: what is left is the truncation of the spline to ±W samples (and the
    // end conditions at the first and last samples, left out).
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    for window in [4, 12] {
        let mut stream = StreamingPlanner::new(
            &biped,
            &params,
            &StreamOptions {
                spline_window: window,
                ..StreamOptions::default()
            },
        )
        .unwrap();
        for p in straight_steps(&biped, 6, params.step_length, 0.0) {
            stream.push_step(p).unwrap();
        }
        stream.stop().unwrap();
        let samples: Vec<GaitSample> = (0..1500).map(|_| stream.next().unwrap()).collect();
        let q: Vec<[Real; 11]> = samples.iter().map(|s| s.q).collect();
        let (qd, qdd) =
            bipedyn_core::gait::spline::cubic_spline_derivatives_columns(&q, stream.dt()).unwrap();
        let (mut e1, mut e2, mut scale) = (0.0, 0.0, 0.0);
        for i in 50..1450 {
            e1 = Real::max(e1, max_abs(&samples[i].qd, &qd[i]));
            e2 = Real::max(e2, max_abs(&samples[i].qdd, &qdd[i]));
            scale = Real::max(scale, max_abs(&qdd[i], &[0.0; 11]));
        }
        eprintln!(
            "W = {window}: |Δq̇| {e1:.2e} rad/s, |Δq̈| {e2:.2e} rad/s² (|q̈| up to {scale:.1} rad/s²)"
        );
        // The truncation error bound |λ|^{W+1} / (1 − |λ|) relative to the largest r = 6 q̈-like term.
        let lambda: Real = 2.0 - (3.0 as Real).sqrt();
        let bound = 6.0 * scale * lambda.powi(window as i32 + 1) / (1.0 - lambda);
        assert!(e2 <= bound, "W = {window}: {e2:e} > {bound:e}");
        assert!(e1 <= bound * stream.dt(), "W = {window}: {e1:e}");
    }
}

#[test]
fn steps_pushed_one_at_a_time_while_walking_give_the_same_walk() {
    // The timeline needs a footprint only when its swing begins: a queue refilled as soon as it is empty
    // (the controller planning one step ahead) walks exactly the walk of the steps queued up front.
    let biped = Biped11Params::default();
    let params = WalkParams::for_biped(&biped);
    let steps = straight_steps(&biped, 8, params.step_length, 0.0);
    let mut upfront = stream_of(&biped, &params, &steps);
    let mut live = StreamingPlanner::new(&biped, &params, &StreamOptions::default()).unwrap();
    let mut next = 0;
    let mut pushed_while_walking = 0;
    for _ in 0..2600 {
        if live.queued_steps() == 0 && next < steps.len() {
            live.push_step(steps[next]).unwrap();
            pushed_while_walking += usize::from(live.phase() == PlannerPhase::Walking);
            next += 1;
            if next == steps.len() {
                live.stop().unwrap();
            }
        }
        assert_eq!(live.next().unwrap(), upfront.next().unwrap());
    }
    assert_eq!(pushed_while_walking, steps.len() - 1);
    assert!(!live.starved() && !upfront.starved());
}

#[test]
fn a_dry_queue_closes_the_walk_and_new_steps_start_another() {
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    let mut s = StreamingPlanner::new(&biped, &params, &StreamOptions::default()).unwrap();
    assert_eq!(s.stop(), Err(StreamError::NotWalking));
    for p in straight_steps(&biped, 2, params.step_length, 0.0) {
        s.push_step(p).unwrap();
    }
    let mut supports = Vec::new();
    let mut closing_seen = false;
    let mut last = s.next().unwrap();
    for _ in 0..2000 {
        last = s.next().unwrap();
        closing_seen |= s.phase() == PlannerPhase::Closing;
        if supports.last() != Some(&last.support) {
            supports.push(last.support);
        }
    }
    // Two steps, then the closing one (the left foot beside the right one), then standing.
    use Support::{Double as D, Left as L, Right as R};
    assert_eq!(supports, [D, L, D, R, D, L, D]);
    assert!(closing_seen && s.starved() && s.phase() == PlannerPhase::Standing);
    let x = 2.0 * params.step_length;
    assert_eq!(
        (last.left_sole.translation.x, last.right_sole.translation.x),
        (x, x)
    );
    assert_eq!(last.left_sole.translation.y, biped.l2);
    // Pushed again while standing: a new walk, from the right foot.
    for p in straight_steps(&biped, 3, params.step_length, x) {
        s.push_step(p).unwrap();
    }
    s.stop().unwrap();
    assert_eq!(s.stop(), Err(StreamError::StopAlreadyRequested));
    let mut supports = Vec::new();
    for _ in 0..2500 {
        let t = s.next().unwrap();
        if supports.last() != Some(&t.support) {
            supports.push(t.support);
        }
        last = t;
    }
    assert_eq!(supports, [D, L, D, R, D, L, D, R, D]);
    assert!(!s.starved());
    // The last footprint (2L + 3L) and the closing one beside it.
    let x = straight_steps(&biped, 3, params.step_length, x)[2][0];
    assert_eq!(
        (last.left_sole.translation.x, last.right_sole.translation.x),
        (x, x)
    );
}

#[test]
fn clearing_the_queue_then_stopping_ends_the_walk_at_the_next_swing() {
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    let mut s = StreamingPlanner::new(&biped, &params, &StreamOptions::default()).unwrap();
    for p in straight_steps(&biped, 10, params.step_length, 0.0) {
        s.push_step(p).unwrap();
    }
    // Into the walk: the timeline is in the second swing.
    let mut t = s.next().unwrap();
    while s.queued_steps() > 8 {
        t = s.next().unwrap();
    }
    assert_eq!(s.clear_steps(), 8);
    s.stop().unwrap();
    assert_eq!(s.push_step([0.0, 0.0]), Err(StreamError::Stopping));
    for _ in 0..2000 {
        t = s.next().unwrap();
    }
    // Two steps walked, then the closing one.
    let x = 2.0 * params.step_length;
    assert_eq!(
        (t.left_sole.translation.x, t.right_sole.translation.x),
        (x, x)
    );
    assert_eq!(s.phase(), PlannerPhase::Standing);
}

#[test]
fn bad_steps_are_typed_errors() {
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    let options = StreamOptions {
        queue_capacity: 3,
        ..StreamOptions::default()
    };
    let mut s = StreamingPlanner::new(&biped, &params, &options).unwrap();
    let l = params.step_length;
    assert_eq!(
        s.push_step([Real::NAN, -biped.l7]),
        Err(StreamError::NonFiniteStep { index: 0 })
    );
    assert_eq!(
        s.push_step([l, Real::INFINITY]),
        Err(StreamError::NonFiniteStep { index: 1 })
    );
    // The first step is the right foot's: on the left of the left foot it crosses; on top of it, overlaps.
    assert!(matches!(
        s.push_step([l, biped.l2 + 0.01]),
        Err(StreamError::StepOverlap {
            foot: Support::Right,
            ..
        })
    ));
    assert!(matches!(
        s.push_step([0.0, biped.l2 - 0.5 * biped.foot_width]),
        Err(StreamError::StepOverlap { .. })
    ));
    assert!(matches!(
        s.push_step([10.0 * l, -biped.l7]),
        Err(StreamError::StepOutOfReach {
            foot: Support::Right,
            ..
        })
    ));
    assert!(matches!(
        s.push_step([l, -biped.l7 - 1.0]),
        Err(StreamError::StepOutOfReach { .. })
    ));
    assert_eq!(s.queued_steps(), 0, "nothing queued by the refused steps");
    for p in straight_steps(&biped, 3, l, 0.0) {
        s.push_step(p).unwrap();
    }
    assert_eq!(
        s.push_step([4.0 * l, biped.l2]),
        Err(StreamError::QueueFull { capacity: 3 })
    );
    s.stop().unwrap();
    assert_eq!(s.stop(), Err(StreamError::StopAlreadyRequested));
    assert_eq!(s.push_step([4.0 * l, biped.l2]), Err(StreamError::Stopping));
    // Every error displays a message.
    for e in [
        StreamError::NonFiniteStep { index: 0 },
        StreamError::QueueFull { capacity: 3 },
        StreamError::Stopping,
        StreamError::StopAlreadyRequested,
        StreamError::NotWalking,
        StreamError::Unreachable { time: 1.0 },
        StreamError::JointLimit {
            time: 1.0,
            joint: 3,
            value: 2.0,
        },
        StreamError::NotConverged {
            time: 1.0,
            residual: 1e-3,
        },
        StreamError::NonFiniteResult { time: 1.0 },
    ] {
        assert!(!e.to_string().is_empty());
    }
    // Bad options and parameters are errors of the constructor.
    for bad in [
        StreamOptions {
            queue_capacity: 0,
            ..StreamOptions::default()
        },
        StreamOptions {
            spline_window: 0,
            ..StreamOptions::default()
        },
        StreamOptions {
            spline_window: 65,
            ..StreamOptions::default()
        },
    ] {
        assert!(StreamingPlanner::new(&biped, &params, &bad).is_err());
    }
    let nan = WalkParams {
        step_period: Real::NAN,
        ..params.clone()
    };
    assert!(StreamingPlanner::new(&biped, &nan, &StreamOptions::default()).is_err());
}

#[test]
fn a_long_stream_allocates_nothing_per_tick() {
    // 100 s of walking at 200 Hz with steps pushed while walking, a stop, standing, and a second walk; the
    // queue kept topped up in the same loop. Then the work per tick: bounded CoM evaluations.
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    let mut s = StreamingPlanner::new(&biped, &params, &StreamOptions::default()).unwrap();
    s.start().unwrap();
    let l = params.step_length;
    let mut k = 0usize;
    let mut x = 0.0;
    let mut walks = 0;
    let mut ticks = 0;
    let (n, result) = count_allocations(|| -> Result<(), StreamError> {
        for tick in 0..20_000 {
            // Walk for 80 s, then stop, stand, and walk again.
            let walking = !(16_000..17_000).contains(&tick);
            if walking
                && s.queued_steps() < 4
                && !s.stop_requested()
                && s.phase() != PlannerPhase::Closing
            {
                if s.phase() == PlannerPhase::Standing {
                    k = 0;
                    walks += 1;
                }
                k += 1;
                x += l;
                let y = if k % 2 == 1 { -biped.l7 } else { biped.l2 };
                s.push_step([x, y])?;
            }
            if tick == 16_000 {
                s.stop()?;
            }
            s.next()?;
            ticks += 1;
        }
        Ok(())
    });
    result.unwrap();
    assert_eq!(n, 0, "{n} allocations over {ticks} ticks");
    assert_eq!(walks, 2);
    let st = *s.stats();
    eprintln!("{st:?}");
    assert_eq!(st.samples, 20_000);
    assert!(st.max_evaluations <= 2 * MAX_COM_ITERATIONS);
    assert!(st.worst_com_error < 1e-9);
    assert!(!s.starved());
}

#[test]
fn random_footsteps_never_panic() {
    // Seeded random footprints, stops and clears: every push and every tick is a sample or a typed error,
    // and a faulted planner keeps returning its fault.
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    let l = params.step_length;
    let mut rng = SplitMix64::new(12);
    let (mut ok_ticks, mut faults, mut refused) = (0, 0, 0);
    for run in 0..12 {
        let mut s = StreamingPlanner::new(&biped, &params, &StreamOptions::default()).unwrap();
        let mut foot_right = true;
        let mut x = 0.0;
        for _ in 0..900 {
            if rng.below(8) == 0 {
                // A footprint near a plausible one, sometimes wild.
                let wild = rng.below(6) == 0;
                let spread = if wild { 1.0 } else { 0.3 * l };
                let y0 = if foot_right { -biped.l7 } else { biped.l2 };
                let p = [
                    x + l + rng.uniform(-spread, spread),
                    y0 + rng.uniform(-spread, spread),
                ];
                let p = if rng.below(40) == 0 {
                    [Real::NAN, p[1]]
                } else {
                    p
                };
                match s.push_step(p) {
                    Ok(()) => {
                        foot_right = !foot_right;
                        x = p[0];
                    }
                    Err(_) => refused += 1,
                }
            }
            match rng.below(60) {
                0 => {
                    let _ = s.stop();
                }
                1 => {
                    s.clear_steps();
                }
                _ => {}
            }
            match s.next() {
                Ok(t) => {
                    ok_ticks += 1;
                    assert!(t.q.iter().chain(&t.qd).chain(&t.qdd).all(|v| v.is_finite()));
                }
                Err(e) => {
                    faults += 1;
                    assert_eq!(s.fault(), Some(e));
                    assert_eq!(s.next(), Err(e), "run {run}: the fault is kept");
                    eprintln!("run {run}: {e}");
                    break;
                }
            }
            if s.phase() == PlannerPhase::Standing && s.queued_steps() == 0 {
                foot_right = true;
            }
        }
    }
    eprintln!("{ok_ticks} ticks, {faults} faults, {refused} steps refused");
    assert!(ok_ticks > 1000 && refused > 0);
}

#[test]
fn a_pitched_torso_streams_by_the_reference_route_and_agrees_too() {
    // A leaning torso leaves the fast route of the torso correction (the batch planner's rule): every
    // sample goes by the reference route (full leg IK and CoM by forward kinematics), in both planners.
    let biped = Biped11Params::default();
    let params = WalkParams {
        steps: 2,
        torso_pitch: 0.1,
        ..WalkParams::for_biped(&biped)
    };
    let mut batch = GaitPlanner::new(&biped).unwrap();
    let plan = batch.plan_walk(&params).unwrap().clone();
    let steps: Vec<[Real; 2]> = plan.task.footsteps[2..2 + params.steps]
        .iter()
        .map(|f| f.position)
        .collect();
    let mut stream = stream_of(&biped, &params, &steps);
    let (mut d, mut tail) = (Diff::default(), Diff::default());
    for i in 0..plan.len() {
        let s = stream.next().unwrap();
        compare(
            &s,
            &plan.sample(i).unwrap(),
            if i + TAIL >= plan.len() {
                &mut tail
            } else {
                &mut d
            },
        );
    }
    let st = stream.stats();
    eprintln!("pitched: {d:?}; {st:?}");
    assert_eq!(st.fast_evaluations, 0);
    assert_eq!(st.fallbacks, st.corrected);
    assert!(st.max_evaluations <= MAX_COM_ITERATIONS);
    assert!(
        d.q <= AGREEMENT.q
            && d.qd <= AGREEMENT.qd
            && d.qdd <= AGREEMENT.qdd
            && d.torso <= AGREEMENT.torso
    );
}
