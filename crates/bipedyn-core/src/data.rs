//! The workspace of the algorithms.

use alloc::vec;
use alloc::vec::Vec;

use crate::algorithm::world::WorldInertia;
use crate::math::{DMatrix, DVector, Matrix3xX, Matrix6, Matrix6xX, Real, Vector3};
use crate::model::Model;
use crate::spatial::{Force, Motion, SE3};

/// Every result and all scratch space of the algorithms, allocated once by [`Data::new`]. Algorithms overwrite
/// the fields they document and allocate nothing. One [`Model`] can serve many threads, each with its own Data.
///
/// All poses and vectors are expressed in the **root frame** (the torso of a fixed-base model, the world of a
/// floating-base one) unless a field says otherwise.
#[derive(Clone, Debug)]
pub struct Data {
    /// `oMi`: placement of each joint frame in the root frame (index 0 = identity). Length `njoints`.
    /// Written by [`forward_kinematics`](crate::forward_kinematics).
    pub joint_placements: Vec<SE3>,
    /// `parentMi`: placement of each joint frame in its parent joint's frame — scratch of the joint-frame passes
    /// (RNEA); forward kinematics and the root-frame dynamics passes leave it alone, so it is not a result to
    /// read. Length `njoints`.
    pub local_placements: Vec<SE3>,
    /// `oMf`: placement of each frame in the root frame. Length `nframes`. Written by
    /// [`forward_kinematics`](crate::forward_kinematics).
    pub frame_placements: Vec<SE3>,
    /// The last Jacobian computed, 6 × nv, linear rows first.
    pub jacobian: Matrix6xX,
    /// Whole-body centre of mass in the root frame (m).
    pub com: Vector3,
    /// Jacobian of the whole-body centre of mass, 3 × nv.
    pub com_jacobian: Matrix3xX,
    /// Scratch: `sin q` and `cos q` of every configuration coordinate, taken in one vectorised call
    /// ([`sin_cos_slice`](crate::math::sin_cos_slice)) before a pass over the joints. Length `nq`.
    pub(crate) q_sin: Vec<Real>,
    /// Scratch: see `q_sin`.
    pub(crate) q_cos: Vec<Real>,
    /// Scratch: per-joint velocities (world-aligned, at each joint origin). Length `njoints`.
    pub(crate) vel: Vec<Motion>,
    /// Scratch: per-joint accelerations (world-aligned, classical, at each joint origin). Length `njoints`.
    pub(crate) acc: Vec<Motion>,
    /// Scratch: mass and mass-weighted CoM of each subtree. Length `njoints`.
    pub(crate) subtree_mass: Vec<f64>,
    pub(crate) subtree_mc: Vec<Vector3>,

