//! ZMP preview control on the cart-table model (Kajita et al. 2003).
//!
//! The cart-table model reduces the biped to its centre of mass `c` at a constant height `z_c` above the floor;
//! with the jerk `u = c⃛` as input and sampling time `Δt`, each horizontal axis is the discrete system
//!
//! ```text
//! x(k+1) = A x(k) + B u(k),  x = [c, ċ, c̈]ᵀ,
//! A = [[1, Δt, Δt²/2], [0, 1, Δt], [0, 0, 1]],  B = [Δt³/6, Δt²/2, Δt]ᵀ,
//! p(k) = C x(k),  C = [1, 0, −z_c/g]          (the ZMP of the cart on the table)
//! ```
//!
//! The preview servo of Katayama et al. (1985) as used by S. Kajita et al., "Biped walking pattern generation by
//! using preview control of zero-moment point", *Proc. IEEE ICRA* 2003, pp. 1620–1626, minimises
//! `Σ Q e(k)² + R u(k)²` with `e = p − p_ref`, giving
//!
//! ```text
//! u(k) = −G_i Σ_{i≤k} e(i) − G_x x(k) − Σ_{j=1}^{N} G_p(j) p_ref(k + j)
//! ```
//!
//! from the Riccati solution `P` of the augmented system `Ã = [[1, CA], [0, A]]`, `B̃ = [CB; B]`,
//! `Q̃ = diag(Q, 0, 0, 0)`: `[G_i, G_x] = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ P Ã`, `A_c = Ã − B̃ [G_i, G_x]`,
//! `X(1) = −A_cᵀ P [1, 0, 0, 0]ᵀ`, `G_p(1) = −G_i`, `G_p(j) = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ X(j−1)`,
//! `X(j) = A_cᵀ X(j−1)` ([`solve_dare`] solves the Riccati equation).

use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::math::{Matrix3, Real, Vector3};
use crate::na::{Matrix1x4, Matrix4, RowVector3, Vector4};

/// Options of the preview controller.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PreviewOptions {
    /// Weight of the ZMP tracking error (Kajita 2003: 1).
    pub q_error: Real,
    /// Weight of the jerk (Kajita 2003: 1e-6).
    pub r_jerk: Real,
    /// Preview horizon in seconds (Kajita 2003: 1.6 s).
    pub horizon: Real,
}

impl Default for PreviewOptions {
    fn default() -> Self {
        Self {
            q_error: 1.0,
            r_jerk: 1e-6,
            horizon: 1.6,
        }
    }
}

/// The cart-table preview controller of one horizontal axis (both axes share it).
#[derive(Clone, Debug, PartialEq)]
pub struct PreviewController {
    /// Sampling time (s).
    pub dt: Real,
    /// CoM height above the floor (m).
    pub z_c: Real,
    /// Gravity (m/s²).
    pub g: Real,
    /// `A` of the cart-table model.
    pub a: Matrix3,
    /// `B` of the cart-table model.
    pub b: Vector3,
    /// `C` of the cart-table model (the ZMP output).
    pub c: RowVector3<Real>,
    /// Integral gain `G_i`.
    pub gain_integral: Real,
    /// State gain `G_x`.
    pub gain_state: RowVector3<Real>,
    /// Preview gains `G_p(1) … G_p(N)`.
    pub gain_preview: Vec<Real>,
    /// Solution of the Riccati equation of the augmented system.
    pub riccati: Matrix4<Real>,
    /// The preview gains' recursion, for [`PreviewController::preview_terms`].
    recursion: PreviewRecursion,
}

/// `G_p(j) = wᵀ X(j − 1)` for `j ≥ 2` with `X(j) = A_cᵀ X(j − 1)` and `w = B̃ / (R + B̃ᵀPB̃)` (the gain design of
/// the module docs, `X(j)` written `X_j` below): what [`PreviewController::preview_terms`] needs to sum the
/// preview by a recursion instead of term by term.
#[derive(Clone, Debug, PartialEq)]
struct PreviewRecursion {
    /// `A_cᵀ`.
    ac_t: Matrix4<Real>,
    /// `w`.
    w: Vector4<Real>,
    /// `X_1`, `X_{N−1}` and `Σ_{j=1}^{N−1} X_j` (zero for a horizon of one sample).
    first: Vector4<Real>,
    last: Vector4<Real>,
    sum: Vector4<Real>,
}

