"""The NumPy backend of :mod:`mvt._kernels._sobel`: the [1, 2, 1] smoothing of the padded image
down the columns (for ``ih``) and along the rows (for ``iv``) is made once, and each gradient
is a difference of two shifted copies of it: the kernel's expressions, term for term (``a +
2 b`` is ``2 b + a`` exactly), with a third of the passes. Bit-identical results.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sobel_mag", "sobel_xy"]

# output rows per pass: bands of ~128 KiB per float64 intermediate stay in the cache (a
# 512x512 magnitude 2-3x faster than in one band); every row is computed alike in any band
_BAND_BYTES = 1 << 17


def _bands(p: np.ndarray) -> range:
    return range(0, p.shape[0] - 2, max(4, _BAND_BYTES // (8 * p.shape[1])))


def _smoothed(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(p[y-1] + 2 p[y]) + p[y+1]`` down the columns and the same along the rows."""
    s = np.multiply(2.0, p[1:-1])
    s += p[:-2]
    s += p[2:]
    t = np.multiply(2.0, p[:, 1:-1])
    t += p[:, :-2]
    t += p[:, 2:]
    return s, t


def sobel_xy(p: np.ndarray, ih: np.ndarray, iv: np.ndarray) -> None:
    """``ih``, ``iv``: the Sobel gradients of the zero-padded ``p``, as ``_sobel.sobel_xy``."""
    rows = _bands(p).step
    for y in _bands(p):
        s, t = _smoothed(p[y:y + rows + 2])
        np.subtract(s[:, 2:], s[:, :-2], out=ih[y:y + rows])
        np.subtract(t[2:], t[:-2], out=iv[y:y + rows])


def sobel_mag(p: np.ndarray, out: np.ndarray) -> None:
    """out = ``sqrt(ih**2 + iv**2)``, as ``_sobel.sobel_mag``."""
    rows = _bands(p).step
    for y in _bands(p):
        s, t = _smoothed(p[y:y + rows + 2])
        ih = np.subtract(s[:, 2:], s[:, :-2])
        iv = np.subtract(t[2:], t[:-2])
        np.multiply(ih, ih, out=ih)
        np.multiply(iv, iv, out=iv)
        ih += iv
        np.sqrt(ih, out=out[y:y + rows])
