"""A law convolved with a shaper: impulses and moving averages, again an exact law."""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from collections.abc import Sequence

import numpy as np
from numpy.polynomial import polynomial as P

from .._validation import ParameterError
from ..law import Law, Segment, check_law
from ..shapers import Shaper

__all__ = ["shape"]


def _trimmed(coef: list[float]) -> list[float]:
    """``coef`` without its trailing zeros, at least one term kept."""
    i = len(coef) - 1
    while i > 0 and coef[i] == 0.0:
        i -= 1
    return coef[: i + 1]


def _shifted(coef: Sequence[float] | np.ndarray, offset: float) -> np.ndarray:
    """Ascending coefficients of ``p(offset + x)`` in ``x``, ``p`` given ascending.

    Horner's rule on ``offset + x``, one step ``r <- c_k + r (offset + x)`` per
    coefficient, trailing zeros trimmed after each product and sum: the operations of
    ``Polynomial(coef)(Polynomial([offset, 1]))`` in float arithmetic, one for one,
    so the result is the same to the last bit, without its object overhead.
    """
    c = [float(x) for x in coef]
    r = _trimmed([c[-1] + 0.0])
    for k in range(len(c) - 2, -1, -1):
        # the convolution with (offset, 1) sums from 0.0, which turns -0.0 into 0.0
        product = _trimmed([0.0 + r[0] * offset,
                            *(0.0 + r[i] * offset + r[i - 1] for i in range(1, len(r))),
                            0.0 + r[-1]])
        product[0] = c[k] + product[0]
        r = _trimmed(product)
    return np.array(r)


def _derivative_piece(
    law: Law, j: int, order: int, offset: float, rows: np.ndarray | None = None
) -> tuple[np.ndarray, tuple]:
    """Derivative ``order`` of segment ``j`` re-expanded at local time ``offset``.

    Returns ascending polynomial coefficients in the new local time and the
    harmonic ``(W, hc, hs)`` of that derivative, also re-phased. ``rows`` are the
    derivative's coefficients (:meth:`Law.derivative_coeffs`) if already at hand.
    """
    descending = (law.derivative_coeffs(order) if rows is None else rows)[:, j]
    coef = descending[::-1].astype(float) if descending.size else np.zeros(1)
    if offset:
        coef = _shifted(coef, offset)
    harmonic = (0.0, 0.0, 0.0)
    if law.harmonic is not None and law.harmonic[0, j] != 0.0:
        w, hc, hs = law.harmonic[:, j]
        phase = w * offset + order * math.pi / 2
        c, s = math.cos(phase), math.sin(phase)
        harmonic = (w, w**order * (hc * c + hs * s), w**order * (hs * c - hc * s))
    return coef, harmonic


#: Relative size below which two edges of a shifted law are one instant.
_TIE = 8 * np.finfo(float).eps


