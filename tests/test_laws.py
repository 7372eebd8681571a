"""The seven motion laws: registry-driven invariants, golden values, bad input.

Layers (the Ruckig oracle is in ``test_ruckig_oracle.py``, the planners in
``test_planning.py``):

1. Invariants of every law in :data:`motion_laws.LAWS`, over hypothesis-drawn moves
   (distances 1e-6..1e3 m, each limit over six decades, log-uniform) and a seeded
   sweep of ``MOTION_LAWS_SWEEP // 20`` moves per law: exact distance, rest at both
   ends, every limit respected on dense samples, peaks equal to the dense maxima,
   monotone position, continuity up to the promised order at every breakpoint and a
   jump of the next order, mirror symmetry, zero distance, time scaling.
2. Golden values from closed forms derived here, independently of the package:
   Table 1, bang-bang and double-S durations in each case, the smooth laws' formulas.
3. Bad input: every error names the parameter and the offending value.

Tolerances: ``1e-12`` relative on the distance (a few roundings of the segment-local
Taylor steps, ~1e-15, with margin); ``1e-9`` relative on limits and continuity (the
issue's figure; the measured worst cases are ~1e-14). A dense maximum may fall short
of the exact peak by the sampling error of a smooth maximum, ``< 1e-4`` relative with
257 samples per segment.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from numpy.polynomial import Polynomial

import motion_laws as ml
from motion_laws import LAWS, ParameterError

NAMES = list(LAWS)
BANG_BANG = [name for name, spec in LAWS.items() if spec.family == "bang-bang"]
SMOOTH = [name for name, spec in LAWS.items() if spec.family != "bang-bang"]
LIMIT_ORDER = {"v_max": 1, "a_max": 2, "j_max": 3, "s_max": 4}
LIMIT_RANGES = {
    "a_max": (1e-2, 1e4),
    "j_max": (1e-1, 1e5),
    "s_max": (1.0, 1e6),
    "v_max": (1e-3, 1e3),
}
DISTANCE_RANGE = (1e-6, 1e3)
RTOL_DISTANCE = 1e-12
RTOL_LIMIT = 1e-9
RTOL_DENSE_PEAK = 1e-4
PER_SEGMENT = 257
REFERENCE_POOL = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0, "v_max": 100 / 60}


# --------------------------------------------------------------------------- strategies
def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Floats whose logarithm is uniform on ``[log10 low, log10 high]``."""
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0**e)


distances = st.builds(
    lambda magnitude, sign: sign * magnitude,
    log_uniform(*DISTANCE_RANGE),
    st.sampled_from([1.0, -1.0]),
)
pools = st.fixed_dictionaries(
    {
        "a_max": log_uniform(*LIMIT_RANGES["a_max"]),
        "j_max": log_uniform(*LIMIT_RANGES["j_max"]),
        "s_max": log_uniform(*LIMIT_RANGES["s_max"]),
        "v_max": st.none() | log_uniform(*LIMIT_RANGES["v_max"]),
    }
)


def seeded_moves(n: int, seed: int) -> list[tuple[float, dict[str, float | None]]]:
    """``n`` moves drawn log-uniformly over the same ranges as the strategies."""
    rng = np.random.default_rng(seed)

    def draw(low: float, high: float) -> float:
        return float(10.0 ** rng.uniform(math.log10(low), math.log10(high)))

    moves = []
    for _ in range(n):
        distance = draw(*DISTANCE_RANGE) * rng.choice([-1.0, 1.0])
        pool = {name: draw(*bounds) for name, bounds in LIMIT_RANGES.items()}
        if rng.random() < 0.25:
            pool["v_max"] = None
        moves.append((float(distance), pool))
    return moves


# --------------------------------------------------------------------------- helpers
def _harmonic_derivative(w: float, hc: float, hs: float, x: float, order: int) -> float:
    """``d^order/du^order [hc cos(w u) + hs sin(w u)]`` at ``u = x``."""
    c, s = math.cos(w * x), math.sin(w * x)
    value, slope = hc * c + hs * s, hs * c - hc * s
    return w**order * (value, slope, -value, -slope)[order % 4]


def left_limit(law: ml.Law, i: int, order: int) -> float:
    """Derivative ``order`` at the end of segment ``i``, from its own local expression."""
    h = law.durations[i]
    coeffs = law.coeffs[:, i]
    value = float(np.polyval(np.polyder(coeffs, order), h)) if order < coeffs.size else 0.0
    if law.harmonic is not None:
        value += _harmonic_derivative(*law.harmonic[:, i], h, order)
    return value


def right_limit(law: ml.Law, i: int, order: int) -> float:
    """Derivative ``order`` at the start of segment ``i``, from its own local expression."""
    coeffs = law.coeffs[:, i]
    k = coeffs.size
    value = float(coeffs[k - 1 - order]) * math.factorial(order) if order < k else 0.0
    if law.harmonic is not None:
        value += _harmonic_derivative(*law.harmonic[:, i], 0.0, order)
    return value


def breakpoint_jumps(law: ml.Law, order: int) -> np.ndarray:
    """``|right - left|`` of the derivative ``order`` at every breakpoint, ends included."""
    m = law.n_segments
    final = law.distance if order == 0 else 0.0
    left = [0.0] + [left_limit(law, i, order) for i in range(m)]
    right = [right_limit(law, i, order) for i in range(m)] + [final]
    return np.abs(np.subtract(right, left))


