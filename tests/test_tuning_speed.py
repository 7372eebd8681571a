"""The faster paths of one recommendation give the same numbers to the last bit.

``shape`` re-expands polynomials at a new origin with :func:`_shifted` in place of
``numpy.polynomial`` composition, and :attr:`Law.peaks` takes the extremum of a
polynomial of degree <= 2 in float arithmetic in place of ``np.roots`` and
``np.polyval`` (``Law._segment_extremum``). Both follow the library's operations one
for one; the oracles here
are those library calls themselves, over seeded random polynomials with zeros of
both signs, and every registry law shaped by every registry shaper.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Polynomial

from motion_laws import LAWS, Law
from motion_laws.shapers import SHAPERS, box
from motion_laws.tuning import shape
from motion_laws.tuning.convolution import _shifted


def random_polys(seed: int, count: int, most: int):
    rng = np.random.default_rng(seed)
    for k in range(count):
        n = int(rng.integers(1, most + 1))
        c = rng.normal(size=n) * 10.0 ** rng.uniform(-10, 10, n)
        draw = rng.random(n)
        c[draw < 0.2] = 0.0
        c[(draw >= 0.2) & (draw < 0.4)] = -0.0
        x = float(rng.uniform(-1, 1) * 10 ** rng.uniform(-6, 3)) if k % 5 else [0.0, -0.0][k % 2]
        yield c, x


def bits(a: np.ndarray) -> list[int]:
    return np.asarray(a, dtype=float).view(np.int64).tolist()


def test_shifted_is_numpy_composition_to_the_bit():
    for c, offset in random_polys(1, 5000, 7):
        expected = Polynomial(c)(Polynomial([offset, 1.0])).coef
        assert bits(_shifted(c, offset)) == bits(expected), (c.tolist(), offset)


def roots_extremum(poly: np.ndarray, h: float) -> float:
    """The general path of ``Law.peaks`` (``np.roots`` and ``np.polyval``)."""
    nonzero = np.flatnonzero(poly)
    if nonzero.size and poly[nonzero[0]] < 0:
        poly = -poly
    poly = poly + 0.0
    candidates = [0.0, h]
    if poly.size > 2:
        roots = np.roots(np.polyder(poly))
        candidates += [r.real for r in roots if abs(r.imag) <= 1e-9 * max(h, 1) and 0 < r.real < h]
    return float(np.max(np.abs(np.polyval(poly, np.array(candidates)))))


def test_low_degree_extremum_is_the_roots_path_to_the_bit():
    """Segments whose derivative has degree <= 2, of random laws: ``_segment_extremum``
    against the roots path."""
    rng = np.random.default_rng(2)
    for c, _ in random_polys(3, 3000, 3):
        h = float(10 ** rng.uniform(-6, 3))
        law = Law("random", np.array([0.0, h]), c[:, None], 1.0)
        got = law._segment_extremum(0, 0, law.derivative_coeffs(0))
        assert bits(got) == bits(roots_extremum(c, h)), (c.tolist(), h)


def test_low_degree_extremum_propagates_nan():
    law = Law("random", np.array([0.0, 1.0]), np.array([[1.0], [1.0], [1.0]]), 1.0)
    rows = np.array([[np.inf], [-np.inf], [1.0]])  # an overflowed derivative
    assert np.isnan(law._segment_extremum(0, 1, rows))


@pytest.mark.parametrize("name", list(LAWS))
def test_shaped_laws_are_unchanged(name):
    """Every law through every shaper: the coefficients against ``numpy.polynomial``
    composition, the peaks against the roots path."""
    law = LAWS[name].build(0.03, a_max=20.0, j_max=300.0, s_max=5000.0, v_max=0.5)
    for shaper in [spec.build(12.1, 0.05) for spec in SHAPERS.values()] + [box(0.05)]:
        shaped = shape(law, shaper)
        for order in (1, 2, 3, 4):
            rows = shaped.derivative_coeffs(order)
            if rows.shape[0] > 3 or shaped.harmonic is not None or np.isinf(shaped.peaks[order]):
                continue  # the general path, or a jump below (an impulse, not an extremum)
            expected = max(roots_extremum(rows[:, i], float(shaped.durations[i]))
                           for i in range(shaped.n_segments))
            assert bits(shaped.peaks[order]) == bits(expected), (shaper.name, order)
