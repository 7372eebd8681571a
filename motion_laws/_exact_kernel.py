"""The exact vibration path of :mod:`motion_laws.vibration`, compiled with numba.

Imported only when the compiled path is selected (see
:func:`motion_laws.vibration.vibration`): importing :mod:`motion_laws` never imports
numba. :func:`exact_path` does, member by member, what the numpy path of
:mod:`motion_laws.vibration` does batch by batch, with the same formulas and the
same decisions (the Taylor and near-resonance cases, the grid of at least 8
points per mode period, the candidate band, the safeguarded Newton polish), so
the two agree to rounding; the tests hold them to 1e-12.

The differences are of rounding only: each member's grid is as fine as its own
mode needs (the numpy path shares one grid per group of members); on the grid,
``exp(-lambda u_j)`` is an exponential every ``_BLOCK`` points and powers of the
step between, and each measure is the oscillation plus its smooth part; a
member's Taylor series has as many terms as its own segments need; a Newton
candidate stops at its own convergence. And two kinds of work the numpy path does
are passed over where an upper bound shows they cannot raise a maximum by more
than ``1e-14`` of it: the segments, taken by decreasing bound, and the candidates
of a segment after its highest (see ``vibration._PRUNE_TOL``); peaks of the same
height are then polished once. A candidate is first held to the quadratic through
its three grid values plus ``M3 delta^3 / (9 sqrt 3)``, ``M3`` a bound of ``|y'''|``
on its segment (``_interpolation_bound``; no transcendental function), then to the
envelope bound ``_bound``, and once a segment's own bound is reached its remaining
candidates are passed over together.

The grid loop records the local maxima of ``|y|`` of both measures as it goes (each
point against its neighbours, without a branch; the same points, in the same order,
as a scan of the run afterwards would find). The polish starts where the sinusoid
through the three grid values peaks, ``atan2`` of the interpolation replaced by
Pade's [5/4] approximant of ``atan`` (within 2.4e-4 of it; the start moves, not the
maximum the Newton steps converge to), and the moduli that only bound a value or
start a step are square roots rather than ``hypot`` (no overflow can occur there).

The polish may stop one evaluation early, on the maximum of Newton's quadratic
model rather than on an iterate. With ``f = sign(y) y`` at the iterate ``u``, Newton's
model ``m(v) = f + f' (v - u) + f'' (v - u)^2 / 2`` (``f'' < 0``) peaks at the step
``nxt = u - f' / f''``, ``d = |nxt - u|``, at ``|y| + gain`` (``gain = f'^2 / (2 |f''|)``),
and Taylor's remainder gives ``|f(v) - m(v)| <= M3 |v - u|^3 / 6`` (``M3`` the segment's
bound of ``|y'''|`` that ``_interpolation_bound`` uses). So ``f(nxt) >= |y| + gain - M3
d^3 / 6``, and the local maximum ``u*``, within ``2 d`` of ``u`` while ``|lambda| d`` is
small, is at most ``|y| + gain + 8 M3 d^3 / 6``: the model's maximum is within ``1.4 M3
d^3`` of it. The stop is taken on a segment that is not special (where ``M3`` holds)
when ``gain <= 2^-40 |y|`` (the step is then far below a period) and ``M3 d^3 <= 2^-52
|y|``, i.e. within ``3.1e-16 |y|``; for ``during_motion`` only where the removed
acceleration ``|a| / omega^2`` is at most 4 times ``|eps|`` at the iterate, so that
``|y| <= 5 |eps|`` and the error stays within ``1.6e-15`` of ``peak_error`` even where
``during_motion`` is the quasi-static deflection of a slow mode, far above it.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

__all__ = ["exact_path"]

#: ``error_model="numpy"``: a division by zero gives inf or nan, as in numpy, and
#: the kernels are compiled once, cached beside this file (``cache=True``).
_OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy", "nogil": True}
_jit = numba.njit(**_OPTIONS)
#: The helpers allocate nothing, so they are compiled without reference counting
#: (numba's ``_nrt=False``): a call then does not count references to each array it
#: takes, which costs several times their arithmetic (measured with numba 0.68).
_helper = numba.njit(**_OPTIONS, _nrt=False)  # type: ignore[call-overload]
#: ... and those on the hot path are inlined where they are called (a call passes
#: every array as its seven fields, which costs more than their arithmetic too).
_hot = numba.njit(**_OPTIONS, _nrt=False, forceinline=True)  # type: ignore[call-overload]

#: Grid values held at once per member (memory stays bounded on long moves).
_RUN = 4096
#: Grid points between two exponentials (the others are powers of the step).
_BLOCK = 32
_EPS = 2.220446049250313e-16
#: The polish stops with the maximum of Newton's quadratic model once its gain is at
#: most ``_MODEL_GAIN`` of ``|y|`` and ``M3 d^3`` (``d`` the step) at most ``_MODEL_CUBE``
#: of ``|y|`` (module docstring).
_MODEL_GAIN = 2.0**-40
_MODEL_CUBE = 2.0**-52


@_helper
def _taylor_terms(x: float) -> int:
    """Smallest ``M`` with ``x^M / M! < eps / 8`` (as ``vibration._taylor_terms``)."""
    term, m = 1.0, 0
    while term >= _EPS / 8:
        m += 1
        term *= x / m
    return m


@_helper
def _expm1(z: complex) -> complex:
    """Complex ``exp(z) - 1`` as ``numpy.expm1`` computes it."""
    x, y = z.real, z.imag
    s = math.sin(0.5 * y)
    return complex(math.expm1(x) * math.cos(y) - 2.0 * s * s, math.exp(x) * math.sin(y))


@_helper
def _phi_exact(z: complex) -> complex:
    """``expm1(z) / z``, 1 at 0 (``vibration._phi``)."""
    if z == 0:
        return 1.0 + 0.0j
    return _expm1(z) / z


@_hot
def _state(i, u, lam, c, r, kk, special, taylor, tcoef, nterms, starts, has_harm, w, f,
           g1, g2, e):
    """``q`` on segment ``i`` at local time ``u`` (``_Points.state``); ``e`` is
    ``exp(jWu)`` of the segment's harmonic (read only if ``has_harm``)."""
    # the polynomials' Horner steps by a real u, part by part: what the complex
    # steps give, to the sign of a zero, at half the multiplications
    if not special[i]:
        q_re, q_im = r[i, kk - 1].real, r[i, kk - 1].imag
        for j in range(kk - 2, -1, -1):
            q_re = q_re * u + r[i, j].real
            q_im = q_im * u + r[i, j].imag
        q = np.exp(-lam * u) * c[i] + complex(q_re, q_im)
        if has_harm:
            q = q + g1[i] * e + g2[i] * e.conjugate()
        return q
    # _Response._q_careful
    if taylor[i]:
        v_re, v_im = 0.0, 0.0
        for j in range(nterms, -1, -1):
            v_re = v_re * u + tcoef[i, j].real
            v_im = v_im * u + tcoef[i, j].imag
        value = complex(v_re, v_im)
        if not has_harm:
            return value
        decay = np.exp(-lam * u)
    else:
        decay = np.exp(-lam * u)
        p_re, p_im = 0.0, 0.0
        for j in range(kk - 1, -1, -1):
            p_re = p_re * u + r[i, j].real
            p_im = p_im * u + r[i, j].imag
        value = decay * (starts[i] - r[i, 0]) + complex(p_re, p_im)
    if has_harm:
        fi = f[i]
        value = value + decay * u * (
            fi * _phi_exact((lam + 1j * w[i]) * u)
            + fi.conjugate() * _phi_exact((lam - 1j * w[i]) * u)
        )
    return value


