"""Speed of planning, building and sampling, against Ruckig in the same run.

Only ratios of two timings taken in the same run are asserted: the two sides are
timed in alternation, a few rounds each, and the best round of each side is compared
(the least disturbed by other load on the machine); medians and worst cases are
printed (``-s``) and stored in the benchmark's ``extra_info``. The ``benchmark``
fixture times the call itself when pytest-benchmark is enabled
(``--benchmark-enable``); by default it runs it once, as a test.

* Planning 10^5 jerk-limited moves in one call of ``plan_jerk_limited`` against a
  Python loop of Ruckig's ``calculate()`` over 2000 prepared inputs, per move: >= 5x.
* Building one law, in Ruckig ``calculate()`` calls of a random move timed in the same
  run (the median over eight moves, short and long, with and without cruise; the worst
  is reported). ``snap_limited`` within 50 us of work: one call takes ~0.31 us on the
  reference machine, so 50 us is ~160 calls. The other laws are held to about 1.3
  times the median measured (13-14 calls for ``bang_bang_acceleration``, 19-20 for
  ``jerk_limited``, 13-15 for the polynomial laws and 17-20 for the harmonic ones).
  The 10 calls first aimed at for the bang-bang families is below what pure Python
  reaches with the law's numbers kept to the last bit: the straight-line integration
  of one structure alone is 3-5 calls, the law's numpy views and object 3-4, and a
  jerk-limited construction fused by hand from the keywords to the law still takes
  12-15 calls (see the changelog).
* Sampling position..jerk of one law at 10^6 sorted instants (``evaluate_orders``)
  against a loop of Ruckig's ``at_time()`` over 20000 instants, per sample: >= 10x
  for every law. A degree-7 polynomial (minimum snap) needs 22 multiply-adds per
  instant for four orders; a harmonic law one tangent of the half angle (in place of a
  cosine and a sine). Unsorted instants are reported too.
"""

from __future__ import annotations

import math
import timeit

import numpy as np
import pytest
import ruckig  # the peer oracle, installed by the test extra

import motion_laws as ml
from motion_laws import LAWS, plan_jerk_limited, plan_snap_limited
from motion_laws._snap_optimal import _PULSE_SIGNS

POOL = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0, "v_max": 100 / 60}
N_PLAN = 10**5
N_RUCKIG_PLAN = 2000
N_SAMPLES = 10**6
N_RUCKIG_SAMPLES = 20000
#: Median cost of building one law, in Ruckig calculate() calls, by family.
BUILD_BUDGET_IN_RUCKIG_CALLS = {
    "bang_bang_acceleration": 18,
    "jerk_limited": 26,
    "snap_limited": 160,  # 50 us / 0.31 us
    "sine_acceleration": 25,
    "sine_squared_acceleration": 25,
    "minimum_jerk": 20,
    "minimum_snap": 20,
}
SAMPLE_RATIO = 10.0


def per_call(fn, number: int, repeat: int = 5) -> np.ndarray:
    """Seconds per call of each of ``repeat`` runs of ``number`` calls."""
    return np.array(timeit.repeat(fn, number=number, repeat=repeat)) / number


def alternate(ours, theirs, rounds: int = 9) -> tuple[np.ndarray, np.ndarray]:
    """Seconds of each round of two timed callables, run in alternation."""
    a, b = [], []
    for _ in range(rounds):
        a.append(timeit.timeit(ours, number=1))
        b.append(timeit.timeit(theirs, number=1))
    return np.array(a), np.array(b)


def report(benchmark, label: str, **values: float) -> None:
    benchmark.extra_info.update(values)
    text = ", ".join(f"{k} {v:.4g}" for k, v in values.items())
    print(f"\n{label}: {text}")


def ruckig_input(distance: float, a_max: float, j_max: float, v_max: float):
    inp = ruckig.InputParameter(1)
    inp.current_position = [0.0]
    inp.target_position = [distance]
    inp.max_velocity = [v_max]
    inp.max_acceleration = [a_max]
    inp.max_jerk = [j_max]
    return inp


def random_moves(n: int, seed: int = 3) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "distance": 10.0 ** rng.uniform(-6, 3, n) * rng.choice([-1.0, 1.0], n),
        "a_max": 10.0 ** rng.uniform(-2, 4, n),
        "j_max": 10.0 ** rng.uniform(-1, 5, n),
        "v_max": 10.0 ** rng.uniform(-3, 3, n),
    }


