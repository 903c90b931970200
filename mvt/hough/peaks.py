"""houghpeaks: the strongest lines in a Hough accumulator.

References
----------
Machine Vision Toolbox Release 2 manual: ihough (houghpeaks).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import check_int, describe
from .transform import HoughAccumulator, HoughParams, _merge_params

__all__ = ["houghpeaks"]


def houghpeaks(H: HoughAccumulator, n: int = 5, params: HoughParams | None = None,
               **kw: Any) -> np.ndarray:
    """Find up to ``n`` peaks in a Hough accumulator, refined to sub-cell precision.

    Repeatedly: take the largest cell (the first in column-major order, as MATLAB's ``max``),
    stop if it is below ``houghThresh`` times the largest cell of ``H.h``, refine its row and
    column to the means of the row and column indices over the ``interpWidth`` square around it,
    weighted by the accumulator values (only when that square lies inside the accumulator), then
    clear every cell closer than ``radius`` cells to the rounded refined position.

    Parameters
    ----------
    H : HoughAccumulator
        From :func:`ihough` or :func:`ihough_xy`; it is not modified.
    n : int, default 5
        Largest number of peaks to return.
    params : HoughParams, optional
        ``houghThresh``, ``radius`` and ``interpWidth`` are used; keyword arguments override them.

    Returns
    -------
    (k, 3) ndarray of float64, k <= n
        One row ``[d, theta, strength]`` per peak, strongest first: the offset in pixels and the
        angle in radians linearly interpolated from ``H.d`` and ``H.theta`` at the refined
        position, and the peak value relative to the largest cell (1 for the first peak).

    Examples
    --------
    >>> from mvt import ihough_xy
    >>> pts = [[x, 10] for x in range(20)] + [[4, y] for y in range(20)]
    >>> p = houghpeaks(ihough_xy(pts, [0, 19], 8), 2, interpWidth=1)
    >>> p
    array([[10.        ,  0.        ,  1.        ],
           [ 4.        ,  1.57079633,  1.        ]])

    References
    ----------
    Machine Vision Toolbox Release 2 manual: ihough (houghpeaks). Release 2 built its clearing
    mask for a square accumulator only; here it is correct for any shape.
    """
    if not isinstance(H, HoughAccumulator):
        raise TypeError(f"houghpeaks: argument 'H' must be a HoughAccumulator (from ihough or "
                        f"ihough_xy), got {describe(H)}")
    n = check_int(n, "houghpeaks", "n", min=0)
    p = _merge_params("houghpeaks", params, kw)
    h = np.array(H.h, dtype=np.float64)  # working copy: cells are cleared as peaks are found
    raw = np.asarray(H.h, dtype=np.float64)
    nr, nc = h.shape
    gmax = float(raw.max()) if raw.size else 0.0
    # a window wider than the accumulator never fits (nw2 <= r < nr - nw2): capping it keeps
    # the result, and interpWidth=10**20 no longer reaches NumPy's "Maximum allowed size"
    nw2 = min((int(p.interpWidth) - 1) // 2, max(nr, nc))
    offs = np.arange(-nw2, nw2 + 1, dtype=np.float64)
    rr, cc = np.mgrid[0:nr, 0:nc]
    peaks: list[list[float]] = []
    if gmax <= 0:
        return np.zeros((0, 3))
    for _ in range(n):
        idx = int(np.argmax(h.T))  # column-major order: ties go to the lowest column, then row
        c, r = divmod(idx, nr)
        mx = float(h[r, c])
        if mx < gmax * p.houghThresh or mx <= 0:
            break
        rf, cf = float(r), float(c)
        if nw2 <= r < nr - nw2 and nw2 <= c < nc - nw2:
            win = raw[r - nw2:r + nw2 + 1, c - nw2:c + nw2 + 1]
            s = win.sum()
            if s > 0:
                rf = r + float((win.sum(axis=1) * offs).sum() / s)
                cf = c + float((win.sum(axis=0) * offs).sum() / s)
        d = float(np.interp(rf, np.arange(nr), H.d))
        theta = float(np.interp(cf, np.arange(nc), H.theta))
        peaks.append([d, theta, mx / gmax])
        r0, c0 = np.floor(rf + 0.5), np.floor(cf + 0.5)
        # radius * radius: a radius of 1e300 squares to inf, where ** raised OverflowError
        # (atheris hough harness, issue 26)
        h[(cc - c0) ** 2 + (rr - r0) ** 2 < p.radius * p.radius] = 0
    return np.array(peaks, dtype=np.float64).reshape(-1, 3)
