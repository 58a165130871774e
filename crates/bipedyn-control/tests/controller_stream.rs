//! The walking controller on the streaming gait planner (`StreamedWalk`): the stream's samples are the
//! commands at its sample times, the feedforward torques agree with the batch plan's, no allocation per
//! tick, bounded work (a tick too far ahead of the stream is a fault).

use bipedyn_control::controller::{
    ControllerOptions, Fault, State, StreamedWalk, TickInput, WalkingController, MAX_PULLS_PER_TICK,
};
use bipedyn_core::gait::dynamics::plan;
use bipedyn_core::gait::plan::WalkParams;
use bipedyn_core::gait::stream::{StreamOptions, StreamingPlanner};
use bipedyn_core::gait::walk::NQ;
use bipedyn_core::math::Real;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::testing::{count_allocations, CountingAllocator};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

/// The servo robot's stream with the footsteps of the batch plan of `params` queued and a stop requested.
fn stream(biped: &Biped11Params, params: &WalkParams, steps: &[[Real; 2]]) -> StreamingPlanner {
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
fn streamed_commands_are_the_stream_and_the_torques_the_batch_plans() {
    let biped = Biped11Params::servo_robot();
    let params = WalkParams {
        steps: 3,
        ..WalkParams::for_biped(&biped)
    };
    let walk = plan(&biped, &params).unwrap();
    let steps: Vec<[Real; 2]> = walk.plan.task.footsteps[2..2 + params.steps]
        .iter()
        .map(|f| f.position)
        .collect();
    let source = StreamedWalk::new(stream(&biped, &params, &steps)).unwrap();
    let mut twin = stream(&biped, &params, &steps);
    let mut c =
        WalkingController::with_source(&biped, source, &ControllerOptions::default()).unwrap();
    c.request_start().unwrap();
    let (mut dtau, mut tau_scale): (Real, Real) = (0.0, 0.0);
    for i in 0..walk.plan.len() - 10 {
        let s = twin.next().unwrap();
        assert_eq!(s.time, walk.plan.task.time[i]);
        let out = *c.tick(&TickInput::new(s.time, s.q, s.qd));
        assert_eq!(out.state, State::Walking);
        assert_eq!(out.position, s.q, "sample {i}");
        assert_eq!(out.velocity, s.qd, "sample {i}");
        assert_eq!(out.support, walk.plan.task.support[i]);
        for j in 0..NQ {
            dtau = dtau.max((out.torque[j] - walk.dynamics.torque[i][j]).abs());
            tau_scale = tau_scale.max(walk.dynamics.torque[i][j].abs());
        }
    }
    // The stream reproduces the batch plan to the torso correction's tolerance (angles ~1e-9 rad, the
    // spline's accelerations ~1e-4 rad/s²): the torques agree to far below a servo's resolution.
    eprintln!("streamed vs batch feedforward: max |Δτ| {dtau:.2e} N·m of {tau_scale:.3} N·m");
    assert!(dtau < 1e-4 * tau_scale, "{dtau} N·m");
}

#[test]
fn a_streamed_walk_allocates_nothing_per_tick_and_a_tick_too_far_ahead_is_a_fault() {
    let biped = Biped11Params::servo_robot();
    let params = WalkParams::for_biped(&biped);
    let planner = StreamingPlanner::new(&biped, &params, &StreamOptions::default()).unwrap();
    let source = StreamedWalk::new(planner).unwrap();
    let options = ControllerOptions {
        max_tick_interval: 0.1,
        ..ControllerOptions::default()
    };
    let mut c = WalkingController::with_source(&biped, source, &options).unwrap();
    c.request_start().unwrap();
    let mut k_step = 0;
    let mut push = |c: &mut WalkingController<StreamedWalk>| {
        let p = c.source_mut().planner_mut();
        while p.queued_steps() < 4 {
            k_step += 1;
            let y = if k_step % 2 == 1 { -biped.l7 } else { biped.l2 };
            p.push_step([k_step as Real * params.step_length, y])
                .unwrap();
        }
    };
    push(&mut c);
    let dt = 0.005;
    let (n, ()) = count_allocations(|| {
        for k in 0..20_000 {
            push(&mut c);
            let q = c.output().position;
            let out = c.tick(&TickInput::new(k as Real * dt, q, [0.0; NQ]));
            assert_eq!(out.state, State::Walking, "tick {k}");
        }
    });
    assert_eq!(n, 0, "{n} allocations");
    assert!(k_step > 100, "{k_step} steps walked");
    // The next tick asks for a walk time more than MAX_PULLS_PER_TICK stream samples ahead.
    let t = 20_000.0 * dt + (MAX_PULLS_PER_TICK as Real + 1.5) * dt;
    let q = c.output().position;
    let out = c.tick(&TickInput::new(t, q, [0.0; NQ]));
    assert_eq!(out.state, State::Fault(Fault::Reference));
    assert!(
        c.source().stream_fault().is_none(),
        "the planner itself did not fail"
    );
}
