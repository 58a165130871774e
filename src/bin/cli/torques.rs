//! `bipedyn torques`: joint torques and powers of biped11 along a joint trajectory read from CSV, with a
//! summary of the peaks against the servo (torque and speed) limits of the model.
//!
//! Input CSV, either of:
//! * the plain format: one row per sample, `time, θ1, …, θ11` (seconds, then the joint angles in the
//!   paper's order, in `--unit`); a header row is allowed (skipped when its first field is not a number);
//!   the support is `--support` for the whole file (default: the torso held fixed, as the paper does);
//! * the CSV `bipedyn gait` writes (`gait.csv`: a header naming the columns, among them `t`, `support` and
//!   `q_<joint>` for the 11 joints, angles in radians): the support of each sample is its `support` column
//!   (`left`, `right`, `double`), as it alternates during a walk; `--support` is then an error.
//!
//! `#` starts a comment line. Velocities and accelerations come from a not-a-knot cubic spline through each
//! angle, so at least 4 rows are needed. Output CSV: `time, tau_<joint> × 11 (N·m), power_<joint> × 11 (W)`.
//!
//! Supports: `torso` computes the torques with the torso fixed (the legs in the air, the paper's eq. 25);
//! `left`, `right` stand on that sole, flat on level ground (the model re-rooted at the sole), `double` on
//! both soles with the gait planner's load distribution ([`bipedyn::gait::supported`]); torques are always
//! reported in the paper's joint order and sign.

use std::io::Write;

use bipedyn::gait::plan::Support as Stance;
use bipedyn::gait::supported::supported_torque_profile;
use bipedyn::model::biped11::JOINT_NAMES;
use bipedyn::{torque_profile, Data, JointTrajectory};

use super::{CliResult, ModelArgs};

/// Unit of the joint angles in the input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Unit {
    /// Degrees.
    Deg,
    /// Radians.
    Rad,
}

/// Which body is fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Support {
    /// The torso (the paper's fixed base).
    Torso,
    /// The left sole, flat on level ground.
    Left,
    /// The right sole, flat on level ground.
    Right,
    /// Both soles, flat on level ground (double support).
    Double,
}

