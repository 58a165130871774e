//! The parameters of the built-in 11-DOF biped: `Segment`, `JointLimits`, `Biped11Limits`, `Biped11Params`.
//!
//! All four are immutable Python objects; `replace(**changes)` returns a validated copy (like
//! `dataclasses.replace`). Construction validates through the core (`Biped11Params::validate`), so a bad
//! value raises `InvalidParameter` naming the field.

use bipedyn_core::model::biped11::{Biped11Limits, Biped11Params, Segment};
use bipedyn_core::{JointDrive, JointLimits, Real};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::vec3;
use crate::errors::{guard, IntoPy};
use crate::model::PyModel;

fn fmt_f(x: Real) -> String {
    // Python's repr of a float, so that a repr can be pasted back.
    if x.is_infinite() {
        if x > 0.0 {
            String::from("inf")
        } else {
            String::from("-inf")
        }
    } else if x.is_nan() {
        String::from("nan")
    } else {
        format!("{x:?}")
    }
}

/// A Python string literal for `s` (single quotes, as Python's repr).
pub(crate) fn py_str(s: &str) -> String {
    let mut out = String::from("'");
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\'' => out.push_str("\\'"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out.push('\'');
    out
}

fn fmt3(v: &[Real; 3]) -> String {
    format!("({}, {}, {})", fmt_f(v[0]), fmt_f(v[1]), fmt_f(v[2]))
}

/// Mass properties of one biped11 segment at the zero pose, in torso axes (x forward, y left, z up).
///
/// Parameters
/// ----------
/// mass : float
///     Mass in kg (≥ 0).
/// com : array_like, shape (3,)
///     Centre of mass relative to the segment's proximal joint, torso axes at q = 0, for the **left** leg
///     (the right leg is mirrored), in m.
/// inertia : array_like, shape (3,)
///     Principal moments of inertia about the centre of mass along the torso axes x, y, z, in kg·m².
#[pyclass(frozen, eq, name = "Segment", module = "bipedyn._native")]
#[derive(Clone, PartialEq)]
pub struct PySegment(pub Segment);

#[pymethods]
impl PySegment {
    #[new]
    #[pyo3(signature = (mass=0.0, com=None, inertia=None))]
    fn new(
        mass: Real,
        com: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            let com = com.map(|c| vec3(c, "Segment.com")).transpose()?;
            let inertia = inertia.map(|c| vec3(c, "Segment.inertia")).transpose()?;
            let s = Segment {
                mass,
                com: com.unwrap_or([0.0; 3]),
                inertia: inertia.unwrap_or([0.0; 3]),
            };
            s.validate("Segment").py()?;
            Ok(Self(s))
        })
    }

    /// Mass (kg).
    #[getter]
    fn mass(&self) -> Real {
        self.0.mass
    }
    /// Centre of mass relative to the proximal joint, torso axes (m), shape (3,).
    #[getter]
    fn com(&self) -> (Real, Real, Real) {
        (self.0.com[0], self.0.com[1], self.0.com[2])
    }
    /// Principal moments about the centre of mass along x, y, z (kg·m²), shape (3,).
    #[getter]
    fn inertia(&self) -> (Real, Real, Real) {
        (self.0.inertia[0], self.0.inertia[1], self.0.inertia[2])
    }

    fn __repr__(&self) -> String {
        format!(
            "Segment(mass={}, com={}, inertia={})",
            fmt_f(self.0.mass),
            fmt3(&self.0.com),
            fmt3(&self.0.inertia)
        )
    }
}

/// Position, speed and effort limits of a 1-DOF joint; infinite values mean "no limit".
///
/// Parameters
/// ----------
/// lower, upper : float
///     Position range (rad or m), ``lower ≤ upper``.
/// velocity : float
///     Largest speed magnitude (rad/s or m/s), ≥ 0.
/// effort : float
///     Largest torque (N·m) or force (N) magnitude, ≥ 0.
#[pyclass(frozen, eq, name = "JointLimits", module = "bipedyn._native")]
#[derive(Clone, PartialEq)]
pub struct PyJointLimits(pub JointLimits);

