"""Blob features: :func:`iblobs`.

The image is labelled with :func:`mvt.ilabel`, then the moments and bounding boxes of all regions
are accumulated in one pass over the label image (the kernel ``mvt._kernels._moments``), so the
cost does not grow with the number of blobs.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._kernels import BACKENDS
from .._records import RecordArray
from .._util import as_array, check_choice, check_image, check_real, describe, log
from .moments import _ellipse

__all__ = ["iblobs"]

_FIELDS = ("area", "x", "y", "a", "b", "theta", "m00", "m10", "m01", "m20", "m02", "m11",
           "minx", "maxx", "miny", "maxy", "touch", "shape", "label", "parent", "value")


def _range(v: Any, name: str) -> tuple[float, float]:
    if v is None:
        return 0.0, np.inf
    if isinstance(v, (str, bytes)) or as_array(v, "iblobs", name).shape != (2,):
        raise ValueError(f"iblobs: argument {name!r} must be a pair (min, max), got {describe(v)}")
    lo = check_real(v[0], "iblobs", f"{name}[0]", finite=False)
    hi = check_real(v[1], "iblobs", f"{name}[1]", finite=False)
    if np.isnan(lo) or np.isnan(hi) or lo > hi:
        raise ValueError(f"iblobs: argument {name!r} must be (min, max) with min <= max, "
                         f"got ({lo}, {hi})")
    return lo, hi



def _check_filters(area: Any, shape: Any, touch: Any, greyscale: Any, aspect: Any
                   ) -> tuple[tuple[float, float], tuple[float, float], bool | None, float]:
    """iblobs' filter arguments checked (shared with :mod:`mvt.dask`): the area and shape
    ranges, ``touch`` as a bool or None, and ``aspect``."""
    ranges = _range(area, "area"), _range(shape, "shape")
    if touch is not None and not isinstance(touch, (bool, np.bool_)):
        if touch in (0, 1):
            touch = bool(touch)
        else:
            raise TypeError(f"iblobs: argument 'touch' must be True, False or None, "
                            f"got {describe(touch)}")
    if not isinstance(greyscale, (bool, np.bool_, int)):
        raise TypeError(f"iblobs: argument 'greyscale' must be a bool, got {describe(greyscale)}")
    return (*ranges, touch, check_real(aspect, "iblobs", "aspect", positive=True))


def _region_sums(labels: np.ndarray, n: int, img: np.ndarray, greyscale: bool,
                backend: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The moment sums ``(m00, m10, m01, m20, m02, m11)`` (``(n, 6)``) and bounding boxes
    (``(n, 4)``) of regions ``1..n`` of ``labels``, each pixel weighted by ``img`` where
    ``greyscale`` (the weights must be finite and >= 0), else by 1; shared with
    :mod:`mvt.dask`, which sums each block about its own origin."""
    from .._kernels import load

    k = load("_moments", backend)
    if greyscale:
        wt = np.ascontiguousarray(img, dtype=np.float64)
        if not np.isfinite(wt).all() or (wt < 0).any():
            raise ValueError("iblobs: with greyscale=True argument 'im' must have finite values "
                             ">= 0 (they are weights)")
        m, box = k.moments_weighted(labels, n, wt)
    else:
        m, box = k.moments(labels, n)
    return m[1:], box[1:]


