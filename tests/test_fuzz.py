"""Property-based fuzzing of the public API.

Two families of properties, driven by the registries (:data:`motion_laws.LAWS`) and a
table of public callables (:data:`CASES`):

* **valid inputs** over the documented range — signed distances 1e-6..1e3 m, each
  limit over six decades, frequencies 0.1..1e3 Hz, damping ratios 0..0.9 — and at
  the edges of :data:`motion_laws.SUPPORTED_MAGNITUDES`: every law keeps its limits,
  ends exactly at its distance, holds no NaN; every residual is finite, >= 0 and
  below the bound ``2 max|v| / omega_d`` (``|q(t)| <= int |a| = 2 max|v|`` for a move
  whose velocity rises then falls, ``eps = Im(q)/omega_d``);
* **invalid inputs** — 0, negative, NaN, +-inf, None, str, bool, complex, arrays where
  one number belongs, 1e+-300 — each must raise ``ValueError`` or ``TypeError`` whose
  message names the parameter, and nothing else (no other exception, no result).

The number of examples per property is ``conftest.FUZZ_EXAMPLES``: 8 under the
default ``ci`` profile, 500 with ``HYPOTHESIS_PROFILE=thorough`` (over 100,000 in all).
"""

from __future__ import annotations

import inspect
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pytest
from conftest import FUZZ_EXAMPLES
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import motion_laws as ml
from motion_laws import shapers as sh
from motion_laws import tuning

LIMIT_ORDER = {"v_max": 1, "a_max": 2, "j_max": 3, "s_max": 4}
LIMIT_RANGES = {
    "a_max": (1e-2, 1e4),
    "j_max": (1e-1, 1e5),
    "s_max": (1.0, 1e6),
    "v_max": (1e-3, 1e3),
}
DISTANCE_RANGE = (1e-6, 1e3)
FREQUENCY_RANGE = (0.1, 1e3)
DAMPING_RANGE = (0.0, 0.9)
LOW, HIGH = ml.SUPPORTED_MAGNITUDES
#: Relative slack on a limit and on the end position (see ``test_laws.py``).
RTOL_LIMIT = 1e-9
RTOL_DISTANCE = 1e-12
#: Longest move, in mode periods, whose maxima during the move are fuzzed.
MAX_CYCLES = 300.0


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Floats whose logarithm is uniform on ``[log10 low, log10 high]``."""
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0**e)


def signed(magnitudes: st.SearchStrategy[float]) -> st.SearchStrategy[float]:
    return st.builds(lambda m, s: s * m, magnitudes, st.sampled_from([1.0, -1.0]))


distances = signed(log_uniform(*DISTANCE_RANGE))
pools = st.fixed_dictionaries({k: log_uniform(*r) for k, r in LIMIT_RANGES.items()})
#: Magnitudes over the whole supported range, its two ends drawn often.
edge_magnitudes = st.sampled_from([LOW, HIGH]) | log_uniform(LOW, HIGH)
edge_pools = st.fixed_dictionaries({k: edge_magnitudes for k in LIMIT_RANGES})


def build(name: str, distance: float, pool: dict[str, float], with_v: bool) -> ml.Law:
    spec = ml.LAWS[name]
    limits = {k: pool[k] for k in spec.limits}
    return spec.function(distance, v_max=pool["v_max"] if with_v else None, **limits)


def end_position(law: ml.Law) -> float:
    """Position at the end of the last segment, from that segment's own expression."""
    h = float(law.durations[-1])
    value = float(np.polyval(law.coeffs[:, -1], h))
    if law.harmonic is not None:
        w, hc, hs = law.harmonic[:, -1]
        value += hc * math.cos(w * h) + hs * math.sin(w * h)
    return value


