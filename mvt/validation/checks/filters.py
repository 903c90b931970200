"""Linear filters and edge detectors against SciPy, OpenCV and scikit-image.

Inputs: the real photographs of ``data/`` (camera 512x512 grey, coins grey, astronaut colour) and
a seeded random image. Tolerances: the linear filters are the same sums of products in another
order, so they agree to a few ulps of the largest value (255 x kernel weights); 1e-9 leaves
margin for that and nothing else. Canny detectors differ in their gradient filters and
interpolation, so they are compared as edge sets: the share of each detector's edge pixels that
lie within 1 pixel (8-neighbourhood) of the other's, both ways, required >= 95%.
"""

from __future__ import annotations

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare

LINEAR_TOL = 1e-9


def _grey_images():
    yield "camera.pgm", mvt.loadpgm(data_path("camera.pgm"))
    yield "coins.pgm", mvt.loadpgm(data_path("coins.pgm"))
    rng = np.random.default_rng(0)
    yield "random 61x47 float", rng.random((61, 47)) * 100 - 50


def _astronaut():
    return mvt.loadppm(data_path("astronaut.ppm"))


@check
def ismooth_vs_scipy_and_cv2():
    import cv2
    from scipy import ndimage

    for name, im in _grey_images():
        x = im.astype(np.float64)
        for sigma in (1.0, 2.0, 3.5):
            k = mvt.kgauss(sigma)
            out = mvt.ismooth(im, sigma)
            yield compare("ismooth", "scipy.ndimage.convolve(im, kgauss, mode='constant')",
                          f"{name} sigma={sigma}", out,
                          ndimage.convolve(x, k, mode="constant"), LINEAR_TOL)
            yield compare("ismooth", "cv2.filter2D(im, CV_64F, kgauss, BORDER_CONSTANT)",
                          f"{name} sigma={sigma}", out,
                          cv2.filter2D(x, cv2.CV_64F, k, borderType=cv2.BORDER_CONSTANT),
                          LINEAR_TOL)
    rgb = _astronaut()
    out = mvt.ismooth(rgb, 2)
    ref = np.dstack([ndimage.convolve(rgb[..., p].astype(float), mvt.kgauss(2), mode="constant")
                     for p in range(3)])
    yield compare("ismooth", "scipy.ndimage.convolve per plane", "astronaut.ppm sigma=2", out,
                  ref, LINEAR_TOL)


@check
def ilaplace_vs_cv2_filter2d():
    import cv2

    for name, im in _grey_images():
        x = im.astype(np.float64)
        yield compare("ilaplace", "cv2.filter2D(im, CV_64F, klaplace, BORDER_CONSTANT)", name,
                      mvt.ilaplace(im),
                      cv2.filter2D(x, cv2.CV_64F, mvt.klaplace(),
                                   borderType=cv2.BORDER_CONSTANT), LINEAR_TOL)


@check
def isobel_vs_cv2_sobel():
    import cv2

    for name, im in _grey_images():
        x = im.astype(np.float64)
        ih, iv = mvt.isobel(im, gradients=True)
        rx = cv2.Sobel(x, cv2.CV_64F, 1, 0, ksize=3, borderType=cv2.BORDER_CONSTANT)
        ry = cv2.Sobel(x, cv2.CV_64F, 0, 1, ksize=3, borderType=cv2.BORDER_CONSTANT)
        yield compare("isobel ih", "cv2.Sobel(dx=1, BORDER_CONSTANT)", name, ih, rx, LINEAR_TOL)
        yield compare("isobel iv", "cv2.Sobel(dy=1, BORDER_CONSTANT)", name, iv, ry, LINEAR_TOL)
        yield compare("isobel", "hypot(cv2.Sobel dx, dy)", name, mvt.isobel(im), np.hypot(rx, ry),
                      LINEAR_TOL)


@check
def ipyramid_ishrink_vs_scipy():
    from scipy import ndimage

    im = mvt.loadpgm(data_path("camera.pgm"))
    for sigma in (1.0, 2.0):
        levels = mvt.ipyramid(im, sigma)
        ref = im.astype(np.float64)
        for i, level in enumerate(levels[1:], start=1):
            ref = ndimage.convolve(ref, mvt.kgauss(sigma), mode="constant")[::2, ::2]
            yield compare("ipyramid", "scipy.ndimage.convolve(kgauss)[::2, ::2] repeated",
                          f"camera.pgm sigma={sigma} level {i}", level, ref, LINEAR_TOL)
    for sigma, n in ((2, 4), (1, 3)):
        ref = ndimage.convolve(im.astype(np.float64), mvt.kgauss(sigma), mode="constant")[::n, ::n]
        yield compare("ishrink", "scipy.ndimage.convolve(kgauss)[::N, ::N]",
                      f"camera.pgm sigma={sigma} N={n}", mvt.ishrink(im, sigma, n), ref,
                      LINEAR_TOL)


def _near_share(a: np.ndarray, b: np.ndarray) -> float:
    """Share of the True pixels of ``a`` within one pixel (8-neighbourhood) of a True of ``b``."""
    from scipy import ndimage

    if not a.any():
        return 1.0 if not b.any() else 0.0
    near_b = ndimage.binary_dilation(b, structure=np.ones((3, 3), bool))
    return float((a & near_b).sum() / a.sum())


