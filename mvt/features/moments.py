"""Image moments (:func:`imoments`) and polygon moments (:func:`mpq`, :func:`upq`, :func:`npq`).

The moment definitions follow Release 2 (CONVENTIONS 1.4): ``x`` is the column and ``y`` the row,
``m10 = sum(x w)``, ``m01 = sum(y w)``; the equivalent ellipse has semi-axes
``a = 2 sqrt(lambda_max / m00)`` and ``b = 2 sqrt(lambda_min / m00)`` where the lambdas are the
eigenvalues of the central second-moment matrix ``[[u20, u11], [u11, u02]]``, and
``theta = atan2(2 u11, u20 - u02) / 2`` is the angle of the major axis from the +x axis (with y
pointing down the image, positive angles turn clockwise on the screen). Coordinates are 0-based.
"""

from __future__ import annotations

from math import comb
from typing import Any, NamedTuple

import numpy as np

from .._util import check_array, check_image, check_int, check_points

__all__ = ["Moments", "imoments", "mpq", "npq", "upq"]


class Moments(NamedTuple):
    """Moments up to second order of one region (the result of :func:`imoments`)."""

    area: float
    """m00: the number of pixels, or the sum of the weights."""
    x: float
    """Centroid column, m10 / m00 (0-based)."""
    y: float
    """Centroid row, m01 / m00 (0-based)."""
    a: float
    """Major semi-axis of the equivalent ellipse, pixels."""
    b: float
    """Minor semi-axis of the equivalent ellipse, pixels."""
    theta: float
    """Angle of the major axis from the +x (column) axis, radians in (-pi/2, pi/2]."""
    m00: float
    m10: float
    m01: float
    m20: float
    m02: float
    m11: float


