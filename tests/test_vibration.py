"""Tests of motion_laws.vibration: the exact path and simulate, in layers.

1. closed forms (paper eqs. 4-9, docs/theory.md §2-§4, and the moving-average view of the bang-bang
   laws) to 1e-12, over a seeded random sweep whose size is set by the
   environment variable ``MOTION_LAWS_SWEEP_SIZE`` (default 200);
2. an independent oracle: the damped transform ``A(p)`` of the law's
   acceleration by ``scipy.integrate.quad``, segment by segment;
3. the second path: ``control.forced_response`` through :func:`simulate`,
   within its documented discretisation error;
4. :func:`vibration_graph` invariants;
5. bad input, ``match=`` on every error.

Every test runs on both implementations of the exact path
(:data:`motion_laws.vibration.EXACT_PATH_VARIABLE`): the compiled kernels (numba;
skipped without it) and the numpy code.

Tolerances on the exact path are absolute on quantities normalised by ``|D|``
(or by the natural scale of the integral, see :func:`transform`): near a zero of
the residual a relative tolerance means nothing.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import quad

import motion_laws as ml
from motion_laws import (
    LAWS,
    FlexibleMode,
    ParameterError,
    TwoMassAxis,
    simulate,
    vibration,
    vibration_graph,
    vibration_graphs,
)
from motion_laws.vibration import EXACT_PATH_VARIABLE, EXACT_PATHS

SWEEP_SIZE = int(os.environ.get("MOTION_LAWS_SWEEP_SIZE", "200"))
F_BENCH = ml.BENCH.frequency
#: Every registry law for the bench: without ``v_max`` (the graphs' convention)
#: and with it (bang-bang then cruises).
BENCH_LAWS = {
    **{f"{name}": law for name, law in ml.bench_laws().items()},
    **{f"{name}+cruise": law for name, law in ml.bench_laws(velocity=True).items()},
}
TAU = np.linspace(0.5, 10.0, 1000)


@pytest.fixture(autouse=True, params=EXACT_PATHS)
def exact_path(request, monkeypatch) -> str | None:
    """Each test on each implementation of the exact path (None: the default one)."""
    if request.param == "numba":
        pytest.importorskip("numba")
    if request.param is not None:
        monkeypatch.setenv(EXACT_PATH_VARIABLE, request.param)
    return request.param


def np_sinc(x: np.ndarray) -> np.ndarray:
    """``sin(x)/x`` (numpy's ``sinc`` is ``sin(pi x)/(pi x)``)."""
    return np.sinc(np.asarray(x) / np.pi)


# --------------------------------------------------------------------------- 1. closed forms


def test_bang_bang_residual_is_sinc_squared():
    """Eq. 8 (corrected): residual / D = sinc^2(pi tau / 2), zero at even tau."""
    law = ml.bang_bang_acceleration(0.2, a_max=20.0)
    tau = np.concatenate([TAU, np.arange(1.0, 21.0), [1e-3, 0.05, 37.3]])
    g = vibration_graph(law, tau)
    np.testing.assert_allclose(g["residual"], np_sinc(np.pi * tau / 2) ** 2, rtol=0, atol=1e-12)
    even = vibration_graph(law, np.arange(2.0, 21.0, 2.0), residual_only=True)["residual"]
    np.testing.assert_allclose(even, 0.0, rtol=0, atol=1e-12)


def test_bang_bang_during_motion_bound_and_odd_tau():
    """Eq. 9: during_motion / D <= 3/(pi tau)^2, with equality at odd tau."""
    law = ml.bang_bang_acceleration(0.2, a_max=20.0)
    bound = 3 / (np.pi * TAU) ** 2
    g = vibration_graph(law, TAU)
    assert np.all(g["during_motion"] <= bound + 1e-12)
    odd = np.arange(1.0, 20.0, 2.0)
    go = vibration_graph(law, odd)
    np.testing.assert_allclose(go["during_motion"], 3 / (np.pi * odd) ** 2, rtol=1e-12, atol=0)


def test_bang_bang_during_and_peak_closed_forms():
    """For tau >= 2 (each half holds a whole period), derived from eq. 3 at zeta = 0.

    With ``A/omega^2 = D/(pi tau)^2`` as unit and ``phi = omega T_f / 2 = pi tau``:
    first half ``eps = 1 - cos(w t)``, ``eps - a/w^2 = -cos(w t)``; second half
    ``eps - a/w^2 = 2 cos(w (t - T_f/2)) - cos(w t)``, amplitude
    ``sqrt(5 - 4 cos(phi))``; so ``during_motion = sqrt(5 - 4 cos(pi tau))`` and
    ``peak_error = 1 + sqrt(5 - 4 cos(pi tau))``.
    """
    law = ml.bang_bang_acceleration(-0.2, a_max=20.0)
    tau = TAU[TAU >= 2]
    unit = 1 / (np.pi * tau) ** 2
    g = vibration_graph(law, tau)
    amplitude = np.sqrt(5 - 4 * np.cos(np.pi * tau))
    np.testing.assert_allclose(g["during_motion"], amplitude * unit, rtol=1e-12, atol=0)
    np.testing.assert_allclose(g["peak_error"], (1 + amplitude) * unit, rtol=1e-12, atol=0)


@pytest.mark.parametrize("v_max", [None, ml.BENCH.v_max])
def test_tuned_jerk_limited_law_leaves_no_residual(v_max):
    """§4.2, eq. 23: J_m = A_m / T_n cancels the residual when A_m is reached.

    The short-move pitfall (docs/theory.md, §7): the bench's own 200 mm move is too short to reach
    A_m with that jerk (triangular acceleration, T_j < T_n) and keeps a residual.
    """
    bench = ml.BENCH
    limits = {"a_max": bench.a_max, "j_max": bench.j_max, "v_max": v_max}
    for distance in (0.5, 1.0):
        plan = ml.plan_jerk_limited(distance, **limits)
        assert math.isclose(plan.peak(2), bench.a_max, rel_tol=1e-12)  # A_m reached
        law = ml.jerk_limited(distance, **limits)
        assert vibration(law, bench.mode).residual <= 1e-12 * distance
    plan = ml.plan_jerk_limited(bench.distance, **limits)
    assert plan.widths[-1] < bench.mode.period
    law = ml.jerk_limited(bench.distance, **limits)
    assert vibration(law, bench.mode).residual > 1e-3 * bench.distance


def moving_average_residual(widths: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """docs/theory.md, §4: residual / D = prod |sinc(omega T_i / 2)| for zeta = 0."""
    return np.prod(np.abs(np_sinc(np.multiply.outer(omega, widths) / 2)), axis=-1)


def random_bang_bang_cases(rng: np.random.Generator, n: int):
    """Seeded moves of the three bang-bang families, every regime of each."""
    for _ in range(n):
        distance = rng.choice([-1.0, 1.0]) * 10 ** rng.uniform(-4, 0.5)
        a = 10 ** rng.uniform(-0.5, 2.5)
        j = a * 10 ** rng.uniform(-0.5, 2.5)
        s = j * 10 ** rng.uniform(-0.5, 2.5)
        v = math.sqrt(a * abs(distance)) * 10 ** rng.uniform(-1.0, 0.3)
        v_max = v if rng.uniform() < 0.7 else None
        yield (
            ml.bang_bang_acceleration(distance, a_max=a, v_max=v_max),
            ml.plan_bang_bang_acceleration(distance, a_max=a, v_max=v_max),
        )
        yield (
            ml.jerk_limited(distance, a_max=a, j_max=j, v_max=v_max),
            ml.plan_jerk_limited(distance, a_max=a, j_max=j, v_max=v_max),
        )
        # the snap-limited box cascade (the time-optimal snap law is one only with a cruise)
        cascade = ml.plan_snap_cascade(distance, a_max=a, j_max=j, s_max=s, v_max=v_max)
        yield ml.law_from_plan("snap_limited", cascade, {}), cascade


def test_moving_average_product_random():
    """Bang-bang, jerk- and snap-limited, with and without cruise, tau from 0.01 to 30."""
    rng = np.random.default_rng(407)
    families = set()
    for law, plan in random_bang_bang_cases(rng, SWEEP_SIZE):
        families.add(law.name)
        widths = np.asarray(plan.widths)
        assert math.isclose(law.duration, widths.sum(), rel_tol=1e-12)
        tau = 10 ** rng.uniform(-2, 1.5, size=6)
        omega = 2 * np.pi * tau / law.duration
        expected = moving_average_residual(widths, omega)
        g = vibration_graph(law, tau, residual_only=True)
        np.testing.assert_allclose(g["residual"], expected, rtol=0, atol=1e-12)
        # one mode in physical units through vibration()
        mode = FlexibleMode(tau[0] / law.duration)
        got = vibration(law, mode).residual / abs(law.distance)
        assert abs(got - expected[0]) <= 1e-12
    assert families == {"bang_bang_acceleration", "jerk_limited", "snap_limited"}


# --------------------------------------------------------------------------- 2. quadrature oracle


def transform(law: ml.Law, mode: FlexibleMode) -> tuple[complex, float]:
    """``exp(-zeta w T_f) A(p)`` and its natural scale, by quadrature.

    ``A(p) = int_0^{T_f} x_ref''(t) exp(-p t) dt`` with ``p = -zeta w + j w_d``
    (paper eqs. 4-5; docs/theory.md, §2), integrated by ``quad`` on each segment of the law
    (``law.breaks``) with the oscillatory weights ``cos``/``sin(w_d t)``, the
    acceleration taken from ``law.evaluate(t, 2)`` by the segment's own
    expression up to its end. The factor ``exp(-zeta w T_f)`` is taken inside,
    ``exp(zeta w (t - T_f))``, so nothing overflows. The scale is
    ``int |x_ref''| exp(zeta w (t - T_f)) dt``: the size of the integrand,
    against which rounding (of either side) is measured.
    """
    w, zeta, wd = mode.omega_n, mode.damping_ratio, mode.omega_d
    t_f = law.duration
    total, scale = 0.0j, 0.0
    for lo, hi in zip(law.breaks[:-1], law.breaks[1:], strict=True):
        top = np.nextafter(hi, -np.inf)

        def g(t, top=top):
            return float(law.evaluate(min(t, top), 2)) * math.exp(zeta * w * (t - t_f))

        size = max(abs(g(lo)), abs(g(top)), abs(g(0.5 * (lo + hi)))) * (hi - lo)
        opts = {"epsabs": 1e-13 * size, "epsrel": 1e-13, "limit": 200}
        re = quad(g, lo, hi, weight="cos", wvar=wd, **opts)[0]
        im = quad(g, lo, hi, weight="sin", wvar=wd, **opts)[0]
        total += re - 1j * im
        scale += quad(lambda t, g=g: abs(g(t)), lo, hi, epsabs=1e-14 * size, epsrel=1e-10,
                      limit=200)[0]
    return total, scale


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.3])
@pytest.mark.parametrize("name", list(BENCH_LAWS))
def test_damped_residual_is_the_transform(name, zeta):
    """residual = exp(-zeta w T_f) |A(p)| / w_d, every law, tau from 0.05 to 7.3."""
    law0 = BENCH_LAWS[name]
    mode = FlexibleMode(F_BENCH, zeta)
    for tau in (0.05, 0.7, 1.0, 2.5, 7.3):
        law = law0.scaled(duration=tau * mode.period)
        a, scale = transform(law, mode)
        got = vibration(law, mode).residual
        assert abs(got - abs(a) / mode.omega_d) <= 1e-12 * scale / mode.omega_d, tau
        g = vibration_graph(law0, [tau], zeta, residual_only=True)["residual"].iloc[0]
        assert abs(g * abs(law.distance) - abs(a) / mode.omega_d) <= 1e-12 * scale / mode.omega_d


