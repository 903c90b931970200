"""Kernel: zero-mean normalised cross-correlation of a template over a search region (imatch).

Hot because the correlation ``sum(t * q)`` is needed at every offset of the search range, one
template-sized sum per offset; the window sums and sums of squares come from running sums
(integral images) computed once for the whole region.
"""

#pythran export zncc_search(float64[:, :] order(C), float64, float64[:, :] order(C), int64, int64)
#pythran export zncc_normalise(float64[:, :] order(C), float64, float64[:, :] order(C), int64, int64)  # noqa: E501
import numpy as np


def zncc_search(t, tss, region, ny, nx):
    """ZNCC of the zero-mean template ``t`` (sum of squares ``tss``) at every offset.

    ``region`` is ``(th + ny - 1, tw + nx - 1)``; the result ``s`` is ``(ny, nx)`` with
    ``s[i, j]`` the ZNCC of ``t`` with ``region[i:i+th, j:j+tw]``. A window (or template) with
    no variation has no defined ZNCC and scores -1 (never the best match).
    """
    th = t.shape[0]
    tw = t.shape[1]
    num = np.empty((ny, nx))
    acc = np.zeros(nx)
    for i in range(ny):
        # the correlations of output row i, swept along the row (a contiguous inner loop)
        acc[:] = 0.0
        for u in range(th):
            for v in range(tw):
                tv = t[u, v]
                for j in range(nx):
                    acc[j] += tv * region[i + u, j + v]
        num[i] = acc
    return zncc_normalise(num, tss, region, th, tw)


def zncc_normalise(num, tss, region, th, tw):
    """ZNCC scores from the correlations ``num[i, j] = sum(t * region[i:i+th, j:j+tw])`` of a
    zero-mean ``th x tw`` template with sum of squares ``tss`` (computed directly by
    :func:`zncc_search`, or by FFT elsewhere): each divided by ``sqrt(tss * var)``, the window's
    variance sum from running sums, and clipped to [-1, 1] (rounding can step over); -1 for
    windows with no variation."""
    th = max(th, 0)    # known >= 0, so the offset loads below vectorise
    tw = max(tw, 0)
    n = th * tw
    rh = region.shape[0]
    rw = region.shape[1]
    ny = num.shape[0]
    nx = num.shape[1]
    # integral images with a zero first row and column: S[i, j] = sum(region[:i, :j])
    s1 = np.zeros((rh + 1, rw + 1))
    s2 = np.zeros((rh + 1, rw + 1))
    for i in range(rh):
        a = 0.0
        b = 0.0
        for j in range(rw):
            v = region[i, j]
            a += v
            b += v * v
            s1[i + 1, j + 1] = s1[i, j + 1] + a
            s2[i + 1, j + 1] = s2[i, j + 1] + b
    out = np.empty((ny, nx))
    for i in range(ny):
        for j in range(nx):
            sq = s1[i + th, j + tw] - s1[i, j + tw] - s1[i + th, j] + s1[i, j]
            sqq = s2[i + th, j + tw] - s2[i, j + tw] - s2[i + th, j] + s2[i, j]
            var = sqq - sq * sq / n
            # rounding can leave a tiny non-zero variance in a constant window. Without a
            # branch (so the loop vectorises): ok is 1.0 or 0.0, and the score
            # num / sqrt(tss * var) where ok, else -1, exactly
            ok = 1.0 * ((tss > 0.0) & (var > 1e-12 * sqq))
            score = ok * (num[i, j] / np.sqrt(ok * (tss * var) + (1.0 - ok))) - (1.0 - ok)
            out[i, j] = min(max(score, -1.0), 1.0)
    return out
