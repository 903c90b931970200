"""A smoke test of an installed mvt: the compiled kernels load and give the manual's answers.

Runs from outside the source tree against whatever mvt is installed (cibuildwheel's test
command, and tests/test_wheel.py in a fresh environment with no compiler). Needs only numpy and
pytest; the expected values come from the manual or from the definition, never from mvt.
"""

from __future__ import annotations

import importlib.machinery

import numpy as np

import mvt
from mvt import _kernels

KERNELS = ["_pnm", "_canny", "_sepconv", "_mono", "_sobel", "_laplace", "_hough", "_harris",
           "_kmeans", "_match", "_morph", "_rank", "_rect", "_colour", "_label", "_regions",
           "_moments"]


def test_every_kernel_is_compiled():
    assert mvt.BACKEND == "pythran"
    for name in KERNELS:
        path = _kernels.load(name).__file__
        assert path.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES)), (name, path)


def test_blob_centroids_of_the_manuals_dots():
    # the manual: testpattern('dots', 256, 50, 10) has its first blob at x: 25, y: 25 (1-based)
    im = mvt.testpattern("dots", 256, 50, 10)
    blobs = mvt.iblobs(im)
    assert (blobs[1].x, blobs[1].y) == (24.0, 24.0)
    assert blobs[1].area == np.count_nonzero(im[:50, :50])  # the first dot, counted directly


def test_labels_of_a_checkerboard_corner():
    im = np.array([[1, 0], [0, 1]])
    assert mvt.ilabel(im, 4).maxlabel == 4
    assert mvt.ilabel(im, 8).maxlabel == 2


def test_morphology_and_rank_select_existing_values():
    rng = np.random.default_rng(0)
    im = rng.integers(0, 256, (40, 50), dtype=np.uint8)
    se = np.ones((3, 3))
    padded = np.pad(im, 1, mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, (3, 3))
    np.testing.assert_array_equal(mvt.imorph(im, se, "min"), windows.min(axis=(2, 3)))
    np.testing.assert_array_equal(mvt.irank(im, 5, se), np.median(windows, axis=(2, 3)))


def test_smoothing_a_constant_keeps_it():
    out = mvt.ismooth(np.full((30, 30), 7, np.uint8), 2)
    assert out.dtype == np.float64
    # away from the zero-padded border (the kernel's half-width is ceil(2 sigma) = 4)
    np.testing.assert_allclose(out[4:-4, 4:-4], 7.0, rtol=1e-12)
    assert out[0, 0] < 7.0


def test_sobel_of_a_ramp_is_its_slope():
    x = np.tile(np.arange(20.0), (20, 1))
    gx, gy = mvt.isobel(x, gradients=True)
    # the Sobel kernel sums (1, 2, 1) x (-1, 0, 1): 8 per unit of slope, signed by convention
    np.testing.assert_allclose(np.abs(gx[2:-2, 2:-2]), 8.0)
    np.testing.assert_allclose(gy[2:-2, 2:-2], 0.0, atol=1e-12)


def test_hough_finds_a_vertical_line():
    im = np.zeros((64, 64))
    im[:, 20] = 1
    peaks = mvt.houghpeaks(mvt.ihough(im), 1)
    assert peaks.shape[0] == 1
