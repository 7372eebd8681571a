"""Tests of motion_laws.frequency: the exact transforms of the laws, in layers.

1. a second method: each segment's integral ``int_0^h d(u) e^{-su} du`` in
   120-digit arithmetic (the power-basis closed form, and ``mpmath.quad`` at the
   lower frequencies) from the law's own coefficients, over 1e-6 to 1e4
   move-frequencies, relative 1e-9 wherever the magnitude is above 1e-12 of its
   peak;
2. golden values: the zero-frequency values, the bang-bang laws' boxes and
   their step decomposition (eqs. 19-21);
3. the bridge to the time domain: the residual of the exact path equals
   ``|A(j omega)|/omega`` (undamped) and ``|pole_transform|/omega_d`` (damped);
   a shaped law's spectrum is the law's times the shaper's transfer function;
4. the asymptotic decay set by the registry's continuity, and the envelope;
5. the axis's frequency responses against python-control's transfer functions;
6. bad input, ``match=`` on every error.

The seeded random sweeps take ``MOTION_LAWS_SWEEP_SIZE`` cases (default 200).
"""

from __future__ import annotations

import importlib
import math
import os
import zlib

import mpmath as mp
import numpy as np
import pandas as pd
import pytest

import motion_laws as ml
from motion_laws import LAWS, FlexibleMode, ParameterError, TwoMassAxis, shapers, tuning
from motion_laws.frequency import (
    JUMP_TOLERANCE,
    Decay,
    asymptotic_decay,
    laplace_transform,
    pole_transform,
    spectrum,
    spectrum_envelope,
    spectrum_table,
)

vibration_module = importlib.import_module("motion_laws.vibration")

SWEEP_SIZE = int(os.environ.get("MOTION_LAWS_SWEEP_SIZE", "200"))
BENCH_LAWS = ml.bench_laws()
#: Laws that cruise at v_max (a long move): the smooth laws are then split in halves.
CRUISE_LAWS = {
    name: spec.build(1.5, a_max=20.0, j_max=242.0, s_max=8000.0, v_max=1.0)
    for name, spec in LAWS.items()
}
ORDERS = range(5)


# --------------------------------------------------------------------------- the oracle


def _mp(value: float) -> mp.mpf:
    return mp.mpf(float(value))


