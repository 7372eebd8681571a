"""The seven motion laws of the paper, their registry and Table 1.

Every generator is a plain function of the signed distance (m) with keyword-only
limits in SI units (``v_max`` m/s, ``a_max`` m/s^2, ``j_max`` m/s^3, ``s_max``
m/s^4) and returns a :class:`~motion_laws.law.Law`. All laws are rest to rest.
``v_max=None`` means no velocity limit. A negative distance moves backwards; a
zero distance gives a law of zero duration.

* The bang-bang families (acceleration, jerk, snap) are time-optimal for every
  distance: they are a step of height ``D`` through a cascade of moving averages
  whose widths come from :mod:`motion_laws.planning`.
* The smooth laws (sine and sine^2 acceleration, minimum jerk, minimum snap) have
  a fixed normalised shape ``x = D p(t / T)``; ``T`` is the shortest duration that
  respects ``a_max``. If the peak velocity would exceed ``v_max``, the shape is
  split at its mid-point around a cruise phase at ``v_max`` (the paper notes that
  every law can be split so); the two halves then keep the shape of a shorter
  move whose peaks are exactly ``v_max`` and ``a_max``.

To build a law for a prescribed duration keeping its shape, use
:meth:`Law.scaled <motion_laws.law.Law.scaled>` (the vibration graphs do).
"""

from __future__ import annotations

import functools
import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import pandas as pd

from ._cascade import CascadePlan, ScalarOps, cascade_structure, plain_scalars
from ._snap_optimal import phase_states, scalar_phases
from ._validation import (
    ParameterError,
    check_choice,
    check_distance,
    check_instance,
    check_limit,
    check_optional_limit,
    check_real,
)
from .law import (
    IntegrationProgram,
    Law,
    PieceRef,
    ValueRef,
    check_law,
    integration_program,
)
from .planning import (
    SnapPlan,
    bang_bang_widths,
    jerk_widths,
    plan_bang_bang_acceleration,
    plan_jerk_limited,
    plan_snap_limited,
)

__all__ = [
    "LAWS",
    "REFERENCE_LAW",
    "LawSpec",
    "bang_bang_acceleration",
    "get_law",
    "increase_over_reference",
    "jerk_limited",
    "law_from_plan",
    "law_from_snap_plan",
    "minimum_jerk",
    "minimum_snap",
    "move_time_increase",
    "sine_acceleration",
    "sine_squared_acceleration",
    "snap_limited",
]


# --------------------------------------------------------------------------- bang-bang
#: Relative size below which a plateau ``w_k - (w_(k+1) + ... + w_n)`` is a rounded tie.
_TIE = 8 * sys.float_info.epsilon


def law_from_plan(name: str, plan: CascadePlan, limits: Mapping[str, float]) -> Law:
    """The law of one planned move: a step of height ``D`` through the box cascade.

    Parameters
    ----------
    name : str
        Law name.
    plan : CascadePlan
        A plan of a single move (scalar distance), its widths ordered so that
        every level reaches its plateau, ``w_k >= w_{k+1} + ... + w_n`` (the
        planners guarantee it).
    limits : mapping
        Limits recorded on the law.

    Returns
    -------
    Law

    Notes
    -----
    With widths ``w_1..w_n`` the derivative of order ``n`` is
    ``D / (w_1...w_n) * sum_S (-1)^|S| box_{w_n}(t - sum(S))`` over the subsets
    ``S`` of ``{w_1..w_{n-1}}`` (see docs/theory.md, §4): piecewise constant, with
    breakpoints at all subset sums of the widths. Because of the ordering, the
    breakpoints come in the order of the subsets read as binary numbers, ``w_1``
    the most significant bit, and the ramps of each level ``k`` never overlap.
    After subset ``M`` comes a segment of length ``w_i - (w_{i+1} + ... + w_n)``
    (``i`` the lowest width absent from ``M``, a difference of widths: nothing
    cancels however many decades separate them), on which the order-``n``
    derivative is ``0`` if ``w_n`` is in ``M``, else ``(-1)^|M|`` times
    ``D / (w_1...w_n)``; and every level ``k >= i`` is then on its plateau,
    exactly ``(-1)^|M ∩ {w_1..w_{k-1}}| D / (w_1...w_k)`` for ``k = i`` and
    ``0`` above. Those plateau values are given exactly to the integrator
    rather than carried, so a long cruise inherits no rounding residue.
    """
    check_instance("plan", plan, CascadePlan, "a CascadePlan")
    if plan.distance.ndim != 0:
        raise ParameterError(
            f"law_from_plan takes the plan of a single move, got distance of shape "
            f"{plan.distance.shape}"
        )
    return _cascade_law(name, float(plan.distance), plan.widths.tolist(), limits)


