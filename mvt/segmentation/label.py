"""Connected-region labelling: :func:`ilabel`.

The hot loops are kernels: the run-based labelling ``mvt._kernels._label`` (which also gives the
region adjacency pairs) and the enclosure graph ``mvt._kernels._regions``; this module validates
and normalises the image and documents the result.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._kernels import BACKENDS
from .._util import check_choice, check_image, describe, new_image

__all__ = ["Labels", "ilabel"]


class Labels(NamedTuple):
    """The result of :func:`ilabel`: ``(labels, maxlabel, parents)``."""

    labels: np.ndarray
    """(H, W) int32 label image, values 1..maxlabel."""
    maxlabel: int
    """The number of regions (the largest label)."""
    parents: np.ndarray
    """(maxlabel,) int32: ``parents[i - 1]`` is the label of the region enclosing region i, or 0."""


def _check_connect(connect: Any, func: str) -> int:
    if isinstance(connect, (bool, np.bool_)) or connect not in (4, 8):
        raise ValueError(f"{func}: argument 'connect' must be 4 or 8, got {describe(connect)}")
    return int(connect)


def _as_kernel_image(im: np.ndarray) -> np.ndarray:
    """The image as uint8 or int64 codes (the kernel dtypes), equal exactly when pixels are."""
    kind, size = im.dtype.kind, im.dtype.itemsize
    if kind == "b" or (kind == "u" and size == 1):
        return np.ascontiguousarray(im).view(np.uint8)
    if kind in "iu" and not (kind == "u" and size == 8):
        return np.ascontiguousarray(im, dtype=np.int64)
    if kind == "u":
        # uint64 values above 2**63 - 1 do not fit int64: number the distinct values instead
        if im.max() < 2**63:
            return np.ascontiguousarray(im, dtype=np.int64)
        codes = np.unique(im, return_inverse=True)[1]
        return np.ascontiguousarray(codes.reshape(im.shape), dtype=np.int64)
    # floats: equal values have equal float64 bits once -0.0 is made 0.0 (x + 0.0) and every
    # NaN is the same NaN, so the bits compare as int64
    f = im.astype(np.float64) + 0.0
    f[np.isnan(f)] = np.nan
    return np.ascontiguousarray(f).view(np.int64)


def ilabel(im: Any, connect: int = 4, *, backend: str | None = None) -> Labels:
    """Label the connected regions of an image: every maximal set of equal-valued pixels.

    A region is a set of pixels of the *same value* that is connected through 4- or 8-neighbours
    and cannot be extended. Every value gets regions, the background included.

    Parameters
    ----------
    im : (H, W) array_like
        The image, any real dtype (bool, integer, float). Values are compared exactly; NaN pixels
        form regions like any other value (NaN equals NaN here). ``-0.0`` equals ``0.0``.
    connect : {4, 8}, default 4
        Connectivity: 4 joins pixels that share an edge, 8 also pixels that share a corner. The
        same connectivity applies to every value, background included (as in Release 2).
    backend : {"pythran", "pythran-baseline", "python"}, optional
        Kernel backend (for tests); default :data:`mvt.BACKEND`.

    Returns
    -------
    labels : (H, W) ndarray of int32
        The label of every pixel, 1..maxlabel with no gaps. Labels are numbered in the row-major
        order (row by row, left to right) of each region's first pixel, so the region containing
        the top-left pixel is 1.
    maxlabel : int
        The number of regions.
    parents : (maxlabel,) ndarray of int32
        ``parents[i - 1]`` is the label of the region that encloses region ``i``, or 0 when there
        is none (see Notes). Outermost regions, including all that touch the image border, have 0.

    Notes
    -----
    *Enclosure.* Two regions are adjacent when a pixel of one is a ``connect``-neighbour of a pixel
    of the other; the image border counts as an extra region around the image. Region ``j``
    encloses region ``i`` when

    1. every chain of adjacent regions from the image border to ``i`` passes through ``j``, and
       ``j`` is the innermost such region (``j`` is the immediate dominator of ``i`` in the region
       adjacency graph seen from the border), and
    2. every other region adjacent to ``i`` lies inside ``i`` (in one of its holes).

    So ``j`` is the only region that ``i`` touches on its outside. A region that touches the
    border, or that sits in a hole of ``j`` next to another region of that hole, has parent 0.
    For a binary image the parents form the usual tree of regions and holes.

    Release 2 made the labelling in one raster pass that merged with only one neighbour per
    pixel, so 8-connected regions could stay split, and guessed parents from a corner pattern;
    mvt labels exactly and uses the definition above (``docs/differences-from-r2.md``). The labels
    are an int32 image (Release 2: double).

    The work is compiled. Every row is cut into runs (maximal horizontal segments of equal
    value); the runs of consecutive rows that touch (share an edge, or also a corner for
    ``connect=8``) and have the same value are united (union-find over runs, the root of a set
    being its first run in row-major order), the regions are numbered in that order and the label
    image is filled run by run. Runs that touch but differ in value give the region adjacency
    graph, whose dominator tree is computed with the iterative algorithm of Cooper, Harvey and
    Kennedy. An image with few distinct values has few runs, so the cost is little more than two
    passes over the pixels.

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``ilabel``.
    .. [2] K. D. Cooper, T. J. Harvey and K. Kennedy, "A simple, fast dominance algorithm",
       Software Practice and Experience 4, 2001.

    Examples
    --------
    The manual's example (its pixels (3, 3) and (5, 5) are (2, 2) and (4, 4) here):

    >>> a = np.zeros((10, 9))
    >>> a[2, 2] = a[4, 4] = 1
    >>> L, lm, p = ilabel(a)
    >>> lm
    3
    >>> p
    array([0, 1, 1], dtype=int32)
    >>> L[:5, :6]
    array([[1, 1, 1, 1, 1, 1],
           [1, 1, 1, 1, 1, 1],
           [1, 1, 2, 1, 1, 1],
           [1, 1, 1, 1, 1, 1],
           [1, 1, 1, 1, 3, 1]], dtype=int32)
    >>> np.argwhere(L == 2).tolist()      # the pixels of region 2
    [[2, 2]]
    """
    im = check_image(im, "ilabel", ndim=(2,))
    connect = _check_connect(connect, "ilabel")
    if backend is not None:
        check_choice(backend, BACKENDS, "ilabel", "backend")
    if im.size >= 2**31 - 1:
        raise ValueError(f"ilabel: argument 'im' has too many pixels for int32 labels, "
                         f"got {describe(im)}")
    from .._kernels import load

    h, w = im.shape
    k = load("_label", backend)
    start, end, value, rowptr = k.row_runs(_as_kernel_image(im).ravel(), h, w)
    join = k.runs8 if connect == 8 else k.runs4
    labels = new_image((h, w), np.int32)
    n, pa, pb = join(start, end, value, rowptr, h, w, labels.reshape(-1))
    parents = load("_regions", backend).enclosure(pa, pb, int(n))[1:]
    return Labels(labels, int(n), parents)