def dense_times(law: ml.Law, per_segment: int = PER_SEGMENT) -> np.ndarray:
    """A sorted grid over ``[0, T_f]``: every segment sampled, both sides of every breakpoint."""
    b = law.breaks
    frac = np.linspace(0.0, 1.0, per_segment)
    inner = (b[:-1, None] + (b[1:] - b[:-1])[:, None] * frac).ravel()
    edges = np.concatenate([b, np.nextafter(b, -np.inf), np.nextafter(b, np.inf)])
    t = np.sort(np.concatenate([inner, edges]))
    return t[(t >= 0.0) & (t <= law.duration)]


def has_cruise(law: ml.Law) -> bool:
    """A segment at constant, non-zero velocity (no acceleration at all)."""
    k = law.coeffs.shape[0]
    for i in range(law.n_segments):
        curved = np.any(law.coeffs[: k - 2, i] != 0.0)
        harmonic = law.harmonic is not None and np.any(law.harmonic[1:, i] != 0.0)
        if not curved and not harmonic and law.coeffs[k - 2, i] != 0.0:
            return True
    return False


def respected_limits(spec: ml.LawSpec, pool: dict[str, float | None]) -> dict[str, float]:
    names = [*spec.limits, "v_max"]
    return {name: pool[name] for name in names if pool.get(name) is not None}


def expected_continuity(spec: ml.LawSpec, law: ml.Law) -> int:
    return spec.continuity_cruise if has_cruise(law) else spec.continuity


# --------------------------------------------------------------------------- invariants
def check_invariants(spec: ml.LawSpec, distance: float, pool: dict[str, float | None]) -> None:
    """Every invariant of one law on one move; the message names the move."""
    law = spec.build(distance, **pool)
    case = f"{spec.name}({distance!r}, {pool})"
    T = law.duration
    assert law.name == spec.name
    assert T > 0.0, case
    assert math.isfinite(T), case
    assert law.distance == distance, case

    # exact distance: the last segment's own end value, and the held final state
    end = left_limit(law, law.n_segments - 1, 0)
    assert abs(end - distance) <= RTOL_DISTANCE * abs(distance), (case, end)
    outside = np.array([-1.0 - T, -0.5 * T, -1e-300, T, T + 1e-9, 2.0 * T + 1.0])
    held = law.evaluate_orders(outside, range(5))
    np.testing.assert_array_equal(held[:, :3], 0.0, err_msg=case)
    np.testing.assert_array_equal(held[0, 3:], distance, err_msg=case)
    np.testing.assert_array_equal(held[1:, 3:], 0.0, err_msg=case)

    continuity = expected_continuity(spec, law)
    assert law.continuity == continuity, case
    # rest at both ends: every promised derivative starts and ends at zero
    assert right_limit(law, 0, 0) == 0.0, case
    for order in range(1, continuity + 1):
        scale = law.peaks[order]
        assert abs(right_limit(law, 0, order)) <= 1e-15 * scale, (case, order)
        assert abs(left_limit(law, law.n_segments - 1, order)) <= RTOL_LIMIT * scale, (case, order)

    # continuity up to the promise at every breakpoint, and a real jump just above it
    scales = [abs(distance), *(law.peaks[k] for k in range(1, 5))]
    for order in range(continuity + 1):
        jump = breakpoint_jumps(law, order).max()
        assert jump <= RTOL_LIMIT * scales[order], (case, order, jump)
    if continuity + 1 <= 4:
        order = continuity + 1
        assert math.isfinite(scales[order]), (case, order)
        assert breakpoint_jumps(law, order).max() > 0.1 * scales[order], (case, order)
        for above in range(order + 1, 5):
            assert math.isinf(law.peaks[above]), (case, above)

    # dense samples: limits, peaks, monotone position
    t = dense_times(law)
    values = law.evaluate_orders(t, range(5))
    for name, limit in respected_limits(spec, pool).items():
        order = LIMIT_ORDER[name]
        dense = np.abs(values[order]).max()
        assert dense <= limit * (1.0 + RTOL_LIMIT), (case, name, dense / limit - 1.0)
        assert law.peaks[order] <= limit * (1.0 + RTOL_LIMIT), (case, name)
    for order in range(1, 5):
        peak = law.peaks[order]
        if math.isinf(peak):
            continue
        dense = np.abs(values[order]).max()
        assert dense <= peak * (1.0 + RTOL_LIMIT), (case, order, dense, peak)
        assert dense >= peak * (1.0 - RTOL_DENSE_PEAK), (case, order, dense, peak)
    sign = math.copysign(1.0, distance)
    assert np.all(np.diff(sign * values[0]) >= -1e-13 * abs(distance)), case
    assert np.all(sign * values[1] >= -1e-12 * law.peaks[1]), case
    assert np.all(sign * values[0] >= -1e-13 * abs(distance)), case
    assert np.all(sign * values[0] <= abs(distance) * (1.0 + 1e-13)), case


@pytest.mark.parametrize("name", NAMES)
@given(distance=distances, pool=pools)
def test_invariants_hypothesis(name, distance, pool):
    check_invariants(LAWS[name], distance, pool)