#[pymethods]
impl PyJointLimits {
    #[new]
    #[pyo3(signature = (lower=f64::NEG_INFINITY, upper=f64::INFINITY, velocity=f64::INFINITY, effort=f64::INFINITY))]
    fn new(lower: Real, upper: Real, velocity: Real, effort: Real) -> PyResult<Self> {
        guard(|| {
            let l = JointLimits {
                lower,
                upper,
                velocity,
                effort,
            };
            l.validate("JointLimits").py()?;
            Ok(Self(l))
        })
    }
    /// Lowest position (rad or m).
    #[getter]
    fn lower(&self) -> Real {
        self.0.lower
    }
    /// Highest position (rad or m).
    #[getter]
    fn upper(&self) -> Real {
        self.0.upper
    }
    /// Largest speed (rad/s or m/s).
    #[getter]
    fn velocity(&self) -> Real {
        self.0.velocity
    }
    /// Largest effort (N·m or N).
    #[getter]
    fn effort(&self) -> Real {
        self.0.effort
    }
    fn __repr__(&self) -> String {
        format!(
            "JointLimits(lower={}, upper={}, velocity={}, effort={})",
            fmt_f(self.0.lower),
            fmt_f(self.0.upper),
            fmt_f(self.0.velocity),
            fmt_f(self.0.effort)
        )
    }
}

/// The drive of a 1-DOF joint, joint side: armature (reflected rotor inertia G²·Jm), viscous and Coulomb
/// friction, gear ratio and motor-side limits (``bipedyn_core::JointDrive``).
///
/// Parameters
/// ----------
/// armature : float
///     Reflected rotor inertia G²·Jm (kg·m², or kg for a prismatic joint), ≥ 0; on the diagonal of M.
/// damping : float
///     Viscous friction B (N·m·s/rad or N·s/m), ≥ 0.
/// friction : float
///     Coulomb friction Tc (N·m or N), ≥ 0.
/// gear_ratio : float
///     Gear ratio G (motor turns per joint turn), > 0; it does not enter the dynamics.
/// motor_velocity_limit, motor_effort_limit : float
///     Top motor speed (rad/s at the motor) and torque (N·m at the motor), > 0; infinity for none.
#[pyclass(frozen, eq, name = "JointDrive", module = "bipedyn._native")]
#[derive(Clone, PartialEq)]
pub struct PyJointDrive(pub JointDrive);

#[pymethods]
impl PyJointDrive {
    #[new]
    #[pyo3(signature = (armature=0.0, damping=0.0, friction=0.0, gear_ratio=1.0, motor_velocity_limit=f64::INFINITY, motor_effort_limit=f64::INFINITY))]
    fn new(
        armature: Real,
        damping: Real,
        friction: Real,
        gear_ratio: Real,
        motor_velocity_limit: Real,
        motor_effort_limit: Real,
    ) -> PyResult<Self> {
        guard(|| {
            let d = JointDrive {
                armature,
                damping,
                friction,
                gear_ratio,
                motor_velocity_limit,
                motor_effort_limit,
            };
            d.validate("JointDrive").py()?;
            Ok(Self(d))
        })
    }
    /// Reflected rotor inertia G²·Jm (kg·m² or kg).
    #[getter]
    fn armature(&self) -> Real {
        self.0.armature
    }
    /// Viscous friction B (N·m·s/rad or N·s/m).
    #[getter]
    fn damping(&self) -> Real {
        self.0.damping
    }
    /// Coulomb friction Tc (N·m or N).
    #[getter]
    fn friction(&self) -> Real {
        self.0.friction
    }
    /// Gear ratio G.
    #[getter]
    fn gear_ratio(&self) -> Real {
        self.0.gear_ratio
    }
    /// Top motor speed (rad/s at the motor).
    #[getter]
    fn motor_velocity_limit(&self) -> Real {
        self.0.motor_velocity_limit
    }
    /// Top motor torque (N·m at the motor).
    #[getter]
    fn motor_effort_limit(&self) -> Real {
        self.0.motor_effort_limit
    }
    fn __repr__(&self) -> String {
        let d = &self.0;
        format!(
            "JointDrive(armature={}, damping={}, friction={}, gear_ratio={}, motor_velocity_limit={}, \
             motor_effort_limit={})",
            fmt_f(d.armature),
            fmt_f(d.damping),
            fmt_f(d.friction),
            fmt_f(d.gear_ratio),
            fmt_f(d.motor_velocity_limit),
            fmt_f(d.motor_effort_limit)
        )
    }
}

