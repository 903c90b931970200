"""Camera calibration: ``camcald`` (linear DLT from 3-D points), ``camcalt`` (Tsai's method for a
planar target, with radial distortion) and ``invcamcal`` (Ganapathy's decomposition of a camera
matrix into pose and intrinsic parameters)."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._util import check_points, describe, log
from .projection import check_camera_matrix
from .transforms import rotation_from_vector

__all__ = ["CamcaldResult", "CamcaltResult", "InvcamcalResult", "camcald", "camcalt",
           "invcamcal"]


class CamcaldResult(NamedTuple):
    """Result of :func:`camcald`."""

    C: np.ndarray
    """(3, 4) camera calibration matrix, scaled so that ``C[2, 3] == 1`` where possible."""
    resid: float
    """Largest distance, in pixels, between a data point's ``(u, v)`` and its reprojection."""


class CamcaltResult(NamedTuple):
    """Result of :func:`camcalt`."""

    Tcam: np.ndarray
    """(4, 4) pose of the camera in the world frame (as :func:`camcalp` takes it)."""
    f: float
    """Focal length in metres."""
    k1: float
    """First radial distortion coefficient, 1/m² (Tsai's ``kappa1``)."""


class InvcamcalResult(NamedTuple):
    """Result of :func:`invcamcal`."""

    Tcam: np.ndarray
    """(4, 4) pose of the camera (its centre of projection) in the world frame."""
    K: np.ndarray
    """(2,) scale factors ``[|px·f|, |py·f|]`` in pixels."""
    uv0: np.ndarray
    """(2,) principal point ``[u0, v0]`` in pixels."""
    delta: float
    """Cosine of the angle between the recovered x and y axes (0 for a perfect camera matrix)."""


def _normaliser(p: np.ndarray) -> np.ndarray:
    """Hartley's conditioning: centroid to the origin, mean distance sqrt(dim)."""
    dim = p.shape[1]
    c = p.mean(axis=0)
    dist = np.sqrt(((p - c) ** 2).sum(axis=1)).mean()
    s = np.sqrt(dim) / dist if dist > 0 else 1.0
    T = np.eye(dim + 1)
    T[:dim, :dim] *= s
    T[:dim, dim] = -s * c
    return T


def _rank(p: np.ndarray) -> int:
    """Number of significant dimensions spanned by the point set (1e-9 relative tolerance)."""
    q = p - p.mean(axis=0)
    s = np.linalg.svd(q, compute_uv=False)
    if s[0] == 0:
        return 0
    return int(np.sum(s > 1e-9 * s[0]))


def _reproject(C: np.ndarray, xyz: np.ndarray) -> np.ndarray:
    x = C @ np.vstack([xyz.T, np.ones(xyz.shape[0])])
    with np.errstate(divide="ignore", invalid="ignore"):
        return (x[:2] / x[2]).T


