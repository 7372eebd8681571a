"""The ranking tables: the plain rule against the tuned laws, robustness, the recommendation."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from .._validation import (
    ParameterError,
    ParameterTypeError,
    as_float_array,
    check_distance,
    check_in_range,
    check_instance,
    check_limit,
    check_positive,
)
from ..axis import FlexibleMode
from ..identify import Identification
from ..law import Law
from ..laws import LAWS, REFERENCE_LAW, jerk_limited
from ..shapers import SHAPERS
from ..vibration import damping_blocks, residual_vibration, settling_time
from ._batch import candidate_columns
from .convolution import shape
from .tuned import (
    check_mode,
    check_move_distance,
    paper_limits,
    tuned_jerk_limited,
    tuned_snap_limited,
)

__all__ = [
    "ROBUST_DAMPING_FACTORS",
    "ROBUST_FREQUENCY_UNCERTAINTY",
    "TUNED_AND_PLAIN",
    "candidate_laws",
    "law_robustness_map",
    "optimal_candidates",
    "recommend",
    "robust_damping_range",
    "tuning_comparison",
]

#: The candidates of the tuning tables: the tuned laws and the paper's plain rule.
TUNED_AND_PLAIN = ("tuned_jerk_limited", "tuned_snap_limited", "jerk_limited", "snap_limited")


def _sequence(name: str, values: object) -> list:
    """A 1-d sequence (list, tuple, array) as a list; anything else is refused."""
    if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
        raise ParameterTypeError(f"{name} must be a sequence of numbers, got {values!r}")
    return list(values)


def tuning_comparison(
    distances: Sequence[float],
    frequency: float,
    *,
    a_max: float,
    v_max: float | None = None,
    damping_ratios: Sequence[float] = (0.0, 0.05, 0.1),
) -> pd.DataFrame:
    """The paper's plain rule against the tuned laws, on short and long moves.

    Parameters
    ----------
    distances : sequence of float
        Move distances (m).
    frequency : float
        Mode frequency (Hz).
    a_max, v_max : float
        Limits.
    damping_ratios : sequence of float
        Mode damping ratios to compare at (the tuned laws are designed for each).

    Returns
    -------
    pandas.DataFrame
        ``distance`` (m), ``damping_ratio``, ``rule`` (``"plain_jerk"``: ``J = A/T_n``;
        ``"plain_snap"``: ``J = A/T_n, S = J/T_n``; ``"tuned_jerk"``,
        ``"tuned_snap"``), ``duration`` (s), ``peak_acceleration`` (m/s^2), ``residual`` (m)
        and ``residual_relative`` (residual / distance).
    """
    frequency = check_limit("frequency", frequency, scalar=True)
    a_max = check_limit("a_max", a_max, scalar=True)
    distances = [
        check_limit(f"distances[{i}]", d, scalar=True)
        for i, d in enumerate(_sequence("distances", distances))
    ]
    damping_ratios = [
        check_in_range(f"damping_ratios[{i}]", z, 0.0, 1.0, scalar=True)
        for i, z in enumerate(_sequence("damping_ratios", damping_ratios))
    ]
    j, s = paper_limits(a_max, frequency)  # refused here if out of the supported range
    rows = []
    for distance in distances:
        for damping_ratio in damping_ratios:
            mode = FlexibleMode(frequency, damping_ratio)
            laws = {
                "plain_jerk": jerk_limited(distance, a_max=a_max, j_max=j, v_max=v_max),
                "plain_snap": LAWS["snap_limited"].function(
                    distance, a_max=a_max, j_max=j, s_max=s, v_max=v_max
                ),
                "tuned_jerk": tuned_jerk_limited(distance, mode, a_max=a_max, v_max=v_max),
                "tuned_snap": tuned_snap_limited(distance, mode, a_max=a_max, v_max=v_max),
            }
            for rule, law in laws.items():
                residual = float(residual_vibration(law, np.array([frequency]), damping_ratio)[0])
                rows.append(
                    {
                        "distance": distance,
                        "damping_ratio": float(damping_ratio),
                        "rule": rule,
                        "duration": law.duration,
                        "peak_acceleration": law.peaks.acceleration,
                        "residual": residual,
                        "residual_relative": residual / distance,
                    }
                )
    return pd.DataFrame(rows)


def law_robustness_map(
    laws: Mapping[str, Law],
    frequency: float,
    frequency_ratio: object,
    damping_ratio: object = 0.0,
) -> pd.DataFrame:
    """Residual of each law when the actual mode differs from the design one.

    Parameters
    ----------
    laws : mapping of str to Law
        The laws (for example tuned at ``frequency``).
    frequency : float
        Design frequency (Hz).
    frequency_ratio : array_like
        Actual over design frequency, > 0.
    damping_ratio : array_like
        Actual damping ratio(s) in [0, 1): one for every ratio, an array that
        broadcasts against ``frequency_ratio`` (paired element by element), or a
        1-d array of another length: one block of rows per damping ratio.

    Returns
    -------
    pandas.DataFrame
        ``law``, ``frequency_ratio``, ``damping_ratio``, ``residual`` (m) and
        ``residual_relative`` (residual / |D|).
    """
    check_instance("laws", laws, Mapping, "a mapping of names to laws")
    frequency = check_limit("frequency", frequency, scalar=True)
    ratio = np.asarray(check_limit("frequency_ratio", frequency_ratio), dtype=float)
    zeta = np.asarray(check_in_range("damping_ratio", damping_ratio, 0.0, 1.0), dtype=float)
    ratio, zeta = damping_blocks("frequency_ratio", ratio, zeta)
    frames = []
    for name, law in laws.items():
        if not isinstance(law, Law):
            raise ParameterError(f"laws[{name!r}] must be a motion_laws.Law, got {law!r}")
        if law.distance == 0.0:
            raise ParameterError(
                f"laws[{name!r}] has zero distance: its relative residual is undefined"
            )
        residual = residual_vibration(law, frequency * ratio, zeta)
        frames.append(
            pd.DataFrame(
                {
                    "law": name,
                    "frequency_ratio": ratio,
                    "damping_ratio": zeta,
                    "residual": residual,
                    "residual_relative": residual / abs(law.distance),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


# --------------------------------------------------------------------------- the answer
#: Default relative uncertainty on the mode frequency of :func:`recommend`: +-10 %.
#: A tap test or a spectrum gives the dominant mode to a few per cent, and the
#: mode moves with the payload and the axis position.
ROBUST_FREQUENCY_UNCERTAINTY = 0.10
#: Default damping range of :func:`recommend`, as factors of the nominal damping
#: ratio: damping is known to a factor of two at best. An undamped nominal mode
#: stays undamped, the most cautious case.
ROBUST_DAMPING_FACTORS = (0.5, 2.0)


def robust_damping_range(damping_ratio: float) -> tuple[float, float]:
    """The damping ratios :func:`recommend` holds over by default.

    Parameters
    ----------
    damping_ratio : float
        The nominal damping ratio.

    Returns
    -------
    (float, float)
        :data:`ROBUST_DAMPING_FACTORS` times ``damping_ratio`` (half to twice
        it), the upper end capped at 0.99.
    """
    low, high = (k * float(damping_ratio) for k in ROBUST_DAMPING_FACTORS)
    return (low, min(high, 0.99))


def _check_count(name: str, value: object, least: int, *, odd: bool = False) -> int:
    if (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least
            or (odd and value % 2 == 0)):
        rule = f"an odd integer >= {least}" if odd else f"an integer >= {least}"
        raise ParameterError(f"{name} must be {rule}, got {value!r}")
    return int(value)


def candidate_laws(
    distance: float,
    mode: FlexibleMode | Identification,
    *,
    a_max: float,
    v_max: float | None = None,
    j_max: float | None = None,
    s_max: float | None = None,
) -> dict[str, tuple[str, Law]]:
    """Every plain, tuned and shaped law for one move and mode: what :func:`recommend` ranks.

    Parameters
    ----------
    distance : float
        Signed move distance (m), != 0.
    mode : FlexibleMode or Identification
        The nominal mode; tuned and shaped laws are designed for it (an
        identification result stands for its dominant mode).
    a_max : float
        Acceleration limit (m/s^2).
    v_max : float, optional
        Velocity limit (m/s).
    j_max, s_max : float, optional
        Limits of the plain jerk- and snap-limited laws (``j_max`` also of the
        tuned snap-limited law); default the paper's rule (:func:`paper_limits`).

    Returns
    -------
    dict
        ``candidate -> (kind, law)``: every registry law (``"plain"``), the
        tuned jerk- and snap-limited laws (``"tuned"``) and bang-bang
        acceleration convolved with every registry shaper (``"shaped"``, named
        ``"bang_bang_acceleration*<shaper>"``).
    """
    mode = check_mode(mode)
    distance = check_move_distance(distance)
    jerk, snap = paper_limits(a_max, mode.frequency, j_max=j_max, s_max=s_max)
    pool = {"a_max": a_max, "v_max": v_max, "j_max": jerk, "s_max": snap}
    candidates: dict[str, tuple[str, Law]] = {
        name: ("plain", spec.build(distance, **pool)) for name, spec in LAWS.items()
    }
    candidates["tuned_jerk_limited"] = (
        "tuned", tuned_jerk_limited(distance, mode, a_max=a_max, v_max=v_max)
    )
    candidates["tuned_snap_limited"] = (
        "tuned", tuned_snap_limited(distance, mode, a_max=a_max, j_max=j_max, v_max=v_max)
    )
    reference = candidates[REFERENCE_LAW][1]
    for name, spec in SHAPERS.items():
        shaper = spec.build(mode.frequency, mode.damping_ratio)
        candidates[f"{REFERENCE_LAW}*{name}"] = ("shaped", shape(reference, shaper))
    return candidates


def optimal_candidates(
    distance: float,
    mode: FlexibleMode,
    *,
    a_max: float,
    v_max: float | None = None,
    j_max: float | None = None,
    s_max: float | None = None,
    frequency_uncertainty: float = 0.0,
    damping_range: tuple[float, float] | None = None,
    tolerance: float = 1e-5,
) -> dict[str, tuple[str, Law]]:
    """The vibration-free optimal laws :func:`recommend` adds with ``optimal=True``.

    Parameters
    ----------
    distance : float
        Signed move distance (m).
    mode : FlexibleMode
        The mode the laws cancel.
    a_max, v_max, j_max, s_max : float, optional
        Limits (SI); ``j_max`` defaults to the paper's rule.
    frequency_uncertainty : float
        With ``u > 0``, also the law that holds the tolerance over ``f (1 +- u)``.
    damping_range : (float, float), optional
        The damping ratios that band law holds over; default the nominal one.
    tolerance : float
        Position tolerance (m) of that band law.

    Returns
    -------
    dict
        ``candidate -> ("optimal", law)``: ``vibration_free``,
        ``vibration_free_jerk_limited`` and, with an uncertainty,
        ``vibration_free_band``.
    """
    from ..optimal import vibration_free

    jerk, _ = paper_limits(a_max, mode.frequency, j_max=j_max, s_max=s_max)
    out: dict[str, tuple[str, Law]] = {
        "vibration_free": ("optimal", vibration_free(distance, mode, a_max=a_max, v_max=v_max)),
        "vibration_free_jerk_limited": ("optimal", vibration_free(
            distance, mode, a_max=a_max, v_max=v_max, j_max=jerk)),
    }
    if frequency_uncertainty:
        u = frequency_uncertainty
        band = (mode.frequency * (1.0 - u), mode.frequency * (1.0 + u))
        zeta = mode.damping_ratio
        out["vibration_free_band"] = ("optimal", vibration_free(
            distance, [], a_max=a_max, v_max=v_max, band=band,
            damping_range=(zeta, zeta) if damping_range is None else damping_range,
            tolerance=tolerance))
    return out


def recommend(
    distance: float | Sequence[float] | np.ndarray,
    mode: FlexibleMode | Identification,
    *,
    a_max: float,
    v_max: float | None = None,
    tolerance: float,
    frequency_uncertainty: float | None = None,
    damping_range: tuple[float, float] | None = None,
    j_max: float | None = None,
    s_max: float | None = None,
    n_frequencies: int = 41,
    n_dampings: int = 5,
    candidates: Mapping[str, tuple[str, Law]] | None = None,
    optimal: bool = False,
) -> pd.DataFrame:
    """Rank every law, tuned law and shaped law by the time to settle within a tolerance.

    Parameters
    ----------
    distance : float or 1-d array_like of float
        Move distance (m), != 0; a sequence or 1-d array ranks every move at once
        (one table with a ``distance`` column, below), far faster than one call
        per move.
    mode : FlexibleMode or Identification
        The nominal mode; tuned and shaped laws are designed for it. An
        identification result stands for its dominant mode and brings its
        uncertainty: the frequency band is at least its 95 % interval
        (``frequency_uncertainty`` is raised to the result's), and the worst case
        is also taken over the ends of its damping interval (a damping that may
        be 0 never settles unless the residual is within the tolerance).
    a_max : float
        Acceleration limit (m/s^2).
    v_max : float, optional
        Velocity limit (m/s).
    tolerance : float
        Position tolerance on the load (m), > 0.
    frequency_uncertainty : float
        Relative uncertainty ``u`` on the mode frequency, in [0, 1): the worst
        case over ``n_frequencies`` evenly spaced frequencies of
        ``[f (1 - u), f (1 + u)]`` is taken (a hump of the residual narrower
        than the grid step can be slightly underestimated). Default
        :data:`ROBUST_FREQUENCY_UNCERTAINTY` (+-10 %), or an identification's
        own interval; 0 ranks at the nominal mode only, where the fastest
        candidate is usually the least robust.
    damping_range : (float, float), optional
        Damping ratios ``(low, high)`` in [0, 1) the ranking holds over (worst
        case over ``n_dampings`` evenly spaced values). Default: an
        identification's damping interval, else :func:`robust_damping_range`
        (half to twice the nominal damping ratio); ``(zeta, zeta)`` for the
        nominal damping only.
    j_max, s_max : float, optional
        Limits of the plain jerk- and snap-limited laws; default the paper's
        tuning ``A/T_n`` and ``J/T_n``.
    n_frequencies : int
        Frequencies sampled over the uncertainty band: an odd integer >= 3, so
        that both edges and the nominal frequency are included (unused when
        ``frequency_uncertainty`` is 0).
    n_dampings : int
        Damping ratios sampled over ``damping_range``, >= 2 (unused when the
        range is a single value).
    candidates : mapping, optional
        ``candidate -> (kind, law)`` already built by :func:`candidate_laws` for
        this move, mode and limits (so that a caller that shows them does not
        build them twice); default: built here. Refused with an array of
        distances (they are the laws of one move).
    optimal : bool
        Also rank the minimum-time vibration-free moves of
        :func:`motion_laws.optimal.vibration_free` (kind ``"optimal"``):
        ``"vibration_free"``, zero residual on the nominal mode under ``a_max`` and
        ``v_max`` (the limits of the tuned and shaped candidates);
        ``"vibration_free_jerk_limited"``, the same under the jerk limit of the plain
        jerk-limited law too; and with a frequency uncertainty
        ``"vibration_free_band"``, residual within ``tolerance`` over the whole band
        ``[f (1 - u), f (1 + u)]`` at the mode's damping, under ``a_max`` and
        ``v_max``. Off by default: each is a sequence of linear programs, about 0.2 s
        for one mode and 2 s for a band, where the rest of the ranking takes about
        0.2 s. With an array of distances, each move is ranked by its own call
        (the linear programs dominate: no speed-up).

    Returns
    -------
    pandas.DataFrame
        Sorted by ``time_to_tolerance``: ``candidate`` (name), ``kind``
        (``"plain"``, ``"tuned"``, ``"shaped"``, ``"optimal"``), ``duration`` (s, the
        move time),
        ``peak_acceleration`` (m/s^2) and ``peak_jerk`` (m/s^3, ``inf`` where the acceleration
        jumps, as for impulse shapers on a trapezoid), ``residual`` (m, worst
        case), ``settling_time`` (s, after the move, for
        the residual envelope ``R exp(-zeta omega t)`` to fall below the
        tolerance, worst case; ``inf`` if it never does), ``time_to_tolerance`` (s,
        ``duration + settling_time``). ``table.attrs`` records ``tolerance``,
        ``frequency_uncertainty``, ``frequency``, ``damping_ratio``,
        ``damping_range``, ``damping_ratios`` (those checked) and ``distance``.

        With an array of distances: the column ``distance`` (m) first, then the
        columns above; one block of rows per move, the blocks by increasing
        distance (equal distances in the order given), each block sorted as for
        one move and equal to the table of ``recommend(distance[i], ...)``:
        durations and peaks to 1e-12 relative, residuals to ``1e-12 |D|``, settling
        times to what such a residual moves them (``ln(R / tol) / (zeta omega)``);
        candidates whose keys agree to rounding may come in either order.
        ``table.attrs`` holds the same keys with ``distances`` (the tuple of the
        moves, in the order of the blocks) in place of ``distance``.

    Notes
    -----
    The paper's trade-off between move time and accuracy turned into one number
    per candidate. The error after the move is the free vibration (eqs. 4-5).
    Ties (two candidates that never settle) are broken by the worst residual,
    then by the move time.

    Many moves are ranked without building a law per move (docs/theory.md, §12):
    the bang-bang families come from the vectorised planners, a shaped or tuned
    law leaves its base law's residual times the shaper's residual fraction, a
    smooth law is one shape scaled in time, or its halves around a cruise.
    """
    source, mode = mode, check_mode(mode)
    many = _distances(distance)
    move = 0.0 if many is not None else check_move_distance(distance)
    tolerance = check_limit("tolerance", tolerance, scalar=True)
    u, (z_lo, z_hi), dampings = _robust_band(
        source, mode, frequency_uncertainty, damping_range, n_frequencies, n_dampings)
    if not isinstance(optimal, (bool, np.bool_)):
        raise ParameterError(f"optimal must be True or False, got {optimal!r}")
    if many is not None:
        if candidates is not None:
            raise ParameterError(
                "candidates are the laws of one move: with an array of distances leave "
                "candidates out (they are built for every distance)")
        if optimal:  # linear programs per move: the single calls, one after the other
            tables = [recommend(float(d), source, tolerance=tolerance, frequency_uncertainty=u,
                                damping_range=damping_range, n_frequencies=n_frequencies,
                                n_dampings=n_dampings, optimal=True, a_max=a_max, v_max=v_max,
                                j_max=j_max, s_max=s_max)
                      for d in many]
            return _many_table(many, tables, tolerance, u, mode, (z_lo, z_hi), dampings)
        return _recommend_many(many, mode, tolerance, u, (z_lo, z_hi), dampings,
                               n_frequencies, a_max=a_max, v_max=v_max, j_max=j_max,
                               s_max=s_max)
    if candidates is None:
        candidates = candidate_laws(
            move, mode, a_max=a_max, v_max=v_max, j_max=j_max, s_max=s_max
        )
    else:
        for name, entry in candidates.items():
            if not (isinstance(entry, tuple) and len(entry) == 2 and isinstance(entry[1], Law)):
                raise ParameterError(
                    f"candidates[{name!r}] must be a (kind, Law) pair, got {entry!r}"
                )
    if optimal:
        candidates = {**candidates, **optimal_candidates(
            move, mode, a_max=a_max, v_max=v_max, j_max=j_max, s_max=s_max,
            frequency_uncertainty=u, damping_range=(z_lo, z_hi), tolerance=tolerance)}
    f_grid, z_grid = _mode_grid(mode, u, n_frequencies, dampings)
    rows = []
    for name, (kind, law) in candidates.items():
        residual = residual_vibration(law, f_grid, z_grid)
        settling = float(
            settling_time(residual, tolerance, f_grid, z_grid).max()
        )
        rows.append(
            {
                "candidate": name,
                "kind": kind,
                "duration": law.duration,
                "peak_acceleration": law.peaks.acceleration,
                "peak_jerk": law.peaks.jerk,
                "residual": float(residual.max()),
                "settling_time": settling,
                "time_to_tolerance": law.duration + settling,
            }
        )
    table = pd.DataFrame(rows).sort_values(
        ["time_to_tolerance", "residual", "duration"], ignore_index=True
    )
    table.attrs.update(_attrs(tolerance, u, mode, (z_lo, z_hi), dampings), distance=move)
    return table


def _distances(distance: object) -> np.ndarray | None:
    """``None`` for one distance (checked later), else the checked 1-d array of them."""
    values = as_float_array("distance", distance)
    if values.ndim == 0:
        return None
    if values.ndim != 1 or values.size == 0:
        raise ParameterError(
            f"distance must be a number or a 1-d array of at least one distance, got an "
            f"array of shape {values.shape}")
    values = np.asarray(check_distance("distance", values), dtype=float)
    check_positive("distance", np.abs(values))
    return values


def _robust_band(
    source: object, mode: FlexibleMode, frequency_uncertainty: float | None,
    damping_range: tuple[float, float] | None, n_frequencies: int, n_dampings: int,
) -> tuple[float, tuple[float, float], np.ndarray]:
    """The checked uncertainty ``u``, damping range and damping ratios of :func:`recommend`."""
    if frequency_uncertainty is None:
        u = 0.0 if isinstance(source, Identification) else ROBUST_FREQUENCY_UNCERTAINTY
    else:
        u = check_in_range("frequency_uncertainty", frequency_uncertainty, 0.0, 1.0,
                           scalar=True)
    _check_count("n_frequencies", n_frequencies, 3, odd=True)
    _check_count("n_dampings", n_dampings, 2)
    if damping_range is not None:
        if not isinstance(damping_range, (tuple, list)) or len(damping_range) != 2:
            raise ParameterError(
                f"damping_range must be a pair (low, high), got {damping_range!r}")
        z_lo, z_hi = (float(check_in_range("damping_range", z, 0.0, 1.0))
                      for z in damping_range)
        if z_lo > z_hi:
            raise ParameterError(f"damping_range must have low <= high, got {damping_range!r}")
    elif isinstance(source, Identification):
        z_lo, z_hi = (float(z) for z in source.damping_ratio_interval)
    else:
        z_lo, z_hi = robust_damping_range(mode.damping_ratio)
    if isinstance(source, Identification):
        u = min(max(u, source.frequency_uncertainty), 0.999)
    if damping_range is None and isinstance(source, Identification):
        # an identification: the ends of its damping interval and its estimate
        dampings = np.array(sorted({z_lo, mode.damping_ratio, z_hi}))
    else:
        dampings = np.linspace(z_lo, z_hi, n_dampings if z_hi > z_lo else 1)
    return u, (z_lo, z_hi), dampings


def _mode_grid(
    mode: FlexibleMode, u: float, n_frequencies: int, dampings: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Every (frequency, damping ratio) pair the worst case is taken over, flat."""
    frequencies = mode.frequency * np.linspace(1.0 - u, 1.0 + u, n_frequencies if u else 1)
    f_grid, z_grid = (a.ravel() for a in np.meshgrid(frequencies, dampings, indexing="ij"))
    return f_grid, z_grid


def _attrs(
    tolerance: float, u: float, mode: FlexibleMode, damping_range: tuple[float, float],
    dampings: np.ndarray,
) -> dict[str, object]:
    return {"tolerance": tolerance, "frequency_uncertainty": u, "frequency": mode.frequency,
            "damping_ratio": mode.damping_ratio, "damping_range": damping_range,
            "damping_ratios": tuple(float(z) for z in dampings)}


#: The columns of :func:`recommend`'s table, after ``distance`` for many moves.
_COLUMNS = ("candidate", "kind", "duration", "peak_acceleration", "peak_jerk", "residual",
            "settling_time", "time_to_tolerance")


def _many_order(distance: np.ndarray) -> np.ndarray:
    """The moves in the table's order: by distance, equal distances as given."""
    return np.argsort(distance, kind="stable")


def _many_table(
    distance: np.ndarray, tables: list[pd.DataFrame], tolerance: float, u: float,
    mode: FlexibleMode, damping_range: tuple[float, float], dampings: np.ndarray,
) -> pd.DataFrame:
    """One table of single-move tables (each sorted already), by distance."""
    order = _many_order(distance)
    table = pd.concat([tables[i].assign(distance=float(distance[i])) for i in order],
                      ignore_index=True)[["distance", *_COLUMNS]]
    table.attrs = {**_attrs(tolerance, u, mode, damping_range, dampings),
                   "distances": tuple(float(distance[i]) for i in order)}
    return table


#: Moves times modes ranked in one pass of :func:`recommend` over many distances.
_MANY_BLOCK = 1 << 19


def _recommend_many(
    distance: np.ndarray, mode: FlexibleMode, tolerance: float, u: float,
    damping_range: tuple[float, float], dampings: np.ndarray, n_frequencies: int, *,
    a_max: float, v_max: float | None, j_max: float | None, s_max: float | None,
) -> pd.DataFrame:
    """:func:`recommend` over many moves at once (:func:`._batch.candidate_columns`)."""
    # one number each, as the generators of one move take them (the planners broadcast)
    a_max = check_limit("a_max", a_max, scalar=True)
    v_max = None if v_max is None else check_limit("v_max", v_max, scalar=True)
    j_max = None if j_max is None else check_limit("j_max", j_max, scalar=True)
    s_max = None if s_max is None else check_limit("s_max", s_max, scalar=True)
    f_grid, z_grid = _mode_grid(mode, u, n_frequencies, dampings)
    keys = ("duration", "peak_acceleration", "peak_jerk", "residual", "settling_time")
    parts: dict[str, list[np.ndarray]] = {key: [] for key in keys}
    step = max(1, _MANY_BLOCK // f_grid.size)  # moves per pass: bounded memory
    for start in range(0, distance.size, step):
        columns = candidate_columns(
            distance[start : start + step], mode, a_max=a_max, v_max=v_max, j_max=j_max,
            s_max=s_max, frequencies=f_grid, damping_ratios=z_grid)
        for key in keys[:3]:
            parts[key].append(np.stack([getattr(c, key) for c in columns.values()], axis=1))
        parts["residual"].append(
            np.stack([c.residual.max(axis=1) for c in columns.values()], axis=1))
        parts["settling_time"].append(np.stack([
            settling_time(c.residual, tolerance, f_grid[None, :], z_grid[None, :]).max(axis=1)
            for c in columns.values()], axis=1))
    names = list(columns)
    stack = {key: np.concatenate(parts[key]) for key in keys}  # (N, K)
    residual, settling = stack["residual"], stack["settling_time"]
    total = stack["duration"] + settling
    n, k = total.shape
    move = np.repeat(np.arange(n), k)
    candidate = np.tile(np.arange(k), n)
    rank = np.empty(n, dtype=int)
    rank[_many_order(distance)] = np.arange(n)
    # the last key is the primary one: by distance (equal ones as given), then as for
    # one move (time to tolerance, residual, duration, the candidates' order)
    order = np.lexsort((candidate, stack["duration"].ravel(), residual.ravel(), total.ravel(),
                        rank[move]))
    kinds = np.array([c.kind for c in columns.values()], dtype=object)
    table = pd.DataFrame({
        "distance": distance[move][order],
        "candidate": np.array(names, dtype=object)[candidate][order],
        "kind": kinds[candidate][order],
        "duration": stack["duration"].ravel()[order],
        "peak_acceleration": stack["peak_acceleration"].ravel()[order],
        "peak_jerk": stack["peak_jerk"].ravel()[order],
        "residual": residual.ravel()[order],
        "settling_time": settling.ravel()[order],
        "time_to_tolerance": total.ravel()[order],
    })
    table.attrs.update(_attrs(tolerance, u, mode, damping_range, dampings),
                       distances=tuple(float(d) for d in distance[_many_order(distance)]))
    return table
