"""bipedyn's contact simulator against MuJoCo on the same models and initial states (issue 13, item 3).

bipedyn's contact is hard (velocity-level time-stepper, penetration ≤ 10 µm); MuJoCo's is soft (a
spring-damper per contact, `solref`). The MuJoCo models here use the time constant `SOLREF_TIMECONST` = 4 ms
(4 time steps, MuJoCo's recommended minimum of 2 respected) instead of the default 20 ms, so that its resting
penetration (≈ g·timeconst², a fraction of a mm) and its impact transients stay small; the elliptic friction
cone (bipedyn's cone is circular), condim 3, the Euler integrator (implicit joint damping), joint limits off
(bipedyn's simulator has none) and the same gravity. The biped comes from bipedyn's URDF export with the sole
collision boxes (`biped11_urdf_with_soles`); MuJoCo puts a free joint on its root (URDF has none) and bounds the
mass of the massless servo brackets below by 1e-9 kg (it refuses massless moving bodies).

Bounds (stated in the docs of `bipedyn_sim::contact`): (a) standing, Σ normal forces = m g within 0.5 % in both
and the soles' shares within 1 %; (b) tip-over, fall times within 2 %; (c) a box dropped flat: both touch
down at the free-fall time (± 2 ms); resting penetration ≤ 11 µm in bipedyn, ≤ 1 mm in MuJoCo; bipedyn rests one
step after the impact (restitution 0), MuJoCo's soft contact rebounds (≈ 13 % of the impact speed) and rests
within that rebound's flight time 2 v/g + 0.03 s of bipedyn. MuJoCo is stepped at 0.2 ms (`MJ_SUBSTEPS`), bipedyn at
1 ms: at 1 ms MuJoCo's soft friction lets the toes creep during the tip-over.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import bipedyn as bd

mujoco = pytest.importorskip("mujoco", reason="mujoco is not installed (pip install mujoco)")

G = 9.80665
DT = 1e-3
# MuJoCo's step: at 1 ms its soft friction lets the pivoting toes creep (7 cm over the tip-over, which then ends
# 9 % early); at 0.2 ms the creep is 3 mm and its fall time within 0.3 % of bipedyn's at 1 ms.
MJ_SUBSTEPS = 5
MU = 1.0
SOLREF_TIMECONST = 0.004
STIFFNESS = 2000.0  # N·m/rad, the joint springs that hold the posture in both simulators
DAMPING = 50.0  # N·m·s/rad


def _mj_options(m: Any) -> None:
    m.opt.timestep = DT / MJ_SUBSTEPS
    m.opt.gravity[:] = (0.0, 0.0, -G)
    m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    m.geom_friction[:, 0] = MU
    m.geom_condim[:] = 3
    m.geom_solref[:, 0] = SOLREF_TIMECONST
    m.geom_solref[:, 1] = 1.0


def mj_biped(params: bd.Biped11Params) -> Any:
    spec = mujoco.MjSpec.from_string(bd._native.biped11_urdf_with_soles(params, thickness=0.02))
    spec.compiler.boundmass = 1e-9
    spec.compiler.boundinertia = 1e-12
    spec.worldbody.first_body().add_freejoint()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[20.0, 20.0, 0.1])
    m = spec.compile()
    _mj_options(m)
    m.jnt_limited[:] = 0
    return m


def to_mujoco(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """bipedyn's free-flyer `[x, y, z, qx, qy, qz, qw]`, body twist `[v, ω]` → MuJoCo's `[x, y, z, qw, qx, qy,
    qz]`, `[world linear velocity, body angular velocity]`."""
    qpos = np.concatenate([q[:3], [q[6]], q[3:6], q[7:]])
    x, y, z, w = q[3:7]
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    qvel = np.concatenate([r @ v[:3], v[3:6], v[6:]])
    return qpos, qvel


def hold(sim: bd.ContactSimulator, m: Any, q: np.ndarray) -> None:
    """The same joint springs in both: bipedyn's implicit ones, MuJoCo's joint stiffness and damping."""
    sim.set_joint_spring(STIFFNESS, DAMPING, reference=q)
    m.jnt_stiffness[1:] = STIFFNESS
    m.dof_damping[6:] = DAMPING
    m.qpos_spring[:] = to_mujoco(q, np.zeros(len(q) - 1))[0]


def mj_sole_forces(m: Any, d: Any) -> tuple[float, float]:
    """Σ normal contact force on the left and right foot bodies (N)."""
    left = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "left_ankle_roll_link")
    right = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "right_ankle_roll_link")
    f6 = np.zeros(6)
    out = {left: 0.0, right: 0.0}
    for i in range(d.ncon):
        c = d.contact[i]
        mujoco.mj_contactForce(m, d, i, f6)
        for g in (c.geom1, c.geom2):
            b = int(m.geom_bodyid[g])
            if b in out:
                out[b] += f6[0]
    return out[left], out[right]


def standing(params: bd.Biped11Params) -> tuple[bd.ContactSimulator, Any, Any, np.ndarray]:
    sim = bd.ContactSimulator(params, dt=DT, friction=MU)
    q = sim.q
    m = mj_biped(params)
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = to_mujoco(q, sim.v)
    hold(sim, m, q)
    return sim, m, d, q


def test_standing_still_forces_sum_to_weight_and_the_soles_share_it_alike() -> None:
    params = bd.Biped11Params()
    sim, m, d, _ = standing(params)
    mass = float(m.body_subtreemass[1])
    sim.step(1000)
    mujoco.mj_step(m, d, nstep=1000 * MJ_SUBSTEPS)
    names = sim.contact_names
    fn = sim.normal_forces()
    bl = sum(f for n, f in zip(names, fn) if n.startswith("left_sole"))
    br = sum(f for n, f in zip(names, fn) if n.startswith("right_sole"))
    ml, mr = mj_sole_forces(m, d)
    mg = mass * G
    assert bl + br == pytest.approx(mg, rel=5e-3)
    assert ml + mr == pytest.approx(mg, rel=5e-3)
    assert abs(bl / (bl + br) - ml / (ml + mr)) <= 0.01
    # bipedyn's hard contact: no penetration beyond the slop; MuJoCo's soft one sinks a little.
    assert -sim.distances().min() <= 1.1e-5


def fall_time(params: bd.Biped11Params, margin: float) -> tuple[float, float]:
    """Both simulators from the same pose: standing stiff, the whole body turned forward about the toe line
    by `margin` (rad) past the angle that puts the centre of mass above the toes; released at rest. The fall
    time is when the torso origin comes down to 60 % of its standing height."""
    sim, m, d, q = standing(params)
    h0 = q[2]
    com = sim.momentum()[2]
    toe = params.foot_length - params.heel_to_ankle
    theta = math.atan2(toe - com[0], com[2]) + margin
    # Rotate the standing pose by theta about y through the toe line (x = toe, z = 0).
    c, s = math.cos(theta), math.sin(theta)
    root = np.array([q[0] - toe, q[2]])
    xz = np.array([c * root[0] + s * root[1], -s * root[0] + c * root[1]])
    q1 = q.copy()
    q1[0], q1[2] = toe + xz[0], xz[1]
    q1[3:7] = [0.0, math.sin(theta / 2), 0.0, math.cos(theta / 2)]
    v0 = np.zeros(len(q) - 1)
    sim.set_state(q1, v0)
    d.qpos[:], d.qvel[:] = to_mujoco(q1, v0)
    mujoco.mj_forward(m, d)
    t_bd = t_mj = math.nan
    for k in range(1, 3000):
        sim.step(1)
        mujoco.mj_step(m, d, nstep=MJ_SUBSTEPS)
        if math.isnan(t_bd) and sim.q[2] < 0.6 * h0:
            t_bd = k * DT
        if math.isnan(t_mj) and d.qpos[2] < 0.6 * h0:
            t_mj = k * DT
        if not (math.isnan(t_bd) or math.isnan(t_mj)):
            break
    return t_bd, t_mj


def rigid_fall_time(params: bd.Biped11Params, margin: float) -> float:
    """A third route: the biped as one rigid body pivoting on its toe line (an inverted pendulum with the
    composite inertia of the standing pose, from the free-flyer block of the mass matrix), integrated finely."""
    sim = bd.ContactSimulator(params)
    q = sim.q
    mm = sim.model.mass_matrix(q)
    mass = mm[0, 0]
    com = sim.momentum()[2]
    cb = com - q[:3]
    i_com = mm[3:6, 3:6] - mass * (cb @ cb * np.eye(3) - np.outer(cb, cb))
    toe = params.foot_length - params.heel_to_ankle
    r = math.hypot(com[0] - toe, com[2])
    i_pivot = i_com[1, 1] + mass * r * r
    th_c = math.atan2(toe - com[0], com[2])
    th, w, t, h = th_c + margin, 0.0, 0.0, 1e-5
    while True:
        w += h * mass * G * r * math.sin(th - th_c) / i_pivot
        th += h * w
        t += h
        if -math.sin(th) * (q[0] - toe) + math.cos(th) * q[2] < 0.6 * q[2]:
            return t


def test_a_tip_over_from_a_leaning_pose_takes_the_same_time() -> None:
    t_bd, t_mj = fall_time(bd.Biped11Params(), 0.05)
    assert 0.2 < t_bd < 3.0, t_bd
    assert t_bd == pytest.approx(t_mj, rel=0.02)
    # Stiff joints: nearly the rigid pendulum (the joint springs deflect by ≈ 0.03 rad under the load).
    assert t_bd == pytest.approx(rigid_fall_time(bd.Biped11Params(), 0.05), rel=0.02)


def mj_box(mass: float, size: tuple[float, float, float], z: float) -> Any:
    hx, hy, hz = (0.5 * s for s in size)
    xml = f"""
    <mujoco>
      <worldbody>
        <geom type="plane" size="20 20 0.1"/>
        <body name="box" pos="0 0 {z}">
          <freejoint/>
          <geom type="box" size="{hx} {hy} {hz}" mass="{mass}"/>
        </body>
      </worldbody>
    </mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    _mj_options(m)
    return m


