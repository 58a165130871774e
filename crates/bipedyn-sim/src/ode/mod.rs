//! Explicit Runge–Kutta integrators over fixed-size states.
//!
//! * [`Method::Rk4`]: classical RK4 with a fixed step; dense output by cubic Hermite interpolation.
//! * [`Method::Dopri5`]: Dormand–Prince 5(4), adaptive, 4th-order dense output.
//! * [`Method::Dop853`]: Hairer's DOP853 8(5,3), adaptive, 7th-order dense output.
//!
//! The state is any [`OdeState`]: every fixed-size nalgebra matrix `SMatrix<f64, R, C>` (so `SVector<f64, N>`
//! for any `N`), and the augmented state of the variational equations ([`crate::variational::Augmented`]).
//! The [`Integrator`] holds all its stages inline: stepping never allocates.
//!
//! Error control (adaptive methods): a step is accepted when the RMS norm of the local error estimate, each
//! component divided by `atol + rtol·max(|y_old|, |y_new|)`, is ≤ 1; the next step is
//! `h·min(fac_max, max(fac_min, 0.9·err^(-1/(q+1))))` with `q` = 4 (DOPRI5) or 7 (DOP853), and is not allowed
//! to grow right after a rejection. The initial step comes from Hairer's `HINIT` heuristic unless given.

mod dop853;
#[rustfmt::skip]
pub mod dop853_tableau;
mod dopri5;
mod rk4;

use crate::error::{Error, Result};
use crate::math::{powf, sqrt};
use nalgebra::SMatrix;

/// A state that the integrators can advance: a vector space with a scaled error norm.
pub trait OdeState: Copy + Send + Sync + core::fmt::Debug + 'static {
    /// Number of scalar components.
    const DIM: usize;
    /// The zero state.
    fn zero() -> Self;
    /// `self += a·x`.
    fn axpy(&mut self, a: f64, x: &Self);
    /// `self *= a`.
    fn scale_by(&mut self, a: f64);
    /// `Σ_i (v_i / (atol + rtol·max(|y0_i|, |y1_i|)))²`.
    fn scaled_sq_sum(v: &Self, y0: &Self, y1: &Self, rtol: f64, atol: f64) -> f64;
    /// Whether every component is finite.
    fn all_finite(&self) -> bool;
}

impl<const R: usize, const C: usize> OdeState for SMatrix<f64, R, C> {
    const DIM: usize = R * C;
    #[inline(always)]
    fn zero() -> Self {
        Self::zeros()
    }
    #[inline(always)]
    fn axpy(&mut self, a: f64, x: &Self) {
        for (s, xi) in self.iter_mut().zip(x.iter()) {
            *s += a * xi;
        }
    }
    #[inline(always)]
    fn scale_by(&mut self, a: f64) {
        for s in self.iter_mut() {
            *s *= a;
        }
    }
    #[inline(always)]
    fn scaled_sq_sum(v: &Self, y0: &Self, y1: &Self, rtol: f64, atol: f64) -> f64 {
        let mut acc = 0.0;
        for i in 0..R * C {
            let sc = atol + rtol * y0[i].abs().max(y1[i].abs());
            let e = v[i] / sc;
            acc += e * e;
        }
        acc
    }
    #[inline(always)]
    fn all_finite(&self) -> bool {
        self.iter().all(|v| v.is_finite())
    }
}

#[inline(always)]
pub(crate) fn rms_of<Y: OdeState>(sq_sum: f64) -> f64 {
    sqrt(sq_sum / Y::DIM as f64)
}

/// The right-hand side `y' = f(t, y)` of an ODE.
pub trait OdeSystem<Y> {
    /// Evaluates `f(t, y)`.
    fn rhs(&self, t: f64, y: &Y) -> Y;
}

impl<Y, F: Fn(f64, &Y) -> Y> OdeSystem<Y> for F {
    #[inline(always)]
    fn rhs(&self, t: f64, y: &Y) -> Y {
        self(t, y)
    }
}

/// Which Runge–Kutta method.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Method {
    /// Classical RK4 with the fixed step `h` (> 0); `rtol`/`atol` are ignored.
    Rk4 {
        /// The step size.
        h: f64,
    },
    /// Dormand–Prince 5(4) with error control.
    Dopri5,
    /// DOP853 with error control.
    Dop853,
}

