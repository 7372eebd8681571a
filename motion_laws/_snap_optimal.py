"""Time-optimal snap-limited rest-to-rest moves as explicit snap phases.

A move is a sequence of ``K = 15`` phases of constant snap ``0`` or ``+-s_max``
(zero durations allowed). Let ``h = T/2``. The velocity of an optimal move is
symmetric about ``h`` (snap antisymmetric, jerk symmetric, ``a(h) = 0``), so only
the first half needs planning, and ``D = int_0^h (h - t)^2 j(t) dt``.

Velocity limit not reached. The jerk on ``[0, h]`` is a positive pulse of height
``p`` (ramps ``p/s``, plateau ``q_1`` at ``p = j_max``), a gap ``c`` at zero jerk
(acceleration plateau at ``a_max``), then half of a negative pulse of depth ``m``
ending at ``h`` (ramp ``m/s``, half-plateau ``q_2`` at ``m = j_max``); the two
pulses have equal areas, ``p (p/s + q_1) = m^2/(2 s) + m q_2``. Unlike the box
cascade, the jerk does not come back to zero where the acceleration changes
sign. Six classes, in increasing ``D`` (``p = j_max`` implies ``m = j_max``):

1. snap only: ``m = sqrt(2) p``, ``T = 2 (24 D/s)^(1/4)``;
2. ``m = j_max``, ``p`` free in ``[j_max/sqrt 2, j_max]`` (one polynomial root);
3. ``p = m = j_max``: the cascade ``(w_2 + w_3, w_2, w_3, w_4)``, ``w_4 = j/s``,
   ``w_2 = w_3 + w_4``, ``J w_3 (2 w_3 + w_4)(w_3 + w_4) = D`` (Newton from above);
4. to 6. ``a_max`` reached: the pulses are fixed by ``a_max`` and the gap ``c`` solves
   a quadratic (closed form).

Velocity limit reached. The negative jerk pulse ends ``tau m/s`` into its ramp
back up, at jerk ``-m (1 - tau)``, with the same class chain (the pulse area is
``kappa m^2/s + m q_2``, ``kappa = 1/2 + tau - tau^2/2``); ``tau`` is set by
bisection so that the peak velocity is ``v_max`` (for one move given as plain
numbers, the same closed forms run on Python floats and every bisection is a
bracketing false position, :func:`_root`, which ends within a few units in the last
place of the same root):

* ``0 < tau < 1``: ``v_max`` touched once, at ``h`` (jerk ``< 0`` there);
* ``tau = 1``: the box cascade without cruise;
* ``1 < tau <= 1.75``: jerk ``> 0`` at ``h``, ``v_max`` touched twice, at
  ``h -+ 2 (tau - 1) m/s`` (the peak velocity decreases with ``tau`` up to 1.75).

With a cruise, the box cascade of :func:`motion_laws.planning.plan_snap_cascade` is
used. The fastest feasible candidate is returned, so the duration is continuous
in the distance and the limits. The cascade with cruise is not optimal when the
snap limit alone is active at the junction with the cruise: with
``y = v_max - v``, the third derivative of ``y`` is ``-snap`` and the lost time
``int y dt`` is minimised under ``y >= 0``. That is Robbins' problem (a state
constraint of order three): its optimum touches ``v_max`` infinitely often before
the cruise (chattering), so no finite number of switches is optimal. A
discretised LP finds moves faster than the cascade by 4.6e-4 to 5.2e-4 (snap
limit alone). Where the jerk limit is reached before that approach, the same
holds: the jerk pulses saturate at ``+-j_max``, then the snap alone brings the
jerk back and the velocity onto ``v_max`` with chattering switches. For
``D = 1, v_max = 0.3, a_max = 0.35, j_max = 0.3, s_max = 1`` (``a_max`` not
reached), the cascade takes 5.655708 s and the LP is faster by 1.14e-4,
1.36e-4 and 1.43e-4 at 400, 800 and 1600 steps, a sequence that extrapolates
to about 1.5e-4: the bound of this corner (the 4.5e-5 stated before came from a
300-step LP, still far from converged here).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from ._cascade import ArrayOps, ScalarOps, broadcast, cascade_structure, plain_scalars
from ._snap import cascade_widths, scalar_cascade_widths
from ._validation import (
    check_distance,
    check_integer,
    check_limit,
    check_optional_limit,
)

__all__ = ["SnapPlan", "phase_states", "plan_snap_limited", "scalar_phases"]

#: Number of snap phases of every plan.
PHASES = 15
#: Rounding below which a carried jerk or acceleration at a zero-snap phase is zero.
_ZERO = 1e-9
#: Largest tail of the touching moves; their peak velocity decreases with the tail up to it.
TAU_MAX = 1.75
#: The spacing of floats at 1.
_EPS = sys.float_info.epsilon


@dataclass(frozen=True)
class SnapPlan:
    """Snap phases of rest-to-rest moves.

    Attributes
    ----------
    distance : ndarray
        Signed distances (m), shape ``batch``.
    durations : ndarray
        Phase durations (s), shape ``batch + (15,)``; zeros allowed.
    snap : ndarray
        Snap of each phase (m/s^4), ``0`` or ``+-s_max`` with the distance's sign.
    """

    distance: np.ndarray
    durations: np.ndarray
    snap: np.ndarray

    @property
    def duration(self) -> np.ndarray:
        """Move time (s)."""
        return self.durations.sum(axis=-1)

    def states(self) -> np.ndarray:
        """Jerk, acceleration, velocity, position at the phase boundaries.

        Shape ``(4,) + batch + (K + 1,)``, integrated phase by phase from rest with
        exact Taylor steps. At a zero-snap phase, a jerk (then an acceleration)
        carried as a rounding residue of zero is set to zero.
        """
        dur = np.moveaxis(self.durations, -1, 0)
        snp = np.moveaxis(self.snap, -1, 0)
        zero = np.zeros(dur.shape[1:])
        out = [np.stack(state) for state in phase_states(dur, snp, zero, ArrayOps)]
        return np.moveaxis(np.stack(out), 0, -1)

    def peak(self, order: int) -> np.ndarray:
        """Exact peak of ``|d^order x/dt^order|`` over the move, ``1 <= order <= 4``."""
        order = check_integer("order", order, minimum=1, maximum=4)
        if order == 4:
            return np.max(np.where(self.durations > 0, np.abs(self.snap), 0.0), axis=-1)
        j, a, v, _ = self.states()
        if order == 3:
            return np.abs(j).max(axis=-1)
        h, u = self.durations, self.snap
        j0, a0 = j[..., :-1], a[..., :-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            if order == 2:
                t = np.where(u != 0, -j0 / u, -1.0)
                inside = (t > 0) & (t < h)
                val = np.where(inside, np.abs(a0 + t * (j0 + t * u / 2)), 0.0)
                return np.maximum(np.abs(a).max(axis=-1), val.max(axis=-1))
            best = np.abs(v).max(axis=-1)
            for value in _velocity_extrema(v[..., :-1], a0, j0, u, h, ArrayOps):
                best = np.maximum(best, value.max(axis=-1))
            return best


def phase_states(durations, snaps, zero, ops, *, full=True):  # arrays or floats, as ops
    """Jerk, acceleration, velocity, position at each phase boundary (:meth:`SnapPlan.states`).

    ``durations`` and ``snaps`` iterate over the phases (rows of arrays, or floats);
    ``zero`` is the rest state (an array of the batch's shape, or ``0.0``). Yields
    ``(j, a, v, x)`` at the ``K + 1`` boundaries; without ``full``, ``v`` and ``x``
    are not integrated (they stay ``zero``), which leaves ``j`` and ``a`` the same.
    """
    j = a = v = x = j_scale = a_scale = zero
    scalar = ops is ScalarOps
    for h, u in zip(durations, snaps, strict=True):
        if scalar:  # one move: Python conditionals in place of ``where``
            if not h > 0:  # a phase of zero duration leaves the state as it is
                yield j, a, v, x  # (up to the sign of a zero)
                continue
            if u == 0:  # a flat phase: a rounded residue of zero is zero
                if abs(j) <= _ZERO * j_scale:
                    j = 0.0
                if j == 0 and abs(a) <= _ZERO * a_scale:
                    a = 0.0
        else:
            flat = (u == 0) & (h > 0)
            j = ops.where(flat & (abs(j) <= _ZERO * j_scale), 0.0, j)
            a = ops.where(flat & (j == 0) & (abs(a) <= _ZERO * a_scale), 0.0, a)
        yield j, a, v, x
        if full:
            x = x + h * (v + h * (a / 2 + h * (j / 6 + h * u / 24)))
            v = v + h * (a + h * (j / 2 + h * u / 6))
        a = a + h * (j + h * u / 2)
        j = j + h * u
        j_scale = ops.maximum(j_scale, abs(j))
        a_scale = ops.maximum(a_scale, abs(a))
    yield j, a, v, x


def _velocity_extrema(v0, a0, j0, u, h, ops):  # arrays or floats, as ops
    """``|v|`` at the zeros ``t`` of ``a0 + j0 t + u t^2/2`` inside each phase, else 0.

    The phase starts in the state ``(j0, a0, v0)`` with snap ``u`` and lasts ``h``.
    """
    disc = j0 * j0 - 2.0 * u * a0
    if ops is ScalarOps and disc < 0:  # no zero of the acceleration: nothing inside
        return [0.0, 0.0]
    root = ops.sqrt(ops.maximum(disc, 0.0))
    values = []
    for t in (ops.ratio(-j0 + root, u, -1.0),
              ops.ratio(-j0 - root, u, ops.ratio(-a0, j0, -1.0))):
        inside = (t > 0) & (t < h) & (disc >= 0)
        vt = v0 + t * (a0 + t * (j0 / 2 + t * u / 6))
        values.append(ops.where(inside, abs(vt), 0.0))
    return values


def _scalar_peak_velocity(durations: list[float], snaps: list[float]) -> float:
    """``SnapPlan.peak(1)`` of one move's phases given as floats, to the last bit."""
    states = list(phase_states(durations, snaps, 0.0, ScalarOps))
    best = max(abs(state[2]) for state in states)
    for (j0, a0, v0, _), h, u in zip(states, durations, snaps, strict=False):
        if h > 0:  # a phase of zero duration has no inside
            best = max(best, *_velocity_extrema(v0, a0, j0, u, h, ScalarOps))
    return best


def _kappa(tau):
    """Area of the negative jerk pulse over ``m^2/s`` when it ends ``tau`` of its ramp up."""
    return 0.5 + tau - tau * tau / 2


def _moments(p, q1, c, m, q2, tau, s):
    """Distance and velocity at ``h`` of the half move (see module doc).

    First half of the jerk: ramp ``p/s`` up to ``p``, plateau ``q1``, ramp down to 0,
    gap ``c``, ramp ``m/s`` down to ``-m``, plateau ``q2``, ramp up for ``tau m/s``.
    Moments about ``h``: ``D = int (h - t)^2 j``, ``v(h) = int (h - t) j``; the pulse
    areas are equal so that ``a(h) = 0``.
    """
    rp = p / s
    r = m / s
    e = tau * r
    area = p * (rp + q1)
    y = rp + q1 / 2 + c + r + q2 + e
    rq = rp + q1
    sig = (rq * rq + rp * rp) / 12.0
    m0 = m * (q2 + r / 2)
    m1 = m * (q2 * q2 / 2 + q2 * r / 2 + r * r / 6)
    m2 = m * (q2 * q2 * q2 / 3 + q2 * q2 * r / 2 + q2 * r * r / 3 + r * r * r / 12)
    n1 = m1 + e * m0 + e * e * (m / 2 - s * e / 6)
    n2 = m2 + 2 * e * m1 + e * e * m0 + e * e * e * (m / 3 - s * e / 12)
    dist = area * (y * y + sig) - n2
    vel = area * y - n1
    return dist, vel


def _bisect(fun, lo, hi, iters=200, upper=False):
    """Root of increasing ``fun`` on ``[lo, hi]``, vectorised, to adjacent floats.

    With ``upper``, the end of the final bracket where ``fun >= 0``.
    """
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if np.all((mid == lo) | (mid == hi)):
            break
        below = fun(mid) < 0
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return hi if upper else 0.5 * (lo + hi)


_Pulses = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _pulse_bounds(dist, a_lim, j_lim, s, tau, ops):  # arrays or floats, as ops
    """The pulses of the half move of tail ``tau`` where ``a_max`` is reached.

    Returns ``kappa``, ``sqrt(kappa)``, the pulses ``(p, q1, m, q2)`` and distance
    ``d_a`` with ``a_max`` reached and no gap: a longer half move is of class 4 (see
    :func:`_pulses`), a shorter one of the class :func:`_class_below_a` gives.
    """
    kap = _kappa(tau)
    sk = ops.sqrt(kap)
    sq = ops.sqrt(a_lim * s)
    jerk_at_a = sq >= j_lim
    p_a = ops.minimum(sq, j_lim)
    q1_a = ops.where(jerk_at_a, ops.maximum(a_lim / j_lim - j_lim / s, 0.0), 0.0)
    trough_at_j = sq > sk * j_lim
    m_a = ops.where(trough_at_j, j_lim, sq / sk)
    q2_a = ops.where(
        trough_at_j, ops.maximum((a_lim - kap * j_lim * j_lim / s) / j_lim, 0.0), 0.0
    )
    d_a, _ = _moments(p_a, q1_a, 0.0 * dist, m_a, q2_a, tau, s)
    return kap, sk, (p_a, q1_a, m_a, q2_a), d_a


def _unit_distance(tau, sk):
    """Snap-only distance of a unit pulse: ``D = unit s (p/s)^4`` (class 1)."""
    return _moments(1.0, 0.0, 0.0, 1.0 / sk, 0.0, tau, 1.0)[0]


def _class_below_a(dist, j_lim, s, tau, kap, sk, unit, ops):  # arrays or floats, as ops
    """Class 1..3 (see :func:`_pulses`) of a half move shorter than ``d_a``: snap only up
    to the distance ``d_1`` where the pulse reaches ``j_max``, then the trough at
    ``j_max`` up to ``d_2`` where the pulse does too. The scalar path stops at class 1
    without computing ``d_2``."""
    pulse = sk * j_lim / s
    d_1 = s * unit * ((pulse * pulse) * (pulse * pulse))
    if ops is ScalarOps and dist <= d_1:
        return 1
    zero = 0.0 * dist
    d_2, _ = _moments(j_lim, zero, zero, j_lim, (1 - kap) * j_lim / s, tau, s)
    return ops.where(dist <= d_1, 1, ops.where(dist <= d_2, 2, 3))


def _snap_only(dist, s, unit, sk, ops):
    """Class 1 (snap only): ``(p, m)`` of ``D = unit s (p/s)^4``, ``m = p / sqrt(kappa)``."""
    rp = ops.sqrt(ops.sqrt(dist / (s * unit)))
    p = s * rp
    return p, p / sk


def _trough_q2(pp, kk, jj, ss, ops):
    """Class 2: the half-plateau ``q2`` of the trough at ``j_max`` for the pulse ``pp``."""
    return ops.maximum(pp * pp - kk * jj * jj, 0.0) / (ss * jj)


def _class2_excess(pp, jj, ss, dd, tt, kk, ops):
    """Class 2: the half move's distance beyond ``D`` with pulse ``pp``, trough ``j_max``."""
    return _moments(pp, 0.0, 0.0, jj, _trough_q2(pp, kk, jj, ss, ops), tt, ss)[0] - dd


def _class3_excess(qq, jj, ss, dd, tt, kk):
    """Class 3: the half move's distance beyond ``D`` with ``p = m = j_max``, plateau ``qq``."""
    return _moments(jj, qq, 0.0, jj, qq + (1 - kk) * (jj / ss), tt, ss)[0] - dd


def _gap(dist, a_lim, s, tau, pulses_a, d_a, ops):
    """Class 4 (``a_max`` reached): the gap ``c``, root of a quadratic without cancellation."""
    p_a, q1_a, m_a, q2_a = pulses_a
    y = p_a / s + q1_a / 2 + m_a / s + q2_a + tau * m_a / s
    extra = ops.maximum(dist - d_a, 0.0) / a_lim
    return extra / (ops.sqrt(y * y + extra) + y)


def _pulses(dist, a_lim, j_lim, s, tau) -> _Pulses:
    """Pulse parameters ``(p, q1, c, m, q2)`` of the fastest half move of tail ``tau``.

    ``tau = 0`` is the optimum without velocity limit; classes in increasing ``D``:
    snap only (``m = p / sqrt(kappa)``), ``m = j_max`` with ``p`` free, ``p = m = j_max``
    with ``q1`` free, and ``a_max`` reached with the gap ``c`` free.
    """
    kap, sk, pulses_a, d_a = _pulse_bounds(dist, a_lim, j_lim, s, tau, ArrayOps)
    unit = _unit_distance(tau, sk)
    cls = np.where(dist >= d_a, 4, _class_below_a(dist, j_lim, s, tau, kap, sk, unit, ArrayOps))
    tau = np.broadcast_to(tau, dist.shape)
    kap = np.broadcast_to(kap, dist.shape)
    # 1: snap only
    p, m = _snap_only(dist, s, unit, sk, ArrayOps)
    q1 = np.zeros_like(dist)
    c = np.zeros_like(dist)
    q2 = np.zeros_like(dist)
    # 2: trough at j_max, p free
    sel = cls == 2
    if np.any(sel):
        jj, ss, dd, tt, kk = j_lim[sel], s[sel], dist[sel], tau[sel], kap[sel]
        pp = _bisect(lambda pp: _class2_excess(pp, jj, ss, dd, tt, kk, ArrayOps),
                     jj * np.sqrt(kk), jj.copy())
        p[sel], m[sel], q2[sel] = pp, jj, _trough_q2(pp, kk, jj, ss, ArrayOps)
    # 3: p = m = j_max, q1 free (bracket: D >= 2 j q1^3 once q1 > 0)
    sel = cls == 3
    if np.any(sel):
        jj, ss, dd, tt, kk = j_lim[sel], s[sel], dist[sel], tau[sel], kap[sel]
        qq = _bisect(lambda qq: _class3_excess(qq, jj, ss, dd, tt, kk),
                     np.zeros_like(dd), np.cbrt(dd / (2 * jj)))
        p[sel], m[sel], q1[sel], q2[sel] = jj, jj, qq, qq + (1 - kk) * (jj / ss)
    # 4: a_max reached, gap c from the quadratic in c, written without cancellation
    sel = cls == 4
    if np.any(sel):
        p_a, q1_a, m_a, q2_a = pulses_a
        c_a = _gap(dist, a_lim, s, tau, pulses_a, d_a, ArrayOps)
        p = np.where(sel, p_a, p)
        q1 = np.where(sel, q1_a, q1)
        m = np.where(sel, m_a, m)
        q2 = np.where(sel, q2_a, q2)
        c = np.where(sel, c_a, c)
    return p, q1, c, m, q2


def _scalar_pulses(
    dist: float, a_lim: float, j_lim: float, s: float, tau: float,
    near: dict[int, tuple[float, float | None]] | None = None,
) -> tuple[float, float, float, float, float]:
    """:func:`_pulses` of one move given as floats, its roots by :func:`_root`.

    ``near`` (updated in place) holds, per class 2 and 3, the last two roots found, for
    a caller solving for nearby ``tau`` (see :func:`_root_near`).
    """
    kap, sk, pulses_a, d_a = _pulse_bounds(dist, a_lim, j_lim, s, tau, ScalarOps)
    if dist >= d_a:  # class 4: a_max reached
        p_a, q1_a, m_a, q2_a = pulses_a
        return p_a, q1_a, _gap(dist, a_lim, s, tau, pulses_a, d_a, ScalarOps), m_a, q2_a
    unit = _unit_distance(tau, sk)
    cls = _class_below_a(dist, j_lim, s, tau, kap, sk, unit, ScalarOps)
    if cls == 1:
        p, m = _snap_only(dist, s, unit, sk, ScalarOps)
        return p, 0.0, 0.0, m, 0.0
    if cls == 2:
        pp = _root_near(lambda pp: _class2_excess(pp, j_lim, s, dist, tau, kap, ScalarOps),
                        j_lim * math.sqrt(kap), j_lim, near, 2, _SETTLED * dist)
        return pp, 0.0, 0.0, j_lim, _trough_q2(pp, kap, j_lim, s, ScalarOps)
    # class 3: p = m = j_max, q1 free
    qq = _root_near(lambda qq: _class3_excess(qq, j_lim, s, dist, tau, kap),
                    0.0, float(np.cbrt(dist / (2 * j_lim))), near, 3, _SETTLED * dist)
    return j_lim, qq, 0.0, j_lim, qq + (1 - kap) * (j_lim / s)


def _root_near(fun, lo: float, hi: float, near: dict[int, tuple[float, float | None]] | None,
               key: int, settled: float) -> float:
    """The midpoint of :func:`_root`'s bracket on ``[lo, hi]``, searched first near the
    last roots ``near[key]`` of a sequence of nearby problems.

    With the last two roots ``x_1, x_2`` known, the root is looked for in ``x_2 +-
    |x_2 - x_1|`` (at least 8 units in the last place): the two ends' signs show whether
    it lies inside, and if not, on which side, where :func:`_root` then brackets it on
    what is left of ``[lo, hi]``. Either way the same root is bracketed to a few units in
    the last place, in fewer evaluations when the problems converge.
    """
    history = near.get(key) if near is not None else None
    a, b, f_a, f_b = lo, hi, None, None
    before = history[1] if history is not None else None
    if history is not None and before is not None:
        last = history[0]
        half = max(abs(last - before), 8 * _EPS * abs(last))
        if lo < last - half and last + half < hi:
            f_a, f_b = fun(last - half), fun(last + half)
            if f_a >= 0:  # the root is below the window
                b, f_b, f_a = last - half, f_a, None
            elif f_b < 0:  # above it
                a, f_a, f_b = last + half, f_b, None
            else:
                a, b = last - half, last + half
    x_lo, x_hi = _root(fun, a, b, f_a, f_b, settled)
    root = 0.5 * (x_lo + x_hi)
    if near is not None:
        near[key] = (root, history[0] if history is not None else None)
    return root


#: Where a distance or velocity excess is within this many of its scale's rounding, its
#: sign is noise: the root finder stops there (:func:`_root`'s ``settled``).
_SETTLED = 4 * _EPS


def _root(fun, lo: float, hi: float, f_lo: float | None = None,
          f_hi: float | None = None, settled: float = 0.0) -> tuple[float, float]:
    """Bracket ``(lo, hi)``, a few units in the last place wide, of the root of increasing
    ``fun`` on Python floats: :func:`_bisect` for one move, in fewer evaluations.

    Anderson-Björck false position (superlinear, the bracket kept), each step at least
    ``2 eps`` of the bracket's magnitude inside it, so that both ends close in; a
    bisection whenever the bracket has not halved in three steps. As in
    :func:`_bisect`, a root beyond an end gives that end. ``f_lo``, ``f_hi`` are the
    values at the ends where known. A step where ``|fun| <= settled`` (the rounding of
    ``fun`` itself: there its sign is noise) is the root, ``(x, x)``.
    """
    f_lo = fun(lo) if f_lo is None else f_lo
    if f_lo >= 0:
        return lo, lo
    f_hi = fun(hi) if f_hi is None else f_hi
    if f_hi < 0:
        return hi, hi
    side = 0
    widths = [math.inf] * 3  # the widths of the last three steps
    for _ in range(200):
        width = hi - lo
        step = 2.0 * _EPS * max(abs(lo), abs(hi), 1e-300)
        if width <= 2.0 * step:
            break
        if width > 0.5 * widths[-3]:
            x = lo + 0.5 * width
            side = 0
        else:
            x = lo - f_lo * (width / (f_hi - f_lo))
            x = min(max(x, lo + step), hi - step)
        widths.append(width)
        fx = fun(x)
        if abs(fx) <= settled:
            return x, x
        if fx < 0:
            if side < 0:  # the same end again: weigh the other down
                scale = 1.0 - fx / f_lo
                f_hi *= scale if scale > 0 else 0.5
            lo, f_lo, side = x, fx, -1
        else:
            if side > 0:
                scale = 1.0 - fx / f_hi
                f_lo *= scale if scale > 0 else 0.5
            hi, f_hi, side = x, fx, 1
    return lo, hi


def _phase_list(p, q1, c, m, q2, tau, s):
    """The 15 phase durations of the pulses (arrays or floats), the last one ``0``."""
    rp, r = p / s, m / s
    e = tau * r
    return [rp, q1, rp, c, r, q2, e, e, q2, r, c, rp, q1, rp, 0.0 * p]


def _pulse_phases(p, q1, c, m, q2, tau, s):
    return np.stack(_phase_list(p, q1, c, m, q2, tau, s), axis=-1)


_PULSE_SIGNS = np.array([1, 0, -1, 0, -1, 0, 1, -1, 0, 1, 0, 1, 0, -1, 0], dtype=float)


def _touch_velocity(dist, a_lim, j_lim, s, tau):
    """Peak velocity of the half move of tail ``tau``.

    For ``tau <= 1`` it is ``v(h)``. For ``1 < tau <= 2`` the acceleration has a minimum
    ``-s u^2/2``, ``u = (tau - 1) m/s``, at ``h - u``, and crosses zero at ``h - 2u``,
    where the velocity peaks at ``v(h) + 2 s u^3/3``.
    """
    return _tail_velocity(_pulses(dist, a_lim, j_lim, s, tau), tau, s, ArrayOps)


def _tail_velocity(pars, tau, s, ops):
    """Peak velocity of the pulses ``pars`` of tail ``tau`` (:func:`_touch_velocity`)."""
    u = ops.maximum(tau - 1.0, 0.0) * pars[3] / s
    return _moments(*pars, tau, s)[1] + 2.0 * s * (u * u * u) / 3.0


def _peak_velocity(durations, s):
    """Peak velocity of pulse phases (exact, from the phase states)."""
    snap = _PULSE_SIGNS * s[..., None]
    return SnapPlan(np.ones(durations.shape[:-1]), durations, snap).peak(1)


def plan_snap_limited(
    distance: np.ndarray | float,
    *,
    a_max: np.ndarray | float,
    j_max: np.ndarray | float,
    s_max: np.ndarray | float,
    v_max: np.ndarray | float | None = None,
) -> SnapPlan:
    """Fastest snap-limited rest-to-rest moves of the candidate structures (module doc).

    Parameters
    ----------
    distance : array_like
        Signed distances (m).
    a_max, j_max, s_max : array_like
        Acceleration, jerk, snap limits, > 0.
    v_max : array_like or None
        Velocity limit (m/s), > 0; ``None`` for no limit.

    Returns
    -------
    SnapPlan
        Never slower than the box cascade of
        :func:`motion_laws.planning.plan_snap_cascade`, which is a candidate.
    """
    scalars = plain_scalars(distance, (a_max, j_max, s_max), v_max)
    if scalars is not None:  # one valid move as plain numbers: the same plan on floats
        phases, snaps = scalar_phases(float(distance), *scalars[1:])
        return SnapPlan(np.array(float(distance)), np.array(phases), np.array(snaps))
    distance = check_distance("distance", distance)
    a_max = check_limit("a_max", a_max)
    j_max = check_limit("j_max", j_max)
    s_max = check_limit("s_max", s_max)
    v_max = check_optional_limit("v_max", v_max)
    d, a_lim, j_lim, s, v_lim = broadcast(
        distance=distance, a_max=a_max, j_max=j_max, s_max=s_max, v_max=v_max
    )
    shape = d.shape
    d, a_lim, j_lim, s, v_lim = (np.ravel(x).astype(float) for x in (d, a_lim, j_lim, s, v_lim))
    dist = np.abs(d)
    moving = dist > 0
    dist_safe = np.where(moving, dist, 1.0)
    tol = 1 + 1e-12

    # (a) no velocity limit: tail tau = 0, jerk at its trough at h
    zero = np.zeros_like(dist_safe)
    pars = _pulses(dist_safe, a_lim, j_lim, s, zero)
    dur_u = _pulse_phases(*pars, zero, s)
    v_u = _moments(*pars, zero, s)[1]
    ok_u = v_u <= v_lim * tol

    # (b) touching v_max: the tail tau with peak velocity v_max. For tau <= 1 the touch
    # is at h; tau = 1 is the cascade without cruise; for 1 < tau <= TAU_MAX the jerk
    # at h is positive and v_max is touched twice, on either side of h.
    use_b = ~ok_u & np.isfinite(v_lim)
    if np.any(use_b):
        args = dist_safe[use_b], a_lim[use_b], j_lim[use_b], s[use_b]
        tau_max = np.full(args[0].shape, TAU_MAX)
        use_b[use_b] = _touch_velocity(*args, tau_max) <= v_lim[use_b]
    dur_b = np.zeros_like(dur_u)
    ok_b = np.zeros_like(ok_u)
    if np.any(use_b):
        args = dist_safe[use_b], a_lim[use_b], j_lim[use_b], s[use_b]
        vv = v_lim[use_b]

        def g(tau):
            return vv - _touch_velocity(*args, tau)

        tau = _bisect(g, np.zeros_like(vv), np.full_like(vv, TAU_MAX), iters=100, upper=True)
        dur = _pulse_phases(*_pulses(*args, tau), tau, args[3])
        dur_b[use_b] = dur
        ok_b[use_b] = _peak_velocity(dur, args[3]) <= vv * tol

    # (c) box cascade with cruise
    v_finite = np.where(np.isfinite(v_lim), v_lim, 1e300)
    widths = cascade_widths(dist_safe, a_lim, j_lim, s, v_finite)
    lengths = [widths[:, 0] - (widths[:, 1] + widths[:, 2] + widths[:, 3]),
               widths[:, 1] - (widths[:, 2] + widths[:, 3]),
               widths[:, 2] - widths[:, 3], widths[:, 3]]
    structure = cascade_structure(4)  # (plateau index, snap sign, ...) of the 15 segments
    dur_c = np.stack([np.maximum(lengths[row[0]], 0.0) for row in structure], axis=-1)
    sgn_c = np.array([row[1] for row in structure], dtype=float)

    t_u = np.where(ok_u, dur_u.sum(-1), np.inf)
    t_b = np.where(ok_b, dur_b.sum(-1), np.inf)
    t_c = dur_c.sum(-1)
    pick_u = t_u <= np.minimum(t_b, t_c)
    pick_b = ~pick_u & (t_b <= t_c)
    durations = np.where(pick_u[:, None], dur_u, np.where(pick_b[:, None], dur_b, dur_c))
    signs = np.where((pick_u | pick_b)[:, None], _PULSE_SIGNS, sgn_c)
    durations = np.where(moving[:, None], durations, 0.0)
    snap = np.where(moving[:, None], signs * (np.sign(d) * s)[:, None], 0.0) + 0.0
    return SnapPlan(
        distance=d.reshape(shape),
        durations=durations.reshape((*shape, PHASES)),
        snap=snap.reshape((*shape, PHASES)),
    )


def _phase_sum(durations: list[float]) -> float:
    """``sum`` of the 15 phase durations in numpy's order (its pairwise summation of 8 to
    128 terms: eight partial sums, combined in pairs, then the rest one by one), so that
    the scalar path compares candidates as the batch path does."""
    r = durations
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    for x in r[8:]:
        total += x
    return total


def scalar_phases(
    distance: float, a_lim: float, j_lim: float, s: float, v_lim: float
) -> tuple[list[float], list[float]]:
    """Phase durations and snaps of :func:`plan_snap_limited` for one valid move as floats.

    ``v_lim`` is ``inf`` for no velocity limit. The same candidates, closed forms and
    choice as the batch path, on Python floats; its bisections are :func:`_root`,
    which ends within a few units in the last place of the same roots. Both lists
    have :data:`PHASES` entries, all zero for a zero distance.
    """
    dist = abs(distance)
    if dist == 0.0:
        return [0.0] * PHASES, [0.0] * PHASES
    tol = 1 + 1e-12
    ops = ScalarOps
    # (a) no velocity limit: tail tau = 0, jerk at its trough at h
    pars = _scalar_pulses(dist, a_lim, j_lim, s, 0.0)
    dur_u = _phase_list(*pars, 0.0, s)
    v_u = _moments(*pars, 0.0, s)[1]
    t_u = _phase_sum(dur_u) if v_u <= v_lim * tol else math.inf
    # (b) touching v_max with the tail tau of peak velocity v_max (see the batch path)
    t_b, dur_b = math.inf, dur_u
    if t_u == math.inf and v_lim < math.inf:
        g_hi = v_lim - _tail_velocity(_scalar_pulses(dist, a_lim, j_lim, s, TAU_MAX), TAU_MAX,
                                      s, ops)
        if g_hi >= 0:
            near: dict[int, tuple[float, float | None]] = {}  # inner roots of nearby tails

            def g(tau: float) -> float:
                return v_lim - _tail_velocity(_scalar_pulses(dist, a_lim, j_lim, s, tau, near),
                                              tau, s, ops)

            _, tau = _root(g, 0.0, TAU_MAX, v_lim - (v_u + 0.0), g_hi, _SETTLED * v_lim)
            dur_b = _phase_list(*_scalar_pulses(dist, a_lim, j_lim, s, tau), tau, s)
            snaps = [sign * s for sign in _PULSE_SIGNS.tolist()]
            if _scalar_peak_velocity(dur_b, snaps) <= v_lim * tol:
                t_b = _phase_sum(dur_b)
    # (c) box cascade with cruise
    widths = scalar_cascade_widths(dist, a_lim, j_lim, s, v_lim if v_lim < math.inf else 1e300)
    lengths = [widths[0] - (widths[1] + widths[2] + widths[3]),
               widths[1] - (widths[2] + widths[3]), widths[2] - widths[3], widths[3]]
    structure = cascade_structure(4)
    dur_c = [max(lengths[row[0]], 0.0) for row in structure]
    t_c = _phase_sum(dur_c)
    if t_u <= min(t_b, t_c):
        durations, signs = dur_u, _PULSE_SIGNS.tolist()
    elif t_b <= t_c:
        durations, signs = dur_b, _PULSE_SIGNS.tolist()
    else:
        durations, signs = dur_c, [float(row[1]) for row in structure]
    snap = math.copysign(s, distance)
    return durations, [sign * snap + 0.0 for sign in signs]
