//! Hybrid dynamical systems: modes with their own continuous dynamics, guards, reset (impact) maps, and the
//! step loop that integrates them, locates events and reports why it stopped.
//!
//! A [`HybridSystem`] has discrete modes (for walkers: single stance, double stance, controller phases). In
//! each mode the state obeys `x' = f(mode, t, x)` until an *active* crossing of a *terminal* guard; then the
//! system's [`reset`](HybridSystem::reset) either jumps (new mode and state, e.g. heel strike) or stops the
//! simulation with a typed reason (e.g. a fall). [`simulate`] returns the trajectory (per step, dense, or
//! sampled at given times), the mode sequence and every event with its time.
//!
//! The same loop ([`run`]) drives the stride maps of [`crate::stride`], for plain states and for the
//! augmented state of the variational equations ([`crate::variational`]), with no allocation.

use alloc::vec::Vec;

use crate::error::{check_state, finite, Error, Result};
use crate::event::{brent, hermite_extrema, hermite_value, Direction, EventOptions, GuardSpec};
use crate::math::{SMat, SVec};
use crate::ode::{eval_raw, Integrator, Method, OdeOptions, OdeState, OdeSystem, Stats};

/// Largest number of guards of one mode.
pub const MAX_GUARDS: usize = 8;

/// What a terminal event does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transition<M, S, const N: usize> {
    /// Continue in `mode` from `x` (e.g. the post-impact state). `section = true` marks a crossing of the
    /// Poincaré section (a heel strike for walkers): [`run`] can stop after a given number of those.
    Jump {
        /// The new mode.
        mode: M,
        /// The state right after the event.
        x: SVec<N>,
        /// Whether this jump ends one period of the return map.
        section: bool,
    },
    /// Stop with this reason (e.g. a fall).
    Stop(S),
}

/// A hybrid dynamical system with fixed-size state.
///
/// Optional derivative information (`rhs_jacobian`, `guard_gradient`, `reset_jacobian`) enables the
/// variational equations with saltation matrices ([`crate::variational`]).
pub trait HybridSystem<const N: usize>: Send + Sync {
    /// Discrete mode.
    type Mode: Copy + PartialEq + core::fmt::Debug + Send + Sync + 'static;
    /// Reason of a stop requested by a reset (e.g. the kind of fall).
    type Stop: Copy + PartialEq + core::fmt::Debug + Send + Sync + 'static;

    /// The vector field `f(mode, t, x)`.
    fn rhs(&self, mode: Self::Mode, t: f64, x: &SVec<N>) -> SVec<N>;
    /// Number of guards of `mode` (≤ [`MAX_GUARDS`]).
    fn guard_count(&self, mode: Self::Mode) -> usize;
    /// Direction, terminal flag and name of guard `i` of `mode`.
    fn guard_spec(&self, mode: Self::Mode, i: usize) -> GuardSpec;
    /// The value of guard `i`.
    fn guard(&self, mode: Self::Mode, i: usize, t: f64, x: &SVec<N>) -> f64;
    /// `∂g_i/∂x` (the guards are taken as time-independent when this is used for saltation).
    fn guard_gradient(
        &self,
        _mode: Self::Mode,
        _i: usize,
        _t: f64,
        _x: &SVec<N>,
    ) -> Option<SVec<N>> {
        None
    }
    /// `dg_i/dt` along the flow, given `f = f(mode, t, x)`. Default: `∇g·f` if the gradient is known,
    /// otherwise a central difference along `(1, f)`.
    fn guard_rate(&self, mode: Self::Mode, i: usize, t: f64, x: &SVec<N>, f: &SVec<N>) -> f64 {
        if let Some(gr) = self.guard_gradient(mode, i, t, x) {
            return gr.dot(f);
        }
        let d = 1e-7;
        let gp = self.guard(mode, i, t + d, &(x + f * d));
        let gm = self.guard(mode, i, t - d, &(x - f * d));
        (gp - gm) / (2.0 * d)
    }
    /// Per-model rule deciding, at a located crossing, whether the event acts. An inactive crossing is
    /// recorded as [`EventAction::Passed`] and integration goes on (e.g. foot scuffing at mid-stance).
    fn event_active(&self, _mode: Self::Mode, _i: usize, _t: f64, _x: &SVec<N>) -> bool {
        true
    }
    /// The reset of an active terminal crossing of guard `i` at `(t, x⁻)`.
    fn reset(
        &self,
        mode: Self::Mode,
        i: usize,
        t: f64,
        x: &SVec<N>,
    ) -> Transition<Self::Mode, Self::Stop, N>;
    /// `∂f/∂x` in `mode`.
    fn rhs_jacobian(&self, _mode: Self::Mode, _t: f64, _x: &SVec<N>) -> Option<SMat<N>> {
        None
    }
    /// `∂R/∂x⁻` of the jump of guard `i`.
    fn reset_jacobian(
        &self,
        _mode: Self::Mode,
        _i: usize,
        _t: f64,
        _x: &SVec<N>,
    ) -> Option<SMat<N>> {
        None
    }
}

