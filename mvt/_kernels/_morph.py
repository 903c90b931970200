"""Kernel: windowed minimum and windowed sum over a structuring element (imorph, ivar, iwindow).

Hot because a window of N pixels costs N operations per pixel when done naively. These loops do
not: a window is decomposed into horizontal runs, and a run of length L (or a column of height n)
is reduced with the van Herk/Gil-Werman scheme, a fixed 3 operations per pixel whatever L is:
within blocks of L samples a forward running minimum ``g`` and a backward one ``h`` are formed, and
the minimum over ``[x, x+L-1]`` is ``min(h[x], g[x+L-1])``. Short runs (L <= SHORT) are reduced
directly instead (L-1 passes over contiguous rows, which the C++ compiler vectorises). The sums use
the same block scheme, so every window sum adds at most 2L samples: the rounding error is bounded
by the window, not by the image width as with running (cumulative) sums.

Only the minimum is implemented: the wrapper gets a maximum as ``~min(~a)`` (integers) or
``-min(-a)`` (floats), both exact order-reversing maps.

Every function writes into ``out`` (allocated and initialised by the wrapper) and reads ``a``,
a C-contiguous array that the wrapper has padded so that every index used here is in range:
``a`` has shape ``(out.shape[0] + n - 1, out.shape[1] + m - 1)`` for an ``(n, m)`` window.
``rect_minmax`` and ``min_runs`` instead read the image itself and make each padded row as they
need it, from the maps of ``mvt.morphology._window.pad_maps``: no padded copy of the image.
"""

#pythran export min_rows(uint8[:,:], int, uint8[:,:])
#pythran export min_rows(uint16[:,:], int, uint16[:,:])
#pythran export min_rows(int32[:,:], int, int32[:,:])
#pythran export min_rows(int64[:,:], int, int64[:,:])
#pythran export min_rows(float32[:,:], int, float32[:,:])
#pythran export min_rows(float64[:,:], int, float64[:,:])
#pythran export min_cols(uint8[:,:], int, uint8[:,:])
#pythran export min_cols(uint16[:,:], int, uint16[:,:])
#pythran export min_cols(int32[:,:], int, int32[:,:])
#pythran export min_cols(int64[:,:], int, int64[:,:])
#pythran export min_cols(float32[:,:], int, float32[:,:])
#pythran export min_cols(float64[:,:], int, float64[:,:])
#pythran export min_runs(uint8[:,:],int64[:],int64[:],int64[:],uint8[:],bool,int64[:,:],int64[:],uint8[:,:])  # noqa: E501
#pythran export min_runs(uint16[:,:],int64[:],int64[:],int64[:],uint16[:],bool,int64[:,:],int64[:],uint16[:,:])  # noqa: E501
#pythran export min_runs(int32[:,:],int64[:],int64[:],int64[:],int32[:],bool,int64[:,:],int64[:],int32[:,:])  # noqa: E501
#pythran export min_runs(int64[:,:],int64[:],int64[:],int64[:],int64[:],bool,int64[:,:],int64[:],int64[:,:])  # noqa: E501
#pythran export min_runs(float32[:,:],int64[:],int64[:],int64[:],float32[:],bool,int64[:,:],int64[:],float32[:,:])  # noqa: E501
#pythran export min_runs(float[:,:],int64[:],int64[:],int64[:],float[:],bool,int64[:,:],int64[:],float[:,:])  # noqa: E501
#pythran export sum_rows(float64[:,:], int, float64[:,:])
#pythran export sum_cols(float64[:,:], int, float64[:,:])
#pythran export rect_minmax(uint8[:,:],int64[:],int64[:],int64[:],uint8[:],int,int,bool,uint8[:,:])
#pythran export rect_minmax(float[:,:],int64[:],int64[:],int64[:],float[:],int,int,bool,float[:,:])
#pythran export sum_runs(float64[:,:], int64[:,:], int64[:], float64[:,:])
#pythran export moments_exact(float64[:,:],uint8[:,:],int64[:,:],int64[:],int64[:],float64[:,:])
import numpy as np

SHORT = 8


