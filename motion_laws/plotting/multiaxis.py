"""Multi-axis moves: the path in the plane and the contour error."""

from __future__ import annotations

from typing import Any

import matplotlib
import matplotlib.figure
import matplotlib.patches
import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from .._validation import ParameterError, check_choice, check_positive
from ._common import (
    law_title,
    new_axes,
    require_columns,
)


def plot_move(
    move: Any, *, ax: Axes | None = None, magnify: float | None = None, units: str = "m"
) -> matplotlib.figure.Figure:
    """The move in the plane of its first two axes, with the load's path.

    Parameters
    ----------
    move : motion_laws.multiaxis.Move
        The move.
    ax : Axes, optional
        Where to draw; a new figure when omitted.
    magnify : float, optional
        Factor applied to the load's distance from the line (its position along
        the line is kept), > 0; by default the largest distance is drawn as 5 %
        of the length. A factor is shown in the legend.
    units : {"m", "mm"}
        Unit of the coordinates on the axes.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The reference (on the line) and the load of every axis, from
    :func:`motion_laws.multiaxis.contour_error` on its default grid (the move
    and ten periods of the slowest mode): ``P0 + (d . u) u + k (d - (d . u) u)``
    with ``d = x_load - P0`` and ``k`` the magnification. With three axes the
    figure is the x-y projection.
    """
    from ..multiaxis import Move, contour_error

    if not isinstance(move, Move):
        raise ParameterError(f"move must be a multiaxis Move, got {type(move).__name__}")
    check_choice("units", units, ("m", "mm"))
    k = 1e3 if units == "mm" else 1.0
    table = contour_error(move)
    names = move.axis_names
    d = np.vstack([table[f"{n}_load"].to_numpy() - p for n, p in zip(names, move.start,
                                                                      strict=True)])
    u = move.direction
    along = u @ d
    perp = d - np.outer(u, along)
    largest = float(np.linalg.norm(perp, axis=0).max())
    if magnify is None:
        magnify = 0.05 * move.length / largest if largest > 0 else 1.0
    else:
        magnify = float(check_positive("magnify", magnify))
    load = move.start[:, None] + np.outer(u, along) + magnify * perp
    reference = np.vstack([table[f"{n}_reference"].to_numpy() for n in names])
    fig, (axis,) = new_axes(ax, 1, figsize=(6.5, 5.5))
    start, end, reference, load = k * move.start, k * move.end, k * reference, k * load
    axis.plot(*zip(start[:2], end[:2], strict=True), color="0.6", linestyle="--",
              linewidth=1.0, label="straight line")
    axis.plot(reference[0], reference[1], color="C0", linewidth=2.0, label="reference")
    label = "load" if magnify == 1.0 else f"load (distance from the line ×{magnify:.3g})"
    axis.plot(load[0], load[1], color="C3", linewidth=1.0, label=label)
    axis.plot(*start[:2], "o", color="k", markersize=5)
    axis.plot(*end[:2], "s", color="k", markersize=5)
    axis.set_aspect("equal", adjustable="datalim")
    axis.set_xlabel(f"{names[0]} ({units})")
    axis.set_ylabel(f"{names[1]} ({units})")
    axis.grid(True, alpha=0.3)
    axis.legend(loc="best", fontsize=8)
    projection = " (x-y projection)" if move.n_axes == 3 else ""
    axis.set_title(f"{law_title(move.name)}: {move.duration * 1e3:.1f} ms{projection}", fontsize=10)
    return fig


def plot_contour_error(
    table: pd.DataFrame, *, ax: Axes | None = None
) -> matplotlib.figure.Figure:
    """The contour error and the along-path error over time (µm).

    Parameters
    ----------
    table : pandas.DataFrame
        A :func:`motion_laws.multiaxis.contour_error` table: columns ``time``
        (s), ``contour_error`` (m), ``along_path_error`` (m), ``moving`` (bool).
    ax : Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The contour error is the load's distance from the line (>= 0), the
    along-path error its lag behind the reference along the line; the dotted
    line marks the end of the move.
    """
    table = require_columns(table, "table",
                             ["time", "contour_error", "along_path_error", "moving"])
    fig, (axis,) = new_axes(ax, 1, figsize=(7.5, 4.0))
    t = table["time"].to_numpy(float)
    axis.plot(t, 1e6 * table["contour_error"].to_numpy(float), color="C3",
              label="contour error (distance from the line)")
    axis.plot(t, 1e6 * table["along_path_error"].to_numpy(float), color="C0", linewidth=0.8,
              label="along-path error")
    moving = table["moving"].to_numpy(bool)
    if moving.any() and not moving.all():
        axis.axvline(float(t[moving].max()), color="k", linestyle=":", linewidth=1.0)
    axis.set_xlabel("time (s)")
    axis.set_ylabel("error (µm)")
    axis.grid(True, alpha=0.3)
    axis.legend(loc="upper right", fontsize=8)
    axis.set_title("Tool error during and after the move", fontsize=10)
    return fig
