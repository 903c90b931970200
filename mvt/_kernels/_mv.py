"""Two-view geometry (``mvt.multiview``): the conditioning of a pair of point sets and the
design matrix of the 8-point fundamental matrix, in one pass, with the bits of the NumPy code
of ``mvt.multiview._estimate.condition`` and ``fundamental._design`` (``_mv_np.py`` is that
code). The eigen/singular value decompositions stay in NumPy (no LAPACK here).

Point sets come flat, as ``p.ravel("K")`` of a contiguous (N, 2) array: ``rows`` True for a
C-ordered one (``x0, y0, x1, y1, ...``), False for a Fortran-ordered one (``x0, x1, ...,
y0, y1, ...``). NumPy sums the centroid of the first row by row (``add.accumulate``: left to
right from the first point) and of the second pairwise down each column (``add.reduce``):
both are reproduced here, and the mean distance is NumPy's pairwise sum too.
"""

import numpy as np

_LARGE = 1e100  # |x| <= _LARGE is False for inf and NaN too
_EPS = 2.220446049250313e-16  # np.finfo(np.float64).eps


def _block(a, o, n):
    """NumPy's sum of a run of at most 128: eight partial sums, then the rest in turn."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[o + i]
        return res
    r0, r1, r2, r3 = a[o], a[o + 1], a[o + 2], a[o + 3]
    r4, r5, r6, r7 = a[o + 4], a[o + 5], a[o + 6], a[o + 7]
    m = n - n % 8
    i = 8
    while i < m:
        r0 += a[o + i]
        r1 += a[o + i + 1]
        r2 += a[o + i + 2]
        r3 += a[o + i + 3]
        r4 += a[o + i + 4]
        r5 += a[o + i + 5]
        r6 += a[o + i + 6]
        r7 += a[o + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[o + i]
        i += 1
    return res


def _pairwise(a, o, n):
    """NumPy's pairwise sum of ``a[o:o + n]`` (``add.reduce`` of a contiguous float64 run,
    from 0): a run longer than 128 is the sum of its first ``n2`` (half of n, rounded down
    to a multiple of 8) and the rest, each summed so in turn; a run of at most 128 is
    :func:`_block`. The recursion runs on an explicit stack (depth below 64)."""
    if n <= 128:
        return _block(a, o, n)
    starts = np.zeros(64, dtype=np.int64)
    sizes = np.zeros(64, dtype=np.int64)
    stage = np.zeros(64, dtype=np.int64)  # 0: not started, 1: left half done, 2: both
    left = np.zeros(64)
    starts[0] = o
    sizes[0] = n
    d = 0
    val = 0.0
    while True:
        m = sizes[d]
        half = m // 2
        half -= half % 8
        if stage[d] == 0 and m > 128:  # the left half first
            stage[d] = 1
            starts[d + 1] = starts[d]
            sizes[d + 1] = half
            stage[d + 1] = 0
            d += 1
            continue
        if stage[d] == 1:  # val is the left half's sum: now the right half
            left[d] = val
            stage[d] = 2
            starts[d + 1] = starts[d] + half
            sizes[d + 1] = m - half
            stage[d + 1] = 0
            d += 1
            continue
        if stage[d] == 0:
            val = _block(a, starts[d], m)
        else:
            val = left[d] + val
        if d == 0:
            return val
        d -= 1


def _condition(p, rows, n, T, k, q):
    """Hartley's conditioning of the n points of flat ``p``: the similarity into ``T[k]``, the
    conditioned coordinates into ``q[2 k]`` (x) and ``q[2 k + 1]`` (y). False, before any
    arithmetic, when a coordinate is not finite or beyond 1e100 (where squares could
    overflow), and when the mean distance is 0 or the points are not certainly spread
    (``_estimate._spread_of``); nothing is then written."""
    for i in range(2 * n):
        if not abs(p[i]) <= _LARGE:
            return False
    if rows:
        cx = p[0]
        cy = p[1]
        for i in range(1, n):
            cx += p[2 * i]
            cy += p[2 * i + 1]
    else:
        cx = _pairwise(p, 0, n)
        cy = _pairwise(p, n, n)
    cx /= n
    cy /= n
    r = np.empty(n)
    sxx = 0.0
    sxy = 0.0
    syy = 0.0
    for i in range(n):
        if rows:
            dx = p[2 * i] - cx
            dy = p[2 * i + 1] - cy
        else:
            dx = p[i] - cx
            dy = p[n + i] - cy
        r[i] = np.sqrt(dx * dx + dy * dy)
        sxx += dx * dx
        sxy += dx * dy
        syy += dy * dy
    dist = _pairwise(r, 0, n) / n
    t = 1e-10 + 8.0 * n * _EPS
    if not (dist > 0 and sxx * syy - sxy * sxy > t * (sxx + syy) ** 2):
        return False
    s = np.sqrt(2.0) / dist
    tx = -s * cx
    ty = -s * cy
    for i in range(n):
        if rows:
            q[2 * k, i] = p[2 * i] * s + tx
            q[2 * k + 1, i] = p[2 * i + 1] * s + ty
        else:
            q[2 * k, i] = p[i] * s + tx
            q[2 * k + 1, i] = p[n + i] * s + ty
    T[k, 0, 0] = s
    T[k, 0, 1] = 0.0
    T[k, 0, 2] = tx
    T[k, 1, 0] = 0.0
    T[k, 1, 1] = s
    T[k, 1, 2] = ty
    T[k, 2, 0] = 0.0
    T[k, 2, 1] = 0.0
    T[k, 2, 2] = 1.0
    return True


#pythran export fmatrix_design(float64[:], bool, float64[:], bool, float64[:, :, :] order(C), float64[:, :] order(C))  # noqa: E501
def fmatrix_design(a, a_rows, b, b_rows, T, At):
    """Condition the point sets ``a`` and ``b`` (flat, N points each, see above) and write the
    8-point design matrix, transposed, into ``At`` (9, N): row ``3 i + j`` is ``qb[i]·qa[j]``
    for the conditioned ``qa = [xa, ya, 1]``, ``qb = [xb, yb, 1]`` (``fundamental._design``);
    the two similarities into ``T`` (2, 3, 3). Returns True when both sets are finite (and
    within 1e100), with a positive mean distance, and certainly not collinear; otherwise
    the caller decides by the NumPy code (which also says what is wrong)."""
    n = At.shape[1]
    # qa into rows 0, 1; qb into rows 2, 3
    if not (_condition(a, a_rows, n, T, 0, At) and _condition(b, b_rows, n, T, 1, At)):
        return False
    for i in range(n):
        xa = At[0, i]
        ya = At[1, i]
        xb = At[2, i]
        yb = At[3, i]
        At[0, i] = xb * xa
        At[1, i] = xb * ya
        At[2, i] = xb
        At[3, i] = yb * xa
        At[4, i] = yb * ya
        At[5, i] = yb
        At[6, i] = xa
        At[7, i] = ya
        At[8, i] = 1.0
    return True
