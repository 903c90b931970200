"""Camera models and calibration against OpenCV: camera vs projectPoints, invcamcal vs
decomposeProjectionMatrix, camcalt vs calibrateCamera (same planar data)."""

from __future__ import annotations

import numpy as np

import mvt
from mvt.validation.harness import check, compare, no_equivalent


def _lookat(c, target=(0.01, -0.02, 0.0), up=(0, 1, 0)):
    c = np.asarray(c, float)
    z = np.asarray(target, float) - c
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, c
    return T


def _K(cp):
    return np.array([[cp.f * cp.px, 0, cp.u0], [0, cp.f * cp.py, cp.v0], [0, 0, 1.0]])


@check
def camera_vs_projectPoints():
    import cv2

    rng = np.random.default_rng(0)
    cp = mvt.CameraParams(f=8e-3, u0=320, v0=240, px=1e5, py=1.1e5)
    for name, T in (("camera at origin", np.eye(4)),
                    ("camera moved and rotated", mvt.transl(0.3, -0.2, -1) @ mvt.trotx(0.1)
                     @ mvt.troty(-0.2))):
        pts = rng.uniform(-1, 1, (50, 3)) + [0, 0, 4]
        uv = mvt.camera(mvt.camcalp_c(cp, T), pts)
        W = np.linalg.inv(T)  # world -> camera
        rvec = cv2.Rodrigues(W[:3, :3])[0]
        ref = cv2.projectPoints(pts, rvec, W[:3, 3], _K(cp), None)[0].reshape(-1, 2)
        # both are double precision evaluations of the same formula
        yield compare("camera (camcalp_c)", "cv2.projectPoints", f"50 points, {name}", uv, ref,
                      tolerance=1e-9)


@check
def invcamcal_vs_decomposeProjectionMatrix():
    import cv2

    rng = np.random.default_rng(1)
    cp = mvt.CameraParams(f=8e-3, u0=300, v0=250, px=1e5, py=1.2e5)
    T = mvt.transl(1, 2, -5) @ mvt.trotz(0.4) @ mvt.trotx(0.2)
    C0 = mvt.camcalp_c(cp, T)
    xyz = rng.uniform(-1, 1, (40, 3))
    D = np.hstack([xyz, mvt.camera(C0, xyz) + rng.normal(0, 0.2, (40, 2))])
    cases = [("camcalp_c matrix", C0), ("camcald of data with 0.2 px noise", mvt.camcald(D).C),
             ("camcalp (thin lens) of pulnix", mvt.camcalp(mvt.pulnix(), T))]
    for name, C in cases:
        Tcam, K, uv0, delta = mvt.invcamcal(C)
        Kc, Rc, tc = cv2.decomposeProjectionMatrix(C)[:3]
        Kc = Kc / Kc[2, 2]
        centre = tc[:3, 0] / tc[3, 0]
        # OpenCV does not fix signs: its K may have negative diagonal entries (thin lens), with
        # R flipped to match; K·R is the same matrix either way
        tol = 1e-9 if "noise" not in name else 1e-6
        yield compare("invcamcal centre of projection", "cv2.decomposeProjectionMatrix centre",
                      name, Tcam[:3, 3], centre, tolerance=tol, relative=True)
        yield compare("invcamcal K, uv0", "|diag(K)|, K[0:2, 2]", name,
                      np.r_[K, uv0], np.r_[np.abs(np.diag(Kc))[:2], Kc[:2, 2]], tolerance=tol,
                      relative=True)
        Km = np.array([[K[0], 0, uv0[0]], [0, K[1], uv0[1]], [0, 0, 1]])
        if abs(delta) < 1e-12:
            yield compare("invcamcal K·R", "K·R", name, Km @ Tcam[:3, :3].T, Kc @ Rc,
                          tolerance=tol, relative=True)
        else:
            # with skew OpenCV keeps K[0, 1]; mvt reports delta and uses the nearest rotation
            yield compare("invcamcal delta", "K[0,1] / hypot(K[0,0], K[0,1]) (OpenCV's skew)",
                          name, delta, Kc[0, 1] / np.hypot(Kc[0, 0], Kc[0, 1]),
                          tolerance=1e-6)


def _tsai_data(f, k1, T, noise, seed, n=11, pitch=0.02, par=(640, 640, 8e-6, 8e-6, 320, 240)):
    ncx, nfx, dx, dy, cx, cy = par
    dxp = dx * ncx / nfx
    g = (np.arange(n) - (n - 1) / 2) * pitch
    xyz = np.array([[x, y, 0.0] for x in g for y in g])
    pc = (np.linalg.inv(T) @ np.vstack([xyz.T, np.ones(len(xyz))]))[:3]
    xu, yu = f * pc[0] / pc[2], f * pc[1] / pc[2]
    ru = np.hypot(xu, yu)
    rd = ru.copy()
    for _ in range(100):
        rd -= (rd * (1 + k1 * rd * rd) - ru) / (1 + 3 * k1 * rd * rd)
    s = np.divide(rd, ru, out=np.ones_like(ru), where=ru > 0)
    uv = np.column_stack([xu * s / dxp + cx, yu * s / dy + cy])
    uv += np.random.default_rng(seed).normal(0, noise, uv.shape)
    return np.hstack([xyz, uv]), list(par)