impl Method {
    /// The names accepted by [`Method::from_name`].
    pub const NAMES: [&'static str; 3] = ["dop853", "dopri5", "rk4"];

    /// The method's name: `"rk4"`, `"dopri5"` or `"dop853"`.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
        }
    }

    /// The method named `name`; `h` is the fixed step of `"rk4"` (ignored by the others). RK4 without a step
    /// gets `h = NaN`, which [`OdeOptions::validate`] refuses (the step's rule is checked there only).
    pub fn from_name(
        name: &str,
        h: Option<f64>,
    ) -> core::result::Result<Self, crate::names::UnknownChoice> {
        match name {
            "dop853" => Ok(Method::Dop853),
            "dopri5" => Ok(Method::Dopri5),
            "rk4" => Ok(Method::Rk4 {
                h: h.unwrap_or(f64::NAN),
            }),
            _ => Err(crate::names::UnknownChoice {
                what: "method",
                got: name.into(),
                choices: &Method::NAMES,
            }),
        }
    }

    /// Order of the propagated solution.
    pub fn order(&self) -> u32 {
        match self {
            Method::Rk4 { .. } => 4,
            Method::Dopri5 => 5,
            Method::Dop853 => 8,
        }
    }
}

/// Options of the integrators.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OdeOptions {
    /// The method.
    pub method: Method,
    /// Relative tolerance (adaptive methods), > 0.
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods), > 0.
    pub atol: f64,
    /// Initial step; `0` = automatic (Hairer's HINIT).
    pub h_init: f64,
    /// Largest step allowed (> 0, may be infinite).
    pub h_max: f64,
    /// Smallest step allowed before [`Error::StepSizeTooSmall`] (≥ 0).
    pub h_min: f64,
    /// Largest number of attempted steps in one call of [`Integrator::integrate`] or one hybrid phase.
    pub max_steps: usize,
    /// Checked before every step attempt: once raised, the integration stops with [`Error::Interrupted`]
    /// (default: never; see [`crate::interrupt`]). Not serialised.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub interrupt: crate::interrupt::Interrupt,
}

impl Default for OdeOptions {
    /// DOP853 with `rtol = atol = 1e-10`.
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-10,
            h_init: 0.0,
            h_max: f64::INFINITY,
            h_min: 1e-14,
            max_steps: 100_000,
            interrupt: crate::interrupt::Interrupt::never(),
        }
    }
}

impl OdeOptions {
    /// Default options with the given method and tolerances.
    pub fn new(method: Method, rtol: f64, atol: f64) -> Self {
        Self {
            method,
            rtol,
            atol,
            ..Self::default()
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        if let Method::Rk4 { h } = self.method {
            crate::error::positive("OdeOptions.method.h", h)?;
        }
        crate::error::positive("OdeOptions.rtol", self.rtol)?;
        crate::error::positive("OdeOptions.atol", self.atol)?;
        crate::error::non_negative("OdeOptions.h_init", self.h_init)?;
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "OdeOptions.h_max".into(),
                value: self.h_max,
                reason: "must be > 0",
            });
        }
        crate::error::non_negative("OdeOptions.h_min", self.h_min)?;
        if self.max_steps == 0 {
            return Err(Error::InvalidParameter {
                name: "OdeOptions.max_steps".into(),
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        Ok(())
    }
}

/// Counters of an integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts.
    pub rejected: usize,
    /// Right-hand-side evaluations (including those of dense output and of the initial-step heuristic).
    pub rhs_evals: usize,
}

impl core::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evals += o.rhs_evals;
    }
}

/// The error tolerances of one attempted step (see [`OdeOptions::rtol`], [`OdeOptions::atol`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tol {
    pub rtol: f64,
    pub atol: f64,
}

