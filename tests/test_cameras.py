"""Camera models and calibration: pulnix, camcalp, camcalp_c, camera, gcamera, camcald, camcalt,
invcamcal, visjac_p (manual examples, properties, errors)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mvt import (
    CameraParams,
    camcald,
    camcalp,
    camcalp_c,
    camcalt,
    camera,
    gcamera,
    invcamcal,
    pulnix,
    transl,
    trotx,
    troty,
    trotz,
    visjac_p,
)

# ---------------------------------------------------------------------------------------------
# the manual's examples


def test_pulnix_values():
    cp = pulnix()
    assert (cp.f, cp.u0, cp.v0, cp.px, cp.py) == (7.8e-3, 274, 210, -79.2e3, -120.5e3)
    with pytest.raises(dataclass_error()):
        cp.f = 1.0


def dataclass_error():
    import dataclasses

    return dataclasses.FrozenInstanceError


def test_camcalp_manual_matrix_and_point():
    C = camcalp(pulnix())
    expected = np.array([[-0.7920, 0, -0.3513, 0.0027], [0, -1.2050, -0.2692, 0.0021],
                         [0, 0, -0.0013, 0.0000]])
    np.testing.assert_allclose(C / 1e5, expected, atol=0.5e-4)
    np.testing.assert_allclose(camera(C, [10, 5, 30]), [[479.9736, 366.6907]], atol=0.5e-4)


HOMTEST_POINTS = [[0, 0.3, 0], [-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]
HOMTEST_UV0 = [[274.0000, 245.2806], [196.7046, 92.3978], [196.7046, 327.6022],
               [351.2954, 92.3978], [351.2954, 327.6022]]
HOMTEST_UVF = [[105.8668, 621.9923], [41.5179, 455.2694], [9.7312, 724.0408],
               [196.5060, 455.2694], [185.9104, 724.0408]]


def test_camera_homtest_values():
    C = camcalp(pulnix())
    np.testing.assert_allclose(camera(C, HOMTEST_POINTS, transl(0, 0, 8)), HOMTEST_UV0,
                               atol=0.5e-4)
    uvf = camera(C, HOMTEST_POINTS, transl(0, 0, 8), transl(2, 1, 0) @ trotx(0.5))
    np.testing.assert_allclose(uvf, HOMTEST_UVF, atol=0.5e-4)


def _triangulate(P1, P2, a, b):
    A = np.vstack([a[0] * P1[2] - P1[0], a[1] * P1[2] - P1[1],
                   b[0] * P2[2] - P2[0], b[1] * P2[2] - P2[1]])
    X = np.linalg.svd(A)[2][-1]
    return X[:3] / X[3]


def test_camera_fmtest_values_are_one_scene():
    # The manual's fmtest prints uv0 and uvf for rand(6,3) points; triangulating them with the
    # two camera matrices must give points in the unit cube that reproject to the printed values.
    uv0 = np.array([[310.7595, 293.7777], [367.1380, 317.2675], [342.7822, 387.1914],
                    [281.4286, 323.2531], [285.9791, 277.3937], [315.6825, 321.7783]])
    uvf = np.array([[169.8081, 577.5535], [214.7405, 579.9254], [207.0585, 701.6012],
                    [145.8901, 629.0040], [144.5274, 559.0554], [154.8456, 576.6023]])
    C = camcalp(pulnix())
    Tcam = transl(1, 1, 0) @ trotx(0.5)
    P1 = C @ transl(0, 0, 4)
    P2 = C @ np.linalg.inv(Tcam) @ transl(0, 0, 4)
    pts = np.array([_triangulate(P1, P2, a, b) for a, b in zip(uv0, uvf, strict=True)])
    assert np.all(pts > -1e-3) and np.all(pts < 1 + 1e-3)
    np.testing.assert_allclose(camera(C, pts, transl(0, 0, 4)), uv0, atol=2e-4)
    np.testing.assert_allclose(camera(C, pts, transl(0, 0, 4), Tcam), uvf, atol=2e-4)


def test_visjac_p_manual_example():
    J = visjac_p([0, 0], 2, pulnix())
    expected = np.array([[-0.0000, 0, -0.0001, 5.8425, -7.6231, -0.0002],
                         [0, -0.0000, -0.0001, 6.8129, -8.8892, 0.0003]])
    assert J.shape == (2, 6)
    np.testing.assert_allclose(J / 1e11, expected, atol=0.5e-4)


# ---------------------------------------------------------------------------------------------
# camcalp / camcalp_c / camera


def test_camcalp_axes_form_equals_transform_form():
    T = transl(1, 2, 3) @ troty(0.3) @ trotx(-0.2)
    C1 = camcalp(pulnix(), T)
    C2 = camcalp(pulnix(), T[:3, 3], 2 * T[:3, 0], 5 * T[:3, 2])
    np.testing.assert_allclose(C1, C2, rtol=1e-12, atol=1e-9)
    with pytest.raises(ValueError, match="orthogonal"):
        camcalp(pulnix(), [0, 0, 0], [1, 0, 0], [1, 1, 0])


def test_thin_lens_formula():
    cp = pulnix()
    X, Y, Z = 0.3, -0.2, 2.0
    u, v = camera(camcalp(cp), [X, Y, Z])[0]
    assert u == pytest.approx(cp.u0 + cp.px * cp.f * X / (cp.f - Z), rel=1e-12)
    assert v == pytest.approx(cp.v0 + cp.py * cp.f * Y / (cp.f - Z), rel=1e-12)


def test_camcalp_c_central_formula_and_vector_form():
    cp = CameraParams(f=0.01, u0=100, v0=50, px=2e4, py=3e4)
    X, Y, Z = 0.3, -0.2, 2.0
    uv = camera(camcalp_c(cp), [X, Y, Z])[0]
    np.testing.assert_allclose(uv, [100 + 2e4 * 0.01 * X / Z, 50 + 3e4 * 0.01 * Y / Z])
    np.testing.assert_allclose(camcalp_c([0.01, 2e4, 3e4, 100, 50]), camcalp_c(cp))
    np.testing.assert_allclose(camera(camcalp_c([0.01, 2e4, 3e4]), [X, Y, Z])[0],
                               [2e4 * 0.01 * X / Z, 3e4 * 0.01 * Y / Z])
    with pytest.raises(ValueError, match="camcalp_c"):
        camcalp_c([1, 2, 3, 4])
    with pytest.raises(TypeError, match="camcalp"):
        camcalp([0.01, 2e4, 3e4, 100, 50])  # the vector form is camcalp_c's only


def test_camera_tobj_tcam_composition():
    C = camcalp(pulnix())
    p = np.array([[0.1, 0.2, 0.3], [-0.4, 0.1, 0.0]])
    Tobj = transl(0, 0, 5) @ trotz(0.3)
    Tcam = transl(0.5, 0, 0) @ troty(0.1)
    moved = (np.linalg.inv(Tcam) @ Tobj @ np.vstack([p.T, np.ones(2)]))[:3].T
    np.testing.assert_allclose(camera(C, p, Tobj, Tcam), camera(C, moved), rtol=1e-12)
    assert camera(C, np.zeros((0, 3))).shape == (0, 2)


@pytest.mark.parametrize("bad, exc", [
    (np.zeros((3, 2)), ValueError), (np.full((1, 3), np.nan), ValueError), ("abc", TypeError)])
def test_camera_bad_points(bad, exc):
    with pytest.raises(exc, match="camera"):
        camera(camcalp(pulnix()), bad)


def test_camera_bad_matrices():
    with pytest.raises(ValueError, match="'C'"):
        camera(np.eye(3), [1, 2, 3])
    with pytest.raises(ValueError, match="'Tobj'"):
        camera(camcalp(pulnix()), [1, 2, 3], np.eye(3))
    with pytest.raises(ValueError, match="'Tcam'"):
        camcalp(pulnix(), np.zeros((4, 4)))


# ---------------------------------------------------------------------------------------------
# visjac_p


def test_visjac_p_matches_finite_differences():
    # Hutchinson, Hager & Corke (1996): the point moves relative to the camera as
    # dP/dt = T + omega x P, for the velocity screw [T, omega]
    f = 800.0
    P = np.array([0.3, -0.2, 2.5])
    u, v = f * P[0] / P[2], f * P[1] / P[2]
    J = visjac_p([u, v], P[2], f)
    rng = np.random.default_rng(3)
    for _ in range(5):
        vel = rng.normal(size=6)
        dP = vel[:3] + np.cross(vel[3:], P)
        du = f * (dP[0] * P[2] - P[0] * dP[2]) / P[2] ** 2
        dv = f * (dP[1] * P[2] - P[1] * dP[2]) / P[2] ** 2
        np.testing.assert_allclose(J @ vel, [du, dv], rtol=1e-10)


def test_visjac_p_stacks_points_and_defaults():
    J = visjac_p([[1, 2], [3, 4]], [1, 2])
    assert J.shape == (4, 6)
    np.testing.assert_allclose(J[2:], visjac_p([3, 4], 2))
    np.testing.assert_allclose(visjac_p([1, 2], 1), [[1, 0, -1, -2, 2, -2], [0, 1, -2, -5, 2, 1]])
    with pytest.raises(ValueError, match="'z'"):
        visjac_p([1, 2], 0)
    with pytest.raises(ValueError, match="'z'"):
        visjac_p([[1, 2], [3, 4]], [1, 2, 3])


# ---------------------------------------------------------------------------------------------
# camcald


def _cube_data(C, n=20, seed=0, noise=0.0):
    rng = np.random.default_rng(seed)
    xyz = rng.uniform(-0.5, 0.5, (n, 3))
    uv = camera(C, xyz) + rng.normal(0, noise, (n, 2)) if noise else camera(C, xyz)
    return np.hstack([xyz, uv])


def test_camcald_recovers_camcalp_matrix():
    C0 = camcalp(pulnix(), transl(0.2, -0.1, -4) @ troty(0.1))
    C, resid = camcald(_cube_data(C0))
    np.testing.assert_allclose(C, C0 / C0[2, 3], rtol=1e-8, atol=1e-8)
    assert resid < 1e-8
    assert camcald(_cube_data(C0)).resid == resid


def test_camcald_noise_is_conditioned():
    C0 = camcalp(pulnix(), transl(0.2, -0.1, -4) @ troty(0.1))
    D = _cube_data(C0, n=60, seed=2, noise=0.1)
    C, resid = camcald(D)
    assert 0.1 < resid < 0.6  # a max over 60 points of 0.1 px noise
    test = _cube_data(C0, n=200, seed=9)  # prediction error on fresh points of the same cube
    err = np.hypot(*(camera(C, test[:, :3]) - test[:, 3:]).T)
    assert err.mean() < 0.08 and err.max() < 0.4


@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-3, 3), st.floats(-8, -3))
def test_camcald_round_trip_property(a, b, x, z):
    C0 = camcalp_c(CameraParams(8e-3, 320, 240, 1e5, 1e5), transl(x, 0.5, z) @ trotx(a) @
                   troty(b))
    C, _ = camcald(_cube_data(C0, n=12, seed=1))
    np.testing.assert_allclose(C / np.linalg.norm(C), C0 / np.linalg.norm(C0) *
                               np.sign(C0[2, 3] * C[2, 3]), atol=1e-8)


def test_camcald_errors():
    C0 = camcalp(pulnix(), transl(0, 0, -4))
    D = _cube_data(C0)
    with pytest.raises(ValueError, match="at least 6"):
        camcald(D[:5])
    planar = D.copy()
    planar[:, 2] = 0
    planar[:, 3:] = camera(C0, planar[:, :3])
    with pytest.raises(ValueError, match="coplanar"):
        camcald(planar)
    bad = D.copy()
    bad[3, 4] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        camcald(bad)
    with pytest.raises(ValueError, match="camcald"):
        camcald(D[:, :4])


# ---------------------------------------------------------------------------------------------
# invcamcal


def test_invcamcal_central_round_trip_any_scale():
    cp = CameraParams(f=8e-3, u0=320, v0=240, px=1e5, py=1.2e5)
    T = transl(1, -2, -5) @ trotz(0.4) @ trotx(0.2)
    for scale in (1.0, -3.0, 1e-4):
        Tcam, K, uv0, delta = invcamcal(scale * camcalp_c(cp, T))
        np.testing.assert_allclose(Tcam, T, atol=1e-10)
        np.testing.assert_allclose(K, [800, 960])
        np.testing.assert_allclose(uv0, [320, 240])
        assert abs(delta) < 1e-12


@given(st.floats(-3, 3), st.floats(-1.5, 1.5), st.floats(-3, 3), st.floats(0.5, 2),
       st.floats(-300, 300), st.floats(-1e3, 1e3).filter(lambda s: abs(s) > 1e-3))
def test_invcamcal_round_trip_property(a, b, c, aspect, u0, scale):
    cp = CameraParams(f=5e-3, u0=u0, v0=-u0 / 2, px=1.5e5, py=1.5e5 * aspect)
    T = transl(c, -c / 2, 2 * a) @ trotz(a) @ troty(b) @ trotx(c)
    Tcam, K, uv0, delta = invcamcal(scale * camcalp_c(cp, T))
    np.testing.assert_allclose(Tcam, T, atol=1e-9)
    np.testing.assert_allclose(K, [750, 750 * aspect], rtol=1e-9)
    np.testing.assert_allclose(uv0, [u0, -u0 / 2], atol=1e-8)
    assert abs(delta) < 1e-9


def test_invcamcal_thin_lens_centre_of_projection():
    T = transl(1, 2, -5) @ trotx(0.2) @ troty(0.3)
    r = invcamcal(camcalp(pulnix(), T))
    np.testing.assert_allclose(r.Tcam, T @ transl(0, 0, pulnix().f), atol=1e-10)
    np.testing.assert_allclose(r.K, [79.2e3 * 7.8e-3, 120.5e3 * 7.8e-3])
    C = camcalp(pulnix(), T)
    np.testing.assert_allclose(C @ np.append(r.Tcam[:3, 3], 1), 0, atol=1e-9)
    assert np.linalg.det(r.Tcam[:3, :3]) == pytest.approx(1)


def test_invcamcal_skew_gives_delta():
    # skew 50: the pixel x and y axes are no longer at right angles
    C = np.array([[800.0, 50, 320, 0], [0, 800, 240, 0], [0, 0, 1, 0]]) @ transl(0, 0, 3)
    r = invcamcal(C)
    assert r.delta == pytest.approx(50 / np.hypot(800, 50), rel=1e-9)
    np.testing.assert_allclose(r.Tcam[:3, :3] @ r.Tcam[:3, :3].T, np.eye(3), atol=1e-12)


def test_invcamcal_errors():
    with pytest.raises(ValueError, match="singular"):
        invcamcal(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="3x4"):
        invcamcal(np.eye(3))


# ---------------------------------------------------------------------------------------------
# camcalt: synthetic planar targets, an independent forward model with radial distortion


def _tsai_data(f, k1, T, noise, seed, n=9, pitch=0.02, par=(768, 640, 8e-6, 8e-6, 320, 240)):
    ncx, nfx, dx, dy, cx, cy = par
    dxp = dx * ncx / nfx
    g = (np.arange(n) - (n - 1) / 2) * pitch
    xyz = np.array([[x, y, 0.0] for x in g for y in g])
    Tw = np.linalg.inv(T)  # world -> camera
    pc = (Tw @ np.vstack([xyz.T, np.ones(len(xyz))]))[:3]
    xu, yu = f * pc[0] / pc[2], f * pc[1] / pc[2]
    ru = np.hypot(xu, yu)
    rd = ru.copy()
    for _ in range(100):  # solve rd (1 + k1 rd^2) = ru by Newton's method
        rd -= (rd * (1 + k1 * rd * rd) - ru) / (1 + 3 * k1 * rd * rd)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(ru > 0, rd / ru, 1.0)
    u = xu * s / dxp + cx
    v = yu * s / dy + cy
    rng = np.random.default_rng(seed)
    uv = np.column_stack([u, v]) + rng.normal(0, noise, (len(u), 2))
    return np.hstack([xyz, uv]), list(par)


def _lookat(c, target=(0.01, -0.02, 0), up=(0, 1, 0)):
    """Pose of a camera at ``c`` looking at ``target``."""
    c = np.asarray(c, float)
    z = np.asarray(target) - c
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, c
    return T


# oblique views (30-40 degrees) of a 0.2 m target filling most of a 640x480 image
POSES = [_lookat((0.25, 0.1, -0.4)), _lookat((-0.2, -0.25, -0.35), up=(1, 1, 0)),
         _lookat((0.05, 0.3, -0.4), up=(1, 0, 0))]


@pytest.mark.parametrize("T", POSES)
@pytest.mark.parametrize("seed", [0, 1])
def test_camcalt_recovers_f_and_k1_with_noise(T, seed):
    f, k1 = 8e-3, 4e3  # k1 r^2 reaches about 6 % in the image corners
    D, par = _tsai_data(f, k1, T, noise=0.1, seed=seed, n=11)
    Tcam, fe, k1e = camcalt(D, par)
    assert abs(fe - f) / f < 0.005
    assert abs(k1e - k1) / k1 < 0.10
    assert np.abs(Tcam[:3, 3] - T[:3, 3]).max() < 0.01
    np.testing.assert_allclose(Tcam[:3, :3], T[:3, :3], atol=0.02)


def test_camcalt_exact_data_exact_answer():
    T = POSES[0]
    D, par = _tsai_data(6e-3, -2e3, T, noise=0.0, seed=0)
    Tcam, f, k1 = camcalt(D, par)
    assert f == pytest.approx(6e-3, rel=1e-9)
    assert k1 == pytest.approx(-2e3, rel=1e-7)
    np.testing.assert_allclose(Tcam, T, atol=1e-9)


def test_camcalt_plane_at_nonzero_z_and_world_origin_on_axis():
    T = _lookat((0, 0.3, -0.4), target=(0, 0, 0))  # the world origin is on the optical axis
    D, par = _tsai_data(8e-3, 1e3, T, noise=0.0, seed=0)
    Tcam, f, k1 = camcalt(D, par)
    np.testing.assert_allclose(Tcam, T, atol=1e-9)
    D2 = D.copy()
    D2[:, 2] = 0.25
    Tcam2, f2, _ = camcalt(D2, par)
    np.testing.assert_allclose(Tcam2, transl(0, 0, 0.25) @ T, atol=1e-9)
    assert f2 == pytest.approx(f)


def test_camcalt_five_points_minimum():
    T = POSES[0]
    D, par = _tsai_data(8e-3, 0.0, T, noise=0.0, seed=0, n=3)
    D = D[[0, 2, 4, 6, 8]]  # corners and centre of a 3x3 grid
    Tcam, f, _ = camcalt(D, par)
    assert f == pytest.approx(8e-3, rel=1e-6)
    np.testing.assert_allclose(Tcam, T, atol=1e-6)


def test_camcalt_errors():
    D, par = _tsai_data(8e-3, 0.0, POSES[0], 0.0, 0)
    with pytest.raises(ValueError, match="at least 5"):
        camcalt(D[:4], par)
    bent = D.copy()
    bent[0, 2] = 0.1
    with pytest.raises(ValueError, match="constant z"):
        camcalt(bent, par)
    with pytest.raises(ValueError, match="collinear"):
        camcalt(D[:9], par)  # one row of the grid
    with pytest.raises(ValueError, match="PAR"):
        camcalt(D, par[:5])
    with pytest.raises(ValueError, match="PAR"):
        camcalt(D, [0, 1, 1, 1, 0, 0])
    fronto, _ = _tsai_data(8e-3, 0.0, transl(0.01, 0.02, -0.5), 0.0, 0)
    with pytest.raises(ValueError, match="parallel"):
        camcalt(fronto, par)


# ---------------------------------------------------------------------------------------------
# gcamera


def test_gcamera_points_then_lines_update_artists():
    h = gcamera("Pulnix", camcalp(pulnix()), [0, 511, 0, 511])
    assert h.ax.get_title() == "Pulnix"
    assert h.ax.get_ylim() == (511, 0)  # v downwards
    cube = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    uv = gcamera(h, cube, transl(0, 0, 5))
    np.testing.assert_allclose(uv, camera(h.C, cube, transl(0, 0, 5)))
    line = h.points
    np.testing.assert_allclose(line.get_xydata(), uv)
    uv2 = gcamera(h, cube, transl(0.2, 0, 5))
    assert h.points is line and len(h.ax.lines) == 1  # the same artist, redrawn
    np.testing.assert_allclose(line.get_xydata(), uv2)
    segs = np.hstack([cube[:4], cube[4:]])
    uvs = gcamera(h, segs, transl(0, 0, 5))
    assert uvs.shape == (4, 4)
    drawn = np.array(h.segments.get_segments())
    np.testing.assert_allclose(drawn.reshape(4, 4), uvs)
    assert len(h.points.get_xdata()) == 0


def test_gcamera_into_given_axes_and_errors():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    h = gcamera("cam", camcalp(pulnix()), [0, 100, 0, 50], ax=ax)
    assert h.ax is ax and h.figure is fig
    with pytest.raises(ValueError, match="columns|\\(N, 3\\)"):
        gcamera(h, np.zeros((2, 4)))
    with pytest.raises(ValueError, match="dims"):
        gcamera("x", camcalp(pulnix()), [0, 1, 2])
    with pytest.raises(ValueError, match="dims"):
        gcamera("x", camcalp(pulnix()), [5, 1, 0, 2])
    with pytest.raises(TypeError, match="gcamera"):
        gcamera(3, np.zeros((2, 3)))


# ---------------------------------------------------------------------------------------------
# the docstring examples run