def ruckig_calculate_loop(moves: dict[str, np.ndarray], n: int):
    """A loop of ``calculate()`` over ``n`` prepared moves (the inputs are built first)."""
    keys = ("distance", "a_max", "j_max", "v_max")
    inputs = [ruckig_input(*(float(moves[k][i]) for k in keys)) for i in range(n)]
    otg, trajectory = ruckig.Ruckig(1), ruckig.Trajectory(1)

    def loop() -> None:
        for inp in inputs:
            otg.calculate(inp, trajectory)

    return loop


def test_plan_batch_against_ruckig(benchmark):
    moves = random_moves(N_PLAN)
    ours, theirs = alternate(lambda: plan_jerk_limited(**moves),
                             ruckig_calculate_loop(moves, N_RUCKIG_PLAN))
    ours, theirs = ours / N_PLAN, theirs / N_RUCKIG_PLAN
    ratio = theirs.min() / ours.min()
    report(benchmark, "plan 1e5 jerk-limited moves",
           ours_median_ns_per_move=1e9 * np.median(ours), ours_worst_ns_per_move=1e9 * ours.max(),
           ruckig_median_ns_per_move=1e9 * np.median(theirs),
           ruckig_worst_ns_per_move=1e9 * theirs.max(), ratio=ratio)
    plan = benchmark(plan_jerk_limited, **moves)
    assert plan.duration.shape == (N_PLAN,)
    assert ratio >= 5.0


def build_moves() -> list[tuple[float, dict[str, float | None]]]:
    """Short and long moves, with and without velocity limit (all four double-S cases)."""
    return [
        (d, {**POOL, "v_max": v})
        for d in (1e-5, 0.02, 0.2, 50.0)
        for v in (POOL["v_max"], None)
    ]


@pytest.mark.parametrize("name", list(LAWS))
def test_build_one_law(benchmark, name):
    spec = LAWS[name]
    calculate = ruckig_calculate_loop(random_moves(N_RUCKIG_PLAN), N_RUCKIG_PLAN)
    times, ratios = [], []
    for d, p in build_moves():
        ours, theirs = alternate(lambda d=d, p=p: [spec.build(d, **p) for _ in range(100)],
                                 calculate)
        times.append(ours.min() / 100)
        ratios.append(times[-1] / (theirs.min() / N_RUCKIG_PLAN))
    times, ratios = np.array(times), np.array(ratios)
    report(benchmark, f"build {name}", median_us=1e6 * np.median(times),
           worst_us=1e6 * times.max(), median_in_ruckig_calls=np.median(ratios),
           worst_in_ruckig_calls=ratios.max())
    law = benchmark(spec.build, 0.2, **POOL)
    assert law.duration > 0
    assert np.median(ratios) <= BUILD_BUDGET_IN_RUCKIG_CALLS[name]


def touching_snap_moves(n: int, seed: int) -> list[tuple[float, dict[str, float]]]:
    """Snap-limited moves whose ``v_max`` is reached without a cruise (a tail solved for):
    random limits, ``v_max`` between 70 % and 99.9 % of the peak velocity without it."""
    rng = np.random.default_rng(seed)
    moves = []
    while len(moves) < n:
        d, a, j, s = (float(10.0 ** rng.uniform(lo, hi))
                      for lo, hi in ((-5, 2), (-1, 4), (0, 5), (1, 7)))
        peak = ml.snap_limited(d, a_max=a, j_max=j, s_max=s).peaks[1]
        pool = {"a_max": a, "j_max": j, "s_max": s, "v_max": float(peak * rng.uniform(0.7, 0.999))}
        plan = plan_snap_limited(d, **pool)
        if np.array_equal(np.sign(plan.snap), _PULSE_SIGNS):  # pulses, not the cascade
            moves.append((d, pool))
    return moves


