//! Following a gait as the slope γ changes, detecting its bifurcations, and bifurcation diagrams — beyond the
//! paper, which stops at one slope.
//!
//! * [`continue_in_slope`]: natural-parameter continuation with a secant predictor and Newton corrector
//!   ([`fixed_point`]), with step halving when the corrector fails. Along the branch the test functions
//!   `det(J + I)` (an eigenvalue through −1: period doubling), `det(J − I)` (through +1: fold) and the modulus
//!   of complex pairs (through 1: Neimark–Sacker) are monitored; a sign change is located by bisection in γ.
//! * [`bifurcation_diagram`]: long forward simulation at each γ from the attractor of the previous γ,
//!   recording the stance angle at heel strike after a transient, and what the attractor is
//!   ([`Attractor`]): period 1, 2, 4, … when the recorded strides repeat; otherwise the largest Lyapunov
//!   exponent of the stride map along the recorded orbit ([`largest_lyapunov_exponent`]) tells chaos
//!   (λ > [`CHAOS_THRESHOLD`]: nearby orbits separate) from an orbit that has not converged yet (λ ≤ the
//!   threshold: it contracts, e.g. slowly next to a period doubling where a multiplier is near −1) —
//!   Garcia et al. 1998's Fig. 5 for the simplest walker.

use alloc::string::String;
use alloc::vec::Vec;

use crate::error::{check_state, finite, Error, Result};
use crate::math::SVec;
use crate::stride::{
    fixed_point, stride_jacobian, stride_with, FallKind, FixedPointOptions, Gait, JacobianMethod,
    StrideOptions, StrideOutcome,
};
use crate::walkers::Walker;

/// Options of [`continue_in_slope`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuationOptions {
    /// First slope (the gait's guess must be near a fixed point there).
    pub gamma_start: f64,
    /// Last slope (may be below `gamma_start`).
    pub gamma_end: f64,
    /// Number of equally spaced slopes, ≥ 2.
    pub points: usize,
    /// Newton options (period, tolerance, Jacobians).
    pub fixed: FixedPointOptions,
    /// Stride options.
    pub stride: StrideOptions,
    /// Bisection steps to locate each bifurcation (0 = report the bracket's midpoint).
    pub bisections: usize,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            gamma_start: 0.009,
            gamma_end: 0.019,
            points: 51,
            fixed: FixedPointOptions::default(),
            stride: StrideOptions::default(),
            bisections: 30,
        }
    }
}

/// Kind of a local bifurcation of a fixed point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum BifurcationKind {
    /// A real eigenvalue through −1.
    PeriodDoubling,
    /// A real eigenvalue through +1.
    Fold,
    /// A complex pair through the unit circle.
    NeimarkSacker,
}

impl BifurcationKind {
    /// The name used in output (CLI tables, JSON, Python): lower case, words joined by `_`.
    pub const fn as_str(self) -> &'static str {
        match self {
            BifurcationKind::PeriodDoubling => "period_doubling",
            BifurcationKind::Fold => "fold",
            BifurcationKind::NeimarkSacker => "neimark_sacker",
        }
    }
}

impl core::fmt::Display for BifurcationKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A located bifurcation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bifurcation {
    /// Slope at the bifurcation.
    pub gamma: f64,
    /// Its kind.
    pub kind: BifurcationKind,
}

/// One point of a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint<const N: usize> {
    /// Slope.
    pub gamma: f64,
    /// The gait there.
    pub gait: Gait<N>,
}

/// A followed branch of gaits.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch<const N: usize> {
    /// The gaits, in the order of continuation.
    pub points: Vec<BranchPoint<N>>,
    /// Bifurcations found between points.
    pub bifurcations: Vec<Bifurcation>,
    /// `None` if the branch reached `gamma_end`; otherwise where and why it was lost (a fold, a fall).
    pub lost: Option<(f64, String)>,
}