def _ellipse(m00, m10, m01, m20, m02, m11, aspect=1.0):
    """Centroid and equivalent ellipse (arrays in, arrays out; NaN where m00 == 0).

    ``aspect`` scales y (pixel height / pixel width) for the shape of the ellipse only.
    """
    m00 = np.asarray(m00, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = m10 / m00
        y = m01 / m00
        u20 = m20 - m10 * x
        u02 = (m02 - m01 * y) * aspect**2
        u11 = (m11 - m10 * y) * aspect
        # eigenvalues of [[u20, u11], [u11, u02]], in closed form (exact for a diagonal matrix)
        half_tr = (u20 + u02) / 2
        root = np.hypot((u20 - u02) / 2, u11)
        lmax = half_tr + root
        lmin = np.maximum(half_tr - root, 0.0)  # >= 0 up to rounding
        a = 2 * np.sqrt(lmax / m00)
        b = 2 * np.sqrt(lmin / m00)
        theta = 0.5 * np.arctan2(2 * u11, u20 - u02)
    bad = ~(m00 != 0)
    for arr in (a, b, theta):
        if np.ndim(arr):
            arr[bad] = np.nan
    if not np.ndim(a) and bad:
        a = b = theta = np.float64(np.nan)
    return x, y, a, b, theta


def _moments_of(x: np.ndarray, y: np.ndarray, w: np.ndarray | None) -> Moments:
    if w is None:
        m = (float(x.size), x.sum(), y.sum(), (x * x).sum(), (y * y).sum(), (x * y).sum())
    else:
        m = (w.sum(), (x * w).sum(), (y * w).sum(), (x * x * w).sum(), (y * y * w).sum(),
             (x * y * w).sum())
    m = tuple(float(v) for v in m)
    xc, yc, a, b, theta = _ellipse(*m)
    return Moments(m[0], float(xc), float(yc), float(a), float(b), float(theta), *m)


def imoments(im: Any, cols: Any = None, w: Any = None) -> Moments:
    """Moments up to second order of the non-zero pixels of an image, or of a set of pixels.

    Forms::

        imoments(im)               # the non-zero pixels of an image, weighted by their values
        imoments(rows, cols)       # the pixels at (rows[i], cols[i]), weight 1
        imoments(rows, cols, w)    # ... with weights w[i]

    All the non-zero pixels are one region; no connectivity analysis is made (see
    :func:`mvt.iblobs` for that).

    Parameters
    ----------
    im : (H, W) array_like
        Image, any real dtype. The pixel values are the weights: for a binary image ``area`` is
        the number of non-zero pixels; for a greyscale image it is the sum of the values and the
        centroid is weighted by them (useful for a sub-pixel centroid). Values must be >= 0.
    cols : (N,) array_like, optional
        With it, the first argument is ``rows``: the 0-based row (y) and column (x) of N pixels.
    w : (N,) array_like, optional
        Weights of those pixels (default 1), >= 0.

    Returns
    -------
    Moments
        A named tuple ``(area, x, y, a, b, theta, m00, m10, m01, m20, m02, m11)``: ``area`` is
        m00, ``(x, y)`` the centroid (0-based column, row), ``a``, ``b`` the semi-axes of the
        equivalent ellipse (pixels) and ``theta`` the angle of its major axis to the +x axis
        (radians); the raw moments use 0-based coordinates. With no pixels (m00 = 0) the
        centroid and ellipse are NaN.

    Raises
    ------
    ValueError
        For negative pixel values or weights, or rows/cols/w of different lengths.

    Notes
    -----
    ``m10 = sum(x w)``, ``m01 = sum(y w)``, ``m20 = sum(x^2 w)``, ``m02 = sum(y^2 w)``,
    ``m11 = sum(x y w)``; the central moments are ``u20 = m20 - m10^2/m00`` etc. The raw moments
    differ from Release 2's because the coordinates are 0-based (the manual's ``m10: 6075`` for a
    region centred at column 75, 1-based, is ``81 * 74 = 5994`` here); the central moments and
    ``a, b, theta`` are the same.

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``imoments``.

    Examples
    --------
    The manual's example: region 3 of the dots test pattern.

    >>> import mvt
    >>> im = mvt.testpattern('dots', 256, 50, 10)
    >>> L = mvt.ilabel(im).labels
    >>> f = imoments(L == 3)
    >>> f.area, f.x, f.y, round(f.a, 4), round(f.b, 4), f.theta
    (81.0, 74.0, 24.0, 5.0966, 5.0966, 0.0)
    >>> r, c = np.nonzero(L == 3)
    >>> imoments(r, c) == f
    True
    """
    if cols is None:
        if w is not None:
            raise TypeError("imoments: argument 'w' needs the form imoments(rows, cols, w)")
        img = check_image(im, "imoments", ndim=(2,))
        if img.dtype.kind == "b":
            r, c = np.nonzero(img)
            return _moments_of(c.astype(np.float64), r.astype(np.float64), None)
        if img.dtype.kind in "if" and (np.nanmin(img) < 0 if img.size else False):
            raise ValueError("imoments: argument 'im' must have no negative pixel values "
                             f"(they are weights), got minimum {np.nanmin(img)!r}")
        if img.dtype.kind == "f" and np.isnan(img).any():
            raise ValueError("imoments: argument 'im' contains NaN")
        r, c = np.nonzero(img)
        wt = img[r, c].astype(np.float64)
        return _moments_of(c.astype(np.float64), r.astype(np.float64), wt)
    rows = _vector(im, "rows")
    cols = _vector(cols, "cols")
    if rows.shape != cols.shape:
        raise ValueError(f"imoments: arguments 'rows' and 'cols' must have the same length, "
                         f"got {rows.size} and {cols.size}")
    wt = None
    if w is not None:
        wt = _vector(w, "w")
        if wt.shape != rows.shape:
            raise ValueError(f"imoments: argument 'w' must have the length of 'rows' "
                             f"({rows.size}), got {wt.size}")
        if (wt < 0).any():
            raise ValueError("imoments: argument 'w' must have no negative weights")
    return _moments_of(cols, rows, wt)


def _vector(v: Any, name: str) -> np.ndarray:
    return check_array(v, "imoments", name, "a 1-D array", dtype=np.float64,
                       finite=True).ravel()


# ---------------------------------------------------------------------------------------------
# polygon moments (Green's theorem)

def _polygon(iv: Any, func: str) -> np.ndarray:
    v = check_points(iv, func, "iv", min_rows=3)
    if np.array_equal(v[0], v[-1]):
        v = v[:-1]  # an explicitly closed polygon: the closing edge is implied anyway
    if v.shape[0] < 3:
        raise ValueError(f"{func}: argument 'iv' needs at least 3 distinct vertices")
    return v


def _pq(p: Any, q: Any, func: str) -> tuple[int, int]:
    return check_int(p, func, "p", min=0), check_int(q, func, "q", min=0)


def _raw(v: np.ndarray, p: int, q: int) -> float:
    # Moment of the polygon with vertices v (signed: positive when the vertices turn from +x
    # towards +y), summed over its edges (x0, y0) -> (x1, y1).
    x1, y1 = v[:, 0], v[:, 1]
    x0, y0 = np.roll(x1, 1), np.roll(y1, 1)
    cross = x0 * y1 - x1 * y0
    acc = np.zeros_like(x1)
    for k in range(p + 1):
        for j in range(q + 1):
            acc += (comb(k + j, j) * comb(p + q - k - j, q - j)
                    * x1**k * x0 ** (p - k) * y1**j * y0 ** (q - j))
    return float((cross * acc).sum() / ((p + q + 2) * (p + q + 1) * comb(p + q, p)))


def _signed_area(v: np.ndarray) -> float:
    return _raw(v, 0, 0)


def mpq(iv: Any, p: int, q: int) -> float:
    """The (p, q) moment of a polygon: the integral of ``x^p y^q`` over the region it encloses.

    Parameters
    ----------
    iv : (N, 2) array_like
        Vertices ``[x, y]`` in order around the perimeter, clockwise or anticlockwise, N >= 3.
        The polygon is closed automatically (the last vertex joins the first; a repeated first
        vertex at the end is accepted). It must not cross itself.
    p, q : int
        Orders, >= 0.

    Returns
    -------
    float
        The moment of the enclosed region. It does not depend on the direction of the vertices:
        the area ``mpq(iv, 0, 0)`` is always >= 0.

    Notes
    -----
    Green's theorem turns the area integral into a sum over the edges [1]_ (exact for any
    polygon). The signed sum is positive for vertices that turn from +x towards +y
    (anticlockwise in a y-up frame, clockwise on an image with y down); mvt multiplies by the
    sign of the area so that either order gives the moment of the region, as the manual's note
    that the points may go "either clockwise or anti-clockwise" implies.

    References
    ----------
    .. [1] J. Wilf and R. Cunningham, "Computing region moments from boundary representations",
       JPL 79-45, NASA JPL, 1979.
    .. [2] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``mpq``.

    Examples
    --------
    A 4 x 2 rectangle with a corner at the origin: area 8, ``m10 = 4^2 * 2 / 2 = 16``.

    >>> sq = [[0, 0], [4, 0], [4, 2], [0, 2]]
    >>> mpq(sq, 0, 0), mpq(sq, 1, 0), mpq(sq[::-1], 1, 0)
    (8.0, 16.0, 16.0)
    """
    v = _polygon(iv, "mpq")
    p, q = _pq(p, q, "mpq")
    return float(np.sign(_signed_area(v)) * _raw(v, p, q))


def upq(iv: Any, p: int, q: int) -> float:
    """The (p, q) central moment of a polygon: moment about its centroid.

    Parameters
    ----------
    iv : (N, 2) array_like
        Vertices ``[x, y]`` around the perimeter, either direction (see :func:`mpq`).
    p, q : int
        Orders, >= 0.

    Returns
    -------
    float
        ``integral of (x - xc)^p (y - yc)^q`` over the region, ``(xc, yc) = (m10, m01) / m00``.

    Raises
    ------
    ValueError
        If the polygon has zero area (no centroid).

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``upq``.

    Examples
    --------
    The rectangle of :func:`mpq` moved anywhere: ``u20 = w^3 h / 12 = 64 * 2 / 12``.

    >>> sq = np.array([[0, 0], [4, 0], [4, 2], [0, 2]]) + [10, 20]
    >>> round(upq(sq, 2, 0), 12), round(upq(sq, 1, 1), 12)
    (10.666666666667, 0.0)
    """
    v = _polygon(iv, "upq")
    p, q = _pq(p, q, "upq")
    return _central(v, p, q, "upq")


def _central(v: np.ndarray, p: int, q: int, func: str) -> float:
    area = _signed_area(v)
    if area == 0:
        raise ValueError(f"{func}: the polygon 'iv' has zero area, so no centroid")
    centre = np.array([_raw(v, 1, 0), _raw(v, 0, 1)]) / area
    return float(np.sign(area) * _raw(v - centre, p, q))


def npq(iv: Any, p: int, q: int) -> float:
    """The (p, q) normalised central moment of a polygon, invariant to translation and scale.

    ``npq = upq / m00^((p + q) / 2 + 1)``.

    Parameters
    ----------
    iv : (N, 2) array_like
        Vertices ``[x, y]`` around the perimeter, either direction (see :func:`mpq`).
    p, q : int
        Orders, >= 0 (``n00 = 1``, ``n10 = n01 = 0``).

    Returns
    -------
    float

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``npq``.

    Examples
    --------
    A square of any size and position: ``n20 = 1/12``.

    >>> round(npq([[3, 3], [8, 3], [8, 8], [3, 8]], 2, 0) * 12, 12)
    1.0
    """
    v = _polygon(iv, "npq")
    p, q = _pq(p, q, "npq")
    u = _central(v, p, q, "npq")
    return float(u / abs(_signed_area(v)) ** ((p + q) / 2 + 1))