/// A state the loop can carry through a hybrid system: the plain state, or the state with its sensitivity.
pub trait Lifted<const N: usize>: OdeState {
    /// The physical state.
    fn x(&self) -> SVec<N>;
    /// The lifted vector field.
    fn lifted_rhs<H: HybridSystem<N>>(sys: &H, mode: H::Mode, t: f64, y: &Self) -> Self;
    /// Checks that the system provides what this lift needs in `mode` (derivatives for the variational lift).
    fn check_mode<H: HybridSystem<N>>(_sys: &H, _mode: H::Mode, _t: f64, _y: &Self) -> Result<()> {
        Ok(())
    }
    /// The lifted state after `jump` from `(jump.t, y⁻)` (for a section jump, the next period of the return
    /// map starts at the jump: the sensitivity is then that of the Poincaré map, not of the flow).
    fn lifted_jump<H: HybridSystem<N>>(
        sys: &H,
        y: &Self,
        jump: &JumpEvent<H::Mode, N>,
    ) -> Result<Self>;
}

impl<const N: usize> Lifted<N> for SVec<N> {
    #[inline(always)]
    fn x(&self) -> SVec<N> {
        *self
    }
    #[inline(always)]
    fn lifted_rhs<H: HybridSystem<N>>(sys: &H, mode: H::Mode, t: f64, y: &Self) -> Self {
        sys.rhs(mode, t, y)
    }
    #[inline(always)]
    fn lifted_jump<H: HybridSystem<N>>(
        _sys: &H,
        _y: &Self,
        jump: &JumpEvent<H::Mode, N>,
    ) -> Result<Self> {
        Ok(jump.x_plus)
    }
}

/// The vector field of one mode as an [`OdeSystem`] of the lifted state.
pub(crate) struct ModeRhs<'a, H, const N: usize>
where
    H: HybridSystem<N>,
{
    pub sys: &'a H,
    pub mode: H::Mode,
}

impl<'a, H: HybridSystem<N>, Y: Lifted<N>, const N: usize> OdeSystem<Y> for ModeRhs<'a, H, N> {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &Y) -> Y {
        Y::lifted_rhs(self.sys, self.mode, t, y)
    }
}

/// What happened at a located guard crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EventAction {
    /// A terminal crossing that jumped to a new mode/state.
    Jumped,
    /// A terminal crossing that stopped the run.
    Stopped,
    /// A crossing that the model's rule declared inactive (e.g. foot scuffing): integration went on.
    Passed,
    /// A non-terminal crossing, recorded only.
    Recorded,
}

impl EventAction {
    /// The name used in output: `"jumped"`, `"stopped"`, `"passed"` or `"recorded"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            EventAction::Jumped => "jumped",
            EventAction::Stopped => "stopped",
            EventAction::Passed => "passed",
            EventAction::Recorded => "recorded",
        }
    }
}

/// One located event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRecord<M, const N: usize> {
    /// Time of the crossing (on the dense output, to `EventOptions::time_tol`).
    pub t: f64,
    /// Mode in which it happened.
    pub mode: M,
    /// Index of the guard.
    pub guard: usize,
    /// Name of the guard.
    pub name: &'static str,
    /// What it did.
    pub action: EventAction,
    /// The state at the crossing (before any reset).
    pub x: SVec<N>,
}

/// Why the loop stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason<S> {
    /// The end time was reached.
    TimeReached,
    /// The requested number of section crossings (heel strikes) happened.
    SectionsDone,
    /// A reset stopped the run (e.g. a fall).
    Stopped(S),
}

/// Dense output of one accepted step of a recorded trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseSegment<M, const N: usize> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step (an event time if the step was cut there).
    pub t1: f64,
    /// Mode during the step.
    pub mode: M,
    method: Method,
    h: f64,
    y0: SVec<N>,
    r: [SVec<N>; 7],
}

impl<M, const N: usize> DenseSegment<M, N> {
    /// The interpolated state at `t` in `[t0, t1]`.
    pub fn eval(&self, t: f64) -> SVec<N> {
        eval_raw(self.method, self.t0, self.h, &self.y0, &self.r, t)
    }
}

/// Receives what the loop produces (no-op by default).
pub trait Observer<M, const N: usize> {
    /// Whether [`on_step`](Self::on_step) should be called at all.
    fn wants_steps(&self) -> bool {
        false
    }
    /// A mode was entered at `t` with state `x`.
    fn on_mode(&mut self, _t: f64, _mode: M, _x: &SVec<N>) {}
    /// An accepted step covered `[t0, t1]` (`t1` may be an event time inside the step).
    fn on_step(&mut self, _mode: M, _t0: f64, _t1: f64, _view: &mut dyn StepView<M, N>) {}
    /// An event was located.
    fn on_event(&mut self, _e: &EventRecord<M, N>) {}
    /// An error the observer ran into (e.g. it could not store a sample); [`run`] stops with it after the
    /// step that caused it.
    fn take_error(&mut self) -> Option<Error> {
        None
    }
}

/// Access to the dense output of the current step.
pub trait StepView<M, const N: usize> {
    /// The state at `t` in the step.
    fn eval(&mut self, t: f64) -> SVec<N>;
    /// The whole step's dense output, cut at `t1`.
    fn segment(&mut self, mode: M, t1: f64) -> DenseSegment<M, N>;
}

