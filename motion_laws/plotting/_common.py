"""What the plotting modules share: the Axes to draw on, law and shaper titles, colours."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib
import matplotlib.figure
import matplotlib.patches
import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from .._validation import ParameterError
from ..laws import LAWS

#: Scales of the vibration axis.
YSCALES = ("linear", "log")


def root_figure(ax: Axes) -> matplotlib.figure.Figure:
    """The top-level Figure an Axes lives in (through any SubFigure)."""
    fig = ax.figure
    while not isinstance(fig, matplotlib.figure.Figure):
        fig = fig.figure  # a SubFigure's parent chain ends at the Figure
    return fig


def new_axes(
    ax: object, n: int, *, figsize: tuple[float, float], sharex: bool = False
) -> tuple[matplotlib.figure.Figure, list[Axes]]:
    """The ``n`` Axes to draw on: ``ax`` checked, or a new figure with ``n`` rows."""
    if ax is None:
        fig = matplotlib.figure.Figure(figsize=figsize, layout="constrained")
        grid = fig.subplots(n, 1, sharex=sharex, squeeze=False)
        return fig, list(grid[:, 0])
    axes: list[Axes]
    if isinstance(ax, Axes):
        axes = [ax]
    elif isinstance(ax, (Sequence, np.ndarray)) and all(isinstance(a, Axes) for a in np.ravel(ax)):
        axes = list(np.ravel(ax))
    else:
        raise ParameterError(f"ax must be a matplotlib Axes or a sequence of Axes, got {ax!r}")
    if len(axes) != n:
        raise ParameterError(f"ax must hold {n} Axes for this figure, got {len(axes)}")
    return root_figure(axes[0]), axes


def law_title(name: str) -> str:
    """Human-readable name of a law: its registry title, ``"tuned "`` + title for a
    tuned law, ``law ⊗ shaper`` for a shaped one (``"bang_bang_acceleration*zv"``).
    """
    name = str(name)
    base, space, rest = name.partition(" ")
    if space:  # "tuned_snap_limited (2 J_m)": a registry name and a free-text qualifier
        return law_title(base) + space + rest
    if "*" in name:
        law, *shapers = name.split("*")
        return " ⊗ ".join([law_title(law), *(shaper_title(s) for s in shapers)])
    spec = LAWS.get(name)
    if spec is not None:
        return spec.title
    if name.startswith("tuned_") and name[6:] in LAWS:
        return "tuned " + LAWS[name[6:]].title
    return name.replace("_", " ")


def law_colors(names: Sequence[str]) -> dict[str, str]:
    """A colour per name: a registry law always gets its own, the others the unused ones."""
    registry = list(LAWS)
    colors = {name: f"C{registry.index(name) % 10}" for name in names if name in LAWS}
    used = set(colors.values())
    spare = [c for c in (f"C{i}" for i in (7, 8, 9, *range(7))) if c not in used]
    spare += [f"C{i}" for i in range(10)] * len(names)  # more curves than colours: repeat
    others = iter(spare)
    for name in names:
        if name not in colors:
            colors[name] = next(others)
    return colors


def require_columns(table: object, name: str, columns: Sequence[str]) -> pd.DataFrame:
    if not isinstance(table, pd.DataFrame):
        raise ParameterError(f"{name} must be a pandas DataFrame, got {type(table).__name__}")
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ParameterError(
            f"{name} lacks the column(s) {', '.join(map(repr, missing))}; "
            f"it has {', '.join(map(repr, table.columns))}"
        )
    if table.empty:
        raise ParameterError(f"{name} must not be empty")
    return table


def shaper_title(name: str) -> str:
    """``"two_hump_ei"`` -> ``"two-hump EI"``, ``"zvd"`` -> ``"ZVD"``, ``"damped_box"`` -> ...

    The acronyms of the registry names are upper-cased, the rest kept.
    """
    if "*" in str(name):
        return " ⊗ ".join(shaper_title(part) for part in str(name).split("*"))
    acronyms = {"zv", "zvd", "zvdd", "mzv", "ei"}
    text = str(name).replace("_hump_", "-hump_").replace("_", " ")
    return " ".join(w.upper() if w in acronyms else w for w in text.split(" "))