def check_law(law: ml.Law, distance: float, limits: dict[str, float | None]) -> None:
    """Exact distance, limits respected, no NaN."""
    assert law.distance == distance
    if distance == 0.0:
        assert law.duration == 0.0
        return
    assert math.isfinite(law.duration)
    assert law.duration > 0.0
    assert abs(end_position(law) - distance) <= RTOL_DISTANCE * abs(distance)
    assert float(law.evaluate(law.duration)) == distance
    peaks = law.peaks
    for name, limit in limits.items():
        if limit is not None:
            assert peaks[LIMIT_ORDER[name]] <= limit * (1.0 + RTOL_LIMIT), (name, peaks)
    values = law.evaluate_orders(np.linspace(0.0, law.duration, 33), (0, 1, 2, 3))
    assert np.isfinite(values).all()
    sign = math.copysign(1.0, distance)
    assert np.all(sign * values[1] >= -RTOL_LIMIT * peaks.velocity)  # never backwards


# --------------------------------------------------------------------------- valid inputs
@pytest.mark.parametrize("name", list(ml.LAWS))
@settings(max_examples=FUZZ_EXAMPLES)
@given(distance=distances, pool=pools, with_v=st.booleans())
def test_law_over_the_documented_range(name, distance, pool, with_v):
    law = build(name, distance, pool, with_v)
    limits = {k: pool[k] for k in ml.LAWS[name].limits}
    check_law(law, distance, {**limits, "v_max": pool["v_max"] if with_v else None})


@pytest.mark.parametrize("name", list(ml.LAWS))
@settings(max_examples=FUZZ_EXAMPLES)
@given(distance=signed(edge_magnitudes), pool=edge_pools, with_v=st.booleans())
def test_law_at_the_edges_of_the_supported_range(name, distance, pool, with_v):
    law = build(name, distance, pool, with_v)
    limits = {k: pool[k] for k in ml.LAWS[name].limits}
    check_law(law, distance, {**limits, "v_max": pool["v_max"] if with_v else None})


PLANNERS = {
    "plan_bang_bang_acceleration": (ml.plan_bang_bang_acceleration, ("a_max",)),
    "plan_jerk_limited": (ml.plan_jerk_limited, ("a_max", "j_max")),
    "plan_snap_cascade": (ml.plan_snap_cascade, ("a_max", "j_max", "s_max")),
    "plan_snap_limited": (ml.plan_snap_limited, ("a_max", "j_max", "s_max")),
}


@pytest.mark.parametrize("planner", list(PLANNERS))
@settings(max_examples=FUZZ_EXAMPLES)
@given(batch=st.lists(distances, min_size=1, max_size=6), pool=pools, with_v=st.booleans())
def test_planner_batches(planner, batch, pool, with_v):
    function, names = PLANNERS[planner]
    v_max = pool["v_max"] if with_v else None
    plan = function(np.array(batch), v_max=v_max, **{k: pool[k] for k in names})
    duration = np.asarray(plan.duration)
    assert duration.shape == (len(batch),)
    assert np.isfinite(duration).all()
    assert (duration > 0).all()
    for name in (*names, "v_max"):
        limit = pool[name] if name != "v_max" or with_v else None
        if limit is not None:
            assert np.all(plan.peak(LIMIT_ORDER[name]) <= limit * (1.0 + RTOL_LIMIT)), name


@pytest.mark.parametrize("name", list(ml.LAWS))
@settings(max_examples=FUZZ_EXAMPLES)
@given(
    distance=distances,
    pool=pools,
    with_v=st.booleans(),
    frequency=log_uniform(*FREQUENCY_RANGE),
    damping=st.floats(*DAMPING_RANGE),
)
def test_residual_over_the_documented_range(name, distance, pool, with_v, frequency, damping):
    law = build(name, distance, pool, with_v)
    mode = ml.FlexibleMode(frequency, damping)
    graph = ml.vibration_graph(law, [frequency * law.duration], damping, residual_only=True)
    residual = float(graph["residual"].iloc[0]) * abs(distance)
    assert math.isfinite(residual)
    assert 0.0 <= residual <= 2.0 * law.peaks.velocity / mode.omega_d * (1.0 + 1e-9)