def test_build_snap_limited_over_random_moves(benchmark):
    """``snap_limited`` over seeded random moves (the eight benchmark moves are
    favourable): the median within the same 160 calls (50 us, about 125 measured); the
    moves touching ``v_max`` without a cruise, which solve a tail with a root inside each
    step, reported and their median held to 600 calls (about 300 measured, ~0.1 ms; they
    took 12-130 ms before the scalar planner)."""
    calculate = ruckig_calculate_loop(random_moves(N_RUCKIG_PLAN), N_RUCKIG_PLAN)
    rng = np.random.default_rng(8)
    moves = random_moves(60, seed=21)
    s_max = 10.0 ** rng.uniform(0, 7, 60)
    groups = {
        "random": [(float(moves["distance"][i]),
                    {"a_max": float(moves["a_max"][i]), "j_max": float(moves["j_max"][i]),
                     "s_max": float(s_max[i]), "v_max": float(moves["v_max"][i])})
                   for i in range(60)],
        "touching": touching_snap_moves(12, seed=22),
    }
    medians = {}
    for group, cases in groups.items():
        ratios = []
        for d, p in cases:
            ours, theirs = alternate(lambda d=d, p=p: [ml.snap_limited(d, **p) for _ in range(5)],
                                     calculate, rounds=3)
            ratios.append(ours.min() / 5 / (theirs.min() / N_RUCKIG_PLAN))
        medians[group] = float(np.median(ratios))
        report(benchmark, f"build snap_limited, {group} moves",
               median_in_ruckig_calls=medians[group],
               p90_in_ruckig_calls=float(np.percentile(ratios, 90)),
               worst_in_ruckig_calls=float(np.max(ratios)))
    law = benchmark(ml.snap_limited, *groups["touching"][0][:1], **groups["touching"][0][1])
    assert law.duration > 0
    assert medians["random"] <= BUILD_BUDGET_IN_RUCKIG_CALLS["snap_limited"]
    assert medians["touching"] <= 600


@pytest.mark.parametrize("name", list(LAWS))
def test_sample_one_law_against_ruckig(benchmark, name):
    law = LAWS[name].build(0.2, **POOL)
    t = np.linspace(0.0, law.duration, N_SAMPLES)
    shuffled = np.random.default_rng(4).permutation(t)

    otg, trajectory = ruckig.Ruckig(1), ruckig.Trajectory(1)
    otg.calculate(ruckig_input(0.2, POOL["a_max"], POOL["j_max"], POOL["v_max"]), trajectory)
    instants = np.linspace(0.0, trajectory.duration, N_RUCKIG_SAMPLES).tolist()

    def loop() -> None:
        for x in instants:
            trajectory.at_time(x)

    ours, theirs = alternate(lambda: law.evaluate_orders(t, (0, 1, 2, 3)), loop)
    ours, theirs = ours / N_SAMPLES, theirs / N_RUCKIG_SAMPLES
    unsorted = per_call(lambda: law.evaluate_orders(shuffled, (0, 1, 2, 3)), number=1,
                        repeat=3) / N_SAMPLES
    frame = per_call(lambda: law.sample(timepts=t), number=1, repeat=3) / N_SAMPLES
    ratio = theirs.min() / ours.min()
    report(benchmark, f"sample {name} at 1e6 instants",
           ours_median_ns=1e9 * np.median(ours), ours_worst_ns=1e9 * ours.max(),
           unsorted_median_ns=1e9 * np.median(unsorted),
           sample_frame_median_ns=1e9 * np.median(frame),
           ruckig_median_ns=1e9 * np.median(theirs), ruckig_worst_ns=1e9 * theirs.max(),
           ratio=ratio, ratio_unsorted=theirs.min() / unsorted.min())
    values = benchmark(law.evaluate_orders, t, (0, 1, 2, 3))
    assert values.shape == (4, N_SAMPLES)
    assert ratio >= SAMPLE_RATIO


def test_ruckig_oracle_law_matches_the_benchmarked_one():
    """The sampled Ruckig trajectory is the same move as the jerk-limited law."""
    law = ml.jerk_limited(0.2, a_max=POOL["a_max"], j_max=POOL["j_max"], v_max=POOL["v_max"])
    otg, trajectory = ruckig.Ruckig(1), ruckig.Trajectory(1)
    otg.calculate(ruckig_input(0.2, POOL["a_max"], POOL["j_max"], POOL["v_max"]), trajectory)
    assert math.isclose(trajectory.duration, law.duration, rel_tol=1e-12)
