"""The ``motion-laws`` command line (also ``python -m motion_laws``).

Commands
--------
``report``
    The paper's whole comparison for one machine (default: the paper's test
    bench) written into a directory: CSV tables, every figure as PNG and a
    self-contained ``index.html``.
``law NAME``
    One law: its duration and peaks, optionally sampled (CSV or JSON).
``graph NAME...``
    Vibration graphs of laws against ``tau = T_f / T_n`` (CSV, PNG or JSON).
``tune``
    The tuned jerk- and snap-limited laws for one move and mode, the paper's
    plain rule beside them, and the recommendation.
``shapers``
    Every registered input shaper with its duration, residual at the design
    point and insensitivity band.

Conventions
-----------
* Laws are named by their registry names with dashes (``jerk-limited``); the
  tables and JSON documents use the registry names (``jerk_limited``), as the
  library does.
* Every number is in SI units (m, s, m/s, m/s^2, m/s^3, m/s^4, Hz); damping
  ratios, tolerances of shapers (``vtol``) and residuals of shapers are
  fractions.
* ``--json`` prints one JSON document on stdout with snake_case keys. JSON has
  no infinity: an infinite value (a peak that is a Dirac impulse, a velocity
  limit that is absent, a settling time that never ends, a band without upper
  edge) and NaN are written as ``null``. CSV files keep ``inf``, which pandas
  reads back as a float.
* Every file is written atomically: to a temporary file in the same
  directory, then renamed over the target.
* Exit status: 0 on success; 2 on bad input (an unknown name, a value that is
  not a number or out of range, a missing option), with one line on stderr
  naming the option; 1 when a file cannot be written.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import html
import io
import json
import math
import os
import re
import sys
import uuid
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import __version__
from ._validation import check_in_range
from .axis import FlexibleMode
from .bench import BENCH, TestBench
from .indices import performance_indices
from .law import Law
from .laws import LAWS, move_time_increase
from .shapers import SHAPERS, get_shaper, insensitivity, residual_percentage, robustness_map
from .vibration import simulate, vibration, vibration_graphs

__all__ = ["main"]

PROG = "motion-laws"

#: Units of the quantities printed by the commands.
UNITS = {
    "distance": "m",
    "duration": "s",
    "v_max": "m/s",
    "a_max": "m/s^2",
    "j_max": "m/s^3",
    "s_max": "m/s^4",
    "velocity": "m/s",
    "acceleration": "m/s^2",
    "jerk": "m/s^3",
    "snap": "m/s^4",
    "frequency": "Hz",
    "damping_ratio": "",
    "tolerance": "m",
    "frequency_uncertainty": "",
    "m_motor": "kg",
    "m_load": "kg",
}

#: Damping ratios of the paper's Fig. 11 (damped vibration graphs of the jerk-limited law).
FIG11_ZETAS = (0.0, 0.05, 0.1, 0.2)

#: Frequency errors of the robustness maps: actual / design frequency, +-30 %.
ROBUSTNESS_RATIOS = np.linspace(0.7, 1.3, 241)

#: Tables with more rows than this are linked from index.html rather than shown.
HTML_MAX_ROWS = 60


# --------------------------------------------------------------------------- errors
class _UsageError(Exception):
    """Bad command-line input: one line on stderr, exit status 2."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, without the usage text."""

    def error(self, message: str) -> None:  # type: ignore[override]
        # "argument --a-max: must be a number, got 'x'" -> "--a-max must be a number, got 'x'"
        message = re.sub(r"^argument (\S+): (must .*)$", r"\1 \2", message)
        choice = re.match(r"^argument (\S+): invalid choice: (.*?) \(choose from (.*)\)$", message)
        if choice:
            option, value, valid = choice.groups()
            what = "law" if option == "NAME" else f"value of {option}"
            message = f"unknown {what} {value}; valid values are: {valid}"
        raise _UsageError(message)


def _option_message(message: str, options: Mapping[str, str]) -> str:
    """Rewrite a library message in the command line's terms.

    A parameter name at the start of the message, or any ``snake_case`` name
    anywhere, becomes the option that sets it (``a_max`` -> ``--a-max``); a
    quoted law name is spelled with dashes.
    """
    first = re.match(r"^(\w+)\b", message)
    if first and first.group(1) in options:
        message = options[first.group(1)] + message[first.end() :]

    def option(match: re.Match[str]) -> str:
        return options.get(match.group(0), match.group(0))

    message = re.sub(r"(?<![-\w])[a-z]+(?:_[a-z0-9]+)+\b", option, message)

    def law(match: re.Match[str]) -> str:
        name = match.group(1)
        return f"'{_cli_name(name)}'" if name in LAWS else match.group(0)

    return re.sub(r"'(\w+)'", law, message)


# --------------------------------------------------------------------------- argument types
def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None


def _limit(text: str) -> float | None:
    """A limit that may be absent: ``none`` means no limit."""
    if text.strip().lower() == "none":
        return None
    return _number(text)


def _count(minimum: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"must be an integer >= {minimum}, got {text!r}"
            ) from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be an integer >= {minimum}, got {value}")
        return value

    return parse


def _cli_name(name: str) -> str:
    return name.replace("_", "-")


def _registry_name(name: str) -> str:
    return name.replace("-", "_")


LAW_CHOICES = [_cli_name(name) for name in LAWS]


