"""Two-view geometry: homography, homtrans, invhomog, fmatrix, frefine, epidist, epiline."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mvt import (
    camcalp,
    camera,
    epidist,
    epiline,
    fmatrix,
    frefine,
    homography,
    homtrans,
    invhomog,
    pulnix,
    transl,
    trotx,
    troty,
    trotz,
)

METHODS = ["lsq", "svd", "pinv", "eig"]

HOMTEST_POINTS = [[0, 0.3, 0], [-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]


def homtest():
    C = camcalp(pulnix())
    uv0 = camera(C, HOMTEST_POINTS, transl(0, 0, 8))
    uvf = camera(C, HOMTEST_POINTS, transl(0, 0, 8), transl(2, 1, 0) @ trotx(0.5))
    return uv0, uvf


# ---------------------------------------------------------------------------------------------
# homography


@pytest.mark.parametrize("how", METHODS)
def test_homography_manual_example(how):
    uv0, uvf = homtest()
    H = homography(uv0, uvf, how)
    expected = np.array([[0.9573, -0.1338, -136.3047], [-0.0000, 0.7376, 366.5758],
                         [-0.0000, -0.0005, 1.0000]])
    np.testing.assert_allclose(H, expected, atol=0.5e-4)
    # the manual's back substitution: homtrans(H, uv0) - uvf is ~1e-10
    assert np.abs(homtrans(H, uv0) - uvf).max() < 1e-9


def test_homography_default_is_lsq():
    uv0, uvf = homtest()
    np.testing.assert_array_equal(homography(uv0, uvf), homography(uv0, uvf, "lsq"))


def _random_homography(rng):
    H = np.eye(3) + rng.normal(0, 0.1, (3, 3))
    H[2, :2] = rng.normal(0, 1e-4, 2)
    H[:2, 2] = rng.normal(0, 20, 2)
    return H / H[2, 2]


@pytest.mark.parametrize("how", METHODS)
def test_homography_noise_close_to_truth(how):
    rng = np.random.default_rng(5)
    H0 = _random_homography(rng)
    P = rng.uniform(0, 640, (50, 2))
    Q = homtrans(H0, P) + rng.normal(0, 0.3, (50, 2))
    H = homography(P, Q, how)
    test = rng.uniform(0, 640, (100, 2))
    assert np.abs(homtrans(H, test) - homtrans(H0, test)).max() < 0.5


finite = st.floats(-300, 300, allow_nan=False)


@given(arrays(np.float64, (6, 2), elements=finite), st.integers(0, 10_000))
def test_homtrans_inverse_round_trip(p, seed):
    H = _random_homography(np.random.default_rng(seed))
    back = homtrans(np.linalg.inv(H), homtrans(H, p))
    w = p @ H[2, :2] + H[2, 2]
    ok = np.abs(w) > 1e-3  # points mapped (nearly) to infinity cannot come back
    np.testing.assert_allclose(back[ok], p[ok], atol=1e-6 * (1 + np.abs(p[ok]).max()))


def test_homtrans_homogeneous_and_infinity():
    H = np.diag([2.0, 3.0, 1.0])
    np.testing.assert_allclose(homtrans(H, [[1, 1, 1], [2, 2, 2]]), [[2, 3], [2, 3]])
    out = homtrans(H, [[1, 1, 0]])
    assert not np.all(np.isfinite(out))
    with pytest.raises(ValueError, match="homtrans"):
        homtrans(np.eye(4), [[1, 2]])
    with pytest.raises(ValueError, match="homtrans"):
        homtrans(H, [[1, 2, 3, 4]])


def test_homography_errors():
    uv0, uvf = homtest()
    with pytest.raises(ValueError, match="at least 4"):
        homography(uv0[:3], uvf[:3])
    with pytest.raises(ValueError, match="same number"):
        homography(uv0, uvf[:4])
    line = np.column_stack([np.arange(6.0), 2 * np.arange(6.0)])
    with pytest.raises(ValueError, match="collinear"):
        homography(line, line + 1)
    three_on_a_line = np.array([[0.0, 0], [1, 1], [2, 2], [0, 5]])
    with pytest.raises(ValueError, match="degenerate"):
        homography(three_on_a_line, three_on_a_line * 2)
    bad = uv0.copy()
    bad[1, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        homography(bad, uvf)
    with pytest.raises(ValueError, match="'how'"):
        homography(uv0, uvf, "magic")
    with pytest.raises(ValueError, match="'how2'"):
        homography(uv0, uvf, "ransac", 10, 1.0, "ransac")
    with pytest.raises(ValueError, match="'thresh'"):
        homography(uv0, uvf, "ransac", 10, -1.0)


@pytest.mark.parametrize("func", [homography, fmatrix])
@pytest.mark.parametrize("how", ["lsq", "ransac"])
def test_point_sets_that_are_not_arrays_name_the_argument(func, how):
    # the kernel fast paths look at shapes only after taking the arrays as usable (a fuzz
    # case: homography(None, None) raised AttributeError)
    uv0, uvf = homtest()
    for pa, pb, name in [(None, None, "Pa"), (uv0, None, "Pb"), ([[0, 0]] * 8, 3.0, "Pb"),
                         (uv0[:, 0], uvf, "Pa")]:
        with pytest.raises((TypeError, ValueError), match=f"{func.__name__}: .*'{name}'"):
            func(pa, pb, how)


def _outlier_set(rng, n=100, frac=0.2):
    H0 = _random_homography(rng)
    P = rng.uniform(0, 640, (n, 2))
    Q = homtrans(H0, P) + rng.normal(0, 0.2, (n, 2))
    bad = rng.permutation(n)[: int(frac * n)]
    Q[bad] += rng.uniform(30, 100, (len(bad), 2)) * rng.choice([-1, 1], (len(bad), 2))
    truth = np.ones(n, bool)
    truth[bad] = False
    return H0, P, Q, truth


@pytest.mark.parametrize("how2", METHODS)
def test_homography_ransac_rejects_outliers(how2):
    H0, P, Q, truth = _outlier_set(np.random.default_rng(11))
    H, inliers = homography(P, Q, "ransac", 1000, 1.5, how2, rng=1)
    np.testing.assert_array_equal(inliers, truth)
    test = np.random.default_rng(0).uniform(0, 640, (50, 2))
    assert np.abs(homtrans(H, test) - homtrans(H0, test)).max() < 0.3
    assert homography(P, Q, "ransac", rng=1).inliers.dtype == bool


def test_homography_ransac_reproducible_with_seed():
    _, P, Q, _ = _outlier_set(np.random.default_rng(12), frac=0.4)
    a = homography(P, Q, "ransac", 30, 1.0, rng=7)
    b = homography(P, Q, "ransac", 30, 1.0, rng=np.random.default_rng(7))
    np.testing.assert_array_equal(a.M, b.M)
    np.testing.assert_array_equal(a.inliers, b.inliers)


def test_homography_ransac_no_consensus():
    rng = np.random.default_rng(3)
    P, Q = rng.uniform(0, 100, (20, 2)), rng.uniform(0, 100, (20, 2))
    with pytest.raises(ValueError, match="consensus"):
        homography(P, Q, "ransac", 50, 1e-6, rng=0)


# ---------------------------------------------------------------------------------------------
# invhomog


def _plane_homography(R, t, n, d):
    return R + np.outer(t, n) / d


def _check_solutions(s, A):
    for r in s:
        np.testing.assert_allclose(r.R @ r.R.T, np.eye(3), atol=1e-9)
        assert np.linalg.det(r.R) == pytest.approx(1)
        if np.all(np.isfinite(r.n)):
            assert np.linalg.norm(r.n) == pytest.approx(1)
            np.testing.assert_allclose(r.d * r.R + np.outer(r.t, r.n), A, atol=1e-9)
        else:
            np.testing.assert_allclose(r.d * r.R, A, atol=1e-9)


def _contains(s, R, t_over_d, n):
    return any(np.allclose(r.R, R, atol=1e-7) and np.allclose(r.n, n, atol=1e-7)
               and np.allclose(r.t / r.d, t_over_d, atol=1e-7) for r in s)


@pytest.mark.parametrize("seed", range(5))
def test_invhomog_general_eight_solutions_include_truth(seed):
    rng = np.random.default_rng(seed)
    R = (trotx(rng.normal(0, 0.3)) @ troty(rng.normal(0, 0.3)) @ trotz(rng.normal(0, 0.3)))[:3, :3]
    t = rng.normal(0, 0.5, 3)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    d = rng.uniform(1, 5)
    A = 2.5 * _plane_homography(R, t, n, d)  # any scale
    s = invhomog(A)
    assert len(s) == 8
    _check_solutions(s, A)
    assert _contains(s, R, t / d, n)


def test_invhomog_two_equal_singular_values():
    # translation along the plane normal: H = I + t n^T / d with t parallel to n
    n = np.array([0.0, 0.0, 1.0])
    A = _plane_homography(np.eye(3), 0.3 * n, n, 2.0)
    s = invhomog(A)
    assert len(s) == 4
    _check_solutions(s, A)
    assert _contains(s, np.eye(3), 0.3 * n / 2.0, n)


def test_invhomog_pure_rotation():
    R = (trotx(0.2) @ troty(-0.1))[:3, :3]
    s = invhomog(3 * R)
    assert len(s) == 1
    np.testing.assert_allclose(s[0].R, R, atol=1e-12)
    np.testing.assert_array_equal(s[0].t, 0)
    assert np.all(np.isnan(s[0].n)) and s[0].d == pytest.approx(3)


def test_invhomog_point_on_plane_selects_physical_solutions():
    R = (trotx(0.1) @ troty(0.2))[:3, :3]
    t = np.array([0.3, -0.1, 0.05])
    n = np.array([0.1, -0.2, 1.0])
    n /= np.linalg.norm(n)
    d = 3.0
    A = _plane_homography(R, t, n, d)
    X = np.array([0.2, 0.1, 0.0])
    X[2] = (d - n[:2] @ X[:2]) / n[2]  # a point of the plane, in front of camera 1
    m = X[:2] / X[2]
    kept = invhomog(A, m)
    assert 0 < len(kept) < 8
    assert _contains(kept, R, t / d, n)
    assert all(r.n @ np.append(m, 1) / r.d > 0 for r in kept)


def test_invhomog_errors():
    with pytest.raises(ValueError, match="singular"):
        invhomog(np.diag([1.0, 1.0, 0.0]))
    with pytest.raises(ValueError, match="NaN"):
        invhomog(np.full((3, 3), np.nan))


# ---------------------------------------------------------------------------------------------
# fundamental matrix


def _skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def fmtest(n=20, seed=0):
    """The manual's fmtest set-up (random points in a 1 m cube 4 m in front of a Pulnix camera,
    camera moved by transl(1, 1, 0) * rotx(0.5)), with more points, and the true F."""
    points = np.random.default_rng(seed).random((n, 3))
    C = camcalp(pulnix())
    Tobj, Tcam = transl(0, 0, 4), transl(1, 1, 0) @ trotx(0.5)
    uv0 = camera(C, points, Tobj)
    uvf = camera(C, points, Tobj, Tcam)
    P1, P2 = C @ Tobj, C @ np.linalg.inv(Tcam) @ Tobj
    centre = np.linalg.svd(P1)[2][-1]  # camera 1's centre, P1 @ centre = 0
    F = _skew(P2 @ centre) @ P2 @ np.linalg.pinv(P1)
    return uv0, uvf, F / F[2, 2]


@pytest.mark.parametrize("how", METHODS)
def test_fmatrix_fmtest_exact(how):
    uv0, uvf, Ftrue = fmtest()
    F = fmatrix(uv0, uvf, how)
    np.testing.assert_allclose(F, Ftrue, rtol=1e-6, atol=1e-12)
    assert np.abs(np.diag(epidist(F, uv0, uvf))).max() < 1e-7
    s = np.linalg.svd(F, compute_uv=False)
    assert s[2] < 1e-12 * s[0]  # rank 2
    assert F[2, 2] == 1


def test_fmatrix_needs_eight_points():
    # the manual's fmtest used 6 points, for which F is not unique
    uv0, uvf, _ = fmtest(n=6)
    with pytest.raises(ValueError, match="at least 8"):
        fmatrix(uv0, uvf)


def test_fmatrix_rectified_stereo_f33_zero():
    # horizontal stereo: F ~ [[0,0,0],[0,0,-1],[0,1,0]], F[2,2] = 0 exactly
    rng = np.random.default_rng(2)
    X = rng.uniform(-1, 1, (30, 3)) + [0, 0, 5]
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    a = (K @ X.T).T
    b = (K @ (X - [0.2, 0, 0]).T).T
    pa, pb = a[:, :2] / a[:, 2:], b[:, :2] / b[:, 2:]
    for how in METHODS:
        F = fmatrix(pa, pb, how)
        assert np.abs(np.diag(epidist(F, pa, pb))).max() < 1e-8
        expected = np.array([[0, 0, 0], [0, 0, -1], [0, 1, 0]]) / np.sqrt(2)
        np.testing.assert_allclose(F * np.sign(F[2, 1]), expected, atol=1e-9)


def test_fmatrix_errors():
    uv0, uvf, _ = fmtest()
    with pytest.raises(ValueError, match="same number"):
        fmatrix(uv0, uvf[:10])
    bad = uv0.copy()
    bad[0, 0] = np.inf
    with pytest.raises(ValueError, match="NaN or infinite"):
        fmatrix(bad, uvf)
    line = np.column_stack([np.arange(10.0), np.arange(10.0)])
    with pytest.raises(ValueError, match="collinear"):
        fmatrix(line, uvf[:10])


def test_fmatrix_ransac_rejects_outliers():
    uv0, uvf, Ftrue = fmtest(n=60, seed=4)
    rng = np.random.default_rng(0)
    uvf = uvf + rng.normal(0, 0.1, uvf.shape)
    bad = rng.permutation(60)[:12]
    uvf[bad] += rng.uniform(20, 60, (12, 2)) * rng.choice([-1, 1], (12, 2))
    truth = np.ones(60, bool)
    truth[bad] = False
    F, inliers = fmatrix(uv0, uvf, "ransac", 2000, 1.0, "eig", rng=3)
    # an outlier that happens to lie near its epipolar line is consistent, and kept
    d_true = np.abs(np.diag(epidist(Ftrue, uv0, uvf)))
    np.testing.assert_array_equal(inliers, d_true < 1.0)
    assert inliers[truth].all()
    assert np.abs(np.diag(epidist(F, uv0, uvf)))[truth].max() < 1.0


# ---------------------------------------------------------------------------------------------
# frefine


def test_frefine_fmtest_determinant_zero():
    uv0, uvf, _ = fmtest(n=12, seed=1)
    F = fmatrix(uv0, uvf)
    Fr = frefine(F, uv0, uvf)
    s = np.linalg.svd(Fr, compute_uv=False)
    assert s[2] < 1e-12 * s[0]
    assert Fr[2, 2] == 1
    assert np.abs(np.diag(epidist(Fr, uv0, uvf))).max() < 1e-6


def test_frefine_reduces_geometric_error_of_rank3_start():
    uv0, uvf, Ftrue = fmtest(n=40, seed=2)
    rng = np.random.default_rng(8)
    noisy = uvf + rng.normal(0, 1.0, uvf.shape)
    F0 = Ftrue + rng.normal(0, 1e-3, (3, 3)) * np.abs(Ftrue).max()  # rank 3, perturbed
    Fr = frefine(F0, uv0, noisy)
    assert np.linalg.svd(Fr, compute_uv=False)[2] < 1e-12 * np.abs(Fr).max()

    def rms(F):
        return np.sqrt(np.mean(np.diag(epidist(F, uv0, noisy)) ** 2))

    assert rms(Fr) < rms(F0)
    assert rms(Fr) <= rms(fmatrix(uv0, noisy)) * 1.001


def test_frefine_errors():
    uv0, uvf, F = fmtest()
    with pytest.raises(ValueError, match="rank"):
        frefine(np.outer([1, 2, 3], [1, 0, 1]), uv0, uvf)
    with pytest.raises(ValueError, match="at least 8"):
        frefine(F, uv0[:5], uvf[:5])


# ---------------------------------------------------------------------------------------------
# epidist / epiline


def test_epidist_signed_n_by_m():
    F = np.array([[0.0, 0, 0], [0, 0, -1], [0, 1, 0]])  # epipolar lines are rows y = ya
    pa = np.array([[1.0, 2], [5, 10], [0, -3]])
    pb = np.array([[7.0, 4], [1, 2]])
    d = epidist(F, pa, pb)
    assert d.shape == (3, 2)
    # line of pa_i: y - ya_i = 0 up to sign; l = F pa = (0, -1, ya) -> d = (-yb + ya)
    np.testing.assert_allclose(d, pa[:, 1:2] - pb[:, 1][None, :])


def test_epidist_general_formula():
    uv0, uvf, F = fmtest(n=5)
    d = epidist(F, uv0, uvf[::-1])
    for i in range(5):
        a, b, c = F @ np.append(uv0[i], 1)
        for j, (x, y) in enumerate(uvf[::-1]):
            assert d[i, j] == pytest.approx((a * x + b * y + c) / np.hypot(a, b), rel=1e-12)


def test_epiline_draws_on_current_axes():
    import matplotlib.pyplot as plt

    uv0, uvf, F = fmtest(n=10)
    fig, ax = plt.subplots()
    ax.plot(uvf[:, 0], uvf[:, 1], "*")
    ax.set_xlim(0, 600)
    ax.set_ylim(800, 0)
    h = epiline(F, uv0)
    assert len(h) == 10 and all(line.axes is ax for line in h)
    assert ax.get_xlim() == (0, 600)
    for line, p in zip(h, uvf, strict=True):
        (x1, x2), (y1, y2) = line.get_xdata(), line.get_ydata()
        # the corresponding point lies on the drawn line
        dist = abs((x2 - x1) * (y1 - p[1]) - (x1 - p[0]) * (y2 - y1)) / np.hypot(x2 - x1, y2 - y1)
        assert dist < 1e-6
    from matplotlib.colors import same_color

    assert same_color(h[0].get_color(), "r")
    h2 = epiline(F, uv0[:2], "g--")
    assert h2[0].get_linestyle() == "--"


def test_epiline_vertical_lines():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    F = np.array([[0.0, 0, -1], [0, 0, 0], [1, 0, 0]])  # lines x = xa
    (h,) = epiline(F, [[3, 4]], ax=ax)
    np.testing.assert_allclose(h.get_xdata(), [3, 3])
    np.testing.assert_allclose(h.get_ydata(), [0, 10])


# ---------------------------------------------------------------------------------------------
# the docstring examples run




# -- the _colour.homtrans kernel (issue 27) --------------------------------------------------
def _homtrans_elementwise(H, pts):
    # the NumPy arithmetic homtrans had before the kernel, each sum left to right
    x, y = pts[:, 0], pts[:, 1]
    w = pts[:, 2] if pts.shape[1] == 3 else 1.0
    out = np.empty((pts.shape[0], 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        s = H[2, 0] * x + H[2, 1] * y + H[2, 2] * w
        out[:, 0] = (H[0, 0] * x + H[0, 1] * y + H[0, 2] * w) / s
        out[:, 1] = (H[1, 0] * x + H[1, 1] * y + H[1, 2] * w) / s
    return out


@pytest.mark.parametrize("ncols", [2, 3])
def test_homtrans_kernel_backends_are_the_elementwise_formula_bit_for_bit(backend, ncols):
    from mvt._kernels import load

    rng = np.random.default_rng(27)
    H = rng.normal(size=(3, 3))
    p = rng.normal(size=(301, ncols)) * 100
    p[:3] = 0.0                      # with H[2] = 0 below: 0/0 and x/0
    for M in (H, np.vstack([H[:2], np.zeros(3)])):
        ref = _homtrans_elementwise(M, p)
        out = np.full((len(p), 2), 7.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            load("_colour", backend).homtrans(p, M, out)
        np.testing.assert_array_equal(out, ref)
        np.testing.assert_array_equal(np.signbit(out), np.signbit(ref))
    np.testing.assert_array_equal(homtrans(H, p), _homtrans_elementwise(H, p))
    # lists, float32 and non-contiguous views take the checked path, with the same values
    view = np.asfortranarray(p)[::2]
    np.testing.assert_array_equal(homtrans(H, view), _homtrans_elementwise(H, view))
    np.testing.assert_array_equal(homtrans(H, p[:5].tolist()), _homtrans_elementwise(H, p[:5]))
    bad = p.copy()
    bad[4, 1] = np.nan
    with pytest.raises(ValueError, match="homtrans: argument 'p' contains NaN"):
        homtrans(H, bad)
