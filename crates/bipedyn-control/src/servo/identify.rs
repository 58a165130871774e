//! Identification of the hobby-servo model from logged step responses: nonlinear least squares by
//! Levenberg–Marquardt over the simulated response.
//!
//! # Problem
//!
//! Each [`ServoLog`] holds the samples `(tᵢ, uᵢ, yᵢ)` — time (s), the command sent at `tᵢ` (rad, on the line
//! until `tᵢ₊₁`) and the measured angle (rad) — and optionally a known external torque `τᵢ` (N·m, acting over
//! `[tᵢ, tᵢ₊₁]`). Times must increase but need not be uniform: the model is stepped from sample to sample
//! (no resampling). The servo is assumed at rest at `t₀`, at an angle θ₀ fitted with the parameters (one per log,
//! starting from `y₀`: the first sample is as noisy as the others), where it samples its first command. With
//! θᵢ(p, θ₀) the model's angle at `tᵢ` ([`HobbyServo::simulate`]) the fit minimises
//!
//! ```text
//!   S(p, θ₀) = Σ_logs Σ_i (yᵢ − θᵢ(p, θ₀))²
//! ```
//!
//! over the parameters chosen in [`FitOptions::parameters`] (the others, and the command rate and quanta,
//! stay at their values in the initial [`ServoParams`]). Strictly positive parameters (`kp`, stall torque,
//! no-load speed, inertia) are fitted as their logarithms; the others (deadband, frictions) directly, kept ≥ 0
//! by projection.
//!
//! # Method
//!
//! Levenberg–Marquardt (Levenberg 1944; Marquardt 1963, *J. SIAM* 11(2):431–441) in the scaled form of Moré
//! (1978, *The Levenberg–Marquardt algorithm: implementation and theory*, LNM 630): the step solves
//! `(JᵀJ + λ·D²) δ = −Jᵀr` with `D` the running maximum of the column norms of the Jacobian `J` (so that the
//! step does not depend on the parameters' units), `λ` adapted by the gain ratio with Nielsen's rule (Nielsen
//! 1999, IMM-REP-1999-05). `J` is by central finite differences of the simulation, step `ε^(1/3)·(1 + |x|)` (one-sided
//! second-order at a bound).
//!
//! # Uncertainty and identifiability
//!
//! At the optimum, with `m` residuals and `n` parameters, `s² = S/(m − n)` and the covariance of the fitted
//! coordinates is `s²·(JᵀJ)⁻¹` (the Gauss–Newton approximation); the standard errors follow (for a
//! logarithm, `σ_p = p·σ_ln p`). If the column-normalised Jacobian has a singular value below
//! [`UNIDENTIFIABLE_RATIO`] times its largest, a combination of parameters leaves the response unchanged and
//! the fit is [`Error::Unidentifiable`], naming them. Two such combinations are structural in this model:
//! viscous friction and no-load speed enter only as `τ_s/ω_0 + b` (fit one of them), and without a known load
//! torque or inertia every torque and the inertia can be scaled together (fit the stall torque only from logs
//! with a known `load`, or fix it).

use alloc::string::String;
use alloc::vec::Vec;

use bipedyn_core::math::na::{ComplexField, DMatrix, DVector};
use bipedyn_core::math::Real;
use bipedyn_core::names::Named;

use super::model::{HobbyServo, ServoParams, ServoState, MAX_STEP};
use crate::error::{Error, Result};

/// Fewest samples in a log.
pub const MIN_LOG_SAMPLES: usize = 3;
/// A singular value of the column-normalised Jacobian below this fraction of the largest makes the fit
/// [`Error::Unidentifiable`]: the correlation of the parameters would inflate their standard errors more than
/// a thousandfold. (An exact structural degeneracy shows at 10⁻⁵–10⁻⁹ rather than at rounding level, because
/// the finite differences cross the kinks of the response — deadband edges, stick–slip — differently for each
/// parameter; identifiable parameters in the tests stay above 0.1.)
pub const UNIDENTIFIABLE_RATIO: Real = 1.0e-3;

