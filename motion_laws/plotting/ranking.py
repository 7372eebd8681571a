"""Beyond the paper: robustness of shapers and tuned laws, the recommendation, the band designs."""

from __future__ import annotations

import matplotlib
import matplotlib.figure
import matplotlib.patches
import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from .._validation import ParameterError, check_choice, check_positive
from ._common import (
    YSCALES,
    law_colors,
    law_title,
    new_axes,
    require_columns,
    shaper_title,
)

_X_LABELS = {
    "frequency_ratio": r"frequency ratio $f_{actual} / f_{design}$",
    "damping_ratio": "damping ratio ζ of the actual mode",
}


def plot_robustness(
    table: pd.DataFrame,
    *,
    x: str = "frequency_ratio",
    by: str = "shaper",
    vtol: float | None = None,
    yscale: str = "linear",
    ax: Axes | None = None,
) -> matplotlib.figure.Figure:
    """Residual vibration (%) against a modelling error, for shapers or tuned laws.

    Parameters
    ----------
    table : pandas.DataFrame
        Long format with the ``x`` column, the ``by`` column, optionally the
        other grid column (``damping_ratio`` or ``frequency_ratio``), and either
        ``residual`` as a fraction of the unshaped residual (shapers, from
        :func:`motion_laws.shapers.robustness_map`) or ``residual_relative``,
        the residual over ``|D|`` (laws, from
        :func:`motion_laws.tuning.law_robustness_map`), which is then drawn.
    x : {"frequency_ratio", "damping_ratio"}
        The horizontal axis.
    by : str
        The column naming the curves: ``"shaper"`` (default) or ``"law"``. When
        the default ``"shaper"`` is not a column and ``"law"`` is, ``"law"`` is
        used.
    vtol : float, optional
        Tolerable residual, a fraction in the units of the curves (e.g. 0.05),
        drawn as a horizontal line.
    yscale : {"linear", "log"}
        Scale of the residual axis. ``"log"`` shows a tolerance far below the
        largest residual (a position tolerance of micrometres against residuals
        of millimetres), which a linear axis draws on the x axis; it spans four
        decades below the largest residual, and at least one below ``vtol``.
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Beyond the paper: the insensitivity of input shapers (Singer & Seering;
    Singhose) and of tuned laws to a wrong mode frequency or damping. When the
    table holds several values of the other grid column (at most 4), each gets
    its own line style.
    """
    check_choice("x", x, _X_LABELS)
    check_choice("yscale", yscale, YSCALES)
    if isinstance(table, pd.DataFrame) and by == "shaper" and by not in table.columns and (
        "law" in table.columns
    ):
        by = "law"
    table = require_columns(table, "table", [x, by, "residual"])
    # laws (law_robustness_map): residual in metres, plot it relative to |D|
    value = "residual_relative" if "residual_relative" in table.columns else "residual"
    other = "damping_ratio" if x == "frequency_ratio" else "frequency_ratio"
    levels = sorted(pd.unique(table[other])) if other in table.columns else [None]
    if len(levels) > 4:
        raise ParameterError(
            f"table holds {len(levels)} values of {other}; select at most 4 to plot against {x}"
        )
    styles = ["-", "--", "-.", ":"]
    fig, (axis,) = new_axes(ax, 1, figsize=(7.5, 4.5))
    names = list(pd.unique(table[by]))
    colors = law_colors(names) if by == "law" else {n: f"C{i % 10}" for i, n in enumerate(names)}
    for name in names:
        rows = table[table[by] == name]
        for level, style in zip(levels, styles, strict=False):
            part = rows if level is None else rows[rows[other] == level]
            part = part.sort_values(x)
            label = law_title(name) if by == "law" else shaper_title(name)
            if len(levels) > 1:
                label += f", {'ζ' if other == 'damping_ratio' else 'r'} = {level:g}"
            axis.plot(
                part[x], 100.0 * part[value], color=colors[name], linestyle=style,
                linewidth=1.4, label=label,
            )
    if vtol is not None:
        vtol = float(check_positive("vtol", vtol))
        axis.axhline(
            100.0 * vtol, color="k", linestyle="--", linewidth=1.0,
            label=f"tolerance $V_{{tol}}$ = {100 * vtol:g} %",
        )
    if x == "frequency_ratio":
        axis.axvline(1.0, color="0.6", linewidth=0.8, zorder=0)
    top = float(100.0 * table[value].max())
    if yscale == "log":
        _log_limits(axis, 100.0 * table[value].to_numpy(dtype=float),
                    None if vtol is None else 100.0 * vtol)
    else:
        axis.set_ylim(0.0, max(top, 100.0 * (vtol or 0.0)) * 1.05 or 1.0)
    axis.set_xlim(float(table[x].min()), float(table[x].max()))
    axis.set_xlabel(_X_LABELS[x])
    axis.set_ylabel(
        "residual vibration (% of |D|)" if value == "residual_relative"
        else "residual vibration (% of unshaped)"
    )
    axis.grid(True, alpha=0.3)
    axis.legend(loc="best", fontsize=8, framealpha=0.9, ncols=2)
    what = "shapers" if by == "shaper" else "tuned laws"
    error = "frequency" if x == "frequency_ratio" else "damping"
    axis.set_title(f"Robustness of {what} to a mode-{error} error (beyond the paper)")
    return fig


