"""Vibration of a flexible mode driven by a motion law: exact and simulated.

The tracking error obeys ``eps'' + 2 zeta omega eps' + omega^2 eps = a(t)`` with
``a = x_ref''`` (paper eq. 3; see docs/theory.md, §1). Two independent ways to the response:

* the **exact path** (:func:`vibration`, :func:`vibration_graph`): with
  ``lambda = zeta omega - j omega_d`` the complex state
  ``q(t) = int_0^t exp(-lambda (t - s)) a(s) ds`` satisfies ``q' = -lambda q + a``
  and ``eps = Im(q)/omega_d``. On each segment of the law the acceleration is a
  polynomial plus one harmonic, so ``q`` has a closed form there (polynomial
  and harmonic particular solutions plus ``exp(-lambda u)`` times a constant;
  on segments short against the mode a Taylor series in the local time, and
  near resonance the harmonic's convolution written with ``expm1(z)/z``, where
  the closed form would cancel). Segment by segment, vectorised over many
  ``omega`` and ``zeta`` at once. Where the position or the velocity jumps (a
  setpoint stream held or interpolated linearly), the acceleration holds a
  ``dx delta'`` or ``dv delta`` and ``q`` jumps by ``dv - lambda dx``;
* **simulation** (:func:`simulate`): the law sampled on a uniform grid and
  passed through :func:`control.forced_response`.

The exact path has two implementations that give the same numbers to rounding (the
tests hold them to 1e-12 of the terms summed): this module's numpy code, which takes
a batch of modes segment by segment, and compiled kernels (``motion_laws._exact_kernel``,
numba, the ``fast`` extra), which take one mode at a time through the same formulas
and decisions; one call of :func:`vibration` is then some hundred times faster than
one ``forced_response`` of the move, where numpy's fixed cost per array operation
caps it at a few times. The kernels are used when numba is installed, unless the
environment variable :data:`EXACT_PATH_VARIABLE` says ``numpy``; importing the
package never imports numba.

Three measures, in metres (``vibration``) or divided by ``|D|``
(``vibration_graph``):

``residual``
    envelope of the free vibration at ``T_f``: ``|q(T_f)| / omega_d``
    (eqs. 4-5; equals ``sqrt(C1^2 + C2^2)``, see docs/theory.md, §2).
    ``q(T_f) = e^{p T_f} A(p)`` is also the Laplace transform of the
    acceleration at the pole ``p = -lambda``:
    :func:`motion_laws.frequency.pole_transform` sums it in closed form, a
    second method the tests hold this path to;
``during_motion``
    ``max_{0 <= t < T_f} |eps - a/omega^2|``: the error with the quasi-static
    deflection removed;
``peak_error``
    ``max_{0 <= t <= T_f} |eps|``: the tracking error a machine shows.

The maxima are found on a grid of at least 8 points per mode period (and 4
intervals per segment); every local maximum of the grid that may be the largest
is then polished by Newton's method on the exact derivative, so they are exact
to rounding. The compiled path polishes a candidate only if an upper bound of the
measure on its bracket (from the fast form: the free oscillation's envelope plus a
Taylor bound of the smooth part) exceeds the largest value found by more than
``1e-14``: peaks of the same height are polished once.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, cast

import numpy as np
import pandas as pd

from ._validation import (
    ParameterError,
    check_choice,
    check_finite,
    check_flag,
    check_in_range,
    check_instance,
    check_integer,
    check_limit,
    check_nonnegative,
)
from .axis import FlexibleMode, TwoMassAxis, mode_of
from .law import Law, check_law

if TYPE_CHECKING:  # python-control imports matplotlib: load it only when used
    import control

__all__ = [
    "DEFAULT_MAX_GRID_POINTS",
    "DEFAULT_MAX_SAMPLES",
    "DEFAULT_MAX_STATES",
    "DEFAULT_SAMPLES_PER_PERIOD",
    "EXACT_PATHS",
    "EXACT_PATH_VARIABLE",
    "RESPONSE_OUTPUTS",
    "Vibration",
    "residual_vibration",
    "response",
    "settling_time",
    "simulate",
    "vibration",
    "vibration_graph",
    "vibration_graphs",
]

#: Grid points per mode period for :func:`simulate`. ``forced_response``
#: interpolates the input linearly between samples, which scales the mode's
#: response by ``sinc^2(pi/N)``: it underestimates the residual by about
#: ``3.3 / N^2`` (relative) at ``N`` points per period; 200 keeps that below 1e-4.
DEFAULT_SAMPLES_PER_PERIOD = 200

#: Default bound on the grid values of the maxima search (:func:`vibration`): at
#: about half a microsecond each, some ten seconds of work; memory does not grow with it.
DEFAULT_MAX_GRID_POINTS = 20_000_000

#: Default bound on the samples of :func:`simulate` (ten million instants).
DEFAULT_MAX_SAMPLES = 10_000_000

#: Default bound on the states the exact path holds at once, modes times segments
#: (:func:`vibration_graph`, :func:`residual_vibration`): about 110 bytes each, so
#: some two gigabytes.
DEFAULT_MAX_STATES = 20_000_000

#: Environment variable choosing the implementation of the exact path, read at
#: each call: ``"numba"`` (the default) runs the compiled kernels of
#: ``motion_laws._exact_kernel`` when numba is installed (the ``fast`` extra) and
#: the numpy code otherwise; ``"numpy"`` always runs the numpy code. Both give
#: the same numbers to rounding.
EXACT_PATH_VARIABLE = "MOTION_LAWS_EXACT_PATH"
#: The values :data:`EXACT_PATH_VARIABLE` takes.
EXACT_PATHS = ("numba", "numpy")

#: The columns of :func:`vibration_graph`, in order (``residual_only`` keeps the first
#: three); each table gets its own copy of the index.
_GRAPH_COLUMNS = pd.Index(["tau", "damping_ratio", "residual", "during_motion", "peak_error"])

#: Bytes the exact path holds per (mode, segment) state, measured.
_STATE_BYTES = 110

#: Least grid points per mode period (or per period of a faster harmonic).
_GRID_PER_PERIOD = 8
#: Fewest grid intervals per segment.
_MIN_POINTS = 4
#: Grids smaller than this take ``exp`` directly rather than as a product of two tables.
_DIRECT_EXP = 4096
#: Safeguarded Newton: at most this many steps, stopping when a step is below
#: ``_STEP_TOL`` of the bracket (the value is then exact to ~1e-20).
_MAX_STEPS = 40
_STEP_TOL = 1e-10
#: ... or when Newton's predicted gain is below this fraction of ``|y|``.
_GAIN_TOL = 2.0**-56
#: The compiled path does not polish a candidate whose upper bound on its segment's
#: fast form is within this fraction of the largest value found: it could raise
#: the maximum by at most that (peaks of the same height are polished once).
_PRUNE_TOL = 1e-14
#: Grid local maxima at least this fraction of the grid maximum are polished.
#: On a grid of 8 points per period an oscillation's peak is underestimated by
#: at most ``1 - cos(pi/8)`` (7.6 %), so 0.75 keeps every peak that can be the
#: largest.
_CANDIDATE_BAND = 0.75
#: Grid values (points times members) evaluated at once by the maxima search.
_GRID_CHUNK = 1 << 18
#: Most members sharing one grid.
_GROUP = 4096
#: Rounding amplification accepted from the ``1/lambda`` expansion on a short
#: segment before switching to the Taylor series (see :func:`_taylor_radius`).
_AMPLIFICATION = 64.0


@dataclass(frozen=True)
class Vibration:
    """Vibration of one mode during and after one move (metres).

    Attributes
    ----------
    residual : float
        Amplitude (envelope at ``T_f``) of the free vibration after the move (m).
    during_motion : float
        ``max |eps - x_ref''/omega^2|`` over the move (m).
    peak_error : float
        ``max |eps|`` over the move (m).
    """

    residual: float
    during_motion: float
    peak_error: float


def _acceleration(law: Law) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Segment lengths, ascending local acceleration coefficients, harmonic (W, ac, as)."""
    h = cast(np.ndarray, law.durations)  # exact: breaks[i + 1] - breaks[i] may be rounded down
    rows = law.derivative_coeffs(2)
    poly = rows[::-1].T if rows.size else np.zeros((law.n_segments, 1))  # power p in column p
    harmonic = None
    if law.harmonic is not None:
        w, hc, hs = law.harmonic
        harmonic = np.stack([w, -w * w * hc, -w * w * hs])
    return h, poly, harmonic


