"""Synthetic 3-D objects: mkcube (vertices), mkcube2 (edges).

References
----------
Machine Vision Toolbox Release 2 manual: mkcube, mkcube2.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import as_array, check_real, describe

__all__ = ["mkcube", "mkcube2"]

# Corners of the unit cube [0, 1]^3, and its 12 edges in Release 2's order.
_VERTICES = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
_EDGES = np.array([
    [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1],
    [1, 1, 1, 0, 1, 1], [1, 1, 1, 1, 0, 1], [1, 1, 1, 1, 1, 0],
    [0, 0, 1, 0, 1, 1], [0, 0, 1, 1, 0, 1],
    [1, 0, 0, 1, 0, 1], [1, 0, 0, 1, 1, 0],
    [0, 1, 0, 0, 1, 1], [0, 1, 0, 1, 1, 0],
], dtype=float)


def _args(func: str, s: float, center: Any) -> tuple[float, np.ndarray]:
    s = check_real(s, func, "s", positive=True)
    c = as_array(center, func, "center")
    c = c.astype(float) if c.ndim and c.dtype.kind in "biuf" else None
    if c is None or c.shape != (3,) or not np.all(np.isfinite(c)):
        raise ValueError(f"{func}: argument 'center' must be a finite 3-vector, "
                         f"got {describe(center)}")
    return s, c


def mkcube(s: float = 1.0, center: Any = (0.0, 0.0, 0.0)) -> np.ndarray:
    """The 8 vertices of a cube.

    Parameters
    ----------
    s : float, default 1
        Side length.
    center : (3,) array_like, default (0, 0, 0)
        Centre of the cube.

    Returns
    -------
    (8, 3) ndarray of float64
        One vertex ``[x, y, z]`` per row, x varying fastest.

    Examples
    --------
    >>> mkcube(2, [0, 0, 5])[[0, -1]]
    array([[-1., -1.,  4.],
           [ 1.,  1.,  6.]])
    """
    s, c = _args("mkcube", s, center)
    return (_VERTICES - 0.5) * s + c


def mkcube2(s: float = 1.0, center: Any = (0.0, 0.0, 0.0)) -> np.ndarray:
    """The 12 edges of a cube, as line segments for :func:`mvt.gcamera`.

    Parameters
    ----------
    s : float, default 1
        Side length.
    center : (3,) array_like, default (0, 0, 0)
        Centre of the cube.

    Returns
    -------
    (12, 6) ndarray of float64
        One edge per row: ``[x0, y0, z0, x1, y1, z1]``, start then end, in Release 2's order.

    Examples
    --------
    >>> e = mkcube2()
    >>> e.shape, float(np.abs(e).max())
    ((12, 6), 0.5)
    """
    s, c = _args("mkcube2", s, center)
    return (_EDGES - 0.5) * s + np.concatenate([c, c])