fn tests<const N: usize>(g: &Gait<N>) -> (f64, f64, f64) {
    // det(J + I), det(J - I) from the eigenvalues (real for real matrices), and the largest modulus of a
    // complex pair minus 1
    let mut dp = 1.0;
    let mut dm = 1.0;
    let mut ns = -1.0f64;
    for z in &g.eigenvalues {
        let p = nalgebra::Complex::new(z.re + 1.0, z.im);
        let m = nalgebra::Complex::new(z.re - 1.0, z.im);
        dp *= crate::math::cabs(&p) * if z.im == 0.0 { p.re.signum() } else { 1.0 };
        dm *= crate::math::cabs(&m) * if z.im == 0.0 { m.re.signum() } else { 1.0 };
        if z.im.abs() > 1e-12 {
            ns = ns.max(crate::math::cabs(z) - 1.0);
        }
    }
    (dp, dm, ns)
}

fn solve_at<W: Walker<N>, const N: usize>(
    w: &W,
    gamma: f64,
    x: &SVec<N>,
    o: &ContinuationOptions,
) -> Result<Gait<N>> {
    let wg = w.with_slope(gamma)?;
    fixed_point(&wg, x, &o.fixed, &o.stride)
}

/// Follows the gait through `x0` (near a fixed point at `gamma_start`) to `gamma_end`. `progress(i, n)` is
/// called after each slope.
pub fn continue_in_slope<W: Walker<N>, const N: usize>(
    w: &W,
    x0: &SVec<N>,
    o: &ContinuationOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Branch<N>> {
    check_state("x0", x0.as_slice())?;
    finite("ContinuationOptions.gamma_start", o.gamma_start)?;
    finite("ContinuationOptions.gamma_end", o.gamma_end)?;
    if o.points < 2 {
        return Err(Error::InvalidParameter {
            name: "ContinuationOptions.points".into(),
            value: o.points as f64,
            reason: "must be >= 2",
        });
    }
    let n = o.points;
    let dg = (o.gamma_end - o.gamma_start) / (n - 1) as f64;
    let first = solve_at(w, o.gamma_start, x0, o)?;
    let mut points = alloc::vec![BranchPoint {
        gamma: o.gamma_start,
        gait: first
    }];
    let mut bifurcations = Vec::new();
    let mut lost = None;
    progress(1, n);
    let mut k = 1usize;
    let mut gamma = o.gamma_start;
    let mut h = dg;
    let mut halvings = 0;
    while k < n {
        let target = o.gamma_start + dg * k as f64;
        let step = (target - gamma).abs().min(h.abs()).copysign(dg);
        let g_new = gamma + step;
        let pred = secant_predictor(&points, step);
        match solve_at(w, g_new, &pred, o) {
            Ok(gait) => {
                let last = &points[points.len() - 1];
                detect_bifurcations(w, o, last, &gait, g_new, &mut bifurcations)?;
                points.push(BranchPoint { gamma: g_new, gait });
                gamma = g_new;
                if (gamma - target).abs() <= 1e-12 * target.abs().max(1e-12) {
                    progress(k + 1, n);
                    k += 1;
                    h = dg;
                    halvings = 0;
                }
            }
            Err(e) => {
                halvings += 1;
                if halvings > 6 {
                    lost = Some((g_new, alloc::format!("{e}")));
                    break;
                }
                h = step * 0.5;
            }
        }
    }
    Ok(Branch {
        points,
        bifurcations,
        lost,
    })
}

/// The start of Newton's iteration at the next point: the secant through the last two points, extended by
/// `step` (the last point alone at the start of a branch or after two points at the same slope).
fn secant_predictor<const N: usize>(points: &[BranchPoint<N>], step: f64) -> SVec<N> {
    let last = &points[points.len() - 1];
    if points.len() >= 2 {
        let prev = &points[points.len() - 2];
        let ds = last.gamma - prev.gamma;
        if ds != 0.0 {
            return last.gait.x + (last.gait.x - prev.gait.x) * (step / ds);
        }
    }
    last.gait.x
}

/// The bifurcations between the last point and the new gait at slope `g_new`: a sign change of a test
/// function, each located by [`locate`] and pushed to `out`.
fn detect_bifurcations<W: Walker<N>, const N: usize>(
    w: &W,
    o: &ContinuationOptions,
    last: &BranchPoint<N>,
    gait: &Gait<N>,
    g_new: f64,
    out: &mut Vec<Bifurcation>,
) -> Result<()> {
    let (a0, b0, c0) = tests(&last.gait);
    let (a1, b1, c1) = tests(gait);
    let g_prev = last.gamma;
    let x_prev = last.gait.x;
    if a0 * a1 < 0.0 {
        out.push(locate(
            w,
            o,
            g_prev,
            x_prev,
            g_new,
            BifurcationKind::PeriodDoubling,
            a0,
        )?);
    }
    if b0 * b1 < 0.0 {
        out.push(locate(
            w,
            o,
            g_prev,
            x_prev,
            g_new,
            BifurcationKind::Fold,
            b0,
        )?);
    }
    if c0 * c1 < 0.0 && c0 > -1.0 && c1 > -1.0 {
        out.push(locate(
            w,
            o,
            g_prev,
            x_prev,
            g_new,
            BifurcationKind::NeimarkSacker,
            c0,
        )?);
    }
    Ok(())
}

fn locate<W: Walker<N>, const N: usize>(
    w: &W,
    o: &ContinuationOptions,
    mut g0: f64,
    mut x0: SVec<N>,
    mut g1: f64,
    kind: BifurcationKind,
    f0: f64,
) -> Result<Bifurcation> {
    let pick = |g: &Gait<N>| {
        let (a, b, c) = tests(g);
        match kind {
            BifurcationKind::PeriodDoubling => a,
            BifurcationKind::Fold => b,
            BifurcationKind::NeimarkSacker => c,
        }
    };
    for _ in 0..o.bisections {
        let gm = 0.5 * (g0 + g1);
        let Ok(gait) = solve_at(w, gm, &x0, o) else {
            break;
        };
        if pick(&gait) * f0 > 0.0 {
            g0 = gm;
            x0 = gait.x;
        } else {
            g1 = gm;
        }
    }
    Ok(Bifurcation {
        gamma: 0.5 * (g0 + g1),
        kind,
    })
}

/// Options of [`bifurcation_diagram`].
#[derive(Clone, Debug, PartialEq)]
pub struct DiagramOptions {
    /// The slopes, in the order they are visited (each starts from the previous attractor).
    pub gammas: Vec<f64>,
    /// Strides discarded at each slope.
    pub transient: usize,
    /// Strides recorded at each slope.
    pub record: usize,
    /// Two stance angles closer than this are "the same" for period detection.
    pub period_tol: f64,
    /// Largest period looked for.
    pub max_period: usize,
    /// Stride options.
    pub stride: StrideOptions,
}

impl Default for DiagramOptions {
    fn default() -> Self {
        let gammas = (0..=100).map(|k| 0.009 + 0.0001 * k as f64).collect();
        Self {
            gammas,
            transient: 300,
            record: 64,
            period_tol: 1e-6,
            max_period: 32,
            stride: StrideOptions::default(),
        }
    }
}

impl DiagramOptions {
    /// Checks every field: finite slopes, `period_tol` finite and > 0, `max_period` ≥ 1, the stride
    /// options, and that `transient + record` strides can be counted.
    pub fn validate(&self) -> Result<()> {
        check_state("DiagramOptions.gammas", &self.gammas)?;
        crate::error::positive("DiagramOptions.period_tol", self.period_tol)?;
        if self.max_period == 0 {
            return Err(Error::InvalidParameter {
                name: "DiagramOptions.max_period".into(),
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        if self.transient.checked_add(self.record).is_none() {
            return Err(Error::InvalidParameter {
                name: "DiagramOptions.record".into(),
                value: self.record as f64,
                reason: "transient + record overflows",
            });
        }
        self.stride.validate()
    }
}

/// One slope of a bifurcation diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct DiagramColumn {
    /// Slope.
    pub gamma: f64,
    /// Stance angle just after each recorded heel strike.
    pub stance_angles: Vec<f64>,
    /// The detected period (`None`: no period up to `max_period`; [`DiagramColumn::attractor`] says why).
    pub period: Option<usize>,
    /// Set if the walker fell at this slope (then the next slope restarts from the last good state).
    pub fell: Option<FallKind>,
    /// What the recorded strides are: periodic, chaotic or not converged (or a fall).
    pub attractor: Attractor,
}

/// Largest Lyapunov exponent (per stride) above which an orbit without a period is called chaotic: a
/// separation growing by more than 5 % a stride. An orbit that has not settled yet can have a small positive
/// finite-orbit exponent while it leaves a gait that has just lost its stability (ln |μ| of its multiplier:
/// +0.007 and +0.016 per stride for the simplest walker 0.00003 and 0.0001 past its period doubling at
/// γ = 0.01509, 40 strides of transient); its chaotic slopes measure +0.09 to +0.6 per stride.
pub const CHAOS_THRESHOLD: f64 = 0.05;

/// What the strides recorded at one slope are.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Attractor {
    /// The strides repeat with this period.
    Periodic(usize),
    /// No period, and nearby orbits separate: the largest Lyapunov exponent (per stride) is above
    /// [`CHAOS_THRESHOLD`] (> 0).
    Chaotic {
        /// Largest Lyapunov exponent of the stride map along the recorded orbit (per stride).
        lyapunov: f64,
    },
    /// No period yet, but nearby orbits do not separate (largest Lyapunov exponent at most
    /// [`CHAOS_THRESHOLD`], typically ≤ 0): the orbit is still converging, e.g. slowly next to a bifurcation;
    /// a longer transient finds its period.
    NotConverged {
        /// Largest Lyapunov exponent of the stride map along the recorded orbit (per stride).
        lyapunov: f64,
    },
    /// The walker fell.
    Fell,
}

impl Attractor {
    /// The name used in output: `"periodic"`, `"chaotic"`, `"not converged"` or `"fell"`.
    pub const fn as_str(&self) -> &'static str {
        match self {
            Attractor::Periodic(_) => "periodic",
            Attractor::Chaotic { .. } => "chaotic",
            Attractor::NotConverged { .. } => "not converged",
            Attractor::Fell => "fell",
        }
    }
}

impl core::fmt::Display for Attractor {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Attractor::Periodic(p) => write!(f, "period {p}"),
            Attractor::Chaotic { lyapunov } => write!(
                f,
                "chaotic (largest Lyapunov exponent λ = {lyapunov:+.4} per stride > 0)"
            ),
            Attractor::NotConverged { lyapunov } => write!(
                f,
                "not converged (no period yet, λ = {lyapunov:+.4} per stride ≤ {CHAOS_THRESHOLD}: not chaos; \
                 a longer transient finds the period)"
            ),
            Attractor::Fell => write!(f, "falls"),
        }
    }
}