/// One logged response of a servo (SI units): see the module docs for what each sample means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoLog<'a> {
    /// Sample times (s), strictly increasing, steps ≤ [`MAX_STEP`].
    pub time: &'a [Real],
    /// Command sent at each sample time (rad).
    pub command: &'a [Real],
    /// Measured angle at each sample time (rad).
    pub measured: &'a [Real],
    /// Known external torque over each interval (N·m); `None` for an unloaded servo.
    pub load: Option<&'a [Real]>,
}

/// A parameter of [`ServoParams`] that [`fit_servo`] can fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServoParam {
    /// [`ServoParams::kp`].
    Kp,
    /// [`ServoParams::stall_torque`].
    StallTorque,
    /// [`ServoParams::no_load_speed`].
    NoLoadSpeed,
    /// [`ServoParams::deadband`].
    Deadband,
    /// [`ServoParams::inertia`].
    Inertia,
    /// [`ServoParams::viscous`].
    Viscous,
    /// [`ServoParams::coulomb`].
    Coulomb,
}

impl Named for ServoParam {
    const WHAT: &'static str = "servo parameter";
    const ALL: &'static [Self] = &[
        ServoParam::Kp,
        ServoParam::StallTorque,
        ServoParam::NoLoadSpeed,
        ServoParam::Deadband,
        ServoParam::Inertia,
        ServoParam::Viscous,
        ServoParam::Coulomb,
    ];
    const NAMES: &'static [&'static str] = &[
        "kp",
        "stall_torque",
        "no_load_speed",
        "deadband",
        "inertia",
        "viscous",
        "coulomb",
    ];
    fn as_str(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

impl ServoParam {
    /// The parameter's value in `p`.
    pub fn get(self, p: &ServoParams) -> Real {
        match self {
            ServoParam::Kp => p.kp,
            ServoParam::StallTorque => p.stall_torque,
            ServoParam::NoLoadSpeed => p.no_load_speed,
            ServoParam::Deadband => p.deadband,
            ServoParam::Inertia => p.inertia,
            ServoParam::Viscous => p.viscous,
            ServoParam::Coulomb => p.coulomb,
        }
    }

    /// Sets the parameter's value in `p`.
    pub fn set(self, p: &mut ServoParams, value: Real) {
        match self {
            ServoParam::Kp => p.kp = value,
            ServoParam::StallTorque => p.stall_torque = value,
            ServoParam::NoLoadSpeed => p.no_load_speed = value,
            ServoParam::Deadband => p.deadband = value,
            ServoParam::Inertia => p.inertia = value,
            ServoParam::Viscous => p.viscous = value,
            ServoParam::Coulomb => p.coulomb = value,
        }
    }

    /// Whether the parameter is strictly positive (fitted as its logarithm); the others are ≥ 0.
    pub fn is_positive(self) -> bool {
        matches!(
            self,
            ServoParam::Kp
                | ServoParam::StallTorque
                | ServoParam::NoLoadSpeed
                | ServoParam::Inertia
        )
    }

    /// The scale of a parameter that may be 0 (its fitted coordinate is `value / scale`), from `p`:
    /// deadband 1 mrad, viscous friction 10 % of the back-EMF, Coulomb friction 1 % of the stall torque.
    fn scale(self, p: &ServoParams) -> Real {
        match self {
            ServoParam::Deadband => 1.0e-3,
            ServoParam::Viscous => 0.1 * p.back_emf(),
            ServoParam::Coulomb => 0.01 * p.stall_torque,
            _ => 1.0,
        }
    }
}

/// Options of [`fit_servo`].
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// The parameters to fit (each at most once). Default: kp, stall torque, no-load speed, deadband, inertia,
    /// Coulomb friction (viscous friction is not identifiable jointly with the no-load speed).
    pub parameters: Vec<ServoParam>,
    /// Most Levenberg–Marquardt iterations (each: one Jacobian, one or more trial steps).
    pub max_iterations: usize,
    /// Convergence: an accepted step that lowers the cost by less than this fraction, or a scaled step shorter
    /// than this.
    pub tolerance: Real,
    /// Initial damping `λ₀` relative to the largest diagonal entry of `JᵀJ`.
    pub initial_damping: Real,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            parameters: alloc::vec![
                ServoParam::Kp,
                ServoParam::StallTorque,
                ServoParam::NoLoadSpeed,
                ServoParam::Deadband,
                ServoParam::Inertia,
                ServoParam::Coulomb,
            ],
            max_iterations: 100,
            tolerance: 1.0e-10,
            initial_damping: 1.0e-3,
        }
    }
}