def _row_min(a, r, L, g, h, o, t):
    """o[t, x] = min(a[r, x:x+L]) for x < a.shape[1] - L + 1 (g, h: scratch rows)."""
    wa = a.shape[1]
    w = wa - L + 1
    if L <= SHORT:
        for x in range(w):
            o[t, x] = a[r, x]
        for k in range(1, L):
            for x in range(w):
                v = a[r, x + k]
                o[t, x] = v if v < o[t, x] else o[t, x]
        return
    for b0 in range(0, wa, L):
        b1 = min(b0 + L, wa)
        g[b0] = a[r, b0]
        for x in range(b0 + 1, b1):
            v = a[r, x]
            g[x] = v if v < g[x - 1] else g[x - 1]
        h[b1 - 1] = a[r, b1 - 1]
        for x in range(b1 - 2, b0 - 1, -1):
            v = a[r, x]
            h[x] = v if v < h[x + 1] else h[x + 1]
    for x in range(w):
        u = h[x]
        v = g[x + L - 1]
        o[t, x] = v if v < u else u


def min_rows(a, L, out):
    """out[y, x] = min(a[y, x:x+L]): a horizontal window of length L on every row."""
    wa = a.shape[1]
    g = np.empty(wa, a.dtype)
    h = np.empty(wa, a.dtype)
    for r in range(out.shape[0]):
        _row_min(a, r, L, g, h, out, r)


def min_cols(a, n, out):
    """out[y, x] = min(a[y:y+n, x]): a vertical window of height n on every column."""
    ha, w = a.shape
    hout = ha - n + 1
    if n <= SHORT:
        for y in range(hout):
            for x in range(w):
                out[y, x] = a[y, x]
            for k in range(1, n):
                for x in range(w):
                    v = a[y + k, x]
                    out[y, x] = v if v < out[y, x] else out[y, x]
        return
    g = np.empty((ha, w), a.dtype)
    h = np.empty((ha, w), a.dtype)
    for b0 in range(0, ha, n):
        b1 = min(b0 + n, ha)
        for x in range(w):
            g[b0, x] = a[b0, x]
        for y in range(b0 + 1, b1):
            for x in range(w):
                v = a[y, x]
                g[y, x] = v if v < g[y - 1, x] else g[y - 1, x]
        for x in range(w):
            h[b1 - 1, x] = a[b1 - 1, x]
        for y in range(b1 - 2, b0 - 1, -1):
            for x in range(w):
                v = a[y, x]
                h[y, x] = v if v < h[y + 1, x] else h[y + 1, x]
    for y in range(hout):
        for x in range(w):
            u = h[y, x]
            v = g[y + n - 1, x]
            out[y, x] = v if v < u else u


def rect_minmax(a, rowmap, left, right, fill, n, m, ismax, out):
    """out[y, x] = min (max if ``ismax``) over the n x m window at (y, x) of the padded image,
    in one pass and without the padded copy: for small windows (n, m <= SHORT), uint8 and
    float64 only (its loops take the C++ compiler minutes per dtype; other dtypes use
    min_rows/min_cols).

    Padded row ``r`` is image row ``rowmap[r]``, or ``fill[0]`` throughout where that is -1;
    its first ``len(left)`` samples are the image columns ``left`` and its last ``len(right)``
    the columns ``right`` (``fill[0]`` where -1), the image row in between. Each padded row is
    reduced along the row once, into a ring of the last n rows, and each output row is the
    minimum of the ring: no image-sized intermediate. Scalar loops with non-negative indices
    (the C++ compiler vectorises them; whole-row expressions on row views did not).
    """
    w = a.shape[1]
    hout, wout = out.shape
    nl = left.shape[0]
    nr = right.shape[0]
    buf = np.empty(nl + w + nr, a.dtype)
    ring = np.empty((n, wout), a.dtype)
    f = fill[0]
    for r in range(hout + n - 1):
        src = rowmap[r]
        if src < 0:
            buf[:] = f
        else:
            for j in range(nl):
                buf[j] = f if left[j] < 0 else a[src, left[j]]
            for x in range(w):
                buf[nl + x] = a[src, x]
            for j in range(nr):
                buf[nl + w + j] = f if right[j] < 0 else a[src, right[j]]
        q = r % n
        for x in range(wout):
            ring[q, x] = buf[x]
        for k in range(1, m):
            if ismax:
                for x in range(wout):
                    v = buf[x + k]
                    ring[q, x] = v if v > ring[q, x] else ring[q, x]
            else:
                for x in range(wout):
                    v = buf[x + k]
                    ring[q, x] = v if v < ring[q, x] else ring[q, x]
        if r >= n - 1:
            y = r - n + 1
            for x in range(wout):
                out[y, x] = ring[0, x]
            for k in range(1, n):
                if ismax:
                    for x in range(wout):
                        v = ring[k, x]
                        out[y, x] = v if v > out[y, x] else out[y, x]
                else:
                    for x in range(wout):
                        v = ring[k, x]
                        out[y, x] = v if v < out[y, x] else out[y, x]