@pytest.mark.parametrize("name", NAMES)
def test_invariants_seeded_sweep(name, sweep_size):
    for distance, pool in seeded_moves(max(sweep_size // 20, 10), seed=NAMES.index(name)):
        check_invariants(LAWS[name], distance, pool)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("v_max", [None, 0.5])
def test_invariants_reference_move(name, v_max):
    """The paper's bench (0.2 m, 20 m/s^2, 242 m/s^3), with and without a cruise."""
    check_invariants(LAWS[name], 0.2, {**REFERENCE_POOL, "v_max": v_max})


@pytest.mark.parametrize("name", NAMES)
def test_continuity_check_can_fail(name):
    """The jump detector sees a jump one order above the promise, so it is not vacuous."""
    law = LAWS[name].build(0.2, **REFERENCE_POOL)
    order = expected_continuity(LAWS[name], law) + 1
    if order <= 4:
        assert breakpoint_jumps(law, order).max() > 0.5 * law.peaks[order]


@pytest.mark.parametrize("name", NAMES)
@given(distance=distances, pool=pools)
def test_negative_distance_mirrors(name, distance, pool):
    forward = LAWS[name].build(abs(distance), **pool)
    backward = LAWS[name].build(-abs(distance), **pool)
    assert backward.duration == forward.duration
    assert backward.distance == -forward.distance
    t = np.concatenate([[-1.0], dense_times(forward, 9), [forward.duration + 1.0]])
    np.testing.assert_array_equal(backward.evaluate_orders(t), -forward.evaluate_orders(t))
    assert backward.peaks == forward.peaks


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("zero", [0.0, -0.0])
def test_zero_distance_gives_zero_duration(name, zero):
    law = LAWS[name].build(zero, **REFERENCE_POOL)
    assert law.duration == 0.0
    assert law.n_segments == 0
    t = np.array([-1.0, 0.0, 1.0])
    np.testing.assert_array_equal(law.evaluate_orders(t), 0.0)
    assert law.peaks == ml.Peaks(0.0, 0.0, 0.0, 0.0)
    assert law.sample(dt=0.1)["time"].tolist() == [0.0]


@pytest.mark.parametrize("name", NAMES)
@given(
    distance=distances,
    pool=pools,
    factor=log_uniform(1e-3, 1e3),
    fractions=st.lists(st.floats(0.02, 0.98), min_size=1, max_size=5),
)
def test_scaled_keeps_shape(name, distance, pool, factor, fractions):
    law = LAWS[name].build(distance, **pool)
    duration = factor * law.duration
    scaled = law.scaled(duration=duration)
    k = duration / law.duration
    assert scaled.duration / law.duration == pytest.approx(factor, rel=1e-14)
    assert scaled.duration == pytest.approx(duration, rel=1e-14)
    assert scaled.distance == law.distance
    assert scaled.name == law.name
    assert dict(scaled.limits) == {"duration": duration}
    # the representation: every segment is the same local expression in u' = k u
    np.testing.assert_allclose(scaled.durations, law.durations * k, rtol=1e-15, atol=0)
    powers = np.arange(law.coeffs.shape[0] - 1, -1, -1)[:, None]
    np.testing.assert_allclose(scaled.coeffs * k**powers, law.coeffs, rtol=1e-15, atol=0)
    if law.harmonic is not None:
        np.testing.assert_allclose(scaled.harmonic[0] * k, law.harmonic[0], rtol=4e-16)
        np.testing.assert_array_equal(scaled.harmonic[1:], law.harmonic[1:])
    # evaluated: x_scaled(k t) = x(t) for the continuous orders, to 1e-9 of each peak plus
    # what a rounding of the instant k t (a few ulps of T_f) changes
    continuity = law.continuity
    u = np.asarray(fractions)
    t = (law.breaks[:-1, None] + law.durations[:, None] * u).ravel()
    original = law.evaluate_orders(t, range(continuity + 1))
    again = scaled.evaluate_orders(k * t, range(continuity + 1))
    spacing = 4.0 * np.spacing(scaled.duration)
    for order in range(continuity + 1):
        scale = abs(distance) if order == 0 else scaled.peaks[order]
        atol = RTOL_LIMIT * scale + spacing * scaled.peaks[order + 1]
        np.testing.assert_allclose(again[order], original[order] * k**-order, rtol=0, atol=atol)
    for order in range(1, 5):
        if math.isinf(law.peaks[order]):
            assert math.isinf(scaled.peaks[order])
        else:
            assert scaled.peaks[order] == pytest.approx(law.peaks[order] * k**-order, rel=1e-9)


def test_evaluate_shapes_and_orders():
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0, v_max=100 / 60)
    t = np.linspace(0.0, law.duration, 12).reshape(3, 4)
    assert law.evaluate(t, 2).shape == (3, 4)
    assert law.evaluate_orders(t, (3, 0)).shape == (2, 3, 4)
    np.testing.assert_array_equal(law.evaluate_orders(t, (3, 0))[1], law.evaluate(t))
    assert law.evaluate(0.1, 1).shape == ()
    assert law.evaluate_orders(t, ()).shape == (0, 3, 4)
    df = law.sample(dt=1e-3)
    assert list(df.columns) == ["time", *ml.DERIVATIVE_NAMES]
    assert df["time"].iloc[0] == 0.0
    assert df["time"].iloc[-1] == law.duration
    assert np.all(np.diff(df["time"]) > 0)
    np.testing.assert_array_equal(df["acceleration"], law.evaluate(df["time"], 2))
    at = law.sample(timepts=[0.0, 0.1])
    np.testing.assert_array_equal(at["position"], law.evaluate([0.0, 0.1]))


def test_law_is_immutable():
    law = ml.minimum_jerk(0.2, a_max=20.0)
    with pytest.raises(AttributeError):
        law.distance = 1.0
    with pytest.raises(ValueError, match="read-only"):
        law.coeffs[0, 0] = 1.0
    with pytest.raises(TypeError):
        law.limits["a_max"] = 1.0


@pytest.mark.parametrize("name", list(LAWS))
def test_law_pickles_and_copies(name):
    """A law crosses processes (pickle) and copies to the same value, still immutable."""
    import copy
    import pickle

    pool = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0, "v_max": 100 / 60}
    for law in (LAWS[name].build(0.2, **pool), LAWS[name].build(-3e-6, **pool),
                ml.tuning.shape(LAWS[name].build(0.2, **pool), ml.shapers.zvd(12.1, 0.05))):
        for back in (pickle.loads(pickle.dumps(law)), copy.deepcopy(law), copy.copy(law)):
            assert type(back) is ml.Law
            assert (back.name, back.distance, dict(back.limits)) == (
                law.name, law.distance, dict(law.limits))
            for field in ("breaks", "coeffs", "durations", "harmonic"):
                ours, theirs = getattr(back, field), getattr(law, field)
                assert (ours is None) == (theirs is None), field
                if ours is not None:
                    assert ours.tobytes() == theirs.tobytes(), field
                    assert not ours.flags.writeable, field
            t = np.linspace(-0.1, law.duration + 0.1, 101)
            np.testing.assert_array_equal(back.evaluate_orders(t), law.evaluate_orders(t))
            with pytest.raises(TypeError):
                back.limits["a_max"] = 1.0


