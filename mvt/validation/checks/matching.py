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