/// A Runge–Kutta integrator with its stages and last step held inline (no allocation).
///
/// Use: [`reset`](Self::reset) at `(t0, y0)`, then [`step`](Self::step) repeatedly; after each accepted step
/// the interval `[t_old, t]` has a dense output ([`dense`](Self::dense), exact to the method's interpolation
/// order) and a cheap cubic Hermite interpolant ([`hermite`](Self::hermite)).
#[derive(Clone, Debug)]
pub struct Integrator<Y: OdeState> {
    opts: OdeOptions,
    t: f64,
    y: Y,
    f: Y,
    t_old: f64,
    y_old: Y,
    f_old: Y,
    h_next: f64,
    h_last: f64,
    k: [Y; 16],
    r: [Y; 7],
    dense_ready: bool,
    rejected_last: bool,
    stats: Stats,
}

impl<Y: OdeState> Integrator<Y> {
    /// A new integrator (validates the options).
    pub fn new(opts: OdeOptions) -> Result<Self> {
        opts.validate()?;
        let z = Y::zero();
        Ok(Self {
            opts,
            t: 0.0,
            y: z,
            f: z,
            t_old: 0.0,
            y_old: z,
            f_old: z,
            h_next: 0.0,
            h_last: 0.0,
            k: [z; 16],
            r: [z; 7],
            dense_ready: false,
            rejected_last: false,
            stats: Stats::default(),
        })
    }

    /// The options.
    pub fn options(&self) -> &OdeOptions {
        &self.opts
    }
    /// Current time (end of the last accepted step).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state.
    pub fn y(&self) -> &Y {
        &self.y
    }
    /// `f(t, y)` at the current point.
    pub fn f(&self) -> &Y {
        &self.f
    }
    /// Start of the last accepted step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }
    /// State at the start of the last accepted step.
    pub fn y_old(&self) -> &Y {
        &self.y_old
    }
    /// The step size that the controller proposes next.
    pub fn h_next(&self) -> f64 {
        self.h_next
    }
    /// Counters since construction (or [`reset_stats`](Self::reset_stats)).
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// Zeroes the counters.
    pub fn reset_stats(&mut self) {
        self.stats = Stats::default();
    }

    /// Starts at `(t0, y0)`. `h_hint` > 0 is used as the first step (e.g. the last step of a previous phase);
    /// otherwise `opts.h_init`, otherwise Hairer's HINIT heuristic towards `t_end`.
    pub fn reset<S: OdeSystem<Y> + ?Sized>(
        &mut self,
        sys: &S,
        t0: f64,
        y0: &Y,
        t_end: f64,
        h_hint: f64,
    ) {
        self.t = t0;
        self.y = *y0;
        self.f = sys.rhs(t0, y0);
        self.stats.rhs_evals += 1;
        self.t_old = t0;
        self.y_old = *y0;
        self.f_old = self.f;
        self.dense_ready = false;
        self.rejected_last = false;
        self.h_last = 0.0;
        self.h_next = match self.opts.method {
            Method::Rk4 { h } => h,
            _ if h_hint > 0.0 => h_hint.min(self.opts.h_max),
            _ if self.opts.h_init > 0.0 => self.opts.h_init.min(self.opts.h_max),
            _ => self.hinit(sys, t_end),
        };
    }

