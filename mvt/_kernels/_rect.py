"""Kernel: small rectangles in one pass (imorph's uint8 minimum and maximum, ivar's variance).

``min_rect`` (uint8, rectangles up to 5x5) goes down the columns first, two output rows at
a time from the rows their windows share, then along the rows: ~8 loads per pixel where
``mvt._kernels._morph.min_runs`` takes 13, and no padded copy of the image rows. ``var_rect``
is ivar's variance over a rectangle in one pass (power sums, test and two-pass fallback per row
of windows), with ``_morph``'s sums in ``_morph``'s order.

Both read the image itself through the maps of ``mvt.morphology._window.pad_maps``, as
``min_runs`` does. They are a kernel of their own, not part of ``_morph``, so that the two
compile side by side: in one module they made the longest compile of the wheel (pythran and
the AVX2 build of ``_morph``: 186 s, the whole wheel 317 s on two cores).

Every loop indexes with values it can show are non-negative (``max(i, 0)``), and every array
argument is C-contiguous (``order(C)``), as in ``_morph``.
"""

#pythran export min_rect(uint8[:,:] order(C),int64[:],int64[:],int64[:],uint8[:],bool,int,int,uint8[:,:] order(C))  # noqa: E501
#pythran export var_rect(float64[:,:] order(C),int64[:],int64[:],int64[:],float,float,int,int,float64[:,:] order(C))  # noqa: E501
import numpy as np


