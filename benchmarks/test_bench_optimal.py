"""Benchmarks of the minimum-time vibration-free design (:mod:`motion_laws.optimal`).

``pytest benchmarks --benchmark-enable`` prints pytest-benchmark's tables (median and
max per parametrisation); the LP sizes are recorded in ``extra_info``. Whatever the
flags, each test checks its speed target as a *ratio* to a baseline timed in the same
run on the same machine, never as an absolute time. The baseline is one
``control.forced_response`` call of the bench move (the tuned jerk-limited law,
``simulate``'s default grid, about 2700 samples), about 11 ms on the reference machine:

* one mode at the bench (the optimum under ``a_max`` and ``v_max``, and under ``a_max``,
  ``v_max`` and ``j_max = A/T_n``), target 1 s, that is 90 simulations;
* a band design (bench, 11-13.2 Hz, 10 um), target 5 s, 450 simulations.

Both are dominated by HiGHS solving linear programs of a few thousand rows (about ten
per design) and by numpy driven from Python, so the ratio carries over between machines.
"""

from __future__ import annotations

import pytest
from bench_timing import bench_simulation_time, timings

from motion_laws import BENCH, FlexibleMode
from motion_laws.optimal import design_vibration_free

#: 1 s target / 11 ms per bench simulation on the reference machine.
ONE_MODE_RATIO = 90.0
#: 5 s target / 11 ms per bench simulation on the reference machine.
BAND_RATIO = 450.0
BASELINE_SIMULATIONS = 20
MODE = FlexibleMode(BENCH.frequency, 0.05)


@pytest.fixture(scope="module")
def one_simulation() -> float:
    """Median time (s) of one forced_response call of the bench move."""
    return bench_simulation_time(MODE, BASELINE_SIMULATIONS)


def _record(benchmark, found, median, worst, baseline):
    benchmark.extra_info.update(
        median_s=median, worst_s=worst, simulation_s=baseline, method=found.method,
        lp_steps=found.lp_steps, lp_rows=found.lp_rows, lp_columns=found.lp_columns,
        lp_solves=found.lp_solves, band_points=found.band_points,
    )


@pytest.mark.parametrize("j_max", [None, BENCH.j_max])
def test_one_mode_at_the_bench(benchmark, one_simulation, j_max):
    def run():
        return design_vibration_free(BENCH.distance, MODE, a_max=BENCH.a_max,
                                     v_max=BENCH.v_max, j_max=j_max)

    median, worst = timings(run, 3)
    found = benchmark(run)
    _record(benchmark, found, median, worst, one_simulation)
    assert found.lp_columns == found.lp_steps + found.order * (found.lp_steps + 1)
    assert median < ONE_MODE_RATIO * one_simulation, (median, one_simulation)


def test_band_design_at_the_bench(benchmark, one_simulation):
    def run():
        return design_vibration_free(BENCH.distance, [], a_max=BENCH.a_max, v_max=BENCH.v_max,
                                     band=(11.0, 13.2), tolerance=10e-6)

    median, worst = timings(run, 1, warm_up=False)
    found = benchmark(run)
    _record(benchmark, found, median, worst, one_simulation)
    assert found.band_points >= 17
    assert median < BAND_RATIO * one_simulation, (median, one_simulation)
