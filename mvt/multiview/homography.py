"""Plane-to-plane homographies: ``homography`` (estimation, with RANSAC), ``homtrans`` (apply one
to points) and ``invhomog`` (Faugeras-Lustman decomposition into motion and plane)."""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .._records import RecordArray
from .._util import check_array, check_points, describe
from ._estimate import (
    _GUFUNCS,
    check_how,
    check_pair,
    conditioned_pair,
    fit_conditioned,
    fit_each,
    inv,
    kernel,
    ransac,
    ransac_args,
    scale_unit33,
    scale_unit33_batch,
    solve,
    usable,
)

__all__ = ["RansacResult", "homography", "homtrans", "invhomog", "check_matrix33"]


class RansacResult(NamedTuple):
    """Result of ``homography(..., 'ransac')`` and ``fmatrix(..., 'ransac')``."""

    M: np.ndarray
    """(3, 3) the estimated homography or fundamental matrix."""
    inliers: np.ndarray
    """(N,) bool: the correspondences consistent with ``M`` within the threshold."""


def check_matrix33(M: Any, func: str, name: str) -> np.ndarray:
    """``M`` as a finite (3, 3) float64 array."""
    arr = check_array(M, func, name, "a 3x3 matrix", shape=(3, 3), dtype=np.float64,
                      finite=True)
    return arr


def _design(q: np.ndarray) -> np.ndarray:
    """Two rows per correspondence of the homogeneous system A h = 0 (h = H row-major), from
    the conditioned coordinates ``q`` (2, 3, N) of :func:`_estimate.conditioned_pair`: (2N, 9),
    Fortran-ordered, the layout LAPACK's QR works on."""
    (xe, ye), (xd, yd) = q[0, :2], q[1, :2]
    A = np.zeros((9, 2 * len(xe)))
    A[0, 0::2], A[1, 0::2], A[2, 0::2] = xe, ye, 1.0
    nxe, nye = -xe, -ye
    np.multiply(nxe, xd, out=A[6, 0::2])
    np.multiply(nye, xd, out=A[7, 0::2])
    np.negative(xd, out=A[8, 0::2])
    A[3, 1::2], A[4, 1::2], A[5, 1::2] = xe, ye, 1.0
    np.multiply(nxe, yd, out=A[6, 1::2])
    np.multiply(nye, yd, out=A[7, 1::2])
    np.negative(yd, out=A[8, 1::2])
    return A.T


def _fit(pa: np.ndarray, pb: np.ndarray, how: str, q: np.ndarray | None = None,
         ca: tuple[float, float, float] | None = None,
         cb: tuple[float, float, float] | None = None) -> np.ndarray:
    """The fit on all of pa, pb; ``q``, ``ca``, ``cb``: their conditioning when known. Four
    points, the minimal case, are fitted by :func:`_fit_batch` (exact, whatever ``how``)."""
    if len(pa) == 4:
        H, ok = _fit_batch(pa[None], pb[None], how)
        if not ok[0]:
            raise ValueError("homography: the points do not determine a unique homography "
                             "(degenerate configuration, e.g. three of four on one line)")
        return H[0]
    if q is None:  # conditioning and design matrix by one kernel call, when it can
        fast = _fit_usable(pa, pb, how)
        if fast is not None:
            return fast
    h, Ta, Tb = fit_conditioned(pa, pb, _design, how, "homography", "homography", q, ca, cb)
    return scale_unit33(inv(Tb) @ h.reshape(3, 3) @ Ta)


def _fit_usable(pa: np.ndarray, pb: np.ndarray, how: str) -> np.ndarray | None:
    """:func:`_fit` of two contiguous (N, 2) float64 point sets, N > 4, finite and certainly
    not collinear, by one kernel call for the conditioning and the design matrix (the bits
    of :func:`_estimate.condition` and :func:`_design`: tested); None for any other input."""
    if not (usable(pa) and usable(pb)) or pb.shape[0] != pa.shape[0] or pa.shape[0] <= 4:
        return None
    n = pa.shape[0]
    T = np.empty((2, 3, 3))
    At = np.empty((9, 2 * n))
    if not kernel().homography_design(pa.ravel("K"), pa.flags.c_contiguous, pb.ravel("K"),
                                      pb.flags.c_contiguous, T, np.empty((4, n)), At):
        return None
    h = solve(At.T, how, "homography", "homography")
    return scale_unit33(inv(T[1]) @ h.reshape(3, 3) @ T[0])


