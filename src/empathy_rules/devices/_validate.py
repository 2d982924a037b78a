"""Checks on user-supplied arrays: a clear InputError instead of a failure deep inside numpy."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from empathy_rules.errors import InputError

__all__ = ["as_finite_array", "check_rate"]


def as_finite_array(
    values: ArrayLike,
    what: str,
    *,
    ndim: int | tuple[int, ...],
    min_size: int = 0,
    max_abs: float = 1e12,
) -> NDArray[np.float64]:
    """``values`` as a float64 array of the given rank with finite numbers within ±max_abs.

    Integer arrays are taken as they are (no scaling); booleans, strings, objects and
    complex numbers are refused.
    """
    try:
        raw = np.asarray(values)
    except (ValueError, TypeError) as exc:  # ragged nested lists
        raise InputError(f"{what} must be a rectangular array of numbers ({exc})") from None
    if raw.dtype.kind not in "iuf":
        raise InputError(f"{what} must hold real numbers, not dtype {raw.dtype}")
    ranks = (ndim,) if isinstance(ndim, int) else ndim
    if raw.ndim not in ranks:
        want = " or ".join(f"{r}-D" for r in ranks)
        raise InputError(f"{what} must be a {want} array, got shape {raw.shape}")
    array = raw.astype(np.float64, copy=False)
    if array.size < min_size:
        raise InputError(f"{what} needs at least {min_size} values, got {array.size}")
    finite = np.isfinite(array)
    if not finite.all():
        bad = np.argwhere(~finite)[0]
        where = ", ".join(str(int(i)) for i in bad)
        raise InputError(
            f"{what} contain a non-finite value ({array[tuple(bad)]}) at index {where}"
        )
    if array.size and float(np.abs(array).max()) > max_abs:
        raise InputError(f"{what} contain values beyond ±{max_abs:g}")
    return array


def check_rate(rate: float, what: str) -> float:
    """A positive, finite rate in Hz, or InputError."""
    try:
        value = float(rate)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, not {rate!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise InputError(f"{what} must be a positive number of Hz, not {rate!r}")
    return value
