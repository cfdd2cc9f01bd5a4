"""Argument checks shared by the public functions.

Each check names the argument and says what was expected, so that a wrong
input fails here with a readable message instead of deep in the C layer.
"""

from __future__ import annotations

import numpy as np


def real_array(a, name: str) -> np.ndarray:
    """``np.asarray(a)`` for real numbers (float or integer dtypes).

    Raises TypeError for anything else (complex, bool, object, strings), since
    a silent conversion would change the numbers.
    """
    try:
        arr = np.asarray(a)
    except (ValueError, TypeError) as e:  # ragged nested lists, odd objects
        raise ValueError(f"{name}: cannot be read as a numeric array ({e})") from None
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{name}: dtype {arr.dtype} is not a real number type")
    return arr


def camera(P, name: str) -> np.ndarray:
    """A 3x4 projection matrix as float64 (ints are exact, so they are accepted)."""
    arr = real_array(P, name)
    if arr.shape != (3, 4):
        raise ValueError(f"{name}: expected a 3x4 projection matrix, got shape {arr.shape}")
    return arr.astype(np.float64)


def sequence(a, name: str, ndim: int) -> list:
    """A list of per-view items from a list/tuple, or from an array whose first
    axis runs over the views (an ``ndim``-D array)."""
    if isinstance(a, np.ndarray):
        if a.ndim != ndim:
            raise ValueError(
                f"{name}: expected a sequence of per-view arrays or a {ndim}-D array, "
                f"got an array of shape {a.shape}"
            )
        return list(a)
    if isinstance(a, (str, bytes)) or not hasattr(a, "__len__"):
        raise TypeError(f"{name}: expected a sequence of per-view arrays, got {type(a).__name__}")
    return list(a)
