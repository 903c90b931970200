"""The NumPy backend of :mod:`mvt._kernels._harris`: each convolution as one whole-image
multiply-add per tap (taps paired and zero taps skipped exactly as the kernel does), the
strength and the local maxima as whole-array expressions, in the kernel's order of operations:
bit-identical results. The greedy selection of separated corners stays a loop (each choice
depends on the ones before), on Python lists, which the interpreter indexes much faster than
NumPy arrays; it stops after ``nfeat`` corners.
"""

from __future__ import annotations

import numpy as np

__all__ = ["conv_cols", "conv_rows", "harris_separable", "local_maxima", "select_separated",
           "strength"]


def conv_cols(a: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Convolve every column of ``a`` with ``k`` (zero padding, 'same'), as the kernel."""
    n = a.shape[0]
    c = k.shape[0] // 2
    out = np.zeros(a.shape)
    for j in range(k.shape[0]):
        off = c - j                      # out[i] += k[j] * a[i + off]
        lo, hi = max(0, -off), min(n, n - off)
        if lo < hi:
            out[lo:hi] += k[j] * a[lo + off:hi + off]
    return out


def conv_rows(a: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Convolve every row of ``a`` with ``k`` (zero padding, 'same'), as the kernel."""
    m = a.shape[1]
    c = k.shape[0] // 2
    out = np.zeros(a.shape)
    for j in range(k.shape[0]):
        off = c - j
        lo, hi = max(0, -off), min(m, m - off)
        if lo < hi:
            out[:, lo:hi] += k[j] * a[:, lo + off:hi + off]
    return out


def _vconv(img: np.ndarray, k: np.ndarray) -> np.ndarray:
    """``out[i] = sum_j k[j] img[i + c - j]`` for every row i (zeros outside), with the taps of
    the kernel's ``_vconv``: zero taps skipped, the others two at a time. Which taps a row
    takes depends on its distance to the ends, so rows are grouped by their tap range."""
    n = img.shape[0]
    L = k.shape[0]
    c = L // 2
    out = np.zeros(img.shape)
    i = 0
    while i < n:
        j0, j1 = max(0, i + c - n + 1), min(L, i + c + 1)
        # the rows from i on with the same range
        i1 = i + 1
        while i1 < n and (max(0, i1 + c - n + 1), min(L, i1 + c + 1)) == (j0, j1):
            i1 += 1
        o = out[i:i1]
        j = j0
        while j < j1:
            s = i + c - j            # source rows s .. s + (i1 - i) - 1 for tap j
            if k[j] == 0.0:
                j += 1
            elif j + 1 < j1 and k[j + 1] != 0.0:
                o += k[j] * img[s:s + i1 - i] + k[j + 1] * img[s - 1:s - 1 + i1 - i]
                j += 2
            else:
                o += k[j] * img[s:s + i1 - i]
                j += 1
        i = i1
    return out


def _hconv(v: np.ndarray, k: np.ndarray) -> np.ndarray:
    """``out[:, q] = sum_j k[j] v[:, q + c - j]`` (zeros outside), as the kernel's ``_hconv``."""
    m = v.shape[1]
    c = k.shape[0] // 2
    out = np.zeros(v.shape)
    for j in range(k.shape[0]):
        off = c - j
        lo, hi = max(0, -off), min(m, m - off)
        if lo < hi and k[j] != 0.0:
            out[:, lo:hi] += k[j] * v[:, lo + off:hi + off]
    return out


def harris_separable(im: np.ndarray, kc: np.ndarray, kr: np.ndarray, g: np.ndarray, k: float,
                     harris: bool, C: np.ndarray, a: np.ndarray, b: np.ndarray,
                     c: np.ndarray) -> None:
    """The corner strength ``C`` and the smoothed ``Ix^2, Iy^2, Ix Iy`` (``a, b, c``) of the
    ``(P, H, W)`` image, as ``_harris.harris_separable``."""
    A = np.zeros(im.shape[1:])
    B = np.zeros(im.shape[1:])
    X = np.zeros(im.shape[1:])
    for p in range(im.shape[0]):
        ix = _hconv(_vconv(im[p], kc), kr)
        iy = _hconv(_vconv(im[p], kr), kc)
        A += ix * ix
        B += iy * iy
        X += ix * iy
    a[:] = _hconv(_vconv(A, g), g)
    b[:] = _hconv(_vconv(B, g), g)
    c[:] = _hconv(_vconv(X, g), g)
    t = a + b
    if harris:
        C[:] = a * b - c * c - k * t * t
    else:
        C[:] = np.where(t != 0.0, (a * b - c * c) / np.where(t != 0.0, t, 1.0), 0.0)


def strength(a: np.ndarray, b: np.ndarray, c: np.ndarray, k: float, harris: bool) -> np.ndarray:
    """Harris ``a b - c^2 - k (a + b)^2`` or Noble ``(a b - c^2) / (a + b)`` (0 where a + b =
    0), as the kernel."""
    det = a * b - c * c
    tr = a + b
    if harris:
        return det - k * tr * tr
    out = np.zeros(a.shape)
    np.divide(det, tr, out=out, where=tr != 0.0)
    return out


def local_maxima(C: np.ndarray, e: int, lower: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns (row-major order) of the pixels ``>= lower`` and strictly greater than
    their 8 neighbours, at least ``max(e, 1)`` from every edge, as the kernel."""
    n, m = C.shape
    g = max(int(e), 1)
    if n - 2 * g <= 0 or m - 2 * g <= 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    v = C[g:n - g, g:m - g]
    keep = v >= lower
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr or dc:
                keep &= v > C[g + dr:n - g + dr, g + dc:m - g + dc]
    rows, cols = np.nonzero(keep)
    return (rows + g).astype(np.int64), (cols + g).astype(np.int64)


def select_separated(x: np.ndarray, y: np.ndarray, distance: float, nfeat: int, nrows: int,
                     ncols: int, cell: int) -> np.ndarray:
    """Accept candidates in order, skipping any closer than ``distance`` to one accepted, until
    ``nfeat`` are accepted; the accepted indices (int64), as the kernel (bucket grid of
    ``cell``)."""
    gr = nrows // cell + 1
    gc = ncols // cell + 1
    xs, ys = x.tolist(), y.tolist()
    buckets: dict[int, list[int]] = {}
    d2 = distance * distance
    out: list[int] = []
    for i in range(len(xs)):
        if len(out) >= nfeat:
            break
        xi, yi = xs[i], ys[i]
        bi, bj = yi // cell, xi // cell
        ok = True
        for r in range(max(bi - 1, 0), min(bi + 2, gr)):
            for q in range(max(bj - 1, 0), min(bj + 2, gc)):
                for j in buckets.get(r * gc + q, ()):
                    dx = float(xs[j] - xi)
                    dy = float(ys[j] - yi)
                    if dx * dx + dy * dy < d2:
                        ok = False
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            buckets.setdefault(bi * gc + bj, []).append(i)
            out.append(i)
    return np.array(out, dtype=np.int64)