@_helper
def _state_call(i, u, lam, c, r, kk, special, taylor, tcoef, nterms, starts, has_harm, w, f,
                g1, g2):
    """:func:`_state` as a call, where it is not on the hot path (one compiled copy)."""
    e = np.exp(1j * (w[i] * u)) if has_harm else 0j
    return _state(i, u, lam, c, r, kk, special, taylor, tcoef, nterms, starts, has_harm, w, f,
                  g1, g2, e)


@_hot
def _modulus(x, y):
    """``sqrt(x^2 + y^2)`` without ``hypot``'s care for overflow (where only a bound or
    a starting point needs it: the moduli here are far from overflow)."""
    return math.sqrt(x * x + y * y)


@_hot
def _divisor(b):
    """The constants of a complex division by ``b`` (CPython's ``_Py_c_quot``, which
    numba runs): whether it divides by the real part, the ratio of the parts and
    the denominator."""
    if abs(b.real) >= abs(b.imag):
        ratio = b.imag / b.real
        return True, ratio, b.real + b.imag * ratio
    ratio = b.real / b.imag
    return False, ratio, b.real * ratio + b.imag


@_hot
def _over_lam(a, by_real, ratio, denom):
    """``a / lambda`` with the constants of :func:`_divisor` of ``lambda``: the same numbers as
    the complex division, without recomputing them for each numerator (a NaN
    divisor, which the division would catch, cannot occur: ``lambda`` is a pole)."""
    if by_real:
        return complex((a.real + a.imag * ratio) / denom, (a.imag - a.real * ratio) / denom)
    return complex((a.real * ratio + a.imag) / denom, (a.imag * ratio - a.real) / denom)


