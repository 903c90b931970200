"""subpixel: refine the peak of a sampled surface to sub-pixel precision.

References
----------
Machine Vision Toolbox Release 2 manual: subpixel.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._util import check_image, check_int, log

__all__ = ["SubpixelOffset", "subpixel"]


class SubpixelOffset(NamedTuple):
    """The result of :func:`subpixel`: offsets in pixels to add to the integer peak."""

    ddx: float
    ddy: float


def subpixel(surf: Any, dx: int | None = None, dy: int | None = None) -> SubpixelOffset:
    """Sub-pixel offset of a peak by fitting a parabola through it and its two neighbours.

    Along each axis, with ``zW, zC, zE`` the values left of, at and right of the peak (and
    ``zN, zS`` above and below)::

        ddx = (zE - zW) / (2 (2 zC - zW - zE))
        ddy = (zS - zN) / (2 (2 zC - zN - zS))

    the vertex of the parabola through the three samples.

    Parameters
    ----------
    surf : (H, W) array_like, any real dtype
        The surface, e.g. a correlation score from :func:`imatch`. To refine a minimum, pass
        ``-surf``.
    dx, dy : int, optional
        The integer peak: column and row (0-based). Default: the largest element of ``surf``
        (the first in column-major order, as :func:`max2d`).

    Returns
    -------
    SubpixelOffset(ddx, ddy)
        Offsets in pixels, each in ``[-1, 1]``, to add to ``(dx, dy)``. Both are 0 when the peak
        is on the outermost row or column (no neighbour on one side), and both are reset to 0
        (with a message to the ``mvt`` logger) when either exceeds 1 in magnitude, which means
        ``(dx, dy)`` was not a peak. An axis with a flat top (zero curvature) gets 0.

    Examples
    --------
    >>> x, y = np.meshgrid(np.arange(9.0), np.arange(7.0))
    >>> surf = -((x - 4.3) ** 2) - (y - 2.8) ** 2          # a paraboloid peaking at (4.3, 2.8)
    >>> tuple(round(v, 12) for v in subpixel(surf))
    (0.3, -0.2)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: subpixel. Release 2's default (no peak given)
    failed, its range check excluded the second-to-last row and column, and its sanity check
    fired only for ``|ddx| < 1 and |ddy| > 1`` (docs/differences-from-r2.md).
    """
    z = check_image(surf, "subpixel", "surf", ndim=(2,)).astype(np.float64)
    if not np.all(np.isfinite(z)):
        raise ValueError("subpixel: argument 'surf' contains NaN or infinite values")
    nr, nc = z.shape
    if (dx is None) != (dy is None):
        raise TypeError("subpixel: give both 'dx' and 'dy', or neither")
    if dx is None:
        dx, dy = divmod(int(np.argmax(z.T)), nr)
    else:
        dx = check_int(dx, "subpixel", "dx", min=0, max=nc - 1)
        dy = check_int(dy, "subpixel", "dy", min=0, max=nr - 1)
    ddx = ddy = 0.0
    if 1 <= dx <= nc - 2 and 1 <= dy <= nr - 2:
        zc = z[dy, dx]
        zw, ze = z[dy, dx - 1], z[dy, dx + 1]
        zn, zs = z[dy - 1, dx], z[dy + 1, dx]
        cx, cy = 2 * zc - zw - ze, 2 * zc - zn - zs
        ddx = float(0.5 * (ze - zw) / cx) if cx != 0 else 0.0
        ddy = float(0.5 * (zs - zn) / cy) if cy != 0 else 0.0
        if abs(ddx) > 1 or abs(ddy) > 1:
            log.info("subpixel: interp too big (%g, %g) at (%d, %d): not a peak", ddx, ddy, dx, dy)
            ddx = ddy = 0.0
    return SubpixelOffset(ddx, ddy)
