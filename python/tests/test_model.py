"""Model and kinematics bindings, each checked by an independent route computed here in numpy: D-H matrix
products, central differences of forward kinematics, frame rotations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import random_q

import bipedyn as bd
from bipedyn import Biped11Limits, Biped11Params, JointLimits, Model, Segment


def skew_inv(s: np.ndarray) -> np.ndarray:
    return np.array([s[2, 1], s[0, 2], s[1, 0]])


def fd_jacobian_world(model: Model, q: np.ndarray, frame: str, h: float = 1e-6) -> np.ndarray:
    """6 × nv Jacobian of a frame from central differences of fk: linear rows d(origin)/dq, angular rows
    from dR Rᵀ."""
    i = model.frame_id(frame)
    pose0 = model.fk(q)[i]
    J = np.zeros((6, model.nv))
    for k in range(model.nv):
        dq = np.zeros(model.nq)
        dq[k] = h
        plus, minus = model.fk(q + dq)[i], model.fk(q - dq)[i]
        J[:3, k] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        dR = (plus[:3, :3] - minus[:3, :3]) / (2 * h)
        J[3:, k] = skew_inv(dR @ pose0[:3, :3].T)
    return J


def test_model_attributes(biped: Model) -> None:
    assert (biped.nq, biped.nv, biped.njoints) == (11, 11, 12)
    assert biped.joint_names[0] == "root" and biped.joint_names[4] == "left_knee"
    assert biped.dof_names == biped.joint_names[1:]
    assert len(biped.frame_names) == biped.nframes == len(biped.frame_kinds) == len(biped.frame_parents)
    assert set(biped.joint_types[1:]) == {"revolute"}
    assert biped.total_mass == pytest.approx(70.0, rel=1e-12)
    assert biped.link_masses.sum() == pytest.approx(biped.total_mass, rel=1e-12)
    assert np.allclose(biped.gravity, [0.0, 0.0, -9.80665])
    assert biped.lower_limits.shape == (11,) and np.all(biped.lower_limits <= biped.upper_limits)
    assert biped.params == Biped11Params.human(1.75, 70.0)
    assert "Model('biped11-human-1.75m-70kg', nq=11" in repr(biped)


def test_zero_pose_soles_below_ankles(biped: Model) -> None:
    p = biped.params
    assert p is not None
    soles = biped.sole_poses(np.zeros(11))
    assert soles.shape == (2, 4, 4)
    depth = -(p.l4 + p.l5 + p.ankle_height)
    assert np.allclose(soles[0][:3, 3], [0.0, p.l2, depth], atol=1e-12)
    assert np.allclose(soles[1][:3, 3], [0.0, -p.l7, depth], atol=1e-12)
    for s in soles:
        assert np.allclose(s[:3, :3], np.eye(3), atol=1e-12)
        assert np.allclose(s[3], [0.0, 0.0, 0.0, 1.0])


def test_fk_views_agree(biped: Model, rng: np.random.Generator) -> None:
    q = random_q(biped, rng)
    all_frames = biped.fk(q)
    assert all_frames.shape == (biped.nframes, 4, 4) and all_frames.dtype == np.float64
    by_name = biped.frame_poses(q)
    for name, pose in by_name.items():
        np.testing.assert_array_equal(pose, all_frames[biped.frame_id(name)])
        np.testing.assert_allclose(biped.frame_placement(q, name), pose, atol=1e-14)
    joints = biped.joint_placements(q)
    assert joints.shape == (biped.njoints, 4, 4)
    np.testing.assert_allclose(joints[0], np.eye(4))
    for f, (kind, parent) in enumerate(zip(biped.frame_kinds, biped.frame_parents)):
        if kind == "joint":
            np.testing.assert_allclose(all_frames[f], joints[parent], atol=1e-14)
    a, b = all_frames[biped.frame_id("left_sole")], all_frames[biped.frame_id("right_sole")]
    np.testing.assert_allclose(
        biped.relative_placement(q, "left_sole", "right_sole"), np.linalg.inv(a) @ b, atol=1e-12
    )


def test_inputs_accept_lists_ints_and_strided_arrays(biped: Model) -> None:
    q = np.zeros(22)[::2]  # non-contiguous view
    ref = biped.fk(np.zeros(11))
    np.testing.assert_array_equal(biped.fk(q), ref)
    np.testing.assert_array_equal(biped.fk([0] * 11), ref)
    np.testing.assert_array_equal(biped.fk(tuple(0.0 for _ in range(11))), ref)
    np.testing.assert_array_equal(biped.fk(np.zeros(11, dtype=np.float32)), ref)


def test_frame_jacobian_world_matches_finite_differences(biped: Model, rng: np.random.Generator) -> None:
    for _ in range(3):
        q = random_q(biped, rng)
        for frame in ("left_sole", "right_sole", "right_knee"):
            J = biped.frame_jacobian(q, frame, reference="world")
            assert J.shape == (6, 11)
            np.testing.assert_allclose(J, fd_jacobian_world(biped, q, frame), atol=2e-8)


def test_frame_jacobian_local_is_rotated_world(biped: Model, rng: np.random.Generator) -> None:
    q = random_q(biped, rng)
    Jw = biped.frame_jacobian(q, "left_sole", reference="world")
    Jl = biped.frame_jacobian(q, "left_sole", reference="local")
    Rt = biped.frame_placement(q, "left_sole")[:3, :3].T
    np.testing.assert_allclose(Jl[:3], Rt @ Jw[:3], atol=1e-12)
    np.testing.assert_allclose(Jl[3:], Rt @ Jw[3:], atol=1e-12)


def test_point_jacobian_matches_finite_differences(biped: Model, rng: np.random.Generator) -> None:
    q = random_q(biped, rng)
    j = biped.joint_id("left_knee")
    point = np.array([0.1, -0.05, 0.2])
    J = biped.point_jacobian(q, "left_knee", point, reference="world")
    np.testing.assert_array_equal(J, biped.point_jacobian(q, j, point, reference="world"))
    h = 1e-6
    ph = np.append(point, 1.0)
    for k in range(biped.nv):
        dq = np.zeros(11)
        dq[k] = h
        d = (biped.joint_placements(q + dq)[j] @ ph - biped.joint_placements(q - dq)[j] @ ph) / (2 * h)
        np.testing.assert_allclose(J[:3, k], d[:3], atol=1e-8)


def test_jacobian_drift_matches_finite_differences(biped: Model, rng: np.random.Generator) -> None:
    q = random_q(biped, rng)
    v = rng.normal(size=11)
    drift = biped.frame_jacobian_dot_times_v(q, v, "right_sole", reference="world")
    h = 1e-6
    Jp = biped.frame_jacobian(q + h * v, "right_sole", reference="world")
    Jm = biped.frame_jacobian(q - h * v, "right_sole", reference="world")
    # d/dt (J v) at constant v: the angular part directly; the linear part is the classical acceleration
    # of the frame origin, d/dt of its velocity J_lin v.
    np.testing.assert_allclose(drift, (Jp - Jm) @ v / (2 * h), atol=1e-6)


def test_com_and_its_jacobian(biped: Model, rng: np.random.Generator) -> None:
    q = random_q(biped, rng)
    c = biped.com(q)
    assert c.shape == (3,)
    # Independent route: the mass-weighted mean of link CoMs is not exposed, so check the zero pose by
    # symmetry (left and right legs mirror each other: c_y = 0) and the Jacobian by central differences.
    assert abs(biped.com(np.zeros(11))[1]) < 1e-12
    Jc = biped.com_jacobian(q)
    assert Jc.shape == (3, 11)
    h = 1e-6
    fd = np.column_stack([(biped.com(q + h * e) - biped.com(q - h * e)) / (2 * h) for e in np.eye(11)])
    np.testing.assert_allclose(Jc, fd, atol=1e-8)


def dh_standard(alpha: float, a: float, d: float, theta: float) -> np.ndarray:
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def dh_modified(alpha: float, a: float, d: float, theta: float) -> np.ndarray:
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_from_dh_equals_product_of_row_matrices(convention: str, rng: np.random.Generator) -> None:
    """eq. 2: ⁰Hₙ = ⁰H₁ ¹H₂ … for a random RRPR table, computed here row by row."""
    table = np.column_stack([rng.uniform(-1.5, 1.5, 4), rng.uniform(0, 0.5, 4), rng.uniform(0, 0.5, 4), rng.uniform(-1, 1, 4)])
    types = "RRPR"
    m = Model.from_dh(table, convention=convention, joint_types=types, names=["a", "b", "c", "d"])
    assert m.nq == 4 and m.joint_types[1:] == ["revolute", "revolute", "prismatic", "revolute"]
    row = dh_standard if convention == "standard" else dh_modified
    for _ in range(3):
        q = rng.uniform(-1, 1, 4)
        H = np.eye(4)
        poses = m.fk(q)
        for k, (name, t) in enumerate(zip("abcd", types)):
            alpha, a, d, theta = table[k]
            if t == "R":
                theta += q[k]
            else:
                d += q[k]
            H = H @ row(alpha, a, d, theta)
            np.testing.assert_allclose(poses[m.frame_id(f"{name}_link")], H, atol=1e-12)


def test_from_dh_options() -> None:
    base = np.eye(4)
    base[:3, 3] = [1.0, 2.0, 3.0]
    m = Model.from_dh(
        [[0.0, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]],
        convention="standard",
        lower=[-1.0, -2.0],
        upper=[1.0, 2.0],
        masses=[1.0, 2.0],
        coms=[[-0.5, 0.0, 0.0], [-0.5, 0.0, 0.0]],
        inertias=np.zeros((2, 3, 3)),
        name="arm",
        base=base,
    )
    assert m.name == "arm" and m.total_mass == pytest.approx(3.0)
    np.testing.assert_allclose(m.lower_limits, [-1.0, -2.0])
    # Point masses at the link midpoints: CoM x = 1 + (1·0.5 + 2·1.5)/3.
    np.testing.assert_allclose(m.com([0.0, 0.0]), [1.0 + 3.5 / 3.0, 2.0, 3.0], atol=1e-12)
    with pytest.raises(bd.InvalidParameter, match="base"):
        Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="standard", base=2 * np.eye(4))
    with pytest.raises(bd.SizeMismatch, match="table"):
        Model.from_dh([[0.0, 1.0, 0.0]], convention="standard")
    with pytest.raises(bd.SizeMismatch, match="joint_types"):
        Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="standard", joint_types="RR")


def test_with_gravity(biped: Model) -> None:
    g = biped.with_gravity([0.0, 0.0, -1.0])
    np.testing.assert_allclose(g.gravity, [0.0, 0.0, -1.0])
    np.testing.assert_allclose(biped.gravity, [0.0, 0.0, -9.80665])


def test_params_construction_and_validation() -> None:
    p = Biped11Params(l4=0.5, l9=0.5, name="long-thighs")
    assert p.l4 == 0.5 and p.name == "long-thighs"
    assert p.l5 == Biped11Params.human().l5
    q = p.replace(foot_length=0.3)
    assert q.foot_length == 0.3 and p.foot_length != 0.3
    with pytest.raises(bd.InvalidParameter, match="heel_to_ankle"):
        p.replace(heel_to_ankle=1.0)
    tall = Biped11Params.human(height=2.0, mass=80.0)
    short = Biped11Params.human(height=1.0, mass=80.0)
    assert tall.l4 == pytest.approx(2.0 * short.l4)
    assert tall.thigh.mass == pytest.approx(short.thigh.mass)
    m = tall.build()
    assert m.total_mass == pytest.approx(80.0)


def test_params_repr_round_trip() -> None:
    for p in (Biped11Params.human(1.62, 55.0), Biped11Params.servo_robot()):
        env = {"Biped11Params": Biped11Params, "Segment": Segment, "JointLimits": JointLimits,
               "Biped11Limits": Biped11Limits, "JointDrive": bd.JointDrive, "inf": math.inf}
        assert eval(repr(p), env) == p


def test_params_json_round_trip() -> None:
    for p in (Biped11Params.servo_robot(), Biped11Params.human(1.81, 77.7),
              Biped11Params(limits=Biped11Limits())):  # the last with infinite speed and effort limits
        assert Biped11Params.from_json(p.to_json()) == p


def test_limits_objects() -> None:
    l = Biped11Limits.paper([5.0] * 6, [2.0] * 6)
    assert l.knee.lower == 0.0 and l.knee.upper == pytest.approx(math.radians(140.0))
    assert l.knee.velocity == 5.0 and l.knee.effort == 2.0
    l2 = l.replace(knee=JointLimits(0.0, 1.0))
    assert l2.knee.upper == 1.0 and l2.hip_roll == l.hip_roll
    m = Biped11Params(limits=l2).build()
    assert m.upper_limits[3] == 1.0 and m.upper_limits[8] == 1.0
    with pytest.raises(bd.SizeMismatch):
        Biped11Limits.paper([1.0] * 5, [1.0] * 6)
    s = Segment(2.0, com=[0.0, 0.0, -0.1], inertia=(0.1, 0.1, 0.01))
    assert s.mass == 2.0 and s.com == (0.0, 0.0, -0.1)


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_from_dh_frame_names_are_unique_with_a_tool_frame(convention: str) -> None:
    """issue 10 item 10: a 2-row standard table named two frames 'joint1_link', and frame_poses() lost two."""
    table = np.array([[0.0, 0.3, 0.0, 0.0], [0.0, 0.2, 0.0, 0.0]])
    m = Model.from_dh(table, convention=convention)
    assert len(set(m.frame_names)) == m.nframes
    poses = m.frame_poses(np.zeros(2))
    assert len(poses) == m.nframes
    np.testing.assert_allclose(poses["tool"][:3, 3], [0.5, 0.0, 0.0], atol=1e-15)


# ------------------------------------------------------------------------------------------------------------
# Bindings only convert (issue 19 item 2): every entry point reports a NaN through the core's check, with the
# argument's name and the index of the entry at fault.

_Z = np.zeros(11)
_ENTRY_POINTS = {
    # name: (call, argument names in order; each is an 11-vector)
    "fk": (lambda m, q: m.fk(q), ("q",)),
    "joint_placements": (lambda m, q: m.joint_placements(q), ("q",)),
    "frame_placement": (lambda m, q: m.frame_placement(q, "left_sole"), ("q",)),
    "frame_jacobian": (lambda m, q: m.frame_jacobian(q, "left_sole", reference="world"), ("q",)),
    "frame_jacobian_dot_times_v": (
        lambda m, q, v: m.frame_jacobian_dot_times_v(q, v, "left_sole", reference="local"),
        ("q", "v"),
    ),
    "com": (lambda m, q: m.com(q), ("q",)),
    "com_jacobian": (lambda m, q: m.com_jacobian(q), ("q",)),
    "kinetic_energy": (lambda m, q, v: m.kinetic_energy(q, v), ("q", "v")),
    "potential_energy": (lambda m, q: m.potential_energy(q), ("q",)),
    "energy": (lambda m, q, v: m.energy(q, v), ("q", "v")),
    "mass_matrix": (lambda m, q: m.mass_matrix(q), ("q",)),
    "mass_matrix_derivatives": (lambda m, q: m.mass_matrix_derivatives(q), ("q",)),
    "mass_matrix_dot": (lambda m, q, v: m.mass_matrix_dot(q, v), ("q", "v")),
    "christoffel": (lambda m, q: m.christoffel(q), ("q",)),
    "coriolis_matrix": (lambda m, q, v: m.coriolis_matrix(q, v), ("q", "v")),
    "coriolis_matrix christoffel": (lambda m, q, v: m.coriolis_matrix(q, v, method="christoffel"), ("q", "v")),
    "gravity_torques": (lambda m, q: m.gravity_torques(q), ("q",)),
    "nonlinear_effects": (lambda m, q, v: m.nonlinear_effects(q, v), ("q", "v")),
    "rnea": (lambda m, q, v, a: m.rnea(q, v, a), ("q", "v", "a")),
    "aba": (lambda m, q, v, tau: m.aba(q, v, tau), ("q", "v", "tau")),
    "forward_dynamics cholesky": (
        lambda m, q, v, tau: m.forward_dynamics(q, v, tau, method="cholesky"),
        ("q", "v", "tau"),
    ),
    "eq26_torques": (lambda m, q, v, a: m.eq26_torques(q, v, a), ("q", "v", "a")),
    "integrate": (lambda m, q, v: m.integrate(q, v, 0.1), ("q", "v")),
    "difference": (lambda m, q0, q1: m.difference(q0, q1), ("q0", "q1")),
    "ik q0": (lambda m, q0: m.ik("left_sole", [0.0, 0.1, -0.8], q0), ("q0",)),
}


@pytest.mark.parametrize("entry", sorted(_ENTRY_POINTS))
def test_a_nan_is_reported_by_the_core_with_its_index(biped: Model, entry: str) -> None:
    call, args = _ENTRY_POINTS[entry]
    for k, bad in enumerate(args):
        index = 3 + 2 * k
        values = [_Z.copy() for _ in args]
        values[k][index] = np.nan
        with pytest.raises(bd.NonFinite) as e:
            call(biped, *values)
        # difference names both configurations "q" (the core's name for a configuration).
        assert e.value.what in (bad, "q"), (entry, bad, e.value.what)
        assert e.value.index == index, (entry, bad)
        assert math.isnan(e.value.value)


def test_a_nan_dt_a_target_or_a_base_is_reported_with_its_index(biped: Model) -> None:
    with pytest.raises(bd.NonFinite) as e:
        biped.integrate(_Z, _Z, float("inf"))
    assert (e.value.what, e.value.index) == ("dt", 0)
    target = np.eye(4)
    target[1, 3] = np.nan
    with pytest.raises(bd.NonFinite) as e:
        biped.ik("left_sole", target)
    assert (e.value.what, e.value.index) == ("target", 7)
    with pytest.raises(bd.NonFinite) as e:
        Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="modified", base=np.diag([1.0, 1.0, np.inf, 1.0]))
    assert (e.value.what, e.value.index) == ("base", 10)
    with pytest.raises(bd.InvalidParameter, match="not a rigid transform") as e2:
        Model.from_dh([[0.0, 1.0, 0.0, 0.0]], convention="modified", base=np.diag([2.0, 1.0, 1.0, 1.0]))
    assert e2.value.name == "base" and e2.value.value == 3.0


def test_parameter_checks_are_the_cores_and_name_the_field() -> None:
    with pytest.raises(bd.InvalidParameter) as e:
        Segment(inertia=[0.0, -1.0, 0.0])
    assert (e.value.name, e.value.value) == ("Segment.inertia[1]", -1.0)
    with pytest.raises(bd.InvalidParameter) as e:
        JointLimits(effort=-1.0)
    assert e.value.name == "JointLimits.effort"
    with pytest.raises(bd.InvalidParameter) as e:
        JointLimits(upper=float("nan"))
    assert e.value.name == "JointLimits.upper"
    with pytest.raises(bd.InvalidParameter) as e:
        Biped11Limits.paper([1.0] * 6, [1.0, 1.0, 1.0, -1.0, 1.0, 1.0])
    assert (e.value.name, e.value.value) == ("Biped11Limits.knee.effort", -1.0)
    text = Biped11Params.servo_robot().to_json().replace('"effort": 1.5', '"effort": -1.5', 1)
    with pytest.raises(bd.InvalidParameter) as e:
        Biped11Params.from_json(text)
    assert e.value.name.startswith("Biped11Params.limits.") and e.value.name.endswith(".effort")
    with pytest.raises(bd.SerdeError) as e3:
        Biped11Params.from_json("{")
    assert str(e3.value).startswith("serialisation: ") and e3.value.reason == str(e3.value)[len("serialisation: "):]


def test_from_dh_lenient_keeps_implausible_inertias_with_warnings() -> None:
    """Issue 20: a published table with a massless link carrying rotational inertia (Robotics Toolbox's
    Puma560, link 1: m = 0, I = diag(0, 0.35, 0)) is refused by default; ``strict=False`` keeps it as given,
    names the link in ``Model.warnings``, and its dynamics use the tensor (M = Izz about the joint axis)."""
    table = np.array([[0.0, 0.0, 0.0, 0.0]])
    inertias = np.diag([0.0, 0.0, 0.35]).reshape(1, 3, 3)
    with pytest.raises(bd.InvalidInertia):
        bd.Model.from_dh(table, convention="standard", masses=[0.0], inertias=inertias)
    m = bd.Model.from_dh(table, convention="standard", masses=[0.0], inertias=inertias, strict=False)
    assert len(m.warnings) == 1 and m.warnings[0].startswith("joint1_link")
    assert "massless" in m.warnings[0]
    assert m.mass_matrix([0.2])[0, 0] == 0.35
    # Still refused in lenient mode: values the algorithms cannot use.
    with pytest.raises(bd.InvalidInertia):
        bd.Model.from_dh(table, convention="standard", masses=[-1.0], strict=False)
    sound = bd.Model.from_dh(table, convention="standard", masses=[1.0], strict=False)
    assert sound.warnings == [] and bd.Model.biped11().warnings == []
