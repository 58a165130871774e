//! The compass-gait walker (Goswami, Thuilot & Espiau 1998, "A study of the passive gait of a compass-like
//! biped robot: symmetry and chaos", Int. J. Robotics Research 17(12):1282–1301; McGeer 1990).
//!
//! Point hip mass `m_h`; two rigid legs of mass `m` whose centre of mass is at `a` from the foot and `b` from
//! the hip (`l = a + b`), no leg inertia about the centre of mass; point feet; slope γ. State `[q1, u1, q3, u3]`
//! as for the general biped (`q1` stance angle, `ψ = q1 − q3` swing-leg angle).
//!
//! **Derivation** (ours; the same equations as Goswami et al.'s, written in absolute angles `θ = q1`, `ψ`).
//! Slope frame, stance foot at the origin: `H = l(−sin θ, cos θ)`, stance CoM `a(−sin θ, cos θ)`, swing CoM
//! `H + b(sin ψ, −cos ψ)`. Kinetic energy `T = ½(m_h l² + m a² + m l²) θ̇² + ½ m b² ψ̇² − m l b cos(θ − ψ) θ̇ ψ̇`,
//! potential (height along the true vertical) `V = g[(m_h l + m a + m l) cos(θ − γ) − m b cos(ψ − γ)]`.
//! Lagrange:
//! * `(m_h l² + m a² + m l²) θ̈ − m l b cos(θ−ψ) ψ̈ − m l b sin(θ−ψ) ψ̇² − g(m_h l + m a + m l) sin(θ−γ) = 0`
//! * `m b² ψ̈ − m l b cos(θ−ψ) θ̈ + m l b sin(θ−ψ) θ̇² + g m b sin(ψ−γ) = 0`
//!
//! Heel strike (swing foot on the ground: `cos θ = cos ψ`), with `Δ = ψ⁻ − θ⁻` and post-impact `θ⁺ = ψ⁻`,
//! `ψ⁺ = θ⁻`; angular momentum of the walker about the new contact point and of the trailing leg about the hip:
//! * `[m_h l² + m a² + m l² − m l b cos Δ] θ̇⁺ + m(b² − l b cos Δ) ψ̇⁺ = [m_h l² cos Δ + m a(2 l cos Δ − b)] θ̇⁻ − m a b ψ̇⁻`
//! * `−m l b cos Δ θ̇⁺ + m b² ψ̇⁺ = −m a b θ̇⁻`
//!
//! — Goswami et al.'s `Q⁺ θ̇⁺ = Q⁻ θ̇⁻` (their eq. for the transition, with `2α = −Δ`). The general biped with
//! `M = m_h, c = b, l = a + b, I = w = r = d = 0` must give the same motion (test `compass_matches_biped`).
//! This model provides no derivatives: use [`Biped`](super::Biped) for variational Jacobians.

use crate::error::{finite, non_negative, positive, Error, Result};
use crate::event::{Direction, GuardSpec};
use crate::hybrid::{HybridSystem, Transition};
use crate::math::{cos, sin, sin_cos, SVec};
use crate::stride::FallKind;
use crate::walkers::{Contact, WalkMode, Walker};

/// Parameters of the compass gait.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct CompassParams {
    /// Hip mass m_h (≥ 0).
    pub m_h: f64,
    /// Leg mass m (> 0).
    pub m: f64,
    /// Distance from the foot to the leg's centre of mass (≥ 0).
    pub a: f64,
    /// Distance from the leg's centre of mass to the hip (> 0).
    pub b: f64,
    /// Gravity (> 0).
    pub g: f64,
    /// Slope γ (rad).
    pub gamma: f64,
    /// Foot-scuffing allowance (rad ≥ 0), as for the other walkers.
    pub scuff_angle: f64,
}

impl Default for CompassParams {
    /// Goswami et al.'s nominal walker: m_h = 10, m = 5, a = b = 0.5, g = 9.81, γ = 3°.
    fn default() -> Self {
        Self {
            m_h: 10.0,
            m: 5.0,
            a: 0.5,
            b: 0.5,
            g: 9.81,
            gamma: 3.0f64.to_radians(),
            scuff_angle: 0.05,
        }
    }
}

impl CompassParams {
    /// Checks every field; the error names the parameter.
    pub fn validate(&self) -> Result<()> {
        non_negative("CompassParams.m_h", self.m_h)?;
        positive("CompassParams.m", self.m)?;
        non_negative("CompassParams.a", self.a)?;
        positive("CompassParams.b", self.b)?;
        positive("CompassParams.g", self.g)?;
        finite("CompassParams.gamma", self.gamma)?;
        non_negative("CompassParams.scuff_angle", self.scuff_angle)?;
        if self.gamma.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(Error::InvalidParameter {
                name: "CompassParams.gamma".into(),
                value: self.gamma,
                reason: "must be in (-pi/2, pi/2)",
            });
        }
        Ok(())
    }
    /// Leg length `a + b`.
    pub fn l(&self) -> f64 {
        self.a + self.b
    }
}

/// The compass-gait walker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompassGait {
    params: CompassParams,
}

const GUARDS: [GuardSpec; 3] = [
    GuardSpec {
        name: "heel strike",
        direction: Direction::Falling,
        terminal: true,
    },
    GuardSpec {
        name: "scuff allowance ends",
        direction: Direction::Falling,
        terminal: true,
    },
    GuardSpec {
        name: "stance leg horizontal",
        direction: Direction::Falling,
        terminal: true,
    },
];