def test_a_box_dropped_on_the_floor_rests_alike() -> None:
    mass, size, drop = 5.0, (0.4, 0.3, 0.2), 0.3
    z0 = 0.5 * size[2] + drop
    sim = bd.ContactSimulator.box(mass, size, dt=DT, friction=MU)
    q = np.array([0.0, 0.0, z0, 0.0, 0.0, 0.0, 1.0])
    sim.set_state(q, np.zeros(6))
    m = mj_box(mass, size, z0)
    d = mujoco.MjData(m)
    assert m.body_inertia[1] == pytest.approx(
        [mass * (size[1] ** 2 + size[2] ** 2) / 12, mass * (size[0] ** 2 + size[2] ** 2) / 12,
         mass * (size[0] ** 2 + size[1] ** 2) / 12]
    )
    rest_bd = rest_mj = touch_bd = touch_mj = math.nan
    v_up_bd = v_up_mj = 0.0
    for k in range(1, 1500):
        sim.step(1)
        mujoco.mj_step(m, d, nstep=MJ_SUBSTEPS)
        t = k * DT
        if math.isnan(touch_bd) and sim.normal_forces().sum() > 0:
            touch_bd = t
        if math.isnan(touch_mj) and d.ncon > 0:
            touch_mj = t
        if not math.isnan(touch_bd):
            v_up_bd = max(v_up_bd, float(sim.v[2]))
        if not math.isnan(touch_mj):
            v_up_mj = max(v_up_mj, float(d.qvel[2]))
        still_bd = np.abs(sim.v).max() < 1e-3
        still_mj = np.abs(d.qvel).max() < 1e-3
        rest_bd = (rest_bd if not math.isnan(rest_bd) else t) if still_bd and t > 0.1 else math.nan
        rest_mj = (rest_mj if not math.isnan(rest_mj) else t) if still_mj and t > 0.1 else math.nan
    pen_bd = 0.5 * size[2] - sim.q[2]
    pen_mj = 0.5 * size[2] - d.qpos[2]
    t_fall = math.sqrt(2 * drop / G)
    # Both touch down at the free-fall time.
    assert abs(touch_bd - t_fall) <= 2 * DT and abs(touch_mj - t_fall) <= 2 * DT, (touch_bd, touch_mj, t_fall)
    # bipedyn: plastic impact (restitution 0), at rest one step after touching down.
    assert v_up_bd <= 1e-9
    assert abs(rest_bd - t_fall) <= 3 * DT, (rest_bd, t_fall)
    # MuJoCo's soft contact (critically damped reference, nonlinear impedance) rebounds a little
    # (measured: 0.32 m/s from 2.4 m/s); the rest times then differ by that rebound's flight 2 v/g and the
    # soft contact's settling (a few time constants): the stated bound is 2 v/g + 0.03 s.
    assert v_up_mj < 0.2 * math.sqrt(2 * G * drop), v_up_mj
    assert abs(rest_bd - rest_mj) <= 2 * v_up_mj / G + 0.03, (rest_bd, rest_mj, v_up_mj)
    # Resting penetration: bipedyn within its slop (10 µm) + 1 µm, MuJoCo's soft contact within 1 mm.
    assert -1e-9 <= pen_bd <= 1.1e-5
    assert 0.0 < pen_mj <= 1e-3
    # Both carry the weight at rest.
    assert sim.normal_forces().sum() == pytest.approx(mass * G, rel=1e-6)