def _both_ways(function, reference, name, ours, theirs, tolerance=0.05, intended=None):
    for direction, a, b in (("mvt in ref", ours, theirs), ("ref in mvt", theirs, ours)):
        share = _near_share(a, b)
        yield compare(function, reference, f"{name}: {direction} (share {share:.3f})", 1.0 - share,
                      0.0, tolerance, intended_difference=intended,
                      detail=f"{int(a.sum())} vs {int(b.sum())} edge pixels; "
                             "error = 1 - share within 1 px")


def _canny_images():
    yield "camera.pgm", mvt.loadpgm(data_path("camera.pgm"))
    yield "coins.pgm", mvt.loadpgm(data_path("coins.pgm"))
    yield "astronaut.ppm (imono)", mvt.imono(_astronaut())


@check
def icanny_vs_skimage_canny():
    from scipy import ndimage
    from skimage.feature import canny

    for name, im in _canny_images():
        x = im.astype(np.float64)
        for sigma, th1, th0 in ((1.0, 0.5, 0.1), (2.0, 0.5, 0.1), (1.0, 0.3, 0.1),
                                (2.0, 0.3, 0.1)):
            ours = mvt.icanny(im, sigma, th1, th0) > 0
            # the same fractions of skimage's own strongest gradient (Gaussian, then Sobel)
            s = ndimage.gaussian_filter(x, sigma, mode="nearest")
            mag = np.hypot(ndimage.sobel(s, 0), ndimage.sobel(s, 1))[1:-1, 1:-1]
            m = mag.max()
            theirs = canny(x, sigma, low_threshold=th0 * m, high_threshold=th1 * m,
                           mode="nearest")
            yield from _both_ways("icanny", "skimage.feature.canny, same fractions of max",
                                  f"{name} sigma={sigma} th1={th1} th0={th0}", ours, theirs)


# OpenCV suppresses non-maxima in 4 quantised directions where mvt and skimage interpolate
# along the gradient. With a high upper threshold a whole chain of weak edge pixels hangs on one
# seed, so a one-pixel NMS difference can switch a long chain on or off: at the manual's default
# th1 = 0.5 the shares drop to about 0.90 -- skimage.feature.canny against cv2.Canny on the same
# gradients gives the same 0.90-0.92 on astronaut. Those rows are listed, with the reason, as
# intended differences allowing 12%.
_CV2_DEFAULTS_NOTE = ("cv2.Canny quantises the gradient direction to 4 sectors; at th1=0.5 whole "
                      "hysteresis chains switch on single seeds; skimage vs cv2 differs as much "
                      "(12% allowed)")


@check
def icanny_vs_cv2_pipeline():
    import cv2

    for name, im in _canny_images():
        for sigma, th1, th0 in ((1.0, 0.3, 0.1), (2.0, 0.3, 0.1), (1.0, 0.5, 0.1),
                                (2.0, 0.5, 0.1)):
            ours = mvt.icanny(im, sigma, th1, th0) > 0
            # OpenCV end to end: GaussianBlur and Sobel in float64 (a uint8 blurred image would
            # quantise the gradients), then cv2.Canny on those gradients scaled to int16
            w = int(np.floor(np.sqrt(2 * np.log(200.0)) * sigma))
            blurred = cv2.GaussianBlur(np.asarray(im, np.float64), (2 * w + 1, 2 * w + 1), sigma,
                                       borderType=cv2.BORDER_REPLICATE)
            gx = cv2.Sobel(blurred, cv2.CV_64F, 1, 0, borderType=cv2.BORDER_REPLICATE)
            gy = cv2.Sobel(blurred, cv2.CV_64F, 0, 1, borderType=cv2.BORDER_REPLICATE)
            scale = 16000.0 / max(np.abs(gx).max(), np.abs(gy).max())
            dx = np.round(gx * scale).astype(np.int16)
            dy = np.round(gy * scale).astype(np.int16)
            m = np.hypot(dx.astype(float), dy.astype(float))[1:-1, 1:-1].max()
            theirs = cv2.Canny(dx, dy, th0 * m, th1 * m, L2gradient=True) > 0
            defaults = th1 == 0.5
            yield from _both_ways("icanny", "cv2.GaussianBlur + cv2.Sobel + cv2.Canny(dx, dy)",
                                  f"{name} sigma={sigma} th1={th1} th0={th0}", ours, theirs,
                                  tolerance=0.12 if defaults else 0.05,
                                  intended=_CV2_DEFAULTS_NOTE if defaults else None)


@check
def zcross_vs_sign_change_count():
    from scipy.ndimage import gaussian_laplace

    cam = mvt.loadpgm(data_path("camera.pgm")).astype(float)
    rng = np.random.default_rng(2)
    for name, im in (("camera.pgm, scipy gaussian_laplace sigma=2", gaussian_laplace(cam, 2)),
                     ("random integers -3..3, 50x70", rng.integers(-3, 4, (50, 70)).astype(float))):
        z = mvt.zcross(im)
        # a crossing is counted where a pixel is negative and its right or lower neighbour is
        # not: count the sign changes along rows and along columns from their definition
        neg = im < 0
        right = np.zeros_like(neg)
        right[:, :-1] = neg[:, :-1] & ~neg[:, 1:]
        down = np.zeros_like(neg)
        down[:-1] = neg[:-1] & ~neg[1:]
        yield compare("zcross", "negative-to-non-negative changes right or down (NumPy)", name,
                      z, right | down, tolerance=0)
        yield compare("zcross", "number of pixels with a sign change right or down",
                      f"{name} (count)", int(z.sum()), int((right | down).sum()), tolerance=0)
