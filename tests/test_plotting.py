"""Tests of motion_laws.plotting: every figure function returns a Figure with the
expected axes, one curve (or bar) per law, labelled axes and a legend, draws on
the Axes it is given, leaves pyplot alone, and saves to PNG. ``import
motion_laws`` itself does not need matplotlib.
"""

from __future__ import annotations

import ast
import math
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import motion_laws as ml
from motion_laws import plotting
from motion_laws import shapers as sh
from motion_laws._validation import ParameterError

PACKAGE = pathlib.Path(ml.__file__).parent
TAU = np.linspace(0.5, 10.0, 120)


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def laws():
    return ml.bench_laws()


@pytest.fixture(scope="module")
def graphs(laws):
    sub = {k: laws[k] for k in ("bang_bang_acceleration", "sine_acceleration", "minimum_jerk")}
    return ml.vibration_graphs(sub, TAU)


@pytest.fixture(scope="module")
def responses():
    bench_laws = ml.bench_laws(velocity=True)
    chosen = ("bang_bang_acceleration", "jerk_limited", "minimum_jerk")
    return (
        {n: ml.simulate(bench_laws[n], ml.BENCH.axis, settle_periods=3) for n in chosen},
        {n: bench_laws[n].duration for n in chosen},
    )


@pytest.fixture(scope="module")
def robustness():
    shapers = [sh.get_shaper(name, 12.1) for name in ("zv", "zvd", "ei")]
    return sh.robustness_map(shapers, np.linspace(0.5, 1.5, 101))


@pytest.fixture
def recommendation():
    table = pd.DataFrame(
        {
            "candidate": ["minimum_jerk", "jerk_limited", "bang_bang_acceleration", "snap_limited"],
            "duration": [0.24, 0.30, 0.20, 0.43],
            "settling_time": [0.15, 0.0, math.inf, 0.01],
        }
    )
    table["time_to_tolerance"] = table["duration"] + table["settling_time"]
    return table


@pytest.fixture(autouse=True)
def no_pyplot(monkeypatch):
    """No function may show a figure or leave one registered with pyplot."""

    def forbidden(*args, **kwargs):
        raise AssertionError("plt.show() called")

    monkeypatch.setattr(plt, "show", forbidden)
    before = plt.get_fignums()
    yield
    assert plt.get_fignums() == before


def curves(ax):
    """The labelled data lines of an Axes (not the zero lines, grids or markers)."""
    return [line for line in ax.get_lines() if not line.get_label().startswith("_")]


def check_readable(fig, n_axes, *, shared_x=False):
    """Figure, axes count, labels with units, a legend and a title citing its source.

    With ``shared_x`` only the bottom panel carries the time label.
    """
    assert isinstance(fig, matplotlib.figure.Figure)
    axes = fig.get_axes()
    assert len(axes) == n_axes
    for ax in axes[-1:] if shared_x else axes:
        assert ax.get_xlabel().strip()
    for ax in axes:
        assert ax.get_ylabel().strip()
    assert any(ax.get_legend() is not None for ax in axes)
    titles = " ".join(ax.get_title() for ax in axes)
    assert any(key in titles for key in ("Fig.", "Table", "beyond the paper"))


# --------------------------------------------------------------------------- import hygiene


def test_only_plotting_imports_matplotlib():
    paths = sorted(PACKAGE.rglob("*.py"))
    assert any(p.parent != PACKAGE for p in paths)  # the subpackages are read too
    plotting = PACKAGE / "plotting"
    assert any(p.parent == plotting for p in paths)
    for path in paths:
        if path.parent == plotting:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            assert not any(n.split(".")[0] == "matplotlib" for n in names), path.name


def _loads_matplotlib(statement):
    code = f"import sys; {statement}; print('matplotlib' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    return out.strip() == "True"


