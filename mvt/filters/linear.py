"""Linear filters: ismooth, ilaplace, isobel, ipyramid, ishrink.

Every filter here is MATLAB's ``conv2(im, K, 'same')`` as Release 2 used it: a true convolution
(the kernel is flipped), zero padding outside the image (so borders darken), the result the same
size as the image (:mod:`mvt.filters._conv`). The Gaussian and Sobel kernels are separable, so
they are applied as two 1-D passes (the compiled kernel ``mvt/_kernels/_sepconv.py``) instead of
one 2-D convolution; the result is the same up to rounding.

Every computed image is float64, whatever the input dtype (CONVENTIONS 3): uint8 input never
wraps or saturates.

References
----------
Machine Vision Toolbox Release 2 manual: ismooth, ilaplace, isobel, ipyramid, ishrink.
"""

from __future__ import annotations

import functools
import math
from typing import Any, NamedTuple

import numpy as np

from .. import _kernels
from .._kernels import load, run_bands
from .._util import as_array, check_image, check_int, check_real, describe, new_image
from ._conv import conv2, kernel_input, separable, sepconv_band, sepconv_cost

__all__ = ["SobelGradients", "ilaplace", "ipyramid", "ishrink", "ismooth", "isobel"]


# The widest 1-D Gaussian (2**21 + 1 taps, 16 MB): sigma=1e300 reached NumPy's "Maximum allowed
# size exceeded", naming no function (found by the atheris filters harness, issue 26).
MAX_HALF_WIDTH = 1 << 20


@functools.lru_cache(maxsize=32)
def _gauss1d(sigma: float, func: str = "ismooth") -> np.ndarray:
    """The 1-D factor ``g`` of ``kgauss(sigma) == outer(g, g)``: half-width ``ceil(2 sigma)``,
    unit sum; read-only, as it is kept for the next call with that ``sigma`` (making it took
    9 us of ipyramid's 280 at 512x512)."""
    w = math.ceil(2 * sigma)
    if w > MAX_HALF_WIDTH:
        raise ValueError(f"{func}: argument 'sigma' = {sigma!r} needs a kernel of half-width "
                         f"{w}, more than {MAX_HALF_WIDTH}")
    x = np.arange(-w, w + 1, dtype=np.float64)
    g = np.exp(-(x**2) / (2 * sigma**2))
    g /= g.sum()
    g.flags.writeable = False
    return g


def _smooth(im: np.ndarray, sigma: float) -> np.ndarray:
    """``conv2(im, kgauss(sigma), 'same')`` on every plane, as two 1-D passes (float64)."""
    g = _gauss1d(sigma)
    return separable(im, g, g)


def ismooth(im: Any, sigma: float) -> np.ndarray:
    """Gaussian smoothing of every plane of an image.

    Each plane is convolved with ``kgauss(sigma)`` (half-width ``ceil(2*sigma)``, unit sum), with
    zero padding outside the image, as MATLAB ``conv2(im, K, 'same')``: pixels within
    ``ceil(2*sigma)`` of the border are darkened by the black surround.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image of any real dtype (uint8 keeps its 0..255 values).
    sigma : float
        Standard deviation of the Gaussian in pixels, > 0.

    Returns
    -------
    (H, W) or (H, W, P) ndarray of float64
        The smoothed image.

    Raises
    ------
    TypeError
        If ``im`` is not a real numeric array or ``sigma`` is not a real number.
    ValueError
        If ``im`` is not 2-D or 3-D or ``sigma`` is not > 0.

    See Also
    --------
    mvt.kgauss, scipy.ndimage.gaussian_filter

    Notes
    -----
    The kernel is separable, ``kgauss(sigma) == outer(g, g)``, so the filter runs as a column pass
    and a row pass with the 1-D factor ``g``: ``2(2w+1)`` instead of ``(2w+1)**2`` multiplications
    per pixel, in one compiled sweep (``mvt/_kernels/_sepconv.py``) with a two-row buffer, on
    several threads for a large image (``mvt.set_num_threads``; the same result). It equals
    ``scipy.ndimage.convolve(im, mvt.kgauss(sigma), mode='constant')`` to rounding
    (``validation/checks/filters.py``).

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``ismooth``.

    Examples
    --------
    >>> import numpy as np, mvt
    >>> im = np.zeros((7, 7)); im[3, 3] = 1
    >>> out = ismooth(im, 1)                # the impulse response is the kernel itself
    >>> bool(np.allclose(out[1:6, 1:6], mvt.kgauss(1)))
    True
    >>> ismooth(np.full((3, 3), 255, np.uint8), 1)[1, 1] < 255   # zero border darkens
    np.True_
    """
    im = check_image(im, "ismooth")
    sigma = check_real(sigma, "ismooth", "sigma", positive=True)
    return _smooth(im, sigma)


