//! `bipedyn bifurcation`: sweep the slope, follow the period-one gait (with its bifurcations) and record the
//! attractor by long forward simulation (period 1, 2, 4, … or none), with a progress line.
use super::CliResult;
use bipedyn::sim::continuation::{
    bifurcation_diagram, continue_in_slope, Attractor, ContinuationOptions, DiagramOptions,
};
use bipedyn::sim::stride::{fixed_point, FixedPointOptions, StrideOptions};
use bipedyn::sim::walkers::{BipedParams, PassiveBiped, SimplestParams, SimplestWalker, Walker};
use std::io::Write;

/// Which model to sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    /// The simplest walking model (Garcia et al. 1998).
    Simplest,
    /// The paper's general biped (slope-case parameters except γ).
    Biped,
}

/// Arguments of `bipedyn bifurcation`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Model.
    #[arg(long, value_enum, default_value_t = Model::Simplest)]
    pub model: Model,
    /// First slope (rad).
    #[arg(long, default_value_t = 0.009)]
    pub gamma_start: f64,
    /// Last slope (rad).
    #[arg(long, default_value_t = 0.019)]
    pub gamma_end: f64,
    /// Number of slopes.
    #[arg(long, default_value_t = 101)]
    pub points: usize,
    /// Strides discarded at each slope.
    #[arg(long, default_value_t = 300)]
    pub transient: usize,
    /// Strides recorded at each slope.
    #[arg(long, default_value_t = 64)]
    pub record: usize,
    /// Integrator tolerance.
    #[arg(long, default_value_t = 1e-10)]
    pub tol: f64,
    /// Write the diagram as CSV (gamma, period, fell, stance angle) — one row per recorded heel strike.
    #[arg(long)]
    pub csv: Option<std::path::PathBuf>,
    /// Write a JSON summary (branch of period-one gaits with eigenvalues, bifurcations, periods).
    #[arg(long)]
    pub json: Option<std::path::PathBuf>,
}

/// Runs `bipedyn bifurcation`.
pub fn run(a: &Args) -> CliResult {
    let opts = StrideOptions::with_tol(a.tol);
    match a.model {
        Model::Simplest => go(
            &SimplestWalker::new(SimplestParams {
                gamma: a.gamma_start,
            })?,
            a,
            &opts,
        ),
        Model::Biped => go(
            &PassiveBiped::passive(BipedParams {
                gamma: a.gamma_start,
                ..BipedParams::default()
            })?,
            a,
            &opts,
        ),
    }
}

fn go<W: Walker<N>, const N: usize>(w: &W, a: &Args, opts: &StrideOptions) -> CliResult {
    if a.points < 2 {
        return Err("--points must be >= 2".into());
    }
    let gait = fixed_point(w, &w.guess(), &FixedPointOptions::default(), opts)?;
    eprintln!(
        "period-one gait at γ = {}: {:?}",
        a.gamma_start,
        gait.x.as_slice()
    );
    let co = ContinuationOptions {
        gamma_start: a.gamma_start,
        gamma_end: a.gamma_end,
        points: a.points,
        stride: *opts,
        ..ContinuationOptions::default()
    };
    let mut progress = |i: usize, n: usize| {
        eprint!("\rcontinuation [{i:>4}/{n}]");
        let _ = std::io::stderr().flush();
    };
    let branch = continue_in_slope(w, &gait.x, &co, &mut progress)?;
    eprintln!();
    for b in &branch.bifurcations {
        println!("{:?} at γ = {:.8}", b.kind, b.gamma);
    }
    if let Some((g, why)) = &branch.lost {
        println!("period-one branch lost at γ = {g:.6}: {why}");
    }
    let gammas: Vec<f64> = (0..a.points)
        .map(|k| a.gamma_start + (a.gamma_end - a.gamma_start) * k as f64 / (a.points - 1) as f64)
        .collect();
    let d = DiagramOptions {
        gammas,
        transient: a.transient,
        record: a.record,
        stride: *opts,
        ..DiagramOptions::default()
    };
    let mut progress = |i: usize, n: usize| {
        eprint!("\rforward simulation [{i:>4}/{n}]");
        let _ = std::io::stderr().flush();
    };
    let cols = bifurcation_diagram(w, &gait.x, &d, &mut progress)?;
    eprintln!();
    // One line per stretch of slopes with the same kind of attractor (chaotic and not-converged slopes each
    // with their largest Lyapunov exponent).
    let mut last: Option<(Option<usize>, u8)> = None;
    for c in &cols {
        let kind = match c.attractor {
            Attractor::Periodic(_) => 0,
            Attractor::Chaotic { .. } => 1,
            Attractor::NotConverged { .. } => 2,
            Attractor::Fell => 3,
        };
        let key = (c.period, kind);
        let lyapunov = matches!(
            c.attractor,
            Attractor::Chaotic { .. } | Attractor::NotConverged { .. }
        );
        if last != Some(key) || lyapunov {
            let what = match (c.fell, c.attractor) {
                (Some(k), _) => format!("falls ({k:?})"),
                (None, a) => a.to_string(),
            };
            println!("from γ = {:.6}: {what}", c.gamma);
            last = Some(key);
        }
    }
    if let Some(path) = &a.csv {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(f, "gamma,period,fell,stance_angle")?;
        for c in &cols {
            let period = c.period.map(|p| p.to_string()).unwrap_or_default();
            let fell = c.fell.map(|k| format!("{k:?}")).unwrap_or_default();
            if c.stance_angles.is_empty() {
                writeln!(f, "{},{period},{fell},", c.gamma)?;
            }
            for s in &c.stance_angles {
                writeln!(f, "{},{period},{fell},{s}", c.gamma)?;
            }
        }
        println!("diagram: {}", path.display());
    }
    if let Some(path) = &a.json {
        let summary = serde_json::json!({
            "model": w.name(),
            "branch": branch.points.iter().map(|p| serde_json::json!({
                "gamma": p.gamma,
                "x": p.gait.x.as_slice(),
                "eigenvalues": p.gait.eigenvalues.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
                "stability": format!("{:?}", p.gait.stability),
                "step_period": p.gait.period_time,
            })).collect::<Vec<_>>(),
            "bifurcations": branch.bifurcations,
            "branch_lost": branch.lost.as_ref().map(|(g, why)| serde_json::json!({"gamma": g, "reason": why})),
            "diagram": cols.iter().map(|c| serde_json::json!({
                "gamma": c.gamma, "period": c.period, "fell": c.fell.map(|k| format!("{k:?}")), "stance_angles": c.stance_angles,
                "attractor": attractor_name(&c.attractor), "lyapunov": lyapunov_of(&c.attractor),
            })).collect::<Vec<_>>(),
        });
        std::fs::write(path, serde_json::to_string_pretty(&summary)?)?;
        println!("summary: {}", path.display());
    }
    Ok(())
}

/// The kind of an attractor in the JSON summary.
fn attractor_name(a: &Attractor) -> &'static str {
    match a {
        Attractor::Periodic(_) => "periodic",
        Attractor::Chaotic { .. } => "chaotic",
        Attractor::NotConverged { .. } => "not converged",
        Attractor::Fell => "fell",
    }
}

/// The largest Lyapunov exponent of a non-periodic attractor (per stride).
fn lyapunov_of(a: &Attractor) -> Option<f64> {
    match a {
        Attractor::Chaotic { lyapunov } | Attractor::NotConverged { lyapunov } => Some(*lyapunov),
        _ => None,
    }
}
