"""Checks on user-supplied arrays: a clear InputError instead of a failure deep inside numpy."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from empathy_rules.errors import InputError

__all__ = [
    "MAX_AUDIO_RATE",
    "MAX_FRAME_RATE",
    "MAX_STEP_RATE",
    "MAX_TOUCH_RATE",
    "MIN_STEP_RATE",
    "MIN_TOUCH_RATE",
    "as_finite_array",
    "check_rate",
]

MAX_AUDIO_RATE = 384_000.0
"""Highest audio sample rate accepted (Hz): no microphone records faster, and the frame
sizes a rate implies (window, rhythm frame) stay small."""

MAX_TOUCH_RATE = 100_000.0
"""Highest touch sample rate accepted (Hz per sensor)."""

MAX_STEP_RATE = 1_000.0
"""Most engine steps per second (the device profile's ``step_rate`` has the same bound)."""

MIN_TOUCH_RATE = 1.0
"""Lowest touch sample rate accepted (Hz per sensor)."""

MIN_STEP_RATE = 0.1
"""Fewest engine steps per second (as the profile's ``step_rate``)."""

MAX_FRAME_RATE = 1_000.0
"""Highest video frame rate accepted (frames per second)."""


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
    if not array.size or float(np.abs(array).max()) <= max_abs:  # NaN compares false
        return array
    finite = np.isfinite(array)
    if not finite.all():
        bad = np.argwhere(~finite)[0]
        where = ", ".join(str(int(i)) for i in bad)
        raise InputError(
            f"{what} contain a non-finite value ({array[tuple(bad)]}) at index {where}"
        )
    raise InputError(f"{what} contain values beyond ±{max_abs:g}")


def check_rate(
    rate: float, what: str, high: float | None = None, *, low: float | None = None
) -> float:
    """A positive, finite rate in Hz (from ``low`` to ``high`` when given), or InputError."""
    try:
        value = float(rate)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, not {rate!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise InputError(f"{what} must be a positive number of Hz, not {rate!r}")
    if high is not None and value > high:
        raise InputError(f"{what} must be at most {high:g} Hz, not {value:g}")
    if low is not None and value < low:
        raise InputError(f"{what} must be at least {low:g} Hz, not {value:g}")
    return value
