"""Generalised neighbourhood operation: iwindow.

A Python callable is evaluated on the window of every pixel. That costs one Python call per
pixel, so the common NumPy reductions are recognised and computed without calling them:
``np.min/np.max/np.ptp`` with the morphology kernel, ``np.median`` with the exact rank kernel,
``np.mean/np.sum/np.var/np.std`` with the window sums of :mod:`mvt.morphology.stats`. Other NumPy
reductions that take ``axis`` (``np.prod``, ``np.nanmean``, ...) are applied to blocks of windows
at once. Windows are gathered a block of rows at a time, so memory stays bounded whatever the
window size.

References
----------
Machine Vision Toolbox Release 2 manual: iwindow.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from .._util import as_float, check_image, describe
from ._window import SE, check_edge, out_shape, pad, parse_se, per_plane, valid_padded

__all__ = ["iwindow"]

# Functions that may be named by a string, as in MATLAB's iwindow(im, se, 'mean').
_NAMED: dict[str, Callable[..., Any]] = {
    "mean": np.mean, "median": np.median, "max": np.max, "min": np.min, "sum": np.sum,
    "std": np.std, "var": np.var, "prod": np.prod, "ptp": np.ptp,
}
# Reductions computed by the kernels (the same values as calling them on each window).
_FAST: dict[Any, str] = {
    np.max: "max", np.amax: "max", np.min: "min", np.amin: "min", np.ptp: "ptp",
    np.median: "median", np.mean: "mean", np.sum: "sum", np.var: "var", np.std: "std",
}
# Reductions whose f(block, axis=-1) equals f applied to each window of the block.
_AXIS: set[Any] = {
    np.max, np.amax, np.min, np.amin, np.ptp, np.median, np.mean, np.sum, np.var, np.std,
    np.prod, np.nanmax, np.nanmin, np.nanmedian, np.nanmean, np.nansum, np.nanvar, np.nanstd,
    np.nanprod, np.any, np.all, np.count_nonzero,
}
_BLOCK = 1 << 21  # samples gathered at once (16 MB of float64)


def _resolve(func: Any) -> Callable[..., Any]:
    if isinstance(func, str):
        try:
            return _NAMED[func.lower()]
        except KeyError:
            raise ValueError(
                f"iwindow: argument 'func' must be a callable or one of "
                f"{', '.join(map(repr, _NAMED))}, got {func!r}") from None
    if not callable(func):
        raise TypeError(f"iwindow: argument 'func' must be a callable (or a function name), "
                        f"got {describe(func)}")
    return func


def _first(r: Any) -> float:
    a = np.asarray(r)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"iwindow: argument 'func' must return a real number, got {describe(r)}")
    if a.size == 0:
        raise ValueError("iwindow: argument 'func' returned an empty result")
    return float(a.flat[0])


def _generic(x: np.ndarray, se: SE, f: Callable[..., Any], edge: str) -> np.ndarray:
    """Call ``f`` on the float64 window vector of every pixel (blocks of rows at a time)."""
    hout, wout = out_shape(x.shape, se, edge, "iwindow")
    out = np.empty((hout, wout))
    p = pad(x, se, edge, 0.0)
    win = sliding_window_view(p, se.shape)
    vwin = sliding_window_view(valid_padded(x.shape, se, edge), se.shape) if edge == "none" \
        else None
    step = max(1, _BLOCK // max(1, wout * se.total))
    for y0 in range(0, hout, step):
        y1 = min(hout, y0 + step)
        block = win[y0:y1][..., se.mask]  # (rows, wout, N) in raster order of se
        full = np.ones(block.shape[:2], bool) if vwin is None else \
            vwin[y0:y1][..., se.mask].all(axis=-1)
        if any(f is g for g in _AXIS) and full.all():
            out[y0:y1] = np.asarray(f(block, axis=-1), dtype=np.float64)
            continue
        vblock = None if vwin is None else vwin[y0:y1][..., se.mask].astype(bool)
        for i in range(y1 - y0):
            for j in range(wout):
                v = block[i, j] if full[i, j] else block[i, j][vblock[i, j]]
                out[y0 + i, j] = _first(f(v))
    return out


def _fast(plane: np.ndarray, se: SE, kind: str, edge: str, backend: str | None) -> np.ndarray:
    from .morph import _minmax
    from .rank import _rank_plane
    from .stats import moments

    if kind in ("max", "min"):
        return as_float(_minmax(plane, se, kind, edge, backend, "iwindow"))
    if kind == "ptp":
        return (as_float(_minmax(plane, se, "max", edge, backend, "iwindow"))
                - as_float(_minmax(plane, se, "min", edge, backend, "iwindow")))
    if kind == "median":
        n = se.total
        lo = as_float(_rank_plane(plane, se, (n + 1) // 2, edge, backend, "iwindow"))
        if n % 2:
            return lo
        hi = as_float(_rank_plane(plane, se, n // 2 + 1, edge, backend, "iwindow"))
        return (lo + hi) / 2
    count, mean, m = moments(plane, se, edge, 1 if kind in ("mean", "sum") else 2, backend,
                             "iwindow")
    if kind == "mean":
        return mean
    if kind == "sum":
        return mean * count
    return m[0] if kind == "var" else np.sqrt(m[0])


def _iwindow(im: Any, se: Any, func: Any, edge: Any = "border", backend: str | None = None,
             fast: bool = True) -> np.ndarray:
    im = check_image(im, "iwindow")
    s = parse_se(se, "iwindow")
    f = _resolve(func)
    edge = check_edge(edge, "iwindow")
    if edge == "none" and not s.origin_on:
        from .morph import check_not_empty

        check_not_empty(im.shape[:2], s, "iwindow")

    def one(plane: np.ndarray) -> np.ndarray:
        kind = next((k for g, k in _FAST.items() if g is f), None) if fast else None
        has_nan = plane.dtype.kind == "f" and bool(np.isnan(plane).any())
        if kind is not None and not (has_nan and kind in ("max", "min", "ptp", "median")) \
                and not (kind == "median" and edge == "none"):
            return _fast(plane, s, kind, edge, backend)
        return _generic(as_float(plane), s, f, edge)

    return per_plane(im, one)


def iwindow(im: Any, se: Any, func: Callable[[np.ndarray], Any] | str,
            edge: str = "border") -> np.ndarray:
    """A general function of the neighbourhood of every pixel.

    For every pixel the image values under the active elements of ``se`` are packed into a
    vector, in raster order from the top left (row by row, each row left to right), and passed
    to ``func``; the first element of its result becomes the output pixel.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype; each plane on its own.
    se : (n, m) array_like
        The neighbourhood: elements ``> 0``, origin at ``(n // 2, m // 2)`` as in :func:`imorph`.
    func : callable or str
        Called as ``func(v)`` with ``v`` a 1-D float64 array of the window samples; it returns a
        real number (or an array, whose first element is used). A name as in MATLAB (``'mean'``,
        ``'median'``, ``'max'``, ``'min'``, ``'sum'``, ``'std'``, ``'var'``, ``'prod'``,
        ``'ptp'``) means the NumPy function. ``np.min``, ``np.max``, ``np.ptp``, ``np.median``,
        ``np.mean``, ``np.sum``, ``np.var`` and ``np.std`` are computed by compiled kernels
        without calling them per pixel: min/max/ptp/median exactly as the call would give, the
        sums and moments to rounding (relative 1e-12). Other NumPy reductions that take
        ``axis`` (``np.prod``, ``np.nanmean``, ...) are applied to many windows per call.
    edge : {'border', 'none', 'trim', 'wrap'}, default 'border'
        Edge mode, as in :func:`imorph`; with ``'none'``, ``v`` holds only the image pixels of
        the window (so its length varies near the border).

    Returns
    -------
    ndarray of float64
        Same shape as ``im`` (smaller for ``'trim'``).

    Notes
    -----
    With ``'none'``, Release 2 passed a partly stale vector (the samples of an earlier pixel
    where the window left the image); mvt passes only the window's own image pixels.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, iwindow.

    Examples
    --------
    The manual's example, the mean over an annulus:

    >>> import numpy as np
    >>> import mvt
    >>> image = np.random.default_rng(0).random((40, 40))
    >>> se = mvt.kcircle([5, 10])
    >>> out = iwindow(image, se, 'mean')
    >>> out.shape, bool(np.isclose(out[20, 20], image[10:31, 10:31][se > 0].mean()))
    ((40, 40), True)

    Any function of the window vector (raster order from the top left):

    >>> im = np.arange(9.0).reshape(3, 3)
    >>> iwindow(im, np.ones((1, 3)), lambda v: v[2] - v[0], 'trim')
    array([[2.],
           [2.],
           [2.]])
    """
    return _iwindow(im, se, func, edge)