def _jumps(law: Law) -> np.ndarray:
    """Jumps ``(dx, dv)`` of position and velocity at each breakpoint, ends included.

    Shape ``(2, m + 1)``, from :meth:`Law.jumps`: column ``i < m`` is the jump into
    segment ``i`` (from rest at 0 for ``i = 0``), column ``m`` the jump from the last
    segment's end to the final state ``(D, 0)``. Jumps within ``1e-12`` of the
    largest value of their order (rounding of a continuous law) are zero.
    """
    jumps = np.stack([law.jumps(0)[1], law.jumps(1)[1]])
    values = law.evaluate_orders(law.breaks, (0, 1))
    scale = np.maximum(np.abs(values).max(axis=1), np.abs(jumps).max(axis=1))
    jumps[np.abs(jumps) <= 1e-12 * scale[:, None]] = 0.0
    return jumps


def _acceleration_at(
    poly: np.ndarray,
    harmonic: tuple[np.ndarray, np.ndarray, np.ndarray] | np.ndarray | None,
    u: np.ndarray,
    orders: int,
) -> list[np.ndarray]:
    """Acceleration ``poly(u) + ac cos(W u) + as sin(W u)`` and its derivatives.

    ``poly`` holds ascending coefficients in its last axis, ``harmonic`` is
    ``(W, ac, as)`` or None; all broadcast against ``u``. Returns derivative
    orders ``0 .. orders - 1`` (at most 3).
    """
    k = poly.shape[-1]
    out = []
    for order in range(orders):
        value = np.zeros(np.broadcast_shapes(np.shape(u), poly.shape[:-1]))
        for j in range(k - 1, order - 1, -1):
            value = value * u + poly[..., j] * math.perm(j, order)
        out.append(value)
    if harmonic is not None:
        w, ac, as_ = harmonic
        c, s = np.cos(w * u), np.sin(w * u)
        for order, (cc, ss) in enumerate(((c, s), (-s, c), (-c, -s))[:orders]):
            out[order] = out[order] + w**order * (ac * cc + as_ * ss)
    return out


def _phi(z: np.ndarray) -> np.ndarray:
    """``(exp(z) - 1) / z``, 1 at 0, without cancellation."""
    zero = z == 0
    safe = np.where(zero, 1.0, z)
    return np.where(zero, 1.0, np.expm1(safe) / safe)


def _taylor_terms(x: float) -> int:
    """Smallest ``M`` with ``x^M / M! < eps / 8``."""
    term, m = 1.0, 0
    while term >= np.finfo(float).eps / 8:
        m += 1
        term *= x / m
    return m


def _taylor_radius(degree: int) -> float:
    """``|lambda| h`` below which the ``1/lambda`` form of a degree-``degree``
    polynomial's response amplifies rounding more than ``_AMPLIFICATION`` times.

    Its term in ``p_j`` is ``j! p_j / lambda^(j+1)``, against the response's own
    size ``p_j h^(j+1) / (j+1)``: a ratio ``(j+1)! / (|lambda| h)^(j+1)``.
    """
    return max(
        (math.factorial(m) / _AMPLIFICATION) ** (1.0 / m) for m in range(1, degree + 2)
    )


def _frozen(values: np.ndarray) -> np.ndarray:
    """``values`` as a read-only C-contiguous float array (one type for the kernels)."""
    if not (values.flags.c_contiguous and values.dtype == np.float64):
        values = np.ascontiguousarray(values, dtype=float)
    if values.flags.writeable:
        values = values.view()
        values.setflags(write=False)
    return values


#: :func:`_taylor_radius` of the degrees 0 .. 31, for the compiled path.
_TAYLOR_RADII = _frozen(np.array([_taylor_radius(d) for d in range(32)]))
#: The maxima search's constants, in the order ``_exact_kernel.exact_path`` reads them.
_SEARCH = _frozen(np.array(
    [_STEP_TOL, _GAIN_TOL, _MAX_STEPS, _CANDIDATE_BAND, _GRID_PER_PERIOD, _MIN_POINTS,
     _PRUNE_TOL],
    dtype=float,
))


def _kernel() -> ModuleType | None:
    """The compiled kernels, or None for the numpy path (see :data:`EXACT_PATH_VARIABLE`)."""
    choice = os.environ.get(EXACT_PATH_VARIABLE, "numba")
    if choice == "numpy":
        return None
    if choice != "numba":
        raise ParameterError(
            f"the environment variable {EXACT_PATH_VARIABLE} must be one of "
            f"{', '.join(map(repr, EXACT_PATHS))}, got {choice!r}"
        )
    try:
        from . import _exact_kernel
    except ImportError:  # numba is not installed: the numpy path
        return None
    return _exact_kernel


