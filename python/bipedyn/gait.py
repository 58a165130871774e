"""Walking-pattern planning for the 11-DOF biped (section VI.A of the paper).

The plan (footsteps, ZMP reference, CoM by cart-table preview control, swing-foot trajectories, joint angles by
the closed-form leg IK, the full multibody ZMP and joint torques) is computed in Rust; this module only
forwards the parameters.

    >>> import bipedyn as bd
    >>> walk = bd.gait.plan(steps=2)
    >>> walk.q.shape[1], walk.torso.shape[1:], walk.zmp.shape[1]
    (11, (4, 4), 2)
    >>> bool(walk.min_margin >= walk.params.zmp_margin)
    True
"""

from __future__ import annotations

from typing import Any

from ._errors import ArgumentTypeError
from ._native import Biped11Params, StreamingPlanner, WalkParams, WalkResult, plan_walk

__all__ = ["WalkParams", "WalkResult", "StreamingPlanner", "plan", "SUPPORT_NAMES"]

#: The meaning of the codes in ``WalkResult.support``.
SUPPORT_NAMES = ("double", "left", "right")


def plan(biped: Biped11Params | None = None, params: WalkParams | None = None,
         **walk_params: Any) -> WalkResult:
    """Plans a walk of biped11 built from ``biped`` (default: the human preset) and checks it under the ZMP
    criterion.

    Parameters
    ----------
    biped : Biped11Params, optional
        The robot; default ``Biped11Params()`` (a 1.75 m, 70 kg human).
    params : WalkParams, optional
        Complete walking parameters (then ``biped`` must be left out: the parameters carry their biped).
    **walk_params
        Otherwise, fields of `WalkParams` to change from the biped's defaults (``step_length``, ``steps``,
        ``step_period``, ``preview={"horizon": 1.2}``, …).

    Returns
    -------
    WalkResult
        N samples: ``t`` (N,), ``support`` (N,) int8 (0 double, 1 left, 2 right), ``q``/``qd``/``qdd``
        (N, 11), ``torso``/``left_sole``/``right_sole`` (N, 4, 4), ``com``/``com_ref`` (N, 3),
        ``zmp``/``zmp_ref``/``cart_zmp`` (N, 2), ``zmp_margin`` (N,), ``min_margin``, ``min_margin_time``,
        ``torque`` (N, 11), ``support_polygons`` (the distinct (k, 2) polygons, one per support stretch),
        ``support_polygon_index`` (N,) int64 (each sample's polygon), ``support_polygon(i)``, ``footsteps``
        (list of dicts), ``limit_violations`` (list of dicts), ``servo`` (`TorqueProfile`).

    Raises
    ------
    InvalidParameter
        A parameter the biped cannot walk with (the message names it, e.g. ``WalkParams.step_length``).
    Unstable
        The full-model ZMP comes closer than ``zmp_margin`` to the edge of the support polygon (``time`` says
        when).
    """
    if params is not None:
        if biped is not None:
            raise ArgumentTypeError("give either params or biped, not both (WalkParams carries its biped)")
        if walk_params:
            params = params.replace(**walk_params)
    else:
        params = WalkParams(biped, **walk_params)
    return plan_walk(params)
