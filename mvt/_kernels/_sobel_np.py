"""The NumPy backend of :mod:`mvt._kernels._sobel`: the kernel source is already whole-array
expressions, so these are the same expressions (bit-identical results)."""

from __future__ import annotations

import numpy as np

__all__ = ["sobel_mag", "sobel_xy"]


def sobel_xy(p: np.ndarray, ih: np.ndarray, iv: np.ndarray) -> None:
    """``ih``, ``iv``: the Sobel gradients of the zero-padded ``p``, as ``_sobel.sobel_xy``."""
    ih[:] = ((p[:-2, 2:] + 2.0 * p[1:-1, 2:] + p[2:, 2:])
             - (p[:-2, :-2] + 2.0 * p[1:-1, :-2] + p[2:, :-2]))
    iv[:] = ((p[2:, :-2] + 2.0 * p[2:, 1:-1] + p[2:, 2:])
             - (p[:-2, :-2] + 2.0 * p[:-2, 1:-1] + p[:-2, 2:]))


def sobel_mag(p: np.ndarray, out: np.ndarray) -> None:
    """out = ``sqrt(ih**2 + iv**2)``, as ``_sobel.sobel_mag``."""
    ih = ((p[:-2, 2:] + 2.0 * p[1:-1, 2:] + p[2:, 2:])
          - (p[:-2, :-2] + 2.0 * p[1:-1, :-2] + p[2:, :-2]))
    iv = ((p[2:, :-2] + 2.0 * p[2:, 1:-1] + p[2:, 2:])
          - (p[:-2, :-2] + 2.0 * p[:-2, 1:-1] + p[:-2, 2:]))
    np.sqrt(ih ** 2 + iv ** 2, out=out)
