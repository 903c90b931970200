"""Rank filter: irank.

The kernel ``mvt._kernels._rank`` keeps the histogram of the window and updates it as the window
slides along a row (2 updates per horizontal run of the structuring element and pixel), then
moves a pointer to the requested rank from where it was at the previous pixel. uint8 and uint16
images are histogrammed by value; any other image (signed integers, floats) is first replaced by
the indices of its sorted distinct values (``numpy.unique``), ranked exactly the same way, and
mapped back, so every result is one of the input pixel values.

Full rectangles up to 5 x 5 (the usual 3x3 and 5x5 medians), with any edge mode but 'none',
take a selection network instead (``mvt.morphology._network``): no branch on the data, every
compare-exchange a vectorised pass over an image row. The 5x5 median of a uint8 (or bool) image
takes ``mvt._kernels._rank.median5``, the same kind of network with its stages kept in vector
registers (about 2.8x faster at 2048x2048).

References
----------
Machine Vision Toolbox Release 2 manual: irank.
T. S. Huang, G. J. Yang and G. Y. Tang, "A fast two-dimensional median filtering algorithm",
IEEE Trans. ASSP 27(1), 1979, pp. 13-18.
"""

from __future__ import annotations

import logging
import os
from typing import Any

import numpy as np

from .._util import check_image, check_int, log
from ._network import program
from ._window import SE, check_edge, check_no_nan, out_shape, pad, pad_maps, parse_se, per_plane

__all__ = ["irank"]

# The largest rectangle given to the selection network: the 5x5 median takes ~10x less time
# than the sliding histogram, but networks grow as (n m) log^2(n m), the histogram only as n.
_NETWORK_MAX = 5
# select_net's time per output pixel and instruction of the program for one byte per sample, in
# ns, for run_bands (measured here, 2048x2048 uint8, the 5x5 median's 98 instructions: ~11 ms of
# thread time on one thread, AVX2)
_NET_NS_PER_INSTRUCTION = 0.028
# _rank.median5's tile width, and its work array (_NROWS * _ST bytes): as in mvt/_kernels/_rank.py
# (tools/gen_median5.py writes both; tests/test_morphology.py checks that they agree)
_M5_TILE = 256
_M5_WORK = 26 * 320
# its time per output pixel, ns (2048x2048: 3.5 ms of thread time, one thread, AVX2; run_bands)
_M5_NS_PER_PIXEL = 0.9


def uses_network(se: SE, edge: str) -> bool:
    """Whether irank takes the selection network for this window and edge mode."""
    n, m = se.shape
    return se.is_rectangle and n <= _NETWORK_MAX and m <= _NETWORK_MAX and edge != "none"


def _rank_plane(plane: np.ndarray, se: SE, order: int, edge: str, backend: str | None,
                func: str) -> np.ndarray:
    """The order-th smallest value (1-based) over the window of one 2-D plane."""
    from .._kernels import load, run_bands

    k = load("_rank", backend)
    hout, wout = out_shape(plane.shape, se, edge, func)
    dt = plane.dtype
    values = None  # the sorted distinct values when ranking indices
    if dt.kind == "b":
        work, nbins = plane.view(np.uint8), 256
    elif dt == np.uint8 or dt == np.uint16:
        work, nbins = plane, 256 if dt == np.uint8 else 65536
    else:
        values, inverse = np.unique(plane, return_inverse=True)
        work, nbins = inverse.reshape(plane.shape).astype(np.int32), max(int(values.size), 1)
    if uses_median5(se, order, work.dtype, edge):
        out = _median5(k, np.ascontiguousarray(work), se, edge, hout, wout)
    elif uses_network(se, edge):
        # min/max only: exact for every dtype (floats are ranked as the indices, which is
        # faster than ranking doubles: four times the bytes per pass)
        prog, nrows, top = program(*se.shape, order - 1)
        out = np.empty((hout, wout), work.dtype)
        work = np.ascontiguousarray(work)
        rowmap, left, right = pad_maps(work.shape, se, edge)
        n = se.shape[0]
        # by bands of output rows: a band's padded rows are rowmap[y0 : y1 + n - 1], and every
        # output value is computed as for the whole image (the result does not depend on the
        # thread count)
        stride, nb = _work_layout(left.size + work.shape[1] + right.size, work.dtype)
        run_bands(lambda y0, y1: k.select_net(work, rowmap[y0:y1 + n - 1], left, right, prog,
                                              _aligned(nrows * nb * stride, work.dtype),
                                              stride, nb, top, out[y0:y1]),
                  hout, wout, _NET_NS_PER_INSTRUCTION * len(prog) * work.dtype.itemsize)
    else:
        out = _histogram_rank(k, work, se, order, edge, nbins, hout, wout)
        if out is None:
            from .morph import check_not_empty

            check_not_empty(plane.shape, se, func)
    if values is not None:
        return values[out]
    return out.astype(np.uint8).view(np.bool_) if dt.kind == "b" else out.astype(dt, copy=False)


