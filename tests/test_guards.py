"""Size and time guards, bounded memory of the exact path, and the supported range.

* The exact path's search for the maxima during the move takes its grid in bounded
  batches: its peak memory (traced by ``tracemalloc``, which sees numpy's buffers)
  does not grow with ``T_f f``; the batched search finds the same maxima as one
  batch (a second run of the search with tiny batches and groups).
* Where the work or the output is huge, the call is refused before anything is
  allocated, with a message naming the option and the size, and the option lifts it.
* The issue's reproducers at extreme valid-looking inputs: refused up front with the
  supported range, or exact (the laws, the tuned laws, recommend, the shapers); no
  rounding step read as a Dirac impulse; vectors of damping ratios as blocks of rows;
  flags that are bools.
"""

from __future__ import annotations

import importlib
import math
import re
import tracemalloc

import numpy as np
import pandas as pd
import pytest

import motion_laws as ml
from motion_laws import ParameterError, shapers, tuning

vibration_module = importlib.import_module("motion_laws.vibration")

BENCH_LAWS = ml.bench_laws()


def _peak_memory(function) -> float:
    tracemalloc.start()
    try:
        function()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_exact_path_memory_does_not_grow_with_the_number_of_periods():
    law = ml.jerk_limited(1.0, a_max=1.0, j_max=1.0)  # T_f = 3.17 s
    small = _peak_memory(lambda: ml.vibration(law, ml.FlexibleMode(2.5e4, 0.0)))  # 6e5 points
    large = _peak_memory(lambda: ml.vibration(law, ml.FlexibleMode(1e5, 0.0)))  # 2.5e6 points
    # one batch of the grid at a time: 23 MB and 29 MB measured, where a grid held
    # whole would take four times as much for the larger move (~100 MB at 2.5e6)
    assert large < 1.5 * small
    assert large < 64e6


@pytest.mark.parametrize("name", list(BENCH_LAWS))
def test_batched_maxima_equal_one_batch(name, monkeypatch):
    law = BENCH_LAWS[name]
    tau = np.linspace(0.3, 12.0, 40)
    zeta = np.linspace(0.0, 0.3, 40)
    whole = ml.vibration_graph(law, tau, zeta)
    monkeypatch.setattr(vibration_module, "_GRID_CHUNK", 40)
    monkeypatch.setattr(vibration_module, "_GROUP", 3)
    batched = ml.vibration_graph(law, tau, zeta)
    for column in ("during_motion", "peak_error"):
        np.testing.assert_allclose(batched[column], whole[column], rtol=1e-12, atol=0)
    np.testing.assert_array_equal(batched["residual"], whole["residual"])


def test_vibration_refuses_a_huge_grid_and_the_option_lifts_it():
    law = ml.jerk_limited(1e3, a_max=1e-3, j_max=1e-3)  # the move, T_f = 2001 s
    mode = ml.FlexibleMode(1e4, 0.0)
    pattern = (r"1\.6e\+08 grid values \(2e\+07 mode periods in the move, 1 mode\(s\)\), "
               r"more than max_grid_points=20000000; raise max_grid_points")
    with pytest.raises(ParameterError, match=pattern):
        ml.vibration(law, mode)
    short = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    with pytest.raises(ParameterError, match=r"more than max_grid_points=10;"):
        ml.vibration(short, ml.BENCH.mode, max_grid_points=10)
    lifted = ml.vibration(short, ml.BENCH.mode, max_grid_points=10**9)
    assert lifted == ml.vibration(short, ml.BENCH.mode)


def test_vibration_graph_refuses_a_huge_grid_but_not_the_residual():
    law = ml.bang_bang_acceleration(0.2, a_max=20.0)
    tau = np.full(1000, 1e5)
    pattern = (r"more than max_grid_points=20000000; raise max_grid_points to wait for it, "
               r"or use residual_only=True")
    with pytest.raises(ParameterError, match=pattern):
        ml.vibration_graph(law, tau)
    big = ml.vibration_graph(law, tau[:2], max_grid_points=10**7)
    assert len(big) == 2
    graph = ml.vibration_graph(law, [1e5 + 1], residual_only=True)
    # bang-bang at zeta = 0: residual = |sinc(pi tau / 2)|^2 (paper eqs. 7-9)
    x = math.pi * (1e5 + 1) / 2
    assert graph["residual"].iloc[0] == pytest.approx((math.sin(x) / x) ** 2, rel=1e-6)