/// The largest Lyapunov exponent (per stride) of the stride map along the orbit from `x0`: the average of
/// `ln ‖J_k v_k‖`, `J_k` the stride Jacobian at the k-th state (variational equations when the model has
/// them, central differences otherwise) and `v_k` the tangent vector renormalised at every stride
/// (Benettin's method). The first quarter of the `strides` only aligns the tangent vector with the most
/// expanding direction (their growth is not counted: the stride Jacobian is far from normal — a generic start
/// vector grows 15-fold in the first stride of the simplest walker, off the Poincaré section); the exponent is
/// the average over the rest. Errors if the walker falls on the way or `strides` is 0.
pub fn largest_lyapunov_exponent<W: Walker<N>, const N: usize>(
    w: &W,
    x0: &SVec<N>,
    strides: usize,
    opts: &StrideOptions,
) -> Result<f64> {
    check_state("x0", x0.as_slice())?;
    if strides == 0 {
        return Err(Error::InvalidParameter {
            name: "strides".into(),
            value: 0.0,
            reason: "must be >= 1",
        });
    }
    let mut integ = crate::ode::Integrator::<SVec<N>>::new(opts.ode)?;
    let mut x = *x0;
    // A generic start direction (not along a coordinate axis, where the section constraint may zero it).
    let mut v = SVec::<N>::from_fn(|i, _| 1.0 + 0.1 * i as f64);
    v /= v.norm();
    let warmup = strides / 4;
    let mut sum = 0.0;
    for k in 0..strides {
        let j = stride_jacobian(w, &x, 1, JacobianMethod::Auto, opts)?;
        let jv = j * v;
        let growth = jv.norm();
        if !(growth > 0.0 && growth.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "largest_lyapunov_exponent: tangent vector growth".into(),
                value: growth,
                reason: "the stride Jacobian annihilated the tangent vector (or is not finite)",
            });
        }
        if k >= warmup {
            sum += crate::math::ln(growth);
        }
        v = jv / growth;
        x = stride_with(w, &x, opts, &mut integ)?
            .into_step("Lyapunov exponent")?
            .x;
    }
    Ok(sum / (strides - warmup) as f64)
}

