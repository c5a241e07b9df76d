"""Checks of the arrays handed to the C++ library: shape, dtype, finiteness, size."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ._errors import InputError


def points_array(values: object, name: str = "xyz") -> np.ndarray:
    """`values` as a C-contiguous float64 array of shape (n, 3) with n >= 1 and finite entries."""
    array = np.asarray(values)
    if array.dtype == object or not (
        np.issubdtype(array.dtype, np.floating) or np.issubdtype(array.dtype, np.integer)
    ):
        raise InputError(f"{name}: expected a numeric array, got dtype {array.dtype}")
    if array.ndim != 2 or array.shape[1] != 3:
        raise InputError(f"{name}: expected shape (n, 3), got {array.shape}")
    if array.shape[0] == 0:
        raise InputError(f"{name}: the cloud is empty (no points)")
    array = np.ascontiguousarray(array, dtype=np.float64)
    finite = np.isfinite(array).all(axis=1)
    if not finite.all():
        row = int(np.flatnonzero(~finite)[0])
        raise InputError(
            f"{name}: point {row} has a non-finite coordinate ({', '.join(map(repr, array[row].tolist()))})"
        )
    return array


def optional_normals(values: object, count: int) -> Optional[np.ndarray]:
    """Normals matching `count` points, or None."""
    if values is None:
        return None
    normals = points_array(values, "normals")
    if normals.shape[0] != count:
        raise InputError(f"normals: {normals.shape[0]} rows for {count} points")
    return normals


def optional_classification(values: object, count: int) -> Optional[np.ndarray]:
    """ASPRS class codes (integers 0-255) matching `count` points, or None."""
    if values is None:
        return None
    array = np.asarray(values)
    if not np.issubdtype(array.dtype, np.integer):
        raise InputError(f"classification: expected integer class codes, got dtype {array.dtype}")
    if array.ndim != 1 or array.shape[0] != count:
        raise InputError(f"classification: expected shape ({count},), got {array.shape}")
    if array.size and (array.min() < 0 or array.max() > 255):
        raise InputError("classification: class codes must be in 0-255")
    return np.ascontiguousarray(array, dtype=np.uint8)