# --------------------------------------------------------------------------- regressions
@pytest.mark.parametrize(
    ("name", "distance", "pool"),
    [
        # a jerk step of 0.5 us at t = 8 s: evaluated past its end, it overshot a_max
        ("jerk_limited", 0.4072330174790511,
         {"a_max": 0.022048375774884194, "j_max": 43508.08383325195, "v_max": None}),
        # a cruise of 1.2e5 s after 0.03 s of acceleration: the rounding residue of the
        # acceleration carried into the cruise moved the end by a factor 4
        ("snap_limited", 459.3207482118097,
         {"a_max": 154.9609042366643, "j_max": 13.39599075757125,
          "s_max": 586580.0753003288, "v_max": 0.003991704137497406}),
        ("jerk_limited", 1e3, {"a_max": 1e4, "j_max": 1e5, "v_max": 1e-3}),
        ("snap_limited", 1e3, {"a_max": 1e4, "j_max": 1e5, "s_max": 1e6, "v_max": 1e-3}),
        ("snap_limited", 1e-6, {"a_max": 1e-2, "j_max": 1e-1, "s_max": 1.0, "v_max": 1e3}),
    ],
)
def test_extreme_moves(name, distance, pool):
    check_invariants(LAWS[name], distance, {**REFERENCE_POOL, **pool})


# --------------------------------------------------------------------------- golden values
def _max_abs_second_derivative(position: Polynomial) -> float:
    """``max |p''|`` on [0, 1], from the real roots of ``p'''`` (numpy roots)."""
    second = position.deriv(2)
    candidates = [0.0, 1.0] + [
        r.real for r in position.deriv(3).roots() if abs(r.imag) < 1e-12 and 0 < r.real < 1
    ]
    return max(abs(second(s)) for s in candidates)


def _snap_only_increase() -> float:
    """Table 1's upper end for the time-optimal snap-limited law, by direct integration.

    With only the snap limit active the time-optimal rest-to-rest move is snap
    ``+s, -s, +s, -s`` (three switchings, Pontryagin) at ``t1, T/2, T - t1`` with
    ``t1 = (1 - 1/sqrt2) T/2`` (the value that brings jerk, acceleration and velocity
    back to rest). Integrate it piecewise with exact polynomials (s = 1, T = 2) and
    compare with bang-bang acceleration at the same distance and peak acceleration.
    """
    t1 = 1.0 - 1.0 / math.sqrt(2.0)
    phases = [(t1, 1.0), (1.0 - t1, -1.0), (1.0 - t1, 1.0), (t1, -1.0)]
    state = [0.0, 0.0, 0.0, 0.0]  # position, velocity, acceleration, jerk
    a_peak = 0.0
    for h, snap in phases:
        local = Polynomial([*(c / math.factorial(k) for k, c in enumerate(state)), snap / 24.0])
        acc = local.deriv(2)
        for u in [0.0, h, *(r.real for r in acc.deriv().roots() if 0 < r.real < h)]:
            a_peak = max(a_peak, abs(acc(u)))
        state = [local.deriv(k)(h) for k in range(4)]
    assert max(abs(state[1]), abs(state[2]), abs(state[3])) < 1e-14  # at rest
    return 2.0 / (2.0 * math.sqrt(state[0] / a_peak)) - 1.0