impl CompassGait {
    /// A compass gait with validated parameters.
    pub fn new(params: CompassParams) -> Result<Self> {
        params.validate()?;
        Ok(Self { params })
    }
    /// The parameters.
    pub fn params(&self) -> &CompassParams {
        &self.params
    }
    fn foot_height(&self, x: &SVec<4>) -> f64 {
        self.params.l() * (cos(x[0]) - cos(x[0] - x[2]))
    }
    /// The heel-strike map.
    pub fn heel_strike(&self, x: &SVec<4>) -> SVec<4> {
        let CompassParams { m_h, m, a, b, .. } = self.params;
        let l = a + b;
        let (th, psi) = (x[0], x[0] - x[2]);
        let (thd, psid) = (x[1], x[1] - x[3]);
        let cd = cos(psi - th);
        let a11 = m_h * l * l + m * a * a + m * l * l - m * l * b * cd;
        let a12 = m * (b * b - l * b * cd);
        let a21 = -m * l * b * cd;
        let a22 = m * b * b;
        let r1 = (m_h * l * l * cd + m * a * (2.0 * l * cd - b)) * thd - m * a * b * psid;
        let r2 = -m * a * b * thd;
        let det = a11 * a22 - a12 * a21;
        let thp = (a22 * r1 - a12 * r2) / det;
        let psip = (-a21 * r1 + a11 * r2) / det;
        // θ⁺ = ψ⁻, ψ⁺ = θ⁻ → q1⁺ = ψ⁻, q3⁺ = θ⁺ − ψ⁺ = −q3⁻
        SVec::<4>::new(psi, thp, -x[2], thp - psip)
    }
}

impl HybridSystem<4> for CompassGait {
    type Mode = WalkMode;
    type Stop = FallKind;

    fn rhs(&self, mode: WalkMode, _t: f64, x: &SVec<4>) -> SVec<4> {
        if mode.contact == Contact::DoubleStance {
            return SVec::<4>::zeros();
        }
        let CompassParams {
            m_h,
            m,
            a,
            b,
            g,
            gamma,
            ..
        } = self.params;
        let l = a + b;
        let (th, psi) = (x[0], x[0] - x[2]);
        let (thd, psid) = (x[1], x[1] - x[3]);
        let (sd, cd) = sin_cos(th - psi);
        let m11 = m_h * l * l + m * a * a + m * l * l;
        let m12 = -m * l * b * cd;
        let m22 = m * b * b;
        let f1 = m * l * b * sd * psid * psid + g * (m_h * l + m * a + m * l) * sin(th - gamma);
        let f2 = -m * l * b * sd * thd * thd - g * m * b * sin(psi - gamma);
        let det = m11 * m22 - m12 * m12;
        let thdd = (m22 * f1 - m12 * f2) / det;
        let psidd = (-m12 * f1 + m11 * f2) / det;
        SVec::<4>::new(x[1], thdd, x[3], thdd - psidd)
    }
    fn guard_count(&self, mode: WalkMode) -> usize {
        if mode.contact == Contact::SingleStance {
            3
        } else {
            0
        }
    }
    fn guard_spec(&self, _mode: WalkMode, i: usize) -> GuardSpec {
        GUARDS[i]
    }
    fn guard(&self, _mode: WalkMode, i: usize, _t: f64, x: &SVec<4>) -> f64 {
        match i {
            0 => self.foot_height(x),
            1 => x[2] + self.params.scuff_angle,
            _ => cos(x[0]),
        }
    }
    fn event_active(&self, _mode: WalkMode, i: usize, _t: f64, x: &SVec<4>) -> bool {
        match i {
            0 => x[2] < -self.params.scuff_angle,
            1 => self.foot_height(x) < 0.0,
            _ => true,
        }
    }
    fn reset(
        &self,
        _mode: WalkMode,
        i: usize,
        _t: f64,
        x: &SVec<4>,
    ) -> Transition<WalkMode, FallKind, 4> {
        match i {
            0 => Transition::Jump {
                mode: WalkMode::SINGLE,
                x: self.heel_strike(x),
                section: true,
            },
            1 => Transition::Stop(FallKind::SwingFootBelowGround),
            _ => Transition::Stop(FallKind::StanceLegHorizontal),
        }
    }
}

impl Walker<4> for CompassGait {
    fn name(&self) -> &'static str {
        "compass"
    }
    fn state_names(&self) -> [&'static str; 4] {
        ["q1", "u1", "q3", "u3"]
    }
    fn step_length(&self, _x_start: &SVec<4>, x: &SVec<4>) -> f64 {
        self.params.l() * (sin(x[0] - x[2]) - sin(x[0]))
    }
    fn energy(&self, x: &SVec<4>) -> Option<f64> {
        let CompassParams {
            m_h,
            m,
            a,
            b,
            g,
            gamma,
            ..
        } = self.params;
        let l = a + b;
        let (th, psi) = (x[0], x[0] - x[2]);
        let (thd, psid) = (x[1], x[1] - x[3]);
        let t = 0.5 * (m_h * l * l + m * a * a + m * l * l) * thd * thd
            + 0.5 * m * b * b * psid * psid
            - m * l * b * cos(th - psi) * thd * psid;
        let v = g * ((m_h * l + m * a + m * l) * cos(th - gamma) - m * b * cos(psi - gamma));
        Some(t + v)
    }
    fn guess(&self) -> SVec<4> {
        let s = crate::math::sqrt(self.params.g / self.params.l());
        SVec::<4>::new(0.2, -0.9 * s * 0.3, 0.4, -0.3 * s)
    }
    fn slope(&self) -> f64 {
        self.params.gamma
    }
    fn with_slope(&self, gamma: f64) -> Result<Self> {
        Self::new(CompassParams {
            gamma,
            ..self.params
        })
    }
}