class Oracle:
    """``F_n(s)`` of a law from its coefficients, segment by segment, in 120 digits.

    The law is taken as :meth:`motion_laws.Law.evaluate` sees it: segment ``i``
    on ``[breaks[i], breaks[i + 1]]``. Dirac impulses are the jumps of the lower
    orders. The float coefficients leave rounding residue (~1e-16 of the
    derivative's size) where a derivative is continuous. Below ``|s T_f| = 1``
    the oracle is the transform of the float law as it is (its residue
    impulses included, which cancel its regular part's residue). Above, a
    residue below ``JUMP_TOLERANCE`` of the derivative's size is no jump: it
    carries no impulse, and its boundary term (below the rounding of the values
    there) is removed, as the law's continuity requires.
    """

    def __init__(self, law: ml.Law) -> None:
        self.law = law
        self.k = law.coeffs.shape[0]
        self.m = law.n_segments
        self.starts = [_mp(b) for b in law.breaks]
        self.lengths = [self.starts[i + 1] - self.starts[i] for i in range(self.m)]
        self.asc = [[_mp(c) for c in law.coeffs[::-1, i]] for i in range(self.m)]
        self.harm = []
        for i in range(self.m):
            if law.harmonic is not None and law.harmonic[0, i] != 0:
                w, hc, hs = (_mp(x) for x in law.harmonic[:, i])
                self.harm.append((w, mp.mpc(hc, -hs)))
            else:
                self.harm.append(None)
        self.top = self.k + (6 if law.harmonic is not None else 0)
        self.w_max = max((abs(h[0]) for h in self.harm if h is not None), default=mp.mpf(0))
        self.sides = []
        for q in range(self.top):
            sides = []
            for j in range(self.m + 1):
                right = (self.value(j, q, 0) if j < self.m
                         else (_mp(law.distance) if q == 0 else mp.mpf(0)))
                left = self.value(j - 1, q, self.lengths[j - 1]) if j else mp.mpf(0)
                sides.append(right - left)
            size = max(max(abs(self.value(i, q, self.lengths[i] * r / 16)) for r in range(17))
                       for i in range(self.m))
            if q == 0:
                size = max(size, abs(_mp(law.distance)))
            self.sides.append([(jump, abs(jump) <= JUMP_TOLERANCE * size) for jump in sides])

    def value(self, i: int, q: int, u: mp.mpf) -> mp.mpf:
        v = mp.fsum(self.asc[i][p] * math.perm(p, q) * u ** (p - q) for p in range(q, self.k))
        if self.harm[i] is not None:
            w, z = self.harm[i]
            v += mp.re(z * (1j * w) ** q * mp.exp(1j * w * u))
        return v

    def segment(self, i: int, n: int, s: mp.mpc, quadrature: bool) -> mp.mpc:
        h = self.lengths[i]
        if quadrature:
            pieces = mp.linspace(0, h, 2 + int(abs(s) * h))
            return mp.quad(lambda u: self.value(i, n, u) * mp.exp(-s * u), pieces)
        total = mp.mpc(0)
        x = s * h
        for j in range(self.k - n):  # coefficient of u^j in the derivative n
            c = self.asc[i][j + n] * math.perm(j + n, n)
            if s == 0:
                total += c * h ** (j + 1) / (j + 1)
            else:
                partial = mp.fsum(x**r / mp.factorial(r) for r in range(j + 1))
                total += c * mp.factorial(j) / s ** (j + 1) * (1 - mp.exp(-x) * partial)
        if self.harm[i] is not None:
            w, z = self.harm[i]
            for c, iw in ((z / 2 * (1j * w) ** n, 1j * w),
                          (mp.conj(z) / 2 * (-1j * w) ** n, -1j * w)):
                y = (s - iw) * h
                total += c * (h if y == 0 else (1 - mp.exp(-y)) / (s - iw))
        return total

    def __call__(self, s: complex, n: int, *, quadrature: bool = False) -> complex:
        s = mp.mpc(s)
        total = mp.mpc(0)
        for i in range(self.m):
            total += mp.exp(-s * self.starts[i]) * self.segment(i, n, s, quadrature)
        far = abs(s) * self.starts[-1] >= 1 and abs(s) >= 2 * self.w_max
        for q in range(self.top):
            for j, (jump, residue) in enumerate(self.sides[q]):
                term = mp.exp(-s * self.starts[j]) * jump
                if q < n and not (residue and far):  # a Dirac impulse (or its derivatives)
                    total += term * s ** (n - 1 - q)
                elif q >= n and residue and far:
                    total -= term * s ** (n - 1 - q)
        if n == 0:
            total += _mp(self.law.distance) * mp.exp(-s * self.starts[-1]) / s
        return complex(total)


@pytest.fixture(scope="module")
def oracles() -> dict[str, Oracle]:
    mp.mp.dps = 120
    laws = {**BENCH_LAWS, **{f"{k}+cruise": v for k, v in CRUISE_LAWS.items()}}
    return {name: Oracle(law) for name, law in laws.items()}


def _law(name: str) -> ml.Law:
    return CRUISE_LAWS[name[: -len("+cruise")]] if name.endswith("+cruise") else BENCH_LAWS[name]


ALL_NAMES = [*BENCH_LAWS, *(f"{k}+cruise" for k in CRUISE_LAWS)]


# --------------------------------------------------------------------------- 1. second method


@pytest.mark.parametrize("name", ALL_NAMES)
def test_spectrum_against_high_precision_integrals(name, oracles):
    """Relative 1e-9 wherever |F| > 1e-12 of its peak, 1e-6 .. 1e4 move-frequencies."""
    law = _law(name)
    oracle = oracles[name]
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    moves = np.sort(np.concatenate([10 ** rng.uniform(-6, 0, 6), 10 ** rng.uniform(0, 4, 10)]))
    f = moves / law.duration
    for n in ORDERS:
        got = np.asarray(spectrum(law, f, order=n))
        ref = np.array([oracle(2j * math.pi * x, n) for x in f])
        peak = max(np.abs(ref).max(), 0.0)
        ok = np.abs(ref) > 1e-12 * peak
        assert ok.sum() >= 4
        rel = np.abs(got[ok] - ref[ok]) / np.abs(ref[ok])
        assert rel.max() < 1e-9, (n, rel.max())


