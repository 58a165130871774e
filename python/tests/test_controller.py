"""The walking controller through the binding (bipedyn-control): it tracks the planned walk (commands equal the
plan at its sample times), its requests and states, bad input as faults (never an exception), typed errors at
construction."""

from __future__ import annotations

import math

import numpy as np
import pytest

import bipedyn as bd


@pytest.fixture(scope="module")
def servo() -> tuple[bd.Biped11Params, bd.WalkParams, bd.WalkResult]:
    biped = bd.Biped11Params.servo_robot()
    params = bd.WalkParams.for_biped(biped).replace(steps=2)
    return biped, params, bd.gait.plan(biped, params)


def test_commands_are_the_plan_at_its_sample_times(
    servo: tuple[bd.Biped11Params, bd.WalkParams, bd.WalkResult],
) -> None:
    biped, params, walk = servo
    c = bd.WalkingController(biped, params)
    assert c.state == "standing"
    assert c.request_start()
    # Tick every sample (the controller checks the tick interval), compare at every 37th.
    for i in range(len(walk.t) - 1):
        out = c.tick(walk.t[i], walk.q[i], walk.qd[i])
        if i % 37 == 0:
            assert out.state == "walking"
            np.testing.assert_array_equal(out.position, walk.q[i])
            np.testing.assert_array_equal(out.velocity, walk.qd[i])
            # The planner's torques: the same Rust routine on the same numbers, bit for bit.
            np.testing.assert_array_equal(out.torque, walk.torque[i])
            assert out.support == walk.support_names[walk.support[i]]
    out = c.tick(walk.t[-1], walk.q[-1], walk.qd[-1])
    assert out.state == "standing"
    assert c.duration == pytest.approx(walk.t[-1] - walk.t[0])


def test_stop_hold_reset_and_refusals(
    servo: tuple[bd.Biped11Params, bd.WalkParams, bd.WalkResult],
) -> None:
    biped, params, walk = servo
    c = bd.WalkingController(biped, params)
    assert not c.request_stop()  # not walking
    c.request_start()
    t, i = 0.0, 0
    while t < 2.5:
        out = c.tick(t, walk.q[i], None)
        i += 1
        t += 0.005
    assert c.request_stop()
    states = set()
    for _ in range(300):
        out = c.tick(t, out.position)
        states.add(out.state)
        t += 0.005
    assert states == {"stopping", "standing"}
    assert out.support == "double"
    np.testing.assert_array_equal(out.velocity, np.zeros(11))
    c.request_hold()
    held = c.tick(t, out.position)
    assert held.state == "hold"
    np.testing.assert_array_equal(held.position, out.position)
    assert not c.request_start()
    c.reset()
    assert c.state == "standing"


def test_bad_input_is_a_fault_not_an_exception(
    servo: tuple[bd.Biped11Params, bd.WalkParams, bd.WalkResult],
) -> None:
    biped, params, walk = servo
    for q, qd, imu, t, fault in [
        ([math.nan] * 11, None, None, 0.005, "non_finite"),
        (walk.q[1], [math.inf] * 11, None, 0.005, "non_finite"),
        (walk.q[1], None, [0.0, 0.0, 0.0, 2.0], 0.005, "bad_orientation"),
        (walk.q[1], None, [0.0, math.sin(0.4), 0.0, math.cos(0.4)], 0.005, "tilt"),
        (walk.q[1], None, None, -1.0, "time_backwards"),
        (walk.q[1], None, None, 0.5, "late_tick"),
        (walk.q[1] + 0.5, None, None, 0.005, "tracking_error"),
        (np.full(11, -3.0), None, None, 0.005, "out_of_range"),
    ]:
        c = bd.WalkingController(biped, params)
        c.request_start()
        c.tick(0.0, walk.q[0], walk.qd[0])
        out = c.tick(t, q, qd, imu)
        assert out.state == "fault", fault
        assert out.fault == fault, out.fault_detail
        np.testing.assert_array_equal(out.velocity, np.zeros(11))
        assert np.isfinite(out.torque).all()
    # Missing positions: tolerated for two ticks, then a fault.
    c = bd.WalkingController(biped, params)
    c.request_start()
    c.tick(0.0, walk.q[0])
    assert [c.tick(0.005 * k, None).state for k in range(1, 5)] == ["walking", "walking", "fault", "fault"]
    # Wrong shapes are argument errors (the binding's conversion), not faults.
    with pytest.raises(bd.SizeMismatch):
        c.tick(1.0, np.zeros(3))


def test_construction_errors_are_typed(servo: tuple[bd.Biped11Params, bd.WalkParams, bd.WalkResult]) -> None:
    biped, params, _ = servo
    with pytest.raises(bd.InvalidParameter, match="ControllerOptions.stop_ramp"):
        bd.WalkingController(biped, params, stop_ramp=-1.0)
    with pytest.raises(bd.InvalidParameter, match="limit_policy"):
        bd.WalkingController(biped, params, limit_policy="ignore")
    with pytest.raises(TypeError, match="unexpected keyword argument 'gain'"):
        bd.WalkingController(biped, params, gain=2.0)
    weak = biped.replace(limits=bd.Biped11Limits.paper([3.0] * 6, [0.4] * 6))
    weak_params = bd.WalkParams.for_biped(weak).replace(steps=2)
    with pytest.raises(bd.JointLimit) as e:
        bd.WalkingController(weak, weak_params)
    assert any("left_hip_pitch speed" in x for x in e.value.excesses)  # type: ignore[attr-defined]
    c = bd.WalkingController(weak, weak_params, limit_policy="clamp")
    assert {x["quantity"] for x in c.plan_excesses} == {"speed", "torque"}
    c.request_start()
    out = c.tick(0.0, None)
    assert (np.abs(out.torque) <= 0.4).all()