struct View<'a, 'b, H: HybridSystem<N>, Y: Lifted<N>, const N: usize> {
    integ: &'a mut Integrator<Y>,
    rhs: &'a ModeRhs<'b, H, N>,
}

impl<'a, 'b, H: HybridSystem<N>, Y: Lifted<N>, const N: usize> StepView<H::Mode, N>
    for View<'a, 'b, H, Y, N>
{
    fn eval(&mut self, t: f64) -> SVec<N> {
        // the step's end points need no dense output (DOP853's costs 3 evaluations)
        if t == self.integ.t() {
            return self.integ.y().x();
        }
        if t == self.integ.t_old() {
            return self.integ.y_old().x();
        }
        self.integ.dense(self.rhs, t).x()
    }
    fn segment(&mut self, mode: H::Mode, t1: f64) -> DenseSegment<H::Mode, N> {
        let (t0, h, y0, r) = self.integ.raw_dense(self.rhs);
        let method = self.integ.options().method;
        DenseSegment {
            t0,
            t1,
            mode,
            method,
            h,
            y0: y0.x(),
            r: [
                r[0].x(),
                r[1].x(),
                r[2].x(),
                r[3].x(),
                r[4].x(),
                r[5].x(),
                r[6].x(),
            ],
        }
    }
}

/// An observer that records nothing.
pub struct NoObserver;
impl<M, const N: usize> Observer<M, N> for NoObserver {}

/// The end of a [`run`].
#[derive(Clone, Copy, Debug)]
pub struct RunEnd<M, S, Y> {
    /// Why it stopped.
    pub reason: StopReason<S>,
    /// Final time.
    pub t: f64,
    /// Final (lifted) state: after the last jump for `SectionsDone`, at the crossing for `Stopped`.
    pub y: Y,
    /// Final mode.
    pub mode: M,
    /// The lifted state just before the last section jump (valid if `sections > 0`).
    pub y_before_section: Y,
    /// Number of section crossings.
    pub sections: usize,
    /// Number of events located (all actions).
    pub events: usize,
    /// Counters.
    pub stats: Stats,
}

/// Where a [`run`] starts and what ends it.
#[derive(Clone, Copy, Debug)]
pub struct RunSpec<'a, M, Y> {
    /// The mode at the start.
    pub mode: M,
    /// The start time.
    pub t0: f64,
    /// The (lifted) state at the start; every entry finite.
    pub y0: Y,
    /// The end time (after `t0`).
    pub t_end: f64,
    /// Event location options.
    pub events: &'a EventOptions,
    /// Stop after this many section jumps (0 = no limit).
    pub max_sections: usize,
}

/// A jump of the loop as [`Lifted::lifted_jump`] sees it: guard `guard` of mode `from` crossed at `t`, and
/// the reset continues in `to` from `x_plus`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JumpEvent<M, const N: usize> {
    /// The mode before the jump.
    pub from: M,
    /// The index of the guard that crossed.
    pub guard: usize,
    /// The time of the crossing.
    pub t: f64,
    /// The mode after the jump.
    pub to: M,
    /// The state right after the jump.
    pub x_plus: SVec<N>,
    /// Whether the jump ends a period of a return map, whose next period starts at the jump (the
    /// sensitivity is then that of the Poincaré map, not of the flow).
    pub section: bool,
}

/// The hybrid step loop, shared by [`simulate`] and the stride maps.
///
/// Integrates from `(spec.t0, spec.y0)` in `spec.mode` until `spec.t_end`, until `spec.max_sections` section
/// jumps (0 = no limit), or until a reset stops it. `integ` is the (reused) integrator; `obs` receives steps
/// and events.
///
/// The loop is a fixed list of stages, each a method of a private `Runner` holding the state (time, state,
/// mode, counters): *begin phase* (mode entry: integrator restart, guard values and arming), *step* (one
/// accepted integrator step, then every guard walked over it to its first crossing), *locate event* (the
/// earliest crossing: dense state, event counters, the model's activity rule), *apply reset* (jump or stop),
/// and *finish* (the one place a [`RunEnd`] is built).
pub fn run<H, Y, O, const N: usize>(
    sys: &H,
    spec: &RunSpec<'_, H::Mode, Y>,
    integ: &mut Integrator<Y>,
    obs: &mut O,
) -> Result<RunEnd<H::Mode, H::Stop, Y>>
where
    H: HybridSystem<N>,
    Y: Lifted<N>,
    O: Observer<H::Mode, N> + ?Sized,
{
    check_spec(spec)?;
    let mut r = Runner::new(sys, spec, integ, obs);
    r.obs.on_mode(r.t, r.mode, &r.y.x());
    // Bound on the number of phases (each phase ends with a jump): generous but finite.
    let max_phases = r.integ.options().max_steps.max(16);
    for _phase in 0..max_phases {
        r.begin_phase()?;
        loop {
            match r.step()? {
                Next::Step => {}
                Next::Phase => break,
                Next::End(reason) => return Ok(r.finish(reason)),
            }
        }
    }
    Err(Error::MaxSteps {
        max_steps: max_phases,
        t: r.t,
    })
}