@check
def camcalt_vs_calibrateCamera():
    import cv2

    f, k1 = 8e-3, 4e3
    for i, T in enumerate([_lookat((0.25, 0.1, -0.4)),
                           _lookat((-0.2, -0.25, -0.35), up=(1, 1, 0))]):
        D, par = _tsai_data(f, k1, T, noise=0.1, seed=i)
        Tcam, fe, k1e = mvt.camcalt(D, par)
        obj = D[:, :3].astype(np.float32)[None]
        img = D[:, 3:].astype(np.float32)[None]
        K0 = np.array([[900.0, 0, 320], [0, 900.0, 240], [0, 0, 1]])
        flags = (cv2.CALIB_USE_INTRINSIC_GUESS | cv2.CALIB_FIX_PRINCIPAL_POINT
                 | cv2.CALIB_FIX_ASPECT_RATIO | cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K2
                 | cv2.CALIB_FIX_K3)
        _, K, dist, rvecs, tvecs = cv2.calibrateCamera(obj, img, (640, 480), K0, np.zeros(5),
                                                       flags=flags)
        fc = K[0, 0] * par[2]  # pixels -> metres
        name = f"11x11 planar grid, oblique view {i + 1}, 0.1 px noise, k1 = {k1:g}/m^2"
        # both are estimates from the same noisy data; the accuracy bar is 0.5 %
        yield compare("camcalt f", "cv2.calibrateCamera fx·dx (fixed principal point)", name,
                      fe, fc, tolerance=0.005, relative=True)
        # OpenCV distorts undistorted normalised coordinates, x_d = x_u (1 + k1' r_u^2); Tsai
        # undistorts distorted sensor coordinates, X_u = X_d (1 + k1 r_d^2): to first order
        # k1' = -k1 f^2, and the models differ at second order (k1 r^2 is about 6 % here)
        yield compare("camcalt k1", "-cv2.calibrateCamera k1 / f^2", name, k1e,
                      -dist.ravel()[0] / fc ** 2, tolerance=0.15, relative=True,
                      intended_difference="Tsai's radial model is the inverse of OpenCV's; "
                                          "they agree to first order only")
        R = cv2.Rodrigues(rvecs[0])[0]
        centre = -R.T @ tvecs[0].ravel()
        yield compare("camcalt Tcam position", "cv2.calibrateCamera -R^T t (metres)", name,
                      Tcam[:3, 3], centre, tolerance=2e-3)


@check
def camcalp_vs_projectPoints():
    import cv2

    # the thin-lens model with image inversion is a central projection from the focal point
    # (0, 0, f) looking along -z: in that frame (x, -y, f - z), K has f·px and -f·py
    rng = np.random.default_rng(3)
    cp = mvt.pulnix()
    for name, T in (("camera at origin", np.eye(4)),
                    ("camera moved and rotated", mvt.transl(0.2, 0.1, -1) @ mvt.troty(0.15))):
        pts = rng.uniform(-1, 1, (40, 3)) + [0, 0, 5]
        uv = mvt.camera(mvt.camcalp(cp, T), pts)
        flip = np.diag([1.0, -1, -1, 1])
        flip[2, 3] = cp.f
        W = flip @ np.linalg.inv(T)  # world -> the focal point's frame
        K = np.array([[cp.f * cp.px, 0, cp.u0], [0, -cp.f * cp.py, cp.v0], [0, 0, 1]])
        ref = cv2.projectPoints(pts, cv2.Rodrigues(W[:3, :3])[0], W[:3, 3], K,
                                None)[0].reshape(-1, 2)
        yield compare("camera (camcalp)", "cv2.projectPoints, focal point frame",
                      f"pulnix, 40 points, {name}", uv, ref, tolerance=1e-9)


@check
def camcald_vs_composed_projection_matrix():
    import cv2

    # OpenCV composes K [R | t] (Rodrigues); camcald estimates it from exact projections
    rng = np.random.default_rng(8)
    K = np.array([[800.0, 0, 320], [0, 780, 250], [0, 0, 1]])
    for k in range(3):
        rvec = rng.normal(0, 0.3, 3)
        tvec = np.array([0.1, -0.2, 4.0]) + rng.normal(0, 0.2, 3)
        P = K @ np.hstack([cv2.Rodrigues(rvec)[0], tvec[:, None]])
        xyz = rng.uniform(-1, 1, (20, 3))
        uv = cv2.projectPoints(xyz, rvec, tvec, K, None)[0].reshape(-1, 2)
        C = mvt.camcald(np.hstack([xyz, uv])).C
        # C[2, 3] = 1 (Release 2's scale); exact data, SVD in double precision
        yield compare("camcald", "K [R | t] composed with cv2.Rodrigues, / P[2, 3]",
                      f"20 exact points, random pose {k + 1}", C, P / P[2, 3], tolerance=1e-9,
                      relative=True)


