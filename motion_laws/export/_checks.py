"""Checks and the residual shared by the export modules."""

from __future__ import annotations

from .._validation import ParameterError, check_positive
from ..axis import FlexibleMode
from ..law import Law
from ..vibration import residual_vibration


def exact_residual(law: Law, mode: FlexibleMode) -> float:
    """Residual vibration (m) of ``mode`` after ``law``: the exact path."""
    return float(residual_vibration(law, mode.frequency, mode.damping_ratio))


def check_cycle(cycle: object) -> float:
    return float(check_positive("cycle", cycle))


def check_exported_law(law: object) -> Law:
    if not isinstance(law, Law):
        raise ParameterError(f"law must be a motion_laws.Law, got {type(law).__name__}")
    if law.n_segments == 0:
        raise ParameterError(f"law {law.name!r} has zero distance: there is no move to export")
    return law


def check_cycle_against(law: Law, cycle: float) -> None:
    if cycle > law.duration:
        raise ParameterError(
            f"cycle must not be longer than the move ({law.duration!r} s), got {cycle!r}"
        )