/// The checks of a [`RunSpec`]: a finite start time and state, an end after the start.
fn check_spec<M, Y: Lifted<N>, const N: usize>(spec: &RunSpec<'_, M, Y>) -> Result<()> {
    finite("t0", spec.t0)?;
    if !spec.y0.all_finite() {
        // the physical state names the entry; a sensitivity part that is not finite has no index of its own
        check_state("initial state", spec.y0.x().as_slice())?;
        return Err(Error::NonFinite {
            what: "initial state",
            index: 0,
            value: f64::NAN,
        });
    }
    if spec.t_end.is_nan() || spec.t_end <= spec.t0 {
        return Err(Error::InvalidParameter {
            name: "t_end".into(),
            value: spec.t_end,
            reason: "must be after t0",
        });
    }
    Ok(())
}

/// What the loop does after a stage.
enum Next<S> {
    /// Take another step in the same phase.
    Step,
    /// A jump happened: begin a new phase.
    Phase,
    /// The run is over.
    End(StopReason<S>),
}

/// A guard's value, rate and arming (a guard arms once it is farther than `arm_threshold` from zero, so that
/// a run starting on a guard does not stop at once).
#[derive(Clone, Copy)]
struct GuardState {
    g: f64,
    dg: f64,
    armed: bool,
}

const GUARD_ZERO: GuardState = GuardState {
    g: 0.0,
    dg: 0.0,
    armed: false,
};

/// The walk of one guard over the current step: its state at the start and at the end of the step, and where
/// the walk is (`cur` at normalised time `s`).
#[derive(Clone, Copy)]
struct GuardWalk {
    start: GuardState,
    end: GuardState,
    cur: GuardState,
    s: f64,
}

/// The current step: `[ta, ta + h]`.
#[derive(Clone, Copy)]
struct Span {
    ta: f64,
    h: f64,
}

/// A located crossing at `t`, with the upper end of its bracket in normalised time (where the guard's walk
/// resumes if the crossing does not end the phase).
struct Crossing {
    t: f64,
    s_hi: f64,
    g_hi: f64,
}

/// The guard table of the current mode.
struct Phase {
    ng: usize,
    specs: [GuardSpec; MAX_GUARDS],
    /// The walks of the guards over the current step (`start`: the guards at the start of the next step
    /// between steps).
    walks: [GuardWalk; MAX_GUARDS],
    events: usize,
    steps: usize,
}

const PHASE_EMPTY: Phase = Phase {
    ng: 0,
    specs: [GuardSpec {
        name: "",
        direction: Direction::Either,
        terminal: false,
    }; MAX_GUARDS],
    walks: [GuardWalk {
        start: GUARD_ZERO,
        end: GUARD_ZERO,
        cur: GUARD_ZERO,
        s: 0.0,
    }; MAX_GUARDS],
    events: 0,
    steps: 0,
};

/// The state of one [`run`]; its methods are the loop's stages.
struct Runner<'a, H: HybridSystem<N>, Y: Lifted<N>, O: ?Sized, const N: usize> {
    sys: &'a H,
    events: &'a EventOptions,
    t_end: f64,
    max_sections: usize,
    integ: &'a mut Integrator<Y>,
    obs: &'a mut O,
    wants_steps: bool,
    stats0: Stats,
    mode: H::Mode,
    /// Start of the current phase; the final time once the run is over.
    t: f64,
    /// State at the start of the current phase; the final state once the run is over.
    y: Y,
    /// The state just before the last section jump.
    y_before: Y,
    sections: usize,
    n_events: usize,
    /// First step size of the next phase (0: the integrator's own guess).
    h_hint: f64,
    phase: Phase,
}