@check
def visjac_p_vs_finite_differences():
    # the point moves relative to the camera as dP/dt = T + w x P; its image velocity by
    # central differences of camera() (step 1e-6 s: truncation ~1e-12, rounding ~1e-10
    # relative), against J @ [T, w]
    rng = np.random.default_rng(4)
    f = 800.0  # focal length in pixels (cp as a number: u0 = v0 = 0, unit scale factors)
    C = mvt.camcalp_c(mvt.CameraParams(f=f, u0=0, v0=0, px=1, py=1))
    P = rng.uniform(-1, 1, (10, 3)) + [0, 0, 3]
    uv = mvt.camera(C, P)
    J = mvt.visjac_p(uv, P[:, 2], f)
    num = np.empty((2 * len(P), 6))
    h = 1e-6
    for k in range(6):
        vel = np.zeros(6)
        vel[k] = 1
        dP = vel[:3] + np.cross(vel[3:], P)
        num[:, k] = ((mvt.camera(C, P + h * dP) - mvt.camera(C, P - h * dP)) / (2 * h)).ravel()
    yield compare("visjac_p", "central differences of camera(camcalp_c)",
                  "10 random points, f = 800 px", J, num, tolerance=1e-7, relative=True)
    # CameraParams: the Tx, Ty columns are in consistent units (pixels per metre); in the Tz
    # column Release 2's formula scales u - u0, already in pixels, by px (py) once more
    cp = mvt.pulnix()
    C = mvt.camcalp_c(cp)
    uv = mvt.camera(C, P)
    J = mvt.visjac_p(uv, P[:, 2], cp)
    for k in range(3):
        vel = np.zeros(3)
        vel[k] = 1
        num[:, k] = ((mvt.camera(C, P + h * vel) - mvt.camera(C, P - h * vel)) / (2 * h)).ravel()
    yield compare("visjac_p", "central differences of camera(camcalp_c(pulnix()))",
                  "10 random points, Tx and Ty columns", J[:, :2], num[:, :2],
                  tolerance=1e-7, relative=True)
    scale = np.tile([cp.px, cp.py], len(P))
    yield compare("visjac_p", "px (py) x central differences of camera(camcalp_c(pulnix()))",
                  "10 random points, Tz column", J[:, 2], scale * num[:, 2],
                  tolerance=1e-7, relative=True,
                  intended_difference="Release 2's formula with CameraParams mixes units (u, v "
                  "in pixels scaled again by px, py); kept because the manual's visjac_p example "
                  "depends on it. The Tz column is the true one times px (py) exactly; the "
                  "rotational columns are compared only with f in pixels (row above)")


@check
def transforms_vs_scipy_rotation():
    from scipy.spatial.transform import Rotation

    for a in (-2.5, -0.3, 0.0, 0.7, np.pi / 2, 3.0):
        for fn, axis in ((mvt.trotx, "x"), (mvt.troty, "y"), (mvt.trotz, "z")):
            ref = np.eye(4)
            ref[:3, :3] = Rotation.from_euler(axis, a).as_matrix()
            yield compare(fn.__name__, f"scipy Rotation.from_euler('{axis}')", f"{a:g} rad",
                          fn(a), ref, tolerance=1e-15)
    ref = np.eye(4)
    ref[:3, 3] = [1.5, -2, 0.25]
    yield compare("transl", "identity with the translation column", "(1.5, -2, 0.25)",
                  mvt.transl(1.5, -2, 0.25), ref, tolerance=0)
    yield compare("transl", "identity with the translation column", "[1.5, -2, 0.25]",
                  mvt.transl([1.5, -2, 0.25]), ref, tolerance=0)


@check
def cameras_without_equivalent():
    yield no_equivalent(
        "gcamera", "a matplotlib drawing of camera() projections; the projections themselves "
        "are camera's rows",
        ["tests/test_cameras.py::test_gcamera_points_then_lines_update_artists",
         "tests/test_cameras.py::test_gcamera_into_given_axes_and_errors"])
    yield no_equivalent(
        "pulnix", "the manual's calibration data of one camera, checked against the manual",
        ["tests/test_cameras.py::test_pulnix_values"])
    yield no_equivalent(
        "CameraParams", "a record of intrinsic parameters (used by every camera row)",
        ["tests/test_cameras.py::test_camcalp_c_central_formula_and_vector_form"])
