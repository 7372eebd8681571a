"""Input shapers: the value, the constructors and their registry."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from .._impulses import ImpulseSequence, transfer
from .._validation import (
    ParameterError,
    check_choice,
    check_complex,
    check_finite,
    check_in_range,
    check_limit,
    check_nonnegative,
    check_positive,
    check_real,
)
from ..axis import FlexibleMode

__all__ = [
    "SHAPERS",
    "Shaper",
    "ShaperSpec",
    "box",
    "check_vtol",
    "damped_box",
    "ei",
    "get_shaper",
    "mzv",
    "three_hump_ei",
    "two_hump_ei",
    "zv",
    "zvd",
    "zvdd",
]

#: Tolerance on ``sum(amplitudes) == 1``.
_SUM_TOL = 1e-9
#: Relative tolerance under which two impulse times are merged by ``convolve``.
_MERGE_RTOL = 1e-12


# --------------------------------------------------------------------------- the value


@dataclass(frozen=True, eq=False)
class Shaper(ImpulseSequence):
    """An impulse sequence convolved with a cascade of unit-area moving averages.

    Parameters
    ----------
    amplitudes : array_like
        Impulse amplitudes ``A_i``, finite, summing to 1 (within 1e-9; they are
        then rescaled to sum to 1 exactly, up to rounding). Negative values are
        allowed (negative shapers), though every constructor here is positive.
    times : array_like
        Impulse times ``t_i`` (s), same length as ``amplitudes``, finite,
        non-decreasing and starting at 0.
    name : str
        Label, e.g. the registry key of the constructor (``"zv"``).
    box_widths : tuple of float
        Widths ``w_k > 0`` (s) of the moving averages (unit-area boxes) the
        impulse sequence is convolved with; ``()`` for a pure input shaper.
    frequency : float or None
        Design frequency (Hz) the shaper was built for, used by
        :func:`insensitivity` and :func:`robustness_map`; ``None`` when there is
        no single one (e.g. a convolution of shapers tuned to different modes).

    Notes
    -----
    The shaper is the filter with impulse response
    ``h(t) = sum_i A_i delta(t - t_i) * b_{w_1}(t) * ... * b_{w_m}(t)``, where
    ``b_w`` is the box of height ``1/w`` on ``[0, w]`` and ``*`` is convolution,
    i.e. the transfer function

    .. math:: F(s) = \\sum_i A_i e^{-s t_i} \\prod_k \\frac{1 - e^{-s w_k}}{s w_k}.

    Instances are immutable: the arrays are copies marked read-only. Two
    shapers compare equal when every field is equal; two different
    representations of the same filter (e.g. ``damped_box(f)`` and
    ``box(1/f)``) are *not* equal -- compare :meth:`transfer` for that.
    """

    name: str = "custom"
    box_widths: tuple[float, ...] = field(default=())
    frequency: float | None = None

    def __post_init__(self) -> None:
        amplitudes = _as_vector("amplitudes", self.amplitudes)
        amplitudes = np.array(check_finite("amplitudes", amplitudes), dtype=float, ndmin=1)
        times = _as_vector("times", self.times)
        times = np.array(check_nonnegative("times", times), dtype=float, ndmin=1)
        if times.size != amplitudes.size:
            raise ParameterError(
                f"times must have the same length as amplitudes ({amplitudes.size}), "
                f"got {times.size}"
            )
        if times[0] != 0.0:
            raise ParameterError(f"times must start at 0, got {float(times[0])!r}")
        if np.any(np.diff(times) < 0):
            raise ParameterError(f"times must be non-decreasing, got {times.tolist()!r}")
        total = float(amplitudes.sum())
        if not abs(total - 1.0) <= _SUM_TOL:
            raise ParameterError(
                f"amplitudes must sum to 1 (within {_SUM_TOL:g}), got sum {total!r}"
            )
        amplitudes = amplitudes / total
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"name must be a non-empty string, got {self.name!r}")
        if np.ndim(self.box_widths) == 0:
            raise ParameterError(
                f"box_widths must be a sequence of widths, got {self.box_widths!r}"
            )
        widths = np.asarray(check_positive("box_widths", self.box_widths), dtype=float).ravel()
        frequency = self.frequency
        if frequency is not None:
            frequency = check_limit("frequency", frequency, scalar=True)
        amplitudes.flags.writeable = False
        times.flags.writeable = False
        object.__setattr__(self, "amplitudes", amplitudes)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "box_widths", tuple(float(w) for w in widths))
        object.__setattr__(self, "frequency", frequency)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Shaper):
            return NotImplemented
        return (
            self.name == other.name
            and self.box_widths == other.box_widths
            and self.frequency == other.frequency
            and np.array_equal(self.amplitudes, other.amplitudes)
            and np.array_equal(self.times, other.times)
        )

    def __hash__(self) -> int:
        return hash(
            (
                self.name,
                self.box_widths,
                self.frequency,
                self.amplitudes.tobytes(),
                self.times.tobytes(),
            )
        )

    @property
    def duration(self) -> float:
        """Length of the filter (s): last impulse time plus the sum of the box widths."""
        return float(self.times[-1] + math.fsum(self.box_widths))

    def transfer(self, s: object) -> np.ndarray | complex:
        """Transfer function ``F(s)`` of the shaper.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable (rad/s), any shape.

        Returns
        -------
        ndarray of complex or complex
            ``F(s)``, same shape as ``s``; a Python complex for a scalar ``s``.

        Notes
        -----
        .. math:: F(s) = \\sum_i A_i e^{-s t_i} \\prod_k B(s w_k), \\quad
                  B(x) = \\frac{1 - e^{-x}}{x} = \\frac{-\\mathrm{expm1}(-x)}{x},

        with ``B(x) = 1 - x/2 + x^2/6 - x^3/24 + x^4/120`` for ``|x| < 1e-4``, so
        ``F(0) = 1`` exactly and there is no ``0/0``. ``F`` grows like
        ``exp(|Re s| t)`` in the left half-plane; far there it overflows.
        """
        s_arr = check_complex("s", s, what="a complex number")
        out = transfer(self.amplitudes, self.times, self.box_widths, s_arr)
        return complex(out) if out.ndim == 0 else out

    def convolve(self, other: Shaper) -> Shaper:
        """Cascade of two shapers (apply one after the other).

        Parameters
        ----------
        other : Shaper
            The second filter.

        Returns
        -------
        Shaper
            Named ``"<self.name>*<other.name>"``; its ``frequency`` is the common
            design frequency if both have the same one, else ``None``.

        Notes
        -----
        ``F_{a*b}(s) = F_a(s) F_b(s)``: the impulses are convolved
        (``A_i B_j`` at ``t_i + u_j``; times equal within ``1e-12`` of the
        duration are merged by adding their amplitudes) and the box lists are
        concatenated. The zeros of both factors are kept, so shapers tuned to
        two modes cancel both (multi-mode shaping by convolution, [SS90]).
        """
        if not isinstance(other, Shaper):
            raise ParameterError(f"other must be a Shaper, got {type(other).__name__}")
        amps = np.multiply.outer(self.amplitudes, other.amplitudes).ravel()
        times = np.add.outer(self.times, other.times).ravel()
        order = np.argsort(times, kind="stable")
        amps, times = amps[order], times[order]
        tol = _MERGE_RTOL * max(float(times[-1]), 0.0)
        new_group = np.concatenate([[True], np.diff(times) > tol])
        group = np.cumsum(new_group) - 1
        merged_amps = np.bincount(group, weights=amps)
        merged_times = times[new_group]
        same = (
            self.frequency is not None
            and other.frequency is not None
            and math.isclose(self.frequency, other.frequency, rel_tol=_MERGE_RTOL)
        )
        return Shaper(
            amplitudes=merged_amps / merged_amps.sum(),
            times=merged_times,
            name=f"{self.name}*{other.name}",
            box_widths=self.box_widths + other.box_widths,
            frequency=self.frequency if same else None,
        )


def _as_vector(name: str, value: object) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a 1-D array of real numbers, got {value!r}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ParameterError(f"{name} must be a non-empty 1-D array, got shape {arr.shape}")
    return arr


# --------------------------------------------------------------------------- constructors


def _check_design_mode(frequency: object, damping_ratio: object) -> tuple[float, float]:
    frequency = check_limit("frequency", frequency, scalar=True)
    damping_ratio = check_in_range("damping_ratio", damping_ratio, 0.0, 1.0, scalar=True)
    return frequency, damping_ratio


#: Smallest tolerable residual: a residual is computed to about 1e-16, so a smaller
#: tolerance could never be met (and the EI formulas would underflow).
VTOL_MIN = 1e-12


def check_vtol(vtol: object) -> float:
    """``vtol`` as a float in ``[VTOL_MIN, 1)``, ``VTOL_MIN = 1e-12``."""
    v = check_real("vtol", vtol, scalar=True)
    if not VTOL_MIN <= v < 1.0:  # NaN fails too
        raise ParameterError(f"vtol must be in [{VTOL_MIN:g}, 1), got {v!r}")
    return v


def _half_period_shaper(
    name: str, weights: list[float], frequency: float, damping_ratio: float
) -> Shaper:
    """Impulses ``weights[k]`` at ``k t_d / 2``, damped by ``K^k``, then normalised.

    Multiplying the impulse at ``t_k`` by ``exp(-zeta omega t_k)`` (``= K^k``
    at ``t_k = k t_d/2``) maps the undamped shaper's value at ``j omega_d`` onto
    the damped pole exactly, so zeros stay zeros [SS90].
    """
    mode = FlexibleMode(frequency, damping_ratio)
    k, t_d = mode.decay_ratio, mode.damped_period
    n = len(weights)
    amplitudes = np.asarray(weights, dtype=float) * k ** np.arange(n)
    times = 0.5 * t_d * np.arange(n)
    return Shaper(amplitudes / amplitudes.sum(), times, name, frequency=frequency)


def zv(frequency: float, damping_ratio: float = 0.0) -> Shaper:
    """Zero-vibration shaper: two impulses half a damped period apart.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.

    Returns
    -------
    Shaper
        Named ``"zv"``, duration ``t_d / 2``.

    Notes
    -----
    ``A = [1, K] / (1 + K)``, ``t = [0, t_d/2]``, with
    ``K = exp(-zeta pi / sqrt(1 - zeta^2))``, ``t_d = 1/(f sqrt(1 - zeta^2))``.
    At ``zeta = 0`` the residual is ``V(r) = |cos(pi r / 2)|``, ``r`` the ratio of
    the actual to the design frequency. Singer & Seering [SS90]; Klipper [KL].
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    return _half_period_shaper("zv", [1.0, 1.0], frequency, damping_ratio)