def _cascade_law(
    name: str, distance: float, widths: list[float], limits: Mapping[str, float]
) -> Law:
    """:func:`law_from_plan` on the plan's numbers (its Notes)."""
    n = len(widths)
    if distance == 0.0:
        return Law.from_segments(name, [], top=n, distance=0.0, limits=limits)
    numbers = _cascade_numbers(n)(distance, widths)
    if numbers is None:
        raise ParameterError(
            f"plan widths must be ordered so that w_k >= w_(k+1) + ... + w_n, got {widths!r}"
        )
    kept, lengths, heights = numbers
    return _cascade_program(n, kept).build(name, lengths, heights, distance=distance,
                                           limits=limits)


@functools.cache
def _cascade_numbers(
    n: int,
) -> Callable[[float, list[float]], tuple[int, list[float], list[float]] | None]:
    """``numbers(D, widths) -> (kept, lengths, heights)`` of an ``n``-box cascade, or
    ``None`` if the widths are not ordered, written out as straight-line Python.

    ``lengths[i]`` is the segment that follows a subset whose lowest absent width is
    ``w_i``: ``w_i - (w_(i+1) + ... + w_n)``, correctly rounded (``math.fsum``, or the
    difference itself for two widths), or 0 for a tie up to the rounding of the
    planners' closed forms (below ``_TIE w_i``: no plateau); ``lengths[n - 1] = w_n``.
    Bit ``i`` of ``kept`` is set where ``lengths[i] > 0`` is kept. ``heights[k - 1] =
    D / (w_1 ... w_k)``, the product accumulated from ``w_1``. Widths are unordered
    where a length is below ``-1e-9 w_i``.
    """
    w = [f"w{i}" for i in range(n)]
    last = w[-1]  # the narrowest box, whose width is the last length
    lines = ["def numbers(D, widths):", f"    {', '.join(w)}, = widths"]
    for i in range(n - 1):
        rest = w[i + 1 :]
        if len(rest) == 1:
            lines.append(f"    l{i} = {w[i]} - {rest[0]}")
        else:
            lines.append(f"    l{i} = _fsum([{w[i]}, -{', -'.join(rest)}])")
    if n > 1:
        unordered = " or ".join(f"l{i} < {-1e-9!r} * {w[i]}" for i in range(n - 1))
        lines += [f"    if {unordered}:", "        return None"]
    lines.append(f"    kept = {1 << (n - 1)} if {last} > 0.0 else 0")
    for i in range(n - 1):
        lines += [f"    if l{i} > {_TIE!r} * {w[i]}:", f"        kept |= {1 << i}",
                  "    else:", f"        l{i} = 0.0"]
    products = [w[0]]
    for i in range(1, n):
        lines.append(f"    p{i} = {products[-1]} * {w[i]}")
        products.append(f"p{i}")
    lengths = [*(f"l{i}" for i in range(n - 1)), last]
    heights = [f"D / {p}" for p in products]
    lines.append(f"    return kept, [{', '.join(lengths)}], [{', '.join(heights)}]")
    namespace: dict[str, object] = {"_fsum": math.fsum}
    exec("\n".join(lines), namespace)  # built from numbers and indices only
    return namespace["numbers"]  # type: ignore[return-value]


@functools.lru_cache(maxsize=256)  # one program per structure met, the recent ones kept
def _cascade_program(n: int, kept: int) -> IntegrationProgram:
    """The integration of an ``n``-box cascade whose plateau ``i`` is kept where bit ``i``
    of ``kept`` is set.

    The pieces of :func:`law_from_plan` (its Notes) with durations ``lengths`` and
    values ``heights``: the order-``n`` derivative is ``0`` or ``+-heights[n - 1]``
    and the plateaus start at ``+-heights[k - 1]``, the levels above at ``0``.
    """
    pieces = []
    for i, sign, order, order_sign in cascade_structure(n):
        poly = (None if sign == 0 else (n - 1, sign < 0),)
        start: tuple[tuple[int, ValueRef], ...] = ()
        if order:
            start = ((order, (order - 1, order_sign < 0)),
                     *((k, None) for k in range(order + 1, n)))
        pieces.append((i if kept >> i & 1 else None, poly, start, None))
    return integration_program(n, pieces)


def law_from_snap_plan(name: str, plan: SnapPlan, limits: Mapping[str, float]) -> Law:
    """The law of one planned move (scalar distance), snap given phase by phase."""
    check_instance("plan", plan, SnapPlan, "a SnapPlan")
    if plan.distance.ndim != 0:
        raise ParameterError(
            f"law_from_snap_plan takes the plan of a single move, got distance of shape "
            f"{plan.distance.shape}"
        )
    return _snap_law(name, float(plan.distance), plan.durations.tolist(), plan.snap.tolist(),
                     limits)


