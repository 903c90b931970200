"""The NumPy backend of :mod:`mvt._kernels._colour`: the 3x3 matrix applied to blocks of
pixels, one output column at a time, in the kernel's order of sums (bit-identical results).
Blocks of 32768 pixels keep the strided reads of the channels and the temporaries in the cache
(a 512x512 image 1.5x faster than in one block).
"""

from __future__ import annotations

import numpy as np

__all__ = ["apply3x3"]

_BLOCK = 32768


def apply3x3(rows: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``out[i] = m @ rows[i]`` for ``(N, 3)`` float64 ``rows``, each sum left to right
    (``(m[j, 0] r + m[j, 1] g) + m[j, 2] b``)."""
    n = rows.shape[0]
    out = np.empty((n, 3))
    acc = np.empty(min(n, _BLOCK))
    tmp = np.empty_like(acc)
    for s in range(0, n, _BLOCK):
        c = rows[s:s + _BLOCK].T
        a, t = acc[:c.shape[1]], tmp[:c.shape[1]]
        for j in range(3):
            np.multiply(m[j, 0], c[0], out=a)
            np.multiply(m[j, 1], c[1], out=t)
            a += t
            np.multiply(m[j, 2], c[2], out=t)
            a += t
            out[s:s + c.shape[1], j] = a
    return out
