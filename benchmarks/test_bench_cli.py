"""The main job's run time, and the snap planner's batch speed.

* ``motion-laws report`` on the paper's bench must finish in under 60 s on 2 cores
  (the acceptance bound of the command-line issue; it takes about 5 s). This one
  bound is absolute because the requirement is; the benchmark times the report
  itself, end to end in a subprocess (one round: it writes a directory), and the
  time is reported.
* Planning 10^5 time-optimal snap-limited moves in one call against a Python loop of
  the same vectorised solver called move by move (one-element arrays), per move:
  >= 20x (the point of the vectorised solver), timed in alternation in the same run.
  A move given as plain numbers takes the planner's scalar path on Python floats,
  itself many times faster than a one-element batch: its loop is reported beside.
"""

from __future__ import annotations

import subprocess
import sys
import time
import timeit

import numpy as np

from motion_laws import plan_snap_limited

N_BATCH = 10**5
N_LOOP = 200


def test_report_on_the_bench_within_a_minute(benchmark, tmp_path):
    seconds = []

    def report() -> subprocess.CompletedProcess[str]:
        start = time.perf_counter()
        result = subprocess.run(
            [sys.executable, "-m", "motion_laws", "report", "--out", str(tmp_path / "report")],
            capture_output=True, text=True, check=False,
        )
        seconds.append(time.perf_counter() - start)
        return result

    result = benchmark.pedantic(report, rounds=1, iterations=1)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "report" / "index.html").is_file()
    benchmark.extra_info["report_seconds"] = seconds[-1]
    assert seconds[-1] < 60.0


def _moves(n: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(11)
    return {
        "distance": 10.0 ** rng.uniform(-4, 1, n),
        "a_max": 10.0 ** rng.uniform(0, 2, n),
        "j_max": 10.0 ** rng.uniform(1, 3, n),
        "s_max": 10.0 ** rng.uniform(2, 4, n),
        "v_max": 10.0 ** rng.uniform(-1, 1, n),
    }


def test_snap_batch_against_a_loop(benchmark):
    batch = _moves(N_BATCH)
    loop = _moves(N_LOOP)

    def batch_loop() -> None:
        for i in range(N_LOOP):
            plan_snap_limited(**{k: v[i : i + 1] for k, v in loop.items()})

    def scalar_loop() -> None:
        for i in range(N_LOOP):
            plan_snap_limited(**{k: float(v[i]) for k, v in loop.items()})

    ours, theirs, scalar = [], [], []
    for _ in range(3):
        ours.append(timeit.timeit(lambda: plan_snap_limited(**batch), number=1) / N_BATCH)
        theirs.append(timeit.timeit(batch_loop, number=1) / N_LOOP)
        scalar.append(timeit.timeit(scalar_loop, number=1) / N_LOOP)
    ratio = min(theirs) / min(ours)
    benchmark.extra_info.update(batch_us_per_move=1e6 * min(ours),
                                loop_us_per_move=1e6 * min(theirs), ratio=ratio,
                                scalar_loop_us_per_move=1e6 * min(scalar),
                                ratio_to_scalar_loop=min(scalar) / min(ours))
    print(f"\nsnap batch {1e6 * min(ours):.3g} us/move, one-element batches "
          f"{1e6 * min(theirs):.3g} us/move ({ratio:.3g}x), scalar calls "
          f"{1e6 * min(scalar):.3g} us/move ({min(scalar) / min(ours):.3g}x)")
    plan = benchmark(plan_snap_limited, **batch)
    assert plan.duration.shape == (N_BATCH,)
    assert ratio >= 20.0
