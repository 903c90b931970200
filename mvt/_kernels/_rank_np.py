"""The NumPy backend of :mod:`mvt._kernels._rank`: rank filters over the whole image at once.

``select_net`` runs the selection network on whole image planes (each compare-exchange one
``numpy.minimum``/``maximum`` pass over all output rows at once). ``rank_runs`` takes
``scipy.ndimage.rank_filter`` over the window's footprint where no sample lies outside the
image, and otherwise sorts the samples of each window (in bands of rows, to bound the
memory) and picks each pixel's scaled rank. Ranks select values: identical results.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

__all__ = ["median5", "rank_runs", "select_net"]

# samples sorted at once by rank_runs' general path (int32: 16 MiB)
_SORT_BLOCK = 1 << 22


def rank_runs(a: np.ndarray, runs: np.ndarray, nbins: int, shift: int, order: int, total: int,
              sentinel: int, out: np.ndarray) -> int:
    """``out[y, x]`` = the order-th smallest sample of the window (samples equal to
    ``sentinel`` are outside and not counted; the rank is scaled to the samples there are);
    returns the number of empty windows, as ``_rank.rank_runs``."""
    hout, wout = out.shape
    if hout == 0 or wout == 0:
        return 0
    offsets = [(i, j0 + c) for i, j0, L in runs.tolist() for c in range(L)]
    outside = a == sentinel
    if not outside.any():
        n = max(i for i, _ in offsets) + 1
        m = max(j for _, j in offsets) + 1
        fp = np.zeros((n, m), dtype=bool)
        for i, j in offsets:
            fp[i, j] = True
        r = ndimage.rank_filter(a, int(order) - 1, footprint=fp, mode="constant")
        out[:] = r[n // 2:n // 2 + hout, m // 2:m // 2 + wout]
        return 0
    big = np.iinfo(np.int32).max      # above every sample (each below nbins)
    rows = max(1, _SORT_BLOCK // max(1, wout * len(offsets)))
    empty = 0
    for y0 in range(0, hout, rows):
        y1 = min(y0 + rows, hout)
        s = np.stack([a[y0 + i:y1 + i, j:j + wout] for i, j in offsets], axis=-1)
        s = s.astype(np.int32)
        gone = np.stack([outside[y0 + i:y1 + i, j:j + wout] for i, j in offsets], axis=-1)
        s[gone] = big
        s.sort(axis=-1)
        cnt = len(offsets) - gone.sum(axis=-1)
        k = np.full(cnt.shape, int(order), dtype=np.int64)
        part = (cnt < total) & (cnt > 0)
        if total > 1:
            k[part] = 1 + ((order - 1) * (cnt[part] - 1) * 2 + (total - 1)) // (2 * (total - 1))
        none = cnt == 0
        empty += int(none.sum())
        v = np.take_along_axis(s, np.clip(k - 1, 0, len(offsets) - 1)[..., None], axis=-1)[..., 0]
        out[y0:y1] = np.where(none, 0, v)
    return empty


def select_net(a: np.ndarray, rowmap: np.ndarray, left: np.ndarray, right: np.ndarray,
               prog: np.ndarray, t: np.ndarray, stride: int, nb: int, top: int,
               out: np.ndarray) -> None:
    """``out[y, :]`` = row ``top`` of the work rows after running ``prog`` on the padded rows
    ``y .. y + n - 1``, for every output row at once, as ``_rank.select_net`` (instructions
    ``(code, d, s, shift, shrink)``: 0 compare-exchange, 1 minimum into d, 2 maximum into s,
    3 copy). ``t`` only gives the number of work rows, ``t.size // (stride * nb)``: all
    output rows are worked on here at once."""
    hout, wout = out.shape
    if hout == 0:
        return
    n = rowmap.shape[0] - hout + 1
    rows = a[np.maximum(rowmap, 0)]
    p = np.concatenate([rows[:, np.maximum(left, 0)], rows, rows[:, np.maximum(right, 0)]],
                       axis=1)
    wp = p.shape[1]
    t = np.empty((t.size // (stride * nb), hout, wp), a.dtype)
    for r in range(n):
        t[r] = p[r:r + hout]
    for code, d, s, sh, shrink in prog.tolist():
        length = wp - shrink
        u = t[d, :, :length]
        v = t[s, :, :length]
        if code == 0:
            lo = np.minimum(u, v)
            np.maximum(u, v, out=v)
            u[...] = lo
        elif code == 1:
            np.minimum(u, v, out=u)
        elif code == 2:
            np.maximum(u, v, out=v)
        else:
            u[...] = t[s, :, sh:sh + length]
    out[:] = t[int(top), :, :wout]


_TW = 256  # as mvt._kernels._rank (tools/gen_median5.py)


def median5(a: np.ndarray, rowmap: np.ndarray, nl: int, strips: np.ndarray, t: np.ndarray,
            out: np.ndarray) -> None:
    """``out`` = the 5x5 median of the padded image, as ``_rank.median5``: per tile of ``_TW``
    output columns (read from ``a`` or from ``strips`` as there), the columns of 5 sorted, then
    sorted pairs of neighbouring columns, sorted triples (pair x and column x + 2), and the
    13th of triple x and pair x + 3. ``t`` is not used."""
    h, w = a.shape
    hout, wout = out.shape
    s = 0
    for c0 in range(0, wout, _TW):
        if nl <= c0 <= w + nl - _TW - 4:
            tile = a[:, c0 - nl:c0 - nl + _TW + 4]
        else:
            tile = strips[s * h:(s + 1) * h]
            s += 1
        n = min(_TW, wout - c0)
        rows = tile[np.maximum(rowmap, 0)][:, :n + 4]
        col = np.sort(np.stack([rows[k:k + hout] for k in range(5)], axis=-1), axis=-1)
        pair = np.sort(np.concatenate([col[:, :-1], col[:, 1:]], axis=-1), axis=-1)
        triple = np.sort(np.concatenate([pair[:, :n], col[:, 2:n + 2]], axis=-1), axis=-1)
        both = np.sort(np.concatenate([triple, pair[:, 3:n + 3]], axis=-1), axis=-1)
        out[:, c0:c0 + n] = both[..., 12]