@pytest.mark.parametrize("name", list(ml.LAWS))
@settings(max_examples=FUZZ_EXAMPLES)
@given(
    distance=distances,
    pool=pools,
    with_v=st.booleans(),
    frequency=log_uniform(*FREQUENCY_RANGE),
    damping=st.floats(*DAMPING_RANGE),
)
def test_vibration_over_the_documented_range(name, distance, pool, with_v, frequency, damping):
    law = build(name, distance, pool, with_v)
    # the maxima during the move cost a grid over every mode period: keep it short
    frequency = min(frequency, MAX_CYCLES / law.duration)
    assume(frequency >= FREQUENCY_RANGE[0])
    mode = ml.FlexibleMode(frequency, damping)
    v = ml.vibration(law, mode)
    bound = 2.0 * law.peaks.velocity / mode.omega_d * (1.0 + 1e-9)
    values = (v.residual, v.during_motion, v.peak_error)
    assert all(math.isfinite(x) and x >= 0.0 for x in values), v
    assert v.residual <= bound
    assert v.peak_error <= bound
    # |eps - a/omega^2| <= |eps| + |a|/omega^2
    assert v.during_motion <= v.peak_error + law.peaks.acceleration / mode.omega_n**2 * (1 + 1e-9)


TUNED = {
    "tuned_jerk_limited": lambda d, modes, pool, v: tuning.tuned_jerk_limited(
        d, modes[0], a_max=pool["a_max"], v_max=v),
    "tuned_snap_limited": lambda d, modes, pool, v: tuning.tuned_snap_limited(
        d, modes[0], a_max=pool["a_max"], v_max=v),
    "tuned_multimode": lambda d, modes, pool, v: tuning.tuned_multimode(
        d, modes, a_max=pool["a_max"], v_max=v),
}
modes_strategy = st.lists(
    st.builds(ml.FlexibleMode, log_uniform(*FREQUENCY_RANGE), st.floats(*DAMPING_RANGE)),
    min_size=1, max_size=2,
)


@pytest.mark.parametrize("name", list(TUNED))
@settings(max_examples=FUZZ_EXAMPLES)
@given(distance=distances, modes=modes_strategy, pool=pools, with_v=st.booleans())
def test_tuned_laws_over_the_documented_range(name, distance, modes, pool, with_v):
    """Exact distance, a_max and v_max kept, and no residual on every mode they cancel."""
    v_max = pool["v_max"] if with_v else None
    law = TUNED[name](distance, modes, pool, v_max)
    check_law(law, distance, {"a_max": pool["a_max"], "v_max": v_max})
    cancelled = modes if name == "tuned_multimode" else modes[:1]
    for mode in cancelled:
        graph = ml.vibration_graph(law, [mode.frequency * law.duration], mode.damping_ratio,
                                   residual_only=True)
        residual = float(graph["residual"].iloc[0])  # / |D|
        # the unshaped move's residual is ~1; a cancelled mode leaves rounding
        assert 0.0 <= residual <= 1e-9, (mode, residual)


