"""Ruckig as a peer oracle for the jerk-limited law (time-optimal double S).

Ruckig (Berscheid & Kröger, 2021) computes time-optimal jerk-limited trajectories
with its own root finding; a rest-to-rest move of one axis is exactly our case.
``2 * MOTION_LAWS_SWEEP`` seeded random moves (distances 1e-6..1e3 m, both signs,
each limit over six decades, a quarter without velocity limit) are compared:

* durations to ``1e-9`` relative (the issue's figure; measured worst ~1e-15);
* position, velocity and acceleration at random instants and at every breakpoint.
  Two exact piecewise polynomials whose switching instants agree only up to the
  rounding of an absolute time (a few ulps of ``T_f``) differ, near a switch, by the
  next derivative times that shift: the natural error unit of order ``k`` is
  ``peak_k + T_f peak_(k+1)`` (``peak_0 = |D|``). The tolerance is ``1e-11`` of it,
  ten times Ruckig's own stated accuracy (~1e-12); the measured worst is ~1e-15.
  Relative to ``peak_k`` alone an acceleration can differ by 1e-4 right at a jerk
  switch of a microsecond at the end of an hour-long move: that is the time
  resolution of a float, not a disagreement.

Ruckig extrapolates its first phase before ``t = 0`` where our laws hold the rest,
so instants are drawn in ``[0, 1.05 T_f]``; both hold the final state after ``T_f``.
The four double-S cases (velocity and/or acceleration limit reached) are classified
from Ruckig's own phase durations and each must occur.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import ruckig  # the peer oracle, installed by the test extra

import motion_laws as ml
from motion_laws import plan_jerk_limited

RTOL_DURATION = 1e-9
RTOL_STATE = 1e-11
INSTANTS = 16


def ruckig_move(distance: float, a_max: float, j_max: float, v_max: float | None):
    """Ruckig's time-optimal rest-to-rest trajectory of one axis."""
    inp = ruckig.InputParameter(1)
    inp.current_position = [0.0]
    inp.target_position = [distance]
    # no velocity limit: any bound above sqrt(a_max |D|), which no move can reach
    inp.max_velocity = [v_max if v_max is not None else 2.0 * math.sqrt(a_max * abs(distance))]
    inp.max_acceleration = [a_max]
    inp.max_jerk = [j_max]
    trajectory = ruckig.Trajectory(1)
    result = ruckig.Ruckig(1).calculate(inp, trajectory)
    assert result == ruckig.Result.Working, (distance, a_max, j_max, v_max, result)
    return trajectory


def random_moves(n: int, seed: int) -> list[tuple[float, float, float, float | None]]:
    rng = np.random.default_rng(seed)
    moves = []
    for _ in range(n):
        distance = float(10 ** rng.uniform(-6, 3) * rng.choice([-1.0, 1.0]))
        a_max = float(10 ** rng.uniform(-2, 4))
        j_max = float(10 ** rng.uniform(-1, 5))
        v_max = None if rng.random() < 0.25 else float(10 ** rng.uniform(-3, 3))
        moves.append((distance, a_max, j_max, v_max))
    return moves


@pytest.fixture(scope="module")
def moves(sweep_size):
    return random_moves(2 * sweep_size, seed=1)


def test_jerk_limited_equals_ruckig(moves):
    rng = np.random.default_rng(2)
    cases = {"v and a": 0, "a only": 0, "v only": 0, "neither": 0}
    short = long = 0
    worst_duration = 0.0
    worst_state = np.zeros(3)
    for distance, a_max, j_max, v_max in moves:
        law = ml.jerk_limited(distance, a_max=a_max, j_max=j_max, v_max=v_max)
        trajectory = ruckig_move(distance, a_max, j_max, v_max)
        T = law.duration
        error = abs(trajectory.duration - T) / T
        worst_duration = max(worst_duration, error)
        assert error <= RTOL_DURATION, (distance, a_max, j_max, v_max, error)

        phases = trajectory.profiles[0][0].t  # 7 constant-jerk phases
        a_reached = max(phases[1], phases[5]) > 1e-9 * T
        v_reached = phases[3] > 1e-9 * T
        key = {(True, True): "v and a", (False, True): "v only",
               (True, False): "a only", (False, False): "neither"}[v_reached, a_reached]
        cases[key] += 1
        short += abs(distance) < 1e-3
        long += abs(distance) > 10.0

        t = np.concatenate([rng.uniform(0.0, 1.05 * T, INSTANTS), law.breaks])
        ours = law.evaluate_orders(t, (0, 1, 2))
        theirs = np.array([np.concatenate(trajectory.at_time(float(x))) for x in t]).T
        peaks = law.peaks
        scale = [abs(distance), peaks.velocity, peaks.acceleration, peaks.jerk]
        for order in range(3):
            unit = scale[order] + T * scale[order + 1]
            error = np.abs(ours[order] - theirs[order]).max() / unit
            worst_state[order] = max(worst_state[order], error)
            assert error <= RTOL_STATE, (distance, a_max, j_max, v_max, order, error)
    print(f"\nworst duration error {worst_duration:.2e}, states {worst_state}, cases {cases}")
    for name, count in cases.items():
        assert count >= len(moves) // 50, (name, cases)
    assert short >= len(moves) // 10
    assert long >= len(moves) // 10


def test_ruckig_holds_the_final_state_as_we_do():
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0, v_max=100 / 60)
    trajectory = ruckig_move(0.2, 20.0, 242.0, 100 / 60)
    for t in (law.duration, law.duration + 1.0, 10 * law.duration):
        position, velocity, acceleration = (x[0] for x in trajectory.at_time(t))
        np.testing.assert_array_equal(law.evaluate_orders(t, (0, 1, 2)), [0.2, 0.0, 0.0])
        assert position == pytest.approx(0.2, rel=1e-15)
        assert abs(velocity) <= 1e-13 * 100 / 60
        assert abs(acceleration) <= 1e-13 * 20.0


@pytest.mark.parametrize("with_v", [True, False])
def test_vectorised_planner_equals_scalar_calls_and_ruckig(moves, with_v):
    chosen = [m for m in moves if (m[3] is not None) == with_v]
    distance, a_max, j_max = (np.array([m[k] for m in chosen]) for k in range(3))
    v_max = np.array([m[3] for m in chosen]) if with_v else None
    batch = plan_jerk_limited(distance, a_max=a_max, j_max=j_max, v_max=v_max)
    for i, (d, a, j, v) in enumerate(chosen):
        scalar = plan_jerk_limited(d, a_max=a, j_max=j, v_max=v)
        assert scalar.duration == batch.duration[i]  # to the last bit
        np.testing.assert_array_equal(scalar.widths, batch.widths[i])
        reference = ruckig_move(d, a, j, v).duration
        assert abs(batch.duration[i] - reference) <= RTOL_DURATION * reference