@pytest.mark.parametrize("name", list(BENCH_LAWS))
def test_spectrum_against_quadrature(name, oracles):
    """mpmath.quad of each segment's acceleration (30 digits) at low frequencies."""
    law = BENCH_LAWS[name]
    oracle = oracles[name]
    mp.mp.dps = 30
    try:
        f = np.array([0.0, 0.37, 2.9]) / law.duration
        got = np.asarray(spectrum(law, f, order=2))
        ref = np.array([oracle(2j * math.pi * x, 2, quadrature=True) for x in f])
        scale = np.abs(ref).max()
        assert np.all(np.abs(got - ref) <= 1e-9 * np.maximum(np.abs(ref), 1e-12 * scale))
    finally:
        mp.mp.dps = 120


# --------------------------------------------------------------------------- 2. golden values


@pytest.mark.parametrize("name", ALL_NAMES)
def test_zero_frequency_values(name):
    law = _law(name)
    assert spectrum(law, 0.0, order=1) == pytest.approx(law.distance, rel=1e-13)
    for n in (2, 3, 4):
        assert spectrum(law, 0.0, order=n) == 0.0  # int a = 0: rest to rest
    assert spectrum(law, 0.0, order=0) == complex(math.inf, 0.0)  # the held distance: D/s
    # the limits: s F_0(s) -> D, F_2(s)/s -> -int t v dt... = F_1'(0) - first moment
    s = 1e-7j / law.duration
    assert s * laplace_transform(law, s, order=0) == pytest.approx(law.distance, rel=1e-6)
    t = np.linspace(0.0, law.duration, 20001)
    v = law.evaluate(t, 1)
    moment = np.trapezoid(t * v, t)
    assert (laplace_transform(law, s, order=2) / s).real == pytest.approx(law.distance, rel=1e-6)
    assert (laplace_transform(law, s, order=1) - law.distance).imag / s.imag == pytest.approx(
        -moment, rel=1e-6
    )


def test_backward_move_is_the_negative():
    spec = LAWS["jerk_limited"]
    forward, backward = spec.build(0.2, a_max=20.0, j_max=242.0), spec.build(-0.2, a_max=20.0,
                                                                              j_max=242.0)
    f = np.logspace(-3, 3, 50)
    for n in ORDERS:
        np.testing.assert_allclose(spectrum(backward, f, order=n), -spectrum(forward, f, order=n),
                                   rtol=1e-13, atol=0)


