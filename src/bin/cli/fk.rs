//! `bipedyn fk`: pose of each sole of biped11 for joint angles given on the command line. Angles come back in
//! the unit they were given in.

use bipedyn::io::AngleUnit;
use bipedyn::model::biped11::{JOINT_NAMES, LEFT_SOLE, RIGHT_SOLE};
use bipedyn::{forward_kinematics, Data};

use super::output::{note, OutputArgs, Report, Table};
use super::{CliResult, ModelArgs};

/// Unit of the joint angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Unit {
    /// Degrees.
    Deg,
    /// Radians.
    Rad,
}

impl Unit {
    /// The library's unit.
    pub fn angle(self) -> AngleUnit {
        match self {
            Unit::Deg => AngleUnit::Degree,
            Unit::Rad => AngleUnit::Radian,
        }
    }
}

/// Arguments of `bipedyn fk`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The 11 joint angles in the paper's order: θ1 waist, θ2–θ6 left hip roll, hip pitch, knee, ankle pitch,
    /// ankle roll, θ7–θ11 the same for the right leg. Fewer values are padded with zeros.
    #[arg(num_args = 0..=11)]
    pub angles: Vec<f64>,
    /// Unit of the angles, in and out (required: say which).
    #[arg(long, value_enum)]
    pub unit: Unit,
    /// Fail if an angle is outside its joint range (otherwise a warning is printed).
    #[arg(long)]
    pub strict: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Runs `bipedyn fk`.
pub fn run(a: &Args) -> CliResult {
    a.out.check(&a.model.inputs())?;
    let params = a.model.params()?;
    let model = params.build()?;
    let u = a.unit.angle();
    let us = u.as_str();
    let mut q = vec![0.0; 11];
    for (k, &x) in a.angles.iter().enumerate() {
        q[k] = u.to_radians(x);
    }
    if let Err(e) = model.check_limits(&q) {
        if a.strict {
            return Err(e.into());
        }
        note(format_args!("warning: {e}"));
    }
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q)?;
    let mut soles = Vec::new();
    let mut csv = Table::new([
        "frame".to_string(),
        "x [m]".into(),
        "y [m]".into(),
        "z [m]".into(),
        format!("roll [{us}]"),
        format!("pitch [{us}]"),
        format!("yaw [{us}]"),
    ]);
    for name in [LEFT_SOLE, RIGHT_SOLE] {
        let m = data.frame_placements[model.frame_id(name)?];
        let rpy = m.rpy().map(|x| u.from_radians(x));
        let p = m.translation;
        soles.push(serde_json::json!({
            "frame": name,
            "position_m": [p.x, p.y, p.z],
            "rotation": (0..3).map(|r| [m.rotation[(r, 0)], m.rotation[(r, 1)], m.rotation[(r, 2)]]).collect::<Vec<_>>(),
            "rpy": rpy,
        }));
        csv.row([
            name.to_string(),
            format!("{:+.6}", p.x),
            format!("{:+.6}", p.y),
            format!("{:+.6}", p.z),
            format!("{:+.6}", rpy[0]),
            format!("{:+.6}", rpy[1]),
            format!("{:+.6}", rpy[2]),
        ]);
    }
    let q_user: Vec<f64> = q.iter().map(|&x| u.from_radians(x)).collect();
    let json = serde_json::json!({
        "model": model.name(),
        "frame": "torso (x forward, y left, z up)",
        "angle_unit": us,
        "joints": JOINT_NAMES,
        "q": q_user,
        "soles": soles,
    });
    let mut jt = Table::new(["joint".to_string(), format!("angle [{us}]")]);
    for (name, x) in JOINT_NAMES.iter().zip(&q_user) {
        jt.row([name.to_string(), format!("{x:.6}")]);
    }
    let table = format!(
        "model {}\njoint angles:\n{}sole poses in the torso frame (x forward, y left, z up):\n{}",
        model.name(),
        jt.text(),
        csv.text()
    );
    a.out.emit(&Report { table, json, csv })
}