MINIMUM_JERK = Polynomial([0, 0, 0, 10, -15, 6])
MINIMUM_SNAP = Polynomial([0, 0, 0, 0, 35, -84, 70, -20])
TABLE_1 = {
    # law: duration / bang-bang duration - 1, at equal distance and peak acceleration
    "bang_bang_acceleration": 0.0,
    "jerk_limited": math.sqrt(2.0) - 1.0,  # triangular acceleration
    "snap_limited": _snap_only_increase(),  # only the snap limit active (paper: +44 %)
    "sine_acceleration": math.sqrt(2.0 * math.pi) / 2.0 - 1.0,
    "sine_squared_acceleration": math.sqrt(2.0) - 1.0,
    "minimum_jerk": math.sqrt(10.0 / math.sqrt(3.0)) / 2.0 - 1.0,
    "minimum_snap": math.sqrt(_max_abs_second_derivative(MINIMUM_SNAP)) / 2.0 - 1.0,
}
TABLE_1_PERCENT = {
    "bang_bang_acceleration": 0.0, "jerk_limited": 41.4, "snap_limited": 43.5,
    "sine_acceleration": 25.3, "sine_squared_acceleration": 41.4, "minimum_jerk": 20.1,
    "minimum_snap": 37.1,
}


def test_closed_form_peaks_of_the_polynomials():
    assert _max_abs_second_derivative(MINIMUM_JERK) == pytest.approx(10 / math.sqrt(3), rel=1e-14)
    # T = sqrt(a_n D / A) against 2 sqrt(D / A): increase = sqrt(a_n) / 2 - 1
    assert _max_abs_second_derivative(MINIMUM_SNAP) == pytest.approx(7.5132, abs=1e-4)


@pytest.mark.parametrize(("distance", "a_max"), [(0.2, 20.0), (1e-4, 0.5), (50.0, 3e3)])
def test_table_1(distance, a_max):
    table = ml.move_time_increase(distance, a_max=a_max).set_index("law")
    assert list(table.index) == NAMES
    for name, increase in TABLE_1.items():
        assert table.loc[name, "increase"] == pytest.approx(increase, abs=1e-12), name
        assert round(100 * table.loc[name, "increase"], 1) == TABLE_1_PERCENT[name]
    reference = 2.0 * math.sqrt(distance / a_max)
    np.testing.assert_allclose(table["reference_duration"], reference, rtol=1e-15)
    np.testing.assert_allclose(table["duration"], reference * (1 + table["increase"]), rtol=1e-14)


@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       stiffer=log_uniform(1.0, 1e6))
def test_jerk_limited_increase_between_0_and_414_when_a_max_is_reached(distance, a_max, stiffer):
    """Table 1's range: 0 (infinite jerk) to sqrt(2) - 1 (triangular acceleration)."""
    j_tri = math.sqrt(2.0 * a_max**3 / distance)
    table = ml.move_time_increase(distance, a_max=a_max, j_max=j_tri * stiffer).set_index("law")
    increase = table.loc["jerk_limited", "increase"]
    assert -1e-12 <= increase <= math.sqrt(2.0) - 1.0 + 1e-12
    # closed form with a_max reached: T = a/j + sqrt((a/j)^2 + 4 D/a)
    tj = a_max / (j_tri * stiffer)
    expected = (tj + math.sqrt(tj**2 + 4 * distance / a_max)) / (2 * math.sqrt(distance / a_max))
    assert increase == pytest.approx(expected - 1.0, abs=1e-12)


def test_jerk_limited_increase_vanishes_for_stiff_jerk():
    table = ml.move_time_increase(0.2, a_max=20.0, j_max=1e9).set_index("law")
    assert 0.0 < table.loc["jerk_limited", "increase"] < 1e-3


@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       v_max=st.none() | log_uniform(*LIMIT_RANGES["v_max"]))
def test_bang_bang_closed_forms(distance, a_max, v_max):
    law = ml.bang_bang_acceleration(distance, a_max=a_max, v_max=v_max)
    if v_max is None or distance <= v_max**2 / a_max:
        expected, v_peak = 2.0 * math.sqrt(distance / a_max), math.sqrt(a_max * distance)
    else:
        expected, v_peak = distance / v_max + v_max / a_max, v_max
    assert law.duration == pytest.approx(expected, rel=1e-13)
    assert law.peaks.velocity == pytest.approx(v_peak, rel=1e-13)
    assert law.peaks.acceleration == pytest.approx(a_max, rel=1e-14)


# The four double-S cases: which of the velocity and acceleration limits is reached.
@st.composite
def double_s_cases(draw, case):
    j = draw(log_uniform(1e-1, 1e5))
    more = log_uniform(1.0 + 1e-6, 1e3)
    if case == "va":  # T = D/v + v/a + a/j
        a = draw(log_uniform(1e-2, 1e4))
        v = a * a / j * draw(more)
        d = (v * v / a + v * a / j) * draw(more)
        return d, a, j, v, d / v + v / a + a / j, v, a
    if case == "a":  # no cruise: T = a/j + sqrt((a/j)^2 + 4 D/a)
        a = draw(log_uniform(1e-2, 1e4))
        d = 2.0 * a**3 / j**2 * draw(more)
        t = a / j + math.sqrt((a / j) ** 2 + 4.0 * d / a)
        return d, a, j, None, t, a * (t / 2 - a / j), a
    if case == "v":  # triangular acceleration, cruise: T = D/v + 2 sqrt(v/j)
        v = draw(log_uniform(1e-3, 1e3))
        a = math.sqrt(v * j) * draw(more)
        d = 2.0 * v * math.sqrt(v / j) * draw(more)
        return d, a, j, v, d / v + 2.0 * math.sqrt(v / j), v, math.sqrt(v * j)
    # neither: T = 4 (D / 2j)^(1/3)
    d = draw(log_uniform(*DISTANCE_RANGE))
    w = (d / (2.0 * j)) ** (1.0 / 3.0)
    a = j * w * draw(more)
    v = draw(st.none() | st.just(j * w * w * draw(more)))
    return d, a, j, v, 4.0 * w, j * w * w, j * w