def test_import_motion_laws_does_not_import_matplotlib():
    # python-control imports matplotlib, so the package loads it only where it is used
    assert not _loads_matplotlib("import motion_laws")
    assert not _loads_matplotlib("import motion_laws; motion_laws.FlexibleMode(12.1)")
    assert _loads_matplotlib("import motion_laws.plotting")


# --------------------------------------------------------------------------- profiles


@pytest.mark.parametrize("orders", [(0, 1, 2, 3), (2,), (0, 1, 2, 3, 4)])
def test_profiles_axes_and_lines(laws, orders):
    fig = plotting.plot_profiles(laws, orders=orders)
    check_readable(fig, len(orders), shared_x=True)
    for ax, order in zip(fig.get_axes(), orders, strict=True):
        assert len(curves(ax)) == len(laws)
        assert "of each law" in ax.get_ylabel()
        tops = [float(np.max(np.abs(line.get_ydata()))) for line in curves(ax)]
        # each law by its own peak: 1, or 0 where the regular part vanishes (the jerk of
        # bang-bang acceleration is all Dirac impulses)
        if order <= 2:
            assert tops == pytest.approx([1.0] * len(laws))
        else:
            assert all(t == pytest.approx(1.0) or t == 0.0 for t in tops)
        assert ax.get_xlim() == (0.0, 1.0)


def test_profiles_si_units(laws):
    fig = plotting.plot_profiles(laws, normalized=False)
    position, _, acceleration, jerk = fig.get_axes()
    assert position.get_ylabel() == "position (m)"
    assert jerk.get_ylabel() == "jerk (m/s³)"
    for line in curves(position):
        assert line.get_ydata()[-1] == pytest.approx(ml.BENCH.distance)
    top = max(np.max(np.abs(line.get_ydata())) for line in curves(acceleration))
    assert top == pytest.approx(ml.BENCH.a_max)
    assert "s" in jerk.get_xlabel()


def test_profiles_mark_dirac_impulses(laws):
    fig = plotting.plot_profiles({"bang_bang_acceleration": laws["bang_bang_acceleration"]})
    jerk = fig.get_axes()[3]
    # the acceleration steps up at 0, down by 2 A at T/2, up at T_f
    arrows = [t for t in jerk.texts if isinstance(t, matplotlib.text.Annotation)]
    assert len(arrows) == 3
    assert "Dirac" in jerk.get_legend().get_texts()[0].get_text()
    # the regular part of the jerk is zero
    assert np.all(curves(jerk)[0].get_ydata() == 0.0)


def test_profiles_draw_on_given_axes(laws):
    fig = matplotlib.figure.Figure()
    axes = fig.subplots(2, 1)
    assert plotting.plot_profiles(laws, orders=(1, 2), ax=axes) is fig
    assert len(curves(axes[1])) == len(laws)
    with pytest.raises(ParameterError, match="ax must hold 3 Axes"):
        plotting.plot_profiles(laws, orders=(0, 1, 2), ax=axes)
    with pytest.raises(ParameterError, match="orders must be integers"):
        plotting.plot_profiles(laws, orders=(5,))
    with pytest.raises(ParameterError, match="laws must be a non-empty mapping"):
        plotting.plot_profiles({})


# --------------------------------------------------------------------------- vibration graph


def test_vibration_graph_both(graphs):
    fig = plotting.plot_vibration_graph(graphs)
    check_readable(fig, 1)
    (ax,) = fig.get_axes()
    lines = ax.get_lines()
    assert len(lines) == 2 * graphs["law"].nunique()  # residual solid, during dashed
    assert {line.get_linestyle() for line in lines} == {"-", "--"}
    assert "tau" in ax.get_xlabel()
    assert "|D|" in ax.get_ylabel()


@pytest.mark.parametrize("quantity", ["residual", "during_motion", "peak_error"])
def test_vibration_graph_one_quantity(graphs, quantity):
    fig = plotting.plot_vibration_graph(graphs, quantity=quantity, yscale="log")
    (ax,) = fig.get_axes()
    assert len(curves(ax)) == graphs["law"].nunique()
    assert ax.get_yscale() == "log"
    line = curves(ax)[0]
    rows = graphs[graphs["law"] == "bang_bang_acceleration"].sort_values("tau")
    np.testing.assert_array_equal(line.get_ydata(), rows[quantity].to_numpy())


