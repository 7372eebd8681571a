"""A double S as the profile parameters a drive takes (limits, jerk time)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import ParameterError, check_choice, check_positive
from ..axis import FlexibleMode
from ..law import Law
from ..laws import jerk_limited
from ._checks import check_exported_law, exact_residual


@dataclass(frozen=True)
class DriveParameters:
    """A double S as the parameters a drive's profile generator takes.

    Attributes
    ----------
    v_max, a_max, j_max : float
        The limits (m/s, m/s^2, m/s^3) that make a time-optimal jerk-limited
        generator run the law (``v_max = inf``: none).
    jerk_time : float
        ``T_j = a_max / j_max`` (s), the jerk or smoothing time.
    resolution : float or None
        Step the drive rounds the jerk time to (s), ``None`` for none.
    drive_jerk_time : float
        The jerk time the drive applies (s): ``jerk_time`` rounded to the
        nearest multiple of ``resolution`` (at least one).
    drive_j_max : float
        ``a_max / drive_jerk_time`` (m/s^3): the jerk the drive then runs.
    residual : float or None
        Residual (m) of the law the drive runs, on ``mode`` if one was given.
    """

    v_max: float
    a_max: float
    j_max: float
    jerk_time: float
    resolution: float | None
    drive_jerk_time: float
    drive_j_max: float
    residual: float | None

    def describe(self, units: str = "m") -> str:
        """One sentence for a commissioning sheet.

        Parameters
        ----------
        units : {"m", "mm"}
            Length unit of the limits (m/s, m/s^2, m/s^3 or mm/s, ...) and of
            the residual (µm, or mm).
        """
        check_choice("units", units, ("m", "mm"))
        k = 1e3 if units == "mm" else 1.0
        text = (
            f"set the jerk time to {self.drive_jerk_time * 1e3:.1f} ms "
            f"(v_max {k * self.v_max:.6g} {units}/s, a_max {k * self.a_max:.6g} {units}/s^2, "
            f"j_max {k * self.drive_j_max:.6g} {units}/s^3)"
        )
        if self.residual is not None:
            residual = (f"{self.residual * 1e3:.3g} mm" if units == "mm"
                        else f"{self.residual * 1e6:.3g} µm")
            text += f"; residual {residual}"
        return text


def _double_s_limits(law: Law) -> tuple[float, float, float]:
    """``(v_max, a_max, j_max)`` that make a time-optimal double-S generator run ``law``.

    A ``jerk_limited`` law gives the limits it was built from; any other law must
    be a time-optimal double S (checked), whose peaks are then the limits.
    """
    limits = law.limits
    generated = "a_max" in limits and "j_max" in limits and "cycle" not in limits
    if law.name == "jerk_limited" and generated:
        return float(limits.get("v_max", math.inf)), float(limits["a_max"]), float(limits["j_max"])
    degree = law.coeffs.shape[0] - 1
    tops = np.abs(law.coeffs[0]) * 6.0 if degree == 3 else np.array([])
    jerk = float(tops.max(initial=0.0))
    plain = law.harmonic is None or not np.any(law.harmonic[1:] != 0)
    if degree != 3 or not plain or np.any(
        (tops > 1e-9 * jerk) & (np.abs(tops - jerk) > 1e-9 * jerk)
    ):
        raise ParameterError(
            f"law {law.name!r} is not a double S (its jerk is not bang-bang at one level): "
            "a drive's (v_max, a_max, j_max) profile cannot reproduce it"
        )
    peaks = law.peaks
    v, a = peaks.velocity, peaks.acceleration
    again = jerk_limited(law.distance, a_max=a, j_max=jerk, v_max=v)
    if not math.isclose(again.duration, law.duration, rel_tol=1e-9):
        raise ParameterError(
            f"law {law.name!r} is not the time-optimal double S of its peaks "
            f"(v={v!r}, a={a!r}, j={jerk!r}): a drive would run a {again.duration!r} s move, "
            f"not {law.duration!r} s"
        )
    return v, a, jerk


def drive_parameters(
    law: Law, *, resolution: float | None = None, mode: FlexibleMode | None = None
) -> DriveParameters:
    """The jerk-limited law as ``(v_max, a_max, j_max)`` and as the jerk time drives take.

    Parameters
    ----------
    law : Law
        A double S: ``jerk_limited`` from its generator (its limits are used),
        or any law that is the time-optimal double S of its own peaks (such as
        ``tuned_jerk_limited`` of an undamped mode when its jerk pulses do not
        overlap); its peaks are then used. A whole-cycle law from
        :func:`quantize` is in general not the time-optimal law of its peaks: a
        drive given them would run the continuous optimum (an error says so).
    resolution : float, optional
        Step (s) the drive rounds the jerk time to (its parameter's unit, or
        its cycle), > 0; ``None`` for none.
    mode : FlexibleMode, optional
        A mode to report the residual of the law the drive runs on.

    Returns
    -------
    DriveParameters

    Notes
    -----
    Drives specify the jerk limit as a time: the acceleration ramps in
    ``T_j = A_m / J_m``. The paper's tuning (eq. 23) ``J_m = A_m / T_n`` is then
    "set the jerk time to the mode period": 82.6 ms for the 12.1 Hz bench.
    A rounded jerk time ``T_j'`` runs ``J' = A_m / T_j'``, and the residual of
    that law (on ``mode``) is reported. The limits ``v_max = inf`` mean no
    velocity limit.
    """
    law = check_exported_law(law)
    v, a, j = _double_s_limits(law)
    jerk_time = a / j
    drive_time = jerk_time
    if resolution is not None:
        resolution = float(check_positive("resolution", resolution))
        drive_time = max(1, round(jerk_time / resolution)) * resolution
    drive_j = a / drive_time
    residual = None
    if mode is not None:
        if not isinstance(mode, FlexibleMode):
            raise ParameterError(f"mode must be a FlexibleMode, got {type(mode).__name__}")
        run = jerk_limited(law.distance, a_max=a, j_max=drive_j,
                           v_max=None if math.isinf(v) else v)
        residual = exact_residual(run, mode)
    return DriveParameters(v, a, j, jerk_time, resolution, drive_time, drive_j, residual)
