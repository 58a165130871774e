//! `bipedyn torques`: joint torques and powers of biped11 along a joint trajectory read from CSV, with a
//! summary of the peaks against the servo (torque and speed) limits of the model.
//!
//! Input CSV, either of:
//! * the plain format: one row per sample, `time, θ1, …, θ11` (seconds, then the joint angles in the
//!   paper's order, in `--unit`, which is then required); a header row is allowed (skipped when its first
//!   field is not a number); the support is `--support` for the whole file (default: the torso held fixed, as
//!   the paper does);
//! * the CSV `bipedyn gait` writes (`gait.csv`: named columns `t`, `q_<joint>` in radians and `support`; see
//!   [`bipedyn::io`]): the support of each sample is its `support` column (`left`, `right`, `double`), as it
//!   alternates during a walk; `--support` is then an error.
//!
//! `#` starts a comment line. Velocities and accelerations come from a not-a-knot cubic spline through each
//! angle, so at least 4 rows are needed. Output: `table` the peaks against the limits, `csv` the samples
//! (`time [s], tau_<joint> [N·m] × 11, power_<joint> [W] × 11`), `json` peaks, violations and samples.
//!
//! Supports: `torso` computes the torques with the torso fixed (the legs in the air, the paper's eq. 25);
//! `left`, `right` stand on that sole, flat on level ground (the model re-rooted at the sole), `double` on
//! both soles with the gait planner's load distribution ([`bipedyn::gait::supported`]); torques are always
//! reported in the paper's joint order and sign.

use bipedyn::gait::plan::Support as Stance;
use bipedyn::gait::supported::supported_torque_profile;
use bipedyn::model::biped11::JOINT_NAMES;
use bipedyn::{torque_profile, Data, JointTrajectory};

use bipedyn::algorithm::torque_profile::{LimitKind, TorqueProfile};
use bipedyn::io::AngleUnit;

use super::output::{num, OutputArgs, Report, Table};
use super::{CliResult, ExitCode, ModelArgs};

pub use super::fk::Unit;

/// What carries the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Support {
    /// The torso held fixed (the paper's fixed base; the legs in the air).
    Torso,
    /// The left sole, flat on level ground.
    Left,
    /// The right sole, flat on level ground.
    Right,
    /// Both soles, flat on level ground (double support).
    Double,
}

impl Support {
    /// The value as written on the command line.
    fn as_str(self) -> &'static str {
        match self {
            Support::Torso => "torso",
            Support::Left => "left",
            Support::Right => "right",
            Support::Double => "double",
        }
    }
    /// The stance of the gait planner, `None` for the torso.
    fn stance(self) -> Option<Stance> {
        match self {
            Support::Torso => None,
            Support::Left => Some(Stance::Left),
            Support::Right => Some(Stance::Right),
            Support::Double => Some(Stance::Double),
        }
    }
}

/// Arguments of `bipedyn torques`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Joint trajectory CSV: `time, θ1 … θ11` per row, or the `gait.csv` of `bipedyn gait`.
    #[arg(long, short)]
    pub input: std::path::PathBuf,
    /// Unit of the angles in the input (required for the plain CSV: say which; the gait CSV holds radians);
    /// speeds are reported in it per second.
    #[arg(long, value_enum)]
    pub unit: Option<Unit>,
    /// What carries the robot for the whole file (plain CSV only; default: the torso held fixed). The gait
    /// CSV gives the support of each sample in its `support` column.
    #[arg(long, value_enum)]
    pub support: Option<Support>,
    /// Exit with status 2 if a joint exceeds a torque or speed limit (after writing the outputs).
    #[arg(long)]
    pub fail_on_limits: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Reads the trajectory file, checking that `--unit` and `--support` fit its layout.
fn read_trajectory(a: &Args) -> Result<bipedyn::io::Trajectory, Box<dyn std::error::Error>> {
    let path = a.input.display();
    let file = std::fs::File::open(&a.input).map_err(|e| format!("{path}: {e}"))?;
    let unit = a.unit.map(|u| u.angle()).unwrap_or(AngleUnit::Radian);
    let t = bipedyn::io::read_trajectory(std::io::BufReader::new(file), unit).map_err(|e| {
        // Only a unit clash is about --unit; other errors are the file's own.
        if matches!(e, bipedyn::io::CsvError::UnitMismatch { .. }) && a.unit.is_some() {
            format!("{path}: {e} (as given by --unit)")
        } else {
            format!("{path}: {e}")
        }
    })?;
    match (&t.support, a.unit, a.support) {
        (Some(_), _, Some(s)) => Err(format!(
            "{path}: --support {} contradicts the file's own `support` column (the gait CSV gives \
             the support of each sample); leave --support out",
            s.as_str()
        )
        .into()),
        (None, None, _) => Err(format!(
            "{path}: a plain `time, θ1 … θ11` CSV needs --unit deg or --unit rad (say which)"
        )
        .into()),
        _ => Ok(t),
    }
}

