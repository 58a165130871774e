//! Rigid contacts on frames: forward dynamics under contact constraints and impulse dynamics (the velocity
//! jump at touch-down), for any [`Model`], fixed-base or free-flyer.
//!
//! # The equations
//!
//! A contact on frame `f` constrains either the linear velocity of the frame origin ([`ContactKind::Point`],
//! 3 rows) or its whole twist ([`ContactKind::Surface`], 6 rows: a flat sole that neither slides, lifts nor
//! turns). Stacking the rows of every contact gives the constraint Jacobian `J` (nc × nv) and the
//! contact forces `λ` (nc), and the dynamics of section V of the paper (eq. 25, `M q̈ + h = τ`) become
//!
//! ```text
//! M q̈ + h = τ + Jᵀ λ                   (eq. 25 with the contact forces)
//! J q̈ + γ = 0,   γ = J̇ q̇ + Kd J q̇ + Kp e   (the constraint at the acceleration level)
//! ```
//!
//! with `h = C(q, q̇) q̇ + g(q)` and `γ` the acceleration drift plus Baumgarte's stabilisation terms
//! (J. Baumgarte, "Stabilization of constraints and integrals of motion in dynamical systems", Computer Methods
//! in Applied Mechanics and Engineering 1, 1972): `e` is the placement error of the frame from its anchor
//! ([`Contact::with_anchor`]; zero without one). The conventions are Pinocchio's (`RigidConstraintModel`,
//! `constraintDynamics`), checked against it to 1e-10 in `python/tests/test_contact_dynamics.py`:
//!
//! | contact | reference | rows of `J` | drift `J̇ q̇` | `e` |
//! |---|---|---|---|---|
//! | point | [`ReferenceFrame::World`] | linear velocity of the origin, world axes | its classical acceleration | `p − p*` |
//! | point | [`ReferenceFrame::Local`] | the same in the frame's axes `R` | `Rᵀ` × classical acceleration | `Rᵀ (p − p*)` |
//! | surface | [`ReferenceFrame::Local`] | the body twist of the frame | its spatial acceleration | `log₆(M*⁻¹ M)` |
//! | surface | [`ReferenceFrame::World`] | the body twist rotated by `R` | `R` × spatial acceleration | `R` × `log₆(M*⁻¹ M)` |
//!
//! (`M = (R, p)` the frame's placement, `M* = (R*, p*)` its anchor; the classical acceleration of a point is
//! `d/dt` of its world velocity, the spatial acceleration of a frame is `d/dt` of its body twist.)
//!
//! # The method
//!
//! Elimination of `q̈` through the Schur complement of `M` (the *Delassus matrix*): with `M = L Lᵀ`
//! ([`crba`](super::crba::crba) and [`cholesky_in_place`]), `W = L⁻¹ Jᵀ`,
//!
//! ```text
//! G = J M⁻¹ Jᵀ = Wᵀ W,   G λ = −γ − J q̈_free,   q̈ = q̈_free + L⁻ᵀ W λ,   q̈_free = M⁻¹ (τ − h).
//! ```
//!
//! `G` is factorised by Cholesky. When the contacts are redundant (more independent rows than the robot can
//! honour, e.g. three point contacts on one rigid sole plus a 6-D one) `G` is singular: with
//! [`ProximalSettings::mu`] = 0 that is an [`Error::Singular`]; with `mu > 0` the *proximal* iteration of
//! Carpentier, Budhiraja and Mansard, "Proximal and sparse resolution of constrained dynamic equations"
//! (Robotics: Science and Systems, 2021) — Pinocchio's `ProximalSettings` —
//!
//! ```text
//! (G + μ I) λₖ₊₁ = −γ − J q̈_free + μ λₖ,   λ₀ = 0,
//! ```
//!
//! converges to the contact forces of least norm among those that satisfy the constraints (a proximal-point
//! method on the dual problem). It stops when the constraint residual `‖J q̈ + γ‖∞ = μ ‖λₖ₊₁ − λₖ‖∞` is at most
//! [`ProximalSettings::tolerance`], or with [`Error::NotConverged`] after
//! [`ProximalSettings::max_iterations`] (an inconsistent set of constraints never converges).
//!
//! Impulse dynamics (a perfectly rigid impact at touch-down, restitution `e ∈ [0, 1]`):
//!
//! ```text
//! M (v⁺ − v⁻) = Jᵀ Λ,   J v⁺ = −e J v⁻   ⇒   G Λ = −(1 + e) J v⁻,   v⁺ = v⁻ + M⁻¹ Jᵀ Λ,
//! ```
//!
//! `Λ` the contact impulses (N·s, N·m·s), solved the same way. The kinetic energy lost is
//! `½ (1 − e²) (J v⁻)ᵀ G⁻¹ (J v⁻) ≥ 0` (tested).
//!
//! Cost: O(nv³) for the factorisation of `M`, O(nv² nc) for `W`, O(nc³) for `G`; no allocation per call
//! (every buffer is in [`ContactData`], sized at construction). Dense: Pinocchio's sparse contact
//! Cholesky is faster on long chains, not on a biped's 12–18 DOF.