def test_vibration_graph_yscale(graphs):
    linear = plotting.plot_vibration_graph(graphs, quantity="residual").get_axes()[0]
    assert linear.get_yscale() == "linear"
    (ax,) = plotting.plot_vibration_graph(graphs, quantity="residual", yscale="log").get_axes()
    top = float(graphs["residual"].max())
    low, high = ax.get_ylim()
    assert high == pytest.approx(2 * top)
    assert low == pytest.approx(max(float(graphs["residual"][graphs["residual"] > 0].min()),
                                    1e-5 * top))
    with pytest.raises(ParameterError, match="unknown yscale 'logarithmic'"):
        plotting.plot_vibration_graph(graphs, yscale="logarithmic")


def test_vibration_graph_analytic_bang_bang(laws):
    graph = ml.vibration_graph(laws["bang_bang_acceleration"], TAU)
    fig = plotting.plot_vibration_graph(graph, analytic="bang_bang")
    (ax,) = fig.get_axes()
    assert "Fig. 4" in ax.get_title()
    lines = curves(ax)
    assert len(lines) == 3  # the law (one labelled entry) + two closed forms
    residual = next(line for line in lines if "sinc" in line.get_label())
    tau = residual.get_xdata()
    np.testing.assert_allclose(residual.get_ydata(), np.sinc(tau / 2) ** 2)
    # the closed form goes through the computed residual
    np.testing.assert_allclose(
        np.interp(TAU, tau, residual.get_ydata()), graph["residual"], atol=2e-4
    )
    with pytest.raises(ParameterError, match="peak_error"):
        plotting.plot_vibration_graph(graph, quantity="peak_error", analytic="bang_bang")
    with pytest.raises(ParameterError, match="unknown analytic 'sine'"):
        plotting.plot_vibration_graph(graph, analytic="sine")


def test_vibration_graph_groups_by_zeta(laws):
    zetas = (0.0, 0.05, 0.1)
    graph = pd.concat([ml.vibration_graph(laws["jerk_limited"], TAU, z) for z in zetas])
    fig = plotting.plot_vibration_graph(graph.assign(law="jerk_limited"), quantity="residual")
    (ax,) = fig.get_axes()
    assert "Fig. 11" in ax.get_title()
    labels = [line.get_label() for line in curves(ax)]
    assert len(labels) == len(zetas)
    assert all("ζ" in label for label in labels)


def test_vibration_graph_errors(graphs):
    with pytest.raises(ParameterError, match="unknown quantity 'area'"):
        plotting.plot_vibration_graph(graphs, quantity="area")
    with pytest.raises(ParameterError, match="lacks the column"):
        plotting.plot_vibration_graph(graphs.drop(columns="during_motion"))
    with pytest.raises(ParameterError, match="must be a pandas DataFrame"):
        plotting.plot_vibration_graph([1, 2, 3])


# --------------------------------------------------------------------------- indices, Table 1


def test_performance_indices():
    table = ml.performance_indices(n_tau=50)
    fig = plotting.plot_performance_indices(table)
    check_readable(fig, 1)
    (ax,) = fig.get_axes()
    assert len(ax.containers) == 3
    assert all(len(c) == len(table) for c in ax.containers)
    assert "[2, 10]" in ax.get_title()
    assert "%" in ax.get_xlabel()
    widths = [bar.get_width() for bar in ax.containers[2]]
    np.testing.assert_allclose(widths, 100 * table["time_increase_no_v_max"])


