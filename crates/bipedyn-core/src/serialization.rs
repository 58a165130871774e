//! serde support (feature `serde`): models and parameter sets to and from any serde format (JSON and TOML are
//! tested).
//!
//! * [`Model`] is written as the [`ModelBuilder`] that reproduces it ([`Model::to_builder`]): name, root link
//!   and inertia, gravity, the joint specs in order and the extra frames. Reading a model builds it, so every
//!   check of [`ModelBuilder::build`] runs again: a file with a negative mass fails with the builder's own
//!   message (`invalid inertia of body 'thigh': mass -1 must be finite and ≥ 0`), inside the format's error.
//!   The derived caches (supports, children, precomputed joint rotations) are never written.
//! * Parameter sets ([`Biped11Params`](crate::model::biped11::Biped11Params), [`DhRow`](crate::model::dh::DhRow),
//!   [`JointLimits`](crate::JointLimits), [`Inertia`](crate::Inertia), [`SE3`](crate::SE3)) derive serde
//!   directly. nalgebra vectors and matrices are flat arrays, matrices in **column-major** order (nalgebra's
//!   layout): a rotation `[r00, r10, r20, r01, …]`.
//! * **Infinite limits.** JSON has no infinity (serde_json would write `null` and then fail to read it back),
//!   so the fields of [`JointLimits`](crate::JointLimits) are written as numbers when finite and as the strings
//!   `"inf"` / `"-inf"` when infinite, in every format. On reading, a field may be a number (TOML's native
//!   `inf` included), one of the strings `"inf"`, `"+inf"`, `"-inf"`, `"infinity"`, `"-infinity"` (any case),
//!   or absent: an absent `lower` is −∞ and an absent `upper`, `velocity` or `effort` is +∞, so
//!   `limits = {}` means unlimited.
//! * Exactness: numbers are written in shortest round-trip form by serde_json and toml, so a model survives a
//!   round trip bit for bit — provided the reader parses floats exactly (serde_json needs its
//!   `float_roundtrip` feature for that; without it the last bit may differ).

use alloc::string::String;
use core::fmt;

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use crate::model::{Model, ModelBuilder};

impl Serialize for Model {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.to_builder().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Model {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let builder = ModelBuilder::deserialize(deserializer)?;
        builder.build().map_err(de::Error::custom)
    }
}

/// [`Real`](crate::math::Real) fields that may be infinite (joint limits): finite values as numbers, infinities as `"inf"` /
/// `"-inf"` (NaN as `"nan"`, which every model check rejects). Used through `#[serde(with = …)]`.
pub(crate) mod extended_f64 {
    use super::*;
    use crate::math::Real;

    pub(crate) fn serialize<S: Serializer>(x: &Real, serializer: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            #[cfg(not(feature = "f32"))]
            return serializer.serialize_f64(*x);
            #[cfg(feature = "f32")]
            return serializer.serialize_f32(*x);
        } else if x.is_nan() {
            serializer.serialize_str("nan")
        } else if *x > 0.0 {
            serializer.serialize_str("inf")
        } else {
            serializer.serialize_str("-inf")
        }
    }

    struct ExtendedF64;

    impl Visitor<'_> for ExtendedF64 {
        type Value = Real;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a number, or \"inf\" / \"-inf\"")
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Real, E> {
            Ok(v as Real)
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Real, E> {
            Ok(v as Real)
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Real, E> {
            Ok(v as Real)
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<Real, E> {
            let t = v.trim();
            let lower = |s: &str| -> String { s.chars().flat_map(char::to_lowercase).collect() };
            match lower(t).as_str() {
                "inf" | "+inf" | "infinity" | "+infinity" => Ok(Real::INFINITY),
                "-inf" | "-infinity" => Ok(Real::NEG_INFINITY),
                "nan" => Ok(Real::NAN),
                _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
            }
        }
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Real, D::Error> {
        deserializer.deserialize_any(ExtendedF64)
    }
}