/// The peaks of a torque profile against the limits, as a table with units (speeds in `unit` per second),
/// followed by a line per exceeded limit.
pub fn peaks_text(prof: &TorqueProfile, unit: AngleUnit) -> String {
    let u = unit.as_str();
    let lim = |x: f64| {
        if x.is_finite() {
            format!("{x:.4}")
        } else {
            "none".into()
        }
    };
    let mut t = Table::new([
        "joint".to_string(),
        "|τ| max [N·m]".into(),
        "at [s]".into(),
        "τ limit [N·m]".into(),
        format!("|q̇| max [{u}/s]"),
        "at [s]".into(),
        format!("q̇ limit [{u}/s]"),
        "|P| max [W]".into(),
    ]);
    for p in &prof.peaks {
        t.row([
            p.joint.clone(),
            num(p.max_abs_torque, 4),
            num(p.torque_time, 3),
            lim(p.torque_limit),
            num(unit.from_radians(p.max_abs_speed), 4),
            num(p.speed_time, 3),
            lim(unit.from_radians(p.speed_limit)),
            num(p.max_power.max(-p.min_power), 4),
        ]);
    }
    let mut s = t.text();
    if prof.violations.is_empty() {
        s.push_str("all joints within their torque and speed limits\n");
    }
    for v in &prof.violations {
        let (peak, limit, what) = match v.kind {
            LimitKind::Torque => (v.peak, v.limit, "N·m".to_string()),
            LimitKind::Speed => (
                unit.from_radians(v.peak),
                unit.from_radians(v.limit),
                format!("{u}/s"),
            ),
        };
        s.push_str(&format!(
            "EXCEEDED: {} {} {peak:.4} {what} > limit {limit:.4} {what} (peak at t = {:.3} s; above the limit \
             from {:.3} s to {:.3} s, {} samples)\n",
            v.joint, v.kind, v.peak_time, v.first_time, v.last_time, v.samples
        ));
    }
    s
}

/// The peaks and violations as JSON (speeds in rad/s).
pub fn peaks_json(prof: &TorqueProfile) -> serde_json::Value {
    serde_json::json!({
        "peaks": prof.peaks.iter().map(|k| serde_json::json!({
            "joint": k.joint,
            "max_abs_torque_nm": k.max_abs_torque,
            "torque_time_s": k.torque_time,
            "rms_torque_nm": k.rms_torque,
            "torque_limit_nm": finite_or_null(k.torque_limit),
            "max_abs_speed_rad_s": k.max_abs_speed,
            "speed_time_s": k.speed_time,
            "speed_limit_rad_s": finite_or_null(k.speed_limit),
            "max_power_w": k.max_power,
            "min_power_w": k.min_power,
            "positive_work_j": k.positive_work,
        })).collect::<Vec<_>>(),
        "limit_violations": prof.violations.iter().map(|v| serde_json::json!({
            "joint": v.joint,
            "kind": v.kind.as_str(),
            "limit": v.limit,
            "peak": v.peak,
            "peak_time_s": v.peak_time,
            "first_time_s": v.first_time,
            "last_time_s": v.last_time,
            "samples": v.samples,
        })).collect::<Vec<_>>(),
        "within_limits": prof.within_limits(),
    })
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        x.into()
    } else {
        serde_json::Value::Null
    }
}

/// Runs `bipedyn torques`.
pub fn run(a: &Args) -> CliResult {
    let mut inputs = a.model.inputs();
    inputs.push(&a.input);
    a.out.check(&inputs)?;
    let params = a.model.params()?;
    let model = params.build()?;
    let bipedyn::io::Trajectory { time, q, support } = read_trajectory(a)?;
    let n = time.len();
    let traj = JointTrajectory::from_positions(&model, time, q)?;
    let (prof, support_label) = match (support, a.support.unwrap_or(Support::Torso).stance()) {
        (Some(per_sample), _) => (
            supported_torque_profile(&params, &traj, &per_sample)?.profile,
            "support per sample (gait CSV)",
        ),
        (None, Some(stance)) => (
            supported_torque_profile(&params, &traj, &vec![stance; n])?.profile,
            match stance {
                Stance::Left => "left sole on the ground",
                Stance::Right => "right sole on the ground",
                Stance::Double => "both soles on the ground",
            },
        ),
        (None, None) => (
            torque_profile(&model, &mut Data::new(&model), &traj)?,
            "torso fixed",
        ),
    };
    let unit = a.unit.map(|u| u.angle()).unwrap_or(AngleUnit::Radian);
    let mut header = vec![String::from("time [s]")];
    header.extend(JOINT_NAMES.iter().map(|j| format!("tau_{j} [N·m]")));
    header.extend(JOINT_NAMES.iter().map(|j| format!("power_{j} [W]")));
    let mut csv = Table::new(header);
    for s in 0..n {
        let mut row = vec![format!("{}", prof.time[s])];
        row.extend(prof.torque_at(s).iter().map(|x| format!("{x:.9e}")));
        row.extend(prof.power_at(s).iter().map(|x| format!("{x:.9e}")));
        csv.rows.push(row);
    }
    let table = format!(
        "model {}, {} samples, {support_label}\n{}",
        model.name(),
        n,
        peaks_text(&prof, unit)
    );
    let mut json = peaks_json(&prof);
    json["model"] = model.name().into();
    json["support"] = support_label.into();
    json["samples"] = n.into();
    json["time_s"] = prof.time.clone().into();
    json["joints"] = JOINT_NAMES.to_vec().into();
    json["torque_nm"] = (0..n)
        .map(|s| prof.torque_at(s).to_vec())
        .collect::<Vec<_>>()
        .into();
    json["power_w"] = (0..n)
        .map(|s| prof.power_at(s).to_vec())
        .collect::<Vec<_>>()
        .into();
    a.out.emit(&Report { table, json, csv })?;
    if a.fail_on_limits && !prof.within_limits() {
        return Err(Box::new(ExitCode(2)));
    }
    Ok(())
}