@_hot
def _accel3(poly, i, kk, u, has_harm, w, ac, as_, cw, sw):
    """The acceleration and its first two derivatives (``_acceleration_at``); ``cw``,
    ``sw`` are ``cos(Wu)``, ``sin(Wu)`` (read only if ``has_harm``)."""
    a0, a1, a2 = 0.0, 0.0, 0.0
    for j in range(kk - 1, -1, -1):
        a0 = a0 * u + poly[i, j]
    for j in range(kk - 1, 0, -1):
        a1 = a1 * u + poly[i, j] * j
    for j in range(kk - 1, 1, -1):
        a2 = a2 * u + poly[i, j] * (j * (j - 1))
    if has_harm:
        wi = w[i]
        a0 = a0 + (ac[i] * cw + as_[i] * sw)
        a1 = a1 + wi * (ac[i] * (-sw) + as_[i] * cw)
        a2 = a2 + wi**2 * (ac[i] * (-cw) + as_[i] * (-sw))
    return a0, a1, a2


@_jit
def exact_path(h, coeffs, harmonic, has_harm, distance, breaks, omega, zeta, radii,
               want_peaks, params, residual, during, peak):
    """The exact path of one law for the members ``(omega[c], zeta[c])``.

    ``h`` the exact segment durations, ``coeffs`` the position coefficients
    ``(k, m)`` highest power first, ``harmonic`` ``(3, m)`` per segment
    ``(W, hc, hs)`` (read only if ``has_harm``), ``breaks`` the breakpoints,
    ``radii[d]`` the Taylor radius of a degree-``d`` forcing, ``params`` the
    constants of the maxima search (step and gain tolerances, most Newton steps,
    candidate band, grid points per period, fewest grid intervals). Fills
    ``residual[c]`` (m) and, if ``want_peaks``, ``during[c]`` and ``peak[c]``.
    """
    step_tol, gain_tol, max_steps, band = params[0], params[1], int(params[2]), params[3]
    per_period, min_points, prune = params[4], int(params[5]), params[6]
    m = h.size
    k = coeffs.shape[0]
    kk = max(k - 2, 1)
    # the law's acceleration: ascending coefficients, harmonic (W, ac, as)
    poly = np.zeros((m, kk))
    if k > 2:
        for i in range(m):
            for p in range(k - 2):
                power = p + 2
                poly[i, p] = coeffs[k - 1 - power, i] * float(power * (power - 1))
    w = np.zeros(m)
    ac = np.zeros(m)
    as_ = np.zeros(m)
    f = np.zeros(m, dtype=np.complex128)
    if has_harm:
        for i in range(m):
            wi = harmonic[0, i]
            w[i] = wi
            ac[i] = -wi * wi * harmonic[1, i]
            as_[i] = -wi * wi * harmonic[2, i]
            f[i] = 0.5 * (ac[i] - 1j * as_[i])
    # degree of each segment's forcing (-1: none)
    degree = np.empty(m, dtype=np.int64)
    for i in range(m):
        degree[i] = -1
        for p in range(kk):
            if poly[i, p] != 0:
                degree[i] = p
    # jumps (dx, dv) at the breakpoints, as Law.jumps, and their scale
    jumps = np.zeros((2, m + 1))
    scale = np.zeros(2)
    for order in range(2):
        before = 0.0
        for i in range(m + 1):
            if i < m:
                left = 0.0
                for j in range(k - order):
                    power = k - 1 - j
                    factor = 1.0
                    for t in range(order):
                        factor *= power - t
                    left = left * h[i] + coeffs[j, i] * factor
                right = coeffs[k - 1 - order, i] if k > order else 0.0
                if has_harm:
                    wi, hc, hs = harmonic[0, i], harmonic[1, i], harmonic[2, i]
                    ph = order * math.pi / 2
                    left = left + wi**order * (hc * math.cos(wi * h[i] + ph)
                                               + hs * math.sin(wi * h[i] + ph))
                    right = right + wi**order * (hc * math.cos(ph) + hs * math.sin(ph))
                after = right
            else:
                after = distance if order == 0 else 0.0
                left = 0.0
            jumps[order, i] = after - before
            scale[order] = max(scale[order], abs(after - before))
            before = left
        # the law's values at its breakpoints (the segment starting there)
        for i in range(m + 1):
            j = i  # the last segment starting at breaks[i] (searchsorted, right, - 1)
            while j < m and breaks[j + 1] <= breaks[i]:
                j += 1
            if j >= m:
                value = distance if order == 0 else 0.0
            else:
                value = coeffs[k - 1 - order, j] if k > order else 0.0
                if has_harm:
                    if order == 0:
                        value = value + harmonic[1, j]
                    else:
                        value = value + harmonic[0, j] * harmonic[2, j]
            scale[order] = max(scale[order], abs(value))
    for order in range(2):
        for i in range(m + 1):
            if abs(jumps[order, i]) <= 1e-12 * scale[order]:
                jumps[order, i] = 0.0
    # work arrays, reused member after member
    r = np.zeros((m, kk), dtype=np.complex128)
    g1 = np.zeros(m, dtype=np.complex128)
    g2 = np.zeros(m, dtype=np.complex128)
    c = np.zeros(m, dtype=np.complex128)
    starts = np.zeros(m, dtype=np.complex128)
    taylor = np.zeros(m, dtype=np.bool_)
    special = np.zeros(m, dtype=np.bool_)
    top = 0.0
    for d in range(kk):
        top = max(top, radii[d])
    most = kk + _taylor_terms(top) + 1
    tcoef = np.zeros((m, most + 1), dtype=np.complex128)
    counts = np.zeros(m, dtype=np.int64)
    ay = np.empty((2, _RUN + 2))
    cand = np.empty((2, _RUN + 2))  # grid index and value of each candidate of a run
    peaks = np.empty((2, _RUN + 3), dtype=np.int64)  # the run's local maxima of |y|
    scratch = np.empty(kk)
    smooth = np.empty((m, 2, kk))
    wave_part = np.zeros((m, 2, 5))
    swing = np.empty(m)
    reach = np.empty((2, m))
    third = np.empty((2, m))
    key = np.empty(m)
    order = np.empty(m, dtype=np.int64)
    two_pi = 2 * math.pi
    for col in range(omega.size):
        om, ze = omega[col], zeta[col]
        wd = om * math.sqrt(1.0 - ze * ze)
        lam = complex(ze * om, -wd)
        alam = abs(lam)
        by_real, ratio, denom = _divisor(lam)
        xmax = -1.0
        for i in range(m):
            nxt = 0.0j
            for j in range(kk - 1, -1, -1):
                nxt = _over_lam(poly[i, j] - (j + 1) * nxt, by_real, ratio, denom)
                r[i, j] = nxt
            x = alam * h[i]
            taylor[i] = degree[i] >= 0 and x < radii[max(degree[i], 0)]
            if taylor[i]:
                xmax = max(xmax, x)
            g1[i] = 0.0
            g2[i] = 0.0
            resonant = False
            if has_harm and f[i] != 0:
                z1, z2 = lam + 1j * w[i], lam - 1j * w[i]
                resonant = min(abs(z1), abs(z2)) * h[i] < 1.0
                if not resonant:
                    g1[i] = f[i] / z1
                    g2[i] = f[i].conjugate() / z2
            special[i] = taylor[i] or resonant
        nterms = kk + _taylor_terms(xmax) if xmax >= 0 else 0
        q = 0.0j
        for i in range(m):
            if jumps[0, i] != 0.0 or jumps[1, i] != 0.0:
                q = q + (jumps[1, i] - lam * jumps[0, i])
            starts[i] = q
            c[i] = q - r[i, 0] - g1[i] - g2[i]
            if taylor[i]:
                tcoef[i, 0] = q
                for j in range(nterms):
                    p = poly[i, j] if j < kk else 0.0
                    # a complex over a real divided part by part, as numpy does
                    z = p - lam * tcoef[i, j]
                    tcoef[i, j + 1] = complex(z.real / (j + 1), z.imag / (j + 1))
            q = _state_call(i, h[i], lam, c, r, kk, special, taylor, tcoef, nterms, starts,
                       has_harm, w, f, g1, g2)
        if jumps[0, m] != 0.0 or jumps[1, m] != 0.0:
            q = q + (jumps[1, m] - lam * jumps[0, m])
        residual[col] = abs(q) / wd
        if not want_peaks:
            continue
        # the maxima during the move: grid, candidates, safeguarded Newton polish
        removed = 1.0 / om**2
        inv_wd = 1.0 / wd
        best0, best1 = 0.0, 0.0
        for i in range(m):
            fastest = om if not has_harm else max(om, abs(w[i]))
            counts[i] = max(min_points, math.ceil(h[i] * fastest / two_pi * per_period)) + 1
            # the fast form's smooth part S(u) of each measure, for the bounds
            for j in range(kk):
                smooth[i, 0, j] = r[i, j].imag / wd - removed * poly[i, j]
                smooth[i, 1, j] = r[i, j].imag / wd
            if has_harm:
                for kind in range(2):
                    m_rem = removed if kind == 0 else 0.0
                    wave_part[i, kind, 0] = (g1[i].imag + g2[i].imag) / wd - m_rem * ac[i]
                    wave_part[i, kind, 1] = (g1[i].real - g2[i].real) / wd - m_rem * as_[i]
                    amplitude = _modulus(wave_part[i, kind, 0], wave_part[i, kind, 1])
                    wave_part[i, kind, 2] = abs(w[i]) * amplitude
                    wave_part[i, kind, 3] = amplitude
                    wave_part[i, kind, 4] = math.atan2(wave_part[i, kind, 1],
                                                       wave_part[i, kind, 0])
            swing[i] = _modulus(c[i].real, c[i].imag) / wd
            # a bound of |y'''| on the segment: the oscillation's omega^3 swing, the
            # polynomial's terms at u = h and the harmonic's |W|^3 R
            for kind in range(2):
                bound3 = om**3 * swing[i]
                for j in range(3, kk):
                    bound3 += abs(smooth[i, kind, j]) * (j * (j - 1) * (j - 2)) * h[i] ** (j - 3)
                if has_harm:
                    bound3 += wave_part[i, kind, 3] * abs(w[i]) ** 3
                third[kind, i] = bound3
            for kind in range(2):
                if not special[i]:
                    reach[kind, i] = _bound(0.0, h[i], h[i], lam.real, swing[i],
                                            smooth, wave_part, i, kind, kk, has_harm, w[i],
                                            scratch, -1.0)
                elif taylor[i] and not has_harm:
                    reach[kind, i] = _series_bound(i, h[i], kind, removed, wd, tcoef, nterms,
                                                   poly, kk)
                else:
                    reach[kind, i] = np.inf
            key[i] = -(reach[0, i] + reach[1, i])
        # the segments that may reach highest first (a higher running maximum lets
        # fewer candidates through); a segment whose bound cannot raise either
        # maximum is passed over whole
        if m <= 32:
            for i in range(m):
                order[i] = i
                k2 = i
                while k2 > 0 and key[order[k2 - 1]] > key[order[k2]]:
                    order[k2 - 1], order[k2] = order[k2], order[k2 - 1]
                    k2 -= 1
        else:
            order[:] = np.argsort(key, kind="mergesort")
        for oi in range(m):
            i = order[oi]
            if (reach[0, i] <= best0 * (1.0 + prune)
                    and reach[1, i] <= best1 * (1.0 + prune)):
                continue
            count = counts[i]
            delta = h[i] / (count - 1)
            ci = c[i]
            for a in range(0, count, _RUN):
                b = min(count, a + _RUN)
                lo_j, hi_j = max(a - 1, 0), min(b + 1, count)
                step = 1.0 + 0.0j  # exp(-lambda delta) of the fast form's grid
                # the local maxima of |y| on the run, as the grid goes (a point without
                # a left neighbour is compared with the right one alone)
                n0, n1 = 0, 0
                before0, last0 = -np.inf, -np.inf
                before1, last1 = -np.inf, -np.inf
                if special[i]:
                    series = taylor[i] and not has_harm
                    for jj in range(lo_j, hi_j):
                        u = jj * delta
                        if series:
                            # Im q of the series alone: the imaginary parts of its
                            # complex Horner steps (times a real u) are these, to the
                            # sign of a zero
                            q_im = 0.0
                            for j in range(nterms, -1, -1):
                                q_im = q_im * u + tcoef[i, j].imag
                            eps = q_im * inv_wd
                        else:
                            eps = _state_call(i, u, lam, c, r, kk, special, taylor, tcoef,
                                              nterms, starts, has_harm, w, f, g1, g2
                                              ).imag * inv_wd
                        acc = 0.0
                        for j in range(kk - 1, -1, -1):
                            acc = acc * u + poly[i, j]
                        if has_harm:
                            acc = acc + (ac[i] * math.cos(w[i] * u) + as_[i] * math.sin(w[i] * u))
                        (n0, n1, before0, last0, before1, last1, best0, best1) = _grid_point(
                            ay, peaks, jj - lo_j, jj, eps - acc * removed, eps, n0, n1,
                            before0, last0, before1, last1, best0, best1)
                else:
                    # y = Im(C exp(-lambda u)) / omega_d + S(u), S the smooth part of each
                    # measure; exp(-lambda u_j) and exp(jW u_j): one exponential every
                    # _BLOCK points, powers of the step between (at most _BLOCK roundings)
                    step = np.exp(-lam * delta)
                    wstep = np.exp(1j * (w[i] * delta)) if has_harm else 0j
                    decay, wave = 0j, 0j
                    c_re, c_im = ci.real * inv_wd, ci.imag * inv_wd
                    s0, s1 = smooth[i, 0], smooth[i, 1]
                    cos0, sin0 = wave_part[i, 0, 0], wave_part[i, 0, 1]
                    cos1, sin1 = wave_part[i, 1, 0], wave_part[i, 1, 1]
                    phase_count = 0
                    for jj in range(lo_j, hi_j):
                        u = jj * delta
                        if phase_count == 0:
                            if jj == 0:  # exp(0), exactly
                                decay, wave = 1.0 + 0.0j, 1.0 + 0.0j
                            else:
                                decay = np.exp(-lam * u)
                                if has_harm:
                                    wave = np.exp(1j * (w[i] * u))
                        else:
                            decay = decay * step
                            wave = wave * wstep
                        phase_count += 1
                        if phase_count == _BLOCK:
                            phase_count = 0
                        osc = c_re * decay.imag + c_im * decay.real
                        p0, p1 = s0[kk - 1], s1[kk - 1]
                        for j in range(kk - 2, -1, -1):
                            p0 = p0 * u + s0[j]
                            p1 = p1 * u + s1[j]
                        if has_harm:
                            p0 = p0 + (cos0 * wave.real + sin0 * wave.imag)
                            p1 = p1 + (cos1 * wave.real + sin1 * wave.imag)
                        (n0, n1, before0, last0, before1, last1, best0, best1) = _grid_point(
                            ay, peaks, jj - lo_j, jj, osc + p0, osc + p1, n0, n1,
                            before0, last0, before1, last1, best0, best1)
                if hi_j == count:  # the last point, without a right neighbour
                    peaks[0, n0] = count - 1
                    n0 += last0 >= before0
                    peaks[1, n1] = count - 1
                    n1 += last1 >= before1
                # candidates: local maxima within the segment, in the band of the best;
                # the interpolation's sin and cos of the grid step's phase once a
                # candidate needs them
                phase = wd * delta
                sin_phase, cos_phase, have_phase = 0.0, 0.0, False
                for kind in range(2):
                    bound = band * (best0 if kind == 0 else best1)
                    n_cand, top = 0, -1
                    for e in range(n0 if kind == 0 else n1):
                        jj = peaks[kind, e]
                        if jj < a or jj >= b:  # a neighbour run's point
                            continue
                        mid = abs(ay[kind, jj - lo_j])
                        if mid < bound:
                            continue
                        cand[0, n_cand] = jj
                        if top < 0 or mid > cand[1, top]:
                            top = n_cand
                        cand[1, n_cand] = mid
                        n_cand += 1
                    # the highest grid maximum first, then the others in order; each
                    # is polished unless its bound says it cannot raise the maximum
                    for e in range(-1, n_cand):
                        if e == top or (e < 0 and top < 0):
                            continue
                        best = best0 if kind == 0 else best1
                        if e >= 0 and reach[kind, i] <= best * (1.0 + prune):
                            break  # the segment's bound: none of the rest can raise it
                        ce = top if e < 0 else e
                        jj = int(cand[0, ce])
                        t = jj - lo_j
                        left, right = jj > 0, jj < count - 1
                        uj = jj * delta
                        blo = uj - delta if left else uj
                        bhi = uj + delta if right else uj
                        # three signed grid values about the candidate (held in this run)
                        first = t - 1 if left and right else (t if right else t - 2)
                        limit = np.inf
                        if not special[i] and first >= 0 and first + 2 < hi_j - lo_j:
                            limit = _interpolation_bound(
                                ay[kind, first], ay[kind, first + 1], ay[kind, first + 2],
                                -1.0 if left else 0.0, 1.0 if right else 0.0,
                                first - (t - 1), third[kind, i] * delta**3,
                                1e-13 * reach[kind, i])
                        if limit <= best * (1.0 + prune):
                            continue
                        if not special[i]:
                            limit = _bound(blo, bhi, h[i], lam.real, swing[i],
                                           smooth, wave_part, i, kind, kk, has_harm, w[i],
                                           scratch, best * (1.0 + prune))
                        elif taylor[i] and not has_harm:
                            limit = _series_bound(i, min(max(bhi, 0.0), h[i]), kind, removed,
                                                  wd, tcoef, nterms, poly, kk)
                        else:
                            limit = np.inf
                        if limit <= best * (1.0 + prune):
                            continue
                        mid = abs(ay[kind, t])
                        lo_v = abs(ay[kind, t - 1]) if left else mid
                        hi_v = abs(ay[kind, t + 1]) if right else mid
                        shift = 0.0
                        if left and right and hi_v + lo_v - 2 * mid < 0:
                            if not have_phase:
                                if special[i]:
                                    sin_phase = math.sin(phase)
                                    cos_phase = math.cos(phase) - 1.0
                                else:  # the grid's step exp(-lambda delta) has that phase
                                    size = _modulus(step.real, step.imag)
                                    sin_phase = step.imag / size
                                    cos_phase = step.real / size - 1.0
                                have_phase = True
                            shift = _start_angle(0.5 * (hi_v - lo_v) / sin_phase,
                                                 0.5 * (hi_v + lo_v - 2 * mid) / cos_phase) / phase
                        start = uj + min(max(shift, -1.0), 1.0) * delta
                        value = _polish(i, start, blo, bhi, kind, lam, wd, removed, c, r, kk,
                                        special, taylor, tcoef, nterms, starts, has_harm, w,
                                        f, g1, g2, poly, ac, as_, h[i], step_tol, gain_tol,
                                        max_steps, third[kind, i])
                        if kind == 0:
                            best0 = max(best0, value)
                        else:
                            best1 = max(best1, value)
        during[col] = best0
        peak[col] = best1


