"""Fixed and binary kernels: klaplace, kcircle.

References
----------
Machine Vision Toolbox Release 2 manual: klaplace, kcircle.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._util import check_int, check_real, describe
from .gaussian import MAX_HALF_WIDTH

__all__ = ["kcircle", "klaplace"]


def klaplace() -> np.ndarray:
    """The 3x3 Laplacian kernel ``[[0, -1, 0], [-1, 4, -1], [0, -1, 0]]`` (float64).

    Examples
    --------
    >>> klaplace()
    array([[ 0., -1.,  0.],
           [-1.,  4., -1.],
           [ 0., -1.,  0.]])
    """
    return np.array([[0.0, -1.0, 0.0], [-1.0, 4.0, -1.0], [0.0, -1.0, 0.0]])


def kcircle(r: float | Any, w: int | None = None) -> np.ndarray:
    """Circular mask (disc) or annulus.

    Parameters
    ----------
    r : float or (rmin, rmax)
        Radius of the disc in pixels; with two values, the inner and outer radii of an annulus.
    w : int, optional
        Full width of the (w, w) result. Default ``2*floor(r) + 1`` (``2*floor(rmax) + 1``).
        The centre is pixel ``(w - 1) // 2`` on both axes, so an even ``w`` puts the disc one
        pixel up and left of the middle, as in Release 2.

    Returns
    -------
    (w, w) ndarray of float64
        1 where the distance ``d`` from the centre is ``d <= r`` (annulus: ``rmin < d <= rmax``),
        else 0.

    Examples
    --------
    >>> kcircle(3).sum(axis=1)
    array([1., 5., 5., 7., 5., 5., 1.])
    """
    try:
        radii = np.asarray(r)
    except (ValueError, TypeError):                     # a ragged list
        radii = np.asarray(None)
    if radii.dtype.kind not in "iuf" or radii.size not in (1, 2):
        raise (TypeError if radii.dtype.kind not in "iuf" else ValueError)(
            f"kcircle: argument 'r' must be a radius or (rmin, rmax), got {describe(r)}"
        )
    if radii.size == 1:
        rmin, rmax = None, check_real(radii.item(), "kcircle", "r", nonnegative=True)
    else:
        rmin = check_real(radii.flat[0], "kcircle", "r[0]", nonnegative=True)
        rmax = check_real(radii.flat[1], "kcircle", "r[1]", nonnegative=True)
        if rmin > rmax:
            raise ValueError(f"kcircle: inner radius {rmin} is larger than outer radius {rmax}")
    if w is None:
        w = 2 * math.floor(rmax) + 1
    w = check_int(w, "kcircle", "w", min=1, max=2 * MAX_HALF_WIDTH + 1)
    c = (w - 1) // 2
    i = np.arange(w) - c
    d = np.hypot(i[:, np.newaxis], i[np.newaxis, :])
    mask = d <= rmax
    if rmin is not None:
        mask &= d > rmin
    return mask.astype(np.float64)
