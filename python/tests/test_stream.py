"""The streaming gait planner's binding (`bipedyn.gait.StreamingPlanner`): the walk of the batch planner one
tick at a time (the agreement itself is tested in Rust, tests/gait_stream.rs; here the binding's conversions
and errors)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import bipedyn as bd
from bipedyn import gait


def _streamed(params: bd.WalkParams, walk: bd.WalkResult) -> dict[str, np.ndarray]:
    s = gait.StreamingPlanner(params)
    for f in walk.footsteps[2:-1]:
        s.push_step(f["x"], f["y"])
    s.stop()
    return s.take(len(walk.t))


@pytest.mark.parametrize("biped", [bd.Biped11Params(), bd.Biped11Params.servo_robot()])
def test_the_stream_is_the_batch_plan_one_tick_at_a_time(biped: bd.Biped11Params) -> None:
    params = bd.WalkParams.for_biped(biped)
    walk = gait.plan(params=params)
    out = _streamed(params, walk)
    n = len(walk.t)
    assert out["t"].shape == (n,) and out["q"].shape == (n, 11) and out["torso"].shape == (n, 4, 4)
    np.testing.assert_array_equal(out["t"], walk.t)
    np.testing.assert_array_equal(out["support"], walk.support)
    assert out["support"].dtype == np.int8
    np.testing.assert_array_equal(out["zmp_ref"], walk.zmp_ref)
    np.testing.assert_array_equal(out["left_sole"], walk.left_sole)
    np.testing.assert_array_equal(out["right_sole"], walk.right_sole)
    # The tolerances of bipedyn_core::gait::stream::AGREEMENT (the last 10 samples: the batch spline's end).
    assert np.abs(out["q"] - walk.q).max() <= 1e-8
    assert np.abs(out["torso"] - walk.torso).max() <= 1e-8
    assert np.abs(out["qd"] - walk.qd)[:-10].max() <= 1e-5
    assert np.abs(out["qdd"] - walk.qdd)[:-10].max() <= 2e-3


def test_state_queue_and_errors() -> None:
    biped = bd.Biped11Params.servo_robot()
    params = bd.WalkParams.for_biped(biped)
    s = gait.StreamingPlanner(params, queue_capacity=2)
    assert s.phase == "standing" and s.queued_steps == 0 and s.queue_capacity == 2
    assert s.dt == pytest.approx(0.005) and s.lookahead == pytest.approx((320 + 12 + 2) * 0.005)
    with pytest.raises(bd.BipedynError, match="nothing to stop"):
        s.stop()
    with pytest.raises(bd.NonFinite) as e:
        s.push_step(math.nan, 0.0)
    assert e.value.index == 0
    with pytest.raises(bd.InvalidParameter, match="cross or overlap"):
        s.push_step(0.05, 0.2)
    with pytest.raises(bd.Unreachable, match="out of reach"):
        s.push_step(1.0, -0.037)
    step = params.step_length
    s.push_step(step, -0.037)
    s.push_step(2 * step, 0.037)
    with pytest.raises(bd.TooLarge) as full:
        s.push_step(3 * step, -0.037)
    assert full.value.capacity == 2
    s.stop()
    with pytest.raises(bd.BipedynError, match="already requested"):
        s.stop()
    out = s.take(2000)
    assert set(np.unique(out["support"])) == {0, 1, 2}
    assert s.phase == "standing" and not s.starved and not s.stop_requested
    stats = s.stats
    assert stats["samples"] == 2000 and stats["max_evaluations"] <= 40 and stats["worst_com_error"] < 1e-9
    assert s.take(0)["q"].shape == (0, 11)
    assert "StreamingPlanner(" in repr(s)
    with pytest.raises(bd.InvalidParameter):
        gait.StreamingPlanner(params, spline_window=0)
    with pytest.raises(bd.ArgumentOverflow):
        s.take(-1)


def test_a_fault_is_kept() -> None:
    # A footprint far to the side passes the geometric check but not the leg IK (or the joint ranges) once
    # the walk reaches it: the planner faults, and keeps raising the same error.
    biped = bd.Biped11Params.servo_robot()
    params = bd.WalkParams.for_biped(biped)
    s = gait.StreamingPlanner(params)
    s.push_step(0.0, -0.037 - 0.1)
    with pytest.raises((bd.Unreachable, bd.JointLimit)) as first:
        s.take(3000)
    with pytest.raises(type(first.value)) as again:
        s.take(1)
    assert str(again.value) == str(first.value)