def camcald(D: Any) -> CamcaldResult:
    """Camera calibration matrix from 3-D points and their image-plane projections (DLT).

    Parameters
    ----------
    D : (N, 5) array_like
        Calibration data, one point per row ``[x, y, z, u, v]``: world coordinates (metres) and
        image-plane coordinates (pixels). At least 6 points, not all in one plane.

    Returns
    -------
    CamcaldResult
        Named tuple ``(C, resid)``: ``C`` the (3, 4) float64 calibration matrix, scaled so that
        ``C[2, 3] == 1`` as in Release 2 (unless that element is 0, when the third row's first
        three elements have unit norm); ``resid`` the largest back-substitution error, the
        distance in pixels between a measured ``(u, v)`` and the reprojection of its world point.

    Raises
    ------
    ValueError
        Fewer than 6 points, coplanar world points, NaN or infinite data, or a configuration for
        which the calibration matrix is not unique.

    Notes
    -----
    The linear least-squares (direct linear transform) problem has two equations per point,
    ``c1·X - u·c3·X = 0`` and ``c2·X - v·c3·X = 0`` for the rows ``ci`` of ``C`` and
    ``X = [x, y, z, 1]``. It is solved as a homogeneous system by SVD after Hartley's
    conditioning (world points and image points each centred and scaled to unit average size),
    which keeps it accurate at pixel scale; Release 2 fixed ``C[2, 3] = 1`` and solved the raw
    system. For exact data the two give the same matrix. The maximum residual is also logged.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``camcald``. I. E. Sutherland, "Three-dimensional
    data input by tablet", Proc. IEEE 62, 1974. R. Hartley and A. Zisserman, *Multiple View
    Geometry*, 2nd ed., section 7.1.

    Examples
    --------
    Calibrate from the eight corners of a cube seen by a Pulnix camera:

    >>> C0 = camcalp(pulnix(), transl(0.2, 0.1, -3))
    >>> xyz = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> C, resid = camcald(np.hstack([xyz, camera(C0, xyz)]))
    >>> bool(np.allclose(C, C0 / C0[2, 3])), resid < 1e-9
    (True, True)
    """
    D = check_points(D, "camcald", "D", ncols=5)
    if D.shape[0] < 6:
        raise ValueError(f"camcald: argument 'D' needs at least 6 points, got {D.shape[0]}")
    xyz, uv = D[:, :3], D[:, 3:]
    if _rank(xyz) < 3:
        raise ValueError("camcald: the world points in 'D' are coplanar (or collinear); the "
                         "linear method needs a non-planar target (use camcalt for a planar one)")
    T3, T2 = _normaliser(xyz), _normaliser(uv)
    X = (T3 @ np.vstack([xyz.T, np.ones(len(D))])).T
    u = (T2 @ np.vstack([uv.T, np.ones(len(D))])).T
    n = len(D)
    A = np.zeros((2 * n, 12))
    A[0::2, 0:4] = X
    A[0::2, 8:12] = -u[:, 0:1] * X
    A[1::2, 4:8] = X
    A[1::2, 8:12] = -u[:, 1:2] * X
    _, s, Vt = np.linalg.svd(A, full_matrices=False)  # 2N >= 12 rows: Vt is 12 x 12
    if s[10] < 1e-10 * s[0]:
        raise ValueError("camcald: the data do not determine a unique calibration matrix "
                         "(degenerate point configuration)")
    C = np.linalg.inv(T2) @ Vt[-1].reshape(3, 4) @ T3
    if abs(C[2, 3]) > 1e-12 * np.abs(C).max():
        C = C / C[2, 3]
    else:
        C = C / np.linalg.norm(C[2, :3])
    resid = float(np.max(np.hypot(*(_reproject(C, xyz) - uv).T)))
    log.info("camcald: maximum residual %f pixels", resid)
    return CamcaldResult(C, resid)


