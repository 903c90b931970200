"""Camera matrices from camera parameters, the projection model and the point Jacobian.

``camcalp`` (thin lens, with image inversion), ``camcalp_c`` (central projection), ``camera``
(project 3-D points) and ``visjac_p`` (image Jacobian of a point feature).

Image-plane coordinates in this chapter are those defined by the calibration matrix: ``u`` and
``v`` in pixels as the matrix computes them (``pulnix().u0 == 274``), so the manual's printed
values are reproduced exactly; they are not shifted to 0-based array indices.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import as_array, check_array, check_points, check_real, describe
from .params import CameraParams, as_camera_params

__all__ = ["camcalp", "camcalp_c", "camera", "visjac_p", "check_transform"]


def check_transform(T: Any, func: str, name: str) -> np.ndarray:
    """``T`` as a finite, invertible (4, 4) float64 homogeneous transform."""
    arr = check_array(T, func, name, "a 4x4 homogeneous transform", shape=(4, 4),
                      dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument {name!r} contains NaN or infinite values")
    if not np.allclose(arr[3], [0, 0, 0, 1]) or abs(np.linalg.det(arr[:3, :3])) < 1e-12:
        raise ValueError(f"{func}: argument {name!r} must be an invertible homogeneous transform "
                         "with last row [0, 0, 0, 1]")
    return arr


def _vector3(v: Any, func: str, name: str) -> np.ndarray:
    arr = check_points(v, func, name, ncols=3)
    if arr.shape[0] != 1:
        raise ValueError(f"{func}: argument {name!r} must be a 3-vector, "
                         f"got {describe(np.asarray(v))}")
    return arr[0]


def _pose(func: str, args: tuple[Any, ...]) -> np.ndarray:
    """The camera pose from ``(Tcam,)``, ``()`` or ``(pC, x, z)``."""
    if len(args) == 0 or (len(args) == 1 and args[0] is None):
        return np.eye(4)
    if len(args) == 1:
        return check_transform(args[0], func, "Tcam")
    if len(args) != 3:
        raise TypeError(f"{func}: expected (cp, Tcam) or (cp, pC, x, z), got {len(args) + 1} "
                        "arguments")
    pc = _vector3(args[0], func, "pC")
    x = _vector3(args[1], func, "x")
    z = _vector3(args[2], func, "z")
    nx, nz = np.linalg.norm(x), np.linalg.norm(z)
    if nx == 0 or nz == 0:
        raise ValueError(f"{func}: the axes 'x' and 'z' must be non-zero vectors")
    x, z = x / nx, z / nz
    if abs(x @ z) > 1e-10:
        raise ValueError(f"{func}: the camera axes 'x' and 'z' must be orthogonal, "
                         f"got x.z = {x @ z:.3g}")
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, np.cross(z, x), z
    T[:3, 3] = pc
    return T


def _calibration(cp: CameraParams, L: np.ndarray, Tcam: np.ndarray) -> np.ndarray:
    K = np.array([[cp.px, 0.0, cp.u0, 0.0], [0.0, cp.py, cp.v0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    return K @ L @ np.linalg.inv(Tcam)


def camcalp(cp: CameraParams | Any, *pose: Any) -> np.ndarray:
    """Camera calibration matrix from camera parameters: thin-lens model with image inversion.

    ``camcalp(cp)``, ``camcalp(cp, Tcam)`` or ``camcalp(cp, pC, x, z)``.

    Parameters
    ----------
    cp : CameraParams
        Intrinsic parameters (``pulnix()``; any object or dict with ``f, u0, v0, px, py``).
    Tcam : (4, 4) array_like, optional
        Pose of the camera in the world frame; default the identity (camera at the origin looking
        along the world z-axis).
    pC, x, z : (3,) array_like
        Alternative pose: the camera centre ``pC`` (metres), its x-axis ``x`` and its optical axis
        ``z`` (both normalised here; they must be orthogonal). The rotation has columns
        ``x, z × x, z``.

    Returns
    -------
    C : (3, 4) ndarray of float64
        ``C = K · L · inv(Tcam)`` with ``K = [[px, 0, u0, 0], [0, py, v0, 0], [0, 0, 1, 0]]`` and
        the thin-lens matrix ``L = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1/f, 1], [0, 0, 0, 1]]``:
        a point at camera coordinates ``(X, Y, Z)`` images at ``u = u0 + px·f·X/(f - Z)``,
        ``v = v0 + py·f·Y/(f - Z)`` (pixels). The focal point is at ``z = 0`` and the image plane
        at ``z = -f``, so the image is inverted; negative ``px, py`` (as ``pulnix()``) undo it.

    Raises
    ------
    ValueError
        If ``Tcam`` is not an invertible 4x4 transform or ``x`` and ``z`` are not orthogonal.

    See Also
    --------
    camcalp_c : the central-projection model.
    camera : project points with ``C``.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``camcalp``.

    Examples
    --------
    >>> C = camcalp(pulnix())
    >>> np.round(C / 1e5, 4)
    array([[-0.792 ,  0.    , -0.3513,  0.0027],
           [ 0.    , -1.205 , -0.2692,  0.0021],
           [ 0.    ,  0.    , -0.0013,  0.    ]])
    >>> camera(C, [10, 5, 30]).round(4)
    array([[479.9736, 366.6907]])
    """
    cp = as_camera_params(cp, "camcalp")
    L = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, -1.0 / cp.f, 1.0], [0, 0, 0, 1.0]])
    return _calibration(cp, L, _pose("camcalp", pose))


def camcalp_c(cp: CameraParams | Any, *pose: Any) -> np.ndarray:
    """Camera calibration matrix for the central-projection model (no image inversion).

    ``camcalp_c(cp)``, ``camcalp_c(cp, Tcam)`` or ``camcalp_c(cp, pC, x, z)``; the pose
    arguments are as for :func:`camcalp`.

    Parameters
    ----------
    cp : CameraParams or array_like
        Intrinsic parameters; also Release 2's parameter vector ``[f, px, py, u0, v0]`` (or
        ``[f, px, py]``, principal point (0, 0)), which ``camcalp_c`` took in Release 2.

    Returns
    -------
    C : (3, 4) ndarray of float64
        ``C = K · L · inv(Tcam)`` with ``L = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1/f, 0],
        [0, 0, 0, 1]]``: the focal point is at ``z = 0`` and rays cross the image plane at
        ``z = f``, so ``u = u0 + px·f·X/Z`` and ``v = v0 + py·f·Y/Z``. With this model the pixel
        scale factors are normally positive.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``camcalp``.

    Examples
    --------
    >>> cp = CameraParams(f=8e-3, u0=320, v0=240, px=1e5, py=1e5)
    >>> camera(camcalp_c(cp), [0.1, -0.2, 4]).round(3)
    array([[340., 200.]])
    >>> camera(camcalp_c([8e-3, 1e5, 1e5, 320, 240]), [0.1, -0.2, 4]).round(3)
    array([[340., 200.]])
    """
    cp = as_camera_params(cp, "camcalp_c", vector=True)
    L = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0 / cp.f, 0], [0, 0, 0, 1.0]])
    return _calibration(cp, L, _pose("camcalp_c", pose))


def check_camera_matrix(C: Any, func: str, name: str = "C") -> np.ndarray:
    """``C`` as a finite (3, 4) float64 camera matrix."""
    arr = check_array(C, func, name, "a 3x4 camera matrix", shape=(3, 4), dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument {name!r} contains NaN or infinite values")
    return arr


def camera(C: Any, p: Any, Tobj: Any = None, Tcam: Any = None) -> np.ndarray:
    """Project 3-D points to the image plane with a camera calibration matrix.

    Parameters
    ----------
    C : (3, 4) array_like
        Camera calibration matrix (:func:`camcalp`, :func:`camcalp_c`, :func:`camcald`).
    p : (N, 3) array_like
        World points ``[X, Y, Z]``, one per row, in metres (a single point may be a 3-vector).
    Tobj : (4, 4) array_like, optional
        Transform applied to the points before imaging (default identity).
    Tcam : (4, 4) array_like, optional
        Displacement of the camera before imaging (default identity): each point is mapped by
        ``inv(Tcam) · Tobj`` and then by ``C``.

    Returns
    -------
    uv : (N, 2) ndarray of float64
        Image-plane coordinates ``[u, v]`` in pixels, as the calibration matrix defines them (for
        ``camcalp(pulnix())`` the principal point is (274, 210)). A point on the camera's focal
        plane (homogeneous scale 0) gives ``inf`` or ``nan``.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``camera``.

    Examples
    --------
    The manual's example, a point at (10, 5, 30) seen by the standard Pulnix camera:

    >>> camera(camcalp(pulnix()), [10, 5, 30]).round(4)
    array([[479.9736, 366.6907]])

    The ``homtest`` set-up: five planar points 8 m in front of the camera:

    >>> points = [[0, 0.3, 0], [-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]
    >>> camera(camcalp(pulnix()), points, transl(0, 0, 8)).round(4)
    array([[274.    , 245.2806],
           [196.7046,  92.3978],
           [196.7046, 327.6022],
           [351.2954,  92.3978],
           [351.2954, 327.6022]])
    """
    C = check_camera_matrix(C, "camera")
    p = check_points(p, "camera", "p", ncols=3)
    T = np.eye(4)
    if Tcam is not None:
        T = np.linalg.inv(check_transform(Tcam, "camera", "Tcam"))
    if Tobj is not None:
        T = T @ check_transform(Tobj, "camera", "Tobj")
    x = (C @ T) @ np.vstack([p.T, np.ones(p.shape[0])])
    with np.errstate(divide="ignore", invalid="ignore"):
        return (x[:2] / x[2]).T


def visjac_p(uv: Any, z: Any, cp: float | CameraParams | Any = None) -> np.ndarray:
    """Image Jacobian (interaction matrix) of point features.

    Maps the relative motion ``[Tx, Ty, Tz, wx, wy, wz]`` (m/s and rad/s) to the velocity of the
    point in the image plane, ``[du/dt, dv/dt] = J @ velocity``. The sign convention is that of
    Hutchinson, Hager and Corke (1996): the point moves relative to the camera frame as
    ``dP/dt = T + w × P``, i.e. the camera itself moves with ``-T, -w``.

    Parameters
    ----------
    uv : (2,) or (N, 2) array_like
        Image-plane point(s) ``[u, v]`` in pixels (the calibration matrix's coordinates).
    z : float or (N,) array_like
        Depth of each point, metres, > 0.
    cp : float or CameraParams, optional
        Camera parameters. None (default): ``f = 1`` and unit scale factors, principal point
        (0, 0). A number: the focal length ``f`` in pixels. A :class:`CameraParams`: ``f``,
        ``u0, v0, px, py`` from it.

    Returns
    -------
    J : (2, 6) ndarray of float64, or (2N, 6) for N points (the Jacobians stacked row-wise)
        With ``u = uv[0] - u0``, ``v = uv[1] - v0`` and ``λ = f``::

            J = diag(px, py) @ [[λ/z, 0, -u/z, -u·v/λ, (λ² + u²)/λ, -v],
                                [0, λ/z, -v/z, -(λ² + v²)/λ, u·v/λ, u]]

        As in Release 2, with a :class:`CameraParams` the formula mixes units (``u, v`` in pixels,
        ``f`` in metres, then scaled by ``px, py`` in pixels/m); the manual's example depends on it.

    Raises
    ------
    ValueError
        If a depth is not positive or the number of depths does not match the points.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``visjac_p``. S. Hutchinson, G. Hager and P. Corke,
    "A tutorial on visual servo control", IEEE Trans. Robotics and Automation 12(5), 1996.

    Examples
    --------
    The manual's example (visual motion dominated by rotation about x and y):

    >>> J = visjac_p([0, 0], 2, pulnix())
    >>> with np.printoptions(precision=4, suppress=True):
    ...     print(J / 1e11)
    [[-0.      0.     -0.0001  5.8425 -7.6231 -0.0002]
     [ 0.     -0.     -0.0001  6.8129 -8.8892  0.0003]]
    """
    pts = check_points(uv, "visjac_p", "uv", ncols=2, min_rows=1)
    zz = as_array(z, "visjac_p", "z")
    if zz.dtype.kind not in "biuf":
        raise TypeError(f"visjac_p: argument 'z' must be a real number or vector, "
                        f"got {describe(z)}")
    zz = np.broadcast_to(zz.astype(np.float64).reshape(-1), (pts.shape[0],)) if zz.size == 1 \
        else zz.astype(np.float64).reshape(-1)
    if zz.shape[0] != pts.shape[0]:
        raise ValueError(f"visjac_p: argument 'z' has {zz.shape[0]} depths for "
                         f"{pts.shape[0]} points")
    if not np.all(np.isfinite(zz)) or np.any(zz <= 0):
        raise ValueError("visjac_p: argument 'z' must be finite and > 0")
    if cp is None:
        f, u0, v0, ax, ay = 1.0, 0.0, 0.0, 1.0, 1.0
    elif isinstance(cp, (int, float, np.integer, np.floating)) and not isinstance(cp, bool):
        f = check_real(cp, "visjac_p", "f")
        if f == 0:
            raise ValueError("visjac_p: argument 'f' must be non-zero")
        u0, v0, ax, ay = 0.0, 0.0, 1.0, 1.0
    else:
        c = as_camera_params(cp, "visjac_p", "cp")
        f, u0, v0, ax, ay = c.f, c.u0, c.v0, c.px, c.py
    u = pts[:, 0] - u0
    v = pts[:, 1] - v0
    zero = np.zeros_like(u)
    row_u = np.stack([f / zz + zero, zero, -u / zz, -u * v / f, (f * f + u * u) / f, -v], axis=1)
    row_v = np.stack([zero, f / zz + zero, -v / zz, -(f * f + v * v) / f, u * v / f, u], axis=1)
    J = np.empty((2 * pts.shape[0], 6))
    J[0::2] = ax * row_u
    J[1::2] = ay * row_v
    return J + 0.0  # no negative zeros
