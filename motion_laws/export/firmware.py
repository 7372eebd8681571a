"""Input-shaper settings in each firmware's syntax: Klipper, RepRapFirmware, Marlin."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from .._validation import ParameterError
from ..shapers import SHAPERS, Shaper
from .quantize import design_mode

_VTOL_SHAPERS = ("ei", "two_hump_ei", "three_hump_ei")


def _same(a: Shaper, b: Shaper) -> bool:
    return (
        a.times.size == b.times.size
        and a.box_widths == b.box_widths
        and np.allclose(a.times, b.times, rtol=1e-9, atol=0.0)
        and np.allclose(a.amplitudes, b.amplitudes, rtol=1e-9, atol=1e-12)
    )


def _identify(shaper: Shaper) -> tuple[str, float, float, float | None] | None:
    """``(registry name, frequency, damping ratio, vtol)`` of a registry shaper, else ``None``."""
    if shaper.name not in SHAPERS or shaper.frequency is None:
        return None
    mode = design_mode(shaper)
    f, z = mode.frequency, mode.damping_ratio
    constructor = SHAPERS[shaper.name]
    if _same(constructor(f, z), shaper):
        return shaper.name, f, z, (0.05 if shaper.name in _VTOL_SHAPERS else None)
    if shaper.name in _VTOL_SHAPERS:
        from scipy.optimize import brentq

        with_vtol: Callable[..., Shaper] = constructor

        def gap(v: float) -> float:
            return float(with_vtol(f, z, vtol=v).amplitudes[0] - shaper.amplitudes[0])

        lo, hi = 1e-6, 0.99
        if gap(lo) * gap(hi) < 0:
            vtol = brentq(gap, lo, hi, xtol=1e-15)
            if _same(with_vtol(f, z, vtol=vtol), shaper):
                return shaper.name, f, z, vtol
    return None



#: Klipper's shaper names (docs/Config_Reference.md, ``[input_shaper]``) by registry name,
#: with Klipper's largest damping ratio for each (klippy/extras/shaper_defs.py).
KLIPPER_SHAPERS = {
    "zv": ("zv", 0.99),
    "mzv": ("mzv", 0.99),
    "zvd": ("zvd", 0.99),
    "ei": ("ei", 0.4),
    "two_hump_ei": ("2hump_ei", 0.3),
    "three_hump_ei": ("3hump_ei", 0.2),
}
#: RepRapFirmware's M593 ``P`` types by registry name.
RRF_SHAPERS = {"zvd": "zvd", "zvdd": "zvdd", "mzv": "mzv", "two_hump_ei": "ei2",
               "three_hump_ei": "ei3"}
#: Marlin's M493 ``C`` codes by registry name.
MARLIN_SHAPERS = {"zv": 1, "zvd": 2, "zvdd": 3, "ei": 5, "two_hump_ei": 6, "three_hump_ei": 7,
                  "mzv": 8}
_KLIPPER_AXES = ("x", "y", "z")
_MARLIN_AXES = ("X", "Y", "Z", "E")
_RRF_MAX_IMPULSES = 5


def _number(value: float) -> str:
    """A float with 9 significant digits, no exponent for the usual magnitudes."""
    text = f"{value:.9g}"
    if "e" in text:
        text = f"{value:.12f}".rstrip("0").rstrip(".")
    return text


def _known(shaper: object, firmware: str, table: Mapping[str, object]
           ) -> tuple[str, float, float, float | None]:
    if not isinstance(shaper, Shaper):
        raise ParameterError(f"shaper must be a motion_laws.shapers.Shaper, got {shaper!r}")
    known = _identify(shaper)
    if known is None or known[0] not in table:
        reason = ""
        if known is None and shaper.name in SHAPERS:
            reason = " (its impulses are not the registry's for its frequency and damping)"
        raise ParameterError(
            f"{firmware} has no shaper {shaper.name!r}{reason}; the shapers it has are: "
            + ", ".join(repr(name) for name in table)
        )
    return known


def _klipper_settings(shaper: Shaper, axis: str) -> tuple[str, str, str, str]:
    if not isinstance(axis, str) or axis.lower() not in _KLIPPER_AXES:
        raise ParameterError(
            f"axis must be one of {', '.join(repr(a) for a in _KLIPPER_AXES)}, got {axis!r}"
        )
    name, frequency, zeta, vtol = _known(shaper, "Klipper", KLIPPER_SHAPERS)
    kind, max_zeta = KLIPPER_SHAPERS[name]
    if zeta > max_zeta:
        raise ParameterError(
            f"Klipper's {kind} takes damping_ratio <= {max_zeta}, got {zeta!r}"
        )
    if vtol is not None and not math.isclose(vtol, 0.05, rel_tol=1e-9):
        if name != "ei":
            raise ParameterError(
                f"Klipper's {kind} has vtol 0.05 only, got {vtol!r}; its ei takes v_tol"
            )
        kind = f"ei(v_tol={_number(vtol)})"
    return axis.lower(), kind, _number(frequency), _number(zeta)


def klipper_config(shapers_by_axis: Mapping[str, Shaper]) -> str:
    """The ``[input_shaper]`` section of a Klipper ``printer.cfg``.

    Parameters
    ----------
    shapers_by_axis : mapping of str to Shaper
        ``{"x": shaper, "y": shaper, ...}`` (axes ``x``, ``y``, ``z``); every
        shaper a registry shaper Klipper has: ``zv``, ``mzv``, ``zvd``, ``ei``
        (with ``v_tol`` if not 0.05), ``two_hump_ei`` and ``three_hump_ei``
        (Klipper's ``2hump_ei``, ``3hump_ei``).

    Returns
    -------
    str
        ``[input_shaper]`` then, per axis, ``shaper_type_<axis>``,
        ``shaper_freq_<axis>`` (Hz) and ``damping_ratio_<axis>`` lines.

    Notes
    -----
    Syntax of the Klipper configuration reference, section ``[input_shaper]``
    (https://www.klipper3d.org/Config_Reference.html#input_shaper). Klipper
    builds its own impulses from the type, frequency and damping ratio: for
    ZV, MZV and ZVD they are this toolbox's; for the EI family at non-zero
    damping they come from Klipper's fitted formulas and differ slightly.
    """
    if not isinstance(shapers_by_axis, Mapping) or not shapers_by_axis:
        raise ParameterError(
            f"shapers_by_axis must be a non-empty mapping of axis to Shaper, got "
            f"{shapers_by_axis!r}"
        )
    lines = ["[input_shaper]"]
    for axis, shaper in shapers_by_axis.items():
        ax, kind, frequency, zeta = _klipper_settings(shaper, axis)
        lines += [f"shaper_type_{ax}: {kind}", f"shaper_freq_{ax}: {frequency}",
                  f"damping_ratio_{ax}: {zeta}"]
    return "\n".join(lines) + "\n"


def klipper_command(shaper: Shaper, axis: str) -> str:
    """Klipper's ``SET_INPUT_SHAPER`` command for one axis.

    Parameters
    ----------
    shaper : Shaper
        A registry shaper Klipper has (see :func:`klipper_config`).
    axis : str
        ``"x"``, ``"y"`` or ``"z"``.

    Returns
    -------
    str
        ``SET_INPUT_SHAPER SHAPER_TYPE_X=mzv SHAPER_FREQ_X=12.1 DAMPING_RATIO_X=0.05``.

    Notes
    -----
    Syntax of Klipper's G-code reference, ``SET_INPUT_SHAPER``
    (https://www.klipper3d.org/G-Codes.html#set_input_shaper).
    """
    ax, kind, frequency, zeta = _klipper_settings(shaper, axis)
    a = ax.upper()
    return (f"SET_INPUT_SHAPER SHAPER_TYPE_{a}={kind} SHAPER_FREQ_{a}={frequency} "
            f"DAMPING_RATIO_{a}={zeta}")


def rrf_command(shaper: Shaper, *, custom: bool = False) -> str:
    """RepRapFirmware's ``M593`` input-shaping command.

    Parameters
    ----------
    shaper : Shaper
        An impulse shaper (no moving average).
    custom : bool
        Give the impulses themselves (``P"custom"``) even for a shaper RRF has.

    Returns
    -------
    str
        ``M593 P"zvd" F12.1 S0.05`` for RRF's own types (``zvd``, ``zvdd``,
        ``mzv``, ``ei2`` = ``two_hump_ei``, ``ei3`` = ``three_hump_ei``),
        otherwise the custom form ``M593 P"custom" H<h_1>:... T<d_1>:...``.

    Raises
    ------
    ValueError
        For a shaper with moving averages, or with more than 5 impulses (RRF
        takes at most 4 beyond the first).

    Notes
    -----
    Syntax of the Duet3D G-code dictionary, M593 (RRF 3.4 and later,
    https://docs.duet3d.com/User_manual/Reference/Gcodes#m593-configure-input-shaping):
    ``P`` type, ``F`` frequency (Hz), ``S`` damping ratio, and for ``custom``
    ``H`` and ``T`` for every impulse except the last. ``T`` are the intervals
    between consecutive impulses (s). ``H`` are the acceleration fractions
    during those intervals, i.e. the running sums ``A_1``, ``A_1 + A_2``, ...:
    the dictionary's own example ``H0.4:0.7`` increases, and RRF computes its
    built-in shapers' ``H`` that way (ZVD: ``1/(1+K)^2``, ``(1 + 2K)/(1+K)^2``).
    """
    if not isinstance(shaper, Shaper):
        raise ParameterError(f"shaper must be a motion_laws.shapers.Shaper, got {shaper!r}")
    known = _identify(shaper)
    if not custom and known is not None and known[0] in RRF_SHAPERS:
        name, frequency, zeta, vtol = known
        if vtol is None or math.isclose(vtol, 0.05, rel_tol=1e-9):
            if zeta > 0.99:
                raise ParameterError(f"RepRapFirmware takes damping (S) <= 0.99, got {zeta!r}")
            return f'M593 P"{RRF_SHAPERS[name]}" F{_number(frequency)} S{_number(zeta)}'
    if shaper.box_widths:
        raise ParameterError(
            f"RepRapFirmware takes impulse shapers only; {shaper.name!r} has moving averages "
            f"{shaper.box_widths!r}. Its types are: "
            + ", ".join(repr(n) for n in RRF_SHAPERS) + ", or the custom form of impulses"
        )
    if shaper.times.size > _RRF_MAX_IMPULSES:
        raise ParameterError(
            f"RepRapFirmware's custom shaper takes at most {_RRF_MAX_IMPULSES} impulses, "
            f"got {shaper.times.size}"
        )
    if shaper.times.size < 2:
        raise ParameterError("a custom shaper needs at least 2 impulses, got 1")
    running = np.cumsum(shaper.amplitudes)[:-1]
    intervals = np.diff(shaper.times)
    h = ":".join(_number(float(x)) for x in running)
    t = ":".join(_number(float(x)) for x in intervals)
    return f'M593 P"custom" H{h} T{t}'


def marlin_command(shaper: Shaper, axis: str) -> str:
    """Marlin's Fixed-Time Motion ``M493`` command selecting an input shaper on one axis.

    Parameters
    ----------
    shaper : Shaper
        A registry shaper Marlin has: ``zv`` (C1), ``zvd`` (C2), ``zvdd`` (C3),
        ``ei`` (C5), ``two_hump_ei`` (C6), ``three_hump_ei`` (C7), ``mzv`` (C8).
    axis : str
        ``"X"``, ``"Y"``, ``"Z"`` or ``"E"``.

    Returns
    -------
    str
        ``M493 S1 X C2 A12.1 I0.05`` (and ``Q<vtol>`` for the EI family).

    Notes
    -----
    Syntax of Marlin's G-code reference, M493 Fixed-Time Motion
    (https://marlinfw.org/docs/gcode/M493.html): ``S1`` enables FT motion, the
    axis flag selects the axis, ``C`` the shaper, ``A`` its frequency (Hz),
    ``I`` its damping ratio (zeta, in [0.01, 1]) and ``Q`` the vibration
    tolerance of the EI shapers.
    """
    if not isinstance(axis, str) or axis.upper() not in _MARLIN_AXES:
        raise ParameterError(
            f"axis must be one of {', '.join(repr(a) for a in _MARLIN_AXES)}, got {axis!r}"
        )
    name, frequency, zeta, vtol = _known(shaper, "Marlin", MARLIN_SHAPERS)
    if not 0.01 <= zeta <= 1.0:
        raise ParameterError(
            f"Marlin's M493 takes a damping ratio (I) in [0.01, 1.0], got {zeta!r}"
        )
    text = f"M493 S1 {axis.upper()} C{MARLIN_SHAPERS[name]} A{_number(frequency)} I{_number(zeta)}"
    if vtol is not None:
        text += f" Q{_number(vtol)}"
    return text
