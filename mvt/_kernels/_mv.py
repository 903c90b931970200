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


def _centroid(p, rows, n):
    """``(ok, cx, cy)``: the centroid of the n points of flat ``p`` with NumPy's sums (see
    above); ok False, and nothing summed, when a coordinate is not finite or beyond 1e100."""
    for i in range(2 * n):
        if not abs(p[i]) <= _LARGE:
            return False, 0.0, 0.0
    if rows:
        cx = p[0]
        cy = p[1]
        for i in range(1, n):
            cx += p[2 * i]
            cy += p[2 * i + 1]
    else:
        cx = _pairwise(p, 0, n)
        cy = _pairwise(p, n, n)
    return True, cx / n, cy / n


def _scatter(p, rows, n, cx, cy, r):
    """The centred scatter ``(sxx, sxy, syy)`` of the n points of flat ``p`` about ``(cx,
    cy)``, summed in point order; each point's distance from it into ``r`` unless ``r`` is
    empty."""
    dists = r.shape[0] > 0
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
        if dists:
            r[i] = np.sqrt(dx * dx + dy * dy)
        sxx += dx * dx
        sxy += dx * dy
        syy += dy * dy
    return sxx, sxy, syy


def _spread(sxx, sxy, syy, n):
    """Whether the centred scatter of n points is certainly not that of collinear points
    (``_estimate._spread_of``)."""
    t = 1e-10 + 8.0 * n * _EPS
    return sxx * syy - sxy * sxy > t * (sxx + syy) ** 2


def _similarity(T, k, s, tx, ty):
    """``T[k]``: the similarity ``[[s, 0, tx], [0, s, ty], [0, 0, 1]]``."""
    T[k, 0, 0] = s
    T[k, 0, 1] = 0.0
    T[k, 0, 2] = tx
    T[k, 1, 0] = 0.0
    T[k, 1, 1] = s
    T[k, 1, 2] = ty
    T[k, 2, 0] = 0.0
    T[k, 2, 1] = 0.0
    T[k, 2, 2] = 1.0


def _condition(p, rows, n, T, k, q):
    """Hartley's conditioning of the n points of flat ``p``: the similarity into ``T[k]``, the
    conditioned coordinates into ``q[2 k]`` (x) and ``q[2 k + 1]`` (y). False, before any
    arithmetic, when a coordinate is not finite or beyond 1e100 (where squares could
    overflow), and when the mean distance is 0 or the points are not certainly spread
    (``_estimate._spread_of``); nothing is then written."""
    ok, cx, cy = _centroid(p, rows, n)
    if not ok:
        return False
    r = np.empty(n)
    sxx, sxy, syy = _scatter(p, rows, n, cx, cy, r)
    dist = _pairwise(r, 0, n) / n
    if not (dist > 0 and _spread(sxx, sxy, syy, n)):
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
    _similarity(T, k, s, tx, ty)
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


def _basis(p, idx, j, T, X, o):
    """``normaliser_batch`` and ``apply_batch`` of the sample ``p[idx[j]]`` into ``T[o]`` and
    the columns of ``X[o]`` (rows x, y, 1): every sum from 0, in the order of the points."""
    k = idx.shape[1]
    cx = 0.0
    cy = 0.0
    for t in range(k):
        i = idx[j, t]
        cx += p[i, 0]
        cy += p[i, 1]
    cx /= k
    cy /= k
    dist = 0.0
    for t in range(k):
        i = idx[j, t]
        dx = p[i, 0] - cx
        dy = p[i, 1] - cy
        dist += np.sqrt(dx * dx + dy * dy)
    dist /= k
    s = np.sqrt(2.0) / dist if dist > 0 else 1.0
    tx = -s * cx
    ty = -s * cy
    for t in range(k):
        i = idx[j, t]
        X[o, 0, t] = p[i, 0] * s + tx
        X[o, 1, t] = p[i, 1] * s + ty
        X[o, 2, t] = 1.0
    _similarity(T, o, s, tx, ty)


