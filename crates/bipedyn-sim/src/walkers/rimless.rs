//! The rimless wheel (McGeer 1990, "Passive dynamic walking", Int. J. Robotics Research 9(2):62–82; Coleman,
//! Chatterjee & Ruina 1997, "Motions of a rimless spoked wheel: a simple 3D system with impacts", Dynamics and
//! Stability of Systems 12(3):139–160): a point mass at the hub of `n` massless spokes of length `l`, half
//! the angle between spokes `α = π/n`, rolling down a slope γ. State `[θ, θ̇]`, θ the stance spoke's angle from
//! the slope normal (positive = hub behind the contact point).
//!
//! * Stance: `θ̈ = (g/l) sin(θ − γ)`; energy `½ θ̇² + (g/l) cos(θ − γ)` conserved.
//! * Impact when the next spoke touches, `θ = −α`: angular momentum about the new contact gives
//!   `θ̇⁺ = cos(2α) θ̇⁻`, and `θ⁺ = α`.
//! * Closed form: with `K = 4 (g/l) sin α sin γ` (energy gained per step), `θ̇⁻² = θ̇⁺² + K`, so the fixed
//!   point is `θ̇*² = cos²(2α) K / (1 − cos²(2α))` and the stride-map eigenvalue (of `θ̇`) is `cos²(2α)`
//!   (the other one is 0: θ⁺ is always α) — see [`RimlessWheel::fixed_point_closed_form`].
//! * Falls: the wheel stops and rolls back if it cannot vault over the contact (`θ̇` rises through 0).

use crate::error::{finite, positive, Error, Result};
use crate::event::{Direction, GuardSpec};
use crate::hybrid::{HybridSystem, Transition};
use crate::math::{cos, sin, sqrt, SMat, SVec};
use crate::stride::FallKind;
use crate::walkers::{Contact, WalkMode, Walker};

/// Parameters of the rimless wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct RimlessParams {
    /// Number of spokes (≥ 3).
    pub spokes: u32,
    /// Spoke length l (> 0).
    pub l: f64,
    /// Gravity g (> 0).
    pub g: f64,
    /// Slope γ (rad), 0 < ... < π/2 for a gait.
    pub gamma: f64,
}

impl Default for RimlessParams {
    fn default() -> Self {
        Self {
            spokes: 10,
            l: 1.0,
            g: 1.0,
            gamma: 0.08,
        }
    }
}

impl RimlessParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        if self.spokes < 3 {
            return Err(Error::InvalidParameter {
                name: "RimlessParams.spokes".into(),
                value: self.spokes as f64,
                reason: "must be >= 3",
            });
        }
        positive("RimlessParams.l", self.l)?;
        positive("RimlessParams.g", self.g)?;
        finite("RimlessParams.gamma", self.gamma)?;
        if self.gamma.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(Error::InvalidParameter {
                name: "RimlessParams.gamma".into(),
                value: self.gamma,
                reason: "must be in (-pi/2, pi/2)",
            });
        }
        Ok(())
    }
    /// Half the angle between spokes, π/n.
    pub fn alpha(&self) -> f64 {
        core::f64::consts::PI / self.spokes as f64
    }
}

/// The rimless wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RimlessWheel {
    params: RimlessParams,
}

const GUARDS: [GuardSpec; 2] = [
    GuardSpec {
        name: "spoke strike",
        direction: Direction::Falling,
        terminal: true,
    },
    GuardSpec {
        name: "rolls back",
        direction: Direction::Rising,
        terminal: true,
    },
];

impl RimlessWheel {
    /// A rimless wheel with validated parameters.
    pub fn new(params: RimlessParams) -> Result<Self> {
        params.validate()?;
        Ok(Self { params })
    }
    /// The parameters.
    pub fn params(&self) -> &RimlessParams {
        &self.params
    }
    /// The closed-form fixed point `[α, θ̇*]` (θ̇* < 0) and the nonzero eigenvalue `cos²(2α)` of the stride map.
    /// [`Error::InvalidParameter`] (`RimlessParams::gamma`) on a slope that is not downhill (γ ≤ 0): the
    /// wheel loses energy at every impact and gains none, so no gait exists there.
    pub fn fixed_point_closed_form(&self) -> Result<(SVec<2>, f64)> {
        self.gait_exists()?;
        let RimlessParams { l, g, gamma, .. } = self.params;
        let a = self.params.alpha();
        let c = cos(2.0 * a);
        let k = 4.0 * (g / l) * sin(a) * sin(gamma);
        let w2 = c * c * k / (1.0 - c * c);
        Ok((SVec::<2>::new(a, -sqrt(w2)), c * c))
    }
}