use alloc::string::String;
use alloc::vec::Vec;

use crate::data::Data;
use crate::error::{try_vec, Error, Result};
use crate::math::{DMatrix, DVector, FrameIndex, Matrix3, Real, Vector3, Vector6};
use crate::model::Model;
use crate::spatial::{Force, SE3};

use super::cholesky::cholesky_in_place;
use super::crba::crba_unchecked;
use super::jacobian::{frame_jacobian, frame_jacobian_dot_times_v, ReferenceFrame};
use super::rnea::rnea_unchecked;

/// What a contact constrains. Named `"3d"` and `"6d"` ([`Named`](crate::names::Named)), as in the Python
/// bindings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ContactKind {
    /// The linear velocity of the frame origin (3 rows; Pinocchio's `CONTACT_3D`): a point foot, a sole
    /// corner. Its force `λ` is a force (N) at the frame origin.
    Point,
    /// The whole twist of the frame (6 rows, linear first; Pinocchio's `CONTACT_6D`): a flat sole that
    /// sticks. Its `λ` is a wrench: force (N) then moment about the frame origin (N·m).
    Surface,
}

impl ContactKind {
    /// Rows of the constraint: 3 or 6.
    pub const fn dim(self) -> usize {
        match self {
            ContactKind::Point => 3,
            ContactKind::Surface => 6,
        }
    }
}

/// A rigid contact on a named frame of a model, validated at construction.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    name: String,
    frame: FrameIndex,
    kind: ContactKind,
    reference: ReferenceFrame,
    anchor: Option<SE3>,
}

impl Contact {
    /// A contact of `kind` on the frame named `frame` of `model` ([`Error::UnknownName`] naming it if the model
    /// has no such frame), its rows and forces expressed in `reference` (see [the module docs](self)).
    pub fn new(
        model: &Model,
        frame: &str,
        kind: ContactKind,
        reference: ReferenceFrame,
    ) -> Result<Self> {
        let index = model.frame_id(frame)?;
        Ok(Self {
            name: String::from(frame),
            frame: index,
            kind,
            reference,
            anchor: None,
        })
    }

    /// [`Contact::new`] with [`ContactKind::Point`].
    pub fn point(model: &Model, frame: &str, reference: ReferenceFrame) -> Result<Self> {
        Self::new(model, frame, ContactKind::Point, reference)
    }

    /// [`Contact::new`] with [`ContactKind::Surface`].
    pub fn surface(model: &Model, frame: &str, reference: ReferenceFrame) -> Result<Self> {
        Self::new(model, frame, ContactKind::Surface, reference)
    }

    /// The same contact with an anchor: the placement (root frame) the frame is held at, from which
    /// Baumgarte's position term `Kp e` measures the error `e` (without an anchor `e = 0`). Errors with
    /// [`Error::NonFinite`] if the anchor's translation is not finite.
    pub fn with_anchor(mut self, anchor: SE3) -> Result<Self> {
        crate::check::finite_slice("anchor.translation", anchor.translation.as_slice())?;
        crate::check::finite_slice("anchor.rotation", anchor.rotation.as_slice())?;
        self.anchor = Some(anchor);
        Ok(self)
    }

    /// The frame's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The frame's index in the model.
    pub fn frame(&self) -> FrameIndex {
        self.frame
    }
    /// Point or surface.
    pub fn kind(&self) -> ContactKind {
        self.kind
    }
    /// The axes of its rows and forces.
    pub fn reference(&self) -> ReferenceFrame {
        self.reference
    }
    /// Its anchor, if any.
    pub fn anchor(&self) -> Option<&SE3> {
        self.anchor.as_ref()
    }
    /// Rows of the constraint: 3 or 6.
    pub fn dim(&self) -> usize {
        self.kind.dim()
    }
}

/// Baumgarte's stabilisation of the constraint drift: `J q̈ + J̇ q̇ = −Kd J q̇ − Kp e` (1/s², 1/s). Both zero
/// (the default) is the plain acceleration constraint, which lets position and velocity errors drift.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Baumgarte {
    /// Position gain `Kp` (1/s², ≥ 0).
    pub kp: Real,
    /// Velocity gain `Kd` (1/s, ≥ 0).
    pub kd: Real,
}

impl Baumgarte {
    /// [`Error::InvalidParameter`] unless both gains are finite and ≥ 0.
    pub fn validate(&self) -> Result<()> {
        crate::check::non_negative("Baumgarte.kp", self.kp)?;
        crate::check::non_negative("Baumgarte.kd", self.kd)
    }
}

/// Settings of the proximal resolution of redundant contacts (Carpentier et al., RSS 2021; Pinocchio's
/// `ProximalSettings`). `mu = 0` (the default) solves the Delassus system directly and reports redundant
/// contacts as [`Error::Singular`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ProximalSettings {
    /// Proximal parameter `μ` (≥ 0, units of the Delassus matrix: m/(N·s²) for point contacts). `1e-8`
    /// to `1e-4` suit a biped: smaller converges in fewer iterations on well-posed contacts, larger is more
    /// robust for nearly singular ones.
    pub mu: Real,
    /// Stop when the constraint residual `‖J q̈ + γ‖∞` (m/s², rad/s²; m/s for impulses) is at most this (> 0).
    pub tolerance: Real,
    /// Iteration budget (≥ 1) of the proximal iteration.
    pub max_iterations: usize,
}

