"""The benchmarks' timing loop and shared baseline, measured in this run."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import control

from motion_laws import BENCH, FlexibleMode, simulate
from motion_laws.tuning import tuned_jerk_limited


def wall_times(fn: Callable[[], object], repeat: int) -> list[float]:
    """Wall time (s) of each of ``repeat`` calls of ``fn``, in order."""
    out = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return out


def timings(fn: Callable[[], object], repeats: int, warm_up: bool = True) -> tuple[float, float]:
    """Median and worst wall time (s) of ``repeats`` calls of ``fn``, after one warm-up call."""
    if warm_up:
        fn()
    runs = wall_times(fn, repeats)
    return statistics.median(runs), max(runs)


def bench_simulation_time(mode: FlexibleMode, calls: int = 20) -> float:
    """Median time (s) of one ``control.forced_response`` of the bench move on ``mode``.

    The move is the tuned jerk-limited law at the bench, on ``simulate``'s default grid;
    ``calls`` simulations are timed together, three times.
    """
    law = tuned_jerk_limited(BENCH.distance, mode, a_max=BENCH.a_max, v_max=BENCH.v_max)
    template = simulate(law, mode)
    timepts, x_ref = template.time, template.inputs[0]
    system = mode.load_ss

    def batch() -> None:
        for _ in range(calls):
            control.forced_response(system, timepts, inputs=x_ref)

    median, _ = timings(batch, 3)
    return median / calls