impl HybridSystem<2> for RimlessWheel {
    type Mode = WalkMode;
    type Stop = FallKind;

    #[inline]
    fn rhs(&self, mode: WalkMode, _t: f64, x: &SVec<2>) -> SVec<2> {
        if mode.contact == Contact::DoubleStance {
            return SVec::<2>::zeros();
        }
        SVec::<2>::new(
            x[1],
            self.params.g / self.params.l * sin(x[0] - self.params.gamma),
        )
    }
    fn guard_count(&self, _mode: WalkMode) -> usize {
        2
    }
    fn guard_spec(&self, _mode: WalkMode, i: usize) -> GuardSpec {
        GUARDS[i]
    }
    fn guard(&self, _mode: WalkMode, i: usize, _t: f64, x: &SVec<2>) -> f64 {
        if i == 0 {
            x[0] + self.params.alpha()
        } else {
            x[1]
        }
    }
    fn guard_gradient(&self, _mode: WalkMode, i: usize, _t: f64, _x: &SVec<2>) -> Option<SVec<2>> {
        Some(if i == 0 {
            SVec::<2>::new(1.0, 0.0)
        } else {
            SVec::<2>::new(0.0, 1.0)
        })
    }
    fn reset(
        &self,
        _mode: WalkMode,
        i: usize,
        _t: f64,
        x: &SVec<2>,
    ) -> Transition<WalkMode, FallKind, 2> {
        if i == 0 {
            let a = self.params.alpha();
            Transition::Jump {
                mode: WalkMode::SINGLE,
                x: SVec::<2>::new(a, cos(2.0 * a) * x[1]),
                section: true,
            }
        } else {
            Transition::Stop(FallKind::RolledBack)
        }
    }
    fn rhs_jacobian(&self, _mode: WalkMode, _t: f64, x: &SVec<2>) -> Option<SMat<2>> {
        let c = cos(x[0] - self.params.gamma);
        Some(SMat::<2>::new(
            0.0,
            1.0,
            self.params.g / self.params.l * c,
            0.0,
        ))
    }
    fn reset_jacobian(&self, _mode: WalkMode, i: usize, _t: f64, _x: &SVec<2>) -> Option<SMat<2>> {
        (i == 0).then(|| SMat::<2>::new(0.0, 0.0, 0.0, cos(2.0 * self.params.alpha())))
    }
}

impl Walker<2> for RimlessWheel {
    fn name(&self) -> &'static str {
        "rimless"
    }
    fn state_names(&self) -> [&'static str; 2] {
        ["theta", "theta_dot"]
    }
    fn step_length(&self, _x0: &SVec<2>, _x: &SVec<2>) -> f64 {
        2.0 * self.params.l * sin(self.params.alpha())
    }
    fn energy(&self, x: &SVec<2>) -> Option<f64> {
        Some(0.5 * x[1] * x[1] + self.params.g / self.params.l * cos(x[0] - self.params.gamma))
    }
    fn guess(&self) -> SVec<2> {
        match self.fixed_point_closed_form() {
            Ok((fp, _)) => SVec::<2>::new(fp[0], 1.2 * fp[1]),
            // No gait on this slope (`gait_exists` says so): a finite state rolling forward at unit rate.
            Err(_) => SVec::<2>::new(self.params.alpha(), -1.0),
        }
    }
    fn gait_exists(&self) -> Result<()> {
        if self.params.gamma > 0.0 {
            Ok(())
        } else {
            Err(Error::InvalidParameter {
                name: "RimlessParams.gamma".into(),
                value: self.params.gamma,
                reason:
                    "no gait exists unless the slope is downhill (> 0): every impact loses energy",
            })
        }
    }
    fn slope(&self) -> f64 {
        self.params.gamma
    }
    fn with_slope(&self, gamma: f64) -> Result<Self> {
        Self::new(RimlessParams {
            gamma,
            ..self.params
        })
    }
}