def test_simulate_refuses_a_huge_grid_before_allocating():
    law = ml.jerk_limited(1e3, a_max=1e-3, j_max=1e-3)
    pattern = (r"simulate needs 4\.002e\+09 samples \(2001 s at 200 samples per 0\.0001 s "
               r"period, about 320 GB\), more than max_samples=10000000; raise max_samples")
    with pytest.raises(ParameterError, match=pattern):
        ml.simulate(law, ml.FlexibleMode(1e4, 0.0))
    short = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    with pytest.raises(ParameterError, match=r"more than max_samples=100;"):
        ml.simulate(short, ml.BENCH.mode, max_samples=100)
    response = ml.simulate(short, ml.BENCH.mode, samples_per_period=8, max_samples=200)
    assert response.time.size <= 200


def test_sample_refuses_a_huge_table_and_the_option_lifts_it():
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    pattern = (r"dt=1e-09 samples the 0\.297935 s move at 2\.979e\+08 instants \(14\.3 GB\), "
               r"more than max_samples=10000000; use a larger dt or raise max_samples")
    with pytest.raises(ParameterError, match=pattern):
        law.sample(dt=1e-9)
    with pytest.raises(ParameterError, match=r"more than max_samples=100; "):
        law.sample(dt=1e-3, max_samples=100)
    table = law.sample(dt=1e-3, max_samples=400)
    assert len(table) == 299  # 0, 1 ms, ..., 297 ms and T_f
    assert table["time"].iloc[-1] == law.duration


# --------------------------------------------------------------------------- extreme inputs
@pytest.mark.parametrize(
    ("call", "pattern"),
    [
        (lambda: ml.minimum_jerk(0.2, a_max=1e300), r"a_max must be in the supported range "
         r"\[1e-15, 1e\+15\], got 1e\+300"),
        (lambda: ml.minimum_snap(1e-300, a_max=20), r"distance must be 0 or of magnitude in "
         r"the supported range \[1e-15, 1e\+15\] m, got 1e-300"),
        (lambda: ml.sine_acceleration(0.2, a_max=1e300), r"a_max must be in the supported "
         r"range \[1e-15, 1e\+15\], got 1e\+300"),
        (lambda: ml.jerk_limited(0.2, a_max=20, j_max=1e-300), r"j_max must be in the "
         r"supported range"),
        (lambda: ml.snap_limited(0.2, a_max=20, j_max=242, s_max=5000, v_max=1e300),
         r"v_max must be in the supported range"),
        (lambda: ml.jerk_limited(0.2, a_max=20, j_max=242).scaled(duration=1e-300),
         r"duration must be in the supported range \[1e-15, 1e\+15\], got 1e-300"),
        (lambda: ml.vibration_graph(ml.jerk_limited(0.2, a_max=20, j_max=242), [1e-300]),
         r"tau must be in the supported range \[1e-15, 1e\+15\], got 1e-300"),
        (lambda: ml.FlexibleMode(1e300, 0.0), r"frequency must be in the supported range"),
        (lambda: ml.TwoMassAxis(1.0, 1.0, 1e300), r"stiffness = 1e\+300 with m_motor = 1\.0 "
         r"and m_load = 1\.0 gives a mode frequency of 2\.25\d*e\+149 Hz, outside the supported "
         r"range \[1e-15, 1e\+15\] Hz"),
    ],
)
def test_extreme_inputs_are_refused_up_front_with_the_range(call, pattern):
    with pytest.raises(ParameterError, match=pattern):
        call()


def test_scaling_past_the_floating_point_range_is_refused_not_called_an_impulse():
    # within the supported range a scaled generator law is a law of in-range inputs;
    # a user-built law can still be scaled out of floating point
    law = ml.Law("user", [0.0, 1.0], [[1e300], [0.0], [0.0]], distance=1e300)
    pattern = r"duration=1e-15 scales this 1 s law by 1e\+15: its coefficients would overflow"
    with pytest.raises(ParameterError, match=pattern):
        law.scaled(duration=1e-15)


def test_an_overflowing_law_is_refused_not_called_an_impulse():
    # a user-built law x = 1e300 u^4 on [0, 1e3]: finite coefficients, but its velocity
    # 4e300 u^3 overflows at the end of the segment
    law = ml.Law("user", [0.0, 1e3], [[1e300], [0.0], [0.0], [0.0], [0.0]], distance=1.0)
    with pytest.raises(ParameterError, match=r"the velocity of Law\('user'.* overflows the "
                                             r"floating-point range"):
        _ = law.peaks