def min_runs(a, rowmap, left, right, fill, rev, runs, lengths, out):
    """out[y, x] = min over runs (i, j0, q) of min(p[y+i, x+j0 : x+j0+lengths[q]]), where p is
    the padded image, not made: it is described by ``rowmap``, ``left``, ``right`` and
    ``fill[0]`` as in :func:`rect_minmax`. With ``rev``, p holds ``fill[1] - a`` (an exact
    order-reversing map: ``-0.0 - a`` for floats, ``max - a`` or ``-1 - a`` for integers; the
    fill is reversed too), so that the wrapper gets a maximum without reversing a copy of the
    image.

    ``out`` must hold the identity (the dtype's largest value) on entry. Each padded row is
    built once, reduced once per distinct run length, and each run then costs one comparison
    per pixel.
    """
    w = a.shape[1]
    hout, wout = out.shape
    nl = left.shape[0]
    nr = right.shape[0]
    wp = nl + w + nr
    nq = lengths.shape[0]
    nrun = runs.shape[0]
    f = fill[0]
    c = fill[1]
    p = np.empty((1, wp), a.dtype)
    g = np.empty(wp, a.dtype)
    h = np.empty(wp, a.dtype)
    red = np.empty((nq, wp), a.dtype)
    for r in range(rowmap.shape[0]):
        src = rowmap[r]
        if src < 0:
            p[0, :] = f
        else:
            for j in range(nl):
                p[0, j] = f if left[j] < 0 else a[src, left[j]]
            for x in range(w):
                p[0, nl + x] = a[src, x]
            for j in range(nr):
                p[0, nl + w + j] = f if right[j] < 0 else a[src, right[j]]
        if rev:
            for x in range(wp):
                p[0, x] = c - p[0, x]
        for q in range(nq):
            _row_min(p, 0, lengths[q], g, h, red, q)
        for k in range(nrun):
            y = r - runs[k, 0]
            if 0 <= y < hout:
                j0 = max(runs[k, 1], 0)  # known non-negative: the loop vectorises
                q = runs[k, 2]
                for x in range(wout):
                    v = red[q, x + j0]
                    out[y, x] = v if v < out[y, x] else out[y, x]


def _row_sum(a, r, L, g, h, o):
    """o[x] = sum(a[r, x:x+L]), each sum over at most 2 blocks of L samples."""
    wa = a.shape[1]
    w = wa - L + 1
    if L <= SHORT:
        for x in range(w):
            o[x] = a[r, x]
        for k in range(1, L):
            for x in range(w):
                o[x] += a[r, x + k]
        return
    for b0 in range(0, wa, L):
        b1 = min(b0 + L, wa)
        g[b0] = a[r, b0]
        for x in range(b0 + 1, b1):
            g[x] = g[x - 1] + a[r, x]
        h[b1 - 1] = a[r, b1 - 1]
        for x in range(b1 - 2, b0 - 1, -1):
            h[x] = h[x + 1] + a[r, x]
    for x in range(w):
        if x % L == 0:
            o[x] = h[x]
        else:
            o[x] = h[x] + g[x + L - 1]


