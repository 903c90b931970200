"""Labelling, blobs and k-means at 2048x2048 against OpenCV, SciPy and scikit-image.

Inputs: the 2048x2048 camera picture thresholded (binary, thousands of regions: the added noise
breaks the edges into many small regions) and quantised to 3 levels. mvt labels every region,
background included, and computes which region encloses which (``parents``); OpenCV and SciPy
label the non-zero pixels only, so they do a little less.
"""

from __future__ import annotations

import numpy as np
import pytest

import mvt
from benchmarks.common import bench

cv2 = pytest.importorskip("cv2")
ndimage = pytest.importorskip("scipy.ndimage")
measure = pytest.importorskip("skimage.measure")


@pytest.fixture(scope="session")
def binary2048(camera2048):
    return (camera2048 > 110).astype(np.uint8)


@pytest.fixture(scope="session")
def levels2048(camera2048):
    return (camera2048 // 86).astype(np.uint8)


def slow(benchmark, group, lib, func, *args, rounds=3):
    """Few rounds, for references that take seconds."""
    benchmark.group = group
    benchmark.extra_info["lib"] = lib
    return benchmark.pedantic(func, args=args, rounds=rounds, iterations=1)


# --- ilabel ----------------------------------------------------------------------------------

G1 = "ilabel 2048 binary"


def test_ilabel_binary_mvt(benchmark, binary2048):
    out = bench(benchmark, G1, "mvt", mvt.ilabel, binary2048)
    benchmark.extra_info["regions"] = out.maxlabel


def test_ilabel_binary_cv2(benchmark, binary2048):
    bench(benchmark, G1, "cv2", cv2.connectedComponents, binary2048, connectivity=4)


def test_ilabel_binary_cv2_1t(benchmark, binary2048):
    bench(benchmark, G1, "cv2-1t", cv2.connectedComponents, binary2048, connectivity=4)


def test_ilabel_binary_scipy(benchmark, binary2048):
    bench(benchmark, G1, "scipy", ndimage.label, binary2048)


def test_ilabel_binary_skimage(benchmark, binary2048):
    bench(benchmark, G1, "skimage", measure.label, binary2048, background=-1, connectivity=1)


G2 = "ilabel 2048 3-level"


def test_ilabel_levels_mvt(benchmark, levels2048):
    bench(benchmark, G2, "mvt", mvt.ilabel, levels2048)


def test_ilabel_levels_scipy(benchmark, levels2048):
    # one ndimage.label per level: the same regions as mvt
    bench(benchmark, G2, "scipy", lambda im: [ndimage.label(im == v) for v in range(3)],
          levels2048)


def test_ilabel_levels_skimage(benchmark, levels2048):
    bench(benchmark, G2, "skimage", measure.label, levels2048, background=-1, connectivity=1)


# --- iblobs ----------------------------------------------------------------------------------

G3 = "iblobs 2048 binary"


def test_iblobs_mvt(benchmark, binary2048):
    bench(benchmark, G3, "mvt", mvt.iblobs, binary2048)


def test_iblobs_cv2(benchmark, binary2048):
    bench(benchmark, G3, "cv2", cv2.connectedComponentsWithStats, binary2048, connectivity=4)


def test_iblobs_cv2_1t(benchmark, binary2048):
    bench(benchmark, G3, "cv2-1t", cv2.connectedComponentsWithStats, binary2048,
          connectivity=4)


def test_iblobs_skimage(benchmark, binary2048):
    def regionprops(im):
        lab = measure.label(im, background=-1, connectivity=1)
        return [(p.area, p.centroid, p.orientation, p.axis_major_length, p.bbox)
                for p in measure.regionprops(lab)]

    slow(benchmark, G3, "skimage", regionprops, binary2048, rounds=2)


# --- kmeans ----------------------------------------------------------------------------------

G4 = "kmeans 2048 uint8 k=4"


def test_kmeans_mvt(benchmark, camera2048):
    bench(benchmark, G4, "mvt", mvt.kmeans, camera2048, 4)


def test_kmeans_cv2(benchmark, camera2048):
    data = camera2048.reshape(-1, 1).astype(np.float32)
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 100, 1e-3)
    slow(benchmark, G4, "cv2", cv2.kmeans, data, 4, None, crit, 1, cv2.KMEANS_PP_CENTERS)


def test_kmeans_scipy(benchmark, camera2048):
    from scipy.cluster.vq import kmeans2

    data = camera2048.reshape(-1, 1).astype(np.float64)
    start = np.linspace(data.min(), data.max(), 4)[:, None]
    slow(benchmark, G4, "scipy", kmeans2, data, start, 30, 1e-5, "matrix", rounds=2)
