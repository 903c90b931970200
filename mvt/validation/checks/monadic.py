"""Monadic operations against OpenCV and scikit-image.

mvt returns float64 images where OpenCV returns uint8 rounded results, so those comparisons
allow the rounding (0.5 grey level, plus OpenCV's fixed-point arithmetic where it has it); the
float comparisons allow a few ulps.
"""

from __future__ import annotations

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare


def _colour_images():
    for name in ("astronaut.ppm", "coffee.ppm", "chelsea.ppm"):
        yield name, mvt.loadppm(data_path(name))


def _grey_images():
    for name in ("camera.pgm", "coins.pgm"):
        yield name, mvt.loadpgm(data_path(name))
    yield "astronaut.ppm (imono, rounded)", np.round(
        mvt.imono(mvt.loadppm(data_path("astronaut.ppm")))).astype(np.uint8)


@check
def imono_vs_cv2_and_skimage():
    import cv2
    from skimage.color import rgb2gray

    for name, rgb in _colour_images():
        ours = mvt.imono(rgb)
        # float32 input: OpenCV uses the exact Rec. 601 weights; float32 precision on 0..255
        ref = cv2.cvtColor(rgb.astype(np.float32), cv2.COLOR_RGB2GRAY)
        yield compare("imono", "cv2.cvtColor(float32, COLOR_RGB2GRAY)", name, ours, ref, 1e-4)
        # uint8 input: OpenCV rounds a 14-bit fixed-point sum to uint8
        ref8 = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
        yield compare("imono", "cv2.cvtColor(uint8, COLOR_RGB2GRAY)", name, ours, ref8, 0.51,
                      detail="OpenCV rounds to uint8")
        yield compare("imono(method='rec709')", "skimage.color.rgb2gray * 255", name,
                      mvt.imono(rgb, method="rec709"), rgb2gray(rgb) * 255, 1e-9)
        yield compare("imono(method='value')", "skimage.color.rgb2hsv V * 255", name,
                      mvt.imono(rgb, method="value"), _hsv_value(rgb), 1e-9)


def _hsv_value(rgb):
    from skimage.color import rgb2hsv

    return rgb2hsv(rgb)[..., 2] * 255


@check
def inormhist_vs_cv2_equalizehist():
    import cv2

    for name, im in _grey_images():
        yield compare("inormhist", "cv2.equalizeHist", name, mvt.inormhist(im),
                      cv2.equalizeHist(im), 0.5, detail="OpenCV rounds to uint8")
        yield compare("round(inormhist)", "cv2.equalizeHist", name,
                      np.round(mvt.inormhist(im)), cv2.equalizeHist(im), 1.0,
                      detail="halves may round either way")
    from skimage import exposure

    for name, im in _grey_images():
        # skimage's equalize_hist with one bin per level maps level v to cdf(v)/N: the same
        # ranking without the shift of the darkest level to 0
        cdf = exposure.equalize_hist(im, nbins=256)
        n = im.size
        c0 = np.count_nonzero(im == im.min()) / n
        yield compare("inormhist", "skimage.exposure.equalize_hist(nbins=256), darkest to 0",
                      name, mvt.inormhist(im), (cdf - c0) / (1 - c0) * 255, 1e-6,
                      detail="skimage returns float64 cdf values; 1e-6 of 255 for its bin edges")


@check
def igamma_vs_skimage_adjust_gamma():
    from skimage.exposure import adjust_gamma

    rng = np.random.default_rng(3)
    f = rng.random((40, 50))
    for gamma in (0.45, 1.0, 2.2):
        yield compare("igamma", "skimage.exposure.adjust_gamma(float)", f"random float g={gamma}",
                      mvt.igamma(f, gamma), adjust_gamma(f, gamma), 1e-12)
    im = mvt.loadpgm(data_path("camera.pgm"))
    for gamma in (0.45, 2.2):
        yield compare("igamma", "skimage.exposure.adjust_gamma(uint8)", f"camera.pgm g={gamma}",
                      mvt.igamma(im, gamma), adjust_gamma(im, gamma), 1.0,
                      detail="skimage truncates to uint8")


@check
def istretch_vs_skimage_rescale_intensity():
    from skimage.exposure import rescale_intensity

    for name, im in list(_grey_images()) + list(_colour_images()):
        x = im.astype(np.float64)
        for newmax in (1.0, 255.0):
            yield compare("istretch", "skimage.exposure.rescale_intensity(out_range=(0, newmax))",
                          f"{name} newmax={newmax:g}", mvt.istretch(im, newmax),
                          rescale_intensity(x, out_range=(0.0, newmax)), 1e-12 * newmax)