    /// Hairer's initial step heuristic (HINIT of DOPRI5/DOP853).
    fn hinit<S: OdeSystem<Y> + ?Sized>(&mut self, sys: &S, t_end: f64) -> f64 {
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let d0 = rms_of::<Y>(Y::scaled_sq_sum(&self.y, &self.y, &self.y, rtol, atol));
        let d1 = rms_of::<Y>(Y::scaled_sq_sum(&self.f, &self.y, &self.y, rtol, atol));
        let span = (t_end - self.t).abs();
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(self.opts.h_max).min(span.max(1e-12));
        let mut y1 = self.y;
        y1.axpy(h0, &self.f);
        let f1 = sys.rhs(self.t + h0, &y1);
        self.stats.rhs_evals += 1;
        let mut df = f1;
        df.axpy(-1.0, &self.f);
        let d2 = rms_of::<Y>(Y::scaled_sq_sum(&df, &self.y, &self.y, rtol, atol)) / h0;
        let order = self.opts.method.order() as f64;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            powf(0.01 / dmax, 1.0 / order)
        };
        (100.0 * h0).min(h1).min(self.opts.h_max)
    }

    /// Advances by one accepted step, not beyond `t_end` (> t). Rejected attempts are retried with a smaller
    /// step. Errors: [`Error::StepSizeTooSmall`] (including a state that stays non-finite),
    /// [`Error::MaxSteps`] after `max_steps` attempts within this call, [`Error::Interrupted`] once
    /// `OdeOptions::interrupt` is raised.
    pub fn step<S: OdeSystem<Y> + ?Sized>(&mut self, sys: &S, t_end: f64) -> Result<()> {
        let remaining = t_end - self.t;
        if remaining.is_nan() || remaining <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "t_end".into(),
                value: t_end,
                reason: "must be after the current time",
            });
        }
        let tol = Tol {
            rtol: self.opts.rtol,
            atol: self.opts.atol,
        };
        let mut attempts = 0usize;
        loop {
            if self.opts.interrupt.is_raised() {
                return Err(Error::Interrupted { t: self.t });
            }
            attempts += 1;
            if attempts > self.opts.max_steps {
                return Err(Error::MaxSteps {
                    max_steps: self.opts.max_steps,
                    t: self.t,
                });
            }
            let mut h = self.h_next.min(self.opts.h_max);
            // Land exactly on t_end when close to it (avoid a sliver step).
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            if h < self.opts.h_min && !last {
                return Err(Error::StepSizeTooSmall { t: self.t, h });
            }
            let (y_new, err) = match self.opts.method {
                Method::Rk4 { .. } => (rk4::step(sys, self.t, &self.y, &self.f, h), 0.0),
                Method::Dopri5 => {
                    dopri5::attempt(sys, self.t, &self.y, &self.f, h, &mut self.k, tol)
                }
                Method::Dop853 => {
                    dop853::attempt(sys, self.t, &self.y, &self.f, h, &mut self.k, tol)
                }
            };
            self.stats.rhs_evals += match self.opts.method {
                Method::Rk4 { .. } => 3,
                Method::Dopri5 => 6,
                Method::Dop853 => 12,
            };
            let ok = err <= 1.0 && y_new.all_finite();
            if ok {
                let t_new = if last { t_end } else { self.t + h };
                self.t_old = self.t;
                self.y_old = self.y;
                self.f_old = self.f;
                self.t = t_new;
                self.y = y_new;
                self.f = match self.opts.method {
                    Method::Rk4 { .. } => {
                        self.stats.rhs_evals += 1;
                        sys.rhs(t_new, &y_new)
                    }
                    Method::Dopri5 => self.k[6],
                    Method::Dop853 => self.k[12],
                };
                self.h_last = t_new - self.t_old;
                self.dense_ready = false;
                self.stats.steps += 1;
                if let Some(q) = self.err_exponent() {
                    let mut fac = if err == 0.0 {
                        10.0
                    } else {
                        0.9 * powf(err, -q)
                    };
                    fac = fac.clamp(0.2, 10.0);
                    if self.rejected_last {
                        fac = fac.min(1.0);
                    }
                    // Do not let the landing step on t_end shrink the proposal.
                    let base = if last { self.h_next.max(h) } else { h };
                    self.h_next = (base * fac).min(self.opts.h_max);
                }
                self.rejected_last = false;
                return Ok(());
            }
            self.stats.rejected += 1;
            self.rejected_last = true;
            let fac = if err.is_finite() {
                (0.9 * powf(err, -self.err_exponent().unwrap_or(0.2))).clamp(0.2, 1.0)
            } else {
                0.2
            };
            if matches!(self.opts.method, Method::Rk4 { .. }) {
                // A non-finite fixed-step result cannot be retried with a smaller step.
                return Err(Error::StepSizeTooSmall { t: self.t, h });
            }
            self.h_next = h * fac;
        }
    }

    fn err_exponent(&self) -> Option<f64> {
        match self.opts.method {
            Method::Rk4 { .. } => None,
            Method::Dopri5 => Some(1.0 / 5.0),
            Method::Dop853 => Some(1.0 / 8.0),
        }
    }

    /// Length of the last accepted step.
    pub fn h_last(&self) -> f64 {
        self.h_last
    }

    /// Dense output at `t` in `[t_old, t]` of the last accepted step, to the method's interpolation order
    /// (RK4: cubic Hermite; DOPRI5: 4th order; DOP853: 7th order, 3 extra evaluations once per step).
    pub fn dense<S: OdeSystem<Y> + ?Sized>(&mut self, sys: &S, t: f64) -> Y {
        let h = self.h_last;
        if h == 0.0 {
            return self.y;
        }
        if !self.dense_ready {
            match self.opts.method {
                Method::Rk4 { .. } => {}
                Method::Dopri5 => {
                    dopri5::dense_coeffs(&self.y_old, &self.y, h, &self.k, &mut self.r)
                }
                Method::Dop853 => {
                    dop853::dense_coeffs(
                        sys,
                        self.t_old,
                        &self.y_old,
                        &self.y,
                        h,
                        &mut self.k,
                        &mut self.r,
                    );
                    self.stats.rhs_evals += 3;
                }
            }
            self.dense_ready = true;
        }
        let s = (t - self.t_old) / h;
        match self.opts.method {
            Method::Rk4 { .. } => self.hermite(t),
            Method::Dopri5 => dopri5::dense_eval(&self.y_old, &self.r, s),
            Method::Dop853 => dop853::dense_eval(&self.y_old, &self.r, s),
        }
    }

    /// Whether the dense-output coefficients of the last step are already computed.
    pub fn dense_ready(&self) -> bool {
        self.dense_ready || !matches!(self.opts.method, Method::Dop853)
    }

    /// Cubic Hermite interpolant of the last step from `y_old, f_old, y, f` (no evaluation; 3rd order).
    pub fn hermite(&self, t: f64) -> Y {
        let h = self.h_last;
        if h == 0.0 {
            return self.y;
        }
        let s = (t - self.t_old) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let mut out = self.y_old;
        out.scale_by(h00);
        out.axpy(h10 * h, &self.f_old);
        out.axpy(h01, &self.y);
        out.axpy(h11 * h, &self.f);
        out
    }

    /// Integrates from `(t0, y0)` to `t_end`, returning `y(t_end)`.
    pub fn integrate<S: OdeSystem<Y> + ?Sized>(
        &mut self,
        sys: &S,
        t0: f64,
        y0: &Y,
        t_end: f64,
    ) -> Result<Y> {
        self.reset(sys, t0, y0, t_end, 0.0);
        let budget = self.opts.max_steps;
        let mut n = 0usize;
        while self.t < t_end {
            n += 1;
            if n > budget {
                return Err(Error::MaxSteps {
                    max_steps: budget,
                    t: self.t,
                });
            }
            self.step(sys, t_end)?;
        }
        Ok(self.y)
    }
}

