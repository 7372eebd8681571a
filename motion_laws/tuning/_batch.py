"""Every candidate of :func:`~motion_laws.tuning.recommend` over many distances at once.

:func:`candidate_columns` gives, for each candidate of
:func:`~motion_laws.tuning.candidate_laws` and each distance, the move time, the
peak acceleration and jerk and the residual on every mode of a grid, without
building a law per move (docs/theory.md, §12):

* the bang-bang families come from the vectorised planners; the residual of a box
  cascade of widths ``w_k`` is ``|D| (omega/omega_d) prod_k |B(lambda w_k)|``, that
  of the snap phases the sum of their snap steps ``|sum_i S_i e^{-lambda tau_i}| /
  (omega^3 omega_d)`` (``tau_i`` the time from step ``i`` to the end);
* a law convolved with a shaper (the shaped and the tuned candidates) leaves the
  law's residual times the shaper's :func:`~motion_laws.shapers.residual_fraction`,
  which does not depend on the distance; its peaks are those of the shaped top
  derivative, evaluated where it can peak;
* a smooth law without cruise is one shape scaled in time, ``x = D p(t/T)``: its
  residual at ``omega`` is ``|D|`` times that of the unit move at ``omega T/T_1``;
  with a cruise, the halves are the same for every distance and only the cruise
  ``c`` changes, so ``q(c) = q_a - (q_a - q_b) expm1(p (c - c_a)) / expm1(p (c_b -
  c_a))`` from two moves ``a`` and ``b``.

Where a closed form would lose digits (a snap-limited move much shorter than the
mode period) the law is built and :func:`~motion_laws.residual_vibration` called,
as for one move.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._cascade import CascadePlan, cascade_structure
from .._impulses import box_factor
from ..axis import FlexibleMode
from ..frequency import laplace_transform
from ..law import Law
from ..laws import LAWS, REFERENCE_LAW, law_from_snap_plan
from ..planning import (
    SnapPlan,
    plan_bang_bang_acceleration,
    plan_jerk_limited,
    plan_snap_limited,
)
from ..shapers import SHAPERS, Shaper, residual_fraction
from ..vibration import residual_vibration
from .convolution import shape
from .tuned import paper_limits

__all__ = ["CandidateColumns", "candidate_columns"]

#: Relative size below which two instants of a shaped law are one (as in ``shape``).
_TIE = 8 * np.finfo(float).eps
#: Rounding error, relative to ``|D|``, that a closed-form residual may carry; above
#: it the law is built and its residual taken by the exact path.
_RESIDUAL_RTOL = 1e-13
#: Modes times distances held at once by one vectorised residual.
_BLOCK = 1 << 18
#: ... by one call of the exact path on a smooth law's unit move (the exact path sums
#: as many Taylor terms as the longest of its short segments needs: blocks of similar
#: moves sum fewer).
_SMOOTH_BLOCK = 1 << 14


@dataclass(frozen=True)
class CandidateColumns:
    """One candidate over ``N`` distances and ``G`` modes.

    Attributes
    ----------
    kind : str
        ``"plain"``, ``"tuned"`` or ``"shaped"``.
    duration : ndarray, shape (N,)
        Move time (s).
    peak_acceleration, peak_jerk : ndarray, shape (N,)
        ``max |a|`` (m/s^2) and ``max |j|`` (m/s^3, ``inf`` where ``a`` jumps).
    residual : ndarray, shape (N, G)
        Residual vibration (m) on each mode of the grid.
    """

    kind: str
    duration: np.ndarray
    peak_acceleration: np.ndarray
    peak_jerk: np.ndarray
    residual: np.ndarray


@dataclass(frozen=True)
class _Modes:
    """The grid of modes: ``omega``, ``omega_d``, ``lambda = zeta omega - j omega_d``."""

    frequency: np.ndarray
    damping_ratio: np.ndarray

    @property
    def omega(self) -> np.ndarray:
        return 2.0 * math.pi * self.frequency

    @property
    def omega_d(self) -> np.ndarray:
        return self.omega * np.sqrt(1.0 - self.damping_ratio * self.damping_ratio)

    @property
    def lam(self) -> np.ndarray:
        return self.damping_ratio * self.omega - 1j * self.omega_d


def _blocks(n: int, per_row: int) -> list[slice]:
    """Rows ``0 .. n - 1`` in blocks of at most ``_BLOCK`` values."""
    step = max(1, _BLOCK // max(per_row, 1))
    return [slice(i, min(i + step, n)) for i in range(0, n, step)]


# --------------------------------------------------------------------------- residuals
def _cascade_residual(plan: CascadePlan, modes: _Modes) -> np.ndarray:
    """``|D| (omega / omega_d) prod_k |B(lambda w_k)|`` (N, G): a step through boxes."""
    lam = modes.lam
    out = np.abs(plan.distance)[:, None] * (modes.omega / modes.omega_d)[None, :]
    for k in range(plan.order):
        out = out * np.abs(box_factor(lam[None, :] * plan.widths[:, k, None]))
    return out


def _snap_residual(plan: SnapPlan, modes: _Modes) -> tuple[np.ndarray, np.ndarray]:
    """``|sum_i S_i e^{-lambda tau_i}| / (omega^3 omega_d)`` (N, G) and its rounding bound.

    ``S_i`` the snap steps (from rest, to rest), ``tau_i`` the time from step ``i`` to
    the end: summed by Horner's rule from the last step back, one factor
    ``e^{-lambda h}`` per phase (no difference of instants). The bound is
    ``eps (K + omega T_f) sum_i |S_i| e^{-zeta omega tau_i} / (omega^3 omega_d)``.
    """
    n, phases = plan.durations.shape
    zeros = np.zeros((n, 1))
    steps = np.diff(np.concatenate([zeros, plan.snap, zeros], axis=1), axis=1)
    lam, omega = modes.lam, modes.omega
    rate = lam.real  # zeta omega
    scale = omega**3 * modes.omega_d
    growth = (phases + 1) + omega[None, :] * plan.duration[:, None]
    residual = np.empty((n, lam.size))
    bound = np.empty((n, lam.size))
    for rows in _blocks(n, lam.size):
        q = np.repeat(steps[rows, phases, None].astype(complex), lam.size, axis=1)
        size = np.abs(q.real)
        for i in range(phases - 1, -1, -1):
            h = plan.durations[rows, i, None]
            if np.any(h):
                q = q * np.exp(-lam[None, :] * h)
                size = size * np.exp(-rate[None, :] * h)
            q = q + steps[rows, i, None]
            size = size + np.abs(steps[rows, i, None])
        residual[rows] = np.abs(q) / scale
        bound[rows] = np.finfo(float).eps * growth[rows] * size / scale
    return residual, bound


def _law_residuals(laws: list[Law], modes: _Modes) -> np.ndarray:
    """The exact path, law by law (N, G)."""
    return np.array([residual_vibration(law, modes.frequency, modes.damping_ratio)
                     for law in laws]).reshape(len(laws), modes.frequency.size)


# --------------------------------------------------------------------------- shaped peaks
@dataclass(frozen=True)
class _Steps:
    """A piecewise-constant top derivative ``h`` of order ``n`` per move, and its first
    two integrals ``H_1``, ``H_2`` (the derivatives of order ``n - 1``, ``n - 2``).

    Segment ``l`` lasts ``durations[:, l]`` with ``h = values[:, l]``; ``starts`` and
    ``ends`` (2, N, m) hold ``H_1``, ``H_2`` at its start (exact on a plateau, as
    :func:`~motion_laws.laws.law_from_plan` gives them) and at its end (its own
    expression). ``offsets[:, j, k] = b_k - b_j`` are sums of durations, never
    differences of instants: an instant is ``b_j + delta`` with a short ``delta``, and
    its local time in segment ``k`` is ``delta - offsets[:, j, k]`` from the start or
    ``delta - offsets[:, j, k + 1]`` from the end, whichever is nearer: exact to the
    rounding of the shaper's times, however long the move.
    """

    durations: np.ndarray
    values: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    offsets: np.ndarray
    breaks: np.ndarray

    @classmethod
    def of_cascade(cls, plan: CascadePlan) -> _Steps:
        """The order-``n`` derivative of the box cascade (docs/theory.md, §4)."""
        widths = plan.widths
        n = plan.order
        lengths = [widths[:, i] - widths[:, i + 1 :].sum(axis=1) for i in range(n - 1)]
        lengths = [np.where(x > _TIE * widths[:, i], x, 0.0) for i, x in enumerate(lengths)]
        lengths.append(widths[:, n - 1])
        heights = plan.distance[:, None] / np.cumprod(widths, axis=1)  # D / (w_1 ... w_k)
        rows = cascade_structure(n)
        h = np.stack([lengths[row[0]] for row in rows], axis=1)
        c = np.array([row[1] for row in rows], dtype=float)[None, :] * heights[:, -1:]
        starts, ends = np.zeros((2, *h.shape)), np.zeros((2, *h.shape))
        carried = np.zeros((2, h.shape[0]))
        for seg, (_, _, order, order_sign) in enumerate(rows):
            for r in (1, 2):
                level = n - r  # the derivative H_r is
                if order and level == order:
                    carried[r - 1] = order_sign * heights[:, order - 1]
                elif order and order < level:
                    carried[r - 1] = 0.0
            starts[:, :, seg] = carried
            ends[0, :, seg] = carried[0] + c[:, seg] * h[:, seg]
            ends[1, :, seg] = carried[1] + h[:, seg] * (carried[0] + 0.5 * c[:, seg] * h[:, seg])
            carried = ends[:, :, seg].copy()
        m = h.shape[1]
        offsets = np.zeros((h.shape[0], m + 1, m + 1))
        for j in range(m + 1):
            offsets[:, j, j + 1 :] = np.cumsum(h[:, j:], axis=1)
            offsets[:, j, :j] = -np.cumsum(h[:, :j][:, ::-1], axis=1)[:, ::-1]
        breaks = np.concatenate([np.zeros((h.shape[0], 1)), np.cumsum(h, axis=1)], axis=1)
        return cls(h, c, starts, ends, offsets, breaks)

    def _offsets(self, j: np.ndarray) -> np.ndarray:
        """``b_k - b_j`` for every ``k``, shape ``j.shape + (m + 1,)``."""
        return self.offsets[np.arange(j.shape[0])[:, None], j]

    def at(self, j: np.ndarray, delta: np.ndarray, order: int) -> np.ndarray:
        """``H_order`` (0: ``h``) at the instants ``b_j + delta`` (N, P): zero before the
        move and from its end on (rest to rest)."""
        g = self._offsets(j)
        m = self.values.shape[1]
        k = (g <= delta[..., None]).sum(axis=-1) - 1  # -1 before, m after
        inside = (k >= 0) & (k < m)
        kc = np.clip(k, 0, m - 1)
        rows = np.arange(j.shape[0])[:, None]
        c = self.values[rows, kc]
        if order == 0:
            return np.where(inside, c, 0.0)
        take = np.take_along_axis
        u = delta - take(g, kc[..., None], axis=-1)[..., 0]
        v = delta - take(g, kc[..., None] + 1, axis=-1)[..., 0]
        end = np.abs(v) < np.abs(u)
        x = np.where(end, v, u)
        first = np.where(end, self.ends[0][rows, kc], self.starts[0][rows, kc])
        if order == 1:
            value = first + c * x
        else:
            second = np.where(end, self.ends[1][rows, kc], self.starts[1][rows, kc])
            value = second + x * (first + 0.5 * c * x)
        return np.where(inside, value, 0.0)

    def window(self, j: np.ndarray, delta: np.ndarray, width: float, order: int) -> np.ndarray:
        """``int H_order`` (order 0 or 1) over ``[b_j + delta - width, b_j + delta]``:
        segment by segment, each piece in the local time of its nearer end."""
        g = self._offsets(j)
        rows = np.arange(j.shape[0])[:, None]
        total = np.zeros(delta.shape)
        for seg in range(self.values.shape[1]):
            h = self.durations[rows, seg]
            lo_f, hi_f = delta - width - g[..., seg], delta - g[..., seg]  # from the start
            lo_b, hi_b = delta - width - g[..., seg + 1], delta - g[..., seg + 1]  # from the end
            end = np.abs(lo_b + hi_b) < np.abs(lo_f + hi_f)
            lo = np.where(end, np.clip(lo_b, -h, 0.0), np.clip(lo_f, 0.0, h))
            hi = np.where(end, np.clip(hi_b, -h, 0.0), np.clip(hi_f, 0.0, h))
            length = np.maximum(hi - lo, 0.0)
            c = self.values[rows, seg]
            if order == 0:
                total = total + c * length
            else:
                level = np.where(end, self.ends[0][rows, seg], self.starts[0][rows, seg])
                total = total + length * (level + 0.5 * c * (hi + lo))
        return total


def _shaped(
    steps: _Steps, shaper: Shaper, j: np.ndarray, delta: np.ndarray, order: int
) -> np.ndarray:
    """``sum_i A_i g(b_j + delta - t_i)`` with ``g = H_order``, or with one box of width
    ``w`` its moving average ``(1/w) int_{y-w}^{y} H_order`` (``order = -1``: the
    difference quotient ``(h(y) - h(y - w)) / w``)."""
    out = np.zeros(delta.shape)
    for amplitude, time in zip(shaper.amplitudes.tolist(), shaper.times.tolist(), strict=True):
        y = delta - time
        if shaper.box_widths:
            (w,) = shaper.box_widths
            if order < 0:
                g = (steps.at(j, y, 0) - steps.at(j, y - w, 0)) / w
            else:
                g = steps.window(j, y, w, order) / w
        else:
            g = steps.at(j, y, order)
        out = out + amplitude * g
    return out


def _sorted_points(steps: _Steps, shaper: Shaper) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every breakpoint ``b_j + s`` of the shaped derivatives, sorted per move: the
    indices ``j``, the shifts ``s`` and the gaps to the next point (N, P)."""
    shifts = np.add.outer(shaper.times, [0.0, *shaper.box_widths]).ravel()
    n, m1 = steps.breaks.shape
    j = np.broadcast_to(np.repeat(np.arange(m1), shifts.size), (n, m1 * shifts.size))
    s = np.broadcast_to(np.tile(shifts, m1), j.shape)
    order = np.argsort(steps.breaks[np.arange(n)[:, None], j] + s, axis=1, kind="stable")
    j, s = np.take_along_axis(j, order, axis=1), np.take_along_axis(s, order, axis=1)
    rows = np.arange(n)[:, None]
    gap = steps.offsets[rows, j[:, :-1], j[:, 1:]] + (s[:, 1:] - s[:, :-1])
    return j, s, gap