def _log_limits(axis: Axes, values: np.ndarray, line: float | None = None) -> None:
    """A log axis four decades deep below the largest value, at least a decade below ``line``."""
    axis.set_yscale("log")
    finite = values[np.isfinite(values)]
    positive = finite[finite > 0]
    top = float(positive.max()) if positive.size else 1.0
    if line is not None:
        top = max(top, line)
    floor = max(float(positive.min()) if positive.size else top * 1e-4, top * 1e-4)
    if line is not None:
        floor = min(floor, line / 10.0)
    axis.set_ylim(floor, top * 2.0)


def plot_recommendation(table: pd.DataFrame, ax: Axes | None = None) -> matplotlib.figure.Figure:
    """Move time plus settling time of each candidate, best first.

    Parameters
    ----------
    table : pandas.DataFrame
        The ranking of the tuning module: columns ``candidate`` (str),
        ``duration`` (s), ``settling_time`` (s, from the end of the move until
        the vibration stays within the tolerance) and ``time_to_tolerance``
        (s). An infinite settling time means the tolerance is never reached.
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Stacked horizontal bars (move, then settling), sorted by
    ``time_to_tolerance``, the best on top, each labelled with its total.
    Beyond the paper: the paper's trade-off between move time and vibration
    (§6) read as the single figure a machine shows, the time to be in position.
    """
    table = require_columns(
        table, "table", ["candidate", "duration", "settling_time", "time_to_tolerance"]
    )
    table = table.sort_values("time_to_tolerance", kind="stable").reset_index(drop=True)
    fig, (axis,) = new_axes(ax, 1, figsize=(7.5, 0.5 * len(table) + 1.5))
    y = np.arange(len(table))
    move = table["duration"].to_numpy(dtype=float)
    settle = table["settling_time"].to_numpy(dtype=float)
    total = table["time_to_tolerance"].to_numpy(dtype=float)
    finite = np.isfinite(total) & np.isfinite(settle)
    span = float(np.max(np.where(finite, total, move))) if len(table) else 1.0
    drawn_settle = np.where(np.isfinite(settle), settle, span * 1.1 - move)
    axis.barh(y, move, height=0.6, color="C0", label="move time $T_f$")
    bars = axis.barh(
        y, drawn_settle, left=move, height=0.6, color="C1", label="settling to tolerance",
    )
    for bar, ok in zip(bars, finite, strict=True):
        if not ok:
            bar.set_hatch("//")
            bar.set_alpha(0.5)
    labels = [f"{v * 1e3:.0f} ms" if ok else "never settles" for v, ok in zip(total, finite,
                                                                                 strict=True)]
    axis.bar_label(bars, labels=labels, padding=3, fontsize=8)
    axis.set_yticks(y, [law_title(c) for c in table["candidate"]])
    axis.invert_yaxis()
    axis.set_xlim(0.0, span * 1.35)
    axis.set_xlabel("time from the start of the move (s)")
    axis.set_ylabel("candidate")
    axis.grid(True, axis="x", alpha=0.3)
    # sorted best first: the shortest bars are on top, the upper right corner is free
    axis.legend(loc="upper right", fontsize=8, framealpha=0.9)
    title = "Time to tolerance per candidate (beyond the paper)"
    details = []
    if table.attrs.get("tolerance") is not None:
        details.append(f"tolerance {1e6 * float(table.attrs['tolerance']):g} µm")
    if table.attrs.get("frequency_uncertainty"):
        details.append(
            f"worst case over ±{100 * float(table.attrs['frequency_uncertainty']):g} % frequency"
        )
    axis.set_title(title + ("\n" + ", ".join(details) if details else ""), fontsize=10)
    return fig



# --------------------------------------------------------------------------- band comparison
def plot_band_comparison(
    table: pd.DataFrame, *, time: str = "time_to_tolerance", ax: Axes | None = None
) -> matplotlib.figure.Figure:
    """Time of each candidate against the width of the frequency band.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`motion_laws.optimal.band_comparison`: columns ``band_width``,
        ``candidate``, ``kind``, ``duration`` and ``time_to_tolerance`` (s).
    time : {"time_to_tolerance", "duration"}
        The time drawn: until the load stays within the tolerance over the whole
        band (infinite times, a candidate that never settles, are left out), or the
        move alone.
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Beyond the paper: the minimum-time vibration-free move (a thick black line)
    against the tuning rules and the shaped laws, all under the same limits.
    """
    check_choice("time", time, ("time_to_tolerance", "duration"))
    table = require_columns(table, "table", ["band_width", "candidate", "kind", time])
    fig, (axis,) = new_axes(ax, 1, figsize=(7.5, 4.5))
    names = list(dict.fromkeys(table["candidate"]))
    colors = law_colors(names)
    for name in names:
        rows = table[table["candidate"] == name].sort_values("band_width")
        width = 100 * rows["band_width"].to_numpy(dtype=float)
        value = rows[time].to_numpy(dtype=float)
        finite = np.isfinite(value)
        if not finite.any():
            continue
        optimal = bool((rows["kind"] == "optimal").any())
        axis.plot(width[finite], 1e3 * value[finite], marker="o", markersize=3,
                  color="black" if optimal else colors[name], lw=2.5 if optimal else 1.2,
                  label=law_title(name), zorder=3 if optimal else 2)
    axis.set_xlabel("band width (% of the frequency)")
    label = "time to tolerance" if time == "time_to_tolerance" else "move time"
    axis.set_ylabel(f"{label} (ms)")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize=7, ncol=2, loc="upper left")
    details = ""
    if table.attrs.get("tolerance") is not None:
        details = f"\ntolerance {1e6 * float(table.attrs['tolerance']):g} µm over the band"
    axis.set_title(f"Fastest vibration-free move against the band width{details}", fontsize=10)
    return fig