@pytest.mark.parametrize(("name", "tau"), [("sine_acceleration", 1.0),
                                           ("sine_squared_acceleration", 2.0)])
def test_harmonic_law_at_exact_resonance(name, tau):
    """The law's harmonic at the mode's frequency: W T_f = 2 pi tau... W = omega.

    Sine acceleration at tau = 1 (``A sin(w t)`` over one period of the mode):
    ``A(jw) = -j A T/2``, ``D = A T^2 / (2 pi)``, so residual / D = 1/2 exactly.
    """
    law = ml.bench_laws()[name]
    g = vibration_graph(law, [tau, tau * (1 - 1e-9), tau * (1 + 1e-9)])
    assert np.all(np.isfinite(g[["residual", "during_motion", "peak_error"]].to_numpy()))
    mode = FlexibleMode(tau / law.duration)
    a, scale = transform(law, mode)
    assert abs(g["residual"].iloc[0] * abs(law.distance) - abs(a) / mode.omega_d) <= (
        1e-12 * scale / mode.omega_d
    )
    # continuous through resonance: |d residual / d tau| is O(1)
    np.testing.assert_allclose(g["residual"].iloc[1:], g["residual"].iloc[0], rtol=0, atol=1e-8)
    if name == "sine_acceleration":
        assert abs(g["residual"].iloc[0] - 0.5) <= 1e-12