def test_move_time_increase():
    table = ml.move_time_increase()
    fig = plotting.plot_move_time_increase(table)
    check_readable(fig, 1)
    (ax,) = fig.get_axes()
    assert len(ax.patches) == len(table)
    texts = [t.get_text() for t in ax.texts]
    assert "+41.4 %" in texts
    assert "+25.3 %" in texts
    assert "reference" in texts
    # the same from the performance-index table
    fig = plotting.plot_move_time_increase(ml.performance_indices(n_tau=20))
    assert len(fig.get_axes()[0].patches) == len(table)


# --------------------------------------------------------------------------- bench response


def test_bench_response(responses):
    responses, durations = responses
    fig = plotting.plot_bench_response(responses, law_durations=durations)
    check_readable(fig, 2)
    top, bottom = fig.get_axes()
    assert len(curves(top)) == len(responses)
    assert len(bottom.get_lines()) - 1 == len(responses)  # one trace each + the zero line
    assert "mm" in top.get_ylabel()
    assert "mm" in bottom.get_ylabel()
    marks = [line for line in top.get_lines() if line.get_linestyle() == ":"]
    assert sorted(line.get_xdata()[0] for line in marks) == pytest.approx(
        sorted(durations.values())
    )
    # millimetres: the error of the simulated response times 1000
    jerk = responses["jerk_limited"]
    error = jerk.outputs[list(jerk.output_labels).index("error")]
    line = next(li for li in curves(top) if li.get_label().startswith("jerk-limited"))
    during = jerk.time <= durations["jerk_limited"]
    np.testing.assert_allclose(line.get_ydata(), 1e3 * error[during])


def test_bench_response_reads_move_end_off_the_input(responses):
    responses, durations = responses
    fig = plotting.plot_bench_response(responses)
    top = fig.get_axes()[0]
    marks = sorted(line.get_xdata()[0] for line in top.get_lines() if line.get_linestyle() == ":")
    dt = ml.BENCH.mode.period / ml.DEFAULT_SAMPLES_PER_PERIOD
    np.testing.assert_allclose(marks, sorted(durations.values()), atol=1.01 * dt)


def test_bench_response_errors(responses):
    responses, _ = responses
    with pytest.raises(ParameterError, match="law_durations lacks the law"):
        plotting.plot_bench_response(responses, law_durations={"jerk_limited": 0.3})
    with pytest.raises(ParameterError, match="TimeResponseData"):
        plotting.plot_bench_response({"x": np.zeros(3)})
    fig = matplotlib.figure.Figure()
    with pytest.raises(ParameterError, match="ax must hold 2 Axes"):
        plotting.plot_bench_response(responses, ax=fig.subplots(1, 1))


# --------------------------------------------------------------------------- beyond the paper


def test_robustness(robustness):
    fig = plotting.plot_robustness(robustness, vtol=0.05)
    check_readable(fig, 1)
    (ax,) = fig.get_axes()
    lines = curves(ax)
    assert len(lines) == robustness["shaper"].nunique() + 1  # + the tolerance line
    assert lines[-1].get_ydata()[0] == pytest.approx(5.0)
    assert "%" in ax.get_ylabel()
    assert [line.get_label() for line in lines[:3]] == ["ZV", "ZVD", "EI"]


def test_robustness_log_shows_a_small_tolerance():
    laws = {"jerk_limited": ml.jerk_limited(0.2, a_max=20.0, j_max=242.0, v_max=1.667)}
    table = ml.tuning.law_robustness_map(laws, 12.1, np.linspace(0.7, 1.3, 61))
    vtol = 10e-6 / 0.2  # 10 um on a 200 mm move: far below the residuals
    (ax,) = plotting.plot_robustness(table, by="law", vtol=vtol, yscale="log").get_axes()
    assert ax.get_yscale() == "log"
    low, high = ax.get_ylim()
    line = curves(ax)[-1].get_ydata()[0]
    assert line == pytest.approx(100 * vtol)
    # a decade of room below the line, and the largest residual inside
    assert low <= line / 10 < line < high
    assert high >= 100 * table["residual_relative"].max()
    # on a linear axis the same line sits on the x axis: under 1 % of the height
    (flat,) = plotting.plot_robustness(table, by="law", vtol=vtol).get_axes()
    assert line / flat.get_ylim()[1] < 0.01
    with pytest.raises(ParameterError, match="unknown yscale 'symlog'"):
        plotting.plot_robustness(table, by="law", yscale="symlog")


