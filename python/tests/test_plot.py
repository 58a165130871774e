"""Figures: each file exists, has the expected pixel size and is not blank."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
from helpers import check_image

import bipedyn as bd
from bipedyn import plot


def test_import_bipedyn_does_not_import_matplotlib() -> None:
    import subprocess

    code = "import sys, bipedyn; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_biped3d(tmp_path: Path, biped: bd.Model) -> None:
    fig = plot.biped3d(biped, path=tmp_path / "fig2.png")
    check_image(tmp_path / "fig2.png", (700, 800))
    assert fig.axes, "no axes"
    q = np.radians([10, 5, -30, 50, -20, -5, 0, 10, 5, 0, 0])
    plot.biped3d(biped, q, frames=False, path=tmp_path / "pose.png")
    check_image(tmp_path / "pose.png", (700, 800))


def test_biped3d_any_model(tmp_path: Path) -> None:
    arm = bd.Model.from_dh([[0.0, 1.0, 0.0, 0.0], [np.pi / 2, 0.5, 0.0, 0.0]], convention="standard")
    plot.biped3d(arm, [0.3, 0.2], title="arm", path=tmp_path / "arm.png")
    check_image(tmp_path / "arm.png", (700, 800))


def test_biped3d_on_given_axes(tmp_path: Path, biped: bd.Model) -> None:
    fig = plot.new_figure(10.0, 5.0, 80)
    ax1 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    plot.biped3d(biped, ax=ax1)
    plot.biped3d(bd.Biped11Params.servo_robot().build(), ax=ax2, labels=False)
    plot.save(fig, tmp_path / "two.png")
    check_image(tmp_path / "two.png", (800, 400))


def _sim(fast_walker: bd.Walker, steps: int = 2) -> bd.Simulation:
    g = fast_walker.fixed_point()
    return fast_walker.simulate(g.x, steps, dt=0.2)


def test_walker_figures(tmp_path: Path) -> None:
    for name, w in (("slope", bd.Biped.paper_slope()), ("flat", bd.Biped.paper_flat_ground()),
                    ("rimless", bd.RimlessWheel())):
        sim = _sim(w)
        plot.stance_swing(sim, path=tmp_path / f"angles_{name}.png")
        check_image(tmp_path / f"angles_{name}.png", (800, 450))
        plot.walking_pattern(sim, path=tmp_path / f"pattern_{name}.png")
        check_image(tmp_path / f"pattern_{name}.png", (1000, 400))


def test_animation_gif(tmp_path: Path) -> None:
    from PIL import Image

    sim = _sim(bd.Biped.paper_flat_ground())
    p = plot.animate(sim, tmp_path / "walk.gif", fps=10, width=4.0, height=2.5, dpi=50)
    with Image.open(p) as im:
        assert im.size == (200, 125)
        distinct = len(np.unique(sim.t))  # impacts are recorded twice; one frame per distinct time
        assert 0.8 * distinct <= im.n_frames <= distinct  # Pillow merges identical consecutive frames
        im.seek(im.n_frames // 2)
        frame = im.convert("RGB")
    frame.save(tmp_path / "frame.png")
    check_image(tmp_path / "frame.png", (200, 125))


def test_animation_formats(tmp_path: Path) -> None:
    import pytest

    sim = _sim(bd.SimplestWalker())
    with pytest.raises(ValueError, match="unsupported"):
        plot.animate(sim, tmp_path / "walk.avi")
    if not plot.ffmpeg_available():
        with pytest.raises(RuntimeError, match="ffmpeg"):
            plot.animate(sim, tmp_path / "walk.mp4")


def test_analysis_figures(tmp_path: Path, biped: bd.Model) -> None:
    w = bd.SimplestWalker()
    d = w.bifurcation_diagram(np.linspace(0.009, 0.017, 25), transient=100, record=16)
    b = w.continuation(w.fixed_point().x, 0.016, 6)
    plot.bifurcation(d, b, path=tmp_path / "bif.png")
    check_image(tmp_path / "bif.png", (800, 650))
    plot.bifurcation(d, path=tmp_path / "bif1.png")
    check_image(tmp_path / "bif1.png", (800, 450))
    g = w.fixed_point()
    plot.eigenvalues(g, more=[bd.Biped.paper_flat_ground().fixed_point()], labels=["a", "b"], path=tmp_path / "ev.png")
    check_image(tmp_path / "ev.png", (550, 550))
    t = np.linspace(0, 1, 30)
    q = 0.3 * np.outer(np.sin(2 * np.pi * t), np.ones(11)) + np.where(np.arange(11) % 5 == 3, 0.5, 0.0)
    prof = biped.torque_profile(t, q)
    plot.joint_trajectories(prof, q, path=tmp_path / "tau.png")
    check_image(tmp_path / "tau.png", (900, 650))


# ---------------------------------------------------------------------------------------------------------------
# What the figures say (issue 10 item 14): legends, labels at the right places, units, no impact jumps drawn.


def _legend(a: Any) -> Any:
    leg = a.get_legend()
    assert leg is not None, "no legend"
    return leg


def _texts(fig: Any) -> list[str]:
    out = [t.get_text() for t in fig.texts]
    for a in fig.axes:
        out += [t.get_text() for t in a.texts]
        out += [a.get_xlabel(), a.get_ylabel(), a.get_title()]
        if hasattr(a, "get_zlabel"):
            out.append(a.get_zlabel())
        leg = a.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
            out.append(leg.get_title().get_text())
    return out


def test_biped3d_legend_and_joint_labels_at_their_joints(biped: bd.Model) -> None:
    q = np.radians([0, 0, -20, 40, -20, 0, 0, -10, 10, 0, 0])
    fig = plot.biped3d(biped, q)
    a = fig.axes[0]
    legend = [t.get_text() for t in _legend(a).get_texts()]
    for axis in "xyz":
        assert any(f"frame {axis} axis" in t for t in legend), legend
    joints = biped.joint_placements(q)[:, :3, 3]
    extent = float(np.ptp(joints, axis=0).max())
    labelled: dict[int, np.ndarray] = {}
    for t in a.texts:
        x, y = t.get_position()
        z = t.get_position_3d()[2]  # type: ignore[attr-defined]
        for word in t.get_text().split():
            assert word.startswith("θ"), word
            labelled[int(word[1:])] = np.array([x, y, z])
    assert sorted(labelled) == list(range(1, 12))
    for j, p in labelled.items():
        # Each label next to its own joint: closer to it than to any joint at another place.
        d = np.linalg.norm(joints - p, axis=1)
        assert d[j] < 0.2 * extent, (j, d[j])
        others = [d[k] for k in range(1, len(joints)) if np.linalg.norm(joints[k] - joints[j]) > 1e-6]
        assert d[j] < min(others), (j, d[j], min(others))
    # θ8 (right hip pitch) was drawn at the tip of its z axis, on the torso origin.
    assert np.linalg.norm(labelled[8] - joints[0]) > np.linalg.norm(labelled[8] - joints[8])


def test_stance_swing_breaks_lines_at_impacts_and_says_units() -> None:
    w = bd.Biped.paper_slope()
    sim = w.simulate(w.fixed_point().x, 3, dt=0.1)
    impacts = int((np.diff(sim.t) == 0.0).sum())
    assert impacts >= 2
    fig = plot.stance_swing(sim)
    a = fig.axes[0]
    lines = [ln for ln in a.get_lines() if "angle" in str(ln.get_label())]
    assert len(lines) == 2
    for ln in lines:
        x = np.asarray(ln.get_xdata(), dtype=float)
        y = np.asarray(ln.get_ydata(), dtype=float)
        assert int(np.isnan(y).sum()) == impacts
        # No drawn segment is vertical: consecutive finite samples never share a time.
        ok = np.isfinite(y[:-1]) & np.isfinite(y[1:])
        assert (np.diff(x)[ok] > 0).all()
    texts = _texts(fig)
    assert "time (units of √(l/g))" in texts
    assert any("relative to the stance leg" in t for t in texts)
    # The legend is off the data: outside the axes box.
    fig.canvas.draw()
    box = _legend(a).get_window_extent()
    assert box.y0 >= a.get_window_extent().y1 - 1


def test_walking_pattern_legend_one_cycle() -> None:
    w = bd.Biped.paper_flat_ground()
    sim = w.simulate(w.fixed_point().x, 4, dt=0.05)
    fig = plot.walking_pattern(sim)
    texts = _texts(fig)
    assert "height (leg lengths)" in texts
    assert {"leg 1", "leg 2", "hip path"} <= set(texts)
    assert any("(light)" in t for t in texts) and any("(dark)" in t for t in texts)
    # The stick figures span one step cycle: their times lie between two consecutive heel strikes.
    times = [float(t.split("=")[1].split()[0]) for t in texts if t.startswith("t = ")]
    strikes = np.asarray(sim.step_t)
    assert len(times) == 2 and times[0] < times[1]
    # (the legend shows the times to 0.01: the last figure is the one at the heel strike itself)
    assert ((strikes > times[0] + 0.005) & (strikes < times[1] - 0.005)).sum() == 0


def test_eigenvalue_multiplicity_is_shown() -> None:
    g = bd.Biped.paper_slope().fixed_point()
    zeros = int((np.abs(g.eigenvalues) < 1e-3).sum())
    assert zeros == 2
    fig = plot.eigenvalues(g)
    assert f"×{zeros}" in [t.get_text() for t in fig.axes[0].texts]


def test_bifurcation_marks_the_fall() -> None:
    w = bd.SimplestWalker()
    gam = np.linspace(0.009, 0.0195, 60)  # each column starts from the previous one's state
    d = w.bifurcation_diagram(gam, transient=100, record=16)
    fell = [f is not None for f in d.fell]
    assert any(fell) and not all(fell)
    fig = plot.bifurcation(d)
    a = fig.axes[0]
    assert "the walker falls (no gait)" in [t.get_text() for t in _legend(a).get_texts()]
    spans = [p for p in a.patches if p.get_label() == "the walker falls (no gait)"]
    assert len(spans) == 1
    # The span starts between the last standing column and the first falling one.
    first_fall = float(gam[fell.index(True)])
    span: Any = spans[0]  # a Rectangle (matplotlib >= 3.9) or a Polygon
    x0 = float(span.get_x()) if hasattr(span, "get_x") else float(np.asarray(span.get_xy())[:, 0].min())
    assert float(gam[fell.index(True) - 1]) < x0 <= first_fall


def test_gait_figures_legends_signs_waist_panel() -> None:
    w = bd.gait.plan(steps=1, sample_rate=50.0)
    for fig, word in ((plot.gait_torques(w), "torque"), (plot.gait_joint_angles(w), "angle")):
        fig.canvas.draw()
        legs, waist = fig.axes[0], fig.axes[2]
        assert waist.get_position().height < 0.4 * legs.get_position().height
        leg_box = legs.get_window_extent()
        assert _legend(legs).get_window_extent().x0 >= leg_box.x1 - 1  # right of the data
        note = " ".join(t.get_text() for t in fig.texts)
        assert "positive" in note and "knee = flexion" in note, note
        assert any(word in t for t in _texts(fig))


def test_figures_show_with_pyplot(tmp_path: Path) -> None:
    """With pyplot in use (Jupyter, IPython) a figure is pyplot's: fig.show() works; without, no pyplot."""
    import subprocess

    code = (
        "import warnings, matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt\n"
        "import bipedyn as bd; from bipedyn import plot\n"
        "fig = plot.eigenvalues(bd.SimplestWalker().fixed_point())\n"
        "with warnings.catch_warnings():\n"
        "    warnings.simplefilter('ignore')  # Agg: 'non-interactive, cannot be shown'\n"
        "    fig.show()\n"
        "assert fig.number in plt.get_fignums()\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
    code2 = ("import sys, bipedyn as bd; from bipedyn import plot\n"
             "plot.eigenvalues(bd.SimplestWalker().fixed_point())\n"
             "print('matplotlib.pyplot' in sys.modules)\n")
    out2 = subprocess.run([sys.executable, "-c", code2], capture_output=True, text=True, cwd=tmp_path)
    assert out2.stdout.strip() == "False", out2.stderr


def test_gait_gif_default_size_readable(tmp_path: Path) -> None:
    from PIL import Image

    w = bd.gait.plan(steps=1, sample_rate=50.0)
    p = plot.animate_walk(w, tmp_path / "walk.gif", every=25)
    with Image.open(p) as im:
        assert min(im.size) >= 600, im.size