# --------------------------------------------------------------------------- 3. simulate


def state_measures(resp, law: ml.Law, mode: FlexibleMode, sys) -> dict[str, float]:
    """The measures read off a simulation, normalised by |D|, with their sampling errors.

    ``eps`` is the ``error`` output and ``eps' = C_e (A x + B x_ref) + D_e x_ref'``
    from the states. The residual is the envelope of the free vibration from the
    first sample ``t_k >= T_f``: ``sqrt(C1^2 + C2^2)`` with ``C1 = eps``,
    ``C2 = (eps' + zeta w eps)/w_d`` (eqs. 4-5), carried back to ``T_f`` by
    ``exp(zeta w (t_k - T_f))``. The maxima are the largest samples; the true
    maximum can exceed them by at most ``dt max|y'|`` (one-sided maxima at a jump
    of ``a`` or at ``T_f`` are first order in ``dt``).
    """
    t = resp.time
    x = np.asarray(resp.states)
    x_ref = np.asarray(resp.inputs).reshape(-1)
    eps = np.asarray(resp.outputs)[list(resp.output_labels).index("error")]
    row = list(sys.output_labels).index("error")
    a_mat, b_mat = np.asarray(sys.A), np.asarray(sys.B)
    c_mat, d_mat = np.asarray(sys.C)[row], float(np.asarray(sys.D)[row, 0])
    deps = c_mat @ (a_mat @ x + b_mat @ x_ref[None, :]) + d_mat * law.evaluate(t, 1)
    w, zeta, wd = mode.omega_n, mode.damping_ratio, mode.omega_d
    k = int(np.searchsorted(t, law.duration, side="left"))
    c1, c2 = eps[k], (deps[k] + zeta * w * eps[k]) / wd
    residual = math.hypot(c1, c2) * math.exp(zeta * w * (t[k] - law.duration))
    a = law.evaluate(t, 2)
    during, peak = t < law.duration, t <= law.duration
    y = eps - a / w**2
    dy = deps - law.evaluate(t, 3) / w**2
    dt = t[1] - t[0]
    d = abs(law.distance)
    return {
        "residual": residual / d,
        "during_motion": np.abs(y[during]).max() / d,
        "peak_error": np.abs(eps[peak]).max() / d,
        "during_motion_gap": dt * np.abs(dy[during]).max() / d,
        "peak_error_gap": dt * np.abs(deps[peak]).max() / d,
    }


