"""Input checks shared by the public functions of railnb.

Validation happens once, at the public entry point; the private helpers that do the
arithmetic trust their inputs. Every error names the parameter, its unit, the valid
range and the value received, so the message says how to fix the call.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["real_array", "check", "as_output"]


def real_array(name: str, value) -> np.ndarray:
    """Return ``value`` as a float array, or raise ``TypeError`` if it is not real.

    Booleans, strings, ``None``, complex numbers and object arrays are refused: a
    stiffness of ``True`` or ``"80"`` is a bug in the caller, not a number.
    """
    if isinstance(value, (str, bytes, bool, np.bool_)) or value is None:
        raise TypeError(
            f"{name} must be a real number or an array of real numbers; "
            f"got {type(value).__name__} {value!r}"
        )
    if isinstance(value, numbers.Real):
        return np.asarray(float(value))
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged sequences and the like
        raise TypeError(
            f"{name} must be a real number or an array of real numbers; "
            f"got {type(value).__name__}"
        ) from exc
    if arr.dtype.kind not in "iuf":
        raise TypeError(
            f"{name} must be a real number or an array of real numbers; "
            f"got {type(value).__name__} of dtype {arr.dtype}"
        )
    return arr.astype(float, copy=False)


def _interval(low, high, low_open, high_open) -> str:
    lo = "-inf" if low is None else f"{low:g}"
    hi = "inf" if high is None else f"{high:g}"
    left = "(" if (low_open or low is None) else "["
    right = ")" if (high_open or high is None) else "]"
    return f"{left}{lo}, {hi}{right}"


def check(
    name: str,
    value,
    unit: str,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    hint: str = "",
) -> np.ndarray:
    """Validate ``value`` as finite reals in an interval and return it as a float array.

    Parameters
    ----------
    name : str
        The parameter's name, as the caller typed it.
    value : array_like
        What the caller passed.
    unit : str
        The parameter's unit, shown in brackets in the message (``"-"`` if none).
    low, high : float or None
        Bounds of the valid interval; ``None`` for unbounded.
    low_open, high_open : bool
        Whether the bounds themselves are excluded.
    hint : str
        An optional sentence appended to the message (what to do instead).

    Raises
    ------
    TypeError
        If ``value`` is not real (see :func:`real_array`).
    ValueError
        If any element is NaN, infinite or outside the interval. The message
        names the parameter, its unit, the interval and the first offending value.
    """
    if type(value) in _PLAIN:  # fast path for a plain number in range (not bool: its type is bool)
        v = float(value)
        if math.isfinite(v) and _inside(v, low, high, low_open, high_open):
            return np.asarray(v)
    arr = real_array(name, value)
    if arr.size:  # fast path: min and max decide (both are NaN if any element is)
        lo, hi = float(arr.min()), float(arr.max())
        if math.isfinite(lo) and math.isfinite(hi) and _inside(lo, low, high, low_open, high_open) \
                and _inside(hi, low, high, low_open, high_open):
            return arr
    bad = ~np.isfinite(arr)
    if low is not None:
        bad |= (arr <= low) if low_open else (arr < low)
    if high is not None:
        bad |= (arr >= high) if high_open else (arr > high)
    if bad.any():
        got = float(arr[bad].flat[0])
        where = "" if arr.ndim == 0 else f" (element {int(np.flatnonzero(bad.ravel())[0])})"
        got_text = repr(got) if math.isfinite(got) else str(got)
        message = (
            f"{name} [{unit}] must be a finite number in "
            f"{_interval(low, high, low_open, high_open)}; got {got_text}{where}."
        )
        if hint:
            message += " " + hint
        raise ValueError(message)
    return arr


_PLAIN = (float, int, np.float64)


def _inside(v, low, high, low_open, high_open) -> bool:
    if low is not None and (v <= low if low_open else v < low):
        return False
    return high is None or (v < high if high_open else v <= high)


def as_output(arr):
    """Scalars in, float out; arrays in, array out."""
    arr = np.asarray(arr)
    return float(arr) if arr.ndim == 0 else arr