def zvd(frequency: float, damping_ratio: float = 0.0) -> Shaper:
    """Zero-vibration-and-derivative shaper: three impulses, ZV convolved with itself.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.

    Returns
    -------
    Shaper
        Named ``"zvd"``, duration ``t_d``.

    Notes
    -----
    ``A = [1, 2K, K^2] / (1 + K)^2``, ``t = [0, t_d/2, t_d]``. The residual and
    its derivative with respect to frequency vanish at the design point; at
    ``zeta = 0``, ``V(r) = cos^2(pi r / 2)``. Singer & Seering [SS90]; Klipper [KL].
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    return _half_period_shaper("zvd", [1.0, 2.0, 1.0], frequency, damping_ratio)


def zvdd(frequency: float, damping_ratio: float = 0.0) -> Shaper:
    """Zero-vibration-derivative-derivative shaper: four impulses, ZV cubed.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.

    Returns
    -------
    Shaper
        Named ``"zvdd"``, duration ``3 t_d / 2``.

    Notes
    -----
    ``A = [1, 3K, 3K^2, K^3] / (1 + K)^3``, ``t = [0, t_d/2, t_d, 3 t_d/2]``:
    the residual and its first two frequency derivatives vanish at the design
    point; at ``zeta = 0``, ``V(r) = |cos(pi r / 2)|^3``. Singer & Seering [SS90].
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    return _half_period_shaper("zvdd", [1.0, 3.0, 3.0, 1.0], frequency, damping_ratio)


