//! Servos: calibration, the hobby-servo model and its identification.
//!
//! * [`calibration`]: per-servo [`ServoCalibration`] (zero offset, direction, pulse width per radian, centre
//!   pulse, pulse limits, joint range) and a [`ServoBank`] for every joint of a robot: joint angle → pulse width
//!   and back, with every clamp reported per joint ([`ClampReport`]), never silent.
//! * [`model`]: the [`HobbyServo`], a position servo — its internal proportional loop, the linear torque–speed
//!   line of its motor (stall torque, no-load speed), deadband, gearbox friction, output inertia, the command
//!   rate (50 Hz PWM or a smart-servo bus) and angle quantisation — integrated exactly for a piecewise-constant
//!   drive (see the module's docs for the equations).
//! * [`identify`]: the model's parameters fitted to logged step responses by Levenberg–Marquardt
//!   ([`fit_servo`]), with standard errors and a typed error for a bad log or unidentifiable parameters.
//!
//! The paper (Thavai & Kadam, conclusion) names servo modelling as the next step after its rigid-body model.
//!
//! ```
//! use bipedyn_control::servo::{HobbyServo, ServoBank, ServoParams};
//! use bipedyn_core::model::biped11::Biped11Params;
//!
//! // Built once: the bank and its clamp report; then every tick converts without allocating.
//! let bank = ServoBank::for_biped(&Biped11Params::servo_robot())?;
//! let mut report = bank.new_report();
//! let mut pulses = [0.0; 11];
//! let mut angles = [0.0; 11];
//! angles[3] = 3.0; // the left knee, beyond its 140° range
//! assert_eq!(bank.to_pulses(&angles, &mut pulses, &mut report)?, 1);
//! let (joint, clamp) = report.clamped().next().unwrap();
//! assert_eq!((bank.names()[joint].as_str(), clamp.range.unwrap().limit.as_str()), ("left_knee", "angle_max"));
//!
//! // One servo of the preset, commanded to 0.5 rad at 200 Hz for 0.5 s, unloaded.
//! let mut servo = HobbyServo::new(ServoParams::servo_robot())?;
//! servo.set_command(0.5)?;
//! for _ in 0..100 {
//!     servo.step(0.005, 0.0)?;
//! }
//! assert!((servo.angle() - 0.5).abs() < 0.01);
//! # Ok::<(), bipedyn_control::Error>(())
//! ```

pub mod calibration;
pub mod identify;
pub mod model;

pub use calibration::{
    Clamp, ClampLimit, ClampReport, Direction, JointClamp, ServoBank, ServoCalibration,
};
pub use identify::{fit_servo, FitOptions, ServoFit, ServoLog, ServoParam};
pub use model::{HobbyServo, ServoParams, ServoState};

use crate::error::{Error, Result};
use bipedyn_core::math::Real;

/// A check of [`bipedyn_core::check`] as this crate's error: a parameter out of its domain is the crate's own
/// [`Error::InvalidParameter`] (same name, value and reason); anything else stays a core error.
pub(crate) fn checked(r: bipedyn_core::Result<()>) -> Result<()> {
    r.map_err(|e| match e {
        bipedyn_core::Error::InvalidParameter {
            name,
            value,
            reason,
        } => Error::InvalidParameter {
            name,
            value,
            reason,
        },
        other => Error::Core(other),
    })
}

/// [`bipedyn_core::check::positive`] as this crate's error.
pub(crate) fn positive(name: &str, value: Real) -> Result<()> {
    checked(bipedyn_core::check::positive(name, value))
}

/// [`bipedyn_core::check::non_negative`] as this crate's error.
pub(crate) fn non_negative(name: &str, value: Real) -> Result<()> {
    checked(bipedyn_core::check::non_negative(name, value))
}

/// [`bipedyn_core::check::finite`] as this crate's error.
pub(crate) fn finite(name: &str, value: Real) -> Result<()> {
    checked(bipedyn_core::check::finite(name, value))
}

/// [`Error::InvalidParameter`] for a relation between parameters (`reason` states it).
pub(crate) fn invalid(name: &str, value: Real, reason: &'static str) -> Error {
    Error::InvalidParameter {
        name: alloc::string::String::from(name),
        value,
        reason,
    }
}