class _ShiftedBreaks:
    """The breakpoints of ``law`` shifted by each of ``shifts``, compared exactly.

    The edge ``(i, k)`` is the instant ``P_i + s_k``, ``P_i`` the exact start of
    segment ``i`` (the sum of the exact durations before it, ``P_m = T_f``). Every
    difference of two edges is one correctly rounded sum (``math.fsum``) of
    durations and shifts, never a difference of absolute instants: its sign is
    exact, and a step of 1e-4 s after a cruise of 1e4 s keeps its length to the
    last bit, where ``(t + 1e-4) - t`` would be off by 1e-8 of it.
    """

    def __init__(self, law: Law, shifts: Sequence[float] | np.ndarray) -> None:
        self.durations = np.asarray(law.durations, dtype=float).tolist()
        self.m = len(self.durations)
        self.shifts = [float(s) for s in shifts]
        self.instants = law.breaks.tolist()  # approximate P_i, for the scale of a tie

    def gap(self, i1: int, k1: int, i2: int, k2: int) -> float:
        """``(P_i2 + s_k2) - (P_i1 + s_k1)``, correctly rounded."""
        d = self.durations
        parts = d[i1:i2] if i2 >= i1 else [-x for x in d[i2:i1]]
        return math.fsum([*parts, self.shifts[k2], -self.shifts[k1]])

    def edges(self) -> list[tuple[int, int]]:
        """Every distinct edge, in increasing order."""
        def order(a: tuple[int, int], b: tuple[int, int]) -> int:
            g = self.gap(*a, *b)
            return -1 if g > 0 else (1 if g < 0 else 0)

        every = [(i, k) for k in range(len(self.shifts)) for i in range(self.m + 1)]
        every.sort(key=functools.cmp_to_key(order))
        kept = [every[0]]
        for edge in every[1:]:
            # two edges a rounding apart (a width equal to a duration but for its last
            # bit) are one: a sliver of 1e-17 s is no segment
            i, k = edge
            tie = _TIE * max(abs(self.instants[i] + self.shifts[k]), abs(self.shifts[k]))
            if self.gap(*kept[-1], *edge) > tie:
                kept.append(edge)
        return kept

    def locate(
        self, edge: tuple[int, int], k: int, ahead: float = 0.0
    ) -> tuple[int, float]:
        """Segment ``j`` of the copy shifted by ``s_k`` that holds the instant
        ``edge + ahead`` (``-1`` before the move, ``m`` from its end on) and the local
        time there of ``edge`` (a rounding below 0 where a tie was merged)."""
        lo, hi = -1, self.m  # gap(j) = edge - (P_j + s_k) decreases with j
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if self.gap(mid, k, *edge) + ahead >= 0.0:
                lo = mid
            else:
                hi = mid - 1
        return lo, (self.gap(lo, k, *edge) if lo >= 0 else 0.0)


def _superpose(
    law: Law, shifts: Sequence[float] | np.ndarray, weights: Sequence[float] | np.ndarray,
    order: int,
) -> list[Segment]:
    """Segments of ``sum_k weights[k] * d^order x(t - shifts[k]) / dt^order`` (order >= 1)."""
    grid = _ShiftedBreaks(law, shifts)
    edges = grid.edges()
    rows = law.derivative_coeffs(order)
    segments = []
    for start, stop in itertools.pairwise(edges):
        half = 0.5 * grid.gap(*start, *stop)
        poly = [0.0]
        w_total, hc_total, hs_total = 0.0, 0.0, 0.0
        for k, weight in enumerate(weights):
            j, offset = grid.locate(start, k, half)
            if not 0 <= j < grid.m:
                continue  # at rest before the move, holding after it: derivatives are zero
            coef, (w, hc, hs) = _derivative_piece(law, j, order, offset, rows)
            terms = coef.tolist()
            poly.extend([0.0] * (len(terms) - len(poly)))
            for t, c in enumerate(terms):  # sum_k weight_k coef_k, term by term
                poly[t] += float(weight) * c
            if w:
                if w_total and not math.isclose(w, w_total, rel_tol=1e-12):
                    raise ParameterError(
                        "shape cannot superpose harmonics of different frequencies"
                    )
                w_total = w
                hc_total += weight * hc
                hs_total += weight * hs
        harmonic = (w_total, hc_total, hs_total) if w_total else None
        segments.append(Segment(grid.gap(*start, *stop), tuple(poly), harmonic))
    return segments


