"""The NumPy backend of :mod:`mvt._kernels._colour`: the 3x3 matrix applied to all pixels at
once, one column at a time, in the kernel's order of sums (bit-identical results)."""

from __future__ import annotations

import numpy as np

__all__ = ["apply3x3"]


def apply3x3(rows: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``out[i] = m @ rows[i]`` for ``(N, 3)`` float64 ``rows``, each sum left to right."""
    out = np.empty((rows.shape[0], 3))
    r, g, b = rows[:, 0], rows[:, 1], rows[:, 2]
    for j in range(3):
        out[:, j] = m[j, 0] * r + m[j, 1] * g + m[j, 2] * b
    return out