/// The cart-table trajectory of one axis: CoM position, velocity, acceleration and the cart's ZMP, per sample.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct CartTrajectory {
    /// CoM position (m).
    pub com: Vec<Real>,
    /// CoM velocity (m/s).
    pub com_velocity: Vec<Real>,
    /// CoM acceleration (m/s²).
    pub com_acceleration: Vec<Real>,
    /// ZMP of the cart-table model, `c − z_c c̈ / g` (m).
    pub zmp: Vec<Real>,
}

/// Solves the discrete algebraic Riccati equation `P = AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q` for a single input by
/// the Riccati recursion from `P = Q` (value iteration), stopping when an update changes `P` by less than 1e-14
/// relative. For the cart-table system this takes a few thousand 4×4 updates (under a millisecond); the
/// recursion is used rather than a doubling algorithm because the augmented system has all its open-loop
/// eigenvalues at 1, where doubling lost accuracy in our tests. Errors after 10⁶ updates.
///
/// The recursion runs in `f64` in every build: with the feature `f32` the arguments are widened and the
/// solution rounded to `f32` at the end. In `f32` itself the updates stall at a change of about 1e-6 relative
/// (round-off of `P`'s largest entries), far from the 1e-14 the slow linear convergence needs, and the
/// recursion would end on its budget (a design done once per controller, not per sample).
pub fn solve_dare(
    a: &Matrix4<Real>,
    b: &Vector4<Real>,
    q: &Matrix4<Real>,
    r: Real,
) -> Result<Matrix4<Real>> {
    let (a, b, q, r) = (
        a.cast::<f64>(),
        b.cast::<f64>(),
        q.cast::<f64>(),
        crate::math::widen(r),
    );
    let mut p = q;
    const MAX: usize = 1_000_000;
    for _ in 0..MAX {
        let s = r + (b.transpose() * p * b)[0];
        if !(s.is_finite() && s > 0.0) {
            break;
        }
        let atpb = a.transpose() * (p * b);
        let next = a.transpose() * p * a - atpb * atpb.transpose() / s + q;
        let next = (next + next.transpose()) * 0.5;
        let change = (next - p).abs().max();
        p = next;
        if change <= 1e-14 * p.abs().max() {
            return Ok(p.cast::<Real>());
        }
    }
    let residual = dare_residual_f64(&a, &b, &q, r, &p);
    Err(Error::NotConverged {
        iterations: MAX,
        residual: residual as Real,
        stopped_by: "the Riccati iteration's budget",
    })
}

/// Largest entry of the Riccati residual `AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q − P`.
pub fn dare_residual(
    a: &Matrix4<Real>,
    b: &Vector4<Real>,
    q: &Matrix4<Real>,
    r: Real,
    p: &Matrix4<Real>,
) -> Real {
    let s = r + (b.transpose() * p * b)[0];
    let pb = p * b;
    let res = a.transpose() * p * a - a.transpose() * pb * pb.transpose() * a / s + q - p;
    res.abs().max()
}

