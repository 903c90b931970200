"""The Canny edge detector: icanny.

References
----------
Machine Vision Toolbox Release 2 manual, ``icanny``.
J. Canny, "A computational approach to edge detection", IEEE Trans. PAMI 8(6), 1986,
pp. 679-698, doi:10.1109/TPAMI.1986.4767851.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import ndimage

from .._util import check_image, check_real, new_image
from ._conv import kernel_input

__all__ = ["icanny"]

# Release 2 kept the Gaussian samples above 0.5 % of the peak: |x| <= sqrt(2 ln 200) sigma
_CUTOFF = math.sqrt(2 * math.log(200.0))

_EIGHT = np.ones((3, 3), dtype=bool)
# the time of the edges kernel per pixel, in ns, for run_bands (measured here at 2048x2048:
# 10.7 ns with the 9 taps of sigma=1, 14.7 ns with the 15 of sigma=2)
_EDGES_NS = 4.7
_EDGES_NS_PER_TAP = 0.67


def _gauss1d(sigma: float) -> np.ndarray:
    """1-D Gaussian (unit sum) on ``x = -w..w``, ``w = floor(sqrt(2 ln 200) sigma)`` (at least 1):
    the samples above 0.5 % of the peak, as Release 2's icanny."""
    w = max(1, math.floor(_CUTOFF * sigma))
    if w > 1 << 20:                     # as linear.MAX_HALF_WIDTH; NumPy's error named nothing
        raise ValueError(f"icanny: argument 'sigma' = {sigma!r} needs a kernel of half-width "
                         f"{w}, more than {1 << 20}")
    x = np.arange(-w, w + 1, dtype=np.float64)
    g = np.exp(-(x**2) / (2 * sigma**2))
    return g / g.sum()