def mzv(frequency: float, damping_ratio: float = 0.0) -> Shaper:
    """Modified ZV shaper: three impulses ``3/8`` of a damped period apart.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.

    Returns
    -------
    Shaper
        Named ``"mzv"``, duration ``3 t_d / 4`` (between ZV and ZVD).

    Notes
    -----
    ``a = [1 - 1/sqrt(2), (sqrt(2) - 1) K', (1 - 1/sqrt(2)) K'^2]`` normalised to
    sum 1, ``t = [0, 3 t_d/8, 3 t_d/4]``, with ``K' = exp(-3 zeta pi / (4
    sqrt(1 - zeta^2)))`` (the decay over ``3 t_d/8``). The impulses are
    ``3 pi / 4`` apart in phase and cancel exactly at the damped pole. This is
    Klipper's default ``mzv`` (``n = 3``, ``t = 0.75``) [KL].
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    mode = FlexibleMode(frequency, damping_ratio)
    k, t_d = mode.decay_ratio**0.75, mode.damped_period
    a1 = 1.0 - 1.0 / math.sqrt(2.0)
    amplitudes = np.array([a1, (math.sqrt(2.0) - 1.0) * k, a1 * k * k])
    times = np.array([0.0, 0.375 * t_d, 0.75 * t_d])
    return Shaper(amplitudes / amplitudes.sum(), times, "mzv", frequency=frequency)


def ei(frequency: float, damping_ratio: float = 0.0, vtol: float = 0.05) -> Shaper:
    """Extra-insensitive shaper: three impulses, residual ``vtol`` at the design point.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.
    vtol : float
        Tolerable residual (fraction), ``1e-12 <= vtol < 1``.

    Returns
    -------
    Shaper
        Named ``"ei"``, duration ``t_d``.

    Notes
    -----
    Undamped closed form [SSS94]: ``A = [(1 + V)/4, (1 - V)/2, (1 + V)/4]``,
    ``t = [0, t_d/2, t_d]``, ``V = vtol``; then
    ``V(r) = |(1 + V)/2 cos(pi r) + (1 - V)/2|``: a hump of height ``vtol`` at
    ``r = 1`` between two zeros, and ``V <= vtol`` for
    ``arccos((3V - 1)/(1 + V)) / pi <= r <= 2 - arccos((3V - 1)/(1 + V)) / pi``
    (about +-20 % at ``vtol = 0.05``).

    Damping is applied as for the ZV family: the impulse at ``k t_d/2`` is
    multiplied by ``K^k`` and the amplitudes renormalised. This is exact at
    ``zeta = 0`` for every ``vtol`` and continuous in ``zeta``; at
    ``zeta > 0`` the hump moves off the design point, stays at or below
    ``vtol``, and the residual at the design point drops below ``vtol``.
    Singhose's numerically optimised damped EI (curve-fitted in Klipper [KL])
    has a slightly wider band at large damping but is fitted, not exact.
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    v = check_vtol(vtol)
    weights = [(1.0 + v) / 4.0, (1.0 - v) / 2.0, (1.0 + v) / 4.0]
    return _half_period_shaper("ei", weights, frequency, damping_ratio)