@pytest.mark.parametrize("name", list(ml.LAWS))
@pytest.mark.parametrize("corner", ["tiny", "huge", "mixed"])
def test_laws_are_exact_at_the_corners_of_the_range(name, corner):
    low, high = ml.SUPPORTED_MAGNITUDES
    distance, limit, v_max = {"tiny": (low, low, low), "huge": (high, high, high),
                              "mixed": (high, low, high)}[corner]
    spec = ml.LAWS[name]
    law = spec.function(distance, v_max=v_max, **dict.fromkeys(spec.limits, limit))
    assert float(law.evaluate(law.duration)) == distance
    assert math.isfinite(law.duration)
    peaks = law.peaks
    orders = {"v_max": 1, "a_max": 2, "j_max": 3, "s_max": 4}
    for key in (*spec.limits, "v_max"):
        assert peaks[orders[key]] <= (v_max if key == "v_max" else limit) * (1 + 1e-9), key
    assert re.match(r"Law\(", repr(law))


# --------------------------------------------------------------------------- tuned laws

FAST = ml.FlexibleMode(1e4, 0.0)


def _end_position(law: ml.Law) -> float:
    return float(np.polyval(law.coeffs[:, -1], law.durations[-1]))


@pytest.mark.parametrize(
    "build",
    [
        lambda **kw: tuning.tuned_jerk_limited(1e3, FAST, **kw),
        lambda **kw: tuning.tuned_snap_limited(1e3, FAST, **kw),
        lambda **kw: tuning.tuned_multimode(1e3, [FAST], **kw),
    ],
    ids=["tuned_jerk_limited", "tuned_snap_limited", "tuned_multimode"],
)
@pytest.mark.parametrize(
    "limits", [{"a_max": 1e-6}, {"a_max": 1e-6, "v_max": 1e-3}, {"a_max": 1e-15}],
    ids=["a_max=1e-6", "v_max=1e-3", "a_max=1e-15"],
)
def test_tuned_laws_are_exact_on_long_moves_for_a_fast_mode(build, limits):
    """The issue's reproducer: a 1e-4 s box after a cruise of hours. The end is exact
    (it was 1.3e-6 m off, then an AssertionError), the limits hold, and the mode
    is cancelled: the residual over |D| is ~1e-34 (measured), against ~1 unshaped."""
    law = build(**limits)
    assert abs(_end_position(law) - 1e3) <= 1e-12 * 1e3
    assert law.peaks.acceleration <= limits["a_max"] * (1 + 1e-9)
    if "v_max" in limits:
        assert law.peaks.velocity <= limits["v_max"] * (1 + 1e-9)
    graph = ml.vibration_graph(law, [FAST.frequency * law.duration], residual_only=True)
    assert graph["residual"].iloc[0] <= 1e-20


@pytest.mark.parametrize(
    ("call", "pattern"),
    [
        (lambda: tuning.tuned_jerk_limited(1e3, FAST, a_max=1e300),
         r"a_max must be in the supported range \[1e-15, 1e\+15\], got 1e\+300"),
        (lambda: tuning.tuned_jerk_limited(1e3, FAST, a_max=1e-300),
         r"a_max must be in the supported range \[1e-15, 1e\+15\], got 1e-300"),
        (lambda: tuning.tuned_jerk_limited(1e3, FAST, a_max=20.0, v_max=1e-300),
         r"v_max must be in the supported range \[1e-15, 1e\+15\], got 1e-300"),
        (lambda: tuning.tuned_snap_limited(1e3, FAST, a_max=1e12),
         r"the default j_max = a_max / T_n = 1e\+16 is outside the supported range "
         r"\[1e-15, 1e\+15\]; give j_max"),
        (lambda: tuning.tuned_multimode(1e3, [FAST], a_max=1e300),
         r"a_max must be in the supported range"),
        (lambda: tuning.recommend(0.2, FAST, a_max=1e12, tolerance=1e-5),
         r"the default j_max = a_max / T_n = 1e\+16 is outside the supported range"),
        (lambda: shapers.ei(12.1, 0.05, vtol=1e-300), r"vtol must be in \[1e-12, 1\), got 1e-300"),
        (lambda: shapers.two_hump_ei(12.1, vtol=1e-300), r"vtol must be in \[1e-12, 1\), "),
        (lambda: shapers.insensitivity(shapers.zv(12.1), 1e-300), r"vtol must be in \[1e-12, 1\)"),
    ],
)
def test_tuned_laws_and_shapers_refuse_extreme_inputs_with_the_range(call, pattern):
    with pytest.raises(ParameterError, match=pattern):
        call()


