"""What imorph, irank, ivar and iwindow share: the structuring element, the window origin and the
edge modes (Release 2 semantics section 7, and section 1 item 9).

- An element of ``se`` is *active* when it is ``> 0`` (negative entries are off), as in Release 2.
- The window is a correlation mask (it is not reflected). For an ``(n, m)`` element the origin is
  element ``(n // 2, m // 2)``: output pixel ``(y, x)`` sees image rows ``y - n//2 ..
  y - n//2 + n - 1`` and columns likewise. For an even size the origin is the lower/right of the
  two middle elements, as in Release 2.
- Edge modes, applied by padding the image so that the kernels read only valid memory:
  ``'border'`` replicates the edge pixels, ``'wrap'`` repeats the image periodically, ``'none'``
  excludes outside pixels from the window, ``'trim'`` computes only pixels whose window lies
  inside the image (the output shrinks by ``n - 1`` rows and ``m - 1`` columns).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from .._util import check_array, check_choice, describe

__all__ = ["EDGES", "SE", "check_edge", "check_no_nan", "out_shape", "pad", "parse_se", "per_plane",
           "valid_padded"]

EDGES = ("border", "none", "trim", "wrap")


@dataclasses.dataclass(frozen=True, eq=False)
class SE:
    """A parsed structuring element (see the module docstring)."""

    mask: np.ndarray  # (n, m) bool, the active elements
    origin: tuple[int, int]  # (row, col) of the window origin inside the mask
    runs: np.ndarray  # (R, 3) int64: (row, first column, length) of each horizontal run
    qruns: np.ndarray  # (R, 3) int64: (row, first column, index into lengths)
    lengths: np.ndarray  # (Q,) int64: the distinct run lengths

    @property
    def shape(self) -> tuple[int, int]:
        return self.mask.shape  # type: ignore[return-value]

    @property
    def total(self) -> int:
        """The number of active elements, N."""
        return int(self.runs[:, 2].sum())

    @property
    def is_rectangle(self) -> bool:
        return bool(self.mask.all())

    @property
    def origin_on(self) -> bool:
        return bool(self.mask[self.origin])

    def reflected(self) -> SE:
        """The element reflected through its origin (for a true morphological dilation)."""
        n, m = self.shape
        return _make_se(self.mask[::-1, ::-1], (n - 1 - self.origin[0], m - 1 - self.origin[1]))


def _make_se(mask: np.ndarray, origin: tuple[int, int]) -> SE:
    # The runs of every row at once, in raster order (each row starts and ends off, so its
    # changes alternate start, stop), without np.diff/np.stack/np.unique's Python wrappers:
    # parse_se of a 5x5 element took ~85 us, more than 10 % of a 2048x2048 uint8 erosion,
    # and takes ~30 us.
    n, m = mask.shape
    edged = np.zeros((n, m + 2), np.bool_)
    edged[:, 1:-1] = mask
    rows, cols = np.nonzero(edged[:, 1:] != edged[:, :-1])
    runs_a = np.empty((rows.size // 2, 3), np.int64)
    runs_a[:, 0] = rows[0::2]
    runs_a[:, 1] = cols[0::2]
    runs_a[:, 2] = cols[1::2] - cols[0::2]
    lengths = np.array(sorted(set(runs_a[:, 2].tolist())), np.int64)
    qruns = runs_a.copy()
    qruns[:, 2] = np.searchsorted(lengths, runs_a[:, 2])
    return SE(np.ascontiguousarray(mask), origin, runs_a, qruns, lengths)


def parse_se(se: Any, func: str, name: str = "se") -> SE:
    """Check a structuring element: a 2-D real array with at least one element ``> 0``."""
    arr = check_array(se, func, name, "a 2-D array (the structuring element)")
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"{func}: argument {name!r} must be a non-empty 2-D array, got "
                         f"{describe(arr)}")
    if arr.dtype.kind == "f" and np.isnan(arr).any():
        raise ValueError(f"{func}: argument {name!r} contains NaN")
    mask = arr > 0
    if not mask.any():
        raise ValueError(f"{func}: argument {name!r} has no element > 0, so the window is empty")
    n, m = mask.shape
    return _make_se(mask, (n // 2, m // 2))


def check_edge(edge: Any, func: str) -> str:
    """One of :data:`EDGES` (case-insensitive)."""
    return check_choice(edge, EDGES, func, "edge")


def check_no_nan(im: np.ndarray, func: str) -> None:
    """Order statistics of NaN are undefined: refuse them rather than return arbitrary values."""
    # np.min propagates NaN: one pass and no boolean image (a third faster than isnan().any())
    if im.dtype.kind == "f" and im.size and np.isnan(np.min(im)):
        raise ValueError(f"{func}: argument 'im' contains NaN; the order of NaN among numbers is "
                         "undefined (replace it first, e.g. with numpy.nan_to_num)")


def out_shape(shape: tuple[int, int], se: SE, edge: str, func: str) -> tuple[int, int]:
    h, w = shape
    n, m = se.shape
    if edge != "trim":
        return h, w
    if h < n or w < m:
        raise ValueError(f"{func}: with edge='trim' the image ({h}x{w}) must be at least as large "
                         f"as the structuring element ({n}x{m})")
    return h - n + 1, w - m + 1


def pad(plane: np.ndarray, se: SE, edge: str, fill: Any = 0) -> np.ndarray:
    """The 2-D ``plane`` padded for ``edge`` (``fill`` outside for 'none'), C-contiguous.

    The result has shape ``(H_out + n - 1, W_out + m - 1)`` and window ``(y, x)`` of the output is
    ``result[y:y+n, x:x+m]``.
    """
    if edge == "trim":
        return np.ascontiguousarray(plane)
    n, m = se.shape
    oy, ox = se.origin
    widths = ((oy, n - 1 - oy), (ox, m - 1 - ox))
    if edge == "border":
        return np.pad(plane, widths, mode="edge")
    if edge == "wrap":
        return np.pad(plane, widths, mode="wrap")
    return np.pad(plane, widths, mode="constant", constant_values=fill)


def pad_maps(shape: tuple[int, int], se: SE,
             edge: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where each sample of :func:`pad`'s result comes from, without making it.

    Returns ``(rowmap, left, right)`` (int64): padded row ``r`` is image row ``rowmap[r]``; its
    first ``len(left)`` samples are image columns ``left``, its last ``len(right)`` the columns
    ``right``, and the image row lies in between; -1 is the fill value ('none').
    """
    h, w = shape
    if edge == "trim":
        return np.arange(h, dtype=np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
    n, m = se.shape
    oy, ox = se.origin
    rows = np.arange(-oy, h + n - 1 - oy, dtype=np.int64)
    left = np.arange(-ox, 0, dtype=np.int64)
    right = np.arange(w, w + m - 1 - ox, dtype=np.int64)

    def source(i: np.ndarray, size: int) -> np.ndarray:
        if edge == "border":  # not np.clip: its Python wrapper cost ~7 us a call
            return np.minimum(np.maximum(i, 0), size - 1)
        if edge == "wrap":
            return i % size
        return np.where((i >= 0) & (i < size), i, -1)

    return source(rows, h), source(left, w), source(right, w)


def valid_padded(shape: tuple[int, int], se: SE, edge: str) -> np.ndarray:
    """uint8 array, padded like :func:`pad`: 1 where a sample is an image pixel, 0 outside."""
    return pad(np.ones(shape, np.uint8), se, edge, 0)


def per_plane(im: np.ndarray, f: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Apply ``f`` to a 2-D image, or to each plane of an ``(H, W, P)`` image."""
    if im.ndim == 2:
        return f(im)
    outs = [f(im[..., p]) for p in range(im.shape[2])]
    return np.stack(outs, axis=2)

