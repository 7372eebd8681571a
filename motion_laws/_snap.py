"""Snap-limited (bang-bang of snap) rest-to-rest moves as a 4-box cascade.

The move is a step of height ``D`` passed through four moving averages of widths
``w_1 = D/v``, ``w_2 = v/a``, ``w_3 = a/j``, ``w_4 = j/s`` (``v, a, j, s`` the
peaks reached), ordered so that every level reaches its plateau:
``w_3 >= w_4``, ``w_2 >= w_3 + w_4``, ``w_1 >= w_2 + w_3 + w_4``.
:func:`plan_snap_cascade` returns the widths of the shortest such cascade that
respects the four limits.
"""

from __future__ import annotations

import numpy as np

from ._cascade import ArrayOps, CascadePlan, ScalarOps, broadcast
from ._validation import check_distance, check_limit, check_optional_limit

__all__ = ["cascade_widths", "plan_snap_cascade", "scalar_cascade_widths"]


def _accel_at_velocity(v, j, s, ops):  # arrays with ArrayOps, floats with ScalarOps
    """Acceleration ``a`` with ``v/a = h(a)``: the velocity ``v`` is reached with no ``a`` plateau.

    ``h(a)`` is the time to reach ``a``: ``a/j + j/s`` when ``a >= j^2/s``, else
    ``2 sqrt(a/s)``. The first branch is the positive root of
    ``a^2 + a j^2/s - v j = 0`` written without cancellation; the second is
    ``a = (v^2 s / 4)^{1/3}``. The branches meet at ``v = 2 j^3/s^2``.
    """
    tau = j / s
    jerk_reached = v >= 2.0 * j * tau * tau
    jt = j * tau
    quad = 2.0 * v * j / (jt + ops.sqrt(jt * jt + 4.0 * v * j))
    return ops.where(jerk_reached, quad, ops.cbrt(v * v * s / 4.0))


def _unlimited_velocity(dist, a_lim, j_lim, s, ops):  # arrays or floats, as ops
    """Peak velocity of the move with no velocity limit (``w_1 = w_2 + w_3 + w_4``)."""
    tau = j_lim / s
    jerk_at_a = a_lim * s >= j_lim * j_lim
    h_a = ops.where(jerk_at_a, a_lim / j_lim + tau, 2.0 * ops.sqrt(a_lim / s))
    # (i) a_max reached: v^2/a + v h(a) = D, positive root without cancellation.
    v_acc = 2.0 * dist / (h_a + ops.sqrt(h_a * h_a + 4.0 * dist / a_lim))
    # (ii) j_max reached, a_max not: u = w_3 + w_4 solves u^2 (u - tau) = D / (2 j);
    # Cardano with only positive terms: u = tau/3 + c + tau^2 / (9 c), c > 0.
    q = dist / (2.0 * j_lim)
    t3 = tau * tau * tau / 27.0
    c = ops.cbrt(t3 + 0.5 * q + ops.sqrt(q * (t3 + 0.25 * q)))
    u = tau / 3.0 + c + tau * tau / (9.0 * c)
    v_jerk = j_lim * (u - tau) * u
    # (iii) neither reached: widths (4w, 2w, w, w) with D = 8 s w^4.
    w = ops.sqrt(ops.sqrt(dist / (8.0 * s)))
    v_snap = 2.0 * s * (w * w * w)
    d_a = 2.0 * a_lim * h_a * h_a
    d_j = 8.0 * s * ((tau * tau) * (tau * tau))
    return ops.where(dist >= d_a, v_acc, ops.where(dist >= d_j, v_jerk, v_snap))


