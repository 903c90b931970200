"""Harris corner strength (iharris) against scikit-image and OpenCV."""

from __future__ import annotations

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare

# Sobel as an x-derivative kernel, as skimage (ndi.sobel) and OpenCV (ksize=3) use
_SOBEL = np.array([[1, 0, -1], [2, 0, -2], [1, 0, -1]], float)


def _images():
    yield "camera.pgm", mvt.loadpgm(data_path("camera.pgm")).astype(float)
    yield "coins.pgm", mvt.loadpgm(data_path("coins.pgm")).astype(float)
    rng = np.random.default_rng(11)
    yield "random 100x140", rng.random((100, 140)) * 255


@check
def iharris_vs_cv2_cornerHarris():
    import cv2

    for name, im in _images():
        # no smoothing on either side (sigma 0, blockSize 1): the same Sobel derivatives and k.
        # OpenCV scales the 3x3 Sobel by 1/4, so its strength is ours / 4**4; it replicates
        # the border by reflection, so the 2-pixel frame is left out. float32 in OpenCV:
        # tolerance 1e-5 relative to the largest |C|.
        C = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=0, k=0.04).rawC / 256
        R = cv2.cornerHarris(im.astype(np.float32), 1, 3, 0.04).astype(float)
        inner = (slice(2, -2), slice(2, -2))
        yield compare("iharris", "cv2.cornerHarris(blockSize=1, ksize=3)",
                      f"{name}, sigma=0, Sobel deriv (interior)", C[inner], R[inner], 1e-5,
                      relative=True)


@check
def iharris_vs_skimage_corner_harris():
    import skimage.feature

    for name, im in _images():
        for sigma in (1.0, 2.0):
            C = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=sigma, k=0.04).rawC
            R = skimage.feature.corner_harris(im, method="k", k=0.04, sigma=sigma)
            yield compare(
                "iharris", "skimage.feature.corner_harris(method='k')",
                f"{name}, sigma={sigma}, Sobel deriv", C, R, 0.10, relative=True,
                intended_difference="the smoothing Gaussian is kgauss(sigma), truncated at "
                "ceil(2 sigma) as Release 2 (CONVENTIONS 1.4); skimage truncates at 4 sigma. "
                "Measured 2-8 % of the largest |C|; tolerance 10 %")
        # and exactly, once the truncation is matched: skimage's formula (det - k tr^2 of the
        # Sobel structure tensor) with the products smoothed by scipy with kgauss(1)
        from scipy.ndimage import convolve

        ix = convolve(im, _SOBEL, mode="constant")
        iy = convolve(im, _SOBEL.T, mode="constant")
        g = mvt.kgauss(1.0)
        a, b, c = (convolve(v, g, mode="constant") for v in (ix * ix, iy * iy, ix * iy))
        ref = a * b - c * c - 0.04 * (a + b) ** 2
        C = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=1.0, k=0.04).rawC
        yield compare("iharris", "corner_harris formula, scipy.ndimage smoothing by kgauss(1)",
                      f"{name}, sigma=1, Sobel deriv", C, ref, 1e-12, relative=True)


@check
def harris_corners_vs_skimage_corner_peaks():
    import skimage.feature

    im = mvt.loadpgm(data_path("camera.pgm")).astype(float)
    F = mvt.iharris(im, raw=True, deriv=_SOBEL, sigma=1.0, k=0.04, distance=0, edgegap=2)
    C = F.rawC
    # the same strength image given to skimage's peak picker (3x3 maxima, 1 % threshold): the
    # strongest 50 corners agree. skimage keeps plateaus (non-strict maxima) that iharris drops,
    # so the comparison is on corners whose 8 neighbours are all strictly smaller.
    pk = skimage.feature.corner_peaks(C, min_distance=1, threshold_rel=0.01, exclude_border=2)
    strict = [tuple(p) for p in pk
              if np.sum(C[p[0] - 1:p[0] + 2, p[1] - 1:p[1] + 2] >= C[p[0], p[1]]) == 1]
    strict.sort(key=lambda p: -C[p])
    ours = list(zip(F.F.y[:50].tolist(), F.F.x[:50].tolist(), strict=True))
    missing = len(set(ours) ^ {(int(r), int(c)) for r, c in strict[:50]})
    yield compare("iharris", "skimage.feature.corner_peaks on the same strength",
                  "camera.pgm, 50 strongest corners", missing, 0, 0,
                  detail="number of corners in one list but not the other")
