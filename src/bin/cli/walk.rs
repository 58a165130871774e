//! `bipedyn walk`: find a gait of a walking model, print it with its stability, simulate N steps, write CSV
//! and a JSON summary.
use super::CliResult;
use bipedyn::sim::control::HipPd;
use bipedyn::sim::hybrid::Output;
use bipedyn::sim::math::SVec;
use bipedyn::sim::ode::Method;
use bipedyn::sim::stride::{
    fixed_point, walk, FixedPointOptions, Gait, JacobianMethod, StrideOptions, Walk,
};
use bipedyn::sim::walkers::{
    BipedParams, CompassGait, CompassParams, PassiveBiped, PoweredBiped, RimlessParams,
    RimlessWheel, SimplestParams, SimplestWalker, Walker,
};
use std::io::Write;

/// Which walking model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    /// The paper's general biped (default: the paper's slope case).
    Biped,
    /// The simplest walking model (Garcia et al. 1998).
    Simplest,
    /// The compass gait (Goswami et al. 1998).
    Compass,
    /// The rimless wheel.
    Rimless,
}

/// Arguments of `bipedyn walk`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Walking model.
    #[arg(long, value_enum, default_value_t = Model::Biped)]
    pub model: Model,
    /// The paper's flat-ground powered walker (general biped, M = 1, m = 0.5, I = 0.02, c = 0.5, r = 0.2,
    /// γ = 0) driven by the hip PD state machine.
    #[arg(long)]
    pub flat: bool,
    /// Model parameters as a JSON or TOML file (fields of the model's parameter struct; missing fields keep
    /// their defaults).
    #[arg(long)]
    pub params: Option<std::path::PathBuf>,
    /// Override the slope γ (rad).
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Hip PD proportional gain P of the paper's law T_h = −P (q3 − q3_ref) − D u1, paper's sign (with
    /// --flat; default −0.2).
    #[arg(long)]
    pub kp: Option<f64>,
    /// Hip PD derivative gain D of the paper's law (with --flat; default −0.4).
    #[arg(long)]
    pub kd: Option<f64>,
    /// Hip PD reference swing angle q3_ref (with --flat).
    #[arg(long)]
    pub q3_ref: Option<f64>,
    /// Initial guess of the state after heel strike, comma separated (default: the model's guess).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub guess: Option<Vec<f64>>,
    /// Period of the gait sought (1 = period-one).
    #[arg(long, default_value_t = 1)]
    pub period: usize,
    /// Number of steps to simulate from the gait.
    #[arg(long, default_value_t = 10)]
    pub steps: usize,
    /// Relative and absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10)]
    pub tol: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = Integrator::Dop853)]
    pub integrator: Integrator,
    /// Stride Jacobian for the stability analysis.
    #[arg(long, value_enum, default_value_t = Jacobian::Variational)]
    pub jacobian: Jacobian,
    /// Write the simulated trajectory (one row per integrator step) as CSV.
    #[arg(long)]
    pub csv: Option<std::path::PathBuf>,
    /// Write a JSON summary (parameters, gait, eigenvalues, steps).
    #[arg(long)]
    pub json: Option<std::path::PathBuf>,
}

/// Integrator choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Integrator {
    /// DOP853.
    Dop853,
    /// Dormand–Prince 5(4).
    Dopri5,
}

/// Stride-Jacobian choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Jacobian {
    /// Variational equations with saltation matrices (models without derivatives fall back to differences).
    Variational,
    /// Central differences with perturbation 1e-5 (the paper's method).
    Fd,
}

fn read_params<T: serde::de::DeserializeOwned + Default>(
    path: &Option<std::path::PathBuf>,
) -> Result<T, Box<dyn std::error::Error>> {
    let Some(p) = path else {
        return Ok(T::default());
    };
    let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
    if p.extension().and_then(|e| e.to_str()) == Some("toml") {
        Ok(toml::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?)
    } else {
        Ok(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?)
    }
}

/// Runs `bipedyn walk`.
pub fn run(a: &Args) -> CliResult {
    let mut opts = StrideOptions::with_tol(a.tol);
    opts.ode.method = match a.integrator {
        Integrator::Dop853 => Method::Dop853,
        Integrator::Dopri5 => Method::Dopri5,
    };
    if a.flat {
        let mut p: BipedParams = if a.params.is_some() {
            read_params(&a.params)?
        } else {
            BipedParams::flat_ground()
        };
        if let Some(g) = a.gamma {
            p.gamma = g;
        }
        let d = HipPd::default();
        let c = HipPd {
            p: a.kp.unwrap_or(d.p),
            d: a.kd.unwrap_or(d.d),
            q3_ref: a.q3_ref.unwrap_or(d.q3_ref),
        };
        let w = PoweredBiped::new(p, c)?;
        let extra = serde_json::json!({ "params": p, "controller": c });
        return go(&w, a, &opts, extra);
    }
    match a.model {
        Model::Biped => {
            let mut p: BipedParams = read_params(&a.params)?;
            if let Some(g) = a.gamma {
                p.gamma = g;
            }
            go(
                &PassiveBiped::passive(p)?,
                a,
                &opts,
                serde_json::json!({ "params": p }),
            )
        }
        Model::Simplest => {
            let mut p: SimplestParams = read_params(&a.params)?;
            if let Some(g) = a.gamma {
                p.gamma = g;
            }
            go(
                &SimplestWalker::new(p)?,
                a,
                &opts,
                serde_json::json!({ "params": p }),
            )
        }
        Model::Compass => {
            let mut p: CompassParams = read_params(&a.params)?;
            if let Some(g) = a.gamma {
                p.gamma = g;
            }
            go(
                &CompassGait::new(p)?,
                a,
                &opts,
                serde_json::json!({ "params": p }),
            )
        }
        Model::Rimless => {
            let mut p: RimlessParams = read_params(&a.params)?;
            if let Some(g) = a.gamma {
                p.gamma = g;
            }
            go(
                &RimlessWheel::new(p)?,
                a,
                &opts,
                serde_json::json!({ "params": p }),
            )
        }
    }
}

