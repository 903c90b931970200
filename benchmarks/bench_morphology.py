"""imorph, iopen, irank, ivar, iwindow at 2048x2048 against OpenCV, SciPy and scikit-image.

Every implementation in a group computes the same result (mvt/validation/checks/morphology.py checks
that). scipy.ndimage.generic_filter calls Python per pixel, so it runs on a 256x256 crop, as the
group name says.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.ndimage as ndi

import mvt
from benchmarks.common import bench

SQUARE = np.ones((5, 5))
CIRCLE = mvt.kcircle(3)
SES = {"5x5": SQUARE, "kcircle(3)": CIRCLE}


@pytest.fixture(scope="module")
def images(camera2048):
    return {"uint8": camera2048, "float64": camera2048.astype(np.float64)}


def _cv2(lib):
    """OpenCV (``bench`` sets one thread for lib 'cv2-1t')."""
    import cv2

    return cv2


LIBS_MORPH = ["mvt", "cv2", "cv2-1t", "scipy", "skimage"]
# imorph and iopen run on several threads (mvt.set_num_threads): also timed on one
LIBS_THREADED = ["mvt", "mvt-1t", *LIBS_MORPH[1:]]


@pytest.mark.parametrize("lib", LIBS_THREADED)
@pytest.mark.parametrize("sename", list(SES))
@pytest.mark.parametrize("dtype", ["uint8", "float64"])
def test_imorph_min(benchmark, images, dtype, sename, lib):
    im, se = images[dtype], SES[sename]
    fp = se > 0
    group = f"imorph min {sename} 2048 {dtype}"
    if lib.startswith("mvt"):
        bench(benchmark, group, lib, mvt.imorph, im, se, "min")
    elif lib.startswith("cv2"):
        cv2 = _cv2(lib)
        bench(benchmark, group, lib, cv2.erode, im, fp.astype(np.uint8),
              borderType=cv2.BORDER_REPLICATE)
    elif lib == "scipy":
        bench(benchmark, group, lib, ndi.grey_erosion, im, footprint=fp, mode="nearest")
    else:
        import skimage.morphology

        bench(benchmark, group, lib, skimage.morphology.erosion, im, fp)


@pytest.mark.parametrize("lib", LIBS_THREADED)
@pytest.mark.parametrize("dtype", ["uint8", "float64"])
def test_imorph_max(benchmark, images, dtype, lib):
    im = images[dtype]
    fp = SQUARE > 0
    group = f"imorph max 5x5 2048 {dtype}"
    if lib.startswith("mvt"):
        bench(benchmark, group, lib, mvt.imorph, im, SQUARE, "max")
    elif lib.startswith("cv2"):
        cv2 = _cv2(lib)
        bench(benchmark, group, lib, cv2.dilate, im, fp.astype(np.uint8),
              borderType=cv2.BORDER_REPLICATE)
    elif lib == "scipy":
        bench(benchmark, group, lib, ndi.grey_dilation, im, footprint=fp, mode="nearest")
    else:
        import skimage.morphology

        bench(benchmark, group, lib, skimage.morphology.dilation, im, fp)


@pytest.mark.parametrize("lib", LIBS_THREADED)
@pytest.mark.parametrize("sename", list(SES))
def test_iopen(benchmark, images, sename, lib):
    im, se = images["uint8"], SES[sename]
    fp = se > 0
    group = f"iopen {sename} 2048 uint8"
    if lib.startswith("mvt"):
        bench(benchmark, group, lib, mvt.iopen, im, se)
    elif lib.startswith("cv2"):
        cv2 = _cv2(lib)
        bench(benchmark, group, lib, cv2.morphologyEx, im, cv2.MORPH_OPEN, fp.astype(np.uint8),
              borderType=cv2.BORDER_REPLICATE)
    elif lib == "scipy":
        bench(benchmark, group, lib, ndi.grey_opening, im, footprint=fp, mode="nearest")
    else:
        import skimage.morphology

        bench(benchmark, group, lib, skimage.morphology.opening, im, fp)


@pytest.mark.parametrize("lib", LIBS_THREADED)
@pytest.mark.parametrize("sename", list(SES))
def test_irank_median_uint8(benchmark, images, sename, lib):
    im, se = images["uint8"], SES[sename]
    fp = se > 0
    n = int(fp.sum())
    group = f"irank median {sename} 2048 uint8"
    _irank_median(benchmark, group, im, se, sename, fp, n, lib)


@pytest.mark.parametrize("lib", LIBS_THREADED)
def test_irank_median_uint8_512(benchmark, camera512, lib):
    fp = SQUARE > 0
    _irank_median(benchmark, "irank median 5x5 512 uint8", camera512, SQUARE, "5x5", fp, 25, lib)


def _irank_median(benchmark, group, im, se, sename, fp, n, lib):
    if lib.startswith("mvt"):
        bench(benchmark, group, lib, mvt.irank, im, (n + 1) // 2, se)
    elif lib.startswith("cv2"):
        if sename != "5x5":
            pytest.skip("cv2.medianBlur has square windows only")
        bench(benchmark, group, lib, _cv2(lib).medianBlur, im, 5)
    elif lib == "scipy":
        bench(benchmark, group, lib, ndi.median_filter, im, footprint=fp, mode="nearest")
    else:
        import skimage.filters.rank

        bench(benchmark, group, lib, skimage.filters.rank.median, im, fp.astype(np.uint8))


@pytest.mark.parametrize("lib", ["mvt", "scipy"])
def test_irank_median_float64(benchmark, images, lib):
    im = images["float64"]
    group = "irank median 5x5 2048 float64"
    if lib == "mvt":
        bench(benchmark, group, lib, mvt.irank, im, 13, SQUARE)
    else:
        bench(benchmark, group, lib, ndi.median_filter, im, size=5, mode="nearest")


def _box_var(im, size):
    """The box-filter formula: E[x^2] - E[x]^2 over the window, times N/(N-1)."""
    n = size * size
    m = ndi.uniform_filter(im, size, mode="nearest")
    m2 = ndi.uniform_filter(im * im, size, mode="nearest")
    return (m2 - m * m) * n / (n - 1)


def _box_var_cv2(im, size):
    """The same formula with OpenCV's box filters (float64 throughout)."""
    import cv2

    n = size * size
    m = cv2.boxFilter(im, -1, (size, size), borderType=cv2.BORDER_REPLICATE)
    m2 = cv2.sqrBoxFilter(im, -1, (size, size), borderType=cv2.BORDER_REPLICATE)
    return (m2 - m * m) * (n / (n - 1))


