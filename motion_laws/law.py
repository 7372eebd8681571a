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

Each segment keeps its exact duration (``durations``); the breakpoints are
their running sums, rounded down where needed so that the local time
``t - breaks[i]`` of an instant inside segment ``i`` never exceeds
``durations[i]``. A short segment deep into a long move (a jerk step of a
microsecond after a cruise of an hour) is thus never evaluated past its end,
where its polynomial would overshoot the limits.
"""

from __future__ import annotations

import cmath
import functools
import math
import struct
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import cast

import numpy as np
import pandas as pd

from ._validation import (
    ParameterError,
    ParameterTypeError,
    check_finite,
    check_instance,
    check_integer,
    check_limit,
    check_nonnegative,
    check_positive,
)

__all__ = ["DERIVATIVE_NAMES", "Law", "Peaks", "Segment"]

#: Column names of the derivatives of the position, by order.
DERIVATIVE_NAMES = ("position", "velocity", "acceleration", "jerk", "snap")

MAX_ORDER = len(DERIVATIVE_NAMES) - 1

#: Instants evaluated per pass: the arrays of one pass stay in the cache.
_CHUNK = 16384

#: Default bound on the rows of :meth:`Law.sample` (10 million rows, 480 MB of data).
DEFAULT_MAX_SAMPLES = 10_000_000

_FACTORIAL = tuple(float(math.factorial(n)) for n in range(32))
#: ``_PERM_COLUMNS[k][p] = p! / (p - k)!``: the factor of ``u^p`` in the ``k``-th derivative.
_PERM_COLUMNS = tuple(tuple(float(math.perm(p, k)) for p in range(32)) for k in range(32))
#: ``_INTEGRATION_FACTORS[top][r] = r! / (top + r)!``: ``u^r`` integrated ``top`` times.
_INTEGRATION_FACTORS = tuple(
    tuple(_FACTORIAL[r] / _FACTORIAL[top + r] for r in range(32 - top)) for top in range(16)
)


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
        order = check_integer("order", order, minimum=1, maximum=MAX_ORDER)
        return (self.velocity, self.acceleration, self.jerk, self.snap)[order - 1]


@dataclass(frozen=True)
class Segment:
    """A piece of a derivative of a law, as built by the generators.

    The derivative of order ``top`` is ``poly(u) + hc cos(W u) + hs sin(W u)``
    on ``0 <= u < duration``, with ``poly`` in ascending powers of ``u``.

    ``start`` optionally maps orders below ``top`` to the exact values of those
    derivatives at ``u = 0``; the other derivatives carry over from the end of
    the previous segment. A generator that knows a value exactly (a plateau, a
    zero) gives it: a value carried by integration keeps a rounding residue
    that a long segment would amplify (a residual acceleration of 1e-14 m/s^2
    over a cruise of 1e5 s moves the axis by 50 m).
    """

    duration: float
    poly: Sequence[float]
    harmonic: tuple[float, float, float] | None = None
    start: Mapping[int, float] | None = None


def _size(nbytes: float) -> str:
    """A byte count for a message: ``'1.2 GB'``."""
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if nbytes < 1000 or unit == "PB":
            break
        nbytes /= 1000
    return f"{nbytes:.3g} {unit}"


def check_order(order: int) -> int:
    """A derivative order, checked: an integer in ``0..MAX_ORDER`` (position..snap)."""
    return check_integer("order", order, minimum=0, maximum=MAX_ORDER)


def _breaks(durations: Sequence[float]) -> list[float]:
    """Running sums of ``durations``, each rounded so that ``b[i+1] - b[i] <= durations[i]``."""
    breaks = [0.0]
    b = 0.0
    for h in durations:
        b = _round_down(b, b + h, h)
        breaks.append(b)
    return breaks


@functools.cache
def _taylor_step(top: int, n: int) -> Callable[[Sequence[float], float], list[float]]:
    """``[x^(k)(h) for k < top]`` for ``x(u) = sum_p q[p] u^p`` with ``n`` coefficients.

    Horner's scheme on each derivative, ``value = value * h + q[p] p!/(p-k)!`` from
    the highest power down, written out once per shape as straight-line Python:
    the same operations as the loop, without its interpretation cost at every segment.
    """
    orders = []
    for k in range(top):
        expression = f"q[{n - 1}] * {_PERM_COLUMNS[k][n - 1]!r}"
        for p in range(n - 2, k - 1, -1):
            expression = f"({expression}) * h + q[{p}] * {_PERM_COLUMNS[k][p]!r}"
        orders.append(expression)
    return eval(f"lambda q, h: [{', '.join(orders)}]")  # built from numbers only


def _integrate(
    top: int,
    durations: Sequence[float],
    polys: Sequence[Sequence[float]],
    harmonics: Sequence[tuple[float, float, float] | None],
    starts: Sequence[Mapping[int, float] | None],
) -> tuple[list[float], list[list[float]], list[tuple[float, float, float] | None], float]:
    """Integrate the order-``top`` derivative ``top`` times from rest, segment by segment.

    Returns the kept (positive) durations, each segment's position coefficients
    (ascending powers of the local time ``u``), its position harmonic term
    ``(W, hc, hs)`` or ``None``, and the end position.

    Notes
    -----
    With the state ``s_k`` (derivative of order ``k < top``) at the segment's
    start and ``d^top x/du^top = sum_r p_r u^r + Re((hc - i hs) e^{iWu})``, the
    position is ``sum_k s'_k u^k/k! + sum_r p_r r!/(top+r)! u^(top+r) +
    Re(Z e^{iWu})`` with ``Z = (hc - i hs)/(iW)^top`` and ``s'_k = s_k -
    Re(Z (iW)^k)``. The state at the segment's end is one exact Taylor step (as
    Ruckig integrates its jerk phases), so every segment's polynomial is local.
    """
    fact = _FACTORIAL
    ratios = _INTEGRATION_FACTORS[top]
    state = [0.0] * top
    kept: list[float] = []
    positions: list[list[float]] = []
    position_harmonics: list[tuple[float, float, float] | None] = []
    for h, poly, harm, start in zip(durations, polys, harmonics, starts, strict=True):
        if start:
            for k, value in start.items():
                state[k] = value
        if not h > 0.0:
            continue
        q = [s / f for s, f in zip(state, fact, strict=False)]
        q += [c * f for c, f in zip(poly, ratios, strict=False)]
        pharm = None
        if harm is not None:
            w, hc, hs = harm
            iw = 1j * w
            z = complex(hc, -hs) / iw**top
            for k in range(top):
                q[k] -= (z * iw**k).real / fact[k]
            pharm = (w, z.real, -z.imag)
        end = _taylor_step(top, len(q))(q, h)
        if pharm is not None:
            rot = cmath.exp(iw * h)
            end = [value + (z * iw**k * rot).real for k, value in enumerate(end)]
        state = end
        kept.append(h)
        positions.append(q)
        position_harmonics.append(pharm)
    return kept, positions, position_harmonics, (state[0] if top else 0.0)


#: A coefficient of an integration program: ``None`` (an exact zero) or ``(index, negate)``,
#: the value ``values[index]`` of the program's call, negated if ``negate``.
ValueRef = tuple[int, bool] | None
#: One piece of an integration program: the index of its duration in the call's
#: ``durations`` (``None`` for a piece of zero duration, dropped but for its start
#: values), its top derivative's coefficients (ascending powers of the local time), its
#: exact start values ``(order, value)`` and its harmonic term ``(W, hc, hs)`` or ``None``.
PieceRef = tuple[
    int | None,
    tuple[ValueRef, ...],
    tuple[tuple[int, ValueRef], ...],
    tuple[ValueRef, ValueRef, ValueRef] | None,
]


def _program_source(top: int, pieces: Sequence[PieceRef]) -> tuple[str, int, int, bool]:
    """Straight-line source of :func:`_integrate` for one structure of pieces.

    Returns the source of ``program(H, V) -> (_pack(breaks..., kept durations...,
    coefficients...), end)`` (the breakpoints of :func:`_breaks`, the coefficients in
    the layout of :attr:`Law.coeffs`, row by row, then the harmonic rows ``W, hc, hs``
    if any piece has a harmonic term, packed as doubles by ``_pack`` in one
    ``bytes``; the end position apart), the number of kept segments, the number of
    coefficient rows and whether there are harmonic rows. Every operation of
    :func:`_integrate` is written out in the same order on the same operands, except
    the exact ones (a product by 1.0, a quotient by 1.0, a sum with or a product of a
    known zero): the result is the same to the last bit but for the sign of a zero.
    """
    lines = ["def program(H, V):"]
    counter = [0]

    def emit(expression: str) -> str:
        counter[0] += 1
        name = f"x{counter[0]}"
        lines.append(f"    {name} = {expression}")
        return name

    loaded: dict[object, str] = {}  # each value loaded (and negated) once

    def value(ref: ValueRef) -> str | None:
        if ref is None:
            return None
        if ref not in loaded:
            index, negate = ref
            loaded[ref] = emit(f"-V[{index}]" if negate else f"V[{index}]")
        return loaded[ref]

    def scaled(name: str | None, factor: float) -> str | None:
        if name is None:
            return None
        return name if factor == 1.0 else f"{name} * {factor!r}"

    ratios = _INTEGRATION_FACTORS[top]
    state: list[str | None] = [None] * top
    durations: list[str] = []
    positions: list[list[str | None]] = []
    position_harmonics: list[tuple[str, str, str] | None] = []
    for duration, poly, start, harmonic in pieces:
        for order, ref in start:
            state[order] = value(ref)
        if duration is None:
            continue
        if ("H", duration) not in loaded:
            loaded["H", duration] = emit(f"H[{duration}]")
        h = loaded["H", duration]
        # a state is written out where it is used: one overwritten by a start value, or
        # the end of the last piece but its position, is never computed
        state = [s if s is None or s.isidentifier() else emit(s) for s in state]
        q: list[str | None] = [
            None if s is None else (s if _FACTORIAL[k] == 1.0 else emit(f"{s} / {_FACTORIAL[k]!r}"))
            for k, s in enumerate(state)
        ]
        for c, ratio in zip(poly, ratios, strict=False):
            term = scaled(value(c), ratio)
            q.append(None if term is None else emit(term))
        pharm = None
        if harmonic is not None:
            w, hc, hs = (value(ref) or "0.0" for ref in harmonic)
            iw = emit(f"1j * {w}")
            z = emit(f"complex({hc}, -{hs}) / {iw}**{top}")
            for k in range(top):
                correction = f"({z} * {iw}**{k}).real"
                if _FACTORIAL[k] != 1.0:
                    correction += f" / {_FACTORIAL[k]!r}"
                q[k] = emit(f"-{correction}" if q[k] is None else f"{q[k]} - {correction}")
            pharm = (w, emit(f"{z}.real"), emit(f"-{z}.imag"))
        n = len(q)
        end: list[str | None] = []
        for k in range(top):
            expression = scaled(q[n - 1], _PERM_COLUMNS[k][n - 1])
            for p in range(n - 2, k - 1, -1):
                if expression is not None:
                    expression = f"({expression}) * {h}"
                term = scaled(q[p], _PERM_COLUMNS[k][p])
                if term is not None:
                    expression = term if expression is None else f"{expression} + {term}"
            end.append(expression)
        if pharm is not None:
            rot = emit(f"cmath.exp({iw} * {h})")
            end = [f"({value or '0.0'}) + ({z} * {iw}**{k} * {rot}).real"
                   for k, value in enumerate(end)]
        state = end
        durations.append(h)
        positions.append(q)
        position_harmonics.append(pharm)
    degree = max(map(len, positions), default=0)
    coefficients: list[str] = [
        q[power] or "0.0" if power < len(q) else "0.0"
        for power in range(degree - 1, -1, -1)
        for q in positions
    ]
    # the breakpoints: running sums rounded down as in _breaks
    breaks = ["0.0"]
    for h in durations:
        lines.append(f"    b{len(breaks)} = {breaks[-1]} + {h}")
        lines.append(f"    if b{len(breaks)} - {breaks[-1]} > {h}:")
        lines.append(f"        b{len(breaks)} = _round_down({breaks[-1]}, b{len(breaks)}, {h})")
        breaks.append(f"b{len(breaks)}")
    harmonic_rows: list[str] = []
    has_harmonic = position_harmonics.count(None) < len(position_harmonics)
    if has_harmonic:
        harmonic_rows = [
            "0.0" if terms is None else terms[row]
            for row in range(3)
            for terms in position_harmonics
        ]
    lines.append(f"    end = {state[0] if top and state[0] is not None else '0.0'}")
    values = [*breaks, *durations, *coefficients, *harmonic_rows]
    lines.append(f"    return _pack({', '.join(values)}), end")
    return "\n".join(lines), len(positions), degree, has_harmonic


def _round_down(start: float, end: float, h: float) -> float:
    """``end`` rounded down until ``end - start <= h`` (one step of :func:`_breaks`)."""
    while end - start > h:
        end = math.nextafter(end, -math.inf)
    return end


@dataclass(frozen=True, eq=False)
class IntegrationProgram:
    """:meth:`Law.from_pieces` compiled for one structure of pieces.

    A generator whose pieces always have the same structure (which pieces are kept,
    which coefficients and start values are zero, which are given) builds the
    program once (:func:`integration_program`) and calls :meth:`build` with the
    numbers alone: the same integration as :meth:`Law.from_pieces`, written out as
    straight-line Python, the law's arrays in one allocation.

    Attributes
    ----------
    top : int
        Order of the derivative the pieces give (1..4).
    pieces : tuple
        The structure (see :func:`integration_program`).
    """

    top: int
    pieces: tuple[PieceRef, ...]
    _function: Callable[[Sequence[float], Sequence[float]], tuple[bytes, float]] = field(
        repr=False
    )
    _segments: int = field(repr=False)
    #: The law's arrays in the packed buffer: the slices of the breaks, the durations
    #: and the coefficients, the coefficients' shape and the harmonic rows' slice or None.
    _layout: tuple[slice, slice, slice, tuple[int, int], slice | None] = field(repr=False)

    def build(
        self,
        name: str,
        durations: Sequence[float],
        values: Sequence[float],
        *,
        distance: float,
        limits: Mapping[str, float],
    ) -> Law:
        """The law of these numbers: :meth:`Law.from_pieces` on the pieces they fill in.

        Parameters
        ----------
        name : str
            Law name.
        durations : sequence of float
            The durations the pieces refer to (s); every kept piece's duration > 0.
        values : sequence of float
            The values the coefficients and start values refer to.
        distance : float
            The distance the pieces move (checked on integration, as there).
        limits : mapping
            Limits recorded on the law.

        Returns
        -------
        Law
        """
        packed, end = self._function(durations, values)
        if not self._segments:
            return Law._trusted(
                name, np.zeros(1), np.zeros((1, 0)), 0.0, limits, None, np.zeros(0)
            )
        if not math.isclose(end, distance, rel_tol=1e-9, abs_tol=1e-300):
            raise AssertionError(f"{name}: integrated end {end!r} != distance {distance!r}")
        buffer = np.frombuffer(packed)  # read-only, and so every view of it
        breaks, kept, coeffs, shape, harmonic = self._layout
        law = object.__new__(Law)
        law.__dict__.update(
            name=name, breaks=buffer[breaks], coeffs=buffer[coeffs].reshape(shape),
            distance=float(distance), limits=MappingProxyType(dict(limits)),
            harmonic=None if harmonic is None else buffer[harmonic].reshape(3, shape[1]),
            durations=buffer[kept],
        )
        return law


def integration_program(top: int, pieces: Sequence[PieceRef]) -> IntegrationProgram:
    """Compile :meth:`Law.from_pieces` for one structure of polynomial pieces.

    Parameters
    ----------
    top : int
        Order of the derivative the pieces give (1..4 for the laws; any box cascade).
    pieces : sequence of (int or None, tuple, tuple, tuple or None)
        Per piece: the index of its duration in ``durations`` (``None`` for a piece
        of zero duration, whose start values still apply), the coefficients of its
        top derivative in ascending powers, its start values as
        ``(order, coefficient)`` pairs and its harmonic term ``(W, hc, hs)`` of the
        top derivative (``None`` for none). A coefficient is
        ``None`` (exactly zero) or ``(index, negate)``: ``values[index]`` of the
        call, negated if ``negate``.

    Returns
    -------
    IntegrationProgram
        ``program.build(name, durations, values, distance=..., limits=...)`` equals
        ``Law.from_pieces`` on the same pieces, to the last bit but for the sign of
        a zero coefficient.
    """
    top = check_integer("top", top, minimum=1, maximum=len(_INTEGRATION_FACTORS) - 1)
    pieces = tuple(
        (duration, tuple(poly), tuple(start), harmonic)
        for duration, poly, start, harmonic in pieces
    )
    source, m, rows, harmonic = _program_source(top, pieces)
    end_coeffs = 2 * m + 1 + rows * m
    size = end_coeffs + (3 * m if harmonic else 0) if m else 1
    namespace: dict[str, object] = {
        "_round_down": _round_down, "cmath": cmath, "_pack": struct.Struct(f"{size}d").pack
    }
    exec(source, namespace)  # built from numbers and indices only
    function = cast(Callable[[Sequence[float], Sequence[float]], tuple[bytes, float]],
                    namespace["program"])
    layout = (slice(0, m + 1), slice(m + 1, 2 * m + 1), slice(2 * m + 1, end_coeffs), (rows, m),
              slice(end_coeffs, end_coeffs + 3 * m) if harmonic else None)
    return IntegrationProgram(top, pieces, function, m, layout)


def _harmonic_terms(
    w: float | np.ndarray, hc: float | np.ndarray, hs: float | np.ndarray, u: np.ndarray,
    scratch: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """``hc cos(W u) + hs sin(W u)`` and ``hs cos(W u) - hc sin(W u)``.

    Notes
    -----
    With ``t = tan(W u / 2)`` and ``g = 2 / (1 + t^2)``, ``cos(W u) = g - 1`` and
    ``sin(W u) = t g``: one tangent in place of a cosine and a sine, at half their
    cost. The map from ``t`` is well conditioned everywhere, ``t -> inf`` (``W u`` an
    odd multiple of ``pi``) included, where it tends to ``(-1, 0)``; the error is
    within a few units in the last place of the amplitude ``|hc| + |hs|``, as with
    the direct cosine and sine (``tan`` reduces ``W u / 2`` exactly as they reduce
    ``W u``). ``t^2`` cannot overflow: ``|t| <= 1 / (ulp(pi/2) / 2)``, about 1e16,
    for any double. A coefficient given as the number zero drops its terms (the same
    values, up to the sign of a zero).
    """
    t = np.multiply(0.5 * w, u, out=scratch)  # exactly half of W u
    np.tan(t, out=t)
    g = t * t
    g += 1.0
    np.divide(2.0, g, out=g)
    sin_wu = t
    sin_wu *= g
    cos_wu = g
    cos_wu -= 1.0
    # d^r/du^r [hc cos(Wu) + hs sin(Wu)] = W^r (value, slope, -value, -slope)[r % 4]
    if isinstance(hc, float) and hc == 0.0:
        return hs * sin_wu, hs * cos_wu
    if isinstance(hs, float) and hs == 0.0:
        return hc * cos_wu, -hc * sin_wu
    value = hc * cos_wu
    value += hs * sin_wu
    slope = hs * cos_wu
    slope -= hc * sin_wu
    return value, slope


def _evaluate_chunk(
    out: np.ndarray,
    orders: Sequence[int],
    rows: list,
    terms: Sequence | np.ndarray | None,
    u: np.ndarray,
    passes: int,
    work: np.ndarray,
    scratch: np.ndarray,
    top: np.ndarray,
) -> None:
    """Derivatives ``orders`` of one local expression at local times ``u``, into ``out``.

    ``rows`` are the position coefficients in ascending powers and ``terms`` the
    harmonic ``(W, hc, hs)``, each a number (one segment) or an array like ``u`` (each
    instant's own segment). One pass of synthetic division by ``(x - u)`` per order
    turns the coefficients into the Taylor coefficients ``x^(r)(u) / r!`` (row ``r``);
    ``work`` (rows x instants) receives them; ``scratch`` and ``top`` are buffers like
    ``u``.
    """
    k = len(rows)
    # row r is final after pass r: orders 0 and 1 (r! = 1) are written there directly
    direct = {order: row for row, order in enumerate(orders) if order < min(2, k - 1)}
    written = set()
    if passes and k >= 2:
        # the top coefficient never changes: its product with u serves every pass
        top_u = np.multiply(rows[k - 1], u, out=top)
    for r in range(passes):
        for p in range(k - 2, r - 1, -1):
            upper = rows[p + 1]
            if type(upper) is float and upper == 0.0:
                continue  # a zero coefficient of one segment adds nothing: its row stays
            target = out[direct[p]] if p == r and p in direct else work[p]
            if p < k - 2 and type(rows[p]) is float and rows[p] == 0.0:
                # 0 + x u is x u (up to the sign of a zero): the product in place
                rows[p] = np.multiply(upper, u, out=target)
            else:
                product = top_u if p == k - 2 else np.multiply(upper, u, out=scratch)
                rows[p] = np.add(rows[p], product, out=target)
            if p == r and p in direct:
                written.add(p)
    for row, order in enumerate(orders):
        if order >= k:
            out[row] = 0.0
        elif direct.get(order) != row or order not in written:
            np.multiply(rows[order], _FACTORIAL[order], out=out[row])
    if terms is None:
        return
    w, hc, hs = terms
    value, slope = _harmonic_terms(w, hc, hs, u, scratch)
    power, reached = 1.0, 0
    for row, order in sorted(enumerate(orders), key=lambda item: item[1]):
        while reached < order:
            power = power * w
            reached += 1
        term = value if order % 2 == 0 else slope
        if order:
            term = term * power
        if order % 4 >= 2:
            out[row] -= term
        else:
            out[row] += term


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
    durations : ndarray, shape (m,), optional
        Exact segment durations (s); by default ``diff(breaks)``. The
        generators give them, and ``breaks[i + 1] - breaks[i] <= durations[i]``.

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
    durations: np.ndarray | None = None

    def __post_init__(self) -> None:
        check_instance("name", self.name, str, "a str")
        breaks = np.array(check_finite("breaks", self.breaks), dtype=float)
        coeffs = np.array(check_finite("coeffs", self.coeffs), dtype=float)
        distance = check_finite("distance", self.distance, scalar=True)
        if breaks.ndim != 1 or breaks.size < 1 or breaks[0] != 0.0:
            raise ParameterError("breaks must be a 1-d array starting at 0")
        if np.any(np.diff(breaks) < 0) or not np.all(np.isfinite(breaks)):
            raise ParameterError("breaks must be finite and non-decreasing")
        m = breaks.size - 1
        if coeffs.ndim != 2 or coeffs.shape[1] != m:
            raise ParameterError(f"coeffs must have shape (k, {m}), got {coeffs.shape}")
        harmonic = self.harmonic
        if harmonic is not None:
            harmonic = np.array(check_finite("harmonic", harmonic), dtype=float)
            if harmonic.shape != (3, m):
                raise ParameterError(f"harmonic must have shape (3, {m}), got {harmonic.shape}")
        if self.durations is None:
            durations = np.diff(breaks)
        else:
            durations = np.array(check_finite("durations", self.durations), dtype=float)
            if durations.shape != (m,) or not np.all(np.isfinite(durations) & (durations >= 0)):
                raise ParameterError(
                    f"durations must be {m} finite numbers >= 0, got {self.durations!r}"
                )
        self._set(breaks, coeffs, distance, self.limits, harmonic, durations)

    def _set(
        self,
        breaks: np.ndarray,
        coeffs: np.ndarray,
        distance: float,
        limits: Mapping[str, float],
        harmonic: np.ndarray | None,
        durations: np.ndarray,
    ) -> None:
        for array in (breaks, coeffs, harmonic, durations):
            if array is not None and array.flags.writeable:
                array.setflags(write=False)
        # the frozen fields, written once (a dataclass field lives in the instance dict)
        self.__dict__.update(
            breaks=breaks, coeffs=coeffs, distance=float(distance),
            limits=MappingProxyType(dict(limits)), harmonic=harmonic, durations=durations,
        )

    @classmethod
    def _trusted(
        cls,
        name: str,
        breaks: np.ndarray,
        coeffs: np.ndarray,
        distance: float,
        limits: Mapping[str, float],
        harmonic: np.ndarray | None,
        durations: np.ndarray,
    ) -> Law:
        """Construct from arrays already known to be valid (the generators' path)."""
        law = object.__new__(cls)
        law.__dict__["name"] = name
        law._set(breaks, coeffs, distance, limits, harmonic, durations)
        return law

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
            The derivative of order ``top`` (1..4), segment by segment. Segments
            of zero duration are dropped (their ``start`` values still apply).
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
        top = check_integer("top", top, minimum=1, maximum=MAX_ORDER)
        distance = check_finite("distance", distance, scalar=True)
        if isinstance(segments, (str, bytes)) or not isinstance(segments, Sequence):
            raise ParameterTypeError(
                f"segments must be a sequence of Segment, got {segments!r} "
                f"({type(segments).__name__})"
            )
        for s in segments:
            check_instance("segments", s, Segment, "a sequence of Segment")
            check_nonnegative("segment duration", s.duration, scalar=True)
        return cls.from_pieces(
            name,
            top,
            [float(s.duration) for s in segments],
            [[float(c) for c in s.poly] for s in segments],
            [s.harmonic for s in segments],
            [s.start for s in segments],
            distance=distance,
            limits=limits,
        )

    @classmethod
    def from_pieces(
        cls,
        name: str,
        top: int,
        durations: Sequence[float],
        polys: Sequence[Sequence[float]],
        harmonics: Sequence[tuple[float, float, float] | None],
        starts: Sequence[Mapping[int, float] | None],
        *,
        distance: float,
        limits: Mapping[str, float],
    ) -> Law:
        """:meth:`from_segments` on parallel lists, for generators that build many pieces.

        Parameters
        ----------
        name : str
            Law name.
        top : int
            Order of the derivative the pieces give (2..4).
        durations : sequence of float
            Segment durations (s).
        polys : sequence of sequence of float
            Each segment's top derivative, ascending powers of the local time.
        harmonics : sequence of (float, float, float) or None
            Each segment's harmonic term ``(W, hc, hs)`` of the top derivative.
        starts : sequence of mapping or None
            Exact start values by order, given to the integrator instead of carried.
        distance : float
            The distance the pieces move (checked on integration).
        limits : mapping
            Limits recorded on the law.

        Returns
        -------
        Law
        """
        kept, positions, position_harmonics, end = _integrate(
            top, durations, polys, harmonics, starts
        )
        if not kept:
            return cls._trusted(
                name, np.zeros(1), np.zeros((1, 0)), 0.0, limits, None, np.zeros(0)
            )
        if not math.isclose(end, distance, rel_tol=1e-9, abs_tol=1e-300):
            raise AssertionError(f"{name}: integrated end {end!r} != distance {distance!r}")
        degree = max(map(len, positions))
        if min(map(len, positions)) < degree:
            positions = [q + [0.0] * (degree - len(q)) for q in positions]
        coeffs = np.array(positions)[:, ::-1].T.copy()  # highest power first
        harmonic = None
        if position_harmonics.count(None) < len(position_harmonics):
            harmonic = np.array(
                [h if h is not None else (0.0, 0.0, 0.0) for h in position_harmonics]
            ).T.copy()
        breaks = np.array(_breaks(kept))
        return cls._trusted(name, breaks, coeffs, distance, limits, harmonic, np.array(kept))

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
        order = check_order(order)
        return self.distance if order == 0 else 0.0

    def derivative_coeffs(self, order: int) -> np.ndarray:
        """Polynomial coefficients of the derivative ``order`` on every segment.

        Returns an array of shape ``(k - order, m)`` in the layout of ``coeffs``
        (local power basis, highest power first): power ``p`` of the position
        contributes ``p! / (p - order)!`` times its coefficient. The harmonic term,
        if any, is not included.
        """
        order = check_order(order)
        k = self.coeffs.shape[0]
        factors = np.array([math.perm(k - 1 - j, order) for j in range(k - order)], dtype=float)
        return self.coeffs[: max(k - order, 0)] * factors[:, None]

    @cached_property
    def _tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """Evaluation tables with a rest column before 0 and a final-state column.

        Column ``searchsorted(breaks, t, "right")`` holds the expression valid at
        ``t``: column 0 is the rest before 0 (all zero), column ``i + 1`` segment
        ``i``, column ``m + 1`` the constant final position from ``T_f`` on.
        Returns the local-time origins, the position coefficients in ascending
        powers (row ``p`` multiplies ``u^p``) and the harmonic terms (or ``None``).
        """
        m = self.n_segments
        origins = np.concatenate([[0.0], self.breaks])
        coeffs = np.zeros((self.coeffs.shape[0], m + 2))
        coeffs[:, 1 : m + 1] = self.coeffs[::-1]
        coeffs[0, m + 1] = self.distance
        harmonic = None
        if self.harmonic is not None:
            harmonic = np.zeros((3, m + 2))
            harmonic[:, 1 : m + 1] = self.harmonic
        return origins, coeffs, harmonic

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

        Parameters
        ----------
        t : array_like
            Instants (s), any shape; finite.
        orders : sequence of int
            Derivative orders (0..4), as in :meth:`evaluate`.

        Returns
        -------
        ndarray
            Shape ``(len(orders),) + shape(t)``.

        Notes
        -----
        The instants are taken in cache-sized chunks. Sorted instants (a sampling
        grid) are split into runs, one per segment, evaluated with that segment's
        coefficients; other instants gather their own segment's coefficients. Either
        way, one pass of synthetic division by ``(x - u)`` per order turns the
        coefficients into the Taylor coefficients ``x^(r)(u) / r!`` at the local
        time ``u``: the same operations, hence the same result, on both paths.
        """
        if isinstance(orders, (str, bytes)) or not isinstance(orders, Iterable):
            raise ParameterTypeError(
                f"orders must be a sequence of integers in 0..{MAX_ORDER}, got {orders!r}"
            )
        orders = [check_order(o) for o in orders]
        if isinstance(t, np.ndarray) and t.dtype.kind == "f":
            t = t.astype(float, copy=False)
            if not np.isfinite(t).all():
                check_finite("t", t)
        else:
            t = np.asarray(check_finite("t", t), dtype=float)
        shape = t.shape
        flat = t.reshape(-1)
        n = flat.size
        out = np.empty((len(orders), n))
        if not orders or not n:
            return out.reshape((len(orders), *shape))
        origins, table, harmonic = self._tables
        k, columns = table.shape
        passes = min(max(orders), k - 1) + 1
        size = min(n, _CHUNK)
        work = np.empty((k, size))
        scratch = np.empty(size)
        top = np.empty(size)
        # chunks small enough for the cache: the work is a few dozen passes over them
        if n >= 256 * columns and bool((flat[1:] >= flat[:-1]).all()):
            # sorted instants: each column's run of instants with its coefficients as numbers
            edges = [0, *np.searchsorted(flat, self.breaks, side="left").tolist(), n]
            local = np.empty(size)
            for column in range(columns):
                rows = table[:, column].tolist()
                terms = None if harmonic is None else harmonic[:, column].tolist()
                for begin in range(edges[column], edges[column + 1], size):
                    end = min(begin + size, edges[column + 1])
                    u = np.subtract(flat[begin:end], origins[column], out=local[: end - begin])
                    _evaluate_chunk(out[:, begin:end], orders, list(rows), terms, u, passes,
                                    work[:, : end - begin], scratch[: end - begin],
                                    top[: end - begin])
            return out.reshape((len(orders), *shape))
        for begin in range(0, n, size):
            end = min(begin + size, n)
            chunk = flat[begin:end]
            idx = np.searchsorted(self.breaks, chunk, side="right")
            u = origins.take(idx, mode="clip")
            np.subtract(chunk, u, out=u)
            rows = work[:, : end - begin]
            np.take(table, idx, axis=1, out=rows, mode="clip")
            terms = None if harmonic is None else harmonic.take(idx, axis=1, mode="clip")
            _evaluate_chunk(out[:, begin:end], orders, list(rows), terms, u, passes, rows,
                            scratch[: end - begin], top[: end - begin])
        return out.reshape((len(orders), *shape))

    def sample(
        self,
        dt: float | None = None,
        *,
        timepts: object = None,
        max_samples: int = DEFAULT_MAX_SAMPLES,
    ) -> pd.DataFrame:
        """Sample the law on a uniform grid of step ``dt`` or at given ``timepts``.

        Parameters
        ----------
        dt : float, optional
            Sampling step (s), > 0. The grid runs from 0 to ``T_f`` inclusive.
        timepts : array_like, optional
            Instants (s) to sample at instead of a uniform grid.
        max_samples : int
            Largest number of rows a uniform grid may have (default
            :data:`DEFAULT_MAX_SAMPLES`, ten million): a finer ``dt`` is refused
            with the size it would take, before anything is allocated. Raise it
            to allow a larger table.

        Returns
        -------
        pandas.DataFrame
            Columns ``time`` (s), ``position`` (m), ``velocity`` (m/s),
            ``acceleration`` (m/s^2), ``jerk`` (m/s^3), ``snap`` (m/s^4).
        """
        if (dt is None) == (timepts is None):
            given = "None" if timepts is None else "given"
            raise ParameterError(
                f"give exactly one of dt or timepts, got dt={dt!r} and timepts={given}"
            )
        max_samples = check_integer("max_samples", max_samples, minimum=1)
        if timepts is None:
            step = check_positive("dt", dt, scalar=True)
            rows = self.duration / step + 2.0
            if rows > max_samples:
                raise ParameterError(
                    f"dt={step!r} samples the {self.duration:.6g} s move at {rows:.4g} instants "
                    f"({_size(rows * (len(DERIVATIVE_NAMES) + 1) * 8)}), more than "
                    f"max_samples={max_samples}; use a larger dt or raise max_samples"
                )
            n = math.floor(self.duration / step + 1e-9)
            timepts = np.arange(n + 1) * step
            if timepts[-1] < self.duration:
                timepts = np.append(timepts, self.duration)
        timepts = np.asarray(check_finite("timepts", timepts), dtype=float).ravel()
        values = self.evaluate_orders(timepts)
        return pd.DataFrame({"time": timepts, **dict(zip(DERIVATIVE_NAMES, values, strict=True))})

    # ------------------------------------------------------------------ transforms
    def scaled(self, *, duration: float) -> Law:
        """The same shape and distance, time-scaled to last ``duration``.

        Notes
        -----
        ``x_new(t) = x(t T_f / duration)``: peaks of order ``k`` scale by
        ``(T_f / duration)^k``. The result records ``limits = {"duration": ...}``.
        ``duration`` must lie within the supported magnitudes (1e-15 to 1e15 s).
        """
        duration = check_limit("duration", duration, scalar=True)
        if self.n_segments == 0:
            raise ParameterError(
                f"a law of zero distance (distance={self.distance!r}) cannot be scaled to "
                f"duration={duration!r}"
            )
        k = duration / self.duration
        powers = np.arange(self.coeffs.shape[0] - 1, -1, -1)[:, None]
        with np.errstate(over="ignore", under="ignore"):  # an overflow is refused below
            coeffs = self.coeffs / k**powers
            harmonic = None
            if self.harmonic is not None:
                harmonic = self.harmonic.copy()
                harmonic[0] /= k
            durations = cast(np.ndarray, self.durations) * k  # set by __post_init__
        if not (np.isfinite(coeffs).all() and np.isfinite(durations).all() and (
                harmonic is None or np.isfinite(harmonic).all())):
            raise ParameterError(
                f"duration={duration!r} scales this {self.duration:.6g} s law by "
                f"{self.duration / duration:.3g}: its coefficients would overflow"
            )
        breaks = np.array(_breaks(durations.tolist()))
        return Law._trusted(
            self.name, breaks, coeffs, self.distance, {"duration": duration}, harmonic, durations
        )

    # ------------------------------------------------------------------ peaks
    def _segment_extremum(self, i: int, order: int, rows: np.ndarray) -> float:
        """Max of ``|derivative order|`` over segment ``i`` (closed interval), ``rows``
        the derivative's coefficients (:meth:`derivative_coeffs`)."""
        h = float(cast(np.ndarray, self.durations)[i])
        poly = rows[:, i]
        harmonic = self.harmonic is not None and self.harmonic[0, i] != 0.0 and (
            self.harmonic[1, i] != 0.0 or self.harmonic[2, i] != 0.0
        )
        if not harmonic:
            if poly.size == 0:
                return 0.0
            # |p| and |-p| peak alike: fix the sign (and turn -0.0 into 0.0) so that a
            # mirrored law's roots, and so its peaks, are the same to the last bit
            if poly.size <= 3:
                # degree <= 2: the steps below (np.roots of the derivative, np.polyval at
                # the ends and the root inside) in float arithmetic, operation for
                # operation, so the peak is the same to the last bit; NaN propagates
                c = poly.tolist()
                if next((x for x in c if x != 0.0), 0.0) < 0:
                    c = [-x for x in c]
                c = [x + 0.0 for x in c]
                points = [0.0, h]
                if len(c) == 3 and c[0] * 2.0 != 0.0:  # the root of p' = 2 c_0 u + c_1
                    root = -c[1] / (c[0] * 2.0)
                    if 0 < root < h:
                        points.append(root)
                best = 0.0
                for x in points:
                    y = 0.0
                    for coef in c:
                        y = y * x + coef
                    if y != y:
                        return math.nan
                    best = max(best, abs(y))
                return best
            nonzero = np.flatnonzero(poly)
            if nonzero.size and poly[nonzero[0]] < 0:
                poly = -poly
            poly = poly + 0.0
            candidates = [0.0, h]
            if poly.size > 2:
                deriv = np.polyder(poly)
                roots = np.roots(deriv)
                candidates += [
                    r.real for r in roots if abs(r.imag) <= 1e-9 * max(h, 1) and 0 < r.real < h
                ]
            return float(np.max(np.abs(np.polyval(poly, np.array(candidates)))))
        # Harmonic: dense scan, then a bounded refinement around each local maximum.
        from scipy.optimize import minimize_scalar

        w, hc, hs = cast(np.ndarray, self.harmonic)[:, i]  # a harmonic segment, tested above
        shift = order * math.pi / 2

        def f(x: np.ndarray) -> np.ndarray:
            x = np.asarray(x, dtype=float)
            value = np.zeros(x.shape)
            for c in poly:
                value = value * x + c
            phase = w * x + shift
            return np.abs(value + w**order * (hc * np.cos(phase) + hs * np.sin(phase)))

        n = max(65, int(8 * w * h / (2 * math.pi)) * 8 + 1)
        u = np.linspace(0.0, h, n)
        vals = f(u)
        best = float(vals.max())
        for j in np.flatnonzero((vals[1:-1] >= vals[:-2]) & (vals[1:-1] >= vals[2:])) + 1:
            res = minimize_scalar(
                lambda x: -float(f(x)), bounds=(u[j - 1], u[j + 1]), method="bounded",
                options={"xatol": 1e-12 * h},
            )
            best = max(best, -float(res.fun))
        return best

    def jumps(self, order: int) -> tuple[np.ndarray, np.ndarray]:
        """Steps of the derivative ``order`` at the breakpoints, ends included.

        Parameters
        ----------
        order : int
            Derivative order, 0..4.

        Returns
        -------
        (ndarray, ndarray)
            The breakpoints ``t_k`` (s) and the signed steps
            ``f(t_k+) - f(t_k-)`` there (SI units of that derivative; zero
            where it is continuous), the rest states before and after the move
            included. Both empty for a law of zero distance.

        Notes
        -----
        The left limit is each segment's own expression at the end of its exact
        duration, so a step is not blurred by evaluating just before a breakpoint.
        """
        order = check_order(order)
        if self.n_segments == 0:
            return np.zeros(0), np.zeros(0)
        # left limits: each segment's own expression at the end of its exact duration
        h = cast(np.ndarray, self.durations)
        rows = self.derivative_coeffs(order)
        left = np.zeros(self.n_segments)
        for row in rows:
            left = left * h + row
        right = rows[-1] if rows.size else np.zeros(self.n_segments)
        if self.harmonic is not None:
            w, hc, hs = self.harmonic
            ph = order * math.pi / 2
            left = left + w**order * (hc * np.cos(w * h + ph) + hs * np.sin(w * h + ph))
            right = right + w**order * (hc * math.cos(ph) + hs * math.sin(ph))
        before = np.concatenate([[0.0], left])
        after = np.concatenate([right, [self.final_state(order)]])
        return self.breaks.copy(), after - before

    def _jump(self, order: int) -> float:
        """Largest jump of the derivative ``order`` at the breakpoints (ends included)."""
        _, steps = self.jumps(order)
        return float(np.max(np.abs(steps), initial=0.0))
    @cached_property
    def peaks(self) -> Peaks:
        """Peak ``|v|, |a|, |j|, |s|`` over the move (``inf`` for a Dirac impulse)."""
        values = []
        for order in range(1, MAX_ORDER + 1):
            if self.n_segments == 0:
                values.append(0.0)
                continue
            with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused
                rows = self.derivative_coeffs(order)
                peak = max(self._segment_extremum(i, order, rows)
                           for i in range(self.n_segments))
            if not math.isfinite(peak):  # an overflow, not an impulse: say so
                raise ParameterError(
                    f"the {DERIVATIVE_NAMES[order]} of {self!r} overflows the floating-point "
                    f"range; build the law from inputs within the supported magnitudes"
                )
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

    def __reduce__(self) -> tuple[type[Law], tuple[object, ...]]:
        """Pickled and copied as its fields, rebuilt by the checking constructor (the
        limits as a plain dict: a read-only mapping view does not pickle)."""
        return (Law, (self.name, self.breaks, self.coeffs, self.distance, dict(self.limits),
                      self.harmonic, self.durations))

    def __repr__(self) -> str:
        limits = ", ".join(f"{k}={v:g}" for k, v in self.limits.items())
        return (
            f"Law({self.name!r}, distance={self.distance:g}, duration={self.duration:.9g}, "
            f"{limits})"
        )


def check_law(law: object) -> Law:
    """``law`` if it is a :class:`Law`, else a :class:`ParameterError` naming it."""
    if not isinstance(law, Law):
        raise ParameterError(f"law must be a motion_laws.Law, got {type(law).__name__}")
    return law
