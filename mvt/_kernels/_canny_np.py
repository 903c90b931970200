"""The NumPy backend of :mod:`mvt._kernels._canny`: the gradients of a band of rows as whole-
array sums of shifted rows (in the kernel's order of sums), the non-maximum suppression as
whole-array selections, and the hysteresis as connected components (``scipy.ndimage.label``).
The results are bit-identical to the kernel's.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

__all__ = ["edges", "hysteresis"]

_EIGHT = np.ones((3, 3), dtype=bool)


def _gradients(im: np.ndarray, ks: np.ndarray, kd: np.ndarray, ya: int,
               yb: int) -> tuple[np.ndarray, np.ndarray]:
    """``gx, gy`` of image rows ``ya .. yb - 1`` (border replicated), summed as the kernel."""
    h, w = im.shape
    r = ks.shape[0] // 2
    # image rows ya - r .. yb - 1 + r, border replicated, in float64 (exact) once
    ext = im[np.clip(np.arange(ya - r, yb + r), 0, h - 1)].astype(np.float64)

    def rows(off: int) -> np.ndarray:   # image rows y + off for y = ya .. yb - 1
        return ext[r + off:r + off + yb - ya]

    cs = ks[r] * rows(0)
    cd = np.zeros_like(cs)
    for t in range(r):
        pa, pb = rows(r - t), rows(t - r)
        cs = cs + ks[t] * (pa + pb)
        cd = cd + kd[t] * (pa - pb)
    cs = np.pad(cs, ((0, 0), (r, r)), mode="edge")
    cd = np.pad(cd, ((0, 0), (r, r)), mode="edge")
    gx = np.zeros((yb - ya, w))
    gy = ks[r] * cd[:, r:r + w]
    for t in range(r):
        o = 2 * r - t
        gx = gx + kd[t] * (cs[:, o:o + w] - cs[:, t:t + w])
        gy = gy + ks[t] * (cd[:, o:o + w] + cd[:, t:t + w])
    return gx, gy


# rows suppressed per pass: bands of ~128 KiB per float64 intermediate stay in the cache
_BAND_BYTES = 1 << 17


def edges(im8: np.ndarray, imf: np.ndarray, ks: np.ndarray, kd: np.ndarray, y0: int, y1: int,
          out: np.ndarray) -> float:
    """out[y0:y1] = the gradient magnitude where it is a maximum along the gradient
    direction, 0 elsewhere (the outermost rows and columns stay 0); returns the largest value
    of ``out[y0:y1]``, as ``_canny.edges``. The image is ``im8`` if it has rows, else ``imf``
    (the other is an empty ``(0, 0)`` array, as the kernel takes them)."""
    im = im8 if im8.shape[0] > 0 else imf
    rows = max(8, _BAND_BYTES // (8 * im.shape[1]))
    best = 0.0
    for b0 in range(y0, y1, rows):
        best = max(best, _band(im, ks, kd, b0, min(b0 + rows, y1), out))
    return best


def _band(im: np.ndarray, ks: np.ndarray, kd: np.ndarray, y0: int, y1: int,
          out: np.ndarray) -> float:
    h, w = im.shape
    c0, c1 = max(y0, 1), min(y1, h - 1)       # the rows suppressed
    if c0 >= c1 or w < 3:
        return 0.0
    gx, gy = _gradients(im, ks, kd, c0 - 1, c1 + 1)
    mg = np.sqrt(gx * gx + gy * gy)
    m, dx, dy = mg[1:-1, 1:-1], gx[1:-1, 1:-1], gy[1:-1, 1:-1]
    ax, ay = np.abs(dx), np.abs(dy)
    right, down, hor = dx >= 0.0, dy >= 0.0, ax >= ay

    def at(dr: int, dc: int) -> np.ndarray:
        return mg[1 + dr:mg.shape[0] - 1 + dr, 1 + dc:w - 1 + dc]

    u0, u1, u2 = at(-1, -1), at(-1, 0), at(-1, 1)
    l0, l1, l2 = at(1, -1), at(1, 0), at(1, 1)
    cl, cr = at(0, -1), at(0, 1)
    au = np.where(hor, np.where(right, cr, cl), np.where(down, l1, u1))
    ad = np.where(hor, np.where(right, cl, cr), np.where(down, u1, l1))
    du = np.where(down, np.where(right, l2, l0), np.where(right, u2, u0))
    dd = np.where(down, np.where(right, u0, u2), np.where(right, l0, l2))
    t = np.minimum(ax, ay) / np.maximum(np.maximum(ax, ay), 1e-200)
    up = (1.0 - t) * au + t * du
    dn = (1.0 - t) * ad + t * dd
    v = np.where((m > 0.0) & (m >= up) & (m > dn), m, 0.0)
    out[c0:c1, 1:w - 1] = v
    return float(v.max()) if v.size else 0.0


def hysteresis(e: np.ndarray, emax: float, th1: float, th0: float) -> None:
    """In place: ``e / emax`` where the pixel is 8-connected to a seed (``e / emax >= th1``)
    through pixels with ``e / emax > th0``, else 0, as ``_canny.hysteresis``."""
    q = e / emax
    seeds = (e > 0.0) & (q >= th1)
    candidates = (e > 0.0) & ((q > th0) | (q >= th1))
    labels, n = ndimage.label(candidates, structure=_EIGHT)
    keep = np.zeros(n + 1, dtype=bool)
    keep[labels[seeds]] = True
    keep[0] = False
    np.copyto(e, np.where(keep[labels], q, 0.0))
