//! Hip-torque controllers for the general biped (the paper's section VI.D).
//!
//! A [`Controller`] maps (controller phase, state `[q1, u1, q3, u3]`, time, parameters) to the hip torque `T`,
//! the generalised force of `q3` (positive `T` drives `q3` up). A controller may have phases: the crossing of
//! its phase guard (falling through zero) moves it to the next phase, and every heel strike restarts it in
//! phase 0. The time argument is the hybrid time; the stride map starts each step at `t = 0`, so within a
//! stride it is the time since heel strike.

use crate::error::{finite, Result};
use crate::math::SVec;
use crate::walkers::BipedParams;

/// A hip-torque law.
pub trait Controller: Send + Sync + Clone + core::fmt::Debug {
    /// The hip torque.
    fn torque(&self, phase: u8, x: &SVec<4>, t: f64, params: &BipedParams) -> f64;
    /// `∂T/∂x` (for the variational equations). Default: central differences.
    fn torque_gradient(&self, phase: u8, x: &SVec<4>, t: f64, params: &BipedParams) -> SVec<4> {
        let mut g = SVec::<4>::zeros();
        for j in 0..4 {
            let h = 1e-6 * (1.0 + x[j].abs());
            let mut xp = *x;
            xp[j] += h;
            let mut xm = *x;
            xm[j] -= h;
            g[j] = (self.torque(phase, &xp, t, params) - self.torque(phase, &xm, t, params))
                / (2.0 * h);
        }
        g
    }
    /// Whether `phase` ends at a guard crossing.
    fn has_phase_guard(&self, _phase: u8) -> bool {
        false
    }
    /// The guard ending `phase` (the phase ends when it falls through zero).
    fn phase_guard(&self, _phase: u8, _x: &SVec<4>) -> f64 {
        1.0
    }
    /// Its gradient with respect to the state.
    fn phase_guard_gradient(&self, _phase: u8, _x: &SVec<4>) -> SVec<4> {
        SVec::<4>::zeros()
    }
    /// Checks the controller's parameters.
    fn validate(&self) -> Result<()> {
        Ok(())
    }
}

/// No torque: the passive walker.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoTorque;

impl Controller for NoTorque {
    #[inline(always)]
    fn torque(&self, _phase: u8, _x: &SVec<4>, _t: f64, _p: &BipedParams) -> f64 {
        0.0
    }
    #[inline(always)]
    fn torque_gradient(&self, _phase: u8, _x: &SVec<4>, _t: f64, _p: &BipedParams) -> SVec<4> {
        SVec::<4>::zeros()
    }
}

/// The paper's hip state machine (section VI.D): in **HipSwing** (phase 0, entered at every heel strike) the
/// paper's hip torque is
///
/// `T_h = −P (q3 − q3_ref) − D u1`
///
/// — the law exactly as the paper writes it, in the paper's sign convention, with the damping acting on the
/// stance-leg rate `u1`; once the swing leg has passed the reference angle (`q3` falls through `q3_ref`) the
/// machine enters **HipFree** (phase 1) and applies no torque until the next heel strike.
///
/// **Sign convention.** The paper follows the Cornell walker equations (Garcia et al.), where the hip torque
/// enters the swing-leg equation as `−T_h`: `T_h` acts on the swing leg with the opposite sign of `q3`.
/// [`Controller::torque`] returns the generalised force of `q3` (positive drives `q3` up), so this
/// controller returns `−T_h = P (q3 − q3_ref) + D u1`. With that convention positive gains give the
/// flat-ground gait: `HipPd { p: 0.1, d: 0.5, q3_ref: 0.0 }` walks [`BipedParams::flat_ground`] with
/// `q1* ≈ 0.165`, step time ≈ 2.525, spectral radius ≈ 0.71 (test `paper_gains_with_the_paper_sign_walk`).
///
/// The paper gives neither gains nor the reference; the defaults `P = 0.1`, `D = 0.5`, `q3_ref = 0` (ours,
/// from a scan of positive gains: the swing leg pulled towards the stance leg and damped on the stance-leg rate)
/// give a stable period-one gait of the paper's flat-ground walker ([`BipedParams::flat_ground`]):
/// `q1* ≈ 0.165`, step time ≈ 2.525, step length ≈ 0.395, spectral radius ≈ 0.71 (test
/// `powered_walker_default_gait_is_stable`). Negative gains are allowed too: `P = −0.2, D = −0.4,
/// q3_ref = −0.4` pushes the swing leg forward until it passes −0.4 and gives a longer, more stable step
/// (`q1* ≈ 0.188`, step ≈ 0.45, spectral radius ≈ 0.51).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct HipPd {
    /// Proportional gain P of the paper's law (torque per rad, paper's sign convention).
    pub p: f64,
    /// Derivative gain D of the paper's law (torque per rad/s of u1, paper's sign convention).
    pub d: f64,
    /// Reference swing angle q3_ref (rad); negative = swing leg ahead of the stance leg.
    pub q3_ref: f64,
}

impl Default for HipPd {
    fn default() -> Self {
        Self {
            p: 0.1,
            d: 0.5,
            q3_ref: 0.0,
        }
    }
}

impl HipPd {
    /// The torque of [`Controller::torque`] with its inputs checked: `phase` must be [`HIP_SWING`] or
    /// [`HIP_FREE`], and the state finite ([`crate::Error::InvalidParameter`], [`crate::Error::NonFinite`]).
    pub fn torque_checked(&self, phase: u8, x: &SVec<4>) -> Result<f64> {
        if phase > HIP_FREE {
            return Err(crate::Error::InvalidParameter {
                name: "HipPd phase".into(),
                value: f64::from(phase),
                reason: "must be 0 (HipSwing) or 1 (HipFree)",
            });
        }
        crate::error::check_state("x", x.as_slice())?;
        Ok(self.torque(phase, x, 0.0, &BipedParams::default()))
    }
}

/// Phase 0 of [`HipPd`].
pub const HIP_SWING: u8 = 0;
/// Phase 1 of [`HipPd`].
pub const HIP_FREE: u8 = 1;

impl Controller for HipPd {
    #[inline]
    fn torque(&self, phase: u8, x: &SVec<4>, _t: f64, _p: &BipedParams) -> f64 {
        if phase == HIP_SWING {
            // The generalised force of q3 is −T_h (see the type's docs).
            self.p * (x[2] - self.q3_ref) + self.d * x[1]
        } else {
            0.0
        }
    }
    fn torque_gradient(&self, phase: u8, _x: &SVec<4>, _t: f64, _p: &BipedParams) -> SVec<4> {
        if phase == HIP_SWING {
            SVec::<4>::new(0.0, self.d, self.p, 0.0)
        } else {
            SVec::<4>::zeros()
        }
    }
    fn has_phase_guard(&self, phase: u8) -> bool {
        phase == HIP_SWING
    }
    fn phase_guard(&self, _phase: u8, x: &SVec<4>) -> f64 {
        x[2] - self.q3_ref
    }
    fn phase_guard_gradient(&self, _phase: u8, _x: &SVec<4>) -> SVec<4> {
        SVec::<4>::new(0.0, 0.0, 1.0, 0.0)
    }
    fn validate(&self) -> Result<()> {
        finite("HipPd.p", self.p)?;
        finite("HipPd.d", self.d)?;
        finite("HipPd.q3_ref", self.q3_ref)
    }
}
