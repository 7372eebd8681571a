"""The compiled exact path (numba) against the numpy one: the same numbers to 1e-12.

:data:`motion_laws.vibration.EXACT_PATH_VARIABLE` chooses the implementation at each
call; each case here is computed twice, once per path, and compared. A value is held to
``1e-12`` of its own scale: the largest ``peak_error`` of the same law and mode set
(the size of the vibration there), so that a residual that cancels to rounding (a
tuned or shaped law) is compared at the size of the terms that cancel.

The cases span the registry laws from micrometres to metres with seeded random limits,
tuned and shaped laws, laws whose position or velocity jumps (setpoint streams held or
interpolated linearly), harmonic laws at and near resonance, modes from far slower
than the move (every segment in the Taylor branch) to far faster, damped and undamped.
``MOTION_LAWS_SWEEP_SIZE`` sets the number of random laws (default 24).
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import motion_laws as ml
from motion_laws import export, shapers, tuning
from motion_laws.vibration import EXACT_PATH_VARIABLE

pytest.importorskip("numba")

SWEEP_SIZE = int(os.environ.get("MOTION_LAWS_SWEEP_SIZE", "24"))
RTOL = 1e-12
#: tau = T_f / T_n from a mode far slower than the move (Taylor branch) to far faster.
TAU = np.concatenate([np.geomspace(1e-4, 0.5, 7), np.linspace(0.5, 12.0, 23),
                      [37.3, 101.0]])
ZETA = (0.0, 0.05, 0.6)


def both_paths(monkeypatch, fn):
    """``fn()`` on the numpy path, then on the compiled one."""
    out = []
    for path in ("numpy", "numba"):
        monkeypatch.setenv(EXACT_PATH_VARIABLE, path)
        out.append(fn())
    monkeypatch.delenv(EXACT_PATH_VARIABLE)
    return out


def eps_bound(law, omega, zeta):
    """``(int |a| + sum |dv| + |lambda| sum |dx|) / omega_d`` (m), a bound of ``|eps|``."""
    t = np.linspace(0.0, law.duration, 20001)[:-1]
    total = np.abs(law.evaluate(t, 2)).mean() * law.duration
    dx, dv = np.abs(law.jumps(0)[1]).sum(), np.abs(law.jumps(1)[1]).sum()
    return (total + dv + omega * dx) / (omega * np.sqrt(1 - zeta**2))


def assert_same_graph(old, new, what, law):
    omega = 2 * np.pi * old["tau"].to_numpy() / law.duration
    bound = eps_bound(law, omega, old["damping_ratio"].to_numpy()) / abs(law.distance)
    scale = np.maximum(float(old["peak_error"].max()), bound)
    for key in ("residual", "during_motion", "peak_error"):
        a, b = old[key].to_numpy(), new[key].to_numpy()
        err = np.abs(a - b) / (RTOL * np.maximum(np.abs(a), scale))
        assert err.max() <= 1.0, (what, key, int(err.argmax()), a[err.argmax()], b[err.argmax()])


def check_law(monkeypatch, law, what, tau=TAU):
    for zeta in ZETA:
        old, new = both_paths(monkeypatch, lambda z=zeta: ml.vibration_graph(law, tau, z))
        assert_same_graph(old, new, (what, zeta), law)


def random_laws(seed: int, n: int):
    """Registry laws with log-uniform distances 1e-6..1 m and limits over decades."""
    rng = np.random.default_rng(seed)
    names = list(ml.LAWS)
    for k in range(n):
        name = names[k % len(names)]
        spec = ml.LAWS[name]
        distance = float(10 ** rng.uniform(-6, 0)) * (1 if k % 2 else -1)
        pool = {"a_max": 10 ** rng.uniform(-1, 2), "j_max": 10 ** rng.uniform(0, 4),
                "s_max": 10 ** rng.uniform(1, 6), "v_max": 10 ** rng.uniform(-2, 1)}
        limits = {key: pool[key] for key in spec.limits}
        v_max = pool["v_max"] if k % 3 else None
        yield f"{name}#{k}", spec.function(distance, v_max=v_max, **limits)


@pytest.mark.parametrize("name", list(ml.LAWS))
def test_registry_laws_at_the_bench(monkeypatch, name):
    check_law(monkeypatch, ml.bench_laws()[name], name)


def test_random_registry_laws_from_micrometres_to_metres(monkeypatch):
    for what, law in random_laws(20261215, SWEEP_SIZE):
        check_law(monkeypatch, law, what, tau=TAU[::3])


def test_tuned_and_shaped_laws(monkeypatch):
    mode = ml.FlexibleMode(ml.BENCH.frequency, 0.05)
    laws = {
        "tuned_jerk": tuning.tuned_jerk_limited(0.005, mode, a_max=20.0),
        "tuned_jerk_long": tuning.tuned_jerk_limited(0.2, mode, a_max=20.0, v_max=1.667),
        "tuned_snap": tuning.tuned_snap_limited(0.05, mode, a_max=20.0),
        "zvd": tuning.shape(ml.bench_laws()["jerk_limited"], shapers.zvd(12.1, 0.05)),
        "ei_sine": tuning.shape(ml.bench_laws()["sine_acceleration"], shapers.ei(9.0, 0.02)),
    }
    for what, law in laws.items():
        check_law(monkeypatch, law, what)
        # on its own mode, where the residual cancels to rounding
        old, new = both_paths(monkeypatch, lambda law=law: ml.vibration(law, mode))
        scale = old.peak_error
        for key in ("residual", "during_motion", "peak_error"):
            assert abs(getattr(old, key) - getattr(new, key)) <= RTOL * scale, (what, key)


@pytest.mark.parametrize("interpolation", ["hold", "linear", "cubic"])
def test_setpoint_streams_with_jumps(monkeypatch, interpolation):
    law = ml.bench_laws()["jerk_limited"]
    for cycle, scale in ((2e-3, 1.0), (1e-2, 1e-5)):
        t = np.arange(int(np.ceil(law.duration / cycle)) + 1) * cycle
        x = law.evaluate(t) * scale
        v = law.evaluate(t, 1) * scale
        stream = export.executed_law(x, cycle, velocities=v, interpolation=interpolation)
        check_law(monkeypatch, stream, (interpolation, cycle), tau=TAU[::2])


@pytest.mark.parametrize("name", ["sine_acceleration", "sine_squared_acceleration"])
def test_harmonic_laws_at_and_near_resonance(monkeypatch, name):
    law = ml.bench_laws()[name]
    w = float(np.abs(law.harmonic[0]).max())
    tau_res = w * law.duration / (2 * np.pi)
    tau = tau_res * np.array([1.0, 1 - 1e-9, 1 + 1e-6, 1 - 1e-3, 1.01, 0.5, 2.0])
    check_law(monkeypatch, law, name, tau=tau)


def test_vibration_and_residual_vibration(monkeypatch):
    rng = np.random.default_rng(7)
    for what, law in random_laws(99, 14):
        freq = 10 ** rng.uniform(-1, 3, 5)
        zeta = rng.choice([0.0, 0.02, 0.3], 5)
        old, new = both_paths(
            monkeypatch, lambda law=law, f=freq, z=zeta: ml.residual_vibration(law, f, z))
        scale = eps_bound(law, 2 * np.pi * freq, zeta)
        assert np.all(np.abs(old - new) <= RTOL * np.maximum(old, scale)), what
        for f, z in zip(freq[:2], zeta[:2], strict=True):
            mode = ml.FlexibleMode(float(f), float(z))
            a, b = both_paths(monkeypatch, lambda law=law, mode=mode: ml.vibration(law, mode))
            for key in ("residual", "during_motion", "peak_error"):
                assert abs(getattr(a, key) - getattr(b, key)) <= RTOL * a.peak_error, (
                    what, f, z, key)


def test_both_paths_refuse_the_same_grids(monkeypatch):
    law = ml.bench_laws()["jerk_limited"]
    mode = ml.FlexibleMode(1000.0)
    for path in ("numpy", "numba"):
        monkeypatch.setenv(EXACT_PATH_VARIABLE, path)
        with pytest.raises(ml.ParameterError, match="max_grid_points=1000"):
            ml.vibration(law, mode, max_grid_points=1000)
        # the documented count (8 points a period, 4 intervals a segment, ends
        # included): at the limit it passes on both, one below it is refused
        size = sum(max(4, int(np.ceil(h * 12.1 * 8))) + 1 for h in law.durations)
        ml.vibration(law, ml.FlexibleMode(12.1), max_grid_points=size)
        with pytest.raises(ml.ParameterError, match=f"max_grid_points={size - 1}"):
            ml.vibration(law, ml.FlexibleMode(12.1), max_grid_points=size - 1)


def test_an_unknown_path_is_refused(monkeypatch):
    monkeypatch.setenv(EXACT_PATH_VARIABLE, "fortran")
    law = ml.bench_laws()["jerk_limited"]
    with pytest.raises(ml.ParameterError, match=r"MOTION_LAWS_EXACT_PATH .*'numba', 'numpy'"):
        ml.vibration(law, ml.FlexibleMode(12.1))


def test_importing_the_package_and_the_command_line_does_not_import_numba():
    code = "import sys, motion_laws, motion_laws.cli; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_without_numba_the_numpy_path_serves():
    """numba missing (an import that fails): the default path is the numpy one."""
    code = (
        "import sys; sys.modules['numba'] = None\n"
        "import os, motion_laws as ml\n"
        "law = ml.bench_laws()['jerk_limited']; mode = ml.FlexibleMode(12.1, 0.05)\n"
        "a = ml.vibration(law, mode)\n"
        "os.environ['MOTION_LAWS_EXACT_PATH'] = 'numpy'\n"
        "b = ml.vibration(law, mode)\n"
        "print(a == b, 'motion_laws._exact_kernel' in sys.modules)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != EXACT_PATH_VARIABLE}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    assert out.stdout.split() == ["True", "False"]



def test_the_graph_table_is_the_same_on_both_paths(monkeypatch):
    """One float column per documented name, a plain row index, and a column index of
    its own (renaming one table's columns leaves the next table alone)."""
    law = ml.bench_laws()["jerk_limited"]
    names = ["tau", "damping_ratio", "residual", "during_motion", "peak_error"]
    for residual_only, columns in ((False, names), (True, names[:3])):
        old, new = both_paths(monkeypatch, lambda r=residual_only: ml.vibration_graph(
            law, [0.5, 2.0, 3.5], [0.0, 0.1], residual_only=r))
        for frame in (old, new):
            assert list(frame.columns) == columns
            assert all(dtype == np.float64 for dtype in frame.dtypes)
            assert list(frame.index) == list(range(6))
        np.testing.assert_array_equal(old[["tau", "damping_ratio"]], new[["tau", "damping_ratio"]])
    old.columns.name = "renamed"
    assert ml.vibration_graph(law, [1.0]).columns.name is None


def test_the_division_by_the_pole_is_the_complex_division():
    """The kernel's division by lambda with its constants computed once: bit for bit
    what the complex division gives, on both of its branches."""
    from motion_laws import _exact_kernel as kernel

    divide = kernel._jit(lambda x, y: x / y)
    rng = np.random.default_rng(5)
    for _ in range(200):
        omega, zeta = 10 ** rng.uniform(-3, 6), rng.choice([0.0, rng.uniform(0, 0.999)])
        lam = complex(zeta * omega, -omega * np.sqrt(1 - zeta**2))
        by_real, ratio, denom = kernel._divisor(lam)
        assert by_real == (abs(lam.real) >= abs(lam.imag))
        for a in (complex(*rng.normal(size=2) * 10 ** rng.uniform(-8, 8, 2)), 1.0 + 0j):
            got = kernel._over_lam(a, by_real, ratio, denom)
            want = divide(a, lam)
            assert (got.real, got.imag) == (want.real, want.imag)


def test_a_harmonic_bound_cut_short_decides_the_same():
    """``_bound`` with a threshold ``enough`` returns at most ``enough`` exactly when
    the full bound (threshold -1) is at most ``enough``, and never below it."""
    from motion_laws import _exact_kernel as kernel

    rng = np.random.default_rng(11)
    kk = 4
    for _ in range(300):
        smooth = rng.normal(size=(1, 2, kk)) * 10.0 ** -np.arange(kk)
        alpha, beta = rng.normal(size=2)
        w = rng.uniform(1, 50)
        amplitude = float(np.hypot(alpha, beta))
        wave = np.array([[[alpha, beta, w * amplitude, amplitude, np.arctan2(beta, alpha)]] * 2])
        lo = rng.uniform(0, 1)
        hi = lo + rng.uniform(0, 0.5)
        args = (lo, hi, 2.0, rng.choice([0.0, 0.3]), rng.uniform(0, 2), smooth, wave, 0, 1,
                kk, True, w, np.empty(kk))
        full = kernel._bound(*args, -1.0)
        for enough in (0.5 * full, full, full * (1 + 1e-14), 2 * full, rng.uniform(0, 2 * full)):
            cut = kernel._bound(*args, enough)
            assert cut >= full
            assert (cut <= enough) == (full <= enough)


def test_the_interpolation_bound_covers_the_bracket():
    """``_interpolation_bound``: from three signed grid values of ``y`` and a bound
    ``M3`` of ``|y'''|``, at least the largest ``|y|`` on the candidate's bracket (centred,
    or at the start or end of a segment), and at most ``M3 delta^3 / (9 sqrt 3)`` above
    the quadratic through the points. Checked on damped sinusoids plus cubics sampled
    densely, from 2 to 16 grid points per period."""
    from motion_laws import _exact_kernel as kernel

    rng = np.random.default_rng(17)
    for _ in range(300):
        omega = 10 ** rng.uniform(-1, 3)
        decay = rng.choice([0.0, rng.uniform(0, 0.6)]) * omega
        amplitude, phase = rng.uniform(0.1, 2.0), rng.uniform(0, 2 * np.pi)
        cubic = rng.normal(size=4) * omega ** np.arange(4) * rng.uniform(0, 1)
        delta = 2 * np.pi / omega / rng.uniform(2, 16)
        u0 = rng.uniform(0, 3) * delta

        def y(u, amplitude=amplitude, omega=omega, decay=decay, phase=phase, cubic=cubic,
              u0=u0):
            s = u - u0
            return (amplitude * np.exp(-decay * s) * np.cos(omega * s + phase)
                    + np.polyval(cubic[::-1], s))

        # |y'''| <= |lambda|^3 A e^{-decay s} (s >= 0) + 6 |c3|
        m3 = np.hypot(decay, omega) ** 3 * amplitude + 6 * abs(cubic[3])
        nodes = u0 + delta * np.arange(3)
        values = y(nodes)
        for s_lo, s_hi, offset in ((-1.0, 1.0, 0), (0.0, 1.0, 1), (-1.0, 0.0, -1)):
            # the candidate at node 1 - offset; its bracket in steps from it
            centre = nodes[1] - offset * delta
            dense = np.linspace(centre + s_lo * delta, centre + s_hi * delta, 2001)
            truth = np.abs(y(dense)).max()
            got = kernel._interpolation_bound(*values, s_lo, s_hi, float(offset),
                                              m3 * delta**3, 0.0)
            scale = amplitude + np.abs(y(dense)).max()
            assert got >= truth - 1e-13 * scale
            fit = np.polyfit([-1, 0, 1], values, 2)
            s = np.append((dense - nodes[1]) / delta, -fit[1] / (2 * fit[0]))  # and the vertex
            inside = (s >= (dense[0] - nodes[1]) / delta - 1e-12) & (
                s <= (dense[-1] - nodes[1]) / delta + 1e-12)
            s = s[inside]
            assert got <= np.abs(np.polyval(fit, s)).max() + m3 * delta**3 / (9 * np.sqrt(3)) * (
                1 + 1e-12) + 1e-13 * scale


def test_the_polish_start_angle_is_the_arctangent():
    """``_start_angle``: ``atan2(y, x)`` to 2.4e-4 of it where ``|y| <= x < inf``, atan2
    itself elsewhere (NaN and infinities included)."""
    import math

    from motion_laws import _exact_kernel as kernel

    rng = np.random.default_rng(29)
    for _ in range(1000):
        x = 10.0 ** rng.uniform(-30, 30)
        y = x * rng.uniform(-1, 1)
        want = math.atan2(y, x)
        assert abs(kernel._start_angle(y, x) - want) <= 2.4e-4 * abs(want)
    for y, x in ((1.0, 0.5), (-3.0, 1.0), (1.0, -1.0), (0.0, -2.0), (1.0, math.inf),
                 (math.inf, 1.0), (math.inf, math.inf), (1.0, 0.0)):
        assert kernel._start_angle(y, x) == math.atan2(y, x)
    assert math.isnan(kernel._start_angle(math.nan, 1.0))


def test_the_polish_model_stop_is_the_maximum():
    """``_polish`` on ``y = A sin(omega u + phi) + K`` (an undamped mode, a constant
    acceleration):
    from starts on either side of a crest, some stopping on the maximum of Newton's
    quadratic model and some on an iterate, the value is the crest ``A + K`` to a few
    roundings, and never above it by more."""
    from motion_laws import _exact_kernel as kernel

    rng = np.random.default_rng(31)
    eps = np.finfo(float).eps
    for _ in range(60):
        omega, amplitude = 10 ** rng.uniform(-2, 4), 10 ** rng.uniform(-6, 1)
        offset, phase = amplitude * rng.uniform(0, 2), rng.uniform(0, 2 * np.pi)
        lam = complex(0.0, -omega)
        c = np.array([amplitude * omega * np.exp(1j * phase)])
        # the constant acceleration K omega^2 (q' = -lambda q + a): r_0 = a / lambda
        poly = np.array([[offset * omega**2]])
        r = poly / lam
        crest = ((np.pi / 2 - phase) % (2 * np.pi)) / omega + 2 * np.pi / omega
        truth = amplitude + offset
        zeros, czeros = np.zeros(1), np.zeros(1, dtype=complex)
        for e0 in np.concatenate([np.geomspace(1e-5, 0.4, 12), -np.geomspace(1e-5, 0.4, 12)]):
            start = crest + e0 / omega
            got = kernel._polish(
                0, start, crest - 0.5 / omega, crest + 0.5 / omega, 1, lam, omega, 0.0, c, r,
                1, np.zeros(1, dtype=bool), np.zeros(1, dtype=bool), np.zeros((1, 2), complex),
                0, czeros, False, zeros, czeros, czeros, czeros, poly, zeros, zeros,
                10 * np.pi / omega, 1e-10, 2.0**-56, 40, omega**3 * amplitude)
            assert abs(got - truth) <= 8 * eps * truth, (omega, amplitude, e0, got - truth)
