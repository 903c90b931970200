"""Kernel: voting in the linear Hough accumulator (ihough, ihough_xy).

Hot because every edge point votes once per angle: a 2048x2048 edge image has of the order of
10^5 edge points, times 64..180 angles, far too many votes for a loop in the interpreter.
"""

#pythran export hough_vote(float[], float[], float[], float[], float[], float, float, int)
#pythran export edge_points(float[:, :] order(C), float, int)
import numpy as np


def edge_points(mag, thresh, border):
    """Columns, rows and values of the pixels with ``|mag| > thresh`` at least ``border`` pixels
    from every edge of the image, in row-major order (as ``numpy.nonzero``)."""
    n = mag.shape[0]
    m = mag.shape[1]
    count = 0
    for i in range(border, n - border):
        for j in range(border, m - border):
            if abs(mag[i, j]) > thresh:
                count += 1
    x = np.empty(count)
    y = np.empty(count)
    w = np.empty(count)
    k = 0
    for i in range(border, n - border):
        for j in range(border, m - border):
            v = abs(mag[i, j])
            if v > thresh:
                x[k] = j
                y[k] = i
                w[k] = v
                k += 1
    return x, y, w


def hough_vote(x, y, w, costh, sinth, dmin, dinc, nd):
    """Accumulate the votes of points ``(x[i], y[i])`` with weights ``w[i]``.

    For every point and every angle ``k`` the offset is ``d = y cos(theta_k) + x sin(theta_k)``;
    the cell row is ``round((d - dmin) / dinc)`` rounded half away from zero (MATLAB ``round``),
    and the vote is added only when ``0 <= row < nd`` (the others are clipped silently). Returns
    the ``(nd, nth)`` float64 accumulator, rows offset, columns angle.
    """
    nth = costh.shape[0]
    n = x.shape[0]
    # angle-major: each angle's votes go to one contiguous row of the transposed accumulator;
    # the points are taken in blocks so that their offsets stay in the cache
    ht = np.zeros((nth, nd))
    blk = 8192
    t = np.empty(blk)
    for s0 in range(0, n, blk):
        s1 = min(s0 + blk, n)
        nb = s1 - s0
        xb = x[s0:s1]
        yb = y[s0:s1]
        wb = w[s0:s1]
        for k in range(nth):
            ck = costh[k]
            sk = sinth[k]
            row = ht[k]
            for i in range(nb):
                t[i] = (yb[i] * ck + xb[i] * sk - dmin) / dinc
            for i in range(nb):
                ti = t[i]
                # MATLAB round(ti), exactly: for ti >= 0.5, ti + 0.5 is exact or rounds to a
                # value with the same integer part; below 0.5 it can round up to 1
                # (0.49999999999999994 + 0.5 == 1.0), so (-0.5, 0.5) is taken on its own.
                # round(-0.5) = -1 and everything below is dropped. The test against nd is
                # made in floating point, before the conversion: int() of a value beyond the
                # int64 range (a point at 4e42) is undefined in C++ and gave a negative row,
                # a write before the accumulator (ASan, atheris hough harness; issue 26).
                if ti >= 0.5:
                    if ti + 0.5 < nd:
                        row[int(ti + 0.5)] += wb[i]
                elif ti > -0.5:
                    row[0] += wb[i]
    return ht.T.copy()