def _snap_law(
    name: str, distance: float, durations: list[float], snaps: list[float],
    limits: Mapping[str, float],
) -> Law:
    """:func:`law_from_snap_plan` on the plan's numbers: the phases of positive duration,
    each zero-snap phase starting from the exact jerk and acceleration of
    :meth:`SnapPlan.states <motion_laws.planning.SnapPlan.states>`."""
    if distance == 0.0:
        return Law.from_segments(name, [], top=4, distance=0.0, limits=limits)
    states = list(phase_states(durations, snaps, 0.0, ScalarOps, full=False))[:-1]
    # the values: the snaps, then the jerks and the accelerations at the phases' starts
    values = [*snaps, *[state[0] for state in states], *[state[1] for state in states]]
    kept = tuple(map((0.0).__lt__, durations))  # h > 0
    flat = tuple(map((0.0).__eq__, snaps))  # u == 0
    program = _snap_program(kept, flat)
    return program.build(name, durations, values, distance=distance, limits=limits)


@functools.lru_cache(maxsize=256)  # one program per structure met, the recent ones kept
def _snap_program(kept: tuple[bool, ...], flat: tuple[bool, ...]) -> IntegrationProgram:
    """The integration of snap phases: phase ``k`` kept where ``kept[k]``, of zero snap
    from its exact jerk and acceleration where ``flat[k]``, else of its snap; the values
    are the ``K`` snaps, then the ``K`` jerks and the ``K`` accelerations at the starts."""
    phases = len(kept)
    pieces: list[PieceRef] = []
    for k in range(phases):
        if not kept[k]:
            continue
        if flat[k]:
            start = ((3, (phases + k, False)), (2, (2 * phases + k, False)))
            pieces.append((k, (None,), start, None))
        else:
            pieces.append((k, ((k, False),), (), None))
    return integration_program(4, pieces)


def _single_move(**values: object) -> None:
    """Refuse an array where a generator takes one number (the planners take arrays)."""
    for name, value in values.items():
        if value is not None and type(value) not in (float, int):
            check_real(name, value, scalar=True)


def _limits(**limits: float | None) -> dict[str, float]:
    return {k: (math.inf if v is None else float(v)) for k, v in limits.items()}


def bang_bang_acceleration(distance: float, *, a_max: float, v_max: float | None = None) -> Law:
    """Time-optimal bang-bang acceleration law (trapezoidal velocity), the reference.

    Parameters
    ----------
    distance : float
        Signed distance (m).
    a_max : float
        Acceleration limit (m/s^2), > 0.
    v_max : float, optional
        Velocity limit (m/s), > 0; ``None`` for none.

    Returns
    -------
    Law

    Notes
    -----
    ``+A_m`` for ``v/A_m``, cruise at ``v = min(V_m, sqrt(A_m |D|))``, then
    ``-A_m`` (paper eqs. 7-9). ``T_f = |D|/v + v/A_m``.
    """
    return _bang_bang_acceleration(distance, a_max, v_max)


def _bang_bang_acceleration(distance: float, a_max: float, v_max: float | None) -> Law:
    """:func:`bang_bang_acceleration` with positional arguments (what ``LawSpec.build`` calls)."""
    scalars = plain_scalars(distance, (a_max,), v_max)
    if scalars is not None:  # one valid move as plain numbers: no plan arrays
        _, a, v_lim = scalars
        return _cascade_law("bang_bang_acceleration", float(distance),
                            bang_bang_widths(*scalars), {"a_max": a, "v_max": v_lim})
    _single_move(distance=distance, a_max=a_max, v_max=v_max)
    plan = plan_bang_bang_acceleration(distance, a_max=a_max, v_max=v_max)
    return law_from_plan("bang_bang_acceleration", plan, _limits(a_max=a_max, v_max=v_max))


def jerk_limited(
    distance: float, *, a_max: float, j_max: float, v_max: float | None = None
) -> Law:
    """Time-optimal jerk-limited law (double S, bang-bang of jerk).

    Parameters
    ----------
    distance : float
        Signed distance (m).
    a_max : float
        Acceleration limit (m/s^2), > 0.
    j_max : float
        Jerk limit (m/s^3), > 0.
    v_max : float, optional
        Velocity limit (m/s), > 0; ``None`` for none.

    Returns
    -------
    Law

    Notes
    -----
    A step through boxes of widths ``D/v, v/a, a/J_m`` (paper §3.1; see docs/theory.md, §4);
    see :func:`motion_laws.planning.plan_jerk_limited` for the degenerate cases.
    """
    return _jerk_limited(distance, a_max, j_max, v_max)


