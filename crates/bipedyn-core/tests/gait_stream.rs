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
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, Real::max)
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
    d.torso = d
        .torso
        .max(max_abs(s.torso.translation.as_slice(), b.torso.translation.as_slice()));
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
        assert!(d.torso <= AGREEMENT.torso, "{}: torso {:e}", biped.name, d.torso);
        assert!(d.torso_velocity <= AGREEMENT.qd && d.torso_acceleration <= AGREEMENT.qdd);
        // At the end: the angles as everywhere, the derivatives within the batch spline's end effect.
        assert!(tail.q <= AGREEMENT.q && tail.torso <= AGREEMENT.torso, "{tail:?}");
        assert!(tail.qd <= 10.0 * AGREEMENT.qd && tail.qdd <= 10.0 * AGREEMENT.qdd, "{tail:?}");
        // Then standing where the walk ended, for as long as asked, the CoM settling (the batch plan ends
        // while it still moves by a few 1e-4 rad in the joints).
        let last = plan.sample(plan.len() - 1).unwrap();
        assert_eq!(stream.phase(), PlannerPhase::Standing);
        let mut s = last;
        for _ in 0..1000 {
            s = stream.next().unwrap();
            assert_eq!(s.support, Support::Double);
            assert_eq!((s.left_sole, s.right_sole), (last.left_sole, last.right_sole));
            assert!(max_abs(&s.q, &last.q) < 1e-3, "{:?} vs {:?}", s.q, last.q);
        }
        assert!(max_abs(&s.qd, &[0.0; 11]) < 1e-5, "still moving: {:?}", s.qd);
        let st = stream.stats();
        assert!(st.max_evaluations <= 2 * MAX_COM_ITERATIONS);
        assert!(st.worst_com_error < 1e-9);
    }
}
