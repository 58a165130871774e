"""Joint drives (issue 20): armature, viscous and Coulomb friction, against Pinocchio and Robotics Toolbox.

* Pinocchio (``pin``): a URDF robot with ``<dynamics damping friction>`` and an armature set in Pinocchio's
  model and in bipedyn's (``Model.with_drives``; URDF has no armature tag): the damping and friction read
  from the URDF, M with armature (``crba``), inverse dynamics with armature (``rnea``) and forward dynamics
  (``aba``), to 1e-10 relative. Pinocchio's algorithms ignore damping and friction, as bipedyn's plain ones do.
* Robotics Toolbox for Python (``roboticstoolbox``): its D-H robots with the motor terms ``Jm, G, B, Tc``
  switched on (the published ones where a model has them, others chosen here; ``Tc`` made symmetric, the only
  Coulomb friction bipedyn represents): M with armature, ``rne`` with friction and the gravity load, to 1e-10
  relative. RTB's compiled ``rne`` is wrong when the first joint is prismatic (modified D-H always, standard
  D-H under a rotated base; see issue 20), so M and the torques are judged against ``rne_python`` there.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import bipedyn
from bipedyn import Model

REL = 1e-10


def assert_rel(actual: npt.ArrayLike, expected: npt.ArrayLike, what: str) -> None:
    a, e = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    scale = max(1.0, float(np.abs(e).max(initial=0.0)))
    err = float(np.abs(a - e).max(initial=0.0))
    assert err <= REL * scale, f"{what}: max |difference| {err:.3e} > {REL:.0e} · {scale:.3e}"


URDF = """<robot name="drives">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.02 0.01 0.1" rpy="0.1 0.2 0.3"/><mass value="2.0"/>
    <inertia ixx="0.03" iyy="0.04" izz="0.02" ixy="0.001" ixz="-0.002" iyz="0.0015"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.15 0 0.01" rpy="0 0 0"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.025" ixy="0" ixz="0.001" iyz="0"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0 0 -0.05" rpy="0 0 0"/><mass value="0.8"/>
    <inertia ixx="0.004" iyy="0.004" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.05 0.02 0" rpy="0.3 0 0"/><mass value="0.5"/>
    <inertia ixx="0.002" iyy="0.001" izz="0.0015" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><origin xyz="0 0 0.1" rpy="0 0 0"/><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="5"/>
    <dynamics damping="0.5" friction="0.2"/></joint>
  <joint name="j2" type="revolute"><origin xyz="0 0.05 0.2" rpy="1.5707963267948966 0 0"/><parent link="l1"/>
    <child link="l2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="5"/>
    <dynamics damping="0.3" friction="0.1"/></joint>
  <joint name="j3" type="prismatic"><origin xyz="0.3 0 0" rpy="0 0.4 0"/><parent link="l2"/><child link="l3"/>
    <axis xyz="1 0 0"/><limit lower="-0.2" upper="0.2" effort="100" velocity="1"/>
    <dynamics damping="4.0" friction="1.5"/></joint>
  <joint name="j4" type="revolute"><origin xyz="0.1 0 0.05" rpy="0 0 0.7"/><parent link="l2"/><child link="l4"/>
    <axis xyz="0.6 0 0.8"/><limit lower="-3" upper="3" effort="20" velocity="5"/></joint>