def min_rect(a, rowmap, left, right, fill, maximum, n, m, out):
    """out[y, x] = min (max with ``maximum``) of p[y : y+n, x : x+m], for 2 <= n <= 5 and
    m <= 5: a small rectangle, separable and in few loads per pixel.

    p is the padded image of ``min_runs`` (the maps ``rowmap``, ``left``, ``right``, -1 for
    ``fill[0]``, which is the identity: the top value for a minimum, the bottom for a
    maximum). Output rows come in pairs: rows 1..n-1 of the first window are the rows the two
    windows share, so one loop makes both columns' minima (6 loads for 2 rows instead of 10),
    into a padded row each; each output row is then the minimum of 5 shifted loads of its
    padded row. An offset or row beyond the window repeats one inside it (min(u, u) = u),
    and a row outside the image ('none') is replaced by the origin's row, which both windows
    hold. Builtin min/max nested in one expression: a chain of conditional expressions
    assigned in turn made pythran's C++ take minutes and gigabytes to compile.
    """
    hout, wout = out.shape
    w = a.shape[1]
    nl = left.shape[0]
    nr = right.shape[0]
    wp = nl + w + nr
    col = np.empty((2, wp), a.dtype)
    q1 = max(min(1, m - 1), 0)
    q2 = max(min(2, m - 1), 0)
    q3 = max(min(3, m - 1), 0)
    q4 = max(min(4, m - 1), 0)
    last = rowmap.shape[0] - 1
    f = fill[0]
    for y in range(0, hout, 2):
        so = rowmap[y + n // 2]
        s0 = rowmap[y]
        s0 = max(so if s0 < 0 else s0, 0)
        s1 = rowmap[y + 1]
        s1 = max(so if s1 < 0 else s1, 0)
        s2 = rowmap[y + min(2, n - 1)]
        s2 = max(so if s2 < 0 else s2, 0)
        s3 = rowmap[y + min(3, n - 1)]
        s3 = max(so if s3 < 0 else s3, 0)
        s4 = rowmap[y + min(4, n - 1)]
        s4 = max(so if s4 < 0 else s4, 0)
        s5 = rowmap[min(y + n, last)]     # the second window's last row (any row if none)
        s5 = max(so if s5 < 0 else s5, 0)
        if maximum:
            for x in range(w):
                u = max(max(a[s1, x], a[s2, x]), max(a[s3, x], a[s4, x]))
                col[0, nl + x] = max(u, a[s0, x])
                col[1, nl + x] = max(u, a[s5, x])
        else:
            for x in range(w):
                u = min(min(a[s1, x], a[s2, x]), min(a[s3, x], a[s4, x]))
                col[0, nl + x] = min(u, a[s0, x])
                col[1, nl + x] = min(u, a[s5, x])
        for k in range(min(2, hout - y)):
            yo = max(y + k, 0)
            for j in range(nl):
                col[k, j] = f if left[j] < 0 else col[k, nl + max(left[j], 0)]
            for j in range(nr):
                col[k, nl + w + j] = f if right[j] < 0 else col[k, nl + max(right[j], 0)]
            if maximum:
                for x in range(wout):
                    u = max(max(col[k, x], col[k, x + q1]), max(col[k, x + q2], col[k, x + q3]))
                    out[yo, x] = max(u, col[k, x + q4])
            else:
                for x in range(wout):
                    u = min(min(col[k, x], col[k, x + q1]), min(col[k, x + q2], col[k, x + q3]))
                    out[yo, x] = min(u, col[k, x + q4])


def var_rect(a, rowmap, left, right, c, ratio, n, m, out):
    """out[y, x] = the sample variance of the window p[y : y+n, x : x+m] - c (n, m <= SHORT),
    p the padded image of ``min_runs`` (no -1 in the maps): ivar's arithmetic, in one pass.

    With d = p - c, as ivar's power sums: row sums over m samples of d and of d * d, added in
    order (``sum_rows``), then n of those down the columns, in order (``sum_cols``); each
    padded row's are made once, kept in a ring of n rows. Two terms are added per pass over
    a row, in the same order (a third fewer loads and stores: 38 -> 31 ms at 2048x2048).
    e1 = S1 / N, e2 = S2 / N, M2 = e2 - e1 * e1, and the variance M2 * N / (N - 1). Where M2
    is not positive and finite or e1 * e1 > ratio * M2 the two-pass moments of
    ``moments_exact`` (mean first, then the squares about it, in the window's raster order)
    replace M2: the same numbers as the power sums, ``moments_exact`` and ivar's formula
    applied image-wide, at every pixel.
    """
    hout, wout = out.shape
    w = a.shape[1]
    nl = left.shape[0]
    nr = right.shape[0]
    wp = nl + w + nr
    cnt = n * m
    count = 1.0 * cnt
    d = np.empty((n, wp))
    r1 = np.empty((n, wout))
    r2 = np.empty((n, wout))
    t1 = np.empty(wout)
    t2 = np.empty(wout)
    bad = np.empty(wout, np.int64)
    for r in range(rowmap.shape[0]):
        b = max(r % n, 0)
        s = max(rowmap[r], 0)
        for j in range(nl):
            d[b, j] = a[s, max(left[j], 0)] - c
        for x in range(w):
            d[b, nl + x] = a[s, x] - c
        for j in range(nr):
            d[b, nl + w + j] = a[s, max(right[j], 0)] - c
        for x in range(wout):
            v = d[b, x]
            r1[b, x] = v
            r2[b, x] = v * v
        k = 1
        while k < m:
            if k + 1 < m:
                for x in range(wout):
                    v = d[b, x + k]
                    u = d[b, x + k + 1]
                    r1[b, x] = r1[b, x] + v + u
                    r2[b, x] = r2[b, x] + v * v + u * u
                k += 2
            else:
                for x in range(wout):
                    v = d[b, x + k]
                    r1[b, x] += v
                    r2[b, x] += v * v
                k += 1
        if r < n - 1:
            continue
        y = max(r - n + 1, 0)
        b0 = max(y % n, 0)
        for x in range(wout):
            t1[x] = r1[b0, x]
            t2[x] = r2[b0, x]
        i = 1
        while i < n:
            bi = max((y + i) % n, 0)
            if i + 1 < n:
                bj = max((y + i + 1) % n, 0)
                for x in range(wout):
                    t1[x] = t1[x] + r1[bi, x] + r1[bj, x]
                    t2[x] = t2[x] + r2[bi, x] + r2[bj, x]
                i += 2
            else:
                for x in range(wout):
                    t1[x] += r1[bi, x]
                    t2[x] += r2[bi, x]
                i += 1
        for x in range(wout):
            e1 = t1[x] / count
            msq = e1 * e1
            m2 = t2[x] / count - msq
            out[y, x] = m2 * count / (count - 1)
            # integer flags and an integer count: a branch or a float sum kept the loops scalar
            bad[x] = 1 - int(m2 > 0) * int(msq <= ratio * m2) * int(m2 <= 1.7976931348623157e308)
        nbad = 0
        for x in range(wout):
            nbad += bad[x]
        if nbad == 0:
            continue
        for x in range(wout):
            if bad[x] == 0:
                continue
            s1 = 0.0
            for i in range(n):
                bi = max((y + i) % n, 0)
                for j in range(m):
                    s1 += d[bi, x + j]
            mean = s1 / cnt
            m2 = 0.0
            for i in range(n):
                bi = max((y + i) % n, 0)
                for j in range(m):
                    v = d[bi, x + j] - mean
                    m2 += v * v
            out[y, x] = m2 / cnt * count / (count - 1)