@pytest.mark.parametrize("shaper", list(sh.SHAPERS))
@settings(max_examples=FUZZ_EXAMPLES)
@given(
    distance=distances,
    pool=pools,
    with_v=st.booleans(),
    design=log_uniform(*FREQUENCY_RANGE),
    design_damping=st.floats(*DAMPING_RANGE),
    ratio=log_uniform(0.25, 4.0),
    damping=st.floats(*DAMPING_RANGE),
)
def test_shaped_laws_multiply_the_residual_by_the_shaper(
    shaper, distance, pool, with_v, design, design_damping, ratio, damping
):
    """residual(law * shaper) = residual(law) V(shaper): a second method for the
    convolution (exact segments) against the shaper's transform (Singer & Seering)."""
    law = ml.bang_bang_acceleration(distance, a_max=pool["a_max"],
                                    v_max=pool["v_max"] if with_v else None)
    filt = sh.get_shaper(shaper, design, design_damping)
    assert abs(float(np.sum(filt.amplitudes)) - 1.0) <= 1e-12
    shaped = tuning.shape(law, filt)
    check_law(shaped, distance, {"a_max": pool["a_max"],
                                 "v_max": pool["v_max"] if with_v else None})
    frequency = ratio * design
    unshaped = float(ml.vibration_graph(law, [frequency * law.duration], damping,
                                        residual_only=True)["residual"].iloc[0])
    residual = float(ml.vibration_graph(shaped, [frequency * shaped.duration], damping,
                                        residual_only=True)["residual"].iloc[0])
    fraction = sh.residual_fraction(filt, frequency, damping)
    assert 0.0 <= fraction
    # both are residual / |D|; rounding is relative to the size of the terms summed,
    # the bound 2 max|v| / (omega_d |D|) of either residual, and grows with the
    # phase omega T_f that the exponentials carry (eps per radian)
    omega_d = ml.FlexibleMode(frequency, damping).omega_d
    scale = 2.0 * law.peaks.velocity / (omega_d * abs(distance))
    phase = omega_d * shaped.duration * np.finfo(float).eps
    assert abs(residual - unshaped * fraction) <= 1e-9 * unshaped + (1e-12 + 4 * phase) * scale


# --------------------------------------------------------------------------- invalid inputs
NAN, INF = math.nan, math.inf
non_finite = st.sampled_from([NAN, INF, -INF])
negative = st.floats(max_value=-5e-324, allow_nan=False, allow_infinity=False)
non_positive = st.just(0.0) | st.just(-0.0) | negative
huge = log_uniform(HIGH * 10, 1e308)
tiny = log_uniform(1e-320, LOW / 10)
wrong_types = st.one_of(
    st.booleans(),
    st.sampled_from([np.True_, np.False_]),
    st.text(max_size=4),
    st.sampled_from(["0.2", "1e3", "nan"]),
    st.complex_numbers(allow_nan=False, allow_infinity=False, max_magnitude=1e6).filter(
        lambda z: z.imag != 0
    ),
    st.just(b"1"),
    st.just({"value": 1.0}),
)
nothing = st.none()


def arrays_of(value: object) -> st.SearchStrategy[object]:
    """Arrays (lists, tuples, ndarrays) of an otherwise valid value, for a scalar."""
    return st.sampled_from([[value, value], (value,), np.array([value]), np.array([[value]]), []])


@dataclass(frozen=True)
class Param:
    """A parameter of a public callable and what its bad values are.

    ``kind`` is one of ``limit`` (> 0 within the supported range), ``distance``
    (signed, 0 or within the range), ``positive`` (> 0, no range), ``nonnegative``,
    ``damping`` ([0, 1)), ``finite``, ``integer`` (>= ``minimum``), ``flag``,
    ``object`` (a motion_laws object), ``window`` (a pair ``low < high``) and ``name``
    (a registry name). ``optional``: None is valid; ``array``: arrays are valid
    (then an array holding one bad value is drawn).
    """

    kind: str
    optional: bool = False
    array: bool = False
    minimum: int = 0
    no_range: bool = False  # huge and tiny magnitudes are valid
    choices: tuple[str, ...] = ()  # the valid names, for kind "name"


def _scalar_bad(p: Param) -> st.SearchStrategy[object]:
    kinds = {
        "limit": [non_positive, non_finite] + ([] if p.no_range else [huge, tiny]),
        "distance": [non_finite, signed(huge), signed(tiny)],
        "positive": [non_positive, non_finite],
        "nonnegative": [negative, non_finite],
        "damping": [negative, non_finite, st.floats(1.0, 1e308)],
        "finite": [non_finite],
        "move_distance": [st.just(0.0), non_finite, signed(huge), signed(tiny)],
        "vtol": [non_positive, non_finite, st.floats(1.0, 1e308), log_uniform(1e-320, 1e-13)],
    }[p.kind]
    return st.one_of(*kinds)