@pytest.mark.parametrize("case", ["va", "a", "v", "none"])
@given(data=st.data())
def test_double_s_closed_form_durations(case, data):
    d, a, j, v, duration, v_peak, a_peak = data.draw(double_s_cases(case))
    low, high = ml.SUPPORTED_MAGNITUDES
    assume(low <= d <= high and (v is None or low <= v <= high))
    law = ml.jerk_limited(d, a_max=a, j_max=j, v_max=v)
    assert law.duration == pytest.approx(duration, rel=1e-11)
    assert law.peaks.velocity == pytest.approx(v_peak, rel=1e-9)
    assert law.peaks.acceleration == pytest.approx(a_peak, rel=1e-9)
    assert law.peaks.jerk == pytest.approx(j, rel=1e-12)


@pytest.mark.parametrize(
    ("distance", "a_max", "j_max", "v_max", "duration"),
    [
        (10.0, 1.0, 1.0, 2.0, 8.0),  # v and a reached
        (10.0, 1.0, 1.0, None, 1.0 + math.sqrt(41.0)),  # a reached
        (10.0, 10.0, 1.0, 1.0, 12.0),  # v reached
        (1.0, 10.0, 1.0, None, 4.0 * 0.5 ** (1 / 3)),  # neither
    ],
)
def test_double_s_textbook_cases(distance, a_max, j_max, v_max, duration):
    law = ml.jerk_limited(distance, a_max=a_max, j_max=j_max, v_max=v_max)
    assert law.duration == pytest.approx(duration, rel=1e-14)


def _smooth_duration(a_n: float, distance: float, a_max: float) -> float:
    return math.sqrt(a_n * distance / a_max)


@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       s=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
def test_minimum_jerk_formula(distance, a_max, s):
    law = ml.minimum_jerk(distance, a_max=a_max)
    T = _smooth_duration(_max_abs_second_derivative(MINIMUM_JERK), distance, a_max)
    assert law.duration == pytest.approx(T, rel=1e-14)
    s = np.asarray(s)
    expected = distance * (10 * s**3 - 15 * s**4 + 6 * s**5)
    np.testing.assert_allclose(law.evaluate(s * law.duration), expected, rtol=0,
                               atol=1e-13 * distance)
    velocity = distance / law.duration * MINIMUM_JERK.deriv()(s)
    np.testing.assert_allclose(law.evaluate(s * law.duration, 1), velocity, rtol=0,
                               atol=1e-13 * law.peaks.velocity)


@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       s=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
def test_minimum_snap_formula(distance, a_max, s):
    law = ml.minimum_snap(distance, a_max=a_max)
    T = _smooth_duration(_max_abs_second_derivative(MINIMUM_SNAP), distance, a_max)
    assert law.duration == pytest.approx(T, rel=1e-14)
    s = np.asarray(s)
    expected = distance * (35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7)
    np.testing.assert_allclose(law.evaluate(s * law.duration), expected, rtol=0,
                               atol=1e-13 * distance)
    acceleration = distance / law.duration**2 * MINIMUM_SNAP.deriv(2)(s)
    np.testing.assert_allclose(law.evaluate(s * law.duration, 2), acceleration, rtol=0,
                               atol=1e-12 * a_max)


@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       s=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
def test_sine_acceleration_formula(distance, a_max, s):
    """Eq. 10: a = A sin(2 pi t/T), D = A T^2 / (2 pi)."""
    law = ml.sine_acceleration(distance, a_max=a_max)
    T = math.sqrt(2 * math.pi * distance / a_max)
    assert law.duration == pytest.approx(T, rel=1e-14)
    s = np.asarray(s)
    t = s * law.duration
    np.testing.assert_allclose(law.evaluate(t, 2), a_max * np.sin(2 * np.pi * s), rtol=0,
                               atol=1e-12 * a_max)
    position = distance * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
    np.testing.assert_allclose(law.evaluate(t), position, rtol=0, atol=1e-13 * distance)


@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       s=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
def test_sine_squared_acceleration_formula(distance, a_max, s):
    """Eq. 11: a = +A sin^2(2 pi t/T) then -A sin^2, D = A T^2 / 8."""
    law = ml.sine_squared_acceleration(distance, a_max=a_max)
    T = math.sqrt(8 * distance / a_max)
    assert law.duration == pytest.approx(T, rel=1e-14)
    s = np.asarray(s)
    sign = np.where(s < 0.5, 1.0, -1.0)
    np.testing.assert_allclose(law.evaluate(s * law.duration, 2),
                               sign * a_max * np.sin(2 * np.pi * s) ** 2, rtol=0,
                               atol=1e-12 * a_max)


# normalised peaks v_n = max|v| T/D and a_n = max|a| T^2/D, derived here
SMOOTH_PEAKS = {
    "sine_acceleration": (2.0, 2.0 * math.pi),
    "sine_squared_acceleration": (2.0, 8.0),
    "minimum_jerk": (MINIMUM_JERK.deriv()(0.5), _max_abs_second_derivative(MINIMUM_JERK)),
    "minimum_snap": (MINIMUM_SNAP.deriv()(0.5), _max_abs_second_derivative(MINIMUM_SNAP)),
}


