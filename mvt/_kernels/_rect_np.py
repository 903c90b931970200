"""The NumPy backend of :mod:`mvt._kernels._rect`: the same small-rectangle results over the
whole image at once (minima select values; the variance's sums in the kernel's order)."""

from __future__ import annotations

import numpy as np

from ._morph_np import _block_sums, _padded

__all__ = ["min_rect", "var_rect"]


def min_rect(a: np.ndarray, rowmap: np.ndarray, left: np.ndarray, right: np.ndarray,
             fill: np.ndarray, maximum: bool, n: int, m: int, out: np.ndarray) -> None:
    """``out[y, x]`` = the minimum (maximum) of the padded image over ``[y, y+n) x [x, x+m)``,
    as ``_rect.min_rect``: the minima down the columns, then along the rows (integers:
    exact in any order)."""
    hout, wout = out.shape
    if hout == 0:
        return
    p, _ = _padded(a, rowmap, left, right, fill[0])
    op = np.maximum if maximum else np.minimum
    cols = p[:hout].copy()
    for i in range(1, n):
        op(cols, p[i:i + hout], out=cols)
    out[:] = cols[:, :wout]
    for j in range(1, m):
        op(out, cols[:, j:j + wout], out=out)


def var_rect(a: np.ndarray, rowmap: np.ndarray, left: np.ndarray, right: np.ndarray, c: float,
             ratio: float, n: int, m: int, out: np.ndarray) -> None:
    """ivar's sample variance over ``[y, y+n) x [x, x+m)`` of the padded image minus ``c``, as
    ``_rect.var_rect``: the same sums in the same order (rows, then columns), the same
    formula, and the two-pass moments where it is not trusted: bit-identical."""
    hout, wout = out.shape
    if hout == 0:
        return
    p, _ = _padded(a, rowmap, left, right, 0.0)
    cnt = n * m
    count = float(cnt)
    # infinities and NaN make NaN here as in the kernel, silently (then two passes)
    with np.errstate(invalid="ignore", over="ignore"):
        d = p - c
        d2 = d * d
        s1 = _block_sums(_block_sums(d, m, 1), n, 0)[:hout, :wout]
        s2 = _block_sums(_block_sums(d2, m, 1), n, 0)[:hout, :wout]
        e1 = s1 / count
        msq = e1 * e1
        m2 = s2 / count - msq
        out[:] = m2 * count / (count - 1)
        good = (m2 > 0) & (msq <= ratio * m2) & np.isfinite(m2)
        ys, xs = np.nonzero(~good)
        if ys.size:
            samples = [d[ys + i, xs + j] for i in range(n) for j in range(m)]
            s = np.zeros(ys.size)
            for v in samples:
                s += v
            mean = s / cnt
            q = np.zeros(ys.size)
            for v in samples:
                t = v - mean
                q += t * t
            out[ys, xs] = q / cnt * count / (count - 1)