/// The result of [`fit_servo`].
#[derive(Clone, Debug, PartialEq)]
pub struct ServoFit {
    /// The fitted parameters (the initial ones with the fitted fields replaced).
    pub params: ServoParams,
    /// The fitted parameters, in the order of [`FitOptions::parameters`].
    pub parameters: Vec<ServoParam>,
    /// Their values.
    pub values: Vec<Real>,
    /// Their standard errors (same units as the values), from `s²·(JᵀJ)⁻¹`.
    pub standard_errors: Vec<Real>,
    /// Correlation matrix of the fitted parameters (n × n, row-major).
    pub correlation: Vec<Real>,
    /// The fitted initial angle of each log (rad): the servo is at rest there at the log's first time.
    pub initial_angles: Vec<Real>,
    /// Sum of squared residuals `S` (rad²).
    pub residual_sum_of_squares: Real,
    /// Root-mean-square residual `√(S/m)` (rad).
    pub residual_rms: Real,
    /// Number of residuals `m` (every sample of every log).
    pub residual_count: usize,
    /// Levenberg–Marquardt iterations done.
    pub iterations: usize,
    /// Whether a convergence test was met (else the iteration budget ran out).
    pub converged: bool,
}

/// The first bad entry of a log as [`Error::InvalidLog`].
fn bad(log: usize, field: &'static str, index: usize, reason: &'static str) -> Error {
    Error::InvalidLog {
        log,
        field,
        index,
        reason,
    }
}

/// Checks one log (see [`fit_servo`] for the rules).
fn check_log(k: usize, log: &ServoLog<'_>) -> Result<()> {
    let n = log.time.len();
    if n < MIN_LOG_SAMPLES {
        return Err(bad(
            k,
            "time",
            n,
            "too short: a log needs at least 3 samples",
        ));
    }
    let mut fields: [(&'static str, &[Real]); 4] = [
        ("time", log.time),
        ("command", log.command),
        ("measured", log.measured),
        ("load", &[]),
    ];
    let count = if let Some(l) = log.load {
        fields[3].1 = l;
        4
    } else {
        3
    };
    for (name, x) in &fields[..count] {
        if x.len() != n {
            return Err(bad(
                k,
                name,
                x.len(),
                "length differs from the length of time",
            ));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(bad(k, name, i, "not finite"));
        }
    }
    for i in 1..n {
        let dt = log.time[i] - log.time[i - 1];
        if dt <= 0.0 {
            return Err(bad(
                k,
                "time",
                i,
                "not after the previous time (times must increase)",
            ));
        }
        if dt > MAX_STEP {
            return Err(bad(
                k,
                "time",
                i,
                "more than 10 s (MAX_STEP) after the previous time",
            ));
        }
    }
    let y0 = log.measured[0];
    if log.measured.iter().all(|&y| y == y0) {
        return Err(bad(
            k,
            "measured",
            0,
            "no motion: the measured angle never changes",
        ));
    }
    Ok(())
}

/// The fit's problem: logs, fixed parameters and the map between coordinates and parameters.
struct Problem<'a> {
    logs: &'a [ServoLog<'a>],
    base: ServoParams,
    which: &'a [ServoParam],
    scales: Vec<Real>,
    m: usize,
    /// Simulation buffer, one log at a time.
    sim: Vec<Real>,
    /// Relative finite-difference step, `ε^(1/3)`.
    fd_step: Real,
}