def ilaplace(im: Any) -> np.ndarray:
    """Laplacian filtering of every plane of an image.

    Each plane is convolved with ``klaplace() = [[0, -1, 0], [-1, 4, -1], [0, -1, 0]]`` with zero
    padding outside the image, as MATLAB ``conv2(im, klaplace, 'same')``. The centre weight is
    positive, so the result is ``4 I(y, x)`` minus the four neighbours: positive on the bright
    side of an edge, negative on the dark side.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image of any real dtype.

    Returns
    -------
    (H, W) or (H, W, P) ndarray of float64

    Raises
    ------
    TypeError
        If ``im`` is not a real numeric array.
    ValueError
        If ``im`` is not 2-D or 3-D.

    See Also
    --------
    mvt.klaplace, mvt.klog, zcross

    Notes
    -----
    The five-point stencil is computed in one compiled pass over the zero-padded image
    (``mvt/_kernels/_laplace.py``), exactly the 3x3 convolution with zero padding.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``ilaplace``.

    Examples
    --------
    >>> import numpy as np
    >>> ilaplace(np.ones((3, 4)))     # inside a constant region 0; the zero border shows
    array([[2., 1., 1., 2.],
           [1., 0., 0., 1.],
           [2., 1., 1., 2.]])
    """
    im = check_image(im, "ilaplace")
    from .._kernels import load

    kernel = load("_laplace")
    h, w = im.shape[:2]
    padded = new_image((h + 2, w + 2), zero=True)
    plane = new_image((h, w))
    if im.ndim == 2:
        padded[1:-1, 1:-1] = im
        kernel.laplace(padded, plane)
        return plane
    out = new_image(im.shape)
    for p in range(im.shape[2]):
        padded[1:-1, 1:-1] = im[..., p]
        kernel.laplace(padded, plane)
        out[..., p] = plane
    return out


class SobelGradients(NamedTuple):
    """The two gradient images of :func:`isobel` (``gradients=True``), float64, image-sized.

    ``ih`` is the horizontal gradient (positive where intensity increases to the right, i.e. with
    the column ``x``), ``iv`` the vertical gradient (positive where it increases downward, with the
    row ``y``).
    """

    ih: np.ndarray
    iv: np.ndarray