impl Default for ProximalSettings {
    fn default() -> Self {
        Self {
            mu: 0.0,
            tolerance: 1e-12,
            max_iterations: 100,
        }
    }
}

impl ProximalSettings {
    /// Proximal resolution with parameter `mu` and the default tolerance and budget.
    pub fn proximal(mu: Real) -> Self {
        Self {
            mu,
            ..Self::default()
        }
    }

    /// [`Error::InvalidParameter`] unless `mu ≥ 0`, `tolerance > 0` and `max_iterations ≥ 1`.
    pub fn validate(&self) -> Result<()> {
        crate::check::non_negative("ProximalSettings.mu", self.mu)?;
        crate::check::positive("ProximalSettings.tolerance", self.tolerance)?;
        if self.max_iterations == 0 {
            return Err(Error::InvalidParameter {
                name: String::from("ProximalSettings.max_iterations"),
                value: 0.0,
                reason: "must be ≥ 1",
            });
        }
        Ok(())
    }
}

/// A set of contacts and every buffer of [`constrained_dynamics`] and [`impulse_dynamics`], allocated once
/// by [`ContactData::new`] for one model: no call allocates afterwards. Results are read from the
/// accessors ([`ContactData::ddq`], [`ContactData::forces`], …) after a successful call.
#[derive(Clone, Debug)]
pub struct ContactData {
    contacts: Vec<Contact>,
    /// First row of each contact in the stacked constraint.
    offsets: Vec<usize>,
    nc: usize,
    nv: usize,
    model_structure: u64,
    /// Placement of each contact frame (root frame) at the last call.
    placements: Vec<SE3>,
    /// Constraint Jacobian `J`, nc × nv.
    jacobian: DMatrix,
    /// `γ`: drift plus Baumgarte terms, nc (forward dynamics only).
    gamma: DVector,
    /// `W = L⁻¹ Jᵀ`, nv × nc.
    w: DMatrix,
    /// Delassus matrix `G = J M⁻¹ Jᵀ` (+ μ I), nc × nc, and its Cholesky factor.
    delassus: DMatrix,
    delassus_cholesky: DMatrix,
    /// Right-hand side of the Delassus system, nc.
    rhs: DVector,
    /// Contact forces `λ` (forward dynamics), nc.
    forces: DVector,
    /// Contact impulses `Λ` (impulse dynamics), nc.
    impulses: DVector,
    /// Previous proximal iterate, nc.
    previous: DVector,
    /// Accelerations `q̈`, nv.
    ddq: DVector,
    /// Velocities after the impact `v⁺`, nv.
    v_after: DVector,
    /// Scratch of length nv.
    scratch: DVector,
    /// Proximal iterations of the last call (1 for the direct solve).
    iterations: usize,
}