def test_bang_bang_acceleration_is_two_boxes(rng):
    """v = D box(T/2) * box(T/2): V(s) = D B(sT/2)^2, B(x) = (1 - e^-x)/x."""
    for _ in range(SWEEP_SIZE // 20):
        distance, a_max = rng.uniform(1e-5, 2.0), rng.uniform(0.1, 100.0)
        law = ml.bang_bang_acceleration(distance, a_max=a_max)
        f = 10 ** rng.uniform(-6, 4, 50) / law.duration
        x = 2j * math.pi * f * law.duration / 2
        box = -np.expm1(-x) / x
        np.testing.assert_allclose(spectrum(law, f, order=1), distance * box**2, rtol=1e-9)


@pytest.mark.parametrize("name", ["bang_bang_acceleration", "jerk_limited", "snap_limited"])
@pytest.mark.parametrize("cruise", [False, True])
def test_top_derivative_impulses_are_the_step_decomposition(name, cruise):
    """The derivative above the piecewise-constant one is sum A_i delta(t - T_i): F(s)."""
    law = CRUISE_LAWS[name] if cruise else BENCH_LAWS[name]
    steps = tuning.step_decomposition(law)
    f = np.concatenate([[0.0], np.logspace(-4, 4, 200) / law.duration])
    s = 2j * math.pi * f
    want = steps.transfer(s)
    scale = np.abs(steps.amplitudes).sum()
    if steps.order < 4:  # the snap-limited law's impulses are in order 5
        got = spectrum(law, f, order=steps.order + 1)
        assert np.all(np.abs(got - want) <= 1e-9 * np.maximum(np.abs(want), 1e-6 * scale))
    # the piecewise-constant derivative itself: F(s)/s
    below = spectrum(law, f[1:], order=steps.order)
    want = want[1:] / s[1:]
    assert np.all(np.abs(below - want) <= 1e-9 * np.maximum(np.abs(want), 1e-6 * scale
                                                            / np.abs(s[1:])))


def test_orders_are_related_by_s(rng):
    """F_n(s) = s F_{n-1}(s) at complex s, both half-planes (the law starts at rest)."""
    for law in [*BENCH_LAWS.values(), *CRUISE_LAWS.values()]:
        s = (rng.uniform(-3, 3, 30) + 1j * rng.uniform(-300, 300, 30)) / law.duration
        for n in range(1, 5):
            np.testing.assert_allclose(laplace_transform(law, s, order=n),
                                       s * laplace_transform(law, s, order=n - 1), rtol=1e-12)


def test_laplace_transform_is_the_integral_in_the_right_half_plane():
    """A real s > 0: the plain integral int a e^{-st} dt, by quadrature of evaluate."""
    from scipy.integrate import quad

    for law in BENCH_LAWS.values():
        for sigma in (0.5, 20.0):
            s = sigma / law.duration
            want = 0.0
            for i in range(law.n_segments):
                a, b = law.breaks[i], law.breaks[i + 1]
                want += quad(lambda t, law=law, s=s: law.evaluate(t, 2) * math.exp(-s * t),
                             a, b, epsabs=0, epsrel=1e-13)[0]
            scale = law.duration * max(law.peaks.acceleration, 1e-300)
            assert abs(laplace_transform(law, s) - want) <= 1e-11 * scale


def test_scalar_and_shape():
    law = BENCH_LAWS["minimum_jerk"]
    assert isinstance(spectrum(law, 3.0), complex)
    assert isinstance(laplace_transform(law, 1j), complex)
    f = np.linspace(0, 50, 12).reshape(3, 4)
    out = spectrum(law, f)
    assert out.shape == (3, 4)
    np.testing.assert_array_equal(out.ravel(), spectrum(law, f.ravel()))


def test_zero_distance_law():
    law = ml.bang_bang_acceleration(0.0, a_max=1.0)
    assert law.n_segments == 0
    np.testing.assert_array_equal(spectrum(law, [0.0, 1.0], order=0), [0.0, 0.0])
    assert pole_transform(law, FlexibleMode(3.0, 0.1)) == 0.0


# --------------------------------------------------------------------------- 3. the bridge


def _random_laws(rng: np.random.Generator, count: int) -> list[ml.Law]:
    laws = []
    for _ in range(count):
        spec = LAWS[rng.choice(list(LAWS))]
        distance = 10 ** rng.uniform(-5, 0.5) * rng.choice([-1, 1])
        pool = {"a_max": 10 ** rng.uniform(-1, 2), "j_max": 10 ** rng.uniform(1, 4),
                "s_max": 10 ** rng.uniform(2, 6),
                "v_max": None if rng.random() < 0.5 else 10 ** rng.uniform(-1.5, 0.5)}
        laws.append(spec.build(float(distance), **pool))
    return laws


def _time_domain_residual(law: ml.Law, mode: FlexibleMode) -> float:
    """``|q(T_f)| / omega_d`` from the exact path's time-domain state, segment by segment.

    ``q' = p q + a`` integrated in closed form over each segment (polynomial and
    harmonic particular solutions, Taylor series on short segments): the second
    method of the residual, which :func:`motion_laws.vibration` reports through
    the transform at the pole.
    """
    response = vibration_module._Response(law, np.array([mode.omega_n]),
                                          np.array([mode.damping_ratio]))
    return float(np.abs(response.end[0]) / mode.omega_d)


def test_undamped_residual_is_the_spectrum_over_omega(rng):
    """|A(j 2 pi f)| / (2 pi f) = the time-domain residual of FlexibleMode(f, 0) (eq. 8)."""
    laws = [*BENCH_LAWS.values(), *_random_laws(rng, SWEEP_SIZE // 10)]
    for law in laws:
        for f in 10 ** rng.uniform(-1, 2.5, 4) / law.duration:
            mode = FlexibleMode(f, 0.0)
            want = _time_domain_residual(law, mode)
            got = abs(spectrum(law, f)) / (2 * math.pi * f)
            assert got == pytest.approx(want, rel=1e-9)
            assert ml.vibration(law, mode).residual == pytest.approx(got, rel=1e-12)


def test_damped_residual_is_the_pole_transform(rng):
    """|e^{p T_f} A(p)| / omega_d = the time-domain residual (eqs. 4-5, 19-21)."""
    laws = [*BENCH_LAWS.values(), *_random_laws(rng, SWEEP_SIZE // 10)]
    for law in laws:
        for f in 10 ** rng.uniform(-1, 2.5, 4) / law.duration:
            mode = FlexibleMode(f, rng.uniform(0.0, 0.95))
            want = _time_domain_residual(law, mode)
            got = abs(pole_transform(law, mode)) / mode.omega_d
            assert got == pytest.approx(want, rel=1e-9)
            assert ml.vibration(law, mode).residual == pytest.approx(got, rel=1e-15)
            # the same as the Laplace transform at the pole, where that does not overflow
            if mode.damping_ratio * mode.omega_n * law.duration < 30:
                plain = laplace_transform(law, mode.poles[0]) * np.exp(
                    mode.poles[0] * law.duration)
                assert plain == pytest.approx(pole_transform(law, mode), rel=1e-9, abs=1e-9 * abs(
                    pole_transform(law, mode)) + 1e-12 * abs(law.distance) * mode.omega_n)


def test_pole_transform_of_a_strongly_damped_long_move_does_not_overflow():
    law = ml.jerk_limited(50.0, a_max=2.0, j_max=10.0, v_max=0.5)
    mode = FlexibleMode(50.0, 0.9)
    value = pole_transform(law, mode)
    assert np.isfinite(value)
    assert abs(value) / mode.omega_d == pytest.approx(_time_domain_residual(law, mode), rel=1e-9)
    axis = TwoMassAxis.from_mode(FlexibleMode(12.1, 0.05), m_motor=10.0, m_load=5.0)
    assert pole_transform(law, axis) == pytest.approx(pole_transform(law, axis.mode), rel=1e-15)


SHAPERS = [shapers.zv(12.1, 0.05), shapers.zvd(9.0), shapers.ei(15.0, 0.1),
           shapers.box(0.03), shapers.damped_box(20.0, 0.2), shapers.zv(7.0).convolve(
               shapers.box(0.011))]


@pytest.mark.parametrize("shaper", SHAPERS, ids=lambda sh: sh.name)
@pytest.mark.parametrize("name", ["jerk_limited", "sine_acceleration", "minimum_jerk"])
def test_shaped_spectrum_is_the_product(name, shaper, rng):
    """spectrum(shape(law, H)) = spectrum(law) H(j omega), relative 1e-9 of |spectrum(law)|
    wherever that is above 1e-12 of its peak (the shaper's zeros are tested, the law's not)."""
    law = BENCH_LAWS[name]
    shaped = tuning.shape(law, shaper)
    f = np.concatenate([[0.0], 10 ** rng.uniform(-3, 3.5, 80) / law.duration])
    for n in (1, 2):
        plain = np.asarray(spectrum(law, f, order=n))
        want = plain * shaper.transfer(2j * math.pi * f)
        got = spectrum(shaped, f, order=n)
        ok = np.abs(plain) > 1e-12 * np.abs(plain).max()
        assert np.all(np.abs(got - want)[ok] <= 1e-9 * np.abs(plain)[ok])


def test_tuned_law_has_a_zero_on_the_pole():
    mode = FlexibleMode(12.1, 0.1)
    tuned = tuning.tuned_jerk_limited(0.005, mode, a_max=20.0)
    plain = ml.jerk_limited(0.005, a_max=20.0, j_max=242.0)
    assert abs(pole_transform(tuned, mode)) < 1e-9 * abs(pole_transform(plain, mode))


# --------------------------------------------------------------------------- 4. decay, envelope


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("cruise", [False, True])
def test_asymptotic_decay_follows_the_continuity(name, cruise):
    """m = continuity + 1 jumps: |F_n| ~ C omega^-(m - n + 1), for every order."""
    spec = LAWS[name]
    law = CRUISE_LAWS[name] if cruise else BENCH_LAWS[name]
    continuity = spec.continuity_cruise if cruise else spec.continuity
    assert law.continuity == continuity
    rng = np.random.default_rng(7)
    for n in ORDERS:
        decay = asymptotic_decay(law, n)
        assert isinstance(decay, Decay)
        assert decay.jump_order == continuity + 1
        assert decay.exponent == continuity + 2 - n
        # |F| omega^e stays bounded by C and does not decay: over two bands a
        # decade apart its maximum is the same within the O(1/omega) correction
        maxima = []
        for lo in (2e3, 2e4):
            f = rng.uniform(lo, 2 * lo, 4000) / law.duration
            scaled = np.abs(spectrum(law, f, order=n)) * (2 * math.pi * f) ** decay.exponent
            maxima.append(scaled.max())
        assert maxima[1] <= decay.coefficient * (1 + 1e-2)
        assert maxima[1] == pytest.approx(maxima[0], rel=3e-2)
        assert maxima[1] > 0.2 * decay.coefficient


@pytest.mark.parametrize("name", ALL_NAMES)
def test_envelope_bounds_the_spectrum(name):
    law = _law(name)
    f = np.concatenate([[0.0], np.logspace(-4, 4, 3000) / law.duration])
    for n in ORDERS:
        bound = spectrum_envelope(law, f, order=n)
        magnitude = np.abs(spectrum(law, f, order=n))
        assert np.all(magnitude <= bound * (1 + 1e-9) + 1e-300)
        assert np.all(np.isfinite(bound[1:]))


def test_bang_bang_envelope_is_the_sinc_envelope():
    """|D| omega^(n-1) prod_k min(1, 2/(omega w_k)): two boxes of width T/2."""
    law = BENCH_LAWS["bang_bang_acceleration"]
    f = np.logspace(-3, 4, 500) / law.duration
    omega = 2 * math.pi * f
    for n in range(1, 4):
        want = law.distance * omega ** (n - 1) * np.minimum(1.0, 4 / (omega * law.duration)) ** 2
        np.testing.assert_allclose(spectrum_envelope(law, f, order=n), want, rtol=1e-9)


def test_spectrum_table():
    f = np.logspace(-1, 3, 40)
    table = spectrum_table(BENCH_LAWS, f, order=2)
    assert list(table.columns) == ["law", "frequency", "derivative", "magnitude", "magnitude_db",
                                   "phase", "envelope", "asymptote", "decay_exponent"]
    assert len(table) == len(BENCH_LAWS) * f.size
    assert set(table["derivative"]) == {"acceleration"}
    for name, rows in table.groupby("law"):
        law = BENCH_LAWS[name]
        values = spectrum(law, f)
        np.testing.assert_allclose(rows["magnitude"], np.abs(values), rtol=1e-15)
        np.testing.assert_allclose(rows["phase"], np.angle(values), atol=1e-12)
        with np.errstate(divide="ignore"):  # an exact zero is -inf dB
            db = 20 * np.log10(np.abs(values))
        np.testing.assert_allclose(rows["magnitude_db"], db, rtol=1e-12)
        assert (rows["magnitude"] <= rows["envelope"] * (1 + 1e-9)).all()
        assert (rows["decay_exponent"] == LAWS[name].continuity).all()
    named = spectrum_table(list(BENCH_LAWS.values())[:2], f)
    assert list(pd.unique(named["law"])) == list(BENCH_LAWS)[:2]


# --------------------------------------------------------------------------- 5. the axis


def test_flexible_mode_frequency_response():
    mode = FlexibleMode(12.1, 0.05)
    f = np.logspace(-1, 3, 200)
    response = mode.frequency_response(f)
    s = 2j * math.pi * f
    assert response.output_labels == ["load_position", "error"]
    np.testing.assert_allclose(response.omega, 2 * math.pi * f, rtol=1e-15)
    np.testing.assert_allclose(response.complex[1, 0], mode.error_tf(s), rtol=1e-9)
    w, z = mode.omega_n, mode.damping_ratio
    closed = (2 * z * w * s + w * w) / (s * s + 2 * z * w * s + w * w)
    np.testing.assert_allclose(response.complex[0, 0], closed, rtol=1e-9)


def test_two_mass_axis_frequency_response():
    axis = TwoMassAxis.from_mode(FlexibleMode(12.1, 0.05), m_motor=10.0, m_load=5.0)
    f = np.logspace(-1, 3, 200)
    response = axis.frequency_response(f)
    s = 2j * math.pi * f
    assert response.output_labels == ["load_position", "error", "motor_position"]
    np.testing.assert_allclose(response.complex[1, 0], axis.error_tf(s), rtol=1e-9)
    # eq. 1: x_motor = V1/F * F / s with F = m_tot s^2 x_ref; x_load = V2/V1 x_motor
    motor = axis.motor_velocity_tf(s) * axis.m_tot * s
    np.testing.assert_allclose(response.complex[2, 0], motor, rtol=1e-9)
    np.testing.assert_allclose(response.complex[0, 0], axis.load_velocity_tf(s) * motor,
                               rtol=1e-9)


# --------------------------------------------------------------------------- 6. bad input


def test_bad_input():
    law = BENCH_LAWS["jerk_limited"]
    with pytest.raises(ParameterError, match=r"frequency must be a finite number >= 0, got -1.0"):
        spectrum(law, [1.0, -1.0])
    with pytest.raises(ParameterError, match=r"frequency must be a finite number >= 0, got nan"):
        spectrum(law, math.nan)
    with pytest.raises(ParameterError, match=r"frequency must be a finite number >= 0, got inf"):
        spectrum_envelope(law, math.inf)
    with pytest.raises(ParameterError, match=r"order must be an integer in 0..4, got 5"):
        spectrum(law, 1.0, order=5)
    with pytest.raises(ParameterError, match=r"order must be an integer in 0..4, got -1"):
        laplace_transform(law, 1j, order=-1)
    with pytest.raises(ParameterError, match=r"order must be an integer in 0..4, got 1.5"):
        asymptotic_decay(law, 1.5)
    with pytest.raises(ParameterError, match=r"order must be an integer in 0..4, got True"):
        spectrum_table(BENCH_LAWS, [1.0], order=True)
    with pytest.raises(ParameterError, match=r"law must be a motion_laws.Law, got str"):
        spectrum("jerk_limited", 1.0)
    with pytest.raises(ParameterError, match=r"law must be a motion_laws.Law, got int"):
        spectrum_table({"x": 3}, [1.0])
    with pytest.raises(ParameterError, match=r"s must be finite, got \(nan"):
        laplace_transform(law, complex(math.nan, 1.0))
    with pytest.raises(ParameterError, match=r"s must be complex numbers, got 'a'"):
        laplace_transform(law, "a")
    with pytest.raises(ParameterError, match=r"mode must be a FlexibleMode or a TwoMassAxis"):
        pole_transform(law, 12.1)
    with pytest.raises(ParameterError, match=r"laws must not be empty"):
        spectrum_table({}, [1.0])
    with pytest.raises(ParameterError, match=r"laws must be a mapping of names to laws"):
        spectrum_table(law, [1.0])
    with pytest.raises(ParameterError, match=r"frequency must be a non-empty 1-d array"):
        spectrum_table(BENCH_LAWS, [[1.0]])
    with pytest.raises(ParameterError, match=r"law has zero distance"):
        asymptotic_decay(ml.bang_bang_acceleration(0.0, a_max=1.0), 2)
    mode = FlexibleMode(10.0, 0.1)
    with pytest.raises(ParameterError, match=r"frequency must be a finite number > 0, got 0.0"):
        mode.frequency_response([0.0, 1.0])
    with pytest.raises(ParameterError, match=r"frequency must be a non-empty 1-d array"):
        TwoMassAxis(1.0, 1.0, 100.0).frequency_response([])


# --------------------------------------------------------------------------- 7. figures


def test_plot_spectrum():
    import matplotlib.figure

    from motion_laws import plotting
    from motion_laws.plotting._common import law_title

    mode = FlexibleMode(12.1, 0.05)
    f = np.geomspace(0.1, 1000.0, 400)
    fig = plotting.plot_spectrum(BENCH_LAWS, mode=mode, frequency_uncertainty=0.2, frequency=f)
    assert isinstance(fig, matplotlib.figure.Figure)
    (axis,) = fig.axes
    lines = [line for line in axis.get_lines() if line.get_label() in
             {law_title(n) for n in BENCH_LAWS}]
    assert len(lines) == len(BENCH_LAWS)
    x, y = lines[0].get_data()
    np.testing.assert_allclose(x, f)
    with np.errstate(divide="ignore"):
        want = 20 * np.log10(np.abs(spectrum(BENCH_LAWS["bang_bang_acceleration"], f)))
    np.testing.assert_allclose(y, want, rtol=1e-12)
    assert axis.get_xscale() == "log"
    assert len(axis.patches) == 1  # the band
    other = matplotlib.figure.Figure().subplots()
    assert plotting.plot_spectrum({"a": BENCH_LAWS["minimum_jerk"]}, order=1, ax=other) is (
        other.figure)
    with pytest.raises(ParameterError, match=r"frequency_uncertainty needs a mode"):
        plotting.plot_spectrum(BENCH_LAWS, frequency_uncertainty=0.1)
    with pytest.raises(ParameterError, match=r"frequency_uncertainty must be in \[0, 1\)"):
        plotting.plot_spectrum(BENCH_LAWS, mode=mode, frequency_uncertainty=1.5)
    with pytest.raises(ParameterError, match=r"laws must be a non-empty mapping"):
        plotting.plot_spectrum({})
    with pytest.raises(ParameterError, match=r"mode must be a FlexibleMode or a TwoMassAxis"):
        plotting.plot_spectrum(BENCH_LAWS, mode="12.1")


def test_plot_axis_bode():
    import matplotlib.figure

    from motion_laws import plotting

    axis = TwoMassAxis.from_mode(FlexibleMode(12.1, 0.05), m_motor=10.0, m_load=5.0)
    fig = plotting.plot_axis_bode(axis, np.geomspace(1.0, 100.0, 300))
    assert isinstance(fig, matplotlib.figure.Figure)
    magnitude, phase = fig.axes[:2]
    assert len(magnitude.get_lines()) >= 3 + 1  # three outputs and the mode
    assert phase.get_xscale() == "log"
    marks = [line for line in magnitude.get_lines()
             if np.allclose(line.get_xdata(), axis.mode.frequency, rtol=1e-12)]
    assert len(marks) == 1
    fig = plotting.plot_axis_bode(axis.mode)
    assert len(fig.axes) == 2
    with pytest.raises(ParameterError, match=r"system must be a FlexibleMode or a TwoMassAxis"):
        plotting.plot_axis_bode(3.0)


@pytest.mark.parametrize("factor", [1e-4, 3e-2, 40.0, 600.0])
def test_time_scaling(factor, rng):
    """x_k(t) = x(t / k): F_n^(k)(j omega) = k^(1-n) F_n(j k omega), microseconds to minutes."""
    for law in [*BENCH_LAWS.values(), *CRUISE_LAWS.values()]:
        scaled = law.scaled(duration=law.duration * factor)
        moves = 10 ** rng.uniform(-5, 3.5, 40)
        f = moves / law.duration
        for n in ORDERS:
            want = factor ** (1 - n) * np.asarray(spectrum(law, f, order=n))
            got = np.asarray(spectrum(scaled, f / factor, order=n))
            ok = np.abs(want) > 1e-9 * np.abs(want).max()
            np.testing.assert_allclose(got[ok], want[ok], rtol=1e-9)
