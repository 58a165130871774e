"""One 1 ms contact step of biped11 standing on both soles: bipedyn's `ContactSimulator.step` against MuJoCo's
`mj_step` on the same model (bipedyn's URDF export with the sole collision boxes), in the same run. Both loop
natively (`step(n)`, `mj_step(..., nstep=n)`), so Python's call overhead is not measured. Prints the medians
and the ratio bipedyn / MuJoCo (target ≤ 1.0). Needs `mujoco` (pip install mujoco).

MuJoCo's settings are those of `python/tests/test_contact_mujoco.py`: Euler, elliptic cone, condim 3, solref
time constant 4 ms; its default Newton solver. bipedyn's are its defaults (PGS, tolerance 1e-9, ≤ 100 sweeps).
"""

from __future__ import annotations

import statistics
import time

import mujoco
import numpy as np

import bipedyn as bd

DT = 1e-3
N = 2000


def mujoco_biped(params: bd.Biped11Params, q: np.ndarray) -> tuple[mujoco.MjModel, mujoco.MjData]:
    spec = mujoco.MjSpec.from_string(bd._native.biped11_urdf_with_soles(params, thickness=0.02))
    spec.compiler.boundmass = 1e-9
    spec.compiler.boundinertia = 1e-12
    spec.worldbody.first_body().add_freejoint()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[20.0, 20.0, 0.1])
    m = spec.compile()
    m.opt.timestep = DT
    m.opt.gravity[:] = (0.0, 0.0, -9.80665)
    m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    m.geom_friction[:, 0] = 1.0
    m.geom_condim[:] = 3
    m.geom_solref[:, 0] = 0.004
    m.jnt_limited[:] = 0
    m.jnt_stiffness[1:] = 2000.0
    m.dof_damping[6:] = 50.0
    qpos = np.concatenate([q[:3], [q[6]], q[3:6], q[7:]])
    m.qpos_spring[:] = qpos
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    return m, d


def per_step(f, repeat: int = 7) -> float:
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        runs.append((time.perf_counter() - t0) / N)
    return statistics.median(runs)


def main() -> None:
    params = bd.Biped11Params()
    sim = bd.ContactSimulator(params, dt=DT, friction=1.0)
    q = sim.q
    sim.set_joint_spring(2000.0, 50.0, reference=q)
    m, d = mujoco_biped(params, q)
    # Settle both, then check that both stand on both soles.
    sim.step(500)
    mujoco.mj_step(m, d, nstep=500)
    active = sim.solver_report()[0]
    assert active == 8 and d.ncon >= 8, (active, d.ncon)
    t_bd = per_step(lambda: sim.step(N))
    t_mj = per_step(lambda: mujoco.mj_step(m, d, nstep=N))
    print(f"biped11, both soles in contact, dt = {DT * 1e3:g} ms ({active} bipedyn contacts, {d.ncon} MuJoCo contacts)")
    print("| simulator | one step (µs) |")
    print("|---|---|")
    print(f"| bipedyn ContactSimulator.step | {t_bd * 1e6:.2f} |")
    print(f"| MuJoCo {mujoco.__version__} mj_step | {t_mj * 1e6:.2f} |")
    print(f"ratio bipedyn / MuJoCo = {t_bd / t_mj:.2f} (target ≤ 1.0)")


if __name__ == "__main__":
    main()