impl ContactData {
    /// The workspace of `contacts` on `model` (contacts made for this model by [`Contact::new`]). Errors with
    /// [`Error::IndexOutOfRange`] if a contact's frame is not in the model, [`Error::InvalidParameter`] for an
    /// empty set, [`Error::Allocation`] if the buffers cannot be had.
    pub fn new(model: &Model, contacts: Vec<Contact>) -> Result<Self> {
        if contacts.is_empty() {
            return Err(Error::InvalidParameter {
                name: String::from("contacts"),
                value: 0.0,
                reason: "at least one contact is needed",
            });
        }
        let mut offsets = try_vec("contact offsets", contacts.len(), 0usize)?;
        let mut nc = 0usize;
        for (k, c) in contacts.iter().enumerate() {
            let f = model.frame(c.frame)?;
            if f.name != c.name {
                return Err(Error::UnknownName {
                    kind: "frame",
                    name: c.name.clone(),
                });
            }
            offsets[k] = nc;
            nc += c.dim();
        }
        let nv = model.nv();
        let matrix = |what: &'static str, r: usize, c: usize| -> Result<DMatrix> {
            let len = r.checked_mul(c).ok_or(Error::Allocation {
                what,
                bytes: usize::MAX,
            })?;
            Ok(DMatrix::from_vec(r, c, try_vec(what, len, 0.0)?))
        };
        let vector = |what: &'static str, n: usize| -> Result<DVector> {
            Ok(DVector::from_vec(try_vec(what, n, 0.0)?))
        };
        Ok(Self {
            placements: try_vec("contact placements", contacts.len(), SE3::identity())?,
            offsets,
            nc,
            nv,
            model_structure: model.structure,
            jacobian: matrix("contact Jacobian (nc × nv)", nc, nv)?,
            gamma: vector("contact drift", nc)?,
            w: matrix("L⁻¹ Jᵀ (nv × nc)", nv, nc)?,
            delassus: matrix("Delassus matrix (nc²)", nc, nc)?,
            delassus_cholesky: matrix("Delassus Cholesky factor (nc²)", nc, nc)?,
            rhs: vector("Delassus right-hand side", nc)?,
            forces: vector("contact forces", nc)?,
            impulses: vector("contact impulses", nc)?,
            previous: vector("proximal iterate", nc)?,
            ddq: vector("constrained ddq", nv)?,
            v_after: vector("velocity after impact", nv)?,
            scratch: vector("contact scratch", nv)?,
            iterations: 0,
            contacts,
        })
    }

    /// The contacts, in the order of the stacked rows.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    /// Total number of constraint rows `nc` (3 per point contact, 6 per surface contact).
    pub fn nc(&self) -> usize {
        self.nc
    }
    /// The rows of contact `k` in the stacked vectors ([`ContactData::forces`], [`ContactData::impulses`]) and
    /// in the rows of [`ContactData::jacobian`].
    pub fn rows(&self, k: usize) -> core::ops::Range<usize> {
        let o = self.offsets[k];
        o..o + self.contacts[k].dim()
    }
    /// Accelerations `q̈` (nv) of the last [`constrained_dynamics`].
    pub fn ddq(&self) -> &DVector {
        &self.ddq
    }
    /// Contact forces `λ` (nc) of the last [`constrained_dynamics`], contact by contact in the contacts'
    /// reference frames: N for point contacts, N then N·m (about the frame origin) for surface contacts.
    pub fn forces(&self) -> &DVector {
        &self.forces
    }
    /// Velocities `v⁺` (nv) after the impact of the last [`impulse_dynamics`].
    pub fn v_after(&self) -> &DVector {
        &self.v_after
    }
    /// Contact impulses `Λ` (nc) of the last [`impulse_dynamics`] (N·s; N·m·s for moments), laid out as
    /// [`ContactData::forces`].
    pub fn impulses(&self) -> &DVector {
        &self.impulses
    }
    /// The constraint Jacobian `J` (nc × nv) at the configuration of the last call.
    pub fn jacobian(&self) -> &DMatrix {
        &self.jacobian
    }
    /// `γ = J̇ q̇ + Kd J q̇ + Kp e` (nc) of the last [`constrained_dynamics`], so that `J q̈ + γ = 0`.
    pub fn drift(&self) -> &DVector {
        &self.gamma
    }
    /// Placement of contact `k`'s frame (root frame) at the configuration of the last call.
    pub fn placement(&self, k: usize) -> &SE3 {
        &self.placements[k]
    }
    /// The Delassus matrix `G = J M⁻¹ Jᵀ` (nc × nc) of the last call (plus `μ I` with the proximal
    /// resolution).
    pub fn delassus(&self) -> &DMatrix {
        &self.delassus
    }
    /// Iterations of the proximal resolution in the last call (1 for the direct solve).
    pub fn iterations(&self) -> usize {
        self.iterations
    }
    /// Contact `k`'s force of the last [`constrained_dynamics`] as a wrench in root-frame axes: the force (N)
    /// and the moment about the frame origin (N·m; zero for a point contact), whatever the contact's reference
    /// — what [`add_frame_wrench_torques`](super::jacobian::add_frame_wrench_torques) takes, and what a ZMP or
    /// centre-of-pressure computation needs.
    pub fn world_force(&self, k: usize) -> Force {
        self.world_wrench(k, &self.forces)
    }
    /// Contact `k`'s impulse of the last [`impulse_dynamics`] in root-frame axes (N·s, N·m·s), as
    /// [`ContactData::world_force`].
    pub fn world_impulse(&self, k: usize) -> Force {
        self.world_wrench(k, &self.impulses)
    }

    fn world_wrench(&self, k: usize, x: &DVector) -> Force {
        let c = &self.contacts[k];
        let o = self.offsets[k];
        let r = match c.reference {
            ReferenceFrame::Local => self.placements[k].rotation,
            ReferenceFrame::World => Matrix3::identity(),
        };
        let f = r * Vector3::new(x[o], x[o + 1], x[o + 2]);
        let m = match c.kind {
            ContactKind::Surface => r * Vector3::new(x[o + 3], x[o + 4], x[o + 5]),
            ContactKind::Point => Vector3::zeros(),
        };
        Force::new(f, m)
    }

    fn check(&self, model: &Model, data: &Data) -> Result<()> {
        data.check_model(model)?;
        if self.model_structure != model.structure || self.nv != model.nv() {
            return Err(Error::ModelDataMismatch {
                what: "structure (ContactData)",
                model: model.structure,
                data: self.model_structure,
            });
        }
        Ok(())
    }
}