def _jerk_limited(distance: float, a_max: float, j_max: float, v_max: float | None) -> Law:
    """:func:`jerk_limited` with positional arguments (what ``LawSpec.build`` calls)."""
    scalars = plain_scalars(distance, (a_max, j_max), v_max)
    if scalars is not None:  # one valid move as plain numbers: no plan arrays
        _, a, j, v_lim = scalars
        return _cascade_law("jerk_limited", float(distance),
                            jerk_widths(*scalars), {"a_max": a, "j_max": j, "v_max": v_lim})
    _single_move(distance=distance, a_max=a_max, j_max=j_max, v_max=v_max)
    plan = plan_jerk_limited(distance, a_max=a_max, j_max=j_max, v_max=v_max)
    return law_from_plan("jerk_limited", plan, _limits(a_max=a_max, j_max=j_max, v_max=v_max))


def snap_limited(
    distance: float, *, a_max: float, j_max: float, s_max: float, v_max: float | None = None
) -> Law:
    """Time-optimal snap-limited law (bang-bang of snap), jerk continuous, zero at both ends.

    Parameters
    ----------
    distance : float
        Signed distance (m).
    a_max : float
        Acceleration limit (m/s^2), > 0.
    j_max : float
        Jerk limit (m/s^3), > 0.
    s_max : float
        Snap limit (m/s^4), > 0.
    v_max : float, optional
        Velocity limit (m/s), > 0; ``None`` for none.

    Returns
    -------
    Law

    Notes
    -----
    The snap phases of :func:`motion_laws.planning.plan_snap_limited`: the
    fastest move for these limits, which is the box cascade ``D/v, v/a, a/j,
    j/S_m`` of :func:`motion_laws.planning.plan_snap_cascade` with a cruise
    phase, and otherwise a profile whose jerk does not return to zero where the
    acceleration changes sign.
    """
    return _snap_limited(distance, a_max, j_max, s_max, v_max)


def _snap_limited(
    distance: float, a_max: float, j_max: float, s_max: float, v_max: float | None
) -> Law:
    """:func:`snap_limited` with positional arguments (what ``LawSpec.build`` calls)."""
    scalars = plain_scalars(distance, (a_max, j_max, s_max), v_max)
    if scalars is not None:  # one valid move as plain numbers: no plan arrays
        _, a, j, s, v_lim = scalars
        phases, snaps = scalar_phases(float(distance), a, j, s, v_lim)
        return _snap_law("snap_limited", float(distance), phases, snaps,
                         {"a_max": a, "j_max": j, "s_max": s, "v_max": v_lim})
    _single_move(distance=distance, a_max=a_max, j_max=j_max, s_max=s_max, v_max=v_max)
    plan = plan_snap_limited(distance, a_max=a_max, j_max=j_max, s_max=s_max, v_max=v_max)
    limits = _limits(a_max=a_max, j_max=j_max, s_max=s_max, v_max=v_max)
    return law_from_snap_plan("snap_limited", plan, limits)


# --------------------------------------------------------------------------- smooth laws
@dataclass(frozen=True)
class _Piece:
    """Normalised acceleration ``poly(s) + hc cos(W s) + hs sin(W s)`` on ``[start, end)``.

    ``s = t / T`` and the position runs from 0 to 1 over ``s`` in [0, 1]; ``poly``
    has ascending powers of the absolute ``s``.
    """

    start: float
    end: float
    poly: tuple[float, ...]
    harmonic: tuple[float, float, float] | None = None

    def local(self, lo: float, hi: float) -> _LocalPiece:
        """The piece on ``[lo, hi)`` in the local normalised time ``x = s - lo``.

        Returns the normalised duration, the ascending coefficients of
        ``poly(lo + x)`` (a Taylor shift) and the harmonic term with its phase
        ``W lo`` folded into the amplitudes.
        """
        shifted = list(self.poly)
        for k in range(len(shifted) - 1):
            for i in range(len(shifted) - 2, k - 1, -1):
                shifted[i] += lo * shifted[i + 1]
        harmonic = None
        if self.harmonic is not None:
            w, hc, hs = self.harmonic
            c, s = math.cos(w * lo), math.sin(w * lo)
            harmonic = (w, hc * c + hs * s, hs * c - hc * s)
        return hi - lo, tuple(shifted), harmonic


_LocalPiece = tuple[float, tuple[float, ...], "tuple[float, float, float] | None"]


