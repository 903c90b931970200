"""Colour segmentation in rg chromaticity space: :func:`colordistance`, :func:`colorseg`,
:func:`trainseg` and the map builder :func:`rgmap_add` (which the interactive widget calls).

Every pixel ``(R, G, B)`` has the chromaticity ``r = R / (R + G + B)``, ``g = G / (R + G + B)``,
independent of its brightness. A segmentation map is a 256 x 256 table indexed
``map[g_index, r_index]`` with ``r_index = round(255 r)`` and ``g_index = round(255 g)`` (halves
rounded away from zero, as MATLAB). Black pixels (R + G + B = 0) have no chromaticity.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import (
    as_array,
    check_array,
    check_image,
    check_points,
    check_real,
    describe,
    round_half_away,
)

__all__ = ["colordistance", "colorseg", "rgmap_add", "trainseg"]


def _rgb(rgb: Any, func: str) -> np.ndarray:
    im = check_image(rgb, func, "rgb", ndim=(3,), planes=3)
    im = im.astype(np.float64) if im.dtype.kind != "f" else im
    if np.isnan(im).any():
        raise ValueError(f"{func}: argument 'rgb' contains NaN")
    if (im < 0).any():
        raise ValueError(f"{func}: argument 'rgb' must have no negative values")
    if not np.isfinite(im).all():
        raise ValueError(f"{func}: argument 'rgb' contains infinite values")
    return im


def _chromaticity(im: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(r, g, black): chromaticity of every pixel, and the mask of black pixels (r = g = 0)."""
    total = im.sum(axis=-1, dtype=np.float64)
    black = total == 0
    safe = np.where(black, 1.0, total)
    return im[..., 0] / safe, im[..., 1] / safe, black


