"""Two-view geometry beside single-threaded OpenCV: homography and fundamental-matrix estimation
(linear and RANSAC) and homtrans. mvt solves each fit on the 9x9 triangular factor of its design
matrix (NumPy/LAPACK; fmatrix 'eig' on the 9x9 normal matrix), the conditioning and the design
matrix built by one kernel call (_mv); RANSAC fits its 4-point hypotheses in closed form and
scores them in blocks of up to 64 (kernel calls around stacked LAPACK calls, the same samples
and results as one at a time), homtrans is a kernel.
Like for like, OpenCV does more: findHomography refines the linear fit by Levenberg-Marquardt on
the transfer error (method 0 and RANSAC), which mvt's homography does not; fmatrix computes the
largest epipolar distance for its log message only when INFO logging is on."""

from __future__ import annotations

import numpy as np
import pytest

import mvt
from benchmarks.common import bench

cv2 = pytest.importorskip("cv2")


def _homography_data(rng, n, outliers=0.0):
    H = np.array([[0.9, -0.1, 30], [0.05, 1.1, -20], [1e-4, -2e-4, 1]])
    P = rng.uniform(0, 640, (n, 2))
    Q = mvt.homtrans(H, P) + rng.normal(0, 0.3, (n, 2))
    k = int(outliers * n)
    Q[:k] += rng.uniform(20, 80, (k, 2))
    return P, Q


def _fmatrix_data(rng, n):
    points = rng.random((n, 3))
    C = mvt.camcalp(mvt.pulnix())
    uv0 = mvt.camera(C, points, mvt.transl(0, 0, 4))
    uvf = mvt.camera(C, points, mvt.transl(0, 0, 4), mvt.transl(1, 1, 0) @ mvt.trotx(0.5))
    return uv0, uvf + rng.normal(0, 0.3, uvf.shape)


@pytest.fixture(scope="module")
def h1000(rng):
    return _homography_data(rng, 1000)


@pytest.fixture(scope="module")
def h500_outliers(rng):
    return _homography_data(rng, 500, outliers=0.3)


@pytest.fixture(scope="module")
def f1000(rng):
    return _fmatrix_data(rng, 1000)


G_H = "homography 1000 points (linear)"


def test_homography_mvt(benchmark, h1000):
    bench(benchmark, G_H, "mvt", mvt.homography, *h1000)


def test_homography_cv2(benchmark, h1000):
    bench(benchmark, G_H, "cv2-1t", cv2.findHomography, *h1000, 0)


G_HR = "homography ransac 500 points 30% outliers"


def test_homography_ransac_mvt(benchmark, h500_outliers):
    bench(benchmark, G_HR, "mvt", mvt.homography, *h500_outliers, "ransac", 2000, 2.0, rng=0)


def test_homography_ransac_cv2(benchmark, h500_outliers):
    bench(benchmark, G_HR, "cv2-1t", cv2.findHomography, *h500_outliers, cv2.RANSAC, 2.0)


G_F = "fmatrix 1000 points (8-point)"


def test_fmatrix_mvt(benchmark, f1000):
    bench(benchmark, G_F, "mvt", mvt.fmatrix, *f1000, "eig")


def test_fmatrix_cv2(benchmark, f1000):
    bench(benchmark, G_F, "cv2-1t", cv2.findFundamentalMat, *f1000, cv2.FM_8POINT)


G_T = "homtrans 100000 points"


@pytest.fixture(scope="module")
def p1e5(rng):
    return rng.uniform(0, 640, (100_000, 2))


def test_homtrans_mvt(benchmark, h1000, p1e5):
    H = mvt.homography(*h1000)
    bench(benchmark, G_T, "mvt", mvt.homtrans, H, p1e5)


def test_homtrans_cv2(benchmark, h1000, p1e5):
    H = mvt.homography(*h1000)
    bench(benchmark, G_T, "cv2-1t", cv2.perspectiveTransform, p1e5[None], H)