    // ---- Dynamics (section V of the paper). ----
    /// Joint-space inertia matrix `D(q)` (eq. 14–16), nv × nv, full and symmetric. Written by
    /// [`crba`](crate::crba) (and by the Cholesky forward dynamics).
    pub mass_matrix: DMatrix,
    /// Lower Cholesky factor `L` of `D(q) = L Lᵀ`, nv × nv (upper triangle zero). Written by
    /// [`forward_dynamics_cholesky`](crate::forward_dynamics_cholesky).
    pub mass_matrix_cholesky: DMatrix,
    /// Joint torques (forces) `τ`, length nv. Written by [`rnea`](crate::rnea) (eq. 25).
    pub tau: DVector,
    /// Nonlinear effects `C(q, q̇) q̇ + g(q)`, length nv. Written by
    /// [`nonlinear_effects`](crate::nonlinear_effects).
    pub nle: DVector,
    /// Generalised gravity `g(q) = ∂P/∂q` (eq. 24), length nv. Written by
    /// [`gravity_torques`](crate::gravity_torques).
    pub gravity_torque: DVector,
    /// Joint accelerations `q̈` (forward dynamics), length nv. Written by [`aba`](crate::aba) and
    /// [`forward_dynamics_cholesky`](crate::forward_dynamics_cholesky).
    pub ddq: DVector,
    /// Coriolis matrix `C(q, q̇)`, nv × nv, with `Ḋ − 2C` skew-symmetric. Written by
    /// [`coriolis_matrix`](crate::coriolis_matrix) and
    /// [`coriolis_matrix_from_christoffel`](crate::coriolis_matrix_from_christoffel).
    pub coriolis_matrix: DMatrix,
    /// Time derivative `Ḋ(q, q̇)` of the inertia matrix, nv × nv. Written by
    /// [`mass_matrix_time_derivative`](crate::mass_matrix_time_derivative).
    pub mass_matrix_dot: DMatrix,
    /// `∂D/∂q`, nv³ entries: `∂D_ij/∂q_k` at index `(k·nv + i)·nv + j`. Written by
    /// [`mass_matrix_derivatives`](crate::mass_matrix_derivatives).
    pub dmass_dq: Vec<Real>,
    /// Christoffel symbols of the first kind `C_ijk` (eq. 23), nv³ entries: `C_ijk` at index
    /// `(i·nv + j)·nv + k`. Written by [`christoffel_symbols`](crate::christoffel_symbols).
    pub christoffel: Vec<Real>,
    /// Joint torques of the paper's simplified model (eq. 26: only the `i = j` velocity terms kept), length
    /// nv. Written by [`simplified_torques_eq26`](crate::simplified_torques_eq26).
    pub tau_eq26: DVector,
    /// Kinetic energy `K` (J, eq. 11/15). Written by [`kinetic_energy`](crate::kinetic_energy).
    pub kinetic_energy: Real,
    /// Potential energy `P` (J, eq. 17) of all bodies, root link included, zero at the root origin.
    /// Written by [`potential_energy`](crate::potential_energy).
    pub potential_energy: Real,
    /// Scratch: motion-subspace column of each DOF, root frame at the root origin. Length nv.
    pub(crate) dyn_s: Vec<Motion>,
    /// Scratch: time derivative of each subspace column, root frame. Length nv.
    pub(crate) dyn_sdot: Vec<Motion>,
    /// Scratch: body inertias in the root frame about the root origin (after CRBA: the composite inertias,
    /// accumulated in place). Length njoints.
    pub(crate) dyn_inertia: Vec<WorldInertia>,
    /// Scratch: composite (subtree) inertias in the root frame. Length njoints.
    pub(crate) dyn_composite: Vec<WorldInertia>,
    /// Scratch: body spatial velocities, root frame at the root origin (each body's own joint frame after
    /// RNEA). Length njoints.
    pub(crate) dyn_v: Vec<Motion>,
    /// Scratch: body spatial accelerations, root frame at the root origin (joint frames after RNEA; ABA
    /// keeps the bias accelerations `v × S q̇` here between its passes). Length njoints.
    pub(crate) dyn_a: Vec<Motion>,
    /// Scratch: body or subtree spatial forces, root frame at the root origin (joint frames after RNEA;
    /// articulated bias forces in ABA). Length njoints.
    pub(crate) dyn_f: Vec<Force>,
    /// Scratch: articulated-body inertias (ABA) or composite `Σ (v×*) I` (Coriolis), root frame, 6×6.
    /// Length njoints.
    pub(crate) dyn_mat: Vec<Matrix6>,
    /// Scratch: second 6×6 per joint (ABA: inverse of the joint-space articulated inertia `D = SᵀU`).
    /// Length njoints.
    pub(crate) dyn_mat2: Vec<Matrix6>,
    /// Scratch: per-DOF forces (ABA: `U = Iᴬ S`; Christoffel: `Ic S`), root frame. Length nv.
    pub(crate) dyn_u: Vec<Force>,
    /// Scratch: per-joint × per-DOF forces `Ic_e S_i` (Christoffel), root frame. Length njoints · nv.
    pub(crate) dyn_ics: Vec<Force>,
    /// Scratch: per-DOF scalars (ABA `u = τ − Sᵀ pᴬ`). Length nv.
    pub(crate) dyn_scalar: DVector,
    /// Topology: `dyn_ancestor[a · njoints + b]` is true if joint `a` is `b` or an ancestor of `b`.
    /// Length njoints².
    pub(crate) dyn_ancestor: Vec<bool>,
    /// Topology: for each DOF, the previous DOF on its path to the root (the DOF before it in the same
    /// joint, else the last DOF of the nearest ancestor joint that has DOFs); `nv` for none. Length nv.
    pub(crate) dof_parent: Vec<usize>,
    /// Number of joints (row length of `dyn_ancestor`).
    pub(crate) dyn_njoints: usize,
}

