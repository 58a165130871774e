//! Walking-pattern planning for biped11: walking parameters → footsteps, ZMP reference, CoM by preview control,
//! swing-foot trajectories, joint trajectories, stability check (section VI.A of the paper).

pub mod com;
pub mod dynamics;
pub mod plan;
pub mod planner;
pub mod preview;
pub mod sample;
pub mod spline;
pub mod stream;
pub mod support;
pub mod supported;
pub mod walk;

pub use planner::GaitPlanner;
pub use sample::GaitSample;
pub use stream::StreamingPlanner;
