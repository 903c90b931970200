"""The fundamental matrix and epipolar geometry: ``fmatrix`` (estimation, with RANSAC),
``frefine`` (non-linear refinement under the rank-2 constraint), ``epidist`` (point to epipolar
line distances) and ``epiline`` (draw epipolar lines)."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from .._util import check_points, describe, log
from ..cameras.transforms import rotation_from_vector
from ._estimate import (
    check_how,
    check_pair,
    conditioned_pair,
    fit_conditioned,
    fit_each,
    kernel,
    normaliser,
    ransac,
    ransac_args,
    scale_unit33,
    scale_unit33_batch,
    solve,
    solve_conditioned_batch,
    svd,
    usable,
)
from .homography import RansacResult, check_matrix33

__all__ = ["epidist", "epiline", "fmatrix", "frefine"]


def _design(q: np.ndarray) -> np.ndarray:
    """One row per correspondence of A f = 0, f = F row-major, for pbᵀ F pa = 0, from the
    conditioned coordinates ``q`` (2, 3, N) of :func:`_estimate.conditioned_pair`: (N, 9),
    ``[xb, yb, 1] ⊗ [xa, ya, 1]`` in each row, by one product; Fortran-ordered, the layout
    LAPACK's QR works on (no copy)."""
    return (q[1][:, None, :] * q[0][None, :, :]).reshape(9, q.shape[2]).T


def _rank2(F: np.ndarray) -> np.ndarray:
    """``U·diag(s1, s2, 0)·Vᵀ`` of ``F = U·diag(s)·Vᵀ``, as ``(U[:, :2]·s[:2]) @ Vᵀ[:2]``: the
    products with the zero singular value add exact zeros, so the same bits (tested) in two
    NumPy calls fewer."""
    U, s, Vt = svd(F)
    return (U[:, :2] * s[:2]) @ Vt[:2]


def _fit(pa: np.ndarray, pb: np.ndarray, how: str, q: np.ndarray | None = None,
         ca: tuple[float, float, float] | None = None,
         cb: tuple[float, float, float] | None = None) -> np.ndarray:
    """The fit on all of pa, pb; ``q``, ``ca``, ``cb``: their conditioning when known."""
    f, Ta, Tb = fit_conditioned(pa, pb, _design, how, "fmatrix", "fundamental matrix", q, ca,
                                cb, normal=True)
    return scale_unit33(Tb.T @ _rank2(f.reshape(3, 3)) @ Ta)


def _fit_usable(Pa: Any, Pb: Any, how: str) -> np.ndarray | None:
    """:func:`_fit` of two contiguous, finite (N, 2) float64 point sets that are certainly not
    collinear, by one kernel call for the conditioning and the design matrix (the bits of
    :func:`_estimate.conditioned_pair` and :func:`_design`: tested); None for any other
    input, which the caller checks (and rejects) as before."""
    if not (usable(Pa) and usable(Pb)) or Pa.shape[0] != Pb.shape[0] or Pa.shape[0] < 8:
        return None
    T = np.empty((2, 3, 3))
    At = np.empty((9, Pa.shape[0]))
    if not kernel().fmatrix_design(Pa.ravel("K"), Pa.flags.c_contiguous, Pb.ravel("K"),
                                     Pb.flags.c_contiguous, T, At):
        return None
    f = solve(At.T, how, "fmatrix", "fundamental matrix", normal=True)
    return scale_unit33(T[1].T @ _rank2(f.reshape(3, 3)) @ T[0])