@_hot
def _bound(lo, hi, hi_end, decay_rate, swing, smooth, wave, i, kind, kk, has_harm, w,
           scratch, enough):
    """An upper bound of ``|y|`` on ``[lo, hi]`` of a (non-special) segment.

    In the fast form ``y = Im(C exp(-lambda u)) / omega_d + S(u)``: the oscillation is
    at most ``swing exp(-zeta omega lo)`` (``swing = |C| / omega_d``); ``S``, the
    polynomial ``sum_j smooth_j u^j`` (``smooth_j = Im r_j / omega_d - removed p_j``)
    and the harmonic ``alpha cos(W u) + beta sin(W u) = R cos(W u - phi)`` (``wave =
    (alpha, beta, |W| R, R, phi)``), is bounded through the polynomial's Taylor
    coefficients ``b_n`` at the centre ``u_c`` of the bracket (half-width ``d``):
    ``|S(u_c)| + sum_n |b_n| d^n + d |W| R``, or ``|b_0| + sum_n |b_n| d^n`` plus the
    harmonic's largest value on the bracket, whichever is smaller. ``smooth[i, kind]``
    and ``wave[i, kind]`` are read in place (a slice passed in would count references).
    With a harmonic, the first form alone is returned when it is at most ``enough``
    (a caller that only compares the bound with ``enough`` decides the same).
    """
    lo = min(max(lo, 0.0), hi_end)
    hi = min(max(hi, 0.0), hi_end)
    uc, d = 0.5 * (lo + hi), 0.5 * (hi - lo)
    for j in range(kk):
        scratch[j] = smooth[i, kind, j]
    # Taylor shift to u_c: after pass n, scratch[n] is the n-th coefficient at u_c
    for n in range(kk):
        for j in range(kk - 2, n - 1, -1):
            scratch[j] += scratch[j + 1] * uc
    base = scratch[0]
    total = 0.0
    dpow = 1.0
    for n in range(1, kk):
        dpow *= d
        total += abs(scratch[n]) * dpow
    smooth_max = abs(base) + total
    envelope = swing if decay_rate == 0.0 else swing * math.exp(-decay_rate * lo)
    if not has_harm:
        return envelope + smooth_max
    # |S| <= the polynomial's bound plus the harmonic's largest value on the bracket,
    # R cos(W u - phi): R if a crest W u - phi = k pi lies inside, else the larger
    # end; or |S(u_c)| + remainder + d |W| R, whichever is smaller. The first is
    # returned alone when it is already at most ``enough`` (a caller's threshold:
    # rounding is monotone, so it is at most ``enough`` exactly when the smaller
    # of the two would be)
    theta_lo, theta_hi = w * lo - wave[i, kind, 4], w * hi - wave[i, kind, 4]
    if theta_lo > theta_hi:
        theta_lo, theta_hi = theta_hi, theta_lo
    if math.floor(theta_hi / math.pi) > math.floor(theta_lo / math.pi):
        wave_max = wave[i, kind, 3]
    else:
        wave_max = wave[i, kind, 3] * max(abs(math.cos(theta_lo)), abs(math.cos(theta_hi)))
    first = envelope + (smooth_max + wave_max)
    if first <= enough:
        return first
    at_centre = abs(base + wave[i, kind, 0] * math.cos(w * uc)
                    + wave[i, kind, 1] * math.sin(w * uc))
    return envelope + min(at_centre + total + d * wave[i, kind, 2], smooth_max + wave_max)