impl Support {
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
pub struct Args {
    /// Joint trajectory CSV: `time, θ1 … θ11` per row, or the `gait.csv` of `bipedyn gait`.
    #[arg(long, short)]
    pub input: std::path::PathBuf,
    /// Where to write the torque/power CSV (default: standard output, with the summary on standard error).
    #[arg(long, short)]
    pub output: Option<std::path::PathBuf>,
    /// Unit of the angles in the input (required for the plain CSV: say which; the gait CSV holds radians).
    #[arg(long, value_enum)]
    pub unit: Option<Unit>,
    /// What carries the robot for the whole file (plain CSV only; default: the torso held fixed). The gait
    /// CSV gives the support of each sample in its `support` column.
    #[arg(long, value_enum)]
    pub support: Option<Support>,
    /// Exit with status 2 if a joint exceeds a torque or speed limit.
    #[arg(long)]
    pub fail_on_limits: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// A joint trajectory read from CSV: times, angles (rad, row per sample) and, for the gait CSV, the support
/// of each sample.
struct Samples {
    time: Vec<f64>,
    q: Vec<f64>,
    support: Option<Vec<Stance>>,
}

/// The columns of the gait CSV in a header row: time, support and the 11 `q_<joint>` columns.
fn gait_columns(header: &csv::StringRecord) -> Option<(usize, usize, [usize; 11])> {
    let find = |name: &str| header.iter().position(|f| f == name);
    let time = find("t").or_else(|| find("time"))?;
    let support = find("support")?;
    let mut q = [0; 11];
    for (k, j) in JOINT_NAMES.iter().enumerate() {
        q[k] = find(&format!("q_{j}"))?;
    }
    Some((time, support, q))
}

fn parse_stance(field: &str) -> Option<Stance> {
    match field {
        "left" => Some(Stance::Left),
        "right" => Some(Stance::Right),
        "double" => Some(Stance::Double),
        _ => None,
    }
}

/// Reads `time, 11 angles` rows, or the gait CSV (see the module docs).
fn read_trajectory(a: &Args) -> Result<Samples, Box<dyn std::error::Error>> {
    let file = std::fs::File::open(&a.input).map_err(|e| format!("{}: {e}", a.input.display()))?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(file);
    let (mut time, mut q) = (Vec::new(), Vec::new());
    let mut gait: Option<(usize, usize, [usize; 11])> = None;
    let mut support = Vec::new();
    let path = a.input.display();
    let number = |f: &str, line: usize, col: usize| -> Result<f64, String> {
        f.parse().map_err(|_| {
            format!(
                "{path} row {} column {}: '{f}' is not a number",
                line + 1,
                col + 1
            )
        })
    };
    for (line, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| format!("{path}: {e}"))?;
        if rec.iter().all(|f| f.is_empty()) {
            continue;
        }
        let first = rec.get(0).unwrap_or("");
        if line == 0 && first.parse::<f64>().is_err() {
            gait = gait_columns(&rec); // a header: the gait CSV's, or one to skip
            continue;
        }
        if let Some((tc, sc, qc)) = gait {
            let width = 1 + tc.max(sc).max(qc.iter().copied().max().unwrap_or(0));
            if rec.len() < width {
                return Err(format!(
                    "{path} row {}: expected the {width} columns of the header, found {}",
                    line + 1,
                    rec.len()
                )
                .into());
            }
            time.push(number(&rec[tc], line, tc)?);
            let s = &rec[sc];
            support.push(parse_stance(s).ok_or_else(|| {
                format!(
                    "{path} row {} column {}: support '{s}' is not one of left, right, double",
                    line + 1,
                    sc + 1
                )
            })?);
            for &c in &qc {
                q.push(number(&rec[c], line, c)?);
            }
            continue;
        }
        let unit = a.unit.ok_or_else(|| {
            format!(
                "{path}: a plain `time, θ1 … θ11` CSV needs --unit deg or --unit rad (say which)"
            )
        })?;
        if rec.len() != 12 {
            return Err(format!(
                "{path} row {}: expected 12 columns (time and 11 joint angles) or the gait CSV of \
                 `bipedyn gait` (a header with t, support and q_<joint> columns), found {}",
                line + 1,
                rec.len()
            )
            .into());
        }
        for (k, f) in rec.iter().enumerate() {
            let x = number(f, line, k)?;
            if k == 0 {
                time.push(x);
            } else {
                q.push(match unit {
                    Unit::Deg => x.to_radians(),
                    Unit::Rad => x,
                });
            }
        }
    }
    if gait.is_some() {
        if let Some(s) = a.support {
            return Err(format!(
                "{path}: --support {} given, but the gait CSV gives the support of each sample",
                support_name(s)
            )
            .into());
        }
        if a.unit == Some(Unit::Deg) {
            return Err(format!("{path}: --unit deg given, but the gait CSV holds radians").into());
        }
    }
    Ok(Samples {
        time,
        q,
        support: gait.map(|_| support),
    })
}

fn support_name(s: Support) -> &'static str {
    match s {
        Support::Torso => "torso",
        Support::Left => "left",
        Support::Right => "right",
        Support::Double => "double",
    }
}

/// Runs `bipedyn torques`.
pub fn run(a: &Args) -> CliResult {
    let params = a.model.params()?;
    let model = params.build()?;
    let Samples { time, q, support } = read_trajectory(a)?;
    let n = time.len();
    let traj = JointTrajectory::from_positions(&model, time, q)?;
    let (prof, support_label) = match (support, a.support.unwrap_or(Support::Torso).stance()) {
        (Some(per_sample), _) => (
            supported_torque_profile(&params, &traj, &per_sample)?.profile,
            String::from("support per sample (gait CSV)"),
        ),
        (None, Some(stance)) => (
            supported_torque_profile(&params, &traj, &vec![stance; n])?.profile,
            match stance {
                Stance::Left => "left sole fixed",
                Stance::Right => "right sole fixed",
                Stance::Double => "both soles on the ground",
            }
            .to_string(),
        ),
        (None, None) => (
            torque_profile(&model, &mut Data::new(&model), &traj)?,
            String::from("torso fixed"),
        ),
    };
    // CSV out.
    let mut out: Box<dyn Write> = match &a.output {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout())),
    };
    let mut header = vec![String::from("time")];
    header.extend(JOINT_NAMES.iter().map(|j| format!("tau_{j}")));
    header.extend(JOINT_NAMES.iter().map(|j| format!("power_{j}")));
    writeln!(out, "{}", header.join(","))?;
    for s in 0..n {
        let mut row = vec![format!("{}", prof.time[s])];
        row.extend(prof.torque_at(s).iter().map(|x| format!("{x:.9e}")));
        row.extend(prof.power_at(s).iter().map(|x| format!("{x:.9e}")));
        writeln!(out, "{}", row.join(","))?;
    }
    out.flush()?;
    let summary = format!(
        "model {}, {} samples, {support_label}\n{}",
        model.name(),
        n,
        prof.summary()
    );
    if a.output.is_some() {
        print!("{summary}");
    } else {
        eprint!("{summary}");
    }
    if a.fail_on_limits && !prof.within_limits() {
        std::process::exit(2);
    }
    Ok(())
}