def bad_values(p: Param, valid: object) -> st.SearchStrategy[object]:
    types = wrong_types if p.optional else wrong_types | nothing
    if p.kind == "integer":
        return st.one_of(
            st.integers(max_value=p.minimum - 1) if p.minimum > -(2**62) else st.nothing(),
            st.floats(allow_nan=True),
            st.booleans(),
            st.text(max_size=3),
            nothing,
            st.just([p.minimum + 1]),
        )
    if p.kind == "flag":
        return st.one_of(st.integers(), st.floats(), st.text(max_size=3), nothing, st.just([True]))
    if p.kind == "object":
        none = st.nothing() if p.optional else nothing
        return st.one_of(st.floats(), st.integers(), st.text(max_size=3), none, st.just([1.0]))
    if p.kind == "window":
        return st.one_of(
            st.floats(0.1, 10.0),
            st.just((2.0, 10.0, 20.0)),
            st.just((10.0, 2.0)),
            st.just((2.0, 2.0)),
            st.tuples(st.just(2.0), non_finite),
            st.tuples(non_positive, st.just(10.0)),
            st.tuples(st.just(2.0), huge),
            st.just("2, 10"),
            nothing,
        )
    if p.kind == "name":
        return st.one_of(st.text(max_size=8).filter(lambda s: s not in p.choices),
                         st.integers(), nothing)
    scalar = _scalar_bad(p)
    if p.array:
        return scalar | types | scalar.map(lambda x: np.append(np.ravel(valid), x))
    return scalar | types | arrays_of(valid)


@dataclass(frozen=True)
class Case:
    """A public callable, valid keyword arguments and the parameters to fuzz."""

    id: str
    call: Callable[..., object]
    valid: dict[str, object]
    params: dict[str, Param] = field(default_factory=dict)


LIMIT = Param("limit")
V_MAX = Param("limit", optional=True)
DISTANCE = Param("distance")
JERK_LAW = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
SINE_LAW = ml.sine_acceleration(0.2, a_max=20.0)
MODE = ml.FlexibleMode(12.1, 0.05)
POOL = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0, "v_max": 100 / 60}


def _law_cases() -> list[Case]:
    cases = []
    for name, spec in ml.LAWS.items():
        valid = {"distance": 0.2, **{k: POOL[k] for k in spec.limits}, "v_max": POOL["v_max"]}
        params = {"distance": DISTANCE, **dict.fromkeys(spec.limits, LIMIT), "v_max": V_MAX}
        cases.append(Case(name, spec.function, valid, params))
    for name, (function, limits) in PLANNERS.items():
        valid = {"distance": 0.2, **{k: POOL[k] for k in limits}, "v_max": POOL["v_max"]}
        array = {"distance": Param("distance", array=True),
                 **dict.fromkeys(limits, Param("limit", array=True)),
                 "v_max": Param("limit", optional=True, array=True)}
        cases.append(Case(name, function, valid, array))
    return cases


MOVE = Param("move_distance")
MODE_PARAM = Param("object")
DAMPING = Param("damping")


