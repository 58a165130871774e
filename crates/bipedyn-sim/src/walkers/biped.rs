//! The paper's general biped (section VI): the model of its `walking_slope` / `walking_ground` programs, with
//! hip mass `M`, legs of mass `m` and inertia `I`, leg length `l`, centre-of-mass offsets `c` (along the leg,
//! from the hip) and `w` (perpendicular), round rolling feet of radius `r` offset by `d` along the leg, gravity
//! `g` and slope γ; knees locked (`q2 = q4 = π` as in the paper); state `[q1, u1, q3, u3]`.
//!
//! **Equations.** Derived by the project with sympy in `crates/bipedyn-sim/derive/biped.py` (Lagrange's
//! equations of single stance with the rolling constraint of the stance foot; angular momentum about the new
//! contact point and of the trailing leg about the hip at heel strike), which writes
//! `src/walkers/biped_generated.rs`; the module doc of that script states the geometry. The test
//! `generated_code_is_current` re-runs the script (when python3 with sympy is available) and fails if the
//! committed output differs. Checks: energy is conserved in passive single stance; angular momentum about the
//! contact point is conserved across heel strike; with `r = d = w = I = 0`, `c = l` and `M ≫ m` the gait tends
//! to Garcia et al.'s simplest walker; with `r = d = w = I = 0` it coincides with the independently derived
//! [`CompassGait`](super::CompassGait).
//!
//! **Double stance.** After heel strike the trailing foot must leave the ground: if the post-impact velocity of
//! its lowest point points into the ground, the trailing leg cannot leave it and the walker enters double
//! stance; for locked-knee legs both-feet contact is a rigid triangle, so the plastic impact brings the walker
//! to rest there ([`Contact::DoubleStance`], reported by the stride map as
//! [`FallKind::DoubleStanceStall`]). The paper does not say what its `double_stance` function integrates; with
//! locked knees nothing can move.
//!
//! Ambiguity in the paper: it lists `w = 0, c = 1, d = 0` without defining them; we follow the Cornell program's
//! geometry (see the script), in which the hip–foot-centre distance is `l + d`.

use super::biped_generated as gen;
use crate::control::{Controller, HipPd, NoTorque};
use crate::error::{finite, non_negative, positive, Error, Result};
use crate::event::{Direction, GuardSpec};
use crate::hybrid::{HybridSystem, Transition};
use crate::math::{cos, sin_cos, SMat, SVec};
use crate::stride::FallKind;
use crate::walkers::{Contact, WalkMode, Walker};

/// Parameters of the general biped (the paper's names). Units are consistent (the paper uses g = 1, l = 1).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
#[allow(non_snake_case)]
pub struct BipedParams {
    /// Hip mass M (≥ 0).
    #[cfg_attr(feature = "serde", serde(rename = "M"))]
    pub M: f64,
    /// Mass of each leg m (≥ 0; the swing leg needs `m(c² + w²) + I > 0`).
    pub m: f64,
    /// Inertia of each leg about its centre of mass I (≥ 0).
    #[cfg_attr(feature = "serde", serde(rename = "I"))]
    pub I: f64,
    /// Leg length l, hip to ankle (> 0).
    pub l: f64,
    /// Distance from the hip to the leg's centre of mass along the leg, c (finite).
    pub c: f64,
    /// Offset of the leg's centre of mass perpendicular to the leg, w (finite; > 0 forward).
    pub w: f64,
    /// Foot radius r (≥ 0); the feet roll without slipping.
    pub r: f64,
    /// Offset of the foot-circle centre beyond the ankle along the leg, d (finite, `l + d > 0`).
    pub d: f64,
    /// Gravity g (> 0).
    pub g: f64,
    /// Slope γ (rad), |γ| < π/2.
    pub gamma: f64,
    /// Foot-scuffing allowance: a swing-foot crossing is a heel strike only when `q3 < −scuff_angle` (rad ≥ 0).
    /// Default 0.05 as in the Cornell program.
    pub scuff_angle: f64,
}

impl Default for BipedParams {
    /// The paper's slope case: M = 1000, m = 1, I = 0, l = 1, w = 0, c = 1, r = 0, d = 0, g = 1, γ = 0.009.
    fn default() -> Self {
        Self {
            M: 1000.0,
            m: 1.0,
            I: 0.0,
            l: 1.0,
            c: 1.0,
            w: 0.0,
            r: 0.0,
            d: 0.0,
            g: 1.0,
            gamma: 0.009,
            scuff_angle: 0.05,
        }
    }
}

