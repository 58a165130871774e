//! Names of choices as they appear in output and input (CLI, JSON, Python): lower case, words joined by `_`.
//! Each enum spells its own names ([`Named::as_str`]) and reads them back ([`Named::from_name`]); a name that is
//! none of them is an [`UnknownChoice`] listing the choices. The bindings only convert: they hold no name
//! tables of their own.

use alloc::string::String;

/// A name that is none of the choices of `what`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid {what} {got:?}: must be one of {}", choices_text(.choices))]
pub struct UnknownChoice {
    /// What was being chosen (`"method"`, `"reference"`, `"support"`).
    pub what: &'static str,
    /// The name given.
    pub got: String,
    /// The names accepted.
    pub choices: &'static [&'static str],
}

impl UnknownChoice {
    /// The choices quoted and joined: `'a', 'b', 'c'`.
    pub fn choices_text(&self) -> String {
        choices_text(self.choices)
    }
}

fn choices_text(choices: &[&str]) -> String {
    let mut s = String::new();
    for (i, c) in choices.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        s.push('\'');
        s.push_str(c);
        s.push('\'');
    }
    s
}

/// An enum of unit variants with a name each.
pub trait Named: Copy + Sized + 'static {
    /// What the enum chooses, for error messages (`"reference"`).
    const WHAT: &'static str;
    /// Every variant, in the order of [`Named::NAMES`].
    const ALL: &'static [Self];
    /// The name of every variant.
    const NAMES: &'static [&'static str];
    /// The variant's name.
    fn as_str(self) -> &'static str;
    /// The variant called `name`, else an [`UnknownChoice`] listing [`Named::NAMES`].
    fn from_name(name: &str) -> Result<Self, UnknownChoice> {
        Self::ALL
            .iter()
            .copied()
            .find(|v| v.as_str() == name)
            .ok_or_else(|| UnknownChoice {
                what: Self::WHAT,
                got: String::from(name),
                choices: Self::NAMES,
            })
    }
}

/// `named!(Type, "what", Variant => "name", …)`: [`Named`] for an enum of unit variants, its `as_str` an
/// exhaustive `match` (a new variant does not compile until it has a name).
macro_rules! named {
    ($ty:ty, $what:literal, $($var:ident => $name:literal),+ $(,)?) => {
        impl $crate::names::Named for $ty {
            const WHAT: &'static str = $what;
            const ALL: &'static [Self] = &[$(<$ty>::$var),+];
            const NAMES: &'static [&'static str] = &[$($name),+];
            fn as_str(self) -> &'static str {
                match self {
                    $(<$ty>::$var => $name),+
                }
            }
        }
    };
}

named!(crate::algorithm::jacobian::ReferenceFrame, "reference", World => "world", Local => "local");
named!(crate::algorithm::contact::ContactKind, "contact kind", Point => "3d", Surface => "6d");
named!(crate::model::dh::DhConvention, "convention", Standard => "standard", Modified => "modified");
named!(crate::model::dh::DhJointType, "joint type", Revolute => "revolute", Prismatic => "prismatic");
named!(crate::model::FrameKind, "frame kind",
    Joint => "joint", Body => "body", Fixed => "fixed", Operational => "operational");
named!(crate::gait::plan::Support, "support", Double => "double", Left => "left", Right => "right");
named!(crate::algorithm::ik::LegSide, "side", Left => "left", Right => "right");
named!(crate::algorithm::ik::IkStatus, "status",
    Converged => "converged", Stalled => "stalled", MaxIterations => "max_iterations");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::ik::{IkStatus, LegSide};
    use crate::algorithm::jacobian::ReferenceFrame;
    use crate::gait::plan::Support;
    use crate::model::dh::{DhConvention, DhJointType};
    use crate::model::FrameKind;

    fn round_trip<T: Named + PartialEq + core::fmt::Debug>() {
        assert_eq!(T::ALL.len(), T::NAMES.len());
        for (v, n) in T::ALL.iter().zip(T::NAMES) {
            assert_eq!(v.as_str(), *n);
            assert_eq!(T::from_name(n), Ok(*v));
        }
        let e = T::from_name("nonsense").unwrap_err();
        assert_eq!(e.what, T::WHAT);
        assert_eq!(e.got, "nonsense");
        assert!(e.to_string().contains(&e.choices_text()), "{e}");
    }

    #[test]
    fn every_name_reads_back_and_a_wrong_one_lists_the_choices() {
        round_trip::<ReferenceFrame>();
        round_trip::<crate::algorithm::contact::ContactKind>();
        round_trip::<DhConvention>();
        round_trip::<DhJointType>();
        round_trip::<FrameKind>();
        round_trip::<Support>();
        round_trip::<LegSide>();
        round_trip::<IkStatus>();
        assert_eq!(
            Support::from_name("both").unwrap_err().to_string(),
            "invalid support \"both\": must be one of 'double', 'left', 'right'"
        );
    }
}