@_hot
def _start_angle(y, x):
    """``atan2(y, x)`` to about 2.4e-4 of it (Pade's [5/4] of ``atan(t)``, ``t = y / x``)
    where ``|y| <= x < inf``, exactly elsewhere: the angle only starts the polish, whose
    Newton steps then converge to the same maximum."""
    if abs(y) <= x < np.inf:  # x > 0, finite (and neither is NaN)
        t = y / x
        t2 = t * t
        return t * (945.0 + t2 * (735.0 + 64.0 * t2)) / (945.0 + t2 * (1050.0 + 225.0 * t2))
    return math.atan2(y, x)


@_hot
def _grid_point(ay, peaks, t, jj, y0, y1, n0, n1, before0, last0, before1, last1, best0,
                best1):
    """Store the signed values ``y0, y1`` of grid point ``jj`` (slot ``t`` of the run),
    raise the running maxima, and record the point before as a local maximum of a
    measure's ``|y|`` if it is at least both its neighbours (without a branch).

    Returns the counts of recorded maxima, the two last ``|y|`` of each measure and the
    running maxima, in the order of the arguments.
    """
    ay[0, t] = y0
    ay[1, t] = y1
    v0, v1 = abs(y0), abs(y1)
    peaks[0, n0] = jj - 1
    n0 += (last0 >= before0) & (last0 >= v0)
    peaks[1, n1] = jj - 1
    n1 += (last1 >= before1) & (last1 >= v1)
    return n0, n1, last0, v0, last1, v1, max(best0, v0), max(best1, v1)


