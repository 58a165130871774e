//! `bipedyn torques`: joint torques and powers of biped11 along a joint trajectory read from CSV, with a
//! summary of the peaks against the servo (torque and speed) limits of the model.
//!
//! Input CSV: one row per sample, `time, θ1, …, θ11` (seconds, then the joint angles in the paper's order,
//! in `--unit`); a header row is allowed (skipped when its first field is not a number); `#` starts a
//! comment line. Velocities and accelerations come from a not-a-knot cubic spline through each angle, so at
//! least 4 rows are needed. The gait CSV of `bipedyn gait` (named columns `t`, `q_<joint>`, `support`) is read as
//! well (see [`bipedyn::io`]). Output: `table` the peaks against the limits, `csv` the samples
//! (`time [s], tau_<joint> [N·m] × 11, power_<joint> [W] × 11`), `json` peaks, violations and samples.
//!
//! `--support torso` (default) computes the torques with the torso fixed, as the paper does; `--support
//! left|right` fixes that sole flat on level ground (the model re-rooted at the sole), the single-support
//! case; torques are then still reported in the paper's joint order and sign.

use bipedyn::math::Vector3;
use bipedyn::model::biped11::{JOINT_NAMES, LEFT_SOLE, RIGHT_SOLE};
use bipedyn::model::STANDARD_GRAVITY;
use bipedyn::{reroot, torque_profile, Data, JointTrajectory};

use bipedyn::algorithm::torque_profile::{LimitKind, TorqueProfile};
use bipedyn::io::AngleUnit;

use super::output::{num, OutputArgs, Report, Table};
use super::{CliResult, ExitCode, ModelArgs};

pub use super::fk::Unit;

/// Which body is fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Support {
    /// The torso (the paper's fixed base).
    Torso,
    /// The left sole, flat on level ground.
    Left,
    /// The right sole, flat on level ground.
    Right,
}

/// Arguments of `bipedyn torques`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Joint trajectory CSV: `time, θ1 … θ11` per row, or the gait CSV of `bipedyn gait`.
    #[arg(long, short)]
    pub input: std::path::PathBuf,
    /// Unit of the angles in the input (required: say which); speeds are reported in it per second.
    #[arg(long, value_enum)]
    pub unit: Unit,
    /// Which body is held fixed.
    #[arg(long, value_enum, default_value_t = Support::Torso)]
    pub support: Support,
    /// Exit with status 2 if a joint exceeds a torque or speed limit (after writing the outputs).
    #[arg(long)]
    pub fail_on_limits: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Reads the trajectory file.
fn read_trajectory(a: &Args) -> Result<(Vec<f64>, Vec<f64>), Box<dyn std::error::Error>> {
    let file = std::fs::File::open(&a.input).map_err(|e| format!("{}: {e}", a.input.display()))?;
    let t = bipedyn::io::read_trajectory(std::io::BufReader::new(file), a.unit.angle())
        .map_err(|e| format!("{}: {e}", a.input.display()))?;
    Ok((t.time, t.q))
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
    let model = a.model.params()?.build()?;
    let (time, q) = read_trajectory(a)?;
    let n = time.len();
    // The model the torques are computed on, and the map of its coordinates to the paper's order.
    let (dyn_model, map) = match a.support {
        Support::Torso => (model.clone(), None),
        Support::Left | Support::Right => {
            let sole = if a.support == Support::Left {
                LEFT_SOLE
            } else {
                RIGHT_SOLE
            };
            let g = Vector3::new(0.0, 0.0, -STANDARD_GRAVITY);
            let (m, map) = reroot(&model, model.frame_id(sole)?, g)?;
            (m, Some(map))
        }
    };
    let q_dyn = match &map {
        None => q.clone(),
        Some(map) => {
            let mut out = vec![0.0; q.len()];
            for s in 0..n {
                map.map_q(&q[s * 11..(s + 1) * 11], &mut out[s * 11..(s + 1) * 11])?;
            }
            out
        }
    };
    let traj = JointTrajectory::from_positions(&dyn_model, time, q_dyn)?;
    let mut data = Data::new(&dyn_model);
    let mut prof = torque_profile(&dyn_model, &mut data, &traj)?;
    if let Some(map) = &map {
        // Back to the paper's joint order (the re-rooted joints keep their names).
        let mut tmp = vec![0.0; 11];
        for s in 0..n {
            for buf in [&mut prof.torque, &mut prof.power] {
                map.unmap_q(&buf[s * 11..(s + 1) * 11], &mut tmp)?;
                buf[s * 11..(s + 1) * 11].copy_from_slice(&tmp);
            }
        }
        let mut peaks = Vec::with_capacity(11);
        for name in JOINT_NAMES {
            let p = prof.peaks.iter().find(|p| p.joint == name).cloned();
            peaks.push(p.ok_or_else(|| format!("joint {name} missing after re-rooting"))?);
        }
        for (k, p) in peaks.iter_mut().enumerate() {
            p.dof = k;
        }
        prof.peaks = peaks;
        for v in prof.violations.iter_mut() {
            v.dof = JOINT_NAMES
                .iter()
                .position(|&j| j == v.joint)
                .unwrap_or(v.dof);
        }
        prof.violations.sort_by_key(|v| v.dof);
    }
    let unit = a.unit.angle();
    let support = match a.support {
        Support::Torso => "torso",
        Support::Left => "left sole",
        Support::Right => "right sole",
    };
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
        "model {}, {} samples, {support} fixed\n{}",
        model.name(),
        n,
        peaks_text(&prof, unit)
    );
    let mut json = peaks_json(&prof);
    json["model"] = model.name().into();
    json["fixed"] = support.into();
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