@dataclass(frozen=True)
class _Shape:
    """A smooth law's normalised acceleration and its normalised peaks.

    ``v_peak = max|v| T / D`` (reached at mid-move) and ``a_peak = max|a| T^2 / D``.
    ``halves`` holds the pieces cut at mid-move, in local normalised time
    (:meth:`_Piece.local`), so that a cruise phase can be put between them.
    """

    pieces: tuple[_Piece, ...]
    v_peak: float
    a_peak: float
    halves: tuple[tuple[_LocalPiece, ...], ...] = field(init=False)

    def __post_init__(self) -> None:
        halves = tuple(
            tuple(
                piece.local(max(piece.start, lo), min(piece.end, hi))
                for piece in self.pieces
                if min(piece.end, hi) > max(piece.start, lo)
            )
            for lo, hi in ((0.0, 0.5), (0.5, 1.0))
        )
        object.__setattr__(self, "halves", halves)


def _min_snap_a_peak() -> float:
    # p''(s) = 420 s^2 - 1680 s^3 + 2100 s^4 - 840 s^5 peaks where p''' = 0, s = (5 - sqrt5)/10
    s = (5.0 - math.sqrt(5.0)) / 10.0
    return 420 * s**2 - 1680 * s**3 + 2100 * s**4 - 840 * s**5


_SHAPES = {
    # eq. 10: a = A sin(2 pi t/T); D = A T^2/(2 pi)
    "sine_acceleration": _Shape(
        (_Piece(0.0, 1.0, (0.0,), (2 * math.pi, 0.0, 2 * math.pi)),), 2.0, 2 * math.pi
    ),
    # eq. 11: a = +-A sin^2(2 pi t/T) = +-(A/2)(1 - cos(4 pi t/T)); D = A T^2/8
    "sine_squared_acceleration": _Shape(
        (
            _Piece(0.0, 0.5, (4.0,), (4 * math.pi, -4.0, 0.0)),
            _Piece(0.5, 1.0, (-4.0,), (4 * math.pi, 4.0, 0.0)),
        ),
        2.0,
        8.0,
    ),
    # eq. 13: p = 10 s^3 - 15 s^4 + 6 s^5
    "minimum_jerk": _Shape(
        (_Piece(0.0, 1.0, (0.0, 60.0, -180.0, 120.0)),), 15.0 / 8.0, 10.0 / math.sqrt(3.0)
    ),
    # eq. 14: p = 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7
    "minimum_snap": _Shape(
        (_Piece(0.0, 1.0, (0.0, 0.0, 420.0, -1680.0, 2100.0, -840.0)),),
        35.0 / 16.0,
        _min_snap_a_peak(),
    ),
}


def _smooth_law(name: str, distance: float, a_max: float, v_max: float | None) -> Law:
    scalars = plain_scalars(distance, (a_max,), v_max)
    if scalars is None:
        distance = check_distance("distance", distance, scalar=True)
        a_max = check_limit("a_max", a_max, scalar=True)
        v_lim = check_optional_limit("v_max", v_max, scalar=True)
        dist = abs(distance)
        limits = _limits(a_max=a_max, v_max=v_max)
    else:
        dist, a_max, v_lim = scalars
        distance = float(distance)
        limits = {"a_max": a_max, "v_max": v_lim}
    if distance == 0.0:
        return Law.from_segments(name, [], top=2, distance=0.0, limits=limits)
    shape = _SHAPES[name]
    sign = math.copysign(1.0, distance)
    period = math.sqrt(shape.a_peak * dist / a_max)
    cruise = 0.0
    if shape.v_peak * dist / period > v_lim:
        # halves of a shorter move whose peaks are exactly v_max and a_max
        period = v_lim * shape.a_peak / (shape.v_peak * a_max)
        shape_distance = v_lim * period / shape.v_peak
        cruise = (dist - shape_distance) / v_lim
        dist = shape_distance
    scale = sign * dist / period**2
    kept, durations, values = _smooth_numbers(name, cruise > 0.0)(period, scale, 1.0 / period,
                                                                   cruise)
    program = _smooth_program(name, cruise > 0.0, kept)
    return program.build(name, durations, values, distance=distance, limits=limits)