@_hot
def _interpolation_bound(y_a, y_b, y_c, s_lo, s_hi, offset, third_delta3, slack):
    """An upper bound of ``|y|`` on a bracket from three signed grid values.

    ``y_a, y_b, y_c`` are ``y`` at the grid points ``s = -1, 0, 1`` (in steps ``delta``
    from the middle one); the bracket is ``[s_lo, s_hi]`` in steps from the candidate,
    which sits at ``s = -offset`` of that frame (``offset`` is -1, 0 or 1: the three
    points are centred on the candidate, or start or end there). The quadratic ``p``
    through the three points misses ``y`` by at most ``M3 delta^3 / (9 sqrt 3)``
    anywhere between them (``|(s + 1) s (s - 1)| / 6 <= 1 / (9 sqrt 3)``), ``M3`` a
    bound of ``|y'''|`` (``third_delta3 = M3 delta^3``); ``slack`` covers the
    rounding of the grid values.
    """
    lo, hi = s_lo - offset, s_hi - offset
    g = 0.5 * (y_c - y_a)
    curv = 0.5 * (y_c + y_a) - y_b
    top = max(abs(y_b + lo * (g + curv * lo)), abs(y_b + hi * (g + curv * hi)))
    if curv != 0.0:
        vertex = -g / (2.0 * curv)
        if lo < vertex < hi:
            top = max(top, abs(y_b + vertex * (g + curv * vertex)))
    return top + third_delta3 * 0.0641500299099584 + slack


