"""Non-linear neighbourhood operations against SciPy, OpenCV and scikit-image.

Inputs: the camera photograph (uint8, 512x512) and a random float64 image. Min, max, rank and
median select existing pixel values, so they must agree exactly (tolerance 0). Means and
moments are sums in another order: relative tolerance 1e-9 (the float64 rounding of a few
hundred terms, far below any visible difference).

Edge modes: mvt 'border' is SciPy mode='nearest' and OpenCV BORDER_REPLICATE; 'wrap' is SciPy
mode='wrap'; 'none' (outside pixels excluded) is, for a minimum, SciPy mode='constant' with
cval=+inf, and OpenCV's default border for erode/dilate/morphologyEx.
"""

from __future__ import annotations

import numpy as np
import scipy.ndimage as ndi
import scipy.stats

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare

CIRCLE = mvt.kcircle(3)
SQUARE = np.ones((5, 5))


def _camera() -> np.ndarray:
    return mvt.loadpgm(data_path("camera.pgm"))


def _random(shape=(96, 128)) -> np.ndarray:
    return np.random.default_rng(42).standard_normal(shape) * 40 + 100


@check
def imorph_vs_scipy():
    cam = _camera()
    rnd = _random()
    for name, im in (("camera uint8", cam), ("random float64", rnd)):
        for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE)):
            fp = se > 0
            for edge, mode in (("border", "nearest"), ("wrap", "wrap")):
                yield compare("imorph min", f"scipy.ndimage.grey_erosion mode={mode}",
                              f"{name}, {sname}", mvt.imorph(im, se, "min", edge),
                              ndi.grey_erosion(im, footprint=fp, mode=mode), 0)
                yield compare("imorph max", f"scipy.ndimage.grey_dilation mode={mode}",
                              f"{name}, {sname}", mvt.imorph(im, se, "max", edge),
                              ndi.grey_dilation(im, footprint=fp, mode=mode), 0)
            yield compare("imorph min edge=none", "scipy.ndimage.grey_erosion constant +inf",
                          f"{name} as float, {sname}", mvt.imorph(im.astype(float), se, "min",
                                                                  "none"),
                          ndi.grey_erosion(im.astype(float), footprint=fp, mode="constant",
                                           cval=np.inf), 0)
    # An asymmetric element: Release 2's imorph does not reflect it (a correlation mask), as
    # scipy's minimum/maximum_filter; grey_dilation reflects it (true dilation).
    asym = np.array([[1, 1, 0], [0, 1, 0], [0, 0, 1]])
    yield compare("imorph max", "scipy.ndimage.maximum_filter mode=nearest",
                  "camera uint8, asymmetric 3x3", mvt.imorph(cam, asym, "max"),
                  ndi.maximum_filter(cam, footprint=asym > 0, mode="nearest"), 0)
    d = mvt.imorph(cam, asym, "max").astype(float) - ndi.grey_dilation(
        cam, footprint=asym > 0, mode="nearest")
    yield compare("imorph max", "scipy.ndimage.grey_dilation mode=nearest",
                  "camera uint8, asymmetric 3x3", np.abs(d).max(), 0, 255,
                  intended_difference="imorph uses the element as a correlation mask, without "
                  "reflection, as Release 2 did; grey_dilation reflects it",
                  detail="the error is the largest grey-level difference")


@check
def imorph_vs_opencv():
    import cv2

    cam = _camera()
    rnd = _random().astype(np.float32)
    for name, im in (("camera uint8", cam), ("random float32", rnd)):
        for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE)):
            k = (se > 0).astype(np.uint8)
            yield compare("imorph min", "cv2.erode BORDER_REPLICATE", f"{name}, {sname}",
                          mvt.imorph(im, se, "min"),
                          cv2.erode(im, k, borderType=cv2.BORDER_REPLICATE), 0)
            yield compare("imorph max", "cv2.dilate BORDER_REPLICATE", f"{name}, {sname}",
                          mvt.imorph(im, se, "max"),
                          cv2.dilate(im, k, borderType=cv2.BORDER_REPLICATE), 0)
            yield compare("imorph diff", "cv2.morphologyEx MORPH_GRADIENT BORDER_REPLICATE",
                          f"{name}, {sname}", mvt.imorph(im, se, "diff"),
                          cv2.morphologyEx(im, cv2.MORPH_GRADIENT, k,
                                           borderType=cv2.BORDER_REPLICATE), 0)
            yield compare("imorph max edge=none", "cv2.dilate default border",
                          f"{name}, {sname}", mvt.imorph(im, se, "max", "none"),
                          cv2.dilate(im, k), 0)


@check
def iopen_iclose_vs_references():
    import cv2

    cam = _camera()
    for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE)):
        fp = se > 0
        k = fp.astype(np.uint8)
        yield compare("iopen", "scipy.ndimage.grey_opening mode=nearest", f"camera, {sname}",
                      mvt.iopen(cam, se), ndi.grey_opening(cam, footprint=fp, mode="nearest"), 0)
        yield compare("iclose", "scipy.ndimage.grey_closing mode=nearest", f"camera, {sname}",
                      mvt.iclose(cam, se), ndi.grey_closing(cam, footprint=fp, mode="nearest"), 0)
        yield compare("iopen", "cv2.morphologyEx MORPH_OPEN BORDER_REPLICATE", f"camera, {sname}",
                      mvt.iopen(cam, se),
                      cv2.morphologyEx(cam, cv2.MORPH_OPEN, k, borderType=cv2.BORDER_REPLICATE), 0)
        yield compare("iclose N=2 edge=none", "cv2.morphologyEx MORPH_CLOSE iterations=2",
                      f"camera, {sname}", mvt.iclose(cam, se, 2, edge="none"),
                      cv2.morphologyEx(cam, cv2.MORPH_CLOSE, k, iterations=2), 0)


