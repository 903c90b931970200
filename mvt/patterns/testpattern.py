"""Synthetic test images: testpattern.

References
----------
Machine Vision Toolbox Release 2 manual: testpattern.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._util import as_array, check_choice, check_int, check_real, describe, round_half_away
from ..kernels import kcircle

__all__ = ["testpattern"]

_TYPES = ("rampx", "rampy", "sinx", "siny", "dots", "squares", "line")


def _size(w: Any) -> tuple[int, int]:
    arr = as_array(w, "testpattern", "w")
    if arr.dtype.kind not in "iuf" or arr.size not in (1, 2):
        raise TypeError(
            f"testpattern: argument 'w' must be a size or (rows, cols), got {describe(w)}")
    if arr.size == 1:
        n = check_int(arr.item(), "testpattern", "w", min=1)
        return n, n
    return (check_int(arr.flat[0], "testpattern", "w[0]", min=1),
            check_int(arr.flat[1], "testpattern", "w[1]", min=1))


def _centres(n: int, pitch: int) -> np.ndarray:
    # Release 2 (1-based): pitch/2 : pitch : n - pitch/2; the same pixels 0-based.
    half = pitch // 2
    return np.arange(half, n - half + 1, pitch) - 1


def testpattern(type: str, w: int | Any, *args: float) -> np.ndarray:
    """Create a test pattern image.

    Parameters
    ----------
    type : {'rampx', 'rampy', 'sinx', 'siny', 'dots', 'squares', 'line'}
        The pattern (the extra arguments depend on it):

        - ``'rampx', w, ncycles=1`` / ``'rampy'``: a sawtooth along x (y) with values in [0, 1),
          ``mod(j * ncycles / N, 1)`` at 0-based column (row) ``j`` of ``N``.
        - ``'sinx', w, ncycles=1`` / ``'siny'``: ``sin(2 pi ncycles j / N)``, values in [-1, 1].
        - ``'dots', w, pitch, diam``: discs ``kcircle(floor(diam/2))`` on a square grid.
        - ``'squares', w, pitch, side``: squares of side ``2*floor(side/2) + 1`` on a square grid.
        - ``'line', w, theta, c``: the line ``v = tan(theta) u + c`` (``u`` the column, ``v`` the
          row, 0-based pixels, ``theta`` in radians), one pixel per column where
          ``|tan theta| < 1``, else one per row.
    w : int or (rows, cols)
        Image size: ``w``x``w`` or ``rows``x``cols``.
    *args : float
        The pattern's parameters, as above.

    Returns
    -------
    (rows, cols) ndarray of float64
        Ramps in [0, 1), sinusoids in [-1, 1], binary patterns of 0 and 1.

    Notes
    -----
    Grid patterns keep Release 2's placement, so the manual's examples hold: centres at
    ``pitch/2 - 1 + k * pitch`` (0-based) while within ``n - pitch/2``; ``pitch`` must be even. For
    ``testpattern('dots', 256, 50, 10)`` the dot centres are 24, 74, ..., 224 and each dot has area
    81; ``testpattern('squares', 256, 256, 128)`` is one square of ones at rows and columns
    63..191. A warning is logged when the dots or squares are wider than ``pitch/2``.

    Examples
    --------
    >>> im = testpattern('dots', 256, 50, 10)
    >>> im.shape, int(im.sum()) // 81
    ((256, 256), 25)
    >>> testpattern('rampx', (1, 4))
    array([[0.  , 0.25, 0.5 , 0.75]])
    """
    kind = check_choice(type, _TYPES, "testpattern", "type")
    nr, nc = _size(w)
    im = np.zeros((nr, nc))

    def arg(i: int, name: str, default: float | None = None) -> float:
        if i < len(args):
            return check_real(args[i], "testpattern", name)
        if default is None:
            raise TypeError(f"testpattern: type {kind!r} needs the argument {name!r}")
        return default

    if len(args) > 2 or (kind in ("rampx", "rampy", "sinx", "siny") and len(args) > 1):
        raise TypeError(f"testpattern: too many arguments for type {kind!r}: {args!r}")

    if kind in ("rampx", "rampy", "sinx", "siny"):
        ncycles = arg(0, "ncycles", 1.0)
        n = nc if kind.endswith("x") else nr
        j = np.arange(n) / n * ncycles
        profile = np.mod(j, 1.0) if kind.startswith("ramp") else np.sin(2 * math.pi * j)
        im[:] = profile[np.newaxis, :] if kind.endswith("x") else profile[:, np.newaxis]
        return im

    if kind in ("dots", "squares"):
        pitch = check_int(arg(0, "pitch"), "testpattern", "pitch", min=2)
        size = arg(1, "diam" if kind == "dots" else "side")
        if pitch % 2:
            raise ValueError(f"testpattern: argument 'pitch' must be even (its half is a pixel "
                             f"position), got {pitch}")
        if size < 0:
            raise ValueError(f"testpattern: the {kind} size must be >= 0, got {size}")
        if size > pitch / 2:
            from .._util import log

            log.warning("testpattern: %s of size %g are wider than pitch/2 = %d", kind, size,
                        pitch // 2)
        rad = math.floor(size / 2)
        stamp = kcircle(rad) if kind == "dots" else np.ones((2 * rad + 1, 2 * rad + 1))
        for r in _centres(nr, pitch):
            for c in _centres(nc, pitch):
                r0, r1 = max(r - rad, 0), min(r + rad + 1, nr)
                c0, c1 = max(c - rad, 0), min(c + rad + 1, nc)
                im[r0:r1, c0:c1] = np.maximum(
                    im[r0:r1, c0:c1],
                    stamp[r0 - (r - rad):r1 - (r - rad), c0 - (c - rad):c1 - (c - rad)])
        return im

    theta, c = arg(0, "theta"), arg(1, "c", 0.0)
    t = math.tan(theta)
    if abs(t) < 1:
        u = np.arange(nc)
        v = round_half_away(u * t + c).astype(np.int64)
    else:
        v = np.arange(nr)
        u = round_half_away((v - c) / t).astype(np.int64)
    inside = (u >= 0) & (u < nc) & (v >= 0) & (v < nr)
    im[v[inside], u[inside]] = 1.0
    return im
