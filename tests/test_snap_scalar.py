"""The snap-limited planner on one move given as plain numbers against the batch path.

A scalar call of ``plan_snap_limited`` runs the same candidates and closed forms on
Python floats, its bisections replaced by a bracketing false-position root finder;
the batch path (arrays) is unchanged. The plans must agree within 1e-12 of the move
time (they agree to a few units in the last place), the snaps exactly, over seeded
random sweeps from micrometres to kilometres with limits over many decades and over
every class of the planner, the touching moves (a tail ``tau`` solved for) included.
The law built from one move equals, to the last bit, the law integrated by
``Law.from_segments`` from the plan's phase states, as ``law_from_snap_plan`` built
it before.

``SNAP_SWEEP_N`` sets the size of the random sweeps (default 2000).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from test_law_programs import assert_same_law

import motion_laws as ml
from motion_laws import Law
from motion_laws._snap_optimal import (
    _PULSE_SIGNS,
    PHASES,
    _phase_sum,
    _root,
    _root_near,
    _scalar_peak_velocity,
    plan_snap_limited,
)
from motion_laws.law import Segment

SWEEP_N = int(os.environ.get("SNAP_SWEEP_N", "2000"))
FAR = 1e3
#: (a_max, j_max, v_max) with D = 1, s_max = 1: every class of test_snap_optimal.
CLASSES = [(FAR, FAR, None), (FAR, 0.8, None), (FAR, 0.2, None), (0.05, FAR, None),
           (0.05, 0.27, None), (0.1, 0.2, None), (FAR, FAR, 0.5), (FAR, 0.2, 0.36),
           (0.1, 0.2, 0.285), (FAR, FAR, 0.4), (FAR, 0.2, 0.33), (0.05, FAR, 0.19),
           (0.1, 0.2, 0.2), (FAR, FAR, 0.3), (FAR, FAR, 0.35), (FAR, 0.2, 0.3)]


def random_moves(rng: np.random.Generator, n: int):
    d = 10 ** rng.uniform(-6, 4, n) * rng.choice([-1.0, 1.0], n)
    a = 10 ** rng.uniform(-3, 5, n)
    j = 10 ** rng.uniform(-2, 7, n)
    s = 10 ** rng.uniform(-1, 9, n)
    v = 10 ** rng.uniform(-4, 3, n)
    return d, a, j, s, v


def candidate(plan) -> str:
    """Which candidate a plan is: ``u`` no velocity limit, ``b`` touching it, ``c`` cascade."""
    signs = np.sign(plan.snap) * np.sign(float(plan.distance))
    if not np.array_equal(signs[plan.durations > 0], _PULSE_SIGNS[plan.durations > 0]):
        return "c"
    return "b" if plan.durations[6] > 0 else "u"


def assert_scalar_equals_batch(d, a, j, s, v) -> set[str]:
    batch = plan_snap_limited(d, a_max=a, j_max=j, s_max=s, v_max=v)
    seen = set()
    for i in range(d.size):
        one = plan_snap_limited(float(d[i]), a_max=float(a[i]), j_max=float(j[i]),
                                s_max=float(s[i]), v_max=None if v is None else float(v[i]))
        assert one.durations.shape == (PHASES,)
        assert one.distance.shape == ()
        scale = float(batch.duration[i])
        error = np.max(np.abs(one.durations - batch.durations[i]))
        assert error <= 1e-12 * scale, (i, error / scale)
        np.testing.assert_array_equal(one.snap, batch.snap[i])
        seen.add(candidate(one))
    return seen


@pytest.mark.parametrize("with_v", [True, False])
def test_scalar_plans_equal_the_batch_over_a_random_sweep(with_v):
    rng = np.random.default_rng(20261215 + with_v)
    d, a, j, s, v = random_moves(rng, SWEEP_N)
    seen = assert_scalar_equals_batch(d, a, j, s, v if with_v else None)
    assert seen == {"u", "b", "c"} if with_v else "b" not in seen


def test_scalar_plans_equal_the_batch_in_every_class():
    seen = set()
    for a, j, v in CLASSES:
        for distance in (1.0, -3e-6, 2e3):
            # the same shape at another scale: D -> k^4 D, v -> k^3 v, a -> k^2 a, j -> k j
            k = abs(distance) ** 0.25
            args = [np.array([x]) for x in (distance, a * k**2, j * k)]
            vv = None if v is None else np.array([v * k**3])
            seen |= assert_scalar_equals_batch(*args, np.array([1.0]), vv)
    assert seen == {"u", "b", "c"}


def test_snap_limited_law_equals_the_general_integration(rng):
    """The generator's law against Law.from_segments on the plan's states (the reference)."""
    d, a, j, s, v = random_moves(rng, 300)
    for i in range(d.size):
        kwargs = dict(a_max=float(a[i]), j_max=float(j[i]), s_max=float(s[i]),
                      v_max=None if i % 3 == 0 else float(v[i]))
        law = ml.snap_limited(float(d[i]), **kwargs)
        plan = plan_snap_limited(float(d[i]), **kwargs)
        jerk, acc, _, _ = plan.states()
        segments = [
            Segment(h, (u,), start={3: float(jerk[k]), 2: float(acc[k])} if u == 0 else None)
            for k, (h, u) in enumerate(zip(plan.durations.tolist(), plan.snap.tolist(),
                                           strict=True))
            if h > 0
        ]
        reference = Law.from_segments("snap_limited", segments, top=4,
                                      distance=float(d[i]), limits=law.limits)
        assert_same_law(law, reference)
        assert_same_law(ml.law_from_snap_plan("snap_limited", plan, law.limits), reference)


def test_phase_sum_is_numpy_sum():
    rng = np.random.default_rng(7)
    rows = 10.0 ** rng.uniform(-12, 6, (20000, PHASES)) * (rng.random((20000, PHASES)) < 0.6)
    sums = rows.sum(axis=-1)
    assert all(_phase_sum(row) == total for row, total in zip(rows.tolist(), sums.tolist(),
                                                               strict=True))


def test_scalar_peak_velocity_is_the_plan_peak():
    rng = np.random.default_rng(8)
    d, a, j, s, v = random_moves(rng, 400)
    plans = plan_snap_limited(d, a_max=a, j_max=j, s_max=s, v_max=v)
    peaks = plans.peak(1)
    for i in range(d.size):
        assert _scalar_peak_velocity(plans.durations[i].tolist(),
                                     plans.snap[i].tolist()) == peaks[i]


def test_root_brackets_the_root_to_a_few_ulps():
    for root in (1e-100, 1e-12, 0.3, 1.0, 7e5):
        for fun in (lambda x, r=root: x - r, lambda x, r=root: (x - r) * (1 + (x - r) ** 2),
                    lambda x, r=root: x**3 - r**3):
            lo, hi = _root(fun, 0.0, 2.0 * root + 1.0)
            assert lo <= root <= hi or abs(0.5 * (lo + hi) - root) <= 4e-16 * root
            assert hi - lo <= 1e-15 * root
    assert _root(lambda x: x + 1.0, 0.0, 1.0) == (0.0, 0.0)  # a root beyond an end
    assert _root(lambda x: x - 5.0, 0.0, 1.0) == (1.0, 1.0)


def test_root_stops_where_the_excess_is_rounding():
    """With ``settled``, the root finder stops at a point where ``|fun| <= settled``, in
    no more evaluations than without, and still within a few ulps for a clean ``fun``."""
    rng = np.random.default_rng(13)
    totals = np.zeros(2)
    for _ in range(200):
        root = 10.0 ** rng.uniform(-8, 4)
        noise = 10.0 ** rng.uniform(-16, -13)

        def fun(x, root=root, noise=noise):
            # increasing, with a sign that is noise within `noise` of the root
            return (x - root) / root + noise * np.sin(1e9 * x / root)

        counted = []
        for settled in (0.0, 2 * noise):
            calls = [0]

            def counting(x, calls=calls):
                calls[0] += 1
                return fun(x)

            lo, hi = _root(counting, 0.0, 3.0 * root, settled=settled)
            counted.append(calls[0])
            x = 0.5 * (lo + hi)
            assert abs(x - root) <= 4 * noise * root + 1e-15 * root
            if settled and lo == hi:
                assert abs(fun(x)) <= settled
        assert counted[1] <= counted[0]
        totals += counted
    assert totals[1] < 0.8 * totals[0]  # the noise is not chased down to the last bits


def test_root_near_finds_the_same_root_from_any_window():
    """``_root_near`` brackets the same root as ``_root`` when its window (the last two
    roots of a sequence) holds the root, lies below it or above it."""
    for root in (1e-9, 0.3, 4e3):
        def fun(x, root=root):
            return (x - root) * (1.0 + ((x - root) / root) ** 2)

        lo, hi = 0.0, 5.0 * root
        want = 0.5 * sum(_root(fun, lo, hi))
        for last, before in ((root * (1 + 1e-9), root * (1 - 2e-9)),  # holds it
                             (root * 0.5, root * 0.49),  # below
                             (root * 2.0, root * 2.2),  # above
                             (root, None)):  # one root known: no window
            near = {2: (last, before)}
            got = _root_near(fun, lo, hi, near, 2, 0.0)
            assert abs(got - want) <= 4e-16 * root
            assert near[2] == (got, last)
        assert _root_near(fun, lo, hi, None, 2, 0.0) == want
