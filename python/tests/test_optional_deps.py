"""The `plot` extra (matplotlib, Pillow, tqdm): without it ``import bipedyn`` and the numerics work, and a
figure, the demo or a progress bar raises ``bipedyn.MissingDependency`` naming ``pip install 'bipedyn[plot]'``.

Each check runs in a fresh interpreter whose import system refuses the three packages (a ``sys.meta_path``
finder), so that the test needs no second environment."""

from __future__ import annotations

import pickle
import subprocess
import sys
import textwrap

import bipedyn as bd
from bipedyn import _errors

_BLOCKER = """
import importlib.abc, sys

class _Blocker(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("matplotlib", "PIL", "tqdm"):
            raise ModuleNotFoundError(f"No module named {name!r} (blocked by the test)", name=name)
        return None

sys.meta_path.insert(0, _Blocker())
"""


def _run_without_plot(body: str) -> subprocess.CompletedProcess[str]:
    script = _BLOCKER + textwrap.dedent(body)
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)


def test_numerics_without_the_plot_extra() -> None:
    out = _run_without_plot(
        """
        import numpy as np
        import bipedyn as bd
        m = bd.Model.biped11()
        assert m.sole_poses(np.zeros(11)).shape == (2, 4, 4)
        g = bd.Biped.paper_slope().fixed_point()
        assert g.stability == "stable", g.stability
        assert round(float(g.x[0]), 4) == 0.2002
        w = bd.SimplestWalker()
        x = w.fixed_point().x
        assert w.stride_batch(np.array([x, x])).x.shape[0] == 2
        assert not any(k.split(".")[0] in ("matplotlib", "PIL", "tqdm") for k in sys.modules)
        print("ok")
        """
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.strip() == "ok"


def test_plot_demo_and_progress_without_the_plot_extra() -> None:
    out = _run_without_plot(
        """
        import numpy as np
        import bipedyn as bd

        def expect_missing(package, call):
            try:
                call()
            except bd.MissingDependency as e:
                assert isinstance(e, bd.BipedynError) and isinstance(e, ImportError)
                assert e.package == package and e.extra == "plot", (e.package, e.extra)
                assert "pip install 'bipedyn[plot]'" in str(e), str(e)
                assert package in str(e), str(e)
            else:
                raise AssertionError(f"no MissingDependency for {package}")

        def plot_call():
            import bipedyn.plot
            bipedyn.plot.biped3d(bd.Model.biped11())

        def demo_call():
            from bipedyn.__main__ import main
            import tempfile
            main(["demo", "--fast", "--out", tempfile.mkdtemp()])

        def progress_call():
            w = bd.SimplestWalker()
            x = w.fixed_point().x
            w.stride_batch(np.array([x, x]), progress=True)

        expect_missing("matplotlib", plot_call)
        expect_missing("matplotlib", demo_call)
        expect_missing("tqdm", progress_call)
        print("ok")
        """
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.strip() == "ok"


def test_missing_dependency_error() -> None:
    e = _errors.missing_dependency("matplotlib")
    assert isinstance(e, bd.MissingDependency) and isinstance(e, bd.BipedynError) and isinstance(e, ImportError)
    assert str(e) == "matplotlib is not installed: pip install 'bipedyn[plot]'"
    assert (e.name, e.package, e.extra) == ("matplotlib", "matplotlib", "plot")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is bd.MissingDependency and str(back) == str(e)
    assert (back.package, back.extra) == ("matplotlib", "plot")
