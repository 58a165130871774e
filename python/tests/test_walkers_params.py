"""Walker parameters through serde (issue 19 items 3–5): every class pickles and ``replace``s from the fields of
its Rust struct, keyword errors keep their types, enum names come from bipedyn-sim, the states are checked by
bipedyn-sim (``NonFinite`` with the index at fault), and the drawing points are looked up by name."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import bipedyn as bd


def _walkers() -> list[bd.Walker]:
    return [
        bd.SimplestWalker(gamma=0.01),
        bd.CompassGait(m=4.0),
        bd.Biped.paper_slope(),
        bd.Biped.paper_flat_ground(),
        bd.RimlessWheel(spokes=8, options=bd.StrideOptions(method="rk4", h=0.01)),
    ]


@pytest.mark.parametrize("w", _walkers(), ids=lambda w: type(w).__name__ + ":" + w.name)
def test_each_walker_pickles_and_replaces(w: bd.Walker) -> None:
    again = pickle.loads(pickle.dumps(w))
    assert type(again) is type(w) and again.params == w.params and repr(again) == repr(w)
    assert repr(again.options) == repr(w.options)
    x = w.guess()
    np.testing.assert_array_equal(again.step(x).x, w.step(x).x)
    # replace: the changed field only; the same walker as with_slope.
    r = w.replace(gamma=w.gamma + 0.001)
    assert type(r) is type(w) and r.gamma == w.gamma + 0.001
    assert {k: v for k, v in r.params.items() if k != "gamma"} == {k: v for k, v in w.params.items() if k != "gamma"}
    assert r.params == w.with_slope(w.gamma + 0.001).params
    assert repr(r.options) == repr(w.options)
    assert w.replace().params == w.params


def test_params_are_the_rust_fields() -> None:
    assert list(bd.SimplestWalker().params) == ["gamma"]
    assert list(bd.RimlessWheel().params) == ["spokes", "l", "g", "gamma"]
    assert isinstance(bd.RimlessWheel().params["spokes"], int)
    assert list(bd.Biped().params)[:3] == ["M", "m", "I"]
    assert bd.Biped(M=5).params["M"] == 5.0
    again = bd.CompassGait(**bd.CompassGait().params)  # type: ignore[arg-type]
    assert again.params == bd.CompassGait().params


def test_controllers_and_options_pickle() -> None:
    pd = bd.HipPD(p=0.1, d=0.5, q3_ref=0.0)
    assert pickle.loads(pickle.dumps(pd)) == pd
    assert pd.replace(d=0.7) == bd.HipPD(p=0.1, d=0.7, q3_ref=0.0)
    assert pd.to_dict() == {"p": 0.1, "d": 0.5, "q3_ref": 0.0}
    assert repr(pd) == "HipPD(p=0.1, d=0.5, q3_ref=0.0)"
    o = bd.StrideOptions(method="rk4", h=0.02, rtol=1e-8, max_steps=500)
    assert repr(pickle.loads(pickle.dumps(o))) == repr(o)
    w = bd.Biped.paper_flat_ground(controller=pd)
    assert "controller=HipPD(p=0.1, d=0.5, q3_ref=0.0)" in repr(pickle.loads(pickle.dumps(w)))
    # A Python controller is kept by replace (a lambda does not pickle; a module-level function would).
    calls: list[float] = []

    def ctl(t: float, x: np.ndarray) -> float:
        calls.append(t)
        return 0.0

    c = bd.Biped.paper_flat_ground(controller=ctl).replace(gamma=0.001)
    c.step(c.guess())
    assert calls and c.gamma == 0.001


def test_keyword_errors_keep_their_types() -> None:
    with pytest.raises(TypeError, match="unexpected keyword argument 'gama'"):
        bd.SimplestWalker(gama=0.01)
    with pytest.raises(bd.ArgumentTypeError):
        bd.CompassGait(mass=1.0)
    with pytest.raises(bd.ArgumentTypeError):
        bd.Biped(M="heavy")  # type: ignore[arg-type]
    with pytest.raises(bd.ArgumentOverflow):
        bd.RimlessWheel(spokes=-3)
    with pytest.raises(bd.ArgumentOverflow):
        bd.RimlessWheel(spokes=2**40)
    with pytest.raises(bd.ArgumentTypeError):
        bd.RimlessWheel(spokes=2.5)
    with pytest.raises(bd.ArgumentTypeError):
        bd.HipPD(gain=1.0)
    with pytest.raises(TypeError):
        bd.SimplestWalker().replace(slope=0.1)
    # The keyword-only options of the long methods: unknown names and wrong types as for declared parameters.
    w = bd.SimplestWalker()
    with pytest.raises(bd.ArgumentTypeError, match="fixed_point.*'tolerance'"):
        w.fixed_point(tolerance=1e-9)  # type: ignore[call-arg]
    with pytest.raises(bd.ArgumentOverflow):
        w.fixed_point(period=-1)
    with pytest.raises(bd.ArgumentTypeError):
        w.continuation(w.guess(), 0.01, 3, progress="yes")  # type: ignore[arg-type]
    with pytest.raises(bd.ArgumentTypeError, match="bifurcation_diagram"):
        w.bifurcation_diagram([0.01], records=3)  # type: ignore[call-arg]
    assert w.fixed_point(period=1, tol=1e-10, max_iter=30, jacobian="central", h=1e-5, margin=1e-6).period == 1
    # NaN reaches the Rust validation (not refused by the transport) and is named there.
    with pytest.raises(bd.InvalidParameter, match="SimplestParams.gamma"):
        bd.SimplestWalker(gamma=math.nan)
    with pytest.raises(bd.InvalidParameter, match="BipedParams.l"):
        bd.Biped.paper_slope().replace(l=-1.0)


def test_names_of_choices_come_from_bipedyn_sim() -> None:
    with pytest.raises(bd.InvalidParameter, match="'dop853', 'dopri5', 'rk4'") as e:
        bd.StrideOptions(method="euler")  # type: ignore[arg-type]
    assert e.value.name == "method" and e.value.value == "euler"
    with pytest.raises(bd.InvalidParameter, match="'central', 'variational', 'auto'"):
        bd.SimplestWalker().stride_jacobian(bd.SimplestWalker().guess(), method="forward")  # type: ignore[arg-type]
    assert {bd.StrideOptions(method=m, h=0.01).method for m in ("dop853", "dopri5", "rk4")} == {"dop853", "dopri5",
                                                                                               "rk4"}
    w = bd.SimplestWalker()
    sim = w.simulate(w.fixed_point().x, 2)
    assert sim.stop == "steps_done" and set(sim.event_action) <= {"jumped", "stopped", "passed", "recorded"}


@pytest.mark.parametrize("call", [
    lambda w, x: w.stride(x),
    lambda w, x: w.step(x),
    lambda w, x: w.stride_n(x, 2),
    lambda w, x: w.stride_jacobian(x),
    lambda w, x: w.eigenvalues(x, method="variational"),
    lambda w, x: w.fixed_point(x),
    lambda w, x: w.simulate(x, 1),
    lambda w, x: w.points(x),
    lambda w, x: w.energy(x),
], ids=["stride", "step", "stride_n", "stride_jacobian", "eigenvalues", "fixed_point", "simulate", "points",
        "energy"])
def test_a_nan_state_is_nonfinite_with_its_index(call) -> None:  # type: ignore[no-untyped-def]
    w = bd.Biped.paper_slope()
    with pytest.raises(bd.NonFinite) as e:
        call(w, [0.1, math.nan, 0.2, 0.0])
    assert e.value.index == 1 and math.isnan(e.value.value)


def test_batches_and_options_are_checked_by_bipedyn_sim() -> None:
    w = bd.SimplestWalker()
    x = np.tile(w.guess(), (3, 1))
    x[2, 3] = math.inf
    with pytest.raises(bd.NonFinite) as e:
        w.stride_batch(x)
    assert e.value.index == 11 and e.value.what == "X"
    with pytest.raises(bd.NonFinite):
        w.simulate_batch(x, 1)
    with pytest.raises(bd.InvalidParameter, match="n"):
        w.stride_batch(x[:2], 0)
    with pytest.raises(bd.InvalidParameter, match="n"):
        w.stride_n(w.guess(), 0)
    with pytest.raises(bd.InvalidParameter, match="Output::Every"):
        w.simulate(w.guess(), 1, dt=-0.1)
    with pytest.raises(bd.InvalidParameter, match="margin"):
        w.fixed_point(margin=-1.0)
    with pytest.raises(bd.InvalidParameter, match="contact"):
        w.points(w.guess(), contact=math.nan)


@pytest.mark.parametrize("w", [bd.SimplestWalker(), bd.Biped.paper_flat_ground(), bd.RimlessWheel()],
                         ids=["simplest", "flat_ground", "rimless"])
def test_drawing_points_by_name(w: bd.Walker) -> None:
    g = w.fixed_point()
    sim = w.simulate(g.x, 2, dt=0.05)
    names = sim.point_names
    assert names == w.point_names and sim.points.shape[1] == len(names)
    hub = names.index("hip" if "hip" in names else "hub")
    contact = names.index("stance_contact" if "hip" in names else "contact")
    np.testing.assert_allclose(w.points(g.x)[hub], sim.points[0, hub], atol=1e-12)
    np.testing.assert_allclose(sim.points[0, contact], [0.0, 0.0], atol=1e-12)
    # The step index counts the heel strikes; the contact moves forward with each one.
    assert sim.step_index[0] == 0 and sim.step_index[-1] == len(sim.step_t)
    assert sim.points[-1, contact, 0] > sim.points[0, contact, 0]