def test_robustness_by_law_and_damping(robustness):
    table = robustness.rename(columns={"shaper": "law"})
    fig = plotting.plot_robustness(table)  # falls back on the law column
    assert len(curves(fig.get_axes()[0])) == table["law"].nunique()
    damped = sh.robustness_map([sh.zv(12.1)], np.linspace(0.8, 1.2, 41), [0.0, 0.05, 0.1])
    fig = plotting.plot_robustness(damped)
    labels = [line.get_label() for line in curves(fig.get_axes()[0])]
    assert len(labels) == 3
    assert all("ζ" in label for label in labels)
    fig = plotting.plot_robustness(damped[damped["frequency_ratio"] == 1.0], x="damping_ratio")
    assert "damping" in fig.get_axes()[0].get_xlabel()
    with pytest.raises(ParameterError, match="unknown x 'zeta'"):
        plotting.plot_robustness(robustness, x="zeta")
    with pytest.raises(ParameterError, match="select at most 4"):
        plotting.plot_robustness(damped, x="damping_ratio")


def test_recommendation(recommendation):
    fig = plotting.plot_recommendation(recommendation)
    check_readable(fig, 1)
    (ax,) = fig.get_axes()
    assert len(ax.patches) == 2 * len(recommendation)  # move + settling, stacked
    order = [t.get_text() for t in ax.get_yticklabels()]
    assert order == ["jerk-limited", "minimum jerk", "snap-limited", "bang-bang acceleration"]
    texts = [t.get_text() for t in ax.texts]
    assert "300 ms" in texts
    assert "never settles" in texts
    with pytest.raises(ParameterError, match="time_to_tolerance"):
        plotting.plot_recommendation(recommendation.drop(columns="time_to_tolerance"))


# --------------------------------------------------------------------------- all of them


def test_every_figure_saves_to_png(tmp_path, laws, graphs, responses, robustness, recommendation):
    figures = {
        "profiles": plotting.plot_profiles(laws),
        "graph": plotting.plot_vibration_graph(graphs),
        "indices": plotting.plot_performance_indices(ml.performance_indices(n_tau=20)),
        "table1": plotting.plot_move_time_increase(ml.move_time_increase()),
        "bench": plotting.plot_bench_response(responses[0], law_durations=responses[1]),
        "robustness": plotting.plot_robustness(robustness, vtol=0.05),
        "recommendation": plotting.plot_recommendation(recommendation),
    }
    for name, fig in figures.items():
        path = tmp_path / f"{name}.png"
        fig.savefig(path, dpi=60)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_single_axes_functions_draw_on_given_axes(graphs, robustness, recommendation):
    calls = [
        lambda ax: plotting.plot_vibration_graph(graphs, ax=ax),
        lambda ax: plotting.plot_performance_indices(ml.performance_indices(n_tau=20), ax=ax),
        lambda ax: plotting.plot_move_time_increase(ml.move_time_increase(), ax=ax),
        lambda ax: plotting.plot_robustness(robustness, ax=ax),
        lambda ax: plotting.plot_recommendation(recommendation, ax=ax),
    ]
    fig = matplotlib.figure.Figure(figsize=(12, 12))
    axes = fig.subplots(3, 2).ravel()
    for ax, call in zip(axes, calls, strict=False):
        assert call(ax) is fig
        assert ax.has_data()
    assert not axes[-1].has_data()
    sub = matplotlib.figure.Figure().subfigures(1, 2)[0]
    assert plotting.plot_recommendation(recommendation, ax=sub.subplots()) is sub.figure
    with pytest.raises(ParameterError, match="ax must be a matplotlib Axes"):
        plotting.plot_recommendation(recommendation, ax="left")
