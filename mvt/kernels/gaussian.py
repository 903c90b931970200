"""Gaussian kernels: kgauss, kdgauss, kdog, klog.

All are ``(2w+1, 2w+1)`` float64 arrays sampled on the integer grid ``x, y = -w..w`` with ``x``
along the columns and ``y`` down the rows, and a default half-width ``w = ceil(2*sigma)`` (as
Release 2's code; the manual says ``2*sigma``, which is the same whenever that is an integer).

References
----------
Machine Vision Toolbox Release 2 manual: kgauss, kdgauss, kdog, klog.
"""

from __future__ import annotations

import math

import numpy as np

from .._util import check_int, check_real

__all__ = ["kdgauss", "kdog", "kgauss", "klog"]

# The largest half-width: a (16385, 16385) float64 kernel takes 2.1 GB. Without a limit a huge
# sigma or w reached NumPy ("Maximum allowed size exceeded", naming no function; issue 26).
MAX_HALF_WIDTH = 1 << 13


def _grid(func: str, sigma: float, w: int | None) -> tuple[np.ndarray, np.ndarray]:
    if w is None:
        w = math.ceil(2 * sigma)
    w = check_int(w, func, "w", min=0, max=MAX_HALF_WIDTH)
    r = np.arange(-w, w + 1, dtype=np.float64)
    return np.meshgrid(r, r)


def kgauss(sigma: float, w: int | None = None) -> np.ndarray:
    """2-D Gaussian kernel with unit sum.

    Parameters
    ----------
    sigma : float
        Standard deviation in pixels, > 0.
    w : int, optional
        Half-width; the kernel is ``(2w+1, 2w+1)``. Default ``ceil(2*sigma)``.

    Returns
    -------
    (2w+1, 2w+1) ndarray of float64
        ``exp(-(x**2 + y**2) / (2 sigma**2))`` normalised to sum 1.

    Examples
    --------
    >>> k = kgauss(1)
    >>> k.shape, round(float(k.sum()), 12)
    ((5, 5), 1.0)
    """
    sigma = check_real(sigma, "kgauss", "sigma", positive=True)
    x, y = _grid("kgauss", sigma, w)
    g = np.exp(-(x**2 + y**2) / (2 * sigma**2))
    return g / g.sum()


def kdgauss(sigma: float, w: int | None = None) -> np.ndarray:
    """Derivative in x of the 2-D Gaussian.

    ``-x / (2 pi sigma**4) * exp(-(x**2 + y**2) / (2 sigma**2))``, the true derivative of the
    unit-volume Gaussian. Convolved with an image (``scipy.signal.convolve2d``, which flips the
    kernel) it gives a positive response where intensity increases to the right; its transpose is
    the derivative in y (positive downward).

    Parameters
    ----------
    sigma : float
        Standard deviation in pixels, > 0.
    w : int, optional
        Half-width; default ``ceil(2*sigma)``.

    Returns
    -------
    (2w+1, 2w+1) ndarray of float64

    Notes
    -----
    Release 2 (and the manual's formula) scaled by ``1/(2 pi sigma**2)`` instead of
    ``1/(2 pi sigma**4)``; the two agree for ``sigma = 1`` (docs/differences-from-r2.md).

    Examples
    --------
    >>> k = kdgauss(1)
    >>> bool(k[2, 0] > 0 > k[2, 4])     # negative x on the left is positive
    True
    """
    sigma = check_real(sigma, "kdgauss", "sigma", positive=True)
    x, y = _grid("kdgauss", sigma, w)
    return -x / (2 * math.pi * sigma**4) * np.exp(-(x**2 + y**2) / (2 * sigma**2))


def kdog(sigma1: float, sigma2: float, w: int | None = None) -> np.ndarray:
    """Difference of Gaussians, ``kgauss(sigma1, w) - kgauss(sigma2, w)``.

    Each Gaussian has unit sum over the kernel, so the difference sums to zero: a band-pass
    kernel that responds to edges and blobs, not to uniform regions.

    Parameters
    ----------
    sigma1, sigma2 : float
        Standard deviations in pixels, > 0.
    w : int, optional
        Half-width; default ``ceil(2 * max(sigma1, sigma2))``.

    Returns
    -------
    (2w+1, 2w+1) ndarray of float64

    Notes
    -----
    Release 2 subtracted two Gaussians of equal *peak* ``1/(2 pi)``; that kernel has a zero centre,
    no negative lobe and a non-zero sum, so it does not detect edges as the manual says
    (docs/differences-from-r2.md).

    Examples
    --------
    >>> k = kdog(1, 2)
    >>> k.shape, abs(float(k.sum())) < 1e-12
    ((9, 9), True)
    """
    sigma1 = check_real(sigma1, "kdog", "sigma1", positive=True)
    sigma2 = check_real(sigma2, "kdog", "sigma2", positive=True)
    if w is None:
        w = math.ceil(2 * max(sigma1, sigma2))
    w = check_int(w, "kdog", "w", min=0, max=MAX_HALF_WIDTH)
    return kgauss(sigma1, w) - kgauss(sigma2, w)


def klog(sigma: float, w: int | None = None) -> np.ndarray:
    """Laplacian of Gaussian.

    ``-1 / (pi sigma**4) * (1 - r**2 / (2 sigma**2)) * exp(-r**2 / (2 sigma**2))`` with
    ``r**2 = x**2 + y**2``: the Laplacian of the unit-volume Gaussian, negative at the centre.

    Parameters
    ----------
    sigma : float
        Standard deviation in pixels, > 0.
    w : int, optional
        Half-width; default ``ceil(2*sigma)``.

    Returns
    -------
    (2w+1, 2w+1) ndarray of float64

    Notes
    -----
    Release 2 used a half-width of exactly ``2*sigma``, so a non-integer ``2*sigma`` gave an
    off-centre, asymmetric grid; mvt rounds the half-width up (docs/differences-from-r2.md).

    Examples
    --------
    >>> k = klog(1)
    >>> k.shape, round(float(k[2, 2]), 6)
    ((5, 5), -0.31831)
    """
    sigma = check_real(sigma, "klog", "sigma", positive=True)
    x, y = _grid("klog", sigma, w)
    try:            # sigma**4 underflows below ~1e-77 and overflows above ~1e77
        scale = -1 / (math.pi * sigma**4)
    except (ZeroDivisionError, OverflowError):
        scale = math.inf
    if not (math.isfinite(scale) and scale != 0):
        raise ValueError(f"klog: argument 'sigma' = {sigma!r} is too small or too large for "
                         "its kernel to be represented in float64")
    r2 = (x**2 + y**2) / (2 * sigma**2)
    return scale * (1 - r2) * np.exp(-r2)