impl<'a, H, Y, O, const N: usize> Runner<'a, H, Y, O, N>
where
    H: HybridSystem<N>,
    Y: Lifted<N>,
    O: Observer<H::Mode, N> + ?Sized,
{
    fn new(
        sys: &'a H,
        spec: &RunSpec<'a, H::Mode, Y>,
        integ: &'a mut Integrator<Y>,
        obs: &'a mut O,
    ) -> Self {
        Self {
            sys,
            events: spec.events,
            t_end: spec.t_end,
            max_sections: spec.max_sections,
            stats0: integ.stats(),
            integ,
            wants_steps: obs.wants_steps(),
            obs,
            mode: spec.mode,
            t: spec.t0,
            y: spec.y0,
            y_before: spec.y0,
            sections: 0,
            n_events: 0,
            h_hint: 0.0,
            phase: PHASE_EMPTY,
        }
    }

    #[inline(always)]
    fn rhs(&self) -> ModeRhs<'a, H, N> {
        ModeRhs {
            sys: self.sys,
            mode: self.mode,
        }
    }

    /// Stage 1, at each mode entry: restarts the integrator at `(t, y)` and reads the guards there.
    fn begin_phase(&mut self) -> Result<()> {
        Y::check_mode(self.sys, self.mode, self.t, &self.y)?;
        let rhs = self.rhs();
        self.integ
            .reset(&rhs, self.t, &self.y, self.t_end, self.h_hint);
        let ng = self.sys.guard_count(self.mode);
        if ng > MAX_GUARDS {
            return Err(Error::InvalidParameter {
                name: "HybridSystem::guard_count".into(),
                value: ng as f64,
                reason: "more than MAX_GUARDS",
            });
        }
        // (the entries past `ng` are never read)
        self.phase.ng = ng;
        self.phase.events = 0;
        self.phase.steps = 0;
        let x = self.y.x();
        let f = self.integ.f().x();
        for i in 0..ng {
            self.phase.specs[i] = self.sys.guard_spec(self.mode, i);
            let g = self.sys.guard(self.mode, i, self.t, &x);
            self.phase.walks[i].start = GuardState {
                g,
                dg: self.sys.guard_rate(self.mode, i, self.t, &x, &f),
                armed: g.abs() > self.events.arm_threshold,
            };
        }
        Ok(())
    }

    /// Stage 2: one accepted step, every guard walked over it, and the crossings in time order until one
    /// ends the phase.
    fn step(&mut self) -> Result<Next<H::Stop>> {
        if self.integ.t() >= self.t_end {
            self.t = self.integ.t();
            self.y = *self.integ.y();
            return Ok(Next::End(StopReason::TimeReached));
        }
        if let Some(e) = self.obs.take_error() {
            return Err(e);
        }
        self.phase.steps += 1;
        let max_steps = self.integ.options().max_steps;
        if self.phase.steps > max_steps {
            return Err(Error::MaxSteps {
                max_steps,
                t: self.integ.t(),
            });
        }
        let rhs = self.rhs();
        self.integ.step(&rhs, self.t_end)?;
        let ta = self.integ.t_old();
        let tb = self.integ.t();
        let span = Span { ta, h: tb - ta };
        let ng = self.phase.ng;
        self.start_walks(tb);
        let mut cand: [Option<Crossing>; MAX_GUARDS] = Default::default();
        for i in 0..ng {
            let ctx = self.guard_ctx(i, span);
            cand[i] = next_crossing(&ctx, self.integ, &mut self.phase.walks[i]);
        }
        while let Some(i) = earliest(&cand[..ng]) {
            let Some(c) = cand[i].take() else { break };
            if let Some(next) = self.locate_event(i, c.t, span)? {
                return Ok(next);
            }
            // continue this guard's walk after the bracket
            let ctx = self.guard_ctx(i, span);
            let w = &mut self.phase.walks[i];
            w.s = c.s_hi;
            w.cur.g = c.g_hi;
            cand[i] = next_crossing(&ctx, self.integ, w);
        }
        if self.wants_steps {
            self.observe_step(ta, tb);
        }
        for w in &mut self.phase.walks[..ng] {
            w.start = GuardState {
                g: w.end.g,
                dg: w.end.dg,
                armed: w.cur.armed,
            };
        }
        Ok(Next::Step)
    }

    /// Starts the guards' walks over the step just taken, which ends at `tb`.
    fn start_walks(&mut self, tb: f64) {
        let xb = self.integ.y().x();
        let fb = self.integ.f().x();
        let (sys, mode) = (self.sys, self.mode);
        for (i, w) in self.phase.walks[..self.phase.ng].iter_mut().enumerate() {
            w.end = GuardState {
                g: sys.guard(mode, i, tb, &xb),
                dg: sys.guard_rate(mode, i, tb, &xb, &fb),
                armed: false,
            };
            w.cur = w.start;
            w.s = 0.0;
        }
    }

    /// What [`next_crossing`] needs to know of guard `i` over the step `span`.
    #[inline(always)]
    fn guard_ctx(&self, i: usize, span: Span) -> GuardCtx<'a, H, N> {
        GuardCtx {
            rhs: self.rhs(),
            i,
            direction: self.phase.specs[i].direction,
            arm_threshold: self.events.arm_threshold,
            time_tol: self.events.time_tol,
            span,
        }
    }

    /// Stage 3: the crossing of guard `i` at `te` — its state, the event counters, and the model's rule;
    /// an active terminal crossing goes on to [`apply_reset`](Self::apply_reset), any other is recorded
    /// (`None`: the step goes on).
    fn locate_event(&mut self, i: usize, te: f64, span: Span) -> Result<Option<Next<H::Stop>>> {
        let ye = self.integ.dense(&self.rhs(), te);
        let xe = ye.x();
        self.n_events += 1;
        self.phase.events += 1;
        if self.phase.events > self.events.max_events_per_phase {
            return Err(Error::TooManyEvents {
                max_events: self.events.max_events_per_phase,
                t: te,
            });
        }
        let active = self.sys.event_active(self.mode, i, te, &xe);
        let terminal = self.phase.specs[i].terminal;
        if terminal && active {
            if self.wants_steps {
                self.observe_step(span.ta, te);
            }
            return self.apply_reset(i, te, ye, span.h).map(Some);
        }
        let action = if terminal {
            EventAction::Passed
        } else {
            EventAction::Recorded
        };
        self.record(i, te, xe, action);
        Ok(None)
    }

    /// Stage 4: the reset of an active terminal crossing of guard `i` at `(te, ye)`: a jump into a new phase
    /// (or the end, after the last section), or a stop.
    fn apply_reset(&mut self, i: usize, te: f64, ye: Y, h: f64) -> Result<Next<H::Stop>> {
        let xe = ye.x();
        match self.sys.reset(self.mode, i, te, &xe) {
            Transition::Jump {
                mode: to,
                x: x_plus,
                section,
            } => {
                self.record(i, te, xe, EventAction::Jumped);
                check_state("post-reset state", x_plus.as_slice())?;
                let jump = JumpEvent {
                    from: self.mode,
                    guard: i,
                    t: te,
                    to,
                    x_plus,
                    section,
                };
                let yp = Y::lifted_jump(self.sys, &ye, &jump)?;
                self.h_hint = self.integ.h_next().max(h * 0.5);
                if section {
                    self.sections += 1;
                    self.y_before = ye;
                }
                self.mode = to;
                self.t = te;
                self.y = yp;
                self.obs.on_mode(self.t, self.mode, &self.y.x());
                if section && self.max_sections > 0 && self.sections >= self.max_sections {
                    return Ok(Next::End(StopReason::SectionsDone));
                }
                Ok(Next::Phase)
            }
            Transition::Stop(s) => {
                self.record(i, te, xe, EventAction::Stopped);
                self.t = te;
                self.y = ye;
                Ok(Next::End(StopReason::Stopped(s)))
            }
        }
    }

    /// Stage 5: the one place a [`RunEnd`] is built.
    fn finish(self, reason: StopReason<H::Stop>) -> RunEnd<H::Mode, H::Stop, Y> {
        RunEnd {
            reason,
            t: self.t,
            y: self.y,
            mode: self.mode,
            y_before_section: self.y_before,
            sections: self.sections,
            events: self.n_events,
            stats: diff(self.integ.stats(), self.stats0),
        }
    }

    /// The observer's view of the step `[ta, t1]` (`t1` may be an event time inside it).
    fn observe_step(&mut self, ta: f64, t1: f64) {
        let rhs = self.rhs();
        let mut v = View {
            integ: &mut *self.integ,
            rhs: &rhs,
        };
        self.obs.on_step(self.mode, ta, t1, &mut v);
    }

    fn record(&mut self, i: usize, t: f64, x: SVec<N>, action: EventAction) {
        self.obs.on_event(&EventRecord {
            t,
            mode: self.mode,
            guard: i,
            name: self.phase.specs[i].name,
            action,
            x,
        });
    }
}

