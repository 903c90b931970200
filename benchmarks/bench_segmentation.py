"""Labelling, blobs and k-means at 2048x2048 against OpenCV, SciPy and scikit-image.

Inputs: the 2048x2048 camera picture thresholded (binary, thousands of regions: the added noise
breaks the edges into many small regions) and quantised to 3 levels. mvt labels every region,
background included, and computes which region encloses which (``parents``); OpenCV and SciPy
label the non-zero pixels only, so they do a little less.

k-means: every library starts from mvt's initial centres (its default: spread over the grey
range, or farthest-point seeding for colour) and runs the number of iterations mvt took to
converge (OpenCV: one attempt from the labels of those centres, KMEANS_USE_INITIAL_LABELS, on
float32 data, which is all it takes; SciPy: kmeans2 with minit="matrix"). Groups: a smooth
random float64 grey image, the uint8 camera picture, and a random-smooth colour image.

OpenCV equivalents (benchmarks/results.py, OPENCV_EQUIVALENTS): ilabel of a binary image
(connectedComponents), iblobs (connectedComponentsWithStats), kmeans (cv2.kmeans).
"""

from __future__ import annotations

import numpy as np
import pytest

import mvt
from benchmarks.common import bench, bench_rounds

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
    return bench_rounds(benchmark, group, lib, func, args, rounds)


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

def _smooth(rng, shape, sigma=8.0):
    """A smooth random image in 0..255: white noise blurred, stretched."""
    noise = rng.standard_normal(shape)
    sm = ndimage.gaussian_filter(noise, (sigma, sigma, 0)[:len(shape)])
    sm -= sm.min()
    return sm * (255 / sm.max())


@pytest.fixture(scope="session")
def kmeans_data(camera2048):
    """name -> (mvt's input, float (M, d) samples, mvt's initial centres, mvt's iterations)."""
    rng = np.random.default_rng(27)
    inputs = {"grey 2048 float64": _smooth(rng, (2048, 2048)),
              "grey 2048 uint8": camera2048,
              "colour 1024 float64": _smooth(rng, (1024, 1024, 3))}
    out = {}
    for name, x in inputs.items():
        its: list[int] = []
        mvt.kmeans(x, 4, progress=lambda it, changed, its=its: its.append(it))
        data = x.reshape(-1, x.shape[2] if x.ndim == 3 else 1).astype(np.float64)
        # mvt's initial centres: its default, written out (kmeans' documentation)
        if x.ndim == 2:
            start = np.linspace(float(x.min()), float(x.max()), 4)[:, None]
        else:
            d2 = ((data - data.mean(axis=0)) ** 2).sum(axis=1)
            cs = [data[np.argmin(d2)]]
            near = ((data - cs[0]) ** 2).sum(axis=1)
            for _ in range(3):
                cs.append(data[np.argmax(near)])
                near = np.minimum(near, ((data - cs[-1]) ** 2).sum(axis=1))
            start = np.array(cs)
        out[name] = (x, data, start, len(its))
    return out


KM = ["grey 2048 float64", "grey 2048 uint8", "colour 1024 float64"]


def _labels0(data, start):
    d2 = ((data[:, None, :] - start[None, :, :]) ** 2).sum(axis=2)
    return np.argmin(d2, axis=1).astype(np.int32)[:, None]


@pytest.mark.parametrize("lib", ["mvt", "cv2-1t", "scipy"])
@pytest.mark.parametrize("which", KM)
def test_kmeans(benchmark, kmeans_data, which, lib):
    x, data, start, iters = kmeans_data[which]
    group = f"kmeans {which} k=4"
    benchmark.extra_info["iterations"] = iters
    if lib == "mvt":
        bench_rounds(benchmark, group, lib, lambda im: mvt.kmeans(im, 4, start[:, 0] if
                     x.ndim == 2 else start), (x,), 5, 1)
    elif lib == "cv2-1t":
        d32 = data.astype(np.float32)
        lab = _labels0(data, start)
        crit = (cv2.TERM_CRITERIA_MAX_ITER, iters, 0)

        def run(d):  # bestLabels is overwritten: start every round from the initial labels
            return cv2.kmeans(d, 4, lab.copy(), crit, 1, cv2.KMEANS_USE_INITIAL_LABELS)
        bench_rounds(benchmark, group, lib, run, (d32,), 5, 1, image=x)
    else:
        from scipy.cluster.vq import kmeans2

        bench_rounds(benchmark, group, lib, kmeans2, (data, start, iters, 1e-5, "matrix"), 3,
                     image=x)