def isobel(im: Any, Dx: Any = None, *, gradients: bool = False) -> np.ndarray | SobelGradients:
    """Sobel gradient magnitude, or the horizontal and vertical gradients, of a greyscale image.

    Parameters
    ----------
    im : (H, W) array_like
        Greyscale image of any real dtype.
    Dx : 2-D array_like, optional
        An x-derivative kernel used instead of the Sobel kernel; its transpose is the
        y-derivative kernel. Both are convolved (flipped) with the image, like the default.
    gradients : bool, default False
        ``False``: return the gradient magnitude ``sqrt(ih**2 + iv**2)`` (the manual's
        ``Is = isobel(I)``). ``True``: return both gradients as a :class:`SobelGradients` named
        tuple ``(ih, iv)`` (the manual's ``[ih, iv] = isobel(I)``).

    Returns
    -------
    (H, W) ndarray of float64, or SobelGradients
        The magnitude, or ``SobelGradients(ih, iv)``.

    Raises
    ------
    TypeError
        If ``im`` or ``Dx`` is not a real numeric array.
    ValueError
        If ``im`` is not 2-D (use :func:`mvt.imono` first for colour) or ``Dx`` is not a
        non-empty 2-D kernel.

    Notes
    -----
    The default horizontal kernel is the manual's ``[[-1, 0, 1], [-2, 0, 2], [-1, 0, 1]]``
    *correlated* with the image (Release 2 stored it flipped and convolved it, which is the same):

    ``ih(y, x) = [I(y-1, x+1) + 2 I(y, x+1) + I(y+1, x+1)]
    - [I(y-1, x-1) + 2 I(y, x-1) + I(y+1, x-1)]``

    so a ramp rising by 1 grey level per pixel to the right gives ``ih = 8`` (the Sobel kernel is
    not normalised, as in the manual, OpenCV and SciPy). Outside the image is zero (MATLAB
    ``conv2(..., 'same')``), so the border rows and columns see an edge against black. The
    default kernels run as one compiled pass (``mvt/_kernels/_sobel.py``); a user kernel ``Dx``
    as a 2-D convolution.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``isobel``.

    Examples
    --------
    >>> import numpy as np
    >>> ramp = np.tile(np.arange(5.0), (5, 1))         # increases to the right
    >>> ih, iv = isobel(ramp, gradients=True)
    >>> float(ih[2, 2]), float(iv[2, 2])
    (8.0, 0.0)
    >>> float(isobel(ramp)[2, 2])
    8.0
    """
    im = check_image(im, "isobel", ndim=(2,))
    if not isinstance(gradients, (bool, np.bool_)):
        raise TypeError(f"isobel: argument 'gradients' must be True or False, "
                        f"got {describe(gradients)}")
    if Dx is None:
        # the 3x3 Sobel stencils in one compiled pass over the zero-padded image
        # (mvt/_kernels/_sobel.py); the magnitude is computed without storing ih and iv
        from .._kernels import load

        kernel = load("_sobel")
        padded = new_image((im.shape[0] + 2, im.shape[1] + 2), zero=True)
        padded[1:-1, 1:-1] = im
        if not gradients:
            mag = new_image(im.shape)
            kernel.sobel_mag(padded, mag)
            return mag
        ih, iv = new_image(im.shape), new_image(im.shape)
        kernel.sobel_xy(padded, ih, iv)
        return SobelGradients(ih, iv)
    if isinstance(Dx, (str, bytes)):
        raise TypeError(f"isobel: argument 'Dx' must be a 2-D kernel, got {describe(Dx)}")
    k = as_array(Dx, "isobel", "Dx")
    if k.dtype.kind not in "biuf":
        raise TypeError(f"isobel: argument 'Dx' must be a real 2-D kernel, got {describe(k)}")
    if k.ndim != 2 or k.size == 0:
        raise ValueError(f"isobel: argument 'Dx' must be a non-empty 2-D kernel, "
                         f"got {describe(k)}")
    if not np.all(np.isfinite(k)):
        raise ValueError("isobel: argument 'Dx' must be finite")
    ih = conv2(im, k)
    iv = conv2(im, k.T)
    if gradients:
        return SobelGradients(ih, iv)
    np.multiply(ih, ih, out=ih)
    np.multiply(iv, iv, out=iv)
    ih += iv
    return np.sqrt(ih, out=ih)


