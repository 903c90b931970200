"""Monadic (pixel-wise) operations: igamma, imono, inormhist, istretch.

Each output pixel depends only on the input pixel's value (and, for inormhist and istretch, on
statistics of the whole image). Computed images are float64 (CONVENTIONS 3).

References
----------
Machine Vision Toolbox Release 2 manual: igamma, imono, inormhist, istretch.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import check_choice, check_image, check_out, check_real, new_image

__all__ = ["igamma", "imono", "inormhist", "istretch"]


def _default_maxval(dtype: np.dtype) -> float:
    if dtype.kind in "iu":
        return float(np.iinfo(dtype).max)
    return 1.0  # float and bool


def igamma(im: Any, gamma: float, maxval: float | None = None) -> np.ndarray:
    """Gamma correction: ``maxval * (im / maxval) ** gamma`` on every plane.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image with values in ``0..maxval``, any real dtype.
    gamma : float
        The exponent, > 0. ``gamma < 1`` brightens the mid-tones, ``gamma > 1`` darkens them;
        0 and ``maxval`` are fixed points.
    maxval : float, optional
        The value of white, > 0. Default by dtype: 1 for float and bool images, 255 for uint8,
        65535 for uint16 (in general the largest value of an integer dtype).

    Returns
    -------
    ndarray of float64, same shape as ``im``
        In ``0..maxval`` when the input is.

    Raises
    ------
    TypeError
        If an argument has the wrong type.
    ValueError
        If ``gamma`` or ``maxval`` is not > 0, or the image has negative values (a negative
        number has no real non-integer power).

    Notes
    -----
    The manual says ``maxval`` defaults to 1. Release 2's code used 256 (not 255) when the image
    had values above 1, and failed otherwise. mvt takes the default from the dtype, so that
    white stays white: uint8 255 maps to 255 (docs/differences-from-r2.md). Pass ``maxval=256``
    for Release 2's result on a 0..255 image. NaN stays NaN.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``igamma``.

    Examples
    --------
    >>> import numpy as np
    >>> igamma(np.array([[0, 64, 255]], np.uint8), 0.5).round(3)
    array([[  0.  , 127.75, 255.  ]])
    >>> igamma(np.array([0.25, 1.0]).reshape(1, 2), 2)
    array([[0.0625, 1.    ]])
    """
    im = check_image(im, "igamma")
    gamma = check_real(gamma, "igamma", "gamma", positive=True)
    if maxval is None:
        maxval = _default_maxval(im.dtype)
    maxval = check_real(maxval, "igamma", "maxval", positive=True)
    x = np.asarray(im, dtype=np.float64)
    if np.any(x < 0):
        raise ValueError(f"igamma: argument 'im' must be non-negative, got a minimum of "
                         f"{np.nanmin(x)!r}")
    return (x / maxval) ** gamma * maxval


# Luma weights (R, G, B) of the two weighted methods, as integers over a denominator
_WEIGHTS = {
    "rec601": ((299, 587, 114), 1000),      # ITU-R BT.601: MATLAB rgb2gray, OpenCV, MVT 2009+
    "rec709": ((2125, 7154, 721), 10000),   # ITU-R BT.709 as scikit-image's rgb2gray
}


# the time of the mono kernel per output pixel of uint8 RGB, in ns, for run_bands (measured
# here on one thread at 2048x2048: 0.67 into an output written before, 1.4 into a fresh one)
_MONO_NS = 0.9
# inormhist's kernels per pixel of uint8, in ns, for run_bands (measured here at 2048x2048, one
# thread: level_counts ~0.25, apply_lut into a fresh float64 image ~0.9)
_COUNT_NS = 0.25
_LUT_NS = 0.9


def imono(rgb: Any, *, method: str = "rec601", out: np.ndarray | None = None) -> np.ndarray:
    """Convert a colour image to greyscale.

    Parameters
    ----------
    rgb : (H, W, 3) array_like
        RGB image of any real dtype.
    method : {"rec601", "rec709", "value"}, default "rec601"
        ``"rec601"``: the luma ``0.299 R + 0.587 G + 0.114 B`` (ITU-R BT.601), as MATLAB's
        ``rgb2gray``, OpenCV's ``cvtColor(..., COLOR_RGB2GRAY)`` and later releases of the
        toolbox. ``"rec709"``: ``0.2125 R + 0.7154 G + 0.0721 B``, as scikit-image's
        ``rgb2gray``. ``"value"``: ``max(R, G, B)``, the V of HSV, which is what Release 2's
        code meant to return.
    out : (H, W) ndarray, optional
        An array to write the result into, and return: C-contiguous, of the result's dtype
        (float64, or the input's for ``"value"``), not overlapping ``rgb``. For a stream of
        frames of one size, reusing ``out`` saves allocating each result: a new 2048x2048
        float64 array is 32 MiB of fresh pages from the system on every call.

    Returns
    -------
    (H, W) ndarray
        float64 for the weighted methods, on the input's scale (uint8 gives 0..255); the input
        dtype for ``"value"``, which only selects existing values. ``out`` if given.

    Raises
    ------
    TypeError
        If ``rgb`` is not a real numeric array, ``method`` is not a string, or ``out`` is not
        an array of the result's dtype.
    ValueError
        If ``rgb`` is not ``(H, W, 3)``, ``method`` is unknown, or ``out`` has the wrong shape,
        is not C-contiguous and writeable, or overlaps ``rgb``.

    Notes
    -----
    The manual only says "returns the greyscale information" and refers to ``rgb2hsv``.
    Release 2's file was syntactically broken and returned nothing; its intent was HSV's V,
    ``max(R, G, B)``, which makes pure blue as bright as white. mvt's default is the Rec. 601 luma
    because it is a brightness that follows the eye's sensitivity, is what the same author's
    later releases and MATLAB's ``rgb2gray`` use, and equals OpenCV's conversion
    (docs/differences-from-r2.md).

    The weights are decimal fractions (299/1000, ...): for uint8 and uint16 images the
    weighted sum of the levels is computed exactly in integers and scaled once, so the result
    is within an ulp of the exact luma. A large image is computed in bands of rows on several
    threads (``mvt.set_num_threads``; the same result).

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``imono``. ITU-R Recommendation BT.601.

    Examples
    --------
    >>> import numpy as np
    >>> px = np.array([[[255, 0, 0], [0, 0, 255]]], np.uint8)     # red, blue
    >>> imono(px)
    array([[76.245, 29.07 ]])
    >>> imono(px, method="value")
    array([[255, 255]], dtype=uint8)
    >>> grey = np.empty((1, 2))
    >>> imono(px, out=grey) is grey
    True
    """
    rgb = check_image(rgb, "imono", "rgb", ndim=(3,), planes=3)
    method = check_choice(method, ("rec601", "rec709", "value"), "imono", "method")
    if out is not None:
        dtype = rgb.dtype if method == "value" else np.float64
        out = check_out(out, "imono", rgb.shape[:2], dtype, rgb)
    if method == "value":
        return rgb.max(axis=2, out=out)
    from .._kernels import load, run_bands

    weights, denom = _WEIGHTS[method]
    kernel = load("_mono")
    if rgb.dtype in (np.uint8, np.uint16):
        # the exact integer sum, then scaled (mvt/_kernels/_mono.py)
        args = (*(np.int32(w) for w in weights), 1.0 / denom)
        mono = kernel.mono_int
    else:
        rgb = rgb.astype(np.float64, copy=False)
        args = tuple(w / denom for w in weights)
        mono = kernel.mono
    if out is None:
        out = new_image(rgb.shape[:2])
    # one pass over the interleaved pixels, in bands of rows
    rows = np.ascontiguousarray(rgb).reshape(rgb.shape[0], -1)     # (H, 3 W), a view
    run_bands(lambda y0, y1: mono(rows[y0:y1], *args, out[y0:y1]), *out.shape, _MONO_NS)
    return out


def inormhist(im: Any) -> np.ndarray:
    """Histogram normalisation (equalisation): grey levels spread over 0..255.

    Parameters
    ----------
    im : (H, W) array_like
        Greyscale image of any real dtype and range (uint8, uint16, float 0..1, float
        0..255, ...).

    Returns
    -------
    (H, W) ndarray of float64
        ``255 * (cdf(v) - cdf_min) / (N - cdf_min)`` at each pixel of value ``v``, where
        ``cdf(v)`` is the number of pixels ``<= v``, ``cdf_min`` that of the darkest value and ``N``
        the number of pixels: the darkest level becomes 0, the brightest 255, and the levels in
        between are spaced by their share of the pixels. NaN pixels stay NaN and are not counted.
        An image with a single value (no contrast to spread) gives zeros.

    Raises
    ------
    TypeError
        If ``im`` is not a real numeric array.
    ValueError
        If ``im`` is not 2-D (equalising the planes of a colour image separately changes its
        colours; equalise ``imono(rgb)`` or one plane instead) or contains infinite values.

    Notes
    -----
    This is the standard equalisation (Gonzalez and Woods; OpenCV's ``equalizeHist`` is the same
    mapping rounded to uint8). The histogram has one bin per distinct value, so integer images
    of any depth and float images of any range are equalised without truncation. Release 2
    truncated values to 256 integer bins 0..255 (float images in 0..1 all fell in bin 0, values
    outside 0..255 became NaN) and mapped the darkest level to ``255 * count / N`` instead of 0;
    see docs/differences-from-r2.md.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``inormhist``.

    Examples
    --------
    >>> import numpy as np
    >>> inormhist(np.array([[10, 10, 20, 200]], np.uint8))
    array([[  0. ,   0. , 127.5, 255. ]])
    """
    im = check_image(im, "inormhist", ndim=(2,))
    if im.dtype.kind in "ub" and im.dtype.itemsize <= 2:
        # integer levels: a direct histogram, then a look-up table (mvt/_kernels/_mono.py)
        from .._kernels import load, run_bands

        kern = load("_mono")
        levels = np.ascontiguousarray(im.view(np.uint8) if im.dtype.kind == "b" else im)
        nbins = 256 if levels.dtype == np.uint8 else 65536
        # the histogram by bands of rows, added: integer counts, the same whatever the bands
        parts: dict[int, np.ndarray] = {}

        def count(y0: int, y1: int) -> None:
            parts[y0] = kern.level_counts(levels[y0:y1], nbins)

        run_bands(count, *levels.shape, _COUNT_NS)
        counts = parts.pop(0)
        for p in parts.values():
            counts = counts + p
        cdf = np.cumsum(counts)
        cdf_min = cdf[counts > 0][0]
        denom = cdf[-1] - cdf_min
        if denom == 0:
            return np.zeros(im.shape)
        lut = (cdf - cdf_min) * (255.0 / denom)
        out = new_image(im.shape)
        run_bands(lambda y0, y1: kern.apply_lut(levels[y0:y1], lut, out[y0:y1]), *out.shape,
                  _LUT_NS)
        return out
    x = np.asarray(im, dtype=np.float64)
    if np.any(np.isinf(x)):
        raise ValueError("inormhist: argument 'im' contains infinite values")
    ok = ~np.isnan(x)
    out = np.full(im.shape, np.nan)
    values, inverse, counts = np.unique(x[ok], return_inverse=True, return_counts=True)
    if values.size == 0:
        return out
    cdf = np.cumsum(counts)
    denom = cdf[-1] - cdf[0]
    if denom == 0:
        out[ok] = 0.0
        return out
    out[ok] = ((cdf - cdf[0]) * (255.0 / denom))[inverse]
    return out


def istretch(im: Any, newmax: float = 1) -> np.ndarray:
    """Linear normalisation to the range 0..newmax.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image of any real dtype.
    newmax : float, default 1
        The value the image maximum is mapped to (the minimum goes to 0). May be negative or 0.

    Returns
    -------
    ndarray of float64, same shape as ``im``
        ``(im - min) / (max - min) * newmax`` with ``min`` and ``max`` over all planes jointly
        (so colours keep their balance). A constant image gives zeros. NaN pixels stay NaN and
        are ignored by ``min`` and ``max``.

    Raises
    ------
    TypeError
        If an argument has the wrong type.
    ValueError
        If the image contains infinite values or ``newmax`` is not finite.

    Notes
    -----
    Release 2 returned ``0/0 = NaN`` everywhere for a constant image; mvt returns zeros
    (docs/differences-from-r2.md).

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``istretch``.

    Examples
    --------
    >>> import numpy as np
    >>> istretch(np.array([[10, 20, 30]], np.uint8))
    array([[0. , 0.5, 1. ]])
    >>> istretch(np.array([[10, 20, 30]], np.uint8), 255)
    array([[  0. , 127.5, 255. ]])
    >>> istretch(np.full((1, 2), 7))
    array([[0., 0.]])
    """
    im = check_image(im, "istretch")
    newmax = check_real(newmax, "istretch", "newmax")
    x = np.asarray(im, dtype=np.float64)
    if np.any(np.isinf(x)):
        raise ValueError("istretch: argument 'im' contains infinite values")
    if np.all(np.isnan(x)):
        return x.copy()
    lo, hi = np.nanmin(x), np.nanmax(x)
    if hi == lo:
        out = np.zeros_like(x)
        out[np.isnan(x)] = np.nan
        return out
    return (x - lo) * (newmax / (hi - lo))