impl Data {
    /// Allocates every buffer for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.njoints();
        let nv = model.nv();
        Self {
            joint_placements: vec![SE3::identity(); n],
            local_placements: vec![SE3::identity(); n],
            frame_placements: vec![SE3::identity(); model.frames().len()],
            jacobian: Matrix6xX::zeros(nv),
            com: Vector3::zeros(),
            com_jacobian: Matrix3xX::zeros(nv),
            q_sin: vec![0.0; model.nq()],
            q_cos: vec![1.0; model.nq()],
            vel: vec![Motion::zero(); n],
            acc: vec![Motion::zero(); n],
            subtree_mass: vec![0.0; n],
            subtree_mc: vec![Vector3::zeros(); n],
            mass_matrix: DMatrix::zeros(nv, nv),
            mass_matrix_cholesky: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            gravity_torque: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            coriolis_matrix: DMatrix::zeros(nv, nv),
            mass_matrix_dot: DMatrix::zeros(nv, nv),
            dmass_dq: vec![0.0; nv * nv * nv],
            christoffel: vec![0.0; nv * nv * nv],
            tau_eq26: DVector::zeros(nv),
            kinetic_energy: 0.0,
            potential_energy: 0.0,
            dyn_s: vec![Motion::zero(); nv],
            dyn_sdot: vec![Motion::zero(); nv],
            dyn_inertia: vec![WorldInertia::zero(); n],
            dyn_composite: vec![WorldInertia::zero(); n],
            dyn_v: vec![Motion::zero(); n],
            dyn_a: vec![Motion::zero(); n],
            dyn_f: vec![Force::zero(); n],
            dyn_mat: vec![Matrix6::zeros(); n],
            dyn_mat2: vec![Matrix6::zeros(); n],
            dyn_u: vec![Force::zero(); nv],
            dyn_ics: vec![Force::zero(); n * nv],
            dyn_scalar: DVector::zeros(nv),
            dyn_ancestor: ancestor_table(model),
            dof_parent: dof_parent_table(model),
            dyn_njoints: n,
        }
    }
}

/// `t[a · n + b]` is true if joint `a` is `b` or an ancestor of `b`.
fn ancestor_table(model: &Model) -> Vec<bool> {
    let n = model.njoints();
    let mut t = vec![false; n * n];
    for b in 0..n {
        t[b] = true; // the root is everyone's ancestor
        t[b * n + b] = true;
        for &a in model.support(b) {
            t[a * n + b] = true;
        }
    }
    t
}

/// For each DOF, the previous DOF on its path to the root, `nv` for none.
fn dof_parent_table(model: &Model) -> Vec<usize> {
    let nv = model.nv();
    let mut t = vec![nv; nv];
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        for k in 0..j.nv() {
            let dof = j.idx_v + k;
            t[dof] = if k > 0 {
                dof - 1
            } else {
                // Last DOF of the nearest ancestor with DOFs.
                let mut p = model.joints()[i].parent;
                let mut found = nv;
                while p != 0 {
                    let jp = &model.joints()[p];
                    if jp.nv() > 0 {
                        found = jp.idx_v + jp.nv() - 1;
                        break;
                    }
                    p = jp.parent;
                }
                found
            };
        }
    }
    t
}