def iblobs(
    im: Any,
    connect: int = 4,
    area: tuple[float, float] | None = None,
    shape: tuple[float, float] | None = None,
    touch: bool | None = None,
    greyscale: bool = False,
    aspect: float = 1.0,
    *,
    backend: str | None = None,
) -> RecordArray:
    """Features of every connected region (blob) of an image: moments, ellipse, bounding box.

    The image is labelled with :func:`mvt.ilabel` (every region of equal value, background
    included), then the features of every region are computed and the optional filters applied.

    Parameters
    ----------
    im : (H, W) array_like
        The image, any real dtype; usually binary or a few levels.
    connect : {4, 8}, default 4
        Connectivity of the labelling.
    area : (min, max), optional
        Keep only blobs with ``min <= area <= max`` (default: all).
    shape : (min, max), optional
        Keep only blobs with ``min <= shape <= max``; a blob whose shape is NaN (one pixel)
        is always kept (as in Release 2).
    touch : bool, optional
        Keep only blobs that touch the image border (True) or only those that do not (False).
        Default None: no filter.
    greyscale : bool, default False
        Weight the moments of each region by its pixel values (the moments of ``im * (L == k)``),
        e.g. for a sub-pixel centroid. Values must then be >= 0. Regions of value 0 have
        ``area`` 0 and NaN centroid and ellipse.
    aspect : float, default 1
        Pixel aspect ratio, pixel height / pixel width, > 0. The ellipse (``a``, ``b``,
        ``theta``, ``shape``) is computed with y scaled by it, in units of the pixel width; the
        area, centroid, raw moments and bounding box stay in pixels.
    backend : {"pythran", "pythran-baseline", "python"}, optional
        Kernel backend (for tests).

    Returns
    -------
    RecordArray
        One record ("Blob") per region that passes the filters, in label order; field arrays over
        all blobs are attributes (``blobs.area``). Fields:

        ``area`` (m00), ``x``, ``y`` (centroid, 0-based column and row), ``a``, ``b`` (semi-axes
        of the equivalent ellipse), ``theta`` (major axis angle from +x, radians), ``m00``,
        ``m10``, ``m01``, ``m20``, ``m02``, ``m11`` (raw moments, 0-based coordinates, float64),
        ``minx``, ``maxx``, ``miny``, ``maxy`` (inclusive bounding box, int64), ``touch`` (bool:
        the region touches the border), ``shape`` (``b / a`` in [0, 1], NaN for a single pixel),
        ``label`` (its label in ``ilabel(im, connect).labels``), ``parent`` (label of the
        enclosing region or 0, see :func:`mvt.ilabel`), ``value`` (the pixel value of the region,
        float64).

    Notes
    -----
    The moments are those of :func:`mvt.imoments` (its Notes give the formulas). The number of
    blobs before and after filtering is logged at INFO level (Release 2 printed it). Release 2
    ignored ``aspect``; mvt applies it to the ellipse as documented above.

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``iblobs``.

    Examples
    --------
    The manual's example: 25 dots and the background.

    >>> import mvt
    >>> im = mvt.testpattern('dots', 256, 50, 10)
    >>> F = iblobs(im)
    >>> len(F)
    26
    >>> F[0].area, round(F[0].x, 4), round(F[0].a, 4), round(F[0].theta, 4), F[0].touch
    (63511.0, 127.6116, 147.9966, -0.7854, True)
    >>> F[1].area, F[1].x, F[1].y, round(F[1].a, 4), F[1].minx, F[1].maxx, F[1].shape
    (81.0, 24.0, 24.0, 5.0966, 19, 29, 1.0)
    >>> len(iblobs(im, touch=False)), len(iblobs(im, area=(0, 100)))
    (25, 25)

    The 25 dots that do not touch the border, with their centroids and bounding boxes drawn
    on the image:

    >>> dots = F[~F.touch]
    >>> ax = mvt.idisp2(im, title="iblobs: centroids and bounding boxes of 25 dots")
    >>> _ = ax.plot(dots.x, dots.y, "r+")
    >>> for b in dots:
    ...     x0, x1, y0, y1 = b.minx - 0.5, b.maxx + 0.5, b.miny - 0.5, b.maxy + 0.5
    ...     _ = ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], "c-", lw=0.8)
    """
    from ..segmentation.label import _check_connect, ilabel

    img = check_image(im, "iblobs", ndim=(2,))
    connect = _check_connect(connect, "iblobs")
    (amin, amax), (smin, smax), touch, aspect = _check_filters(area, shape, touch, greyscale,
                                                               aspect)
    if backend is not None:
        check_choice(backend, BACKENDS, "iblobs", "backend")

    labels, n, parents = ilabel(img, connect, backend=backend)
    m, box = _region_sums(labels, n, img, bool(greyscale), backend)
    m00, m10, m01, m20, m02, m11 = m.T
    x, y, a, b, theta = _ellipse(m00, m10, m01, m20, m02, m11, aspect)
    with np.errstate(divide="ignore", invalid="ignore"):
        shp = np.where(a > 0, b / a, np.nan)
    h, w = labels.shape
    minx, maxx, miny, maxy, first = box.T
    touches = (minx == 0) | (miny == 0) | (maxx == w - 1) | (maxy == h - 1)
    value = img.ravel()[first].astype(np.float64)

    keep = (m00 >= amin) & (m00 <= amax) & (np.isnan(shp) | ((shp >= smin) & (shp <= smax)))
    if touch is not None:
        keep &= touches == touch
    log.info("iblobs: %d blobs in image, %d after filtering", n, int(keep.sum()))
    cols = dict(area=m00, x=x, y=y, a=a, b=b, theta=theta, m00=m00, m10=m10, m01=m01, m20=m20,
                m02=m02, m11=m11, minx=minx, maxx=maxx, miny=miny, maxy=maxy, touch=touches,
                shape=shp, label=np.arange(1, n + 1, dtype=np.int32), parent=parents,
                value=value)
    return RecordArray({f: np.ascontiguousarray(cols[f][keep]) for f in _FIELDS},
                       record_name="Blob")
