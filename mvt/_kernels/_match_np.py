"""The NumPy backend of :mod:`mvt._kernels._match`: the correlations as the sum, in order over
the template samples, of each sample's multiple of the shifted region, and the window sums as
running sums (``numpy.cumsum``, which adds in order), in the kernel's order of sums:
bit-identical results.
"""

from __future__ import annotations

import numpy as np

__all__ = ["zncc_normalise", "zncc_search", "zncc_template"]

# template samples times offsets held at once by zncc_search (float64: 16 MiB, twice)
_TERMS = 1 << 21


def zncc_template(t: np.ndarray, th: int, tw: int, rows: np.ndarray, r0: int) -> None:
    """The mean of the template ``t`` taken out in place and the result reversed into
    ``rows[r0:r0 + th, :tw]`` (unless ``rows`` has no rows or it does not fit), as
    ``_match.zncc_template``
    (whose sum is NumPy's pairwise ``np.add.reduce``)."""
    t -= np.add.reduce(t) / t.size
    if (0 < rows.shape[0] and r0 >= 0 and r0 + th <= rows.shape[0] and tw <= rows.shape[1]
            and th * tw <= t.size):
        rows[r0:r0 + th, :tw] = t[:th * tw].reshape(th, tw)[::-1, ::-1]


def zncc_search(t: np.ndarray, tss: float, region: np.ndarray, out: np.ndarray) -> None:
    """ZNCC of the zero-mean template ``t`` (sum of squares ``tss``) at every offset of
    ``region`` into ``out``, as ``_match.zncc_search``."""
    th, tw = t.shape
    ny, nx = out.shape
    rw = region.shape[1]
    flat = region.reshape(-1)
    n = (ny - 1) * rw + nx
    # every template sample's multiple of the region shifted by its offset, then their sum
    # down the samples in order
    acc = np.zeros(ny * rw)
    if th * tw * n <= _TERMS:
        o = (np.arange(th)[:, None] * rw + np.arange(tw)[None, :]).reshape(-1)
        terms = t.reshape(-1, 1) * flat[o[:, None] + np.arange(n)[None, :]]
        # a reduction over the rows of a C-contiguous array adds row after row (NumPy sums
        # pairwise only along the contiguous axis): the order of the kernel, and the tests
        # compare them bit for bit
        np.add.reduce(terms, axis=0, out=acc[:n])
    else:   # too many to hold at once: one sample at a time, in the same order
        head = acc[:n]
        for u in range(th):
            for v in range(tw):
                head += t[u, v] * flat[u * rw + v:u * rw + v + n]
    zncc_normalise(acc.reshape(ny, rw), 0, tss, region, th, tw, out)


def zncc_normalise(num: np.ndarray, j0: int, tss: float, region: np.ndarray, th: int, tw: int,
                   out: np.ndarray) -> None:
    """ZNCC scores into ``out`` from the correlations ``num[i, j0 + j]``, as
    ``_match.zncc_normalise`` (clipped to [-1, 1]; -1 for windows with no variation)."""
    th, tw, j0 = int(th), int(tw), int(j0)
    n = th * tw
    ny, nx = out.shape
    # the column sums over the template's height for every output row i, made as the kernel
    # does: the first from rows 0 .. th - 1 in turn, each next one by the row that enters
    # less the row that leaves
    d1 = np.empty((ny, region.shape[1]))
    d2 = np.empty_like(d1)
    d1[0] = 0.0
    d2[0] = 0.0
    for u in range(th):
        d1[0] += region[u]
        d2[0] += region[u] * region[u]
    if ny > 1:
        a, b = region[:ny - 1], region[th:th + ny - 1]
        d1[1:] = b - a
        d2[1:] = b * b - a * a
    c1 = np.cumsum(d1, axis=0)
    c2 = np.cumsum(d2, axis=0)
    p1 = np.zeros((ny, c1.shape[1] + 1))
    p2 = np.zeros_like(p1)
    np.cumsum(c1, axis=1, out=p1[:, 1:])
    np.cumsum(c2, axis=1, out=p2[:, 1:])
    sq = p1[:, tw:tw + nx] - p1[:, :nx]
    sqq = p2[:, tw:tw + nx] - p2[:, :nx]
    var = sqq - sq * sq / n
    ok = 1.0 * ((tss > 0.0) & (var > 1e-12 * sqq))
    score = ok * (num[:, j0:j0 + nx] / np.sqrt(ok * (tss * var) + (1.0 - ok))) - (1.0 - ok)
    np.minimum(np.maximum(score, -1.0), 1.0, out=out)