def uses_median5(se: SE, order: int, dtype: np.dtype, edge: str) -> bool:
    """Whether irank takes ``_rank.median5`` (the 5x5 median of a uint8 or bool image)."""
    return (se.is_rectangle and se.shape == (5, 5) and order == 13 and dtype == np.uint8
            and edge != "none")


def _median5(k: Any, work: np.ndarray, se: SE, edge: str, hout: int, wout: int) -> np.ndarray:
    """The 5x5 median by ``mvt._kernels._rank.median5``, in bands of output rows."""
    from .._kernels import run_bands

    rowmap, left, right = pad_maps(work.shape, se, edge)
    h, w = work.shape
    nl = left.size
    nr = right.size
    # the tiles that reach past an image edge read their padded columns from strips made here
    # (copies of column slices: np.take of the same columns took longer than the kernel)
    tiles = [c0 for c0 in range(0, wout, _M5_TILE) if not nl <= c0 <= w + nl - _M5_TILE - 4]
    strip_rows = np.zeros((max(len(tiles), 1) * h, _M5_TILE + 4), np.uint8)
    for i, c0 in enumerate(tiles):
        strip = strip_rows[i * h:(i + 1) * h]
        j0, j1 = max(c0, nl), min(c0 + _M5_TILE + 4, nl + w)
        strip[:, j0 - c0:j1 - c0] = work[:, j0 - nl:j1 - nl]
        for j in range(c0, min(nl, c0 + _M5_TILE + 4)):
            strip[:, j - c0] = work[:, left[j]]
        for j in range(max(c0, nl + w), min(nl + w + nr, c0 + _M5_TILE + 4)):
            strip[:, j - c0] = work[:, right[j - nl - w]]
    out = np.empty((hout, wout), np.uint8)
    run_bands(lambda y0, y1: k.median5(work, rowmap[y0:y1 + 4], nl, strip_rows,
                                       _aligned(_M5_WORK, np.dtype(np.uint8)), out[y0:y1]),
              hout, wout, _M5_NS_PER_PIXEL)
    return out


