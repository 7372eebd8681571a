"""Sampling the harmonic laws: the half-angle evaluation against the direct cosine and sine.

``Law.evaluate_orders`` evaluates ``hc cos(W u) + hs sin(W u)`` through one tangent
of the half angle. The reference here is the previous formula, evaluated independently
instant by instant: the segment found by ``searchsorted``, the polynomial by Horner
in Python floats and the harmonic term by ``math.cos``/``math.sin`` of the phase
shifted by ``r pi / 2``. Every order must agree within 1e-12 of the scale of that
derivative (the law's peak of it), over the registry's harmonic laws from
micrometres to kilometres, fast and slow, at the points where the tangent is
singular (``W u`` an odd multiple of ``pi``) and at large arguments.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import motion_laws as ml
from motion_laws import Law

HARMONIC = [name for name, spec in ml.LAWS.items() if spec.family == "harmonic"]


def reference_values(law: Law, t: np.ndarray, order: int) -> np.ndarray:
    """The derivative ``order`` at ``t`` by the direct formula, one instant at a time."""
    out = np.empty(t.size)
    k = law.coeffs.shape[0]
    for n, x in enumerate(t.tolist()):
        i = int(np.searchsorted(law.breaks, x, side="right")) - 1
        if i < 0:
            out[n] = 0.0
            continue
        if i >= law.n_segments:
            out[n] = law.final_state(order)
            continue
        u = x - float(law.breaks[i])
        value = 0.0
        for j, c in enumerate(law.coeffs[:, i].tolist()):  # highest power first
            p = k - 1 - j
            if p >= order:
                value += c * math.perm(p, order) * u ** (p - order)
        if law.harmonic is not None:
            w, hc, hs = law.harmonic[:, i].tolist()
            c, s = math.cos(w * u), math.sin(w * u)
            # d^r/du^r: W^r (value, slope, -value, -slope)[r % 4]
            term = hc * c + hs * s if order % 2 == 0 else hs * c - hc * s
            value += w**order * (term if order % 4 < 2 else -term)
        out[n] = value
    return out


def scale(law: Law, expected: np.ndarray, order: int) -> float:
    """The scale of the derivative: its largest value sampled, at least ``|D| / T^order``."""
    return max(float(np.max(np.abs(expected))), abs(law.distance) / law.duration**order)


def instants(law: Law, rng: np.random.Generator, n: int) -> np.ndarray:
    """Random instants, the breakpoints and their neighbours, the segments' mid-points
    and their neighbours (where ``W u / 2`` is nearest ``pi / 2``)."""
    points = [rng.uniform(-0.01, 1.01, n) * law.duration, law.breaks]
    if law.harmonic is not None:
        w = law.harmonic[0]
        harmonic = w > 0
        odd = law.breaks[:-1][harmonic] + np.pi / w[harmonic]
        points.append(odd[odd < law.breaks[1:][harmonic]])
    for base in list(points[1:]):
        points += [np.nextafter(base, np.inf), np.nextafter(base, -np.inf)]
    return np.sort(np.concatenate(points))


def assert_matches_the_direct_formula(law: Law, t: np.ndarray) -> None:
    values = law.evaluate_orders(t, (0, 1, 2, 3, 4))
    shuffled = np.random.default_rng(1).permutation(t.size)
    unsorted = law.evaluate_orders(t[shuffled], (0, 1, 2, 3, 4))
    np.testing.assert_array_equal(unsorted, values[:, shuffled])
    for order in range(5):
        expected = reference_values(law, t, order)
        error = np.max(np.abs(values[order] - expected))
        assert error <= 1e-12 * scale(law, expected, order), (law, order, error)


@pytest.mark.parametrize("name", HARMONIC)
@pytest.mark.parametrize("distance", [1e-6, 2e-3, 0.2, 5.0, -1e3])
@pytest.mark.parametrize("v_max", [None, 0.05, 1.667])
def test_harmonic_laws_match_the_direct_formula(name, distance, v_max, rng):
    law = ml.LAWS[name].function(distance, a_max=20.0, v_max=v_max)
    assert_matches_the_direct_formula(law, instants(law, rng, 400))


@pytest.mark.parametrize("name", HARMONIC)
def test_harmonic_laws_match_the_direct_formula_over_a_random_sweep(name, rng):
    """Distances 1 um..10 km and a_max, v_max over six decades; some laws rescaled
    to durations from microseconds to an hour."""
    for _ in range(40):
        distance = float(10.0 ** rng.uniform(-6, 4) * rng.choice([-1.0, 1.0]))
        a_max = float(10.0 ** rng.uniform(-2, 4))
        v_max = None if rng.random() < 0.4 else float(10.0 ** rng.uniform(-3, 3))
        law = ml.LAWS[name].function(distance, a_max=a_max, v_max=v_max)
        if rng.random() < 0.3:
            law = law.scaled(duration=float(10.0 ** rng.uniform(-6, 3.5)))
        assert_matches_the_direct_formula(law, instants(law, rng, 100))


def test_large_harmonic_arguments():
    """A segment of many periods (``W u`` up to 1e6 rad): the tangent reduces its
    half argument as the cosine and sine reduce the whole one."""
    w, hc, hs = 1e3, 0.3, -0.4
    law = Law("harmonic", breaks=np.array([0.0, 1e3]), coeffs=np.array([[0.0], [0.0], [0.0]]),
              distance=0.0, harmonic=np.array([[w], [hc], [hs]]))
    t = np.concatenate([np.linspace(0.0, 999.0, 3001), np.pi / w * np.arange(1, 2000, 7)])
    values = law.evaluate_orders(t, (0, 1, 2))
    c, s = np.cos(w * t), np.sin(w * t)
    for order, expected in enumerate([hc * c + hs * s, w * (hs * c - hc * s),
                                      -w * w * (hc * c + hs * s)]):
        assert np.max(np.abs(values[order] - expected)) <= 1e-12 * w**order * 0.5


@pytest.mark.parametrize("name", list(ml.LAWS))
@pytest.mark.parametrize("orders", [(0, 1, 2, 3), (3, 0, 0), (4, 1), (2,)])
def test_every_law_matches_the_direct_formula_for_any_orders(name, orders, rng):
    """The synthetic division (each row written once, the top product shared by the
    passes) against Horner in Python floats, for any order list, repeats included."""
    pool = {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0}
    for distance, v_max in ((2e-6, None), (0.2, 100 / 60), (-40.0, 100 / 60)):
        law = ml.LAWS[name].build(distance, v_max=v_max, **pool)
        t = instants(law, rng, 100)
        values = law.evaluate_orders(t, orders)
        for row, order in enumerate(orders):
            expected = reference_values(law, t, order)
            error = np.max(np.abs(values[row] - expected))
            assert error <= 1e-12 * scale(law, expected, order), (law, order, error)
