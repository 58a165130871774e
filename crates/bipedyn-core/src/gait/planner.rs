//! [`GaitPlanner`]: the walking-pattern planner of one biped, which builds its model once and reuses its
//! result memory from walk to walk (the `f(&model, &mut data) -> Result<&T>` contract).

use super::dynamics::{check_stability, replay, DynamicsWorkspace, Walk};
use super::plan::WalkParams;
use super::walk::{WalkModel, WalkPlan};
use crate::error::Result;
use crate::model::biped11::Biped11Params;
use crate::model::Model;

/// Plans walks of one biped11: [`GaitPlanner::new`] builds the model and what the planner derives from it
/// (leg IK, CoM by sines and cosines, contact joints) once; [`GaitPlanner::plan`] plans into memory the
/// planner owns, so that planning again (a parameter sweep, an optimisation) allocates nothing once a walk of
/// the same size has been planned (a test counts the allocations).
///
/// ```
/// use bipedyn_core::gait::{GaitPlanner, plan::WalkParams};
/// use bipedyn_core::model::biped11::Biped11Params;
///
/// let biped = Biped11Params::default();
/// let mut planner = GaitPlanner::new(&biped)?;
/// let params = WalkParams { steps: 2, ..WalkParams::for_biped(&biped) };
/// let walk = planner.plan(&params)?;
/// assert!(walk.dynamics.min_margin >= params.zmp_margin);
/// # Ok::<(), bipedyn_core::Error>(())
/// ```
pub struct GaitPlanner {
    biped: Biped11Params,
    kinematics: WalkModel,
    dynamics: DynamicsWorkspace,
    walk: Walk,
}

impl GaitPlanner {
    /// The planner of `biped` (errors if its model cannot be built).
    pub fn new(biped: &Biped11Params) -> Result<Self> {
        let kinematics = WalkModel::new(biped)?;
        let dynamics = DynamicsWorkspace::new(&kinematics.model, biped)?;
        Ok(Self {
            biped: biped.clone(),
            kinematics,
            dynamics,
            walk: Walk::default(),
        })
    }

    /// The biped the planner is for.
    pub fn biped(&self) -> &Biped11Params {
        &self.biped
    }

    /// Its fixed-base model.
    pub fn model(&self) -> &Model {
        &self.kinematics.model
    }

    /// Plans a walk with `params` (checked against the biped) and checks it under the stability criterion:
    /// the ZMP of the full multibody model must stay inside the support polygon by at least
    /// `params.zmp_margin` at every sample. Errors with [`Error::Unstable`](crate::Error::Unstable) (when
    /// and by how much) otherwise — [`GaitPlanner::walk`] then holds the whole walk that failed the
    /// criterion — and with [`Error::InvalidParameter`](crate::Error::InvalidParameter) for parameters the
    /// biped cannot walk (too long a step, too high a clearance, …). On other errors the planner's walk is
    /// unspecified.
    pub fn plan(&mut self, params: &WalkParams) -> Result<&Walk> {
        self.kinematics
            .plan(&self.biped, params, true, &mut self.walk.plan)?;
        replay(
            &mut self.kinematics,
            &mut self.dynamics,
            &self.walk.plan,
            &mut self.walk.dynamics,
            params.interrupt,
        )?;
        check_stability(&self.walk.dynamics, params)?;
        Ok(&self.walk)
    }

    /// The kinematic part of [`GaitPlanner::plan`] only (no dynamics, no stability check), into
    /// `walk().plan`.
    pub fn plan_walk(&mut self, params: &WalkParams) -> Result<&WalkPlan> {
        self.kinematics
            .plan(&self.biped, params, true, &mut self.walk.plan)?;
        Ok(&self.walk.plan)
    }

    /// The last walk planned (see [`GaitPlanner::plan`] for what it holds after an error).
    pub fn walk(&self) -> &Walk {
        &self.walk
    }

    /// The last walk planned, taken out of the planner.
    pub fn into_walk(self) -> Walk {
        self.walk
    }
}
