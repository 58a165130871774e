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

use crate::error::{Error, Result};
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
    /// The lifted state after the jump of guard `i` from `mode` at `(t, y⁻)` to `(mode_to, x⁺)`. `section`:
    /// the jump ends a period of a return map, whose next period starts at the jump (the sensitivity is then
    /// that of the Poincaré map, not of the flow).
    #[allow(clippy::too_many_arguments)]
    fn lifted_jump<H: HybridSystem<N>>(
        sys: &H,
        mode: H::Mode,
        i: usize,
        t: f64,
        y: &Self,
        mode_to: H::Mode,
        x_plus: &SVec<N>,
        section: bool,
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
        _mode: H::Mode,
        _i: usize,
        _t: f64,
        _y: &Self,
        _mode_to: H::Mode,
        x_plus: &SVec<N>,
        _section: bool,
    ) -> Result<Self> {
        Ok(*x_plus)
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

#[derive(Clone, Copy)]
struct GuardState {
    g: f64,
    dg: f64,
    armed: bool,
}

struct Bracket {
    s_hi: f64,
    g_hi: f64,
}

/// The hybrid step loop, shared by [`simulate`] and the stride maps.
///
/// Integrates from `(t0, y0)` in `mode0` until `t_end`, until `max_sections` section jumps (0 = no limit),
/// or until a reset stops it. `integ` is the (reused) integrator; `obs` receives steps and events.
#[allow(clippy::too_many_arguments)]
pub fn run<H, Y, O, const N: usize>(
    sys: &H,
    mode0: H::Mode,
    t0: f64,
    y0: &Y,
    t_end: f64,
    events: &EventOptions,
    max_sections: usize,
    integ: &mut Integrator<Y>,
    obs: &mut O,
) -> Result<RunEnd<H::Mode, H::Stop, Y>>
where
    H: HybridSystem<N>,
    Y: Lifted<N>,
    O: Observer<H::Mode, N> + ?Sized,
{
    if !y0.all_finite() {
        let x = y0.x();
        let (index, value) = x
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
            .map(|(i, v)| (i, *v))
            .unwrap_or((0, f64::NAN));
        return Err(Error::NonFinite {
            what: "initial state",
            index,
            value,
        });
    }
    if t_end.is_nan() || t_end <= t0 {
        return Err(Error::InvalidParameter {
            name: "t_end".into(),
            value: t_end,
            reason: "must be after t0",
        });
    }
    let stats0 = integ.stats();
    let mut mode = mode0;
    let mut t = t0;
    let mut y = *y0;
    let mut y_before = *y0;
    let mut sections = 0usize;
    let mut n_events = 0usize;
    let mut h_hint = 0.0;
    let max_steps = integ.options().max_steps;
    let wants = obs.wants_steps();
    obs.on_mode(t, mode, &y.x());
    // Bound on the number of phases (each phase ends with a jump): generous but finite.
    let max_phases = max_steps.max(16);
    for _phase in 0..max_phases {
        Y::check_mode(sys, mode, t, &y)?;
        let rhs = ModeRhs { sys, mode };
        integ.reset(&rhs, t, &y, t_end, h_hint);
        let ng = sys.guard_count(mode);
        if ng > MAX_GUARDS {
            return Err(Error::InvalidParameter {
                name: "HybridSystem::guard_count".into(),
                value: ng as f64,
                reason: "more than MAX_GUARDS",
            });
        }
        let mut gs = [GuardState {
            g: 0.0,
            dg: 0.0,
            armed: false,
        }; MAX_GUARDS];
        let mut specs = [GuardSpec {
            name: "",
            direction: Direction::Either,
            terminal: false,
        }; MAX_GUARDS];
        {
            let x = y.x();
            let f = integ.f().x();
            for i in 0..ng {
                specs[i] = sys.guard_spec(mode, i);
                let g = sys.guard(mode, i, t, &x);
                gs[i] = GuardState {
                    g,
                    dg: sys.guard_rate(mode, i, t, &x, &f),
                    armed: g.abs() > events.arm_threshold,
                };
            }
        }
        let mut phase_events = 0usize;
        let mut steps = 0usize;
        'steps: loop {
            if integ.t() >= t_end {
                return Ok(RunEnd {
                    reason: StopReason::TimeReached,
                    t: integ.t(),
                    y: *integ.y(),
                    mode,
                    y_before_section: y_before,
                    sections,
                    events: n_events,
                    stats: diff(integ.stats(), stats0),
                });
            }
            if let Some(e) = obs.take_error() {
                return Err(e);
            }
            steps += 1;
            if steps > max_steps {
                return Err(Error::MaxSteps {
                    max_steps,
                    t: integ.t(),
                });
            }
            integ.step(&rhs, t_end)?;
            let ta = integ.t_old();
            let tb = integ.t();
            let h = tb - ta;
            let xb = integ.y().x();
            let fb = integ.f().x();
            let mut end = [GuardState {
                g: 0.0,
                dg: 0.0,
                armed: false,
            }; MAX_GUARDS];
            for i in 0..ng {
                end[i].g = sys.guard(mode, i, tb, &xb);
                end[i].dg = sys.guard_rate(mode, i, tb, &xb, &fb);
            }
            // Walk each guard over the step; `cur` is the walking state (value at s_cur, armed flag).
            let mut cur_s = [0.0f64; MAX_GUARDS];
            let mut cur = gs;
            let mut cand: [Option<(f64, Bracket)>; MAX_GUARDS] = Default::default();
            for i in 0..ng {
                cand[i] = next_crossing(
                    sys,
                    mode,
                    i,
                    &specs[i],
                    events,
                    integ,
                    &rhs,
                    ta,
                    h,
                    &gs[i],
                    &end[i],
                    &mut cur[i],
                    &mut cur_s[i],
                )?;
            }
            loop {
                // earliest candidate
                let mut best: Option<usize> = None;
                for i in 0..ng {
                    if let Some((te, _)) = &cand[i] {
                        if best.is_none_or(|b| {
                            *te < cand[b].as_ref().map(|c| c.0).unwrap_or(f64::INFINITY)
                        }) {
                            best = Some(i);
                        }
                    }
                }
                let Some(i) = best else { break };
                let (te, br) = cand[i].take().unwrap_or((
                    tb,
                    Bracket {
                        s_hi: 1.0,
                        g_hi: 0.0,
                    },
                ));
                let ye = integ.dense(&rhs, te);
                let xe = ye.x();
                n_events += 1;
                phase_events += 1;
                if phase_events > events.max_events_per_phase {
                    return Err(Error::TooManyEvents {
                        max_events: events.max_events_per_phase,
                        t: te,
                    });
                }
                let active = sys.event_active(mode, i, te, &xe);
                if specs[i].terminal && active {
                    if wants {
                        let mut v = View {
                            integ: &mut *integ,
                            rhs: &rhs,
                        };
                        obs.on_step(mode, ta, te, &mut v);
                    }
                    match sys.reset(mode, i, te, &xe) {
                        Transition::Jump {
                            mode: m2,
                            x: xp,
                            section,
                        } => {
                            obs.on_event(&EventRecord {
                                t: te,
                                mode,
                                guard: i,
                                name: specs[i].name,
                                action: EventAction::Jumped,
                                x: xe,
                            });
                            if !xp.iter().all(|v| v.is_finite()) {
                                return Err(Error::NonFinite {
                                    what: "post-reset state",
                                    index: 0,
                                    value: f64::NAN,
                                });
                            }
                            let yp = Y::lifted_jump(sys, mode, i, te, &ye, m2, &xp, section)?;
                            h_hint = integ.h_next().max(h * 0.5);
                            if section {
                                sections += 1;
                                y_before = ye;
                            }
                            mode = m2;
                            t = te;
                            y = yp;
                            obs.on_mode(t, mode, &y.x());
                            if section && max_sections > 0 && sections >= max_sections {
                                return Ok(RunEnd {
                                    reason: StopReason::SectionsDone,
                                    t,
                                    y,
                                    mode,
                                    y_before_section: y_before,
                                    sections,
                                    events: n_events,
                                    stats: diff(integ.stats(), stats0),
                                });
                            }
                            break 'steps;
                        }
                        Transition::Stop(s) => {
                            obs.on_event(&EventRecord {
                                t: te,
                                mode,
                                guard: i,
                                name: specs[i].name,
                                action: EventAction::Stopped,
                                x: xe,
                            });
                            return Ok(RunEnd {
                                reason: StopReason::Stopped(s),
                                t: te,
                                y: ye,
                                mode,
                                y_before_section: y_before,
                                sections,
                                events: n_events,
                                stats: diff(integ.stats(), stats0),
                            });
                        }
                    }
                }
                let action = if specs[i].terminal {
                    EventAction::Passed
                } else {
                    EventAction::Recorded
                };
                obs.on_event(&EventRecord {
                    t: te,
                    mode,
                    guard: i,
                    name: specs[i].name,
                    action,
                    x: xe,
                });
                // continue this guard's walk after the bracket
                cur_s[i] = br.s_hi;
                cur[i].g = br.g_hi;
                cand[i] = next_crossing(
                    sys,
                    mode,
                    i,
                    &specs[i],
                    events,
                    integ,
                    &rhs,
                    ta,
                    h,
                    &gs[i],
                    &end[i],
                    &mut cur[i],
                    &mut cur_s[i],
                )?;
            }
            if wants {
                let mut v = View {
                    integ: &mut *integ,
                    rhs: &rhs,
                };
                obs.on_step(mode, ta, tb, &mut v);
            }
            for i in 0..ng {
                gs[i] = GuardState {
                    g: end[i].g,
                    dg: end[i].dg,
                    armed: cur[i].armed,
                };
            }
        }
    }
    Err(Error::MaxSteps {
        max_steps: max_phases,
        t,
    })
}