def _tuning_cases() -> list[Case]:
    base = {"distance": 0.2, "mode": MODE, "a_max": 20.0, "v_max": 1.6}
    law_params = {"distance": DISTANCE, "mode": MODE_PARAM, "a_max": LIMIT, "v_max": V_MAX}
    steps = tuning.step_decomposition(JERK_LAW)
    return [
        Case("tuned_jerk_limited", tuning.tuned_jerk_limited, base, law_params),
        Case("tuned_snap_limited", tuning.tuned_snap_limited, {**base, "j_max": 242.0},
             {**law_params, "j_max": V_MAX}),
        Case("tuned_multimode", tuning.tuned_multimode,
             {"distance": 0.2, "modes": [MODE], "a_max": 20.0},
             {"distance": DISTANCE, "modes": Param("object"), "a_max": LIMIT, "v_max": V_MAX}),
        Case("recommend", tuning.recommend,
             {**base, "tolerance": 1e-5, "frequency_uncertainty": 0.1, "n_frequencies": 5,
              "n_dampings": 3, "j_max": 242.0, "s_max": 3000.0},
             {**law_params, "distance": Param("move_distance", array=True), "tolerance": LIMIT,
              "frequency_uncertainty": Param("damping", optional=True),
              "n_frequencies": Param("integer", minimum=3),
              "n_dampings": Param("integer", minimum=2), "j_max": V_MAX, "s_max": V_MAX}),
        Case("recommend_many", tuning.recommend,
             {**base, "distance": [0.2, -0.05], "tolerance": 1e-5,
              "frequency_uncertainty": 0.1, "n_frequencies": 5, "n_dampings": 3,
              "j_max": 242.0, "s_max": 3000.0},
             {"mode": MODE_PARAM, "a_max": LIMIT, "v_max": V_MAX, "tolerance": LIMIT,
              "frequency_uncertainty": Param("damping", optional=True),
              "n_frequencies": Param("integer", minimum=3),
              "n_dampings": Param("integer", minimum=2), "j_max": V_MAX, "s_max": V_MAX}),
        Case("shape", tuning.shape, {"law": JERK_LAW, "shaper": sh.zv(12.1)},
             {"law": Param("object"), "shaper": Param("object")}),
        Case("law_robustness_map", tuning.law_robustness_map,
             {"laws": {"jerk": JERK_LAW}, "frequency": 12.1, "frequency_ratio": [0.9, 1.1],
              "damping_ratio": 0.05},
             {"laws": Param("object"), "frequency": LIMIT,
              "frequency_ratio": Param("limit", array=True),
              "damping_ratio": Param("damping", array=True)}),
        Case("tuning_comparison", tuning.tuning_comparison,
             {"distances": [0.2], "frequency": 12.1, "a_max": 20.0, "damping_ratios": [0.0]},
             {"frequency": LIMIT, "a_max": LIMIT, "v_max": V_MAX}),
        Case("solve_amplitudes", tuning.solve_amplitudes,
             {"times": [0.0, 0.1, 0.2, 0.3], "modes": [], "order": 2, "distance": 0.2},
             {"times": Param("finite", array=True), "order": Param("integer", minimum=2),
              "distance": MOVE, "modes": Param("object")}),
        Case("solve_jerk_switching", tuning.solve_jerk_switching,
             {"distance": 0.2, "mode": ml.FlexibleMode(12.1, 0.0), "a_max": 20.0,
              "max_multiple": 2},
             {"distance": MOVE, "mode": MODE_PARAM, "a_max": LIMIT, "v_max": V_MAX,
              "max_multiple": Param("integer", minimum=1)}),
        Case("step_decomposition", tuning.step_decomposition, {"law": JERK_LAW},
             {"law": Param("object")}),
        Case("law_from_steps", tuning.law_from_steps,
             {"name": "steps", "steps": steps, "distance": 0.2},
             {"steps": Param("object")}),
    ]


