"""Speed of a stream's residual in closed form against the exact path on its executed law.

A held or linearly interpolated stream has no acceleration between setpoints, so
its residual is one sum over the setpoints (``export.stream_residual``); the exact
path walks the executed law segment by segment, one per cycle. Both give the same
number (``tests/test_export.py``). The assertion is a ratio of two timings taken in
the same run, interleaved, each the best of several repeats, so a loaded machine
slows both alike. The figures go to ``benchmark.extra_info`` and are printed
(``pytest -s``).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import pytest

from motion_laws import BENCH, export, jerk_limited
from motion_laws.vibration import EXACT_PATH_VARIABLE, residual_vibration

LAW = jerk_limited(BENCH.distance, a_max=BENCH.a_max, j_max=BENCH.j_max, v_max=BENCH.v_max)


def interleaved(fns: dict[str, Callable[[], object]], repeat: int) -> dict[str, list[float]]:
    """Each function timed ``repeat`` times, in turn, so all see the same load."""
    out: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            start = time.perf_counter()
            fn()
            out[name].append(time.perf_counter() - start)
    return out


@pytest.mark.parametrize("interpolation", ["hold", "linear"])
def test_stream_residual_speed(benchmark, monkeypatch, interpolation: str) -> None:
    """An 8 kHz stream of the bench's double S: closed form >= 50x the exact path
    (its numpy implementation: the compiled one is within a few times of the closed
    form here)."""
    monkeypatch.setenv(EXACT_PATH_VARIABLE, "numpy")
    stream = export.setpoints(LAW, 1.0 / 8000.0, interpolation=interpolation)
    mode = BENCH.mode
    result = benchmark(stream.residual, mode)
    exact = float(residual_vibration(stream.executed, mode.frequency, mode.damping_ratio))
    assert result == pytest.approx(exact, rel=1e-9)
    times = interleaved({
        "closed_form": lambda: stream.residual(mode),
        "exact_path": lambda: residual_vibration(stream.executed, mode.frequency,
                                                 mode.damping_ratio),
    }, repeat=5)
    best = {name: min(values) for name, values in times.items()}
    ratio = best["exact_path"] / best["closed_form"]
    benchmark.extra_info.update({
        "setpoints": int(stream.time.size),
        "closed_form_s": {"best": best["closed_form"],
                          "median": statistics.median(times["closed_form"])},
        "exact_path_s": {"best": best["exact_path"],
                         "median": statistics.median(times["exact_path"])},
        "ratio": ratio,
    })
    print(f"\nstream residual ({interpolation}, {stream.time.size} setpoints): closed form "
          f"{best['closed_form']:.3g} s, exact path {best['exact_path']:.3g} s, ratio {ratio:.0f}")
    assert ratio >= 50.0
