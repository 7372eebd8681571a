"""Every law of the registry against its values recorded before the fast construction.

``tests/data/law_builds.npz`` holds, for a seeded sweep of moves (micrometres to
kilometres, slow to fast limits, with and without a velocity limit, plateaus tied
and zero distances), every array and number of each law as ``LAWS[name].build``
returned it at commit 8ae6e54, before the construction was fused. The laws built
now must be the same to the last bit, the sign of zeros included (their bytes are
compared), but for ``snap_limited``: its roots stop where the excess they solve is
within the rounding of its own scale (``_snap_optimal._SETTLED``), a few units in the
last place from where a fixed bracket stopped, so its breaks and durations are held
to ``1e-14`` of the move time and each coefficient row to ``1e-14`` of its largest
value (1e-15 measured); everything else about it is compared exactly.
``python tests/test_law_golden.py`` records the file again: only do so when a change
of the values is intended and checked against an independent truth.
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest

from motion_laws import LAWS, Law

DATA = pathlib.Path(__file__).parent / "data" / "law_builds.npz"


def sweep_moves() -> list[tuple[float, dict[str, float | None]]]:
    """The recorded moves: seeded random ones, then ties and edge cases."""
    rng = np.random.default_rng(20261215)
    moves: list[tuple[float, dict[str, float | None]]] = []
    for _ in range(48):
        distance = float(10.0 ** rng.uniform(-6, 3.5) * rng.choice([-1.0, 1.0]))
        pool = {
            "a_max": float(10.0 ** rng.uniform(-3, 5)),
            "j_max": float(10.0 ** rng.uniform(-2, 7)),
            "s_max": float(10.0 ** rng.uniform(-1, 9)),
            "v_max": None if rng.random() < 0.35 else float(10.0 ** rng.uniform(-4, 3)),
        }
        moves.append((distance, pool))
    for a, j, s in ((20.0, 242.0, 5000.0), (1.0, 1.0, 1.0), (2.0, 1.0, 3.0), (0.5, 8.0, 64.0)):
        v_reach = a * a / j  # the velocity at which the acceleration plateau starts
        for distance, v_max in (
            (2.0 * a**3 / j**2, None),  # triangular acceleration exactly at a_max
            (2.0 * a**3 / j**2, v_reach),
            (v_reach**2 / a + v_reach * a / j, v_reach),  # no cruise, no plateau: ties
            (1.0, a / j * a),
            (-3.0 * a**3 / j**2, 0.5 * v_reach),
            (1e-6, None),
            (1e3, 1e-3),
            (0.0, None),
            (-0.0, 1.0),
        ):
            moves.append((distance, {"a_max": a, "j_max": j, "s_max": s, "v_max": v_max}))
    moves.append((0.2, {"a_max": 20.0, "j_max": 242.0, "s_max": 5000.0, "v_max": 100 / 60}))
    return moves


def law_record(law: Law) -> tuple[np.ndarray, list[int]]:
    """The law's numbers in one array (breaks, durations, coeffs, harmonic, distance,
    limits) and the shapes that cut it (the number of breaks, coefficient rows and
    harmonic rows, 0 for none)."""
    harmonic = np.zeros((0,)) if law.harmonic is None else law.harmonic.ravel()
    values = np.concatenate([law.breaks, law.durations, law.coeffs.ravel(), harmonic,
                             [law.distance, *law.limits.values()]])
    rows = 0 if law.harmonic is None else law.harmonic.shape[0]
    return values, [law.breaks.size, law.coeffs.shape[0], rows, law.durations.size]


def record() -> None:
    arrays = {}
    for name, spec in LAWS.items():
        laws = [law_record(spec.build(distance, **pool)) for distance, pool in sweep_moves()]
        arrays[f"{name}.values"] = np.concatenate([values for values, _ in laws])
        arrays[f"{name}.shapes"] = np.array([shape for _, shape in laws])
    np.savez_compressed(DATA, **arrays)


def assert_close_snap_law(law: Law, values: np.ndarray, expected: np.ndarray) -> None:
    """The recorded snap law within the root finder's band (module doc)."""
    m = law.breaks.size
    k = law.coeffs.shape[0]
    times = slice(0, 2 * m - 1)  # breaks and durations
    coeffs = slice(2 * m - 1, 2 * m - 1 + k * (m - 1))
    rest = slice(coeffs.stop, None)  # distance and limits
    assert values[rest].tobytes() == expected[rest].tobytes()
    scale = max(law.duration, 1e-300)
    assert np.all(np.abs(values[times] - expected[times]) <= 1e-14 * scale)
    now, then = values[coeffs].reshape(k, m - 1), expected[coeffs].reshape(k, m - 1)
    rows = np.abs(then).max(axis=1, initial=0.0)[:, None]
    assert np.all(np.abs(now - then) <= 1e-14 * rows)


@pytest.fixture(scope="module")
def recorded():
    with np.load(DATA) as data:
        return {key: data[key] for key in data.files}


@pytest.mark.parametrize("name", list(LAWS))
def test_laws_equal_the_recorded_ones_to_the_last_bit(name, recorded):
    spec = LAWS[name]
    moves = sweep_moves()
    shapes = recorded[f"{name}.shapes"]
    assert len(shapes) == len(moves)
    stored = recorded[f"{name}.values"]
    start = 0
    for (distance, pool), shape in zip(moves, shapes.tolist(), strict=True):
        law = spec.build(distance, **pool)
        assert law.name == name
        assert list(law.limits) == [*spec.limits, "v_max"]
        assert type(law.distance) is float
        assert all(type(v) is float for v in law.limits.values())
        for array in (law.breaks, law.durations, law.coeffs, law.harmonic):
            assert array is None or not array.flags.writeable
        values, now = law_record(law)
        expected = stored[start : start + values.size]
        start += values.size
        assert now == shape, (name, distance, pool)
        if name == "snap_limited":
            assert_close_snap_law(law, values, expected)
        else:
            assert values.tobytes() == expected.tobytes(), (name, distance, pool)
        assert math.isclose(law.duration, float(np.sum(law.durations)), rel_tol=1e-12)
    assert start == stored.size


if __name__ == "__main__":
    record()
    sys.exit(0)