/// Forward dynamics under the contact constraints: `q̈` and the contact forces `λ` of
/// `M q̈ + h = τ + Jᵀ λ`, `J q̈ + J̇ q̇ = −Kd J q̇ − Kp e` (see [the module docs](self)).
///
/// * `q`: length nq; `v`, `tau`: length nv (for a free-flyer, `v` is the body-frame twist of the base).
///
/// Results in `cdata` ([`ContactData::ddq`], [`ContactData::forces`]); also writes `data.mass_matrix`,
/// `data.mass_matrix_cholesky`, `data.nle`. Errors on bad input (sizes, non-finite values, negative gains,
/// another model's Data or ContactData), [`Error::Singular`] when `M` is not positive definite or when the
/// contacts are redundant and `prox.mu = 0`, [`Error::NotConverged`] when the proximal iteration does not
/// reach its tolerance, [`Error::NonFiniteResult`] on overflow.
#[allow(clippy::too_many_arguments)]
pub fn constrained_dynamics(
    model: &Model,
    data: &mut Data,
    cdata: &mut ContactData,
    q: &[Real],
    v: &[Real],
    tau: &[Real],
    baumgarte: &Baumgarte,
    prox: &ProximalSettings,
) -> Result<()> {
    cdata.check(model, data)?;
    model.check_q(q)?;
    model.check_v("v", v)?;
    model.check_v("tau", tau)?;
    baumgarte.validate()?;
    prox.validate()?;
    factor_mass_matrix(model, data, q)?;
    // h = C q̇ + g (RNEA with q̈ = 0); q̈_free = M⁻¹ (τ − h) into cdata.ddq.
    rnea_unchecked(model, data, q, v, None);
    data.nle.copy_from(&data.tau);
    for k in 0..model.nv() {
        cdata.ddq[k] = tau[k] - data.nle[k];
    }
    solve_lower(&data.mass_matrix_cholesky, cdata.ddq.as_mut_slice());
    solve_upper(&data.mass_matrix_cholesky, cdata.ddq.as_mut_slice());
    fill_constraints(model, data, cdata, q, Some((v, baumgarte)))?;
    // rhs = −γ − J q̈_free (J column by column: contiguous).
    cdata.rhs.copy_from(&cdata.gamma);
    mul_sub(
        &cdata.jacobian,
        cdata.ddq.as_slice(),
        1.0,
        cdata.rhs.as_mut_slice(),
    );
    solve_delassus(cdata, prox, Target::Forces)?;
    // q̈ = q̈_free + L⁻ᵀ W λ.
    add_correction(data, cdata, Target::Forces);
    crate::check::check_result("contact forces", cdata.forces.as_slice())?;
    crate::check::check_result("ddq", cdata.ddq.as_slice())?;
    Ok(())
}

/// Impulse dynamics of a rigid impact: the velocities `v⁺` after it and the contact impulses `Λ` of
/// `M (v⁺ − v⁻) = Jᵀ Λ`, `J v⁺ = −e J v⁻`, with restitution `e ∈ [0, 1]` (0: the contacts stick, 1: they
/// bounce back elastically). See [the module docs](self).
///
/// * `q`: length nq; `v_before`: length nv.
///
/// Results in `cdata` ([`ContactData::v_after`], [`ContactData::impulses`]); also writes
/// `data.mass_matrix` and `data.mass_matrix_cholesky`. Errors as [`constrained_dynamics`], and with
/// [`Error::InvalidParameter`] for a restitution outside `[0, 1]`.
pub fn impulse_dynamics(
    model: &Model,
    data: &mut Data,
    cdata: &mut ContactData,
    q: &[Real],
    v_before: &[Real],
    restitution: Real,
    prox: &ProximalSettings,
) -> Result<()> {
    cdata.check(model, data)?;
    model.check_q(q)?;
    model.check_v("v_before", v_before)?;
    crate::check::non_negative("restitution", restitution)?;
    if restitution > 1.0 {
        return Err(Error::InvalidParameter {
            name: String::from("restitution"),
            value: restitution,
            reason: "must be in [0, 1]",
        });
    }
    prox.validate()?;
    factor_mass_matrix(model, data, q)?;
    fill_constraints(model, data, cdata, q, None)?;
    // rhs = −(1 + e) J v⁻.
    cdata.rhs.fill(0.0);
    mul_sub(
        &cdata.jacobian,
        v_before,
        1.0 + restitution,
        cdata.rhs.as_mut_slice(),
    );
    cdata.v_after.as_mut_slice().copy_from_slice(v_before);
    solve_delassus(cdata, prox, Target::Impulses)?;
    add_correction(data, cdata, Target::Impulses);
    crate::check::check_result("contact impulses", cdata.impulses.as_slice())?;
    crate::check::check_result("v_after", cdata.v_after.as_slice())?;
    Ok(())
}

#[derive(Clone, Copy)]
enum Target {
    Forces,
    Impulses,
}

/// `M(q)` by CRBA and its Cholesky factor into `data`.
fn factor_mass_matrix(model: &Model, data: &mut Data, q: &[Real]) -> Result<()> {
    crba_unchecked(model, data, q);
    crate::check::check_result("mass_matrix", data.mass_matrix.as_slice())?;
    cholesky_in_place(&data.mass_matrix, &mut data.mass_matrix_cholesky)
}

