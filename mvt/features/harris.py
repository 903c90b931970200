"""The Harris (and Noble) corner detector: iharris, HarrisParams.

References
----------
Machine Vision Toolbox Release 2 manual: iharris.
C. G. Harris and M. J. Stephens, "A Combined Corner and Edge Detector", Proc. Fourth Alvey Vision
Conference, Manchester, pp. 147-151, 1988.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, NamedTuple

import numpy as np
from scipy import ndimage

from .._records import RecordArray
from .._util import check_image, check_int, check_real, describe, log, merge_params

__all__ = ["HarrisParams", "HarrisResult", "iharris"]

_THIRD = 1.0 / 3.0
_DERIV = ((-_THIRD, 0.0, _THIRD),) * 3


@dataclasses.dataclass(frozen=True)
class HarrisParams:
    """Parameters of :func:`iharris`, with the manual's names and defaults.

    Attributes
    ----------
    k : float, default 0.04
        The Harris constant in ``C = Ix2 Iy2 - Ixy**2 - k (Ix2 + Iy2)**2``.
    cmin : float, default 0
        Corners weaker than this are not reported (``-inf``: no absolute threshold).
    cMinThresh : float, default 0.01
        Corners weaker than ``cMinThresh`` times the strongest one (per tile) are not reported.
    deriv : 2-D array_like, default ``[[-1, 0, 1]] * 3 / 3``
        The x-derivative kernel, applied with ``conv2(im, deriv, 'same')``; its transpose gives
        the y derivative.
    sigma : float, default 1
        Standard deviation in pixels of the Gaussian that smooths the gradient products
        (``kgauss(sigma)``, half-width ``ceil(2 sigma)``); 0 means no smoothing.
    edgegap : int, default 2
        Corners closer than this many pixels to an image edge are not reported.
    nfeat : int or None, default None
        Largest number of corners per tile; None (or ``math.inf``) means all.
    harris : bool, default True
        True for the Harris strength, False for Noble's ``(Ix2 Iy2 - Ixy**2) / (Ix2 + Iy2)``.
    tiling : int, default 1
        Split the image into ``tiling x tiling`` tiles and pick up to ``nfeat`` corners in each
        (0 or 1: the whole image is one tile).
    distance : float, default 0
        Smallest distance in pixels between two corners of the same tile (0: no constraint).

    Examples
    --------
    >>> HarrisParams().k, HarrisParams(nfeat=20).nfeat
    (0.04, 20)
    """

    k: float = 0.04
    cmin: float = 0.0
    cMinThresh: float = 0.01
    deriv: Any = _DERIV
    sigma: float = 1.0
    edgegap: int = 2
    nfeat: int | None = None
    harris: bool = True
    tiling: int = 1
    distance: float = 0.0


class HarrisResult(NamedTuple):
    """``iharris(..., raw=True)``: the corners and the raw corner-strength image."""

    F: RecordArray
    rawC: np.ndarray


def _params(params: HarrisParams | None, kw: dict[str, Any]) -> HarrisParams:
    f = "iharris"
    p = merge_params(HarrisParams, params, kw, f)
    check_real(p.k, f, "k")
    check_real(p.cmin, f, "cmin", finite=False)
    check_real(p.cMinThresh, f, "cMinThresh", nonnegative=True)
    sigma = check_real(p.sigma, f, "sigma", nonnegative=True)
    if math.ceil(2 * sigma) > 1 << 20:     # 1e300 reached NumPy (atheris harris harness)
        raise ValueError(f"{f}: argument 'sigma' = {sigma!r} needs a kernel of half-width "
                         f"more than {1 << 20}")
    check_int(p.edgegap, f, "edgegap", min=0)
    if p.nfeat is not None and not (isinstance(p.nfeat, float) and p.nfeat == math.inf):
        check_int(p.nfeat, f, "nfeat", min=1)
    if not isinstance(p.harris, (bool, np.bool_, int, np.integer)) or p.harris not in (0, 1):
        raise TypeError(f"{f}: argument 'harris' must be True (Harris) or False (Noble), "
                        f"got {describe(p.harris)}")
    check_int(p.tiling, f, "tiling", min=0)
    check_real(p.distance, f, "distance", nonnegative=True)
    d = np.asarray(p.deriv)
    if d.ndim != 2 or d.dtype.kind not in "biuf" or d.size == 0 or not np.all(np.isfinite(d)):
        raise ValueError(f"{f}: argument 'deriv' must be a finite 2-D kernel, got {describe(d)}")
    return p


def _separable(k: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """``(kcol, krow)`` with ``k == outer(kcol, krow)`` if ``k`` has rank 1, else None.

    The factors of a kernel already seen come from a cache (read-only arrays): the SVD was
    ~40 us of every iharris call, which almost always passes the default ``deriv``."""
    k = np.asarray(k, dtype=np.float64)
    return _separable_cached(k.shape, k.tobytes())


@functools.lru_cache(maxsize=16)
def _separable_cached(shape: tuple[int, ...], data: bytes
                      ) -> tuple[np.ndarray, np.ndarray] | None:
    k = np.frombuffer(data, dtype=np.float64).reshape(shape)
    u, s, vt = np.linalg.svd(k)
    if s[0] == 0 or (s.size > 1 and s[1] > 1e-12 * s[0]):
        return None
    kc, kr = u[:, 0] * math.sqrt(s[0]), vt[0] * math.sqrt(s[0])
    kc.flags.writeable = kr.flags.writeable = False
    return kc, kr


def _gradients(k: Any, im: np.ndarray, deriv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``conv2(im, deriv, 'same')`` and ``conv2(im, deriv.T, 'same')``, zero padding."""
    sep = _separable(deriv)  # outer(kc, kr): columns with kc, then rows with kr
    if sep is None:  # a general 2-D kernel: scipy crops as MATLAB's conv2 (mvt/filters/_conv.py)
        return (ndimage.convolve(im, deriv, mode="constant"),
                ndimage.convolve(im, deriv.T, mode="constant"))
    kc, kr = (np.ascontiguousarray(v, dtype=np.float64) for v in sep)
    return k.conv_rows(k.conv_cols(im, kc), kr), k.conv_rows(k.conv_cols(im, kr), kc)