/// The period of a sequence: the smallest `p` with `|s[k+p] − s[k]| < tol` for all `k`.
pub fn detect_period(s: &[f64], tol: f64, max_period: usize) -> Option<usize> {
    (1..=max_period.min(s.len() / 2))
        .find(|&p| (0..s.len() - p).all(|k| (s[k + p] - s[k]).abs() < tol))
}

/// Long forward simulation at each slope (see the module doc). `progress(i, n)` after each slope.
pub fn bifurcation_diagram<W: Walker<N>, const N: usize>(
    w: &W,
    x0: &SVec<N>,
    o: &DiagramOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<DiagramColumn>> {
    check_state("x0", x0.as_slice())?;
    o.validate()?;
    let mut integ = crate::ode::Integrator::<SVec<N>>::new(o.stride.ode)?;
    let mut out = Vec::new();
    crate::error::try_reserve(&mut out, o.gammas.len(), "DiagramOptions.gammas")?;
    let mut good = *x0;
    for (i, &gamma) in o.gammas.iter().enumerate() {
        let wg = w.with_slope(gamma)?;
        let mut x = good;
        let mut angles = Vec::new();
        crate::error::try_reserve(&mut angles, o.record, "DiagramOptions.record")?;
        let mut fell = None;
        let mut first_recorded = None;
        for k in 0..o.transient + o.record {
            match stride_with(&wg, &x, &o.stride, &mut integ)? {
                StrideOutcome::Step(s) => {
                    x = s.x;
                    if k >= o.transient {
                        angles.push(wg.stance_angle(&x));
                        first_recorded.get_or_insert(x);
                    }
                }
                StrideOutcome::Fall(f) => {
                    fell = Some(f.kind);
                    break;
                }
            }
        }
        if fell.is_none() {
            good = x;
        }
        let period = if fell.is_none() {
            detect_period(&angles, o.period_tol, o.max_period)
        } else {
            None
        };
        let attractor = match (fell, period, first_recorded) {
            (Some(_), _, _) => Attractor::Fell,
            (None, Some(p), _) => Attractor::Periodic(p),
            (None, None, Some(x1)) => {
                let lyapunov = largest_lyapunov_exponent(&wg, &x1, angles.len(), &o.stride)?;
                if lyapunov > CHAOS_THRESHOLD {
                    Attractor::Chaotic { lyapunov }
                } else {
                    Attractor::NotConverged { lyapunov }
                }
            }
            (None, None, None) => Attractor::NotConverged { lyapunov: f64::NAN },
        };
        out.push(DiagramColumn {
            gamma,
            stance_angles: angles,
            period,
            fell,
            attractor,
        });
        progress(i + 1, o.gammas.len());
    }
    Ok(out)
}