@_helper
def _series_bound(i, hi, kind, removed, wd, tcoef, nterms, poly, kk):
    """An upper bound of ``|y|`` on ``[0, hi]`` of a segment whose state is its Taylor
    series ``q = sum_j c_j u^j`` (no harmonic): ``sum_j |c_j| hi^j / omega_d`` plus,
    for ``during_motion``, ``removed sum_j |p_j| hi^j``."""
    q_max = 0.0
    for j in range(nterms, -1, -1):
        q_max = q_max * hi + abs(tcoef[i, j])
    a_max = 0.0
    if kind == 0:
        for j in range(kk - 1, -1, -1):
            a_max = a_max * hi + abs(poly[i, j])
    return q_max / wd + removed * a_max


@_hot
def _polish(i, u, lo, hi, kind, lam, wd, removed, c, r, kk, special, taylor, tcoef, nterms,
            starts, has_harm, w, f, g1, g2, poly, ac, as_, hi_end, step_tol, gain_tol,
            max_steps, third):
    """Largest ``|y|`` along safeguarded Newton iterates in ``[lo, hi]`` (``_polish``), or
    the maximum of the last step's quadratic model where it is as exact (``third``: a
    bound of ``|y'''|`` on the segment, read unless the segment is special)."""
    lo = min(max(lo, 0.0), hi_end)
    hi = min(max(hi, 0.0), hi_end)
    u = min(max(u, lo), hi)
    tol = step_tol * (hi - lo)
    m_rem = removed if kind == 0 else 0.0
    # the quadratic model's stop needs the fast form's bound of |y'''| (not special)
    m3 = np.inf if special[i] else third
    value = 0.0
    for _ in range(max_steps):
        # exp(jWu) once for the state and the acceleration (its real part is cos(Wu))
        e = np.exp(1j * (w[i] * u)) if has_harm else 0j
        q = _state(i, u, lam, c, r, kk, special, taylor, tcoef, nterms, starts, has_harm, w,
                   f, g1, g2, e)
        a0, a1, a2 = _accel3(poly, i, kk, u, has_harm, w, ac, as_, e.real, e.imag)
        lq = lam * q
        y = q.imag / wd - m_rem * a0
        dy = -lq.imag / wd - m_rem * a1
        d2y = (lam * lq).imag / wd + a0 - m_rem * a2
        value = max(value, abs(y))
        sy = np.sign(y)
        up = sy * dy
        if up > 0:
            lo = u
        elif up < 0:
            hi = u
        newton = u - dy / d2y
        good = (sy * d2y < 0) and (newton >= lo) and (newton <= hi)
        if good:
            nxt = newton
        elif up > 0:
            nxt = 0.5 * (u + hi)
        else:
            nxt = 0.5 * (lo + u)
        gain = 0.5 * abs(dy * (nxt - u))
        if good and gain <= _MODEL_GAIN * abs(y) and m_rem * abs(a0) <= 4.0 * abs(q.imag) / wd:
            step = abs(nxt - u)
            if m3 * (step * step * step) <= _MODEL_CUBE * abs(y):
                # the maximum of Newton's quadratic model, |y| + gain, is the local
                # maximum to M3 d^3 / 6 (module docstring)
                value = max(value, abs(y) + gain)
                break
        moving = (up != 0) and (abs(nxt - u) > tol) and not (good and gain <= gain_tol * abs(y))
        if not moving:
            break
        u = nxt
    return value
