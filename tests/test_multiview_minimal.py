"""The faster forms of issue 27 in homography and fmatrix: the 4-point homography in closed form
(RANSAC's hypotheses), fmatrix 'eig' on the normal matrix, both against the general solvers."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import mvt

hm = importlib.import_module("mvt.multiview.homography")
fm = importlib.import_module("mvt.multiview.fundamental")
_estimate = importlib.import_module("mvt.multiview._estimate")

METHODS = ["lsq", "svd", "pinv", "eig"]


def _random_homography(rng):
    H = np.eye(3) + rng.normal(0, 0.1, (3, 3))
    H[2, :2] = rng.normal(0, 1e-4, 2)
    H[:2, 2] = rng.normal(0, 20, 2)
    return H / H[2, 2]


def test_four_points_are_mapped_exactly_by_every_method():
    rng = np.random.default_rng(3)
    for _ in range(50):
        H0 = _random_homography(rng)
        P = rng.uniform(0, 640, (4, 2))
        Q = mvt.homtrans(H0, P)
        models = [mvt.homography(P, Q, how) for how in METHODS]
        for H in models:
            assert np.abs(mvt.homtrans(H, P) - Q).max() < 1e-8
            np.testing.assert_allclose(H, H0, rtol=1e-8, atol=1e-10)
            assert H[2, 2] == 1.0
            np.testing.assert_array_equal(H, models[0])  # one closed form for all


def test_four_points_agree_with_the_linear_solver_on_five():
    # a fifth point on the same homography leaves the (exact) solution where it was
    rng = np.random.default_rng(4)
    H0 = _random_homography(rng)
    P = rng.uniform(0, 640, (5, 2))
    Q = mvt.homtrans(H0, P)
    np.testing.assert_allclose(mvt.homography(P[:4], Q[:4]), mvt.homography(P, Q),
                               rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("which", ["Pa", "Pb"])
def test_four_points_with_three_on_a_line_in_either_image(which):
    good = np.array([[10.0, 20], [300, 40], [200, 350], [40, 300]])
    line = np.array([[0.0, 0], [100, 50], [200, 100], [50, 400]])
    Pa, Pb = (line, good) if which == "Pa" else (good, line)
    with pytest.raises(ValueError, match="degenerate"):
        mvt.homography(Pa, Pb)
    # nearly on a line (an area ratio of 1e-12): rejected too, as RANSAC rejects the sample
    near = line.copy()
    near[1, 1] += 1e-10
    with pytest.raises(ValueError, match="degenerate"):
        mvt.homography(*((near, good) if which == "Pa" else (good, near)))
    # well off the line: a homography
    near[1, 1] += 30.0
    H = mvt.homography(*((near, good) if which == "Pa" else (good, near)))
    src, dst = (near, good) if which == "Pa" else (good, near)
    assert np.abs(mvt.homtrans(H, src) - dst).max() < 1e-8


def test_batched_four_point_fits_mask_the_degenerate_samples():
    rng = np.random.default_rng(5)
    P = rng.uniform(0, 640, (8, 4, 2))
    Q = rng.uniform(0, 640, (8, 4, 2))
    P[2, :3] = [[0, 0], [1, 1], [2, 2]]   # three on a line in the first image
    Q[5, 1:] = [[5, 5], [5, 5], [6, 9]]   # a repeated point in the second
    H, ok = hm._fit_batch(P, Q, "lsq")
    np.testing.assert_array_equal(ok, [True, True, False, True, True, False, True, True])
    for j in np.flatnonzero(ok):
        assert np.abs(mvt.homtrans(H[j], P[j]) - Q[j]).max() < 1e-7


def _fmatrix_set(seed, n, noise):
    rng = np.random.default_rng(seed)
    C = mvt.camcalp(mvt.pulnix())
    X = rng.random((n, 3))
    uv0 = mvt.camera(C, X, mvt.transl(0, 0, 4))
    uvf = mvt.camera(C, X, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
    return uv0, uvf + rng.normal(0, noise, uvf.shape)


def _svd_eig(pa, pb):
    """fmatrix 'eig' by the SVD of the design matrix's triangular factor (normal=False)."""
    _, _, q, ca, cb = _estimate.conditioned_pair("fmatrix", pa, pb, 8)
    f = _estimate.solve(fm._design(q), "eig", "fmatrix", "fundamental matrix")
    F = _estimate.similarity(*cb).T @ fm._rank2(f.reshape(3, 3)) @ _estimate.similarity(*ca)
    return _estimate.scale_unit33(F)


@pytest.mark.parametrize("seed, n, noise", [(0, 1000, 0.3), (1, 20, 0.0), (2, 50, 1.0),
                                            (3, 10, 0.5)])
def test_fmatrix_eig_on_the_normal_matrix_is_the_svd_solution(seed, n, noise):
    pa, pb = _fmatrix_set(seed, n, noise)
    F = mvt.fmatrix(pa, pb, "eig")
    np.testing.assert_allclose(F, _svd_eig(pa, pb), rtol=0, atol=1e-12 * np.abs(F).max())


def test_fmatrix_eig_takes_the_svd_where_the_eigenvalues_are_close():
    # a planar scene: F is not determined, the two smallest eigenvalues of AᵀA nearly meet,
    # and the normal matrix gives way to the SVD (which then decides, bit for bit)
    rng = np.random.default_rng(6)
    C = mvt.camcalp(mvt.pulnix())
    X = np.column_stack([rng.random((40, 2)), np.full(40, 0.5)])
    X[:, 2] += 1e-3 * rng.random(40)  # nearly planar
    pa = mvt.camera(C, X, mvt.transl(0, 0, 4))
    pb = mvt.camera(C, X, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
    _, _, q, _, _ = _estimate.conditioned_pair("fmatrix", pa, pb, 8)
    A = fm._design(q)
    w = np.linalg.eigvalsh(A.T @ A)
    assert w[1] - w[0] <= 1e-4 * w[8]  # the case under test
    np.testing.assert_array_equal(mvt.fmatrix(pa, pb, "eig"), _svd_eig(pa, pb))
