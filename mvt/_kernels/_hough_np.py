"""The NumPy backend of :mod:`mvt._kernels._hough`: the edge points by ``numpy.nonzero`` and
the votes of all points for a block of angles at once, accumulated by ``numpy.bincount``.

``bincount`` adds the weights into each cell in the order given, which is the kernel's order
(for each angle, the points in turn), so the accumulator is bit-identical.
"""

from __future__ import annotations

import numpy as np

__all__ = ["edge_points", "hough_vote"]

# votes computed at once (a block of angles times all points): 16 MiB per float64 temporary
_BLOCK = 1 << 21


def edge_points(mag: np.ndarray, thresh: float,
                border: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Columns, rows and values of the pixels with ``|mag| > thresh`` at least ``border``
    pixels from every edge, in row-major order (float64 each)."""
    n, m = mag.shape
    b = int(border)
    inner = np.abs(mag[b:max(n - b, b), b:max(m - b, b)])
    rows, cols = np.nonzero(inner > thresh)
    return ((cols + b).astype(np.float64), (rows + b).astype(np.float64),
            inner[rows, cols].astype(np.float64))


def hough_vote(x: np.ndarray, y: np.ndarray, w: np.ndarray, costh: np.ndarray,
               sinth: np.ndarray, dmin: float, dinc: float, nd: int) -> np.ndarray:
    """The ``(nd, nth)`` accumulator of the votes of points ``(x, y)`` weighted ``w``, as
    ``_hough.hough_vote`` (MATLAB ``round`` of ``(d - dmin) / dinc``, out-of-range rows
    dropped)."""
    nth = costh.shape[0]
    npt = x.shape[0]
    ht = np.zeros((nth, nd))
    if npt == 0 or nth == 0 or nd <= 0:
        return ht.T.copy()
    step = max(1, _BLOCK // npt)
    for k0 in range(0, nth, step):
        k1 = min(k0 + step, nth)
        nk = k1 - k0
        # (y cos + x sin - dmin) / dinc, in the kernel's order of operations
        t = np.multiply.outer(costh[k0:k1], y)
        t += np.multiply.outer(sinth[k0:k1], x)
        t -= dmin
        t /= dinc
        # MATLAB round for t >= 0.5 (t + 0.5 truncated); (-0.5, 0.5) is row 0 on its own,
        # since 0.49999999999999994 + 0.5 rounds to 1.0
        r = np.where(t >= 0.5, np.floor(t + 0.5), 0.0)
        keep = (t > -0.5) & (r < nd)
        # the dropped votes go to one extra cell past the end, discarded
        r = np.where(keep, r + (np.arange(nk) * nd)[:, None], nk * nd)
        votes = np.bincount(r.astype(np.intp).ravel(), np.broadcast_to(w, t.shape).ravel(),
                            minlength=nk * nd + 1)
        ht[k0:k1] = votes[:nk * nd].reshape(nk, nd)
    return ht.T.copy()