def _indices(im: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r, g, black = _chromaticity(im)
    ri = round_half_away(r * 255).astype(np.intp)
    gi = round_half_away(g * 255).astype(np.intp)
    return ri, gi, black


def colordistance(rgb: Any, rg: Any) -> np.ndarray:
    """Distance of every pixel from a chromaticity ``(r, g)``, in rg space.

    Parameters
    ----------
    rgb : (H, W, 3) array_like
        Colour image, any real dtype, values >= 0 (the scale does not matter: chromaticity is
        a ratio).
    rg : (2,) array_like
        The reference chromaticity ``(r, g)``, e.g. of a pixel of the target colour.

    Returns
    -------
    (H, W) ndarray of float64
        ``sqrt((r - rg[0])^2 + (g - rg[1])^2)``, the Euclidean distance, in [0, sqrt(2)]. Black
        pixels have no chromaticity: their distance is NaN (comparisons such as ``d < 0.05``
        are then False).

    Notes
    -----
    Release 2 returned the squared distance although its manual says Euclidean; mvt returns the
    Euclidean distance (``docs/differences-from-r2.md``).

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``colordistance``.

    Examples
    --------
    >>> im = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 0]]], dtype=np.uint8)
    >>> colordistance(im, (1, 0)).round(4)
    array([[0.    , 1.4142,    nan]])
    """
    im = _rgb(rgb, "colordistance")
    if isinstance(rg, (str, bytes)) or (pair := as_array(rg, "colordistance", "rg")).size != 2:
        raise ValueError(f"colordistance: argument 'rg' must be a pair (r, g), got {describe(rg)}")
    r0 = check_real(pair.ravel()[0], "colordistance", "rg[0]")
    g0 = check_real(pair.ravel()[1], "colordistance", "rg[1]")
    r, g, black = _chromaticity(im)
    d = np.hypot(r - r0, g - g0)
    d[black] = np.nan
    return d


def _check_map(map: Any, func: str) -> np.ndarray:
    return check_array(map, func, "map", "256x256", shape=(256, 256))


def colorseg(rgb: Any, map: Any) -> np.ndarray:
    """Segment a colour image through an rg-space table.

    Parameters
    ----------
    rgb : (H, W, 3) array_like
        Colour image, any real dtype, values >= 0.
    map : (256, 256) array_like
        The segmentation table, ``map[g_index, r_index]`` (see the module notes), crisp (0/1, as
        made by :func:`trainseg`) or fuzzy (any values).

    Returns
    -------
    (H, W) ndarray, the dtype of ``map``
        ``map[round(255 g), round(255 r)]`` for every pixel; 0 for black pixels (they have no
        chromaticity; Release 2 failed on them).

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``colorseg``.

    Examples
    --------
    >>> im = np.array([[[200, 30, 20], [20, 30, 200], [0, 0, 0]]], dtype=np.uint8)
    >>> m = trainseg(im, [[0, 0]])     # train on the red pixel at x=0, y=0
    >>> colorseg(im, m)
    array([[1., 0., 0.]])
    """
    im = _rgb(rgb, "colorseg")
    m = _check_map(map, "colorseg")
    ri, gi, black = _indices(im)
    out = m[gi, ri]
    out[black] = 0
    return out


def rgmap_add(map: np.ndarray, rgb: Any, pixels: Any = None, *, mask: Any = None,
              value: float = 1) -> np.ndarray:
    """Mark the chromaticities of some pixels of an image in an rg segmentation map, in place.

    This is the building block of :func:`trainseg`, and what an interactive trainer (the widget
    ``mvt.widgets.TrainSegWidget``) calls for each batch of clicked pixels.

    Parameters
    ----------
    map : (256, 256) ndarray
        The map to update (modified in place), any writable real dtype; start from
        ``np.zeros((256, 256))``.
    rgb : (H, W, 3) array_like
        The colour image, values >= 0.
    pixels : (K, 2) array_like, optional
        Pixel coordinates ``[x, y]`` (0-based column, row), integers inside the image.
    mask : (H, W) array_like of bool, optional
        Instead of (or as well as) ``pixels``: every pixel where the mask is true.
    value : float, default 1
        What to write at ``map[g_index, r_index]`` for each of those pixels.

    Returns
    -------
    ndarray
        ``map`` itself. Black pixels (no chromaticity) are ignored.

    Examples
    --------
    >>> m = np.zeros((256, 256))
    >>> im = np.full((2, 2, 3), 100, dtype=np.uint8)
    >>> rgmap_add(m, im, [[1, 0]]) is m, float(m[85, 85]), float(m.sum())
    (True, 1.0, 1.0)
    """
    return _add(map, rgb, pixels, mask, value, "rgmap_add")


def _add(map: np.ndarray, rgb: Any, pixels: Any, mask: Any, value: Any, func: str
         ) -> np.ndarray:
    """rgmap_add, with the errors naming ``func`` (trainseg calls it too)."""
    im = _rgb(rgb, func)
    if not isinstance(map, np.ndarray):
        raise TypeError(f"{func}: argument 'map' must be a 256x256 ndarray (it is updated in "
                        f"place), got {describe(map)}")
    _check_map(map, func)
    if not map.flags.writeable:
        raise ValueError(f"{func}: argument 'map' is read-only")
    value = check_real(value, func, "value")
    h, w = im.shape[:2]
    sel = np.zeros((h, w), dtype=bool)
    if pixels is not None:
        p = check_points(pixels, func, "pixels")
        if not np.array_equal(p, np.round(p)):
            raise ValueError(f"{func}: argument 'pixels' must hold integer coordinates")
        x, y = p[:, 0].astype(np.intp), p[:, 1].astype(np.intp)
        outside = (x < 0) | (x >= w) | (y < 0) | (y >= h)
        if outside.any():
            i = int(np.flatnonzero(outside)[0])
            raise ValueError(f"{func}: argument 'pixels' row {i} = [{x[i]}, {y[i]}] is outside "
                             f"the {w}x{h} image (x in 0..{w - 1}, y in 0..{h - 1})")
        sel[y, x] = True
    if mask is not None:
        mk = as_array(mask, func, "mask")
        if mk.shape != (h, w) or mk.dtype.kind not in "biu":
            raise ValueError(f"{func}: argument 'mask' must be a ({h}, {w}) boolean array, "
                             f"got {describe(mk)}")
        sel |= mk.astype(bool)
    ri, gi, black = _indices(im[sel])
    keep = ~black
    map[gi[keep], ri[keep]] = value
    return map


def trainseg(rgb: Any, pixels: Any = None, *, mask: Any = None) -> Any:
    """Train an rg-space colour segmentation table from example pixels of the target colour.

    Two forms:

    - ``trainseg(rgb, pixels)`` or ``trainseg(rgb, mask=mask)``: return the 256 x 256 map with 1
      at the chromaticity of every given pixel and 0 elsewhere.
    - ``trainseg(rgb)``: the manual's interactive form. In a notebook it returns the widget
      ``mvt.widgets.TrainSegWidget(rgb)``: click target pixels in the image, watch the map grow,
      and read the map from the widget.

    Parameters
    ----------
    rgb : (H, W, 3) array_like
        Colour image, any real dtype, values >= 0.
    pixels : (K, 2) array_like, optional
        ``[x, y]`` coordinates (0-based column, row) of pixels of the target colour.
    mask : (H, W) array_like of bool, optional
        The target pixels as a mask (may be combined with ``pixels``).

    Returns
    -------
    (256, 256) ndarray of float64, or the widget
        ``map[g_index, r_index]``, values 0 or 1, for :func:`colorseg`. Typically it is closed
        morphologically (:func:`mvt.iclose`) to make a solid region of target colours.

    Notes
    -----
    Release 2 wrote 256 (not 1) at ``map(r, g)`` and then transposed the map, one off the index
    that :func:`colorseg` reads, and failed for pixels with r or g = 0; mvt writes 1 exactly where
    :func:`colorseg` reads. Black pixels are ignored.

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``trainseg``.

    Examples
    --------
    >>> im = np.zeros((4, 4, 3), dtype=np.uint8)
    >>> im[:2] = [220, 200, 20]                 # yellow top half, black bottom half
    >>> m = trainseg(im, [[0, 0], [3, 1]])
    >>> int(m.sum()), np.argwhere(m).tolist()  # one chromaticity: [g_index, r_index]
    (1, [[116, 128]])
    >>> colorseg(im, m).astype(int).tolist()[1:3]
    [[1, 1, 1, 1], [0, 0, 0, 0]]
    """
    if pixels is None and mask is None:
        _rgb(rgb, "trainseg")
        from ..widgets import TrainSegWidget

        return TrainSegWidget(rgb)
    return _add(np.zeros((256, 256)), rgb, pixels, mask, 1, "trainseg")
