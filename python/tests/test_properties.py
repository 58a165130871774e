"""Property-based tests (hypothesis) over the array arguments of the Python API (issue 11 item 17): any shape,
dtype (float, int, bool, complex, object, str), value (NaN, ±inf, huge, subnormal) and memory layout
(non-contiguous views, lists, scalars, None). Every call either returns finite results of the shape a valid
call gives, or raises a BipedynError subclass: never a crash, a panic or another exception."""

from __future__ import annotations

from typing import Any, Callable

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

import bipedyn as bd  # noqa: E402

SETTINGS = settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    derandomize=True,
)

FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-310, 1e300, -1e300, 0.3, -2.0]),
)


def arrays_near(n: int) -> st.SearchStrategy[Any]:
    """Array-likes of length about `n` (often exactly n, so that the values are reached), of any dtype and
    layout."""
    shapes = st.one_of(
        st.just((n,)),
        st.just((n,)),
        hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=n + 1),
    )
    floats = hnp.arrays(np.float64, shapes, elements=FLOATS)
    others = st.one_of(
        hnp.arrays(st.sampled_from([np.float32, np.int64, np.int8, np.uint8, np.bool_]), shapes),
        hnp.arrays(np.complex128, shapes, elements=st.complex_numbers(max_magnitude=10)),
        shapes.map(lambda s: np.full(s, "a", dtype=object)),
        shapes.map(lambda s: np.full(s, "1.5", dtype="<U3")),
    )
    # Non-contiguous: every other entry of a twice-as-long array.
    strided = hnp.arrays(np.float64, st.just((2 * n,)), elements=FLOATS).map(lambda a: a[::2])
    lists = st.lists(st.one_of(FLOATS, st.text(max_size=2), st.none(), st.complex_numbers(max_magnitude=2)),
                     min_size=n, max_size=n)
    scalars = st.one_of(st.none(), st.text(max_size=3), FLOATS, st.integers(-(2**70), 2**70))
    return st.one_of(floats, floats, strided, others, lists, scalars)


def check(call: Callable[[], Any], reference: Any) -> None:
    """`call()` returns what `reference` (a valid call's result) looks like, all finite, or raises a
    BipedynError."""
    try:
        out = call()
    except bd.BipedynError:
        return
    assert_like(out, reference)


def assert_like(out: Any, ref: Any) -> None:
    if isinstance(ref, np.ndarray):
        assert isinstance(out, np.ndarray) and out.shape == ref.shape and out.dtype == ref.dtype
        if np.issubdtype(out.dtype, np.inexact):
            assert np.isfinite(out).all(), out
    elif isinstance(ref, float):
        assert isinstance(out, float) and np.isfinite(out)
    elif isinstance(ref, (tuple, list)):
        assert type(out) is type(ref) and len(out) == len(ref)
        for a, b in zip(out, ref):
            assert_like(a, b)
    elif isinstance(ref, dict):
        assert out.keys() == ref.keys()
        for k in ref:
            assert_like(out[k], ref[k])


MODEL = bd.Model.biped11()
Q0 = np.zeros(11)

MODEL_CALLS: dict[str, Callable[[Any], Any]] = {
    "fk": lambda q: MODEL.fk(q),
    "frame_placement": lambda q: MODEL.frame_placement(q, "left_sole"),
    "sole_poses": lambda q: MODEL.sole_poses(q),
    "frame_jacobian": lambda q: MODEL.frame_jacobian(q, "left_sole", reference="world"),
    "com": lambda q: MODEL.com(q),
    "check_limits": lambda q: MODEL.check_limits(q),
}


@pytest.mark.parametrize("name", sorted(MODEL_CALLS))
@SETTINGS
@given(q=arrays_near(11))
def test_model_calls_take_any_array(name: str, q: Any) -> None:
    f = MODEL_CALLS[name]
    check(lambda: f(q), f(Q0))


@SETTINGS
@given(q=arrays_near(11), v=arrays_near(11), dt=st.one_of(FLOATS, st.text(max_size=2), st.none()))
def test_integrate_takes_any_arrays(q: Any, v: Any, dt: Any) -> None:
    check(lambda: MODEL.integrate(q, v, dt), MODEL.integrate(Q0, Q0, 0.1))


WALKER = bd.SimplestWalker()
X0 = WALKER.fixed_point().x
HIP = bd.HipPD()

WALKER_CALLS: dict[str, Callable[[Any], Any]] = {
    "stride": lambda x: WALKER.stride(x),
    "energy": lambda x: WALKER.energy(x),
    "points": lambda x: WALKER.points(x),
    "hip_torque": lambda x: HIP.torque(0, x),
    "simulate": lambda x: WALKER.simulate(x, 1).x,
    "stride_batch": lambda x: WALKER.stride_batch(np.atleast_2d(x) if isinstance(x, np.ndarray) else x).x,
}


@pytest.mark.parametrize("name", sorted(WALKER_CALLS))
@SETTINGS
@given(x=arrays_near(4))
def test_walker_calls_take_any_array(name: str, x: Any) -> None:
    f = WALKER_CALLS[name]
    try:
        out = f(x)
    except bd.BipedynError:
        return
    ref = f(X0)
    if name in ("simulate",):
        # The sample count depends on the state: only the columns and finiteness are fixed.
        assert isinstance(out, np.ndarray) and out.shape[1:] == ref.shape[1:] and np.isfinite(out).all()
    elif name == "stride_batch":
        # Falls are NaN rows by contract.
        assert isinstance(out, np.ndarray) and out.shape[1:] == ref.shape[1:]
    else:
        assert_like(out, ref)


@SETTINGS
@given(gammas=arrays_near(2), period_tol=FLOATS)
def test_bifurcation_diagram_takes_any_slopes(gammas: Any, period_tol: float) -> None:
    try:
        d = WALKER.bifurcation_diagram(gammas, X0, transient=2, record=4, period_tol=period_tol)
    except bd.BipedynError:
        return
    assert d.stance_angles.shape[1] == 4
