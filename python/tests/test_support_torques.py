"""Issue 10 items 1, 5 and 6 from Python: torques standing on the ground, symmetric custom parameter sets,
chaos told from slow convergence."""

from __future__ import annotations

import numpy as np
import pytest

import bipedyn as bd


def _squat(m: bd.Model, rise: float) -> np.ndarray:
    """The demo's squat pose: both soles raised ``rise`` toward the torso, the leg IK's first solution within
    the limits."""
    q = np.zeros(m.nq)
    for side, sole in zip(("left", "right"), m.sole_poses(np.zeros(m.nq))):
        target = sole.copy()
        target[2, 3] += rise
        leg = bd.LegIk(m, side)
        q = leg.write_q(q, 0.0, [s for s in leg.solve(0.0, target) if s.within_limits][0])
    return q


def test_torque_profile_on_the_left_sole_is_the_rerooted_gravity_torque() -> None:
    m = bd.Model.biped11()
    q = _squat(m, 0.15)
    t = np.linspace(0.0, 0.4, 5)
    qs = np.tile(q, (len(t), 1))
    # Independently: the model re-rooted at the left sole and its gravity torques, in the paper's order.
    rooted, index, sign = m.rerooted("left_sole")
    q_new = np.zeros(m.nq)
    q_new[index] = sign * q
    expected = sign * rooted.gravity_torques(q_new)[index]
    p = m.torque_profile(t, qs, support="left")
    np.testing.assert_allclose(p.torque, np.tile(expected, (len(t), 1)), atol=1e-9)
    assert p.support == ["left"] * len(t)
    knee, ankle, roll = (m.dof_names.index(n) for n in ("left_knee", "left_ankle_pitch", "left_hip_roll"))
    # The leg carries the body: the knee holds about 133 N m (the torso-fixed profile: about 5 N m).
    assert -140.0 < p.torque[0, knee] < -125.0 and 25.0 < p.torque[0, ankle] < 31.0
    assert p.torque[0, roll] == pytest.approx(-114.7, abs=0.05)
    hanging = m.torque_profile(t, qs)
    assert abs(hanging.torque[0, knee]) < 10.0 and hanging.support == ["torso"] * len(t)
    # Both soles: half the load each, mirrored.
    d = m.torque_profile(t, qs, support="double")
    np.testing.assert_allclose(d.left_load, 0.5, atol=1e-12)
    rk = m.dof_names.index("right_knee")
    assert d.torque[0, knee] == pytest.approx(d.torque[0, rk], abs=1e-9)
    assert 0.4 < d.torque[0, knee] / p.torque[0, knee] < 0.6
    # Per-sample supports, and bad input.
    mixed = m.torque_profile(t, qs, support=["left", "left", "double", "right", "right"])
    np.testing.assert_allclose(mixed.torque[0], p.torque[0], atol=1e-9)
    assert mixed.support[2] == "double"
    with pytest.raises(bd.InvalidParameter, match="support"):
        m.torque_profile(t, qs, support="torso")
    with pytest.raises(bd.BipedynError, match="support"):
        m.torque_profile(t, qs, support=["left"] * 3)
    plain = bd.Model.from_dh([[0.0, 0.0, 0.3, 0.0]], convention="modified")
    with pytest.raises(bd.InvalidParameter, match="Biped11Params"):
        plain.torque_profile(t, np.zeros((len(t), 1)), support="left")


def test_custom_parameters_keep_the_legs_symmetric_and_get_their_own_name() -> None:
    human = bd.Biped11Params()
    p = bd.Biped11Params(l4=0.45)
    assert (p.l4, p.l9) == (0.45, 0.45) and p.l10 == human.l10
    assert p.name == "biped11-human-1.75m-70kg-custom" and p.name != human.name
    m = p.build()
    assert m.name == p.name
    left, right = m.sole_poses(np.zeros(m.nq))
    assert left[2, 3] == pytest.approx(right[2, 3], abs=1e-12)
    a = bd.Biped11Params(l4=0.45, l9=0.44)
    assert (a.l4, a.l9) == (0.45, 0.44)
    assert human.replace(l5=0.5).l10 == 0.5
    assert bd.Biped11Params(l4=0.5, l9=0.5, name="long-thighs").name == "long-thighs"
    assert p.replace(foot_width=0.1).name == p.name
    assert bd.Biped11Params.servo_robot().build().total_mass == pytest.approx(1.4)


def test_bifurcation_diagram_tells_chaos_from_slow_convergence() -> None:
    w = bd.SimplestWalker(gamma=0.0150)
    x0 = w.fixed_point().x
    d = w.bifurcation_diagram([0.0150, 0.01512], x0, transient=40, record=32)
    assert d.attractor == ["periodic", "not converged"]
    assert np.isnan(d.lyapunov[0]) and abs(d.lyapunov[1]) < 0.02
    chaos = w.bifurcation_diagram([0.0150, 0.0160, 0.0170, 0.0178, 0.0182, 0.0185, 0.0188], x0, transient=200,
                                  record=32)
    assert chaos.attractor[-1] == "chaotic" and chaos.lyapunov[-1] > 0.05
