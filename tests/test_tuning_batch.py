"""``recommend`` over many distances in one call, against the single calls.

The independent truth of every row is the single call ``recommend(d, ...)``: it builds
each candidate law and takes its residual on the exact path (``residual_vibration``)
and its peaks from its own polynomials, where the batch uses closed forms
(docs/theory.md, §12). Each row must equal it to 1e-12 relative: durations and peaks
relative to themselves, residuals relative to ``|D|``. A settling time is the decay
time ``1 / (zeta omega)`` times ``ln(R / tol)``: a rounding ``dR`` of the residual moves
it by ``dR / (R zeta omega)``, whatever its size, so residuals equal to ``1e-12 |D|``
give settling times (and times to tolerance) equal to ``1e-12 tau |D| / tol`` (``R >=
tol`` wherever the load settles), ``tau`` the slowest decay time of the grid; they are
held to 1e-12 of the larger of that, the time to tolerance and ``tau``. (The exact path
itself rounds ``R`` by some 3e-14 ``|D|`` on a move of 10 um, against a 40-digit
evaluation of the closed form, which the batch meets to 4e-16.)

The seeded sweep draws signed distances from micrometres to metres, damped and
undamped modes, with and without the frequency uncertainty, with and without a
velocity limit, and an identification result. Its size per case is set by the
environment variable ``MOTION_LAWS_BATCH_SWEEP`` (default 6 distances; each single
call takes some 40 ms).
"""

from __future__ import annotations

import itertools
import os
import re

import numpy as np
import pandas as pd
import pytest

from motion_laws import LAWS, FlexibleMode, LawSpec, ParameterError
from motion_laws.identify import Identification, ModeEstimate
from motion_laws.shapers import SHAPERS, ShaperSpec, box, damped_box
from motion_laws.tuning import candidate_laws, ranking, recommend
from motion_laws.tuning._batch import candidate_columns

SIZE = int(os.environ.get("MOTION_LAWS_BATCH_SWEEP", "6"))
RTOL = 1e-12
LIMITS = {"a_max": 20.0, "v_max": 100 / 60, "tolerance": 1e-5}
IDENTIFIED = Identification(
    (ModeEstimate(12.1, 0.04, (11.5, 12.7), (0.0, 0.09), 1.0),),
    "free_decay", 0.0, 1.0, pd.DataFrame(),
)


def distances(seed: int, size: int = SIZE, low: float = -6.0, high: float = 0.3) -> np.ndarray:
    """Signed distances log-uniform in ``[10^low, 10^high]`` m, both ends included."""
    rng = np.random.default_rng(seed)
    magnitudes = np.concatenate([[10.0**low, 10.0**high], 10.0 ** rng.uniform(low, high, size)])
    return magnitudes * rng.choice([-1.0, 1.0], magnitudes.size)


def decay_time(table: pd.DataFrame) -> float:
    """The slowest decay ``1 / (zeta omega)`` over the damped modes of the grid (s)."""
    u, f = table.attrs["frequency_uncertainty"], table.attrs["frequency"]
    rates = [z * 2 * np.pi * f * (1 - u) for z in table.attrs["damping_ratios"] if z > 0]
    return 1.0 / min(rates) if rates else 0.0


def assert_sorted_as_one_move(block: pd.DataFrame, one: pd.DataFrame, distance: float) -> None:
    """``block`` is in the order of the single call, but for candidates whose keys (time
    to tolerance, residual, duration) agree to rounding, which may come in either order
    (two shapers of the same worst residual on an undamped mode)."""
    keys, ours = one.set_index("candidate"), block.set_index("candidate")
    total = keys["time_to_tolerance"].to_numpy()
    spread = decay_time(one) * max(1.0, abs(distance) / one.attrs["tolerance"])
    scales = (RTOL * max(total[np.isfinite(total)].max(initial=0.0), spread),
              RTOL * abs(distance), RTOL * keys["duration"].max())
    names = list(block["candidate"])
    for a, b in itertools.pairwise(names):
        for column, scale in zip(("time_to_tolerance", "residual", "duration"), scales,
                                 strict=True):
            x, y = keys.at[a, column], keys.at[b, column]
            if x == y and ours.at[a, column] == ours.at[b, column]:
                continue  # tied in both: the next key decides
            assert x < y or abs(x - y) <= scale, (distance, a, b, column, x, y)
            break


