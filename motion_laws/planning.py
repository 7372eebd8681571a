"""Vectorised phase-duration solvers of the time-optimal bang-bang laws.

Every time-optimal rest-to-rest bang-bang law of order ``n`` is a step of height
``D`` passed through a cascade of ``n`` moving averages (box filters of unit
area) of widths ``w_1 >= w_2 >= ...`` (see docs/theory.md, §4):

* bang-bang acceleration (``n = 2``): ``w_1 = D/v``, ``w_2 = v/a``;
* jerk-limited, double S (``n = 3``): ``w_3 = a/j`` as well;
* snap-limited (``n = 4``): ``w_4 = j/s`` as well;

with ``v, a, j, s`` the peaks actually reached. The move lasts
``T_f = sum(w_k)``. The solvers here take numpy arrays of distances and limits
(broadcast together) and return a :class:`CascadePlan` holding the widths, so
thousands of moves are planned in one call.
"""

from __future__ import annotations

import numpy as np

from ._cascade import TINY, ArrayOps, CascadePlan, ScalarOps, broadcast, plain_scalars
from ._snap import plan_snap_cascade
from ._snap_optimal import SnapPlan, plan_snap_limited
from ._validation import check_distance, check_limit, check_optional_limit

__all__ = [
    "CascadePlan",
    "SnapPlan",
    "plan_bang_bang_acceleration",
    "plan_jerk_limited",
    "plan_snap_cascade",
    "plan_snap_limited",
]


# The closed forms below are written once over the operations of
# :class:`~motion_laws._cascade.ArrayOps` (any batch) and
# :class:`~motion_laws._cascade.ScalarOps` (one move given as plain numbers).


def _scalar_plan(distance: float, widths: list[float]) -> CascadePlan:
    return CascadePlan(distance=np.array(float(distance)), widths=np.array(widths))


def _bang_bang_widths(dist, a, v_lim, ops):  # arrays with ArrayOps, floats with ScalarOps
    """Widths ``(D/v, v/a)`` of the time-optimal trapezoid (``dist = |D|``)."""
    v = ops.minimum(v_lim, ops.sqrt(a * dist))
    w1 = dist / ops.maximum(v, TINY)
    w2 = v / a
    return [w1, w2]


def _jerk_widths(dist, a, j, v_lim, ops):  # arrays with ArrayOps, floats with ScalarOps
    """Widths ``(D/v, v/a, a/j)`` of the time-optimal double S (``dist = |D|``)."""
    t_j = a / j
    v_a = ops.minimum(v_lim, 2.0 * dist / (t_j + ops.sqrt(t_j * t_j + 4.0 * dist / a)))
    reaches_a = v_a >= a * t_j
    v, w2, w3 = v_a, v_a / a, t_j
    if not ops.all(reaches_a):  # the triangular acceleration, where the limit is not reached
        w_tri = ops.minimum(ops.cbrt(dist / (2.0 * j)), ops.sqrt(v_lim / j))
        v_tri = j * w_tri * w_tri
        if ops.any(reaches_a):
            v = ops.where(reaches_a, v_a, v_tri)
            w2 = ops.where(reaches_a, w2, w_tri)
            w3 = ops.where(reaches_a, t_j, w_tri)
        else:
            v, w2, w3 = v_tri, w_tri, w_tri
    w1 = dist / ops.maximum(v, TINY)
    return [w1, w2, w3]


def bang_bang_widths(dist: float, a: float, v_lim: float) -> list[float]:
    """Widths of :func:`plan_bang_bang_acceleration` for one move given as floats.

    ``[|D|, a_max, v_lim]`` as :func:`~motion_laws._cascade.plain_scalars` returns them;
    all zero for a zero distance. The same operations as the planner's scalar path.
    """
    return _bang_bang_widths(dist, a, v_lim, ScalarOps) if dist > 0 else [0.0, 0.0]


def jerk_widths(dist: float, a: float, j: float, v_lim: float) -> list[float]:
    """Widths of :func:`plan_jerk_limited` for one move given as floats.

    ``[|D|, a_max, j_max, v_lim]`` as :func:`~motion_laws._cascade.plain_scalars`
    returns them; all zero for a zero distance. The same operations as the planner's
    scalar path.
    """
    return _jerk_widths(dist, a, j, v_lim, ScalarOps) if dist > 0 else [0.0, 0.0, 0.0]


def plan_bang_bang_acceleration(
    distance: np.ndarray | float,
    *,
    a_max: np.ndarray | float,
    v_max: np.ndarray | float | None = None,
) -> CascadePlan:
    """Time-optimal trapezoidal-velocity moves (bang-bang of acceleration).

    Parameters
    ----------
    distance : array_like
        Signed distances (m).
    a_max : array_like
        Acceleration limits (m/s^2), > 0.
    v_max : array_like or None
        Velocity limits (m/s), > 0; ``None`` for no limit.

    Returns
    -------
    CascadePlan
        Widths ``(D/v, v/a_max)`` with ``v = min(v_max, sqrt(a_max |D|))``.

    Notes
    -----
    The velocity limit is reached when ``|D| >= v_max^2 / a_max``; otherwise the
    velocity profile is a triangle (``w_1 = w_2``). Paper eqs. 7-9.
    """
    scalars = plain_scalars(distance, (a_max,), v_max)
    if scalars is not None:
        return _scalar_plan(float(distance), bang_bang_widths(*scalars))
    d, a_arr, v_arr = broadcast(
        distance=check_distance("distance", distance),
        a_max=check_limit("a_max", a_max),
        v_max=check_optional_limit("v_max", v_max),
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        widths = _bang_bang_widths(np.abs(d), a_arr, v_arr, ArrayOps)
    return CascadePlan(distance=d, widths=np.stack(widths, axis=-1))


def plan_jerk_limited(
    distance: np.ndarray | float,
    *,
    a_max: np.ndarray | float,
    j_max: np.ndarray | float,
    v_max: np.ndarray | float | None = None,
) -> CascadePlan:
    """Time-optimal double-S moves (bang-bang of jerk).

    Parameters
    ----------
    distance : array_like
        Signed distances (m).
    a_max : array_like
        Acceleration limits (m/s^2), > 0.
    j_max : array_like
        Jerk limits (m/s^3), > 0.
    v_max : array_like or None
        Velocity limits (m/s), > 0; ``None`` for no limit.

    Returns
    -------
    CascadePlan
        Widths ``(D/v, v/a, a/j_max)`` with the peaks ``v, a`` reached.

    Notes
    -----
    With the acceleration limit reached, the peak velocity is
    ``v = min(v_max, 2D / (a/j + sqrt((a/j)^2 + 4D/a)))`` (the positive root of
    ``v^2/a + v a/j = D`` in a form that does not cancel). The acceleration
    limit is reached only if ``v >= a_max^2/j_max``; otherwise the acceleration
    is triangular with ``w_2 = w_3 = min((D/2j)^{1/3}, sqrt(v_max/j))``.
    """
    scalars = plain_scalars(distance, (a_max, j_max), v_max)
    if scalars is not None:
        return _scalar_plan(float(distance), jerk_widths(*scalars))
    d, a_arr, j_arr, v_arr = broadcast(
        distance=check_distance("distance", distance),
        a_max=check_limit("a_max", a_max),
        j_max=check_limit("j_max", j_max),
        v_max=check_optional_limit("v_max", v_max),
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        widths = _jerk_widths(np.abs(d), a_arr, j_arr, v_arr, ArrayOps)
    return CascadePlan(distance=d, widths=np.stack(widths, axis=-1))
