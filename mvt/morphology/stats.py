"""Neighbourhood statistics: ivar (variance, skewness, kurtosis over a window).

How it stays both fast and accurate:

1. The image is shifted by a constant ``c`` (the median of a regular sample of its pixels), so
   that a large common offset (an image around 1e6) costs no precision: ``d = im - c`` is exact
   for such images.
2. The window sums of ``d, d**2, ...`` come from the kernel ``mvt._kernels._morph`` (van
   Herk-style block sums: each window sum adds at most ``2n`` or ``2m`` terms, so its rounding
   error is bounded by the window, not by the image width as with cumulative sums). The central
   moments follow from these power sums.
3. That formula cancels badly where the window's mean is far from ``c`` compared with its
   spread. Those pixels (``mean(d)**2 > R * M2``, with ``R = 1e4`` for 'var' and ``1e2`` for
   'skew'/'kurt', and every window whose moments are not positive and finite) are recomputed
   exactly with two passes (mean first, then the moments about it) by the kernel's
   ``moments_exact``. A constant window therefore has variance exactly 0.
4. The variance over a rectangle up to 8x8 (every edge mode but 'none') is all of this in one
   pass of ``mvt._kernels._rect.var_rect``, on bands of rows: the same sums in the same order, the
   same test and two-pass fallback, so the same bits, without the image-sized arrays of
   ``d``, ``d**2``, their sums and the formula (2048x2048 5x5 on one thread: ~95 -> ~27 ms).

References
----------
Machine Vision Toolbox Release 2 manual: ivar.
P. Pébay, "Formulas for robust, one-pass parallel computation of covariances and arbitrary-order
statistical moments", Sandia report SAND2008-6212, 2008 (why power sums need care).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import as_float, check_image, describe, log, new_image
from ._window import SE, check_edge, out_shape, pad, pad_maps, parse_se, per_plane, valid_padded

__all__ = ["ivar"]

_OPS = {"variance": 2, "skewness": 3, "kurtosis": 4}  # matched on their first letters
# Fall back to the exact two-pass moments where mean(d)**2 > _RATIO[order] * M2.
_RATIO = {2: 1e4, 3: 1e2, 4: 1e2}


def window_sum(a: np.ndarray, se: SE, hout: int, wout: int, backend: str | None) -> np.ndarray:
    """Sum of the padded float64 array ``a`` over the active elements of ``se`` at every pixel."""
    from .._kernels import load

    k = load("_morph", backend)
    a = np.ascontiguousarray(a, dtype=np.float64)
    n, m = se.shape
    if se.is_rectangle:
        if m > 1:
            rows = np.empty((a.shape[0], wout))
            k.sum_rows(a, m, rows)
        else:
            rows = a
        if n > 1:
            out = np.empty((hout, wout))
            k.sum_cols(rows, n, out)
        else:
            out = rows.copy() if rows is a else rows
        return out
    out = np.zeros((hout, wout))
    k.sum_runs(a, se.qruns, se.lengths, out)
    return out


# The shift c is the median of at most this many pixels, sampled on a regular grid: any value
# typical of the image serves (step 1 of the module notes), and a median of all of them cost
# more than the window sums.
_SAMPLE = 1 << 16


def _typical(x: np.ndarray) -> float:
    """The median of the finite values of a regular sample of ``x`` (of all of ``x`` if the
    sample has none; 0 if ``x`` has none)."""
    step = max(1, int(np.ceil(np.sqrt(x.size / _SAMPLE))))
    for a in (x[::step, ::step], x):
        finite = a[np.isfinite(a)]
        if finite.size:
            return float(np.median(finite))
    return 0.0


def moments(plane: np.ndarray, se: SE, edge: str, order: int, backend: str | None,
            func: str, want_mean: bool = True
            ) -> tuple[np.ndarray | float, np.ndarray, list[np.ndarray]]:
    """(count, mean, [M2, ..., M_order]) over the window of a 2-D plane, all float64
    (``order`` 1: just the count and the mean). ``count`` is a number where every window holds
    all the elements of ``se`` (every edge mode but 'none').

    ``Mp`` is the p-th central moment ``sum((v - mean)**p) / count`` (population form).
    ``want_mean=False`` (ivar): the returned mean is left about the shift ``c`` (one pass over
    the image less; the moments do not depend on it).
    """
    from .._kernels import load

    hout, wout = out_shape(plane.shape, se, edge, func)
    x = as_float(plane)
    c = _typical(x)
    if edge == "trim":  # pad may return x itself: not to be changed in place
        d = pad(x - c, se, edge, 0.0)
    else:  # padded first, then shifted in place: the same values, one image-sized array less
        d = pad(x, se, edge, c)
        d -= c
    count: np.ndarray | float
    if edge == "none":
        valid = valid_padded(plane.shape, se, edge)
        count = window_sum(valid, se, hout, wout, backend)
    else:
        valid = None
        count = float(se.total)   # every window holds all its elements
    sums = [window_sum(d ** p if p > 1 else d, se, hout, wout, backend)
            for p in range(1, order + 1)]
    # In place where an array is not needed again: each fresh image-sized array costs its page
    # faults as well as its pass.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for s in sums:
            s /= count
        e = sums  # raw moments about c
        mean = e[0]
        if order == 1:  # the mean alone: a sum of d is accurate, nothing to recompute
            mean += c
            return count, mean, []
        higher = []
        if order >= 3:
            higher.append(e[2] - 3 * mean * e[1] + 2 * mean ** 3)
        if order >= 4:
            higher.append(e[3] - 4 * mean * e[2] + 6 * mean ** 2 * e[1] - 3 * mean ** 4)
        msq = mean ** 2
        m2 = e[1]
        m2 -= msq  # M2 = e[1] - mean**2, in place after the last use of e[1]
        m = [m2, *higher]
        good = m[0] > 0
        good &= msq <= _RATIO[order] * m[0]
        for mp in m:
            good &= np.isfinite(mp)
    redo = np.flatnonzero(~good.ravel())
    if redo.size:
        log.debug("%s: %d of %d windows recomputed with two passes", func, redo.size, good.size)
        k = load("_morph", backend)
        if valid is None:
            valid = np.ones(d.shape, np.uint8)
        ys, xs = np.divmod(redo.astype(np.int64), wout)
        exact = np.empty((redo.size, 5))
        # C order: pad() returns a Fortran-ordered plane unchanged when there is nothing to pad,
        # and the compiled kernel refused it with a TypeError naming no function (issue 26)
        k.moments_exact(np.ascontiguousarray(d), np.ascontiguousarray(valid),
                        np.ascontiguousarray(se.runs), ys, xs, exact)
        mean.ravel()[redo] = exact[:, 1]
        for i, mp in enumerate(m):
            mp.ravel()[redo] = exact[:, 2 + i]
    if want_mean:
        mean += c
    return count, mean, m


# The kernel's SHORT: windows up to this size are summed directly (var_rect's sums).
_SHORT = 8
# var_rect's time per pixel on one thread (5x5, 2048x2048: ~7.5 ns).
_VAR_RECT_NS = 7.5


def _var_rect(plane: np.ndarray, se: SE, edge: str, backend: str | None,
              func: str) -> np.ndarray:
    """ivar 'var' of a small rectangle, every edge mode but 'none': the computation of
    :func:`moments` and ``_ivar`` (the same shift, power sums, test and two-pass fallback, in
    the same order: bit-identical) in one pass of the kernel's ``var_rect``, on bands of rows
    (each output row from its own window: the result does not depend on the bands)."""
    from .._kernels import load, run_bands

    k = load("_rect", backend)
    hout, wout = out_shape(plane.shape, se, edge, func)
    x = np.ascontiguousarray(as_float(plane))
    c = _typical(x)
    rowmap, left, right = pad_maps(x.shape, se, edge)
    n, m = se.shape
    out = new_image((hout, wout), np.float64)

    def band(y0: int, y1: int) -> None:
        # in each thread: the plain-Python kernel meets inf - inf as NumPy scalars, silently
        # as the compiled one (its windows go to two passes)
        with np.errstate(invalid="ignore", over="ignore"):
            k.var_rect(x, rowmap[y0:y1 + n - 1], left, right, c, _RATIO[2], n, m, out[y0:y1])

    run_bands(band, hout, wout, _VAR_RECT_NS)
    return out


def _ivar(im: Any, se: Any, op: Any, edge: Any = "border", backend: str | None = None
          ) -> np.ndarray:
    func = "ivar"
    im = check_image(im, func)
    s = parse_se(se, func)
    if not isinstance(op, str):
        raise TypeError(f"{func}: argument 'op' must be one of 'var', 'skew', 'kurt', "
                        f"got {describe(op)}")
    orders = [o for name, o in _OPS.items() if len(op) >= 3 and name.startswith(op.lower())]
    if not orders:
        raise ValueError(f"{func}: argument 'op' must be one of 'var', 'skew', 'kurt', got {op!r}")
    order = orders[0]
    edge = check_edge(edge, func)
    log.debug("%s: %d pixels in mask", func, s.total)

    n, m_ = s.shape
    if order == 2 and s.is_rectangle and n <= _SHORT and m_ <= _SHORT and s.total > 1 \
            and edge != "none":
        return per_plane(im, lambda plane: _var_rect(plane, s, edge, backend, func))

    def one(plane: np.ndarray) -> np.ndarray:
        count, _, m = moments(plane, s, edge, order, backend, func, want_mean=False)
        with np.errstate(divide="ignore", invalid="ignore"):
            if order == 2:
                out = m[0]
                out *= count
                out /= count - 1
                if isinstance(count, np.ndarray):
                    out[np.broadcast_to(count < 2, out.shape)] = np.nan
                elif count < 2:  # a number: every window holds all of the mask
                    out[...] = np.nan
            elif order == 3:
                out = m[1] / m[0] ** 1.5
            else:
                out = m[2] / m[0] ** 2
        return out

    return per_plane(im, one)


def ivar(im: Any, se: Any, op: str, edge: str = "border") -> np.ndarray:
    """Neighbourhood statistics: variance, skewness or kurtosis over a window.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype (computed as float64); each plane on its own. NaN propagates
        to every window that contains it.
    se : (n, m) array_like
        The neighbourhood: elements ``> 0``, origin at ``(n // 2, m // 2)`` as in :func:`imorph`.
    op : {'var', 'skew', 'kurt'}
        The statistic of the ``c`` window samples ``v`` with mean ``mu`` and central moments
        ``Mp = sum((v - mu)**p) / c``:

        - ``'var'``: the sample variance ``M2 * c / (c - 1)`` (as ``numpy.var(v, ddof=1)``);
          NaN for a window of one pixel;
        - ``'skew'``: the standardised skewness ``M3 / M2**1.5`` (as ``scipy.stats.skew(v)`` and
          MATLAB's ``skewness``);
        - ``'kurt'``: the kurtosis ``M4 / M2**2``, 3 for a normal distribution (as
          ``scipy.stats.kurtosis(v, fisher=False)`` and MATLAB's ``kurtosis``).

        Skewness and kurtosis of a constant window are NaN (0/0). As in Release 2 the name is
        matched on its first letters (``'variance'``, ``'skewness'``, ``'kurtosis'`` work too).
    edge : {'border', 'none', 'trim', 'wrap'}, default 'border'
        Edge mode, as in :func:`imorph`; with ``'none'`` each window uses its ``c`` image pixels.

    Returns
    -------
    ndarray of float64
        Same shape as ``im`` (smaller for ``'trim'``).

    Notes
    -----
    Release 2 returned ``N/(N-1)`` times the third and fourth central moments, not standardised;
    mvt returns the standard statistics (``docs/differences-from-r2.md``). The result does not
    suffer from cancellation on images with a large mean (see the module documentation): a
    window of ``1e6 + noise`` has the variance of the noise to ~1e-12.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ivar.

    Examples
    --------
    >>> import numpy as np
    >>> im = np.zeros((5, 5)); im[:, 3:] = 1
    >>> ivar(im, np.ones((1, 3)), 'var')[0]
    array([0.        , 0.        , 0.33333333, 0.33333333, 0.        ])
    >>> float(ivar(1e6 + np.arange(9.0).reshape(3, 3), np.ones((3, 3)), 'var')[1, 1])
    7.5
    """
    return _ivar(im, se, op, edge)