const LIMIT_FIELDS: [&str; 6] = [
    "waist",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
];

fn limits_field(l: &mut Biped11Limits, k: usize) -> &mut JointLimits {
    match k {
        0 => &mut l.waist,
        1 => &mut l.hip_roll,
        2 => &mut l.hip_pitch,
        3 => &mut l.knee,
        4 => &mut l.ankle_pitch,
        _ => &mut l.ankle_roll,
    }
}

/// Joint limits of biped11 per joint group (both legs share them).
///
/// ``Biped11Limits.paper(velocity, effort)`` gives the paper's ranges (section II) with the given speed and
/// effort limits per group ``[waist, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll]``. The constructor
/// takes a `JointLimits` per group (keywords ``waist``, ``hip_roll``, ``hip_pitch``, ``knee``,
/// ``ankle_pitch``, ``ankle_roll``); groups not given keep the paper's ranges with no speed or effort limit.
#[pyclass(frozen, eq, name = "Biped11Limits", module = "bipedyn._native")]
#[derive(Clone, PartialEq)]
pub struct PyBiped11Limits(pub Biped11Limits);

impl PyBiped11Limits {
    fn apply(mut l: Biped11Limits, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Biped11Limits> {
        if let Some(kw) = kwargs {
            for (k, v) in kw.iter() {
                let key: String = k.extract()?;
                let Some(idx) = LIMIT_FIELDS.iter().position(|f| *f == key) else {
                    return Err(crate::errors::type_error(format!(
                        "Biped11Limits: unknown field {}; fields are {}",
                        py_str(&key),
                        LIMIT_FIELDS.join(", ")
                    )));
                };
                let jl: PyRef<'_, PyJointLimits> = v.extract().map_err(|_| {
                    crate::errors::type_error(format!("Biped11Limits.{key} must be a JointLimits"))
                })?;
                *limits_field(&mut l, idx) = jl.0;
            }
        }
        Ok(l)
    }
}

#[pymethods]
impl PyBiped11Limits {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| {
            let base = Biped11Limits::paper([f64::INFINITY; 6], [f64::INFINITY; 6]);
            Ok(Self(Self::apply(base, kwargs)?))
        })
    }
    /// The paper's ranges with speed limits ``velocity`` (rad/s) and effort limits ``effort`` (N·m), each of
    /// shape (6,) in the order waist, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll.
    #[staticmethod]
    fn paper(velocity: &Bound<'_, PyAny>, effort: &Bound<'_, PyAny>) -> PyResult<Self> {
        guard(|| {
            let v = crate::convert::vec_n(velocity, "velocity", 6)?;
            let e = crate::convert::vec_n(effort, "effort", 6)?;
            let mut va = [0.0; 6];
            let mut ea = [0.0; 6];
            va.copy_from_slice(&v);
            ea.copy_from_slice(&e);
            let l = Biped11Limits::paper(va, ea);
            l.validate("Biped11Limits").py()?;
            Ok(Self(l))
        })
    }
    /// A validated copy with some groups replaced (keywords as in the constructor).
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| Ok(Self(Self::apply(self.0, changes)?)))
    }
    /// Torso (waist) joint θ1.
    #[getter]
    fn waist(&self) -> PyJointLimits {
        PyJointLimits(self.0.waist)
    }
    /// Hip roll θ2 / θ7.
    #[getter]
    fn hip_roll(&self) -> PyJointLimits {
        PyJointLimits(self.0.hip_roll)
    }
    /// Hip pitch θ3 / θ8.
    #[getter]
    fn hip_pitch(&self) -> PyJointLimits {
        PyJointLimits(self.0.hip_pitch)
    }
    /// Knee θ4 / θ9.
    #[getter]
    fn knee(&self) -> PyJointLimits {
        PyJointLimits(self.0.knee)
    }
    /// Ankle pitch θ5 / θ10.
    #[getter]
    fn ankle_pitch(&self) -> PyJointLimits {
        PyJointLimits(self.0.ankle_pitch)
    }
    /// Ankle roll θ6 / θ11.
    #[getter]
    fn ankle_roll(&self) -> PyJointLimits {
        PyJointLimits(self.0.ankle_roll)
    }
    fn __repr__(&self) -> String {
        let mut l = self.0;
        let parts: Vec<String> = (0..6)
            .map(|k| {
                format!(
                    "{}={}",
                    LIMIT_FIELDS[k],
                    PyJointLimits(*limits_field(&mut l, k)).__repr__()
                )
            })
            .collect();
        format!("Biped11Limits({})", parts.join(", "))
    }
}