def _box_average(law: Law, width: float) -> list:
    """Segments of the acceleration of ``law`` through a moving average of ``width``.

    ``(v(t) - v(t - w)) / w = (1/w) int_{t-w}^{t} a``, written with the acceleration
    alone: where ``t`` and ``t - w`` fall in one segment, as the Taylor series
    ``sum_n (-1)^(n+1) w^(n-1)/n! a^(n-1)(t)``; where they do not, as the integral
    from ``t - w`` to the end of its segment, the whole segments between and the
    integral from the start of the segment of ``t``, each over less than ``w``. The
    velocity itself never appears, so nothing of size ``v`` cancels (a cruise of
    ``1e4`` s at ``1e-2`` m/s averaged over ``1e-4`` s would otherwise leave an
    acceleration of ``1e-14`` m/s^2 and move the end by ``1e-6`` m). Polynomial laws
    only (no harmonic term).
    """
    grid = _ShiftedBreaks(law, (0.0, width))
    durations, m = grid.durations, grid.m
    pint, pval = P.polyint, P.polyval

    def accel(j: int, offset: float) -> np.ndarray:
        return _derivative_piece(law, j, 2, offset)[0]

    increments = [float(pval(h, pint(accel(j, 0.0)))) for j, h in enumerate(durations)]
    segments = []
    for start, stop in itertools.pairwise(grid.edges()):
        half = 0.5 * grid.gap(*start, *stop)
        j1, o1 = grid.locate(start, 0, half)  # the segment of t
        j2, _ = grid.locate(start, 1, half)  # the segment of t - w
        if j1 == j2:  # one segment (or none): the Taylor series of the difference
            term = accel(j1, o1) if 0 <= j1 < m else np.zeros(1)
            poly = np.zeros(term.size)
            factor = 1.0
            for n in range(1, term.size + 1):
                poly += factor * np.pad(term, (0, poly.size - term.size))
                term = P.polyder(term) if term.size > 1 else np.zeros(1)
                factor *= -width / (n + 1)
        else:
            poly = np.zeros(1)
            if j1 < m:  # from the start of the segment of t: A(o1 + x), A(0) = 0
                poly = P.polyadd(poly, _shifted(pint(accel(j1, 0.0)), o1))
            poly[0] += math.fsum(increments[j2 + 1 : j1])
            if j2 >= 0:  # to the end of the segment of t - w: -E(y + x), E(0) = 0 at the end
                tail = grid.gap(j2 + 1, 1, *start)  # y <= 0, exact: no cancellation
                poly = P.polysub(poly, _shifted(pint(accel(j2, durations[j2])), tail))
            poly = poly / width
        segments.append(Segment(grid.gap(*start, *stop), tuple(float(c) for c in poly)))
    return segments


def shape(law: Law, shaper: Shaper) -> Law:
    """The law convolved with a shaper: again an exact, evaluable law.

    Parameters
    ----------
    law : Law
        The move.
    shaper : Shaper
        Impulses ``(amplitudes, times)`` and moving averages ``box_widths``.

    Returns
    -------
    Law
        Named ``"<law>*<shaper>"``, lasting ``T_f + shaper.duration``, same
        distance. Peaks never grow for shapers with non-negative amplitudes.

    Notes
    -----
    Impulses: ``x_s(t) = sum A_i x(t - t_i)`` (its acceleration is superposed and
    integrated exactly). A box of width ``w``: ``x_s'' = (v(t) - v(t - w)) / w``.
    The residual transform is multiplied by the shaper's ``F(p)``.
    """
    law = check_law(law)
    if not isinstance(shaper, Shaper):
        raise ParameterError(f"shaper must be a motion_laws.shapers.Shaper, got {shaper!r}")
    if law.n_segments == 0:
        return law
    name = f"{law.name}*{shaper.name}"
    limits = dict(law.limits)
    current = law
    if shaper.times.size > 1 or shaper.times[0] != 0.0:
        segments = _superpose(current, shaper.times, shaper.amplitudes, 2)
        current = Law.from_segments(name, segments, top=2, distance=law.distance, limits=limits)
    for width in shaper.box_widths:
        if current.harmonic is None:
            segments = _box_average(current, width)
        else:
            segments = _superpose(current, (0.0, width), (1.0 / width, -1.0 / width), 1)
        current = Law.from_segments(name, segments, top=2, distance=law.distance, limits=limits)
    return dataclasses.replace(current, name=name, limits=limits)


