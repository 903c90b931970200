"""Kernel: the raw moments up to second order and the bounding box of every region of a label image.

Hot because it visits every pixel of the label image (4 million for 2048x2048) and there may be
thousands of regions: one pass accumulates them all. The wrapper is ``mvt.features.blobs.iblobs``;
it passes a C-contiguous int32 label image with values 1..n only (and a float64 weight image of
the same shape). In the unweighted version each run of equal labels along a row is summed in
closed form.
"""

#pythran export moments(int32[:,:] order(C), int)
#pythran export moments_weighted(int32[:,:] order(C), int, float64[:,:] order(C))
import numpy as np


def moments(lab, n):
    """Raw moments and bounding boxes of labels 1..n of ``lab`` (0-based pixel coordinates).

    Returns ``(m, box)``: ``m[i] = [m00, m10, m01, m20, m02, m11]`` (float64, x the column and y
    the row) and ``box[i] = [minx, maxx, miny, maxy, first]`` (int64; ``first`` is the row-major
    index of the label's first pixel), for i = 0..n (row 0 unused).
    """
    h, w = lab.shape
    m = np.zeros((n + 1, 6), dtype=np.float64)
    box = np.zeros((n + 1, 5), dtype=np.int64)
    for i in range(n + 1):
        box[i, 0] = w
        box[i, 1] = -1
        box[i, 2] = h
        box[i, 3] = -1
    for r in range(h):
        y = float(r)
        c = 0
        while c < w:
            k = lab[r, c]
            c1 = c + 1
            while c1 < w and lab[r, c1] == k:
                c1 += 1
            # the run is x = c .. c1 - 1
            cnt = float(c1 - c)
            x0 = float(c)
            x1 = float(c1 - 1)
            sx = (x0 + x1) * cnt / 2.0
            sxx = (x1 * (x1 + 1.0) * (2.0 * x1 + 1.0) - (x0 - 1.0) * x0 * (2.0 * x0 - 1.0)) / 6.0
            m[k, 0] += cnt
            m[k, 1] += sx
            m[k, 2] += y * cnt
            m[k, 3] += sxx
            m[k, 4] += y * y * cnt
            m[k, 5] += y * sx
            if box[k, 1] == -1:
                box[k, 4] = r * w + c
            if c < box[k, 0]:
                box[k, 0] = c
            if c1 - 1 > box[k, 1]:
                box[k, 1] = c1 - 1
            if r < box[k, 2]:
                box[k, 2] = r
            box[k, 3] = r
            c = c1
    return m, box


def moments_weighted(lab, n, wt):
    """As :func:`moments`, each pixel weighted by ``wt`` (same shape as ``lab``)."""
    h, w = lab.shape
    m = np.zeros((n + 1, 6), dtype=np.float64)
    box = np.zeros((n + 1, 5), dtype=np.int64)
    for i in range(n + 1):
        box[i, 0] = w
        box[i, 1] = -1
        box[i, 2] = h
        box[i, 3] = -1
    for r in range(h):
        y = float(r)
        for c in range(w):
            k = lab[r, c]
            v = wt[r, c]
            x = float(c)
            m[k, 0] += v
            m[k, 1] += x * v
            m[k, 2] += y * v
            m[k, 3] += x * x * v
            m[k, 4] += y * y * v
            m[k, 5] += x * y * v
            if box[k, 1] == -1:
                box[k, 4] = r * w + c
            if c < box[k, 0]:
                box[k, 0] = c
            if c > box[k, 1]:
                box[k, 1] = c
            if r < box[k, 2]:
                box[k, 2] = r
            box[k, 3] = r
    return m, box