def sum_rows(a, L, out):
    """out[y, x] = sum(a[y, x:x+L])."""
    wa = a.shape[1]
    g = np.empty(wa)
    h = np.empty(wa)
    o = np.empty(wa)
    w = out.shape[1]
    for r in range(out.shape[0]):
        _row_sum(a, r, L, g, h, o)
        for x in range(w):
            out[r, x] = o[x]


def sum_cols(a, n, out):
    """out[y, x] = sum(a[y:y+n, x])."""
    ha, w = a.shape
    hout = ha - n + 1
    if n <= SHORT:
        for y in range(hout):
            for x in range(w):
                out[y, x] = a[y, x]
            for k in range(1, n):
                for x in range(w):
                    out[y, x] += a[y + k, x]
        return
    g = np.empty((ha, w))
    h = np.empty((ha, w))
    for b0 in range(0, ha, n):
        b1 = min(b0 + n, ha)
        for x in range(w):
            g[b0, x] = a[b0, x]
        for y in range(b0 + 1, b1):
            for x in range(w):
                g[y, x] = g[y - 1, x] + a[y, x]
        for x in range(w):
            h[b1 - 1, x] = a[b1 - 1, x]
        for y in range(b1 - 2, b0 - 1, -1):
            for x in range(w):
                h[y, x] = h[y + 1, x] + a[y, x]
    for y in range(hout):
        if y % n == 0:
            for x in range(w):
                out[y, x] = h[y, x]
        else:
            for x in range(w):
                out[y, x] = h[y, x] + g[y + n - 1, x]


def sum_runs(a, runs, lengths, out):
    """out[y, x] = sum over runs (i, j0, q) of sum(a[y+i, x+j0 : x+j0+lengths[q]]).

    ``out`` must hold zeros on entry.
    """
    ha, wa = a.shape
    hout, wout = out.shape
    nq = lengths.shape[0]
    nr = runs.shape[0]
    g = np.empty(wa)
    h = np.empty(wa)
    buf = np.empty((nq, wa))
    o = np.empty(wa)
    for r in range(ha):
        for q in range(nq):
            _row_sum(a, r, lengths[q], g, h, o)
            buf[q, :] = o
        for k in range(nr):
            y = r - runs[k, 0]
            if 0 <= y < hout:
                j0 = runs[k, 1]
                bq = buf[runs[k, 2]]
                out[y] = out[y] + bq[j0:j0 + wout]


def moments_exact(a, valid, runs, ys, xs, out):
    """Two-pass central moments of the window at each listed pixel (the careful fallback).

    ``runs`` rows are (i, j0, L); only samples with ``valid`` non-zero count. For pixel k at
    (ys[k], xs[k]) of the output, ``out[k]`` receives (count, mean, M2, M3, M4) with the central
    moments ``Mp = sum((v - mean)**p) / count`` (NaN moments for an empty window).
    """
    nr = runs.shape[0]
    for k in range(ys.shape[0]):
        y = ys[k]
        x = xs[k]
        cnt = 0
        s = 0.0
        for t in range(nr):
            r = y + runs[t, 0]
            c0 = x + runs[t, 1]
            for c in range(c0, c0 + runs[t, 2]):
                if valid[r, c]:
                    cnt += 1
                    s += a[r, c]
        if cnt == 0:
            out[k, 0] = 0.0
            out[k, 1] = np.nan
            out[k, 2] = np.nan
            out[k, 3] = np.nan
            out[k, 4] = np.nan
            continue
        mean = s / cnt
        m2 = 0.0
        m3 = 0.0
        m4 = 0.0
        for t in range(nr):
            r = y + runs[t, 0]
            c0 = x + runs[t, 1]
            for c in range(c0, c0 + runs[t, 2]):
                if valid[r, c]:
                    d = a[r, c] - mean
                    d2 = d * d
                    m2 += d2
                    m3 += d2 * d
                    m4 += d2 * d2
        out[k, 0] = cnt
        out[k, 1] = mean
        out[k, 2] = m2 / cnt
        out[k, 3] = m3 / cnt
        out[k, 4] = m4 / cnt
