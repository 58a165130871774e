//! `bipedyn export-urdf`: the built-in biped11 (or a parameter file) as a URDF document.
//!
//! Its `table` form (the default, and that of any `-o` file not named `.json`/`.csv`) is the URDF document;
//! `json` is the parameter set (readable back with `--params`); `csv` lists the joints with their limits.

use super::output::{note, OutputArgs, Report, Table};
use super::{CliResult, ModelArgs};

/// Arguments of `bipedyn export-urdf`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Runs `bipedyn export-urdf`: builds the chosen biped11 and writes it with [`bipedyn::urdf::to_string`]
/// (joint offsets folded into the joint origins, sole frames as fixed joints; gravity is not part of URDF).
pub fn run(a: &Args) -> CliResult {
    a.out.check(&a.model.inputs())?;
    let params = a.model.params()?;
    let model = params.build()?;
    let xml = bipedyn::urdf::to_string(&model)?;
    let mut csv = Table::new([
        "joint",
        "lower [rad]",
        "upper [rad]",
        "velocity [rad/s]",
        "effort [N·m]",
    ]);
    // biped11: eleven revolute joints below the root, joint k + 1 is DOF k.
    for (k, joint) in model.joints().iter().skip(1).enumerate() {
        csv.row([
            joint.name.clone(),
            model.lower_limits()[k].to_string(),
            model.upper_limits()[k].to_string(),
            model.velocity_limits()[k].to_string(),
            model.effort_limits()[k].to_string(),
        ]);
    }
    a.out.emit(&Report {
        table: xml,
        json: serde_json::to_value(&params)?,
        csv,
    })?;
    note(format_args!(
        "{}: {} joints, {:.3} kg",
        model.name(),
        model.nv(),
        model.total_mass()
    ));
    Ok(())
}
