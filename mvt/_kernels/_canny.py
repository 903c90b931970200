"""Canny non-maximum suppression along the gradient direction, and hysteresis
(mvt.filters.canny.icanny).

The wrapper passes C-contiguous float64 arrays of one shape (H, W) with H, W >= 1. In ``nms``
the outermost rows and columns are never examined (they have no neighbour on one side) and
stay 0.
"""

import numpy as np


#pythran export nms(float64[:,:] order(C), float64[:,:] order(C), float64[:,:] order(C), float64[:,:] order(C))  # noqa: E501
def nms(gx, gy, mag, out):
    """out = ``mag`` where it is a maximum along the gradient direction (``out`` holds zeros on
    entry: NumPy's, on huge pages).

    The two neighbours one pixel away along ``(gx, gy)`` (x along columns, y down rows) are
    linearly interpolated between the two nearest of the 8 neighbours. A pixel is kept when
    ``mag > 0``, ``mag >= the neighbour up the gradient`` and ``mag > the one down it``, so a
    two-pixel plateau gives one edge pixel, not two.
    """
    h, w = mag.shape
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


#pythran export hysteresis(float64[:,:] order(C), float64, float64)
def hysteresis(e, th1, th0):
    """1 where a pixel is 8-connected to a seed (``e >= th1``) through pixels with ``e > th0``
    (seeds included), else 0 (uint8).

    A depth-first flood fill from every seed. Each pixel is marked before it is pushed, so the
    stack never holds more than H*W entries.
    """
    h, w = e.shape
    out = np.zeros((h, w), dtype=np.uint8)
    stack = np.zeros(h * w, dtype=np.int64)
    for r in range(h):
        for c in range(w):
            if out[r, c] != 0 or e[r, c] < th1:
                continue
            out[r, c] = 1
            stack[0] = r * w + c
            n = 1
            while n > 0:
                n -= 1
                pr = stack[n] // w
                pc = stack[n] % w
                for rr in range(max(pr - 1, 0), min(pr + 2, h)):
                    for cc in range(max(pc - 1, 0), min(pc + 2, w)):
                        if out[rr, cc] == 0 and (e[rr, cc] > th0 or e[rr, cc] >= th1):
                            out[rr, cc] = 1
                            stack[n] = rr * w + cc
                            n += 1
    return out
