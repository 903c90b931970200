"""Kernel: connected-region labelling of every pixel value.

Hot because it visits every pixel twice, and a 2048x2048 image has 4 million of them. The wrapper
is ``mvt.segmentation.label.ilabel``; it passes the image flattened (row-major, C-contiguous) as
uint8 (bool and uint8 images) or as int64 codes that are equal exactly when the pixel values are,
with its height and width.

:func:`label4` / :func:`label8` scan the image once in raster order. A pixel takes the smaller
provisional label of its already-visited equal neighbours (a new label if there is none) and
records each pair of different labels it joins. :func:`resolve` then unites the recorded pairs
(union-find, the root of a set being its smallest label, i.e. the label of the set's first pixel)
and relabels the image 1..n in the row-major order of each region's first pixel. (The scan has no
inner calls or loop-invariant flags: such code costs the C++ compiler gigabytes per
instantiation.)
"""

#pythran export label4(uint8[:], int, int)
#pythran export label4(int64[:], int, int)
#pythran export label8(uint8[:], int, int)
#pythran export label8(int64[:], int, int)
#pythran export resolve(int32[:], int, int32[:], int32[:], int)
import numpy as np


def label4(im, h, w):
    """4-connected scan of the h x w image ``im`` (flattened).

    Returns ``(provisional, n, pa, pb, m)``: provisional int32 labels 1..n and the m recorded
    equivalences ``pa[:m] ~ pb[:m]``.
    """
    out = np.zeros(h * w, dtype=np.int32)
    pa = np.zeros(h * w + 1, dtype=np.int32)
    pb = np.zeros(h * w + 1, dtype=np.int32)
    n = 0
    m = 0
    for r in range(h):
        for c in range(w):
            p = r * w + c
            v = im[p]
            lab = 0
            if c > 0 and im[p - 1] == v:
                lab = out[p - 1]
            if r > 0 and im[p - w] == v:
                up = out[p - w]
                if lab == 0:
                    lab = up
                elif up != lab:
                    lo = min(lab, up)
                    hi = max(lab, up)
                    if m == 0 or pa[m - 1] != lo or pb[m - 1] != hi:
                        pa[m] = lo
                        pb[m] = hi
                        m += 1
                    lab = lo
            if lab == 0:
                n += 1
                lab = n
            out[p] = lab
    return out, n, pa, pb, m


def label8(im, h, w):
    """8-connected scan of the h x w image ``im`` (flattened); returns as :func:`label4`."""
    out = np.zeros(h * w, dtype=np.int32)
    pa = np.zeros(2 * h * w + 1, dtype=np.int32)
    pb = np.zeros(2 * h * w + 1, dtype=np.int32)
    n = 0
    m = 0
    for r in range(h):
        for c in range(w):
            p = r * w + c
            v = im[p]
            lab = 0
            if c > 0 and im[p - 1] == v:
                lab = out[p - 1]
            if r > 0:
                for d in range(3):
                    # N; only if N differs, NW and NE (N is adjacent to W, NW and NE itself)
                    q = -1
                    if d == 0:
                        if im[p - w] == v:
                            q = p - w
                    elif im[p - w] != v:
                        if d == 1 and c > 0 and im[p - w - 1] == v:
                            q = p - w - 1
                        if d == 2 and c < w - 1 and im[p - w + 1] == v:
                            q = p - w + 1
                    if q >= 0:
                        up = out[q]
                        if lab == 0:
                            lab = up
                        elif up != lab:
                            lo = min(lab, up)
                            hi = max(lab, up)
                            if m == 0 or pa[m - 1] != lo or pb[m - 1] != hi:
                                pa[m] = lo
                                pb[m] = hi
                                m += 1
                            lab = lo
            if lab == 0:
                n += 1
                lab = n
            out[p] = lab
    return out, n, pa, pb, m


def resolve(out, n, pa, pb, m):
    """Unite the m equivalences and relabel ``out`` in place; return the number of regions."""
    uf = np.zeros(n + 1, dtype=np.int32)
    for i in range(n + 1):
        uf[i] = i
    for e in range(m):
        a = pa[e]
        while uf[a] != a:
            uf[a] = uf[uf[a]]
            a = uf[a]
        b = pb[e]
        while uf[b] != b:
            uf[b] = uf[uf[b]]
            b = uf[b]
        if a < b:
            uf[b] = a
        elif b < a:
            uf[a] = b
    # uf[i] <= i for every i: one increasing sweep numbers the roots 1..k and maps the others
    k = 0
    for i in range(1, n + 1):
        if uf[i] == i:
            k += 1
            uf[i] = k
        else:
            uf[i] = uf[uf[i]]
    for p in range(out.shape[0]):
        out[p] = uf[out[p]]
    return k
