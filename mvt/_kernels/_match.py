"""Kernel: zero-mean normalised cross-correlation of a template over a search region (imatch).

Hot because the correlation ``sum(t * q)`` is needed at every offset of the search range, one
template-sized sum per offset. The window sums and sums of squares that normalise it are swept
down the region: each column's sums over the template's height are updated by the row that
enters and the row that leaves, and each output row's window sums are differences of their
running sums along the row. The working memory is a few rows, not two integral images of the
region as before: 23-25 % faster, and region-sized temporaries can cost page faults at every call.
"""

#pythran export zncc_search(float64[:, :] order(C), float64, float64[:, :] order(C), float64[:, :] order(C))  # noqa: E501
#pythran export zncc_template(float64[:], int64, int64, float64[:, :] order(C), int64)
#pythran export zncc_normalise(float64[:, :] order(C), int64, float64, float64[:, :] order(C), int64, int64, float64[:, :] order(C))  # noqa: E501
import numpy as np


def _pairwise_sum(a, lo, n):
    """``sum(a[lo:lo + n])`` added in the order of NumPy's ``np.add.reduce`` (its pairwise
    summation: blocks of at most 128 in eight interleaved sums, halves split at multiples of
    8), so that the result has its bits."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    if n <= 128:
        r0 = a[lo]
        r1 = a[lo + 1]
        r2 = a[lo + 2]
        r3 = a[lo + 3]
        r4 = a[lo + 4]
        r5 = a[lo + 5]
        r6 = a[lo + 6]
        r7 = a[lo + 7]
        m = n - n % 8
        for i in range(8, m, 8):
            r0 += a[lo + i]
            r1 += a[lo + i + 1]
            r2 += a[lo + i + 2]
            r3 += a[lo + i + 3]
            r4 += a[lo + i + 4]
            r5 += a[lo + i + 5]
            r6 += a[lo + i + 6]
            r7 += a[lo + i + 7]
        res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
        for i in range(m, n):
            res += a[lo + i]
        return res
    n2 = n // 2
    n2 -= n2 % 8
    return _pairwise_sum(a, lo, n2) + _pairwise_sum(a, lo + n2, n - n2)


def zncc_template(t, th, tw, rows, r0):
    """Take the mean out of the template ``t`` (``th * tw`` samples, row after row) in place,
    the mean being ``np.add.reduce(t) / t.size`` to the bit, and write the zero-mean template
    reversed in both directions into ``rows[r0:r0 + th, :tw]`` (unless ``rows`` has no rows:
    the direct sums need no reversed copy; nor is one written where it would not fit)."""
    n = t.shape[0]
    # the reduction starts from add's identity, 0.0 (which makes a sum of -0.0s +0.0)
    mean = (0.0 + _pairwise_sum(t, 0, n)) / n
    for k in range(n):
        t[k] = t[k] - mean
    if 0 < rows.shape[0] and r0 >= 0 and r0 + th <= rows.shape[0] and tw <= rows.shape[1] \
            and th * tw <= n:
        for u in range(th):
            ro = max(r0 + th - 1 - u, 0)
            for v in range(tw):
                rows[ro, tw - 1 - v] = t[u * tw + v]


def zncc_search(t, tss, region, out):
    """ZNCC of the zero-mean template ``t`` (sum of squares ``tss``) at every offset.

    ``region`` is ``(th + ny - 1, tw + nx - 1)`` for the ``(ny, nx)`` result ``out``, with
    ``out[i, j]`` the ZNCC of ``t`` with ``region[i:i+th, j:j+tw]``. A window (or template)
    with no variation has no defined ZNCC and scores -1 (never the best match).
    """
    th = t.shape[0]
    tw = t.shape[1]
    ny, nx = out.shape
    rw = region.shape[1]
    # The correlations at every offset, swept over the region as one flat array: num[i, j] is
    # acc[i * rw + j], and each template sample adds its multiple of the region shifted by
    # its own offset to all of them at once. The columns j >= nx are computed for nothing,
    # but the loop runs over whole rows, not over nx samples at a time (few when the search
    # is small), so it vectorises.
    flat = region.reshape(region.shape[0] * rw)
    n = (ny - 1) * rw + nx
    acc = np.zeros(ny * rw)
    for u in range(th):
        v = 0
        while v + 3 <= tw:
            # three samples per pass, added in the same order as one at a time: a third of
            # the loads and stores of acc
            t0 = t[u, v]
            t1 = t[u, v + 1]
            t2 = t[u, v + 2]
            o = max(u * rw + v, 0)
            for p in range(n):
                acc[p] = ((acc[p] + t0 * flat[o + p]) + t1 * flat[o + 1 + p]) + t2 * flat[o + 2 + p]
            v += 3
        while v < tw:
            tv = t[u, v]
            o = max(u * rw + v, 0)
            for p in range(n):
                acc[p] += tv * flat[o + p]
            v += 1
    zncc_normalise(acc.reshape(ny, rw), 0, tss, region, th, tw, out)


def zncc_normalise(num, j0, tss, region, th, tw, out):
    """ZNCC scores into ``out`` (``(ny, nx)``) from the correlations ``num[i, j0 + j] =
    sum(t * region[i:i+th, j:j+tw])`` of a zero-mean ``th x tw`` template with sum of squares
    ``tss`` (computed directly by :func:`zncc_search`, or by FFT elsewhere): each divided by
    ``sqrt(tss * var)``, ``var`` the window's sum of squared deviations, and clipped to
    [-1, 1] (rounding can step over); -1 for windows with no variation."""
    th = max(th, 0)    # known >= 0, so the offset loads below vectorise
    tw = max(tw, 0)
    j0 = max(j0, 0)
    n = th * tw
    rw = region.shape[1]
    ny, nx = out.shape
    c1 = np.zeros(rw)  # sums of region[i:i+th, j] and of its squares, for the current row i
    c2 = np.zeros(rw)
    p1 = np.zeros(rw + 1)  # running sums of c1, c2 along the row: p[j] = sum(c[:j])
    p2 = np.zeros(rw + 1)
    for u in range(th):
        for j in range(rw):
            v = region[u, j]
            c1[j] += v
            c2[j] += v * v
    for i in range(ny):
        if i > 0:
            out_row = max(i - 1, 0)
            in_row = max(i + th - 1, 0)
            for j in range(rw):
                a = region[out_row, j]
                b = region[in_row, j]
                c1[j] += b - a
                c2[j] += b * b - a * a
        s = 0.0
        q = 0.0
        for j in range(rw):
            s += c1[j]
            q += c2[j]
            p1[j + 1] = s
            p2[j + 1] = q
        for j in range(nx):
            sq = p1[j + tw] - p1[j]
            sqq = p2[j + tw] - p2[j]
            var = sqq - sq * sq / n
            # rounding can leave a tiny non-zero variance in a constant window. Without a
            # branch (so the loop vectorises): ok is 1.0 or 0.0, and the score
            # num / sqrt(tss * var) where ok, else -1, exactly
            ok = 1.0 * ((tss > 0.0) & (var > 1e-12 * sqq))
            score = ok * (num[i, j0 + j] / np.sqrt(ok * (tss * var) + (1.0 - ok))) - (1.0 - ok)
            out[i, j] = min(max(score, -1.0), 1.0)
