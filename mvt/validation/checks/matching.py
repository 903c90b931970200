"""ZNCC template matching (zncc, imatch) against OpenCV and scikit-image."""

from __future__ import annotations

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare


def _cases():
    cam = mvt.loadpgm(data_path("camera.pgm"))
    yield "camera.pgm vs itself (manual example)", cam, cam, 199, 199, 7, 7
    shifted = np.roll(cam, (4, -3), axis=(0, 1))
    yield "camera.pgm vs shifted by (-3, 4)", cam, shifted, 300, 350, 10, 12
    coffee = mvt.imono(mvt.loadppm(data_path("coffee.ppm")))
    yield "coffee.ppm grey, 0.7 gain + 20", coffee, coffee * 0.7 + 20, 300, 200, 5, [-8, 6, -4, 9]


def _region(im1, im2, x, y, w2, search):
    s = np.broadcast_to(np.asarray(search), (4,)) if np.ndim(search) else None
    xmin, xmax, ymin, ymax = (-search, search, -search, search) if s is None else s
    t = np.asarray(im1, float)[y - w2:y + w2 + 1, x - w2:x + w2 + 1]
    r = np.asarray(im2, float)[y + ymin - w2:y + ymax + w2 + 1, x + xmin - w2:x + xmax + w2 + 1]
    return t, r, (xmin, ymin)


@check
def imatch_vs_cv2_matchTemplate():
    import cv2

    for name, a, b, x, y, w2, search in _cases():
        xm, s = mvt.imatch(a, b, x, y, w2, search)
        t, r, (xmin, ymin) = _region(a, b, x, y, w2, search)
        ref = cv2.matchTemplate(r.astype(np.float32), t.astype(np.float32), cv2.TM_CCOEFF_NORMED)
        # OpenCV computes in float32, and its window variances cancel (sum q^2 - (sum q)^2 / n)
        # where the mean is large against the spread (the +20 offset): tolerance 1e-3 on scores
        # in [-1, 1]; skimage (float64, below) agrees to 1e-9
        yield compare("imatch", "cv2.matchTemplate(TM_CCOEFF_NORMED)", f"{name}: score surface",
                      s, ref, 1e-3)
        i, j = np.unravel_index(np.argmax(ref), ref.shape)
        yield compare("imatch", "cv2.matchTemplate + argmax", f"{name}: best offset",
                      xm[:2], [xmin + j, ymin + i], 0)


@check
def imatch_vs_skimage_match_template():
    from skimage.feature import match_template

    for name, a, b, x, y, w2, search in _cases():
        _, s = mvt.imatch(a, b, x, y, w2, search)
        t, r, _ = _region(a, b, x, y, w2, search)
        # float64 on both sides (skimage via FFT and running sums): tolerance 1e-9
        yield compare("imatch", "skimage.feature.match_template", f"{name}: score surface",
                      s, match_template(r, t), 1e-9)


@check
def zncc_vs_cv2_and_skimage():
    import cv2
    from skimage.feature import match_template

    rng = np.random.default_rng(31)
    cam = mvt.loadpgm(data_path("camera.pgm")).astype(float)
    got, ref_cv, ref_sk = [], [], []
    for _ in range(200):
        w = int(rng.integers(1, 8))
        x1, y1, x2, y2 = rng.integers(w + 60, 512 - w - 60, 4)
        A = cam[y1 - w:y1 + w + 1, x1 - w:x1 + w + 1]
        B = cam[y2 - w:y2 + w + 1, x2 - w:x2 + w + 1]
        if np.ptp(A) == 0 or np.ptp(B) == 0:
            continue
        got.append(mvt.zncc(A, B))
        ref_cv.append(cv2.matchTemplate(B.astype(np.float32), A.astype(np.float32),
                                        cv2.TM_CCOEFF_NORMED)[0, 0])
        ref_sk.append(match_template(B, A)[0, 0])
    yield compare("zncc", "cv2.matchTemplate(TM_CCOEFF_NORMED), same-size patches",
                  f"{len(got)} random camera.pgm patch pairs, 3x3..15x15", got, ref_cv, 1e-4)
    yield compare("zncc", "skimage.feature.match_template, same-size patches",
                  f"{len(got)} random camera.pgm patch pairs, 3x3..15x15", got, ref_sk, 1e-9)


