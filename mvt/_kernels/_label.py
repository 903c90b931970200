"""Kernel: connected-region labelling of every pixel value, by runs of equal pixels.

Hot because it visits every pixel, and a 2048x2048 image has 4 million of them. The wrapper is
``mvt.segmentation.label.ilabel``; it passes the image flattened (row-major, C-contiguous) as
uint8 (bool and uint8 images) or as int64 codes that are equal exactly when the pixel values are,
with its height and width.

:func:`row_runs` cuts every row into runs (maximal horizontal segments of equal value).
:func:`runs4` / :func:`runs8` then join the runs of consecutive rows that touch and have the same
value (union-find over runs, the root of a set being its smallest run index, i.e. the run of the
set's first pixel in row-major order), number the regions 1..n in that order, write the label
image and return the region adjacency pairs: the labels of touching runs of different value, and
``(0, label)`` for every region on the image border (0 is the outside of the image). An image with
few distinct values has few runs, so all but the run extraction and the final fill are cheap.
(The loops have no inner calls or loop-invariant flags: such code costs the C++ compiler
gigabytes per instantiation.)
"""

#pythran export row_runs(uint8[:], int, int)
#pythran export row_runs(int64[:], int, int)
#pythran export runs4(int32[:], int32[:], int64[:], int32[:], int, int, int32[:])
#pythran export runs8(int32[:], int32[:], int64[:], int32[:], int, int, int32[:])
import numpy as np


def row_runs(im, h, w):
    """The runs of the h x w image ``im`` (flattened), row by row.

    Returns ``(start, end, value, rowptr)``: run ``i`` covers columns ``start[i]..end[i] - 1``
    and has pixel value ``value[i]``; the runs of row ``r`` are ``rowptr[r]..rowptr[r + 1] - 1``.
    """
    start = np.empty(h * w, dtype=np.int32)
    end = np.empty(h * w, dtype=np.int32)
    value = np.empty(h * w, dtype=np.int64)
    rowptr = np.empty(h + 1, dtype=np.int32)
    k = 0
    for r in range(h):
        rowptr[r] = k
        p = r * w
        v = im[p]
        start[k] = 0
        value[k] = v
        k += 1
        for c in range(1, w):
            u = im[p + c]
            if u != v:
                end[k - 1] = c
                start[k] = c
                value[k] = u
                k += 1
                v = u
        end[k - 1] = w
    rowptr[h] = k
    return start[:k], end[:k], value[:k], rowptr


def runs4(start, end, value, rowptr, h, w, out):
    """4-connected regions of the runs from :func:`row_runs`.

    Writes the flattened int32 label image (1..n) into ``out`` (h * w; the wrapper allocates it,
    so that a large one gets NumPy's huge pages) and returns ``(n, pa, pb)``: the number of
    regions and the int64 adjacency pairs ``(pa[e], pb[e])`` of different regions (0: outside).
    """
    nr = rowptr[h]
    uf = np.empty(nr, dtype=np.int32)
    for i in range(nr):
        uf[i] = i
    # run pairs of different value: at most nr in a row, 2 nr between rows
    qa = np.empty(3 * nr + 1, dtype=np.int32)
    qb = np.empty(3 * nr + 1, dtype=np.int32)
    m = 0
    for i in range(nr - 1):
        if start[i + 1] != 0:
            qa[m] = i
            qb[m] = i + 1
            m += 1
    for r in range(1, h):
        j = rowptr[r - 1]
        jend = rowptr[r]
        for i in range(rowptr[r], rowptr[r + 1]):
            s = start[i]
            e = end[i]
            while end[j] <= s:
                j += 1
            k = j
            while k < jend and start[k] < e:
                if value[k] == value[i]:
                    a = i
                    while uf[a] != a:
                        uf[a] = uf[uf[a]]
                        a = uf[a]
                    b = k
                    while uf[b] != b:
                        uf[b] = uf[uf[b]]
                        b = uf[b]
                    if a < b:
                        uf[b] = a
                    elif b < a:
                        uf[a] = b
                else:
                    qa[m] = k
                    qb[m] = i
                    m += 1
                k += 1
    # uf[i] <= i for every i: one increasing sweep numbers the roots 1..n and maps the others
    n = 0
    for i in range(nr):
        if uf[i] == i:
            n += 1
            uf[i] = n
        else:
            uf[i] = uf[uf[i]]
    for r in range(h):
        p = r * w
        for i in range(rowptr[r], rowptr[r + 1]):
            lab = uf[i]
            out[p + start[i]:p + end[i]] = lab
    nb = (rowptr[1] - rowptr[0]) + (rowptr[h] - rowptr[h - 1]) + 2 * h
    pa = np.zeros(m + nb, dtype=np.int64)
    pb = np.empty(m + nb, dtype=np.int64)
    for e in range(m):
        pa[e] = uf[qa[e]]
        pb[e] = uf[qb[e]]
    t = m
    for i in range(rowptr[0], rowptr[1]):
        pb[t] = uf[i]
        t += 1
    for i in range(rowptr[h - 1], rowptr[h]):
        pb[t] = uf[i]
        t += 1
    for r in range(h):
        pb[t] = uf[rowptr[r]]
        pb[t + 1] = uf[rowptr[r + 1] - 1]
        t += 2
    return n, pa, pb


