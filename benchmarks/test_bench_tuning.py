"""Benchmarks of the tuning answer and of the shaper robustness map.

``pytest benchmarks --benchmark-enable`` prints pytest-benchmark's tables (median
and max, the worst case, per parametrisation). Whatever the flags, each test
also checks its speed target as a *ratio* to a baseline timed in the same run on
the same machine, never as an absolute time:

* ``recommend`` for one move, target 0.5 s. Baseline: ``control.forced_response``
  of the bench move (the tuned law at the bench mode, ``simulate``'s default
  grid, about 2700 samples). On the reference machine 100 such simulations take
  about 1.1 s, so the target is ``0.5 / 1.1 = 0.45`` of 100 simulations. Both are
  dominated by small numpy operations driven from Python, so the ratio carries
  over between machines; read it as "ranking 17 candidates over the whole
  uncertainty band costs less than simulating 45 moves".
* ``recommend`` over 1,000 moves in one call (distances log-spaced from 0.1 mm to
  1 m, the bench limits, the default +-10 % band and half to twice the damping
  ratio), target 20 times faster than 1,000 single calls. Baseline: the single
  calls over every fortieth of those distances (25 moves spread over the
  same range), times 40. The two are timed in interleaved rounds, median of three.
* :func:`motion_laws.shapers.robustness_map`, 1000 frequencies x every
  registered shaper, target 50 ms. Baseline: the same 8000 residuals from a
  Python loop of scalar :func:`~motion_laws.shapers.residual_fraction` calls,
  about 140 ms on the reference machine, so the target is ``50 / 140 = 0.35`` of
  the loop.

Timings are medians of a few runs (``time.perf_counter``); the worst run is
recorded in ``extra_info`` beside pytest-benchmark's own statistics.
"""

from __future__ import annotations

import statistics

import numpy as np
import pytest
from bench_timing import bench_simulation_time, timings, wall_times

from motion_laws import BENCH, FlexibleMode
from motion_laws.shapers import SHAPERS, residual_fraction, robustness_map
from motion_laws.tuning import recommend

#: 0.5 s target / 1.1 s for 100 bench simulations on the reference machine.
RECOMMEND_RATIO = 0.45
#: One call over 1,000 moves against 1,000 single calls.
MANY_SPEEDUP = 20.0
MANY_MOVES = 1000
MANY_SAMPLE = 40  # the loop times every fortieth move
#: 50 ms target / 140 ms for the scalar loop on the reference machine.
MAP_RATIO = 0.35
BASELINE_SIMULATIONS = 20  # timed, then scaled to 100
MODE = FlexibleMode(BENCH.frequency, 0.05)


@pytest.fixture(scope="module")
def hundred_simulations() -> float:
    """Median time (s) of 100 forced_response calls of the bench move."""
    return 100 * bench_simulation_time(MODE, BASELINE_SIMULATIONS)


@pytest.mark.parametrize("uncertainty", [0.0, 0.1])
@pytest.mark.parametrize("distance", [1e-3, BENCH.distance, 5.0])
def test_recommend_one_move(benchmark, hundred_simulations, distance, uncertainty):
    def run():
        return recommend(
            distance,
            MODE,
            a_max=BENCH.a_max,
            v_max=BENCH.v_max,
            tolerance=1e-5,
            frequency_uncertainty=uncertainty,
        )

    median, worst = timings(run, 5)
    benchmark.extra_info.update(
        median_s=median, worst_s=worst, hundred_simulations_s=hundred_simulations
    )
    table = benchmark(run)
    assert len(table) == 17
    assert median < RECOMMEND_RATIO * hundred_simulations, (median, hundred_simulations)


def test_recommend_many_moves(benchmark):
    distances = np.logspace(-4, 0, MANY_MOVES)
    limits = {"a_max": BENCH.a_max, "v_max": BENCH.v_max, "tolerance": 1e-5}

    def run():
        return recommend(distances, MODE, **limits)

    def loop():
        return [recommend(float(d), MODE, **limits) for d in distances[::MANY_SAMPLE]]

    run()
    rounds = [(wall_times(run, 1)[0], wall_times(loop, 1)[0] * MANY_SAMPLE) for _ in range(3)]
    median = statistics.median(r[0] for r in rounds)
    loop_median = statistics.median(r[1] for r in rounds)
    benchmark.extra_info.update(median_s=median, worst_s=max(r[0] for r in rounds),
                                loop_median_s=loop_median, speedup=loop_median / median)
    table = benchmark.pedantic(run, rounds=1, iterations=1)
    assert len(table) == 17 * MANY_MOVES
    assert median * MANY_SPEEDUP < loop_median, (median, loop_median)


@pytest.mark.parametrize("size", [100, 1000, 10000])
def test_robustness_map_all_shapers(benchmark, size):
    rng = np.random.default_rng(size)
    ratio = np.sort(rng.uniform(0.7, 1.3, size))
    shapers = [constructor(BENCH.frequency, 0.05) for constructor in SHAPERS.values()]

    def run():
        return robustness_map(shapers, ratio, 0.05)

    median, worst = timings(run, 7)
    benchmark.extra_info.update(median_s=median, worst_s=worst)
    table = benchmark(run)
    assert len(table) == size * len(shapers)
    if size != 1000:
        return  # the target is stated for 1000 frequencies; the loop is too slow at 10000
    frequencies = BENCH.frequency * ratio

    def loop():
        return [residual_fraction(s, f, 0.05) for s in shapers for f in frequencies]

    loop_median, _ = timings(loop, 3)
    benchmark.extra_info.update(loop_median_s=loop_median)
    np.testing.assert_allclose(table["residual"], loop(), rtol=1e-13, atol=1e-15)
    assert median < MAP_RATIO * loop_median, (median, loop_median)
