"""The frequency domain and identification: spectra, the axis's Bode diagram, fitted modes."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib
import matplotlib.figure
import matplotlib.patches
import numpy as np
from matplotlib.axes import Axes

from .._validation import ParameterError, check_choice, check_positive
from ..law import DERIVATIVE_NAMES, Law
from ._common import (
    law_colors,
    law_title,
    new_axes,
)


def plot_spectrum(
    laws: Mapping[str, Law],
    *,
    order: int = 2,
    frequency: object = None,
    mode: object = None,
    frequency_uncertainty: float | None = None,
    units: str = "m",
    ax: Axes | None = None,
) -> matplotlib.figure.Figure:
    """Magnitude spectra of laws' derivative in dB against frequency (log axis).

    Parameters
    ----------
    laws : mapping of str to Law
        The laws, by label.
    order : int
        Derivative order 0..4 (default 2: the acceleration, the mode's excitation).
    frequency : array_like, optional
        Frequencies (Hz), > 0. Default: 2000 points, logarithmic, from 0.1 to 1000
        over the longest move (or around the mode, if given).
    mode : FlexibleMode or TwoMassAxis, optional
        A mode to mark: a vertical line at its frequency.
    frequency_uncertainty : float, optional
        ``u`` in [0, 1): the band ``[f (1 - u), f (1 + u)]`` around the mode is
        shaded (needs ``mode``).
    units : {"m", "mm"}
        Length unit of the levels: dB re 1 m s^(1-order) (default) or re 1 mm
        s^(1-order), 60 dB higher.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    ``20 log10 |F_order(j 2 pi f)|`` (:func:`motion_laws.frequency.spectrum`,
    in dB relative to 1 unit of the derivative times s). The paper's reading: a law whose
    spectrum is low at the mode's frequency leaves little vibration there,
    since the undamped residual is ``|A(j omega)| / omega``.
    """
    from .. import frequency as freq
    from ..axis import mode_of
    from ..law import check_order

    if not isinstance(laws, Mapping) or not laws:
        raise ParameterError(f"laws must be a non-empty mapping of names to laws, got {laws!r}")
    order = check_order(order)
    check_choice("units", units, ("m", "mm"))
    scale = 1e3 if units == "mm" else 1.0
    if mode is not None:
        mode = mode_of(mode)
    if frequency_uncertainty is not None:
        if mode is None:
            raise ParameterError("frequency_uncertainty needs a mode")
        if not 0.0 <= float(frequency_uncertainty) < 1.0:
            raise ParameterError(
                f"frequency_uncertainty must be in [0, 1), got {frequency_uncertainty!r}"
            )
    if frequency is None:
        longest = max(law.duration for law in laws.values())
        low, high = 0.1 / longest, 1000.0 / longest
        if mode is not None:
            low, high = min(low, mode.frequency / 100.0), max(high, mode.frequency * 100.0)
        frequency = np.geomspace(low, high, 2000)
    f = np.asarray(check_positive("frequency", frequency), dtype=float).ravel()
    fig, (axis,) = new_axes(ax, 1, figsize=(7.0, 4.2))
    colors = law_colors(list(laws))
    for name, law in laws.items():
        magnitude = scale * np.abs(np.asarray(freq.spectrum(law, f, order=order)))
        with np.errstate(divide="ignore"):
            axis.semilogx(f, 20.0 * np.log10(magnitude), color=colors[name],
                          label=law_title(name))
    if mode is not None:
        axis.axvline(mode.frequency, color="k", linestyle="--", linewidth=1.0,
                     label=f"mode {mode.frequency:g} Hz")
        if frequency_uncertainty:
            u = float(frequency_uncertainty)
            axis.axvspan(mode.frequency * (1 - u), mode.frequency * (1 + u), color="0.85",
                         zorder=0, label=f"mode ± {100 * u:g} %")
    top = axis.get_ylim()[1]
    axis.set_ylim(max(axis.get_ylim()[0], top - 240.0), top)
    axis.set_xlabel("frequency (Hz)")
    unit = ("m·s", "m", "m/s", "m/s²", "m/s³")[order]
    unit = "m" + unit if units == "mm" else unit
    axis.set_ylabel(f"|{DERIVATIVE_NAMES[order]} spectrum| (dB re 1 {unit})")
    axis.set_title(f"Spectra of the {DERIVATIVE_NAMES[order]}")
    axis.grid(True, which="both", alpha=0.3)
    axis.legend(fontsize=8)
    return fig


def plot_axis_bode(
    system: object, frequency: object = None, *, ax: Sequence[Axes] | None = None
) -> matplotlib.figure.Figure:
    """Bode diagram of the axis (load position, error, motor side) with the mode marked.

    Parameters
    ----------
    system : FlexibleMode or TwoMassAxis
        The axis; its ``frequency_response`` is drawn by
        :func:`control.bode_plot`, one curve per output.
    frequency : array_like, optional
        Frequencies (Hz), > 0; default 1000 points from ``f_n/100`` to ``100 f_n``.
    ax : sequence of two matplotlib Axes, optional
        Magnitude and phase axes; a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import control

    from ..axis import FlexibleMode, TwoMassAxis

    if not isinstance(system, (FlexibleMode, TwoMassAxis)):
        raise ParameterError(
            f"system must be a FlexibleMode or a TwoMassAxis, got {type(system).__name__}"
        )
    mode = system if isinstance(system, FlexibleMode) else system.mode
    if frequency is None:
        frequency = np.geomspace(mode.frequency / 100.0, mode.frequency * 100.0, 1000)
    response = system.frequency_response(frequency)
    fig, axes = new_axes(ax, 2, figsize=(7.0, 6.0), sharex=True)
    control.bode_plot(response, ax=np.array(axes).reshape(2, 1), overlay_outputs=True,
                      Hz=True, dB=True, title=f"Axis with its mode at {mode.frequency:g} Hz")
    for axis in axes:
        axis.axvline(mode.frequency, color="k", linestyle="--", linewidth=1.0)
    axes[0].annotate(f"mode {mode.frequency:g} Hz, ζ = {mode.damping_ratio:g}",
                     xy=(mode.frequency, 0.02), xycoords=("data", "axes fraction"),
                     xytext=(4, 4), textcoords="offset points", fontsize=8)
    return fig



# --------------------------------------------------------------------------- identification


def _mark_modes(axis: Axes, modes: Sequence[object]) -> None:
    """Each identified mode: a dashed line at its frequency, its 95 % interval shaded."""
    for k, mode in enumerate(modes):
        frequency = float(mode.frequency)  # type: ignore[attr-defined]
        low, high = mode.frequency_interval  # type: ignore[attr-defined]
        zeta = float(mode.damping_ratio)  # type: ignore[attr-defined]
        resolved = bool(mode.damping_resolved)  # type: ignore[attr-defined]
        label = f"mode {k + 1}: {frequency:.4g} Hz, ζ = {zeta:.3g}" + (
            "" if resolved else " (not resolved)")
        axis.axvspan(low, high, color=f"C{k + 2}", alpha=0.2, linewidth=0)
        axis.axvline(frequency, color=f"C{k + 2}", linestyle="--", linewidth=1.0, label=label)


def plot_identification(result: object, *, ax: Sequence[Axes] | None = None
                        ) -> matplotlib.figure.Figure:
    """An identification's fit: data and model, and the spectrum with the modes marked.

    Parameters
    ----------
    result : motion_laws.identify.Identification
        The result to draw.
    ax : sequence of two Axes, optional
        Time-domain fits: top, data and model against time; bottom, their
        spectra (Welch) with the identified modes marked (dashed, 95 %
        frequency interval shaded). Spectral fits: top, data and model (a PSD
        on a logarithmic scale, or the magnitude of a frequency response) with
        the modes marked; bottom, the residual (the log ratio of a PSD, or the
        phases of a response). A new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from scipy import signal

    from ..identify import Identification

    if not isinstance(result, Identification):
        raise ParameterError(
            f"result must be a motion_laws.identify.Identification, got {type(result).__name__}"
        )
    fig, (top, bottom) = new_axes(ax, 2, figsize=(9.0, 6.5))
    data = result.to_pandas()
    title = f"{result.method.replace('_', ' ')}: explained variance {result.explained_variance:.4f}"
    if "time" in data:
        t = data["time"].to_numpy()
        top.plot(t, data["data"], color="0.55", linewidth=0.8, label="data")
        top.plot(t, data["model"], color="C0", linewidth=1.2, label="model")
        top.set_xlabel("time (s)")
        top.set_ylabel("signal")
        dt = (t[-1] - t[0]) / (t.size - 1)
        nperseg = int(min(t.size, max(256, t.size // 4)))
        for column, color, name in (("data", "0.55", "data"), ("model", "C0", "model")):
            f, p = signal.welch(data[column].to_numpy() - data[column].mean(), fs=1.0 / dt,
                                nperseg=nperseg)
            bottom.semilogy(f[1:], p[1:], color=color, linewidth=1.0, label=name)
        bottom.set_ylabel("power spectral density")
        highest = max(float(m.frequency) for m in result.modes)
        bottom.set_xlim(0.0, min(0.5 / dt, 4.0 * highest))
    elif np.iscomplexobj(data["data"].to_numpy()):
        f = data["frequency"].to_numpy()
        top.semilogy(f, np.abs(data["data"]), color="0.55", linewidth=0.9, label="data")
        top.semilogy(f, np.abs(data["model"]), color="C0", linewidth=1.2, label="model")
        top.set_ylabel("|H|")
        top.set_xlabel("frequency (Hz)")
        bottom.plot(f, np.degrees(np.angle(data["data"])), color="0.55", linewidth=0.9,
                    label="data")
        bottom.plot(f, np.degrees(np.angle(data["model"])), color="C0", linewidth=1.2,
                    label="model")
        bottom.set_ylabel("phase (°)")
    else:
        f = data["frequency"].to_numpy()
        top.semilogy(f, data["data"], color="0.55", linewidth=0.9, label="data")
        top.semilogy(f, data["model"], color="C0", linewidth=1.2, label="model")
        top.set_ylabel("power spectral density")
        top.set_xlabel("frequency (Hz)")
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.log(data["data"].to_numpy() / data["model"].to_numpy())
        bottom.plot(f, ratio, color="C1", linewidth=0.9, label="log(data / model)")
        bottom.axhline(0.0, color="0.6", linewidth=0.6, zorder=0)
        bottom.set_ylabel("residual, log(data / model)")
    target = bottom if "time" in data else top
    _mark_modes(target, result.modes)
    if "time" not in data:
        _mark_modes(bottom, result.modes)
    bottom.set_xlabel("frequency (Hz)")
    for axis in (top, bottom):
        axis.grid(True, alpha=0.3)
        axis.legend(loc="upper right", fontsize=8, framealpha=0.9)
    top.set_title(title, fontsize=10)
    return fig