def _nearest_rotation(M: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(M)
    R = U @ Vt
    if np.linalg.det(R) < 0:
        U[:, -1] = -U[:, -1]
        R = U @ Vt
    return R


def invcamcal(C: Any) -> InvcamcalResult:
    """Camera pose and intrinsic parameters from a camera calibration matrix (Ganapathy).

    Parameters
    ----------
    C : (3, 4) array_like
        Camera calibration matrix, any scale (e.g. from :func:`camcald` or :func:`camcalp`).

    Returns
    -------
    InvcamcalResult
        Named tuple ``(Tcam, K, uv0, delta)``:

        - ``Tcam`` (4, 4): the camera pose in the world frame, the same convention as the
          ``Tcam`` argument of :func:`camcalp` and :func:`camcalp_c`; its translation is the
          centre of projection (``C @ [*Tcam[:3, 3], 1] == 0``). For a :func:`camcalp_c` matrix
          this is exactly the ``Tcam`` it was made with; for the thin-lens :func:`camcalp` the
          centre of projection lies ``f`` in front of ``Tcam`` along the optical axis.
        - ``K`` (2,): the scale factors ``[k1, k2] = [|px·f|, |py·f|]``, pixels.
        - ``uv0`` (2,): the principal point ``[u0, v0]``, pixels.
        - ``delta``: the cosine of the angle between the recovered camera x and y axes, ideally 0
          (it measures how far ``C`` is from a camera with square-cornered pixels). When it is
          not 0 the rotation in ``Tcam`` is the nearest rotation matrix.

    Raises
    ------
    ValueError
        If the left 3x3 block of ``C`` is singular (not a finite camera).

    Notes
    -----
    With ``r = ±1/|c3|`` (``ci`` the first three elements of row ``i``), ``u0 = r²·c1·c3``,
    ``v0 = r²·c2·c3``, ``k1 = sqrt(r²·c1·c1 - u0²)``, ``k2 = sqrt(r²·c2·c2 - v0²)`` and the rows of
    the rotation are ``r·c3``, ``(r·c1 - u0·r·c3)/k1``, ``(r·c2 - v0·r·c3)/k2``. The sign of
    ``r`` is that of ``det(C[:, :3])``, which makes the rotation proper with positive ``k1, k2``;
    Release 2 always took ``r > 0`` and its sign correction could never fire.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``invcamcal``. S. Ganapathy, "Decomposition of
    transformation matrices for robot vision", Proc. IEEE ICRA, 1984.

    Examples
    --------
    >>> cp = CameraParams(f=8e-3, u0=320, v0=240, px=1e5, py=1.1e5)
    >>> T = transl(1, 2, -5) @ trotx(0.2)
    >>> Tcam, K, uv0, delta = invcamcal(camcalp_c(cp, T))
    >>> bool(np.allclose(Tcam, T)), K.round(6), uv0.round(6), abs(delta) < 1e-12
    (True, array([800., 880.]), array([320., 240.]), True)
    """
    C = check_camera_matrix(C, "invcamcal")
    M = C[:, :3]
    det = np.linalg.det(M)
    if not abs(det) > 1e-12 * np.abs(M).max() ** 3:
        raise ValueError("invcamcal: argument 'C' has a singular left 3x3 block; it is not the "
                         "matrix of a finite camera")
    a, b, c = M
    r = np.sign(det) / np.linalg.norm(c)
    u0 = r * r * (a @ c)
    v0 = r * r * (b @ c)
    k1 = np.sqrt(max(r * r * (a @ a) - u0 * u0, 0.0))
    k2 = np.sqrt(max(r * r * (b @ b) - v0 * v0, 0.0))
    row3 = r * c
    row1 = (r * a - u0 * row3) / k1
    row2 = (r * b - v0 * row3) / k2
    delta = float(row1 @ row2)
    R = np.vstack([row1, row2, row3])  # world -> camera
    if abs(delta) > 1e-12:
        R = _nearest_rotation(R)
    Tcam = np.eye(4)
    Tcam[:3, :3] = R.T
    Tcam[:3, 3] = -np.linalg.solve(M, C[:, 3])
    return InvcamcalResult(Tcam, np.array([k1, k2]), np.array([u0, v0]), delta)


def _check_par(PAR: Any) -> np.ndarray:
    if PAR is None or isinstance(PAR, (str, bytes)):
        raise TypeError(f"camcalt: argument 'PAR' must be [Ncx, Nfx, dx, dy, Cx, Cy], "
                        f"got {describe(PAR)}")
    par = np.asarray(PAR)
    if par.dtype.kind not in "biuf" or par.shape != (6,):
        raise ValueError(f"camcalt: argument 'PAR' must be the 6 numbers [Ncx, Nfx, dx, dy, Cx, "
                         f"Cy], got {describe(par)}")
    par = par.astype(np.float64)
    if not np.all(np.isfinite(par)):
        raise ValueError("camcalt: argument 'PAR' contains NaN or infinite values")
    if not np.all(par[:4] > 0):
        raise ValueError("camcalt: Ncx, Nfx, dx and dy in 'PAR' must be > 0")
    return par


def camcalt(D: Any, PAR: Any) -> CamcaltResult:
    """Camera pose, focal length and radial distortion from a planar target (Tsai's method).

    Parameters
    ----------
    D : (N, 5) array_like
        Calibration data, one point per row ``[x, y, z, u, v]``: world coordinates in metres of
        points on a plane ``z = constant`` (usually 0), and their image-plane coordinates in pixels
        (frame-buffer coordinates, the same as ``Cx, Cy``). At least 5 points, not collinear.
    PAR : (6,) array_like
        Known camera parameters ``[Ncx, Nfx, dx, dy, Cx, Cy]``: number of sensor elements in the
        x direction, number of pixels in a row of the frame grabber, centre-to-centre distance of
        the sensor elements in x and y (metres), and the principal point (pixels).

    Returns
    -------
    CamcaltResult
        Named tuple ``(Tcam, f, k1)``: the camera pose in the world frame (4x4, as
        :func:`camcalp` takes it), the focal length in metres, and the radial distortion
        coefficient ``k1`` in 1/m².

    Raises
    ------
    ValueError
        Fewer than 5 points, collinear points, points not on a plane of constant ``z``, NaN data,
        a target parallel to the image plane (which cannot separate ``f`` from the distance).

    Notes
    -----
    Tsai's camera model: camera coordinates ``(x, y, z) = R·pw + t``; undistorted sensor
    coordinates ``Xu = f·x/z``, ``Yu = f·y/z``; distorted ones ``Xd = dx'·(u - Cx)``,
    ``Yd = dy·(v - Cy)`` with ``dx' = dx·Ncx/Nfx`` (the uncertainty factor ``sx`` is 1);
    ``Xu = Xd·(1 + k1·r²)``, ``Yu = Yd·(1 + k1·r²)``, ``r² = Xd² + Yd²``. Without distortion,
    ``camcalp_c(CameraParams(f, Cx, Cy, 1/dx', 1/dy), Tcam)`` is the camera matrix.

    The stages: (1) the radial alignment constraint ``Xd·y = Yd·x`` is linear in
    ``(r1, r2, tx, r4, r5, ty)``; it is solved as a homogeneous system (so a world origin near the
    optical axis, ``ty ≈ 0``, does no harm) and scaled by the orthonormality of the rotation's
    2x2 block; the sign is fixed by the points' image quadrants; (2) the rotation is completed and
    ``f, tz`` solved linearly from both image axes, ignoring distortion; (3) all parameters
    (rotation, translation, ``f``, ``k1``) are refined by non-linear least squares on the
    image-plane error in pixels (``scipy.optimize.least_squares``), starting from ``k1 = 0``.
    Release 2's version optimised only ``f, tz, k1`` with Nelder-Mead and could not run (it never
    read ``D``). Oblique views of the target give the best results.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``camcalt``. R. Tsai, "An efficient and accurate
    camera calibration technique for 3D machine vision", Proc. IEEE CVPR, 1986, pp. 364-374.

    Examples
    --------
    A 7x7 grid of points seen obliquely by a camera without distortion:

    >>> g = np.arange(-3, 4) * 0.05
    >>> xyz = np.array([[x, y, 0.0] for x in g for y in g])
    >>> T = transl(0.1, -0.05, -1.0) @ trotx(0.4) @ troty(-0.3)
    >>> C = camcalp_c(CameraParams(f=8e-3, u0=320, v0=240, px=1e5, py=1e5), T)
    >>> D = np.hstack([xyz, camera(C, xyz)])
    >>> Tcam, f, k1 = camcalt(D, [640, 640, 1e-5, 1e-5, 320, 240])
    >>> round(f, 9), abs(k1) < 1e-6, bool(np.allclose(Tcam, T))
    (0.008, True, True)
    """
    from scipy.optimize import least_squares

    D = check_points(D, "camcalt", "D", ncols=5)
    par = _check_par(PAR)
    if D.shape[0] < 5:
        raise ValueError(f"camcalt: argument 'D' needs at least 5 points, got {D.shape[0]}")
    ncx, nfx, dx, dy, cx, cy = par
    dxp = dx * ncx / nfx
    z0 = D[0, 2]
    extent = max(np.ptp(D[:, 0]), np.ptp(D[:, 1]), 1e-300)
    if np.ptp(D[:, 2]) > 1e-9 * extent:
        raise ValueError("camcalt: the points of 'D' must lie on a plane of constant z (Tsai's "
                         "coplanar method); use camcald for a 3-D target")
    if _rank(D[:, :2]) < 2:
        raise ValueError("camcalt: the points of 'D' are collinear")
    xw, yw = D[:, 0], D[:, 1]
    Xd = dxp * (D[:, 3] - cx)
    Yd = dy * (D[:, 4] - cy)

    # (1) radial alignment constraint, homogeneous in v = [r1, r2, tx, r4, r5, ty]
    sw = np.sqrt(np.mean(xw * xw + yw * yw)) or 1.0
    A = np.column_stack([Yd * xw / sw, Yd * yw / sw, Yd, -Xd * xw / sw, -Xd * yw / sw, -Xd])
    if A.shape[0] < 6:  # so that the thin SVD has all 6 right singular vectors
        A = np.vstack([A, np.zeros((6 - A.shape[0], 6))])
    _, s, Vt = np.linalg.svd(A, full_matrices=False)
    if s[4] < 1e-10 * s[0]:
        raise ValueError("camcalt: the data do not determine the camera pose (degenerate "
                         "configuration: are the points well spread and the image coordinates "
                         "distinct from the principal point?)")
    v = Vt[-1] * np.array([1 / sw, 1 / sw, 1, 1 / sw, 1 / sw, 1])
    r1, r2, _, r4, r5, _ = v
    sr = r1 * r1 + r2 * r2 + r4 * r4 + r5 * r5
    det = r1 * r5 - r2 * r4
    lam2 = 2.0 / (sr + np.sqrt(max(sr * sr - 4 * det * det, 0.0)))  # 1/|scale|^2
    v = v * np.sqrt(lam2)
    r1, r2, tx, r4, r5, ty = v
    xc = r1 * xw + r2 * yw + tx
    yc = r4 * xw + r5 * yw + ty
    if np.sum(xc * Xd + yc * Yd) < 0:
        r1, r2, tx, r4, r5, ty = -v
        xc, yc = -xc, -yc

    # (2) complete the rotation, then f and tz from both axes without distortion
    r3 = np.sqrt(max(1 - r1 * r1 - r2 * r2, 0.0))
    r6 = -np.sign(r1 * r4 + r2 * r5) * np.sqrt(max(1 - r4 * r4 - r5 * r5, 0.0))
    R = _nearest_rotation(np.vstack([[r1, r2, r3], [r4, r5, r6],
                                     np.cross([r1, r2, r3], [r4, r5, r6])]))

    def f_tz(R: np.ndarray) -> tuple[float, float]:
        xc = R[0, 0] * xw + R[0, 1] * yw + tx
        yc = R[1, 0] * xw + R[1, 1] * yw + ty
        w = R[2, 0] * xw + R[2, 1] * yw
        M = np.vstack([np.column_stack([xc, -Xd]), np.column_stack([yc, -Yd])])
        rhs = np.concatenate([w * Xd, w * Yd])
        sol = np.linalg.lstsq(M, rhs, rcond=None)[0]
        return float(sol[0]), float(sol[1])

    f, tz = f_tz(R)
    if f < 0:
        R = R * np.array([[1, 1, -1], [1, 1, -1], [-1, -1, 1]])
        f, tz = f_tz(R)
    depth = R[2, 0] * xw + R[2, 1] * yw + tz
    if not (f > 0 and np.all(depth > 0)) or np.ptp(depth) < 1e-6 * abs(tz):
        raise ValueError("camcalt: cannot separate the focal length from the distance: the "
                         "target is (nearly) parallel to the image plane or behind the camera; "
                         "use oblique views")

    # (3) non-linear refinement of everything, in pixels
    rd2 = Xd * Xd + Yd * Yd
    rmax2 = float(rd2.max()) or 1.0
    scale_t = float(np.sqrt(tx * tx + ty * ty + tz * tz))

    def residuals(q: np.ndarray) -> np.ndarray:
        Rq = rotation_from_vector(q[0:3]) @ R
        t = q[3:6] * scale_t
        fq, kq = q[6] * f, q[7] / rmax2
        xq = Rq[0, 0] * xw + Rq[0, 1] * yw + t[0]
        yq = Rq[1, 0] * xw + Rq[1, 1] * yw + t[1]
        zq = Rq[2, 0] * xw + Rq[2, 1] * yw + t[2]
        g = 1 + kq * rd2
        return np.concatenate([(Xd * g - fq * xq / zq) / dxp, (Yd * g - fq * yq / zq) / dy])

    q0 = np.array([0, 0, 0, tx / scale_t, ty / scale_t, tz / scale_t, 1.0, 0.0])
    sol = least_squares(residuals, q0, method="lm" if 2 * len(D) >= 8 else "trf",
                        xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    q = sol.x
    R = rotation_from_vector(q[0:3]) @ R
    t = q[3:6] * scale_t
    f, k1 = float(q[6] * f), float(q[7] / rmax2)
    # pose of the camera in the world: inverse of world -> camera, with z0 restored
    Tcam = np.eye(4)
    Tcam[:3, :3] = R.T
    Tcam[:3, 3] = -R.T @ t + np.array([0.0, 0.0, z0])
    return CamcaltResult(Tcam, f, k1)