def _shaper_cases() -> list[Case]:
    cases = []
    for name, function in sh.SHAPERS.items():
        valid = {"frequency": 12.1, "damping_ratio": 0.05}
        params = {"frequency": LIMIT, "damping_ratio": DAMPING}
        if "vtol" in inspect.signature(function).parameters:
            valid["vtol"] = 0.05
            params["vtol"] = Param("vtol")
        cases.append(Case(f"shapers.{name}", function, valid, params))
    zv = sh.zv(12.1, 0.05)
    return [
        *cases,
        Case("box", sh.box, {"width": 0.1}, {"width": LIMIT}),
        Case("insensitivity", sh.insensitivity,
             {"shaper": zv, "vtol": 0.05, "damping_ratio": 0.05, "frequency": 12.1},
             {"shaper": Param("object"), "vtol": Param("vtol"), "damping_ratio": DAMPING,
              "frequency": V_MAX}),
        Case("residual_fraction", sh.residual_fraction,
             {"shaper": zv, "frequency": [12.1, 13.0], "damping_ratio": 0.05},
             {"shaper": Param("object"), "frequency": Param("limit", array=True),
              "damping_ratio": Param("damping", array=True)}),
        Case("robustness_map", sh.robustness_map,
             {"shapers": [zv], "frequency_ratio": [0.9, 1.1], "damping_ratio": 0.05},
             {"shapers": Param("object"), "frequency_ratio": Param("limit", array=True),
              "damping_ratio": Param("damping", array=True)}),
        Case("get_shaper", sh.get_shaper,
             {"name": "zvd", "frequency": 12.1, "damping_ratio": 0.05},
             {"name": Param("name", choices=tuple(sh.SHAPERS)), "frequency": LIMIT,
              "damping_ratio": DAMPING}),
    ]


def _simulate(**kw: object) -> object:
    return ml.simulate(**kw)


