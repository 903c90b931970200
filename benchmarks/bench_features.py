"""Corners, Hough and matching: iharris, ihough, imatch side by side with OpenCV and skimage.

Like for like where possible:
Rounds are fixed and few (benchmark.pedantic) so the 2048x2048 runs stay short; the groups and
``extra_info["lib"]`` follow benchmarks/common.py, so the ratio table includes them.

- iharris (Harris strength, 3x3 local maxima, 1 % threshold, sorted) against cv2.cornerHarris
  and skimage corner_harris, each followed by the same kind of peak picking;
- ihough (180 angles, 1-pixel offsets) against skimage.transform.hough_line on the same binary
  edges (ihough votes with the edge strength) and cv2.HoughLines (votes and peak search);
- imatch against cv2.matchTemplate(TM_CCOEFF_NORMED) and skimage match_template on the same
  search region (the template window swept over it).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import mvt
from benchmarks.common import bench_rounds


def _cv2_harris(im32):
    import cv2

    C = cv2.cornerHarris(im32, 3, 3, 0.04)
    peaks = (C == cv2.dilate(C, np.ones((3, 3), np.uint8))) & (C > 0.01 * C.max())
    r, c = np.nonzero(peaks)
    order = np.argsort(-C[r, c])
    return r[order], c[order]


def _sk_harris(im):
    from skimage.feature import corner_harris, corner_peaks

    return corner_peaks(corner_harris(im, k=0.04, sigma=1), min_distance=1, threshold_rel=0.01)


@pytest.fixture(scope="module", params=[512, 2048], ids=lambda n: f"{n}")
def image(request, camera512, camera2048):
    return camera512 if request.param == 512 else camera2048


def _run(benchmark, group, lib, f, args, rounds, warmup_rounds=1, image=None):
    """bench() with a fixed number of rounds: few, so that the 2048 runs stay short, or many
    (with warm-up) for calls of well under a millisecond, whose first rounds time cold caches."""
    return bench_rounds(benchmark, group, lib, f, args, rounds, warmup_rounds, image)


@pytest.mark.parametrize("lib", ["mvt", "cv2", "cv2-1t", "skimage"])
def test_iharris(benchmark, image, lib):
    n = image.shape[0]
    if lib == "mvt":
        f, args = mvt.iharris, (image,)
    elif lib.startswith("cv2"):
        f, args = _cv2_harris, (image.astype(np.float32),)
    else:
        f, args = _sk_harris, (image.astype(float),)
    _run(benchmark, f"iharris {n} uint8", lib, f, args, 3 if n == 2048 else 10)


@pytest.fixture(scope="module")
def edges(image):
    e = mvt.isobel(image)
    return e, e > 0.1 * e.max()


@pytest.mark.parametrize("lib", ["mvt", "cv2", "cv2-1t", "skimage"])
def test_ihough(benchmark, image, edges, lib):
    e, binary = edges
    n = image.shape[0]
    group = f"ihough {n} (180 angles)"
    rounds = 3 if n == 2048 else 10
    if lib == "mvt":
        f, args = (lambda im: mvt.ihough(im, Nd=n, Nth=180)), (e,)
    elif lib.startswith("cv2"):
        import cv2

        f, args = (lambda b: cv2.HoughLines(b, 1, math.pi / 180, 100)), (
            binary.astype(np.uint8) * 255,)
    else:
        from skimage.transform import hough_line

        theta = np.linspace(-math.pi / 2, math.pi / 2, 180, endpoint=False)
        f, args = (lambda b: hough_line(b, theta)), (binary,)
    _run(benchmark, group, lib, f, args, rounds)


def _cv2_match_conv(r, t):
    # like for like: mvt's scores are float64 and it returns the best offset too
    import cv2

    s = cv2.matchTemplate(r, t, cv2.TM_CCOEFF_NORMED).astype(np.float64)
    return s, cv2.minMaxLoc(s)


@pytest.mark.parametrize("w2,search", [(7, 7), (15, 32), (15, 40), (20, 60)],
                         ids=lambda v: str(v))
@pytest.mark.parametrize("lib", ["mvt", "cv2", "cv2-1t", "cv2-1t+conv", "skimage"])
def test_imatch(benchmark, camera512, lib, w2, search):
    im = camera512
    x = y = 250
    group = f"imatch w2={w2} search={search}"
    region = im[y - search - w2:y + search + w2 + 1, x - search - w2:x + search + w2 + 1]
    tmpl = im[y - w2:y + w2 + 1, x - w2:x + w2 + 1]
    if lib == "mvt":
        f, args = mvt.imatch, (im, im, x, y, w2, search)
    elif lib == "cv2-1t+conv":
        f, args = _cv2_match_conv, (region.astype(np.float32), tmpl.astype(np.float32))
    elif lib.startswith("cv2"):
        import cv2

        f, args = (lambda r, t: cv2.matchTemplate(r, t, cv2.TM_CCOEFF_NORMED)), (
            region.astype(np.float32), tmpl.astype(np.float32))
    else:
        from skimage.feature import match_template

        f, args = match_template, (region.astype(float), tmpl.astype(float))
    # imatch is called once per feature, many times in a row: steady state, as in that loop
    # the floor: a copy of the search region (what is read), for every library
    _run(benchmark, group, lib, f, args, 1000, warmup_rounds=50, image=region)