def acceleration_jumps(law: ml.Law) -> float:
    """``sum |a(t+) - a(t-)|`` over the breakpoints, the ends included."""
    b = law.breaks
    right = np.append(law.evaluate(b[:-1], 2), 0.0)
    left = np.insert(law.evaluate(np.nextafter(b[1:], -np.inf), 2), 0, 0.0)
    return float(np.abs(right - left).sum())


def jump_margin(law: ml.Law, mode: FlexibleMode, n: int) -> float:
    """``(2 pi/N)^3 sum|da| / (8 w w_d) / |D| + 1e-12``: see the test below."""
    return (2 * np.pi / n) ** 3 * acceleration_jumps(law) / (
        8 * mode.omega_n * mode.omega_d) / abs(law.distance) + 1e-12


SIM_TAUS = [None, 1.0, 2.0]  # the bench law itself, and scaled to tau = 1 and 2


@pytest.mark.parametrize("zeta", [0.0, 0.1])
@pytest.mark.parametrize("name", list(BENCH_LAWS))
def test_exact_path_against_forced_response(name, zeta):
    """Exact path vs ``simulate`` at the default N = 200 points per period and N = 50.

    Residual: ``forced_response`` interpolates ``x_ref`` linearly, which scales
    the mode's response by ``sinc^2(pi/N) ~ 1 - 3.29/N^2`` (``(1 - 2 zeta^2)``
    times that when damped): the simulated residual is *below* the exact one by
    at most 3.3/N^2 of it. Margin: each jump ``da`` of the acceleration
    (bang-bang steps, the ends) inside a sample interval adds at most
    ``da dt^3/8`` to the transform, i.e. ``(2 pi/N)^3 sum|da| / (8 w w_d)`` to the
    residual; plus 1e-12 |D| for the rounding of ~N (tau + 1) steps.

    Maxima: the simulated error itself is off by about ``dt^2/12 max|x_load''|``
    with ``x_load'' = w^2 eps + 2 zeta w eps'``, i.e. 3.3/N^2 (1 + 2 zeta) of the
    peak error (1.25 times that allowed, plus the jump margin); the samples can
    miss the true maximum by the sampling gap ``dt max|y'|``.
    """
    law0 = BENCH_LAWS[name]
    mode = FlexibleMode(F_BENCH, zeta)
    for n in (ml.DEFAULT_SAMPLES_PER_PERIOD, 50):
        for tau in SIM_TAUS:
            law = law0 if tau is None else law0.scaled(duration=tau * mode.period)
            exact = vibration(law, mode)
            d = abs(law.distance)
            resp = simulate(law, mode, samples_per_period=n, settle_periods=1)
            got = state_measures(resp, law, mode, mode.load_ss)
            margin = jump_margin(law, mode, n)
            r = exact.residual / d
            assert -margin <= r - got["residual"] <= 3.3 / n**2 * r + margin, (n, tau)
            sim_error = 1.25 * 3.3 / n**2 * (1 + 2 * zeta) * exact.peak_error / d + margin
            for key in ("during_motion", "peak_error"):
                e = getattr(exact, key) / d
                assert got[key] <= e + sim_error, (key, n, tau)
                assert e <= got[key] + got[f"{key}_gap"] + sim_error, (key, n, tau)