def assert_rows_equal(many: pd.DataFrame, singles: list[pd.DataFrame], d: np.ndarray) -> None:
    """Every block of ``many`` equals the single call at its distance (module doc)."""
    tau = decay_time(singles[0])
    assert list(many.columns) == ["distance", *singles[0].columns]
    order = np.argsort(d, kind="stable")
    assert np.array_equal(many["distance"].to_numpy(),
                          np.repeat(d[order], [len(singles[i]) for i in order]))
    start = 0
    for i in order:
        one = singles[i]
        block = many.iloc[start : start + len(one)].reset_index(drop=True)
        start += len(one)
        assert_sorted_as_one_move(block, one, float(d[i]))
        block = block.set_index("candidate").loc[one["candidate"]].reset_index()
        assert list(block["kind"]) == list(one["kind"])
        for column in ("duration", "peak_acceleration", "peak_jerk"):
            np.testing.assert_allclose(block[column], one[column], rtol=RTOL, atol=0,
                                       err_msg=f"{column} at {d[i]!r}")
        np.testing.assert_allclose(block["residual"], one["residual"], rtol=0,
                                   atol=RTOL * abs(d[i]), err_msg=f"residual at {d[i]!r}")
        for column in ("settling_time", "time_to_tolerance"):
            ours, theirs = block[column].to_numpy(), one[column].to_numpy()
            finite = np.isfinite(theirs)
            assert np.array_equal(np.isfinite(ours), finite), (column, d[i])
            spread = tau * max(1.0, abs(d[i]) / one.attrs["tolerance"])
            scale = np.maximum(one["time_to_tolerance"].to_numpy()[finite], spread)
            gap = np.abs(ours[finite] - theirs[finite])
            assert np.all(gap <= RTOL * scale), (column, d[i])
    assert start == len(many)