</robot>
"""


def test_drives_in_python_are_the_cores() -> None:
    m = Model.from_urdf(URDF)
    np.testing.assert_array_equal(m.damping, [0.5, 0.3, 4.0, 0.0])
    np.testing.assert_array_equal(m.friction, [0.2, 0.1, 1.5, 0.0])
    np.testing.assert_array_equal(m.armature, np.zeros(4))
    ja = np.array([0.3, 0.2, 1.0, 0.05])
    md = m.with_drives(armature=ja)
    np.testing.assert_array_equal(md.armature, ja)
    np.testing.assert_array_equal(md.damping, m.damping)
    q, v, a = np.array([0.3, -0.5, 0.1, 1.2]), np.array([0.4, 0.0, -0.3, 1.0]), np.array([1.0, -2.0, 0.5, 0.3])
    # Armature: a diagonal of M and Jₐ q̈ in rnea; friction only in the _with_friction functions.
    assert_rel(md.mass_matrix(q) - m.mass_matrix(q), np.diag(ja), "M")
    assert_rel(md.rnea(q, v, a) - m.rnea(q, v, a), ja * a, "rnea")
    f = md.damping * v + md.friction * np.sign(v)
    assert_rel(md.friction_torques(v), f, "friction sign")
    assert_rel(md.rnea_with_friction(q, v, a), md.rnea(q, v, a) + f, "rnea_with_friction")
    ft = md.friction_torques(v, coulomb="tanh", epsilon=0.05)
    assert_rel(ft, md.damping * v + md.friction * np.tanh(v / 0.05), "friction tanh")
    tau = md.rnea(q, v, a) + ft
    assert_rel(md.aba_with_friction(q, v, tau, epsilon=0.05), a, "aba_with_friction")
    # Typed errors.
    with pytest.raises(bipedyn.InvalidParameter):
        m.with_drives(armature=[-1.0, 0.0, 0.0, 0.0])
    with pytest.raises(bipedyn.SizeMismatch):
        m.with_drives(damping=[1.0])
    with pytest.raises(bipedyn.InvalidParameter):
        md.aba_with_friction(q, v, tau, epsilon=0.0)
    with pytest.raises(bipedyn.BipedynError):
        md.friction_torques(v, coulomb="tanh")
    with pytest.raises(bipedyn.BipedynError):
        md.friction_torques(v, coulomb="viscous")


def test_servo_preset_has_its_estimated_drives() -> None:
    p = bipedyn.Biped11Params.servo_robot()
    m = Model.biped11(p)
    np.testing.assert_allclose(m.armature, np.full(11, 200.0**2 * 2e-7), rtol=1e-15)
    assert np.all(m.friction > 0) and np.all(m.damping > 0)
    assert p.drive.gear_ratio == 200.0 and p.drive.motor_velocity_limit == pytest.approx(5.2 * 200.0)
    assert np.all(Model.biped11().armature == 0.0)
    assert bipedyn.Biped11Params().drive == bipedyn.JointDrive()
    # A preset with other drives, through the parameters (repr and JSON round trips).
    d = bipedyn.JointDrive(armature=0.01, damping=0.02, friction=0.03, gear_ratio=100.0)
    q = p.replace(drive=d)
    assert q.drive == d and q.name.endswith("-custom")
    np.testing.assert_array_equal(q.build().armature, np.full(11, 0.01))
    assert eval(repr(d), {"JointDrive": bipedyn.JointDrive, "inf": float("inf")}) == d
    assert bipedyn.Biped11Params.from_json(q.to_json()) == q
    with pytest.raises(bipedyn.InvalidParameter):
        bipedyn.JointDrive(damping=-1.0)
    with pytest.raises(bipedyn.InvalidParameter):
        bipedyn.JointDrive(gear_ratio=0.0)
    with pytest.raises(TypeError):
        p.replace(drive=0.5)


def test_from_dh_takes_drives() -> None:
    table = [[0.0, 0.3, 0.0, 0.0], [np.pi / 2, 0.2, 0.1, 0.0]]
    m = Model.from_dh(
        table, convention="standard", armature=[0.1, 0.2], damping=[1.0, 2.0], friction=[0.5, 0.0],
        gear_ratio=[100.0, 50.0], masses=[1.0, 1.0],
    )
    np.testing.assert_array_equal(m.armature, [0.1, 0.2])
    np.testing.assert_array_equal(m.damping, [1.0, 2.0])
    np.testing.assert_array_equal(m.friction, [0.5, 0.0])
    with pytest.raises(bipedyn.InvalidParameter):
        Model.from_dh(table, convention="standard", gear_ratio=[0.0, 1.0])
    with pytest.raises(bipedyn.SizeMismatch):
        Model.from_dh(table, convention="standard", armature=[0.1])


# ---- Pinocchio -------------------------------------------------------------------------------------------


def test_armature_and_friction_against_pinocchio() -> None:
    pin = pytest.importorskip("pinocchio")
    pm = pin.buildModelFromXML(URDF)
    pm.gravity.linear = np.array([0.0, 0.0, -9.80665])
    assert list(pm.names)[1:] == ["j1", "j2", "j3", "j4"]
    ours = Model.from_urdf(URDF)
    assert ours.dof_names == ["j1", "j2", "j3", "j4"]
    # Pinocchio reads the same <dynamics> values.
    np.testing.assert_array_equal(ours.damping, pm.damping)
    np.testing.assert_array_equal(ours.friction, pm.friction)
    ja = np.array([0.3, 0.2, 1.0, 0.05])
    pm.armature = ja
    ours = ours.with_drives(armature=ja)
    pd = pm.createData()
    rng = np.random.default_rng(20)
    for _ in range(20):
        q = rng.uniform(-1.0, 1.0, 4) * np.array([3.0, 3.0, 0.2, 3.0])
        v, a, tau = rng.uniform(-2.0, 2.0, 4), rng.uniform(-3.0, 3.0, 4), rng.uniform(-5.0, 5.0, 4)
        m_pin = pin.crba(pm, pd, q)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        assert_rel(ours.mass_matrix(q), m_pin, "M with armature")
        assert_rel(ours.rnea(q, v, a), pin.rnea(pm, pd, q, v, a), "rnea with armature")
        assert_rel(ours.aba(q, v, tau), pin.aba(pm, pd, q, v, tau), "aba with armature")
        assert_rel(ours.gravity_torques(q), pin.computeGeneralizedGravity(pm, pd, q), "gravity")
        # Friction on top of Pinocchio's rigid-body-plus-armature torques, with Pinocchio's damping/friction.
        with_f = pin.rnea(pm, pd, q, v, a) + pm.damping * v + pm.friction * np.sign(v)
        assert_rel(ours.rnea_with_friction(q, v, a), with_f, "rnea with friction")


# ---- Robotics Toolbox ------------------------------------------------------------------------------------

# Published models bipedyn's strict checks refuse: built with ``strict=False`` (the lenient mode), which keeps
# their inertias as given and lists the links in ``Model.warnings``.
LENIENT = {"Puma560", "Stanford", "UR10", "P8"}
@pytest.fixture(scope="module")
def rtb() -> Iterator[Any]:
    """Robotics Toolbox, or a skip. It imports ``matplotlib.pyplot``, after which `bipedyn.plot` draws on
    pyplot-managed figures (Jupyter's case); the figure tests after this module expect a script without
    pyplot, so pyplot is closed and forgotten again at the end of the module."""
    had_pyplot = "matplotlib.pyplot" in sys.modules
    yield pytest.importorskip("roboticstoolbox")
    if not had_pyplot and "matplotlib.pyplot" in sys.modules:
        import matplotlib.pyplot as plt

        plt.close("all")
        del sys.modules["matplotlib.pyplot"]


# Refused in both modes: the bounds protect the algorithms from overflow.
REFUSED = {
    "IRB140": "link 2's centre of mass at (198290, 9730, 92430) m (a units slip in RTB's data), beyond MAX_LENGTH",
}


def _rtb_robots(rtb: Any) -> list[str]:
    import inspect

    return sorted(n for n in dir(rtb.models.DH) if not n.startswith("_") and inspect.isclass(getattr(rtb.models.DH, n)))


def _switch_drives_on(robot: object) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Motor terms on every link (the published ones kept where a model has a motor, Tc made symmetric); the
    joint-side armature, damping, friction and |G| bipedyn gets."""
    links = robot.links  # type: ignore[attr-defined]
    ja, b, tc, g = [], [], [], []
    for k, link in enumerate(links):
        published = bool(link.Jm)
        jm = float(link.Jm) if published else 2e-4 * (k + 1)
        # RTB's default G is 1 (no gear); a model without a motor gets a gear here.
        gr = float(link.G) if published else (-1.0) ** k * (50.0 + 10.0 * k)
        bm = float(link.B) if link.B else 1e-3 * (k + 1)
        tcm = float(np.abs(link.Tc).max()) if np.any(link.Tc) else 0.02 * (k + 1)
        link.Jm, link.G, link.B, link.Tc = jm, gr, bm, np.array([tcm, -tcm])
        ja.append(gr * gr * jm)
        b.append(gr * gr * bm)
        tc.append(abs(gr) * tcm)
        g.append(abs(gr))
    return np.array(ja), np.array(b), np.array(tc), np.array(g)


def _ours(
    robot: object, ja: np.ndarray, b: np.ndarray, tc: np.ndarray, g: np.ndarray, tool: npt.ArrayLike | None = None,
    strict: bool = True,
) -> Model:
    links = robot.links  # type: ignore[attr-defined]
    table, types, masses, coms, inertias = [], [], [], [], []
    for link in links:
        if link.isprismatic:
            table.append([link.alpha, link.a, link.offset, link.theta])
            types.append("P")
        else:
            table.append([link.alpha, link.a, link.d, link.offset])
            types.append("R")
        masses.append(link.m)
        coms.append(np.asarray(link.r, dtype=float).reshape(3))
        inertias.append(np.asarray(link.I, dtype=float).reshape(3, 3))
    return Model.from_dh(
        np.array(table), convention="modified" if robot.mdh else "standard",  # type: ignore[attr-defined]
        joint_types="".join(types), masses=masses, coms=np.array(coms), inertias=np.array(inertias),
        base=np.asarray(robot.base.A),  # type: ignore[attr-defined]
        armature=ja, damping=b, friction=tc, gear_ratio=g,
        flip=[bool(link.isflip) for link in links], tool=tool, strict=strict,
    )


def _check_against_rtb(robot: object, ours: Model, name: str) -> None:
    """M with armature, gravity and ``rne`` with friction of ``robot`` (RTB) against ``ours``, to 1e-10."""
    n = robot.n  # type: ignore[attr-defined]
    # RTB's compiled rne is wrong with a prismatic first joint (see the module docs): its pure-Python one.
    prismatic_first = bool(robot.links[0].isprismatic)  # type: ignore[attr-defined]
    rne = robot.rne_python if prismatic_first else robot.rne  # type: ignore[attr-defined]
    rng = np.random.default_rng(sum(map(ord, name)))
    for trial in range(5):
        q = rng.uniform(-1.0, 1.0, n)
        qd = rng.uniform(-1.0, 1.0, n)
        if trial == 0:
            qd[0] = 0.0  # a joint at rest: the centre of the Coulomb set
        qdd = rng.uniform(-1.0, 1.0, n)
        zero = np.zeros(n)
        if prismatic_first:
            m_rtb = np.column_stack([rne(q, zero, np.eye(n)[k], gravity=[0.0, 0.0, 0.0]) for k in range(n)])
            g_rtb = rne(q, zero, zero)
        else:
            m_rtb = robot.inertia(q)  # type: ignore[attr-defined]
            g_rtb = robot.gravload(q)  # type: ignore[attr-defined]
        assert_rel(ours.mass_matrix(q), m_rtb, f"{name} M with armature")
        assert_rel(ours.gravity_torques(q), g_rtb, f"{name} gravity")
        assert_rel(ours.rnea_with_friction(q, qd, qdd), rne(q, qd, qdd), f"{name} rne with friction")


@pytest.mark.parametrize("name", ["AL5D", "Ball", "Baxter", "Cobra600", "Coil", "Hyper", "Hyper3d", "IRB140",
                                  "Jaco", "KR5", "LWR4", "Mico", "Orion5", "P8", "Panda", "Planar2", "Planar3",
                                  "Puma560", "Sawyer", "Stanford", "TwoLink", "UR10", "UR3", "UR5"])
def test_drives_against_robotics_toolbox(rtb: Any, name: str) -> None:
    assert name in _rtb_robots(rtb)
    robot = getattr(rtb.models.DH, name)()
    robot.gravity = [0.0, 0.0, -9.80665]
    ja, b, tc, g = _switch_drives_on(robot)
    if name in REFUSED:
        with pytest.raises(bipedyn.BipedynError):
            _ours(robot, ja, b, tc, g, strict=False)
        pytest.skip(f"{name}: refused by bipedyn in both modes: {REFUSED[name]}")
    if name in LENIENT:
        with pytest.raises(bipedyn.InvalidInertia):
            _ours(robot, ja, b, tc, g)
        ours = _ours(robot, ja, b, tc, g, strict=False)
        assert ours.warnings and all(":" in w for w in ours.warnings), ours.warnings
    else:
        ours = _ours(robot, ja, b, tc, g)
        assert ours.warnings == []
    np.testing.assert_array_equal(ours.armature, ja)
    _check_against_rtb(robot, ours, name)


def _prismatic_first_robots(rtb: Any) -> list[tuple[str, object]]:
    """Two chains with masses whose first joint slides: modified D-H, and standard D-H under a rotated base —
    where RTB's compiled ``rne`` goes wrong."""
    from spatialmath import SE3 as RtbSE3

    def inertial(link: object, k: int) -> object:
        link.m = 1.0 + 0.5 * k  # type: ignore[attr-defined]
        link.r = [0.05 * (k + 1), -0.02, 0.03]  # type: ignore[attr-defined]
        link.I = np.diag([0.02, 0.03, 0.04]) * (k + 1)  # type: ignore[attr-defined]
        return link

    mdh = rtb.DHRobot(
        [
            inertial(rtb.PrismaticMDH(alpha=0.0, a=0.0, theta=0.3, offset=0.1, qlim=[-1, 1]), 0),
            inertial(rtb.RevoluteMDH(alpha=np.pi / 2, a=0.2, d=0.1), 1),
            inertial(rtb.RevoluteMDH(alpha=0.0, a=0.3, d=0.0, offset=0.2), 2),
        ],
        name="prismatic_first_mdh",
    )
    std = rtb.DHRobot(
        [
            inertial(rtb.PrismaticDH(alpha=np.pi / 2, a=0.1, theta=0.2, qlim=[-1, 1]), 0),
            inertial(rtb.RevoluteDH(alpha=-np.pi / 2, a=0.25, d=0.05), 1),
            inertial(rtb.RevoluteDH(alpha=0.0, a=0.2, d=0.0), 2),
        ],
        name="prismatic_first_std",
        base=RtbSE3.Rx(0.4) * RtbSE3.Ry(-0.3),
    )
    return [("prismatic_first_mdh", mdh), ("prismatic_first_std", std)]


def test_drives_against_robotics_toolbox_prismatic_first(rtb: Any) -> None:
    for name, robot in _prismatic_first_robots(rtb):
        robot.gravity = [0.0, 0.0, -9.80665]  # type: ignore[attr-defined]
        ja, b, tc, g = _switch_drives_on(robot)
        _check_against_rtb(robot, _ours(robot, ja, b, tc, g), name)


# ---- Documented conventions (issue 20's last bullets) ----------------------------------------------------


def test_default_gravity_and_the_two_coriolis_matrices() -> None:
    m = Model.biped11(bipedyn.Biped11Params.servo_robot())
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -9.80665])
    np.testing.assert_array_equal(Model.from_urdf(URDF).gravity, [0.0, 0.0, -9.80665])
    rng = np.random.default_rng(7)
    q, v = rng.uniform(-0.5, 0.5, 11), rng.uniform(-1.0, 1.0, 11)
    cs, cc = m.coriolis_matrix(q, v, method="spatial"), m.coriolis_matrix(q, v, method="christoffel")
    ddot = m.mass_matrix_dot(q, v)
    assert_rel(cs @ v, cc @ v, "C q̇")
    for c in (cs, cc):
        n = ddot - 2.0 * c
        assert_rel(n, -n.T, "Ḋ − 2C skew")
    assert np.abs(cs - cc).max() > 1e-6 * np.abs(cc).max()  # not the same matrix


