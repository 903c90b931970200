"""Neighbourhood and pixel-wise operations on dask arrays, equal to the in-memory ones.

Every function takes the in-memory function's arguments, with a dask array (or a NumPy array,
wrapped) for the image, and returns a lazy dask array with the chunks of the input. Filters
and selections are bit-for-bit the in-memory results; ``ivar`` and ``iwindow``'s compiled
means and moments agree to 1e-12 relative (they shift by a typical value of the block, not of
the whole image, before summing).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from .. import filters as _filters
from .. import monadic as _monadic
from .. import morphology as _morph
from .._util import check_choice, check_real
from ..morphology._window import check_edge, parse_se
from ._core import as_dask_image, blockwise_apply, da, overlap_apply

__all__ = ["iclose", "igamma", "ilaplace", "imono", "imorph", "inormhist", "iopen", "irank",
           "ismooth", "isobel", "istretch", "ivar", "iwindow"]


def _probe(im: da.Array, shape: tuple[int, int]) -> np.ndarray:
    """A small zero image of ``im``'s dtype and planes, for checking the other arguments
    with the in-memory function itself (same errors, same messages)."""
    return np.zeros(tuple(shape) + im.shape[2:], im.dtype)


# ---------------------------------------------------------------------------- linear filters

def ismooth(im: Any, sigma: float) -> da.Array:
    """Gaussian smoothing of a dask image, as :func:`mvt.ismooth` (zero padding outside).

    Parameters
    ----------
    im : (H, W) or (H, W, P) dask array
        The image, any real dtype, any chunks (planes are kept in one chunk).
    sigma : float
        Standard deviation in pixels, > 0; the ghost zone is the kernel half-width
        ``ceil(2 * sigma)``.

    Returns
    -------
    (H, W) or (H, W, P) dask array of float64
        Bit for bit ``mvt.ismooth`` of the whole image, with the chunks of ``im``.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(1).random((40, 30))
    >>> out = mvt.dask.ismooth(da.from_array(a, chunks=7), 2).compute()
    >>> bool(np.array_equal(out, mvt.ismooth(a, 2)))
    True

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``ismooth``.
    """
    im = as_dask_image(im, "ismooth")
    sigma = check_real(sigma, "ismooth", "sigma", positive=True)
    w = math.ceil(2 * sigma)
    return overlap_apply(im, functools.partial(_filters.ismooth, sigma=sigma), (w, w),
                         np.float64)


def ilaplace(im: Any) -> da.Array:
    """Laplacian filtering of a dask image, as :func:`mvt.ilaplace` (ghost zone 1).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(2).random((20, 20))
    >>> bool(np.array_equal(mvt.dask.ilaplace(da.from_array(a, chunks=6)).compute(),
    ...                     mvt.ilaplace(a)))
    True
    """
    im = as_dask_image(im, "ilaplace")
    return overlap_apply(im, _filters.ilaplace, (1, 1), np.float64)


def _sobel_part(block: np.ndarray, Dx: Any, part: int) -> np.ndarray:
    if part < 0:
        return _filters.isobel(block, Dx)
    return _filters.isobel(block, Dx, gradients=True)[part]


def isobel(im: Any, Dx: Any = None, *, gradients: bool = False) -> Any:
    """Sobel gradient magnitude (or both gradients) of a dask image, as :func:`mvt.isobel`.

    The ghost zone is 1 for the Sobel kernel and the larger side of ``Dx`` for a user kernel.
    With ``gradients=True`` the result is ``SobelGradients(ih, iv)`` of two dask arrays.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(3).random((20, 20))
    >>> ih, iv = mvt.dask.isobel(da.from_array(a, chunks=6), gradients=True)
    >>> bool(np.array_equal(ih.compute(), mvt.isobel(a, gradients=True).ih))
    True
    """
    im = as_dask_image(im, "isobel", ndim=(2,))
    _filters.isobel(_probe(im, (3, 3)), Dx, gradients=gradients)  # the argument checks
    d = 1 if Dx is None else max(np.shape(Dx))
    if not gradients:
        return overlap_apply(im, functools.partial(_sobel_part, Dx=Dx, part=-1), (d, d),
                             np.float64)
    ih, iv = (overlap_apply(im, functools.partial(_sobel_part, Dx=Dx, part=p), (d, d),
                            np.float64) for p in (0, 1))
    return _filters.SobelGradients(ih, iv)


# ------------------------------------------------------------------- morphology and windows

def _trimmed(full: da.Array, se_shape: tuple[int, int], steps: int) -> da.Array:
    """The 'trim' result from the 'border' one: windows that lie inside the image do not
    depend on the edge mode; ``steps`` passes each remove ``n - 1`` rows, ``n // 2`` above
    (twice that in all for a pass and its reflection)."""
    n, m = se_shape
    h, w = full.shape[:2]
    if steps == 1:
        top, bottom, left, right = n // 2, n - 1 - n // 2, m // 2, m - 1 - m // 2
    else:  # steps passes of se, then steps of its reflection: (n - 1) per pair
        top = bottom = (steps // 2) * (n - 1)
        left = right = (steps // 2) * (m - 1)
    if h - top - bottom < 1 or w - left - right < 1:
        raise ValueError("with edge='trim' the image is smaller than the structuring element")
    return full[top:h - bottom, left:w - right]


def _window_op(im: da.Array, se: Any, edge: str, func: str, block_fn: Any, dtype: Any,
               passes: int = 1) -> da.Array:
    s = parse_se(se, func)
    edge = check_edge(edge, func)
    n, m = s.shape
    h, w = im.shape[:2]
    if edge == "trim" and (h < (n - 1) * passes + 1 or w < (m - 1) * passes + 1):
        raise ValueError(f"{func}: with edge='trim' the image ({im.shape[0]}x{im.shape[1]}) "
                         f"must be larger than the structuring element ({n}x{m}) allows")
    work_edge = "border" if edge == "trim" else edge
    depth = (passes * (n // 2), passes * (m // 2))
    out = overlap_apply(im, functools.partial(block_fn, edge=work_edge), depth, dtype,
                        wrap=edge == "wrap")
    if edge == "trim":
        out = _trimmed(out, (n, m), passes)
    return out


def _diff_dtype(dt: np.dtype) -> np.dtype:
    return np.dtype(f"u{dt.itemsize}") if dt.kind == "i" else dt


def imorph(im: Any, se: Any, op: str, edge: str = "border") -> da.Array:
    """Greyscale morphology (min, max, diff) of a dask image, as :func:`mvt.imorph`.

    The ghost zone is half the structuring element; every edge mode works, ``'wrap'`` by
    periodic ghost zones, ``'trim'`` by cropping the ``'border'`` result.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(4).integers(0, 255, (30, 30), dtype=np.uint8)
    >>> out = mvt.dask.imorph(da.from_array(a, chunks=4), np.ones((5, 5)), 'max', 'wrap')
    >>> bool(np.array_equal(out.compute(), mvt.imorph(a, np.ones((5, 5)), 'max', 'wrap')))
    True
    """
    im = as_dask_image(im, "imorph")
    op = check_choice(op, ("min", "max", "diff"), "imorph", "op")
    dtype = _diff_dtype(im.dtype) if op == "diff" else im.dtype

    def block(b: np.ndarray, edge: str) -> np.ndarray:
        return _morph.imorph(b, se, op, edge)

    return _window_op(im, se, edge, "imorph", block, dtype)


def _open_close(im: Any, se: Any, N: int, edge: str, func: str) -> da.Array:
    im = as_dask_image(im, func)
    f = _morph.iopen if func == "iopen" else _morph.iclose
    if se is None:
        se = np.ones((3, 3))
    parse_se(se, func)
    f(_probe(im, (1, 1)), se, N, edge="border")  # checks N

    def block(b: np.ndarray, edge: str) -> np.ndarray:
        return f(b, se, N, edge=edge)

    return _window_op(im, se, edge, func, block, im.dtype, passes=2 * int(N))


def iopen(im: Any, se: Any = None, N: int = 1, *, edge: str = "border") -> da.Array:
    """Greyscale opening of a dask image, as :func:`mvt.iopen` (ghost zone: ``2 N`` half
    elements, one per pass).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(5).random((25, 25))
    >>> bool(np.array_equal(mvt.dask.iopen(da.from_array(a, chunks=5), N=2).compute(),
    ...                     mvt.iopen(a, N=2)))
    True
    """
    return _open_close(im, se, N, edge, "iopen")


def iclose(im: Any, se: Any = None, N: int = 1, *, edge: str = "border") -> da.Array:
    """Greyscale closing of a dask image, as :func:`mvt.iclose` (ghost zone as
    :func:`iopen`).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(6).random((25, 25))
    >>> bool(np.array_equal(mvt.dask.iclose(da.from_array(a, chunks=5)).compute(),
    ...                     mvt.iclose(a)))
    True
    """
    return _open_close(im, se, N, edge, "iclose")


def irank(im: Any, order: int, se: Any, nbins: int | str = 256,
          edge: str = "border") -> da.Array:
    """Rank filter of a dask image, as :func:`mvt.irank` (ghost zone: half the window).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(7).random((25, 25))
    >>> bool(np.array_equal(mvt.dask.irank(da.from_array(a, chunks=6), 5, np.ones((3, 3)))
    ...                     .compute(), mvt.irank(a, 5, np.ones((3, 3)))))
    True
    """
    im = as_dask_image(im, "irank")
    if isinstance(nbins, str):
        nbins, edge = 256, nbins
    s = parse_se(se, "irank")
    _morph.irank(_probe(im, s.shape), order, se, nbins, "border")  # checks order, nbins

    def block(b: np.ndarray, edge: str) -> np.ndarray:
        return _morph.irank(b, order, se, nbins, edge)

    return _window_op(im, se, edge, "irank", block, im.dtype)


def ivar(im: Any, se: Any, op: str, edge: str = "border") -> da.Array:
    """Window variance, skewness or kurtosis of a dask image, as :func:`mvt.ivar`.

    Agrees with the in-memory result to 1e-12 relative (not bit for bit: both shift the
    samples by a typical value before summing, here that of each block).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(8).random((25, 25))
    >>> out = mvt.dask.ivar(da.from_array(a, chunks=6), np.ones((3, 3)), 'var').compute()
    >>> bool(np.allclose(out, mvt.ivar(a, np.ones((3, 3)), 'var'), rtol=1e-12, atol=0))
    True
    """
    im = as_dask_image(im, "ivar")
    s = parse_se(se, "ivar")
    _morph.ivar(_probe(im, s.shape), se, op, "border")  # checks op

    def block(b: np.ndarray, edge: str) -> np.ndarray:
        return _morph.ivar(b, se, op, edge)

    return _window_op(im, se, edge, "ivar", block, np.float64)


def iwindow(im: Any, se: Any, func: Any, edge: str = "border") -> da.Array:
    """A function of every pixel's window over a dask image, as :func:`mvt.iwindow`.

    ``func`` must pickle (a NumPy function, a name, or a module-level function) to run on
    distributed workers.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(9).random((20, 20))
    >>> out = mvt.dask.iwindow(da.from_array(a, chunks=6), np.ones((3, 3)), np.max)
    >>> bool(np.array_equal(out.compute(), mvt.iwindow(a, np.ones((3, 3)), np.max)))
    True
    """
    im = as_dask_image(im, "iwindow")
    s = parse_se(se, "iwindow")
    _morph.iwindow(_probe(im, s.shape), se, func, "border")  # checks func

    def block(b: np.ndarray, edge: str) -> np.ndarray:
        return _morph.iwindow(b, se, func, edge)

    return _window_op(im, se, edge, "iwindow", block, np.float64)


# ------------------------------------------------------------------------ pixel-wise, global

def imono(rgb: Any, *, method: str = "rec601") -> da.Array:
    """Colour to greyscale of a dask image, as :func:`mvt.imono` (block by block).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(10).integers(0, 255, (9, 8, 3), dtype=np.uint8)
    >>> bool(np.array_equal(mvt.dask.imono(da.from_array(a, chunks=(4, 4, 3))).compute(),
    ...                     mvt.imono(a)))
    True
    """
    rgb = as_dask_image(rgb, "imono", ndim=(3,))
    out = _monadic.imono(_probe(rgb, (1, 1)), method=method)  # checks, and the result dtype
    return blockwise_apply(rgb, functools.partial(_monadic.imono, method=method), out.dtype,
                           drop_axis=2)


def igamma(im: Any, gamma: float, maxval: float | None = None) -> da.Array:
    """Gamma correction of a dask image, as :func:`mvt.igamma` (block by block).

    A negative pixel raises the in-memory function's ValueError when the block is computed.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.arange(12, dtype=np.uint8).reshape(3, 4)
    >>> bool(np.array_equal(mvt.dask.igamma(da.from_array(a, chunks=2), 0.5).compute(),
    ...                     mvt.igamma(a, 0.5)))
    True
    """
    im = as_dask_image(im, "igamma")
    gamma = check_real(gamma, "igamma", "gamma", positive=True)
    if maxval is None:  # the default of the dtype, fixed here so every block uses it
        maxval = float(np.iinfo(im.dtype).max) if im.dtype.kind in "iu" else 1.0
    maxval = check_real(maxval, "igamma", "maxval", positive=True)
    return blockwise_apply(im, functools.partial(_monadic.igamma, gamma=gamma, maxval=maxval),
                           np.float64)


def _stretch_block(b: np.ndarray, lo: float, hi: float, newmax: float) -> np.ndarray:
    x = np.asarray(b, dtype=np.float64)
    if hi == lo:
        out = np.zeros_like(x)
        out[np.isnan(x)] = np.nan
        return out
    return (x - lo) * (newmax / (hi - lo))


def _minmax_inf(b: np.ndarray) -> np.ndarray:
    x = np.asarray(b, dtype=np.float64)
    if x.size == 0 or np.all(np.isnan(x)):
        return np.array([[np.inf, -np.inf, float(np.isinf(x).any())]])
    return np.array([[np.nanmin(x), np.nanmax(x), float(np.isinf(x).any())]])


def istretch(im: Any, newmax: float = 1) -> da.Array:
    """Linear normalisation of a dask image to 0..newmax, as :func:`mvt.istretch`.

    The image minimum and maximum are computed first (one pass over the image, now), then the
    mapping is applied block by block (lazily).

    Raises
    ------
    ValueError
        If the image contains infinite values (found by the first pass).

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(11).random((10, 10)) * 50
    >>> bool(np.array_equal(mvt.dask.istretch(da.from_array(a, chunks=3), 255).compute(),
    ...                     mvt.istretch(a, 255)))
    True
    """
    im = as_dask_image(im, "istretch")
    newmax = check_real(newmax, "istretch", "newmax")
    parts = im.map_blocks(_minmax_inf, dtype=np.float64, drop_axis=list(range(2, im.ndim)),
                          chunks=((1,) * im.numblocks[0], (3,) * im.numblocks[1]))
    p = parts.compute().reshape(-1, 3)
    if p[:, 2].any():
        raise ValueError("istretch: argument 'im' contains infinite values")
    lo, hi = float(p[:, 0].min()), float(p[:, 1].max())
    if lo > hi:  # every pixel NaN
        return im.astype(np.float64)
    return blockwise_apply(im, functools.partial(_stretch_block, lo=lo, hi=hi, newmax=newmax),
                           np.float64)


def _level_counts(b: np.ndarray, nbins: int) -> np.ndarray:
    levels = b.view(np.uint8) if b.dtype.kind == "b" else b
    return np.bincount(levels.ravel(), minlength=nbins)[None, None, :]


def _unique_counts(b: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
    x = np.asarray(b, dtype=np.float64)
    ok = x[~np.isnan(x)]
    v, c = np.unique(ok, return_counts=True)
    return v, c, bool(np.isinf(ok).any())


def _merge_unique(parts: list[tuple[np.ndarray, np.ndarray, bool]]
                  ) -> tuple[np.ndarray, np.ndarray, bool]:
    v = np.concatenate([p[0] for p in parts])
    c = np.concatenate([p[1] for p in parts])
    u, inv = np.unique(v, return_inverse=True)
    return u, np.bincount(inv, weights=None if c.size == 0 else c, minlength=u.size).astype(
        np.int64), any(p[2] for p in parts)


def _lut_levels(b: np.ndarray, lut: np.ndarray) -> np.ndarray:
    levels = b.view(np.uint8) if b.dtype.kind == "b" else b
    return lut[levels]


def _lut_values(b: np.ndarray, values: np.ndarray, lut: np.ndarray) -> np.ndarray:
    x = np.asarray(b, dtype=np.float64)
    out = np.full(x.shape, np.nan)
    ok = ~np.isnan(x)
    out[ok] = lut[np.searchsorted(values, x[ok])]
    return out


def inormhist(im: Any) -> da.Array:
    """Histogram equalisation of a dask image, as :func:`mvt.inormhist`, exactly.

    The histogram is global and exact: per-block level counts summed (bool, uint8, uint16)
    or per-block distinct values and counts merged (every other dtype), computed now; the
    look-up table is then applied block by block (lazily). Bit for bit the in-memory result.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.random.default_rng(12).integers(0, 40, (12, 12)).astype(np.uint8)
    >>> bool(np.array_equal(mvt.dask.inormhist(da.from_array(a, chunks=5)).compute(),
    ...                     mvt.inormhist(a)))
    True
    """
    im = as_dask_image(im, "inormhist", ndim=(2,))
    if im.dtype.kind in "ub" and im.dtype.itemsize <= 2:
        nbins = 256 if im.dtype.itemsize == 1 else 65536
        counts = im.map_blocks(_level_counts, nbins, dtype=np.int64, new_axis=2,
                               chunks=((1,) * im.numblocks[0], (1,) * im.numblocks[1],
                                       (nbins,))).sum(axis=(0, 1)).compute()
        cdf = np.cumsum(counts)
        cdf_min = cdf[counts > 0][0]
        denom = cdf[-1] - cdf_min
        if denom == 0:
            return da.zeros(im.shape, chunks=im.chunks)
        lut = (cdf - cdf_min) * (255.0 / denom)
        return blockwise_apply(im, functools.partial(_lut_levels, lut=lut), np.float64)
    import dask

    blocks = im.to_delayed().ravel()
    parts = [dask.delayed(_unique_counts)(b) for b in blocks]
    # a tree of merges, so that no task holds more than a few blocks' distinct values
    while len(parts) > 1:
        parts = [dask.delayed(_merge_unique)(parts[i:i + 8]) for i in range(0, len(parts), 8)]
    values, counts, has_inf = dask.compute(parts[0])[0]
    if has_inf:
        raise ValueError("inormhist: argument 'im' contains infinite values")
    if values.size == 0:
        return da.full(im.shape, np.nan, chunks=im.chunks)
    cdf = np.cumsum(counts)
    denom = cdf[-1] - cdf[0]
    lut = np.zeros(values.size) if denom == 0 else (cdf - cdf[0]) * (255.0 / denom)
    return blockwise_apply(im, functools.partial(_lut_values, values=values, lut=lut),
                           np.float64)

