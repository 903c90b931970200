"""The Canny edge detector on a dask image, with global normalisation and hysteresis."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from .._kernels import load
from ..filters import canny as _canny
from ._core import as_dask_image, block_array, blockwise_apply, da, overlap_apply
from .label import _label_block, _plan

__all__ = ["icanny"]


def _edges(block: np.ndarray, sigma: float) -> np.ndarray:
    """The in-memory kernel's suppressed gradient magnitude (not normalised) of one block."""
    kernel = load("_canny")
    im8, imf = _canny._edge_images(block)
    smooth, diff = _canny._factors(sigma)
    e = np.zeros(block.shape)
    kernel.edges(im8, imf, smooth, diff, 0, block.shape[0], e)
    return e


def _normalise(e: np.ndarray, emax: float) -> np.ndarray:
    return e / emax


def _all_finite(b: np.ndarray) -> np.ndarray:
    return np.array([[np.isfinite(b).all()]])


def _candidates(e: np.ndarray, emax: float, th1: float, th0: float) -> np.ndarray:
    q = e / emax
    return (q > 0) & ((q > th0) | (q >= th1))   # the flood fill's test, as the kernel does it


def _seeds(e: np.ndarray, emax: float, th1: float) -> np.ndarray:
    return (e > 0) & (e / emax >= th1)


def _keep(cand: np.ndarray, e: np.ndarray, keep_local: np.ndarray, emax: float) -> np.ndarray:
    lab = _label_block(cand, 8)[0]
    out = np.zeros(e.shape)
    kept = keep_local[lab - 1] & cand
    out[kept] = e[kept] / emax
    return out


def icanny(im: Any, sigma: float = 1, th1: float = 0.5, th0: float = 0.1) -> da.Array:
    """Canny edges of a dask image, as :func:`mvt.icanny`, bit for bit.

    Smoothing, gradients and non-maximum suppression run block by block with a ghost zone of
    the smoothing and gradient filters' half-width plus one (the suppression's neighbours).
    The strongest edge is then found over the whole image, and hysteresis is global: the
    candidate pixels (normalised strength ``> th0``) are labelled across chunks with
    8-connectivity (:func:`mvt.dask.ilabel`'s method) and the components that hold a seed
    (``>= th1``) are kept, exactly as the in-memory flood fill keeps them.

    Parameters
    ----------
    im : (H, W) dask array
        Greyscale image, any real dtype and chunks.
    sigma, th1, th0
        As :func:`mvt.icanny`.

    Returns
    -------
    (H, W) dask array of float64
        The normalised edge strength at edge pixels, 0 elsewhere.

    Notes
    -----
    The strongest edge and the hysteresis plan are computed now (two passes over the
    suppressed magnitudes); the result is lazy (one more pass). Persist ``im`` if it is
    expensive to compute.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.zeros((30, 30)); a[5:25, 8:22] = 1
    >>> e = mvt.dask.icanny(da.from_array(a, chunks=7)).compute()
    >>> bool(np.array_equal(e, mvt.icanny(a)))
    True

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``icanny``.
    """
    im = as_dask_image(im, "icanny", ndim=(2,))
    probe = np.zeros((3, 3), im.dtype)
    _canny.icanny(probe, sigma, th1, th0)  # the argument checks, with the in-memory messages
    sigma, th1, th0 = float(sigma), float(th1), float(th0)
    if im.dtype.kind == "f":
        finite = im.map_blocks(_all_finite, dtype=bool,
                               chunks=((1,) * im.numblocks[0], (1,) * im.numblocks[1]))
        if not bool(finite.all().compute()):
            raise ValueError("icanny: argument 'im' contains NaN or infinite values")
    smooth, _ = _canny._factors(sigma)
    depth = smooth.size // 2 + 1
    e = overlap_apply(im, functools.partial(_edges, sigma=sigma), (depth, depth), np.float64)
    emax = float(e.max().compute())
    if emax <= 0:
        return e
    if th1 == 0:
        return blockwise_apply(e, functools.partial(_normalise, emax=emax), np.float64)
    cand = blockwise_apply(e, functools.partial(_candidates, emax=emax, th1=th1, th0=th0), bool)
    seeds = blockwise_apply(e, functools.partial(_seeds, emax=emax, th1=th1), bool)
    plan = _plan(cand, 8, seeds)
    nbc = cand.numblocks[1]
    return block_array([cand, e], _keep,
                       lambda i, j: (plan.seeded[plan.tables[i * nbc + j]], emax), "mvt-canny-keep",
                       np.float64)