CASES = {
    "damped": (FlexibleMode(12.1, 0.05), {}),
    "undamped": (FlexibleMode(12.1, 0.0), {}),
    "nominal_only": (FlexibleMode(30.0, 0.02), {"frequency_uncertainty": 0.0}),
    "no_velocity_limit": (FlexibleMode(5.0, 0.1), {"v_max": None, "n_frequencies": 7}),
    "given_limits": (FlexibleMode(12.1, 0.03), {"j_max": 500.0, "s_max": 2e4,
                                                "damping_range": (0.0, 0.06)}),
    "identification": (IDENTIFIED, {}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_every_row_equals_the_single_call(case):
    mode, options = CASES[case]
    d = distances(sum(map(ord, case)))
    kwargs = {**LIMITS, **options}
    many = recommend(d, mode, **kwargs)
    singles = [recommend(float(x), mode, **kwargs) for x in d]
    assert_rows_equal(many, singles, d)
    assert many.attrs == {**{k: v for k, v in singles[0].attrs.items() if k != "distance"},
                          "distances": tuple(float(x) for x in np.sort(d, kind="stable"))}


@pytest.mark.parametrize("seed", range(max(SIZE + 2, 8)))
def test_random_machines(seed):
    """Seeded random limits, modes, bands and tolerances of machines (accelerations 1 to
    100 m/s^2, velocities 0.05 to 5 m/s or none, jerk and snap limits given or the
    paper's rule, modes 2 to 200 Hz, damped up to 0.2 or undamped), four moves each."""
    rng = np.random.default_rng(1000 + seed)
    def maybe(low, high, p):
        return float(10 ** rng.uniform(low, high)) if rng.random() < p else None
    mode = FlexibleMode(float(10 ** rng.uniform(0.3, 2.3)),
                        float(rng.choice([0.0, 10 ** rng.uniform(-3, np.log10(0.2))])))
    kwargs = {"a_max": float(10 ** rng.uniform(0, 2)), "v_max": maybe(-1.3, 0.7, 0.8),
              "j_max": maybe(1, 4, 0.3), "s_max": maybe(2, 6, 0.3),
              "tolerance": float(10 ** rng.uniform(-6, -4)), "n_frequencies": 7,
              "n_dampings": 3,
              "frequency_uncertainty": float(rng.choice([0.0, 0.1, rng.uniform(0.001, 0.5)]))}
    d = 10 ** rng.uniform(-6, 0.5, 4) * rng.choice([-1.0, 1.0], 4)
    try:
        singles = [recommend(float(x), mode, **kwargs) for x in d]
    except ParameterError as error:  # limits out of the supported range: refused alike
        with pytest.raises(ParameterError, match=re.escape(str(error).split(",")[0])):
            recommend(d, mode, **kwargs)
        return
    assert_rows_equal(recommend(d, mode, **kwargs), singles, d)


def test_long_and_short_moves_every_closed_form():
    """Cruise and no cruise for the smooth laws, the snap steps and their exact fallback
    (a snap-limited move far shorter than the mode period), the shaped peaks with and
    without an acceleration plateau: distances from 0.1 um to 30 m."""
    mode = FlexibleMode(12.1, 0.05)
    d = np.array([1e-7, 3e-6, 2e-4, 0.02, 0.15, 0.4, 2.5, 30.0])
    many = recommend(d, mode, **LIMITS)
    assert_rows_equal(many, [recommend(float(x), mode, **LIMITS) for x in d], d)


def test_the_columns_match_the_laws_of_candidate_laws():
    """The batch's columns are the candidates of ``candidate_laws``, in its order."""
    mode = FlexibleMode(12.1, 0.05)
    d = np.array([3e-3, 0.7])
    f, z = np.array([11.0, 12.1, 13.0]), np.array([0.05, 0.0, 0.1])
    columns = candidate_columns(d, mode, a_max=20.0, v_max=1.6, j_max=None, s_max=None,
                                frequencies=f, damping_ratios=z)
    for i, x in enumerate(d):
        laws = candidate_laws(float(x), mode, a_max=20.0, v_max=1.6)
        assert list(columns) == list(laws)
        for name, (kind, law) in laws.items():
            assert columns[name].kind == kind
            np.testing.assert_allclose(columns[name].duration[i], law.duration, rtol=RTOL)
            np.testing.assert_allclose(columns[name].peak_acceleration[i],
                                       law.peaks.acceleration, rtol=RTOL)
            np.testing.assert_allclose(columns[name].peak_jerk[i], law.peaks.jerk, rtol=RTOL)


def test_a_shaper_with_two_boxes_is_shaped_law_by_law(monkeypatch):
    """The peaks' closed form covers impulses and one box; more boxes take the laws."""
    def two_boxes(frequency, damping_ratio=0.0):
        shaper = damped_box(frequency, damping_ratio).convolve(box(0.3 / frequency))
        return type(shaper)(shaper.amplitudes, shaper.times, "two_boxes",
                            box_widths=shaper.box_widths, frequency=frequency)

    monkeypatch.setitem(SHAPERS, "two_boxes", ShaperSpec("two_boxes", two_boxes, (), "two"))
    mode = FlexibleMode(12.1, 0.05)
    d = np.array([-4e-3, 0.3])
    many = recommend(d, mode, **LIMITS)
    assert "bang_bang_acceleration*two_boxes" in set(many["candidate"])
    assert_rows_equal(many, [recommend(float(x), mode, **LIMITS) for x in d], d)


def test_many_moves_are_ranked_in_bounded_passes(monkeypatch):
    """Passes of two moves each give the rows of one pass (and of the single calls)."""
    mode = FlexibleMode(12.1, 0.05)
    d = distances(11, size=5, low=-5.0, high=0.5)
    whole = recommend(d, mode, **LIMITS)
    monkeypatch.setattr(ranking, "_MANY_BLOCK", 2 * 41 * 5)
    parts = recommend(d, mode, **LIMITS)
    assert_rows_equal(parts, [recommend(float(x), mode, **LIMITS) for x in d], d)
    pd.testing.assert_frame_equal(parts, whole, check_exact=False, rtol=RTOL, atol=RTOL)


def test_a_law_the_closed_forms_do_not_know_is_built_move_by_move(monkeypatch):
    spec = LAWS["jerk_limited"]
    monkeypatch.setitem(LAWS, "jerk_limited_again", LawSpec(
        "jerk_limited_again", spec.function, spec.limits, "custom", 2, 2, "again"))
    mode = FlexibleMode(12.1, 0.05)
    d = np.array([3e-3, -0.4])
    many = recommend(d, mode, **LIMITS)
    assert "jerk_limited_again" in set(many["candidate"])
    assert_rows_equal(many, [recommend(float(x), mode, **LIMITS) for x in d], d)


def test_equal_distances_stay_separate_blocks():
    mode = FlexibleMode(12.1, 0.05)
    d = np.array([0.2, -1e-3, 0.2])
    many = recommend(d, mode, **LIMITS)
    one = recommend(0.2, mode, **LIMITS)
    assert len(many) == 3 * len(one)
    assert list(many["candidate"][len(one) :]) == 2 * list(one["candidate"])
    assert many.attrs["distances"] == (-1e-3, 0.2, 0.2)


@pytest.mark.parametrize("distance", [0.2, np.float64(0.2), np.array(0.2), 1])
def test_a_single_distance_gives_todays_table(distance):
    table = recommend(distance, FlexibleMode(12.1, 0.05), **LIMITS)
    assert "distance" not in table.columns
    assert table.attrs["distance"] == float(distance)


@pytest.mark.parametrize("distance", [[0.2], (0.2, 0.1), np.array([0.2])])
def test_sequences_give_the_table_of_many_moves(distance):
    table = recommend(distance, FlexibleMode(12.1, 0.05), **LIMITS)
    assert table.columns[0] == "distance"
    assert sorted(set(table["distance"])) == sorted(set(np.ravel(distance)))


def test_optimal_with_many_distances_is_the_single_calls():
    mode = FlexibleMode(12.1, 0.05)
    kwargs = {**LIMITS, "frequency_uncertainty": 0.0, "optimal": True}
    many = recommend([0.2], mode, **kwargs)  # the linear programs take a second a move
    one = recommend(0.2, mode, **kwargs)
    assert {"vibration_free", "vibration_free_jerk_limited"} <= set(many["candidate"])
    pd.testing.assert_frame_equal(many, one.assign(distance=0.2)[list(many.columns)])
    assert many.attrs == {**{k: v for k, v in one.attrs.items() if k != "distance"},
                          "distances": (0.2,)}


@pytest.mark.parametrize(("distance", "rule"), [
    ([], r"distance must be a number or a 1-d array of at least one distance"),
    ([[0.2, 0.1]], r"distance must be a number or a 1-d array .* shape \(1, 2\)"),
    ([0.2, 0.0], r"distance must be a finite number > 0, got 0\.0"),
    ([0.2, float("nan")], r"distance must be .*nan"),
    (np.array([0.2, 1e300]), r"distance .*1e\+300"),
    (["0.2"], r"distance must be a real number"),
])
def test_bad_distances_are_refused_by_name(distance, rule):
    with pytest.raises(ValueError, match=rule):
        recommend(distance, FlexibleMode(12.1, 0.05), **LIMITS)


def test_candidates_with_many_distances_are_refused():
    mode = FlexibleMode(12.1, 0.05)
    candidates = candidate_laws(0.2, mode, a_max=20.0, v_max=100 / 60)
    with pytest.raises(ParameterError, match="candidates are the laws of one move"):
        recommend([0.2, 0.3], mode, candidates=candidates, **LIMITS)


def test_extreme_moves_against_exact_values():
    """Where building the law rounds more (an acceleration phase 1e-5 of the box, jerk
    phases far longer than it), the batch meets the exact values: the trapezoid through
    the damped box peaks at ``A_0 |D| / (w_1 w)`` (the whole acceleration phase inside
    the box of the first impulse), and the tuned snap-limited law's jerk at ``j_max``."""
    mode = FlexibleMode(0.6025843242337441, 0.008591532709594672)
    d, a_max, v_max = -10.787953466221714, 1489.6090686787172, 0.007745904286650288
    shaper = damped_box(mode.frequency, mode.damping_ratio)
    grid = {"frequencies": np.array([mode.frequency]), "damping_ratios": np.array([0.0])}
    columns = candidate_columns(np.array([d]), mode, a_max=a_max, v_max=v_max, j_max=None,
                                s_max=None, **grid)
    w_1 = abs(d) / v_max  # the cruise is reached: D / v_max, the acceleration phase v/a
    exact = shaper.amplitudes[0] * abs(d) / (w_1 * shaper.box_widths[0])
    np.testing.assert_allclose(columns["tuned_jerk_limited"].peak_acceleration, exact,
                               rtol=1e-14)
    mode = FlexibleMode(669.3697075148631, 0.0)
    j_max = 0.1176475288880466
    columns = candidate_columns(np.array([-795.8727703984855]), mode, a_max=1.18, v_max=25.0,
                                j_max=j_max, s_max=None, **grid)
    np.testing.assert_allclose(columns["tuned_snap_limited"].peak_jerk, j_max, rtol=1e-15)
