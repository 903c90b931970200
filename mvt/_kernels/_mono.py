"""Monadic operations in one pass over the pixels: imono's weighted sum of the three planes of
an RGB image, and inormhist's histogram of integer levels and look-up table.

The whole-array forms in NumPy make image-sized temporaries (a float64 copy per plane; an
int64 copy of the levels for ``np.bincount`` and again for ``lut[levels]``). These loops make
none. The wrappers pass C-contiguous arrays of an exported dtype, and the float64 output: NumPy
allocates a large array on huge pages, where an array allocated here costs a page fault every
4 KiB (a fresh 2048x2048 float64 output: ~5.5 ms against ~14 ms).
"""

#pythran export mono_int(uint8[:,:] order(C), int32, int32, int32, float64, float64[:,:] order(C))
#pythran export mono_int(uint16[:,:] order(C), int32, int32, int32, float64, float64[:,:] order(C))
#pythran export mono(float64[:,:] order(C), float64, float64, float64, float64[:,:] order(C))
#pythran export level_counts(uint8[:,:] order(C), int)
#pythran export level_counts(uint16[:,:] order(C), int)
#pythran export apply_lut(uint8[:,:] order(C), float64[:], float64[:,:] order(C))
#pythran export apply_lut(uint16[:,:] order(C), float64[:], float64[:,:] order(C))
import numpy as np


def mono_int(rgb, ir, ig, ib, scale, out):
    """out = ``scale * (ir * R + ig * G + ib * B)`` for integer levels and int32 weights: the
    sum is exact (below 2**31 for 16-bit levels and weights summing to 10**4), so one
    conversion and one product per pixel, 4-11 % faster than three products in float64, and
    the result is the exact luma to within an ulp. ``rgb`` is the ``(H, W, 3)`` image seen as
    ``(H, 3 W)``: gcc vectorises the stride-3 loads of a row, not those of the 3-D array."""
    for y in range(out.shape[0]):
        for x in range(out.shape[1]):
            out[y, x] = scale * (ir * rgb[y, 3 * x] + ig * rgb[y, 3 * x + 1]
                                 + ib * rgb[y, 3 * x + 2])


def mono(rgb, wr, wg, wb, out):
    """out = ``wr * R + wg * G + wb * B`` (in that order of additions), ``rgb`` as in
    :func:`mono_int`."""
    for y in range(out.shape[0]):
        for x in range(out.shape[1]):
            out[y, x] = wr * rgb[y, 3 * x] + wg * rgb[y, 3 * x + 1] + wb * rgb[y, 3 * x + 2]


def level_counts(a, nbins):
    """How many pixels hold each level ``0 .. nbins - 1`` (every level of ``a`` is below
    ``nbins``). Four partial histograms, one per column modulo 4, so that a run of equal levels
    does not make each increment wait for the one before; four separate arrays and four pixels
    per step (one 2-D array indexed by ``x & 3`` was 1.6x slower)."""
    h, w = a.shape
    p0 = np.zeros(nbins, np.int64)
    p1 = np.zeros(nbins, np.int64)
    p2 = np.zeros(nbins, np.int64)
    p3 = np.zeros(nbins, np.int64)
    w4 = w - w % 4
    for y in range(h):
        for x in range(0, w4, 4):
            p0[a[y, x]] += 1
            p1[a[y, x + 1]] += 1
            p2[a[y, x + 2]] += 1
            p3[a[y, x + 3]] += 1
        for x in range(w4, w):
            p0[a[y, x]] += 1
    return p0 + p1 + p2 + p3


def apply_lut(a, lut, out):
    """out = ``lut[a]`` (every level of ``a`` indexes ``lut``)."""
    for y in range(out.shape[0]):
        for x in range(out.shape[1]):
            out[y, x] = lut[a[y, x]]
