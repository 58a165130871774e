//! Keyword arguments ⇄ parameter structs through serde, one mechanism for every parameter class: a struct
//! whose fields are numbers (`f64`, integers, `bool`) serialises to its named [`Field`]s, keyword arguments
//! merge into them by name, and the struct deserialises back. The field names (and serde renames such as
//! `BipedParams::M`) live in the Rust struct only; `params`, `__repr__`, `replace` and pickling follow.
//!
//! Unlike a round trip through JSON, NaN and infinities stay numbers here, so the owning crate's validation
//! reports them (with its own message), not the transport.

use serde::de::value::{Error as DeError, MapDeserializer};
use serde::de::{DeserializeOwned, IntoDeserializer, Visitor};
use serde::ser::{self, Impossible, Serialize};
use serde::Deserializer;

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyTuple};

use crate::errors::{arg, err, type_error, Kind};

/// One field's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A float.
    F(f64),
    /// An unsigned integer.
    U(u64),
    /// A signed integer.
    I(i64),
    /// A flag.
    B(bool),
}

/// A named field of a parameter struct.
pub type Field = (&'static str, Value);

fn ser_err(msg: &str) -> DeError {
    <DeError as ser::Error>::custom(msg)
}

/// The fields of `v`, in declaration order (serde names).
pub fn fields<T: Serialize>(v: &T) -> Result<Vec<Field>, DeError> {
    v.serialize(StructSer)
}

/// `T` from its fields (serde's derive checks names, types and integer ranges).
pub fn from_fields<T: DeserializeOwned>(f: &[Field]) -> Result<T, DeError> {
    T::deserialize(MapDeserializer::new(f.iter().map(|(k, v)| (*k, *v))))
}

impl<'de> IntoDeserializer<'de, DeError> for Value {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

impl<'de> Deserializer<'de> for Value {
    type Error = DeError;
    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        match self {
            Value::F(x) => v.visit_f64(x),
            Value::U(x) => v.visit_u64(x),
            Value::I(x) => v.visit_i64(x),
            Value::B(x) => v.visit_bool(x),
        }
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
        unit_struct newtype_struct seq tuple tuple_struct map struct enum identifier ignored_any
    }
}

/// Serialises a struct of numbers into its fields.
struct StructSer;
/// Serialises one number.
struct NumSer;
/// Collects the fields of a struct.
struct FieldsCollector(Vec<Field>);

macro_rules! refuse {
    ($($f:ident: $t:ty),* $(,)?) => {
        $(fn $f(self, _v: $t) -> Result<Self::Ok, DeError> {
            Err(ser_err("a parameter field must be a number"))
        })*
    };
}

macro_rules! refuse_compound {
    () => {
        type SerializeSeq = Impossible<Self::Ok, DeError>;
        type SerializeTuple = Impossible<Self::Ok, DeError>;
        type SerializeTupleStruct = Impossible<Self::Ok, DeError>;
        type SerializeTupleVariant = Impossible<Self::Ok, DeError>;
        type SerializeMap = Impossible<Self::Ok, DeError>;
        type SerializeStructVariant = Impossible<Self::Ok, DeError>;
        fn serialize_char(self, _v: char) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_str(self, _v: &str) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_bytes(self, _v: &[u8]) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_none(self) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_some<T: ?Sized + Serialize>(self, _v: &T) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_unit(self) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_unit_struct(self, _n: &'static str) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_unit_variant(
            self,
            _n: &'static str,
            _i: u32,
            _v: &'static str,
        ) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_newtype_struct<T: ?Sized + Serialize>(
            self,
            _n: &'static str,
            _v: &T,
        ) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_newtype_variant<T: ?Sized + Serialize>(
            self,
            _n: &'static str,
            _i: u32,
            _var: &'static str,
            _v: &T,
        ) -> Result<Self::Ok, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_seq(self, _len: Option<usize>) -> Result<Self::SerializeSeq, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_tuple(self, _len: usize) -> Result<Self::SerializeTuple, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_tuple_struct(
            self,
            _n: &'static str,
            _len: usize,
        ) -> Result<Self::SerializeTupleStruct, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_tuple_variant(
            self,
            _n: &'static str,
            _i: u32,
            _v: &'static str,
            _len: usize,
        ) -> Result<Self::SerializeTupleVariant, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, DeError> {
            Err(ser_err("unsupported field type"))
        }
        fn serialize_struct_variant(
            self,
            _n: &'static str,
            _i: u32,
            _v: &'static str,
            _len: usize,
        ) -> Result<Self::SerializeStructVariant, DeError> {
            Err(ser_err("unsupported field type"))
        }
    };
}

impl ser::Serializer for NumSer {
    type Ok = Value;
    type Error = DeError;
    type SerializeStruct = Impossible<Value, DeError>;
    fn serialize_bool(self, v: bool) -> Result<Value, DeError> {
        Ok(Value::B(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Value, DeError> {
        Ok(Value::I(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Value, DeError> {
        Ok(Value::I(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Value, DeError> {
        Ok(Value::I(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Value, DeError> {
        Ok(Value::I(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Value, DeError> {
        Ok(Value::U(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Value, DeError> {
        Ok(Value::U(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Value, DeError> {
        Ok(Value::U(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Value, DeError> {
        Ok(Value::U(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Value, DeError> {
        Ok(Value::F(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Value, DeError> {
        Ok(Value::F(v))
    }
    fn serialize_struct(
        self,
        _n: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStruct, DeError> {
        Err(ser_err("a parameter field must be a number"))
    }
    refuse_compound!();
}

impl ser::Serializer for StructSer {
    type Ok = Vec<Field>;
    type Error = DeError;
    type SerializeStruct = FieldsCollector;
    refuse!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
        serialize_f32: f32, serialize_f64: f64);
    fn serialize_struct(self, _n: &'static str, len: usize) -> Result<FieldsCollector, DeError> {
        Ok(FieldsCollector(Vec::with_capacity(len)))
    }
    refuse_compound!();
}

impl ser::SerializeStruct for FieldsCollector {
    type Ok = Vec<Field>;
    type Error = DeError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), DeError> {
        self.0.push((key, value.serialize(NumSer)?));
        Ok(())
    }
    fn end(self) -> Result<Vec<Field>, DeError> {
        Ok(self.0)
    }
}

// ---------------------------------------------------------------------------------------------------------
// Python side.

fn serde_error(e: DeError) -> PyErr {
    err(Kind::Serde, e.to_string())
}

/// `defaults` with the keyword arguments of `class`'s constructor merged in, by field name. An unknown name
/// is an `ArgumentTypeError` (a `TypeError`, as Python's own "unexpected keyword argument"); each value is
/// extracted as its field's type by [`arg`] (a string for a float is an `ArgumentTypeError`, −3 for an
/// unsigned count an `ArgumentOverflow`). The ranges are the owning crate's to check, afterwards.
pub fn merge<T: Serialize + DeserializeOwned>(
    class: &str,
    defaults: &T,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<T> {
    let mut f = fields(defaults).map_err(serde_error)?;
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let key: String = k.extract()?;
            let Some(slot) = f.iter_mut().find(|(name, _)| *name == key) else {
                return Err(type_error(format!(
                    "{class}() got an unexpected keyword argument '{key}'"
                )));
            };
            slot.1 = match slot.1 {
                Value::F(_) => Value::F(arg::<f64>(&v)?),
                Value::U(_) => Value::U(arg::<u64>(&v)?),
                Value::I(_) => Value::I(arg::<i64>(&v)?),
                Value::B(_) => Value::B(arg::<bool>(&v)?),
            };
            // An integer wider than the field (spokes = 2**40 for a u32) is the argument's overflow.
            if let Err(e) = from_fields::<T>(&f) {
                return Err(err(Kind::ArgumentOverflow, format!("{class}.{key}: {e}")));
            }
        }
    }
    from_fields(&f).map_err(serde_error)
}

/// The fields of `v` as a dict (keyword arguments of its constructor).
pub fn to_dict<'py, T: Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in fields(v).map_err(serde_error)? {
        match v {
            Value::F(x) => d.set_item(k, PyFloat::new(py, x))?,
            Value::U(x) => d.set_item(k, x)?,
            Value::I(x) => d.set_item(k, x)?,
            Value::B(x) => d.set_item(k, PyBool::new(py, x))?,
        }
    }
    Ok(d)
}

/// `name=value` of every field, as Python would read them back (floats by their shortest round-trip form).
pub fn repr_args<T: Serialize>(v: &T) -> PyResult<Vec<String>> {
    Ok(fields(v)
        .map_err(serde_error)?
        .into_iter()
        .map(|(k, v)| match v {
            Value::F(x) => format!("{k}={x:?}"),
            Value::U(x) => format!("{k}={x}"),
            Value::I(x) => format!("{k}={x}"),
            Value::B(x) => format!("{k}={}", if x { "True" } else { "False" }),
        })
        .collect())
}

/// `__reduce__` of an object rebuilt by its class from keyword arguments: `(functools.partial(cls,
/// **kwargs), ())` (the constructors take keyword arguments only).
pub fn reduce<'py>(
    obj: &Bound<'py, PyAny>,
    kwargs: &Bound<'py, PyDict>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
    let py = obj.py();
    let partial = py
        .import("functools")?
        .getattr("partial")?
        .call((obj.get_type(),), Some(kwargs))?;
    Ok((partial, PyTuple::empty(py)))
}

/// The keyword-only arguments of a method, taken one by one with their defaults (each extracted by [`arg`],
/// so a wrong type is the same `ArgumentTypeError` as for a declared parameter); [`Kwargs::finish`] refuses
/// a name not taken, as Python does. The method's `text_signature` shows them.
pub struct Kwargs<'a, 'py> {
    method: &'static str,
    dict: Option<&'a Bound<'py, PyDict>>,
    taken: Vec<&'static str>,
}

impl<'a, 'py> Kwargs<'a, 'py> {
    /// The keyword arguments `dict` of `method`.
    pub fn new(method: &'static str, dict: Option<&'a Bound<'py, PyDict>>) -> Self {
        Self {
            method,
            dict,
            taken: Vec::new(),
        }
    }

    /// The argument `name`, or `default`.
    pub fn get<T: pyo3::conversion::FromPyObjectOwned<'py>>(
        &mut self,
        name: &'static str,
        default: T,
    ) -> PyResult<T> {
        self.taken.push(name);
        match self.dict {
            Some(d) => match d.get_item(name)? {
                Some(v) => arg::<T>(&v),
                None => Ok(default),
            },
            None => Ok(default),
        }
    }

    /// Refuses the arguments not taken.
    pub fn finish(self) -> PyResult<()> {
        if let Some(d) = self.dict {
            for k in d.keys() {
                let key: String = k.extract()?;
                if !self.taken.contains(&key.as_str()) {
                    return Err(type_error(format!(
                        "{}() got an unexpected keyword argument '{key}'",
                        self.method
                    )));
                }
            }
        }
        Ok(())
    }
}
