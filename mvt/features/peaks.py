"""max2d: the interpolated position of the largest element of an image.

References
----------
Machine Vision Toolbox Release 2 manual: max2d.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._util import check_image

__all__ = ["Max2dResult", "max2d"]


class Max2dResult(NamedTuple):
    """The result of :func:`max2d`: the peak's fractional row and column (0-based)."""

    r: float
    c: float


def max2d(im: Any) -> Max2dResult:
    """Position of the largest element, refined by the centroid of its 3x3 neighbourhood.

    Parameters
    ----------
    im : (H, W) array_like, any real dtype
        E.g. a Hough accumulator or a correlation surface.

    Returns
    -------
    Max2dResult(r, c)
        Row and column (0-based, float). The integer peak is the first maximum in column-major
        order (lowest column, then lowest row, as MATLAB). If it is not on the outermost row or
        column, it is replaced by the centroid of the 3x3 neighbourhood weighted by the values
        themselves (no baseline is subtracted, so the pull towards the centre pixel depends on
        the surface's offset); if those weights do not sum to a positive number, the integer
        peak is returned.

    Examples
    --------
    >>> im = np.zeros((5, 6)); im[2, 3] = 2; im[2, 4] = 1; im[1, 3] = 1
    >>> max2d(im)
    Max2dResult(r=1.75, c=3.25)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: max2d.
    """
    z = check_image(im, "max2d", "im", ndim=(2,)).astype(np.float64)
    if np.isnan(z).any():
        raise ValueError("max2d: argument 'im' contains NaN")
    nr, nc = z.shape
    c, r = divmod(int(np.argmax(z.T)), nr)
    if 1 <= r <= nr - 2 and 1 <= c <= nc - 2:
        win = z[r - 1:r + 2, c - 1:c + 2]
        s = win.sum()
        if np.isfinite(s) and s > 0:
            off = np.array([-1.0, 0.0, 1.0])
            return Max2dResult(r + float(win.sum(axis=1) @ off / s),
                               c + float(win.sum(axis=0) @ off / s))
    return Max2dResult(float(r), float(c))