fn diff(a: Stats, b: Stats) -> Stats {
    Stats {
        steps: a.steps - b.steps,
        rejected: a.rejected - b.rejected,
        rhs_evals: a.rhs_evals - b.rhs_evals,
    }
}

/// Continues the walk of guard `i` over the current step from `(s_cur, cur.g)` and returns the first
/// crossing after it, located to `time_tol`, with its bracket in normalised time.
#[allow(clippy::too_many_arguments)]
fn next_crossing<H, Y, const N: usize>(
    sys: &H,
    mode: H::Mode,
    i: usize,
    spec: &GuardSpec,
    ev: &EventOptions,
    integ: &mut Integrator<Y>,
    rhs: &ModeRhs<'_, H, N>,
    ta: f64,
    h: f64,
    start: &GuardState,
    end: &GuardState,
    cur: &mut GuardState,
    s_cur: &mut f64,
) -> Result<Option<(f64, Bracket)>>
where
    H: HybridSystem<N>,
    Y: Lifted<N>,
{
    let (g0, d0, g1, d1) = (start.g, start.dg * h, end.g, end.dg * h);
    let (n, crit) = hermite_extrema(g0, d0, g1, d1);
    let mut pts = [1.0f64; 3];
    let mut np = 0;
    for &s in &crit[..n] {
        if s > *s_cur {
            pts[np] = s;
            np += 1;
        }
    }
    pts[np] = 1.0;
    np += 1;
    let thr = ev.arm_threshold;
    for &s in &pts[..np] {
        if s <= *s_cur {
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
            *s_cur = s;
            continue;
        }
        if spec.direction.crosses(cur.g, gk) {
            let (s_lo, g_lo) = (*s_cur, cur.g);
            let f = |t: f64| {
                let x = integ.dense(rhs, t).x();
                sys.guard(mode, i, t, &x)
            };
            let tol = ev.time_tol;
            let te = brent(f, ta + s_lo * h, g_lo, ta + s * h, gk, tol);
            let te = te.clamp(ta + s_lo * h, ta + s * h);
            cur.g = gk;
            *s_cur = s;
            return Ok(Some((te, Bracket { s_hi: s, g_hi: gk })));
        }
        cur.g = gk;
        *s_cur = s;
    }
    Ok(None)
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
    let end = run(
        sys,
        mode0,
        t0,
        x0,
        t_end,
        &opts.events,
        opts.max_sections,
        &mut integ,
        &mut rec,
    )?;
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
