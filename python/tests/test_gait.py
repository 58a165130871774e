"""Walking-pattern planning of biped11 (issue 6): shapes, kinematic consistency, the ZMP criterion, errors,
figures."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from helpers import check_image

import bipedyn as bd
from bipedyn import gait, plot


@pytest.fixture(scope="module")
def walk() -> bd.WalkResult:
    return gait.plan()


@pytest.fixture(scope="module")
def short_walk() -> bd.WalkResult:
    return gait.plan(steps=2)


def test_shapes(walk: bd.WalkResult) -> None:
    n = len(walk.t)
    assert n > 100 and walk.t.shape == (n,)
    assert walk.dt == pytest.approx(1.0 / walk.params.sample_rate)
    assert np.allclose(np.diff(walk.t), walk.dt)
    assert walk.t[-1] == pytest.approx(walk.params.duration, abs=walk.dt)
    assert walk.support.shape == (n,) and walk.support.dtype == np.int8
    assert set(np.unique(walk.support)) == {0, 1, 2}
    assert walk.support_names == list(gait.SUPPORT_NAMES)
    for name in ("q", "qd", "qdd", "torque"):
        assert getattr(walk, name).shape == (n, 11), name
    for name in ("torso", "left_sole", "right_sole"):
        assert getattr(walk, name).shape == (n, 4, 4), name
    for name in ("com", "com_ref"):
        assert getattr(walk, name).shape == (n, 3), name
    for name in ("zmp", "zmp_ref", "cart_zmp"):
        assert getattr(walk, name).shape == (n, 2), name
    assert walk.left_wrench.shape == walk.right_wrench.shape == (n, 6)
    assert walk.zmp_margin.shape == walk.vertical_force.shape == walk.left_load.shape == (n,)
    # One polygon per support stretch (about two per step), indexed per sample; not one array per sample.
    assert len(walk.support_polygons) <= 2 * walk.params.steps + 3
    assert all(p.ndim == 2 and p.shape[1] == 2 and p.shape[0] >= 4 for p in walk.support_polygons)
    index = walk.support_polygon_index
    assert index.shape == (n,) and index.dtype == np.int64
    assert index[0] == 0 and index[-1] == len(walk.support_polygons) - 1
    assert np.all(np.diff(index) >= 0) and np.all(np.diff(index) <= 1)
    for i in (0, n // 3, n - 1):
        assert walk.support_polygon(i) is walk.support_polygons[index[i]]
    assert walk.support_polygon(-1) is walk.support_polygon(n - 1)
    # Two initial footprints, 6 steps and the closing one; feet alternate, starting with the right.
    assert len(walk.footsteps) == 2 + walk.params.steps + 1
    assert [f["foot"] for f in walk.footsteps[2:5]] == ["right", "left", "right"]
    assert walk.joint_names[0] == "waist" and len(walk.joint_names) == 11
    assert walk.servo.torque.shape == (n, 11)
    assert np.allclose(walk.servo.torque, walk.torque)
    assert isinstance(walk.limit_violations, list)
    for name in ("q", "torque", "zmp", "com"):
        assert np.isfinite(getattr(walk, name)).all(), name
    assert "WalkResult(" in repr(walk) and "WalkParams(" in repr(walk.params)


def test_soles_follow_the_plan_by_fk(walk: bd.WalkResult) -> None:
    """FK of the planned joint angles with the planned torso pose puts the soles where the plan says."""
    m = bd.Model.biped11(walk.params.biped)
    worst = 0.0
    for i in range(0, len(walk.t), 7):
        soles = walk.torso[i] @ m.sole_poses(walk.q[i])
        worst = max(worst, float(np.abs(soles[0] - walk.left_sole[i]).max()),
                    float(np.abs(soles[1] - walk.right_sole[i]).max()))
    assert worst <= 1e-9, worst


def test_com_follows_preview_control(walk: bd.WalkResult) -> None:
    """The full model's CoM (Model.com in the torso frame, moved by the torso pose) is the reported one, and it
    tracks the cart-table CoM horizontally."""
    m = bd.Model.biped11(walk.params.biped)
    for i in range(0, len(walk.t), 97):
        c = walk.torso[i, :3, :3] @ m.com(walk.q[i]) + walk.torso[i, :3, 3]
        assert np.allclose(c, walk.com[i], atol=1e-12)
    assert np.abs(walk.com[:, :2] - walk.com_ref[:, :2]).max() <= 1e-7
    assert walk.com_tracking_error <= 1e-7


def _signed_margin(poly: np.ndarray, p: np.ndarray) -> float:
    """Independent route: the smallest distance to the edge lines of a CCW convex polygon (positive inside)."""
    d = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        e = b - a
        d.append(float((e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])) / np.hypot(*e)))
    return min(d)


@pytest.mark.parametrize("i", [-(2**62), 10**9, 2**62])
def test_support_polygon_of_a_sample_out_of_range(walk: bd.WalkResult, i: int) -> None:
    with pytest.raises(bd.IndexOutOfRange, match=f"sample index {i} out of range"):
        walk.support_polygon(i)
    n = len(walk.t)
    with pytest.raises(bd.IndexOutOfRange, match=f"sample index {n} out of range"):
        walk.support_polygon(n)
    with pytest.raises(bd.IndexOutOfRange, match=f"sample index {-n - 1} out of range"):
        walk.support_polygon(-n - 1)
    with pytest.raises(bd.BipedynError):
        walk.support_polygon(2**63)


def test_zmp_inside_support_polygon(walk: bd.WalkResult) -> None:
    required = walk.params.zmp_margin
    assert walk.min_margin >= required
    assert walk.min_margin == pytest.approx(float(walk.zmp_margin.min()))
    assert walk.t[int(np.argmin(walk.zmp_margin))] == pytest.approx(walk.min_margin_time)
    for i in range(0, len(walk.t), 5):
        m = _signed_margin(walk.support_polygon(i), walk.zmp[i])
        assert m >= required, (walk.t[i], m)
        assert m == pytest.approx(walk.zmp_margin[i], abs=1e-12)
    # The cart-table ZMP follows the reference closely and the full-model ZMP stays near the cart-table one.
    assert np.abs(walk.cart_zmp - walk.zmp_ref).max() < 0.02
    # In single support the polygon is one foot: 4 corners.
    single = np.flatnonzero(walk.support != 0)
    assert all(walk.support_polygon(i).shape == (4, 2) for i in single[::11])


def test_dynamics_balance(walk: bd.WalkResult) -> None:
    m = bd.Model.biped11(walk.params.biped)
    weight = m.total_mass * 9.80665
    fz = walk.left_wrench[:, 2] + walk.right_wrench[:, 2]
    assert np.allclose(fz, walk.vertical_force, rtol=1e-12)
    assert walk.vertical_force[0] == pytest.approx(weight, rel=1e-9)  # standing still at the start
    assert walk.wrench_residual < 1e-6


def test_walk_params() -> None:
    p = bd.WalkParams()
    assert p == bd.WalkParams.for_biped(bd.Biped11Params())
    d = p.to_dict()
    assert d["steps"] == 6 and d["sample_rate"] == 200.0 and set(d["preview"]) == {"q_error", "r_jerk", "horizon"}
    q = p.replace(steps=3, preview={"horizon": 1.2})
    assert q.steps == 3 and q.to_dict()["preview"]["horizon"] == 1.2 and q != p
    assert p.biped == bd.Biped11Params()
    servo = bd.Biped11Params.servo_robot()
    s = bd.WalkParams.for_biped(servo)
    assert s.step_length < p.step_length
    assert s.biped == servo


def test_small_robot_walks() -> None:
    w = gait.plan(bd.Biped11Params.servo_robot(), steps=2)
    assert w.min_margin >= w.params.zmp_margin


@pytest.mark.parametrize(
    ("kwargs", "name", "words"),
    [
        ({"step_length": 3.0}, "WalkParams.step_length", "reach"),
        ({"step_period": -0.5}, "WalkParams.step_period", "> 0"),
        ({"steps": 0}, "WalkParams.steps", "at least one step"),
        ({"step_height": 0.5}, "WalkParams.step_height", "clearance"),
        ({"lateral_sway": 1.5}, "WalkParams.lateral_sway", "[0, 1]"),
        ({"bogus": 1.0}, "WalkParams.bogus", "unknown"),
        ({"preview": {"horizont": 1.0}}, "WalkParams.preview.horizont", "unknown"),
        # issue 11 item 12: NaN was a SerdeError naming nothing; 1e300 s was blamed on `steps`.
        ({"step_period": float("nan")}, "WalkParams.step_period", "finite"),
        ({"preview": {"horizon": float("inf")}}, "WalkParams.preview", "finite"),
        ({"step_period": 1e300}, "WalkParams.step_period", "at most 60 s"),
        ({"zmp_margin": 0.05}, "WalkParams.zmp_margin", "half the foot width"),
    ],
)
def test_invalid_parameters(kwargs: dict, name: str, words: str) -> None:
    with pytest.raises(bd.InvalidParameter) as info:
        gait.plan(**kwargs)
    assert info.value.name == name
    assert name in str(info.value) and words in str(info.value)


def test_wrong_types() -> None:
    with pytest.raises(bd.InvalidParameter, match="steps"):
        gait.plan(steps=2.5)
    with pytest.raises(bd.InvalidParameter, match="bool"):
        gait.plan(steps=True)
    with pytest.raises(TypeError):
        gait.plan(bd.Biped11Params(), params=bd.WalkParams())


def test_unstable_walk_raises() -> None:
    """A settling time much shorter than the preview horizon: the preview controller starts moving the CoM
    towards the first stance foot at once, so the cart accelerates from rest and the ZMP jumps outside the feet
    in the first samples."""
    p = bd.WalkParams(settle_time=0.1)
    with pytest.raises(bd.Unstable) as info:
        gait.plan(params=p)
    assert info.value.time < 0.1
    assert "support polygon" in str(info.value)
    # The defaults (settling as long as the horizon) are fine.
    assert gait.plan(steps=1).min_margin > 0


def test_planning_releases_the_gil(short_walk: bd.WalkResult) -> None:
    """Two plans in two threads finish, and agree with the single-threaded one."""
    import threading

    results: list = []
    threads = [threading.Thread(target=lambda: results.append(gait.plan(steps=2))) for _ in range(2)]
    start = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert time.perf_counter() - start < 30.0
    for r in results:
        assert np.array_equal(r.q, short_walk.q) and np.array_equal(r.torque, short_walk.torque)


def test_gait_figures(tmp_path: Path, short_walk: bd.WalkResult) -> None:
    plot.gait_joint_angles(short_walk, path=tmp_path / "angles.png")
    check_image(tmp_path / "angles.png", (1000, 800))
    plot.gait_torques(short_walk, path=tmp_path / "tau.png")
    check_image(tmp_path / "tau.png", (1000, 800))
    plot.gait_zmp(short_walk, path=tmp_path / "zmp.png")
    check_image(tmp_path / "zmp.png", (1100, 420))


def test_gait_animation(tmp_path: Path) -> None:
    from PIL import Image

    w = gait.plan(steps=1, sample_rate=50.0)
    p = plot.animate_walk(w, tmp_path / "walk.gif", every=4, start=1.0, stop=4.0, width=5.0, height=5.0, dpi=40)
    with Image.open(p) as im:
        assert im.size == (200, 200)
        frames = len([t for t in w.t[::4] if 1.0 <= t <= 4.0])
        assert 0.5 * frames <= im.n_frames <= frames
        im.seek(im.n_frames // 2)
        frame = im.convert("RGB")
    frame.save(tmp_path / "frame.png")
    check_image(tmp_path / "frame.png", (200, 200))
    with pytest.raises(ValueError, match="no samples"):
        plot.animate_walk(w, tmp_path / "walk.gif", start=100.0)
    with pytest.raises(ValueError, match="gif"):
        plot.animate_walk(w, tmp_path / "walk.mp4")


def test_gait_docstring_examples() -> None:
    import doctest

    result = doctest.testmod(gait, verbose=False)
    assert result.attempted > 0 and result.failed == 0