def plan_snap_cascade(
    distance: np.ndarray | float,
    *,
    a_max: np.ndarray | float,
    j_max: np.ndarray | float,
    s_max: np.ndarray | float,
    v_max: np.ndarray | float | None = None,
) -> CascadePlan:
    """Shortest snap-limited cascade moves (bang-bang of snap).

    Parameters
    ----------
    distance : array_like
        Signed distances (m).
    a_max : array_like
        Acceleration limits (m/s^2), > 0.
    j_max : array_like
        Jerk limits (m/s^3), > 0.
    s_max : array_like
        Snap limits (m/s^4), > 0.
    v_max : array_like or None
        Velocity limits (m/s), > 0; ``None`` for no limit.

    Returns
    -------
    CascadePlan
        Widths ``(D/v, v/a, a/j, j/s_max)`` with the peaks ``v, a, j`` reached
        (all zero for a zero distance).

    Notes
    -----
    Minimising ``T = D/v + v/a + a/j + j/s`` under the limits and the plateau
    orderings ``w_3 >= w_4``, ``w_2 >= w_3 + w_4``, ``w_1 >= w_2 + w_3 + w_4``
    (a convex programme in the log-widths) separates level by level. The snap
    limit is always reached; every other level either reaches its limit or stops
    on its ordering, because the unconstrained minimum of each level lies beyond
    its ordering boundary:

    * ``j = min(j_max, sqrt(a s))``; the time to reach ``a`` is then
      ``h(a) = w_3 + w_4 = a/j_max + j_max/s`` or ``2 sqrt(a/s)``;
    * ``a = min(a_max, a*)`` with ``v = a* h(a*)``:
      ``a* = 2 v j/(j^2/s + sqrt(j^4/s^2 + 4 v j))`` if ``v >= 2 j^3/s^2``,
      else ``a* = (v^2 s/4)^{1/3}``;
    * ``v = min(v_max, v*)`` with ``D = v* (w_2 + w_3 + w_4)``:

      - ``a_max`` reached (``D >= 2 a_max h(a_max)^2``):
        ``v* = 2D/(h + sqrt(h^2 + 4D/a_max))``, ``h = h(a_max)``;
      - only ``j_max`` reached (``D >= 8 j^4/s^3``): ``u = w_3 + w_4`` solves
        ``u^2 (u - t) = q`` with ``t = j/s``, ``q = D/(2j)``; Cardano with positive
        terms only, ``u = t/3 + c + t^2/(9c)``,
        ``c^3 = t^3/27 + q/2 + sqrt(q t^3/27 + q^2/4)``, and ``v* = j (u - t) u``;
      - neither reached: widths ``(4w, 2w, w, w)``, ``w = (D/(8 s))^{1/4}``,
        ``T_f = 8w``.

    Tied widths are set equal explicitly, so the orderings hold exactly.

    The cascade family is not the time-optimal set of all snap-bounded moves.
    When ``v_max`` is not reached, the cascade brings the jerk back to zero where
    the acceleration changes sign: with only the snap limit active the optimum
    has 3 snap switches (at ``t_1 = (1 - 1/sqrt 2) T/2``, ``T/2``, ``T - t_1``) and
    lasts ``2 (24 D/s)^{1/4}``; the cascade, ``8 (D/(8 s))^{1/4}``, is 7.5 % longer. With
    ``j_max`` reached, the optimum is the cascade with ``w_1 = w_2 + w_3``
    (0.3-1.3 % faster in the tests). Where ``v_max`` is reached, the gap found by
    a discretised time-optimal search is below 0.05 %.
    """
    distance = check_distance("distance", distance)
    a_max = check_limit("a_max", a_max)
    j_max = check_limit("j_max", j_max)
    s_max = check_limit("s_max", s_max)
    v_max = check_optional_limit("v_max", v_max)
    d, a_lim, j_lim, s, v_lim = broadcast(
        distance=distance, a_max=a_max, j_max=j_max, s_max=s_max, v_max=v_max
    )
    return CascadePlan(distance=d, widths=cascade_widths(np.abs(d), a_lim, j_lim, s, v_lim))


def cascade_widths(
    dist: np.ndarray, a_lim: np.ndarray, j_lim: np.ndarray, s: np.ndarray, v_lim: np.ndarray
) -> np.ndarray:
    """Widths of :func:`plan_snap_cascade` for checked, broadcast arrays (``dist = |D|``).

    Shape ``dist.shape + (4,)``; the rows of zero distance are zero.
    """
    moving = dist > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        widths = np.stack(_widths(dist, a_lim, j_lim, s, v_lim, ArrayOps), axis=-1)
    return np.where(moving[..., None], widths, 0.0)


def scalar_cascade_widths(
    dist: float, a_lim: float, j_lim: float, s: float, v_lim: float
) -> list[float]:
    """:func:`cascade_widths` of one move given as floats (``dist > 0``), to the last bit."""
    return _widths(dist, a_lim, j_lim, s, v_lim, ScalarOps)


def _widths(dist, a_lim, j_lim, s, v_lim, ops):  # arrays or floats (dist > 0), as ops
    """``[w_1, w_2, w_3, w_4]`` of :func:`plan_snap_cascade` (its Notes)."""
    v_star = _unlimited_velocity(dist, a_lim, j_lim, s, ops)
    v_tied = v_star < v_lim
    v = ops.where(v_tied, v_star, v_lim)
    a_star = _accel_at_velocity(v, j_lim, s, ops)
    a_tied = a_star < a_lim
    a = ops.where(a_tied, a_star, a_lim)
    j_tied = a * s < j_lim * j_lim
    w_tri = ops.sqrt(a / s)
    w4 = ops.where(j_tied, w_tri, j_lim / s)
    w3 = ops.where(j_tied, w_tri, a / j_lim)
    w2 = ops.where(a_tied, w3 + w4, v / a)
    w1 = ops.where(v_tied, w2 + w3 + w4, dist / v)
    return [w1, w2, w3, w4]