def two_hump_ei(frequency: float, damping_ratio: float = 0.0, vtol: float = 0.05) -> Shaper:
    """Two-hump extra-insensitive shaper: four impulses, two humps of height ``vtol``.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.
    vtol : float
        Tolerable residual (fraction), ``1e-12 <= vtol < 1``.

    Returns
    -------
    Shaper
        Named ``"two_hump_ei"``, duration ``3 t_d / 2``.

    Notes
    -----
    Undamped closed form [SDS96]: with ``V = vtol``,
    ``X = (V^2 (sqrt(1 - V^2) + 1))^(1/3)``,
    ``A_1 = A_4 = (3 X^2 + 2 X + 3 V^2) / (16 X)``, ``A_2 = A_3 = 1/2 - A_1``,
    ``t = [0, t_d/2, t_d, 3 t_d/2]``. The residual is zero at the design
    point and at two flanking frequencies, with a hump of height ``vtol``
    between each pair. Damping as in :func:`ei` (``K^k`` weighting; the zero at
    the design pole is kept exactly).
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    v = check_vtol(vtol)
    v2 = v * v
    x = (v2 * (math.sqrt(1.0 - v2) + 1.0)) ** (1.0 / 3.0)
    a1 = (3.0 * x * x + 2.0 * x + 3.0 * v2) / (16.0 * x)
    weights = [a1, 0.5 - a1, 0.5 - a1, a1]
    return _half_period_shaper("two_hump_ei", weights, frequency, damping_ratio)


def three_hump_ei(frequency: float, damping_ratio: float = 0.0, vtol: float = 0.05) -> Shaper:
    """Three-hump extra-insensitive shaper: five impulses, three humps of height ``vtol``.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.
    vtol : float
        Tolerable residual (fraction), ``1e-12 <= vtol < 1``.

    Returns
    -------
    Shaper
        Named ``"three_hump_ei"``, duration ``2 t_d``.

    Notes
    -----
    Undamped closed form [SDS96]: with ``V = vtol``,
    ``A_1 = A_5 = (1 + 3V + 2 sqrt(2 V (V + 1))) / 16``,
    ``A_2 = A_4 = (1 - V)/4``, ``A_3 = (1 + V)/2 - 2 A_1``,
    ``t = [0, t_d/2, t_d, 3 t_d/2, 2 t_d]``. The residual has a hump of height
    ``vtol`` at the design point and one on each side, separated by four
    zeros. Damping as in :func:`ei`.
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    v = check_vtol(vtol)
    a1 = (1.0 + 3.0 * v + 2.0 * math.sqrt(2.0 * v * (v + 1.0))) / 16.0
    a2 = (1.0 - v) / 4.0
    weights = [a1, a2, (1.0 + v) / 2.0 - 2.0 * a1, a2, a1]
    return _half_period_shaper("three_hump_ei", weights, frequency, damping_ratio)


