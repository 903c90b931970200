"""The picture, readout and line profile of idisp, and the region cut of iroi.

Shared by the matplotlib forms (:mod:`mvt.display`) and the Jupyter widgets (:mod:`mvt.widgets`),
so that both show the same picture and the same numbers. It sits below both and imports
neither: ``mvt.display`` creates the widgets, and the widgets need only this module.
"""

from __future__ import annotations

import io
import math
import numbers
import sys
from typing import Any, NamedTuple

import numpy as np

from ._util import check_array, check_image, check_int, check_points, describe, round_half_away


def _check_clip(clip: Any, func: str) -> tuple[float | None, float | None]:
    """``clip`` as (lo, hi): None, a scalar (upper bound only) or a pair [lo, hi]."""
    if clip is None:
        return None, None
    if isinstance(clip, (str, bytes)) or not isinstance(clip, (numbers.Real, np.ndarray,
                                                                  list, tuple)):
        raise TypeError(f"{func}: argument 'clip' must be None, a number or a pair [lo, hi], "
                        f"got {describe(clip)}")
    if isinstance(clip, (bool, np.bool_)):
        raise TypeError(f"{func}: argument 'clip' must be None, a number or a pair [lo, hi], "
                        f"got {clip!r}")
    arr = np.asarray(clip)
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{func}: argument 'clip' must be None, a number or a pair [lo, hi], "
                        f"got {describe(arr)}")
    arr = arr.astype(np.float64).ravel()
    if arr.size == 0:  # the manual's clip = [] means no clipping
        return None, None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument 'clip' must be finite, got {arr.tolist()}")
    if arr.size == 1:
        return None, float(arr[0])
    if arr.size != 2:
        raise ValueError(f"{func}: argument 'clip' must be a number or a pair [lo, hi], "
                         f"got {arr.size} values")
    if arr[0] > arr[1]:
        raise ValueError(f"{func}: argument 'clip' must have lo <= hi, got {arr.tolist()}")
    return float(arr[0]), float(arr[1])


def _render(im: np.ndarray, clip: tuple[float | None, float | None] = (None, None),
            n: int = 256) -> np.ndarray:
    """The uint8 picture that idisp shows: ``(H, W)`` grey or ``(H, W, 3)`` colour.

    Grey images are clipped, then scaled as MATLAB's ``imagesc`` with a ``gray(n)`` colormap:
    level ``k = floor((v - min) / (max - min) * n)`` (clamped to ``0..n-1``), shown as
    ``round(255 * k / (n - 1))``. A constant image is mid grey (MATLAB widens equal limits by
    1 each way). NaN shows black; infinities take the end levels. Bool images use the fixed
    range 0..1. Colour images: uint8 as is, uint16 divided by 65535, bool as 0/1, others as
    Release 2 does (divided by 255 when their maximum exceeds 1), clipped to 0..1.
    """
    lo, hi = clip
    if im.ndim == 3:
        if im.dtype == np.uint8 and lo is None and hi is None:
            return np.ascontiguousarray(im[..., :3])
        f = im[..., :3].astype(np.float64)
        if lo is not None or hi is not None:
            f = np.clip(f, lo, hi)
        if im.dtype == np.uint8:
            f = f / 255.0
        elif im.dtype == np.uint16:
            f = f / 65535.0
        elif im.dtype.kind != "b":
            finite = f[np.isfinite(f)]
            if finite.size and finite.max() > 1:
                f = f / 255.0
        f = np.nan_to_num(f, nan=0.0, posinf=1.0, neginf=0.0)
        return np.asarray(round_half_away(np.clip(f, 0.0, 1.0) * 255.0), dtype=np.uint8)

    f = im.astype(np.float64)
    if lo is not None or hi is not None:
        f = np.clip(f, lo, hi)
    if im.dtype.kind == "b":
        cmin, cmax = 0.0, 1.0
    else:
        finite = f[np.isfinite(f)]
        cmin, cmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if cmin == cmax:
        cmin, cmax = cmin - 1.0, cmax + 1.0
    with np.errstate(invalid="ignore"):
        k = np.floor((f - cmin) / (cmax - cmin) * n)
    k = np.clip(np.nan_to_num(k, nan=0.0, posinf=n - 1, neginf=0.0), 0, n - 1)
    return np.asarray(round_half_away(k * (255.0 / (n - 1))), dtype=np.uint8)


def _png(picture: np.ndarray) -> bytes:
    """PNG bytes of a uint8 ``(H, W)`` or ``(H, W, 3)`` picture."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(picture).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def _format_value(v: Any, dtype: np.dtype) -> str:
    """One sample as the readout prints it: integers and bool as integers, floats as ``%f``."""
    if dtype.kind in "biu":
        return str(int(v))
    v = float(v)
    return f"{v:f}" if math.isfinite(v) else str(v)


def _readout(im: np.ndarray, x: int, y: int) -> str:
    """The manual's readout ``(x, y) = value`` of pixel column ``x``, row ``y`` (0-based)."""
    v = im[y, x]
    if im.ndim == 3:
        value = "(" + ", ".join(_format_value(c, im.dtype) for c in v) + ")"
    else:
        value = _format_value(v, im.dtype)
    return f"({x}, {y}) = {value}"


