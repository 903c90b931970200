"""Kernel: voting in the linear Hough accumulator (ihough, ihough_xy).

Hot because every edge point votes once per angle: a 2048x2048 edge image has of the order of
10^5 edge points, times 64..180 angles, far too many votes for a loop in the interpreter.
"""

#pythran export hough_vote(float[], float[], float[], float[], float[], float, float, int)
import numpy as np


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
                if ti > -0.5:  # round(ti) >= 0; round(-0.5) = -1 is dropped
                    r = int(ti)  # truncation: floor for ti >= 0, and 0 for -0.5 < ti < 0
                    if ti - r >= 0.5:  # exact half-away rounding (ti + 0.5 can round up)
                        r += 1
                    if r < nd:
                        row[r] += wb[i]
    return ht.T.copy()