fn go<W: Walker<N>, const N: usize>(
    w: &W,
    a: &Args,
    opts: &StrideOptions,
    extra: serde_json::Value,
) -> CliResult {
    let guess = match &a.guess {
        Some(v) if v.len() == N => SVec::<N>::from_column_slice(v),
        Some(v) => {
            return Err(format!(
                "--guess needs {N} values ({:?}), got {}",
                w.state_names(),
                v.len()
            )
            .into())
        }
        None => w.guess(),
    };
    let fo = FixedPointOptions {
        period: a.period,
        jacobian: match a.jacobian {
            Jacobian::Variational => JacobianMethod::Auto,
            Jacobian::Fd => JacobianMethod::CentralDifference { h: 1e-5 },
        },
        ..FixedPointOptions::default()
    };
    let gait = fixed_point(w, &guess, &fo, opts)?;
    print_gait(w, &gait);
    let sim = walk(w, &gait.x, a.steps, Output::Steps, opts)?;
    println!(
        "simulated {} of {} steps in {:.4} time units{}",
        sim.steps.len(),
        a.steps,
        sim.trajectory.t_final,
        sim.fall
            .map(|f| format!("; fell: {:?} at t = {:.4} into the step", f.kind, f.t))
            .unwrap_or_default()
    );
    if let Some(path) = &a.csv {
        write_csv(w, &sim, path)?;
        println!("trajectory: {}", path.display());
    }
    if let Some(path) = &a.json {
        let summary = serde_json::json!({
            "model": w.name(),
            "model_parameters": extra,
            "state_names": w.state_names().to_vec(),
            "gait": {
                "x": gait.x.as_slice(),
                "period": gait.period,
                "residual": gait.residual,
                "iterations": gait.iterations,
                "eigenvalues": gait.eigenvalues.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
                "spectral_radius": gait.spectral_radius,
                "stability": format!("{:?}", gait.stability),
                "step_period": gait.period_time / gait.period as f64,
                "step_length": gait.period_length / gait.period as f64,
                "jacobian": (0..N).map(|i| (0..N).map(|j| gait.jacobian[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            },
            "simulation": {
                "steps_requested": a.steps,
                "steps_completed": sim.steps.len(),
                "fall": sim.fall.map(|f| format!("{:?}", f.kind)),
                "step_times": sim.steps.iter().map(|s| s.step_time).collect::<Vec<_>>(),
                "step_lengths": sim.steps.iter().map(|s| s.step_length).collect::<Vec<_>>(),
                "rhs_evaluations": sim.trajectory.stats.rhs_evals,
            },
        });
        std::fs::write(path, serde_json::to_string_pretty(&summary)?)?;
        println!("summary: {}", path.display());
    }
    Ok(())
}

fn print_gait<W: Walker<N>, const N: usize>(w: &W, g: &Gait<N>) {
    println!("model: {} (slope {} rad)", w.name(), w.slope());
    println!(
        "period-{} gait found in {} Newton iterations (residual {:.1e})",
        g.period, g.iterations, g.residual
    );
    for (name, v) in w.state_names().iter().zip(g.x.iter()) {
        println!("  {name:>10} = {v:+.12}");
    }
    println!("eigenvalues of the stride Jacobian:");
    for z in &g.eigenvalues {
        println!("  {:+.10} {:+.10}i   |λ| = {:.10}", z.re, z.im, z.norm());
    }
    println!(
        "stability: {:?} (spectral radius {:.6})",
        g.stability, g.spectral_radius
    );
    println!(
        "step period {:.10}, step length {:.10}",
        g.period_time / g.period as f64,
        g.period_length / g.period as f64
    );
}

fn write_csv<W: Walker<N>, const N: usize>(
    w: &W,
    sim: &Walk<N>,
    path: &std::path::Path,
) -> CliResult {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    write!(f, "t,contact,phase")?;
    for n in w.state_names() {
        write!(f, ",{n}")?;
    }
    writeln!(f)?;
    let tr = &sim.trajectory;
    for ((t, x), m) in tr.t.iter().zip(&tr.x).zip(&tr.mode) {
        write!(f, "{t},{:?},{}", m.contact, m.phase)?;
        for v in x.iter() {
            write!(f, ",{v}")?;
        }
        writeln!(f)?;
    }
    Ok(())
}
