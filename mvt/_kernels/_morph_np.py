"""The NumPy backend of :mod:`mvt._kernels._morph`: the windowed minima and sums over the whole
image at once.

``min_runs`` makes the padded image (from the wrapper's maps), reduces it along the rows once
per step of the kernel's plan (each step the minimum of three shifted copies of an earlier
reduction) and takes the minimum of the reductions each run needs, shifted by the run's
offset: a handful of whole-image passes. Minima select values, so the results are the
kernel's (a tie between -0.0 and 0.0 may keep the other zero: equal values), and NaN is
counted as the kernel counts it (the wrappers refuse an image with NaN). The sums are
made in the kernel's order (the same blocks of van Herk/Gil-Werman running sums, each by
``numpy.add.accumulate``, which adds in order): bit-identical.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

__all__ = ["min_cols", "min_runs", "moments_exact", "sum_cols", "sum_rows", "sum_runs"]

SHORT = 8  # as the kernel: sums over at most SHORT samples are taken directly


def _padded(a: np.ndarray, rowmap: np.ndarray, left: np.ndarray, right: np.ndarray,
            f: object) -> tuple[np.ndarray, np.ndarray]:
    """The padded image (fill ``f`` where a map says -1) and the image rows it holds."""
    w = a.shape[1]
    nl, nr = left.shape[0], right.shape[0]
    rows = a[np.maximum(rowmap, 0)]
    p = np.empty((rowmap.shape[0], nl + w + nr), a.dtype)
    p[:, nl:nl + w] = rows
    for cols, sl in ((left, slice(0, nl)), (right, slice(nl + w, nl + w + nr))):
        if cols.shape[0]:
            p[:, sl] = rows[:, np.maximum(cols, 0)]
            p[:, sl][:, cols < 0] = f
    p[rowmap < 0] = f
    return p, rows


def min_runs(a: np.ndarray, rowmap: np.ndarray, left: np.ndarray, right: np.ndarray,
             fill: np.ndarray, rev_in: bool, rev_out: bool, acc: bool, plan: np.ndarray,
             runs: np.ndarray, nh: int, chk: np.ndarray, out: np.ndarray) -> None:
    """``out[y, x]`` = the minimum over the window's runs (with ``out`` itself if ``acc``), as
    ``_morph.min_runs`` (padded rows from ``rowmap``/``left``/``right``, ``fill[0]`` outside,
    reversed by ``fill[1] - p`` on input and/or output; NaN counted into ``chk``)."""
    hout, wout = out.shape
    if hout == 0:
        return
    f, c = fill[0], fill[1]
    p, rows = _padded(a, rowmap, left, right, f)
    if chk.shape[0] > 0:
        chk += np.isnan(rows[rowmap >= 0]).sum(axis=0)
    if rev_in:
        p = c - p
    wp = p.shape[1]
    red: list[np.ndarray | None] = [None] * int(nh)
    red[0] = p
    for d, s, s1, s2, shrink in plan.tolist():
        src = red[s]
        length = wp - shrink
        r = np.empty_like(p)
        np.minimum(src[:, :length], src[:, s1:s1 + length], out=r[:, :length])
        np.minimum(r[:, :length], src[:, s2:s2 + length], out=r[:, :length])
        red[d] = r
    res = out if acc else None
    for i, j0, h in runs.tolist():
        v = red[h][i:i + hout, j0:j0 + wout]
        if res is None:
            res = out
            out[:] = v
        else:
            np.minimum(out, v, out=out)
    if rev_out:
        np.subtract(c, out, out=out)


def min_cols(a: np.ndarray, n: int, out: np.ndarray) -> None:
    """``out[y, x] = min(a[y:y+n, x])``, as ``_morph.min_cols``."""
    hout = a.shape[0] - n + 1
    if n <= SHORT:
        out[:] = a[:hout]
        for k in range(1, n):
            np.minimum(out, a[k:k + hout], out=out)
        return
    f = ndimage.minimum_filter1d(a, n, axis=0, mode="nearest")
    out[:] = f[n // 2:n // 2 + hout]


def _block_sums(a: np.ndarray, L: int, axis: int) -> np.ndarray:
    """Sums of ``L`` consecutive samples along ``axis`` (0 or 1), as the kernel's
    ``_row_sum`` / ``sum_cols``: directly up to SHORT, else forward and backward running sums
    within blocks of ``L`` samples."""
    if axis == 0:
        return _block_sums(a.T, L, 1).T
    ha, wa = a.shape
    w = wa - L + 1
    if L <= SHORT:
        o = a[:, :w].copy()
        for k in range(1, L):
            o += a[:, k:k + w]
        return o
    nb = -(-wa // L)
    pad = np.zeros((ha, nb * L))
    pad[:, :wa] = a
    blocks = pad.reshape(ha, nb, L)
    g = np.add.accumulate(blocks, axis=2).reshape(ha, nb * L)
    h = np.add.accumulate(blocks[:, :, ::-1], axis=2)[:, :, ::-1].reshape(ha, nb * L)
    o = h[:, :w] + g[:, L - 1:L - 1 + w]
    o[:, ::L] = h[:, :w:L]
    return o


def sum_rows(a: np.ndarray, L: int, out: np.ndarray) -> None:
    """``out[y, x] = sum(a[y, x:x+L])``, as ``_morph.sum_rows``."""
    out[:] = _block_sums(a, int(L), 1)[:out.shape[0], :out.shape[1]]


def sum_cols(a: np.ndarray, n: int, out: np.ndarray) -> None:
    """``out[y, x] = sum(a[y:y+n, x])``, as ``_morph.sum_cols``."""
    out[:] = _block_sums(a, int(n), 0)


def sum_runs(a: np.ndarray, runs: np.ndarray, lengths: np.ndarray, out: np.ndarray) -> None:
    """``out[y, x]`` += the sum over runs ``(i, j0, q)`` of ``sum(a[y+i, x+j0 :
    x+j0+lengths[q]])``, added in the kernel's order (by ``i``, then by run)."""
    hout, wout = out.shape
    sums = [_block_sums(a, int(L), 1) for L in lengths.tolist()]
    order = np.argsort(runs[:, 0], kind="stable")
    for i, j0, q in runs[order].tolist():
        out += sums[q][i:i + hout, j0:j0 + wout]


