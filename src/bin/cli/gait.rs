//! `bipedyn gait`: plan a walk of biped11 (footsteps, ZMP preview control, joint trajectories, full-model ZMP
//! check, servo torques) and write it as CSV and JSON.

use std::io::Write;
use std::path::PathBuf;

use bipedyn::gait::dynamics::plan;
use bipedyn::gait::plan::{Support, WalkParams};
use bipedyn::model::biped11::JOINT_NAMES;

use super::{CliResult, ModelArgs};

/// Arguments of `bipedyn gait`.
#[derive(clap::Args)]
pub struct Args {
    /// Walking parameters (TOML or JSON); any field left out keeps its default for the chosen biped.
    #[arg(long = "walk")]
    pub walk: Option<PathBuf>,
    /// Number of steps (overrides the parameter file).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Output folder for gait.csv and gait.json.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Print the default walking parameters of the chosen biped as TOML and exit.
    #[arg(long)]
    pub print_defaults: bool,
    /// Exit with status 2 if a joint exceeds a servo torque or speed limit (the files are still written).
    #[arg(long)]
    pub fail_on_limits: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Reads walking parameters over the defaults: unknown fields are errors.
fn read_params(
    defaults: &WalkParams,
    path: &PathBuf,
) -> Result<WalkParams, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut base = serde_json::to_value(defaults)?;
    let user: serde_json::Value = if path.extension().is_some_and(|e| e == "json") {
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?
    } else {
        let t: toml::Value =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        serde_json::to_value(t)?
    };
    let (Some(b), Some(u)) = (base.as_object_mut(), user.as_object()) else {
        return Err(format!("{}: expected a table of walking parameters", path.display()).into());
    };
    for (k, v) in u {
        match b.get_mut(k) {
            Some(slot) => {
                if let (Some(inner), Some(uv)) = (slot.as_object_mut(), v.as_object()) {
                    for (k2, v2) in uv {
                        if inner.insert(k2.clone(), v2.clone()).is_none() {
                            return Err(
                                format!("{}: unknown parameter {k}.{k2}", path.display()).into()
                            );
                        }
                    }
                } else {
                    *slot = v.clone();
                }
            }
            None => return Err(format!("{}: unknown parameter '{k}'", path.display()).into()),
        }
    }
    Ok(serde_json::from_value(base).map_err(|e| format!("{}: {e}", path.display()))?)
}

/// Runs `bipedyn gait`.
pub fn run(a: &Args) -> CliResult {
    let biped = a.model.params()?;
    let defaults = WalkParams::for_biped(&biped);
    if a.print_defaults {
        print!("{}", toml::to_string(&defaults)?);
        return Ok(());
    }
    let mut params = match &a.walk {
        Some(p) => read_params(&defaults, p)?,
        None => defaults,
    };
    if let Some(n) = a.steps {
        params.steps = n;
    }
    let walk = plan(&biped, &params)?;
    let (p, d) = (&walk.plan, &walk.dynamics);
    std::fs::create_dir_all(&a.out)?;
    let csv_path = a.out.join("gait.csv");
    let mut w = std::io::BufWriter::new(std::fs::File::create(&csv_path)?);
    let mut header = vec![
        "t".to_string(),
        "support".into(),
        "torso_x".into(),
        "torso_y".into(),
        "torso_z".into(),
        "com_x".into(),
        "com_y".into(),
        "com_z".into(),
        "zmp_x".into(),
        "zmp_y".into(),
        "zmp_ref_x".into(),
        "zmp_ref_y".into(),
        "zmp_margin".into(),
        "left_sole_x".into(),
        "left_sole_y".into(),
        "left_sole_z".into(),
        "right_sole_x".into(),
        "right_sole_y".into(),
        "right_sole_z".into(),
    ];
    header.extend(JOINT_NAMES.iter().map(|n| format!("q_{n}")));
    header.extend(JOINT_NAMES.iter().map(|n| format!("tau_{n}")));
    writeln!(w, "{}", header.join(","))?;
    for i in 0..p.q.len() {
        let support = match p.task.support[i] {
            Support::Double => "double",
            Support::Left => "left",
            Support::Right => "right",
        };
        let mut row = vec![format!("{:.6}", p.task.time[i]), support.to_string()];
        let t = p.torso[i].translation;
        let (l, r) = (
            p.task.left_sole[i].translation,
            p.task.right_sole[i].translation,
        );
        for x in [
            t.x,
            t.y,
            t.z,
            p.com[i][0],
            p.com[i][1],
            p.com[i][2],
            d.zmp[i][0],
            d.zmp[i][1],
            p.task.zmp_reference[i][0],
            p.task.zmp_reference[i][1],
            d.zmp_margin[i],
            l.x,
            l.y,
            l.z,
            r.x,
            r.y,
            r.z,
        ] {
            row.push(format!("{x:.9}"));
        }
        row.extend(p.q[i].iter().map(|x| format!("{x:.9}")));
        row.extend(d.torque[i].iter().map(|x| format!("{x:.6}")));
        writeln!(w, "{}", row.join(","))?;
    }
    w.flush()?;
    let summary = serde_json::json!({
        "biped": biped.name,
        "params": params,
        "samples": p.q.len(),
        "duration_s": p.task.time.last().copied().unwrap_or(0.0),
        "footsteps": p.task.footsteps,
        "zmp_min_margin_m": d.min_margin,
        "zmp_min_margin_time_s": d.min_margin_time,
        "zmp_required_margin_m": params.zmp_margin,
        "com_height_m": p.task.com_height,
        "com_tracking_error_m": p.com_tracking_error,
        "contact_wrench_residual": d.wrench_residual,
        "joint_limit_violations": p.limit_violations,
        "servo": d.profile.peaks.iter().map(|k| serde_json::json!({
            "joint": k.joint,
            "max_abs_torque_nm": k.max_abs_torque,
            "torque_time_s": k.torque_time,
            "torque_limit_nm": k.torque_limit,
            "max_abs_speed_rad_s": k.max_abs_speed,
            "speed_limit_rad_s": k.speed_limit,
            "positive_work_j": k.positive_work,
        })).collect::<Vec<_>>(),
        "servo_limit_violations": d.profile.violations.iter().map(|v| serde_json::json!({
            "joint": v.joint,
            "kind": format!("{:?}", v.kind),
            "limit": v.limit,
            "peak": v.peak,
            "peak_time_s": v.peak_time,
            "first_time_s": v.first_time,
            "last_time_s": v.last_time,
        })).collect::<Vec<_>>(),
    });
    let json_path = a.out.join("gait.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&summary)?)?;
    println!(
        "{}: {} steps, {} samples over {:.2} s; smallest ZMP margin {:.1} mm at t = {:.2} s (required {:.1} mm)",
        biped.name,
        params.steps,
        p.q.len(),
        p.task.time.last().copied().unwrap_or(0.0),
        1e3 * d.min_margin,
        d.min_margin_time,
        1e3 * params.zmp_margin
    );
    if !p.limit_violations.is_empty() {
        println!("joint-range violations:");
        for v in &p.limit_violations {
            println!(
                "  {:<18} {:.2}–{:.2} s, worst {:.2}° ({:.2}° outside [{:.1}°, {:.1}°])",
                v.joint,
                v.start,
                v.end,
                v.worst_value.to_degrees(),
                v.by.to_degrees(),
                v.min.to_degrees(),
                v.max.to_degrees()
            );
        }
    }
    print!("{}", d.profile.summary());
    println!("wrote {} and {}", csv_path.display(), json_path.display());
    if a.fail_on_limits && !d.profile.within_limits() {
        std::process::exit(2);
    }
    Ok(())
}