# --------------------------------------------------------------------------- output
def _jsonable(value: Any) -> Any:
    """Plain JSON types; non-finite floats become ``None`` (``null``)."""
    if isinstance(value, pd.DataFrame):
        return [_jsonable(row) for row in value.to_dict("records")]
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if value is None or isinstance(value, str):
        return value
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


def _print_json(document: Mapping[str, Any]) -> None:
    print(json.dumps(_jsonable(document), indent=2, allow_nan=False))


def _format(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return f"{value:.6g}"
    return str(value)


def _table_text(table: pd.DataFrame) -> str:
    formatters = {
        col: _format for col in table.columns if pd.api.types.is_float_dtype(table[col])
    }
    return table.to_string(index=False, formatters=formatters)


def _write_atomic(path: Path, data: bytes | str) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same directory."""
    path = Path(path)
    if isinstance(data, str):
        data = data.encode("utf-8")
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    except OSError as error:  # name the target, not the temporary file
        raise OSError(error.errno, error.strerror, str(path)) from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _write_csv(path: Path, table: pd.DataFrame) -> None:
    _write_atomic(path, table.to_csv(index=False))


def _plotting() -> Any:
    """The plotting module, imported only by the commands that draw."""
    os.environ.setdefault("MPLBACKEND", "Agg")  # files only: never open a window
    from . import plotting

    return plotting


def _png_bytes(fig: Any) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:  # release the figure if pyplot made it
        pyplot.close(fig)
    return buffer.getvalue()


def _save_png(path: Path, fig: Any) -> bytes:
    data = _png_bytes(fig)
    _write_atomic(path, data)
    return data


# --------------------------------------------------------------------------- shared tables
def _law_record(law: Law) -> dict[str, Any]:
    """A law's name, move, limits, duration and peaks (JSON-ready after ``_jsonable``)."""
    return {
        "law": law.name,
        "distance": law.distance,
        "limits": dict(law.limits),
        "duration": law.duration,
        "peaks": asdict(law.peaks),
        "continuity": law.continuity,
    }


def _laws_table(laws: Mapping[str, Law]) -> pd.DataFrame:
    """One row per law: duration, limits and peaks (``inf`` = Dirac impulse / no limit)."""
    rows = []
    for name, law in laws.items():
        spec = LAWS.get(law.name)
        rows.append(
            {
                "law": name,
                "title": spec.title if spec else name,
                "distance": law.distance,
                "duration": law.duration,
                **{k: law.limits.get(k, math.nan) for k in ("a_max", "j_max", "s_max", "v_max")},
                **{f"peak_{k}": v for k, v in asdict(law.peaks).items()},
                "continuity": law.continuity,
            }
        )
    return pd.DataFrame(rows)


def _shapers_table(frequency: float, damping_ratio: float, vtol: float) -> pd.DataFrame:
    """Every registry shaper: duration, residual at the design point, insensitivity band.

    Columns ``shaper``, ``n_impulses``, ``duration`` (s), ``residual`` (fraction
    at the design frequency), ``band_low``, ``band_high`` (Hz; ``inf`` if the
    band has no upper edge up to 100 f), ``relative_width`` (``(high - low)/f``);
    the band columns are NaN when the residual at the design point exceeds
    ``vtol`` (no band).
    """
    vtol = float(check_in_range("vtol", vtol, 0.0, 1.0))
    if vtol <= 0.0:
        raise ValueError(f"vtol must be in (0, 1), got {vtol!r}")
    rows = []
    for name in SHAPERS:
        shaper = get_shaper(name, frequency, damping_ratio)
        residual = float(residual_percentage(shaper, frequency, damping_ratio))
        low = high = width = math.nan
        if residual <= vtol * (1.0 + 1e-9):
            band = insensitivity(shaper, vtol, damping_ratio)
            low, high, width = band.low, band.high, band.relative_width
        rows.append(
            {
                "shaper": name,
                "n_impulses": int(shaper.amplitudes.size),
                "duration": shaper.duration,
                "residual": residual,
                "band_low": low,
                "band_high": high,
                "relative_width": width,
            }
        )
    return pd.DataFrame(rows)


def _tuned_laws(
    distance: float,
    mode: FlexibleMode,
    *,
    a_max: float,
    v_max: float | None,
    j_max: float | None = None,
    s_max: float | None = None,
) -> dict[str, tuple[str, Law]]:
    """The tuned jerk- and snap-limited laws and the paper's plain rule, by candidate name."""
    from . import tuning

    j_plain = a_max * mode.frequency if j_max is None else j_max
    s_plain = j_plain * mode.frequency if s_max is None else s_max
    return {
        "tuned_jerk_limited": (
            "tuned", tuning.tuned_jerk_limited(distance, mode, a_max=a_max, v_max=v_max)
        ),
        "tuned_snap_limited": (
            "tuned",
            tuning.tuned_snap_limited(distance, mode, a_max=a_max, j_max=j_max, v_max=v_max),
        ),
        "jerk_limited": (
            "plain", LAWS["jerk_limited"].build(distance, a_max=a_max, j_max=j_plain, v_max=v_max)
        ),
        "snap_limited": (
            "plain",
            LAWS["snap_limited"].build(
                distance, a_max=a_max, j_max=j_plain, s_max=s_plain, v_max=v_max
            ),
        ),
    }


# --------------------------------------------------------------------------- law
def _cmd_law(args: argparse.Namespace) -> int:
    if args.csv is not None and args.dt is None:
        raise _UsageError("--csv needs --dt, the sampling step")
    spec = LAWS[_registry_name(args.name)]
    law = spec.build(
        args.distance, a_max=args.a_max, j_max=args.j_max, s_max=args.s_max, v_max=args.v_max
    )
    samples = law.sample(args.dt) if args.dt is not None else None
    if args.json:
        document = {"title": spec.title, **_law_record(law)}
        if samples is not None:
            document["dt"] = args.dt
            document["samples"] = samples
        _print_json(document)
        return 0
    if samples is not None and args.csv is None:
        sys.stdout.write(samples.to_csv(index=False))
        return 0
    if samples is not None:
        _write_csv(args.csv, samples)
    name = _cli_name(law.name)
    title = name if spec.title == name else f"{name} ({spec.title})"
    lines = [("law", title), ("distance", law.distance)]
    lines += [(k, v) for k, v in law.limits.items()]
    lines += [("duration", law.duration)]
    lines += [(f"peak {k}", v) for k, v in asdict(law.peaks).items()]
    for key, value in lines:
        text = _format(value)
        if isinstance(value, float) and math.isinf(value):
            text += " (a Dirac impulse)" if key.startswith("peak") else " (no limit)"
        elif unit := UNITS.get(key.removeprefix("peak "), ""):
            text += f" {unit}"
        print(f"{key:<18} {text}")
    if samples is not None:
        print(f"wrote {len(samples)} samples (dt = {args.dt:g} s) to {args.csv}")
    return 0


# --------------------------------------------------------------------------- graph
def _graph_laws(args: argparse.Namespace) -> dict[str, Law]:
    pool = {"a_max": args.a_max, "j_max": args.j_max, "s_max": args.s_max, "v_max": args.v_max}
    names = list(dict.fromkeys(_registry_name(n) for n in args.names))
    return {name: LAWS[name].build(args.distance, **pool) for name in names}


def _cmd_graph(args: argparse.Namespace) -> int:
    if not args.tau_min < args.tau_max:
        raise _UsageError(
            f"--tau-min must be < --tau-max, got {args.tau_min!r} and {args.tau_max!r}"
        )
    laws = _graph_laws(args)
    tau = np.linspace(args.tau_min, args.tau_max, args.n_tau)
    graphs = vibration_graphs(laws, tau, args.zeta)
    graphs = graphs[["law", *[c for c in graphs.columns if c != "law"]]]
    if args.json:
        _print_json(
            {
                "tau_min": args.tau_min,
                "tau_max": args.tau_max,
                "n_tau": args.n_tau,
                "zeta": args.zeta,
                "laws": {name: _law_record(law) for name, law in laws.items()},
                "graph": graphs,
            }
        )
        return 0
    if args.csv is not None:
        _write_csv(args.csv, graphs)
    if args.png is not None:
        # the paper's closed forms hold for the triangular bang-bang law, undamped
        exact = args.zeta == 0.0 and args.v_max is None and args.quantity != "peak_error"
        analytic = "bang_bang" if exact and "bang_bang_acceleration" in laws else None
        fig = _plotting().plot_vibration_graph(graphs, quantity=args.quantity, analytic=analytic)
        _save_png(args.png, fig)
    picks = np.unique(np.linspace(0, args.n_tau - 1, min(args.n_tau, 11)).round().astype(int))
    quantities = ["residual", "during_motion"] if args.quantity == "both" else [args.quantity]
    for quantity in quantities:
        summary = pd.DataFrame(
            {
                "tau": tau[picks],
                **{
                    name: graphs.loc[graphs["law"] == name, quantity].to_numpy()[picks]
                    for name in laws
                },
            }
        )
        print(f"{quantity} / |D| against tau = T_f / T_n (zeta = {args.zeta:g}):")
        print(_table_text(summary))
    for path in (args.csv, args.png):
        if path is not None:
            print(f"wrote {path}")
    return 0


# --------------------------------------------------------------------------- tune
def _tune_tables(args: argparse.Namespace) -> tuple[FlexibleMode, pd.DataFrame, pd.DataFrame]:
    from . import tuning

    mode = FlexibleMode(args.frequency, args.damping_ratio)
    laws = _tuned_laws(
        args.distance, mode, a_max=args.a_max, v_max=args.v_max, j_max=args.j_max, s_max=None
    )
    rows = []
    for candidate, (kind, law) in laws.items():
        vib = vibration(law, mode)
        rows.append(
            {
                "candidate": candidate,
                "kind": kind,
                "duration": law.duration,
                "j_max": law.limits.get("j_max", math.nan),
                "s_max": law.limits.get("s_max", math.nan),
                **{f"peak_{k}": v for k, v in asdict(law.peaks).items()},
                **asdict(vib),
            }
        )
    recommendation = tuning.recommend(
        args.distance,
        mode,
        a_max=args.a_max,
        v_max=args.v_max,
        tolerance=args.tolerance,
        frequency_uncertainty=args.frequency_uncertainty,
        j_max=args.j_max,
    )
    return mode, pd.DataFrame(rows), recommendation


def _cmd_tune(args: argparse.Namespace) -> int:
    mode, tuned, recommendation = _tune_tables(args)
    settings = {
        "frequency": mode.frequency,
        "damping_ratio": mode.zeta,
        "distance": args.distance,
        "a_max": args.a_max,
        "v_max": math.inf if args.v_max is None else args.v_max,
        "tolerance": args.tolerance,
        "frequency_uncertainty": args.frequency_uncertainty,
    }
    if args.json:
        _print_json(
            {
                **settings,
                "laws": tuned,
                "recommendation": recommendation,
                "best": recommendation["candidate"].iloc[0],
            }
        )
        return 0
    print("mode " + ", ".join(f"{k} = {_format(v)}" for k, v in settings.items()))
    print("\nTuned laws and the paper's plain rule (J = A f, S = J f); vibration in m:")
    print(_table_text(tuned.drop(columns=["peak_velocity", "peak_snap"])))
    print(f"\nRecommendation (time until the load stays within {args.tolerance:g} m):")
    print(_table_text(recommendation))
    return 0


# --------------------------------------------------------------------------- shapers
def _cmd_shapers(args: argparse.Namespace) -> int:
    FlexibleMode(args.frequency, args.damping_ratio)  # validates both
    table = _shapers_table(args.frequency, args.damping_ratio, args.vtol)
    if args.json:
        records = []
        for row in table.to_dict("records"):
            band = None
            if not math.isnan(row["band_low"]):
                band = {
                    "low": row["band_low"],
                    "high": row["band_high"],
                    "relative_width": row["relative_width"],
                }
            records.append(
                {k: row[k] for k in ("shaper", "n_impulses", "duration", "residual")}
                | {"band": band}
            )
        _print_json(
            {
                "frequency": args.frequency,
                "damping_ratio": args.damping_ratio,
                "vtol": args.vtol,
                "shapers": records,
            }
        )
        return 0
    if args.png is not None:
        shapers = [get_shaper(name, args.frequency, args.damping_ratio) for name in SHAPERS]
        table_map = robustness_map(shapers, ROBUSTNESS_RATIOS, args.damping_ratio)
        fig = _plotting().plot_robustness(table_map, by="shaper", vtol=args.vtol)
        _save_png(args.png, fig)
    print(
        f"Shapers for {args.frequency:g} Hz, damping ratio {args.damping_ratio:g}; "
        f"band where the residual stays <= {args.vtol:g} (fraction of unshaped):"
    )
    print(_table_text(table))
    if args.png is not None:
        print(f"wrote {args.png}")
    return 0


# --------------------------------------------------------------------------- report
def _report_pool(args: argparse.Namespace, bench: TestBench) -> dict[str, float | None]:
    j_max = bench.j_max if args.j_max is None else args.j_max
    s_max = j_max * bench.frequency if args.s_max is None else args.s_max
    return {"a_max": bench.a_max, "j_max": j_max, "s_max": s_max, "v_max": args.v_max}


def _html_table(table: pd.DataFrame) -> str:
    formatters = {
        col: _format for col in table.columns if pd.api.types.is_float_dtype(table[col])
    }
    return table.to_html(
        index=False, formatters=formatters, na_rep="", border=0, classes="table"
    )


_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 70em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; }
table.table { border-collapse: collapse; font-size: .85em; margin: .5em 0 1em; }
table.table th, table.table td { padding: .2em .6em; border-bottom: 1px solid #eee;
  text-align: right; }