def moments_exact(a: np.ndarray, valid: np.ndarray, runs: np.ndarray, ys: np.ndarray,
                  xs: np.ndarray, out: np.ndarray) -> None:
    """Two-pass ``(count, mean, M2, M3, M4)`` of the window at each listed pixel, as
    ``_morph.moments_exact`` (sums in the kernel's order; NaN moments for an empty window)."""
    wa = a.shape[1]
    base = ys * wa + xs
    af, vf = a.reshape(-1), valid.reshape(-1)
    cnt = np.zeros(ys.shape[0], dtype=np.int64)
    s = np.zeros(ys.shape[0])
    samples = []
    for i, j0, L in runs.tolist():
        for j in range(j0, j0 + L):
            at = base + (i * wa + j)
            v = vf[at] != 0
            x = np.where(v, af[at], 0.0)   # +0.0 where not counted: adds nothing
            samples.append((v, x))
            cnt += v
            s += x
    empty = cnt == 0
    mean = s / np.where(empty, 1, cnt)
    m2 = np.zeros_like(s)
    m3 = np.zeros_like(s)
    m4 = np.zeros_like(s)
    for v, x in samples:
        d = np.where(v, x - mean, 0.0)
        d2 = d * d
        m2 += d2
        m3 += d2 * d
        m4 += d2 * d2
    n = np.where(empty, 1, cnt)
    out[:, 0] = cnt
    out[:, 1] = np.where(empty, np.nan, mean)
    out[:, 2] = np.where(empty, np.nan, m2 / n)
    out[:, 3] = np.where(empty, np.nan, m3 / n)
    out[:, 4] = np.where(empty, np.nan, m4 / n)