CASES = [
    *_law_cases(),
    Case("FlexibleMode", ml.FlexibleMode, {"frequency": 12.1, "damping_ratio": 0.05},
         {"frequency": LIMIT, "damping_ratio": Param("damping")}),
    Case("TwoMassAxis", ml.TwoMassAxis,
         {"m_motor": 260.0, "m_load": 37.1, "stiffness": 1.9e5, "damping": 10.0},
         {"m_motor": Param("positive"), "m_load": Param("positive"),
          "stiffness": Param("positive"), "damping": Param("nonnegative")}),
    Case("TwoMassAxis.from_mode", ml.TwoMassAxis.from_mode,
         {"mode": MODE, "m_motor": 260.0, "m_load": 37.1},
         {"mode": Param("object"), "m_motor": Param("positive"), "m_load": Param("positive")}),
    Case("TestBench", ml.TestBench, {},
         {"frequency": LIMIT, "damping_ratio": Param("damping"), "m_motor": Param("positive"),
          "m_load": Param("positive"), "distance": LIMIT, "a_max": LIMIT, "v_max": LIMIT}),
    Case("TestBench.limits", ml.BENCH.limits, {"velocity": True}, {"velocity": Param("flag")}),
    Case("Law.evaluate", JERK_LAW.evaluate, {"t": 0.1, "order": 2},
         {"t": Param("finite", array=True), "order": Param("integer")}),
    Case("Law.evaluate_orders", SINE_LAW.evaluate_orders, {"t": [0.1], "orders": (0, 2)},
         {"t": Param("finite", array=True)}),
    Case("Law.sample", JERK_LAW.sample, {"dt": 1e-3, "max_samples": 1000},
         {"dt": Param("limit", no_range=True), "max_samples": Param("integer", minimum=1)}),
    Case("Law.scaled", JERK_LAW.scaled, {"duration": 0.5}, {"duration": LIMIT}),
    Case("Law.derivative_coeffs", JERK_LAW.derivative_coeffs, {"order": 1},
         {"order": Param("integer")}),
    Case("Law.final_state", JERK_LAW.final_state, {"order": 1}, {"order": Param("integer")}),
    Case("Peaks[order]", JERK_LAW.peaks.__getitem__, {"order": 2},
         {"order": Param("integer", minimum=1)}),
    Case("Law.from_segments", ml.Law.from_segments,
         {"name": "user", "segments": [ml.Segment(1.0, (1.0,))], "top": 1, "distance": 1.0,
          "limits": {}},
         {"top": Param("integer", minimum=1), "distance": Param("finite"),
          "segments": Param("object")}),
    Case("vibration", ml.vibration, {"law": JERK_LAW, "mode": MODE, "max_grid_points": 10**6},
         {"law": Param("object"), "mode": Param("object"),
          "max_grid_points": Param("integer", minimum=1)}),
    Case("vibration_graph", ml.vibration_graph, {"law": SINE_LAW, "tau": [1.0, 2.0]},
         {"law": Param("object"), "tau": Param("limit", array=True)}),
    Case("vibration_graphs", ml.vibration_graphs, {"laws": {"sine": SINE_LAW}, "tau": [1.0]},
         {"laws": Param("object"), "tau": Param("limit", array=True)}),
    Case("simulate", _simulate,
         {"law": JERK_LAW, "system": MODE, "samples_per_period": 20, "settle_periods": 1.0,
          "max_samples": 10**5},
         {"law": Param("object"), "system": Param("object"),
          "samples_per_period": Param("integer", minimum=4),
          "settle_periods": Param("nonnegative"), "max_samples": Param("integer", minimum=2)}),
    Case("performance_indices", ml.performance_indices,
         {"tau": (2.0, 10.0), "laws": {"bang_bang_acceleration": JERK_LAW}, "n_tau": 10},
         {"tau": Param("window"), "laws": Param("object", optional=True),
          "n_tau": Param("integer", minimum=2)}),
    Case("bench_laws", ml.bench_laws, {"bench": ml.BENCH, "velocity": False},
         {"bench": Param("object"), "velocity": Param("flag")}),
    Case("move_time_increase", ml.move_time_increase,
         {"distance": 0.2, "a_max": 20.0, "j_max": 242.0, "s_max": 5000.0},
         {"distance": LIMIT, "a_max": LIMIT, "j_max": V_MAX, "s_max": V_MAX}),
    Case("get_law", ml.get_law, {"name": "jerk_limited"},
         {"name": Param("name", choices=tuple(ml.LAWS))}),
    Case("law_from_plan", ml.law_from_plan,
         {"name": "jerk_limited", "plan": ml.plan_jerk_limited(0.2, a_max=20.0, j_max=242.0),
          "limits": {}},
         {"plan": Param("object")}),
    Case("law_from_snap_plan", ml.law_from_snap_plan,
         {"name": "snap_limited",
          "plan": ml.plan_snap_limited(0.2, a_max=20.0, j_max=242.0, s_max=5000.0),
          "limits": {}},
         {"plan": Param("object")}),
    *_tuning_cases(),
    *_shaper_cases(),
]

#: The message must name the parameter ("law" for the registry's unknown names).
SPOKEN = {"name": "law", "get_shaper-name": "shaper"}
ROWS = [(case, name) for case in CASES for name in case.params]


@pytest.mark.parametrize(("case", "name"), ROWS, ids=[f"{c.id}-{n}" for c, n in ROWS])
@settings(max_examples=FUZZ_EXAMPLES)
@given(data=st.data())
def test_bad_input_is_refused_naming_the_parameter(case, name, data):
    param = case.params[name]
    value = data.draw(bad_values(param, case.valid.get(name, 1.0)), label=name)
    kwargs = {**case.valid, name: value}
    spoken = SPOKEN.get(f"{case.id}-{name}", SPOKEN.get(name, name))
    with pytest.raises((ValueError, TypeError)) as info:
        case.call(**kwargs)
    assert re.search(rf"\b{re.escape(spoken)}\b", str(info.value)), (
        f"{case.id}({name}={value!r}): {type(info.value).__name__}: {info.value}"
    )
    assert isinstance(info.value, ml.ParameterError), type(info.value)


def test_the_table_covers_every_registry_law_and_planner():
    ids = {case.id for case in CASES}
    assert set(ml.LAWS) <= ids
    assert set(PLANNERS) <= ids