impl BipedParams {
    /// The paper's slope case (same as `default()`).
    pub fn paper_slope() -> Self {
        Self::default()
    }
    /// The paper's flat-ground powered case: M = 1, m = 0.5, I = 0.02, l = 1, w = 0, c = 0.5, r = 0.2, d = 0,
    /// g = 1, γ = 0.
    pub fn flat_ground() -> Self {
        Self {
            M: 1.0,
            m: 0.5,
            I: 0.02,
            l: 1.0,
            c: 0.5,
            w: 0.0,
            r: 0.2,
            d: 0.0,
            g: 1.0,
            gamma: 0.0,
            scuff_angle: 0.05,
        }
    }
    /// Checks every field; the error names the parameter.
    pub fn validate(&self) -> Result<()> {
        non_negative("BipedParams.M", self.M)?;
        non_negative("BipedParams.m", self.m)?;
        non_negative("BipedParams.I", self.I)?;
        positive("BipedParams.l", self.l)?;
        finite("BipedParams.c", self.c)?;
        finite("BipedParams.w", self.w)?;
        non_negative("BipedParams.r", self.r)?;
        finite("BipedParams.d", self.d)?;
        positive("BipedParams.g", self.g)?;
        finite("BipedParams.gamma", self.gamma)?;
        non_negative("BipedParams.scuff_angle", self.scuff_angle)?;
        if self.l + self.d <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "BipedParams.d".into(),
                value: self.d,
                reason: "l + d must be > 0",
            });
        }
        if self.gamma.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(Error::InvalidParameter {
                name: "BipedParams.gamma".into(),
                value: self.gamma,
                reason: "must be in (-pi/2, pi/2)",
            });
        }
        let swing_inertia = self.m * (self.c * self.c + self.w * self.w) + self.I;
        if swing_inertia.is_nan() || swing_inertia <= 0.0 {
            return Err(Error::InvalidParameter {
                name: "BipedParams.m".into(),
                value: self.m,
                reason: "the swing leg needs inertia about the hip: m (c^2 + w^2) + I > 0",
            });
        }
        Ok(())
    }
    fn generated(&self) -> gen::P {
        let (sg, cg) = sin_cos(self.gamma);
        gen::P {
            M: self.M,
            m: self.m,
            I: self.I,
            l: self.l,
            c: self.c,
            w: self.w,
            r: self.r,
            d: self.d,
            g: self.g,
            sg,
            cg,
        }
    }
}

/// The general biped with a hip controller `C`.
#[derive(Clone, Debug)]
pub struct Biped<C: Controller> {
    params: BipedParams,
    controller: C,
    p: gen::P,
}

/// The passive biped (slope walking).
pub type PassiveBiped = Biped<NoTorque>;
/// The flat-ground walker powered by the paper's hip PD state machine.
pub type PoweredBiped = Biped<HipPd>;

const BASE_GUARDS: [GuardSpec; 4] = [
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
    GuardSpec {
        name: "controller phase switch",
        direction: Direction::Falling,
        terminal: true,
    },
];

/// Sines/cosines of the two leg angles.
#[derive(Clone, Copy)]
struct Trig {
    s1: f64,
    c1: f64,
    sp: f64,
    cp: f64,
}

#[inline(always)]
fn trig(x: &SVec<4>) -> Trig {
    let (s1, c1) = sin_cos(x[0]);
    let (sp, cp) = sin_cos(x[0] - x[2]);
    Trig { s1, c1, sp, cp }
}

#[inline(always)]
fn solve2(a: &[f64; 4], b0: f64, b1: f64) -> (f64, f64) {
    let det = a[0] * a[3] - a[1] * a[2];
    (
        (a[3] * b0 - a[1] * b1) / det,
        (-a[2] * b0 + a[0] * b1) / det,
    )
}

impl PassiveBiped {
    /// A passive biped with validated parameters.
    pub fn passive(params: BipedParams) -> Result<Self> {
        Biped::new(params, NoTorque)
    }
}

impl PoweredBiped {
    /// The paper's flat-ground walker with the default hip PD state machine.
    pub fn paper_flat_ground() -> Result<Self> {
        Biped::new(BipedParams::flat_ground(), HipPd::default())
    }
}