/// Fills `cdata.jacobian`, `cdata.placements`, `W = L⁻¹ Jᵀ`, and, with `(v, gains)`, `γ`.
fn fill_constraints(
    model: &Model,
    data: &mut Data,
    cdata: &mut ContactData,
    q: &[Real],
    drift: Option<(&[Real], &Baumgarte)>,
) -> Result<()> {
    let nv = cdata.nv;
    for k in 0..cdata.contacts.len() {
        let (frame, kind, reference, anchor) = {
            let c = &cdata.contacts[k];
            (c.frame, c.kind, c.reference, c.anchor)
        };
        let o = cdata.offsets[k];
        // World-aligned Jacobian at the frame origin; the frame's placement comes with it.
        frame_jacobian(model, data, q, frame, ReferenceFrame::World)?;
        let m = data.frame_placements[frame];
        cdata.placements[k] = m;
        let rt = m.rotation.transpose();
        // Rows: world-aligned for a World point contact; rotated into the frame's axes otherwise (the body
        // twist of a surface contact is Rᵀ [v; ω]; a World surface contact rotates it back, leaving the
        // world-aligned rows).
        let rotate = reference == ReferenceFrame::Local;
        for c in 0..nv {
            let lin = Vector3::new(
                data.jacobian[(0, c)],
                data.jacobian[(1, c)],
                data.jacobian[(2, c)],
            );
            let ang = Vector3::new(
                data.jacobian[(3, c)],
                data.jacobian[(4, c)],
                data.jacobian[(5, c)],
            );
            let (lin, ang) = if rotate {
                (rt * lin, rt * ang)
            } else {
                (lin, ang)
            };
            for r in 0..3 {
                cdata.jacobian[(o + r, c)] = lin[r];
            }
            if kind == ContactKind::Surface {
                for r in 0..3 {
                    cdata.jacobian[(o + 3 + r, c)] = ang[r];
                }
            }
        }
        if let Some((v, gains)) = drift {
            // Classical acceleration a and angular acceleration α of the frame (world axes) at v̇ = 0, and
            // its velocity (v_p, ω) = J v.
            let d = frame_jacobian_dot_times_v(model, data, q, v, frame, ReferenceFrame::World)?;
            let a = Vector3::new(d[0], d[1], d[2]);
            let alpha = Vector3::new(d[3], d[4], d[5]);
            let mut vp = Vector3::zeros();
            let mut w = Vector3::zeros();
            for c in 0..nv {
                let (lin, ang) = (
                    Vector3::new(
                        data.jacobian[(0, c)],
                        data.jacobian[(1, c)],
                        data.jacobian[(2, c)],
                    ),
                    Vector3::new(
                        data.jacobian[(3, c)],
                        data.jacobian[(4, c)],
                        data.jacobian[(5, c)],
                    ),
                );
                vp += lin * v[c];
                w += ang * v[c];
            }
            let g = contact_gamma(kind, reference, &m, anchor.as_ref(), a, alpha, vp, w, gains);
            for r in 0..kind.dim() {
                cdata.gamma[o + r] = g[r];
            }
        }
    }
    crate::check::check_result("contact jacobian", cdata.jacobian.as_slice())?;
    if drift.is_some() {
        crate::check::check_result("contact drift", cdata.gamma.as_slice())?;
    }
    // W = L⁻¹ Jᵀ, column by column (column r of W solves L w = row r of J).
    let nc = cdata.nc;
    for r in 0..nc {
        for c in 0..nv {
            cdata.w[(c, r)] = cdata.jacobian[(r, c)];
        }
        let col = &mut cdata.w.as_mut_slice()[r * nv..(r + 1) * nv];
        solve_lower(&data.mass_matrix_cholesky, col);
    }
    // G = Wᵀ W (symmetric).
    for i in 0..nc {
        for j in 0..=i {
            let (wi, wj) = (
                &cdata.w.as_slice()[i * nv..(i + 1) * nv],
                &cdata.w.as_slice()[j * nv..(j + 1) * nv],
            );
            let s: Real = wi.iter().zip(wj).map(|(x, y)| x * y).sum();
            cdata.delassus[(i, j)] = s;
            cdata.delassus[(j, i)] = s;
        }
    }
    Ok(())
}

/// `out ← −(out + s J x)` (`J` column by column: contiguous): `−γ − J q̈_free` with `out = γ`, `s = 1`;
/// `−(1 + e) J v⁻` with `out = 0`, `s = 1 + e`.
fn mul_sub(j: &DMatrix, x: &[Real], s: Real, out: &mut [Real]) {
    let nc = j.nrows();
    let out = &mut out[..nc];
    for (c, &xc) in x.iter().enumerate() {
        let col = &j.as_slice()[c * nc..(c + 1) * nc];
        let sx = s * xc;
        for (o, jc) in out.iter_mut().zip(col) {
            *o += jc * sx;
        }
    }
    for o in out.iter_mut() {
        *o = -*o;
    }
}

