"""The NumPy backend of :mod:`mvt._kernels._moments`: the raw moments of every region by
``numpy.bincount`` and the bounding boxes by ``numpy.minimum.at`` / ``maximum.at`` over the
runs of equal labels along the rows.

The unweighted moments are sums of integers (exact in float64 below 2**53), so any order of
sums gives the kernel's numbers; the weighted ones are added pixel by pixel in row-major
order, which is the order in which ``bincount`` adds them: bit-identical results both ways.
"""

from __future__ import annotations

import numpy as np

__all__ = ["moments", "moments_weighted"]


def _boxes(lab: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                            np.ndarray, np.ndarray]:
    """The runs of equal labels (label, row, first and last column) and the boxes."""
    h, w = lab.shape
    flat = lab.reshape(-1)
    begin = np.ones(flat.size, dtype=bool)
    begin[1:] = flat[1:] != flat[:-1]
    begin[::w] = True                      # every row starts a run
    starts = np.flatnonzero(begin)
    ends = np.append(starts[1:], flat.size) - 1
    k = flat[starts].astype(np.intp)
    r, c0 = np.divmod(starts, w)
    c1 = ends - r * w
    box = np.empty((n + 1, 5), dtype=np.int64)
    box[:, 0], box[:, 1], box[:, 2], box[:, 3], box[:, 4] = w, -1, h, -1, 0
    np.minimum.at(box[:, 0], k, c0)
    np.maximum.at(box[:, 1], k, c1)
    np.minimum.at(box[:, 2], k, r)
    np.maximum.at(box[:, 3], k, r)
    # the first run of each label in row-major order: runs are in that order already
    labels, first = np.unique(k, return_index=True)
    box[labels, 4] = starts[first]
    return k, r, c0, c1, box, starts


def moments(lab: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Raw moments ``[m00, m10, m01, m20, m02, m11]`` and boxes ``[minx, maxx, miny, maxy,
    first]`` of labels 1..n of ``lab`` (rows 0..n, row 0 unused), as ``_moments.moments``."""
    k, r, c0, c1, box, _ = _boxes(lab, n)
    r = r.astype(np.int64)
    # the closed forms of each run's sums, in integers (exact)
    cnt = c1 - c0 + 1
    sx = (c0 + c1) * cnt // 2
    sxx = (c1 * (c1 + 1) * (2 * c1 + 1) - (c0 - 1) * c0 * (2 * c0 - 1)) // 6
    m = np.zeros((n + 1, 6), dtype=np.float64)
    for j, v in enumerate((cnt, sx, r * cnt, sxx, r * r * cnt, r * sx)):
        m[:, j] = _int_sums(k, v, n + 1)
    return m, box


def _int_sums(k: np.ndarray, v: np.ndarray, size: int) -> np.ndarray:
    """Exact per-label sums of the int64 ``v`` (``bincount`` would sum in float64)."""
    out = np.zeros(size, dtype=np.int64)
    np.add.at(out, k, v)
    return out.astype(np.float64)


def moments_weighted(lab: np.ndarray, n: int, wt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """As :func:`moments`, each pixel weighted by ``wt``, as ``_moments.moments_weighted``."""
    h, w = lab.shape
    _, _, _, _, box, _ = _boxes(lab, n)
    k = lab.reshape(-1)
    v = wt.reshape(-1)
    x = np.tile(np.arange(w, dtype=np.float64), h)
    y = np.repeat(np.arange(h, dtype=np.float64), w)
    m = np.zeros((n + 1, 6), dtype=np.float64)
    for j, s in enumerate((v, x * v, y * v, x * x * v, y * y * v, x * y * v)):
        m[:, j] = np.bincount(k, s, minlength=n + 1)
    return m, box
