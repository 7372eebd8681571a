"""The cascade plan shared by the planners, and the broadcasting of their inputs.

Every time-optimal rest-to-rest bang-bang law of order ``n`` is a step of height
``D`` passed through a cascade of ``n`` moving averages; a :class:`CascadePlan`
holds their widths (see docs/theory.md, §4). The planners of
:mod:`motion_laws.planning`, :mod:`motion_laws._snap` and
:mod:`motion_laws._snap_optimal` all build on this module, which imports none of them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ._validation import SUPPORTED_MAGNITUDES, check_integer

__all__ = [
    "REAL_TYPES",
    "TINY",
    "ArrayOps",
    "CascadePlan",
    "ScalarOps",
    "broadcast",
    "cascade_structure",
    "plain_scalars",
]


@dataclass(frozen=True)
class CascadePlan:
    """Moving-average widths of time-optimal bang-bang moves.

    Attributes
    ----------
    distance : ndarray
        Signed move distances (m), shape ``batch``.
    widths : ndarray
        Box widths (s), shape ``batch + (n,)``; ``widths[..., 0]`` is the
        position-level width ``D/v_peak``, ``widths[..., k]`` the width of the
        level of derivative ``k + 1``.
    """

    distance: np.ndarray
    widths: np.ndarray

    @property
    def order(self) -> int:
        """Order ``n`` of the law: the derivative that is piecewise constant."""
        return int(self.widths.shape[-1])

    @property
    def duration(self) -> np.ndarray:
        """Move time ``T_f = sum(w_k)`` (s)."""
        return self.widths.sum(axis=-1)

    def peak(self, order: int) -> np.ndarray:
        """Peak of ``|d^order x / dt^order|`` reached, for ``1 <= order <= n``.

        Notes
        -----
        ``peak(k) = |D| / (w_1 ... w_k)``, valid because the widths are ordered
        so that every level reaches its plateau (``w_k >= w_{k+1} + ... + w_n``).
        """
        order = check_integer("order", order, minimum=1, maximum=self.order)
        return np.abs(self.distance) / np.prod(self.widths[..., :order], axis=-1)


def broadcast(**arrays: np.ndarray | float) -> list[np.ndarray]:
    """The arrays as floats, broadcast together (in the order given)."""
    return list(np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in arrays.values())))


REAL_TYPES = (float, int, np.float64)
_LOW, _HIGH = SUPPORTED_MAGNITUDES
#: The smallest positive double: ``D / max(v, TINY)`` is ``D / v`` for every moving
#: ``v > 0`` and 0 for a zero move (``v = 0``), without a select.
TINY = 5e-324


def _plain(value: object) -> float | None:
    """``value`` as a float if it is one real number (a Python or numpy real, or a 0-d
    real array; not a bool), else ``None``."""
    if type(value) in REAL_TYPES:
        return float(value)  # type: ignore[arg-type]  # a float, int or np.float64
    if isinstance(value, (np.floating, np.integer)) or (
        isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu"
    ):
        return float(value)
    return None


def plain_scalars(
    distance: object, limits: tuple[object, ...], v_max: object
) -> list[float] | None:
    """``[|D|, *limits, v_lim]`` as floats for one valid move given as plain numbers.

    ``None`` when any input is an array of more than one number, of another type, or
    invalid: the caller then runs the full checks, which raise the documented errors. A
    distance or a limit out of :data:`~motion_laws.SUPPORTED_MAGNITUDES` is invalid here.
    """
    dist = float(distance) if type(distance) in REAL_TYPES else _plain(distance)  # type: ignore[arg-type]
    if dist is None:
        return None
    dist = abs(dist)
    if dist != 0.0 and not _LOW <= dist <= _HIGH:  # NaN fails too
        return None
    values = [dist]
    for limit in limits if v_max is None else (*limits, v_max):
        value = float(limit) if type(limit) in REAL_TYPES else _plain(limit)  # type: ignore[arg-type]
        if value is None or not _LOW <= value <= _HIGH:
            return None
        values.append(value)
    if v_max is None:
        values.append(math.inf)  # no velocity limit
    return values


# A closed form written once over these operations runs either on numpy arrays (any
# batch, with ArrayOps) or, for a single move given as plain numbers, on Python floats
# (with ScalarOps): the same formula without the cost of numpy on 0-d arrays. Every
# operation is correctly rounded or the same numpy function on both paths (``np.cbrt``
# is not libm's ``cbrt``), so a scalar call and the same move inside a batch agree to
# the last bit. ``where`` evaluates both of its operands on either path: a formula
# keeps both finite, or lets the scalar path pick with a Python conditional, or skips
# an operand that ``where`` would not take anywhere (``ops.all``, ``ops.any``).
class ArrayOps:
    """The operations of a closed form on numpy arrays."""

    where = staticmethod(np.where)
    all = staticmethod(np.all)
    any = staticmethod(np.any)
    minimum = staticmethod(np.minimum)
    maximum = staticmethod(np.maximum)
    sqrt = staticmethod(np.sqrt)
    cbrt = staticmethod(np.cbrt)

    @staticmethod
    def ratio(x: np.ndarray, y: np.ndarray, otherwise: np.ndarray | float) -> np.ndarray:
        """``x / y`` where ``y != 0``, else ``otherwise`` (under ``np.errstate``)."""
        return np.where(y != 0, x / y, otherwise)


class ScalarOps:
    """The same operations on Python floats."""

    @staticmethod
    def where(condition: bool, x: float, y: float) -> float:
        return x if condition else y

    all = any = staticmethod(bool)

    minimum = staticmethod(min)
    maximum = staticmethod(max)
    sqrt = staticmethod(math.sqrt)

    @staticmethod
    def cbrt(x: float) -> float:
        return float(np.cbrt(x))

    @staticmethod
    def ratio(x: float, y: float, otherwise: float) -> float:
        return x / y if y != 0 else otherwise


@functools.cache
def cascade_structure(n: int) -> tuple[tuple[int, int, int, int], ...]:
    """The segments of an ``n``-box cascade, in order (see :func:`motion_laws.laws.law_from_plan`).

    One row per subset mask ``M`` but the full one: the index ``i`` of the width whose
    plateau ``w_i - (w_(i+1) + ... + w_n)`` is the segment's length, the sign of the
    order-``n`` derivative on it (-1, 0, 1), and the order of the lowest level on its
    plateau from the segment's start with the sign of that plateau (``0, 0`` if none).
    """
    rows = []
    for mask in range((1 << n) - 1):
        low = (~mask & (mask + 1)).bit_length() - 1  # lowest zero bit: w_i absent
        i = n - 1 - low
        sign = 0 if mask & 1 else (-1 if mask.bit_count() & 1 else 1)
        if low:
            above = (mask >> low).bit_count() & 1  # |M ∩ {w_1..w_i}|, w_(i+1) absent
            rows.append((i, sign, i + 1, -1 if above else 1))
        else:
            rows.append((i, sign, 0, 0))
    return tuple(rows)
