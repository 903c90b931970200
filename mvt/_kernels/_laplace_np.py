"""The NumPy backend of :mod:`mvt._kernels._laplace`: the kernel source is already one
whole-array expression, so this is the same expression (bit-identical results)."""

from __future__ import annotations

import numpy as np

__all__ = ["laplace"]


def laplace(p: np.ndarray, out: np.ndarray) -> None:
    """out = the 5-point Laplacian of the zero-padded plane ``p`` (``(H+2, W+2)`` float64),
    as ``_laplace.laplace``."""
    out[:] = (4.0 * p[1:-1, 1:-1] - p[:-2, 1:-1] - p[2:, 1:-1]) - p[1:-1, :-2] - p[1:-1, 2:]
