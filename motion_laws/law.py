"""The motion law as an immutable value.

A :class:`Law` is a rest-to-rest reference ``x_ref(t)`` on ``[0, T_f]`` stored
segment by segment, in the layout of :class:`scipy.interpolate.PPoly`: the
breakpoints ``breaks`` (``m + 1`` of them) and, for segment ``i``, the local
power-basis coefficients ``coeffs[:, i]`` of the position in ``u = t - breaks[i]``
(highest power first). Harmonic laws add, per segment, one exact harmonic term
``hc cos(W u) + hs sin(W u)`` to the position (``harmonic[:, i] = (W, hc, hs)``).

Every derivative is evaluated segment-locally, so nothing cancels between
segments however long the move or short the step. Before ``0`` the law is at
rest at ``0``; from ``T_f`` on it holds its final state (position ``D``, all
derivatives zero), as Ruckig's ``at_time`` does.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType

import numpy as np
import pandas as pd

from ._validation import ParameterError, check_finite, check_positive

__all__ = ["DERIVATIVE_NAMES", "Law", "Peaks", "Segment"]

#: Column names of the derivatives of the position, by order.
DERIVATIVE_NAMES = ("position", "velocity", "acceleration", "jerk", "snap")

MAX_ORDER = len(DERIVATIVE_NAMES) - 1


@dataclass(frozen=True)
class Peaks:
    """Peak absolute values of a law's derivatives, in SI units.

    An infinite value means the derivative contains a Dirac impulse: the
    derivative one order lower jumps somewhere (for example the jerk of a
    bang-bang acceleration law).

    Attributes
    ----------
    velocity : float
        ``max |v|`` (m/s).
    acceleration : float
        ``max |a|`` (m/s^2).
    jerk : float
        ``max |j|`` (m/s^3).
    snap : float
        ``max |s|`` (m/s^4).
    """

    velocity: float
    acceleration: float
    jerk: float
    snap: float

    def __getitem__(self, order: int) -> float:
        """Peak of the derivative of ``order`` (1..4)."""
        return (self.velocity, self.acceleration, self.jerk, self.snap)[order - 1]


@dataclass(frozen=True)
class Segment:
    """A piece of a derivative of a law, as built by the generators.

    The derivative of order ``top`` is ``poly(u) + hc cos(W u) + hs sin(W u)``
    on ``0 <= u < duration``, with ``poly`` in ascending powers of ``u``.
    """

    duration: float
    poly: Sequence[float]
    harmonic: tuple[float, float, float] | None = None


def _check_order(order: int) -> int:
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)):
        raise ParameterError(f"order must be an integer in 0..{MAX_ORDER}, got {order!r}")
    if not 0 <= order <= MAX_ORDER:
        raise ParameterError(f"order must be in 0..{MAX_ORDER}, got {order}")
    return int(order)


def _integrate_once(
    poly: list[float], harmonic: tuple[float, float, float] | None, start: float
) -> tuple[list[float], tuple[float, float, float] | None]:
    """Antiderivative of ``poly + harmonic`` that equals ``start`` at ``u = 0``."""
    if harmonic is None:
        return [start] + [c / (k + 1) for k, c in enumerate(poly)], None
    w, hc, hs = harmonic
    # int(hc cos + hs sin) = (-hs/w) cos + (hc/w) sin
    new = (w, -hs / w, hc / w)
    return [start - new[1]] + [c / (k + 1) for k, c in enumerate(poly)], new


def _value(poly: Sequence[float], harmonic: tuple[float, float, float] | None, u: float) -> float:
    value = 0.0
    for c in reversed(poly):
        value = value * u + c
    if harmonic is not None:
        w, hc, hs = harmonic
        value += hc * math.cos(w * u) + hs * math.sin(w * u)
    return value


@dataclass(frozen=True, eq=False)
class Law:
    """A rest-to-rest motion law, exact at any instant.

    Parameters
    ----------
    name : str
        Registry name of the law family (``"jerk_limited"``, ...).
    breaks : ndarray, shape (m + 1,)
        Segment boundaries (s), ``breaks[0] = 0``, ``breaks[-1] = T_f``.
    coeffs : ndarray, shape (k, m)
        Position coefficients of each segment in the local power basis, highest
        power first (the :class:`scipy.interpolate.PPoly` layout).
    distance : float
        Signed move distance ``D`` (m).
    limits : mapping of str to float
        The limits (or the duration) the law was built from.
    harmonic : ndarray, shape (3, m), optional
        Per segment ``(W, hc, hs)`` (rad/s, m, m): the position term
        ``hc cos(W u) + hs sin(W u)``; ``None`` for a purely polynomial law.

    Notes
    -----
    Use the generators (:func:`motion_laws.jerk_limited`, ...) rather than this
    constructor. ``evaluate`` returns the regular part of each derivative; where
    a derivative jumps (a bang-bang step), the next one holds a Dirac impulse,
    reported as an infinite peak by :attr:`peaks`.
    """

    name: str
    breaks: np.ndarray
    coeffs: np.ndarray
    distance: float
    limits: Mapping[str, float] = field(default_factory=dict)
    harmonic: np.ndarray | None = None

    def __post_init__(self) -> None:
        breaks = np.array(self.breaks, dtype=float)
        coeffs = np.array(self.coeffs, dtype=float)
        if breaks.ndim != 1 or breaks.size < 1 or breaks[0] != 0.0:
            raise ParameterError("breaks must be a 1-d array starting at 0")
        if np.any(np.diff(breaks) < 0) or not np.all(np.isfinite(breaks)):
            raise ParameterError("breaks must be finite and non-decreasing")
        if coeffs.ndim != 2 or coeffs.shape[1] != breaks.size - 1:
            raise ParameterError(
                f"coeffs must have shape (k, {breaks.size - 1}), got {coeffs.shape}"
            )
        harmonic = self.harmonic
        if harmonic is not None:
            harmonic = np.array(harmonic, dtype=float)
            if harmonic.shape != (3, breaks.size - 1):
                raise ParameterError(
                    f"harmonic must have shape (3, {breaks.size - 1}), got {harmonic.shape}"
                )
            harmonic.setflags(write=False)
        breaks.setflags(write=False)
        coeffs.setflags(write=False)
        object.__setattr__(self, "breaks", breaks)
        object.__setattr__(self, "coeffs", coeffs)
        object.__setattr__(self, "harmonic", harmonic)
        object.__setattr__(self, "distance", float(self.distance))
        object.__setattr__(self, "limits", MappingProxyType(dict(self.limits)))

    # ------------------------------------------------------------------ building
    @classmethod
    def from_segments(
        cls,
        name: str,
        segments: Sequence[Segment],
        *,
        top: int,
        distance: float,
        limits: Mapping[str, float],
    ) -> Law:
        """Build a law by integrating its derivative of order ``top`` from rest.

        Parameters
        ----------
        name : str
            Law name.
        segments : sequence of Segment
            The derivative of order ``top`` (1..4), segment by segment.
        top : int
            Order of the derivative the segments describe.
        distance : float
            The move's signed distance; the integrated end position is checked
            against it (relative 1e-9).
        limits : mapping
            The limits the law was built from.

        Notes
        -----
        The state at each breakpoint is carried from one segment to the next
        with exact Taylor steps (as Ruckig integrates its jerk phases), so every
        segment's polynomial is local.
        """
        top = _check_order(top)
        segments = [s for s in segments if s.duration > 0.0]
        if not segments:
            return cls(name, np.zeros(1), np.zeros((1, 0)), 0.0, limits)
        state = [0.0] * top  # position, velocity, ... up to order top - 1
        has_harmonic = any(s.harmonic is not None for s in segments)
        polys: list[list[float]] = []
        harmonics: list[tuple[float, float, float]] = []
        for seg in segments:
            poly = [float(c) for c in seg.poly]
            harm = seg.harmonic
            integrated = [(poly, harm)]
            for k in range(top - 1, -1, -1):
                poly, harm = _integrate_once(poly, harm, state[k])
                integrated.append((poly, harm))
            # integrated[-1] is the position; integrated[top - k] the order-k derivative
            state = [_value(*integrated[top - k], seg.duration) for k in range(top)]
            polys.append(poly)
            harmonics.append(harm if harm is not None else (0.0, 0.0, 0.0))
        end = state[0]
        if not math.isclose(end, distance, rel_tol=1e-9, abs_tol=1e-300):
            raise AssertionError(f"{name}: integrated end {end!r} != distance {distance!r}")
        degree = max(len(p) for p in polys)
        coeffs = np.zeros((degree, len(polys)))
        for i, p in enumerate(polys):
            coeffs[degree - len(p) :, i] = p[::-1]
        breaks = np.concatenate([[0.0], np.cumsum([s.duration for s in segments])])
        harmonic = np.array(harmonics).T if has_harmonic else None
        return cls(name, breaks, coeffs, distance, limits, harmonic)

    # ------------------------------------------------------------------ properties
    @property
    def duration(self) -> float:
        """Move time ``T_f`` (s)."""
        return float(self.breaks[-1])

    @property
    def n_segments(self) -> int:
        """Number of segments ``m``."""
        return self.breaks.size - 1

    def final_state(self, order: int) -> float:
        """Value held from ``T_f`` on by the derivative of ``order``."""
        return self.distance if order == 0 else 0.0

    # ------------------------------------------------------------------ evaluation
    def evaluate(self, t: object, order: int = 0) -> np.ndarray:
        """Derivative ``order`` (0..4: position..snap) of the law at instants ``t``.

        Parameters
        ----------
        t : array_like
            Instants (s), any shape; finite.
        order : int
            0 position (m), 1 velocity (m/s), 2 acceleration (m/s^2),
            3 jerk (m/s^3), 4 snap (m/s^4).

        Returns
        -------
        ndarray
            Same shape as ``t``. Before ``0`` the law is at rest at 0; from
            ``T_f`` on it holds its final state. At a breakpoint, the segment
            that starts there is used (right limit).
        """
        return self.evaluate_orders(t, (order,))[0]

    def evaluate_orders(self, t: object, orders: Sequence[int] = (0, 1, 2, 3, 4)) -> np.ndarray:
        """Several derivatives at once, sharing the segment search.

        Returns an array of shape ``(len(orders),) + shape(t)``.
        """
        orders = [_check_order(o) for o in orders]
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            check_finite("t", t)
        out = np.empty((len(orders), *t.shape))
        m = self.n_segments
        if m == 0:
            for i, order in enumerate(orders):
                out[i] = self.final_state(order)
            return out
        tc = np.clip(t, 0.0, self.duration)
        idx = np.clip(np.searchsorted(self.breaks, tc, side="right") - 1, 0, m - 1)
        u = tc - self.breaks[idx]
        gathered = self.coeffs[:, idx]  # (k, ...) coefficients of each instant's segment
        k = gathered.shape[0]
        after = t >= self.duration
        before = t < 0.0
        if self.harmonic is not None:
            w = self.harmonic[0, idx]
            hc = self.harmonic[1, idx]
            hs = self.harmonic[2, idx]
            cos_wu = np.cos(w * u)
            sin_wu = np.sin(w * u)
        for row, order in enumerate(orders):
            # Horner on the order-th derivative: power p contributes p!/(p-order)!
            value = np.zeros(t.shape)
            for i in range(k - order):
                p = k - 1 - i
                value = value * u + gathered[i] * math.perm(p, order)
            if self.harmonic is not None:
                # d^n/du^n [hc cos + hs sin] = w^n [hc cos(wu + n pi/2) + hs sin(wu + n pi/2)]
                c, s = [(cos_wu, sin_wu), (-sin_wu, cos_wu), (-cos_wu, -sin_wu), (sin_wu, -cos_wu)][
                    order % 4
                ]
                value = value + w**order * (hc * c + hs * s)
            out[row] = np.where(after, self.final_state(order), np.where(before, 0.0, value))
        return out

    def sample(self, dt: float | None = None, *, timepts: object = None) -> pd.DataFrame:
        """Sample the law on a uniform grid of step ``dt`` or at given ``timepts``.

        Parameters
        ----------
        dt : float, optional
            Sampling step (s), > 0. The grid runs from 0 to ``T_f`` inclusive.
        timepts : array_like, optional
            Instants (s) to sample at instead of a uniform grid.

        Returns
        -------
        pandas.DataFrame
            Columns ``time`` (s), ``position`` (m), ``velocity`` (m/s),
            ``acceleration`` (m/s^2), ``jerk`` (m/s^3), ``snap`` (m/s^4).
        """
        if (dt is None) == (timepts is None):
            raise ParameterError("give exactly one of dt or timepts")
        if timepts is None:
            dt = check_positive("dt", dt)
            n = math.floor(self.duration / dt + 1e-9)
            timepts = np.arange(n + 1) * dt
            if timepts[-1] < self.duration:
                timepts = np.append(timepts, self.duration)
        timepts = np.asarray(check_finite("timepts", timepts), dtype=float).ravel()
        values = self.evaluate_orders(timepts)
        return pd.DataFrame({"time": timepts, **dict(zip(DERIVATIVE_NAMES, values))})

    # ------------------------------------------------------------------ transforms
    def scaled(self, *, duration: float) -> Law:
        """The same shape and distance, time-scaled to last ``duration``.

        Notes
        -----
        ``x_new(t) = x(t T_f / duration)``: peaks of order ``k`` scale by
        ``(T_f / duration)^k``. The result records ``limits = {"duration": ...}``.
        """
        duration = check_positive("duration", duration)
        if self.n_segments == 0:
            raise ParameterError("a law of zero distance cannot be scaled to a duration")
        k = duration / self.duration
        powers = np.arange(self.coeffs.shape[0] - 1, -1, -1)[:, None]
        coeffs = self.coeffs / k**powers
        harmonic = None
        if self.harmonic is not None:
            harmonic = self.harmonic.copy()
            harmonic[0] /= k
        return Law(self.name, self.breaks * k, coeffs, self.distance, {"duration": duration}, harmonic)

    # ------------------------------------------------------------------ peaks
    def _segment_extremum(self, i: int, order: int) -> float:
        """Max of ``|derivative order|`` over segment ``i`` (closed interval)."""
        h = self.breaks[i + 1] - self.breaks[i]
        k = self.coeffs.shape[0]
        poly = np.array(
            [self.coeffs[j, i] * math.perm(k - 1 - j, order) for j in range(k - order)]
        )
        harmonic = self.harmonic is not None and self.harmonic[0, i] != 0.0 and (
            self.harmonic[1, i] != 0.0 or self.harmonic[2, i] != 0.0
        )
        if not harmonic:
            candidates = [0.0, h]
            if poly.size > 2:
                deriv = np.polyder(poly)
                roots = np.roots(deriv)
                candidates += [r.real for r in roots if abs(r.imag) <= 1e-9 * max(h, 1) and 0 < r.real < h]
            return float(np.max(np.abs(np.polyval(poly, np.array(candidates)))))
        # Harmonic: dense scan, then a bounded refinement around each local maximum.
        from scipy.optimize import minimize_scalar

        w = self.harmonic[0, i]
        n = max(65, int(8 * w * h / (2 * math.pi)) * 8 + 1)
        u = np.linspace(0.0, h, n)
        base = self.breaks[i]

        def f(x: np.ndarray) -> np.ndarray:
            return np.abs(self.evaluate(np.minimum(base + x, np.nextafter(self.breaks[i + 1], 0)), order))

        vals = f(u)
        best = float(vals.max())
        for j in np.flatnonzero((vals[1:-1] >= vals[:-2]) & (vals[1:-1] >= vals[2:])) + 1:
            res = minimize_scalar(
                lambda x: -float(f(np.array(x))), bounds=(u[j - 1], u[j + 1]), method="bounded",
                options={"xatol": 1e-12 * h},
            )
            best = max(best, -float(res.fun))
        return best

    def _jump(self, order: int) -> float:
        """Largest jump of the derivative ``order`` at the breakpoints (ends included)."""
        if self.n_segments == 0:
            return 0.0
        # left limits: each segment's own expression at its end
        k = self.coeffs.shape[0]
        h = np.diff(self.breaks)
        left = np.zeros(self.n_segments)
        for j in range(k - order):
            left = left * h + self.coeffs[j] * math.perm(k - 1 - j, order)
        if self.harmonic is not None:
            w, hc, hs = self.harmonic
            ph = w * h + order * math.pi / 2
            left = left + w**order * (hc * np.cos(ph) + hs * np.sin(ph))
        right = self.evaluate_orders(self.breaks[:-1], (order,))[0]
        before = np.concatenate([[0.0], left])
        after = np.concatenate([right, [self.final_state(order)]])
        return float(np.max(np.abs(after - before)))

    @cached_property
    def peaks(self) -> Peaks:
        """Peak ``|v|, |a|, |j|, |s|`` over the move (``inf`` for a Dirac impulse)."""
        values = []
        for order in range(1, MAX_ORDER + 1):
            if self.n_segments == 0:
                values.append(0.0)
                continue
            peak = max(self._segment_extremum(i, order) for i in range(self.n_segments))
            lower = values[-1] if values else abs(self.distance)
            if values and math.isinf(values[-1]):
                peak = math.inf
            elif self._jump(order - 1) > 1e-9 * max(lower, 1e-300):
                peak = math.inf
            values.append(peak)
        return Peaks(*values)

    @cached_property
    def continuity(self) -> int:
        """Highest derivative order (up to 3, jerk) continuous everywhere, ends included.

        A derivative that jumps puts a Dirac impulse in the next one, whose peak is
        then infinite: the continuity is two orders below the first infinite peak.
        """
        for order in range(1, MAX_ORDER + 1):
            if math.isinf(self.peaks[order]):
                return order - 2
        return MAX_ORDER - 1

    def __repr__(self) -> str:
        limits = ", ".join(f"{k}={v:g}" for k, v in self.limits.items())
        return (
            f"Law({self.name!r}, distance={self.distance:g}, duration={self.duration:.9g}, "
            f"{limits})"
        )