def _design_batch(pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """:func:`_design` of each of a stack of samples (B, k, 2): (B, k, 9)."""
    xa, ya, xb, yb = pa[..., 0], pa[..., 1], pb[..., 0], pb[..., 1]
    return np.stack([xa * xb, ya * xb, xb, xa * yb, ya * yb, yb, xa, ya,
                     np.ones_like(xa)], axis=2)


def _fit_batch(pa: np.ndarray, pb: np.ndarray, how: str) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_fit` of each of a stack of minimal samples (B, 8, 2), with the bits of
    :func:`_fit`: the models (B, 3, 3) and a (B,) mask, False where :func:`_fit` raises."""
    Ta, Tb, f, ok = solve_conditioned_batch(pa, pb, _design_batch, how)
    U, s, Vt = svd(f.reshape(-1, 3, 3))
    F = np.swapaxes(Tb, 1, 2) @ ((U[:, :, :2] * s[:, None, :2]) @ Vt[:, :2]) @ Ta  # Tb.T: the
    # same strides as in _fit
    return scale_unit33_batch(F), ok


def _line_distances(F: np.ndarray, pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """(N, 2): |distance| of pb_i from the line F·pa_i, and of pa_i from Fᵀ·pb_i."""
    ha = np.column_stack([pa, np.ones(len(pa))])
    hb = np.column_stack([pb, np.ones(len(pb))])
    la, lb = ha @ F.T, hb @ F
    num = np.abs(np.sum(hb * la, axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.column_stack([num / np.hypot(la[:, 0], la[:, 1]),
                             num / np.hypot(lb[:, 0], lb[:, 1])])
    return np.where(np.isnan(e), np.inf, e)


def fmatrix(
    Pa: Any,
    Pb: Any,
    how: str = "lsq",
    iter: int = 1000,
    thresh: float = 1.0,
    how2: str = "lsq",
    *,
    rng: Any = None,
) -> np.ndarray | RansacResult:
    """Estimate the fundamental matrix from corresponding points in two views.

    Parameters
    ----------
    Pa, Pb : (N, 2) array_like
        Corresponding points ``[x, y]`` (pixels) in the first and second image, N >= 8.
    how : {'lsq', 'svd', 'pinv', 'eig', 'ransac'}, default 'lsq'
        Method: as for :func:`homography`. 'lsq', 'svd' and 'pinv' fix one element of ``F`` to 1
        and solve for the 8 others by least squares (``lstsq``, the SVD pseudo-inverse, the
        normal equations; see Notes); 'eig' takes all 9 as the eigenvector of ``AᵀA`` with the
        smallest eigenvalue (the normalised 8-point algorithm); 'ransac' rejects outliers.
    iter : int, default 1000
        RANSAC only: the maximum number of 8-point samples (it stops earlier once an outlier-free
        sample has been drawn with 99.9 % confidence).
    thresh : float, default 1.0
        RANSAC only: a correspondence is an inlier when each point is within ``thresh`` pixels of
        the epipolar line of the other.
    how2 : {'lsq', 'svd', 'pinv', 'eig'}, default 'lsq'
        RANSAC only: the method used on each sample and for the final fit.
    rng : None, int or numpy.random.Generator, optional
        RANSAC only: the random generator or seed.

    Returns
    -------
    F : (3, 3) ndarray of float64
        The fundamental matrix, with ``Pb[i]ᵀ·F·Pa[i] = 0`` in homogeneous coordinates, of rank 2
        (its smallest singular value is set to 0), scaled so that ``F[2, 2] == 1`` (unit norm if
        that element is 0). For ``how='ransac'``, a :class:`RansacResult` ``(F, inliers)``. The
        largest point-to-epipolar-line distance is logged, as Release 2 printed it.

    Raises
    ------
    ValueError
        Fewer than 8 points, NaN coordinates, collinear points, a configuration that does not
        determine ``F`` (repeated points, too few in general position), or no RANSAC consensus.

    Notes
    -----
    The coordinates are Hartley-conditioned (centred, mean distance sqrt(2)) before solving, and
    the rank-2 constraint is enforced by SVD, as in the normalised 8-point algorithm. 'lsq',
    'svd' and 'pinv' fix the largest element of the 'eig' solution in these coordinates (Release
    2 fixed ``F[2, 2] = 1`` in pixel coordinates, which fails when ``F[2, 2] = 0``, e.g. for a
    rectified stereo pair). Release 2 used the raw coordinates, left ``F`` of rank 3 (see
    :func:`frefine`) and accepted fewer than 8 points, for which ``F`` is not unique.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``fmatrix`` and ``examples/fmtest``. R. Hartley,
    "In defense of the eight-point algorithm", IEEE Trans. PAMI 19(6), 1997.

    Examples
    --------
    The manual's ``fmtest`` set-up, with 20 points in a 1 m cube 4 m in front of the camera:

    >>> points = np.random.default_rng(0).random((20, 3))
    >>> C = camcalp(pulnix())
    >>> uv0 = camera(C, points, transl(0, 0, 4))
    >>> uvf = camera(C, points, transl(0, 0, 4), transl(1, 1, 0) @ trotx(0.5))
    >>> F = fmatrix(uv0, uvf)
    >>> bool(np.abs(np.diag(epidist(F, uv0, uvf))).max() < 1e-6)
    True
    """
    how = check_how(how, "fmatrix")
    if how != "ransac":
        F = _fit_usable(Pa, Pb, how)
        pa, pb = Pa, Pb
        if F is None:
            pa, pb, q, ca, cb = conditioned_pair("fmatrix", Pa, Pb, 8)
            F = _fit(pa, pb, how, q, ca, cb)
        if log.isEnabledFor(logging.INFO):  # the distances cost as much as the fit
            log.info("fmatrix: maximum residual %f pix",
                     float(_line_distances(F, pa, pb)[:, 0].max()))
        return F
    n_iter, th, how2 = ransac_args("fmatrix", iter, thresh, how2)
    pa, pb = check_pair("fmatrix", Pa, Pb, 8)

    def fit(idx: np.ndarray) -> np.ndarray | None:
        try:
            return _fit(pa[idx], pb[idx], how2)
        except (ValueError, np.linalg.LinAlgError):
            return None

    def errors(F: np.ndarray) -> np.ndarray:
        return _line_distances(F, pa, pb)

    ha = np.column_stack([pa, np.ones(len(pa))])
    hb = np.column_stack([pb, np.ones(len(pb))])

    def fit_batch(idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return fit_each(lambda i: _fit_batch(pa[i], pb[i], how2), fit, idx)

    def inliers_batch(Fs: np.ndarray) -> np.ndarray:
        # _line_distances of each F, the same products (ha @ F.T, hb @ F) and sums
        la = ha @ np.swapaxes(Fs, 1, 2)
        lb = hb @ Fs
        num = np.abs(np.sum(hb * la, axis=2))
        with np.errstate(divide="ignore", invalid="ignore"):
            ok = num / np.hypot(la[..., 0], la[..., 1]) <= th
            ok &= num / np.hypot(lb[..., 0], lb[..., 1]) <= th
        return ok

    F, inliers = ransac("fmatrix", len(pa), 8, fit, errors, n_iter, th, rng, fit_batch,
                        inliers_batch)
    log.info("fmatrix: RANSAC kept %d of %d correspondences", int(inliers.sum()), len(pa))
    return RansacResult(F, inliers)


def _sampson(F: np.ndarray, ha: np.ndarray, hb: np.ndarray) -> np.ndarray:
    la, lb = ha @ F.T, hb @ F
    num = np.sum(hb * la, axis=1)
    return num / np.sqrt(la[:, 0] ** 2 + la[:, 1] ** 2 + lb[:, 0] ** 2 + lb[:, 1] ** 2)


def frefine(F: Any, Pa: Any, Pb: Any) -> np.ndarray:
    """Refine a fundamental matrix by non-linear least squares under the rank-2 constraint.

    Parameters
    ----------
    F : (3, 3) array_like
        Initial estimate (e.g. from :func:`fmatrix`), ``Pbᵀ·F·Pa = 0``.
    Pa, Pb : (N, 2) array_like
        Corresponding points (pixels), N >= 8.

    Returns
    -------
    Fr : (3, 3) ndarray of float64
        The refined matrix: exactly rank 2 (``det(Fr) = 0`` to rounding), scaled like
        :func:`fmatrix` (``Fr[2, 2] == 1``, or unit norm when that element is 0).

    Raises
    ------
    ValueError
        Fewer than 8 points, NaN, or an ``F`` of rank below 2.

    Notes
    -----
    ``F`` is parametrised as ``U·diag(1, σ, 0)·Vᵀ`` with rotations ``U, V`` (7 parameters, so the
    rank is 2 by construction) and the Sampson (first-order geometric) distances of all
    correspondences, in pixels, are minimised with ``scipy.optimize.least_squares``. Release 2
    minimised the algebraic error with ``fmincon`` under the constraint ``det(F) = 0`` and no scale
    constraint, so its result was not normalised. The initial and final largest residual and the
    determinant are logged.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``frefine``. R. Hartley and A. Zisserman, *Multiple
    View Geometry*, 2nd ed., sections 11.4-11.5.

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> points = rng.random((20, 3))
    >>> C = camcalp(pulnix())
    >>> uv0 = camera(C, points, transl(0, 0, 4))
    >>> uvf = camera(C, points, transl(0, 0, 4), transl(1, 1, 0) @ trotx(0.5))
    >>> uvf = uvf + rng.normal(0, 0.5, uvf.shape)          # half a pixel of noise
    >>> Fr = frefine(fmatrix(uv0, uvf), uv0, uvf)
    >>> s = np.linalg.svd(Fr, compute_uv=False)
    >>> bool(s[2] < 1e-12 * s[0]), float(Fr[2, 2])
    (True, 1.0)
    """
    from scipy.optimize import least_squares

    F0 = check_matrix33(F, "frefine", "F")
    pa, pb = check_pair("frefine", Pa, Pb, 8)
    Ta, Tb = normaliser(pa), normaliser(pb)
    Fn = np.linalg.inv(Tb).T @ F0 @ np.linalg.inv(Ta)
    U0, s0, Vt0 = np.linalg.svd(Fn)
    if not s0[1] > 1e-10 * s0[0]:
        raise ValueError("frefine: argument 'F' has rank below 2")
    if np.linalg.det(U0) < 0:
        U0 = -U0
    if np.linalg.det(Vt0) < 0:
        Vt0 = -Vt0
    ha = np.column_stack([pa, np.ones(len(pa))])
    hb = np.column_stack([pb, np.ones(len(pb))])

    def matrix(q: np.ndarray) -> np.ndarray:
        Fq = (U0 @ rotation_from_vector(q[0:3])) @ np.diag([1.0, q[6], 0.0]) @ (
            rotation_from_vector(q[3:6]).T @ Vt0)
        return Tb.T @ Fq @ Ta

    def residuals(q: np.ndarray) -> np.ndarray:
        return _sampson(matrix(q), ha, hb)

    q0 = np.zeros(7)
    q0[6] = s0[1] / s0[0]
    before = float(np.abs(_sampson(F0, ha, hb)).max())
    sol = least_squares(residuals, q0, method="lm" if len(pa) >= 7 else "trf",
                        xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    Fr = scale_unit33(matrix(sol.x))
    log.info("frefine: maximum Sampson residual %g -> %g pix, det %g -> %g", before,
             float(np.abs(sol.fun).max()), float(np.linalg.det(scale_unit33(F0))),
             float(np.linalg.det(Fr)))
    return Fr


def epidist(F: Any, Pa: Any, Pb: Any) -> np.ndarray:
    """Signed distances of points from epipolar lines.

    Parameters
    ----------
    F : (3, 3) array_like
        Fundamental matrix, ``Pbᵀ·F·Pa = 0`` (:func:`fmatrix`).
    Pa : (n, 2) array_like
        Points in the first image; each defines the epipolar line ``l = F·[x, y, 1]`` in the
        second image.
    Pb : (m, 2) array_like
        Points in the second image.

    Returns
    -------
    d : (n, m) ndarray of float64
        ``d[i, j]`` is the signed distance in pixels of ``Pb[j]`` from the epipolar line of
        ``Pa[i]``, ``(l1·x + l2·y + l3) / sqrt(l1² + l2²)``; NaN where the line is undefined
        (``Pa[i]`` at the epipole). For correspondences, the diagonal is close to 0.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``epidist``.

    Examples
    --------
    For a horizontal stereo pair, epipolar lines are image rows:

    >>> F = np.array([[0.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    >>> epidist(F, [[10, 5], [3, 7]], [[40, 5], [0, 9]])
    array([[ 0., -4.],
           [ 2., -2.]])
    """
    F = check_matrix33(F, "epidist", "F")
    pa = check_points(Pa, "epidist", "Pa", ncols=2)
    pb = check_points(Pb, "epidist", "Pb", ncols=2)
    la = np.column_stack([pa, np.ones(len(pa))]) @ F.T
    num = la @ np.column_stack([pb, np.ones(len(pb))]).T
    with np.errstate(divide="ignore", invalid="ignore"):
        return num / np.hypot(la[:, 0], la[:, 1])[:, None]


def epiline(F: Any, Pa: Any, ls: str = "r", *, ax: Any = None) -> list[Any]:
    """Draw the epipolar lines of points on the current axes.

    Parameters
    ----------
    F : (3, 3) array_like
        Fundamental matrix, ``Pbᵀ·F·Pa = 0``.
    Pa : (N, 2) array_like
        Points in the first image; their epipolar lines ``F·[x, y, 1]`` lie in the second image.
    ls : str, default 'r'
        A matplotlib format string (colour, line style), as MATLAB's line style.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default the current axes (``plt.gca()``), whose limits are kept.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per point, spanning the axes' current x range (or y range for steep lines).
        Points whose epipolar line is undefined (at the epipole) get no line.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``epiline``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> ax.set_xlim(0, 100); ax.set_ylim(100, 0)
    (0.0, 100.0)
    (100.0, 0.0)
    >>> F = np.array([[0.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    >>> h = epiline(F, [[10, 20], [50, 70]])
    >>> [line.get_ydata().tolist() for line in h]
    [[20.0, 20.0], [70.0, 70.0]]
    """
    import matplotlib.pyplot as plt

    F = check_matrix33(F, "epiline", "F")
    pa = check_points(Pa, "epiline", "Pa", ncols=2)
    if not isinstance(ls, str):
        raise TypeError(f"epiline: argument 'ls' must be a format string, got {describe(ls)}")
    if ax is None:
        ax = plt.gca()
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    lines = np.column_stack([pa, np.ones(len(pa))]) @ F.T
    handles = []
    for a, b, c in lines:
        if abs(b) >= abs(a) and b != 0:
            x = np.array(xlim, dtype=np.float64)
            y = -(c + a * x) / b
        elif a != 0:
            y = np.array(ylim, dtype=np.float64)
            x = -(c + b * y) / a
        else:
            continue
        handles.extend(ax.plot(x, y, ls))
    ax.set_xlim(xlim)
    ax.set_ylim(ylim)
    return handles