@check
def irank_vs_references():
    import cv2
    import skimage.filters.rank as skrank

    cam = _camera()
    rnd = _random()
    for name, im in (("camera uint8", cam), ("random float64", rnd)):
        for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE)):
            fp = se > 0
            n = int(fp.sum())
            for order in (1, 12, (n + 1) // 2, n):
                yield compare("irank", f"scipy.ndimage.rank_filter rank={order - 1} nearest",
                              f"{name}, {sname}, order {order}", mvt.irank(im, order, se),
                              ndi.rank_filter(im, order - 1, footprint=fp, mode="nearest"), 0)
    # scikit-image leaves outside pixels out of the window; compare away from the border
    for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE)):
        fp = (se > 0).astype(np.uint8)
        n = int(fp.sum())
        r = se.shape[0] // 2
        inner = (slice(r, -r), slice(r, -r))
        yield compare("irank median", "skimage.filters.rank.median", f"camera, {sname}, interior",
                      mvt.irank(cam, (n + 1) // 2, se)[inner], skrank.median(cam, fp)[inner], 0)
        yield compare("irank 1 / N", "skimage.filters.rank.minimum / maximum",
                      f"camera, {sname}, edge=none",
                      np.stack([mvt.irank(cam, 1, se, edge="none"),
                                mvt.irank(cam, n, se, edge="none")]),
                      np.stack([skrank.minimum(cam, fp), skrank.maximum(cam, fp)]), 0)
    yield compare("irank 13 of 5x5", "cv2.medianBlur ksize=5", "camera uint8",
                  mvt.irank(cam, 13, SQUARE), cv2.medianBlur(cam, 5), 0)


def _moment_filter(im, fp, f):
    return ndi.generic_filter(im, f, footprint=fp, mode="nearest")


@check
def ivar_vs_generic_filter():
    im = _random((48, 64))
    big = im + 1e6
    for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE)):
        fp = se > 0
        n = int(fp.sum())
        var = _moment_filter(im, fp, lambda v: np.var(v, ddof=1))
        yield compare("ivar var", "generic_filter np.var(ddof=1)", f"random, {sname}",
                      mvt.ivar(im, se, "var"), var, 1e-9, relative=True)
        yield compare("ivar var", "generic_filter np.var(ddof=1) of the image",
                      f"random + 1e6, {sname}", mvt.ivar(big, se, "var"), var, 1e-9,
                      relative=True, detail="no cancellation: the same variance as without the "
                      "offset")
        skew = _moment_filter(im, fp, scipy.stats.skew)
        kurt = _moment_filter(im, fp, lambda v: scipy.stats.kurtosis(v, fisher=False))
        yield compare("ivar skew", "generic_filter scipy.stats.skew", f"random, {sname}",
                      mvt.ivar(im, se, "skew"), skew, 1e-9, relative=True)
        yield compare("ivar kurt", "generic_filter scipy.stats.kurtosis(fisher=False)",
                      f"random, {sname}", mvt.ivar(im, se, "kurt"), kurt, 1e-9, relative=True)
        # Release 2 returned N/(N-1) * m3 and N/(N-1) * m4, not standardised
        m2 = _moment_filter(im, fp, lambda v: np.mean((v - v.mean()) ** 2))
        r2skew = _moment_filter(im, fp, lambda v: np.mean((v - v.mean()) ** 3)) * n / (n - 1)
        yield compare("ivar skew * sigma^3 * N/(N-1)", "Release 2 formula N/(N-1) m3",
                      f"random, {sname}", mvt.ivar(im, se, "skew") * m2 ** 1.5 * n / (n - 1),
                      r2skew, 1e-9, relative=True,
                      intended_difference="mvt returns the standardised skewness m3/m2^1.5 "
                      "(as scipy.stats.skew and MATLAB skewness); Release 2 returned N/(N-1) m3")
        r2kurt = _moment_filter(im, fp, lambda v: np.mean((v - v.mean()) ** 4)) * n / (n - 1)
        yield compare("ivar kurt * sigma^4 * N/(N-1)", "Release 2 formula N/(N-1) m4",
                      f"random, {sname}", mvt.ivar(im, se, "kurt") * m2 ** 2 * n / (n - 1),
                      r2kurt, 1e-9, relative=True,
                      intended_difference="mvt returns the kurtosis m4/m2^2 (as "
                      "scipy.stats.kurtosis(fisher=False) and MATLAB kurtosis); Release 2 "
                      "returned N/(N-1) m4")


@check
def iwindow_vs_generic_filter():
    im = _random((48, 64))
    cam = _camera()[100:164, 200:280]
    for sname, se in (("5x5", SQUARE), ("kcircle(3)", CIRCLE), ("annulus [1 3]",
                                                                 mvt.kcircle([1, 3]))):
        fp = se > 0
        for f, tol in ((np.mean, 1e-12), (np.std, 1e-9), (np.median, 0), (np.max, 0)):
            yield compare(f"iwindow np.{f.__name__}", f"generic_filter np.{f.__name__}",
                          f"random, {sname}", mvt.iwindow(im, se, f),
                          _moment_filter(im, fp, f), tol, relative=tol > 0)
        yield compare("iwindow np.median", "generic_filter np.median mode=wrap",
                      f"camera patch, {sname}", mvt.iwindow(cam, se, np.median, "wrap"),
                      ndi.generic_filter(cam.astype(float), np.median, footprint=fp,
                                         mode="wrap"), 0)
        g = lambda v: v[0] - v[-1]  # noqa: E731 - any function: the raster order must agree
        yield compare("iwindow first - last", "generic_filter (same function)",
                      f"random, {sname}", mvt.iwindow(im, se, g), _moment_filter(im, fp, g), 0)
