"""Kernels of iharris: separable zero-padded convolution, the corner strength, local maxima and
the greedy selection of corners with a minimum separation.

Hot because each is a pass over every pixel (ten 1-D convolution passes for a grey image) or,
for the selection with ``distance > 0``, a check of every candidate (10^4..10^5 in a large image)
against the corners already accepted; a bucket grid of cell size ``distance`` keeps that check to
the 3x3 neighbouring cells, so the loop is linear in the number of candidates.

Convolutions follow MATLAB ``conv2(a, k, 'same')``: true convolution, zeros outside the array,
``out[i] = sum_j k[j] a[i + L//2 - j]`` for a kernel of length ``L``.
"""

#pythran export conv_rows(float64[:, :] order(C), float64[:])
#pythran export conv_cols(float64[:, :] order(C), float64[:])
#pythran export strength(float64[:, :] order(C), float64[:, :] order(C), float64[:, :] order(C), float64, bool)  # noqa: E501
#pythran export harris_separable(float[:, :, :] order(C), float[], float[], float[], float, bool, float[:, :] order(C), float[:, :] order(C), float[:, :] order(C), float[:, :] order(C))  # noqa: E501
#pythran export local_maxima(float64[:, :] order(C), int64, float64)
#pythran export select_separated(int64[:], int64[:], float64, int64, int64, int64, int64)
import numpy as np


def conv_cols(a, k):
    """Convolve every column of ``a`` with ``k`` (along axis 0), zero padding, 'same' crop."""
    n = a.shape[0]
    m = a.shape[1]
    L = k.shape[0]
    c = L // 2
    out = np.zeros((n, m))
    for i in range(n):
        for j in range(L):
            src = i + c - j
            if 0 <= src < n:
                kj = k[j]
                for q in range(m):
                    out[i, q] += kj * a[src, q]
    return out


def conv_rows(a, k):
    """Convolve every row of ``a`` with ``k`` (along axis 1), zero padding, 'same' crop."""
    n = a.shape[0]
    m = a.shape[1]
    L = k.shape[0]
    c = L // 2
    out = np.zeros((n, m))
    lo = min(L - 1 - c, m)  # q >= lo: no source index below 0
    hi = max(m - c, lo)     # q < hi: no source index above m - 1
    for i in range(n):
        for q in range(m):
            if lo <= q < hi:
                s = 0.0
                for j in range(L):
                    s += k[j] * a[i, q + c - j]
                out[i, q] = s
            else:
                s = 0.0
                for j in range(L):
                    src = q + c - j
                    if 0 <= src < m:
                        s += k[j] * a[i, src]
                out[i, q] = s
    return out


def harris_separable(im, kc, kr, g, k, harris, C, a, b, c):
    """The whole corner-strength computation of iharris, band by band.

    ``im`` is ``(P, H, W)`` (planes first); the x-derivative kernel is ``outer(kc, kr)`` (its
    transpose gives the y derivative) and the smoothing kernel ``outer(g, g)``. Writes ``C, a,
    b, c`` (each ``(H, W)`` float64, allocated by the wrapper: NumPy puts large arrays on huge
    pages): the strength and the smoothed ``Ix^2``, ``Iy^2``, ``Ix Iy`` summed over the
    planes; the same numbers, up to rounding order, as
    :func:`conv_cols`, :func:`conv_rows` and :func:`strength` applied in turn. The image is
    processed in bands of rows so that the intermediates stay in the cache; each band
    recomputes the few products rows its smoothing needs above and below it. The work is
    whole-row array expressions; zero taps are skipped and the others taken two per pass down
    the columns, so that each row is read and written fewer times. The smoothing of the usual
    sigma (0.5 or 1: 3 or 5 taps, :func:`_fused`) is one scalar loop per row and direction
    (:func:`_vsmooth`, :func:`_hsmooth`), the same sums in the same order: 512x512, 4.4 -> 3.3
    ms (issue 27).
    """
    P = im.shape[0]
    n = im.shape[1]
    m = im.shape[2]
    cc = kc.shape[0] // 2
    cr = kr.shape[0] // 2
    cg = g.shape[0] // 2
    band = 16
    rows = band + 2 * cg
    tc = np.zeros(m)
    tr = np.zeros(m)
    ix = np.zeros(m)
    iy = np.zeros(m)
    A = np.zeros((rows, m))
    B = np.zeros((rows, m))
    X = np.zeros((rows, m))
    va = np.zeros(m)
    vb = np.zeros(m)
    vx = np.zeros(m)
    fused = _fused(g, cg)
    for r0 in range(0, n, band):
        r1 = min(r0 + band, n)
        p0 = max(r0 - cg, 0)
        p1 = min(r1 + cg, n)
        A[:p1 - p0] = 0.0
        B[:p1 - p0] = 0.0
        X[:p1 - p0] = 0.0
        for p in range(P):
            for i in range(p0, p1):
                _vconv(im[p], i, kc, cc, n, tc)
                _vconv(im[p], i, kr, cr, n, tr)
                _hconv(tc, kr, cr, m, ix)
                _hconv(tr, kc, cc, m, iy)
                A[i - p0] += ix * ix
                B[i - p0] += iy * iy
                X[i - p0] += ix * iy
        for i in range(r0, r1):
            ii = i - p0
            if fused and ii - cg >= 0 and ii + cg < p1 - p0:
                _vsmooth(A, ii, g, cg, va)
                _vsmooth(B, ii, g, cg, vb)
                _vsmooth(X, ii, g, cg, vx)
            else:
                _vconv(A, ii, g, cg, p1 - p0, va)
                _vconv(B, ii, g, cg, p1 - p0, vb)
                _vconv(X, ii, g, cg, p1 - p0, vx)
            if fused:
                _hsmooth(va, g, cg, m, a, i)
                _hsmooth(vb, g, cg, m, b, i)
                _hsmooth(vx, g, cg, m, c, i)
            else:
                _hconv(va, g, cg, m, a[i])
                _hconv(vb, g, cg, m, b[i])
                _hconv(vx, g, cg, m, c[i])
            ai = a[i]
            bi = b[i]
            ci = c[i]
            t = ai + bi
            if harris:
                C[i] = ai * bi - ci * ci - k * t * t
            else:
                C[i] = np.where(t != 0.0, (ai * bi - ci * ci) / np.where(t != 0.0, t, 1.0), 0.0)


