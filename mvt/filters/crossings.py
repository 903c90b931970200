"""Zero-crossing detection: zcross.

References
----------
Machine Vision Toolbox Release 2 manual, ``zcross``.
D. Marr and E. Hildreth, "Theory of edge detection", Proc. R. Soc. Lond. B 207, 1980,
pp. 187-217, doi:10.1098/rspb.1980.0020.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import check_image

__all__ = ["zcross"]


def zcross(im: Any) -> np.ndarray:
    """Zero crossings: negative pixels next to a non-negative one on the right or below.

    Parameters
    ----------
    im : (H, W) array_like
        A signed greyscale image of any real dtype, typically a Laplacian of Gaussian
        (``mvt.filters._conv.conv2(im, mvt.klog(sigma))`` or :func:`ilaplace` of a smoothed image).

    Returns
    -------
    (H, W) ndarray of bool
        True at pixel ``(y, x)`` where ``im[y, x] < 0`` and ``im[y, x+1] >= 0`` or
        ``im[y+1, x] >= 0``: a transition from negative to non-negative going right or down.

    Raises
    ------
    TypeError
        If ``im`` is not a real numeric array.
    ValueError
        If ``im`` is not 2-D.

    Notes
    -----
    As in the manual, only the transitions to the right and downward are examined, and the
    crossing is marked on the negative side, so each crossing is one pixel wide. NaN compares
    false both ways, so it never makes a crossing. Outside the image there is no neighbour:
    Release 2 padded the last row and column with zeros, which marked every negative pixel of
    the last row and column as a crossing (docs/differences-from-r2.md).

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``zcross``.

    Examples
    --------
    >>> import numpy as np
    >>> zcross(np.array([[-1.0, 2, -3, -4]]))
    array([[ True, False, False, False]])
    >>> zcross(np.array([[-1.0], [0.0]]))[:, 0]       # non-negative below
    array([ True, False])
    """
    im = check_image(im, "zcross", ndim=(2,))
    neg = im < 0
    nonneg = im >= 0
    out = np.zeros(im.shape, dtype=bool)
    out[:, :-1] = neg[:, :-1] & nonneg[:, 1:]
    out[:-1, :] |= neg[:-1, :] & nonneg[1:, :]
    return out