table.table th { background: #f4f4f4; }
figure { margin: 1em 0 2em; } figure img { max-width: 100%; }
figcaption { font-size: .9em; color: #555; }
code { background: #f4f4f4; padding: 0 .2em; }
"""


def _index_html(
    parameters: Mapping[str, Any],
    headline: pd.DataFrame,
    sections: Sequence[tuple[str, str, Sequence[str], Sequence[str]]],
    tables: Mapping[str, pd.DataFrame],
    figures: Mapping[str, tuple[str, bytes]],
) -> str:
    esc = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        "<title>motion_laws report</title>",
        f"<style>{_CSS}</style></head><body>",
        "<h1>Motion laws on a flexible axis: report</h1>",
        f"<p>motion_laws {esc(__version__)}. Every table is also a CSV file in this "
        "directory and every figure a PNG file; all values in SI units.</p>",
        "<h2>Parameters</h2>",
        _html_table(
            pd.DataFrame(
                [
                    {"parameter": k, "value": _format(v), "unit": UNITS.get(k, "")}
                    for k, v in parameters.items()
                ]
            )
        ),
        "<h2>Summary</h2>",
        "<p>Each law on the move with the limits above (durations, vibration of the mode "
        "in metres) and its performance indices (1 = no vibration, 0 = as much as "
        "bang-bang acceleration).</p>",
        _html_table(headline),
    ]
    for title, text, csv_names, png_names in sections:
        parts.append(f"<h2>{esc(title)}</h2>")
        parts.append(f"<p>{esc(text)}</p>")
        for name in csv_names:
            table = tables[name]
            link = f'<a href="{esc(name)}">{esc(name)}</a>'
            if len(table) <= HTML_MAX_ROWS:
                parts.append(f"<h3>{link}</h3>")
                parts.append(_html_table(table))
            else:
                parts.append(f"<p>Table {link}: {len(table)} rows, columns "
                             f"{esc(', '.join(map(str, table.columns)))}.</p>")
        for name in png_names:
            caption, data = figures[name]
            encoded = base64.b64encode(data).decode("ascii")
            parts.append(
                f'<figure><img src="data:image/png;base64,{encoded}" alt="{esc(name)}">'
                f'<figcaption>{esc(caption)} (<a href="{esc(name)}">{esc(name)}</a>)'
                "</figcaption></figure>"
            )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _cmd_report(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from . import tuning

    bench = TestBench(
        frequency=args.frequency,
        damping_ratio=args.damping_ratio,
        m_motor=args.m_motor,
        m_load=args.m_load,
        distance=args.distance,
        a_max=args.a_max,
        v_max=BENCH.v_max if args.v_max is None else args.v_max,
    )
    pool = _report_pool(args, bench)
    graph_pool = {**pool, "v_max": None}
    recommend_kwargs = {
        "a_max": bench.a_max,
        "v_max": args.v_max,
        "tolerance": args.tolerance,
        "frequency_uncertainty": args.frequency_uncertainty,
        "j_max": pool["j_max"],
        "s_max": pool["s_max"],
    }
    # validate everything cheap before any file is written
    moves = {name: spec.build(bench.distance, **pool) for name, spec in LAWS.items()}
    shapes = {name: spec.build(bench.distance, **graph_pool) for name, spec in LAWS.items()}
    recommendation = tuning.recommend(bench.distance, bench.mode, **recommend_kwargs)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    tables: dict[str, pd.DataFrame] = {}
    figures: dict[str, tuple[str, bytes]] = {}
    data: dict[str, Any] = {}

    def table(name: str, frame: pd.DataFrame) -> None:
        tables[name] = frame
        _write_csv(out / name, frame)

    def figure(name: str, caption: str, fig: Any) -> None:
        figures[name] = (caption, _save_png(out / name, fig))

    def step_laws() -> None:
        table("laws.csv", _laws_table(moves))
        table("table1.csv", move_time_increase(bench.distance, a_max=bench.a_max))

    def step_vibration() -> None:
        rows = [{"law": n, **asdict(vibration(law, bench.mode))} for n, law in moves.items()]
        table("vibration_at_bench.csv", pd.DataFrame(rows))
        table(
            "performance_indices.csv",
            performance_indices((2.0, 10.0), bench.damping_ratio, laws=shapes),
        )

    def step_graphs() -> None:
        tau = np.linspace(0.5, 10.0, 800)
        graphs = vibration_graphs(shapes, tau, bench.damping_ratio)
        zeta = np.repeat(FIG11_ZETAS, tau.size)
        damped = vibration_graphs({"jerk_limited": shapes["jerk_limited"]}, np.tile(tau, 4), zeta)
        data["graphs"] = graphs
        data["damped"] = damped
        both = pd.concat([graphs.assign(graph="laws"), damped.assign(graph="damped_jerk_limited")])
        table("vibration_graphs.csv", both[["graph", "law", "tau", "zeta", "residual",
                                            "during_motion", "peak_error"]])

    def step_simulate() -> None:
        data["responses"] = {name: simulate(law, bench.axis) for name, law in moves.items()}

    def step_tuning() -> None:
        d = bench.distance
        zetas = sorted({0.0, 0.05, 0.1, bench.damping_ratio})
        table(
            "tuning.csv",
            tuning.tuning_comparison(
                [d / 10.0, d, 10.0 * d], bench.frequency, a_max=bench.a_max,
                v_max=args.v_max, zetas=zetas,
            ),
        )
        laws = _tuned_laws(
            d, bench.mode, a_max=bench.a_max, v_max=args.v_max,
            j_max=pool["j_max"], s_max=pool["s_max"],
        )
        table(
            "robustness_laws.csv",
            tuning.law_robustness_map(
                {name: law for name, (_, law) in laws.items()},
                bench.frequency, ROBUSTNESS_RATIOS, bench.damping_ratio,
            ),
        )
        table("shapers.csv", _shapers_table(bench.frequency, bench.damping_ratio, 0.05))
        shapers = [get_shaper(n, bench.frequency, bench.damping_ratio) for n in SHAPERS]
        table(
            "robustness_shapers.csv",
            robustness_map(shapers, ROBUSTNESS_RATIOS, bench.damping_ratio),
        )
        table("recommendation.csv", recommendation)

    def step_figures_laws() -> None:
        plotting = _plotting()
        figure("profiles.png", "Profiles of the laws, normalised (paper Fig. 3, 5, 7, 9)",
               plotting.plot_profiles(moves))
        figure("table1_move_time_increase.png", "Move-time increase against bang-bang "
               "acceleration (paper Table 1)", plotting.plot_move_time_increase(
                   tables["table1.csv"]))

    def step_figures_graphs() -> None:
        plotting = _plotting()
        graphs = data["graphs"]
        groups = [
            ("fig04_bang_bang", "bang-bang acceleration (paper Fig. 4; black: the "
             "analytic curves)", ["bang_bang_acceleration"], graphs, True),
            ("fig06_harmonic", "harmonic laws (paper Fig. 6)",
             ["sine_acceleration", "sine_squared_acceleration"], graphs, False),
            ("fig08_polynomial", "polynomial laws (paper Fig. 8)",
             ["minimum_jerk", "minimum_snap"], graphs, False),
            ("fig10_bang_bang_families", "bang-bang families (paper Fig. 10)",
             ["bang_bang_acceleration", "jerk_limited", "snap_limited"], graphs, False),
            ("fig11_damped_jerk_limited", "jerk-limited law, damping ratios "
             + ", ".join(f"{z:g}" for z in FIG11_ZETAS) + " (paper Fig. 11)",
             ["jerk_limited"], data["damped"], False),
        ]
        for stem, what, names, frame, analytic in groups:
            subset = frame[frame["law"].isin(names)].reset_index(drop=True)
            exact = analytic and bench.damping_ratio == 0.0
            figure(f"{stem}.png", f"Vibration graph, residual (solid) and during the motion "
                   f"(dashed): {what}", plotting.plot_vibration_graph(
                       subset, quantity="both", analytic="bang_bang" if exact else None))

    def step_figures_rest() -> None:
        plotting = _plotting()
        figure("fig12_performance_indices.png", "Performance indices I_vib and I_vibres "
               "(paper Fig. 12)", plotting.plot_performance_indices(
                   tables["performance_indices.csv"]))
        figure("fig14_bench_response.png", f"The bench move of {bench.distance:g} m: tracking "
               "error and residual vibration (paper Fig. 14)", plotting.plot_bench_response(
                   data["responses"], law_durations={n: law.duration for n, law in
                                                     moves.items()}))
        # plot_robustness draws residual_relative (residual / |D|) when the table has it
        laws = tables["robustness_laws.csv"]
        figure("robustness_laws.png", "Residual of the tuned laws and of the paper's plain rule "
               "against a frequency error, as a fraction of the distance (what an unshaped step "
               "leaves); dashed: the tolerance", plotting.plot_robustness(
                   laws, by="law", vtol=args.tolerance / bench.distance))
        figure("robustness_shapers.png", "Residual of the input shapers against a frequency "
               "error (fraction of unshaped)", plotting.plot_robustness(
                   tables["robustness_shapers.csv"], by="shaper", vtol=0.05))
        figure("recommendation.png", f"Time until the load stays within {args.tolerance:g} m",
               plotting.plot_recommendation(tables["recommendation.csv"]))

    steps = [
        ("laws", step_laws),
        ("vibration", step_vibration),
        ("graphs", step_graphs),
        ("simulation", step_simulate),
        ("tuning", step_tuning),
        ("figures: laws", step_figures_laws),
        ("figures: graphs", step_figures_graphs),
        ("figures: indices, bench, tuning", step_figures_rest),
    ]
    with tqdm(total=len(steps), desc=PROG, unit="step", file=sys.stderr, disable=None,
              leave=False) as bar:
        for label, step in steps:
            bar.set_postfix_str(label)
            step()
            bar.update()

    headline = _headline(tables)
    parameters = {
        "frequency": bench.frequency,
        "damping_ratio": bench.damping_ratio,
        "m_motor": bench.m_motor,
        "m_load": bench.m_load,
        "distance": bench.distance,
        **{k: math.inf if v is None else v for k, v in pool.items()},
        "tolerance": args.tolerance,
        "frequency_uncertainty": args.frequency_uncertainty,
    }
    sections = _report_sections(figures)
    _write_atomic(out / "index.html", _index_html(parameters, headline, sections, tables,
                                                   figures))
    print("Laws on the move (vibration of the mode in m; indices over tau in [2, 10]):")
    print(_table_text(headline))
    best = tables["recommendation.csv"].iloc[0]
    print(f"\nFastest within {args.tolerance:g} m: {best['candidate']} "
          f"({_format(best['time_to_tolerance'])} s; see recommendation.csv)")
    print(f"\nReport written to {out}{os.sep}: index.html, {len(tables)} CSV tables, "
          f"{len(figures)} figures")
    return 0


def _headline(tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    laws = tables["laws.csv"][["law", "duration"]]
    reference = float(laws.loc[laws["law"] == "bang_bang_acceleration", "duration"].iloc[0])
    headline = laws.assign(move_time_increase=laws["duration"] / reference - 1.0)
    headline = headline.merge(tables["vibration_at_bench.csv"], on="law")
    indices = tables["performance_indices.csv"][["law", "i_vib", "i_vibres"]]
    return headline.merge(indices, on="law")


def _report_sections(
    figures: Iterable[str],
) -> list[tuple[str, str, list[str], list[str]]]:
    graphs = sorted(name for name in figures if re.match(r"fig(04|06|08|10|11)_", name))
    return [
        ("The laws", "Every law for the move, with its limits, duration and peaks "
         "(inf: a Dirac impulse, or no limit); Table 1 compares move times at equal "
         "peak acceleration.", ["laws.csv", "table1.csv"],
         ["profiles.png", "table1_move_time_increase.png"]),
        ("Vibration graphs", "Vibration of the mode against tau = T_f / T_n, divided by the "
         "distance, for the law shapes of this move (no velocity limit).",
         ["vibration_graphs.csv"], graphs),
        ("Performance indices", "Eq. 24: areas under the vibration graphs over tau in "
         "[2, 10], relative to bang-bang acceleration.", ["performance_indices.csv"],
         ["fig12_performance_indices.png"]),
        ("The move on the axis", "Each law on the two-mass axis: exact vibration of the mode "
         "(m) and the simulated tracking error.", ["vibration_at_bench.csv"],
         ["fig14_bench_response.png"]),
        ("Tuning", "The paper's plain rule (J = A/T_n, S = J/T_n) against laws tuned to "
         "cancel the mode for every distance and damping; residual against a frequency "
         "error of +-30 %.", ["tuning.csv", "robustness_laws.csv"], ["robustness_laws.png"]),
        ("Input shapers", "Duration, residual at the design point and the band where the "
         "residual stays under 5 % of unshaped.", ["shapers.csv", "robustness_shapers.csv"],
         ["robustness_shapers.png"]),
        ("Recommendation", "Every plain, tuned and shaped law ranked by the time until the "
         "load stays within the tolerance (worst case over the frequency uncertainty).",
         ["recommendation.csv"], ["recommendation.png"]),
    ]


# --------------------------------------------------------------------------- parser
_EPILOG = (
    "Units are SI (m, s, Hz). --json prints one JSON document with snake_case keys; "
    "infinite values (a Dirac impulse, no limit, never settles) are null. "
    "Exit status 2 on bad input, 1 if a file cannot be written."
)


def _add_limits(
    parser: argparse.ArgumentParser,
    *,
    required: bool,
    defaults: Mapping[str, float | None],
    notes: Mapping[str, str] | None = None,
) -> None:
    """``--distance --a-max --j-max --s-max --v-max``; ``notes`` overrides a default's text."""
    notes = dict(notes or {})

    def default(key: str) -> str:
        if key in notes:
            return notes[key]
        if required and key in ("distance", "a_max"):
            return "required"
        value = defaults.get(key)
        return "default none" if value is None else f"default {value:.4g}"

    req = {"required": True} if required else {}
    parser.add_argument("--distance", type=_number, default=defaults.get("distance"),
                        metavar="M", help=f"move distance (m); {default('distance')}", **req)
    parser.add_argument("--a-max", type=_number, default=defaults.get("a_max"), metavar="A",
                        help=f"acceleration limit (m/s^2); {default('a_max')}", **req)
    parser.add_argument("--j-max", type=_number, default=defaults.get("j_max"), metavar="J",
                        help=f"jerk limit (m/s^3) of the jerk- and snap-limited laws; "
                        f"{default('j_max')}")
    parser.add_argument("--s-max", type=_number, default=defaults.get("s_max"), metavar="S",
                        help=f"snap limit (m/s^4) of the snap-limited law; {default('s_max')}")
    parser.add_argument("--v-max", type=_limit, default=defaults.get("v_max"), metavar="V",
                        help=f"velocity limit (m/s), or 'none' for no limit; {default('v_max')}")


def _add_mode(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--frequency", type=_number, default=BENCH.frequency, metavar="HZ",
                        help=f"mode frequency (Hz); default {BENCH.frequency:g}")
    parser.add_argument("--damping", dest="damping_ratio", type=_number,
                        default=BENCH.damping_ratio, metavar="ZETA",
                        help=f"mode damping ratio in [0, 1); default {BENCH.damping_ratio:g}")


def _add_tolerance(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tolerance", type=_number, default=1e-5, metavar="M",
                        help="position tolerance on the load (m); default 1e-05")
    parser.add_argument("--frequency-uncertainty", type=_number, default=0.0, metavar="U",
                        help="relative uncertainty on the mode frequency, in [0, 1); the "
                        "worst case over f(1 +- U) is ranked; default 0")


def _parser() -> _Parser:
    formatter = argparse.HelpFormatter
    parser = _Parser(
        prog=PROG,
        description="Which motion law, with which limits, gives the shortest move that leaves "
        "no vibration on a flexible axis (Béarée & Barre 2007, and beyond).",
        epilog=_EPILOG,
        formatter_class=formatter,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    law_list = ", ".join(LAW_CHOICES)

    report = commands.add_parser(
        "report", help="the paper's whole comparison for a machine, written to a directory",
        description="Write the paper's comparison for one machine (default: the paper's test "
        "bench) into a directory: CSV tables, every figure as PNG and a self-contained "
        "index.html. The jerk-limited law is tuned with J = A f and the snap-limited one with "
        "S = J f unless --j-max/--s-max are given.",
        epilog=_EPILOG, formatter_class=formatter,
    )
    _add_mode(report)
    report.add_argument("--m-motor", type=_number, default=BENCH.m_motor, metavar="KG",
                        help=f"motor mass (kg); default {BENCH.m_motor:g}")
    report.add_argument("--m-load", type=_number, default=BENCH.m_load, metavar="KG",
                        help=f"load mass (kg); default {BENCH.m_load:g}")
    _add_limits(
        report,
        required=False,
        defaults={"distance": BENCH.distance, "a_max": BENCH.a_max, "v_max": BENCH.v_max},
        notes={"j_max": "default A f (J = A/T_n)", "s_max": "default J f (S = J/T_n)"},
    )
    _add_tolerance(report)
    report.add_argument("--out", type=Path, default=Path("motion-laws-report"), metavar="DIR",
                        help="output directory, created if needed; default motion-laws-report")
    report.set_defaults(run=_cmd_report)

    law = commands.add_parser(
        "law", help="one law: duration and peaks, optionally sampled",
        description=f"One law, its duration and peaks. NAME is one of: {law_list}.",
        epilog=_EPILOG, formatter_class=formatter,
    )
    law.add_argument("name", choices=LAW_CHOICES, metavar="NAME", help="law name")
    _add_limits(law, required=True, defaults={})
    law.add_argument("--dt", type=_number, metavar="DT",
                     help="sample the law with this step (s): CSV on stdout, in --csv FILE, "
                     "or records under 'samples' with --json")
    out = law.add_mutually_exclusive_group()
    out.add_argument("--csv", type=Path, metavar="FILE", help="write the samples to FILE")
    out.add_argument("--json", action="store_true", help="print JSON")
    law.set_defaults(run=_cmd_law)

    graph = commands.add_parser(
        "graph", help="vibration graphs of laws against tau = T_f / T_n",
        description="Vibration graphs: the vibration of a mode during and after each law, "
        "divided by the distance, against tau = T_f / T_n. A graph depends only on the law's "
        "shape, which the limits set (default: the paper's bench, no velocity limit). "
        f"NAME is one of: {law_list}.",
        epilog=_EPILOG, formatter_class=formatter,
    )
    graph.add_argument("names", nargs="+", choices=LAW_CHOICES, metavar="NAME",
                       help="law names")
    graph.add_argument("--tau-min", type=_number, default=0.5, metavar="T",
                       help="smallest tau; default 0.5")
    graph.add_argument("--tau-max", type=_number, default=10.0, metavar="T",
                       help="largest tau; default 10")
    graph.add_argument("--n-tau", type=_count(2), default=1000, metavar="N",
                       help="number of tau values; default 1000")
    graph.add_argument("--zeta", type=_number, default=0.0, metavar="ZETA",
                       help="damping ratio of the mode, in [0, 1); default 0")
    graph.add_argument("--quantity", choices=("both", "residual", "during_motion", "peak_error"),
                       default="both", help="what the terminal table and --png show: 'both' is "
                       "residual and during_motion; default both")
    _add_limits(graph, required=False, defaults={
        "distance": BENCH.distance, "a_max": BENCH.a_max, "j_max": BENCH.j_max,
        "s_max": BENCH.s_max, "v_max": None})
    out = graph.add_mutually_exclusive_group()
    out.add_argument("--png", type=Path, metavar="FILE", help="draw the graph into FILE")
    out.add_argument("--csv", type=Path, metavar="FILE", help="write the graph table to FILE")
    out.add_argument("--json", action="store_true", help="print JSON")
    graph.set_defaults(run=_cmd_graph)

    tune = commands.add_parser(
        "tune", help="tuned jerk- and snap-limited laws and the recommendation for a move",
        description="The jerk- and snap-limited laws tuned to cancel the mode for this move, "
        "the paper's plain rule (J = A f, S = J f) beside them, and every plain, tuned and "
        "shaped law ranked by the time until the load stays within the tolerance. "
        "Defaults: the paper's bench.",
        epilog=_EPILOG, formatter_class=formatter,
    )
    _add_mode(tune)
    tune.add_argument("--distance", type=_number, default=BENCH.distance, metavar="M",
                      help=f"move distance (m); default {BENCH.distance:g}")
    tune.add_argument("--a-max", type=_number, default=BENCH.a_max, metavar="A",
                      help=f"acceleration limit (m/s^2); default {BENCH.a_max:g}")
    tune.add_argument("--v-max", type=_limit, default=BENCH.v_max, metavar="V",
                      help=f"velocity limit (m/s) or 'none'; default {BENCH.v_max:.4g}")
    tune.add_argument("--j-max", type=_number, default=None, metavar="J",
                      help="jerk limit of the plain jerk-limited law and of the tuned "
                      "snap-limited law (m/s^3); default A f")
    _add_tolerance(tune)
    tune.add_argument("--json", action="store_true", help="print JSON")
    tune.set_defaults(run=_cmd_tune)

    shapers = commands.add_parser(
        "shapers", help="the input shapers with their robustness bands",
        description="Every registered input shaper designed for the mode: its duration, its "
        "residual at the design point (fraction of unshaped) and the frequency band where "
        "the residual stays <= --vtol.",
        epilog=_EPILOG, formatter_class=formatter,
    )
    _add_mode(shapers)
    shapers.add_argument("--vtol", type=_number, default=0.05, metavar="V",
                         help="tolerable residual, fraction in (0, 1); default 0.05")
    out = shapers.add_mutually_exclusive_group()
    out.add_argument("--png", type=Path, metavar="FILE",
                     help="draw the residual against a frequency error of +-30 %% into FILE")
    out.add_argument("--json", action="store_true", help="print JSON")
    shapers.set_defaults(run=_cmd_shapers)
    return parser


def _options(parser: argparse.ArgumentParser, command: str) -> dict[str, str]:
    """Library parameter name -> option, for the command's messages."""
    sub = next(
        a for a in parser._actions if isinstance(a, argparse._SubParsersAction)
    ).choices[command]
    names = {
        action.dest: max(action.option_strings, key=len)
        for action in sub._actions
        if action.option_strings and action.dest != "help"
    }
    names.setdefault("zeta", names.get("damping_ratio", "--zeta"))
    names.setdefault("damping_ratio", names.get("zeta", "--damping"))
    names.setdefault("tau", "--tau-min/--tau-max")
    return names


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``motion-laws`` command line; return the exit status.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (without the program name); default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 on bad input, 1 when a file cannot be written.
    """
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except _UsageError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    except SystemExit as stop:  # --help, --version
        return stop.code if isinstance(stop.code, int) else 0
    try:
        return args.run(args)
    except _UsageError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    except ValueError as error:
        message = " ".join(str(error).split())
        print(f"{PROG}: error: {_option_message(message, _options(parser, args.command))}",
              file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (``| head``): stop quietly
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as error:
        where = f" {error.filename}" if error.filename else ""
        print(f"{PROG}: error: cannot write{where}: {error.strerror or error}", file=sys.stderr)
        return 1