def _smooth(k: Any, a: np.ndarray, g: np.ndarray | None) -> np.ndarray:
    """``conv2(a, kgauss(sigma), 'same')`` as two 1-D passes (kgauss is ``outer(g, g)``)."""
    return a if g is None else k.conv_rows(k.conv_cols(a, g), g)


def _tile_edges(n: int, t: int) -> list[int]:
    return [(n * i) // t for i in range(t + 1)]


def iharris(im: Any = None, params: HarrisParams | None = None, *, raw: bool = False,
            **kw: Any) -> Any:
    """Harris (or Noble) corner features of an image.

    The gradients ``Ix = conv2(im, deriv)`` and ``Iy = conv2(im, deriv.T)`` (zero padding) give
    the products ``Ix**2``, ``Iy**2``, ``Ix*Iy`` (summed over the planes of a colour image), each
    smoothed with a Gaussian of standard deviation ``sigma``. The corner strength is Harris'
    ``C = Ix2 Iy2 - Ixy**2 - k (Ix2 + Iy2)**2`` or Noble's ``(Ix2 Iy2 - Ixy**2) / (Ix2 + Iy2)``.
    Corners are the strict local maxima of ``C`` over the 8 neighbours (the image edge
    replicated), at least ``edgegap`` pixels from the image edge, taken strongest first while
    ``C >= cmin`` and ``C >= cMinThresh * Cmax``, skipping any closer than ``distance`` to one
    already taken, up to ``nfeat``; with ``tiling = T`` this is done in each of ``T x T`` tiles
    (which cover every pixel exactly once, rows outer, columns inner) and the tiles' corners are
    concatenated in that order.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like, any real dtype
        The image; integer values are used as they are (uint8 is 0..255). With no argument,
        ``iharris()`` returns the default :class:`HarrisParams` (the manual's ``P = iharris``).
    params : HarrisParams, optional
        All parameters at once; keyword arguments override single fields.
    raw : bool, default False
        Also return the corner-strength image (the manual's ``[F, rawC] = iharris(im, P)``).
    k, cmin, cMinThresh, deriv, sigma, edgegap, nfeat, harris, tiling, distance
        The fields of :class:`HarrisParams`.

    Returns
    -------
    F : RecordArray of Corner records
        Fields ``x`` (column) and ``y`` (row), int64 0-based pixel coordinates; ``c`` (float64)
        the corner strength; ``grad`` ``(N, 3)`` float64, the smoothed ``[Ix2, Iy2, Ixy]`` at
        the corner. Strongest first within each tile.
    HarrisResult(F, rawC)
        If ``raw``: ``rawC`` is the ``(H, W)`` float64 corner strength image.

    Examples
    --------
    >>> im = np.zeros((40, 40)); im[10:30, 10:30] = 1        # a square: 4 corners
    >>> F = iharris(im, nfeat=4)
    >>> sorted(zip(F.x.tolist(), F.y.tolist()))
    [(10, 10), (10, 29), (29, 10), (29, 29)]

    References
    ----------
    Machine Vision Toolbox Release 2 manual: iharris. Unlike Release 2, ``sigma`` is the
    Gaussian's standard deviation (Release 2 swapped kgauss's arguments), every pixel belongs to
    one tile, and the edge gap is the same on all four sides (docs/differences-from-r2.md).
    """
    p = _params(params, kw)
    if im is None:
        return p
    F, C = _harris(im, p, _kernels())
    return HarrisResult(F, C) if raw else F


def _kernels() -> Any:
    """The ``_harris`` kernels of the backend in use: compiled, or whole-array NumPy."""
    from .._kernels import BACKEND, load

    kern = load("_harris")
    return kern if BACKEND == "pythran" else _NumpyKernels(kern)


class _NumpyKernels:
    """The per-pixel kernels of ``_harris`` as whole-array NumPy/SciPy operations: the readable
    reference, and what runs when the kernels are not compiled (the plain loops would take
    minutes on a large image). The tests require the same results from both, to rounding."""

    def __init__(self, plain: Any):
        self.select_separated = plain.select_separated

    @staticmethod
    def conv_cols(a: np.ndarray, k: np.ndarray) -> np.ndarray:
        return ndimage.convolve1d(a, k, axis=0, mode="constant")

    @staticmethod
    def conv_rows(a: np.ndarray, k: np.ndarray) -> np.ndarray:
        return ndimage.convolve1d(a, k, axis=1, mode="constant")

    @staticmethod
    def strength(a: np.ndarray, b: np.ndarray, c: np.ndarray, k: float,
                 harris: bool) -> np.ndarray:
        det = a * b - c * c
        tr = a + b
        if harris:
            return det - k * tr * tr
        out = np.zeros_like(det)
        np.divide(det, tr, out=out, where=tr != 0)
        return out

    @staticmethod
    def local_maxima(C: np.ndarray, e: int, lower: float) -> tuple[np.ndarray, np.ndarray]:
        ring = np.ones((3, 3), dtype=bool)
        ring[1, 1] = False
        peak = C > ndimage.maximum_filter(C, footprint=ring, mode="nearest")
        g = max(int(e), 1)
        inner = np.zeros_like(peak)
        inner[g:C.shape[0] - g, g:C.shape[1] - g] = True
        rows, cols = np.nonzero(peak & inner & (C >= lower))
        return rows.astype(np.int64), cols.astype(np.int64)


def _harris(im: Any, p: HarrisParams, kern: Any) -> tuple[RecordArray, np.ndarray]:
    """iharris with the validated parameters ``p`` and the kernel module ``kern``."""
    img = check_image(im, "iharris", "im", min_size=1)
    # (an integer image is finite: no pass over it to say so)
    if img.dtype.kind == "f" and not np.all(np.isfinite(img)):
        raise ValueError("iharris: argument 'im' contains NaN or infinite values")
    C, ix2, iy2, ixy = _strength(img, p, kern)
    return _select(kern, C, ix2, iy2, ixy, p), C


def _strength(img: np.ndarray, p: HarrisParams, kern: Any
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(C, Ix2, Iy2, Ixy)``: the corner strength and the smoothed gradient products of an
    (H, W) or (H, W, P) image (mvt.dask's iharris computes them block by block with this)."""
    img = np.asarray(img, dtype=np.float64)
    planes = img[..., np.newaxis] if img.ndim == 2 else img
    deriv = np.asarray(p.deriv, dtype=np.float64)

    sigma = float(p.sigma)
    g = None
    if sigma > 0:
        w = math.ceil(2 * sigma)
        r = np.arange(-w, w + 1, dtype=np.float64)
        g = np.exp(-(r**2) / (2 * sigma**2))
        g /= g.sum()  # kgauss(sigma) == outer(g, g)

    sep = _separable(deriv)
    if sep is not None and hasattr(kern, "harris_separable"):
        # the usual case (the default deriv is separable): one fused kernel, four passes
        kc, kr = (np.ascontiguousarray(v, dtype=np.float64) for v in sep)
        # the smoothed products in one block: four separate 512x512 arrays went back to the
        # OS after each call and cost ~2600 page faults (1.2 us each here) on the next
        C = np.empty(planes.shape[:2])
        ix2, iy2, ixy = np.empty((3,) + planes.shape[:2])
        kern.harris_separable(
            np.ascontiguousarray(np.moveaxis(planes, 2, 0)), kc, kr,
            np.ones(1) if g is None else np.ascontiguousarray(g), float(p.k), bool(p.harris),
            C, ix2, iy2, ixy)
        return C, ix2, iy2, ixy
    ix2 = iy2 = ixy = None
    for q in range(planes.shape[2]):
        ix, iy = _gradients(kern, np.ascontiguousarray(planes[..., q]), deriv)
        a, b, c = ix * ix, iy * iy, ix * iy
        ix2 = a if ix2 is None else ix2 + a
        iy2 = b if iy2 is None else iy2 + b
        ixy = c if ixy is None else ixy + c
    ix2, iy2, ixy = _smooth(kern, ix2, g), _smooth(kern, iy2, g), _smooth(kern, ixy, g)
    return kern.strength(ix2, iy2, ixy, float(p.k), bool(p.harris)), ix2, iy2, ixy


def _select(kern: Any, C: np.ndarray, ix2: np.ndarray, iy2: np.ndarray, ixy: np.ndarray,
            p: HarrisParams) -> RecordArray:
    nr, nc = C.shape
    # strict local maxima over the 8 neighbours, at least edgegap from the image edge; those
    # below cmin would be dropped by the walk anyway, so they are not collected
    ys, xs = kern.local_maxima(C, np.int64(p.edgegap), float(p.cmin))
    cs = C[ys, xs]
    nfeat = math.inf if p.nfeat is None else p.nfeat
    # More tiles than rows or columns only adds empty ones (the edges (n * i) // T then take
    # every value 0..n): the same corners, without looping over 10**20 tiles (issue 26)
    T = min(max(int(p.tiling), 1), max(nr, nc, 1))
    rows, cols = _tile_edges(nr, T), _tile_edges(nc, T)
    keep: list[np.ndarray] = []
    for ti in range(T):
        for tj in range(T):
            if T == 1:   # every candidate: no masks (45 us of a 3.3 ms call at 512x512)
                tx, ty, tc = xs, ys, cs
            else:
                m = ((ys >= rows[ti]) & (ys < rows[ti + 1]) & (xs >= cols[tj])
                     & (xs < cols[tj + 1]))
                tx, ty, tc = xs[m], ys[m], cs[m]
            found = tx.size
            # Release 2 walks the candidates strongest first and stops at the first weaker
            # than cMinThresh times the strongest: only those above are ordered (a few % of
            # them), in column-major order (MATLAB's find) and then stably by strength
            cmax = tc.max() if found else 0.0
            if cmax > 0:
                ok = tc >= p.cMinThresh * cmax
                tx, ty, tc = tx[ok], ty[ok], tc[ok]
            order = np.lexsort((ty, tx))
            tx, ty = tx[order], ty[order]
            sel = _select_tile(kern, tx, ty, tc[order], nfeat, p, nr, nc)
            npix = (rows[ti + 1] - rows[ti]) * (cols[tj + 1] - cols[tj])
            where = f"tile ({ti},{tj}): " if T > 1 else ""
            log.info("iharris: %s%d maxima >= cmin found (%.1f%%), %d added", where, found,
                     100.0 * found / max(npix, 1), sel.size)
            keep.append(np.column_stack([tx[sel], ty[sel]]))
    xy = np.concatenate(keep) if keep else np.zeros((0, 2), dtype=np.int64)
    x = xy[:, 0].astype(np.int64)
    y = xy[:, 1].astype(np.int64)
    grad = np.column_stack([ix2[y, x], iy2[y, x], ixy[y, x]]).reshape(-1, 3)
    return RecordArray({"x": x, "y": y, "c": C[y, x].astype(np.float64), "grad": grad},
                       record_name="Corner")


def _select_tile(kern: Any, x: np.ndarray, y: np.ndarray, c: np.ndarray, nfeat: float,
                 p: HarrisParams, nr: int, nc: int) -> np.ndarray:
    """Indices into the tile's candidates (all above the thresholds, in column-major order) of
    the corners accepted, strongest first."""
    order = np.argsort(-c, kind="stable")
    if p.distance > 0 and order.size:
        # a cell as large as the image is one cell holding every candidate, as any larger
        # (distance=1e300 overflowed int64; atheris harris harness, issue 26)
        cell = max(min(int(math.ceil(p.distance)), max(nr, nc)), 1)
        n = np.int64(min(nfeat, order.size))
        idx = kern.select_separated(
            np.ascontiguousarray(x[order], dtype=np.int64),
            np.ascontiguousarray(y[order], dtype=np.int64),
            float(p.distance), n, np.int64(nr), np.int64(nc), np.int64(cell))
        return order[idx]
    if nfeat < order.size:
        order = order[:int(nfeat)]
    return order