def _shaped_peak(steps: _Steps, shaper: Shaper, top: int, order: int) -> np.ndarray:
    """``max |d^order x_s / dt^order|`` of the law of top derivative ``h`` (order
    ``top``) convolved with ``shaper`` (impulses, at most one box)."""
    boxes = len(shaper.box_widths)
    degree = top - order + boxes  # of the pieces of the shaped derivative
    if degree < 0:  # the derivative below jumps at 0 (from rest): a Dirac impulse
        return np.full(steps.breaks.shape[0], np.inf)
    below = top - order  # integrals of h
    j, s, gap = _sorted_points(steps, shaper)
    if degree == 0:  # piecewise constant: between the points, slivers of a rounding merged
        x = np.abs(steps.breaks[np.arange(j.shape[0])[:, None], j] + s)
        tie = _TIE * np.maximum(x[:, :-1], x[:, 1:])
        keep = gap > tie
        mid_j = np.where(keep, j[:, :-1], j[:, :1])
        mid_s = np.where(keep, s[:, :-1] + 0.5 * gap, s[:, :1])
        return np.abs(_shaped(steps, shaper, mid_j, mid_s, below)).max(axis=1)
    values = _shaped(steps, shaper, j, s, below)
    if degree == 2:  # piecewise quadratic: also where its derivative (linear) vanishes
        slope = _shaped(steps, shaper, j, s, below - 1)
        s0, s1 = slope[:, :-1], slope[:, 1:]
        cross = s0 * s1 < 0.0
        with np.errstate(invalid="ignore", divide="ignore"):
            fraction = np.where(cross, s0 / (s0 - s1), 0.0)
        vertex = _shaped(steps, shaper, j[:, :-1], s[:, :-1] + fraction * gap, below)
        values = np.concatenate([values, vertex], axis=1)
    return np.abs(values).max(axis=1)


