"""Input checks shared by every public function.

Every check raises :class:`ParameterError` (a :class:`ValueError`) whose message
names the parameter, the offending value and the rule, for example
``a_max must be a finite number > 0, got -2.0``. A value of the wrong type (a
string, a bool, ``None`` where no default applies, a complex number, an array
where one number belongs) raises :class:`ParameterTypeError`, which is both a
``ParameterError`` and a :class:`TypeError`. NaN and infinities are rejected up
front. Python and numpy real scalars (``int``, ``float``, ``np.float32``,
``np.int64``, 0-d arrays) are accepted as numbers.

Dimensional inputs (distances, limits, frequencies, durations) must lie within
:data:`SUPPORTED_MAGNITUDES` in SI units: inside that range every result is exact
to rounding, outside it the closed forms would overflow or underflow.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable
from typing import Literal, overload

import numpy as np

__all__ = [
    "SUPPORTED_MAGNITUDES",
    "ParameterError",
    "ParameterTypeError",
    "as_float_array",
    "check_choice",
    "check_complex",
    "check_distance",
    "check_finite",
    "check_flag",
    "check_in_range",
    "check_instance",
    "check_integer",
    "check_limit",
    "check_nonnegative",
    "check_optional_limit",
    "check_positive",
    "check_real",
]

#: ``(low, high)``: the magnitudes, in SI units, a distance, a limit, a frequency or
#: a duration may take. Zero is allowed for a distance (a move of zero length).
SUPPORTED_MAGNITUDES = (1e-15, 1e15)
_LOW, _HIGH = SUPPORTED_MAGNITUDES


class ParameterError(ValueError):
    """A parameter is outside its valid range, not finite, unknown or of the wrong type."""


class ParameterTypeError(ParameterError, TypeError):
    """A parameter is of the wrong type: a string, a bool, ``None``, a complex number,
    or an array where a single number belongs."""


def _show(value: object) -> str:
    """``repr(value)``, shortened, with the type for anything that is not a number."""
    if isinstance(value, np.ndarray):
        text = np.array2string(value, threshold=6, separator=", ")
        text = f"array of shape {value.shape}: {text}"
    else:
        text = repr(value)
    if len(text) > 80:
        text = text[:77] + "..."
    return text


def as_float_array(name: str, value: object, *, scalar: bool = False) -> np.ndarray:
    """``value`` as a float array after the type checks (no range check); anything
    else raises naming ``name``."""
    what = "a real number"
    if value is None or isinstance(value, (bool, np.bool_, str, bytes)):
        raise ParameterTypeError(
            f"{name} must be {what}, got {value!r} ({type(value).__name__})"
        )
    if isinstance(value, numbers.Real):  # Python and numpy real scalars
        return np.asarray(float(value))
    if isinstance(value, numbers.Complex):
        raise ParameterTypeError(f"{name} must be {what}, got {value!r} (complex)")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise ParameterTypeError(f"{name} must be {what}, got {_show(value)}") from None
    if arr.dtype.kind not in "iuf":
        kind = {"b": "bool", "c": "complex", "U": "str", "S": "bytes"}.get(
            arr.dtype.kind, str(arr.dtype)
        )
        raise ParameterTypeError(
            f"{name} must be {what}, got {_show(value)} (elements of type {kind})"
        )
    if scalar and arr.ndim != 0:
        raise ParameterTypeError(
            f"{name} must be a single real number, got {_show(arr)}"
        )
    return arr.astype(float, copy=False)


@overload
def check_real(
    name: str, value: float, *, scalar: bool = ...
) -> float: ...
@overload
def check_real(name: str, value: object, *, scalar: Literal[True]) -> float: ...
@overload
def check_real(
    name: str, value: object, *, scalar: bool = ...
) -> np.ndarray | float: ...
def check_real(name: str, value: object, *, scalar: bool = False) -> np.ndarray | float:
    """Return ``value`` as float (array) after the type checks alone (NaN and inf pass)."""
    return _out(as_float_array(name, value, scalar=scalar))


def _first_bad(arr: np.ndarray, bad: np.ndarray) -> float:
    return float(arr[bad].flat[0]) if arr.ndim else float(arr)


def _out(arr: np.ndarray) -> np.ndarray | float:
    return float(arr) if arr.ndim == 0 else arr


def check_complex(name: str, value: object, *, what: str = "complex numbers") -> np.ndarray:
    """``value`` as a finite complex array (any shape); anything else raises naming
    ``name`` and what it must be."""
    try:
        arr = np.asarray(value, dtype=complex)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be {what}, got {value!r}") from None
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ParameterError(f"{name} must be finite, got {complex(arr[bad].flat[0])!r}")
    return arr


@overload
def check_finite(
    name: str, value: float, *, scalar: bool = ...
) -> float: ...
@overload
def check_finite(name: str, value: object, *, scalar: Literal[True]) -> float: ...
@overload
def check_finite(
    name: str, value: object, *, scalar: bool = ...
) -> np.ndarray | float: ...
def check_finite(name: str, value: object, *, scalar: bool = False) -> np.ndarray | float:
    """Return ``value`` as float (array) after checking it is real and finite.

    ``scalar=True`` requires a single number.
    """
    arr = as_float_array(name, value, scalar=scalar)
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ParameterError(f"{name} must be finite, got {_first_bad(arr, bad)!r}")
    return _out(arr)


@overload
def check_positive(
    name: str, value: float, *, scalar: bool = ..., bounded: bool = ...
) -> float: ...
@overload
def check_positive(
    name: str, value: object, *, scalar: Literal[True], bounded: bool = ...
) -> float: ...
@overload
def check_positive(
    name: str, value: object, *, scalar: bool = ..., bounded: bool = ...
) -> np.ndarray | float: ...
def check_positive(
    name: str, value: object, *, scalar: bool = False, bounded: bool = False
) -> np.ndarray | float:
    """Return ``value`` as float (array) after checking it is finite and > 0.

    ``bounded=True`` also requires it within :data:`SUPPORTED_MAGNITUDES`.
    """
    arr = as_float_array(name, value, scalar=scalar)
    bad = ~(np.isfinite(arr) & (arr > 0))
    if bad.any():
        raise ParameterError(f"{name} must be a finite number > 0, got {_first_bad(arr, bad)!r}")
    if bounded:
        bad = (arr < _LOW) | (arr > _HIGH)
        if bad.any():
            raise ParameterError(
                f"{name} must be in the supported range [{_LOW:g}, {_HIGH:g}], "
                f"got {_first_bad(arr, bad)!r}"
            )
    return _out(arr)


@overload
def check_limit(
    name: str, value: float, *, scalar: bool = ...
) -> float: ...
@overload
def check_limit(name: str, value: object, *, scalar: Literal[True]) -> float: ...
@overload
def check_limit(
    name: str, value: object, *, scalar: bool = ...
) -> np.ndarray | float: ...
def check_limit(name: str, value: object, *, scalar: bool = False) -> np.ndarray | float:
    """A limit, frequency or duration: finite, > 0 and within :data:`SUPPORTED_MAGNITUDES`."""
    return check_positive(name, value, scalar=scalar, bounded=True)


@overload
def check_optional_limit(
    name: str, value: float | None, *, scalar: bool = ...
) -> float: ...
@overload
def check_optional_limit(name: str, value: object, *, scalar: Literal[True]) -> float: ...
@overload
def check_optional_limit(
    name: str, value: object, *, scalar: bool = ...
) -> np.ndarray | float: ...
def check_optional_limit(name: str, value: object, *, scalar: bool = False) -> np.ndarray | float:
    """A limit that may be absent: ``None`` means no limit (``inf``), else :func:`check_limit`."""
    if value is None:
        return np.inf
    return check_limit(name, value, scalar=scalar)


@overload
def check_distance(
    name: str, value: float, *, scalar: bool = ...
) -> float: ...
@overload
def check_distance(name: str, value: object, *, scalar: Literal[True]) -> float: ...
@overload
def check_distance(
    name: str, value: object, *, scalar: bool = ...
) -> np.ndarray | float: ...
def check_distance(name: str, value: object, *, scalar: bool = False) -> np.ndarray | float:
    """A signed distance: finite, and 0 or of magnitude within :data:`SUPPORTED_MAGNITUDES`."""
    arr = as_float_array(name, value, scalar=scalar)
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ParameterError(f"{name} must be finite, got {_first_bad(arr, bad)!r}")
    size = np.abs(arr)
    bad = (size != 0) & ((size < _LOW) | (size > _HIGH))
    if bad.any():
        raise ParameterError(
            f"{name} must be 0 or of magnitude in the supported range [{_LOW:g}, {_HIGH:g}] m, "
            f"got {_first_bad(arr, bad)!r}"
        )
    return _out(arr)


@overload
def check_nonnegative(
    name: str, value: float, *, scalar: bool = ...
) -> float: ...
@overload
def check_nonnegative(name: str, value: object, *, scalar: Literal[True]) -> float: ...
@overload
def check_nonnegative(
    name: str, value: object, *, scalar: bool = ...
) -> np.ndarray | float: ...
def check_nonnegative(name: str, value: object, *, scalar: bool = False) -> np.ndarray | float:
    """Return ``value`` as float (array) after checking it is finite and >= 0."""
    arr = as_float_array(name, value, scalar=scalar)
    bad = ~(np.isfinite(arr) & (arr >= 0))
    if bad.any():
        raise ParameterError(f"{name} must be a finite number >= 0, got {_first_bad(arr, bad)!r}")
    return _out(arr)


@overload
def check_in_range(
    name: str, value: float, low: float, high: float, *, high_inclusive: bool = ...,
    scalar: bool = ...,
) -> float: ...
@overload
def check_in_range(
    name: str, value: object, low: float, high: float, *, high_inclusive: bool = ...,
    scalar: Literal[True],
) -> float: ...
@overload
def check_in_range(
    name: str, value: object, low: float, high: float, *, high_inclusive: bool = ...,
    scalar: bool = ...,
) -> np.ndarray | float: ...
def check_in_range(
    name: str,
    value: object,
    low: float,
    high: float,
    *,
    high_inclusive: bool = False,
    scalar: bool = False,
) -> np.ndarray | float:
    """Return ``value`` after checking ``low <= value < high`` (or ``<= high``)."""
    arr = as_float_array(name, value, scalar=scalar)
    upper = arr <= high if high_inclusive else arr < high
    bad = ~(np.isfinite(arr) & (arr >= low) & upper)
    if bad.any():
        bracket = "]" if high_inclusive else ")"
        raise ParameterError(
            f"{name} must be in [{low}, {high}{bracket}, got {_first_bad(arr, bad)!r}"
        )
    return _out(arr)


def check_integer(
    name: str, value: object, *, minimum: int | None = None, maximum: int | None = None
) -> int:
    """Return ``value`` as ``int`` after checking it is an integer (not a bool) in range."""
    if maximum is None:
        rule = "" if minimum is None else f" >= {minimum}"
    elif minimum is None:
        rule = f" <= {maximum}"
    else:
        rule = f" in {minimum}..{maximum}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ParameterTypeError(
            f"{name} must be an integer{rule}, got {_show(value)} ({type(value).__name__})"
        )
    value = int(value)
    if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
        raise ParameterError(f"{name} must be an integer{rule}, got {value}")
    return value


def check_flag(name: str, value: object) -> bool:
    """Return ``value`` as ``bool`` after checking it is one (``True``/``False``, numpy's too).

    Any other value, even a truthy one such as ``"no"`` or ``1``, is refused.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterTypeError(
            f"{name} must be True or False, got {_show(value)} ({type(value).__name__})"
        )
    return bool(value)


def check_instance(name: str, value: object, kinds: type | tuple[type, ...], what: str) -> object:
    """Return ``value`` after checking it is an instance of ``kinds`` (described as ``what``)."""
    if not isinstance(value, kinds):
        raise ParameterTypeError(
            f"{name} must be {what}, got {_show(value)} ({type(value).__name__})"
        )
    return value


def check_choice(name: str, value: str, choices: Iterable[str]) -> str:
    """Check that ``value`` is one of ``choices``; the message lists the valid ones."""
    choices = list(choices)
    if not isinstance(value, str) or value not in choices:
        raise ParameterError(
            f"unknown {name} {value!r}; valid values are: {', '.join(repr(c) for c in choices)}"
        )
    return value