impl<C: Controller> Biped<C> {
    /// A biped with validated parameters and controller.
    pub fn new(params: BipedParams, controller: C) -> Result<Self> {
        params.validate()?;
        controller.validate()?;
        Ok(Self {
            p: params.generated(),
            params,
            controller,
        })
    }
    /// The parameters.
    pub fn params(&self) -> &BipedParams {
        &self.params
    }
    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }
    /// Height of the swing foot's lowest point above the ground: `(l + d)(cos q1 − cos(q1 − q3))`.
    #[inline]
    pub fn foot_height(&self, x: &SVec<4>) -> f64 {
        (self.params.l + self.params.d) * (cos(x[0]) - cos(x[0] - x[2]))
    }
    /// Total mechanical energy in single stance (kinetic + potential along the true vertical; the potential
    /// includes the rolling displacement of the stance foot, so it is conserved only within one stance).
    pub fn mechanical_energy(&self, x: &SVec<4>) -> f64 {
        let tr = trig(x);
        let mut e = 0.0;
        gen::energy(
            &self.p,
            x[0],
            tr.s1,
            tr.c1,
            tr.sp,
            tr.cp,
            x[1],
            x[1] - x[3],
            &mut e,
        );
        e
    }
    /// Angular momentum of the whole walker about the point of the ground below the swing foot (the contact
    /// point of the next heel strike), pre-impact form `B(q)[0,:]·(u1, uψ)`. Conserved across heel strike.
    pub fn angular_momentum_about_swing_contact(&self, x: &SVec<4>) -> f64 {
        let tr = trig(x);
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        gen::impact_matrices(&self.p, x[0], tr.s1, tr.c1, tr.sp, tr.cp, &mut a, &mut b);
        b[0] * x[1] + b[1] * (x[1] - x[3])
    }
    /// Angular momentum about the stance contact point after a heel strike, post-impact form: for the
    /// post-impact state `x⁺` of a pre-impact state `x⁻`, `A(q⁻)[0,:]·(u1⁺, uψ⁺)`.
    pub fn angular_momentum_after(&self, x_minus: &SVec<4>, x_plus: &SVec<4>) -> f64 {
        let tr = trig(x_minus);
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        gen::impact_matrices(
            &self.p, x_minus[0], tr.s1, tr.c1, tr.sp, tr.cp, &mut a, &mut b,
        );
        a[0] * x_plus[1] + a[1] * (x_plus[1] - x_plus[3])
    }

    #[inline(always)]
    fn accelerations(&self, x: &SVec<4>, tr: &Trig, torque: f64) -> ([f64; 4], (f64, f64)) {
        let (mut mm, mut f) = ([0.0; 4], [0.0; 2]);
        gen::mass_matrix_and_forces(
            &self.p,
            x[0],
            tr.s1,
            tr.c1,
            tr.sp,
            tr.cp,
            x[1],
            x[1] - x[3],
            torque,
            &mut mm,
            &mut f,
        );
        (mm, solve2(&mm, f[0], f[1]))
    }

    /// Heel strike at `x⁻` assuming the trailing foot leaves the ground: `(x⁺, vertical velocity of the trailing
    /// foot after impact)`.
    pub fn heel_strike(&self, x: &SVec<4>) -> (SVec<4>, f64) {
        let tr = trig(x);
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        gen::impact_matrices(&self.p, x[0], tr.s1, tr.c1, tr.sp, tr.cp, &mut a, &mut b);
        let up = x[1] - x[3];
        let (v1, vp) = solve2(&a, b[0] * x[1] + b[1] * up, b[2] * x[1] + b[3] * up);
        let xp = SVec::<4>::new(x[0] - x[2], v1, -x[2], v1 - vp);
        // new swing foot (old stance foot) height (l+d)(cos q1' - cos ψ') with q1' = ψ, ψ' = q1
        let lift = (self.params.l + self.params.d) * (-tr.sp * v1 + tr.s1 * vp);
        (xp, lift)
    }

    fn n_guards(&self, mode: WalkMode) -> usize {
        match mode.contact {
            Contact::DoubleStance => 0,
            Contact::SingleStance => 3 + usize::from(self.controller.has_phase_guard(mode.phase)),
        }
    }
}

impl<C: Controller> HybridSystem<4> for Biped<C> {
    type Mode = WalkMode;
    type Stop = FallKind;

