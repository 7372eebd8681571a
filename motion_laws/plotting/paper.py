"""The paper's figures: profiles, vibration graphs, indices, Table 1, the bench response."""

from __future__ import annotations

import math
import textwrap
from collections.abc import Mapping, Sequence
from typing import Any, Literal

import matplotlib
import matplotlib.figure
import matplotlib.patches
import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.container import BarContainer
from matplotlib.lines import Line2D

from .._validation import ParameterError, check_choice, check_positive
from ..law import DERIVATIVE_NAMES, MAX_ORDER, Law
from ..laws import LAWS, REFERENCE_LAW
from ._common import (
    YSCALES,
    law_colors,
    law_title,
    new_axes,
    require_columns,
)

#: SI unit of each derivative of the position, by order.
_UNITS = ("m", "m/s", "m/s²", "m/s³", "m/s⁴")
#: Symbol of each derivative, by order, for the normalised labels.
_SYMBOLS = ("x", "v", "a", "j", "s")
#: Samples per law and per profile panel.
_PROFILE_SAMPLES = 1200
#: Paper figures of the vibration graphs, by the family of the laws compared.
_GRAPH_FIGURES = {"harmonic": "Fig. 6", "polynomial": "Fig. 8", "bang-bang": "Fig. 10"}
_QUANTITY_LABELS = {
    "residual": "residual vibration",
    "during_motion": "vibration during the move",
    "peak_error": "peak tracking error",
}
_QUANTITY_STYLES: dict[str, Literal["-", "--", ":"]] = {
    "residual": "-", "during_motion": "--", "peak_error": ":"
}
_ANALYTIC = ("bang_bang",)
_INDEX_LABELS = {
    "i_vib": "$I_{vib}$ (in-move vibration)",
    "i_vibres": "$I_{vibres}$ (residual vibration)",
    "time_increase_no_v_max": "move-time increase (no $V_m$)",
}
_FAMILY_COLORS = {"bang-bang": "C0", "harmonic": "C1", "polynomial": "C2"}


# --------------------------------------------------------------------------- profiles


