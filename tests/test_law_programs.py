"""The compiled construction of one law against the general integration.

``integration_program`` writes :meth:`Law.from_pieces` out as straight-line Python for
one structure of pieces; the generators of the bang-bang families build through it.
Both are compared here with :meth:`Law.from_pieces` on the same pieces, built the way
``law_from_plan`` built them before (the subset construction of its Notes), over
seeded random sweeps from micrometres to kilometres with limits over many decades:
the breakpoints, durations and coefficients must be equal to the last bit (``==``,
so up to the sign of a zero).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import motion_laws as ml
from motion_laws import (
    CascadePlan,
    Law,
    plan_bang_bang_acceleration,
    plan_jerk_limited,
    plan_snap_cascade,
)
from motion_laws._cascade import cascade_structure
from motion_laws.law import Segment, _integrate, integration_program
from motion_laws.laws import _SHAPES

TIE = 8 * np.finfo(float).eps


def pieces_of_plan(distance: float, widths: list[float]):
    """The pieces ``law_from_plan`` gives ``Law.from_pieces`` (the reference)."""
    n = len(widths)
    lengths = []
    for i, w in enumerate(widths):
        if i == n - 1:
            lengths.append(w)
            continue
        length = math.fsum([w, *(-x for x in widths[i + 1 :])])
        lengths.append(length if length > TIE * w else 0.0)
    heights = []
    product = 1.0
    for w in widths:
        product *= w
        heights.append(distance / product)
    top = heights[-1]
    values = {1: (top,), 0: (0.0,), -1: (-top,)}
    durations, polys, starts = [], [], []
    for i, sign, order, order_sign in cascade_structure(n):
        durations.append(lengths[i])
        polys.append(values[sign])
        if order:
            start = dict.fromkeys(range(order + 1, n), 0.0)
            start[order] = heights[order - 1] if order_sign > 0 else -heights[order - 1]
            starts.append(start)
        else:
            starts.append(None)
    return n, durations, polys, starts


def reference_law(name: str, plan: CascadePlan, limits: dict) -> Law:
    distance = float(plan.distance)
    n, durations, polys, starts = pieces_of_plan(distance, plan.widths.tolist())
    return Law.from_pieces(name, n, durations, polys, [None] * len(durations), starts,
                           distance=distance, limits=limits)


def assert_same_law(law: Law, reference: Law) -> None:
    assert law.name == reference.name
    assert law.distance == reference.distance
    assert dict(law.limits) == dict(reference.limits)
    assert (law.harmonic is None) == (reference.harmonic is None)
    fields = ["breaks", "durations", "coeffs"] + ([] if law.harmonic is None else ["harmonic"])
    for field in fields:
        ours, theirs = getattr(law, field), getattr(reference, field)
        assert ours.shape == theirs.shape, field
        np.testing.assert_array_equal(ours, theirs, err_msg=field)
        assert not ours.flags.writeable, field


def random_moves(rng: np.random.Generator, n: int) -> list[dict[str, float | None]]:
    """Signed distances 1 um..10 km, limits over six to eight decades, log-uniform."""
    moves = []
    for _ in range(n):
        moves.append({
            "distance": float(10.0 ** rng.uniform(-6, 4) * rng.choice([-1.0, 1.0])),
            "a_max": float(10.0 ** rng.uniform(-3, 5)),
            "j_max": float(10.0 ** rng.uniform(-2, 7)),
            "s_max": float(10.0 ** rng.uniform(-1, 9)),
            "v_max": None if rng.random() < 0.3 else float(10.0 ** rng.uniform(-4, 3)),
        })
    return moves


GENERATORS = {
    "bang_bang_acceleration": (plan_bang_bang_acceleration, ("a_max",)),
    "jerk_limited": (plan_jerk_limited, ("a_max", "j_max")),
}


@pytest.mark.parametrize("name", list(GENERATORS))
def test_generators_equal_the_general_integration(name, rng, sweep_size):
    planner, keys = GENERATORS[name]
    for move in random_moves(rng, sweep_size // 4):
        kwargs = {k: move[k] for k in (*keys, "v_max")}
        law = ml.LAWS[name].function(move["distance"], **kwargs)
        plan = planner(move["distance"], **kwargs)
        assert_same_law(law, reference_law(name, plan, dict(law.limits)))


@pytest.mark.parametrize("name", list(GENERATORS))
def test_generators_at_ties_and_fast_slow_modes(name):
    """Triangular profiles (a tied plateau dropped), micrometre and kilometre moves."""
    planner, keys = GENERATORS[name]
    cases = [
        (1e-6, {"a_max": 20.0, "j_max": 242.0, "v_max": 100 / 60}),
        (0.2, {"a_max": 20.0, "j_max": 242.0, "v_max": 100 / 60}),
        (0.2, {"a_max": 20.0, "j_max": 242.0, "v_max": None}),
        (1e3, {"a_max": 20.0, "j_max": 242.0, "v_max": 1e-3}),
        (-5e3, {"a_max": 1e-2, "j_max": 1e-1, "v_max": None}),
        (2.0, {"a_max": 1.0, "j_max": 1.0, "v_max": 1.0}),  # w_1 = w_2 + w_3 exactly
        (2.0, {"a_max": 2.0, "j_max": 1.0, "v_max": 4.0}),  # w_2 = w_3: a tie
        (1.0, {"a_max": 1.0, "j_max": 1.0, "v_max": 1.0}),
    ]
    for distance, limits in cases:
        kwargs = {k: limits[k] for k in (*keys, "v_max")}
        law = ml.LAWS[name].function(distance, **kwargs)
        plan = planner(distance, **kwargs)
        assert_same_law(law, reference_law(name, plan, dict(law.limits)))


def test_law_from_plan_of_every_order_equals_the_general_integration(rng):
    """Snap cascades (order 4), quantised widths and hand-made plans, through law_from_plan."""
    for move in random_moves(rng, 200):
        plan = plan_snap_cascade(move["distance"], a_max=move["a_max"], j_max=move["j_max"],
                                 s_max=move["s_max"], v_max=move["v_max"])
        assert_same_law(ml.law_from_plan("cascade", plan, {"x": 1.0}),
                        reference_law("cascade", plan, {"x": 1.0}))
    for widths in ([1.0], [2.0, 1.0], [3.0, 2.0, 1.0], [4.0, 2.0, 1.0, 1.0], [8.0, 4.0, 2.0, 1.0],
                   [1.0, 0.5, 0.5], [7.0, 1.5, 0.5, 0.25, 0.25]):
        plan = CascadePlan(np.array(0.3), np.array(widths))
        assert_same_law(ml.law_from_plan("plan", plan, {}), reference_law("plan", plan, {}))


def test_zero_distance_laws_are_empty():
    for law in (ml.jerk_limited(0.0, a_max=1.0, j_max=1.0),
                ml.bang_bang_acceleration(-0.0, a_max=1.0, v_max=2.0)):
        assert law.n_segments == 0
        assert law.duration == 0.0
        np.testing.assert_array_equal(law.evaluate([0.0, 1.0], order=1), [0.0, 0.0])


def test_plain_numbers_of_every_type_give_the_same_law():
    """int, float and np.float64 take the fast path; a 0-d array the planner's."""
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0, v_max=100 / 60)
    for distance, a_max in ((np.float64(0.2), 20), (0.2, np.float64(20.0)), (np.array(0.2), 20.0)):
        assert_same_law(ml.jerk_limited(distance, a_max=a_max, j_max=242.0, v_max=100 / 60),
                        law)
    with pytest.raises(ml.ParameterTypeError, match="distance"):
        ml.jerk_limited(np.array([0.2]), a_max=20.0, j_max=242.0)


