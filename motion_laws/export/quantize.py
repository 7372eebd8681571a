"""Servo-cycle laws and shapers: whole-cycle phases, impulses on the sample grid, re-solved."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._validation import ParameterError, check_choice, check_positive
from ..axis import FlexibleMode
from ..law import Law
from ..laws import bang_bang_acceleration, jerk_limited, law_from_plan
from ..planning import (
    CascadePlan,
    plan_bang_bang_acceleration,
    plan_jerk_limited,
    plan_snap_cascade,
)
from ..shapers import SHAPERS, Shaper, residual_fraction
from ._checks import check_cycle, check_cycle_against, check_exported_law

#: Bang-bang families and the number of moving averages of their cascade.
_CASCADE_ORDER = {"bang_bang_acceleration": 2, "jerk_limited": 3, "snap_limited": 4}
#: Tuned laws: a cascade family convolved with the (damped) box of a mode.
_TUNED_BASE = {"tuned_jerk_limited": "bang_bang_acceleration", "tuned_snap_limited": "jerk_limited"}
_LIMIT_NAMES = ("v_max", "a_max", "j_max", "s_max")
#: Lower widths are searched within this many cycles of the continuous ones.
_SEARCH = 2
#: Tolerance of the re-solved impulse conditions (relative).
_MISFIT = 1e-9




# --------------------------------------------------------------------------- laws
@dataclass(frozen=True, eq=False)
class QuantizedLaw:
    """A law whose every phase lasts a whole number of servo cycles.

    Attributes
    ----------
    law : Law
        The whole-cycle law (its limits record the original ones and ``cycle``).
    original : Law
        The law it was made from.
    cycle : float
        Servo cycle ``T_s`` (s).
    counts : tuple of int
        Cycles of each moving-average width of the cascade, position level
        first (``w_1 = N_1 T_s``, ...); for a tuned law, those of its base law.
    shaper : Shaper or None
        For a tuned law, the digitised pulse the base law is convolved with
        (impulses at sample instants, whole-cycle box); ``None`` otherwise.
    method : str
        ``"cascade"`` (bang-bang families), ``"resolve"`` (tuned law, step
        heights re-solved so that the mode is cancelled) or ``"round"`` (tuned
        law, pulse width rounded to whole cycles).
    """

    law: Law
    original: Law
    cycle: float
    counts: tuple[int, ...]
    shaper: Shaper | None
    method: str

    @property
    def time_increase(self) -> float:
        """Move time added by the quantisation (s), ``>= 0`` for the cascades."""
        return self.law.duration - self.original.duration

    @property
    def relative_increase(self) -> float:
        """``time_increase / original.duration``."""
        return self.time_increase / self.original.duration

    @property
    def phase_cycles(self) -> np.ndarray:
        """Length of every phase of :attr:`law` in cycles (whole numbers, as floats)."""
        durations = np.asarray(self.law.durations, dtype=float)
        return np.asarray(durations / self.cycle, dtype=float)


def _cascade_limits(law: Law) -> list[float]:
    """``[v_max, a_max, j_max, s_max][:n]`` of a cascade family (``inf`` for none)."""
    n = _CASCADE_ORDER[law.name]
    limits = []
    for name in _LIMIT_NAMES[:n]:
        value = law.limits.get(name)
        if value is None and name != "v_max":
            raise ParameterError(
                f"law {law.name!r} does not record its limit {name}: quantize needs a law "
                "built by its generator, not a scaled one"
            )
        limits.append(math.inf if value is None else float(value))
    return limits


def _cascade_plan(name: str, distance: float, limits: list[float]) -> CascadePlan:
    v = None if math.isinf(limits[0]) else limits[0]
    if name == "bang_bang_acceleration":
        return plan_bang_bang_acceleration(distance, a_max=limits[1], v_max=v)
    if name == "jerk_limited":
        return plan_jerk_limited(distance, a_max=limits[1], j_max=limits[2], v_max=v)
    return plan_snap_cascade(distance, a_max=limits[1], j_max=limits[2], s_max=limits[3],
                             v_max=v)


def _peak_ratios(dist: float, counts: Sequence[int], cycle: float,
                 limits: Sequence[float]) -> list[float]:
    """``peak_k / limit_k`` of the whole-cycle cascade, ``peak_k = D / (N_1..N_k T^k)``."""
    ratios = []
    product = 1.0
    for k, limit in enumerate(limits):
        product *= counts[k] * cycle
        ratios.append(dist / product / limit if math.isfinite(limit) else 0.0)
    return ratios


def _whole_cycle_counts(dist: float, widths: Sequence[float], cycle: float,
                        limits: Sequence[float]) -> tuple[int, ...]:
    """The shortest whole-cycle cascade within the limits (see :func:`quantize`)."""
    n = len(widths)
    ranges = [
        range(max(1, math.floor(w / cycle) - _SEARCH), max(1, math.ceil(w / cycle)) + _SEARCH + 1)
        for w in widths[1:]
    ]
    best: tuple[tuple[int, float], tuple[int, ...]] | None = None
    for lower in itertools.product(*ranges):
        if any(lower[i] < sum(lower[i + 1 :]) for i in range(n - 2)):
            continue  # a level without its plateau: its ramps would overlap
        need = [sum(lower), 1]
        product = 1.0
        for k, limit in enumerate(limits):
            if k:
                product *= lower[k - 1] * cycle
            if math.isfinite(limit):
                need.append(math.ceil(dist / (limit * product * cycle)))
        n1 = max(need)
        while max(_peak_ratios(dist, (n1, *lower), cycle, limits)) > 1.0:
            n1 += 1  # the quotient rounded down across an integer
        counts = (n1, *lower)
        key = (sum(counts), max(_peak_ratios(dist, counts, cycle, limits)))
        if best is None or key < best[0]:
            best = (key, counts)
    assert best is not None
    return best[1]


def _quantize_cascade(law: Law, cycle: float) -> tuple[Law, tuple[int, ...]]:
    limits = _cascade_limits(law)
    plan = _cascade_plan(law.name, law.distance, limits)
    counts = _whole_cycle_counts(abs(law.distance), plan.widths.tolist(), cycle, limits)
    widths = np.array([c * cycle for c in counts])
    recorded = {**law.limits, "cycle": cycle}
    quantized = law_from_plan(law.name, CascadePlan(np.array(law.distance), widths), recorded)
    return quantized, counts


def _solve_impulses(times: np.ndarray, poles: Sequence[complex], targets: Sequence[complex],
                    orders: Sequence[int]) -> np.ndarray:
    """Amplitudes at ``times`` with ``sum A = 1`` and ``F^(k)(p) = target`` for each condition.

    ``F(s) = sum A_i exp(-s t_i)``, so ``F^(k)(p) = sum A_i (-t_i)^k exp(-p t_i)``;
    the times are scaled by the last one for conditioning. Raises when the
    conditions cannot all hold (misfit above ``1e-9``).
    """
    scale = float(times[-1]) if times[-1] > 0 else 1.0
    tau = times / scale
    rows = [np.ones(times.size)]
    rhs = [1.0]
    for p, target, k in zip(poles, targets, orders, strict=True):
        f = (-tau) ** k * np.exp(-p * times)
        rows += [f.real, f.imag]
        target = complex(target) / scale**k
        rhs += [target.real, target.imag]
    matrix, goal = np.array(rows), np.array(rhs)
    solution, *_ = np.linalg.lstsq(matrix, goal, rcond=None)
    misfit = float(np.abs(matrix @ solution - goal).max())
    if misfit > _MISFIT * max(1.0, float(np.abs(goal).max())):
        raise ParameterError(
            f"no amplitudes at the {times.size} sample instants {times.tolist()!r} meet the "
            f"{len(rows)} conditions (misfit {misfit:.3g}): the cycle is too long for this shaper"
        )
    return solution


def _transform_derivative(shaper: Shaper, p: complex, k: int, scale: float) -> complex:
    """``F^(k)(p) / scale^k`` of the impulses of ``shaper`` (boxes left out)."""
    tau = shaper.times / scale
    return complex(np.sum(shaper.amplitudes * (-tau) ** k * np.exp(-p * shaper.times)))


def _grid_times(times: np.ndarray, cycle: float) -> np.ndarray:
    """Sample instants bracketing every impulse time (one instant where it is on the grid)."""
    counts = set()
    for t in times:
        x = t / cycle
        nearest = round(x)
        if abs(x - nearest) <= 1e-9 * max(1.0, x):
            counts.add(int(nearest))
        else:
            counts.update((math.floor(x), math.ceil(x)))
    return np.array(sorted(counts), dtype=float) * cycle


def _box_cycles(width: float, cycle: float) -> int:
    return max(1, round(width / cycle))


def _resolved_shaper(shaper: Shaper, cycle: float, mode: FlexibleMode) -> Shaper:
    """Impulses at the instants bracketing each original one, amplitudes re-solved.

    Conditions: ``sum A = 1`` and ``F^(k)(p) = F_0^(k)(p)`` for ``k = 0 .. n - 2``
    (``n`` impulses, ``p`` the design pole, ``F_0`` the original impulses).
    """
    times = _grid_times(shaper.times, cycle)
    p = complex(mode.poles[0])
    n = shaper.times.size
    scale = float(times[-1]) if times[-1] > 0 else 1.0
    orders = list(range(max(1, n - 1)))
    targets = [_transform_derivative(shaper, p, k, scale) * scale**k for k in orders]
    amplitudes = _solve_impulses(times, [p] * len(orders), targets, orders)
    keep = amplitudes != 0.0
    widths = tuple(_box_cycles(w, cycle) * cycle for w in shaper.box_widths)
    return Shaper(amplitudes[keep] / amplitudes[keep].sum(), times[keep], shaper.name,
                  box_widths=widths, frequency=shaper.frequency)


def _rounded_shaper(shaper: Shaper, cycle: float) -> Shaper:
    """Every impulse moved to the nearest sample instant (coinciding ones merged), boxes rounded."""
    counts = np.rint(shaper.times / cycle).astype(int)
    unique, inverse = np.unique(counts, return_inverse=True)
    amplitudes = np.bincount(inverse, weights=shaper.amplitudes)
    widths = tuple(_box_cycles(w, cycle) * cycle for w in shaper.box_widths)
    return Shaper(amplitudes / amplitudes.sum(), unique * cycle, shaper.name, box_widths=widths,
                  frequency=shaper.frequency)


def _tuned_pulse(mode: FlexibleMode, cycle: float, method: str) -> Shaper:
    """The (damped) box of a tuned law on the sample grid."""
    from ..shapers import box, damped_box

    half = 0.5 * mode.damped_period
    if cycle > half:
        raise ParameterError(
            f"cycle must be at most half the mode's damped period ({half!r} s) to cancel the "
            f"mode with steps at sample instants, got {cycle!r}"
        )
    pulse = damped_box(mode.frequency, mode.damping_ratio)
    if method == "round":
        if mode.damping_ratio == 0.0:
            return box(_box_cycles(mode.period, cycle) * cycle)
        return _rounded_shaper(pulse, cycle)
    return _resolved_shaper(pulse, cycle, mode)


def quantize(law: Law, cycle: float, *, method: str = "resolve") -> QuantizedLaw:
    """The law with every phase a whole number of servo cycles, limits kept, distance exact.

    Parameters
    ----------
    law : Law
        A bang-bang law (``bang_bang_acceleration``, ``jerk_limited``,
        ``snap_limited``) built by its generator, or a tuned law
        (``tuned_jerk_limited``, ``tuned_snap_limited``).
    cycle : float
        Servo cycle ``T_s`` (s), > 0 and not longer than the move.
    method : {"resolve", "round"}
        For a tuned law: ``"resolve"`` puts the steps of the cancelling pulse on
        sample instants and re-solves their heights so that the mode is still
        cancelled exactly; ``"round"`` rounds the pulse width to whole cycles
        and leaves the residual that costs. Unused for the bang-bang families.

    Returns
    -------
    QuantizedLaw
        The whole-cycle law, the original, the cycle counts and the time it costs.

    Raises
    ------
    ValueError
        For another law, a cycle ``<= 0`` or longer than the move, or (tuned
        laws) a cycle longer than half the mode's damped period.

    Notes
    -----
    A time-optimal bang-bang law of order ``n`` is a step of height ``D``
    through ``n`` moving averages of widths ``w_1 >= w_2 >= ...``; its phases
    are differences of widths and its peaks ``|D| / (w_1 ... w_k)`` (paper
    eqs. 19-21). With ``w_k = N_k T_s`` (moving averages of ``N_k`` whole
    samples: the discrete-time view) every phase is a whole number of cycles
    and the distance is ``D`` exactly. The counts are the shortest cascade
    (least ``sum N_k``, then least peak-to-limit ratio) such that
    ``|D| / (N_1 ... N_k T_s^k)`` respects every limit and
    ``N_k >= N_(k+1) + ... + N_n`` (every level keeps its plateau), the lower
    counts searched within two cycles of ``w_k / T_s`` and ``N_1`` the least
    that the limits allow. The snap-limited law is quantised as its 4-box
    cascade (:func:`motion_laws.planning.plan_snap_cascade`), which is the
    time-optimal law whenever there is a cruise phase.

    A tuned law is its base law (one order lower) convolved with the box of
    width ``T_n`` (or the damped two-step pulse of width ``T_d``): its base is
    quantised as above, and the pulse, ``(1 + K e^(-s T_d/2))/(1 + K)`` times a
    box of ``T_d/2``, becomes three steps at the sample instants ``0``,
    ``N T_s`` and ``(N + 1) T_s`` (``N = floor(T_d / (2 T_s))``, the second
    step split over two adjacent sample counts) with heights solved from
    ``sum A_i = 1`` and ``sum A_i e^(-p t_i) = 0`` at the pole ``p`` (eq. 21 as
    a 3 x 3 linear solve), times a box of ``round(T_d / (2 T_s))`` samples.
    """
    law = check_exported_law(law)
    cycle = check_cycle(cycle)
    check_choice("method", method, ("resolve", "round"))
    check_cycle_against(law, cycle)
    if law.name in _CASCADE_ORDER:
        quantized, counts = _quantize_cascade(law, cycle)
        return QuantizedLaw(quantized, law, cycle, counts, None, "cascade")
    if law.name in _TUNED_BASE:
        limits = dict(law.limits)
        mode = FlexibleMode(limits["frequency"], limits["damping_ratio"])
        v_max = None if math.isinf(limits.get("v_max", math.inf)) else limits["v_max"]
        if law.name == "tuned_jerk_limited":
            base = bang_bang_acceleration(law.distance, a_max=limits["a_max"], v_max=v_max)
        else:
            base = jerk_limited(law.distance, a_max=limits["a_max"], j_max=limits["j_max"],
                                v_max=v_max)
        base_q, counts = _quantize_cascade(base, cycle)
        pulse = _tuned_pulse(mode, cycle, method)
        from ..tuning import shape

        shaped = shape(base_q, pulse)
        result = dataclasses.replace(shaped, name=law.name, limits={**limits, "cycle": cycle})
        return QuantizedLaw(result, law, cycle, counts, pulse, method)
    supported = [*_CASCADE_ORDER, *_TUNED_BASE]
    raise ParameterError(
        f"quantize takes the bang-bang and tuned laws, got {law.name!r}; valid laws are: "
        + ", ".join(repr(name) for name in supported)
    )



# --------------------------------------------------------------------------- shapers
def design_mode(shaper: Shaper) -> FlexibleMode:
    """The mode a registry shaper was designed for: its frequency and damping ratio.

    Parameters
    ----------
    shaper : Shaper
        A shaper with a design ``frequency``.

    Returns
    -------
    FlexibleMode

    Notes
    -----
    Every registry shaper weights its impulse at ``t_i`` by
    ``exp(-zeta omega_n t_i)`` on symmetric undamped weights, so
    ``zeta = ln(A_first / A_last) / (omega_n t_last)``.
    """
    if not isinstance(shaper, Shaper):
        raise ParameterError(f"shaper must be a motion_laws.shapers.Shaper, got {shaper!r}")
    if shaper.frequency is None:
        raise ParameterError(f"shaper {shaper.name!r} has no design frequency")
    omega = 2.0 * math.pi * shaper.frequency
    t_last = float(shaper.times[-1])
    zeta = 0.0
    if t_last > 0 and shaper.amplitudes[-1] > 0 and shaper.amplitudes[0] > 0:
        zeta = max(0.0, math.log(shaper.amplitudes[0] / shaper.amplitudes[-1]) / (omega * t_last))
    return FlexibleMode(shaper.frequency, min(zeta, 0.999))


@dataclass(frozen=True, eq=False)
class DigitizedShaper:
    """A shaper with its impulses at sample instants.

    Attributes
    ----------
    shaper : Shaper
        Impulses at the sample instants bracketing the original ones,
        amplitudes re-solved (see :func:`digitize_shaper`).
    rounded : Shaper
        Naive rounding: each impulse at the nearest sample instant, amplitudes kept.
    original : Shaper
        The continuous-time shaper.
    cycle : float
        Sample period (s).
    mode : FlexibleMode
        The design mode the conditions are imposed at.
    """

    shaper: Shaper
    rounded: Shaper
    original: Shaper
    cycle: float
    mode: FlexibleMode

    @property
    def residual(self) -> float:
        """Residual (fraction) of the re-solved shaper on the design mode."""
        return float(residual_fraction(self.shaper, self.mode.frequency,
                                         self.mode.damping_ratio))

    @property
    def rounded_residual(self) -> float:
        """Residual (fraction) of the naively rounded shaper on the design mode."""
        return float(residual_fraction(self.rounded, self.mode.frequency,
                                         self.mode.damping_ratio))


def digitize_shaper(shaper: Shaper, cycle: float, *, mode: FlexibleMode | None = None
                    ) -> DigitizedShaper:
    """A shaper with its impulses on the sample grid and its amplitudes re-solved.

    Parameters
    ----------
    shaper : Shaper
        The continuous-time shaper.
    cycle : float
        Sample period (s), > 0.
    mode : FlexibleMode, optional
        The design mode; default :func:`design_mode` of the shaper.

    Returns
    -------
    DigitizedShaper
        The re-solved shaper, the naively rounded one and their residuals.

    Raises
    ------
    ValueError
        When the conditions cannot hold at the sample instants (a cycle so long
        that two impulses share their instants).

    Notes
    -----
    With ``n`` impulses at ``t_i``, the digitised shaper has impulses at
    ``0`` and at ``floor(t_i / T_s) T_s`` and ``ceil(t_i / T_s) T_s``
    (``2n - 1`` instants, fewer where an impulse is already on the grid) and its
    amplitudes solve, in the least-norm sense, ``sum A_i = 1`` and
    ``F^(k)(p) = F_0^(k)(p)`` for ``k = 0 .. n - 2`` at the design pole ``p``
    (``F(s) = sum A_i e^(-s t_i)``, ``F_0`` the original): ``2n - 1`` real
    equations. For ZV, ZVD and ZVDD these are the zero-vibration conditions
    ``F(p) = 0`` and the derivative conditions ``F'(p) = F''(p) = 0``; for MZV
    the zero and the slope of the original; for the EI family the residual
    ``vtol`` at the design frequency and the derivatives that keep it the top
    of a hump (the insensitivity conditions). Moving averages are rounded to
    whole samples (their factor does not vanish at the pole).
    """
    if not isinstance(shaper, Shaper):
        raise ParameterError(f"shaper must be a motion_laws.shapers.Shaper, got {shaper!r}")
    cycle = check_cycle(cycle)
    if mode is None:
        mode = design_mode(shaper)
    elif not isinstance(mode, FlexibleMode):
        raise ParameterError(f"mode must be a FlexibleMode, got {type(mode).__name__}")
    return DigitizedShaper(_resolved_shaper(shaper, cycle, mode), _rounded_shaper(shaper, cycle),
                           shaper, cycle, mode)


def shaper_digitization(
    frequency: float,
    damping_ratio: float = 0.0,
    *,
    cycles: Sequence[float] = (1e-3, 2.5e-4, 1.25e-4),
    band: float = 0.05,
) -> pd.DataFrame:
    """Residual of every registry shaper digitised naively and re-solved, at several cycles.

    Parameters
    ----------
    frequency : float
        Mode frequency (Hz), > 0.
    damping_ratio : float
        Mode damping ratio, in [0, 1).
    cycles : sequence of float
        Sample periods (s).
    band : float
        Relative half-width of the frequency band of ``band_residual_*``, in (0, 1).

    Returns
    -------
    pandas.DataFrame
        One row per shaper and cycle: ``shaper``, ``cycle`` (s),
        ``residual_rounded`` and ``residual_resolved`` (fractions on the design
        mode), ``band_residual_rounded`` and ``band_residual_resolved`` (the
        largest residual over ``f (1 +- band)``, 41 frequencies), ``duration``
        (s, of the re-solved shaper) and ``original_duration`` (s).
    """
    frequency = float(check_positive("frequency", frequency))
    band = float(check_positive("band", band))
    if band >= 1.0:
        raise ParameterError(f"band must be < 1, got {band!r}")
    grid = frequency * np.linspace(1.0 - band, 1.0 + band, 41)
    rows = []
    for name, constructor in SHAPERS.items():
        shaper = constructor(frequency, damping_ratio)
        for cycle in cycles:
            d = digitize_shaper(shaper, cycle)
            rows.append(
                {
                    "shaper": name,
                    "cycle": float(cycle),
                    "residual_rounded": d.rounded_residual,
                    "residual_resolved": d.residual,
                    "band_residual_rounded": float(
                        np.max(residual_fraction(d.rounded, grid, damping_ratio))),
                    "band_residual_resolved": float(
                        np.max(residual_fraction(d.shaper, grid, damping_ratio))),
                    "duration": d.shaper.duration,
                    "original_duration": shaper.duration,
                }
            )
    return pd.DataFrame(rows)