# --------------------------------------------------------------------------- candidates
def _plain_cascade(plan: CascadePlan, modes: _Modes) -> tuple[CandidateColumns, _Steps]:
    peaks = [plan.peak(k) if k <= plan.order else np.full(plan.distance.shape, np.inf)
             for k in (2, 3)]
    columns = CandidateColumns("plain", plan.duration, peaks[0], peaks[1],
                               _cascade_residual(plan, modes))
    return columns, _Steps.of_cascade(plan)


def _plain_snap(plan: SnapPlan, modes: _Modes) -> CandidateColumns:
    residual, bound = _snap_residual(plan, modes)
    coarse = np.flatnonzero((bound > _RESIDUAL_RTOL * np.abs(plan.distance)[:, None]).any(axis=1))
    if coarse.size:
        laws = [law_from_snap_plan("snap_limited", SnapPlan(
            plan.distance[i], plan.durations[i], plan.snap[i]), {}) for i in coarse]
        residual[coarse] = _law_residuals(laws, modes)
    return CandidateColumns("plain", plan.duration, plan.peak(2), plan.peak(3), residual)


def _through(
    kind: str, base: CandidateColumns, steps: _Steps, top: int, shaper: Shaper, modes: _Modes,
    base_laws: Callable[[], list[Law]],
) -> CandidateColumns:
    """The base law convolved with ``shaper``: its residual times the shaper's fraction.

    The peaks are evaluated for impulses and at most one box (every registry shaper);
    a longer cascade of boxes is shaped law by law (``base_laws``).
    """
    if len(shaper.box_widths) > 1:
        return _built(kind, [shape(law, shaper) for law in base_laws()], modes)
    fraction = residual_fraction(shaper, modes.frequency, modes.damping_ratio)
    return CandidateColumns(
        kind, base.duration + shaper.duration, _shaped_peak(steps, shaper, top, 2),
        _shaped_peak(steps, shaper, top, 3), base.residual * np.asarray(fraction)[None, :],
    )