/// `γ` of one contact in its reference (the table of [the module docs](self)), from the world-aligned
/// classical acceleration `a`, angular acceleration `α`, velocity `v_p` and angular velocity `ω` of the frame
/// origin.
#[allow(clippy::too_many_arguments)]
fn contact_gamma(
    kind: ContactKind,
    reference: ReferenceFrame,
    m: &SE3,
    anchor: Option<&SE3>,
    a: Vector3,
    alpha: Vector3,
    vp: Vector3,
    w: Vector3,
    gains: &Baumgarte,
) -> Vector6 {
    let rt = m.rotation.transpose();
    let (drift, vel, err) = match kind {
        ContactKind::Point => {
            let e = anchor.map_or_else(Vector3::zeros, |s| m.translation - s.translation);
            let (d, v, e) = match reference {
                ReferenceFrame::World => (a, vp, e),
                ReferenceFrame::Local => (rt * a, rt * vp, rt * e),
            };
            (
                Vector6::new(d.x, d.y, d.z, 0.0, 0.0, 0.0),
                Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
                Vector6::new(e.x, e.y, e.z, 0.0, 0.0, 0.0),
            )
        }
        ContactKind::Surface => {
            // Spatial acceleration: d/dt of the body twist = Rᵀ (a − ω × v_p), Rᵀ α; World rotates it back.
            let (d_lin, d_ang) = (a - w.cross(&vp), alpha);
            let e = anchor.map_or_else(Vector6::zeros, |s| se3_log(&(s.inverse() * *m)));
            let (el, ea) = (
                Vector3::new(e[0], e[1], e[2]),
                Vector3::new(e[3], e[4], e[5]),
            );
            let (dl, da, vl, va, el, ea) = match reference {
                ReferenceFrame::World => (d_lin, d_ang, vp, w, m.rotation * el, m.rotation * ea),
                ReferenceFrame::Local => (rt * d_lin, rt * d_ang, rt * vp, rt * w, el, ea),
            };
            (
                Vector6::new(dl.x, dl.y, dl.z, da.x, da.y, da.z),
                Vector6::new(vl.x, vl.y, vl.z, va.x, va.y, va.z),
                Vector6::new(el.x, el.y, el.z, ea.x, ea.y, ea.z),
            )
        }
    };
    drift + vel * gains.kd + err * gains.kp
}

/// Solves the Delassus system `G x = rhs` into `cdata.forces` or `cdata.impulses`, directly (`mu = 0`) or by
/// the proximal iteration.
fn solve_delassus(cdata: &mut ContactData, prox: &ProximalSettings, target: Target) -> Result<()> {
    let nc = cdata.nc;
    let mu = prox.mu;
    for i in 0..nc {
        cdata.delassus[(i, i)] += mu;
    }
    if let Err(e) = cholesky_in_place(&cdata.delassus, &mut cdata.delassus_cholesky) {
        let pivot = match e {
            Error::Singular { what } => what,
            other => return Err(other),
        };
        let mut names = String::new();
        for (k, c) in cdata.contacts.iter().enumerate() {
            if k > 0 {
                names.push_str(", ");
            }
            names.push_str(&c.name);
            names.push_str(if c.kind == ContactKind::Point {
                " (3-D)"
            } else {
                " (6-D)"
            });
        }
        return Err(Error::Singular {
            what: alloc::format!(
                "the Delassus matrix J M⁻¹ Jᵀ of the contacts [{names}] (redundant contacts? use \
                 ProximalSettings with mu > 0): {}",
                pivot.replace("Cholesky factorisation of D(q): ", "")
            ),
        });
    }
    let ContactData {
        ref delassus_cholesky,
        ref rhs,
        ref mut forces,
        ref mut impulses,
        ref mut previous,
        ref mut iterations,
        ..
    } = *cdata;
    let x = match target {
        Target::Forces => forces,
        Target::Impulses => impulses,
    };
    if mu == 0.0 {
        x.copy_from(rhs);
        solve_lower(delassus_cholesky, x.as_mut_slice());
        solve_upper(delassus_cholesky, x.as_mut_slice());
        *iterations = 1;
        return Ok(());
    }
    x.fill(0.0);
    let mut residual = Real::INFINITY;
    for it in 1..=prox.max_iterations {
        previous.copy_from(x);
        for i in 0..nc {
            x[i] = rhs[i] + mu * previous[i];
        }
        solve_lower(delassus_cholesky, x.as_mut_slice());
        solve_upper(delassus_cholesky, x.as_mut_slice());
        // G xₖ₊₁ − rhs = −μ (xₖ₊₁ − xₖ): the constraint residual.
        residual = 0.0;
        for i in 0..nc {
            residual = residual.max(mu * (x[i] - previous[i]).abs());
        }
        if !residual.is_finite() {
            break;
        }
        if residual <= prox.tolerance {
            *iterations = it;
            return Ok(());
        }
    }
    *iterations = prox.max_iterations;
    Err(Error::NotConverged {
        iterations: prox.max_iterations,
        residual,
        stopped_by:
            "the proximal iteration budget (ProximalSettings.max_iterations) of the contact solve",
    })
}

