"""The NumPy backend of :mod:`mvt._kernels._sepconv`: MATLAB ``conv2(kcol, krow, im, 'same')``
as one whole-image pass per tap, in the kernel's order of sums (bit-identical results).

Each tap of the column kernel adds its multiple of a shifted copy of the image to all output
rows at once, then each tap of the row kernel its multiple of the (border-extended) column
sums. The sums of each output value are made in the same order as the kernel's (taps ``t =
0, 1, ...``), so the results are the same to the bit.
"""

from __future__ import annotations

import sys

import numpy as np

__all__ = ["pyramid5", "sepconv"]


# output rows per pass: bands of ~256 KiB of float64 intermediates stay in the cache (a
# 512x512 ismooth 2x faster than in one band); every row is computed alike in any band
_BAND_BYTES = 1 << 18


def sepconv(im8: np.ndarray, rows: np.ndarray, kcol: np.ndarray, krow: np.ndarray,
            replicate: int, step: int, yo0: int, out: np.ndarray) -> None:
    """``out`` = output rows ``yo0 ..`` of the (decimated) convolution, as
    ``_sepconv.sepconv`` (summed from +0.0): zeros (``replicate == 0``) or the border (``!= 0``)
    outside. The image is ``im8`` if it has rows, else ``rows`` (the kernel's ring is not
    needed here)."""
    im = im8 if im8.shape[0] > 0 else rows
    rows = max(8, _BAND_BYTES // (8 * (im.shape[1] + krow.shape[0])))
    for b0 in range(0, out.shape[0], rows):
        _band(im, kcol, krow, replicate, step, yo0 + b0, out[b0:b0 + rows])


def _band(im: np.ndarray, kcol: np.ndarray, krow: np.ndarray, replicate: int, step: int,
          yo0: int, out: np.ndarray) -> None:
    h, w = im.shape
    nc = kcol.shape[0]
    nr = krow.shape[0]
    rc = nc // 2
    rr = nr // 2
    ho, wo = out.shape
    if ho == 0:
        return
    out[...] = 0.0   # the kernel's sums start from +0.0, whatever out held
    pl = max(nr - 1 - rr, 0)
    # the image rows this band reads, in float64 (exact): the border rows where they are
    # outside the image (replicate), or zeros, which add exactly nothing (a sum that starts at
    # +0.0 is never -0.0, so adding +-0.0 leaves it unchanged)
    first = yo0 * step + rc - (nc - 1)
    src = np.arange(first, (yo0 + ho - 1) * step + rc + 1)
    ext = im[np.clip(src, 0, h - 1)].astype(np.float64)
    if replicate == 0:
        ext[(src < 0) | (src >= h)] = 0.0
    y0 = yo0 * step + rc - first               # the ext row of tap 0 for output row 0
    buf = np.zeros((ho, pl + w + rr))
    col = buf[:, pl:pl + w]
    tmp = np.empty((ho, w))
    for t in range(nc):
        lo = y0 - t
        np.multiply(kcol[t], ext[lo:lo + step * (ho - 1) + 1:step], out=tmp)
        col += tmp
    if replicate != 0:
        buf[:, :pl] = buf[:, pl:pl + 1]
        buf[:, pl + w:] = buf[:, pl + w - 1:pl + w]
    tmp = np.empty((ho, wo))
    for t in range(nr):
        o = pl + rr - t
        np.multiply(krow[t], buf[:, o:o + step * (wo - 1) + 1:step], out=tmp)
        out += tmp


def pyramid5(im: np.ndarray, k: np.ndarray, yo0: int, yo1: int, out: np.ndarray) -> None:
    """``_sepconv.pyramid5``: output rows ``yo0:yo1`` of ``sepconv(im, k, k, 0, 2, ...)`` for a
    five-tap ``k``, into ``out`` (the rows from ``yo0`` on, whatever they held: all are
    written); the compiled kernel makes the same sums in the same order, so this is sepconv
    itself, called as the filters call it."""
    from ..filters._conv import sepconv_band

    sepconv_band(sys.modules[__name__], im, k, k, 0, 2, yo0, out[:yo1 - yo0])