impl Problem<'_> {
    fn params(&self, x: &DVector<Real>) -> ServoParams {
        let mut p = self.base;
        for (j, w) in self.which.iter().enumerate() {
            let v = if w.is_positive() {
                ComplexField::exp(x[j])
            } else {
                x[j] * self.scales[j]
            };
            w.set(&mut p, v);
        }
        p
    }

    /// The coordinates: the fitted parameters', then the initial angle of each log (its first measured angle).
    fn coordinates(&self, p: &ServoParams) -> DVector<Real> {
        DVector::from_iterator(
            self.which.len() + self.logs.len(),
            self.which
                .iter()
                .enumerate()
                .map(|(j, w)| {
                    let v = w.get(p);
                    if w.is_positive() {
                        ComplexField::ln(v)
                    } else {
                        v / self.scales[j]
                    }
                })
                .chain(self.logs.iter().map(|l| l.measured[0])),
        )
    }

    /// Whether coordinate `j` is bounded below by 0.
    fn bounded(&self, j: usize) -> bool {
        j < self.which.len() && !self.which[j].is_positive()
    }

    /// The residuals at `x` into `r`; `false` if `x` is outside the model's domain.
    fn residuals(&mut self, x: &DVector<Real>, r: &mut DVector<Real>) -> bool {
        let p = self.params(x);
        if p.validate().is_err() {
            return false;
        }
        let mut row = 0;
        let n_params = self.which.len();
        for (k, log) in self.logs.iter().enumerate() {
            let n = log.time.len();
            let mut servo = match HobbyServo::new(p) {
                Ok(s) => s,
                Err(_) => return false,
            };
            let start = ServoState::at_rest(&p, x[n_params + k]);
            if servo.set_state(start).is_err() {
                return false;
            }
            let sim = &mut self.sim[..n];
            servo.simulate_unchecked(log.time, log.command, log.load, sim);
            for i in 0..n {
                r[row] = log.measured[i] - sim[i];
                row += 1;
            }
        }
        r.iter().all(|v| v.is_finite())
    }

    /// The Jacobian of the residuals at `x` by central differences (forward at the bound 0 of a coordinate
    /// that may be 0; backward if the forward point is outside the domain).
    fn jacobian(&mut self, x: &DVector<Real>, r0: &DVector<Real>, jac: &mut DMatrix<Real>) -> bool {
        let n = x.len();
        let mut rp = DVector::zeros(self.m);
        let mut rm = DVector::zeros(self.m);
        for j in 0..n {
            // ε^(1/3): the step that balances truncation and rounding for central differences.
            let h = self.fd_step * (1.0 + bipedyn_core::math::abs(x[j]));
            let lower_bound = self.bounded(j);
            let mut xp = x.clone();
            xp[j] += h;
            let mut xm = x.clone();
            xm[j] -= h;
            let plus = self.residuals(&xp, &mut rp);
            let minus = !(lower_bound && xm[j] < 0.0) && self.residuals(&xm, &mut rm);
            let col = match (plus, minus) {
                (true, true) => (&rp - &rm) / (2.0 * h),
                // One-sided, second order: (−3 r(x) + 4 r(x ± h) − r(x ± 2h)) / (±2h).
                (true, false) => {
                    let mut x2 = x.clone();
                    x2[j] += 2.0 * h;
                    if !self.residuals(&x2, &mut rm) {
                        return false;
                    }
                    (&rp * 4.0 - r0 * 3.0 - &rm) / (2.0 * h)
                }
                (false, true) => {
                    let mut x2 = x.clone();
                    x2[j] -= 2.0 * h;
                    if !self.residuals(&x2, &mut rp) {
                        return false;
                    }
                    (r0 * 3.0 - &rm * 4.0 + &rp) / (2.0 * h)
                }
                (false, false) => return false,
            };
            // Residuals are y − θ: the Jacobian of r.
            jac.set_column(j, &col);
        }
        true
    }
}