def _smooth(
    name: str, distance: np.ndarray, a_max: float, v_max: float | None, modes: _Modes
) -> CandidateColumns:
    """A smooth law: one shape scaled in time, or its halves around a cruise."""
    build = LAWS[name].function
    unit = build(1.0, a_max=a_max)
    dist = np.abs(distance)
    scale = np.sqrt(dist)  # T / T_1 without cruise
    cruise = (np.zeros(dist.shape, dtype=bool) if v_max is None
              else unit.peaks.velocity * scale > v_max)
    n = dist.size
    duration, peak_a, peak_j = np.empty(n), np.empty(n), np.empty(n)
    residual = np.empty((n, modes.frequency.size))
    short = np.flatnonzero(~cruise)
    if short.size:
        k = scale[short]
        duration[short] = unit.duration * k
        peak_a[short] = unit.peaks.acceleration * (dist[short] / (k * k))
        peak_j[short] = unit.peaks.jerk * (dist[short] / (k * k * k))
        # by distance, in small blocks: a block of short moves needs short Taylor series
        ordered = short[np.argsort(dist[short], kind="stable")]
        step = max(1, _SMOOTH_BLOCK // modes.frequency.size)
        for part in range(0, ordered.size, step):
            rows = ordered[part : part + step]
            residual[rows] = dist[rows, None] * residual_vibration(
                unit, modes.frequency[None, :] * scale[rows, None], modes.damping_ratio[None, :])
    long = np.flatnonzero(cruise)
    if long.size:
        assert v_max is not None  # a cruise needs a velocity limit
        first = long[np.argmin(dist[long])]
        law_a = build(float(dist[first]), a_max=a_max, v_max=v_max)
        # b: a cruise longer by half a period of the fastest mode, where expm1(p delta)
        # is farthest from 0 over the grid
        delta = math.pi / float(modes.omega_d.max())
        law_b = build(float(dist[first]) + v_max * delta, a_max=a_max, v_max=v_max)
        p = -modes.lam
        # q(T_f) = int a(T_f - t) e^{-lambda t} dt = -A(lambda): the acceleration of a
        # smooth law is odd about mid-move, and A at lambda (Re > 0) never overflows
        q_a, q_b = (-np.asarray(laplace_transform(law, modes.lam)) for law in (law_a, law_b))
        shift = (dist[long] - dist[first]) / v_max  # c - c_a
        q = q_a - (q_a - q_b) * (np.expm1(p[None, :] * shift[:, None])
                                 / np.expm1(p * delta)[None, :])
        residual[long] = np.abs(q) / modes.omega_d
        duration[long] = law_a.duration + shift
        peak_a[long] = law_a.peaks.acceleration
        peak_j[long] = law_a.peaks.jerk
    return CandidateColumns("plain", duration, peak_a, peak_j, residual)


def _built(kind: str, laws: list[Law], modes: _Modes) -> CandidateColumns:
    """A candidate the closed forms do not cover: law by law."""
    return CandidateColumns(
        kind,
        np.array([law.duration for law in laws]),
        np.array([law.peaks.acceleration for law in laws]),
        np.array([law.peaks.jerk for law in laws]),
        _law_residuals(laws, modes),
    )


def candidate_columns(
    distance: np.ndarray,
    mode: FlexibleMode,
    *,
    a_max: float,
    v_max: float | None,
    j_max: float | None,
    s_max: float | None,
    frequencies: np.ndarray,
    damping_ratios: np.ndarray,
) -> dict[str, CandidateColumns]:
    """Every candidate of :func:`~motion_laws.tuning.candidate_laws`, over many moves.

    Parameters
    ----------
    distance : ndarray, shape (N,)
        Signed move distances (m), checked: each != 0 and within the supported range.
    mode : FlexibleMode
        The nominal mode the tuned and shaped candidates are designed for.
    a_max, v_max, j_max, s_max : float or None
        Limits, as :func:`~motion_laws.tuning.candidate_laws` takes them (``j_max`` and
        ``s_max`` default to the paper's rule).
    frequencies, damping_ratios : ndarray, shape (G,)
        The grid of modes (Hz, dimensionless), paired element by element.

    Returns
    -------
    dict
        ``candidate -> CandidateColumns``, in the order of ``candidate_laws`` (each
        holds ``N x G`` residuals: :func:`~motion_laws.tuning.recommend` calls this on
        blocks of moves); row
        ``i`` equals what the laws of ``candidate_laws(distance[i], ...)`` give, to
        rounding (1e-12 relative; residuals relative to ``|D|``).

    Notes
    -----
    The closed forms are derived in docs/theory.md, §12.
    """
    modes = _Modes(np.asarray(frequencies, dtype=float), np.asarray(damping_ratios, dtype=float))
    jerk, snap = paper_limits(a_max, mode.frequency, j_max=j_max, s_max=s_max)
    pool = {"a_max": a_max, "v_max": v_max, "j_max": jerk, "s_max": snap}
    cascades: dict[str, Callable[..., CascadePlan]] = {
        "bang_bang_acceleration": plan_bang_bang_acceleration,
        "jerk_limited": plan_jerk_limited,
    }
    out: dict[str, CandidateColumns] = {}
    bases: dict[str, tuple[CandidateColumns, _Steps, int]] = {}
    for name, spec in LAWS.items():
        limits = {k: pool[k] for k in spec.limits}
        if name in cascades:
            plan = cascades[name](distance, v_max=v_max, **limits)
            out[name], steps = _plain_cascade(plan, modes)
            bases[name] = (out[name], steps, plan.order)
        elif name == "snap_limited":
            out[name] = _plain_snap(plan_snap_limited(
                distance, a_max=a_max, j_max=jerk, s_max=snap, v_max=v_max), modes)
        elif spec.family in ("harmonic", "polynomial") and spec.limits == ("a_max",):
            out[name] = _smooth(name, distance, a_max, v_max, modes)
        else:  # a family the closed forms do not know
            out[name] = _built("plain", [spec.build(float(d), **pool) for d in distance], modes)

    def plain(name: str) -> Callable[[], list[Law]]:
        return lambda: [LAWS[name].build(float(d), **pool) for d in distance]

    # the tuned laws: the trapezoid and the plain jerk-limited law (j_max = the paper's
    # rule unless given, as tuned_snap_limited takes it) through the damped box
    damped = SHAPERS["damped_box"].build(mode.frequency, mode.damping_ratio)
    for name, base_name in (("tuned_jerk_limited", REFERENCE_LAW),
                            ("tuned_snap_limited", "jerk_limited")):
        out[name] = _through("tuned", *bases[base_name], damped, modes, plain(base_name))
    for name, shaper_spec in SHAPERS.items():
        shaper = shaper_spec.build(mode.frequency, mode.damping_ratio)
        out[f"{REFERENCE_LAW}*{name}"] = _through(
            "shaped", *bases[REFERENCE_LAW], shaper, modes, plain(REFERENCE_LAW))
    return out
