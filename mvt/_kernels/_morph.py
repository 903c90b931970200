"""Kernel: windowed minimum and windowed sum over a structuring element (imorph, ivar, iwindow).

Hot because a window of N pixels costs N operations per pixel when done naively. These loops do
not. ``min_runs`` decomposes the window into horizontal runs. Each padded row is reduced once per
distinct run length, in few passes whatever the length: a pass sets a row to the minimum of three
shifted copies of an earlier one, so lengths 3, 9, 27, ... each take one pass more and any other
length one pass from the largest of those below it. The reduced rows of the last n padded rows
are kept in a ring, and each output row is then gathered from its runs, three at a time.
``min_cols`` is the van Herk/Gil-Werman running minimum down the columns (3 operations per pixel
whatever the height: within blocks of n samples a forward running minimum ``g`` and a backward
one ``h``, and the minimum over ``[y, y+n-1]`` is ``min(h[y], g[y+n-1])``), for tall rectangles.
The sums use that block scheme along the rows too, so every window sum adds at most 2L samples:
the rounding error is bounded by the window, not by the image width as with running sums.

Small rectangles (the uint8 minimum up to 5x5, ivar's variance up to 8x8) have their own
kernel, ``mvt._kernels._rect``.

Elsewhere only the minimum is implemented: a maximum is ``c - min(c - a)`` with an exact
order-reversing map (``-0.0 - a`` for floats, ``max - a`` or ``-1 - a`` for integers), which
``min_runs`` applies to each row it reads and writes.

The gathers of ``min_runs`` and every loop of ``min_cols`` take their minima with the builtin
``min(b, a)``, which is ``a if a < b else b`` (so the same choice between -0.0 and 0.0 as
before), nested in one expression: written as conditional expressions assigned in turn, as
the row steps of ``min_runs`` still are, they took gcc most of its 87 s of CPU (0.57 GB) per
build; now 30-34 s (0.45 GB). The row steps keep that form because in the builtin form gcc
vectorised them alike but the uint8 function ran 6-10 % slower (a 7x7 disc at 2048x2048).

Every loop indexes with values it can show are non-negative (``max(i, 0)`` where an index comes
from an array or an argument): otherwise pythran wraps negative indices and the C++ compiler
does not vectorise the loop. Every array argument is C-contiguous (``order(C)``): pythran
would otherwise compile each function again for every combination of transposed arguments.

``min_runs`` reads the image itself and makes each padded row as it needs it, from the maps of
``mvt.morphology._window.pad_maps``: no padded copy of the image. The other functions read
``a``, a C-contiguous array that the wrapper has padded so that every index used is in range:
``a`` has shape ``(out.shape[0] + n - 1, out.shape[1] + m - 1)`` for an ``(n, m)`` window.
"""

#pythran export min_runs(uint8[:,:] order(C),int64[:],int64[:],int64[:],uint8[:],bool,bool,bool,int64[:,:] order(C),int64[:,:] order(C),int,float64[:],uint8[:,:] order(C))  # noqa: E501
#pythran export min_runs(uint16[:,:] order(C),int64[:],int64[:],int64[:],uint16[:],bool,bool,bool,int64[:,:] order(C),int64[:,:] order(C),int,float64[:],uint16[:,:] order(C))  # noqa: E501
#pythran export min_runs(int64[:,:] order(C),int64[:],int64[:],int64[:],int64[:],bool,bool,bool,int64[:,:] order(C),int64[:,:] order(C),int,float64[:],int64[:,:] order(C))  # noqa: E501
#pythran export min_runs(float64[:,:] order(C),int64[:],int64[:],int64[:],float64[:],bool,bool,bool,int64[:,:] order(C),int64[:,:] order(C),int,float64[:],float64[:,:] order(C))  # noqa: E501
#pythran export min_cols(uint8[:,:] order(C), int, uint8[:,:] order(C))
#pythran export min_cols(uint16[:,:] order(C), int, uint16[:,:] order(C))
#pythran export min_cols(int64[:,:] order(C), int, int64[:,:] order(C))
#pythran export min_cols(float64[:,:] order(C), int, float64[:,:] order(C))
#pythran export sum_rows(float64[:,:] order(C), int, float64[:,:] order(C))
#pythran export sum_cols(float64[:,:] order(C), int, float64[:,:] order(C))
#pythran export sum_runs(float64[:,:] order(C), int64[:,:] order(C), int64[:], float64[:,:] order(C))  # noqa: E501
#pythran export moments_exact(float64[:,:] order(C),uint8[:,:] order(C),int64[:,:] order(C),int64[:],int64[:],float64[:,:] order(C))  # noqa: E501
import numpy as np

SHORT = 8  # sums and column minima over at most SHORT samples are taken directly