def _work_layout(wp: int, dtype: np.dtype) -> tuple[int, int]:
    """select_net's work rows for padded rows of ``wp`` samples: ``(stride, nb)``, each output
    row's segment starting on a 64-byte boundary, and ``nb`` output rows per pass so that a
    pass covers about 2048 bytes (see ``mvt._kernels._rank.select_net``)."""
    per_line = 64 // dtype.itemsize
    stride = -(-wp // per_line) * per_line
    return stride, max(1, 2048 // (stride * dtype.itemsize))


def _aligned(size: int, dtype: np.dtype) -> np.ndarray:
    """An uninitialised 1-D array of ``size`` elements starting on a 64-byte boundary (with
    ``MVT_NO_ALIGN_MARGIN=1``, as ``mvt._util.new_image``, exactly ``size``: AddressSanitizer
    would not see a kernel that wrote into the margin)."""
    if os.environ.get("MVT_NO_ALIGN_MARGIN", "") not in ("", "0"):
        return np.empty(size, dtype)
    raw = np.empty(size + 64 // dtype.itemsize, dtype)
    skip = (-raw.ctypes.data % 64) // dtype.itemsize
    return raw[skip:skip + size]


def _histogram_rank(k: Any, work: np.ndarray, se: SE, order: int, edge: str, nbins: int,
                    hout: int, wout: int) -> np.ndarray | None:
    """The sliding-histogram rank filter; None if some window holds no image pixel."""
    sentinel = -1
    if edge == "none" and work.dtype != np.int32:
        work = work.astype(np.int32)  # room for the sentinel that marks outside samples
    p = pad(work, se, edge, sentinel)
    shift = max(4, (int(nbins - 1).bit_length() + 1) // 2)
    out = np.empty((hout, wout), p.dtype)
    # C order: pad() returns a Fortran-ordered plane unchanged when there is nothing to pad
    # (the compiled kernel refused it; atheris morphology harness, issue 26)
    empty = k.rank_runs(np.ascontiguousarray(p), np.ascontiguousarray(se.runs), nbins, shift,
                        order, se.total, sentinel, out)
    return None if empty else out


def _irank(im: Any, order: Any, se: Any, nbins: Any = 256, edge: Any = "border",
           backend: str | None = None) -> np.ndarray:
    func = "irank"
    im = check_image(im, func)
    s = parse_se(se, func)
    if isinstance(nbins, str):  # irank(I, order, se, edge), as the manual allows
        nbins, edge = 256, nbins
    check_int(nbins, func, "nbins", min=1)
    edge = check_edge(edge, func)
    order = check_int(order, func, "order", min=1)
    if order > s.total:
        raise ValueError(f"{func}: argument 'order' must be <= {s.total}, the number of "
                         f"elements > 0 in 'se', got {order}")
    check_no_nan(im, func)
    if im.size and log.isEnabledFor(logging.DEBUG):  # two passes over the image otherwise
        log.debug("irank: image pixel values: %f to %f", float(np.min(im)), float(np.max(im)))
    log.debug("irank: %d non-zero mask elements", s.total)
    return per_plane(im, lambda plane: _rank_plane(plane, s, order, edge, backend, func))


def irank(im: Any, order: int, se: Any, nbins: int | str = 256,
          edge: str = "border") -> np.ndarray:
    """Rank filter: the ``order``-th smallest pixel value over a neighbourhood.

    For every pixel the values under the active elements of ``se`` are ranked, 1 being the
    lowest, and the ``order``-th becomes the output pixel. With ``N`` active elements, order 1
    is the minimum, ``N`` the maximum and ``(N + 1) // 2`` the median (for odd ``N``).

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype; each plane is processed on its own. NaN is refused.
    order : int
        Rank, ``1 <= order <= N`` where ``N`` is the number of elements ``> 0`` in ``se``.
    se : (n, m) array_like
        The neighbourhood: elements ``> 0`` (``ones((5, 5))``, ``kcircle(r)``), origin at
        ``(n // 2, m // 2)`` as in :func:`imorph`.
    nbins : int, default 256
        Kept for compatibility with Release 2, where values were binned into ``nbins`` bins and
        the result was a bin edge. The result here is exact for every dtype, so ``nbins`` (a
        positive integer) has no effect. As in the manual, a string in this position is taken as
        ``edge``: ``irank(im, 12, se, 'wrap')``.
    edge : {'border', 'none', 'trim', 'wrap'}, default 'border'
        Edge mode, as in :func:`imorph`. With ``'none'`` a window of ``c < N`` image pixels uses
        the rank ``1 + round((order - 1) * (c - 1) / (N - 1))``, so the minimum, the median and
        the maximum keep their meaning.

    Returns
    -------
    ndarray
        Same shape (smaller for ``'trim'``) and dtype as ``im``; every value is a pixel value of
        the image.

    Notes
    -----
    Release 2 ranked the other way round (its order 1 was the maximum, contradicting its
    manual), and returned the upper edge of a histogram bin, which for images in [0, 1] was
    nearly always the same value. mvt follows the manual and returns exact ranks
    (``docs/differences-from-r2.md``). The manual's diagnostic lines ("image pixel values:
    min to max", "N non-zero mask elements") go to ``logging.getLogger("mvt")`` at DEBUG level.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, irank.

    Examples
    --------
    The manual's example, order 12 of a 5x5 window (the median is order 13):

    >>> import mvt
    >>> from mvt.data import path as data_path
    >>> lena = mvt.loadpgm(data_path("camera.pgm"))
    >>> ri = irank(lena, 12, np.ones((5, 5)))
    >>> ri.shape, ri.dtype
    ((512, 512), dtype('uint8'))

    Salt noise disappears under a 3x3 median:

    >>> im = np.full((5, 5), 10, np.uint8); im[2, 2] = 255
    >>> int(irank(im, 5, np.ones((3, 3)))[2, 2])
    10
    """
    return _irank(im, order, se, nbins, edge)