@pytest.mark.parametrize("name", SMOOTH)
@given(distance=log_uniform(*DISTANCE_RANGE), a_max=log_uniform(*LIMIT_RANGES["a_max"]),
       v_max=log_uniform(*LIMIT_RANGES["v_max"]))
def test_smooth_law_with_cruise(name, distance, a_max, v_max):
    """Peak velocity exactly v_max and peak acceleration exactly a_max when cruising."""
    law = LAWS[name].build(distance, a_max=a_max, v_max=v_max)
    v_n, a_n = SMOOTH_PEAKS[name]
    free = math.sqrt(a_n * distance / a_max)  # without the velocity limit
    if v_n * distance / free <= v_max * (1 + 1e-9):
        assert law.duration == pytest.approx(free, rel=1e-12)
        assert law.peaks.acceleration == pytest.approx(a_max, rel=1e-12)
        return
    assert has_cruise(law)
    assert law.peaks.velocity == pytest.approx(v_max, rel=1e-13)
    assert law.peaks.acceleration == pytest.approx(a_max, rel=1e-12)
    # halves of a move lasting T' with v_n D'/T' = v_max and a_n D'/T'^2 = a_max
    shape = v_max * a_n / (v_n * a_max)
    cruise = (distance - v_max * shape / v_n) / v_max
    assert law.duration == pytest.approx(shape + cruise, rel=1e-12)
    mid = law.duration / 2
    assert law.evaluate(mid, 1) == pytest.approx(v_max, rel=1e-13)
    assert law.evaluate(mid, 2) == 0.0


# --------------------------------------------------------------------------- bad input
BAD_LIMITS = [0.0, -1.5, math.nan, math.inf, -math.inf]


def _value_pattern(value: float) -> str:
    return re.escape(repr(float(value)))


@pytest.mark.parametrize(
    ("name", "limit"), [(name, limit) for name in NAMES for limit in (*LAWS[name].limits, "v_max")]
)
@pytest.mark.parametrize("value", BAD_LIMITS)
def test_bad_limits_are_rejected(name, limit, value):
    spec = LAWS[name]
    kwargs = {k: REFERENCE_POOL[k] for k in spec.limits}
    kwargs[limit] = value
    with pytest.raises(ParameterError, match=rf"{limit} must .*got {_value_pattern(value)}"):
        spec.function(0.2, **kwargs)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_bad_distance_is_rejected(name, value):
    pattern = rf"distance must be finite, got {_value_pattern(value)}"
    with pytest.raises(ParameterError, match=pattern):
        LAWS[name].build(value, **REFERENCE_POOL)


@pytest.mark.parametrize("name", NAMES)
def test_numpy_scalars_and_0d_arrays_are_accepted_and_checked(name):
    """A NumPy scalar takes the same path as a float; a bad one is still named."""
    spec = LAWS[name]
    kwargs = {k: np.float64(REFERENCE_POOL[k]) for k in spec.limits}
    assert spec.function(np.float64(0.2), **kwargs).duration == pytest.approx(
        spec.build(0.2, **REFERENCE_POOL | {"v_max": None}).duration, rel=1e-15
    )
    arrays = {k: np.array(REFERENCE_POOL[k]) for k in spec.limits}
    assert spec.function(np.array(0.2), **arrays).duration == pytest.approx(
        spec.build(0.2, **REFERENCE_POOL | {"v_max": None}).duration, rel=1e-15
    )
    kwargs["a_max"] = np.float64(-2.0)
    with pytest.raises(ParameterError, match=r"a_max must .*got -2\.0"):
        spec.function(0.2, **kwargs)


def test_unknown_law_lists_the_valid_names():
    pattern = r"unknown law 'trapezoid'; valid values are: "
    with pytest.raises(ParameterError, match=pattern) as info:
        ml.get_law("trapezoid")
    for name in NAMES:
        assert repr(name) in str(info.value)
    assert ml.get_law("minimum_jerk") is LAWS["minimum_jerk"]


def test_build_names_the_missing_limit():
    with pytest.raises(ValueError, match=r"law 'snap_limited' needs the limits j_max, s_max"):
        LAWS["snap_limited"].build(0.2, a_max=20.0)
    with pytest.raises(ValueError, match=r"law 'jerk_limited' needs the limits a_max$"):
        LAWS["jerk_limited"].build(0.2, a_max=None, j_max=242.0, v_max=1.0)


def test_build_passes_the_limits_a_generator_takes_by_keyword():
    """A row whose function is not one of the registry's gets its limits by keyword."""
    calls = []

    def generator(distance, *, a_max, j_max, v_max=None):
        calls.append((distance, a_max, j_max, v_max))
        return ml.jerk_limited(distance, a_max=a_max, j_max=j_max, v_max=v_max)

    spec = ml.LawSpec("again", generator, ("j_max", "a_max"), "bang-bang", 2, 2, "again")
    law = spec.build(0.2, a_max=20.0, j_max=242.0, s_max=5000.0, v_max=1.5)
    assert calls == [(0.2, 20.0, 242.0, 1.5)]
    expected = LAWS["jerk_limited"].build(0.2, a_max=20.0, j_max=242.0, v_max=1.5)
    assert law.coeffs.tobytes() == expected.coeffs.tobytes()
    spec.build(-0.1, j_max=242.0, a_max=20.0)
    assert calls[-1] == (-0.1, 20.0, 242.0, None)
    with pytest.raises(ValueError, match=r"law 'again' needs the limits j_max"):
        spec.build(0.2, a_max=20.0)
    assert len(calls) == 2


