"""Canny non-maximum suppression along the gradient direction (mvt.filters.canny.icanny).

The wrapper passes C-contiguous float64 arrays of one shape (H, W) with H, W >= 1; the
outermost rows and columns are never examined (they have no neighbour on one side) and stay 0.
"""

import numpy as np


#pythran export nms(float64[:,:], float64[:,:], float64[:,:])
def nms(gx, gy, mag):
    """Keep ``mag`` where it is a maximum along the gradient direction, else 0.

    The two neighbours one pixel away along ``(gx, gy)`` (x along columns, y down rows) are
    linearly interpolated between the two nearest of the 8 neighbours. A pixel is kept when
    ``mag > 0``, ``mag >= the neighbour up the gradient`` and ``mag > the one down it``, so a
    two-pixel plateau gives one edge pixel, not two.
    """
    h, w = mag.shape
    out = np.zeros((h, w))
    for r in range(1, h - 1):
        for c in range(1, w - 1):
            m = mag[r, c]
            if m <= 0.0:
                continue
            dx = gx[r, c]
            dy = gy[r, c]
            sx = 1 if dx >= 0.0 else -1
            sy = 1 if dy >= 0.0 else -1
            ax = abs(dx)
            ay = abs(dy)
            if ax >= ay:
                t = ay / ax
                up = (1.0 - t) * mag[r, c + sx] + t * mag[r + sy, c + sx]
                down = (1.0 - t) * mag[r, c - sx] + t * mag[r - sy, c - sx]
            else:
                t = ax / ay
                up = (1.0 - t) * mag[r + sy, c] + t * mag[r + sy, c + sx]
                down = (1.0 - t) * mag[r - sy, c] + t * mag[r - sy, c - sx]
            if m >= up and m > down:
                out[r, c] = m
    return out