const FLOAT_FIELDS: [&str; 10] = [
    "l2",
    "l4",
    "l5",
    "l7",
    "l9",
    "l10",
    "ankle_height",
    "foot_length",
    "foot_width",
    "heel_to_ankle",
];

const SEGMENT_FIELDS: [&str; 7] = [
    "torso",
    "pelvis",
    "hip_link",
    "thigh",
    "shank",
    "ankle_link",
    "foot",
];

fn float_field(p: &mut Biped11Params, k: usize) -> &mut Real {
    match k {
        0 => &mut p.l2,
        1 => &mut p.l4,
        2 => &mut p.l5,
        3 => &mut p.l7,
        4 => &mut p.l9,
        5 => &mut p.l10,
        6 => &mut p.ankle_height,
        7 => &mut p.foot_length,
        8 => &mut p.foot_width,
        _ => &mut p.heel_to_ankle,
    }
}

fn segment_field(p: &mut Biped11Params, k: usize) -> &mut Segment {
    match k {
        0 => &mut p.torso,
        1 => &mut p.pelvis,
        2 => &mut p.hip_link,
        3 => &mut p.thigh,
        4 => &mut p.shank,
        5 => &mut p.ankle_link,
        _ => &mut p.foot,
    }
}

/// Every parameter of the paper's 11-DOF biped (section II, Tables 1–2). Lengths in m, masses in kg.
///
/// The constructor starts from ``Biped11Params.human(1.75, 70.0)`` and replaces the fields given as keywords:
/// ``name`` (str); the lengths ``l2`` (left hip offset, Table 1 a₁), ``l4``, ``l5`` (left thigh, shank),
/// ``l7``, ``l9``, ``l10`` (the right leg's: each follows its left counterpart unless given too, so the legs
/// stay symmetric unless asked), ``ankle_height``, ``foot_length``, ``foot_width``,
/// ``heel_to_ankle`` (float); the segments ``torso``, ``pelvis``, ``hip_link``, ``thigh``, ``shank``,
/// ``ankle_link``, ``foot`` (`Segment`); ``limits`` (`Biped11Limits`); ``drive`` (`JointDrive`, every
/// joint's). The result is validated: a bad value
/// raises `InvalidParameter` naming the field, an unknown keyword raises `TypeError`. A set that differs
/// from the one it started from gets its own name, ``<preset name>-custom``, unless ``name`` is given.
#[pyclass(frozen, eq, name = "Biped11Params", module = "bipedyn._native")]
#[derive(Clone, PartialEq)]
pub struct PyBiped11Params(pub Biped11Params);