# --------------------------------------------------------------- the generic program
def random_structure(rng: np.random.Generator, top: int):
    """Random pieces: durations, polynomials and starts, some exactly zero or absent."""
    m = int(rng.integers(1, 9))
    durations, polys, starts = [], [], []
    for _ in range(m):
        durations.append(0.0 if rng.random() < 0.2 else float(10.0 ** rng.uniform(-4, 2)))
        degree = int(rng.integers(1, 4))
        scales = 10.0 ** rng.uniform(-3, 3, degree)
        polys.append([0.0 if rng.random() < 0.3 else float(rng.normal() * scale)
                      for scale in scales])
        start = {}
        for k in range(top):
            if rng.random() < 0.3:
                start[k] = 0.0 if rng.random() < 0.5 else float(rng.normal())
        starts.append(start or None)
    return durations, polys, starts


def as_program(top, durations, polys, starts, harmonics=None):
    """The structure and the numbers of pieces, as ``integration_program`` takes them."""
    values: list[float] = []

    def ref(x: float):
        if x == 0.0:
            return None
        values.append(abs(x))
        return (len(values) - 1, x < 0)

    pieces, kept = [], []
    harmonics = harmonics or [None] * len(durations)
    for h, poly, start, harmonic in zip(durations, polys, starts, harmonics, strict=True):
        index = None
        if h > 0.0:
            index = len(kept)
            kept.append(h)
        pieces.append((index, tuple(ref(c) for c in poly),
                       tuple((k, ref(v)) for k, v in (start or {}).items()),
                       None if harmonic is None else tuple(ref(x) for x in harmonic)))
    return integration_program(top, pieces), kept, values


