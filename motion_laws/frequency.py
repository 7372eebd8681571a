"""The frequency domain: exact Laplace and Fourier transforms of the motion laws.

A law's derivative of order ``n`` (0 position ... 4 snap) is piecewise a
polynomial plus at most one harmonic term, at rest before ``0`` and holding its
final state (position ``D``, derivatives zero) from ``T_f`` on. Its one-sided
Laplace transform ``F_n(s) = int_0^inf x^(n)(t) e^{-st} dt`` has a closed form
segment by segment; this module sums it without cancellation, from ``s = 0`` to
many thousands of move-frequencies.

Conventions
-----------
*Distributions.* Where a derivative jumps, the next one holds a Dirac impulse
(and the one after it the impulse's derivative, and so on): they are part of the
derivative and of its transform. Every order therefore obeys
``F_n(s) = s F_{n-1}(s)`` exactly, since the law starts at rest.

*Rest state.* The position holds ``D`` after the move, so ``F_0`` is the
transform of a function that does not vanish: ``F_0(s) = int_0^{T_f} x e^{-st} dt
+ D e^{-s T_f} / s``, the analytic continuation of the Laplace transform, with a
simple pole of residue ``D`` at ``s = 0`` (``F_0(0)`` is infinite). The
derivatives of a rest-to-rest law vanish outside ``[0, T_f]``: ``F_n`` is entire
for ``n >= 1`` and ``F_1(0) = D``, ``F_n(0) = 0`` for ``n >= 2``.

*Fourier.* :func:`spectrum` is ``F_n(j 2 pi f)`` with ``f`` in Hz.

Contents
--------
* :func:`laplace_transform`, :func:`spectrum` -- the transforms;
* :func:`pole_transform` -- the transform of the acceleration at a mode's pole,
  referred to the end of the move: the residual vibration is
  ``|pole_transform(law, mode)| / omega_d`` (eqs. 4-5 and 19-21);
* :func:`asymptotic_decay` (:class:`Decay`), :func:`spectrum_envelope`,
  :func:`spectrum_table` -- decay rates, bounds and tables.

See ``docs/frequency.md`` for the derivations.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
import pandas as pd

from ._validation import ParameterError, check_complex, check_nonnegative
from .axis import FlexibleMode, TwoMassAxis, mode_of
from .law import DERIVATIVE_NAMES, MAX_ORDER, Law, check_law, check_order

__all__ = [
    "Decay",
    "asymptotic_decay",
    "laplace_transform",
    "pole_transform",
    "spectrum",
    "spectrum_envelope",
    "spectrum_table",
]

#: A jump of a derivative smaller than this fraction of the derivative's size
#: (the largest ``sum_p |c_p| h^p`` of its segments' polynomials, plus the
#: harmonic's amplitude) is rounding residue, not a jump (the same rule as the
#: Dirac impulses of :attr:`motion_laws.Law.peaks`).
JUMP_TOLERANCE = 1e-9
#: Frequencies transformed per pass (keeps the work arrays in the cache).
_CHUNK = 2048
#: Extra harmonic-only derivative orders kept as jumps beyond the polynomial ones.
_EXTRA_ORDERS = 2


def _box(x: np.ndarray) -> np.ndarray:
    """``B(x) = (1 - e^{-x}) / x = int_0^1 e^{-x v} dv``, 1 at 0, without cancellation."""
    small = np.abs(x) < 1e-4
    safe = np.where(small, 1.0, x)
    series = 1.0 - x * (1.0 / 2.0 - x * (1.0 / 6.0 - x * (1.0 / 24.0 - x / 120.0)))
    return np.where(small, series, -np.expm1(-safe) / safe)


def _moments(x: np.ndarray, degree: int) -> list[np.ndarray]:
    """``E_p(x) = int_0^1 v^p e^{-x v} dv`` for ``p = 0 .. degree``.

    ``E_0`` is :func:`_box`; then the upward recurrence ``E_p = (p E_{p-1} -
    e^{-x}) / x`` (integration by parts), which multiplies an error by ``p/|x|``
    and so is stable for ``|x| >= p``; below that, the series
    ``E_p = sum_k (-x)^k / (k! (p + k + 1))``, whose terms stay below
    ``e^{|x|} <= e^p``.
    """
    out = [_box(x)]
    if degree == 0:
        return out
    ax = np.abs(x)
    safe = np.where(ax == 0, 1.0, x)
    decay = np.exp(-x)
    terms = 0
    term = 1.0
    bound = float(ax.max(initial=0.0))
    limit = min(bound, float(degree))
    # terms until limit^k / k! is below the rounding of the sum
    while term > 1e-18 or terms <= limit:
        terms += 1
        term *= limit / terms
        if terms > 400:  # pragma: no cover - limit <= degree keeps this short
            break
    for p in range(1, degree + 1):
        rec = (p * out[-1] - decay) / safe
        low = ax < p
        if low.any():
            xl = x[low]
            series = np.zeros(xl.shape, dtype=complex)
            power = np.ones(xl.shape, dtype=complex)
            for k in range(terms + 1):
                series += power / (p + k + 1)
                power = power * (-xl) / (k + 1)
            rec = rec.copy()
            rec[low] = series
        out.append(rec)
    return out


@dataclass(frozen=True)
class _Nodes:
    """The law's breakpoints seen by the transform of derivative ``order``.

    Node ``j`` (``0 .. m``) is ``breaks[j]``; its left side is segment ``j - 1``
    (the rest before 0 for ``j = 0``), its right side segment ``j`` (the final
    state for ``j = m``). ``left[q, j]`` and ``right[q, j]`` are the one-sided
    values of the derivative ``q`` (polynomial and harmonic parts),
    ``jumps[q, j]`` their difference with rounding residue set to zero.
    ``cl``, ``cr`` (``(2, m + 1)``) are the harmonic components ``c+, c-`` of
    ``Re(Z e^{jWu}) = c+ e^{jWu} + c- e^{-jWu}`` at the node, ``wl``, ``wr`` their
    ``W``.
    """

    order: int
    top: int
    times: np.ndarray
    left: np.ndarray
    right: np.ndarray
    jumps: np.ndarray
    cl: np.ndarray
    cr: np.ndarray
    wl: np.ndarray
    wr: np.ndarray


def _durations(law: Law) -> np.ndarray:
    """The exact segment durations (a built law always has them)."""
    return cast(np.ndarray, law.durations)


def _harmonic_rows(law: Law) -> tuple[np.ndarray, np.ndarray]:
    """Per segment ``W`` and the complex amplitude ``Z = hc - j hs`` of the position term."""
    m = law.n_segments
    if law.harmonic is None:
        return np.zeros(m), np.zeros(m, dtype=complex)
    w, hc, hs = law.harmonic
    z = hc - 1j * hs
    z = np.where(w != 0.0, z, 0.0)
    return np.array(w, dtype=float), z


def _derivative_rows(law: Law, order: int) -> np.ndarray:
    """Descending coefficients of the derivative ``order`` (any order) on every segment."""
    k = law.coeffs.shape[0]
    if order >= k:
        return np.zeros((0, law.n_segments))
    factors = np.array([math.perm(k - 1 - j, order) for j in range(k - order)], dtype=float)
    return law.coeffs[: k - order] * factors[:, None]


def _nodes(law: Law, order: int) -> _Nodes:
    m = law.n_segments
    k = law.coeffs.shape[0]
    w, z = _harmonic_rows(law)
    harmonic = bool(np.any(z != 0))
    top = max(k, order) - 1 + (_EXTRA_ORDERS if harmonic else 0)
    h = _durations(law)
    left = np.zeros((top + 1, m + 1))
    right = np.zeros((top + 1, m + 1))
    # bound of |x^(q)| on each segment: sum_p |c_p| h^p + |Z| W^q, the scale of its rounding
    size = np.zeros((top + 1, m))
    rot = np.exp(1j * w * h)
    for q in range(top + 1):
        if q < k:
            rows = _derivative_rows(law, q)
            end = np.zeros(m)
            bound = np.zeros(m)
            for row in rows:
                end = end * h + row
                bound = bound * h + np.abs(row)
            left[q, 1:] = end
            right[q, :m] = rows[-1]
            size[q] = bound
        if harmonic:
            iw = (1j * w) ** q
            left[q, 1:] += (z * iw * rot).real
            right[q, :m] += (z * iw).real
            size[q] += np.abs(z) * np.abs(w) ** q
    right[0, m] = law.distance
    raw = right - left
    scale = np.maximum(size.max(axis=1), np.abs(raw).max(axis=1))[:, None]
    jumps = np.where(np.abs(raw) <= JUMP_TOLERANCE * scale, 0.0, raw)
    cl = np.zeros((2, m + 1), dtype=complex)
    cr = np.zeros((2, m + 1), dtype=complex)
    cl[0, 1:] = 0.5 * z * rot
    cl[1, 1:] = np.conj(cl[0, 1:])
    cr[0, :m] = 0.5 * z
    cr[1, :m] = np.conj(cr[0, :m])
    wl = np.concatenate([[0.0], w])
    wr = np.concatenate([w, [0.0]])
    return _Nodes(order, top, law.breaks, left, right, jumps, cl, cr, wl, wr)


def _jump_order(nodes: _Nodes) -> int | None:
    """The lowest derivative order with a (non-residual) jump, or None."""
    for q in range(nodes.top + 1):
        if np.any(nodes.jumps[q] != 0.0):
            return q
    return None


def _transform(law: Law, s: np.ndarray, order: int, reference: float = 0.0) -> np.ndarray:
    """``e^{s reference} F_order(s)`` for a flat complex array ``s`` (no validation).

    Every order is ``F_n = s^(n-1) F_1`` (the law starts at rest), and the
    velocity is summed: its transform has no cancellation at low frequency
    (``F_1(0) = D``), where the acceleration's would lose ``1/|s T_f|`` to
    ``int a = 0`` and a Dirac series ``sum_j J_j e^{-s b_j}`` much more. The
    Dirac impulses of the higher derivatives are thereby exact. A law whose
    position jumps (none of the generators' does) is summed from the position.
    """
    out = np.zeros(s.shape, dtype=complex)
    if law.n_segments == 0:
        return out
    nodes = _nodes(law, max(order, 1))
    jump = _jump_order(nodes)
    base = 0 if jump == 0 else 1
    if base != max(order, 1):
        nodes = _nodes(law, base)
    with np.errstate(over="ignore", invalid="ignore"):
        for begin in range(0, s.size, _CHUNK):
            _transform_into(law, nodes, s, begin, out, order, base, reference, jump)
    return out


def _transform_into(
    law: Law, nodes: _Nodes, s: np.ndarray, begin: int, out: np.ndarray, order: int,
    base: int, reference: float, jump: int | None,
) -> None:
    """One chunk of :func:`_transform`, written into ``out``."""
    chunk = s[begin : begin + _CHUNK]
    if order == 0 and base == 1:
        zero = chunk == 0
        safe = np.where(zero, 1.0, chunk)
        value = _transform_chunk(law, nodes, chunk, 1, reference, jump) / safe
        if zero.any():
            value[zero] = _transform_chunk(law, _nodes(law, 0), chunk[zero], 0, reference,
                                           jump)
    else:
        value = _transform_chunk(law, nodes, chunk, base, reference, jump)
        if order != base:
            value = value * chunk ** (order - base)
    out[begin : begin + _CHUNK] = value


def _transform_chunk(
    law: Law, nodes: _Nodes, s: np.ndarray, n: int, reference: float, jump: int | None
) -> np.ndarray:
    """The transform of the derivative ``n`` (no Dirac impulse in it) at a chunk of ``s``.

    A segment is *local* where ``|s| h`` is below the degree of its expansion
    (or ``|s|`` below twice its harmonic's frequency), and every segment is
    local where ``|s| T_f`` is: its integral is summed from the moments
    :func:`_moments`. Elsewhere it is written as boundary terms at its two ends
    (integration by parts, exact for a polynomial); where both sides of a node
    are boundary terms they are combined into the jumps, so that continuous
    derivatives cancel exactly and nothing cancels between segments. A
    segment whose polynomial stops at the lowest jumping order ``jump`` (a
    bang-bang law's) has boundary terms of one order only, which lose nothing
    however short it is.
    """
    m = law.n_segments
    h = _durations(law)
    w, z = _harmonic_rows(law)
    rows = law.derivative_coeffs(n)  # descending powers of the derivative n
    degree = rows.shape[0] - 1
    top = nodes.top
    radius = max(2.0, float(top - n + 1))
    # segments with no power above ``jump - n`` and no harmonic need no radius
    extra = degree - (jump - n) if jump is not None else degree
    higher = (z != 0) | (np.any(rows[: max(extra, 0)] != 0, axis=0) if extra > 0 else
                         np.zeros(m, bool))
    x = s[:, None] * h[None, :]
    need = np.where(higher, radius, 0.0)
    boundary = (
        (np.abs(x) >= need[None, :])
        & (np.abs(s)[:, None] * law.duration >= radius)
        & ((z == 0) | (np.abs(s)[:, None] >= 2.0 * np.abs(w)))
    )
    # phase of every node, referred to ``reference``
    phase = np.exp(-s[:, None] * (nodes.times[None, :] - reference))
    total = np.zeros(s.shape, dtype=complex)
    # local segments
    local = ~boundary
    if local.any():
        seg = np.zeros(x.shape, dtype=complex)
        if degree >= 0:
            moments = _moments(np.where(local, x, 0.0), degree)
            hp = h.copy()
            for p in range(degree + 1):
                seg += rows[degree - p][None, :] * hp[None, :] * moments[p]
                hp = hp * h
        if np.any(z != 0):
            zn = z * (1j * w) ** n
            znc = np.conj(z) * (-1j * w) ** n
            xm = (s[:, None] - 1j * w[None, :]) * h[None, :]
            xp = (s[:, None] + 1j * w[None, :]) * h[None, :]
            seg += 0.5 * h[None, :] * (
                zn[None, :] * _box(np.where(local, xm, 0.0))
                + znc[None, :] * _box(np.where(local, xp, 0.0))
            )
        total += np.sum(np.where(local, phase[:, :m] * seg, 0.0), axis=1)
    # node terms: one-sided values where one side is local, jumps where neither is
    on_left = np.concatenate([np.ones((s.size, 1), bool), boundary], axis=1)
    on_right = np.concatenate([boundary, np.ones((s.size, 1), bool)], axis=1)
    both = on_left & on_right
    nonzero = s != 0
    inv = np.where(nonzero, 1.0 / np.where(nonzero, s, 1.0), 0.0)[:, None]
    regular = np.zeros(phase.shape, dtype=complex)
    for q in range(top, n - 1, -1):
        value = np.where(
            both,
            nodes.jumps[q][None, :],
            on_right * nodes.right[q][None, :] - on_left * nodes.left[q][None, :],
        )
        regular = (regular + value) * inv
    # harmonic tails: sum over q > top of s^(n-1-q) c (jW)^q = c (jW)^M s^(n-M) / (s - jW)
    if np.any(z != 0):
        big = top + 1
        tail = np.zeros(phase.shape, dtype=complex)
        sc = s[:, None]
        sides = ((1, nodes.cr[0], nodes.cl[0]), (-1, nodes.cr[1], nodes.cl[1]))
        for sign, c_right, c_left in sides:
            pairs = ((c_right, nodes.wr, on_right), (c_left, nodes.wl, -1.0 * on_left))
            for c, wv, weight in pairs:
                iw = sign * 1j * wv
                with np.errstate(divide="ignore", invalid="ignore"):
                    term = weight * (c * iw**big / (sc - iw))
                tail += np.where((c != 0) & (weight != 0), term, 0.0)
        regular += tail * inv ** (big - n)
    total += np.sum(phase * regular, axis=1)
    if n == 0 and law.distance != 0.0:
        # the pole D/s of the held final position
        total = np.where(nonzero, total, complex(math.copysign(math.inf, law.distance), 0.0))
    return total


def _result(values: np.ndarray, shape: tuple[int, ...]) -> np.ndarray | complex:
    values = values.reshape(shape)
    return complex(values) if values.ndim == 0 else values


def laplace_transform(law: Law, s: object, *, order: int = 2) -> np.ndarray | complex:
    """Exact one-sided Laplace transform of a law's derivative at complex ``s``.

    Parameters
    ----------
    law : Law
        The move.
    s : array_like of complex
        Laplace variable (rad/s), any shape, finite.
    order : int
        Derivative: 0 position, 1 velocity, 2 acceleration (default), 3 jerk,
        4 snap.

    Returns
    -------
    ndarray of complex or complex
        ``F_order(s)`` in SI units times seconds (m s for the position), the
        shape of ``s``; a Python complex for a scalar ``s``.

    Notes
    -----
    With the jumps ``J_{q,j}`` of the derivative ``q`` at the breakpoints
    ``b_j`` (the start from rest and the end at the final state included),
    integration by parts gives, for a piecewise-polynomial law,

    .. math:: F_n(s) = \\sum_j e^{-s b_j} \\sum_q J_{q,j}\\, s^{n-1-q},

    where the terms ``q < n`` are the Dirac impulses (and their derivatives)
    of the derivative ``n``. A harmonic term ``c e^{jWu}`` adds the tail
    ``c (jW)^M s^{n-M} / (s - jW)`` of that series in closed form. Segments
    where ``|s| h`` is small (or ``s`` near ``jW``) are integrated locally from
    the moments ``int_0^1 v^p e^{-x v} dv`` instead, so the transform is exact
    at ``s = 0`` too. ``F_0`` has the pole ``D/s`` of the held position:
    ``F_0(0)`` is ``inf`` (signed as ``D``). In the left half-plane the
    transform grows like ``e^{|Re s| T_f}``; for a mode's pole use
    :func:`pole_transform`, which is referred to the end of the move.
    """
    law = check_law(law)
    order = check_order(order)
    arr = check_complex("s", s)
    return _result(_transform(law, arr.reshape(-1), order), arr.shape)


def spectrum(law: Law, frequency: object, *, order: int = 2) -> np.ndarray | complex:
    """Fourier transform of a law's derivative at frequencies in Hz.

    Parameters
    ----------
    law : Law
        The move.
    frequency : array_like
        Frequencies ``f`` (Hz), finite and >= 0, any shape.
    order : int
        Derivative order 0..4 (default 2, the acceleration).

    Returns
    -------
    ndarray of complex or complex
        ``F_order(j 2 pi f)`` (SI units times seconds), the shape of
        ``frequency``.

    Notes
    -----
    :func:`laplace_transform` at ``s = j 2 pi f``. The Dirac impulses of a
    derivative are included (a bang-bang acceleration's jerk spectrum does not
    decay). For the position, ``f = 0`` gives ``inf`` (the held distance).
    For an undamped mode of frequency ``f``, ``|spectrum(law, f)| / (2 pi f)``
    is the residual vibration (eq. 8 is this identity for bang-bang
    acceleration).
    """
    law = check_law(law)
    order = check_order(order)
    f = np.asarray(check_nonnegative("frequency", frequency), dtype=float)
    s = 2j * math.pi * f.reshape(-1)
    return _result(_transform(law, s, order), f.shape)


def _pole_transform(law: Law, poles: np.ndarray) -> np.ndarray:
    """``e^{p T_f} A(p)`` at every pole ``p`` of a flat array (no validation)."""
    return _transform(law, poles, 2, reference=law.duration)


def pole_transform(law: Law, mode: FlexibleMode | TwoMassAxis) -> complex:
    """The acceleration's transform at the mode's pole, referred to the end of the move.

    Parameters
    ----------
    law : Law
        The move.
    mode : FlexibleMode or TwoMassAxis
        The mode (a two-mass axis stands for its mode).

    Returns
    -------
    complex
        ``e^{p T_f} A(p)`` with ``p = -zeta omega_n + j omega_d`` and ``A`` the
        Laplace transform of the acceleration (m/s): the complex amplitude
        ``q(T_f) = int_0^{T_f} a(t) e^{p (T_f - t)} dt`` of the free vibration.

    Notes
    -----
    The error ``eps'' + 2 zeta omega eps' + omega^2 eps = a`` leaves the move
    with the free vibration ``Im(q(T_f) e^{p (t - T_f)}) / omega_d``, so the
    residual vibration is ``|pole_transform| / omega_d`` (eqs. 4-5; for
    ``zeta = 0`` it is ``|A(j omega)| / omega``). It vanishes exactly where the
    law's transform has a zero on the pole: eqs. 19-21 for the bang-bang laws,
    ``A(p) = F(p) / p^{n-1}``. Every exponential is referred to ``T_f``, so
    nothing overflows however strong the damping or long the move.
    """
    law = check_law(law)
    mode = mode_of(mode)
    return complex(_pole_transform(law, np.array([mode.poles[0]]))[0])


# --------------------------------------------------------------------------- decay and bounds


@dataclass(frozen=True)
class Decay:
    """How a law's spectrum of one derivative decays at high frequency.

    Attributes
    ----------
    order : int
        The derivative (0..4).
    jump_order : int
        ``m``: the lowest derivative order that jumps somewhere (the start from
        rest and the end included).
    exponent : int
        ``m - order + 1``: ``|F_order(j omega)|`` falls like
        ``omega^-exponent`` (a negative exponent means it grows: the derivatives
        of Dirac impulses).
    coefficient : float
        ``C = sum_j |J_{m,j}|``, the sum of the magnitudes of those jumps: the
        spectrum's magnitude is asymptotically bounded by
        ``C omega^-exponent`` (``omega = 2 pi f``), a bound its oscillation
        reaches where the jumps' phases align.
    """

    order: int
    jump_order: int
    exponent: int
    coefficient: float


def asymptotic_decay(law: Law, order: int = 2) -> Decay:
    """The high-frequency decay of a law's spectrum, set by its continuity.

    Parameters
    ----------
    law : Law
        The move (of non-zero distance).
    order : int
        Derivative order 0..4.

    Returns
    -------
    Decay
        ``jump_order`` ``m``, ``exponent`` ``m - order + 1`` and the coefficient
        of the asymptote.

    Notes
    -----
    From the jump series of :func:`laplace_transform`, the lowest-order term
    ``sum_j J_{m,j} e^{-j omega b_j} (j omega)^{n-1-m}`` dominates as
    ``omega -> inf``. A jump smaller than ``JUMP_TOLERANCE`` (1e-9) of the
    derivative's largest breakpoint value is rounding residue and does not
    count, as for :attr:`motion_laws.Law.peaks`.
    """
    law = check_law(law)
    order = check_order(order)
    if law.n_segments == 0:
        raise ParameterError("law has zero distance: its spectrum is zero and has no decay")
    nodes = _nodes(law, order)
    for q in range(nodes.top + 1):
        magnitude = float(np.abs(nodes.jumps[q]).sum())
        if magnitude > 0.0:
            return Decay(order, q, q - order + 1, magnitude)
    raise ParameterError(  # pragma: no cover - every law starts or ends with a jump
        f"law {law.name!r} has no jump up to order {nodes.top}: its decay is not defined"
    )


def _l1_norm(law: Law, order: int, nodes: _Nodes) -> float:
    """``int |x^(order)| dt`` over the move (regular part), for ``order >= 1``.

    The derivative's sign changes are located on each segment (the polynomial's
    real roots, or sign changes of a dense scan refined by ``brentq`` for a
    harmonic segment) and each piece integrated exactly by the derivative one
    order lower.
    """
    from scipy.optimize import brentq

    h = _durations(law)
    w, z = _harmonic_rows(law)
    rows = law.derivative_coeffs(order)
    total = 0.0
    for i in range(law.n_segments):
        poly = rows[:, i]
        origin = float(law.breaks[i])

        def value(u: float, i: int = i, poly: np.ndarray = poly) -> float:
            v = float(np.polyval(poly, u)) if poly.size else 0.0
            if z[i] != 0:
                v += float((z[i] * (1j * w[i]) ** order * np.exp(1j * w[i] * u)).real)
            return v

        cuts: list[float] = []
        if z[i] == 0:
            if poly.size > 1:
                cuts = [r.real for r in np.roots(poly) if abs(r.imag) <= 1e-12 * h[i]
                        and 0.0 < r.real < h[i]]
        else:
            count = 64 + int(16 * abs(w[i]) * h[i] / (2 * math.pi))
            grid = np.linspace(0.0, h[i], count + 1)
            vals = np.array([value(u) for u in grid])
            for a, b, va, vb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True):
                if va * vb < 0:
                    cuts.append(brentq(value, a, b, xtol=1e-15 * h[i]))
        points = sorted(cuts)
        lower = nodes.right[order - 1, i] if order - 1 <= nodes.top else 0.0
        upper = nodes.left[order - 1, i + 1] if order - 1 <= nodes.top else 0.0
        inner = law.evaluate(origin + np.array(points), order - 1) if points else np.zeros(0)
        values = [lower, *inner.tolist(), upper]
        total += float(np.sum(np.abs(np.diff(values))))
    return total


def spectrum_envelope(law: Law, frequency: object, *, order: int = 2) -> np.ndarray:
    """An upper bound of ``|spectrum(law, frequency, order=order)|`` at every frequency.

    Parameters
    ----------
    law : Law
        The move.
    frequency : array_like
        Frequencies (Hz), finite and >= 0.
    order : int
        Derivative order 0..4.

    Returns
    -------
    ndarray
        The bound (SI units times seconds), the shape of ``frequency``.

    Notes
    -----
    The smaller of two bounds, ``omega = 2 pi f``:

    * low frequency: ``F_n = (j omega)^{n-k} F_k``, so ``|F_n| <= omega^{n-k}
      int |x^(k)| dt`` for every ``1 <= k <= m`` (the derivatives without
      impulses; ``m`` is :func:`asymptotic_decay`'s ``jump_order``);
    * high frequency: the triangle inequality on the jump series,
      ``sum_q (sum_j |J_{q,j}|) omega^{n-1-q}`` plus, for a harmonic term, its
      tail ``|c| W^M omega^{n-M} / |omega -+ W|``.

    For a bang-bang law (a step through a cascade of moving averages of widths
    ``w_k``) this is the sinc-type envelope ``|D| omega^{n-1} prod_k min(1,
    2/(omega w_k))``: the spectrum is ``D omega^{n-1} prod_k |sinc(omega
    w_k/2)|`` and ``|sinc| <= min(1, 1/|x|)``.
    """
    law = check_law(law)
    order = check_order(order)
    f = np.asarray(check_nonnegative("frequency", frequency), dtype=float)
    if law.n_segments == 0:
        return np.zeros(f.shape)
    nodes = _nodes(law, order)
    omega = 2.0 * math.pi * f
    with np.errstate(divide="ignore", invalid="ignore"):
        # high frequency
        high = np.zeros(f.shape)
        for q in range(nodes.top + 1):
            c = float(np.abs(nodes.jumps[q]).sum())
            if c:
                high = high + c * omega ** float(order - 1 - q)
        big = nodes.top + 1
        for amplitude, wv in ((nodes.cr, nodes.wr), (nodes.cl, nodes.wl)):
            for sign in (0, 1):
                mag = np.abs(amplitude[sign])
                for cj, wj in zip(mag, wv, strict=True):
                    if cj:
                        high = high + cj * abs(wj) ** big * omega ** float(order - big) / np.abs(
                            omega - abs(wj))
        high = np.where(omega > 0, high, np.inf)
        # low frequency: F_n = (j omega)^(n-k) F_k and |F_k| <= int |x^(k)| for every
        # k >= 1 whose derivative holds no impulse (k <= m)
        jump = _jump_order(nodes)
        low = np.full(f.shape, np.inf)
        for k in range(1, min(MAX_ORDER, jump if jump is not None else MAX_ORDER) + 1):
            norm = _l1_norm(law, k, _nodes(law, k))
            low = np.fmin(low, norm * omega ** float(order - k))
        return np.fmin(np.where(np.isnan(high), np.inf, high), low)


def spectrum_table(
    laws: Mapping[str, Law] | Sequence[Law], frequency: object, *, order: int = 2
) -> pd.DataFrame:
    """Spectra of several laws as one table.

    Parameters
    ----------
    laws : mapping of str to Law, or sequence of Law
        The laws, by label (a sequence is labelled by each law's ``name``).
    frequency : array_like
        Frequencies (Hz), finite and >= 0, one-dimensional.
    order : int
        Derivative order 0..4 (default 2, the acceleration).

    Returns
    -------
    pandas.DataFrame
        One row per law and frequency, columns:

        ``law`` (str)
            The label.
        ``frequency`` (Hz)
        ``derivative`` (str)
            ``"position"`` ... ``"snap"``.
        ``magnitude`` (SI units times s)
            ``|F_order(j 2 pi f)|``.
        ``magnitude_db`` (dB)
            ``20 log10(magnitude / 1 SI unit s)``.
        ``phase`` (rad)
            In ``(-pi, pi]``.
        ``envelope`` (SI units times s)
            :func:`spectrum_envelope`, a bound of ``magnitude``.
        ``asymptote`` (SI units times s)
            ``C omega^-exponent`` of :func:`asymptotic_decay`.
        ``decay_exponent`` (int)
            The exponent of that asymptote.
    """
    order = check_order(order)
    if isinstance(laws, Mapping):
        items = list(laws.items())
    elif isinstance(laws, Sequence) and not isinstance(laws, str):
        items = [(getattr(law, "name", str(i)), law) for i, law in enumerate(laws)]
    else:
        raise ParameterError(
            f"laws must be a mapping of names to laws or a sequence of laws, got "
            f"{type(laws).__name__}"
        )
    if not items:
        raise ParameterError("laws must not be empty")
    f = np.asarray(check_nonnegative("frequency", frequency), dtype=float)
    if f.ndim != 1 or f.size == 0:
        raise ParameterError(f"frequency must be a non-empty 1-d array, got shape {f.shape}")
    omega = 2.0 * math.pi * f
    frames = []
    for label, law in items:
        law = check_law(law)
        values = np.asarray(spectrum(law, f, order=order))
        decay = asymptotic_decay(law, order)
        magnitude = np.abs(values)
        with np.errstate(divide="ignore"):
            asymptote = decay.coefficient * omega ** float(-decay.exponent)
            db = 20.0 * np.log10(magnitude)
        frames.append(
            pd.DataFrame(
                {
                    "law": label,
                    "frequency": f,
                    "derivative": DERIVATIVE_NAMES[order],
                    "magnitude": magnitude,
                    "magnitude_db": db,
                    "phase": np.angle(values),
                    "envelope": spectrum_envelope(law, f, order=order),
                    "asymptote": asymptote,
                    "decay_exponent": decay.exponent,
                }
            )
        )
    return pd.concat(frames, ignore_index=True)