def test_ik_default_seed_is_inside_the_limits() -> None:
    # A prismatic joint whose range excludes 0 (as Stanford's): the default seed is the middle of it.
    m = Model.from_dh(
        [[0.0, 0.0, 0.0, 0.0], [np.pi / 2, 0.0, 0.0, 0.0], [0.0, 0.3, 0.0, 0.0]], convention="standard",
        joint_types="RPR", lower=[-3.0, 0.2, -3.0], upper=[3.0, 0.8, 3.0],
    )
    np.testing.assert_array_equal(m.neutral(), np.zeros(3))
    target = m.frame_placement(np.array([0.4, 0.5, -0.3]), "tool")[:3, 3]
    r = m.ik("tool", target, max_restarts=0, respect_limits=False, max_iterations=1, max_step=0.05)
    # One step of at most 0.05 from the middle of the range, without clamping: the slide is near 0.5, not 0.
    assert 0.44 < r.q[1] < 0.56


def test_flip_and_tool_against_robotics_toolbox(rtb: Any) -> None:
    """Forward kinematics of every RTB D-H robot (Jaco and Mico have flipped joints) with a tool transform:
    our ``tool`` frame against ``fkine``, to 1e-12."""
    from spatialmath import SE3 as RtbSE3

    flipped = 0
    for name in _rtb_robots(rtb):
        if name in REFUSED:
            continue
        robot = getattr(rtb.models.DH, name)()
        robot.tool = RtbSE3.Rx(0.3) * RtbSE3.Trans(0.01, -0.02, 0.12)
        flipped += sum(bool(link.isflip) for link in robot.links)
        ja, b, tc, g = _switch_drives_on(robot)
        ours = _ours(robot, ja, b, tc, g, tool=np.asarray(robot.tool.A), strict=name not in LENIENT)
        rng = np.random.default_rng(sum(map(ord, name)))
        for _ in range(5):
            q = rng.uniform(-1.0, 1.0, robot.n)
            expected = np.asarray(robot.fkine(q).A)
            assert np.abs(ours.frame_placement(q, "tool") - expected).max() <= 1e-12 * max(1.0, np.abs(expected).max())
    assert flipped >= 2  # Jaco's and Mico's first joints
