"""Colour kernels: a 3x3 matrix applied to every row of an (N, 3) array (rgb2xyz).

NumPy's ``rgb @ M.T`` on an ``(H, W, 3)`` image is a batch of tiny matrix products and several
times slower than one pass over the pixels; this is that pass.
"""

import numpy as np


#pythran export apply3x3(float64[:, :] order(C), float64[:, :] order(C))
def apply3x3(rows, m):
    """``out[i] = m @ rows[i]`` for an ``(N, 3)`` C-contiguous float64 ``rows`` and a ``(3, 3)``
    ``m``; the sum in each element is taken left to right, as ``m[j, 0] r + m[j, 1] g + ...``."""
    n = rows.shape[0]
    out = np.empty((n, 3))
    m00, m01, m02 = m[0, 0], m[0, 1], m[0, 2]
    m10, m11, m12 = m[1, 0], m[1, 1], m[1, 2]
    m20, m21, m22 = m[2, 0], m[2, 1], m[2, 2]
    for i in range(n):
        r = rows[i, 0]
        g = rows[i, 1]
        b = rows[i, 2]
        out[i, 0] = m00 * r + m01 * g + m02 * b
        out[i, 1] = m10 * r + m11 * g + m12 * b
        out[i, 2] = m20 * r + m21 * g + m22 * b
    return out
