"""The 3x3 Sobel gradients and their magnitude in one pass (mvt.filters.linear.isobel).

The wrapper passes the image zero-padded by one pixel on every side, as a C-contiguous float64
``(H+2, W+2)`` array with H, W >= 1 (MATLAB ``conv2(..., 'same')``'s zero border). Each output
is one fused expression over the padded image: no intermediate arrays when compiled. The outputs
are ``(H, W)`` float64 arrays allocated by the wrapper (NumPy puts large arrays on huge pages,
see mvt/_kernels/README.md).
"""

import numpy as np


#pythran export sobel_xy(float64[:,:] order(C), float64[:,:] order(C), float64[:,:] order(C))  # noqa: E501
def sobel_xy(p, ih, iv):
    """``ih``: ``I(x+1) - I(x-1)`` smoothed [1, 2, 1] down the columns, and ``iv``: ``I(y+1) -
    I(y-1)`` smoothed along the rows; positive for intensity increasing right / downward."""
    ih[:] = ((p[:-2, 2:] + 2.0 * p[1:-1, 2:] + p[2:, 2:])
             - (p[:-2, :-2] + 2.0 * p[1:-1, :-2] + p[2:, :-2]))
    iv[:] = ((p[2:, :-2] + 2.0 * p[2:, 1:-1] + p[2:, 2:])
             - (p[:-2, :-2] + 2.0 * p[:-2, 1:-1] + p[:-2, 2:]))


#pythran export sobel_mag(float64[:,:] order(C), float64[:,:] order(C))
def sobel_mag(p, out):
    """out = ``sqrt(ih**2 + iv**2)``, without storing ``ih`` and ``iv`` (when compiled)."""
    out[:] = np.sqrt(((p[:-2, 2:] + 2.0 * p[1:-1, 2:] + p[2:, 2:])
                    - (p[:-2, :-2] + 2.0 * p[1:-1, :-2] + p[2:, :-2])) ** 2
                   + ((p[2:, :-2] + 2.0 * p[2:, 1:-1] + p[2:, 2:])
                      - (p[:-2, :-2] + 2.0 * p[:-2, 1:-1] + p[:-2, 2:])) ** 2)
