"""Kernels against SciPy, scikit-image and OpenCV, and against their analytic definitions."""

from __future__ import annotations

import math

import numpy as np

import mvt
from mvt.validation.harness import check, compare


def _impulse_response(filter_func, w: int) -> np.ndarray:
    delta = np.zeros((2 * w + 1, 2 * w + 1))
    delta[w, w] = 1.0
    return filter_func(delta)


@check
def kcircle_vs_skimage_disk():
    from skimage.morphology import disk

    for r in range(1, 13):
        yield compare("kcircle", "skimage.morphology.disk(r)", f"r={r}", mvt.kcircle(r),
                      disk(r), tolerance=0)


@check
def kgauss_vs_scipy_gaussian_filter():
    from scipy import ndimage

    # gaussian_filter's kernel has radius int(truncate*sigma + 0.5) and unit sum: with
    # truncate = w/sigma its impulse response is kgauss(sigma, w), to rounding.
    for sigma in (0.5, 1.0, 1.7, 3.0):
        w = math.ceil(2 * sigma)
        ref = _impulse_response(
            lambda d, s=sigma, t=w / sigma: ndimage.gaussian_filter(d, s, truncate=t,
                                                                    mode="constant"), w)
        yield compare("kgauss", "scipy.ndimage.gaussian_filter(delta, truncate=w/sigma)",
                      f"sigma={sigma}, w={w}", mvt.kgauss(sigma), ref, tolerance=1e-15)


@check
def kdgauss_vs_scipy_gaussian_derivative():
    from scipy import ndimage

    # scipy's order-1 kernel is -x/sigma^2 times the unit-sum sampled Gaussian; with a window
    # wide enough for that sum to equal the continuous 2*pi*sigma^2 it is mvt's kdgauss.
    for sigma in (1.0, 1.5, 2.5):
        w = math.ceil(2 * sigma)
        big = math.ceil(10 * sigma)
        full = _impulse_response(
            lambda d, s=sigma: ndimage.gaussian_filter(d, s, order=(0, 1), truncate=10,
                                                       mode="constant"), big)
        ref = full[big - w:big + w + 1, big - w:big + w + 1]
        yield compare("kdgauss", "scipy.ndimage.gaussian_filter(delta, order=(0, 1))",
                      f"sigma={sigma}", mvt.kdgauss(sigma), ref, tolerance=1e-7, relative=True)


@check
def klog_vs_scipy_gaussian_laplace():
    from scipy import ndimage

    for sigma in (1.0, 1.5, 2.5):
        w = math.ceil(2 * sigma)
        big = math.ceil(10 * sigma)
        full = _impulse_response(
            lambda d, s=sigma: ndimage.gaussian_laplace(d, s, truncate=10, mode="constant"), big)
        ref = full[big - w:big + w + 1, big - w:big + w + 1]
        yield compare("klog", "scipy.ndimage.gaussian_laplace(delta)", f"sigma={sigma}",
                      mvt.klog(sigma), ref, tolerance=1e-6, relative=True)


@check
def klog_vs_analytic_laplacian():
    # The Laplacian of G = exp(-r^2/2s^2)/(2 pi s^2) by central differences of the continuous
    # function (step 1e-3), evaluated on the kernel's grid.
    for sigma in (0.8, 1.0, 2.0):
        w = math.ceil(2 * sigma)
        x, y = np.meshgrid(np.arange(-w, w + 1.0), np.arange(-w, w + 1.0))

        def g(x, y, s=sigma):
            return np.exp(-(x**2 + y**2) / (2 * s**2)) / (2 * math.pi * s**2)

        h = 1e-3
        lap = (g(x + h, y) + g(x - h, y) + g(x, y + h) + g(x, y - h) - 4 * g(x, y)) / h**2
        yield compare("klog", "finite-difference Laplacian of the unit Gaussian", f"sigma={sigma}",
                      mvt.klog(sigma), lap, tolerance=1e-5, relative=True)


@check
def kdog_vs_scipy_difference():
    from scipy import ndimage

    for s1, s2 in ((1, 2), (1.5, 3), (2, 1)):
        w = math.ceil(2 * max(s1, s2))
        ref = _impulse_response(
            lambda d, a=s1, b=s2, w=w: ndimage.gaussian_filter(d, a, truncate=w / a,
                                                               mode="constant")
            - ndimage.gaussian_filter(d, b, truncate=w / b, mode="constant"), w)
        yield compare("kdog", "difference of scipy.ndimage.gaussian_filter impulse responses",
                      f"sigma1={s1}, sigma2={s2}", mvt.kdog(s1, s2), ref, tolerance=1e-15)


@check
def klaplace_vs_opencv():
    import cv2

    # cv2.Laplacian(ksize=1) filters with [[0, 1, 0], [1, -4, 1], [0, 1, 0]]: the negative.
    ref = -_impulse_response(
        lambda d: cv2.Laplacian(d, cv2.CV_64F, ksize=1, borderType=cv2.BORDER_CONSTANT), 1)
    yield compare("klaplace", "-cv2.Laplacian(delta, ksize=1)", "3x3 impulse", mvt.klaplace(),
                  ref, tolerance=0,
                  intended_difference="sign: the manual's kernel has +4 at the centre, OpenCV "
                                      "uses -4; compared after negating OpenCV's")