def _fit_batch(pa: np.ndarray, pb: np.ndarray, how: str) -> tuple[np.ndarray, np.ndarray]:
    """The homography of each of a stack of 4-point samples (B, 4, 2), exactly through its
    points (so the same for every ``how``): the models (B, 3, 3) and a (B,) mask, False for a
    sample with three points on one line (in either image) or nearly so.

    In closed form, by projective bases: the conditioned homogeneous points ``x1..x4`` of a
    set are ``M·e1, M·e2, M·e3, M·(1, 1, 1)`` for ``M = [x1 x2 x3]·diag(λ)``, ``λ = [x1 x2
    x3]⁻¹ x4``, and H = Mb·Ma⁻¹ maps the first set's basis onto the second's. ``λᵢ`` is the
    ratio of the areas of two triangles of the points (the one without point i and the one
    without point 4): a sample is accepted where every ratio of those four areas exceeds
    1e-10. One stacked 3x3 solve, inverse and product for all samples, where the SVD of each
    9x9 system cost as much as OpenCV's whole RANSAC; the hypotheses move by rounding only,
    and RANSAC's result, refitted on the consensus set, is the same."""
    del how
    B, k = pa.shape[:2]
    return _fit_samples(np.ascontiguousarray(pa.reshape(B * k, 2)),
                        np.ascontiguousarray(pb.reshape(B * k, 2)),
                        np.arange(B * k).reshape(B, k))


