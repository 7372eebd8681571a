"""The vectorised phase-duration solvers and the law built from a plan.

A batch call equals the scalar calls to the last bit; plans broadcast; the widths
are ordered so that every level reaches its plateau; no limit is exceeded; the move
time never grows when a limit is raised and never beats the independent lower bounds
(a jerk limit only adds constraints to bang-bang acceleration; a move bounded by the
jerk alone lasts ``4 (D/2j)^(1/3)``). Optimality itself is checked against Ruckig in
``test_ruckig_oracle.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import motion_laws as ml
from motion_laws import (
    CascadePlan,
    ParameterError,
    law_from_plan,
    plan_bang_bang_acceleration,
    plan_jerk_limited,
    plan_snap_cascade,
)

PLANNERS = {
    "bang_bang_acceleration": (plan_bang_bang_acceleration, ("a_max",)),
    "jerk_limited": (plan_jerk_limited, ("a_max", "j_max")),
    # the box cascade (the time-optimal snap plan has its own tests in test_snap_optimal)
    "snap_limited": (plan_snap_cascade, ("a_max", "j_max", "s_max")),
}
RANGES = {"a_max": (-2, 4), "j_max": (-1, 5), "s_max": (0, 6), "v_max": (-3, 3)}


def random_batch(rng: np.random.Generator, n: int, limits: tuple[str, ...]) -> dict:
    """Signed distances 1e-6..1e3 m and each limit over six decades, log-uniform."""
    batch = {"distance": 10.0 ** rng.uniform(-6, 3, n) * rng.choice([-1.0, 1.0], n)}
    for name in (*limits, "v_max"):
        batch[name] = 10.0 ** rng.uniform(*RANGES[name], n)
    return batch


def scalar_kwargs(batch: dict, i: int, with_v: bool) -> dict:
    kwargs = {k: float(v[i]) for k, v in batch.items() if k != "distance"}
    if not with_v:
        kwargs.pop("v_max")
    return kwargs


# ``x**3`` of NumPy is not always the same on a 0-d array and inside a batch (its SIMD
# loop differs from the scalar one by an ulp), and the snap solver uses it: a few ulps
# there (measured <= 2 over 20000 moves).
ULPS = {"bang_bang_acceleration": 0, "jerk_limited": 0, "snap_limited": 4}


@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize("with_v", [True, False])
def test_batch_equals_scalar_calls_bitwise(name, with_v, rng, sweep_size):
    """A move planned alone equals the same move inside a batch, to the last bit."""
    planner, limits = PLANNERS[name]
    rtol = ULPS[name] * np.finfo(float).eps
    batch = random_batch(rng, sweep_size, limits)
    kwargs = {k: v for k, v in batch.items() if k != "distance" and (with_v or k != "v_max")}
    plan = planner(batch["distance"], **kwargs)
    assert plan.widths.shape == (sweep_size, len(limits) + 1)
    assert plan.order == len(limits) + 1
    for i in range(sweep_size):
        one = planner(float(batch["distance"][i]), **scalar_kwargs(batch, i, with_v))
        assert one.distance.shape == ()
        assert one.widths.shape == (plan.order,)
        np.testing.assert_allclose(one.widths, plan.widths[i], rtol=rtol, atol=0)
        np.testing.assert_allclose(one.duration, plan.duration[i], rtol=2 * rtol, atol=0)


@pytest.mark.parametrize("reach", ["all", "none", "mixed", "one"])
def test_jerk_batch_reaching_the_acceleration_everywhere_or_nowhere_equals_scalar_calls(
    reach, rng
):
    """Batches whose moves all reach ``a_max`` (no triangle computed), none (no select,
    zero distances among them) or some: each move equals its scalar call to the bit."""
    n = 200
    a = 10.0 ** rng.uniform(0, 3, n)
    j = 10.0 ** rng.uniform(0, 4, n)
    v = 10.0 ** rng.uniform(-3, 3, n)
    reached = 2.0 * a**3 / j**2  # the shortest move reaching a_max without a velocity limit
    factor = {"all": 10.0 ** rng.uniform(0.01, 3, n), "none": 10.0 ** rng.uniform(-4, -0.01, n),
              "mixed": 10.0 ** rng.uniform(-2, 2, n), "one": np.ones(n)}[reach]
    distance = reached * factor * rng.choice([-1.0, 1.0], n)
    if reach != "all":
        distance[::17] = 0.0  # a zero move does not reach a_max
    if reach == "all":
        v = np.maximum(v, 2.0 * a * a / j)  # a velocity limit above the acceleration phase's
    for v_max in (None, v):
        plan = plan_jerk_limited(distance, a_max=a, j_max=j, v_max=v_max)
        reaches = plan.widths[:, 1] != plan.widths[:, 2]
        if reach == "all":
            assert reaches.all()
        if reach == "none":
            assert not reaches.any()
        for i in range(n):
            one = plan_jerk_limited(float(distance[i]), a_max=float(a[i]), j_max=float(j[i]),
                                    v_max=None if v_max is None else float(v[i]))
            assert one.widths.tobytes() == plan.widths[i].tobytes()


@pytest.mark.parametrize("name", list(PLANNERS))
def test_scalar_types_agree(name):
    planner, limits = PLANNERS[name]
    kwargs = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0}
    kwargs = {k: kwargs[k] for k in limits}
    reference = planner(0.2, **kwargs, v_max=1.0)
    for distance in (np.float64(0.2), np.array(0.2), np.array([0.2])):
        other = planner(distance, **kwargs, v_max=1.0)
        np.testing.assert_array_equal(other.widths.reshape(-1), reference.widths)
    as_int = planner(2, **{k: int(v) for k, v in kwargs.items()}, v_max=1)
    as_float = planner(2.0, **{k: float(int(v)) for k, v in kwargs.items()}, v_max=1.0)
    np.testing.assert_array_equal(as_int.widths, as_float.widths)


@pytest.mark.parametrize("name", list(PLANNERS))
def test_broadcasting(name):
    planner, limits = PLANNERS[name]
    distance = np.array([[-0.3], [0.0], [0.2], [5.0]])  # (4, 1)
    a_max = np.array([0.5, 20.0, 300.0])  # (3,)
    kwargs = {"j_max": 242.0, "s_max": 5000.0}
    kwargs = {k: kwargs[k] for k in limits if k != "a_max"}
    plan = planner(distance, a_max=a_max, **kwargs, v_max=1.0)
    assert plan.distance.shape == (4, 3)
    assert plan.widths.shape == (4, 3, len(limits) + 1)
    assert plan.duration.shape == (4, 3)
    for i in range(4):
        for k in range(3):
            one = planner(float(distance[i, 0]), a_max=float(a_max[k]), **kwargs, v_max=1.0)
            np.testing.assert_array_equal(one.widths, plan.widths[i, k])
    np.testing.assert_array_equal(plan.widths[1], 0.0)
    with pytest.raises(ValueError, match=r"shape mismatch|broadcast"):
        planner(np.ones(3), a_max=np.ones(2), **kwargs)


@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize("with_v", [True, False])
def test_widths_ordered_and_limits_respected(name, with_v, rng, sweep_size):
    planner, limits = PLANNERS[name]
    batch = random_batch(rng, sweep_size, limits)
    kwargs = {k: v for k, v in batch.items() if k != "distance" and (with_v or k != "v_max")}
    plan = planner(batch["distance"], **kwargs)
    w = plan.widths
    assert np.all(w > 0)
    # every level reaches its plateau: w_k >= w_(k+1) + ... + w_n
    for k in range(plan.order - 1):
        assert np.all(w[:, k] >= w[:, k + 1 :].sum(axis=1) * (1 - 1e-12))
    np.testing.assert_allclose(plan.duration, w.sum(axis=1), rtol=0, atol=0)
    for order, limit in enumerate(("v_max", *limits), start=1):
        if limit in kwargs:
            assert np.all(plan.peak(order) <= kwargs[limit] * (1 + 1e-12)), limit
    # the peaks reached are |D| / (w_1 ... w_k)
    np.testing.assert_allclose(
        plan.peak(2), np.abs(batch["distance"]) / (w[:, 0] * w[:, 1]), rtol=1e-15
    )


def test_peak_rejects_orders_outside_the_cascade():
    plan = plan_jerk_limited(0.2, a_max=20.0, j_max=242.0)
    for order in (0, 4):
        with pytest.raises(ValueError, match=rf"order must be an integer in 1\.\.3, got {order}"):
            plan.peak(order)


def log_uniform(low_exp: float, high_exp: float) -> st.SearchStrategy[float]:
    return st.floats(low_exp, high_exp).map(lambda e: 10.0**e)


@given(
    distance=log_uniform(-6, 3),
    a_max=log_uniform(*RANGES["a_max"]),
    j_max=log_uniform(*RANGES["j_max"]),
    v_max=st.none() | log_uniform(*RANGES["v_max"]),
    raise_by=log_uniform(-9, 1),
    which=st.sampled_from(["distance", "a_max", "j_max", "v_max"]),
)
def test_jerk_limited_duration_monotone_and_above_lower_bounds(
    distance, a_max, j_max, v_max, raise_by, which
):
    kwargs = {"a_max": a_max, "j_max": j_max, "v_max": v_max}
    T = float(plan_jerk_limited(distance, **kwargs).duration)
    # independent lower bounds
    T_bang = float(plan_bang_bang_acceleration(distance, a_max=a_max, v_max=v_max).duration)
    assert T >= T_bang * (1 - 1e-14)
    assert T >= 4.0 * (distance / (2.0 * j_max)) ** (1 / 3) * (1 - 1e-14)
    if v_max is not None:
        assert T >= distance / v_max * (1 - 1e-14)
    # raising a limit never slows the move; a longer move never takes less time
    if which == "distance":
        longer = float(plan_jerk_limited(distance * (1 + raise_by), **kwargs).duration)
        assert longer >= T * (1 - 1e-14)
    elif kwargs[which] is not None:
        kwargs[which] *= 1 + raise_by
        assert float(plan_jerk_limited(distance, **kwargs).duration) <= T * (1 + 1e-14)


@given(
    distance=log_uniform(-6, 3),
    a_max=log_uniform(*RANGES["a_max"]),
    v_max=st.none() | log_uniform(*RANGES["v_max"]),
)
def test_bang_bang_lower_bounds(distance, a_max, v_max):
    T = float(plan_bang_bang_acceleration(distance, a_max=a_max, v_max=v_max).duration)
    assert T >= 2.0 * math.sqrt(distance / a_max) * (1 - 1e-15)
    if v_max is not None:
        assert T >= distance / v_max * (1 - 1e-15)


@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize("with_v", [True, False])
def test_law_from_plan_matches_the_plan(name, with_v, rng):
    planner, limits = PLANNERS[name]
    batch = random_batch(rng, 200, limits)
    for i in range(200):
        kwargs = scalar_kwargs(batch, i, with_v)
        plan = planner(float(batch["distance"][i]), **kwargs)
        if name == "snap_limited":  # the registry's snap law is the time-optimal one
            law = law_from_plan(name, plan, kwargs)
        else:
            law = ml.LAWS[name].function(float(batch["distance"][i]), **kwargs)
        assert law.duration == pytest.approx(float(plan.duration), rel=1e-14)
        for order in range(1, plan.order + 1):
            assert law.peaks[order] == pytest.approx(float(plan.peak(order)), rel=1e-12)
        if plan.order < 4:
            assert math.isinf(law.peaks[plan.order + 1])
        direct = law_from_plan(name, plan, law.limits)
        np.testing.assert_array_equal(direct.coeffs, law.coeffs)
        np.testing.assert_array_equal(direct.breaks, law.breaks)


def test_law_from_plan_takes_one_move():
    plan = plan_jerk_limited(np.array([0.1, 0.2]), a_max=20.0, j_max=242.0)
    with pytest.raises(ParameterError, match=r"single move, got distance of shape \(2,\)"):
        law_from_plan("jerk_limited", plan, {})


def test_law_from_plan_rejects_unordered_widths():
    plan = CascadePlan(distance=np.array(1.0), widths=np.array([0.1, 0.5]))
    with pytest.raises(ParameterError, match=r"w_k >= w_\(k\+1\).*got \[0\.1, 0\.5\]"):
        law_from_plan("bang_bang_acceleration", plan, {})


def test_law_from_plan_of_zero_move():
    plan = plan_snap_cascade(-0.0, a_max=1.0, j_max=1.0, s_max=1.0)
    law = law_from_plan("snap_limited", plan, {})
    assert law.duration == 0.0
    assert law.n_segments == 0


@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize(
    ("limit", "value", "shown"),
    [("a_max", 0.0, "0.0"), ("a_max", -1.0, "-1.0"), ("v_max", math.inf, "inf"),
     ("v_max", math.nan, "nan"), ("distance", math.nan, "nan"), ("distance", -math.inf, "-inf")],
)
def test_planners_reject_bad_arrays(name, limit, value, shown):
    planner, limits = PLANNERS[name]
    kwargs = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0}
    kwargs = {k: kwargs[k] for k in limits}
    distance = np.array([0.1, 0.2, 0.3])
    if limit == "distance":
        distance[1] = value
    else:
        kwargs[limit] = np.array([1.0, value, 2.0])
    rule = "finite" if limit == "distance" else "a finite number > 0"
    with pytest.raises(ParameterError, match=rf"{limit} must be {rule}, got {shown}"):
        planner(distance, **kwargs)
    # and the same for a single move given as a plain number
    if limit == "distance":
        distance = value
    else:
        kwargs[limit] = value
        distance = 0.2
    with pytest.raises(ParameterError, match=rf"{limit} must be {rule}, got {shown}"):
        planner(distance, **kwargs)
