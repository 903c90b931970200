"""The NumPy backend of :mod:`mvt._kernels._label`: the runs of every row by comparing
neighbours, the touching runs of consecutive rows by ``numpy.searchsorted``, and the regions as
the connected components of the runs (``scipy.sparse.csgraph.connected_components``),
numbered in row-major order of their first pixel as the kernel numbers them. Labels and
adjacency pairs are identical to the kernel's (in the same order).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

__all__ = ["row_runs", "runs4", "runs8"]


def row_runs(im: np.ndarray, h: int, w: int) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                       np.ndarray]:
    """The runs of the flattened h x w image, as ``_label.row_runs``: ``(start, end, value,
    rowptr)``."""
    a = im.reshape(h, w)
    begin = np.ones((h, w), dtype=bool)
    begin[:, 1:] = a[:, 1:] != a[:, :-1]
    pos = np.flatnonzero(begin)
    rowptr = np.zeros(h + 1, dtype=np.int32)
    np.cumsum(begin.sum(axis=1), out=rowptr[1:])
    start = (pos % w).astype(np.int32)
    end = np.empty_like(start)
    end[:-1] = start[1:]
    end[rowptr[1:] - 1] = w                  # the last run of each row
    return start, end, im[pos].astype(np.int64), rowptr


def _join(start: np.ndarray, end: np.ndarray, value: np.ndarray, rowptr: np.ndarray, h: int,
          w: int, eight: bool, out: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    nr = int(rowptr[h])
    row = np.repeat(np.arange(h, dtype=np.int64), np.diff(rowptr))
    gs = row * w + start                     # runs as row-major pixel intervals [gs, ge)
    ge = row * w + end
    # the runs of the row above that touch run i: [lo, hi) in the global run order
    below = np.arange(rowptr[1], nr)
    s, e = gs[below] - w, ge[below] - w
    if eight:   # touching at a corner counts too
        lo = np.searchsorted(ge, s, "left")
        hi = np.searchsorted(gs, e, "right")
    else:
        lo = np.searchsorted(ge, s, "right")
        hi = np.searchsorted(gs, e, "left")
    lo = np.maximum(lo, rowptr[row[below] - 1])
    hi = np.minimum(hi, rowptr[row[below]])
    cnt = np.maximum(hi - lo, 0)
    vi = np.repeat(below, cnt)               # for each run, its touching runs in order
    vk = np.repeat(lo - np.cumsum(cnt) + cnt, cnt) + np.arange(cnt.sum())
    same = value[vi] == value[vk]
    graph = coo_matrix((np.ones(int(same.sum()), dtype=np.int8), (vi[same], vk[same])),
                       shape=(nr, nr))
    _, comp = connected_components(graph, directed=False)
    # number the regions by their first run (the smallest run index), as the kernel
    ids, first = np.unique(comp, return_index=True)
    rank = np.empty(ids.size, dtype=np.int32)
    rank[np.argsort(first, kind="stable")] = np.arange(1, ids.size + 1, dtype=np.int32)
    uf = rank[comp]
    out[:] = np.repeat(uf, end - start)
    # adjacency pairs: neighbours along a row, then the touching runs of different value
    # (in the kernel's order), then the border regions
    hor = np.flatnonzero(start[1:] != 0)
    qa = np.concatenate([hor, vk[~same]])
    qb = np.concatenate([hor + 1, vi[~same]])
    border = np.concatenate([np.arange(rowptr[0], rowptr[1]), np.arange(rowptr[h - 1], nr),
                             np.stack([rowptr[:-1], rowptr[1:] - 1], axis=1).ravel()])
    pa = np.concatenate([uf[qa], np.zeros(border.size, dtype=np.int64)]).astype(np.int64)
    pb = np.concatenate([uf[qb], uf[border]]).astype(np.int64)
    return int(ids.size), pa, pb


def runs4(start: np.ndarray, end: np.ndarray, value: np.ndarray, rowptr: np.ndarray, h: int,
          w: int, out: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    """4-connected regions of runs, as ``_label.runs4``: fills ``out``, gives ``(n, pa, pb)``."""
    return _join(start, end, value, rowptr, h, w, False, out)


def runs8(start: np.ndarray, end: np.ndarray, value: np.ndarray, rowptr: np.ndarray, h: int,
          w: int, out: np.ndarray) -> tuple[int, np.ndarray, np.ndarray]:
    """8-connected regions of runs, as ``_label.runs8``: fills ``out``, gives ``(n, pa, pb)``."""
    return _join(start, end, value, rowptr, h, w, True, out)