def _compiled(
    kernel: ModuleType, law: Law, omega: np.ndarray, zeta: np.ndarray, peaks: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(residual, during_motion, peak_error)`` of the members ``(omega, zeta)``
    through the compiled kernel (the maxima zero unless ``peaks``)."""
    n, m = omega.size, law.n_segments
    residual, during, peak = np.empty(n), np.zeros(n), np.zeros(n)
    kk = max(law.coeffs.shape[0] - 2, 1)
    radii = (_TAYLOR_RADII[:kk] if kk <= _TAYLOR_RADII.size
             else _frozen(np.array([_taylor_radius(d) for d in range(kk)])))
    harmonic = law.harmonic
    kernel.exact_path(
        _frozen(cast(np.ndarray, law.durations)), _frozen(law.coeffs),
        _frozen(np.zeros((3, m)) if harmonic is None else harmonic), harmonic is not None,
        law.distance, _frozen(law.breaks), np.array(omega, dtype=float),
        np.array(zeta, dtype=float), radii, peaks, _SEARCH, residual, during, peak,
    )
    return residual, during, peak


def _exact(
    law: Law, omega: np.ndarray, zeta: np.ndarray, peaks: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(residual, during_motion, peak_error)`` of the members ``(omega, zeta)`` by the
    implementation :data:`EXACT_PATH_VARIABLE` chooses (the maxima zero unless ``peaks``)."""
    kernel = _kernel()
    if kernel is not None:
        return _compiled(kernel, law, omega, zeta, peaks)
    resp = _Response(law, omega, zeta)
    if not peaks:
        return resp.residual, np.zeros(omega.size), np.zeros(omega.size)
    during, peak = resp.peaks()
    return resp.residual, during, peak


def _grid_counts(h: np.ndarray, harm: np.ndarray | None, w_grid: float) -> list[int]:
    """Grid points of each segment (lengths ``h``) for modes up to ``w_grid`` (rad/s):
    at least ``_GRID_PER_PERIOD`` per period of the mode or of a faster harmonic."""
    return [
        max(_MIN_POINTS, math.ceil(h_i * (w_grid if harm is None else max(
            w_grid, abs(float(harm[0, i])))) / (2 * math.pi) * _GRID_PER_PERIOD)) + 1
        for i, h_i in enumerate(h)
    ]


def _member_groups(omega: np.ndarray) -> list[np.ndarray]:
    """The members in groups of at most ``_GROUP``, by increasing ``omega``: each
    group's grid is as fine as its fastest member needs."""
    order = np.argsort(omega, kind="stable")
    return [order[g : g + _GROUP] for g in range(0, order.size, _GROUP)]


def _grid_size(law: Law, omega: np.ndarray) -> int:
    """Grid values (points times members) that the maxima search of ``omega`` evaluates."""
    h, _, harm = _acceleration(law)
    return sum(cols.size * sum(_grid_counts(h, harm, float(omega[cols].max())))
               for cols in _member_groups(omega))


class _Response:
    """The exact error response of a flat batch of modes to one law.

    ``omega`` and ``zeta`` are 1-d arrays of the same length ``n``; member ``c``
    of the batch is the mode ``(omega[c], zeta[c])``.

    On segment ``i`` (local time ``u``, length ``h_i``, acceleration
    ``p(u) + f exp(jWu) + conj(f) exp(-jWu)``) the state is

        q(u) = exp(-lambda u) C_i + r(u) + g1 exp(jWu) + g2 exp(-jWu)

    with ``r`` the polynomial particular solution expanded in ``1/lambda``,
    ``g1 = f / (lambda + jW)``, ``g2 = conj(f) / (lambda - jW)`` and ``C_i``
    matching the start value. Two (segment, member) cases are summed another
    way, where these forms cancel:

    * ``|lambda| h_i`` small against the polynomial's degree
      (:func:`_taylor_radius`): the polynomial part as the Taylor series of
      ``q`` in ``u``, ``c_0 = q_i``, ``c_{j+1} = (p_j - lambda c_j) / (j + 1)``,
      whose terms are bounded by ``exp(|lambda| h_i)``;
    * near resonance, ``|lambda +- jW| h_i < 1``: the harmonic part as
      ``exp(-lambda u) u (f phi((lambda + jW) u) + conj(f) phi((lambda - jW) u))``
      with ``phi(z) = expm1(z)/z``, which needs no special case at resonance.
    """

    def __init__(self, law: Law, omega: np.ndarray, zeta: np.ndarray) -> None:
        self.law = law
        self.omega = omega
        self.omega_d = omega * np.sqrt(1.0 - zeta * zeta)
        self.lam = zeta * omega - 1j * self.omega_d
        self.h, self.poly, self.harm = _acceleration(law)
        m, k = self.poly.shape
        n = omega.size
        # particular solution r(u) of r' + lambda r = poly(u), in ascending powers:
        # r_j = (p_j - (j + 1) r_{j+1}) / lambda, an expansion in 1/lambda
        self.r = np.zeros((m, k, n), dtype=complex)
        nxt = np.zeros((m, n), dtype=complex)
        for j in range(k - 1, -1, -1):
            nxt = (self.poly[:, j, None] - (j + 1) * nxt) / self.lam
            self.r[:, j] = nxt
        x = np.abs(self.lam)[None, :] * self.h[:, None]
        nonzero = self.poly != 0
        degree = np.where(nonzero.any(axis=1), k - 1 - np.argmax(nonzero[:, ::-1], axis=1), 0)
        radius = np.array([_taylor_radius(int(d)) for d in degree])
        taylor = nonzero.any(axis=1)[:, None] & (x < radius[:, None])
        # harmonic particular solution and the near-resonant pairs
        self.g = np.zeros((2, m, n), dtype=complex)
        resonant = np.zeros((m, n), dtype=bool)
        if self.harm is not None:
            w, ac, as_ = (row[:, None] for row in self.harm)
            f = 0.5 * (ac - 1j * as_)  # a_h = f exp(jWu) + conj(f) exp(-jWu)
            z1, z2 = self.lam + 1j * w, self.lam - 1j * w
            resonant = (f != 0) & (np.minimum(abs(z1), abs(z2)) * self.h[:, None] < 1.0)
            with np.errstate(divide="ignore", invalid="ignore"):
                self.g[0] = np.where(resonant, 0.0, f / np.where(resonant, 1.0, z1))
                self.g[1] = np.where(resonant, 0.0, np.conj(f) / np.where(resonant, 1.0, z2))
        self.special = taylor | resonant
        self.tpos = np.full((m, n), -1)
        self.tpos[taylor] = np.arange(np.count_nonzero(taylor))
        # past the forcing's degree the terms fall like x^m / m!: k + M terms suffice
        terms = k + _taylor_terms(float(x[taylor].max())) if taylor.any() else 0
        self.tcoef = np.zeros((terms + 1, np.count_nonzero(taylor)), dtype=complex)
        self.starts = np.zeros((m, n), dtype=complex)
        self.c = np.zeros((m, n), dtype=complex)
        cols = np.arange(n)
        q = np.zeros(n, dtype=complex)
        # a jump dx of the position puts dx delta' in the acceleration, a jump dv of
        # the velocity dv delta: the state q jumps by dv - lambda dx
        dx, dv = _jumps(law)
        kicks = np.flatnonzero((dx != 0.0) | (dv != 0.0))
        kick = {int(i): dv[i] - self.lam * dx[i] for i in kicks}
        for i in range(m):
            if i in kick:
                q = q + kick[i]
            self.starts[i] = q
            self.c[i] = q - self.r[i, 0] - self.g[0, i] - self.g[1, i]
            if taylor[i].any():
                tcols = np.flatnonzero(taylor[i])
                pos, lam = self.tpos[i, tcols], self.lam[tcols]
                self.tcoef[0, pos] = q[tcols]
                for j in range(terms):
                    p = self.poly[i, j] if j < k else 0.0
                    self.tcoef[j + 1, pos] = (p - lam * self.tcoef[j, pos]) / (j + 1)
            q = _Points(self, i, cols).state(np.full(n, self.h[i]))
        if m in kick:
            q = q + kick[m]
        #: ``q(T_f)``; ``motion_laws.frequency.pole_transform`` is its closed form
        self.end = q

    @property
    def residual(self) -> np.ndarray:
        """Envelope of the free vibration at ``T_f``: ``|q(T_f)| / omega_d`` (m)."""
        return np.abs(self.end) / self.omega_d

    def _q_careful(self, seg: np.ndarray | int, u: np.ndarray, col: np.ndarray) -> np.ndarray:
        """``q`` for the (segment, member) pairs where the fast form cancels.

        The arguments broadcast together (a scalar ``seg`` with a grid of ``u``
        against a column of members, or three 1-d arrays).
        """
        lam = self.lam[col]
        decay = np.exp(-lam * u)
        r = self.r[seg, :, col]
        rp = np.zeros(np.broadcast_shapes(np.shape(u), r.shape[:-1]), dtype=complex)
        for j in range(r.shape[-1] - 1, -1, -1):
            rp = rp * u + r[..., j]
        value = decay * (self.starts[seg, col] - r[..., 0]) + rp
        pos = self.tpos[seg, col]
        taylor = pos >= 0
        if np.any(taylor):
            coef = self.tcoef[:, np.where(taylor, pos, 0)]
            series = np.zeros(value.shape, dtype=complex)
            for j in range(coef.shape[0] - 1, -1, -1):
                series = series * u + coef[j]
            value = np.where(taylor, series, value)
        if self.harm is not None:
            w, ac, as_ = self.harm[:, seg]
            f = 0.5 * (ac - 1j * as_)
            value = value + decay * u * (
                f * _phi((lam + 1j * w) * u) + np.conj(f) * _phi((lam - 1j * w) * u)
            )
        return value

    def acceleration(self, i: int, u: np.ndarray) -> np.ndarray:
        """The law's acceleration on segment ``i`` at local times ``u``."""
        harmonic = None if self.harm is None else self.harm[:, i]
        return _acceleration_at(self.poly[i], harmonic, u, 1)[0]

    def _error_grid(
        self, i: int, count: int, cols: np.ndarray, first: int = 0, stop: int | None = None
    ) -> np.ndarray:
        """``eps = Im(q) / omega_d`` on points ``first .. stop - 1`` of the uniform grid
        ``u_j = j h_i / (count - 1)`` of segment ``i``.

        :meth:`_Points.state` taken to its imaginary part, shape
        ``(cols.size, stop - first)``; the decay ``exp(-lambda u_j)`` is the product of
        ``exp(-lambda u_{first + aB})`` and ``exp(-lambda b delta)`` (``j = first + aB +
        b``), two short tables, as exact as one exponential. The special pairs go
        through :meth:`_q_careful`.
        """
        stop = count if stop is None else stop
        size = stop - first
        delta = self.h[i] / (count - 1)
        u = np.arange(first, stop) * delta
        lam = self.lam[cols, None]
        if cols.size * size < _DIRECT_EXP:
            decay = np.exp(-lam * u)
        else:
            block = math.isqrt(size - 1) + 1
            starts = first + np.arange(-(-size // block)) * block
            coarse = np.exp(-lam * (starts * delta))
            fine = np.exp(-lam * (np.arange(block) * delta))
            decay = (coarse[:, :, None] * fine[:, None, :]).reshape(cols.size, -1)[:, :size]
        c = self.c[i, cols, None]
        im = c.real * decay.imag + c.imag * decay.real
        r = self.r[i][:, cols, None].imag
        rp = r[-1]
        for j in range(r.shape[0] - 2, -1, -1):
            rp = rp * u + r[j]
        im = im + rp
        if self.harm is not None:
            wu = self.harm[0, i] * u
            g1, g2 = self.g[0, i, cols, None], self.g[1, i, cols, None]
            im = im + (g1.imag + g2.imag) * np.cos(wu) + (g1.real - g2.real) * np.sin(wu)
        special = self.special[i, cols]
        if special.any():
            special = np.flatnonzero(special)
            im[special] = self._q_careful(i, u[None, :], cols[special, None]).imag
        return im / self.omega_d[cols, None]

    def _groups(self) -> list[np.ndarray]:
        """The members in groups of at most ``_GROUP`` (:func:`_member_groups`)."""
        return _member_groups(self.omega)

    def _counts(self, cols: np.ndarray) -> list[int]:
        """Grid points of each segment for the members ``cols``."""
        return _grid_counts(self.h, self.harm, float(self.omega[cols].max()))

    def peaks(self) -> tuple[np.ndarray, np.ndarray]:
        """``(during_motion, peak_error)``: ``max |eps - a/omega^2|`` and ``max |eps|``.

        Each segment gets a uniform grid of at least ``_GRID_PER_PERIOD`` points
        per period of the mode (or of the law's harmonic, if faster), ends
        included, so one-sided limits at jumps of ``a`` count; one grid serves
        both measures. Every local maximum of the grid *within its segment* (an
        end counts against its one neighbour in the segment) that comes within
        ``_CANDIDATE_BAND`` of the largest value found so far is polished by a
        safeguarded Newton's method on ``y' = 0`` between its neighbours
        (:meth:`_polish`), from the crest of the mode's oscillation fitted
        through the three points.

        The grid is taken in batches of at most ``_GRID_CHUNK`` values (members
        grouped by frequency, segments cut into runs of points), each batch's
        candidates polished before the next: memory stays bounded however many
        mode periods the move lasts. A peak that can be the largest is within
        the band of the final maximum, hence of every smaller running one, so no
        candidate that matters is dropped.
        """
        best = np.zeros((2, self.omega.size))
        for cols in self._groups():
            counts = self._counts(cols)
            for pieces in _batches(counts, max(_GRID_CHUNK // cols.size, 2 * _MIN_POINTS)):
                best = self._polish(best, *self._candidates(cols, counts, pieces, best))
        return best[0], best[1]

    def _candidates(
        self, cols: np.ndarray, counts: list[int], pieces: list[tuple[int, int, int]],
        best: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """Grid maxima of members ``cols`` over ``pieces``, and the points to polish.

        A piece ``(i, a, b)`` is the run of grid points ``a .. b - 1`` of segment
        ``i``; its neighbours in the segment (``a - 1`` and ``b``) are evaluated
        too, so that a local maximum at a cut is recognised. ``best`` (measure,
        member) is raised to the grid maxima in place. Returns, per candidate, its
        measure (0 or 1), member, segment, starting local time and bracket (its
        grid neighbours).
        """
        spans = [(i, max(a - 1, 0), min(b + 1, counts[i]), a, b) for i, a, b in pieces]
        sizes = [hi - lo for _, lo, hi, _, _ in spans]
        ends = np.cumsum([0, *sizes])
        ay = np.empty((2, cols.size, ends[-1]))  # (measure, member, point)
        w2 = (self.omega[cols] ** 2)[:, None]
        seg = np.repeat([i for i, *_ in spans], sizes)
        index = np.concatenate([np.arange(lo, hi) for _, lo, hi, _, _ in spans])
        eligible = np.concatenate(
            [(np.arange(lo, hi) >= a) & (np.arange(lo, hi) < b) for _, lo, hi, a, b in spans]
        )
        for k, (i, first, stop, _, _) in enumerate(spans):
            eps = self._error_grid(i, counts[i], cols, first, stop)
            u = np.arange(first, stop) * (self.h[i] / (counts[i] - 1))
            part = slice(ends[k], ends[k + 1])
            np.abs(eps - self.acceleration(i, u) / w2, out=ay[0, :, part])
            np.abs(eps, out=ay[1, :, part])
        step = (self.h / (np.array(counts) - 1))[seg]
        u = index * step
        same = np.ones(ends[-1] - 1, dtype=bool)  # points j and j + 1 neighbours in a segment
        same[ends[1:-1] - 1] = False
        left = np.concatenate([[False], same])
        right = np.concatenate([same, [False]])
        best[:, cols] = np.maximum(best[:, cols], ay.max(axis=2))
        local = (ay >= _CANDIDATE_BAND * best[:, cols, None]) & eligible
        local[..., 1:] &= ~same | (ay[..., 1:] >= ay[..., :-1])
        local[..., :-1] &= ~same | (ay[..., :-1] >= ay[..., 1:])
        flat = ay.reshape(-1)
        at = np.flatnonzero(local)
        kind, rest = np.divmod(at, local.shape[1] * local.shape[2])
        rows, idx = np.divmod(rest, local.shape[2])
        # the maximum lies between the neighbours in the segment; start at the
        # crest of ``c + P cos(theta) + Q sin(theta)`` (the mode's oscillation,
        # ``theta = omega_d (u - u_j)``) through the three points
        inner = left[idx] & right[idx]
        mid = flat[at]
        lo = np.where(left[idx], flat[np.maximum(at - 1, 0)], mid)
        hi = np.where(right[idx], flat[np.minimum(at + 1, flat.size - 1)], mid)
        phase = self.omega_d[cols[rows]] * step[idx]
        with np.errstate(divide="ignore", invalid="ignore"):
            crest = np.arctan2(0.5 * (hi - lo) / np.sin(phase),
                               0.5 * (hi + lo - 2 * mid) / (np.cos(phase) - 1.0)) / phase
        shift = np.where(inner & (hi + lo - 2 * mid < 0), crest, 0.0)
        start = u[idx] + np.clip(shift, -1.0, 1.0) * step[idx]
        bracket = (np.where(left[idx], u[idx] - step[idx], u[idx]),
                   np.where(right[idx], u[idx] + step[idx], u[idx]))
        return kind, cols[rows], seg[idx], start, bracket

    def _polish(
        self, best: np.ndarray, kind: np.ndarray, rows: np.ndarray, seg: np.ndarray,
        u: np.ndarray, bracket: tuple[np.ndarray, np.ndarray],
    ) -> np.ndarray:
        """``best[kind, row]`` raised to ``|y|`` along safeguarded Newton iterates.

        ``kind`` 0 is ``during_motion`` (deflection removed), 1 ``peak_error``.
        Each candidate climbs ``|y|`` inside its bracket (its grid neighbours, in
        its segment): a Newton step on ``y' = 0`` where it goes uphill and stays
        in the bracket, else bisection towards the uphill side, which shrinks
        the bracket. Every iterate is a true ``|y|``; a candidate stops when
        Newton's predicted gain is below the rounding of ``|y|``
        (``_GAIN_TOL``) or its step below ``_STEP_TOL`` of its bracket, after at
        most ``_MAX_STEPS``.
        """
        points = _Points(self, seg, rows, kind == 0)
        lo, hi = (np.minimum(np.maximum(b, 0.0), self.h[seg]) for b in bracket)
        u = np.clip(u, lo, hi)
        tol = _STEP_TOL * (hi - lo)
        value = np.zeros(u.size)
        where = np.arange(u.size)  # positions of the points still moving
        for _ in range(_MAX_STEPS):
            y, dy, d2y = points.measure(u)
            value[where] = np.maximum(value[where], np.abs(y))
            up = np.sign(y) * dy  # > 0: |y| grows with u
            lo = np.where(up > 0, u, lo)
            hi = np.where(up < 0, u, hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = u - dy / d2y
            good = (np.sign(y) * d2y < 0) & (newton >= lo) & (newton <= hi)
            nxt = np.where(good, newton, np.where(up > 0, 0.5 * (u + hi), 0.5 * (lo + u)))
            # done: at a stationary point, the bracket closed, or Newton's
            # predicted gain |y' step| / 2 below the rounding of |y|
            gain = 0.5 * np.abs(dy * (nxt - u))
            moving = (up != 0) & (np.abs(nxt - u) > tol) & ~(good & (gain <= _GAIN_TOL * np.abs(y)))
            if not moving.any():
                break
            u = nxt
            if np.count_nonzero(moving) < 0.75 * moving.size:
                points = points.take(moving)
                u, lo, hi, tol, where = u[moving], lo[moving], hi[moving], tol[moving], where[
                    moving]
        np.maximum.at(best, (kind, rows), value)
        return best


class _Points:
    """Points ``(segment, member)`` of a :class:`_Response` (1-d arrays), their
    constants gathered once, evaluated at any local times ``u``: the state ``q``
    in the fast form of :class:`_Response` (the special pairs through
    :meth:`_Response._q_careful`) and the measures built on it."""

    def __init__(
        self, resp: _Response, seg: np.ndarray | int, col: np.ndarray,
        removed: np.ndarray | None = None,
    ) -> None:
        if np.ndim(seg) == 0:  # one segment: plain row indexing, then the members
            i = int(seg)
            seg = np.full(col.size, i)
            self.c, self.r = resp.c[i][col], resp.r[i][:, col].T
            self.poly = np.broadcast_to(resp.poly[i], (col.size, resp.poly.shape[1]))
            self.special = resp.special[i][col]
            g1, g2 = resp.g[0, i][col], resp.g[1, i][col]
        else:
            self.c, self.r = resp.c[seg, col], resp.r[seg, :, col]  # r: (N, k)
            self.poly = resp.poly[seg]
            self.special = resp.special[seg, col]
            g1, g2 = resp.g[0, seg, col], resp.g[1, seg, col]
        self.resp, self.col = resp, col
        self.seg: np.ndarray = np.asarray(seg)
        self.lam, self.wd = resp.lam[col], resp.omega_d[col]
        self.removed = (np.zeros(col.size) if removed is None
                        else np.where(removed, 1.0 / resp.omega[col] ** 2, 0.0))
        self.harm = None if resp.harm is None else (*resp.harm[:, seg], g1, g2)

    def take(self, keep: np.ndarray) -> _Points:
        """The points where ``keep`` is true."""
        new = object.__new__(_Points)
        new.resp = self.resp
        for name in ("seg", "col", "lam", "wd", "c", "r", "poly", "removed", "special"):
            setattr(new, name, getattr(self, name)[keep])
        new.harm = None if self.harm is None else tuple(a[keep] for a in self.harm)
        return new

    def state(self, u: np.ndarray) -> np.ndarray:
        """``q = exp(-lambda u) C + r(u) + g1 exp(jWu) + g2 exp(-jWu)``."""
        r = self.r
        q = r[:, -1]
        for j in range(r.shape[1] - 2, -1, -1):
            q = q * u + r[:, j]
        q = np.exp(-self.lam * u) * self.c + q
        if self.harm is not None:
            w, _, _, g1, g2 = self.harm
            e = np.exp(1j * (w * u))
            q = q + g1 * e + g2 * np.conj(e)
        if self.special.any():
            sp = self.special
            q[sp] = self.resp._q_careful(self.seg[sp], u[sp], self.col[sp])
        return q

    def measure(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``y = eps - removed a`` and its first two derivatives at local times ``u``.

        With ``q' = -lambda q + a`` and ``q'' = lambda^2 q - lambda a + a'``:
        ``eps = Im q / omega_d``, ``eps' = Im(-lambda q)/omega_d``,
        ``eps'' = Im(lambda^2 q)/omega_d + a``.
        """
        q = self.state(u)
        harmonic = None if self.harm is None else self.harm[:3]
        a, da, d2a = _acceleration_at(self.poly, harmonic, u, 3)
        lam, wd = self.lam, self.wd
        lq = lam * q
        y, dy, d2y = q.imag / wd, -lq.imag / wd, (lam * lq).imag / wd + a
        m = self.removed
        return y - m * a, dy - m * da, d2y - m * d2a


def _batches(counts: list[int], budget: int) -> list[list[tuple[int, int, int]]]:
    """Runs ``(segment, first, stop)`` of grid points, in batches of about ``budget``."""
    batches: list[list[tuple[int, int, int]]] = [[]]
    used = 0
    for i, count in enumerate(counts):
        a = 0
        while a < count:
            b = min(count, a + max(budget - used, 1))
            batches[-1].append((i, a, b))
            used += b - a + 2
            a = b
            if used >= budget:
                batches.append([])
                used = 0
    return [batch for batch in batches if batch]


def _check_grid(law: Law, omega: np.ndarray, limit: int, option: str, hint: str = "") -> None:
    """Refuse a maxima search of more than ``limit`` grid values, naming ``option``.

    The sum of the grid counts is below ``T_f w 8 / (2 pi) + 6 m`` (``w`` the fastest
    mode or harmonic): under the limit, that bound spares the exact count.
    """
    fastest = float(omega.max())
    if law.harmonic is not None:
        fastest = max(fastest, float(np.abs(law.harmonic[0]).max()))
    length = 1.001 * float(np.sum(cast(np.ndarray, law.durations)))
    bound = (length * fastest / (2 * math.pi) * _GRID_PER_PERIOD
             + (_MIN_POINTS + 2) * law.n_segments + 1) * omega.size
    if bound < limit:
        return
    size = _grid_size(law, omega)
    if size > limit:
        periods = float(law.duration * omega.max() / (2 * math.pi))
        advice = f"more than {option}={limit}; raise {option} to wait for it{hint}"
        raise ParameterError(
            f"the maxima during the move need {size:.3g} grid values ({periods:.3g} mode "
            f"periods in the move, {omega.size} mode(s)), {advice}"
        )


def _check_states(law: Law, n_modes: int, limit: int, option: str) -> None:
    """Refuse an exact path of more than ``limit`` (mode, segment) states, before it is built."""
    states = n_modes * max(law.n_segments, 1)
    if states > limit:
        raise ParameterError(
            f"the exact path would hold {states:.3g} states ({n_modes} modes x "
            f"{law.n_segments} segments, about {states * _STATE_BYTES / 1e9:.3g} GB), more "
            f"than {option}={limit}; use fewer modes (tau or frequency values) or raise {option}"
        )


def vibration(
    law: Law,
    mode: FlexibleMode | TwoMassAxis,
    *,
    max_grid_points: int = DEFAULT_MAX_GRID_POINTS,
) -> Vibration:
    """Exact vibration of ``mode`` during and after ``law`` (metres).

    Parameters
    ----------
    law : Law
        The move.
    mode : FlexibleMode or TwoMassAxis
        The flexible mode (a two-mass axis stands for its mode).
    max_grid_points : int
        Bound on the search grid of the maxima during the move, about
        ``8 T_f f_n`` points (default :data:`DEFAULT_MAX_GRID_POINTS`, some ten
        seconds of work): a longer move is refused with the size it would take.
        Memory does not grow with it; raise it to wait longer.

    Returns
    -------
    Vibration
        ``residual`` (eqs. 4-5), ``during_motion`` and ``peak_error``.

    Notes
    -----
    Solves ``eps'' + 2 zeta omega eps' + omega^2 eps = x_ref''`` in closed form
    segment by segment (see the module notes). A zero-distance law gives zeros.
    """
    law = check_law(law)
    mode = mode_of(mode)
    if law.n_segments == 0:
        return Vibration(0.0, 0.0, 0.0)
    max_grid_points = check_integer("max_grid_points", max_grid_points, minimum=1)
    omega, zeta = np.array([mode.omega_n]), np.array([mode.damping_ratio])
    _check_grid(law, omega, max_grid_points, "max_grid_points")
    residual, during, peak = _exact(law, omega, zeta, True)
    return Vibration(float(residual[0]), float(during[0]), float(peak[0]))


def settling_time(
    residual: object, tolerance: float, frequency: object, damping_ratio: object
) -> np.ndarray:
    """Time after the move until the residual envelope stays within a tolerance.

    Parameters
    ----------
    residual : array_like
        Residual amplitudes ``R`` at the end of the move (m), >= 0.
    tolerance : float
        Position tolerance (m), > 0.
    frequency : array_like
        Natural frequencies of the modes (Hz), > 0, broadcast with ``residual``.
    damping_ratio : array_like
        Damping ratios in [0, 1), broadcast with ``residual``.

    Returns
    -------
    ndarray
        ``ln(R / tol) / (zeta omega)`` (s) where ``R > tol``, 0 elsewhere, and
        ``inf`` on an undamped mode whose residual exceeds the tolerance.

    Notes
    -----
    After the move the error is the free vibration ``R exp(-zeta omega t)``
    times a unit oscillation (eqs. 4-5); its envelope reaches ``tol`` at
    ``t = ln(R / tol) / (zeta omega)``.
    """
    r = np.asarray(check_nonnegative("residual", residual), dtype=float)
    tol = check_limit("tolerance", tolerance, scalar=True)
    f = np.asarray(check_limit("frequency", frequency), dtype=float)
    z = np.asarray(check_in_range("damping_ratio", damping_ratio, 0.0, 1.0), dtype=float)
    excess = np.log(np.maximum(r, tol) / tol)
    rate = z * 2.0 * math.pi * f
    with np.errstate(divide="ignore", invalid="ignore"):
        settle = np.where(excess > 0.0, excess / rate, 0.0)
    return np.where((excess > 0.0) & (rate == 0.0), np.inf, settle)


def residual_vibration(
    law: Law,
    frequency: object,
    damping_ratio: object = 0.0,
    *,
    max_states: int = DEFAULT_MAX_STATES,
) -> np.ndarray:
    """Residual vibration (m) of one law on many physical modes at once.

    Parameters
    ----------
    law : Law
        The move, as it is (not time-scaled).
    frequency : array_like
        Natural frequencies of the modes (Hz), finite and > 0.
    damping_ratio : array_like
        Damping ratios in [0, 1), broadcast with ``frequency``.
    max_states : int
        Bound on the modes times the law's segments held at once (default
        :data:`DEFAULT_MAX_STATES`, some two gigabytes): more is refused, with
        its size, before anything is allocated.

    Returns
    -------
    ndarray
        The envelope ``|q(T_f)| / omega_d`` of the free vibration after the move
        (eqs. 4-5), in metres, of the broadcast shape of the inputs (zeros for a
        law of zero distance).

    Notes
    -----
    The ``residual`` of :func:`vibration` for every ``(frequency,
    damping_ratio)`` pair in one vectorised pass of the exact path; the
    ``residual`` column of :func:`vibration_graph` is the same quantity at
    ``frequency = tau / T_f``, divided by ``|D|``.
    """
    law = check_law(law)
    f = np.asarray(check_limit("frequency", frequency), dtype=float)
    z = np.asarray(check_in_range("damping_ratio", damping_ratio, 0.0, 1.0), dtype=float)
    max_states = check_integer("max_states", max_states, minimum=1)
    try:
        f, z = np.broadcast_arrays(f, z)
    except ValueError:
        raise ParameterError(
            f"damping_ratio of shape {z.shape} does not broadcast against frequency of "
            f"shape {f.shape}"
        ) from None
    if law.n_segments == 0 or f.size == 0:
        return np.zeros(f.shape)
    _check_states(law, f.size, max_states, "max_states")
    return _exact(law, 2.0 * math.pi * f.ravel(), z.ravel(), False)[0].reshape(f.shape)


def damping_blocks(
    name: str, values: np.ndarray, damping_ratio: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``values`` and ``damping_ratio`` as paired flat arrays.

    Arrays that broadcast together are paired element by element (a number goes
    with every value); a 1-d ``damping_ratio`` whose length differs from a 1-d
    ``values`` gives one block of rows per damping ratio, in its order, each over
    every value (the paper's Fig. 11). Any other shapes are refused.
    """
    try:
        paired = np.broadcast_arrays(values, damping_ratio)
    except ValueError:
        if values.ndim != 1 or damping_ratio.ndim != 1:
            raise ParameterError(
                f"damping_ratio of shape {damping_ratio.shape} does not broadcast against "
                f"{name} of shape {values.shape}: give one damping ratio, one per {name} "
                f"value, or a 1-d array for one block of rows per damping ratio"
            ) from None
        paired = np.broadcast_arrays(values[None, :], damping_ratio[:, None])
    return paired[0].ravel(), paired[1].ravel()


def vibration_graph(
    law: Law,
    tau: object,
    damping_ratio: object = 0.0,
    *,
    residual_only: bool = False,
    max_grid_points: int = DEFAULT_MAX_GRID_POINTS,
    max_states: int = DEFAULT_MAX_STATES,
) -> pd.DataFrame:
    """Vibration graph of a law: its vibration against ``tau = T_f / T_n``.

    Parameters
    ----------
    law : Law
        The law; its shape is kept and it is time-scaled to each ``tau``
        (equivalently, the mode is tuned to ``omega_n = 2 pi tau / T_f``).
    tau : array_like
        Values of ``T_f / T_n``, non-empty, in the supported range 1e-15 to 1e15.
    damping_ratio : float or array_like
        Damping ratio(s) in [0, 1): one for every ``tau``, an array that
        broadcasts against ``tau`` (paired element by element), or a 1-d array of
        another length than ``tau``: one block of rows per damping ratio, each
        over every ``tau`` (the paper's Fig. 11).
    residual_only : bool
        Compute only the residual (much faster, and without the bound below).
    max_grid_points : int
        Bound on the search grid of the maxima during the move, summed over
        the rows (about ``8 tau`` points a row, see :func:`vibration`).
    max_states : int
        Bound on the rows times the law's segments held at once (see
        :func:`residual_vibration`); checked before anything is allocated.

    Returns
    -------
    pandas.DataFrame
        Columns ``tau``, ``damping_ratio``, ``residual``, and unless ``residual_only``,
        ``during_motion`` and ``peak_error``; all vibration values divided by
        ``|D|`` (dimensionless).

    Notes
    -----
    For bang-bang acceleration at ``zeta = 0``: ``residual = sinc^2(pi tau/2)``
    and ``during_motion <= 3/(pi tau)^2`` with equality at odd ``tau``
    (eqs. 7-9; see docs/theory.md, §3).
    """
    law = check_law(law)
    tau = np.asarray(check_limit("tau", tau), dtype=float)
    if tau.size == 0:
        raise ParameterError(f"tau must not be empty, got {tau!r}")
    zeta = np.asarray(check_in_range("damping_ratio", damping_ratio, 0.0, 1.0), dtype=float)
    residual_only = check_flag("residual_only", residual_only)
    max_grid_points = check_integer("max_grid_points", max_grid_points, minimum=1)
    max_states = check_integer("max_states", max_states, minimum=1)
    tau, zeta = damping_blocks("tau", tau, zeta)
    if law.n_segments == 0:
        raise ParameterError("law has zero duration: its vibration graph is undefined")
    _check_states(law, tau.size, max_states, "max_states")
    scale = abs(law.distance)
    omega = 2 * math.pi * tau / law.duration
    if not residual_only:
        _check_grid(law, omega, max_grid_points, "max_grid_points", ", or use residual_only=True")
    residual, during, peak = _exact(law, omega, zeta, not residual_only)
    # one float block, columns in place: a frame built from a dict of columns costs
    # several times the residual of a small graph
    columns = _GRAPH_COLUMNS[:3] if residual_only else _GRAPH_COLUMNS.copy()
    table = np.empty((tau.size, columns.size), order="F")
    table[:, 0] = tau
    table[:, 1] = zeta
    np.divide(residual, scale, out=table[:, 2])
    if not residual_only:
        np.divide(during, scale, out=table[:, 3])
        np.divide(peak, scale, out=table[:, 4])
    return pd.DataFrame(table, index=pd.RangeIndex(tau.size), columns=columns, copy=False)


def vibration_graphs(
    laws: Mapping[str, Law],
    tau: object,
    damping_ratio: object = 0.0,
    *,
    residual_only: bool = False,
    max_grid_points: int = DEFAULT_MAX_GRID_POINTS,
    max_states: int = DEFAULT_MAX_STATES,
) -> pd.DataFrame:
    """:func:`vibration_graph` of several laws, stacked with a ``law`` column."""
    check_instance("laws", laws, Mapping, "a mapping of names to laws")
    frames = [
        vibration_graph(
            law, tau, damping_ratio, residual_only=residual_only,
            max_grid_points=max_grid_points, max_states=max_states,
        ).assign(law=name)
        for name, law in laws.items()
    ]
    return pd.concat(frames, ignore_index=True)


def simulate(
    law: Law,
    system: FlexibleMode | TwoMassAxis,
    *,
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD,
    settle_periods: float = 10.0,
    max_samples: int = DEFAULT_MAX_SAMPLES,
) -> control.TimeResponseData:
    """The law sampled and passed through :func:`control.forced_response`.

    Parameters
    ----------
    law : Law
        The move.
    system : FlexibleMode or TwoMassAxis
        The axis; its ``x_ref -> (load_position, error)`` state-space model is
        simulated.
    samples_per_period : int
        Uniform grid points per mode period (default 200; see
        :data:`DEFAULT_SAMPLES_PER_PERIOD` for the discretisation error).
    settle_periods : float
        Length of the tail after the move, in mode periods, >= 0.
    max_samples : int
        Largest number of instants of the simulation grid (default
        :data:`DEFAULT_MAX_SAMPLES`, ten million): a longer grid is refused with
        the size it would take, before anything is allocated. Raise it to allow
        a larger simulation.

    Returns
    -------
    control.TimeResponseData
        Input ``x_ref`` (m), outputs ``load_position`` (m) and ``error`` (m);
        ``.to_pandas()`` gives a DataFrame with a ``time`` column.
    """
    law = check_law(law)
    mode = mode_of(system, "system")
    samples_per_period = check_integer("samples_per_period", samples_per_period, minimum=4)
    settle_periods = float(check_finite("settle_periods", settle_periods, scalar=True))
    if settle_periods < 0:
        raise ParameterError(f"settle_periods must be >= 0, got {settle_periods!r}")
    max_samples = check_integer("max_samples", max_samples, minimum=2)
    dt = mode.period / samples_per_period
    end = law.duration + settle_periods * mode.period
    needed = end / dt + 2.0
    if needed > max_samples:
        raise ParameterError(
            f"simulate needs {needed:.4g} samples ({end:.6g} s at {samples_per_period} samples "
            f"per {mode.period:.3g} s period, about {needed * 80 / 1e9:.3g} GB), more than "
            f"max_samples={max_samples}; raise max_samples to allow it, or use the exact "
            f"vibration()"
        )
    n = math.ceil(end / dt)
    if n * dt < end:  # the quotient rounded down: the grid must reach the end of the move
        n += 1
    timepts = np.arange(n + 1) * dt
    x_ref = law.evaluate(timepts)
    import control

    return control.forced_response(mode.load_ss, timepts, inputs=x_ref)


#: Outputs of :func:`response`.
RESPONSE_OUTPUTS = ("error", "load_position", "load_acceleration")


def response(
    law: Law, mode: FlexibleMode | TwoMassAxis, timepts: object, *, output: str = "error"
) -> np.ndarray:
    """The exact response of ``mode`` to ``law`` at arbitrary instants.

    Parameters
    ----------
    law : Law
        The move (at rest before 0, holding its final state from ``T_f`` on).
    mode : FlexibleMode or TwoMassAxis
        The flexible mode (a two-mass axis stands for its mode).
    timepts : array_like
        Instants (s), finite, any order and shape; before 0 the response is 0.
    output : {"error", "load_position", "load_acceleration"}
        ``eps`` (m), ``x_load = x_ref - eps`` (m) or ``x_load'' = x_ref'' - eps''``
        (m/s^2).

    Returns
    -------
    ndarray
        The output at ``timepts``, same shape.

    Notes
    -----
    ``eps'' + 2 zeta omega eps' + omega^2 eps = x_ref''`` (eq. 3) in closed form,
    segment by segment, as in :func:`vibration`: with the complex state ``q``,
    ``eps = Im(q)/omega_d`` and ``eps'' = Im(lambda^2 q)/omega_d + x_ref''``;
    after the move ``q(t) = q(T_f) exp(-lambda (t - T_f))``. Each instant is
    evaluated in the local time of its own segment.
    """
    law = check_law(law)
    mode = mode_of(mode)
    check_choice("output", output, RESPONSE_OUTPUTS)
    t = np.asarray(check_finite("timepts", timepts), dtype=float)
    flat = t.ravel()
    q = np.zeros(flat.size, dtype=complex)
    acc = np.zeros(flat.size)
    if law.n_segments:
        resp = _Response(law, np.array([mode.omega_n]), np.array([mode.damping_ratio]))
        seg = np.searchsorted(law.breaks, flat, side="right") - 1
        for i in range(law.n_segments):
            at = np.flatnonzero(seg == i)
            if at.size:
                u = np.minimum(flat[at] - law.breaks[i], resp.h[i])
                q[at] = _Points(resp, i, np.zeros(at.size, dtype=int)).state(u)
                acc[at] = resp.acceleration(i, u)
        after = seg >= law.n_segments
        q[after] = resp.end[0] * np.exp(-resp.lam[0] * (flat[after] - law.duration))
    lam = mode.damping_ratio * mode.omega_n - 1j * mode.omega_d
    if output == "error":
        out = q.imag / mode.omega_d
    else:
        eps_dd = (lam * lam * q).imag / mode.omega_d + acc
        if output == "load_acceleration":
            out = acc - eps_dd
        else:
            out = law.evaluate(flat) - q.imag / mode.omega_d
    return out.reshape(t.shape)