@pytest.mark.parametrize("top", [1, 2, 3, 4])
def test_integration_program_equals_from_pieces(top, rng):
    for _ in range(100):
        durations, polys, starts = random_structure(rng, top)
        harmonics = [None] * len(durations)
        end = _integrate(top, durations, polys, harmonics, starts)[3]
        reference = Law.from_pieces("p", top, durations, polys, harmonics, starts,
                                    distance=end, limits={"a": 1.0})
        program, kept, values = as_program(top, durations, polys, starts)
        law = program.build("p", kept, values, distance=end, limits={"a": 1.0})
        if reference.n_segments == 0:
            assert law.n_segments == 0
            continue
        assert_same_law(law, reference)


def test_integration_program_checks_the_end():
    program = integration_program(1, [(0, ((0, False),), (), None)])
    assert program.build("p", [2.0], [3.0], distance=6.0, limits={}).duration == 2.0
    with pytest.raises(AssertionError, match=r"p: integrated end 6\.0 != distance 5\.0"):
        program.build("p", [2.0], [3.0], distance=5.0, limits={})


def test_segments_and_programs_agree_on_a_long_cruise():
    """A microsecond step after an hour's cruise: the breakpoints rounded down alike."""
    speeds = [1.0, 1e-3, 0.7]
    segments = [Segment(1e-6, (speeds[0],)), Segment(3600.0, (speeds[1],)),
                Segment(3e-7, (speeds[2],))]
    end = 1e-6 + 3.6 + 2.1e-7
    reference = Law.from_segments("c", segments, top=1, distance=end, limits={})
    program = integration_program(1, [(k, ((k, False),), (), None) for k in range(3)])
    law = program.build("c", [1e-6, 3600.0, 3e-7], speeds, distance=end, limits={})
    assert_same_law(law, reference)
    assert np.all(np.diff(law.breaks) <= law.durations)


# --------------------------------------------------------------- the smooth laws
SMOOTH = [name for name, spec in ml.LAWS.items() if spec.family != "bang-bang"]


def reference_smooth_law(name: str, distance: float, a_max: float, v_max: float | None) -> Law:
    """The pieces ``_smooth_law`` gave ``Law.from_pieces`` before (the reference)."""
    shape = _SHAPES[name]
    dist = abs(distance)
    v_lim = math.inf if v_max is None else v_max
    period = math.sqrt(shape.a_peak * dist / a_max)
    cruise = 0.0
    if shape.v_peak * dist / period > v_lim:
        period = v_lim * shape.a_peak / (shape.v_peak * a_max)
        shape_distance = v_lim * period / shape.v_peak
        cruise = (dist - shape_distance) / v_lim
        dist = shape_distance
    scale = math.copysign(1.0, distance) * dist / period**2
    durations, polys, harmonics = [], [], []
    for half, then_cruise in zip(shape.halves, (cruise > 0.0, False), strict=True):
        for length, poly, harmonic in half:
            durations.append(length * period)
            factor, local = scale, []
            for c in poly:
                local.append(factor * c)
                factor *= 1.0 / period
            polys.append(local)
            if harmonic is not None:
                harmonic = (harmonic[0] / period, scale * harmonic[1], scale * harmonic[2])
            harmonics.append(harmonic)
        if then_cruise:
            durations.append(cruise)
            polys.append((0.0,))
            harmonics.append(None)
    return Law.from_pieces(name, 2, durations, polys, harmonics, [None] * len(durations),
                           distance=distance, limits={"a_max": a_max, "v_max": v_lim})


@pytest.mark.parametrize("name", SMOOTH)
def test_smooth_laws_equal_the_general_integration(name, rng):
    moves = random_moves(rng, 200) + [
        {"distance": d, "a_max": 20.0, "v_max": v}
        for d in (1e-6, 0.2, -0.2, 5e3) for v in (None, 100 / 60, 1e-3)
    ]
    for move in moves:
        law = ml.LAWS[name].function(move["distance"], a_max=move["a_max"], v_max=move["v_max"])
        reference = reference_smooth_law(name, move["distance"], move["a_max"], move["v_max"])
        assert_same_law(law, reference)


def random_harmonic_pieces(rng: np.random.Generator, top: int):
    durations, polys, starts = random_structure(rng, top)
    harmonics = [
        None if rng.random() < 0.4 else (float(10.0 ** rng.uniform(-2, 3)), float(rng.normal()),
                                          0.0 if rng.random() < 0.2 else float(rng.normal()))
        for _ in durations
    ]
    return durations, polys, starts, harmonics


@pytest.mark.parametrize("top", [1, 2, 3, 4])
def test_integration_program_with_harmonic_terms_equals_from_pieces(top, rng):
    for _ in range(60):
        durations, polys, starts, harmonics = random_harmonic_pieces(rng, top)
        end = _integrate(top, durations, polys, harmonics, starts)[3]
        reference = Law.from_pieces("h", top, durations, polys, harmonics, starts,
                                    distance=end, limits={})
        program, kept, values = as_program(top, durations, polys, starts, harmonics)
        law = program.build("h", kept, values, distance=end, limits={})
        if reference.n_segments == 0:
            assert law.n_segments == 0
            continue
        assert_same_law(law, reference)
