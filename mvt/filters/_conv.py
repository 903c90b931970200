"""MATLAB ``conv2(A, K, 'same')``: the linear filter every Release 2 function used.

A true convolution (the kernel is flipped) with zero padding outside the image, cropped to the
image size starting at index ``floor(size(K)/2)`` of the full result. For odd-sized kernels this
is the centred result; for even-sized ones it differs from NumPy/SciPy's "same" crop by one
sample (MATLAB ``conv([1 2 3], [1 1], 'same')`` is ``[3 5 3]``). ``scipy.ndimage.convolve`` with
its default origin crops exactly as MATLAB does, for odd and even sizes alike (tests/test_conv.py).
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

__all__ = ["conv2", "conv2_separable"]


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


def conv2_separable(im: np.ndarray, kcol: np.ndarray, krow: np.ndarray) -> np.ndarray:
    """``conv2(im, outer(kcol, krow), 'same')`` as two 1-D passes (every plane; float64)."""
    im = np.asarray(im, dtype=np.float64)
    kcol = np.asarray(kcol, dtype=np.float64).ravel()
    krow = np.asarray(krow, dtype=np.float64).ravel()
    out = ndimage.convolve1d(im, kcol, axis=0, mode="constant", cval=0.0)
    return ndimage.convolve1d(out, krow, axis=1, mode="constant", cval=0.0)
