"""The exception hierarchy: each error type raised for its bad input, with its attributes; no panic ever
reaches Python."""

from __future__ import annotations

import numpy as np
import pytest

import bipedyn as bd
from bipedyn import _native


@pytest.mark.parametrize(
    ("cls", "builtin"),
    [
        (bd.InvalidParameter, ValueError),
        (bd.SizeMismatch, ValueError),
        (bd.NonFinite, ValueError),
        (bd.JointLimit, ValueError),
        (bd.NotConverged, RuntimeError),
        (bd.Unreachable, ValueError),
        (bd.UnknownName, LookupError),
        (bd.IndexOutOfRange, IndexError),
        (bd.InvalidModel, ValueError),
        (bd.InvalidInertia, bd.InvalidModel),
        (bd.UrdfError, ValueError),
        (bd.Singular, ArithmeticError),
        (bd.SerdeError, ValueError),
        (bd.Unstable, RuntimeError),
        (bd.Fell, bd.BipedynError),
        (bd.IntegrationError, RuntimeError),
    ],
)
def test_hierarchy(cls: type, builtin: type) -> None:
    assert issubclass(cls, bd.BipedynError)
    assert issubclass(cls, builtin)
    assert issubclass(bd.BipedynError, Exception)


def test_size_mismatch_wrong_length(biped: bd.Model) -> None:
    with pytest.raises(bd.SizeMismatch, match="expected length 11, got 3") as e:
        biped.fk(np.zeros(3))
    assert (e.value.what, e.value.expected, e.value.got) == ("q", 11, 3)


def test_size_mismatch_wrong_ndim(biped: bd.Model) -> None:
    with pytest.raises(bd.SizeMismatch, match=r"shape \(11, 1\)"):
        biped.fk(np.zeros((11, 1)))


def test_size_mismatch_point(biped: bd.Model) -> None:
    with pytest.raises(bd.SizeMismatch, match="point"):
        biped.point_jacobian(np.zeros(11), 3, [0.0, 1.0], reference="world")


def test_non_finite(biped: bd.Model) -> None:
    q = np.zeros(11)
    q[4] = np.nan
    with pytest.raises(bd.NonFinite) as e:
        biped.com(q)
    assert e.value.index == 4 and e.value.what == "q"


def test_invalid_parameter_names_the_field() -> None:
    with pytest.raises(bd.InvalidParameter, match="l4") as e:
        bd.Biped11Params(l4=-1.0)
    assert e.value.name == "Biped11Params.l4" and e.value.value == -1.0
    with pytest.raises(ValueError):  # also a ValueError, as Python code expects
        bd.Biped11Params.human(height=0.0)
    with pytest.raises(bd.InvalidParameter, match="Segment.mass"):
        bd.Segment(mass=-2.0)
    with pytest.raises(bd.InvalidParameter, match="JointLimits.lower"):
        bd.JointLimits(lower=1.0, upper=0.0)


def test_invalid_choice(biped: bd.Model) -> None:
    with pytest.raises(bd.InvalidParameter, match="reference"):
        biped.frame_jacobian(np.zeros(11), "left_sole", reference="body")
    with pytest.raises(bd.InvalidParameter, match="convention"):
        bd.Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="craig")


@pytest.mark.parametrize(
    ("call", "arg", "choices"),
    [
        (lambda m: m.frame_jacobian(np.zeros(11), "left_sole", reference="body"), "reference", "'world', 'local'"),
        (lambda m: bd.Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="craig"), "convention",
         "'standard', 'modified'"),
        (
            lambda m: m.torque_profile(np.linspace(0, 1, 5), np.zeros((5, 11)), support="both"),
            "support",
            "'double', 'left', 'right'",
        ),
        (lambda m: bd.LegIk(m, side="middle"), "side", "'left', 'right'"),
    ],
)
def test_a_wrong_choice_lists_the_choices_of_the_rust_enum(
    biped: bd.Model, call: object, arg: str, choices: str
) -> None:
    # The names are the Rust enums' own (bipedyn_core::names::Named); the binding keeps no table of them.
    with pytest.raises(bd.InvalidParameter) as e:
        call(biped)  # type: ignore[operator]
    assert e.value.name == arg
    assert e.value.reason == choices
    assert f"must be one of {choices}" in str(e.value)


def test_unknown_keyword_is_type_error() -> None:
    with pytest.raises(TypeError, match="unknown field 'thigh_length'"):
        bd.Biped11Params(thigh_length=0.4)  # type: ignore[call-arg]


def test_joint_limit(biped: bd.Model) -> None:
    q = np.zeros(11)
    q[3] = -0.5  # knee range is 0…140°
    with pytest.raises(bd.JointLimit) as e:
        biped.check_limits(q)
    assert e.value.joint == "left_knee" and e.value.value == -0.5


def test_unknown_name(biped: bd.Model) -> None:
    with pytest.raises(bd.UnknownName) as e:
        biped.frame_id("nose")
    assert (e.value.kind, e.value.name) == ("frame", "nose")
    with pytest.raises(LookupError):
        biped.frame_jacobian(np.zeros(11), "nose", reference="world")
    dh = bd.Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="standard")
    with pytest.raises(bd.UnknownName):
        dh.sole_poses(np.zeros(1))


def test_index_out_of_range(biped: bd.Model) -> None:
    with pytest.raises(bd.IndexOutOfRange) as e:
        biped.frame_placement(np.zeros(11), 999)
    assert e.value.len == biped.nframes
    with pytest.raises(IndexError):
        biped.point_jacobian(np.zeros(11), -1, [0.0, 0.0, 0.0], reference="world")


def test_invalid_inertia() -> None:
    # Principal moments (1, 0, 0) break the triangle inequality Ixx ≤ Iyy + Izz.
    with pytest.raises(bd.InvalidInertia, match="thigh"):
        bd.Biped11Params(thigh=bd.Segment(mass=1.0, inertia=(1.0, 0.0, 0.0)))


def test_invalid_model() -> None:
    with pytest.raises(bd.InvalidModel, match="duplicate joint name"):
        bd.Model.from_dh([[0.0, 1.0, 0.0, 0.0]] * 2, convention="standard", names=["a", "a"])


def test_serde_error() -> None:
    with pytest.raises(bd.SerdeError):
        bd.Biped11Params.from_json("{ not json")


def test_panic_becomes_bipedyn_error() -> None:
    with pytest.raises(bd.BipedynError, match="internal error: deliberate") as e:
        _native._panic_for_tests("deliberate")
    assert type(e.value) is bd.BipedynError


def test_panic_in_worker_thread_becomes_bipedyn_error() -> None:
    with pytest.raises(bd.BipedynError, match="internal error"):
        _native._panic_in_thread_for_tests("deliberate")


def test_module_usable_after_panic(biped: bd.Model) -> None:
    with pytest.raises(bd.BipedynError):
        _native._panic_for_tests("deliberate")
    assert biped.fk(np.zeros(11)).shape == (biped.nframes, 4, 4)