def box(width: float) -> Shaper:
    """Moving average of unit area: the filter inside every jerk/snap-limited law.

    Parameters
    ----------
    width : float
        Width of the moving average (s), > 0.

    Returns
    -------
    Shaper
        ``Shaper([1], [0], "box", box_widths=(width,))`` with design frequency
        ``1 / width`` (its first zero).

    Notes
    -----
    ``F(s) = (1 - e^{-s w}) / (s w)``; for an undamped mode
    ``V = |sinc(omega w / 2)|`` (``sinc(x) = sin(x)/x``), zero whenever ``w`` is
    a multiple of the period (see docs/theory.md, §4; the tuning
    rule ``T_j = T_n`` of §4.2, eq. 23).
    """
    width = check_limit("width", width, scalar=True)
    return Shaper(np.ones(1), np.zeros(1), "box", box_widths=(width,), frequency=1.0 / width)


def damped_box(frequency: float, damping_ratio: float = 0.0) -> Shaper:
    """Moving average adapted to a damped mode: a ZV pair convolved with a box.

    Parameters
    ----------
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.

    Returns
    -------
    Shaper
        Named ``"damped_box"``, duration ``t_d``.

    Notes
    -----
    ``F(s) = (1 + K e^{-s t_d/2}) / (1 + K) * (1 - e^{-s t_d/2}) / (s t_d/2)``:
    a two-step pulse of total width ``t_d`` whose step heights are in the ratio
    ``1 : K``. The ZV factor vanishes at the damped pole, so the residual is zero
    for the exact ``zeta``; at ``zeta = 0`` it is the box of width ``1/f``
    (the equal-steps tuning ``T_j = T_n`` of the paper, §4.2), and at
    ``zeta > 0`` it is the "adapted pulse shape" the tuning rules call for.
    """
    frequency, damping_ratio = _check_design_mode(frequency, damping_ratio)
    mode = FlexibleMode(frequency, damping_ratio)
    k, t_d = mode.decay_ratio, mode.damped_period
    return Shaper(
        np.array([1.0, k]) / (1.0 + k),
        np.array([0.0, 0.5 * t_d]),
        "damped_box",
        box_widths=(0.5 * t_d,),
        frequency=frequency,
    )