def ipyramid(im: Any, sigma: float = 1, N: int | None = None) -> list[np.ndarray]:
    """Gaussian pyramid: repeated smoothing and decimation by 2.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image of any real dtype; every plane is processed.
    sigma : float, default 1
        Standard deviation of the Gaussian applied before each decimation, pixels, > 0.
    N : int, optional
        Number of decimation steps, >= 0. Default: as many as it takes to reach a 1x1 image,
        ``ceil(log2(max(H, W)))``.

    Returns
    -------
    list of N+1 ndarrays
        ``p[0]`` is a copy of the input in its own dtype (Release 2: ``p{1} = im``);
        ``p[i+1]``, float64, is ``p[i]`` smoothed with ``kgauss(sigma)`` (zero padding, as
        :func:`ismooth`) with its even-numbered rows and columns kept, so its size is
        ``ceil(h/2) x ceil(w/2)`` of the previous level.

    Raises
    ------
    TypeError
        If an argument has the wrong type.
    ValueError
        If ``im`` is not 2-D or 3-D, ``sigma`` is not > 0 or ``N`` is negative.

    See Also
    --------
    ishrink, ismooth, mvt.kgauss

    Notes
    -----
    The manual says that without ``N`` the decomposition "continues down to a 1x1 image".
    Release 2's code instead took ``floor(log2(min(H, W)))`` steps, which stops at 1x1 only for
    square power-of-two images (a 600x600 image ended at 2x2); mvt follows the manual and gives the
    same levels as Release 2 whenever Release 2 reached 1x1. Release 2 accepted only greyscale
    images; mvt processes every plane.

    ``p[0]`` selects the input's pixels and computes nothing, so it keeps the input's dtype
    (CONVENTIONS 3, as Release 2 returned ``im`` itself); it is a copy, so changing it leaves
    the input alone. ``p[0].astype(float)`` gives the float64 level.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``ipyramid``.

    Examples
    --------
    >>> import numpy as np
    >>> p = ipyramid(np.ones((512, 512)))
    >>> len(p), p[1].shape, p[-1].shape
    (10, (256, 256), (1, 1))
    >>> [q.shape[0] for q in ipyramid(np.ones((600, 300)))]
    [600, 300, 150, 75, 38, 19, 10, 5, 3, 2, 1]
    """
    im = check_image(im, "ipyramid")
    sigma = check_real(sigma, "ipyramid", "sigma", positive=True)
    if N is None:
        N = math.ceil(math.log2(max(im.shape[0], im.shape[1])))
    N = check_int(N, "ipyramid", "N", min=0)
    kernel = load("_sepconv")
    g = _gauss1d(sigma, "ipyramid")
    source = kernel_input(im)   # uint8 and float64 as they are, others as exact float64
    five = g.size == 5
    cost = sepconv_cost(g.size, g.size, 2)
    # a level cheaper than this is one band, as run_bands would make, without the calls around
    # it (~10 levels of a 512x512 image)
    small = 2 * _kernels._MIN_BAND_NS

    def band(p: np.ndarray, q: np.ndarray, y0: int, y1: int) -> None:
        # output rows y0:y1 of level q from plane p; five taps (sigma = 1) go to pyramid5
        # (the same sums as sepconv, to the bit, in less time)
        if five:
            kernel.pyramid5(p, g, y0, y1, q[y0:y1])
        else:
            sepconv_band(kernel, p, g, g, 0, 2, y0, q[y0:y1])

    def levels(plane: np.ndarray) -> list[np.ndarray]:
        out = []
        for _ in range(N):
            shape = ((plane.shape[0] + 1) // 2, (plane.shape[1] + 1) // 2)
            if shape[0] * shape[1] * cost < small:
                level = np.empty(shape)    # pyramid5 and sepconv write every value
                band(plane, level, 0, shape[0])
            else:
                level = new_image(shape)
                run_bands(lambda y0, y1, p=plane, q=level: band(p, q, y0, y1),
                          *level.shape, cost)
            out.append(level)
            plane = level
        return out

    if im.ndim == 2:
        return [im.copy(), *levels(np.ascontiguousarray(source))]
    planes = [levels(np.ascontiguousarray(source[..., c])) for c in range(im.shape[2])]
    return [im.copy(), *(np.stack(level, axis=2) for level in zip(*planes, strict=True))]


def ishrink(im: Any, sigma: float = 2, N: int = 2) -> np.ndarray:
    """Smooth and decimate an image: a lower-resolution version.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image of any real dtype; every plane is processed.
    sigma : float, default 2
        Standard deviation of the Gaussian smoothing, pixels, > 0 (the manual's default).
    N : int, default 2
        Decimation factor, >= 1: rows and columns ``0, N, 2N, ...`` are kept.

    Returns
    -------
    (ceil(H/N), ceil(W/N)[, P]) ndarray of float64

    Raises
    ------
    TypeError
        If an argument has the wrong type.
    ValueError
        If ``im`` is not 2-D or 3-D, ``sigma`` is not > 0 or ``N`` < 1.

    See Also
    --------
    ipyramid, ismooth

    Notes
    -----
    The image is first smoothed as :func:`ismooth` (``kgauss(sigma)``, zero padding). The manual
    gives the default ``sigma = 2``; Release 2's code used ``sigma = 1``. mvt follows the manual
    (docs/differences-from-r2.md): pass ``sigma=1`` for Release 2's default result.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``ishrink``.

    Examples
    --------
    The manual's example, on a 512x512 image:

    >>> import numpy as np
    >>> ishrink(np.zeros((512, 512), np.uint8), 2, 4).shape
    (128, 128)
    """
    im = check_image(im, "ishrink")
    sigma = check_real(sigma, "ishrink", "sigma", positive=True)
    N = check_int(N, "ishrink", "N", min=1)
    # a step past the image keeps only its first pixel, as the image's own size does; the
    # kernel takes the step as a C long
    N = min(N, max(im.shape[0], im.shape[1], 1))
    g = _gauss1d(sigma, "ishrink")
    return separable(im, g, g, step=N)   # only the kept pixels are computed
