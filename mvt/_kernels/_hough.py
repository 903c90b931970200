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


def _offsets(xb, yb, ck, sk, dmin, dinc, nb, t):
    """``t[i] = (d - dmin) / dinc`` of the first ``nb`` points at one angle."""
    if dinc == 1.0:   # one-pixel offsets: v / 1.0 is v, bit for bit, and a division per
        for i in range(nb):   # vote took ~40 % of the time (divpd in the baseline build)
            t[i] = yb[i] * ck + xb[i] * sk - dmin
    else:
        for i in range(nb):
            t[i] = (yb[i] * ck + xb[i] * sk - dmin) / dinc


def hough_vote(x, y, w, costh, sinth, dmin, dinc, nd):
    """Accumulate the votes of points ``(x[i], y[i])`` with weights ``w[i]``.

    For every point and every angle ``k`` the offset is ``d = y cos(theta_k) + x sin(theta_k)``;
    the cell row is ``round((d - dmin) / dinc)`` rounded half away from zero (MATLAB ``round``),
    and the vote is added only when ``0 <= row < nd`` (the others are clipped silently). Returns
    the ``(nd, nth)`` float64 accumulator, rows offset, columns angle.

    Each cell receives its votes in point order, whatever the blocking, so the sums do not
    depend on it. Four angles are voted in one pass over the points: the adds to one cell
    follow each other through memory (each waits for the last store), and the four rows'
    chains overlap (512x512 edge image, 180 angles: 11.7 -> 10.2 ms; without branches, into a
    spare cell past the end, 13.3 ms)."""
    nth = costh.shape[0]
    n = x.shape[0]
    # angle-major: each angle's votes go to one contiguous row of the transposed accumulator;
    # the points are taken in blocks so that their offsets stay in the cache
    ht = np.zeros((nth, nd))
    blk = 2048
    t0 = np.empty(blk)
    t1 = np.empty(blk)
    t2 = np.empty(blk)
    t3 = np.empty(blk)
    for s0 in range(0, n, blk):
        s1 = min(s0 + blk, n)
        nb = s1 - s0
        xb = x[s0:s1]
        yb = y[s0:s1]
        wb = w[s0:s1]
        for k in range(0, nth, 4):
            m = nth - k                     # angles left: rows k .. k + min(m, 4) - 1
            k1 = min(k + 1, nth - 1)
            k2 = min(k + 2, nth - 1)
            k3 = min(k + 3, nth - 1)
            _offsets(xb, yb, costh[k], sinth[k], dmin, dinc, nb, t0)
            _offsets(xb, yb, costh[k1], sinth[k1], dmin, dinc, nb, t1)
            _offsets(xb, yb, costh[k2], sinth[k2], dmin, dinc, nb, t2)
            _offsets(xb, yb, costh[k3], sinth[k3], dmin, dinc, nb, t3)
            r0 = ht[k]
            r1 = ht[k1]
            r2 = ht[k2]
            r3 = ht[k3]
            for i in range(nb):
                wi = wb[i]
                # MATLAB round(ti), exactly: for ti >= 0.5, ti + 0.5 is exact or rounds to a
                # value with the same integer part; below 0.5 it can round up to 1
                # (0.49999999999999994 + 0.5 == 1.0), so (-0.5, 0.5) is taken on its own.
                # round(-0.5) = -1 and everything below is dropped. The test against nd is
                # made in floating point, before the conversion: int() of a value beyond the
                # int64 range (a point at 4e42) is undefined in C++ and gave a negative row,
                # a write before the accumulator (ASan, atheris hough harness; issue 26).
                ti = t0[i]
                if ti >= 0.5:
                    if ti + 0.5 < nd:
                        r0[int(ti + 0.5)] += wi
                elif ti > -0.5:
                    r0[0] += wi
                if m > 1:
                    ti = t1[i]
                    if ti >= 0.5:
                        if ti + 0.5 < nd:
                            r1[int(ti + 0.5)] += wi
                    elif ti > -0.5:
                        r1[0] += wi
                if m > 2:
                    ti = t2[i]
                    if ti >= 0.5:
                        if ti + 0.5 < nd:
                            r2[int(ti + 0.5)] += wi
                    elif ti > -0.5:
                        r2[0] += wi
                if m > 3:
                    ti = t3[i]
                    if ti >= 0.5:
                        if ti + 0.5 < nd:
                            r3[int(ti + 0.5)] += wi
                    elif ti > -0.5:
                        r3[0] += wi
    return ht.T.copy()