/// Guard `i` of the current mode over the step `span`, for [`next_crossing`].
struct GuardCtx<'a, H: HybridSystem<N>, const N: usize> {
    rhs: ModeRhs<'a, H, N>,
    i: usize,
    direction: Direction,
    arm_threshold: f64,
    time_tol: f64,
    span: Span,
}

/// Continues the walk `w` of guard `ctx.i` over the step from `(w.s, w.cur.g)` and returns the first crossing
/// after it, located to `time_tol`, with its bracket in normalised time.
fn next_crossing<H, Y, const N: usize>(
    ctx: &GuardCtx<'_, H, N>,
    integ: &mut Integrator<Y>,
    w: &mut GuardWalk,
) -> Option<Crossing>
where
    H: HybridSystem<N>,
    Y: Lifted<N>,
{
    let Span { ta, h } = ctx.span;
    let (sys, mode, i, rhs) = (ctx.rhs.sys, ctx.rhs.mode, ctx.i, &ctx.rhs);
    let (g0, d0, g1, d1) = (w.start.g, w.start.dg * h, w.end.g, w.end.dg * h);
    let (n, crit) = hermite_extrema(g0, d0, g1, d1);
    let mut pts = [1.0f64; 3];
    let mut np = 0;
    for &s in &crit[..n] {
        if s > w.s {
            pts[np] = s;
            np += 1;
        }
    }
    pts[np] = 1.0;
    np += 1;
    let thr = ctx.arm_threshold;
    let cur = &mut w.cur;
    for &s in &pts[..np] {
        if s <= w.s {
            continue;
        }
        let gk = if s < 1.0 {
            let p = hermite_value(g0, d0, g1, d1, s);
            // Check the true guard at an interior extremum of the cubic if the cubic predicts a sign change,
            // or an approach to zero closer than both ends (the cubic is only 3rd order over a long step).
            let interesting = if cur.armed {
                (p > 0.0) != (cur.g > 0.0) || p == 0.0 || p.abs() < cur.g.abs().min(g1.abs())
            } else {
                p.abs() > thr
            };
            if !interesting {
                continue;
            }
            let t = ta + s * h;
            let x = integ.dense(rhs, t).x();
            sys.guard(mode, i, t, &x)
        } else {
            g1
        };
        if !cur.armed {
            if gk.abs() > thr {
                cur.armed = true;
            }
            cur.g = gk;
            w.s = s;
            continue;
        }
        if ctx.direction.crosses(cur.g, gk) {
            let (s_lo, g_lo) = (w.s, cur.g);
            let f = |t: f64| {
                let x = integ.dense(rhs, t).x();
                sys.guard(mode, i, t, &x)
            };
            let te = brent(f, ta + s_lo * h, g_lo, ta + s * h, gk, ctx.time_tol);
            let te = te.clamp(ta + s_lo * h, ta + s * h);
            cur.g = gk;
            w.s = s;
            return Some(Crossing {
                t: te,
                s_hi: s,
                g_hi: gk,
            });
        }
        cur.g = gk;
        w.s = s;
    }
    None
}