@functools.cache
def _smooth_numbers(
    name: str, cruise: bool
) -> Callable[[float, float, float, float], tuple[int, list[float], list[float]]]:
    """``numbers(T, scale, 1/T, cruise) -> (kept, durations, values)`` of a smooth law
    (with a cruise between its halves if ``cruise``), written out as straight-line Python.

    Per piece of the shape's halves, its duration ``length T`` and its values: the
    local coefficient of ``u^k``, ``scale c_k / T^k`` (the factor ``scale`` multiplied
    by ``1/T`` once per power), then the harmonic term ``(W/T, scale hc, scale hs)``; the
    cruise's duration after the first half. Bit ``k`` of ``kept`` is set where duration
    ``k`` is positive.
    """
    lines = ["def numbers(T, scale, inv, cruise):"]
    durations: list[str] = []
    values: list[str] = []
    for half, then_cruise in zip(_SHAPES[name].halves, (cruise, False), strict=True):
        for length, poly, harmonic in half:
            durations.append(f"d{len(durations)}")
            lines += [f"    {durations[-1]} = {length!r} * T", "    f = scale"]
            for k, c in enumerate(poly):
                if k:
                    lines.append("    f *= inv")
                values.append(f"v{len(values)}")
                lines.append(f"    {values[-1]} = f * {c!r}")
            if harmonic is not None:
                values += [f"{harmonic[0]!r} / T", f"scale * {harmonic[1]!r}",
                           f"scale * {harmonic[2]!r}"]
        if then_cruise:
            durations.append("cruise")
    kept = " | ".join(f"(({d} > 0.0) << {k})" for k, d in enumerate(durations))
    lines.append(f"    return {kept}, [{', '.join(durations)}], [{', '.join(values)}]")
    namespace: dict[str, object] = {}
    exec("\n".join(lines), namespace)  # built from the shape's numbers only
    return namespace["numbers"]  # type: ignore[return-value]


@functools.lru_cache(maxsize=256)  # one program per structure met, the recent ones kept
def _smooth_program(name: str, cruise: bool, kept: int) -> IntegrationProgram:
    """The integration of a smooth law's acceleration pieces (with a cruise between its
    halves if ``cruise``), piece ``k`` kept where bit ``k`` of ``kept`` is set. The values
    are, piece by piece, the local coefficients and the harmonic term ``(W, hc, hs)``
    of :func:`_smooth_law`; the durations, the pieces' and the cruise's."""
    pieces: list[PieceRef] = []
    index = 0

    def ref(shape_value: float) -> ValueRef:
        nonlocal index
        index += 1
        return None if shape_value == 0.0 else (index - 1, False)

    for half, then_cruise in zip(_SHAPES[name].halves, (cruise, False), strict=True):
        for _, poly, harmonic in half:
            k = len(pieces)
            polyref = tuple(ref(c) for c in poly)
            harmonicref = None
            if harmonic is not None:
                harmonicref = (ref(harmonic[0]), ref(harmonic[1]), ref(harmonic[2]))
            pieces.append((k if kept >> k & 1 else None, polyref, (), harmonicref))
        if then_cruise:
            k = len(pieces)
            pieces.append((k if kept >> k & 1 else None, (None,), (), None))
    return integration_program(2, pieces)


def _smooth_generator(name: str, equation: str, formula: str) -> Callable[..., Law]:
    def generator(distance: float, *, a_max: float, v_max: float | None = None) -> Law:
        return _smooth_law(name, distance, a_max, v_max)

    shape = _SHAPES[name]
    generator.__name__ = generator.__qualname__ = name
    generator.__doc__ = f"""{name.replace("_", " ").capitalize()} law (paper eq. {equation}).

    Parameters
    ----------
    distance : float
        Signed distance (m).
    a_max : float
        Acceleration limit (m/s^2), > 0: the law's peak acceleration.
    v_max : float, optional
        Velocity limit (m/s), > 0; ``None`` for none. When reached, the law is
        split at mid-move around a cruise phase at ``v_max``.

    Returns
    -------
    Law

    Notes
    -----
    {formula}. Normalised peaks: ``max|v| T/D = {shape.v_peak:.10g}``,
    ``max|a| T^2/D = {shape.a_peak:.10g}``, so without cruise
    ``T_f = sqrt({shape.a_peak:.10g} |D| / a_max)``.
    """
    return generator


sine_acceleration = _smooth_generator(
    "sine_acceleration", "10", "``a(t) = A_m sin(2 pi t / T_f)``"
)
sine_squared_acceleration = _smooth_generator(
    "sine_squared_acceleration",
    "11",
    "``a(t) = +A_m sin^2(2 pi t / T_f)`` on the first half, ``-A_m sin^2(...)`` on the second",
)
minimum_jerk = _smooth_generator(
    "minimum_jerk", "13", "``x(t) = D (10 s^3 - 15 s^4 + 6 s^5)``, ``s = t / T_f``"
)
minimum_snap = _smooth_generator(
    "minimum_snap", "14", "``x(t) = D (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7)``, ``s = t / T_f``"
)