/// Fits the parameters [`FitOptions::parameters`] of the servo model to the logs, starting from `initial`
/// (which also gives the fixed parameters: command rate, quanta, substep). See the module docs for the
/// problem, the method and the standard errors.
///
/// Errors: [`Error::InvalidLog`] for a log too short (< 3 samples), with fields of different lengths, a
/// non-finite entry, times that do not increase (or jump by more than [`MAX_STEP`]) or no motion (a constant
/// measured angle), naming the log, the field and the index; [`Error::InvalidParameter`] for an invalid
/// `initial`, an empty or repeated parameter list, no logs, fewer residuals than parameters; and
/// [`Error::Unidentifiable`] if the logs do not determine the parameters (see the module docs).
pub fn fit_servo(
    logs: &[ServoLog<'_>],
    initial: &ServoParams,
    options: &FitOptions,
) -> Result<ServoFit> {
    initial.validate()?;
    let which = &options.parameters[..];
    let n = which.len();
    if n == 0 {
        return Err(super::invalid(
            "FitOptions.parameters",
            0.0,
            "must name at least one parameter",
        ));
    }
    for (j, w) in which.iter().enumerate() {
        if which[..j].contains(w) {
            return Err(super::invalid(
                "FitOptions.parameters",
                j as Real,
                "must not repeat a parameter",
            ));
        }
    }
    super::non_negative("FitOptions.tolerance", options.tolerance)?;
    super::positive("FitOptions.initial_damping", options.initial_damping)?;
    if logs.is_empty() {
        return Err(super::invalid("logs", 0.0, "at least one log is needed"));
    }
    for (k, log) in logs.iter().enumerate() {
        check_log(k, log)?;
    }
    let m: usize = logs.iter().map(|l| l.time.len()).sum();
    let n_params = n;
    // The coordinates: the parameters and one initial angle per log.
    let n = n_params + logs.len();
    if m <= n {
        return Err(super::invalid(
            "logs",
            m as Real,
            "fewer residuals than parameters to fit (need more samples)",
        ));
    }
    let longest = logs.iter().map(|l| l.time.len()).max().unwrap_or(0);
    let mut prob = Problem {
        logs,
        base: *initial,
        which,
        scales: which.iter().map(|w| w.scale(initial)).collect(),
        m,
        sim: alloc::vec![0.0; longest],
        fd_step: ComplexField::powf(Real::EPSILON, 1.0 / 3.0),
    };

    let mut x = prob.coordinates(initial);
    let mut r = DVector::zeros(m);
    if !prob.residuals(&x, &mut r) {
        return Err(super::invalid(
            "initial",
            0.0,
            "the simulated response at the initial parameters is not finite",
        ));
    }
    let mut cost = r.norm_squared();
    let mut jac = DMatrix::zeros(m, n);
    let mut diag = DVector::<Real>::zeros(n);
    let mut lambda = -1.0;
    let mut nu = 2.0;
    let mut r_trial = DVector::zeros(m);
    let mut iterations = 0;
    let mut converged = false;
    let mut need_jacobian = true;
    while iterations < options.max_iterations {
        if need_jacobian {
            if !prob.jacobian(&x, &r, &mut jac) {
                break;
            }
            need_jacobian = false;
        }
        iterations += 1;
        let jtj = jac.tr_mul(&jac);
        let g = jac.tr_mul(&r);
        for j in 0..n {
            diag[j] = diag[j].max(ComplexField::sqrt(jtj[(j, j)]));
        }
        if lambda < 0.0 {
            lambda = options.initial_damping;
        }
        // Solve (JᵀJ + λ D²) δ = −Jᵀr.
        let mut a = jtj.clone();
        for j in 0..n {
            let d = if diag[j] > 0.0 { diag[j] } else { 1.0 };
            a[(j, j)] += lambda * d * d;
        }
        let delta = match a.cholesky() {
            Some(c) => -c.solve(&g),
            None => {
                lambda *= nu;
                nu *= 2.0;
                continue;
            }
        };
        let mut x_trial = &x + &delta;
        for (j, w) in which.iter().enumerate() {
            if !w.is_positive() && x_trial[j] < 0.0 {
                x_trial[j] = 0.0;
            }
        }
        let step = &x_trial - &x;
        let predicted = -(2.0 * g.dot(&step) + (&jac * &step).norm_squared());
        let ok = prob.residuals(&x_trial, &mut r_trial);
        let trial_cost = if ok {
            r_trial.norm_squared()
        } else {
            Real::INFINITY
        };
        let actual = cost - trial_cost;
        let rho = if predicted > 0.0 {
            actual / predicted
        } else {
            -1.0
        };
        if ok && rho > 1.0e-4 {
            // Accepted (Nielsen's update of λ).
            let scaled_step = step.component_mul(&diag).norm();
            let scaled_x = x.component_mul(&diag).norm();
            x = x_trial;
            core::mem::swap(&mut r, &mut r_trial);
            let relative_drop = actual / cost.max(Real::MIN_POSITIVE);
            cost = trial_cost;
            let t = 2.0 * rho - 1.0;
            lambda *= (1.0 / 3.0 as Real).max(1.0 - t * t * t);
            nu = 2.0;
            need_jacobian = true;
            if relative_drop <= options.tolerance
                || scaled_step <= options.tolerance * (scaled_x + options.tolerance)
            {
                converged = true;
                break;
            }
        } else {
            lambda *= nu;
            nu *= 2.0;
            if lambda > 1.0e16 {
                // No step lowers the cost: a minimum to the resolution of the finite differences.
                converged = true;
                break;
            }
        }
    }

    // Covariance at the optimum.
    if need_jacobian && !prob.jacobian(&x, &r, &mut jac) {
        return Err(super::invalid(
            "fit",
            cost,
            "the Jacobian at the final parameters is not finite",
        ));
    }
    let names = |idx: &mut dyn Iterator<Item = usize>| -> String {
        let mut s = String::new();
        for (k, j) in idx.enumerate() {
            if k > 0 {
                s.push_str(", ");
            }
            if j < n_params {
                s.push_str(which[j].as_str());
            } else {
                s.push_str(&alloc::format!("initial angle of log {}", j - n_params));
            }
        }
        s
    };
    let norms: Vec<Real> = (0..n).map(|j| jac.column(j).norm()).collect();
    if let Some(j) = norms.iter().position(|&c| c <= 0.0 || c.is_nan()) {
        return Err(Error::Unidentifiable {
            parameters: names(&mut core::iter::once(j)),
            reason: "the response does not depend on it",
        });
    }
    let mut jn = jac.clone();
    for j in 0..n {
        let c = norms[j];
        jn.column_mut(j).scale_mut(1.0 / c);
    }
    let svd = jn.svd(false, true);
    let (smax, smin, kmin) = {
        let s = &svd.singular_values;
        let mut kmin = 0;
        for k in 0..s.len() {
            if s[k] < s[kmin] {
                kmin = k;
            }
        }
        (s.max(), s[kmin], kmin)
    };
    if smin <= UNIDENTIFIABLE_RATIO * smax || smin.is_nan() {
        let v_t = svd
            .v_t
            .as_ref()
            .ok_or_else(|| super::invalid("fit", 0.0, "no SVD"))?;
        let null = v_t.row(kmin);
        let big = null.iter().map(|v| v.abs()).fold(0.0, Real::max);
        let involved: Vec<usize> = (0..n).filter(|&j| null[j].abs() > 0.1 * big).collect();
        return Err(Error::Unidentifiable {
            parameters: names(&mut involved.into_iter()),
            reason: "a combination of them leaves the response unchanged; fix one (or add a log with a known load)",
        });
    }
    let jtj = jac.tr_mul(&jac);
    let inv = jtj
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or_else(|| super::invalid("fit", 0.0, "JᵀJ is not positive definite"))?;
    let s2 = cost / (m - n) as Real;
    let params = prob.params(&x);
    let mut values = Vec::with_capacity(n_params);
    let mut standard_errors = Vec::with_capacity(n_params);
    for (j, w) in which.iter().enumerate() {
        let v = w.get(&params);
        let sx = ComplexField::sqrt(s2 * inv[(j, j)]);
        values.push(v);
        standard_errors.push(if w.is_positive() {
            v * sx
        } else {
            prob.scales[j] * sx
        });
    }
    let initial_angles = x.as_slice()[n_params..].to_vec();
    let n = n_params;
    let mut correlation = alloc::vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            correlation[i * n + j] = inv[(i, j)] / ComplexField::sqrt(inv[(i, i)] * inv[(j, j)]);
        }
    }
    Ok(ServoFit {
        params,
        parameters: which.to_vec(),
        values,
        standard_errors,
        correlation,
        initial_angles,
        residual_sum_of_squares: cost,
        residual_rms: ComplexField::sqrt(cost / m as Real),
        residual_count: m,
        iterations,
        converged,
    })
}