def runs8(start, end, value, rowptr, h, w, out):
    """8-connected regions of the runs from :func:`row_runs`; returns as :func:`runs4`."""
    nr = rowptr[h]
    uf = np.empty(nr, dtype=np.int32)
    for i in range(nr):
        uf[i] = i
    # run pairs of different value: at most nr in a row, 4 nr between rows (runs that touch
    # only at a corner count too)
    qa = np.empty(5 * nr + 1, dtype=np.int32)
    qb = np.empty(5 * nr + 1, dtype=np.int32)
    m = 0
    for i in range(nr - 1):
        if start[i + 1] != 0:
            qa[m] = i
            qb[m] = i + 1
            m += 1
    for r in range(1, h):
        j = rowptr[r - 1]
        jend = rowptr[r]
        for i in range(rowptr[r], rowptr[r + 1]):
            s = start[i]
            e = end[i]
            while end[j] < s:
                j += 1
            k = j
            while k < jend and start[k] <= e:
                if value[k] == value[i]:
                    a = i
                    while uf[a] != a:
                        uf[a] = uf[uf[a]]
                        a = uf[a]
                    b = k
                    while uf[b] != b:
                        uf[b] = uf[uf[b]]
                        b = uf[b]
                    if a < b:
                        uf[b] = a
                    elif b < a:
                        uf[a] = b
                else:
                    qa[m] = k
                    qb[m] = i
                    m += 1
                k += 1
    n = 0
    for i in range(nr):
        if uf[i] == i:
            n += 1
            uf[i] = n
        else:
            uf[i] = uf[uf[i]]
    for r in range(h):
        p = r * w
        for i in range(rowptr[r], rowptr[r + 1]):
            lab = uf[i]
            out[p + start[i]:p + end[i]] = lab
    nb = (rowptr[1] - rowptr[0]) + (rowptr[h] - rowptr[h - 1]) + 2 * h
    pa = np.zeros(m + nb, dtype=np.int64)
    pb = np.empty(m + nb, dtype=np.int64)
    for e in range(m):
        pa[e] = uf[qa[e]]
        pb[e] = uf[qb[e]]
    t = m
    for i in range(rowptr[0], rowptr[1]):
        pb[t] = uf[i]
        t += 1
    for i in range(rowptr[h - 1], rowptr[h]):
        pb[t] = uf[i]
        t += 1
    for r in range(h):
        pb[t] = uf[rowptr[r]]
        pb[t + 1] = uf[rowptr[r + 1] - 1]
        t += 2
    return n, pa, pb