def _profile_samples(law: Law, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Instants and values of one derivative, with both one-sided limits at each break.

    Each segment is sampled up to just before its end, so a step of the
    derivative is drawn as a vertical edge; the law is at rest before ``0`` and
    holds its final state from ``T_f`` on, so the steps at both ends show too.
    """
    duration = law.duration
    if law.n_segments == 0 or duration == 0.0:
        return np.array([0.0]), np.array([law.final_state(order)])
    pieces = []
    lengths = np.diff(law.breaks)
    for start, length in zip(law.breaks[:-1], lengths, strict=True):
        if length <= 0.0:
            continue
        count = max(3, math.ceil(_PROFILE_SAMPLES * length / duration))
        end = np.nextafter(start + length, start)
        pieces.append(np.linspace(start, end, count))
    t = np.concatenate(pieces)
    values = law.evaluate(t, order)
    t = np.concatenate([[0.0], t, [duration]])
    values = np.concatenate([[0.0], values, [law.final_state(order)]])
    return t, values


def _jumps(law: Law, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Instants and signed heights of the steps of the derivative ``order`` (ends included)."""
    times, step = law.jumps(order)
    big = np.abs(step) > 1e-9 * max(float(np.max(np.abs(step))), 1e-300)
    return times[big], step[big]


def _draw_dirac(
    axis: Axes,
    laws: Mapping[str, Law],
    dirac: Mapping[str, tuple[np.ndarray, np.ndarray]],
    colors: Mapping[str, str],
    normalized: bool,
) -> None:
    """Arrows (not to scale) for the Dirac impulses of a derivative, and their legend."""
    low, high = axis.get_ylim()
    for name, (times, steps) in dirac.items():
        scale = laws[name].duration if normalized else 1.0
        for t, step in zip(times, steps, strict=True):
            tip = 0.8 * (high if step > 0 else low)
            axis.annotate(
                "", xy=(t / scale, tip), xytext=(t / scale, 0.0),
                arrowprops={"arrowstyle": "-|>", "color": colors[name], "linewidth": 1.2},
                zorder=3, annotation_clip=False,
            )
    handle = Line2D(
        [], [], color="0.3", marker=r"$\uparrow$", markersize=9, linestyle="none",
        label="Dirac impulse (not to scale):\n" + ", ".join(law_title(n) for n in dirac),
    )
    axis.legend(handles=[handle], loc="lower left", fontsize=7, framealpha=0.9)


def plot_profiles(
    laws: Mapping[str, Law],
    *,
    orders: Sequence[int] = (0, 1, 2, 3),
    normalized: bool = True,
    ax: object = None,
) -> matplotlib.figure.Figure:
    """Position, velocity, acceleration, jerk of motion laws, one panel per order.

    Parameters
    ----------
    laws : mapping of str to Law
        The laws to compare, by name (registry names get their title and a
        fixed colour).
    orders : sequence of int
        Derivative orders to draw, one panel each, top to bottom (0 position,
        1 velocity, 2 acceleration, 3 jerk, 4 snap).
    normalized : bool
        ``True`` (the paper's convention): time ``t / T_f`` of each law, and each
        derivative of each law divided by that law's own largest ``|value|``, so
        the shapes are compared at equal duration and equal peak. ``False``: SI
        units, time in seconds.
    ax : Axes or sequence of Axes, optional
        One Axes per order; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Paper Fig. 3 (bang-bang laws), 5 (harmonic), 7 (polynomial), 9 (all).
    Where a derivative jumps (the acceleration of the bang-bang law, the jerk of
    the jerk-limited law), the next order holds Dirac impulses: only its regular
    part is drawn, and each impulse is marked by an arrow (not to scale) at the
    step, pointing the way the lower derivative jumps.
    """
    if not isinstance(laws, Mapping) or not laws:
        raise ParameterError("laws must be a non-empty mapping of name to Law")
    for name, law in laws.items():
        if not isinstance(law, Law):
            raise ParameterError(f"laws[{name!r}] must be a motion_laws.Law, got {law!r}")
    orders = list(orders)
    if not orders:
        raise ParameterError("orders must name at least one derivative order")
    for order in orders:
        if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or not (
            0 <= order <= MAX_ORDER
        ):
            raise ParameterError(f"orders must be integers in 0..{MAX_ORDER}, got {order!r}")
    fig, axes = new_axes(ax, len(orders), figsize=(7.5, 2.1 * len(orders) + 0.6), sharex=True)
    colors = law_colors(list(laws))
    samples = {
        name: {order: _profile_samples(law, order) for order in orders}
        for name, law in laws.items()
    }
    end = max(law.duration for law in laws.values())
    for axis, order in zip(axes, orders, strict=True):
        dirac = {}
        for name, law in laws.items():
            t, values = samples[name][order]
            scale = (float(np.max(np.abs(values))) or 1.0) if normalized else 1.0
            if normalized and law.duration > 0:
                t = t / law.duration
            elif not normalized and law.duration < end:  # at rest until the longest law ends
                t, values = np.append(t, end), np.append(values, values[-1])
            axis.plot(t, values / scale, color=colors[name], label=law_title(name), linewidth=1.4)
            if order >= 1 and math.isinf(law.peaks[order]):
                dirac[name] = _jumps(law, order - 1)
        quantity = DERIVATIVE_NAMES[order]
        if normalized:
            symbol = _SYMBOLS[order]
            axis.set_ylabel(f"{quantity}\n{symbol} / max|{symbol}| of each law")
        else:
            axis.set_ylabel(f"{quantity} ({_UNITS[order]})")
        axis.axhline(0.0, color="0.6", linewidth=0.6, zorder=0)
        axis.grid(True, alpha=0.3)
        if dirac:
            _draw_dirac(axis, laws, dirac, colors, normalized)
        axes[-1].set_xlabel("normalised time $t / T_f$" if normalized else "time (s)")
    if normalized:
        axes[-1].set_xlim(0.0, 1.0)
    first = axes[0]
    kind = "each law over its own $T_f$ and peak" if normalized else "SI units"
    first.set_title(f"Motion-law profiles, {kind} (cf. paper Fig. 3, 5, 7, 9)")
    # position S-curves leave the lower right corner empty; velocity etc. vary
    legend_axis = axes[orders.index(0)] if 0 in orders else first
    legend_axis.legend(
        loc="lower right" if 0 in orders else "best", fontsize=8, framealpha=0.9
    )
    return fig



# --------------------------------------------------------------------------- vibration graphs


def _graph_figure(laws: Sequence[str], n_zeta: int) -> str:
    """Which of the paper's figures a vibration graph corresponds to."""
    if n_zeta > 1:
        return "paper Fig. 11"
    others = [name for name in laws if name != REFERENCE_LAW]
    if not others:
        return "paper Fig. 4" if laws else "cf. paper Fig. 4-11"
    families = {LAWS[name].family for name in others if name in LAWS}
    if len(families) == 1 and len(others) == sum(name in LAWS for name in others):
        return "paper " + _GRAPH_FIGURES[families.pop()]
    return "cf. paper Fig. 4, 6, 8, 10"


def plot_vibration_graph(
    graphs: pd.DataFrame,
    *,
    quantity: str = "both",
    analytic: str | None = None,
    yscale: str = "linear",
    ax: Axes | None = None,
) -> matplotlib.figure.Figure:
    """Vibration graph: vibration against ``tau = T_f / T_n``, normalised by ``|D|``.

    Parameters
    ----------
    graphs : pandas.DataFrame
        From :func:`motion_laws.vibration_graphs` (with a ``law`` column) or
        :func:`motion_laws.vibration_graph` (one law, no ``law`` column):
        columns ``tau``, ``damping_ratio``, ``residual`` and, for the in-move quantities,
        ``during_motion`` and ``peak_error``.
    quantity : {"both", "residual", "during_motion", "peak_error"}
        What to draw; ``"both"`` draws the residual solid and the vibration
        during the move dashed, in the same colour.
    analytic : {"bang_bang"}, optional
        Overlay the paper's closed forms for bang-bang acceleration at
        ``zeta = 0``: residual ``sinc^2(pi tau / 2)`` and the bound
        ``3 / (pi tau)^2`` of the vibration during the move (eqs. 7-9).
    yscale : {"linear", "log"}
        Scale of the vibration axis. Beyond ``tau`` of about 3 the vibration
        falls as a power of ``tau`` and a linear axis shows it as zero; the log
        axis spans five decades below the largest value (the residual's zeros
        are notches reaching down out of view).
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    One curve per law and, when ``graphs`` holds several damping ratios, per
    ``(law, zeta)`` (paper Fig. 11). The title names the paper's figure from
    the families of the laws drawn: Fig. 4 (bang-bang acceleration), 6
    (harmonic), 8 (polynomial), 10 (bang-bang family), 11 (damped).
    """
    check_choice("quantity", quantity, ("both", *_QUANTITY_LABELS))
    check_choice("yscale", yscale, YSCALES)
    if analytic is not None:
        check_choice("analytic", analytic, _ANALYTIC)
        if quantity == "peak_error":
            raise ParameterError(
                "analytic curves exist for quantity 'residual', 'during_motion' or 'both', "
                "not 'peak_error'"
            )
    quantities = ["residual", "during_motion"] if quantity == "both" else [quantity]
    graphs = require_columns(graphs, "graphs", ["tau", "damping_ratio", *quantities])
    has_law = "law" in graphs.columns
    n_curves = (graphs["law"].nunique() if has_law else 1) * graphs["damping_ratio"].nunique()
    fig, (axis,) = new_axes(ax, 1, figsize=(9.0 if n_curves > 4 else 7.5, 4.5))
    laws = list(pd.unique(graphs["law"])) if has_law else [""]
    zetas = sorted(pd.unique(graphs["damping_ratio"]))
    colors = law_colors([name for name in laws if name])
    groups: list[tuple[str, float, str, str]] = []  # (law, zeta, label, colour)
    for i, (name, zeta) in enumerate((n, z) for n in laws for z in zetas):
        parts = [law_title(name)] if name else []
        if len(zetas) > 1:
            parts.append(f"ζ = {zeta:g}")
        label = ", ".join(parts) or ("bang-bang acceleration" if analytic else "computed")
        if len(zetas) > 1:
            color = f"C{i % 10}"
        else:
            color = colors.get(name, "C0")
        groups.append((name, zeta, label, color))
    for name, zeta, label, color in groups:
        rows = graphs[graphs["damping_ratio"] == zeta]
        if has_law:
            rows = rows[rows["law"] == name]
        rows = rows.sort_values("tau")
        for k, q in enumerate(quantities):
            axis.plot(
                rows["tau"], rows[q], color=color,
                linestyle=_QUANTITY_STYLES[q] if len(quantities) > 1 else "-",
                linewidth=1.4, label=label if k == 0 else None,
            )
    if analytic == "bang_bang":
        tau = np.linspace(float(graphs["tau"].min()), float(graphs["tau"].max()), 2000)
        if "residual" in quantities:
            axis.plot(
                tau, np.sinc(tau / 2.0) ** 2, color="k", linestyle=(0, (1, 1.5)),
                linewidth=1.0, label=r"analytic: $\mathrm{sinc}^2(\pi\tau/2)$",
            )
        if "during_motion" in quantities:
            axis.plot(
                tau, 3.0 / (np.pi * tau) ** 2, color="k", linestyle=(0, (4, 2, 1, 2)),
                linewidth=1.0, label=r"analytic bound: $3/(\pi\tau)^2$",
            )
    values = np.concatenate([graphs[q].to_numpy(dtype=float) for q in quantities])
    top = float(np.nanmax(values)) if values.size else 1.0
    if yscale == "log":
        axis.set_yscale("log")
        positive = values[values > 0]
        floor = max(float(positive.min()) if positive.size else 1e-6, top * 1e-5)
        axis.set_ylim(floor, top * 2.0)
    else:
        axis.set_ylim(0.0, top * 1.05 if top > 0 else 1.0)
    axis.set_xlim(float(graphs["tau"].min()), float(graphs["tau"].max()))
    axis.set_xlabel(r"$\tau = T_f / T_n$ (move time / mode period)")
    if quantity == "both":
        axis.set_ylabel("vibration amplitude / |D|")
    else:
        axis.set_ylabel(f"{_QUANTITY_LABELS[quantity]} / |D|")
    axis.grid(True, alpha=0.3)
    outside = len(groups) > 4  # many curves: keep the legends off the data
    legend = axis.legend(
        loc="upper left" if outside else "upper right", fontsize=8, framealpha=0.9,
        bbox_to_anchor=(1.01, 1.0) if outside else None,
    )
    if len(quantities) > 1:
        axis.add_artist(legend)
        styles = [
            Line2D([], [], color="0.3", linestyle=_QUANTITY_STYLES[q], label=_QUANTITY_LABELS[q])
            for q in quantities
        ]
        axis.legend(
            handles=styles, loc="lower left" if outside else "upper center", fontsize=8,
            framealpha=0.9, bbox_to_anchor=(1.01, 0.0) if outside else None,
        )
    what = _QUANTITY_LABELS[quantity] if quantity != "both" else "residual and in-move vibration"
    named = [n for n in laws if n] or ([REFERENCE_LAW] if analytic else [])
    axis.set_title(f"Vibration graph: {what} ({_graph_figure(named, len(zetas))})")
    return fig



# --------------------------------------------------------------------------- indices, Table 1


def _window(table: pd.DataFrame) -> str:
    if "tau_min" in table.columns and "tau_max" in table.columns:
        lo, hi = float(table["tau_min"].iloc[0]), float(table["tau_max"].iloc[0])
    elif "tau_window" in table.attrs:
        lo, hi = table.attrs["tau_window"]
    else:
        return ""
    text = rf"$\tau \in [{lo:g}, {hi:g}]$"
    if "damping_ratio" in table.columns:
        text += f", ζ = {float(table['damping_ratio'].iloc[0]):g}"
    return text


def _bar_labels(axis: Axes, container: BarContainer, values: np.ndarray, fmt: str) -> None:
    axis.bar_label(
        container, labels=[fmt.format(v) for v in values], padding=2, fontsize=7
    )


def plot_performance_indices(
    table: pd.DataFrame, ax: Axes | None = None
) -> matplotlib.figure.Figure:
    """Grouped bars of ``I_vib``, ``I_vibres`` and the move-time increase of each law.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`motion_laws.performance_indices`: columns ``law``, ``i_vib``,
        ``i_vibres``, ``time_increase_no_v_max`` and the window ``tau_min``,
        ``tau_max`` (and ``zeta``), printed in the title.
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Paper Fig. 12, eq. 24: ``I = 1 - area(graph) / area(reference graph)`` over
    the window, in percent (100 % = no vibration, 0 % = as much as bang-bang
    acceleration); the move-time increase is ``T_f / T_f,ref - 1`` in percent.
    """
    columns = list(_INDEX_LABELS)
    table = require_columns(table, "table", ["law", *columns])
    fig, (axis,) = new_axes(ax, 1, figsize=(7.5, 0.65 * len(table) + 1.6))
    names = list(table["law"])
    y = np.arange(len(names))
    height = 0.8 / len(columns)
    for k, column in enumerate(columns):
        values = 100.0 * table[column].to_numpy(dtype=float)
        bars = axis.barh(
            y + (k - (len(columns) - 1) / 2) * height, values, height=height,
            color=f"C{k}", label=_INDEX_LABELS[column],
        )
        _bar_labels(axis, bars, values, "{:.0f} %")
    axis.set_yticks(y, [law_title(n) for n in names])
    axis.invert_yaxis()
    axis.axvline(0.0, color="0.4", linewidth=0.8)
    axis.set_xlabel("index or increase (%)")
    axis.set_ylabel("law")
    low = min(0.0, float(100 * table[columns].to_numpy(dtype=float).min()))
    high = float(100 * table[columns].to_numpy(dtype=float).max())
    axis.set_xlim(low * 1.15 - 2, max(high, 1.0) * 1.15 + 2)
    axis.grid(True, axis="x", alpha=0.3)
    axis.legend(loc="lower right", fontsize=8, framealpha=0.9)
    window = _window(table)
    axis.set_title(
        "Performance indices (paper Fig. 12, eq. 24)" + (f" over {window}" if window else "")
    )
    return fig


def plot_move_time_increase(
    table: pd.DataFrame, ax: Axes | None = None
) -> matplotlib.figure.Figure:
    """Table 1: each law's move time over bang-bang acceleration, as horizontal bars.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`motion_laws.move_time_increase` (columns ``law``,
        ``increase`` and optionally ``note``), or any table with ``law`` and
        ``time_increase_no_v_max`` (:func:`motion_laws.performance_indices`).
        Increases are fractions.
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Each bar is labelled with its percentage (and the table's note, e.g. "upper
    bound" for the jerk- and snap-limited laws at their smallest useful limits);
    bars are coloured by family (bang-bang, harmonic, polynomial).
    """
    if isinstance(table, pd.DataFrame) and "increase" not in table.columns:
        column = "time_increase_no_v_max"
    else:
        column = "increase"
    table = require_columns(table, "table", ["law", column])
    fig, (axis,) = new_axes(ax, 1, figsize=(7.5, 0.55 * len(table) + 1.4))
    names = list(table["law"])
    values = 100.0 * table[column].to_numpy(dtype=float)
    families = [LAWS[n].family if n in LAWS else "other" for n in names]
    colors = [_FAMILY_COLORS.get(f, "C7") for f in families]
    y = np.arange(len(names))
    bars = axis.barh(y, values, color=colors, height=0.6)
    notes = table["note"].fillna("") if "note" in table.columns else [""] * len(names)
    labels = [
        "reference" if name == REFERENCE_LAW and value == 0 else f"+{value:.1f} %"
        for name, value in zip(names, values, strict=True)
    ]
    axis.bar_label(bars, labels=labels, padding=3, fontsize=8)
    ticks = [
        law_title(n) + ("\n" + textwrap.fill(f"({note})", 24) if note else "")
        for n, note in zip(names, notes, strict=True)
    ]
    axis.set_yticks(y, ticks, fontsize=8)
    axis.invert_yaxis()
    axis.set_xlim(0.0, max(float(values.max()), 1.0) * 1.25)
    axis.set_xlabel("move-time increase over bang-bang acceleration (%)")
    axis.set_ylabel("law")
    axis.grid(True, axis="x", alpha=0.3)
    seen = dict.fromkeys(families)
    axis.legend(
        handles=[
            matplotlib.patches.Patch(color=_FAMILY_COLORS.get(f, "C7"), label=f"{f} laws")
            for f in seen
        ],
        loc="upper right", fontsize=8, framealpha=0.9,  # the reference bar (0 %) is on top
    )
    axis.set_title("Move-time increase, equal $D$ and $A_m$ (paper Table 1)")
    return fig



# --------------------------------------------------------------------------- bench response


def _output(response: Any, label: str) -> tuple[np.ndarray, np.ndarray]:
    """Time and one named output of a :class:`control.TimeResponseData`."""
    try:
        labels = list(response.output_labels)
        time = np.asarray(response.time, dtype=float)
        outputs = np.asarray(response.outputs, dtype=float)
    except AttributeError:
        raise ParameterError(
            f"responses must hold control.TimeResponseData values, got {type(response).__name__}"
        ) from None
    if label not in labels:
        raise ParameterError(f"response has no {label!r} output; outputs are {labels}")
    outputs = outputs.reshape(len(labels), -1) if outputs.ndim < 2 else outputs
    return time, outputs[labels.index(label)].reshape(-1)


def _end_of_move(response: object, time: np.ndarray) -> float:
    """``T_f`` read off the input: the first instant from which ``x_ref`` stays put."""
    inputs = np.asarray(getattr(response, "inputs", None), dtype=float).reshape(-1)
    if inputs.size != time.size:
        return float(time[-1])
    moving = np.flatnonzero(np.abs(inputs - inputs[-1]) > 1e-12 * max(abs(inputs[-1]), 1e-300))
    return float(time[moving[-1] + 1]) if moving.size else float(time[0])


def plot_bench_response(
    responses: Mapping[str, object],
    *,
    law_durations: Mapping[str, float] | None = None,
    ax: Sequence[Axes] | None = None,
) -> matplotlib.figure.Figure:
    """Tracking error of a move and the residual vibration after it, law by law.

    Parameters
    ----------
    responses : mapping of str to control.TimeResponseData
        From :func:`motion_laws.simulate`, by law name; the ``error`` output
        (m) is drawn in millimetres.
    law_durations : mapping of str to float, optional
        Each law's ``T_f`` (s), marked on the top panel and used as the start
        of the residual. By default ``T_f`` is read off the response's input:
        the first instant from which ``x_ref`` no longer changes.
    ax : sequence of two Axes, optional
        Top: the error over time during the move; bottom: the error against
        the time elapsed since the end of the move. A new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Paper Fig. 14 (the bench move of 200 mm). Residual traces are aligned on
    their own ``T_f`` so their amplitudes and decay compare directly.
    """
    if not isinstance(responses, Mapping) or not responses:
        raise ParameterError("responses must be a non-empty mapping of name to TimeResponseData")
    if law_durations is not None:
        missing = [name for name in responses if name not in law_durations]
        if missing:
            raise ParameterError(f"law_durations lacks the law(s) {', '.join(map(repr, missing))}")
    fig, (top, bottom) = new_axes(ax, 2, figsize=(9.0, 6.5))
    colors = law_colors(list(responses))
    ends = {}
    for name, response in responses.items():
        time, error = _output(response, "error")
        if law_durations is not None:
            end = float(check_positive(f"law_durations[{name!r}]", law_durations[name]))
        else:
            end = _end_of_move(response, time)
        ends[name] = end
        during = time <= end
        after = time >= end
        label = f"{law_title(name)} ($T_f$ = {1e3 * end:.0f} ms)"
        top.plot(time[during], 1e3 * error[during], color=colors[name], linewidth=1.3, label=label)
        top.axvline(end, color=colors[name], linestyle=":", linewidth=1.0)
        bottom.plot(time[after] - end, 1e3 * error[after], color=colors[name], linewidth=1.1)
    top.set_xlim(0.0, max(ends.values()) * 1.02)
    top.set_xlabel("time (s); dotted lines: end of each move $T_f$")
    top.set_ylabel("tracking error (mm)")
    top.set_title("Bench move: tracking error during the move (paper Fig. 14)")
    top.legend(
        loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
        title="law (same colours below)", title_fontsize=8,
    )
    top.grid(True, alpha=0.3)
    top.axhline(0.0, color="0.6", linewidth=0.6, zorder=0)
    bottom.set_xlim(left=0.0)
    bottom.set_xlabel("time after the end of the move, $t - T_f$ (s)")
    bottom.set_ylabel("residual vibration (mm)")
    bottom.set_title("Residual vibration after the move (paper Fig. 14)")
    bottom.grid(True, alpha=0.3)
    bottom.axhline(0.0, color="0.6", linewidth=0.6, zorder=0)
    return fig