def test_default_samples_per_period_meets_the_documented_bound():
    n = ml.DEFAULT_SAMPLES_PER_PERIOD
    assert 3.3 / n**2 < 1e-4
    law = ml.bench_laws()["minimum_jerk"]
    mode = FlexibleMode(F_BENCH, 0.05)
    resp = simulate(law, mode)
    np.testing.assert_allclose(np.diff(resp.time), mode.period / n, rtol=1e-9)
    assert resp.time[-1] >= law.duration + 10 * mode.period - 1e-12
    got = state_measures(resp, law, mode, mode.load_ss)["residual"] * abs(law.distance)
    exact = vibration(law, mode).residual
    assert 0 <= exact - got <= 1e-4 * exact


def test_simulate_through_a_two_mass_axis():
    """The issue's example: the axis simulated through its error_ss, its mode exactly."""
    axis = TwoMassAxis(m_motor=260.0, m_load=37.1, stiffness=2.0e5, damping=50.0)
    law = ml.bang_bang_acceleration(0.2, a_max=20.0, v_max=100 / 60)
    resp = simulate(law, axis)
    frame = resp.to_pandas()
    assert {"time", "x_ref", "load_position", "error"} <= set(frame.columns)
    np.testing.assert_allclose(frame["x_ref"] - frame["load_position"], frame["error"],
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(frame["x_ref"], law.evaluate(frame["time"]), rtol=0, atol=0)
    got = state_measures(resp, law, axis.mode, axis.error_ss)["residual"] * abs(law.distance)
    exact = vibration(law, axis)
    assert exact == vibration(law, axis.mode)
    n = ml.DEFAULT_SAMPLES_PER_PERIOD
    margin = jump_margin(law, axis.mode, n) * abs(law.distance)
    assert -margin <= exact.residual - got <= 3.3 / n**2 * exact.residual + margin


def test_simulate_accepts_numpy_integers():
    law = ml.bench_laws()["sine_acceleration"]
    a = simulate(law, FlexibleMode(F_BENCH), samples_per_period=np.int64(64))
    b = simulate(law, FlexibleMode(F_BENCH), samples_per_period=64)
    np.testing.assert_array_equal(a.time, b.time)


# --------------------------------------------------------------------------- 4. graph invariants


COLUMNS = ["tau", "damping_ratio", "residual", "during_motion", "peak_error"]


@pytest.mark.parametrize("name", list(LAWS))
def test_graph_columns_and_normalisation(name):
    """Columns; values are vibration() of the law scaled to tau T_n, divided by |D|."""
    law = ml.bench_laws()[name]
    tau = np.array([0.5, 1.0, 2.5, 6.0])
    g = vibration_graph(law, tau, damping_ratio=0.05)
    assert list(g.columns) == COLUMNS
    assert isinstance(g, pd.DataFrame)
    assert len(g) == tau.size
    np.testing.assert_array_equal(g["tau"], tau)
    np.testing.assert_array_equal(g["damping_ratio"], 0.05)
    mode = FlexibleMode(F_BENCH, 0.05)
    for row in g.itertuples():
        v = vibration(law.scaled(duration=row.tau * mode.period), mode)
        for key in COLUMNS[2:]:
            assert math.isclose(getattr(row, key), getattr(v, key) / abs(law.distance),
                                rel_tol=1e-12, abs_tol=1e-15), key
    only = vibration_graph(law, tau, damping_ratio=0.05, residual_only=True)
    assert list(only.columns) == COLUMNS[:3]
    np.testing.assert_array_equal(only["residual"], g["residual"])


@pytest.mark.parametrize("name", list(LAWS))
def test_graph_is_shape_invariant(name):
    """A law and the same law time-scaled (or mirrored) have the same graph."""
    law = ml.bench_laws(velocity=True)[name]
    tau = np.linspace(0.5, 10, 97)
    g = vibration_graph(law, tau, [[0.0], [0.1]])
    for other in (law.scaled(duration=3.7), law.scaled(duration=1e-3)):
        h = vibration_graph(other, tau, [[0.0], [0.1]])
        np.testing.assert_allclose(h[COLUMNS[2:]], g[COLUMNS[2:]], rtol=1e-12, atol=1e-15)
    spec = LAWS[name]
    mirrored = spec.build(-ml.BENCH.distance, **ml.BENCH.limits())
    h = vibration_graph(mirrored, tau, [[0.0], [0.1]])
    np.testing.assert_allclose(h[COLUMNS[2:]], g[COLUMNS[2:]], rtol=1e-12, atol=1e-15)


def test_graph_broadcasts_zeta():
    law = ml.bench_laws()["jerk_limited"]
    tau = np.array([0.8, 2.0, 4.5, 9.0])
    zetas = np.array([0.0, 0.05, 0.3])
    g = vibration_graph(law, tau, zetas[:, None])
    assert len(g) == tau.size * zetas.size
    for z in zetas:
        one = vibration_graph(law, tau, z)
        part = g[g["damping_ratio"] == z].reset_index(drop=True)
        np.testing.assert_array_equal(part["tau"], tau)
        np.testing.assert_allclose(part[COLUMNS[2:]], one[COLUMNS[2:]], rtol=1e-14, atol=0)
    pairwise = vibration_graph(law, tau, [0.0, 0.1, 0.2, 0.3])
    np.testing.assert_array_equal(pairwise["damping_ratio"], [0.0, 0.1, 0.2, 0.3])
    for row in pairwise.itertuples():
        one = vibration_graph(law, [row.tau], row.damping_ratio)
        assert math.isclose(row.residual, one["residual"].iloc[0], rel_tol=1e-14)


def test_graphs_stack_the_laws():
    laws = ml.bench_laws()
    tau = np.array([1.0, 3.0])
    g = vibration_graphs(laws, tau)
    assert list(g["law"].unique()) == list(laws)
    for name, law in laws.items():
        one = vibration_graph(law, tau)
        np.testing.assert_array_equal(g.loc[g["law"] == name, COLUMNS].to_numpy(),
                                      one[COLUMNS].to_numpy())


@pytest.mark.slow
# the simulation dominates: on the default path only (test_vibration_paths.py ties
# the other one to it)
@pytest.mark.parametrize("exact_path", [None], indirect=True, ids=["default"])
def test_graph_maxima_against_a_fine_simulation():
    """An independent scan: ``simulate`` at 2000 points per mode period.

    (At tau = 8.3 the cruising snap-limited law's peak error is a shallow
    ripple on the deflection, which a coarse search can miss.)

    The exact maxima are never below the samples beyond the simulation's own
    error (3.3/N^2 of the peak, as above: 1e-6 here), and exceed them by at most
    the sampling gap.
    """
    n = 2000
    mode = FlexibleMode(F_BENCH, 0.02)
    rng = np.random.default_rng(13)
    for name, law0 in BENCH_LAWS.items():
        for tau in (0.7, 1.9, 4.3, 8.3, *rng.uniform(0.3, 12.0, size=2)):
            law = law0.scaled(duration=tau * mode.period)
            v = vibration(law, mode)
            d = abs(law.distance)
            resp = simulate(law, mode, samples_per_period=n, settle_periods=0)
            got = state_measures(resp, law, mode, mode.load_ss)
            sim = 1.25 * 3.3 / n**2 * 1.04 * v.peak_error / d + jump_margin(law, mode, n)
            for key in ("during_motion", "peak_error"):
                e = getattr(v, key) / d
                assert got[key] <= e + sim, (name, tau, key)
                assert e <= got[key] + got[f"{key}_gap"] + sim, (name, tau, key)


def test_zero_distance_law():
    law = ml.bang_bang_acceleration(0.0, a_max=20.0)
    assert vibration(law, FlexibleMode(F_BENCH)) == ml.Vibration(0.0, 0.0, 0.0)
    with pytest.raises(ParameterError, match=r"law has zero duration"):
        vibration_graph(law, [1.0])


# --------------------------------------------------------------------------- 5. bad input


@pytest.fixture
def law() -> ml.Law:
    return ml.bench_laws()["bang_bang_acceleration"]


def test_graph_rejects_empty_tau(law):
    with pytest.raises(ParameterError, match=r"tau must not be empty, got array\(\[\]"):
        vibration_graph(law, [])


@pytest.mark.parametrize(("tau", "shown"), [([1.0, np.nan], "nan"), ([-1.0], "-1.0"),
                                            ([0.0], "0.0"), ([np.inf], "inf"), (-2, "-2.0")])
def test_graph_rejects_bad_tau(law, tau, shown):
    with pytest.raises(ParameterError, match=rf"tau must be a finite number > 0, got {shown}"):
        vibration_graph(law, tau)


@pytest.mark.parametrize(("zeta", "shown"), [(1.0, "1.0"), (-0.1, "-0.1"), (np.nan, "nan"),
                                             ([0.0, 1.2], "1.2")])
def test_graph_rejects_bad_zeta(law, zeta, shown):
    rule = rf"damping_ratio must be in \[0.0, 1.0\), got {shown}"
    with pytest.raises(ParameterError, match=rule):
        vibration_graph(law, [1.0, 2.0], zeta)


def test_graph_gives_one_block_per_damping_ratio(law):
    """A 1-d damping_ratio of another length than tau: one block of rows per value
    (the paper's Fig. 11), each equal to that damping ratio's own graph."""
    tau = [1.0, 2.0, 3.0]
    graph = vibration_graph(law, tau, [0.0, 0.1])
    assert graph["tau"].tolist() == tau * 2
    assert graph["damping_ratio"].tolist() == [0.0] * 3 + [0.1] * 3
    for k, zeta in enumerate((0.0, 0.1)):
        block = graph.iloc[3 * k : 3 * k + 3].reset_index(drop=True)
        pd.testing.assert_frame_equal(block, vibration_graph(law, tau, zeta))


def test_graph_rejects_non_broadcastable_zeta(law):
    pattern = (r"^damping_ratio of shape \(3,\) does not broadcast against tau of shape "
               r"\(2, 2\): give one damping ratio, one per tau value, or a 1-d array")
    with pytest.raises(ParameterError, match=pattern):
        vibration_graph(law, np.ones((2, 2)), [0.0, 0.1, 0.2])


@pytest.mark.parametrize("samples", [0, 3, 2.5, -200, True, "200"])
def test_simulate_rejects_bad_samples_per_period(law, samples):
    with pytest.raises(ParameterError,
                       match=rf"samples_per_period must be an integer >= 4, got {samples!r}"):
        simulate(law, FlexibleMode(F_BENCH), samples_per_period=samples)


@pytest.mark.parametrize(("settle", "shown"), [(-1.0, "-1.0"), (np.nan, "nan")])
def test_simulate_rejects_bad_settle_periods(law, settle, shown):
    with pytest.raises(ParameterError, match=rf"settle_periods must .*got {shown}"):
        simulate(law, FlexibleMode(F_BENCH), settle_periods=settle)


@pytest.mark.parametrize("call", [
    lambda x: vibration(x, FlexibleMode(F_BENCH)),
    lambda x: vibration_graph(x, [1.0]),
    lambda x: simulate(x, FlexibleMode(F_BENCH)),
    lambda x: vibration_graphs({"mine": x}, [1.0]),
], ids=["vibration", "vibration_graph", "simulate", "vibration_graphs"])
@pytest.mark.parametrize(("value", "shown"), [
    ("bang_bang_acceleration", "str"), (None, "NoneType"), (LAWS["minimum_jerk"], "LawSpec"),
])
def test_rejects_non_laws(call, value, shown):
    with pytest.raises(ParameterError, match=rf"law must be a motion_laws.Law, got {shown}"):
        call(value)


@pytest.mark.parametrize(("call", "name"), [
    (lambda law, m: vibration(law, m), "mode"),
    (lambda law, m: simulate(law, m), "system"),
], ids=["vibration", "simulate"])
def test_rejects_non_modes(law, call, name):
    with pytest.raises(ParameterError,
                       match=rf"^{name} must be a FlexibleMode or a TwoMassAxis, got float"):
        call(law, 12.1)


# --------------------------------------------------------------------------- residual_vibration
@pytest.mark.parametrize("name", ["bang_bang_acceleration", "jerk_limited", "sine_acceleration",
                                  "minimum_snap"])
def test_residual_vibration_is_the_residual_of_each_mode(name):
    """One vectorised pass equals ``vibration`` mode by mode and the graph times |D|."""
    law = ml.LAWS[name].build(0.2, a_max=20.0, j_max=242.0, s_max=2928.2, v_max=1.6)
    frequency = np.array([[3.0, 12.1, 40.0], [7.5, 12.1, 90.0]])
    damping = np.array([[0.0], [0.1]])
    out = ml.residual_vibration(law, frequency, damping)
    assert out.shape == (2, 3)
    for (i, j), value in np.ndenumerate(out):
        mode = FlexibleMode(frequency[i, j], damping[i, 0])
        # rel 1e-12, or rounding (1e-15 of the distance) where the residual vanishes
        assert value == pytest.approx(ml.vibration(law, mode).residual, rel=1e-12, abs=2e-16)
        tau = law.duration * frequency[i, j]
        graph = vibration_graph(law, [tau], damping[i, 0], residual_only=True)
        assert value == pytest.approx(graph["residual"].iloc[0] * 0.2, rel=1e-9, abs=2e-16)


def test_residual_vibration_of_a_zero_move_is_zero():
    law = ml.jerk_limited(0.0, a_max=20.0, j_max=242.0)
    np.testing.assert_array_equal(ml.residual_vibration(law, [5.0, 12.1], 0.05), [0.0, 0.0])


@pytest.mark.parametrize(("kwargs", "rule"), [
    ({"frequency": 0.0}, r"frequency must be a finite number > 0, got 0.0"),
    ({"frequency": [1.0, np.inf]}, r"frequency must be a finite number > 0, got inf"),
    ({"frequency": 1.0, "damping_ratio": 1.0}, r"damping_ratio must be in \[0.0, 1.0\), got 1.0"),
])
def test_residual_vibration_rejects_bad_modes(law, kwargs, rule):
    with pytest.raises(ParameterError, match=rule):
        ml.residual_vibration(law, **kwargs)


def test_residual_vibration_rejects_a_non_law():
    with pytest.raises(ParameterError, match=r"law must be a motion_laws\.Law, got str"):
        ml.residual_vibration("jerk_limited", 12.1)