    #[inline]
    fn rhs(&self, mode: WalkMode, t: f64, x: &SVec<4>) -> SVec<4> {
        if mode.contact == Contact::DoubleStance {
            return SVec::<4>::zeros();
        }
        let tr = trig(x);
        let torque = self.controller.torque(mode.phase, x, t, &self.params);
        let (_, (a1, ap)) = self.accelerations(x, &tr, torque);
        SVec::<4>::new(x[1], a1, x[3], a1 - ap)
    }
    fn guard_count(&self, mode: WalkMode) -> usize {
        self.n_guards(mode)
    }
    fn guard_spec(&self, _mode: WalkMode, i: usize) -> GuardSpec {
        BASE_GUARDS[i]
    }
    #[inline]
    fn guard(&self, mode: WalkMode, i: usize, _t: f64, x: &SVec<4>) -> f64 {
        match i {
            0 => self.foot_height(x),
            1 => x[2] + self.params.scuff_angle,
            2 => cos(x[0]),
            _ => self.controller.phase_guard(mode.phase, x),
        }
    }
    fn guard_gradient(&self, mode: WalkMode, i: usize, _t: f64, x: &SVec<4>) -> Option<SVec<4>> {
        let ld = self.params.l + self.params.d;
        Some(match i {
            0 => {
                let tr = trig(x);
                SVec::<4>::new(ld * (-tr.s1 + tr.sp), 0.0, -ld * tr.sp, 0.0)
            }
            1 => SVec::<4>::new(0.0, 0.0, 1.0, 0.0),
            2 => SVec::<4>::new(-crate::math::sin(x[0]), 0.0, 0.0, 0.0),
            _ => self.controller.phase_guard_gradient(mode.phase, x),
        })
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
        mode: WalkMode,
        i: usize,
        _t: f64,
        x: &SVec<4>,
    ) -> Transition<WalkMode, FallKind, 4> {
        match i {
            0 => {
                let (xp, lift) = self.heel_strike(x);
                if lift < -1e-12 {
                    let rest = SVec::<4>::new(xp[0], 0.0, xp[2], 0.0);
                    Transition::Jump {
                        mode: WalkMode::DOUBLE,
                        x: rest,
                        section: true,
                    }
                } else {
                    Transition::Jump {
                        mode: WalkMode::SINGLE,
                        x: xp,
                        section: true,
                    }
                }
            }
            1 => Transition::Stop(FallKind::SwingFootBelowGround),
            2 => Transition::Stop(FallKind::StanceLegHorizontal),
            _ => Transition::Jump {
                mode: WalkMode {
                    contact: Contact::SingleStance,
                    phase: mode.phase + 1,
                },
                x: *x,
                section: false,
            },
        }
    }
    fn rhs_jacobian(&self, mode: WalkMode, t: f64, x: &SVec<4>) -> Option<SMat<4>> {
        if mode.contact == Contact::DoubleStance {
            return Some(SMat::<4>::zeros());
        }
        let tr = trig(x);
        let torque = self.controller.torque(mode.phase, x, t, &self.params);
        let (mm, (a1, ap)) = self.accelerations(x, &tr, torque);
        let up = x[1] - x[3];
        let (mut dm, mut df, mut dft) = ([[0.0; 4]; 2], [[0.0; 4]; 2], [0.0; 2]);
        gen::dynamics_derivatives(
            &self.p, x[0], tr.s1, tr.c1, tr.sp, tr.cp, x[1], up, torque, &mut dm, &mut df, &mut dft,
        );
        // d(acc)/dz for z = (q1, ψ, u1, uψ)
        let mut dacc = [[0.0; 4]; 2]; // [which acc][z]
        for k in 0..4 {
            let (mut r0, mut r1) = (df[0][k], df[1][k]);
            if k < 2 {
                r0 -= dm[k][0] * a1 + dm[k][1] * ap;
                r1 -= dm[k][2] * a1 + dm[k][3] * ap;
            }
            let (d1, d2) = solve2(&mm, r0, r1);
            dacc[0][k] = d1;
            dacc[1][k] = d2;
        }
        let tg = self
            .controller
            .torque_gradient(mode.phase, x, t, &self.params);
        let (t1, t2) = solve2(&mm, dft[0], dft[1]);
        // chain to x = (q1, u1, q3, u3): ψ = q1 - q3, uψ = u1 - u3
        let row = |a: &[f64; 4], tt: f64| -> [f64; 4] {
            [
                a[0] + a[1] + tt * tg[0],
                a[2] + a[3] + tt * tg[1],
                -a[1] + tt * tg[2],
                -a[3] + tt * tg[3],
            ]
        };
        let r1 = row(&dacc[0], t1);
        let rp = row(&dacc[1], t2);
        #[rustfmt::skip]
        let j = SMat::<4>::new(
            0.0, 1.0, 0.0, 0.0,
            r1[0], r1[1], r1[2], r1[3],
            0.0, 0.0, 0.0, 1.0,
            r1[0] - rp[0], r1[1] - rp[1], r1[2] - rp[2], r1[3] - rp[3],
        );
        Some(j)
    }
    fn reset_jacobian(&self, _mode: WalkMode, i: usize, _t: f64, x: &SVec<4>) -> Option<SMat<4>> {
        match i {
            0 => {
                let tr = trig(x);
                let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
                gen::impact_matrices(&self.p, x[0], tr.s1, tr.c1, tr.sp, tr.cp, &mut a, &mut b);
                let (mut da, mut db) = ([[0.0; 4]; 2], [[0.0; 4]; 2]);
                gen::impact_derivatives(
                    &self.p, x[0], tr.s1, tr.c1, tr.sp, tr.cp, &mut da, &mut db,
                );
                let u = [x[1], x[1] - x[3]];
                let (v1, vp) = solve2(&a, b[0] * u[0] + b[1] * u[1], b[2] * u[0] + b[3] * u[1]);
                let (xp, lift) = self.heel_strike(x);
                let _ = xp;
                let mut dv = [[0.0; 4]; 2]; // [v component][z = (q1, ψ, u1, uψ)]
                for k in 0..2 {
                    let r0 = db[k][0] * u[0] + db[k][1] * u[1] - (da[k][0] * v1 + da[k][1] * vp);
                    let r1 = db[k][2] * u[0] + db[k][3] * u[1] - (da[k][2] * v1 + da[k][3] * vp);
                    let (d1, d2) = solve2(&a, r0, r1);
                    dv[0][k] = d1;
                    dv[1][k] = d2;
                }
                for k in 0..2 {
                    let (d1, d2) = solve2(&a, b[k], b[2 + k]);
                    dv[0][2 + k] = d1;
                    dv[1][2 + k] = d2;
                }
                let row = |d: &[f64; 4]| [d[0] + d[1], d[2] + d[3], -d[1], -d[3]];
                let r1 = row(&dv[0]);
                let rp = row(&dv[1]);
                let vel = if lift < -1e-12 { 0.0 } else { 1.0 };
                #[rustfmt::skip]
                let j = SMat::<4>::new(
                    1.0, 0.0, -1.0, 0.0,
                    vel * r1[0], vel * r1[1], vel * r1[2], vel * r1[3],
                    0.0, 0.0, -1.0, 0.0,
                    vel * (r1[0] - rp[0]), vel * (r1[1] - rp[1]), vel * (r1[2] - rp[2]), vel * (r1[3] - rp[3]),
                );
                Some(j)
            }
            3 => Some(SMat::<4>::identity()),
            _ => None,
        }
    }
}

impl<C: Controller> Walker<4> for Biped<C> {
    fn name(&self) -> &'static str {
        "biped"
    }
    fn state_names(&self) -> [&'static str; 4] {
        ["q1", "u1", "q3", "u3"]
    }
    fn step_length(&self, x_start: &SVec<4>, x_strike: &SVec<4>) -> f64 {
        let ld = self.params.l + self.params.d;
        let r = self.params.r;
        let (s1, _) = sin_cos(x_strike[0]);
        let (sp, _) = sin_cos(x_strike[0] - x_strike[2]);
        -r * x_strike[0] - ld * s1 + ld * sp + r * x_start[0]
    }
    fn energy(&self, x: &SVec<4>) -> Option<f64> {
        Some(self.mechanical_energy(x))
    }
    fn guess(&self) -> SVec<4> {
        // the Cornell program's initial guess
        SVec::<4>::new(0.2, -0.2, 0.4, -0.3)
    }
    fn slope(&self) -> f64 {
        self.params.gamma
    }
    fn with_slope(&self, gamma: f64) -> Result<Self> {
        Biped::new(
            BipedParams {
                gamma,
                ..self.params
            },
            self.controller.clone(),
        )
    }
}