impl PyBiped11Params {
    fn apply(mut p: Biped11Params, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let base = p.clone();
        let mut explicit: Vec<String> = Vec::new();
        if let Some(kw) = kwargs {
            for (k, v) in kw.iter() {
                let key: String = k.extract()?;
                explicit.push(key.clone());
                if key == "name" {
                    p.name = v.extract().map_err(|_| {
                        crate::errors::type_error("Biped11Params.name must be a str")
                    })?;
                } else if key == "limits" {
                    let l: PyRef<'_, PyBiped11Limits> = v.extract().map_err(|_| {
                        crate::errors::type_error("Biped11Params.limits must be a Biped11Limits")
                    })?;
                    p.limits = l.0;
                } else if key == "drive" {
                    let d: PyRef<'_, PyJointDrive> = v.extract().map_err(|_| {
                        crate::errors::type_error("Biped11Params.drive must be a JointDrive")
                    })?;
                    p.drive = d.0;
                } else if let Some(i) = FLOAT_FIELDS.iter().position(|f| *f == key) {
                    *float_field(&mut p, i) = v.extract().map_err(|_| {
                        crate::errors::type_error(format!("Biped11Params.{key} must be a float"))
                    })?;
                } else if let Some(i) = SEGMENT_FIELDS.iter().position(|f| *f == key) {
                    let s: PyRef<'_, PySegment> = v.extract().map_err(|_| {
                        crate::errors::type_error(format!("Biped11Params.{key} must be a Segment"))
                    })?;
                    *segment_field(&mut p, i) = s.0;
                } else {
                    return Err(crate::errors::type_error(format!(
                        "Biped11Params: unknown field {}; fields are name, {}, {}, limits, drive",
                        py_str(&key),
                        FLOAT_FIELDS.join(", "),
                        SEGMENT_FIELDS.join(", ")
                    )));
                }
            }
        }
        // Symmetric legs unless asked, a changed set's own name, validation: the core's rule.
        let explicit: Vec<&str> = explicit.iter().map(String::as_str).collect();
        let p = p.derived_from(&base, &explicit).py()?;
        Ok(Self(p))
    }
}

