//! Variational equations: the state together with its sensitivity `Φ = ∂x(t)/∂x(t0)`, carried through
//! impacts by saltation matrices.
//!
//! In a mode, `Φ' = (∂f/∂x) Φ`. At a jump `x⁺ = R(x⁻)` triggered by the guard `g(x) = 0`, the event time
//! depends on the initial state, and the sensitivity jumps by the saltation matrix (Aizerman & Gantmacher
//! 1958; see also Leine & Nijmeijer, *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*, 2004,
//! eq. 7.19):
//!
//! `Φ⁺ = S Φ⁻,  S = DR + (f⁺ − DR f⁻) ∇gᵀ / (∇g · f⁻)`,
//!
//! with `f⁻ = f(mode⁻, x⁻)`, `f⁺ = f(mode⁺, x⁺)` and `DR = ∂R/∂x⁻`. That is the sensitivity of the *flow*
//! after the event, used for jumps inside a stride (controller phase switches). At the heel strike that ends a
//! stride the Poincaré map stops at the event itself, so there the sensitivity is
//! `DR (I − f⁻∇gᵀ/(∇g·f⁻)) Φ⁻` ([`poincare_jump`]). A stride Jacobian obtained this way is exact up to the
//! integration tolerance, independent of any finite-difference step.

use crate::error::{Error, Result};
use crate::hybrid::{HybridSystem, JumpEvent, Lifted};
use crate::math::{SMat, SVec};
use crate::ode::OdeState;

/// The state `x` and its sensitivity `Φ` (N + N² components).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Augmented<const N: usize> {
    /// The state.
    pub x: SVec<N>,
    /// `∂x/∂x0`, N × N.
    pub phi: SMat<N>,
}

impl<const N: usize> Augmented<N> {
    /// `x` with `Φ = I`.
    pub fn identity(x: SVec<N>) -> Self {
        Self {
            x,
            phi: SMat::<N>::identity(),
        }
    }
}

impl<const N: usize> OdeState for Augmented<N> {
    const DIM: usize = N + N * N;
    #[inline(always)]
    fn zero() -> Self {
        Self {
            x: SVec::<N>::zeros(),
            phi: SMat::<N>::zeros(),
        }
    }
    #[inline(always)]
    fn axpy(&mut self, a: f64, o: &Self) {
        OdeState::axpy(&mut self.x, a, &o.x);
        OdeState::axpy(&mut self.phi, a, &o.phi);
    }
    #[inline(always)]
    fn scale_by(&mut self, a: f64) {
        OdeState::scale_by(&mut self.x, a);
        OdeState::scale_by(&mut self.phi, a);
    }
    /// Error control on the state only, scaled to the RMS over the state's `N` components (the sensitivity is
    /// integrated on the steps the state chooses: same accuracy order, without the step-size penalty of
    /// controlling `N²` more components). The test `finite_difference_and_variational_jacobians_agree`
    /// checks the resulting Jacobians against central differences to 1e-6.
    #[inline(always)]
    fn scaled_sq_sum(v: &Self, y0: &Self, y1: &Self, rtol: f64, atol: f64) -> f64 {
        <SVec<N> as OdeState>::scaled_sq_sum(&v.x, &y0.x, &y1.x, rtol, atol)
            * ((N + N * N) as f64 / N as f64)
    }
    #[inline(always)]
    fn all_finite(&self) -> bool {
        self.x.all_finite() && OdeState::all_finite(&self.phi)
    }
}