def _factors(sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """The 1-D factors (smoothing, difference) of the gradient filters: the Gaussian convolved
    with the Sobel smoothing ``[1, 2, 1] / 4`` and with the difference ``[1, 0, -1] / 2``, made
    exactly symmetric and antisymmetric (the kernel relies on it)."""
    g = _gauss1d(sigma)
    smooth = np.convolve(g, [0.25, 0.5, 0.25])
    diff = np.convolve(g, [0.5, 0.0, -0.5])
    return 0.5 * (smooth + smooth[::-1]), 0.5 * (diff - diff[::-1])


def _edge_images(im: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The images ``(im8, imf)`` that the kernel ``_canny.edges`` takes: ``im`` as
    :func:`kernel_input` makes it, C-contiguous, as the uint8 one or the float64 one, and an
    empty ``(0, 0)`` array as the other (one compiled form for both dtypes: half the compile
    time of two)."""
    im = np.ascontiguousarray(kernel_input(im))
    if im.dtype == np.uint8:
        return im, np.zeros((0, 0))
    return np.zeros((0, 0), np.uint8), im


def _gradients(im: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """Gradients ``(gx, gy)`` of a 2-D image smoothed with a Gaussian of ``sigma``, float64.

    The NumPy reference of the first step of the kernel ``_canny.edges``, with its order of
    sums. The smoothed image is differentiated with the Sobel kernels divided by 8, so a ramp
    of slope 1 gives exactly 1 (grey levels per pixel). Both steps are one separable filter
    (true convolution) on the image with its border replicated: for the smoothed image, the
    difference is confined to the outermost ``w + 1`` pixels, and the image edge itself is not
    an edge. ``gx`` is positive where intensity increases to the right, ``gy`` where it
    increases downward. Arguments are not checked (internal helper).
    """
    ks, kd = _factors(sigma)
    r = ks.size // 2
    h, w = im.shape
    p = np.pad(np.asarray(im, dtype=np.float64), r, mode="edge")

    def rows(i: int) -> np.ndarray:      # padded rows i .. i + h - 1, all columns
        return p[i:i + h]

    # down the columns: the centre row, then the pairs of rows r - t above and below it
    cs = ks[r] * rows(r)
    cd = np.zeros_like(cs)
    for t in range(r):
        cs = cs + ks[t] * (rows(2 * r - t) + rows(t))
        cd = cd + kd[t] * (rows(2 * r - t) - rows(t))

    def cols(a: np.ndarray, i: int) -> np.ndarray:
        return a[:, i:i + w]

    gx = np.zeros((h, w))
    gy = ks[r] * cols(cd, r)
    for t in range(r):
        gx = gx + kd[t] * (cols(cs, 2 * r - t) - cols(cs, t))
        gy = gy + ks[t] * (cols(cd, 2 * r - t) + cols(cd, t))
    return gx, gy


def _nms(gx: np.ndarray, gy: np.ndarray, mag: np.ndarray) -> np.ndarray:
    """Non-maximum suppression along the gradient direction: ``mag`` where it is kept, else 0.

    The NumPy reference of the second step of ``_canny.edges`` (same arithmetic, same
    results). The two neighbours one pixel away along ``(gx, gy)`` (x along columns, y down
    rows) are linearly interpolated between the two nearest of the 8 neighbours. A pixel is
    kept when ``mag > 0``, ``mag >= the neighbour up the gradient`` and ``mag > the one down
    it``, so a two-pixel plateau gives one edge pixel, not two. The outermost rows and columns
    are 0.
    """
    h, w = mag.shape
    out = np.zeros_like(mag)
    if h < 3 or w < 3:
        return out
    inner = (slice(1, -1), slice(1, -1))
    m, dx, dy = mag[inner], gx[inner], gy[inner]
    ax, ay = np.abs(dx), np.abs(dy)
    sx = np.where(dx >= 0, 1, -1)
    sy = np.where(dy >= 0, 1, -1)
    rows, cols = np.mgrid[1:h - 1, 1:w - 1]

    def at(dr: np.ndarray | int, dc: np.ndarray | int) -> np.ndarray:
        return mag[rows + dr, cols + dc]

    # t = ay / ax or ax / ay; where both are below 1e-200, mag is 0 and nothing is kept
    t = np.minimum(ax, ay) / np.maximum(np.maximum(ax, ay), 1e-200)
    hor = ax >= ay
    up = (1.0 - t) * np.where(hor, at(0, sx), at(sy, 0)) + t * at(sy, sx)
    down = (1.0 - t) * np.where(hor, at(0, -sx), at(-sy, 0)) + t * at(-sy, -sx)
    out[inner] = np.where((m > 0) & (m >= up) & (m > down), m, 0.0)
    return out


def _hysteresis(e: np.ndarray, th1: float, th0: float) -> np.ndarray:
    """Pixels of ``e`` 8-connected through ``e > th0`` to a seed ``e >= th1`` (boolean).

    The NumPy reference (connected components with ``scipy.ndimage.label``) of the kernel
    ``_canny.hysteresis``, a flood fill that visits only the edge pixels.
    """
    seeds = e >= th1
    candidates = (e > th0) | seeds
    labels, n = ndimage.label(candidates, structure=_EIGHT)
    keep = np.zeros(n + 1, dtype=bool)
    keep[labels[seeds]] = True
    keep[0] = False
    return keep[labels]


def icanny(im: Any, sigma: float = 1, th1: float = 0.5, th0: float = 0.1) -> np.ndarray:
    """Canny edge detector.

    Parameters
    ----------
    im : (H, W) array_like
        Greyscale image of any real dtype (use :func:`mvt.imono` first for colour).
    sigma : float, default 1
        Standard deviation of the Gaussian smoothing, pixels, > 0.
    th1 : float, default 0.5
        Upper hysteresis threshold, as a fraction of the strongest edge, in [0, 1]. Edges start
        at pixels whose normalised strength is ``>= th1``. ``th1 = 0`` skips hysteresis: every
        non-maximum-suppressed edge pixel is returned.
    th0 : float, default 0.1
        Lower hysteresis threshold, a fraction of the strongest edge, in [0, th1]: an edge grows
        through 8-connected pixels whose strength is ``> th0``.

    Returns
    -------
    (H, W) ndarray of float64
        The normalised edge strength (gradient magnitude divided by that of the strongest edge,
        so in (0, 1]) at edge pixels, 0 elsewhere. The outermost rows and columns are 0. An image
        without any gradient gives all zeros.

    Raises
    ------
    TypeError
        If an argument has the wrong type.
    ValueError
        If ``im`` is not 2-D, ``sigma`` is not > 0, a threshold is outside [0, 1], or
        ``th0 > th1`` while ``th1 > 0``.

    See Also
    --------
    isobel, zcross, skimage.feature.canny, cv2.Canny

    Notes
    -----
    1. Smoothing with a Gaussian of ``sigma`` sampled at ``|x| <= floor(sqrt(2 ln 200) sigma)``
       (the samples above 0.5 % of the peak, Release 2's truncation), then gradients ``gx``,
       ``gy`` by the Sobel kernels divided by 8 (grey levels per pixel), all separable, with the
       image border replicated. This is scikit-image's ``canny`` pipeline, so ``sigma`` means the
       same in both.
    2. Non-maximum suppression along the gradient direction: a pixel is kept when its magnitude
       ``sqrt(gx**2 + gy**2)`` is not smaller than the magnitude one pixel up the gradient and
       larger than the one down it, both linearly interpolated between neighbours; this thins
       edges to one pixel. Steps 1 and 2 are one pass over the image in the compiled kernel
       ``mvt/_kernels/_canny.py``, which keeps three rows of gradients (no image-sized
       intermediate), on bands of rows in several threads for a large image (the same result).
    3. Normalisation by the largest kept magnitude, then hysteresis with 8-connectivity (a flood
       fill from the seeds, in the same kernel module).

    This is the detector the manual describes (Canny 1986) with the manual's parameters.
    Release 2's code suppressed non-maxima per axis (a pixel was kept when it was a maximum along
    the row *or* along the column, whatever the gradient direction), which leaves thick and
    doubled diagonal edges, and zeroed an asymmetric margin of 2 and 3 pixels; see
    docs/differences-from-r2.md.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``icanny``. J. Canny, "A computational approach to
    edge detection", IEEE Trans. PAMI 8(6), 1986, pp. 679-698.

    Examples
    --------
    A bright square on a dark background: its outline, one pixel wide.

    >>> import numpy as np
    >>> im = np.zeros((12, 12)); im[3:9, 3:9] = 1
    >>> e = icanny(im)
    >>> float(e.max()), int((e > 0).sum()), bool((e[5, :] > 0).sum() == 2)
    (1.0, 20, True)
    >>> icanny(np.ones((5, 5))).any()      # no gradient, no edges
    np.False_
    """
    im = check_image(im, "icanny", ndim=(2,))
    sigma = check_real(sigma, "icanny", "sigma", positive=True)
    th1 = check_real(th1, "icanny", "th1", nonnegative=True)
    th0 = check_real(th0, "icanny", "th0", nonnegative=True)
    if th1 > 1:
        raise ValueError(f"icanny: argument 'th1' must be in [0, 1], got {th1!r}")
    if th0 > 1:
        raise ValueError(f"icanny: argument 'th0' must be in [0, 1], got {th0!r}")
    if th1 > 0 and th0 > th1:
        raise ValueError(f"icanny: argument 'th0' ({th0!r}) must not exceed 'th1' ({th1!r})")
    if im.dtype.kind == "f" and not np.all(np.isfinite(im)):
        raise ValueError("icanny: argument 'im' contains NaN or infinite values")

    from .._kernels import load, run_bands

    kernel = load("_canny")
    im8, imf = _edge_images(im)
    smooth, diff = _factors(sigma)
    e = new_image(im.shape, zero=True)
    maxima = []   # of each band of rows, computed on several threads

    def band(y0: int, y1: int) -> None:
        maxima.append(kernel.edges(im8, imf, smooth, diff, y0, y1, e))

    run_bands(band, *im.shape, _EDGES_NS + _EDGES_NS_PER_TAP * smooth.size)
    emax = max(maxima)
    if emax <= 0:
        return e
    if th1 == 0:
        e /= emax
    else:
        kernel.hysteresis(e, emax, th1, th0)
    return e