@pytest.mark.parametrize("name", NAMES)
def test_build_equals_the_generator_called_by_keyword(name):
    """``LawSpec.build`` calls the registry's generators positionally: the same law."""
    spec = LAWS[name]
    pool = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0}
    for distance, v_max in ((0.2, None), (-0.03, 0.4), (np.float64(2.0), 1), (0, None)):
        law = spec.build(distance, **pool, v_max=v_max)
        expected = spec.function(distance, **{k: pool[k] for k in spec.limits}, v_max=v_max)
        assert law.name == expected.name == name
        assert dict(law.limits) == dict(expected.limits)
        assert law.breaks.tobytes() == expected.breaks.tobytes()
        assert law.coeffs.tobytes() == expected.coeffs.tobytes()


@pytest.mark.parametrize("order", [5, -1, 1.5, True, "1"])
def test_evaluate_rejects_bad_order(order):
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    pattern = rf"order must be .*in 0\.\.4, got {re.escape(repr(order))}"
    with pytest.raises(ParameterError, match=pattern):
        law.evaluate(0.1, order)
    with pytest.raises(ParameterError, match=r"order must be"):
        law.evaluate_orders(0.1, (0, order))


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_evaluate_rejects_non_finite_instants(bad):
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    with pytest.raises(ParameterError, match=rf"t must be finite, got {_value_pattern(bad)}"):
        law.evaluate([0.0, bad])
    with pytest.raises(ParameterError, match=rf"timepts must be finite, got {_value_pattern(bad)}"):
        law.sample(timepts=[0.0, bad])


def test_sample_needs_exactly_one_of_dt_and_timepts():
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    neither = r"exactly one of dt or timepts, got dt=None and timepts=None"
    with pytest.raises(ParameterError, match=neither):
        law.sample()
    both = r"exactly one of dt or timepts, got dt=0\.001 and timepts=given"
    with pytest.raises(ParameterError, match=both):
        law.sample(1e-3, timepts=[0.0, 0.1])


@pytest.mark.parametrize("dt", [0.0, -1e-3, math.nan, math.inf])
def test_sample_rejects_bad_dt(dt):
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    pattern = rf"dt must be a finite number > 0, got {_value_pattern(dt)}"
    with pytest.raises(ParameterError, match=pattern):
        law.sample(dt=dt)


@pytest.mark.parametrize("duration", [0.0, -1.0, math.nan, math.inf])
def test_scaled_rejects_bad_duration(duration):
    law = ml.minimum_snap(0.2, a_max=20.0)
    pattern = rf"duration must be a finite number > 0, got {_value_pattern(duration)}"
    with pytest.raises(ParameterError, match=pattern):
        law.scaled(duration=duration)


def test_scaled_rejects_a_zero_law():
    law = ml.minimum_snap(0.0, a_max=20.0)
    with pytest.raises(ParameterError, match=r"zero distance \(distance=0\.0\).*duration=1\.0"):
        law.scaled(duration=1.0)


@pytest.mark.parametrize(("kwargs", "pattern"), [
    ({"distance": 0.0}, r"distance must be a finite number > 0, got 0\.0"),
    ({"a_max": -1.0}, r"a_max must be a finite number > 0, got -1\.0"),
    ({"j_max": math.nan}, r"j_max must be a finite number > 0, got nan"),
])
def test_move_time_increase_rejects_bad_input(kwargs, pattern):
    with pytest.raises(ParameterError, match=pattern):
        ml.move_time_increase(**kwargs)


def test_errors_are_value_errors():
    assert issubclass(ParameterError, ValueError)


# ------------------------------------------------------------ increase over the reference
def test_increase_over_reference():
    laws = {name: spec.build(0.2, **REFERENCE_POOL) for name, spec in LAWS.items()}
    increase = ml.increase_over_reference(laws)
    reference = laws[ml.REFERENCE_LAW].duration
    assert increase[ml.REFERENCE_LAW] == 0.0
    for name, law in laws.items():
        assert increase[name] == law.duration / reference - 1.0
    table = ml.move_time_increase(0.2, a_max=20.0).set_index("law")
    # Table 1's closed forms: sqrt(2 pi)/2 - 1 (sine), sqrt(2) - 1 (sine^2)
    assert table.loc["sine_acceleration", "increase"] == pytest.approx(
        math.sqrt(2 * math.pi) / 2 - 1, rel=1e-12)
    assert table.loc["sine_squared_acceleration", "increase"] == pytest.approx(
        math.sqrt(2) - 1, rel=1e-12)


def test_increase_over_reference_needs_the_reference():
    rule = "laws must contain the reference 'bang_bang_acceleration'"
    with pytest.raises(ParameterError, match=rule):
        ml.increase_over_reference({"jerk_limited": ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)})
    with pytest.raises(ParameterError, match=r"law must be a motion_laws\.Law, got str"):
        ml.increase_over_reference({"bang_bang_acceleration": "trapezoid"})
