"""Setpoint streams: what a drive receives, the law it runs from them, and their files."""

from __future__ import annotations

import errno
import json
import math
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .._validation import ParameterError, check_choice, check_finite, check_positive
from ..axis import FlexibleMode
from ..bench import BENCH, TestBench
from ..law import Law
from ..laws import LAWS
from ._checks import check_cycle, check_cycle_against, check_exported_law, exact_residual

_INTERPOLATIONS = ("hold", "linear", "cubic")


def executed_law(
    positions: object,
    cycle: float,
    *,
    velocities: object = None,
    interpolation: str = "linear",
    name: str = "stream",
) -> Law:
    """The law a drive runs from a stream of setpoints, one every ``cycle``.

    Parameters
    ----------
    positions : array_like
        Position setpoints (m) at ``0, T_s, 2 T_s, ...``; finite, the first 0
        (the move starts at rest at the origin); the last is held afterwards.
    cycle : float
        Servo cycle ``T_s`` (s), > 0.
    velocities : array_like, optional
        Velocity setpoints (m/s), same length; required for ``"cubic"``.
    interpolation : {"hold", "linear", "cubic"}
        ``"hold"``: the position jumps to each setpoint and stays (zero-order
        hold); ``"linear"``: straight lines between setpoints; ``"cubic"``: on
        each cycle the cubic Hermite polynomial through both ends' positions and
        velocities (position-velocity-time interpolation, C1).
    name : str
        Name of the law.

    Returns
    -------
    Law
        One segment per cycle, lasting ``(n - 1) T_s``; it passes through every
        setpoint exactly. Its position (hold) or velocity (linear) jumps where
        the drive's does.

    Notes
    -----
    On cycle ``k`` (local time ``u``, ``d = x_(k+1) - x_k``): hold ``x_k``;
    linear ``x_k + d u / T_s``; cubic
    ``x_k + v_k u + (3 d / T_s - 2 v_k - v_(k+1)) u^2 / T_s
    + (v_k + v_(k+1) - 2 d / T_s) u^3 / T_s^2``.
    """
    cycle = check_cycle(cycle)
    check_choice("interpolation", interpolation, _INTERPOLATIONS)
    x = np.asarray(check_finite("positions", positions), dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ParameterError(f"positions must be a 1-d array of at least 2 setpoints, got {x!r}")
    if x[0] != 0.0:
        raise ParameterError(
            f"positions[0] must be 0 (a move starts at rest at the origin), got {float(x[0])!r}"
        )
    m = x.size - 1
    d = np.diff(x)
    if interpolation == "hold":
        coeffs = x[None, :-1]
    elif interpolation == "linear":
        coeffs = np.stack([d / cycle, x[:-1]])
    else:
        if velocities is None:
            raise ParameterError("velocities must be given for interpolation 'cubic'")
        v = np.asarray(check_finite("velocities", velocities), dtype=float)
        if v.shape != x.shape:
            raise ParameterError(
                f"velocities must have the shape of positions {x.shape}, got {v.shape}"
            )
        slope = d / cycle
        c2 = (3.0 * slope - 2.0 * v[:-1] - v[1:]) / cycle
        c3 = (v[:-1] + v[1:] - 2.0 * slope) / cycle**2
        coeffs = np.stack([c3, c2, v[:-1], x[:-1]])
    breaks = np.arange(m + 1) * cycle
    return Law(name, breaks, coeffs, float(x[-1]), {"cycle": cycle}, None, np.full(m, cycle))


@dataclass(frozen=True, eq=False)
class Setpoints:
    """The setpoint stream of a law at a servo cycle, and the law a drive runs from it.

    Attributes
    ----------
    time : ndarray
        Setpoint instants in the law's time (s): ``start + k T_s``, preceded by
        ``start - T_s`` (at rest) when ``start > 0``, up to the first instant at
        or after ``T_f``.
    position, velocity, acceleration : ndarray
        The law at those instants (m, m/s, m/s^2).
    cycle : float
        Servo cycle (s).
    interpolation : str
        ``"hold"``, ``"linear"`` or ``"cubic"``.
    law : Law
        The sampled law.
    executed : Law
        :func:`executed_law` of the stream; its time 0 is ``time[0]``.
    """

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    cycle: float
    interpolation: str
    law: Law
    executed: Law

    def to_pandas(self) -> pd.DataFrame:
        """Columns ``time`` (s), ``position`` (m), ``velocity`` (m/s), ``acceleration`` (m/s^2)."""
        return pd.DataFrame({"time": self.time, "position": self.position,
                             "velocity": self.velocity, "acceleration": self.acceleration})

    def residual(self, mode: FlexibleMode) -> float:
        """Residual vibration (m) of ``mode`` after the executed law (:func:`stream_residual`)."""
        return stream_residual(self.position, self.cycle, mode, interpolation=self.interpolation,
                               velocities=self.velocity)

    @property
    def metadata(self) -> dict[str, object]:
        """What a file of the stream records (see :func:`write_stream`)."""
        from .. import __version__

        return {
            "law": self.law.name,
            "distance": self.law.distance,
            "duration": self.law.duration,
            "limits": {k: (None if math.isinf(v) else v) for k, v in self.law.limits.items()},
            "cycle": self.cycle,
            "interpolation": self.interpolation,
            "start": float(self.time[1] if self.time[0] < 0 else self.time[0]),
            "samples": int(self.time.size),
            "columns": {"time": "s", "position": "m", "velocity": "m/s",
                        "acceleration": "m/s^2"},
            "motion_laws_version": __version__,
        }


def setpoints(
    law: Law, cycle: float, *, interpolation: str = "linear", start: float = 0.0
) -> Setpoints:
    """The stream of setpoints a drive receives for ``law``, one every ``cycle``.

    Parameters
    ----------
    law : Law
        The move.
    cycle : float
        Servo cycle ``T_s`` (s), > 0 and not longer than the move.
    interpolation : {"hold", "linear", "cubic"}
        How the drive interpolates between setpoints (see :func:`executed_law`).
    start : float
        Instant of the first setpoint on the law's time axis (s), in
        ``[0, cycle)``: the phase of the servo clock against the move.

    Returns
    -------
    Setpoints
        ``to_pandas()`` gives the stream; ``.executed`` is the law the drive
        runs from it, so ``vibration(stream.executed, mode)`` is its real residual.

    Notes
    -----
    A drive that interpolates between the last two setpoints it received runs
    the executed law one cycle late; a delay does not change the vibration.
    """
    law = check_exported_law(law)
    cycle = check_cycle(cycle)
    check_choice("interpolation", interpolation, _INTERPOLATIONS)
    check_cycle_against(law, cycle)
    start = float(check_finite("start", start))
    if not 0.0 <= start < cycle:
        raise ParameterError(f"start must be in [0, cycle) = [0, {cycle!r}), got {start!r}")
    count = math.ceil((law.duration - start) / cycle)
    while start + count * cycle < law.duration:
        count += 1
    k = np.arange(-1 if start > 0 else 0, count + 1)
    time = start + k * cycle
    values = law.evaluate_orders(time, (0, 1, 2))
    positions = values[0]
    positions[0] = 0.0  # at rest: exactly the origin
    executed = executed_law(positions, cycle, velocities=values[1], interpolation=interpolation,
                            name=f"{law.name}@{interpolation}")
    return Setpoints(time, positions, values[1], values[2], cycle, interpolation, law, executed)


def _moments(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``E_j(z) = int_0^1 v^j e^(-z v) dv`` for ``j = 0, 1``, without cancellation.

    The series ``sum_n (-z)^n / (n! (n + j + 1))`` where ``|z| < 1/2`` (20 terms
    reach the rounding), else ``E_0 = -expm1(-z)/z`` and ``E_1 = (E_0 - e^(-z))/z``.
    """
    small = np.abs(z) < 0.5
    safe = np.where(small, 1.0, z)
    e0 = -np.expm1(-safe) / safe
    e1 = (e0 - np.exp(-safe)) / safe
    series0 = np.zeros(z.shape, dtype=complex)
    series1 = np.zeros(z.shape, dtype=complex)
    term = np.ones(z.shape, dtype=complex)
    for n in range(20):
        series0 += term / (n + 1)
        series1 += term / (n + 2)
        term = term * (-z) / (n + 1)
    return np.where(small, series0, e0), np.where(small, series1, e1)


def stream_residual(
    positions: object,
    cycle: float,
    mode: FlexibleMode,
    *,
    interpolation: str = "linear",
    velocities: object = None,
) -> float:
    """Residual vibration (m) of a mode after the law a drive runs from a stream.

    Parameters
    ----------
    positions : array_like
        Position setpoints (m), as for :func:`executed_law`.
    cycle : float
        Servo cycle (s).
    mode : FlexibleMode
        The mode.
    interpolation : {"hold", "linear", "cubic"}
        The drive's interpolation.
    velocities : array_like, optional
        Velocity setpoints, for ``"cubic"``.

    Returns
    -------
    float
        ``|q(t_end)| / omega_d``, ``q(t_end) = e^(p t_end) A(p)`` at the pole
        ``p = -zeta omega_n + j omega_d``, ``A`` the Laplace transform of the
        executed acceleration and ``t_end`` the last setpoint's instant.

    Notes
    -----
    One sum over the stream, every exponential referred to ``t_end`` (so none
    overflows): hold puts ``(x_k - x_(k-1)) delta'`` at ``t_k``, so
    ``q = p sum (x_k - x_(k-1)) e^(p (t_end - t_k))``; linear puts
    ``(s_k - s_(k-1)) delta`` (``s_k`` the slope of cycle ``k``, 0 before and
    after), ``q = sum (s_k - s_(k-1)) e^(p (t_end - t_k))``; cubic has the
    acceleration ``a_k + (a'_k - a_k) u / T_s`` on cycle ``k`` (``a_k``, ``a'_k``
    its values at both ends), so
    ``q = T_s sum e^(p (t_end - t_k)) (a_k E_0(p T_s) + (a'_k - a_k) E_1(p T_s))``
    with ``E_j(z) = int_0^1 v^j e^(-z v) dv``, plus the steps of the velocity at
    both ends (``v_0`` and ``-v_last``). This is independent of the exact path
    (:func:`motion_laws.vibration.residual_vibration`), and agrees with it.
    """
    if not isinstance(mode, FlexibleMode):
        raise ParameterError(f"mode must be a FlexibleMode, got {type(mode).__name__}")
    law = executed_law(positions, cycle, velocities=velocities, interpolation=interpolation)
    x = np.asarray(positions, dtype=float)
    t = np.arange(x.size) * cycle
    p = complex(mode.poles[0])
    to_end = np.exp(p * (t[-1] - t))
    if interpolation == "hold":
        q = p * np.sum(np.diff(x) * to_end[1:])
    elif interpolation == "linear":
        slopes = np.concatenate([[0.0], np.diff(x) / cycle, [0.0]])
        q = np.sum(np.diff(slopes) * to_end)
    else:
        c3, c2 = law.coeffs[0], law.coeffs[1]
        start = 2.0 * c2
        end = 2.0 * c2 + 6.0 * c3 * cycle
        e0, e1 = _moments(np.array([p * cycle]))
        q = cycle * np.sum(to_end[:-1] * (start * e0[0] + (end - start) * e1[0]))
        v = np.asarray(velocities, dtype=float)
        q += v[0] * to_end[0] - v[-1]
    return float(abs(q) / mode.omega_d)


def _bench_candidates(bench: TestBench) -> dict[str, Law]:
    from ..tuning import tuned_jerk_limited, tuned_snap_limited

    pool = bench.limits(velocity=True)
    laws = {name: spec.build(bench.distance, **pool) for name, spec in LAWS.items()}
    laws["tuned_jerk_limited"] = tuned_jerk_limited(bench.distance, bench.mode, a_max=bench.a_max,
                                                    v_max=bench.v_max)
    laws["tuned_snap_limited"] = tuned_snap_limited(bench.distance, bench.mode, a_max=bench.a_max,
                                                    v_max=bench.v_max)
    return laws


def stream_residuals(
    bench: TestBench = BENCH,
    *,
    rates: Sequence[float] = (1000.0, 4000.0, 8000.0),
    interpolations: Sequence[str] = ("hold", "linear"),
) -> pd.DataFrame:
    """The residual of every bench law, continuous and streamed at servo rates.

    Parameters
    ----------
    bench : TestBench
        The case study (default the paper's bench: 12.1 Hz, 20 m/s^2,
        100 m/min, 200 mm); every registry law with its limits and the two
        tuned laws.
    rates : sequence of float
        Servo rates (Hz); the cycle is ``1 / rate``.
    interpolations : sequence of str
        Drive interpolations (``"hold"``, ``"linear"``, ``"cubic"``).

    Returns
    -------
    pandas.DataFrame
        ``law``, ``interpolation`` (``"continuous"`` for the law itself),
        ``rate`` (Hz, NaN for the law itself), ``cycle`` (s, 0 for the law
        itself), ``residual`` (m) and ``residual_relative`` (residual / distance).
    """
    if not isinstance(bench, TestBench):
        raise ParameterError(f"bench must be a TestBench, got {type(bench).__name__}")
    for interpolation in interpolations:
        check_choice("interpolation", interpolation, _INTERPOLATIONS)
    rates = [float(check_positive("rates", r)) for r in rates]
    mode = bench.mode
    rows = []
    for name, law in _bench_candidates(bench).items():
        residual = exact_residual(law, mode)
        rows.append({"law": name, "interpolation": "continuous", "rate": math.nan, "cycle": 0.0,
                     "residual": residual})
        for rate in rates:
            for interpolation in interpolations:
                stream = setpoints(law, 1.0 / rate, interpolation=interpolation)
                rows.append({"law": name, "interpolation": interpolation, "rate": rate,
                             "cycle": 1.0 / rate, "residual": stream.residual(mode)})
    table = pd.DataFrame(rows)
    table["residual_relative"] = table["residual"] / bench.distance
    return table



# --------------------------------------------------------------------------- files
_FORMATS = ("csv", "npy")


def _atomic_write(path: Path, write: object) -> None:
    """Write through a temporary file beside ``path``; an error names ``path``, not it."""
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "it is a directory; give a file name", str(path))
    try:
        handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as error:
        raise OSError(error.errno, error.strerror, str(path)) from None
    try:
        with os.fdopen(handle, "wb") as out:
            write(out)  # type: ignore[operator]
        try:
            os.replace(tmp, path)
        except OSError as error:
            raise OSError(error.errno, error.strerror, str(path)) from None
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


#: Limits that hold a length per time^k (scaled by ``write_stream(units="mm")``).
_LENGTH_LIMITS = ("v_max", "a_max", "j_max", "s_max")


def write_stream(stream: Setpoints, path: str | os.PathLike[str], *,
                 format: str | None = None, units: str = "m") -> Path:
    """Write a stream as CSV or NumPy ``.npy``, with a JSON sidecar of its metadata.

    Parameters
    ----------
    stream : Setpoints
        The stream.
    path : path-like
        The file; its directory must exist.
    format : {"csv", "npy"}, optional
        Default from the suffix of ``path``.
    units : {"m", "mm"}
        Length unit of the file: positions, velocities and accelerations in
        m, m/s, m/s^2 (default) or mm, mm/s, mm/s^2; the sidecar's
        ``distance``, ``limits`` and ``columns`` are in the same unit and its
        ``units`` says which.

    Returns
    -------
    pathlib.Path
        The file written; the metadata (law, distance, limits, cycle,
        interpolation, start, columns and units, toolbox version) is in
        ``<path>.json``.

    Notes
    -----
    CSV: a header ``time,position,velocity,acceleration`` and one row per
    setpoint with 17 significant digits. ``.npy``: a float64 array of shape
    ``(n, 4)`` in that column order. Each file is written to a temporary file
    in the same directory and moved into place with :func:`os.replace`, so a
    reader never sees half a file.
    """
    if not isinstance(stream, Setpoints):
        raise ParameterError(f"stream must be a Setpoints, got {type(stream).__name__}")
    path = Path(path)
    if format is None:
        format = path.suffix.lstrip(".").lower()
    check_choice("format", format, _FORMATS)
    check_choice("units", units, ("m", "mm"))
    if not path.parent.is_dir():
        raise ParameterError(f"path's directory must exist, got {str(path.parent)!r}")
    table = stream.to_pandas()
    metadata = dict(stream.metadata)
    if units == "mm":
        lengths = ["position", "velocity", "acceleration"]
        table[lengths] = table[lengths] * 1e3
        metadata["distance"] = 1e3 * float(metadata["distance"])  # type: ignore[arg-type]
        metadata["limits"] = {  # the limits of a length's derivatives; a cycle is a time
            k: None if math.isinf(v) else (1e3 * v if k in _LENGTH_LIMITS else v)
            for k, v in stream.law.limits.items()
        }
        metadata["columns"] = {"time": "s", "position": "mm", "velocity": "mm/s",
                               "acceleration": "mm/s^2"}
    if format == "csv":
        data = table.to_csv(index=False, float_format="%.17g", lineterminator="\n").encode()
        _atomic_write(path, lambda out: out.write(data))
    else:
        array = table.to_numpy(dtype=float)
        _atomic_write(path, lambda out: np.save(out, array, allow_pickle=False))
    meta = json.dumps({**metadata, "format": format, "units": units}, indent=2).encode()
    _atomic_write(path.with_name(path.name + ".json"), lambda out: out.write(meta))
    return path


def read_stream(path: str | os.PathLike[str]) -> tuple[pd.DataFrame, dict[str, object]]:
    """Read a stream written by :func:`write_stream`: its table and its metadata."""
    path = Path(path)
    meta_path = path.with_name(path.name + ".json")
    if not path.is_file() or not meta_path.is_file():
        raise ParameterError(
            f"path must be a stream file with its .json sidecar, got {str(path)!r}"
        )
    meta = json.loads(meta_path.read_text())
    columns = list(meta["columns"])
    if meta.get("format") == "npy":
        table = pd.DataFrame(np.load(path, allow_pickle=False), columns=columns)
    else:
        table = pd.read_csv(path, dtype=float)
    return table, meta