def test_recommend_on_a_very_slow_mode():
    """The issue's reproducer (the three-hump EI path raised an AssertionError): every
    candidate is built and the table is finite."""
    table = tuning.recommend(0.2, ml.FlexibleMode(1e-3, 0.05), a_max=20, v_max=1.667,
                             tolerance=1e-5)
    assert "bang_bang_acceleration*three_hump_ei" in set(table["candidate"])
    columns = ["duration", "peak_acceleration", "residual", "settling_time", "time_to_tolerance"]
    assert np.isfinite(table[columns].to_numpy()).all()
    assert not table["peak_jerk"].isna().any()  # inf for impulse shapers on a trapezoid


def test_no_rounding_step_is_read_as_a_dirac_impulse():
    """Defect 3: the tuned snap-limited law's acceleration ended on a 1e-13 rounding
    step after its 999 s cruise, and its peak jerk came out infinite. With exact
    segment lengths the acceleration is continuous to 2e-19 (measured): the jerk is
    the base law's acceleration step a_max over the box of T_n = 1 s."""
    law = tuning.tuned_snap_limited(1, ml.FlexibleMode(1, 0), a_max=5.6234, j_max=1e5,
                                    v_max=1e-3)
    peaks = law.peaks
    assert peaks.jerk == pytest.approx(5.6234, rel=1e-12)
    assert peaks.snap == pytest.approx(1e5, rel=1e-12)
    assert law._jump(2) <= 1e-15 * peaks.acceleration
    assert law.continuity == 3


def test_damping_blocks_in_performance_indices_and_the_robustness_map():
    blocks = ml.performance_indices(damping_ratio=[0.0, 0.1], n_tau=50)
    for zeta in (0.0, 0.1):
        block = blocks[blocks["damping_ratio"] == zeta].reset_index(drop=True)
        alone = ml.performance_indices(damping_ratio=zeta, n_tau=50)
        pd.testing.assert_frame_equal(block, alone)
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    table = tuning.law_robustness_map({"jerk": law}, 12.1, [0.9, 1.0, 1.1], [0.0, 0.05])
    assert table["damping_ratio"].tolist() == [0.0] * 3 + [0.05] * 3
    assert table["frequency_ratio"].tolist() == [0.9, 1.0, 1.1] * 2
    for zeta in (0.0, 0.05):
        alone = tuning.law_robustness_map({"jerk": law}, 12.1, [0.9, 1.0, 1.1], zeta)
        np.testing.assert_array_equal(
            table[table["damping_ratio"] == zeta]["residual"], alone["residual"]
        )


@pytest.mark.parametrize("value", ["no", 1, 0, None, "False"])
def test_residual_only_takes_bools_only(value):
    law = ml.jerk_limited(0.2, a_max=20.0, j_max=242.0)
    pattern = rf"^residual_only must be True or False, got {re.escape(repr(value))}"
    with pytest.raises(ml.ParameterTypeError, match=pattern):
        ml.vibration_graph(law, [1.0], residual_only=value)


def test_graph_of_too_many_modes_is_refused_before_allocating(monkeypatch):
    """The exact path's states (modes times segments) are counted before it is built."""
    # the numpy path holds every state at once (the compiled one, a mode's at a time)
    monkeypatch.setenv(vibration_module.EXACT_PATH_VARIABLE, "numpy")
    law = BENCH_LAWS["jerk_limited"]
    tau = np.linspace(0.5, 10.0, 1000)
    want = f"{1000 * law.n_segments:.3g} states (1000 modes x {law.n_segments} segments"
    with pytest.raises(ParameterError, match=re.escape(want) + r".*max_states=999;"):
        ml.vibration_graph(law, tau, residual_only=True, max_states=999)
    many = np.linspace(0.5, 10.0, 100_000)  # their states would take some 80 MB

    def refused() -> None:
        with pytest.raises(ParameterError, match=r"max_states=999"):
            ml.vibration_graph(law, many, residual_only=True, max_states=999)

    assert _peak_memory(refused) < 2e7  # refused before the states were held
    assert _peak_memory(lambda: ml.vibration_graph(law, many, residual_only=True)) > 4e7
    graph = ml.vibration_graph(law, tau, residual_only=True, max_states=1000 * law.n_segments)
    assert len(graph) == 1000
    with pytest.raises(ParameterError, match=r"max_states=1; use fewer modes"):
        ml.residual_vibration(law, [10.0, 12.0], max_states=1)
    with pytest.raises(ParameterError, match=r"max_states must be"):
        ml.residual_vibration(law, [10.0], max_states=0)
    assert ml.residual_vibration(law, [12.1], max_states=law.n_segments)[0] == pytest.approx(
        ml.vibration(law, ml.FlexibleMode(12.1)).residual, rel=1e-12)