def _vconv(img, i, k, c, n, out):
    """out = sum_j k[j] img[i + c - j] (rows; zeros outside), two taps per pass."""
    out[:] = 0.0
    L = k.shape[0]
    j0 = max(0, i + c - n + 1)
    j1 = min(L, i + c + 1)
    j = j0
    while j < j1:
        if k[j] == 0.0:
            j += 1
        elif j + 1 < j1 and k[j + 1] != 0.0:
            out[:] += k[j] * img[i + c - j] + k[j + 1] * img[i + c - j - 1]
            j += 2
        else:
            out[:] += k[j] * img[i + c - j]
            j += 1


def _hconv(v, k, c, m, out):
    """out[q] = sum_j k[j] v[q + c - j] (zeros outside 0..m-1)."""
    out[:] = 0.0
    for j in range(k.shape[0]):
        off = c - j
        lo = max(0, -off)
        hi = min(m, m - off)
        if lo < hi and k[j] != 0.0:
            out[lo:hi] += k[j] * v[lo + off:hi + off]


def _fused(k, c):
    """Whether the smoothing taps ``k`` (centre ``c``) take :func:`_vsmooth` and
    :func:`_hsmooth`: 3 or 5 taps, none zero (kgauss of sigma 0.5 or 1)."""
    L = k.shape[0]
    if L != 2 * c + 1 or (L != 3 and L != 5):
        return False
    for j in range(L):
        if k[j] == 0.0:
            return False
    return True


def _vsmooth(img, i, k, c, out):
    """:func:`_vconv` of the band's products for a row ``i`` whose taps (:func:`_fused`) all
    fall inside the band, in one pass: the same sums in the same order (taps two at a time,
    from zero)."""
    m = out.shape[0]
    k0 = k[0]
    k1 = k[1]
    k2 = k[2]
    r0 = max(i + c, 0)     # tap j reads row i + c - j
    r1 = max(r0 - 1, 0)
    r2 = max(r0 - 2, 0)
    if c == 1:
        for x in range(m):
            out[x] = (0.0 + (k0 * img[r0, x] + k1 * img[r1, x])) + k2 * img[r2, x]
    else:
        k3 = k[3]
        k4 = k[4]
        r3 = max(r0 - 3, 0)
        r4 = max(r0 - 4, 0)
        for x in range(m):
            out[x] = (((0.0 + (k0 * img[r0, x] + k1 * img[r1, x]))
                       + (k2 * img[r2, x] + k3 * img[r3, x])) + k4 * img[r4, x])


def _hsmooth(v, k, c, m, out, i):
    """``out[i] =`` :func:`_hconv` of ``v`` for the taps :func:`_fused` accepts, with the
    same sums in the same order (taps added one at a time from zero): the columns whose taps
    all fall inside the row in one pass rather than one pass per tap (the passes are bound by
    their loads and stores: 5 taps over a 512 row, 2.2 ns a pixel in 5 passes, 0.9 in one),
    the ``c`` columns at each end one at a time."""
    y = max(i, 0)
    L = k.shape[0]
    lo = min(c, m)
    hi = max(m - c, lo)
    for e in range(lo + m - hi):
        q = e if e < lo else hi + e - lo
        s = 0.0
        for j in range(L):
            src = q + c - j
            if 0 <= src < m:
                s += k[j] * v[src]
        out[y, q] = s
    n = hi - lo
    k0 = k[0]
    k1 = k[1]
    k2 = k[2]
    if c == 1:
        for x in range(n):
            out[y, x + 1] = ((0.0 + k0 * v[x + 2]) + k1 * v[x + 1]) + k2 * v[x]
    else:
        k3 = k[3]
        k4 = k[4]
        for x in range(n):
            out[y, x + 2] = ((((0.0 + k0 * v[x + 4]) + k1 * v[x + 3]) + k2 * v[x + 2])
                             + k3 * v[x + 1]) + k4 * v[x]