#pythran export homography_bases(float64[:, :] order(C), float64[:, :] order(C), int64[:, :] order(C), float64[:, :, :] order(C), float64[:, :, :] order(C))  # noqa: E501
def homography_bases(pa, pb, idx, S, X):
    """The B samples ``idx`` (B, k) of the points pa, pb (N, 2) conditioned
    (``_estimate.normaliser_batch``): the similarities of pa's into ``S[:B]``, of pb's into
    ``S[B:2B]``, and the conditioned homogeneous points ``[x, y, 1]`` as the columns of
    ``X[j]`` (pa's) and ``X[B + j]`` (pb's), (2B, 3, k)."""
    B = idx.shape[0]
    for j in range(B):
        _basis(pa, idx, j, S, X, j)
        _basis(pb, idx, j, S, X, B + j)


#pythran export homography_scale_bases(float64[:, :, :] order(C), float64[:, :] order(C), float64[:, :, :] order(C), bool[:])  # noqa: E501
def homography_scale_bases(X, lam, S, ok):
    """The projective bases ``M = X[:, :, :3]·diag(lam)`` of the B samples into ``S[2B:4B]``
    (pa's, then pb's), and ``ok[j]``: the four area ratios ``|lam|`` of sample j in both
    images within (1e-10, 1e10) of each other and of 1 (``homography._fit_batch``); a
    sample not ok gets the identity for both bases."""
    B = ok.shape[0]
    for j in range(B):
        ok[j] = _spread_basis(lam, j) and _spread_basis(lam, B + j)
    for j in range(2 * B):
        o = 2 * B + j
        if ok[j - B if j >= B else j]:
            for r in range(3):
                for c in range(3):
                    S[o, r, c] = X[j, r, c] * lam[j, c]
        else:
            for r in range(3):
                for c in range(3):
                    S[o, r, c] = 0.0
                S[o, r, r] = 1.0


def _spread_basis(lam, j):
    a0 = abs(lam[j, 0])
    a1 = abs(lam[j, 1])
    a2 = abs(lam[j, 2])
    if a0 != a0 or a1 != a1 or a2 != a2:  # NaN: a singular basis
        return False
    return min(min(a0, a1), min(a2, 1.0)) > 1e-10 * max(max(a0, a1), max(a2, 1.0))


#pythran export scale_unit33(float64[:, :, :] order(C), float64[:, :, :] order(C), bool[:])
def scale_unit33(M, out, other):
    """``M[j] / M[j, 2, 2]`` into ``out[j]`` for each 3x3 ``M[j]``, and ``other[j]`` True
    where ``|M[j, 2, 2]|`` is not above 1e-10 times its largest ``|element|`` (or an element
    is NaN): ``_estimate.scale_unit33`` scales those to unit norm instead."""
    for j in range(M.shape[0]):
        big = 0.0
        nan = False
        for r in range(3):
            for c in range(3):
                a = abs(M[j, r, c])
                if a != a:
                    nan = True
                elif a > big:
                    big = a
        m = M[j, 2, 2]
        other[j] = nan or not abs(m) > 1e-10 * big
        for r in range(3):
            for c in range(3):
                out[j, r, c] = M[j, r, c] / m


#pythran export homography_within(float64[:, :] order(C), float64[:, :] order(C), float64[:, :, :] order(C), float, float, bool, uint8[:, :] order(C))  # noqa: E501
def homography_within(p, q, H, lo, hi, both, mask):
    """``mask[r, i]``: 1 where the point p[i] mapped by ``H[r]`` (each sum left to right, then
    the division, as ``homtrans``) is certainly within the threshold of q[i] (its squared
    distance at most ``lo``), 0 where it is certainly not (beyond ``hi``), 2 where ``hypot``
    must decide (between them, or NaN; ``homography._within``, which computes it: glibc's
    ``hypot`` here would need glibc 2.35, beyond the wheel's manylinux_2_31). ``both``: only
    where ``mask[r, i]`` is 1 already, the others left 0. Returns the number of 2s."""
    n = p.shape[0]
    undecided = 0
    for r in range(H.shape[0]):
        h00, h01, h02 = H[r, 0, 0], H[r, 0, 1], H[r, 0, 2]
        h10, h11, h12 = H[r, 1, 0], H[r, 1, 1], H[r, 1, 2]
        h20, h21, h22 = H[r, 2, 0], H[r, 2, 1], H[r, 2, 2]
        for i in range(n):
            if both and mask[r, i] == 0:
                continue
            x = p[i, 0]
            y = p[i, 1]
            s = h20 * x + h21 * y + h22
            u = (h00 * x + h01 * y + h02) / s - q[i, 0]
            v = (h10 * x + h11 * y + h12) / s - q[i, 1]
            d2 = u * u + v * v
            if d2 <= lo:
                mask[r, i] = 1
            elif d2 > hi:
                mask[r, i] = 0
            else:  # near the threshold, or NaN
                mask[r, i] = 2
                undecided += 1
    return undecided


