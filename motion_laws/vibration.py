"""Vibration of a flexible mode driven by a motion law: exact and simulated.

The tracking error obeys ``eps'' + 2 zeta omega eps' + omega^2 eps = a(t)`` with
``a = x_ref''`` (NOTES.md, eq. 3). Two independent ways to the response:

* the **exact path** (:func:`vibration`, :func:`vibration_graph`): with
  ``lambda = zeta omega - j omega_d`` the complex state
  ``q(t) = int_0^t exp(-lambda (t - s)) a(s) ds`` satisfies ``q' = -lambda q + a``
  and ``eps = Im(q)/omega_d``. On each segment of the law the acceleration is a
  polynomial plus one harmonic, so ``q`` has a closed form there (a polynomial
  particular solution expanded in ``1/lambda``, plus ``exp(-lambda u)`` times
  the start value, plus the harmonic's convolution written with
  ``expm1(z)/z`` so that resonance needs no special case). Segment by
  segment, vectorised over many ``omega`` and ``zeta`` at once;
* **simulation** (:func:`simulate`): the law sampled on a uniform grid and
  passed through :func:`control.forced_response`.

Three measures, in metres (``vibration``) or divided by ``|D|``
(``vibration_graph``):

``residual``
    envelope of the free vibration at ``T_f``: ``|q(T_f)| / omega_d``
    (eqs. 4-5; equals ``sqrt(C1^2 + C2^2)`` of NOTES.md);
``during_motion``
    ``max_{0 <= t < T_f} |eps - a/omega^2|``: the error with the quasi-static
    deflection removed;
``peak_error``
    ``max_{0 <= t <= T_f} |eps|``: the tracking error a machine shows.

The maxima are found on a grid of at least 16 points per mode period, then
polished by Newton's method on the exact derivative, so they are exact to
rounding.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import control
import numpy as np
import pandas as pd

from ._validation import ParameterError, check_finite, check_in_range, check_positive
from .axis import FlexibleMode, TwoMassAxis
from .law import Law

__all__ = [
    "DEFAULT_SAMPLES_PER_PERIOD",
    "Vibration",
    "simulate",
    "vibration",
    "vibration_graph",
    "vibration_graphs",
]

#: Grid points per mode period for :func:`simulate`. ``forced_response``
#: interpolates the input linearly between samples and so underestimates the
#: residual by about ``3.3 / N^2`` (relative) at ``N`` points per period: 200
#: keeps that below 1e-4.
DEFAULT_SAMPLES_PER_PERIOD = 200

_GRID_PER_PERIOD = 16
_NEWTON_STEPS = 6
_CANDIDATES = 4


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
    h = np.diff(law.breaks)
    k = law.coeffs.shape[0]
    ascending = law.coeffs[::-1].T  # (m, k): power p in column p
    if k <= 2:
        poly = np.zeros((law.n_segments, 1))
    else:
        p = np.arange(2, k)
        poly = ascending[:, 2:] * (p * (p - 1))
    harmonic = None
    if law.harmonic is not None:
        w, hc, hs = law.harmonic
        harmonic = np.stack([w, -w * w * hc, -w * w * hs])
    return h, poly, harmonic


def _phi(z: np.ndarray) -> np.ndarray:
    """``(exp(z) - 1) / z``, 1 at 0, without cancellation."""
    zero = z == 0
    safe = np.where(zero, 1.0, z)
    return np.where(zero, 1.0, np.expm1(safe) / safe)


class _Response:
    """The exact error response of a flat batch of modes to one law.

    ``omega`` and ``zeta`` are 1-d arrays of the same length ``n``; member ``c``
    of the batch is the mode ``(omega[c], zeta[c])``.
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
        self.starts = np.zeros((m, n), dtype=complex)
        cols = np.arange(n)
        q = np.zeros(n, dtype=complex)
        for i in range(m):
            self.starts[i] = q
            q = self.q(np.full(n, i), np.full(n, self.h[i]), cols)
        self.end = q

    def q(self, seg: np.ndarray, u: np.ndarray, col: np.ndarray) -> np.ndarray:
        """The complex state at local time ``u`` of segment ``seg``, batch member ``col``."""
        lam = self.lam[col]
        r = self.r[seg, :, col]  # (..., k)
        rp = np.zeros(u.shape, dtype=complex)
        for j in range(r.shape[-1] - 1, -1, -1):
            rp = rp * u + r[..., j]
        decay = np.exp(-lam * u)
        value = decay * (self.starts[seg, col] - r[..., 0]) + rp
        if self.harm is not None:
            w, ac, as_ = self.harm[:, seg]
            f = 0.5 * (ac - 1j * as_)  # a_h = f exp(jwu) + conj(f) exp(-jwu)
            value = value + decay * u * (
                f * _phi((lam + 1j * w) * u) + np.conj(f) * _phi((lam - 1j * w) * u)
            )
        return value

    def acceleration(self, seg: np.ndarray, u: np.ndarray, order: int = 0) -> np.ndarray:
        """Derivative ``order`` (0..2) of the law's acceleration on segment ``seg``."""
        poly = self.poly[seg]  # (..., k)
        value = np.zeros(u.shape)
        for j in range(poly.shape[-1] - 1, order - 1, -1):
            value = value * u + poly[..., j] * math.perm(j, order)
        if self.harm is not None:
            w, ac, as_ = self.harm[:, seg]
            c, s = np.cos(w * u), np.sin(w * u)
            c, s = ((c, s), (-s, c), (-c, -s))[order]
            value = value + w**order * (ac * c + as_ * s)
        return value

    def measure(
        self, seg: np.ndarray, u: np.ndarray, col: np.ndarray, quasi_static: bool
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``y`` and its first two time derivatives, ``y = eps - [a/omega^2]``.

        With ``q' = -lambda q + a`` and ``q'' = lambda^2 q - lambda a + a'``:
        ``eps = Im q / omega_d``, ``eps' = Im(-lambda q)/omega_d``,
        ``eps'' = Im(lambda^2 q)/omega_d + a``.
        """
        q = self.q(seg, u, col)
        lam, wd = self.lam[col], self.omega_d[col]
        a = self.acceleration(seg, u)
        y = q.imag / wd
        dy = (-lam * q).imag / wd
        d2y = (lam * lam * q).imag / wd + a
        if quasi_static:
            w2 = self.omega[col] ** 2
            y = y - a / w2
            dy = dy - self.acceleration(seg, u, 1) / w2
            d2y = d2y - self.acceleration(seg, u, 2) / w2
        return y, dy, d2y

    def peaks(self) -> tuple[np.ndarray, np.ndarray]:
        """``(during_motion, peak_error)``: ``max |eps - a/omega^2|`` and ``max |eps|``.

        One grid of at least ``_GRID_PER_PERIOD`` points per period (segment ends
        included, so one-sided limits at jumps of ``a`` count) serves both; the
        largest local maxima of each are then polished by Newton's method on
        ``y' = 0`` within their segment.
        """
        n = self.omega.size
        w_max = float(self.omega.max())
        counts = np.maximum(
            2, np.ceil(self.h * w_max / (2 * math.pi) * _GRID_PER_PERIOD).astype(int)
        ) + 1
        seg = np.repeat(np.arange(self.h.size), counts)
        u = np.concatenate([np.linspace(0.0, h, c) for h, c in zip(self.h, counts, strict=True)])
        cols = np.arange(n)[:, None]
        eps = self.q(seg[None, :], u[None, :], cols).imag / self.omega_d[:, None]
        deflection = self.acceleration(seg, u)[None, :] / (self.omega**2)[:, None]
        return (
            self._polish(np.abs(eps - deflection), seg, u, quasi_static=True),
            self._polish(np.abs(eps), seg, u, quasi_static=False),
        )

    def _polish(
        self, ay: np.ndarray, seg: np.ndarray, u: np.ndarray, *, quasi_static: bool
    ) -> np.ndarray:
        """Row-wise max of the grid values ``ay``, refined at the best local maxima."""
        best = ay.max(axis=1)
        interior = np.zeros_like(ay, dtype=bool)
        interior[:, 1:-1] = (ay[:, 1:-1] >= ay[:, :-2]) & (ay[:, 1:-1] >= ay[:, 2:])
        score = np.where(interior, ay, -1.0)
        top = np.argpartition(score, -_CANDIDATES, axis=1)[:, -_CANDIDATES:] if (
            score.shape[1] > _CANDIDATES
        ) else np.broadcast_to(np.arange(score.shape[1]), score.shape)
        valid = np.take_along_axis(score, top, axis=1) >= 0
        cs = np.broadcast_to(np.arange(ay.shape[0])[:, None], top.shape)
        sg, uu = seg[top], u[top]
        hh = self.h[sg]
        for _ in range(_NEWTON_STEPS):
            _, dy, d2y = self.measure(sg, uu, cs, quasi_static)
            with np.errstate(divide="ignore", invalid="ignore"):
                step = np.where(d2y != 0, dy / d2y, 0.0)
            uu = np.clip(uu - step, 0.0, hh)
        yv, _, _ = self.measure(sg, uu, cs, quasi_static)
        return np.maximum(best, np.where(valid, np.abs(yv), 0.0).max(axis=1))

    @property
    def residual(self) -> np.ndarray:
        """Envelope of the free vibration at ``T_f``: ``|q(T_f)| / omega_d``."""
        return np.abs(self.end) / self.omega_d


def _check_law(law: object) -> Law:
    if not isinstance(law, Law):
        raise ParameterError(f"law must be a motion_laws.Law, got {type(law).__name__}")
    return law


def _mode_of(system: FlexibleMode | TwoMassAxis) -> FlexibleMode:
    if isinstance(system, FlexibleMode):
        return system
    if isinstance(system, TwoMassAxis):
        return system.mode
    raise ParameterError(
        f"mode must be a FlexibleMode or a TwoMassAxis, got {type(system).__name__}"
    )


def vibration(law: Law, mode: FlexibleMode | TwoMassAxis) -> Vibration:
    """Exact vibration of ``mode`` during and after ``law`` (metres).

    Parameters
    ----------
    law : Law
        The move.
    mode : FlexibleMode or TwoMassAxis
        The flexible mode (a two-mass axis stands for its mode).

    Returns
    -------
    Vibration
        ``residual`` (eqs. 4-5), ``during_motion`` and ``peak_error``.

    Notes
    -----
    Solves ``eps'' + 2 zeta omega eps' + omega^2 eps = x_ref''`` in closed form
    segment by segment (see the module notes). A zero-distance law gives zeros.
    """
    law = _check_law(law)
    mode = _mode_of(mode)
    if law.n_segments == 0:
        return Vibration(0.0, 0.0, 0.0)
    resp = _Response(law, np.array([mode.omega_n]), np.array([mode.zeta]))
    during, peak = resp.peaks()
    return Vibration(float(resp.residual[0]), float(during[0]), float(peak[0]))


def vibration_graph(
    law: Law, tau: object, zeta: object = 0.0, *, residual_only: bool = False
) -> pd.DataFrame:
    """Vibration graph of a law: its vibration against ``tau = T_f / T_n``.

    Parameters
    ----------
    law : Law
        The law; its shape is kept and it is time-scaled to each ``tau``
        (equivalently, the mode is tuned to ``omega_n = 2 pi tau / T_f``).
    tau : array_like
        Values of ``T_f / T_n``, finite and > 0, non-empty.
    zeta : float or array_like
        Damping ratio(s) in [0, 1), broadcast against ``tau``.
    residual_only : bool
        Compute only the residual (much faster).

    Returns
    -------
    pandas.DataFrame
        Columns ``tau``, ``zeta``, ``residual``, and unless ``residual_only``,
        ``during_motion`` and ``peak_error``; all vibration values divided by
        ``|D|`` (dimensionless).

    Notes
    -----
    For bang-bang acceleration at ``zeta = 0``: ``residual = sinc^2(pi tau/2)``
    and ``during_motion <= 3/(pi tau)^2`` with equality at odd ``tau``
    (eqs. 7-9, NOTES.md).
    """
    law = _check_law(law)
    tau = np.asarray(check_positive("tau", tau), dtype=float)
    if tau.size == 0:
        raise ParameterError("tau must not be empty")
    zeta = np.asarray(check_in_range("zeta", zeta, 0.0, 1.0), dtype=float)
    tau, zeta = (a.ravel() for a in np.broadcast_arrays(tau, zeta))
    if law.n_segments == 0:
        raise ParameterError("law has zero duration: its vibration graph is undefined")
    scale = abs(law.distance)
    resp = _Response(law, 2 * math.pi * tau / law.duration, zeta)
    data = {"tau": tau, "zeta": zeta, "residual": resp.residual / scale}
    if not residual_only:
        during, peak = resp.peaks()
        data["during_motion"] = during / scale
        data["peak_error"] = peak / scale
    return pd.DataFrame(data)


def vibration_graphs(
    laws: Mapping[str, Law], tau: object, zeta: object = 0.0, *, residual_only: bool = False
) -> pd.DataFrame:
    """:func:`vibration_graph` of several laws, stacked with a ``law`` column."""
    frames = [
        vibration_graph(law, tau, zeta, residual_only=residual_only).assign(law=name)
        for name, law in laws.items()
    ]
    return pd.concat(frames, ignore_index=True)


def simulate(
    law: Law,
    system: FlexibleMode | TwoMassAxis,
    *,
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD,
    settle_periods: float = 10.0,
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

    Returns
    -------
    control.TimeResponseData
        Input ``x_ref`` (m), outputs ``load_position`` (m) and ``error`` (m);
        ``.to_pandas()`` gives a DataFrame with a ``time`` column.
    """
    law = _check_law(law)
    mode = _mode_of(system)
    if isinstance(samples_per_period, bool) or not isinstance(samples_per_period, int) or (
        samples_per_period < 4
    ):
        raise ParameterError(
            f"samples_per_period must be an integer >= 4, got {samples_per_period!r}"
        )
    settle_periods = float(check_finite("settle_periods", settle_periods))
    if settle_periods < 0:
        raise ParameterError(f"settle_periods must be >= 0, got {settle_periods!r}")
    dt = mode.period / samples_per_period
    n = math.ceil((law.duration + settle_periods * mode.period) / dt)
    timepts = np.arange(n + 1) * dt
    x_ref = law.evaluate(timepts)
    sys = system.error_ss if isinstance(system, TwoMassAxis) else system.load_ss
    return control.forced_response(sys, timepts, inputs=x_ref)
