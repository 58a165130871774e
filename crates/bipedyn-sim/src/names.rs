//! Names of the simulator's choices as they appear in output and input (CLI, JSON, Python): lower case,
//! words joined by `_`. Each enum spells its own names (`as_str`, and `from_name` or [`core::str::FromStr`]
//! for those read back); a name that is none of them is an [`UnknownChoice`] listing the choices (core's
//! type, shared with `bipedyn_core::names`).

pub use bipedyn_core::names::UnknownChoice;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::{Attractor, BifurcationKind};
    use crate::hybrid::EventAction;
    use crate::ode::Method;
    use crate::stride::{FallKind, JacobianMethod, Stability, WalkEnd};

    #[test]
    fn methods_round_trip_through_their_names() {
        for m in [Method::Dop853, Method::Dopri5, Method::Rk4 { h: 0.01 }] {
            assert_eq!(Method::from_name(m.as_str(), Some(0.01)), Ok(m));
        }
        assert!(Method::NAMES
            .iter()
            .all(|n| Method::from_name(n, Some(0.1)).is_ok()));
        // RK4 without its step: NaN, refused by `OdeOptions::validate` (the rule's one place).
        assert!(matches!(Method::from_name("rk4", None), Ok(Method::Rk4 { h }) if h.is_nan()));
        for m in [
            JacobianMethod::CentralDifference { h: 1e-5 },
            JacobianMethod::Variational,
            JacobianMethod::Auto,
        ] {
            assert_eq!(JacobianMethod::from_name(m.as_str(), 1e-5), Ok(m));
        }
    }

    #[test]
    fn an_unknown_name_lists_the_choices() {
        let e = Method::from_name("euler", None).unwrap_err();
        assert_eq!(e.what, "method");
        assert_eq!(e.got, "euler");
        assert_eq!(
            alloc::format!("{e}"),
            "invalid method \"euler\": must be one of 'dop853', 'dopri5', 'rk4'"
        );
        let e = JacobianMethod::from_name("forward", 1e-5).unwrap_err();
        assert_eq!(e.choices_text(), "'central', 'variational', 'auto'");
        let e: UnknownChoice = "sideways".parse::<FallKind>().unwrap_err();
        assert_eq!(e.what, "fall kind");
    }

    #[test]
    fn every_name_is_distinct_snake_case() {
        let names = [
            FallKind::StanceLegHorizontal.as_str(),
            FallKind::SwingFootBelowGround.as_str(),
            FallKind::NoHeelStrike.as_str(),
            FallKind::DoubleStanceStall.as_str(),
            FallKind::RolledBack.as_str(),
        ];
        for n in names {
            assert_eq!(n.parse::<FallKind>().map(|k| k.as_str()), Ok(n));
            assert!(n.chars().all(|c| c.is_ascii_lowercase() || c == '_'));
        }
        assert_eq!(FallKind::ALL.len(), names.len());
        assert_eq!(Stability::Marginal.as_str(), "marginal");
        assert_eq!(EventAction::Recorded.as_str(), "recorded");
        assert_eq!(BifurcationKind::NeimarkSacker.as_str(), "neimark_sacker");
        assert_eq!(
            Attractor::NotConverged { lyapunov: 0.0 }.as_str(),
            "not converged"
        );
        assert_eq!(Attractor::Periodic(2).as_str(), "periodic");
        assert_eq!(WalkEnd::TimeReached.as_str(), "time_reached");
    }
}