#pythran export homography_design(float64[:], bool, float64[:], bool, float64[:, :, :] order(C), float64[:, :] order(C), float64[:, :] order(C))  # noqa: E501
def homography_design(a, a_rows, b, b_rows, T, q, At):
    """:func:`fmatrix_design` for the homography: the two rows per correspondence of A h = 0
    (``homography._design``), transposed, into ``At`` (9, 2N); ``q`` (4, N) a scratch array
    for the conditioned coordinates."""
    n = q.shape[1]
    if not (_condition(a, a_rows, n, T, 0, q) and _condition(b, b_rows, n, T, 1, q)):
        return False
    for i in range(n):
        xe = q[0, i]
        ye = q[1, i]
        xd = q[2, i]
        yd = q[3, i]
        c = 2 * i
        At[0, c] = xe
        At[1, c] = ye
        At[2, c] = 1.0
        At[3, c] = 0.0
        At[4, c] = 0.0
        At[5, c] = 0.0
        At[6, c] = -xe * xd
        At[7, c] = -ye * xd
        At[8, c] = -xd
        c += 1
        At[0, c] = 0.0
        At[1, c] = 0.0
        At[2, c] = 0.0
        At[3, c] = xe
        At[4, c] = ye
        At[5, c] = 1.0
        At[6, c] = -xe * yd
        At[7, c] = -ye * yd
        At[8, c] = -yd
    return True


#pythran export points_spread(float64[:], bool, int)
def points_spread(p, rows, n):
    """True when the n points of flat ``p`` (as for :func:`fmatrix_design`) are finite
    (within 1e100) and certainly not collinear (``_estimate._spread``, on the centred
    coordinates); False leaves the decision to ``_estimate.check_pair``."""
    ok, cx, cy = _centroid(p, rows, n)
    if not ok:
        return False
    sxx, sxy, syy = _scatter(p, rows, n, cx, cy, np.empty(0))
    return _spread(sxx, sxy, syy, n)


#pythran export replay_choice(uint32[:], int, int, int, int, int64[:, :] order(C))
def replay_choice(words, held, pending, n, k, out):
    """The samples of ``Generator.choice(n, size=k, replace=False)`` called ``len(out)``
    times, from the 32-bit words its PCG64 would draw (``words``: the raw 64-bit outputs
    as their low and high halves, after the half ``held`` when ``pending``): Floyd's
    algorithm with Lemire's bounded integers, then a Fisher-Yates shuffle
    (``_estimate._replay_few``). False when Lemire's method would reject a word (then
    ``Generator.choice`` draws itself); n < 2**31."""
    m = out.shape[0]
    pos = 0
    for j in range(m):
        for t in range(2 * k - 1):
            top = n - k + t if t < k else 2 * k - 1 - t
            mult = top + 1
            w = held if pos == 0 and pending else np.int64(words[pos - pending])
            pos += 1
            prod = w * mult
            if prod & 0xFFFFFFFF < (0xFFFFFFFF - top) % mult:
                return False
            val = prod >> 32
            if t < k:  # Floyd: a value drawn before is replaced by n - k + t
                for u in range(t):
                    if out[j, u] == val:
                        val = n - k + t
                        break
                out[j, t] = val
            else:  # Fisher-Yates: swap i and val
                i = 2 * k - 1 - t
                here = out[j, i]
                out[j, i] = out[j, val]
                out[j, val] = here
    return True
