"""MATLAB ``conv2(A, K, 'same')``: the linear filter every Release 2 function used.

A true convolution (the kernel is flipped) with zero padding outside the image, cropped to the
image size starting at index ``floor(size(K)/2)`` of the full result. For odd-sized kernels this
is the centred result; for even-sized ones it differs from NumPy/SciPy's "same" crop by one
sample (MATLAB ``conv([1 2 3], [1 1], 'same')`` is ``[3 5 3]``). ``scipy.ndimage.convolve`` with
its default origin crops exactly as MATLAB does, for odd and even sizes alike (tests/test_conv.py).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy import ndimage

from .._kernels import load, run_bands
from .._util import new_image

__all__ = ["conv2", "conv2_separable", "separable"]


def conv2(im: np.ndarray, k: np.ndarray) -> np.ndarray:
    """``conv2(im, k, 'same')`` with zero padding, applied to every plane; float64 result.

    ``im`` is ``(H, W)`` or ``(H, W, P)``; ``k`` is 2-D. Callers validate their arguments.
    """
    im = np.asarray(im, dtype=np.float64)
    k = np.asarray(k, dtype=np.float64)
    if im.ndim == 2:
        return ndimage.convolve(im, k, mode="constant", cval=0.0)
    out = np.empty_like(im)
    for p in range(im.shape[2]):
        out[..., p] = ndimage.convolve(im[..., p], k, mode="constant", cval=0.0)
    return out


# the dtypes the compiled kernels read as they are (others are converted to float64 first)
# The kernels read each pixel as float64 before any arithmetic, so an image of another dtype
# gives the same numbers as its float64 copy; each exported dtype is compiled again, and uint16
# and float32 cost more compile time than their one extra conversion pass.
_KERNEL_DTYPES = (np.float64, np.uint8)


def kernel_input(im: np.ndarray) -> np.ndarray:
    """``im`` in a dtype the compiled filter kernels read exactly: bool as uint8 (a view),
    uint8 and float64 as they are, any other as a float64 copy."""
    if im.dtype == np.bool_:
        return im.view(np.uint8)
    return im if im.dtype in _KERNEL_DTYPES else im.astype(np.float64)


def sepconv_cost(ncol: int, nrow: int, step: int) -> float:
    """The time of the ``_sepconv`` kernel per output pixel, in ns (measured here: 0.12 ns per
    multiply-add, for every dtype; with ``step`` the column pass runs over ``step`` times the
    output width), for :func:`mvt._kernels.run_bands`."""
    return 0.12 * (ncol * step + nrow)


def separable(im: np.ndarray, kcol: np.ndarray, krow: np.ndarray, *, replicate: bool = False,
              step: int = 1, backend: str | None = None) -> np.ndarray:
    """``conv2(kcol, krow, im, 'same')`` on every plane, keeping rows and columns ``::step``.

    The compiled kernel ``mvt/_kernels/_sepconv.py`` does both 1-D passes row by row with a
    two-row buffer, on bands of output rows in threads (the same sums whatever the bands).
    ``replicate`` extends the image by its border pixels instead of zeros. ``im`` is ``(H, W)``
    or ``(H, W, P)`` of any real dtype (read as :func:`kernel_input` says); the result is
    float64. Callers validate.
    """
    kernel = load("_sepconv", backend)
    kcol = np.ascontiguousarray(kcol, dtype=np.float64).ravel()
    krow = np.ascontiguousarray(krow, dtype=np.float64).ravel()
    im = kernel_input(np.asarray(im))
    flag, step = int(bool(replicate)), int(step)

    def one(plane: np.ndarray) -> np.ndarray:
        plane = np.ascontiguousarray(plane)
        # every value is written (no zeros needed: a memset was ~10 % of a 512x512 ismooth)
        out = new_image((-(-plane.shape[0] // step), -(-plane.shape[1] // step)))
        run_bands(lambda y0, y1: sepconv_band(kernel, plane, kcol, krow, flag, step, y0,
                                              out[y0:y1]),
                  *out.shape, sepconv_cost(kcol.size, krow.size, step))
        return out

    if im.ndim == 2:
        return one(im)
    return np.stack([one(im[..., p]) for p in range(im.shape[2])], axis=2)


_NO_UINT8 = np.zeros((0, 1), np.uint8)


def sepconv_band(kernel: Any, plane: np.ndarray, kcol: np.ndarray, krow: np.ndarray,
                 replicate: int, step: int, y0: int, out: np.ndarray) -> None:
    """``kernel.sepconv`` of a uint8 or float64 plane into the output rows ``out`` from
    ``y0`` on: a uint8 plane goes with a ring of ``len(kcol) + 1`` float64 rows of its own
    (one per call, so per thread: the column windows of two output rows), a float64 one as
    the rows themselves."""
    if plane.dtype == np.uint8:
        kernel.sepconv(plane, np.empty((kcol.size + 1, plane.shape[1])), kcol, krow, replicate,
                       step, y0, out)
    else:
        kernel.sepconv(_NO_UINT8, plane, kcol, krow, replicate, step, y0, out)


def conv2_separable(im: np.ndarray, kcol: np.ndarray, krow: np.ndarray) -> np.ndarray:
    """``conv2(im, outer(kcol, krow), 'same')`` as two 1-D passes (every plane; float64)."""
    return separable(im, kcol, krow)