@pytest.mark.parametrize("lib", ["mvt", "cv2", "cv2-1t", "scipy"])
def test_ivar(benchmark, images, lib):
    im = images["float64"]
    group = "ivar var 5x5 2048 float64"
    if lib == "mvt":
        bench(benchmark, group, lib, mvt.ivar, im, SQUARE, "var")
    elif lib.startswith("cv2"):
        bench(benchmark, group, lib, _box_var_cv2, im, 5)
    else:
        bench(benchmark, group, lib, _box_var, im, 5)


@pytest.mark.parametrize("lib", ["mvt", "scipy"])
def test_iwindow_mean(benchmark, images, lib):
    im = images["float64"]
    group = "iwindow np.mean 5x5 2048 float64"
    if lib == "mvt":
        bench(benchmark, group, lib, mvt.iwindow, im, SQUARE, np.mean)
    else:
        bench(benchmark, group, lib, ndi.uniform_filter, im, 5, mode="nearest")


@pytest.mark.parametrize("lib", ["mvt", "scipy"])
def test_iwindow_max_circle(benchmark, images, lib):
    im = images["float64"]
    group = "iwindow np.max kcircle(3) 2048 float64"
    if lib == "mvt":
        bench(benchmark, group, lib, mvt.iwindow, im, CIRCLE, np.max)
    else:
        bench(benchmark, group, lib, ndi.maximum_filter, im, footprint=CIRCLE > 0,
              mode="nearest")


@pytest.mark.parametrize("lib", ["mvt", "scipy"])
def test_iwindow_median_generic(benchmark, images, lib):
    im = images["float64"][:256, :256]
    group = "iwindow np.median 5x5 256 float64 (generic_filter)"
    if lib == "mvt":
        bench(benchmark, group, lib, mvt.iwindow, im, SQUARE, np.median)
    else:
        bench(benchmark, group, lib, ndi.generic_filter, im, np.median, size=5, mode="nearest")