impl<Y: OdeState> Integrator<Y> {
    /// The raw dense-output data of the last step: `(t_old, h, y_old, coefficients)`; for RK4 the
    /// coefficients are `[f_old, y, f, ..]` of the cubic Hermite. Computes DOP853's extra stages if needed.
    pub(crate) fn raw_dense<S: OdeSystem<Y> + ?Sized>(&mut self, sys: &S) -> (f64, f64, Y, [Y; 7]) {
        if let Method::Rk4 { .. } = self.opts.method {
            let mut r = [Y::zero(); 7];
            r[0] = self.f_old;
            r[1] = self.y;
            r[2] = self.f;
            return (self.t_old, self.h_last, self.y_old, r);
        }
        let _ = self.dense(sys, self.t_old);
        (self.t_old, self.h_last, self.y_old, self.r)
    }
}

/// Evaluates stored dense-output data (see [`Integrator`]) at `t`.
pub(crate) fn eval_raw<Y: OdeState>(
    method: Method,
    t_old: f64,
    h: f64,
    y_old: &Y,
    r: &[Y; 7],
    t: f64,
) -> Y {
    if h == 0.0 {
        return *y_old;
    }
    let s = (t - t_old) / h;
    match method {
        Method::Rk4 { .. } => {
            let s2 = s * s;
            let s3 = s2 * s;
            let mut out = *y_old;
            out.scale_by(2.0 * s3 - 3.0 * s2 + 1.0);
            out.axpy((s3 - 2.0 * s2 + s) * h, &r[0]);
            out.axpy(-2.0 * s3 + 3.0 * s2, &r[1]);
            out.axpy((s3 - s2) * h, &r[2]);
            out
        }
        Method::Dopri5 => dopri5::dense_eval(y_old, r, s),
        Method::Dop853 => dop853::dense_eval(y_old, r, s),
    }
}
