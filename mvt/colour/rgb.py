"""Linear RGB to CIE XYZ: rgb2xyz.

References
----------
Machine Vision Toolbox Release 2 manual: rgb2xyz.
ITU-R BT.709-6 (primaries and D65 white); IEC 61966-2-1:1999 (sRGB, the same primaries).
C. Poynton, *Frequently asked questions about color* (the manual's reference).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._util import as_array, describe

__all__ = ["RGB709_TO_XYZ", "XYZ", "rgb2xyz"]

# Chromaticities (x, y) of the BT.709 / sRGB red, green and blue primaries and of the D65 white.
_PRIMARIES = np.array([[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]])
_D65 = np.array([0.3127, 0.3290])


def _primary_matrix(primaries: np.ndarray, white: np.ndarray) -> np.ndarray:
    """The 3x3 matrix taking linear RGB to XYZ for the given primaries, with RGB = 1 -> white
    (Y = 1): the columns are the primaries' XYZ, scaled so that they add up to the white's XYZ."""
    x, y = primaries[:, 0], primaries[:, 1]
    p = np.stack([x / y, np.ones(3), (1 - x - y) / y])       # columns: XYZ of each primary, Y = 1
    w = np.array([white[0] / white[1], 1.0, (1 - white[0] - white[1]) / white[1]])
    return p * np.linalg.solve(p, w)


#: Linear BT.709/sRGB RGB to CIE 1931 XYZ (D65 white, ``Y = 1`` for RGB = 1), from the
#: standard's primaries and white point in full precision. Its rounding to 4 decimals is the
#: matrix printed in IEC 61966-2-1: [[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722],
#: [0.0193, 0.1192, 0.9505]].
RGB709_TO_XYZ = _primary_matrix(_PRIMARIES, _D65)
RGB709_TO_XYZ.flags.writeable = False


class XYZ(NamedTuple):
    """The result of ``rgb2xyz(..., split=True)``: the three tristimulus values as arrays."""

    X: Any
    Y: Any
    Z: Any


def _as_real(x: Any, name: str) -> np.ndarray:
    if x is None or isinstance(x, (str, bytes, dict, set)):
        raise TypeError(f"rgb2xyz: argument {name!r} must be a real array, got {describe(x)}")
    arr = as_array(x, "rgb2xyz", name)
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"rgb2xyz: argument {name!r} must be a real array, got {describe(arr)}")
    return np.asarray(arr, dtype=np.float64)


def _apply(rgb: np.ndarray, m: np.ndarray, backend: str | None = None) -> np.ndarray:
    """``rgb @ m.T`` over the last axis of a float64 ``(..., 3)`` array.

    The readable reference is that one line of NumPy; on an image it is a batch of tiny matrix
    products, so the work is one pass of the ``_colour`` kernel over the pixels instead (the
    same three products and two sums per element, in the same order).
    """
    from .._kernels import load

    rows = np.ascontiguousarray(rgb, dtype=np.float64).reshape(-1, 3)
    out = load("_colour", backend).apply3x3(rows, np.ascontiguousarray(m, dtype=np.float64))
    return out.reshape(rgb.shape)


def rgb2xyz(r: Any, g: Any = None, b: Any = None, *, split: bool = False) -> Any:
    """Convert linear RGB (BT.709/sRGB primaries, D65 white) to CIE 1931 XYZ.

    ``XYZ = M @ RGB`` with ``M`` = :data:`RGB709_TO_XYZ`, so that RGB = (1, 1, 1) gives the D65
    white ``(0.9505, 1, 1.0891)``.

    Parameters
    ----------
    r : array_like
        Either the three components stacked on the last axis (``rgb2xyz(rgb)``): a ``(3,)``
        triple, ``(N, 3)`` rows or an ``(H, W, 3)`` image; or, with ``g`` and ``b``, the red
        component (``rgb2xyz(r, g, b)``) as a scalar or an array.
    g, b : array_like, optional
        The green and blue components; ``r``, ``g`` and ``b`` broadcast against each other.
    split : bool, default False
        Return the named tuple ``XYZ(X, Y, Z)`` of three arrays (the manual's three-output
        form, ``[x, y, z] = rgb2xyz(...)``) instead of one array.

    Returns
    -------
    ndarray of float64, or XYZ
        ``(..., 3)``: one XYZ row per input row or pixel (``(3,)`` for one colour, ``(N, 3)`` for
        rows, ``(H, W, 3)`` for an image). With ``split=True``, ``XYZ(X, Y, Z)`` with each of
        shape ``(...)``.

    Raises
    ------
    TypeError
        If an argument is not a real array, or only one of ``g`` and ``b`` is given.
    ValueError
        If ``rgb`` does not have 3 components on its last axis, or ``r``, ``g``, ``b`` do not
        broadcast.

    Notes
    -----
    The input must be *linear* RGB: an sRGB-encoded image (what cameras and files hold) must be
    linearised first (the sRGB transfer function, roughly ``v ** 2.2`` for ``v`` in 0..1). The
    scale is kept: integer input is used as it is (a uint8 white 255 gives ``Y = 255``).

    Release 2 used the inverse of the XYZ to RGB matrix of the colour FAQ with a typo, 3.40479
    for 3.240479, which made X 6 % too small for every colour (and Y and Z up to 8 % too small);
    mvt uses the matrix of the standard (docs/differences-from-r2.md). OpenCV's ``COLOR_RGB2XYZ``
    uses the corrected FAQ matrix, which rounds the white point: it differs from this one by up
    to 3e-4 (in the Z of blue).

    Examples
    --------
    >>> rgb2xyz([1, 1, 1]).round(4)                # the D65 white
    array([0.9505, 1.    , 1.0891])
    >>> rgb2xyz(1, 0, 0).round(4)                  # the red primary
    array([0.4124, 0.2126, 0.0193])
    >>> X, Y, Z = rgb2xyz([0, 1], [0, 0], [1, 0], split=True)
    >>> Y.round(4)
    array([0.0722, 0.2126])
    """
    if (g is None) != (b is None):
        raise TypeError("rgb2xyz: give either one (..., 3) array 'r', or all three of 'r', 'g' "
                        "and 'b'")
    if g is None:
        rgb = _as_real(r, "rgb")
        if rgb.ndim == 0 or rgb.shape[-1] != 3:
            raise ValueError(f"rgb2xyz: argument 'rgb' must have 3 components on its last axis, "
                             f"(3,), (N, 3) or (H, W, 3), got {describe(np.asarray(r))}")
    else:
        comps = [_as_real(v, name) for v, name in ((r, "r"), (g, "g"), (b, "b"))]
        try:
            rgb = np.stack(np.broadcast_arrays(*comps), axis=-1)
        except ValueError:
            raise ValueError(f"rgb2xyz: arguments 'r', 'g', 'b' must broadcast, got shapes "
                             f"{', '.join(str(c.shape) for c in comps)}") from None
    xyz = _apply(rgb, RGB709_TO_XYZ)
    if split:
        return XYZ(xyz[..., 0], xyz[..., 1], xyz[..., 2])
    return xyz
