"""Argument checking shared by the package: numpy conversions with clear errors.

Wrong dtypes raise TypeError and wrong shapes ValueError, naming the argument, before any
value reaches the library.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

_REAL_KINDS = "biuf"
_INTEGER_KINDS = "biu"


def _dtype_error(name: str, array: np.ndarray, what: str) -> TypeError:
    return TypeError(f"{name} must hold {what}, not values of dtype {array.dtype}")


def _shape_text(shape: Sequence[Optional[int]]) -> str:
    return "(" + ", ".join("n" if d is None else str(d) for d in shape) + (",)" if len(shape) == 1 else ")")


def check_shape(array: np.ndarray, shape: Sequence[Optional[int]], name: str) -> None:
    """Raises ValueError unless array has `shape` (None matches any length)."""
    if array.ndim != len(shape) or any(d is not None and d != n for d, n in zip(shape, array.shape)):
        raise ValueError(f"{name} has shape {array.shape}, expected {_shape_text(shape)}")


def floats(value: Any, name: str, shape: Optional[Sequence[Optional[int]]] = None) -> np.ndarray:
    """`value` as a C-contiguous float64 array (checked against `shape` if given)."""
    array = np.asarray(value)
    if array.dtype.kind not in _REAL_KINDS:
        raise _dtype_error(name, array, "real numbers")
    array = np.ascontiguousarray(array, dtype=np.float64)
    if shape is not None:
        check_shape(array, shape, name)
    return array


def integers(value: Any, name: str, shape: Optional[Sequence[Optional[int]]] = None,
             dtype: Any = np.int32) -> np.ndarray:
    """`value` as a C-contiguous integer array of `dtype`; values must fit it."""
    array = np.asarray(value)
    if array.dtype.kind not in _INTEGER_KINDS:
        raise _dtype_error(name, array, "integers")
    info = np.iinfo(dtype)
    if array.size and (array.min() < info.min or array.max() > info.max):
        raise ValueError(f"{name} has values outside [{info.min}, {info.max}]")
    array = np.ascontiguousarray(array, dtype=dtype)
    if shape is not None:
        check_shape(array, shape, name)
    return array


def rows(value: Any, name: str, dim: Optional[int] = None) -> np.ndarray:
    """A point set: a 2-D float64 array of rows (a 1-D array is one row)."""
    array = floats(value, name)
    if array.ndim == 1:
        array = array.reshape(1, -1) if array.size else array.reshape(0, dim or 0)
    check_shape(array, (None, dim), name)
    return array


def index(value: Any, name: str, limit: int) -> int:
    """An int in [0, limit)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int, not {type(value).__name__}")
    if not 0 <= value < limit:
        raise ValueError(f"{name} is {value}, expected 0 <= {name} < {limit}")
    return int(value)


def count(value: Any, name: str, minimum: int = 0) -> int:
    """A non-negative whole number (>= minimum)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int, not {type(value).__name__}")
    if value < minimum:
        raise ValueError(f"{name} is {value}, expected at least {minimum}")
    return int(value)