def strength(a, b, c, k, harris):
    """Harris ``a b - c^2 - k (a + b)^2`` or Noble ``(a b - c^2) / (a + b)`` (0 where a + b = 0)."""
    n = a.shape[0]
    m = a.shape[1]
    out = np.zeros((n, m))
    for i in range(n):
        for q in range(m):
            ai = a[i, q]
            bi = b[i, q]
            ci = c[i, q]
            det = ai * bi - ci * ci
            tr = ai + bi
            if harris:
                out[i, q] = det - k * tr * tr
            elif tr != 0.0:
                out[i, q] = det / tr
    return out


def local_maxima(C, e, lower):
    """Row and column indices (row-major order) of the pixels ``>= lower`` and strictly greater
    than their 8 neighbours, with ``max(e, 1) <= row < n - max(e, 1)`` and likewise for the
    column (a pixel on the image edge is never a strict maximum when the edge is replicated)."""
    n = C.shape[0]
    m = C.shape[1]
    g = max(e, 1)
    w = max(m - 2 * g, 0)
    # column offsets of the left neighbour, the pixel and the right neighbour, known >= 0
    o0 = max(g - 1, 0)
    o1 = max(g, 0)
    o2 = max(g + 1, 0)
    flag = np.zeros(w + 1)
    rows = np.zeros(0, dtype=np.int64)
    cols = np.zeros(0, dtype=np.int64)
    count = 0
    cap = 0
    for i in range(g, n - g):
        a = max(i - 1, 0)
        b = max(i, 0)
        c = max(i + 1, 0)
        # the test of a whole row first, then the few pixels that pass are collected. The
        # test vectorises only in this form: & rather than and (no branch), and the flag a
        # float64 chosen by a conditional expression; stored as a bool, int64 or 1.0 * bool
        # gcc found no vector form (0.54 ms instead of 1.16 ms at 512x512)
        for x in range(w):
            v = C[b, x + o1]
            keep = ((v >= lower) & (v > C[a, x + o0]) & (v > C[a, x + o1])
                    & (v > C[a, x + o2]) & (v > C[b, x + o0]) & (v > C[b, x + o2])
                    & (v > C[c, x + o0]) & (v > C[c, x + o1]) & (v > C[c, x + o2]))
            flag[x] = 1.0 if keep else 0.0
        # room for a whole row of maxima, so that the scan below needs no branch: every pixel
        # is written at the next place, which only a maximum keeps (a branch on each flag
        # was 60 % of this function at 512x512, ~3 cycles a pixel)
        if count + w > cap:
            cap = 2 * cap + w + 1024
            nr = np.zeros(cap, dtype=np.int64)
            nc = np.zeros(cap, dtype=np.int64)
            nr[:count] = rows[:count]
            nc[:count] = cols[:count]
            rows = nr
            cols = nc
        for x in range(w):
            rows[count] = i
            cols[count] = x + g
            count += 1 if flag[x] != 0.0 else 0
    return rows[:count].copy(), cols[:count].copy()


def select_separated(x, y, distance, nfeat, nrows, ncols, cell):
    """Accept candidates in the given order, skipping any closer than ``distance`` to one
    already accepted, until ``nfeat`` are accepted. Returns the accepted indices (int64).

    ``x`` and ``y`` are 0-based integer pixel coordinates inside ``nrows x ncols``; ``cell`` is
    the bucket size, ``>= distance`` and ``>= 1``.
    """
    gr = nrows // cell + 1
    gc = ncols // cell + 1
    head = np.full(gr * gc, -1, dtype=np.int64)
    nxt = np.full(x.shape[0], -1, dtype=np.int64)
    out = np.zeros(x.shape[0], dtype=np.int64)
    d2 = distance * distance
    n = 0
    for i in range(x.shape[0]):
        if n >= nfeat:
            break
        bi = y[i] // cell
        bj = x[i] // cell
        ok = True
        for a in range(max(bi - 1, 0), min(bi + 2, gr)):
            if not ok:
                break
            for b in range(max(bj - 1, 0), min(bj + 2, gc)):
                j = head[a * gc + b]
                while j >= 0:
                    dx = float(x[j] - x[i])
                    dy = float(y[j] - y[i])
                    if dx * dx + dy * dy < d2:
                        ok = False
                        break
                    j = nxt[j]
                if not ok:
                    break
        if ok:
            kk = bi * gc + bj
            nxt[i] = head[kk]
            head[kk] = i
            out[n] = i
            n += 1
    return out[:n].copy()