/// The guard whose crossing comes first (the lower index on a tie).
fn earliest(cand: &[Option<Crossing>]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, c) in cand.iter().enumerate() {
        if let Some(c) = c {
            if best.is_none_or(|(_, tb)| c.t < tb) {
                best = Some((i, c.t));
            }
        }
    }
    best.map(|(i, _)| i)
}

fn diff(a: Stats, b: Stats) -> Stats {
    Stats {
        steps: a.steps - b.steps,
        rejected: a.rejected - b.rejected,
        rhs_evals: a.rhs_evals - b.rhs_evals,
    }
}

/// What [`simulate`] records.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Output {
    /// Only events, modes and the final state.
    None,
    /// The state at the end of every accepted step, plus both sides of every jump.
    #[default]
    Steps,
    /// The dense output of every step (see [`HybridTrajectory::segments`]), plus `Steps` samples.
    Dense,
    /// The state at the given times (sorted ascending), plus both sides of every jump.
    Times(Vec<f64>),
    /// The state every `dt` (> 0) from time 0 (the times `k · dt` reached), plus both sides of every jump;
    /// unlike [`Output::Times`] no list of times is stored up front.
    Every(f64),
}

/// Options of [`simulate`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Integrator options.
    pub ode: OdeOptions,
    /// Event location options.
    pub events: EventOptions,
    /// What to record.
    pub output: Output,
    /// Stop after this many section jumps (0 = no limit).
    pub max_sections: usize,
    /// Most samples recorded (states and times; default [`MAX_SAMPLES`]): one more is
    /// [`Error::TooLarge`], as is an allocation the system refuses.
    pub max_samples: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            ode: OdeOptions::default(),
            events: EventOptions::default(),
            output: Output::default(),
            max_sections: 0,
            max_samples: MAX_SAMPLES,
        }
    }
}

/// The default bound on the samples one recording holds: 20 million (about 1 GB for a 4-state walker with
/// its times and modes) — beyond it a recording is an error, never silently cut.
pub const MAX_SAMPLES: usize = 20_000_000;

/// The result of [`simulate`].
#[derive(Clone, Debug)]
pub struct HybridTrajectory<M, S, const N: usize> {
    /// Sample times (see [`Output`]); a jump appears twice, before and after.
    pub t: Vec<f64>,
    /// Sampled states.
    pub x: Vec<SVec<N>>,
    /// Mode of each sample.
    pub mode: Vec<M>,
    /// Dense output per step (with [`Output::Dense`]).
    pub segments: Vec<DenseSegment<M, N>>,
    /// Mode sequence: `(entry time, mode)`.
    pub modes: Vec<(f64, M)>,
    /// Every located event.
    pub events: Vec<EventRecord<M, N>>,
    /// Why the loop stopped.
    pub stop: StopReason<S>,
    /// Final time.
    pub t_final: f64,
    /// Final state.
    pub x_final: SVec<N>,
    /// Number of section jumps.
    pub sections: usize,
    /// Counters.
    pub stats: Stats,
}

impl<M: Copy, S, const N: usize> HybridTrajectory<M, S, N> {
    /// The state at `t` from the dense segments (with [`Output::Dense`]); `None` outside the recorded span.
    /// At a jump time the post-jump segment is used.
    pub fn eval(&self, t: f64) -> Option<SVec<N>> {
        let idx = self.segments.partition_point(|s| s.t1 < t);
        let mut best = None;
        for s in &self.segments[idx.saturating_sub(1)..] {
            if s.t0 > t {
                break;
            }
            if t <= s.t1 {
                best = Some(s.eval(t));
            }
        }
        best
    }
}

pub(crate) struct Recorder<M, const N: usize> {
    output: Output,
    next_time: usize,
    max_samples: usize,
    error: Option<Error>,
    t: Vec<f64>,
    x: Vec<SVec<N>>,
    mode: Vec<M>,
    segments: Vec<DenseSegment<M, N>>,
    modes: Vec<(f64, M)>,
    events: Vec<EventRecord<M, N>>,
    /// Ignore the next `on_mode` (a run continuing where the previous one stopped).
    pub(crate) skip_mode_once: bool,
}

