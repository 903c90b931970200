"""The linear Hough transform: ihough (edge image), ihough_xy (point list), HoughParams.

A line is ``d = y cos(theta) + x sin(theta)`` with ``x`` the column and ``y`` the row (0-based),
``theta`` in ``[0, pi)``: ``theta = 0`` is a horizontal line ``y = d`` and ``theta = pi/2`` a
vertical line ``x = d``. The accumulator has offset down the rows and angle across the columns.

References
----------
Machine Vision Toolbox Release 2 manual: ihough, ihough_xy.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .._kernels import BACKEND, load
from .._util import (
    as_array,
    check_image,
    check_int,
    check_points,
    check_real,
    describe,
    merge_params,
)

__all__ = ["HoughAccumulator", "HoughParams", "ihough", "ihough_xy"]


@dataclasses.dataclass(frozen=True)
class HoughParams:
    """Parameters of :func:`ihough` and :func:`houghpeaks`, with the manual's names and defaults.

    Attributes
    ----------
    Nd : int, default 64
        Number of offset bins (accumulator rows).
    Nth : int, default 64
        Number of angle bins (accumulator columns), ``theta_k = k pi / Nth``.
    edgeThresh : float, default 0.10
        Pixels vote only if ``|edge| > edgeThresh * max|edge|``.
    border : int, default 8
        Width of the frame of pixels along the image edges that do not vote.
    houghThresh : float, default 0.40
        :func:`houghpeaks` stops at a peak weaker than ``houghThresh`` times the largest cell.
    radius : float, default 5
        :func:`houghpeaks` clears cells closer than ``radius`` (in cells) to each peak found.
    interpWidth : int, default 5
        :func:`houghpeaks` refines a peak by the weighted mean over an ``interpWidth`` wide
        square of cells (odd widths; an even width ``w`` uses ``w - 1``).

    Examples
    --------
    >>> HoughParams().Nd, HoughParams(Nth=180).Nth
    (64, 180)
    """

    Nd: int = 64
    Nth: int = 64
    edgeThresh: float = 0.10
    border: int = 8
    houghThresh: float = 0.40
    radius: float = 5
    interpWidth: int = 5


# The largest accumulator, Nd x Nth votes (2 GiB of float64): without a limit a huge Nd or Nth
# reached NumPy ("Maximum allowed size exceeded", naming no function; issue 26).
MAX_CELLS = 1 << 28


def _check_size(nd: int, nth: int, func: str) -> None:
    if nd * nth > MAX_CELLS:
        raise ValueError(f"{func}: an accumulator of Nd x Nth = {nd} x {nth} cells is larger than "
                         f"the limit of {MAX_CELLS}")


def _merge_params(func: str, params: HoughParams | None, kw: dict[str, Any]) -> HoughParams:
    p = merge_params(HoughParams, params, kw, func)
    # Nd >= 2: the offsets are spaced (dmax - dmin) / (Nd - 1) (Nd=1 divided by zero)
    _check_size(check_int(p.Nd, func, "Nd", min=2), check_int(p.Nth, func, "Nth", min=1), func)
    check_real(p.edgeThresh, func, "edgeThresh", nonnegative=True)
    check_int(p.border, func, "border", min=0)
    check_real(p.houghThresh, func, "houghThresh", nonnegative=True)
    check_real(p.radius, func, "radius", nonnegative=True)
    check_int(p.interpWidth, func, "interpWidth", min=1)
    return p


@dataclasses.dataclass(frozen=True, eq=False)
class HoughAccumulator:
    """A Hough accumulator: the manual's structure with fields ``h``, ``theta`` and ``d``.

    Attributes
    ----------
    h : (Nd, Nth) ndarray of float64
        The votes; row ``i`` is offset ``d[i]``, column ``k`` is angle ``theta[k]``.
    theta : (Nth,) ndarray of float64
        The angles in radians, ``k pi / Nth`` for ``k = 0 .. Nth-1``.
    d : (Nd,) ndarray of float64
        The offsets in pixels, ``dmin + i * (dmax - dmin) / (Nd - 1)``.
    """

    h: np.ndarray
    theta: np.ndarray
    d: np.ndarray

    def __repr__(self) -> str:
        nd, nth = self.h.shape
        return (f"HoughAccumulator(h: [{nd}x{nth} float64], theta: [{self.theta.size} float64] "
                f"0..{self.theta[-1]:.4g} rad, d: [{self.d.size} float64] "
                f"{self.d[0]:.4g}..{self.d[-1]:.4g} px)")


def ihough_xy(xyz: Any, drange: Any, Nth: int) -> HoughAccumulator:
    """Hough transform of a list of points.

    Parameters
    ----------
    xyz : (N, 2) or (N, 3) array_like
        Points ``[x, y]`` (column, row; 0-based), each voting 1, or ``[x, y, w]`` voting ``w``.
    drange : sequence of 2 or 3 reals
        ``[dmin, dmax]``: offsets ``dmin..dmax`` in steps of 1 (``dmax - dmin + 1`` bins, so
        ``dmax - dmin`` must be an integer); or ``[dmin, dmax, Nd]``: ``Nd`` bins evenly spaced
        from ``dmin`` to ``dmax`` inclusive.
    Nth : int
        Number of angles, ``theta_k = k pi / Nth``, ``k = 0 .. Nth-1`` (so ``0 <= theta < pi``).

    Returns
    -------
    HoughAccumulator
        ``h`` is ``(Nd, Nth)`` float64. Each point adds its weight to the cell of row
        ``round((d - dmin) / dinc)`` (halves away from zero, as MATLAB) in every column, where
        ``d = y cos(theta) + x sin(theta)``; votes whose row falls outside ``0..Nd-1`` are
        dropped.

    Raises
    ------
    ValueError
        For a malformed ``drange`` (``dmax <= dmin``, ``Nd < 2``) or point list.

    Examples
    --------
    >>> H = ihough_xy([[5, 0], [5, 1], [5, 2]], [0, 9], 4)   # the vertical line x = 5
    >>> H.h.shape, float(H.theta[2]), float(H.h[5, 2])
    ((10, 4), 1.5707963267948966, 3.0)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: ihough, ihough_xy.
    """
    pts = check_points(xyz, "ihough_xy", "xyz", ncols=(2, 3))
    nth = check_int(Nth, "ihough_xy", "Nth", min=1)
    dmin, dmax, nd = _drange(drange)
    _check_size(nd, nth, "ihough_xy")
    w = pts[:, 2] if pts.shape[1] == 3 else np.ones(len(pts))
    return _vote(pts[:, 0], pts[:, 1], w, dmin, dmax, nd, nth)


def _vote(x: np.ndarray, y: np.ndarray, w: np.ndarray, dmin: float, dmax: float, nd: int,
          nth: int) -> HoughAccumulator:
    """The accumulator of validated points ``x, y`` with weights ``w`` (float64 vectors)."""
    dinc = (dmax - dmin) / (nd - 1)
    theta = np.arange(nth, dtype=np.float64) * (math.pi / nth)
    h = load("_hough").hough_vote(*(np.ascontiguousarray(v, dtype=np.float64) for v in (x, y, w)),
                                  np.cos(theta), np.sin(theta), float(dmin), float(dinc),
                                  np.int64(nd))
    d = dmin + np.arange(nd, dtype=np.float64) * dinc
    return HoughAccumulator(h, theta, d)


def _drange(drange: Any) -> tuple[float, float, int]:
    if isinstance(drange, (str, bytes)) or not hasattr(drange, "__len__"):
        raise TypeError("ihough_xy: argument 'drange' must be [dmin, dmax] or [dmin, dmax, Nd], "
                        f"got {describe(drange)}")
    r = as_array(drange, "ihough_xy", "drange")
    if r.ndim != 1 or r.size not in (2, 3) or r.dtype.kind not in "iuf":
        raise ValueError("ihough_xy: argument 'drange' must be [dmin, dmax] or [dmin, dmax, Nd], "
                         f"got {describe(r)}")
    dmin = check_real(r[0], "ihough_xy", "drange[0] (dmin)")
    dmax = check_real(r[1], "ihough_xy", "drange[1] (dmax)")
    if not dmax > dmin:
        raise ValueError(f"ihough_xy: argument 'drange' needs dmax > dmin, got [{dmin}, {dmax}]")
    if r.size == 3:
        nd = check_int(r[2], "ihough_xy", "drange[2] (Nd)", min=2)
    else:
        span = dmax - dmin
        if not float(span).is_integer():
            raise ValueError("ihough_xy: with drange = [dmin, dmax] the step is 1, so dmax - dmin "
                             f"must be an integer, got {span!r}; give [dmin, dmax, Nd]")
        nd = int(span) + 1
    return dmin, dmax, nd


def ihough(edges: Any = None, params: HoughParams | None = None, **kw: Any) -> Any:
    """Linear Hough transform of an edge image.

    Every pixel whose edge strength ``|edges|`` exceeds ``edgeThresh`` times the largest one, and
    which is not within ``border`` pixels of the image edge, votes with weight ``|edges|`` for
    every line ``d = y cos(theta) + x sin(theta)`` through it (:func:`ihough_xy`).

    Parameters
    ----------
    edges : (H, W) array_like, any real dtype
        Edge strength, e.g. ``isobel(im)``. With no argument, ``ihough()`` returns the default
        :class:`HoughParams` (the manual's ``hp0 = ihough``).
    params : HoughParams, optional
        All parameters at once; keyword arguments override single fields.
    Nd, Nth, edgeThresh, border, houghThresh, radius, interpWidth
        The fields of :class:`HoughParams` (the last three are only used by :func:`houghpeaks`).

    Returns
    -------
    HoughAccumulator
        ``h`` is ``(Nd, Nth)`` float64, ``theta = k pi / Nth`` (``0 <= theta < pi``) and the
        offsets ``d`` span ``0 .. H-1`` (the row range, as Release 2: independent of the image
        width) in ``Nd`` steps. Lines that would need a negative offset, or a vertical line
        further right than column ``H-1``, are not represented.

    Examples
    --------
    >>> im = np.zeros((32, 32)); im[:, 20] = 1                   # a vertical edge at x = 20
    >>> H = ihough(im, Nd=32, Nth=8, border=0)
    >>> i, k = np.unravel_index(np.argmax(H.h), H.h.shape)
    >>> float(H.theta[k]), round(float(H.d[i]))
    (1.5707963267948966, 20)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: ihough. The accumulator layout and offset range are
    those of Release 2, on which the manual's example depends (CONVENTIONS 1.4).
    """
    p = _merge_params("ihough", params, kw)
    if edges is None:
        return p
    im = check_image(edges, "ihough", "edges", ndim=(2,))
    nr, nc = im.shape
    if nr < 2:
        raise ValueError(f"ihough: argument 'edges' needs at least 2 rows, got {describe(im)}")
    a = np.ascontiguousarray(im, dtype=np.float64)
    lo, hi = float(a.min()), float(a.max())  # NaN propagates to both
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError("ihough: argument 'edges' contains NaN or infinite values")
    thresh = p.edgeThresh * max(abs(lo), abs(hi))
    # The manual: pixels within `border` of the edge do not vote, `border` on every side (Release 2
    # kept 1-based border <= col <= ncols - border, one pixel fewer on the top and left).
    b = int(p.border)
    if BACKEND == "pythran":  # one pass, no image-sized temporaries
        x, y, w = load("_hough").edge_points(a, float(thresh), np.int64(b))
    else:  # the same in NumPy: the plain Python loop would visit every pixel in the interpreter
        inner = np.abs(a[b:nr - b, b:nc - b])
        rows, cols = np.nonzero(inner > thresh)
        x, y, w = cols + b, rows + b, inner[rows, cols]
    return _vote(x, y, w, 0.0, nr - 1, p.Nd, p.Nth)