/// [`dare_residual`] in `f64` (the precision of [`solve_dare`]'s recursion in every build).
fn dare_residual_f64(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> f64 {
    let s = r + (b.transpose() * p * b)[0];
    let pb = p * b;
    let res = a.transpose() * p * a - a.transpose() * pb * pb.transpose() * a / s + q - p;
    res.abs().max()
}

impl PreviewController {
    /// Designs the controller for sampling time `dt`, CoM height `z_c` and gravity `g`.
    pub fn new(dt: Real, z_c: Real, g: Real, options: &PreviewOptions) -> Result<Self> {
        use crate::check::positive;
        positive("dt", dt)?;
        positive("z_c", z_c)?;
        positive("g", g)?;
        positive("PreviewOptions.q_error", options.q_error)?;
        positive("PreviewOptions.r_jerk", options.r_jerk)?;
        positive("PreviewOptions.horizon", options.horizon)?;
        let n = libm_round(options.horizon / dt).max(1.0) as usize;
        if n > 100_000 {
            return Err(Error::InvalidParameter {
                name: alloc::string::String::from("PreviewOptions.horizon"),
                value: options.horizon,
                reason: "more than 100 000 preview samples",
            });
        }
        let a = Matrix3::new(1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
        let b = Vector3::new(dt * dt * dt / 6.0, dt * dt / 2.0, dt);
        let c = RowVector3::new(1.0, 0.0, -z_c / g);
        let ca = c * a;
        let cb = (c * b)[0];
        let mut at = Matrix4::zeros();
        at[(0, 0)] = 1.0;
        for k in 0..3 {
            at[(0, 1 + k)] = ca[k];
            for l in 0..3 {
                at[(1 + k, 1 + l)] = a[(k, l)];
            }
        }
        let bt = Vector4::new(cb, b[0], b[1], b[2]);
        let mut qt = Matrix4::zeros();
        qt[(0, 0)] = options.q_error;
        let p = solve_dare(&at, &bt, &qt, options.r_jerk)?;
        let s = options.r_jerk + (bt.transpose() * p * bt)[0];
        let k: Matrix1x4<Real> = bt.transpose() * p * at / s;
        let gain_integral = k[0];
        let gain_state = RowVector3::new(k[1], k[2], k[3]);
        let ac = at - bt * k;
        let mut x = -(ac.transpose() * p * Vector4::new(1.0, 0.0, 0.0, 0.0));
        let mut gain_preview = Vec::with_capacity(n);
        gain_preview.push(-gain_integral);
        let mut recursion = PreviewRecursion {
            ac_t: ac.transpose(),
            w: bt / s,
            first: if n > 1 { x } else { Vector4::zeros() },
            last: Vector4::zeros(),
            sum: Vector4::zeros(),
        };
        for _ in 1..n {
            gain_preview.push((bt.transpose() * x)[0] / s);
            recursion.last = x;
            recursion.sum += x;
            x = ac.transpose() * x;
        }
        Ok(Self {
            dt,
            z_c,
            g,
            a,
            b,
            c,
            gain_integral,
            gain_state,
            gain_preview,
            riccati: p,
            recursion,
        })
    }

    /// The preview term `Σ_{j=1}^{N} G_p(j) p_ref(k + j)` of the control law for every sample `k` of a ZMP
    /// reference (held at its last value after its end), in O(1) per sample instead of O(N): with
    /// `V_k = Σ_{j=1}^{N−1} X_j p_ref(k + 1 + j)` the term is `G_p(1) p_ref(k + 1) + wᵀ V_k` (see
    /// `PreviewRecursion`), and shifting the window by one sample gives the backward recursion
    /// `V_k = X_1 p_ref(k + 2) + A_cᵀ (V_{k+1} − X_{N−1} p_ref(k + 1 + N))` from `V_{n−1} = p_last Σ X_j`
    /// (every sample past the end sees the last value). `A_c` is stable, so rounding errors do not grow: the
    /// terms equal the direct sums to about 1e-15 relative (a unit test checks it).
    pub fn preview_terms(&self, zmp_ref: &[Real]) -> Vec<Real> {
        let mut out = Vec::new();
        self.preview_terms_into(zmp_ref, &mut out);
        out
    }

    /// [`PreviewController::preview_terms`] into `out`, reusing its storage (resized to `zmp_ref.len()`).
    pub(crate) fn preview_terms_into(&self, zmp_ref: &[Real], out: &mut Vec<Real>) {
        let n = zmp_ref.len();
        out.clear();
        out.resize(n, 0.0);
        let Some(&last) = zmp_ref.last() else {
            return;
        };
        let np = self.gain_preview.len();
        let z = |i: usize| if i < n { zmp_ref[i] } else { last };
        let r = &self.recursion;
        let mut v = r.sum * last;
        for k in (0..n).rev() {
            if k + 1 < n {
                v = r.first * z(k + 2) + r.ac_t * (v - r.last * z(k + 1 + np));
            }
            out[k] = self.gain_preview[0] * z(k + 1) + r.w.dot(&v);
        }
    }

    /// Runs the controller along a ZMP reference (one axis, one value per sample, held constant after its end)
    /// from the state `[c0, 0, 0]`; the preview sums come from [`PreviewController::preview_terms`].
    pub fn track(&self, zmp_ref: &[Real], c0: Real) -> Result<CartTrajectory> {
        crate::check::finite_slice("zmp_ref", zmp_ref)?;
        crate::check::finite_slice("c0", &[c0])?;
        let n = zmp_ref.len();
        let mut out = CartTrajectory {
            com: Vec::with_capacity(n),
            com_velocity: Vec::with_capacity(n),
            com_acceleration: Vec::with_capacity(n),
            zmp: Vec::with_capacity(n),
        };
        let preview = self.preview_terms(zmp_ref);
        let mut x = Vector3::new(c0, 0.0, 0.0);
        let mut sum_e = 0.0;
        for k in 0..n {
            let p = (self.c * x)[0];
            out.com.push(x[0]);
            out.com_velocity.push(x[1]);
            out.com_acceleration.push(x[2]);
            out.zmp.push(p);
            sum_e += p - zmp_ref[k];
            let u = -self.gain_integral * sum_e - (self.gain_state * x)[0] - preview[k];
            x = self.a * x + self.b * u;
        }
        Ok(out)
    }
}

impl PreviewController {
    /// [`PreviewController::track`] of two axes sharing the controller (x and y of a walk), from rest at 0:
    /// bit for bit the two separate runs.
    pub fn track_pair(&self, ref_x: &[Real], ref_y: &[Real]) -> Result<[CartTrajectory; 2]> {
        let mut out = [CartTrajectory::default(), CartTrajectory::default()];
        self.track_pair_into(ref_x, ref_y, &mut [Vec::new(), Vec::new()], &mut out)?;
        Ok(out)
    }

    /// [`PreviewController::track_pair`] into `out`, reusing its storage and that of `preview` (the preview
    /// terms of the two axes, workspace).
    pub(crate) fn track_pair_into(
        &self,
        ref_x: &[Real],
        ref_y: &[Real],
        preview: &mut [Vec<Real>; 2],
        out: &mut [CartTrajectory; 2],
    ) -> Result<()> {
        crate::check::finite_slice("zmp_ref", ref_x)?;
        crate::check::finite_slice("zmp_ref", ref_y)?;
        if ref_x.len() != ref_y.len() {
            return Err(Error::SizeMismatch {
                what: "ref_y",
                expected: ref_x.len(),
                got: ref_y.len(),
            });
        }
        let n = ref_x.len();
        for o in out.iter_mut() {
            for v in [
                &mut o.com,
                &mut o.com_velocity,
                &mut o.com_acceleration,
                &mut o.zmp,
            ] {
                v.clear();
                v.reserve_exact(n);
            }
        }
        let refs = [ref_x, ref_y];
        self.preview_terms_into(ref_x, &mut preview[0]);
        self.preview_terms_into(ref_y, &mut preview[1]);
        let mut x = [Vector3::zeros(); 2];
        let mut sum_e = [0.0; 2];
        for k in 0..n {
            for a in 0..2 {
                let p = (self.c * x[a])[0];
                out[a].com.push(x[a][0]);
                out[a].com_velocity.push(x[a][1]);
                out[a].com_acceleration.push(x[a][2]);
                out[a].zmp.push(p);
                sum_e[a] += p - refs[a][k];
                let u =
                    -self.gain_integral * sum_e[a] - (self.gain_state * x[a])[0] - preview[a][k];
                x[a] = self.a * x[a] + self.b * u;
            }
        }
        Ok(())
    }
}

fn libm_round(x: Real) -> Real {
    // round-half-up for positive x without std
    let f = x - (x % 1.0);
    if x - f >= 0.5 {
        f + 1.0
    } else {
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn riccati_solution_satisfies_the_equation() {
        let ctl = PreviewController::new(0.005, 0.8, 9.81, &PreviewOptions::default()).unwrap();
        // Rebuild the augmented system to check the residual independently of the doubling iteration.
        let (a, b, c) = (ctl.a, ctl.b, ctl.c);
        let mut at = Matrix4::zeros();
        at[(0, 0)] = 1.0;
        let ca = c * a;
        for k in 0..3 {
            at[(0, 1 + k)] = ca[k];
            for l in 0..3 {
                at[(1 + k, 1 + l)] = a[(k, l)];
            }
        }
        let bt = Vector4::new((c * b)[0], b[0], b[1], b[2]);
        let mut qt = Matrix4::zeros();
        qt[(0, 0)] = 1.0;
        let res = dare_residual(&at, &bt, &qt, 1e-6, &ctl.riccati);
        assert!(res < 1e-9 * ctl.riccati.abs().max(), "residual {res:e}");
        // The closed loop is stable.
        let k = Matrix1x4::new(
            ctl.gain_integral,
            ctl.gain_state[0],
            ctl.gain_state[1],
            ctl.gain_state[2],
        );
        let ac = at - bt * k;
        let ev = ac.complex_eigenvalues();
        assert!(ev.iter().all(|e| e.norm() < 1.0), "{ev}");
        // Preview gains decay over the horizon.
        let g = &ctl.gain_preview;
        let gmax = g.iter().fold(0.0 as Real, |m, x| m.max(x.abs()));
        assert!(
            g[g.len() - 1].abs() < 1e-2 * gmax,
            "last preview gain {:e} of max {gmax:e}",
            g[g.len() - 1]
        );
    }

    /// The direct sum `Σ_{j=0}^{N−1} G_p(j+1) p̂_ref(k + 1 + j)` (the reference held after its end).
    fn direct_preview(ctl: &PreviewController, zref: &[Real]) -> Vec<Real> {
        let n = zref.len();
        let last = zref[n - 1];
        (0..n)
            .map(|k| {
                ctl.gain_preview
                    .iter()
                    .enumerate()
                    .map(|(j, g)| g * zref.get(k + 1 + j).copied().unwrap_or(last))
                    .sum()
            })
            .collect()
    }

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn recursive_preview_terms_equal_the_direct_sums() {
        // A walk-like reference (steps, ramps, a sine), shorter and longer than the horizon, two rates, and a
        // horizon of one and of two samples.
        for (dt, horizon) in [(0.005, 1.6), (0.01, 0.8), (0.005, 0.005), (0.005, 0.01)] {
            let opts = PreviewOptions {
                horizon,
                ..PreviewOptions::default()
            };
            let ctl = PreviewController::new(dt, 0.7, 9.81, &opts).unwrap();
            for n in [1, 2, 50, 1500] {
                let zref: Vec<Real> = (0..n)
                    .map(|k| {
                        let t = k as Real * dt;
                        0.1 * ((t / 0.9) as i64 % 2) as Real
                            + 0.02 * crate::math::sin(7.0 * t)
                            + 0.3 * t
                    })
                    .collect();
                let fast = ctl.preview_terms(&zref);
                let slow = direct_preview(&ctl, &zref);
                let scale = ctl.gain_preview.iter().map(|g| g.abs()).sum::<Real>()
                    * zref.iter().fold(0.0 as Real, |m, z| m.max(z.abs()));
                for k in 0..n {
                    assert!(
                        (fast[k] - slow[k]).abs() <= 1e-13 * scale,
                        "dt {dt} horizon {horizon} n {n} k {k}: {} vs {} (scale {scale:e})",
                        fast[k],
                        slow[k]
                    );
                }
            }
        }
    }

    #[test]
    fn the_cart_zmp_tracks_a_step_reference() {
        let dt = 0.005;
        let ctl = PreviewController::new(dt, 0.8, 9.81, &PreviewOptions::default()).unwrap();
        let n = 1200;
        let zref: Vec<Real> = (0..n)
            .map(|k| {
                if k < 400 {
                    0.0
                } else if k < 800 {
                    0.1
                } else {
                    -0.1
                }
            })
            .collect();
        let tr = ctl.track(&zref, 0.0).unwrap();
        // Away from the jumps the ZMP follows the reference closely; at the end the CoM has settled on it.
        for k in (300..390).chain(700..790).chain(1100..1190) {
            assert!(
                (tr.zmp[k] - zref[k]).abs() < 2e-3,
                "k = {k}: {} vs {}",
                tr.zmp[k],
                zref[k]
            );
        }
        assert!((tr.com[n - 1] + 0.1).abs() < 5e-3);
        // The trajectory is consistent: c̈ integrates to ċ integrates to c.
        for k in 1..n {
            let jerk_term = dt * dt / 6.0 * (tr.com_acceleration[k] - tr.com_acceleration[k - 1]);
            let step = tr.com[k - 1]
                + dt * tr.com_velocity[k - 1]
                + dt * dt / 2.0 * tr.com_acceleration[k - 1]
                + jerk_term;
            assert!((tr.com[k] - step).abs() < 1e-12);
        }
        // Two axes in one pass are the two single-axis runs, bit for bit.
        let zy: Vec<Real> = zref
            .iter()
            .enumerate()
            .map(|(k, z)| 0.3 * z - 1e-3 * k as Real)
            .collect();
        let [px, py] = ctl.track_pair(&zref, &zy).unwrap();
        assert_eq!(px, tr);
        assert_eq!(py, ctl.track(&zy, 0.0).unwrap());
        assert!(ctl.track_pair(&zref, &zy[1..]).is_err());
        assert!(PreviewController::new(-1.0, 0.8, 9.81, &PreviewOptions::default()).is_err());
        assert!(ctl.track(&[], 0.0).unwrap().com.is_empty());
        assert!(ctl.track(&[0.0, Real::NAN], 0.0).is_err());
    }
}