impl<M: Copy, const N: usize> Observer<M, N> for Recorder<M, N> {
    fn wants_steps(&self) -> bool {
        !matches!(self.output, Output::None)
    }
    fn on_mode(&mut self, t: f64, mode: M, x: &SVec<N>) {
        if self.skip_mode_once {
            self.skip_mode_once = false;
            return;
        }
        if self.error.is_some() {
            return;
        }
        if let Err(e) = crate::error::try_reserve(&mut self.modes, 1, "recorded modes") {
            self.error = Some(e);
            return;
        }
        self.modes.push((t, mode));
        if !matches!(self.output, Output::None) {
            self.sample(t, *x, mode);
        }
    }
    fn on_step(&mut self, mode: M, t0: f64, t1: f64, view: &mut dyn StepView<M, N>) {
        if self.error.is_some() {
            return;
        }
        match &self.output {
            Output::None => {}
            Output::Steps | Output::Dense => {
                if matches!(self.output, Output::Dense) {
                    if let Err(e) =
                        crate::error::try_reserve(&mut self.segments, 1, "dense segments")
                    {
                        self.error = Some(e);
                        return;
                    }
                    self.segments.push(view.segment(mode, t1));
                }
                let x = view.eval(t1);
                self.sample(t1, x, mode);
            }
            Output::Times(ts) => {
                while self.next_time < ts.len() && ts[self.next_time] < t0 {
                    self.next_time += 1;
                }
                let ts_len = ts.len();
                while self.next_time < ts_len {
                    let tt = match &self.output {
                        Output::Times(ts) => ts[self.next_time],
                        _ => break,
                    };
                    if tt > t1 {
                        break;
                    }
                    let x = view.eval(tt);
                    if !self.sample(tt, x, mode) {
                        return;
                    }
                    self.next_time += 1;
                }
            }
            &Output::Every(dt) => {
                // The k-th sample time is k·dt (a product, not a running sum: no drift over long runs).
                while (self.next_time as f64) * dt < t0 {
                    self.next_time += 1;
                }
                while (self.next_time as f64) * dt <= t1 {
                    let tt = self.next_time as f64 * dt;
                    let x = view.eval(tt);
                    if !self.sample(tt, x, mode) {
                        return;
                    }
                    self.next_time += 1;
                }
            }
        }
    }
    fn on_event(&mut self, e: &EventRecord<M, N>) {
        if self.error.is_some() {
            return;
        }
        if let Err(err) = crate::error::try_reserve(&mut self.events, 1, "recorded events") {
            self.error = Some(err);
            return;
        }
        self.events.push(*e);
        if matches!(e.action, EventAction::Jumped | EventAction::Stopped)
            && !matches!(self.output, Output::None)
        {
            // the pre-jump side (the post-jump side comes with on_mode)
            if self.t.last() != Some(&e.t)
                || matches!(self.output, Output::Times(_) | Output::Every(_))
            {
                self.sample(e.t, e.x, e.mode);
            }
        }
    }
    fn take_error(&mut self) -> Option<Error> {
        self.error.take()
    }
}

/// Simulates `sys` from `(t0, x0)` in `mode0` until `t_end`, a stop, or `opts.max_sections` section jumps.
pub fn simulate<H: HybridSystem<N>, const N: usize>(
    sys: &H,
    mode0: H::Mode,
    t0: f64,
    x0: &SVec<N>,
    t_end: f64,
    opts: &SimOptions,
) -> Result<HybridTrajectory<H::Mode, H::Stop, N>> {
    opts.events.validate()?;
    if let Output::Times(ts) = &opts.output {
        if ts
            .windows(2)
            .any(|w| w[0].is_nan() || w[1].is_nan() || w[0] > w[1])
        {
            return Err(Error::InvalidParameter {
                name: "Output::Times".into(),
                value: f64::NAN,
                reason: "times must be sorted ascending",
            });
        }
    }
    if let Output::Every(dt) = opts.output {
        crate::error::positive("Output::Every", dt)?;
    }
    let mut integ = Integrator::<SVec<N>>::new(opts.ode)?;
    let mut rec = Recorder::new(opts.output.clone(), opts.max_samples);
    let spec = RunSpec {
        mode: mode0,
        t0,
        y0: *x0,
        t_end,
        events: &opts.events,
        max_sections: opts.max_sections,
    };
    let end = run(sys, &spec, &mut integ, &mut rec)?;
    rec.check()?;
    Ok(rec.finish(end.reason, end.t, end.y.x(), end.sections, end.stats))
}

impl<M: Copy, const N: usize> Recorder<M, N> {
    pub(crate) fn new(output: Output, max_samples: usize) -> Self {
        Self {
            output,
            next_time: 0,
            max_samples,
            error: None,
            t: Vec::new(),
            x: Vec::new(),
            mode: Vec::new(),
            segments: Vec::new(),
            modes: Vec::new(),
            events: Vec::new(),
            skip_mode_once: false,
        }
    }
    /// Records one sample; false (and the error kept for [`Observer::take_error`]) when it cannot.
    fn sample(&mut self, t: f64, x: SVec<N>, mode: M) -> bool {
        if self.t.len() >= self.max_samples {
            self.error = Some(Error::TooLarge {
                what: "recorded samples (SimOptions::max_samples)",
                requested: self.t.len() + 1,
                limit: Some(self.max_samples),
            });
            return false;
        }
        let r = crate::error::try_reserve(&mut self.t, 1, "recorded samples")
            .and_then(|_| crate::error::try_reserve(&mut self.x, 1, "recorded samples"))
            .and_then(|_| crate::error::try_reserve(&mut self.mode, 1, "recorded samples"));
        if let Err(e) = r {
            self.error = Some(e);
            return false;
        }
        self.t.push(t);
        self.x.push(x);
        self.mode.push(mode);
        true
    }
    /// The error of the last event or mode entry, which [`run`] had no step left to report.
    pub(crate) fn check(&mut self) -> Result<()> {
        match self.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
    pub(crate) fn finish<S>(
        self,
        stop: StopReason<S>,
        t_final: f64,
        x_final: SVec<N>,
        sections: usize,
        stats: Stats,
    ) -> HybridTrajectory<M, S, N> {
        HybridTrajectory {
            t: self.t,
            x: self.x,
            mode: self.mode,
            segments: self.segments,
            modes: self.modes,
            events: self.events,
            stop,
            t_final,
            x_final,
            sections,
            stats,
        }
    }
}