#[pymethods]
impl PyBiped11Params {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| Self::apply(Biped11Params::default(), kwargs))
    }

    /// A human of ``height`` (m) and ``mass`` (kg), scaled from published body-segment tables (Drillis &
    /// Contini 1966 lengths, de Leva 1996 masses and inertias, Winter 2009 head–arms–trunk). Raises
    /// `InvalidParameter` for a non-positive or non-finite height or mass.
    #[staticmethod]
    #[pyo3(signature = (height=1.75, mass=70.0))]
    fn human(height: Real, mass: Real) -> PyResult<Self> {
        guard(|| Ok(Self(Biped11Params::try_human(height, mass).py()?)))
    }

    /// A 0.33 m, 1.4 kg hobby-servo biped in the style of the paper's acrylic robot (1.5 N·m, 5.2 rad/s
    /// servos), with estimated servo drives (`drive`: gear 200, armature 0.008 kg·m², Coulomb friction
    /// 0.05 N·m, damping 0.004 N·m·s/rad; see ``bipedyn_core::model::biped11::SERVO_DRIVE``).
    #[staticmethod]
    fn servo_robot() -> PyResult<Self> {
        guard(|| Ok(Self(Biped11Params::servo_robot())))
    }

    /// A validated copy with some fields replaced (keywords as in the constructor).
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| Self::apply(self.0.clone(), changes))
    }

    /// Builds the `Model`.
    fn build(&self) -> PyResult<PyModel> {
        guard(|| PyModel::from_biped11(&self.0))
    }

    /// The parameters as JSON text (every field; readable back with `from_json`).
    fn to_json(&self) -> PyResult<String> {
        guard(|| {
            let text = serde_json::to_string_pretty(&self.0).map_err(crate::errors::serde_error)?;
            // JSON has no infinity (serde_json writes null, which does not read back): refuse rather than
            // write a file that `from_json` rejects.
            match serde_json::from_str::<Biped11Params>(&text) {
                Ok(back) if back == self.0 => Ok(text),
                _ => Err(crate::errors::serde_error(
                    "these parameters do not survive JSON (an infinite limit?); JSON has no infinity",
                )),
            }
        })
    }

    /// Parameters from JSON text written by `to_json` (validated). Raises `SerdeError` for malformed text.
    #[staticmethod]
    fn from_json(
        #[pyo3(from_py_with = crate::errors::arg)] text: pyo3::pybacked::PyBackedStr,
    ) -> PyResult<Self> {
        let text: &str = &text;
        guard(|| {
            let p: Biped11Params =
                serde_json::from_str(text).map_err(crate::errors::serde_error)?;
            Self::apply(p, None)
        })
    }

    /// Preset name (used as the model name).
    #[getter]
    fn name(&self) -> String {
        self.0.name.clone()
    }
    /// Lateral offset of the left hip from the torso origin (Table 1, a₁), m.
    #[getter]
    fn l2(&self) -> Real {
        self.0.l2
    }
    /// Left thigh length (Table 1, a₃), m.
    #[getter]
    fn l4(&self) -> Real {
        self.0.l4
    }
    /// Left shank length (Table 1, a₄), m.
    #[getter]
    fn l5(&self) -> Real {
        self.0.l5
    }
    /// Lateral offset of the right hip (Table 2, a₁, used as −l7), m.
    #[getter]
    fn l7(&self) -> Real {
        self.0.l7
    }
    /// Right thigh length (Table 2, a₈), m.
    #[getter]
    fn l9(&self) -> Real {
        self.0.l9
    }
    /// Right shank length (Table 2, a₉), m.
    #[getter]
    fn l10(&self) -> Real {
        self.0.l10
    }
    /// Height of the ankle joint above the sole, m.
    #[getter]
    fn ankle_height(&self) -> Real {
        self.0.ankle_height
    }
    /// Foot length, heel to toe, m.
    #[getter]
    fn foot_length(&self) -> Real {
        self.0.foot_length
    }
    /// Foot width, m.
    #[getter]
    fn foot_width(&self) -> Real {
        self.0.foot_width
    }
    /// Distance from the heel forward to the point below the ankle, m.
    #[getter]
    fn heel_to_ankle(&self) -> Real {
        self.0.heel_to_ankle
    }
    /// Torso (head, arms, trunk); CoM relative to the torso origin.
    #[getter]
    fn torso(&self) -> PySegment {
        PySegment(self.0.torso)
    }
    /// Link between the waist joint and the hips.
    #[getter]
    fn pelvis(&self) -> PySegment {
        PySegment(self.0.pelvis)
    }
    /// Link between hip roll and hip pitch.
    #[getter]
    fn hip_link(&self) -> PySegment {
        PySegment(self.0.hip_link)
    }
    /// Thigh; CoM relative to the hip.
    #[getter]
    fn thigh(&self) -> PySegment {
        PySegment(self.0.thigh)
    }
    /// Shank; CoM relative to the knee.
    #[getter]
    fn shank(&self) -> PySegment {
        PySegment(self.0.shank)
    }
    /// Link between ankle pitch and ankle roll.
    #[getter]
    fn ankle_link(&self) -> PySegment {
        PySegment(self.0.ankle_link)
    }
    /// Foot; CoM relative to the ankle.
    #[getter]
    fn foot(&self) -> PySegment {
        PySegment(self.0.foot)
    }
    /// Joint limits.
    #[getter]
    fn limits(&self) -> PyBiped11Limits {
        PyBiped11Limits(self.0.limits)
    }
    /// The drive of every joint (the servo preset's are estimates; none for the human).
    #[getter]
    fn drive(&self) -> PyJointDrive {
        PyJointDrive(self.0.drive)
    }

    fn __repr__(&self) -> String {
        let mut p = self.0.clone();
        let mut parts = vec![format!("name={}", py_str(&p.name))];
        for (k, f) in FLOAT_FIELDS.iter().enumerate() {
            parts.push(format!("{f}={}", fmt_f(*float_field(&mut p, k))));
        }
        for (k, f) in SEGMENT_FIELDS.iter().enumerate() {
            parts.push(format!(
                "{f}={}",
                PySegment(*segment_field(&mut p, k)).__repr__()
            ));
        }
        parts.push(format!("limits={}", PyBiped11Limits(p.limits).__repr__()));
        parts.push(format!("drive={}", PyJointDrive(p.drive).__repr__()));
        format!("Biped11Params({})", parts.join(", "))
    }
}