class Profile(NamedTuple):
    """A line profile: the samples (``(N,)`` or ``(N, P)``, the image dtype) and where they
    were taken (``(N, 2)`` array of ``[x, y]`` pixel coordinates)."""

    values: np.ndarray
    points: np.ndarray


def _line_profile(im: np.ndarray, p0: tuple[int, int], p1: tuple[int, int]) -> Profile:
    """Intensity along the segment ``p0 -> p1`` (``[x, y]`` pixels), one sample per column or
    per row, whichever the segment spans more (as Release 2), at the nearest pixel."""
    (x0, y0), (x1, y1) = p0, p1
    count = max(abs(x1 - x0), abs(y1 - y0)) + 1
    t = np.linspace(0.0, 1.0, count)
    xs = round_half_away(x0 + t * (x1 - x0)).astype(np.intp)
    ys = round_half_away(y0 + t * (y1 - y0)).astype(np.intp)
    return Profile(im[ys, xs], np.column_stack([xs, ys]))


def _check_pixel(p: Any, shape: tuple[int, ...], func: str, name: str) -> tuple[int, int]:
    """A pixel ``[x, y]`` inside an image of ``shape`` as a pair of ints."""
    arr = check_points(p, func, name)
    if arr.shape[0] != 1:
        raise ValueError(f"{func}: argument {name!r} must be one [x, y] pixel, "
                         f"got {arr.shape[0]} points")
    x, y = arr[0]
    if not (x.is_integer() and y.is_integer()):
        raise ValueError(f"{func}: argument {name!r} must be integer pixel coordinates, "
                         f"got {[float(x), float(y)]}")
    h, w = shape[:2]
    if not (0 <= x < w and 0 <= y < h):
        raise ValueError(f"{func}: argument {name!r} = {[int(x), int(y)]} is outside the "
                         f"{w}x{h} image")
    return int(x), int(y)


def _check_args(im: Any, clip: Any, n: Any, func: str) -> tuple[np.ndarray, tuple, int]:
    arr = check_image(im, func, planes=(1, 3, 4))
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[..., 0]
    return arr, _check_clip(clip, func), check_int(n, func, "n", min=2)


def _in_jupyter() -> bool:
    """True when running in a Jupyter kernel (an IPython shell with a kernel attached)."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    shell = ipython.get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def _corners_view(view: Any, shape: tuple[int, ...], func: str) -> list[int]:
    """A view ``[left, top, right, bottom]`` (inclusive pixels), clamped to the image."""
    arr = np.asarray(view)
    if arr.shape != (4,) or arr.dtype.kind not in "iuf" or not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: a view is [left, top, right, bottom] in pixels, "
                         f"got {describe(view)}")
    left, top, right, bottom = (int(v) for v in np.floor(arr))
    h, w = shape[:2]
    left, right = sorted((min(max(left, 0), w - 1), min(max(right, 0), w - 1)))
    top, bottom = sorted((min(max(top, 0), h - 1), min(max(bottom, 0), h - 1)))
    return [left, top, right, bottom]


class Roi(NamedTuple):
    """The result of :func:`iroi`: the subimage and its corners ``[[top, left], [bottom, right]]``
    (inclusive, 0-based pixels, an ``(2, 2)`` int array)."""

    subimage: np.ndarray
    corners: np.ndarray


def _check_corners(corners: Any, shape: tuple[int, ...], func: str) -> np.ndarray:
    arr = check_array(corners, func, "corners",
                      "a 2x2 numeric array [[top, left], [bottom, right]]", kinds="iuf")
    if arr.shape != (2, 2):
        raise ValueError(f"{func}: argument 'corners' must be a 2x2 array [[top, left], "
                         f"[bottom, right]], got {describe(arr)}")
    if not np.all(np.isfinite(arr)) or not np.all(np.asarray(arr, float) % 1 == 0):
        raise ValueError(f"{func}: argument 'corners' must hold integer pixel coordinates, "
                         f"got {arr.tolist()}")
    c = arr.astype(np.intp)
    (top, left), (bottom, right) = c
    h, w = shape[:2]
    if top > bottom or left > right:
        raise ValueError(f"{func}: argument 'corners' must have top <= bottom and left <= right, "
                         f"got {c.tolist()}")
    if top < 0 or left < 0 or bottom >= h or right >= w:
        raise ValueError(f"{func}: argument 'corners' {c.tolist()} reaches outside the "
                         f"{h}x{w} image (rows 0..{h - 1}, columns 0..{w - 1})")
    return c


def _cut(im: np.ndarray, corners: np.ndarray) -> Roi:
    (top, left), (bottom, right) = corners
    return Roi(im[top:bottom + 1, left:right + 1, ...].copy(), corners.copy())
