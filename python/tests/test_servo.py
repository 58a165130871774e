"""Servos through the bindings (issue 12 items 2, 3): calibration (angle ⇄ pulse, clamps reported), the
hobby-servo model, and identification from numpy logs — cross-checked against scipy's least_squares (MINPACK's
Levenberg–Marquardt) on the same simulated response — and bad input as BipedynError subclasses."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
import scipy.optimize

import bipedyn as bd

# ---------------------------------------------------------------------------------------------------------
# Calibration.


def test_bank_round_trips_and_reports_every_clamp() -> None:
    bank = bd.ServoBank.for_biped()
    assert len(bank) == 11 and bank.names[3] == "left_knee"
    cals = bank.calibrations
    mid = np.array([0.5 * (c.angle_min + c.angle_max) for c in cals])
    pulses, clamps = bank.to_pulses(mid)
    assert clamps == [] and np.allclose(pulses, 1500.0)
    assert np.allclose(bank.to_angles(pulses), mid, atol=1e-14)
    angles = mid.copy()
    angles[3] = cals[3].angle_max + 0.25
    angles[9] = cals[9].angle_min - 0.125
    pulses, clamps = bank.to_pulses(angles)
    assert [(c.index, c.joint, c.limit) for c in clamps] == [
        (3, "left_knee", "angle_max"),
        (9, "right_ankle_pitch", "angle_min"),
    ]
    assert math.isclose(clamps[0].excess, 0.25) and clamps[0].applied == cals[3].angle_max
    assert pulses[3] == cals[3].pulse_of(cals[3].angle_max)
    # A single calibration: both stages, with the pulse in µs.
    c = bd.ServoCalibration(pulse_min=1000.0, pulse_max=2000.0, direction="reversed")
    p, cl = c.to_pulse(2.0)
    assert p == 1000.0 and [x.limit for x in cl] == ["angle_max", "pulse_min"]
    assert math.isclose(c.angle_of(c.pulse_of(0.3)), 0.3)
    assert pickle.loads(pickle.dumps(c)) == c and "reversed" in repr(c)


def test_calibration_errors_are_typed() -> None:
    with pytest.raises(bd.InvalidParameter) as e:
        bd.ServoCalibration(pulse_min=2600.0)
    assert e.value.name == "ServoCalibration.pulse_max"
    with pytest.raises(bd.InvalidParameter, match="direction"):
        bd.ServoCalibration(direction="sideways")  # type: ignore[arg-type]
    bank = bd.ServoBank.for_biped()
    with pytest.raises(bd.NonFinite) as nf:
        bank.to_pulses([0.0] * 5 + [math.nan] + [0.0] * 5)
    assert (nf.value.what, nf.value.index) == ("angles", 5)
    with pytest.raises(bd.SizeMismatch):
        bank.to_pulses(np.zeros(10))
    with pytest.raises(bd.NonFinite):
        bank.to_angles([math.inf] * 11)
    with pytest.raises(bd.InvalidParameter) as e:
        bd.ServoBank(["a"], [bd.ServoCalibration(angle_min=1.0, angle_max=0.0)])
    assert e.value.name == "ServoCalibration.angle_max"
    with pytest.raises(bd.SizeMismatch):
        bd.ServoBank(["a", "b"], [bd.ServoCalibration()])


# ---------------------------------------------------------------------------------------------------------
# The model.


def test_servo_params_are_the_rust_fields() -> None:
    p = bd.ServoParams()
    assert p == bd.ServoParams.servo_robot()
    assert (p.stall_torque, p.no_load_speed, p.command_rate) == (1.5, 5.2, 50.0)
    assert math.isclose(p.back_emf, 1.5 / 5.2)
    assert p.torque_speed_line(0.0) == 1.5 and abs(p.torque_speed_line(5.2)) < 1e-15
    q = p.replace(kp=20.0)
    assert q.kp == 20.0 and pickle.loads(pickle.dumps(q)) == q
    assert bd.ServoParams.smart_bus(1000.0).command_rate == 1000.0
    assert eval(repr(q), {"ServoParams": bd.ServoParams}) == q
    with pytest.raises(bd.InvalidParameter) as e:
        bd.ServoParams(coulomb=2.0)
    assert e.value.name == "ServoParams.coulomb"
    with pytest.raises(bd.ArgumentTypeError):
        bd.ServoParams(gain=1.0)


def test_servo_model_steps_and_simulates() -> None:
    p = bd.ServoParams(deadband=0.0, coulomb=0.0, command_quantum=0.0)
    s = bd.HobbyServo(p)
    s.set_command(50.0)
    for _ in range(300):
        s.step(1e-3)
    # Unloaded at full drive: the no-load speed, on the torque–speed line.
    assert math.isclose(s.velocity, p.no_load_speed, rel_tol=1e-7)
    assert math.isclose(s.motor_torque, p.torque_speed_line(s.velocity), abs_tol=1e-12)
    # simulate == the same steps one by one.
    t = np.linspace(0.0, 0.5, 501)
    u = np.where(t < 0.1, 0.0, 0.4)
    a = bd.HobbyServo().simulate(t, u)
    b = bd.HobbyServo()
    seq = [b.angle]
    for i in range(1, t.size):
        b.set_command(u[i - 1])
        b.step(t[i] - t[i - 1])
        seq.append(b.angle)
    assert np.array_equal(a, np.array(seq))
    assert abs(a[-1] - 0.4) < 0.01
    with pytest.raises(bd.InvalidParameter) as e:
        b.step(-1.0)
    assert e.value.name == "dt"
    with pytest.raises(bd.NonFinite):
        bd.HobbyServo().simulate(t, np.full(t.size, np.nan))
    with pytest.raises(bd.SizeMismatch):
        bd.HobbyServo().simulate(t, u[:-1])


# ---------------------------------------------------------------------------------------------------------
# Identification.

TRUTH = bd.ServoParams.servo_robot()
GUESS = TRUTH.replace(kp=10.0, stall_torque=1.1, no_load_speed=4.0, deadband=0.002, inertia=6e-3, coulomb=0.06)
SIGMA = 5e-4


def _log(a: float, b: float, load: float, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    t = np.arange(801) * 1e-3
    u = np.where(t < 0.05, 0.0, np.where(t < 0.45, a, b))
    tau = np.full(t.size, load)
    y = bd.HobbyServo(TRUTH).simulate(t, u, tau) + SIGMA * rng.standard_normal(t.size)
    return t, u, y, tau


def _logs(seed: int = 7) -> list[tuple[np.ndarray, ...]]:
    rng = np.random.default_rng(seed)
    return [_log(0.6, 0.2, 0.0, rng), _log(0.5, -0.3, -0.5, rng)]


def test_fit_recovers_the_parameters_from_noisy_numpy_logs() -> None:
    logs = _logs()
    fit = bd.fit_servo(
        [lg[0] for lg in logs], [lg[1] for lg in logs], [lg[2] for lg in logs], [None, logs[1][3]], initial=GUESS
    )
    assert fit.converged and fit.residual_count == 1602
    assert abs(fit.residual_rms / SIGMA - 1.0) < 0.05
    for name, value in fit.values.items():
        true = getattr(TRUTH, name)
        assert abs(value - true) < 4.0 * fit.standard_errors[name], (name, value, true)
    assert fit.correlation.shape == (6, 6) and np.allclose(np.diag(fit.correlation), 1.0)
    assert fit.params.kp == fit.values["kp"] and fit.initial_angles.shape == (2,)


def test_fit_agrees_with_scipy_least_squares() -> None:
    # An independent optimiser (MINPACK's LM through scipy) on the same residual — the Rust simulation, with the
    # initial angles fitted as in fit_servo — finds the same minimum, to a small fraction of a standard error.
    logs = _logs(11)
    names = ["kp", "no_load_speed", "inertia"]
    start = TRUTH.replace(kp=12.0, no_load_speed=4.5, inertia=5e-3)
    ours = bd.fit_servo(
        [lg[0] for lg in logs],
        [lg[1] for lg in logs],
        [lg[2] for lg in logs],
        [None, logs[1][3]],
        initial=start,
        parameters=names,
    )

    def residual(x: np.ndarray) -> np.ndarray:
        p = start.replace(**dict(zip(names, np.exp(x[:3]))))
        out = []
        for k, (t, u, y, tau) in enumerate(logs):
            s = bd.HobbyServo(p)
            s.reset(float(x[3 + k]))
            out.append(y - s.simulate(t, u, tau if k == 1 else None))
        return np.concatenate(out)

    x0 = np.concatenate([np.log([getattr(start, n) for n in names]), [logs[0][2][0], logs[1][2][0]]])
    ref = scipy.optimize.least_squares(residual, x0, method="lm", xtol=1e-12, ftol=1e-12)
    assert ref.success
    for k, n in enumerate(names):
        v = float(np.exp(ref.x[k]))
        assert abs(ours.values[n] - v) < 0.05 * ours.standard_errors[n], (n, ours.values[n], v)
    assert math.isclose(ours.residual_sum_of_squares, float(ref.fun @ ref.fun), rel_tol=1e-8)


def test_fit_accepts_a_2d_array_of_equal_length_logs() -> None:
    logs = _logs(3)
    t = np.stack([lg[0] for lg in logs])
    start = TRUTH.replace(kp=12.0, inertia=5e-3)
    u = np.stack([lg[1] for lg in logs])
    y = np.stack([lg[2] for lg in logs])
    fit = bd.fit_servo(t, u, y, np.stack([np.zeros(801), logs[1][3]]), initial=start, parameters=["kp", "inertia"])
    assert set(fit.values) == {"kp", "inertia"}
    assert abs(fit.values["kp"] - TRUTH.kp) < 4.0 * fit.standard_errors["kp"]


def test_bad_logs_are_invalid_log_errors_naming_the_field_and_index() -> None:
    t, u, y, _ = _logs()[0]
    cases = {
        "nan": (t, u, np.where(np.arange(t.size) == 17, np.nan, y), ("measured", 17)),
        "time backwards": (np.where(np.arange(t.size) == 40, t[39], t), u, y, ("time", 40)),
        "short": (t[:2], u[:2], y[:2], ("time", 2)),
        "lengths": (t, u[:-1], y, ("command", 800)),
        "no motion": (t, u, np.full(t.size, 0.25), ("measured", 0)),
    }
    for label, (tt, uu, yy, (field, index)) in cases.items():
        with pytest.raises(bd.InvalidLog) as e:
            bd.fit_servo(tt, uu, yy, initial=GUESS, parameters=["kp"])
        assert (e.value.log, e.value.field, e.value.index) == (0, field, index), label
        assert isinstance(e.value, ValueError)
    with pytest.raises(bd.SizeMismatch):
        bd.fit_servo([t, t], [u], [y, y])
    with pytest.raises(bd.InvalidParameter, match="parameters"):
        bd.fit_servo(t, u, y, parameters=["gain"])  # type: ignore[list-item]


def test_unidentifiable_parameters_are_reported() -> None:
    t, u, y, _ = _logs()[0]
    # One unloaded log: the torques and the inertia scale together.
    with pytest.raises(bd.Unidentifiable) as e:
        bd.fit_servo(t, u, y, initial=GUESS)
    assert "inertia" in e.value.parameters and isinstance(e.value, bd.Singular)