/// `ddq += L⁻ᵀ W λ` (forces) or `v_after += L⁻ᵀ W Λ` (impulses).
fn add_correction(data: &Data, cdata: &mut ContactData, target: Target) {
    let (nv, nc) = (cdata.nv, cdata.nc);
    let ContactData {
        ref w,
        ref forces,
        ref impulses,
        ref mut scratch,
        ref mut ddq,
        ref mut v_after,
        ..
    } = *cdata;
    let (x, out) = match target {
        Target::Forces => (forces, ddq),
        Target::Impulses => (impulses, v_after),
    };
    scratch.fill(0.0);
    for r in 0..nc {
        let xr = x[r];
        let col = &w.as_slice()[r * nv..(r + 1) * nv];
        for (s, wc) in scratch.iter_mut().zip(col) {
            *s += wc * xr;
        }
    }
    solve_upper(&data.mass_matrix_cholesky, scratch.as_mut_slice());
    *out += &*scratch;
}

/// `b ← L⁻¹ b` (forward substitution; `l` lower triangular, column-major: column by column, contiguous).
fn solve_lower(l: &DMatrix, b: &mut [Real]) {
    let n = l.nrows();
    let b = &mut b[..n];
    for k in 0..n {
        let col = &l.as_slice()[k * n..(k + 1) * n];
        let x = b[k] / col[k];
        b[k] = x;
        for (bi, li) in b[k + 1..].iter_mut().zip(&col[k + 1..]) {
            *bi -= li * x;
        }
    }
}

/// `b ← L⁻ᵀ b` (back substitution with the transpose of the lower factor: column `i` of `L` is row `i` of `Lᵀ`).
fn solve_upper(l: &DMatrix, b: &mut [Real]) {
    let n = l.nrows();
    let b = &mut b[..n];
    for i in (0..n).rev() {
        let col = &l.as_slice()[i * n..(i + 1) * n];
        let s: Real = col[i + 1..]
            .iter()
            .zip(&b[i + 1..])
            .map(|(x, y)| x * y)
            .sum();
        b[i] = (b[i] - s) / col[i];
    }
}

/// The logarithm of a rigid transform, `log₆(M) = [ρ; ω]` (linear first) with `M = exp([ρ; ω])`: `ω` the
/// rotation vector of `R` ([`rotation_log`](super::ik::rotation_log)) and `ρ = V(ω)⁻¹ p`, where
/// `V⁻¹ = I − ½ [ω]× + (1 − θ sin θ / (2 (1 − cos θ))) / θ² [ω]×²` (θ = ‖ω‖; a series below 1e-4). See
/// e.g. Murray, Li and Sastry, *A Mathematical Introduction to Robotic Manipulation* (1994), §2.4.
pub fn se3_log(m: &SE3) -> Vector6 {
    let w = super::ik::rotation_log(&m.rotation);
    let theta = w.norm();
    // c = (1 − (θ/2) cot(θ/2)) / θ²: the closed form cancels for small θ (catastrophically in f32 below
    // θ ≈ 0.1), so below the threshold the series 1/12 + θ²/720 + θ⁴/30240 + O(θ⁶) (truncation < 2e-8
    // relative at θ = 0.5, < 1e-22 at 1e-4).
    let c = if theta < crate::math::by_precision(1e-4, 0.5) {
        let t2 = theta * theta;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let (s, co) = crate::math::sin_cos(theta);
        (1.0 - theta * s / (2.0 * (1.0 - co))) / (theta * theta)
    };
    let wx = Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0);
    let p = m.translation;
    let rho = p - wx * p * 0.5 + wx * (wx * p) * c;
    Vector6::new(rho.x, rho.y, rho.z, w.x, w.y, w.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// exp₆ written independently (Rodrigues and `V = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×²`).
    fn se3_exp(x: &Vector6) -> SE3 {
        let rho = Vector3::new(x[0], x[1], x[2]);
        let w = Vector3::new(x[3], x[4], x[5]);
        let theta = w.norm();
        let wx = Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0);
        // (1 − cos θ)/θ² by the half angle; (θ − sin θ)/θ³ by its series where it cancels (f32 below 0.5).
        let half = (0.5 * theta).sin();
        let a = if theta < 1e-8 {
            0.5
        } else {
            2.0 * half * half / (theta * theta)
        };
        let t2 = theta * theta;
        let b = if theta < crate::math::by_precision(1e-8, 0.5) {
            1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
        } else {
            (theta - theta.sin()) / (t2 * theta)
        };
        let r = if theta < 1e-12 {
            Matrix3::identity()
        } else {
            SE3::rot_axis(&(w / theta), theta).rotation
        };
        let v = Matrix3::identity() + wx * a + wx * wx * b;
        SE3::new(r, v * rho)
    }

    #[test]
    fn se3_log_inverts_exp() {
        let mut rng = crate::testing::SplitMix64::new(5);
        for k in 0..200 {
            let scale = [1e-7, 1e-3, 0.5, 2.0, 3.1][k % 5];
            let w = rng.unit_vector() * scale;
            let rho = rng.vector3(-1.0, 1.0);
            let x = Vector6::new(rho.x, rho.y, rho.z, w.x, w.y, w.z);
            let m = se3_exp(&x);
            let y = se3_log(&m);
            // f32: the exponential's round-off (≈ 6e-8 per entry) is amplified near θ = π.
            let tol = crate::math::by_precision(1e-9, 1e-4);
            assert!((y - x).amax() < tol, "{x:?} → {y:?}");
        }
    }
}