# --------------------------------------------------------------------------- registry
@dataclass(frozen=True)
class LawSpec:
    """A row of the law registry.

    Attributes
    ----------
    name : str
        Registry name (snake_case; the CLI spells it with dashes).
    function : callable
        The generator ``function(distance, *, **limits)``.
    limits : tuple of str
        Required limits the generator takes; ``v_max`` is always optional.
    family : str
        ``"bang-bang"``, ``"harmonic"`` or ``"polynomial"``.
    continuity : int
        Highest derivative order continuous everywhere, ends included, without a
        cruise phase.
    continuity_cruise : int
        The same with a cruise phase (the halves of a smooth law are joined at
        zero acceleration but not always at zero jerk).
    title : str
        Human-readable name.
    """

    name: str
    function: Callable[..., Law]
    limits: tuple[str, ...]
    family: str
    continuity: int
    continuity_cruise: int
    title: str

    _from_pool: Callable[[float, Mapping[str, float | None]], Law] = field(
        init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        object.__setattr__(self, "_from_pool", _pool_call(self.name, tuple(self.limits),
                                                          self.function))

    def build(self, distance: float, **limits: float | None) -> Law:
        """Build the law from a pool of limits, passing only those it takes.

        ``limits`` may hold more limits than the law uses (a common pool for every
        law); a required limit that is missing raises ``ValueError``.
        """
        return self._from_pool(distance, limits)


def _pool_call(
    name: str, required: tuple[str, ...], function: Callable[..., Law]
) -> Callable[[float, Mapping[str, float | None]], Law]:
    """``call(distance, pool)``: ``function`` on the limits it takes from the pool, each
    of ``required`` given (not ``None``) and ``v_max`` if there, written out as
    straight-line Python for one row. A generator of this module is called with
    positional arguments (``_POSITIONAL``), any other by keyword."""
    positional = _POSITIONAL.get(function)
    if positional is None:

        def positional(distance: float, *values: float | None) -> Law:
            *given, v_max = values
            return function(distance, v_max=v_max, **dict(zip(required, given, strict=True)))

    def missing(pool: Mapping[str, float | None]) -> None:
        absent = [k for k in required if pool.get(k) is None]
        raise ValueError(f"law {name!r} needs the limits {', '.join(absent)}")

    names = [f"x{i}" for i in range(len(required))]
    lines = ["def call(distance, pool):", "    get = pool.get"]
    lines += [f"    {x} = get(k{i})" for i, x in enumerate(names)]
    if names:
        lines += [f"    if {' or '.join(f'{x} is None' for x in names)}:", "        missing(pool)"]
    lines.append(f"    return positional(distance, {''.join(f'{x}, ' for x in names)}get('v_max'))")
    namespace: dict[str, object] = {f"k{i}": k for i, k in enumerate(required)}
    namespace.update(positional=positional, missing=missing)
    exec("\n".join(lines), namespace)  # built from indices only
    return namespace["call"]  # type: ignore[return-value]


#: The generators of this module with positional arguments, ``(distance, *limits, v_max)``.
_POSITIONAL: Mapping[Callable[..., Law], Callable[..., Law]] = MappingProxyType({
    bang_bang_acceleration: _bang_bang_acceleration,
    jerk_limited: _jerk_limited,
    snap_limited: _snap_limited,
    **{generator: functools.partial(_smooth_law, generator.__name__)
       for generator in (sine_acceleration, sine_squared_acceleration, minimum_jerk,
                         minimum_snap)},
})


LAWS: dict[str, LawSpec] = {
    spec.name: spec
    for spec in (
        LawSpec("bang_bang_acceleration", bang_bang_acceleration, ("a_max",), "bang-bang", 1, 1,
                "bang-bang acceleration"),
        LawSpec("jerk_limited", jerk_limited, ("a_max", "j_max"), "bang-bang", 2, 2,
                "jerk-limited"),
        LawSpec("snap_limited", snap_limited, ("a_max", "j_max", "s_max"), "bang-bang", 3, 3,
                "snap-limited"),
        LawSpec("sine_acceleration", sine_acceleration, ("a_max",), "harmonic", 2, 2,
                "sine acceleration"),
        LawSpec("sine_squared_acceleration", sine_squared_acceleration, ("a_max",), "harmonic",
                3, 3, "sine² acceleration"),
        LawSpec("minimum_jerk", minimum_jerk, ("a_max",), "polynomial", 2, 2, "minimum jerk"),
        LawSpec("minimum_snap", minimum_snap, ("a_max",), "polynomial", 3, 2, "minimum snap"),
    )
}


def get_law(name: str) -> LawSpec:
    """The registry row of ``name``; an unknown name lists the valid ones."""
    return LAWS[check_choice("law", name, LAWS)]


#: The law every comparison is made against: the time-optimal trapezoid of the paper.
REFERENCE_LAW = "bang_bang_acceleration"


def increase_over_reference(laws: Mapping[str, Law]) -> dict[str, float]:
    """Each law's move-time increase over the reference law of the same mapping.

    Parameters
    ----------
    laws : mapping of str to Law
        The laws, keyed by name; must hold :data:`REFERENCE_LAW`.

    Returns
    -------
    dict of str to float
        ``T_f / T_f,ref - 1`` (fraction) by name; exactly 0 for the reference.
    """
    laws = {name: check_law(law) for name, law in laws.items()}
    if REFERENCE_LAW not in laws:
        raise ParameterError(f"laws must contain the reference {REFERENCE_LAW!r}")
    reference = laws[REFERENCE_LAW].duration
    if not reference > 0.0:
        raise ParameterError(
            f"the reference {REFERENCE_LAW!r} has zero duration: increases are undefined"
        )
    return {
        name: 0.0 if name == REFERENCE_LAW else law.duration / reference - 1.0
        for name, law in laws.items()
    }


# --------------------------------------------------------------------------- Table 1
def move_time_increase(
    distance: float = 0.2,
    *,
    a_max: float = 20.0,
    j_max: float | None = None,
    s_max: float | None = None,
) -> pd.DataFrame:
    """Table 1: each law's move time against bang-bang acceleration.

    Every law moves the same distance with the same peak acceleration and no
    velocity limit.

    Parameters
    ----------
    distance : float
        Distance (m), > 0. The ratios do not depend on it.
    a_max : float
        Peak acceleration (m/s^2), > 0.
    j_max, s_max : float, optional
        Limits of the jerk- and snap-limited laws. By default each takes the
        limits that give the upper end of its range at peak acceleration
        ``a_max``: triangular acceleration for the jerk-limited law (+41.4 %),
        the snap limit alone for the snap-limited law (+43.5 %, the paper's
        "+44 %").

    Returns
    -------
    pandas.DataFrame
        One row per registry law: ``law`` (name), ``duration`` (s),
        ``reference_duration`` (s, bang-bang acceleration),
        ``increase`` (fraction: ``duration / reference_duration - 1``),
        ``note``.

    Notes
    -----
    Bang-bang: ``T = 2 sqrt(D/A)``. A smooth law with normalised peak
    ``a_n = max|a| T^2/D`` lasts ``sqrt(a_n D/A)``: increases
    ``sqrt(2 pi)/2 - 1`` (sine), ``sqrt(2) - 1`` (sine^2), ``sqrt(10/sqrt3)/2 - 1``
    (minimum jerk), about 37.1 % (minimum snap). Triangular acceleration gives
    ``sqrt(2) - 1`` for the jerk-limited law. The slowest time-optimal snap-limited
    law at peak acceleration ``A`` has only its snap limit active: snap
    ``+s, -s, +s, -s`` switching at ``t_1 = (1 - 1/sqrt2) T/2``, ``T/2``,
    ``T - t_1`` with ``T = 2 (24 D/s)^{1/4}``; its peak acceleration is
    ``s t_1^2`` and its peak jerk ``s (sqrt2 - 1) T/2``, so the increase is
    ``sqrt(24) (1 - 1/sqrt2) - 1 = 2 sqrt6 - 2 sqrt3 - 1``.
    """
    distance = check_limit("distance", distance, scalar=True)
    a_max = check_limit("a_max", a_max, scalar=True)
    jerk_pool = {"a_max": a_max, "j_max": j_max}
    snap_pool = {"a_max": a_max, "j_max": j_max, "s_max": s_max}
    notes = {}
    if j_max is None:
        # triangular acceleration: w2 = w3 = A/J, w1 = 2 A/J, so D = 2 A^3 / J^2
        jerk_pool["j_max"] = math.sqrt(2.0 * a_max**3 / distance)
        notes["jerk_limited"] = "upper bound: triangular acceleration"
    if j_max is None or s_max is None:
        # snap limit alone: A = s t1^2 with t1 = (1 - 1/sqrt2) h, h = (24 D/s)^(1/4),
        # so s = A^2 / (24 D (1 - 1/sqrt2)^4); the jerk limit is its peak s h (sqrt2 - 1)
        s = a_max**2 / (24.0 * distance * (1.0 - 1.0 / math.sqrt(2.0)) ** 4)
        half = (24.0 * distance / s) ** 0.25
        snap_pool.update(j_max=s * half * (math.sqrt(2.0) - 1.0), s_max=s)
        notes["snap_limited"] = "upper bound: only the snap limit active"
    laws = {
        spec.name: spec.build(distance, **(snap_pool if spec.name == "snap_limited" else jerk_pool))
        for spec in LAWS.values()
    }
    increase = increase_over_reference(laws)
    reference = laws[REFERENCE_LAW].duration
    rows = [
        {
            "law": name,
            "duration": law.duration,
            "reference_duration": reference,
            "increase": increase[name],
            "note": notes.get(name, ""),
        }
        for name, law in laws.items()
    ]
    return pd.DataFrame(rows)