@dataclass(frozen=True)
class ShaperSpec:
    """A row of the shaper registry.

    Attributes
    ----------
    name : str
        Registry name, also the name the constructor gives its shaper.
    function : callable
        The constructor ``function(frequency, damping_ratio=0.0, **options)``.
    options : tuple of str
        The keyword options the constructor takes beyond the mode: ``("vtol",)``
        for the extra-insensitive family, ``()`` for the others.
    title : str
        Human-readable name.
    """

    name: str
    function: Callable[..., Shaper]
    options: tuple[str, ...]
    title: str

    def build(self, frequency: float, damping_ratio: float = 0.0, **options: float) -> Shaper:
        """The shaper for a mode; ``options`` must be among :attr:`options`."""
        unknown = sorted(set(options) - set(self.options))
        if unknown:
            takes = ", ".join(self.options) if self.options else "no option"
            raise ParameterError(
                f"shaper {self.name!r} takes {takes}, got {', '.join(unknown)}"
            )
        return self.function(frequency, damping_ratio, **options)

    def __call__(self, frequency: float, damping_ratio: float = 0.0, **options: float) -> Shaper:
        """Same as :meth:`build`."""
        return self.build(frequency, damping_ratio, **options)


#: Registry of the shapers designed for a mode, keyed by the name each one gives its
#: shaper (Klipper's ``INPUT_SHAPERS`` is the model). :func:`box` is by width and so is
#: not here. ``SHAPERS[name].options`` says which options the constructor takes.
SHAPERS: Mapping[str, ShaperSpec] = {
    spec.name: spec
    for spec in (
        ShaperSpec("zv", zv, (), "zero vibration"),
        ShaperSpec("zvd", zvd, (), "zero vibration and derivative"),
        ShaperSpec("zvdd", zvdd, (), "zero vibration, two derivatives"),
        ShaperSpec("mzv", mzv, (), "modified zero vibration"),
        ShaperSpec("ei", ei, ("vtol",), "extra insensitive"),
        ShaperSpec("two_hump_ei", two_hump_ei, ("vtol",), "two-hump extra insensitive"),
        ShaperSpec("three_hump_ei", three_hump_ei, ("vtol",), "three-hump extra insensitive"),
        ShaperSpec("damped_box", damped_box, (), "damped moving average"),
    )
}


def get_shaper(
    name: str, frequency: float, damping_ratio: float = 0.0, **options: float
) -> Shaper:
    """Build the registered shaper ``name`` for a mode.

    Parameters
    ----------
    name : str
        A key of :data:`SHAPERS`; an unknown name raises with the valid ones listed.
    frequency : float
        Natural frequency of the mode (Hz), > 0.
    damping_ratio : float
        Damping ratio of the mode, ``0 <= damping_ratio < 1``.
    options : float
        Options of that constructor (``vtol`` for the EI family; see
        :attr:`ShaperSpec.options`).

    Returns
    -------
    Shaper
        ``SHAPERS[name].build(frequency, damping_ratio, **options)``.
    """
    check_choice("shaper", name, SHAPERS)
    return SHAPERS[name].build(frequency, damping_ratio, **options)