impl<const N: usize> Lifted<N> for Augmented<N> {
    #[inline(always)]
    fn x(&self) -> SVec<N> {
        self.x
    }
    #[inline(always)]
    fn lifted_rhs<H: HybridSystem<N>>(sys: &H, mode: H::Mode, t: f64, y: &Self) -> Self {
        let f = sys.rhs(mode, t, &y.x);
        let a = sys
            .rhs_jacobian(mode, t, &y.x)
            .unwrap_or_else(SMat::<N>::zeros);
        Self {
            x: f,
            phi: a * y.phi,
        }
    }
    fn check_mode<H: HybridSystem<N>>(sys: &H, mode: H::Mode, t: f64, y: &Self) -> Result<()> {
        if sys.rhs_jacobian(mode, t, &y.x).is_none() {
            return Err(Error::InvalidParameter {
                name: "HybridSystem::rhs_jacobian".into(),
                value: f64::NAN,
                reason: "the system does not provide df/dx in this mode (needed by the variational equations)",
            });
        }
        Ok(())
    }
    fn lifted_jump<H: HybridSystem<N>>(
        sys: &H,
        y: &Self,
        jump: &JumpEvent<H::Mode, N>,
    ) -> Result<Self> {
        let JumpEvent {
            from,
            guard,
            t,
            to,
            x_plus,
            section,
        } = *jump;
        let s = if section {
            poincare_jump(sys, from, guard, t, &y.x)?
        } else {
            saltation(sys, from, guard, t, &y.x, to, &x_plus)?
        };
        Ok(Self {
            x: x_plus,
            phi: s * y.phi,
        })
    }
}

/// The derivative of `x⁺ = R(x(T(x0)))` for a Poincaré section at the guard: the event time `T` varies with
/// the initial state, `∂T/∂x0 = −∇gᵀΦ/(∇g·f⁻)`, so `∂x⁺/∂x0 = DR (I − f⁻∇gᵀ/(∇g·f⁻)) Φ⁻`.
pub fn poincare_jump<H: HybridSystem<N>, const N: usize>(
    sys: &H,
    mode: H::Mode,
    i: usize,
    t: f64,
    x_minus: &SVec<N>,
) -> Result<SMat<N>> {
    let (dr, grad, fm, denom) = jump_parts(sys, mode, i, t, x_minus)?;
    Ok(dr * (SMat::<N>::identity() - fm * grad.transpose() / denom))
}

fn jump_parts<H: HybridSystem<N>, const N: usize>(
    sys: &H,
    mode: H::Mode,
    i: usize,
    t: f64,
    x_minus: &SVec<N>,
) -> Result<(SMat<N>, SVec<N>, SVec<N>, f64)> {
    let dr = sys.reset_jacobian(mode, i, t, x_minus).ok_or_else(|| Error::InvalidParameter {
        name: "HybridSystem::reset_jacobian".into(),
        value: i as f64,
        reason: "the system does not provide dR/dx for this guard (needed by the variational equations)",
    })?;
    let grad = sys.guard_gradient(mode, i, t, x_minus).ok_or_else(|| Error::InvalidParameter {
        name: "HybridSystem::guard_gradient".into(),
        value: i as f64,
        reason: "the system does not provide dg/dx for this guard (needed by the variational equations)",
    })?;
    let fm = sys.rhs(mode, t, x_minus);
    let denom = grad.dot(&fm);
    if denom == 0.0 || !denom.is_finite() {
        return Err(Error::Singular {
            what: "jump sensitivity (grazing impact: ∇g·f = 0)",
        });
    }
    Ok((dr, grad, fm, denom))
}

/// The saltation matrix of the jump of guard `i` from `(mode, x⁻)` to `(mode_to, x⁺)` (see the module doc).
pub fn saltation<H: HybridSystem<N>, const N: usize>(
    sys: &H,
    mode: H::Mode,
    i: usize,
    t: f64,
    x_minus: &SVec<N>,
    mode_to: H::Mode,
    x_plus: &SVec<N>,
) -> Result<SMat<N>> {
    let (dr, grad, fm, denom) = jump_parts(sys, mode, i, t, x_minus)?;
    let fp = sys.rhs(mode_to, t, x_plus);
    Ok(dr + (fp - dr * fm) * grad.transpose() / denom)
}