def _fit_samples(pa: np.ndarray, pb: np.ndarray, idx: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_fit_batch` of the samples ``pa[idx]``, ``pb[idx]`` for C-contiguous (N, 2)
    point sets and indices (B, 4) into them: the conditioning and the bases are two kernel
    calls around the stacked solve, with the operations (and bits) of the NumPy form
    (``_kernels/_mv_np.py``): a third of the NumPy calls."""
    idx = np.ascontiguousarray(idx, dtype=np.int64)
    B = len(idx)
    K = kernel()
    S = np.empty((4 * B, 3, 3))  # Ta, Tb (the conditionings), Ma, Mb (the bases) of each
    X = np.empty((2 * B, 3, 4))
    K.homography_bases(pa, pb, idx, S, X)
    ok = np.empty(B, dtype=bool)
    with np.errstate(all="ignore"):  # a singular basis gives NaN, rejected below
        if _GUFUNCS is not None:
            lam = _GUFUNCS.solve1(X[:, :, :3], X[:, :, 3], signature="dd->d")
        else:  # pragma: no cover - another NumPy
            lam = np.linalg.solve(X[:, :, :3], X[:, :, 3:])[..., 0]
        # M = [x1 x2 x3]·diag(λ) of each set, the identity for both where not ok
        K.homography_scale_bases(X, np.ascontiguousarray(lam), S, ok)
        W = inv(S[B:3 * B])  # Tb⁻¹ and Ma⁻¹ by one call
        H = W[:B] @ (S[3 * B:] @ W[B:]) @ S[:B]
    return scale_unit33_batch(H), ok


def _within(p: np.ndarray, H: np.ndarray, q: np.ndarray, thresh: float) -> np.ndarray:
    """(B, N) mask ``|homtrans(H[i], p) - q| <= thresh`` for a stack of homographies (B, 3, 3),
    as the homtrans kernel and ``numpy.hypot`` decide it (NaN: outside). With stacks of D
    point sets p, q (D, N, 2) and of homographies (D, B, 3, 3), the (D, B, N) masks of each
    set under its homographies.

    The transfer has the bits of the kernel (each sum left to right, then the division). The
    distance ``hypot(u, v)`` (within an ulp of sqrt(u² + v²)) is computed only where
    ``u² + v²`` is within 1e-9 of ``thresh²``; elsewhere the squared distance, within a few
    ulps of the true one, decides the same way (``_kernels._mv.homography_within``)."""
    if p.ndim == 3:
        return np.stack([_within(p[d], H[d], q[d], thresh) for d in range(len(p))])
    mask = np.empty((H.shape[0], p.shape[0]), dtype=np.uint8)
    return _within_into(np.ascontiguousarray(p), np.ascontiguousarray(q),
                        np.ascontiguousarray(H), float(thresh), False, mask)


def _within_into(p: np.ndarray, q: np.ndarray, H: np.ndarray, thresh: float, both: bool,
                 mask: np.ndarray) -> np.ndarray:
    """:func:`_within` of C-contiguous p, q (N, 2) and H (B, 3, 3) into the uint8 ``mask`` (B,
    N), returned as bool; ``both``: and ``mask`` already. The kernel decides by the squared
    distance; the transfers it leaves undecided (within 1e-9 of the threshold, or NaN) are
    made again here, the same operations in the same order, for ``numpy.hypot``."""
    lo, hi = _near(thresh)
    if kernel().homography_within(p, q, H, lo, hi, both, mask):
        r, i = np.nonzero(mask == 2)
        h, x, y = H[r], p[i, 0], p[i, 1]
        with np.errstate(all="ignore"):  # NaN and inf: not within
            s = h[:, 2, 0] * x + h[:, 2, 1] * y + h[:, 2, 2]
            u = (h[:, 0, 0] * x + h[:, 0, 1] * y + h[:, 0, 2]) / s - q[i, 0]
            v = (h[:, 1, 0] * x + h[:, 1, 1] * y + h[:, 1, 2]) / s - q[i, 1]
            mask[r, i] = np.hypot(u, v) <= thresh
    return mask.view(bool)


def _near(thresh: float) -> tuple[float, float]:
    """The squared distances between which ``hypot`` decides: ``(thresh·(1 ∓ 1e-9))²``, or
    all of them where the squares would underflow or overflow."""
    if not 1e-100 < thresh < 1e100:
        return -1.0, math.inf
    return (thresh * (1 - 1e-9)) ** 2, (thresh * (1 + 1e-9)) ** 2


def homography(
    Pa: Any,
    Pb: Any,
    how: str = "lsq",
    iter: int = 1000,
    thresh: float = 1.0,
    how2: str = "lsq",
    *,
    rng: Any = None,
) -> np.ndarray | RansacResult:
    """Estimate the homography that maps one set of image-plane points onto another.

    Parameters
    ----------
    Pa, Pb : (N, 2) array_like
        Corresponding points ``[x, y]`` (pixels) in the first and second image; ``H`` maps ``Pa``
        to ``Pb``. The world points must be coplanar (or the camera only rotated).
    how : {'lsq', 'svd', 'pinv', 'eig', 'ransac'}, default 'lsq'
        Method. 'lsq', 'svd' and 'pinv' fix one element of ``H`` to 1 and solve the two equations
        per point in the 8 other unknowns in the least-squares sense (``lstsq``, the SVD
        pseudo-inverse, or the normal equations; see Notes); 'eig' takes all 9 unknowns as the
        eigenvector of ``AᵀA`` with the smallest eigenvalue; 'ransac' rejects outliers (below).
    iter : int, default 1000
        RANSAC only: the maximum number of 4-point samples (it stops earlier once an outlier-free
        sample has been drawn with 99.9 % confidence).
    thresh : float, default 1.0
        RANSAC only: a correspondence is an inlier when both transfer distances
        ``|pb - H·pa|`` and ``|pa - H⁻¹·pb|`` are at most ``thresh`` pixels.
    how2 : {'lsq', 'svd', 'pinv', 'eig'}, default 'lsq'
        RANSAC only: the method used on each sample and for the final fit on all inliers.
    rng : None, int or numpy.random.Generator, optional
        RANSAC only: the random generator or seed, for reproducible results.

    Returns
    -------
    H : (3, 3) ndarray of float64
        The homography, scaled so that ``H[2, 2] == 1`` (unit Frobenius norm in the rare case that
        element is 0). For ``how='ransac'``, a :class:`RansacResult` named tuple ``(H, inliers)``
        with the boolean inlier mask (N,).

    Raises
    ------
    ValueError
        Fewer than 4 points, NaN coordinates, all points collinear, a degenerate configuration
        (e.g. three of four points on a line), or no RANSAC consensus.

    Notes
    -----
    Every method works on Hartley-conditioned coordinates (each point set centred and scaled to
    mean distance sqrt(2)), which makes the fit accurate at pixel scale; Release 2 solved the raw
    system. Release 2's 'lsq', 'svd' and 'pinv' fixed ``H[2, 2] = 1`` in pixel coordinates; in
    the conditioned coordinates the element fixed is the largest one of the 'eig' solution, so
    the problem stays well posed. For exact data all methods give the same ``H``; with exactly
    four points (the minimal case, which RANSAC samples) ``H`` maps them exactly and is
    computed in closed form (projective bases) whatever the method.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``homography`` and ``examples/homtest``.
    M. A. Fischler and R. C. Bolles, "Random sample consensus", Comm. ACM 24, 1981.
    R. Hartley and A. Zisserman, *Multiple View Geometry*, 2nd ed., chapter 4.

    Examples
    --------
    The manual's ``homtest``: planar points 8 m in front of a Pulnix camera, seen again after
    the camera moved:

    >>> C = camcalp(pulnix())
    >>> points = [[0, 0.3, 0], [-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]
    >>> uv0 = camera(C, points, transl(0, 0, 8))
    >>> uvf = camera(C, points, transl(0, 0, 8), transl(2, 1, 0) @ trotx(0.5))
    >>> H = homography(uv0, uvf)
    >>> manual = [[0.9573, -0.1338, -136.3047], [-0.0000, 0.7376, 366.5758],
    ...           [-0.0000, -0.0005, 1.0000]]
    >>> bool(np.allclose(H, manual, atol=0.5e-4))
    True
    >>> bool(np.abs(homtrans(H, uv0) - uvf).max() < 1e-9)
    True
    """
    how = check_how(how, "homography")
    if how != "ransac":
        H = _fit_usable(Pa, Pb, how)
        if H is None:
            pa, pb, q, ca, cb = conditioned_pair("homography", Pa, Pb, 4)
            H = _fit(pa, pb, how, q, ca, cb)
        return H
    n_iter, th, how2 = ransac_args("homography", iter, thresh, how2)
    pa, pb = check_pair("homography", Pa, Pb, 4)

    def fit(idx: np.ndarray) -> np.ndarray | None:
        try:
            return _fit(pa[idx], pb[idx], how2)
        except (ValueError, np.linalg.LinAlgError):
            return None

    from .._kernels import load

    transfer = load("_colour").homtrans  # homtrans without its checks: pa, pb are checked
    pa, pb = np.ascontiguousarray(pa), np.ascontiguousarray(pb)
    ta, tb = np.empty_like(pa), np.empty_like(pb)

    def errors(H: np.ndarray) -> np.ndarray:
        try:
            Hi = inv(H)
        except np.linalg.LinAlgError:
            return np.full((len(pa), 2), np.inf)
        e = np.empty((len(pa), 2))
        with np.errstate(divide="ignore", invalid="ignore"):
            transfer(pa, H, ta)
            transfer(pb, Hi, tb)
        np.subtract(ta, pb, out=ta)
        np.subtract(tb, pa, out=tb)
        np.hypot(ta[:, 0], ta[:, 1], out=e[:, 0])
        np.hypot(tb[:, 0], tb[:, 1], out=e[:, 1])
        e[np.isnan(e)] = np.inf
        return e

    def fit_batch(idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return fit_each(lambda i: _fit_samples(pa, pb, i), fit, idx)

    def inliers_batch(Hs: np.ndarray) -> np.ndarray:
        try:
            His = inv(Hs)
        except np.linalg.LinAlgError:  # one of them singular: each alone
            return np.array([np.all(errors(H) <= th, axis=1) for H in Hs])
        # _within both ways: the points within th of their transfer by H, and back by H⁻¹
        mask = np.empty((len(Hs), len(pa)), dtype=np.uint8)
        _within_into(pa, pb, Hs, th, False, mask)
        return _within_into(pb, pa, His, th, True, mask)

    H, inliers = ransac("homography", len(pa), 4, fit, errors, n_iter, th, rng, fit_batch,
                        inliers_batch, lambda H: inliers_batch(H[None])[0])
    return RansacResult(H, inliers)


def homtrans(H: Any, p: Any) -> np.ndarray:
    """Transform image-plane points by a homography.

    Parameters
    ----------
    H : (3, 3) array_like
        The homography.
    p : (N, 2) or (N, 3) array_like
        Points, one per row: Euclidean ``[x, y]`` or homogeneous ``[x, y, w]``.

    Returns
    -------
    (N, 2) ndarray of float64
        The transformed points in Euclidean form (each divided by its homogeneous scale), so that
        the manual's ``homtrans(H, uv0) - uvf`` works; a point mapped to infinity gives ``inf`` or
        ``nan``. (The manual says N×3 homogeneous; Release 2's code returned N×2, as here.)

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``homtrans``.

    Examples
    --------
    >>> H = np.array([[2.0, 0, 1], [0, 2, 0], [0, 0, 1]])
    >>> homtrans(H, [[1, 1], [0, 3]])
    array([[3., 2.],
           [1., 6.]])
    >>> homtrans(H, [[2, 2, 2]])
    array([[3., 2.]])
    """
    H = check_matrix33(H, "homtrans", "H")
    if isinstance(p, np.ndarray) and p.dtype == np.float64 and p.ndim == 2 and \
            p.shape[1] in (2, 3):
        # already points: check_points' float64 copy took longer than the transform
        if not np.all(np.isfinite(p)):
            raise ValueError("homtrans: argument 'p' contains NaN or infinite coordinates")
        pts = p
    else:
        pts = check_points(p, "homtrans", "p", ncols=(2, 3))
    # one pass of a kernel over the points (its NumPy twin, _colour_np.homtrans, is the
    # readable form): the three dot products and the division, each sum left to right
    from .._kernels import load

    out = np.empty((pts.shape[0], 2))
    with np.errstate(divide="ignore", invalid="ignore"):  # a point at infinity (plain Python)
        load("_colour").homtrans(np.ascontiguousarray(pts), np.ascontiguousarray(H), out)
    return out


def _close(a: float, b: float, scale: float) -> bool:
    return abs(a - b) < 1e-6 * scale


def invhomog(H: Any, m: Any = None) -> RecordArray:
    """Decompose a homography into camera motion and plane (Faugeras and Lustman).

    Parameters
    ----------
    H : (3, 3) array_like
        A homography between two views of a plane in *normalised* (calibrated) image
        coordinates, ``H ∝ d·R + t·nᵀ`` (for pixel coordinates use ``inv(K) @ H @ K``). Any scale.
    m : (2,) array_like, optional
        A normalised image point ``[x, y]`` (first view) known to lie on the plane: only
        solutions that put it in front of both cameras are kept (``H[2] @ [m, 1] / d > 0`` and
        ``n @ [m, 1] / d > 0``).

    Returns
    -------
    RecordArray
        One record per solution with fields ``R`` (3, 3) rotation, ``t`` (3,) translation,
        ``n`` (3,) unit plane normal and ``d`` the distance of the plane from the first camera in
        the units of ``t`` (the scale of ``H`` fixes it). ``(R, t)`` is the motion from the first
        camera frame to the second, ``x2 = R·x1 + t``, for points on the plane ``n·x1 = d``, and
        every solution reproduces ``H`` up to its scale: ``H ∝ d·R + t·nᵀ``.

        With three distinct singular values there are 8 solutions (4 motions, each with ``t, n,
        d`` and ``-t, -n, -d``). With two equal singular values (motion along the plane normal)
        there are 4; with all three equal (pure rotation, ``t = 0``), one, with ``t = 0`` and the
        plane undetermined (``n`` is NaN, ``d`` the scale of ``H``). Release 2 crashed on the
        all-equal case.

    Raises
    ------
    ValueError
        If ``H`` is singular or contains NaN.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``invhomog``. O. Faugeras and F. Lustman, "Motion
    and structure from motion in a piecewise planar environment", Int. J. Pattern Recognition
    and Artificial Intelligence 2(3), 1988, pp. 485-508.

    Examples
    --------
    A camera that rotates and moves, seeing the plane z = 2 (``d = 2``):

    >>> R = trotx(0.1)[:3, :3]; t = np.array([0.2, 0.0, 0.1]); n = np.array([0.0, 0.0, 1.0])
    >>> s = invhomog(R + np.outer(t, n) / 2.0)
    >>> len(s)
    8

    The true motion is one of them; ``t`` and ``d`` are known only up to a common scale:

    >>> any(np.allclose(r.R, R) and np.allclose(r.n, n) and np.allclose(r.t / r.d, t / 2)
    ...     for r in s)
    True
    """
    A = check_matrix33(H, "invhomog", "H")
    U, sv, Vt = np.linalg.svd(A)
    d1, d2, d3 = sv
    if not d3 > 1e-12 * d1:
        raise ValueError("invhomog: argument 'H' is singular; it is not a homography")
    V = Vt.T
    s = float(np.linalg.det(U) * np.linalg.det(V))
    sols: list[tuple[np.ndarray, np.ndarray, np.ndarray, float]] = []

    def add(Rp: np.ndarray, tp: np.ndarray, npr: np.ndarray, dp: float) -> None:
        R = s * U @ Rp @ Vt
        t = U @ tp
        n = V @ npr
        d = s * dp
        for R2, t2, n2, dd in sols:
            if np.allclose(R, R2, atol=1e-9) and np.allclose(n, n2, atol=1e-9) and \
                    np.allclose(t, t2, atol=1e-9 * d1) and abs(d - dd) <= 1e-9 * d1:
                return
        sols.append((R, t, n, d))

    if _close(d1, d3, d1):  # pure rotation
        R = s * U @ Vt
        sols.append((R, np.zeros(3), np.full(3, np.nan), s * d2))
    else:
        den = d1 * d1 - d3 * d3
        x1 = np.sqrt(max(d1 * d1 - d2 * d2, 0.0) / den)
        x3 = np.sqrt(max(d2 * d2 - d3 * d3, 0.0) / den)
        root = np.sqrt(max((d1 * d1 - d2 * d2) * (d2 * d2 - d3 * d3), 0.0))
        for e1, e3 in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            npr = np.array([e1 * x1, 0.0, e3 * x3])
            # d' = d2
            st = e1 * e3 * root / ((d1 + d3) * d2)
            ct = (d2 * d2 + d1 * d3) / ((d1 + d3) * d2)
            Rp = np.array([[ct, 0, -st], [0, 1, 0], [st, 0, ct]])
            tp = (d1 - d3) * np.array([e1 * x1, 0.0, -e3 * x3])
            add(Rp, tp, npr, d2)
        for e1, e3 in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            npr = np.array([e1 * x1, 0.0, e3 * x3])
            # d' = -d2
            sp = e1 * e3 * root / ((d1 - d3) * d2)
            cp = (d1 * d3 - d2 * d2) / ((d1 - d3) * d2)
            Rp = np.array([[cp, 0, sp], [0, -1, 0], [sp, 0, -cp]])
            tp = (d1 + d3) * np.array([e1 * x1, 0.0, e3 * x3])
            add(Rp, tp, npr, -d2)
    if m is not None:
        mp = check_points(m, "invhomog", "m", ncols=2)
        if mp.shape[0] != 1:
            raise ValueError(f"invhomog: argument 'm' must be one point [x, y], got {describe(m)}")
        mh = np.append(mp[0], 1.0)
        sols = [q for q in sols if (A[2] @ mh) / q[3] > 0 and
                (np.isnan(q[2]).any() or (q[2] @ mh) / q[3] > 0)]
    return RecordArray({
        "R": np.array([q[0] for q in sols]).reshape(-1, 3, 3),
        "t": np.array([q[1] for q in sols]).reshape(-1, 3),
        "n": np.array([q[2] for q in sols]).reshape(-1, 3),
        "d": np.array([q[3] for q in sols], dtype=np.float64),
    }, record_name="Motion")