@check
def isimilarity_vs_cv2_matchTemplate():
    import cv2

    cam = mvt.loadpgm(data_path("camera.pgm")).astype(float)
    rng = np.random.default_rng(21)
    other = np.roll(cam, (3, -5), axis=(0, 1)) * 0.8 + 30 + rng.normal(0, 2, cam.shape)
    for w, (x2, y2) in ((3, (120, 260)), (7, (300, 200))):
        # the window of im2 at c2 as the template, slid over im1 around it: OpenCV's
        # TM_CCOEFF_NORMED at each position is the ZNCC of the two windows
        t = other[y2 - w:y2 + w + 1, x2 - w:x2 + w + 1]
        x0, y0, n = x2 - 12, y2 - 12, 25
        region = cam[y0 - w:y0 + n - 1 + w + 1, x0 - w:x0 + n - 1 + w + 1]
        ref = cv2.matchTemplate(region.astype(np.float32), t.astype(np.float32),
                                cv2.TM_CCOEFF_NORMED)
        ours = np.array([[mvt.isimilarity(cam, other, [x0 + j, y0 + i], [x2, y2], w)
                          for j in range(n)] for i in range(n)])
        # float32 in OpenCV (sums over 49..225 pixels): tolerance 1e-4 of the score's range
        yield compare("isimilarity", "cv2.matchTemplate(TM_CCOEFF_NORMED), float32",
                      f"camera.pgm vs shifted, 0.8 gain + 30 + noise, w={w}, 25x25 positions",
                      ours, ref, tolerance=1e-4)
    # windows that leave the image score 0 (Release 2's rule, no reference computes it)
    yield compare("isimilarity", "0 by definition (window outside the image)",
                  "camera.pgm, centre 2 pixels from the edge, w=5",
                  mvt.isimilarity(cam, cam, [2, 100], [100, 100], 5), 0.0, tolerance=0)


@check
def subpixel_vs_parabola_vertex():
    from scipy.ndimage import gaussian_filter

    rng = np.random.default_rng(12)
    x, y = np.meshgrid(np.arange(50.0), np.arange(40.0))
    # a Gaussian peak (not a parabola) at (23.4, 17.7) with smoothed noise on it
    surf = np.exp(-((x - 23.4) ** 2 + (y - 17.7) ** 2) / 18) + 0.01 * gaussian_filter(
        rng.normal(size=x.shape), 2)
    i, j = np.unravel_index(np.argmax(surf), surf.shape)
    # the vertex of the parabola through the three samples along each axis, fitted by
    # np.polyfit (an independent route to the closed form)
    px = np.polyfit([-1, 0, 1], surf[i, j - 1:j + 2], 2)
    py = np.polyfit([-1, 0, 1], surf[i - 1:i + 2, j], 2)
    ours = mvt.subpixel(surf, int(j), int(i))
    yield compare("subpixel", "np.polyfit(deg=2) vertex -b / 2a along x and y",
                  "Gaussian peak + smoothed noise 40x50, its maximum", [ours.ddx, ours.ddy],
                  [-px[1] / (2 * px[0]), -py[1] / (2 * py[0])], tolerance=1e-9)
    x, y = np.meshgrid(np.arange(9.0), np.arange(7.0))
    surf = -2 * (x - 4.3) ** 2 - 0.5 * (y - 2.8) ** 2 + 7
    # a true paraboloid: the vertex is exact
    yield compare("subpixel", "the paraboloid's vertex (4.3, 2.8)", "paraboloid 7x9",
                  list(mvt.subpixel(surf)), [0.3, -0.2], tolerance=1e-12)
