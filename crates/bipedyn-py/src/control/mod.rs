//! Bindings of bipedyn-control. Each topic registers its own classes:
//!
//! * [`servo`]: servo calibration (`ServoCalibration`, `ServoBank`, `Clamp`), the hobby-servo model
//!   (`ServoParams`, `HobbyServo`) and its identification (`fit_servo` → `ServoFit`).

pub mod servo;

use pyo3::prelude::*;

/// Adds the servo classes and functions to the module.
pub fn register_servo(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<servo::PyServoCalibration>()?;
    m.add_class::<servo::PyClamp>()?;
    m.add_class::<servo::PyServoBank>()?;
    m.add_class::<servo::PyServoParams>()?;
    m.add_class::<servo::PyHobbyServo>()?;
    m.add_class::<servo::PyServoFit>()?;
    m.add_function(wrap_pyfunction!(servo::fit_servo, m)?)?;
    Ok(())
}