def min_runs(a, rowmap, left, right, fill, rev_in, rev_out, acc, plan, runs, nh, chk, out):
    """out[y, x] = min over runs (i, j0, h) of min(p[y+i, x+j0 : x+j0+L_h]) (or that minimum
    with ``out[y, x]`` itself, with ``acc``): a window given by its horizontal runs.

    p is the padded image, not made: padded row ``r`` is image row ``rowmap[r]``, or
    ``fill[0]`` throughout where that is -1; its first ``len(left)`` samples are the image
    columns ``left`` and its last ``len(right)`` the columns ``right`` (``fill[0]`` where -1),
    the image row in between. With ``rev_in``, p holds ``fill[1] - p`` instead (the fill
    reversed too), and with ``rev_out`` each output row is so reversed once complete: a maximum
    without a reversed copy of the image. Unless ``chk`` is empty, ``chk[x]`` gets 1 added for
    each NaN read in image column x (the wrapper's NaN check, made while the row is in the
    cache).

    Each padded row is written to row 0 of its block of ``nh`` rows in the ring (padded row r
    in block ``r % n``), then ``plan``'s steps ``(d, s, s1, s2, shrink)`` set row d of the block
    to ``min(row s at x, x + s1, x + s2)`` for the first ``wp - shrink`` samples, ``wp`` being
    the padded width: row h then holds the minima over the run length L_h. Runs are ``(i, j0,
    h)``, every ``i`` below n, the window height ``n = len(rowmap) - len(out) + 1``.
    """
    w = a.shape[1]
    hout, wout = out.shape
    n = rowmap.shape[0] - hout + 1
    nl = left.shape[0]
    nr = right.shape[0]
    wp = nl + w + nr
    nrun = runs.shape[0]
    f = fill[0]
    c = fill[1]
    red = np.empty((n * nh, wp), a.dtype)
    for r in range(rowmap.shape[0]):
        b = max((r % n) * nh, 0)
        src = rowmap[r]
        if src < 0:
            for x in range(wp):
                red[b, x] = f
        else:
            s = max(src, 0)
            for j in range(nl):
                red[b, j] = f if left[j] < 0 else a[s, max(left[j], 0)]
            for x in range(w):
                red[b, nl + x] = a[s, x]
            if chk.shape[0] > 0:    # counts the NaN: a pass over the row while it is in L1
                for x in range(w):
                    v = red[b, nl + x]
                    chk[x] += 1.0 * (v != v)
            for j in range(nr):
                red[b, nl + w + j] = f if right[j] < 0 else a[s, max(right[j], 0)]
        if rev_in:
            for x in range(wp):
                red[b, x] = c - red[b, x]
        for k in range(plan.shape[0]):
            d = max(b + plan[k, 0], 0)
            s = max(b + plan[k, 1], 0)
            s1 = max(plan[k, 2], 0)
            s2 = max(plan[k, 3], 0)
            for x in range(wp - plan[k, 4]):    # not builtin min: see the module docstring
                u = red[s, x]
                v = red[s, x + s1]
                u = u if u < v else v
                v = red[s, x + s2]
                red[d, x] = u if u < v else v
        if r < n - 1:
            continue
        y = max(r - n + 1, 0)
        k = 0
        if not acc:
            i0 = max(((y + runs[0, 0]) % n) * nh + runs[0, 2], 0)
            o0 = max(runs[0, 1], 0)
            k1 = min(1, nrun - 1)
            i1 = max(((y + runs[k1, 0]) % n) * nh + runs[k1, 2], 0)
            o1 = max(runs[k1, 1], 0)
            k2 = min(2, nrun - 1)
            i2 = max(((y + runs[k2, 0]) % n) * nh + runs[k2, 2], 0)
            o2 = max(runs[k2, 1], 0)
            for x in range(wout):
                out[y, x] = min(red[i2, x + o2], min(red[i1, x + o1], red[i0, x + o0]))
            k = 3
        while k < nrun:
            i1 = max(((y + runs[k, 0]) % n) * nh + runs[k, 2], 0)
            o1 = max(runs[k, 1], 0)
            k2 = min(k + 1, nrun - 1)
            i2 = max(((y + runs[k2, 0]) % n) * nh + runs[k2, 2], 0)
            o2 = max(runs[k2, 1], 0)
            for x in range(wout):
                out[y, x] = min(red[i2, x + o2], min(out[y, x], red[i1, x + o1]))
            k += 2
        if rev_out:
            for x in range(wout):
                out[y, x] = c - out[y, x]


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
                    out[y, x] = min(out[y, x], a[y + k, x])
        return
    g = np.empty((ha, w), a.dtype)
    h = np.empty((ha, w), a.dtype)
    for b0 in range(0, ha, n):
        b1 = min(b0 + n, ha)
        for x in range(w):
            g[b0, x] = a[b0, x]
        for y in range(b0 + 1, b1):
            for x in range(w):
                g[y, x] = min(g[y - 1, x], a[y, x])
        for x in range(w):
            h[b1 - 1, x] = a[b1 - 1, x]
        for y in range(b1 - 2, b0 - 1, -1):
            for x in range(w):
                h[y, x] = min(h[y + 1, x], a[y, x])
    for y in range(hout):
        for x in range(w):
            out[y, x] = min(h[y, x], g[y + n - 1, x])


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
