"""Separable 2-D convolution, MATLAB ``conv2(kcol, krow, im, 'same')`` (mvt.filters._conv).

One pass over the image: for each output row, the column kernel is accumulated into a one-row
buffer, which the row kernel then filters, so the intermediate never exceeds one row. The
buffer has room for the row kernel's reach beyond the image (zeros, or the border values), so
every tap of the row kernel runs over the whole output row; three taps are summed per pass.

``out[y, x] = sum_t krow[t] * col[y, x + rr - t]`` and
``col[y, x] = sum_t kcol[t] * im[y + rc - t, x]`` with ``rc = len(kcol) // 2``,
``rr = len(krow) // 2`` (MATLAB's 'same' crop, also for even lengths). Outside the image the
value is 0 (``replicate == 0``) or the nearest border pixel (``replicate != 0``). Only rows and
columns ``0, step, 2 step, ...`` are computed (decimation for ipyramid/ishrink).

``out`` holds the output rows from ``yo0`` on (a band of the whole result: the wrappers run
bands on several threads). The wrapper (``mvt.filters._conv.sepconv_band``) passes a
C-contiguous 2-D image (float64, or uint8 with a ring of float64 rows) with H, W >= 1, 1-D
kernels of length >= 1, step >= 1, ``yo0 >= 0`` and ``out``, zeros of shape ``(n, ceil(W /
step))`` with ``yo0 + n <= ceil(H / step)``, allocated by NumPy, which puts a large array on
huge pages (one allocated here faults every 4 KiB: a fresh 2048x2048 float64 array costs ~14 ms
against ~5.5 ms).
"""

import numpy as np


#pythran export sepconv(uint8[:,:] order(C), float64[:,:] order(C), float64[:], float64[:], int, int, int, float64[:,:] order(C))  # noqa: E501
def sepconv(im8, rows, kcol, krow, replicate, step, yo0, out):
    """The image is ``rows`` (float64, H x W) when ``im8`` has no rows; otherwise it is the
    uint8 image ``im8`` and ``rows`` a ring of at least ``len(kcol)`` rows of W samples, into
    which each image row is converted to float64 once, where it first enters a column window
    (image row ``r`` in ring row ``r % len(rows)``). The taps then read float64 rows either
    way, so the sums are the same as converting each sample at each tap, to the bit; a 2048 x
    2048 uint8 ismooth(sigma=2) took 14.0 -> 10.2 ms (one thread, AVX2). One function for
    both: a second instantiation costs as much compile time as the first."""
    w = rows.shape[1]
    h = im8.shape[0] if im8.shape[0] > 0 else rows.shape[0]
    nring = rows.shape[0]
    nc = kcol.shape[0]
    nr = krow.shape[0]
    rc = nc // 2
    rr = nr // 2
    ho, wo = out.shape
    # the column sums of one output row, with nr - 1 - rr places before and rr after for the
    # row kernel's reach beyond the image: zeros, or the border values when replicating
    pl = max(nr - 1 - rr, 0)
    buf = np.zeros(w + nr - 1)
    col = buf[pl:pl + w]   # a view: indexed buf[pl + x], the loops were not vectorised
    last = -1   # the last image row converted into the ring
    for yo in range(ho):
        y = (yo0 + yo) * step
        for x in range(w):
            buf[pl + x] = 0.0
        if im8.shape[0] > 0:
            top = min(y + rc, h - 1)
            # r % nring written out: pythran 0.19 turns `r % n` of a loop variable into a
            # counter that assumes the loop starts at 0, which this one does not
            for r in range(max(last + 1, y + rc - nc + 1, 0), top + 1):
                dst = rows[max(r - nring * (r // nring), 0)]
                src = im8[max(r, 0)]
                for x in range(w):
                    dst[x] = float(src[x])
            last = max(last, top)
        # Three taps per pass over the row where their rows are all inside the image (or
        # replicated), so that buf is loaded and stored a third as often; the sums are made in
        # the same order as one tap at a time.
        for t0 in range(0, nc, 3):
            y0 = y + rc - t0
            if t0 + 3 <= nc and (replicate != 0 or (y0 - 2 >= 0 and y0 < h)):
                r0 = min(max(y0, 0), h - 1)
                r1 = min(max(y0 - 1, 0), h - 1)
                r2 = min(max(y0 - 2, 0), h - 1)
                k0, k1, k2 = kcol[t0], kcol[t0 + 1], kcol[t0 + 2]
                # 1-D row views: indexed rows[r0, x] (and out[yo, xo] below), gcc found
                # "control flow in loop" and did not vectorise
                a0 = rows[max(r0 - nring * (r0 // nring), 0)]
                a1 = rows[max(r1 - nring * (r1 // nring), 0)]
                a2 = rows[max(r2 - nring * (r2 // nring), 0)]
                for x in range(w):
                    col[x] = (((col[x] + k0 * a0[x]) + k1 * a1[x]) + k2 * a2[x])
                continue
            for t in range(t0, min(t0 + 3, nc)):
                yy = y + rc - t
                if yy < 0 or yy >= h:
                    if replicate == 0:
                        continue
                    yy = 0 if yy < 0 else h - 1
                a0 = rows[max(yy - nring * (yy // nring), 0)]
                k = kcol[t]
                for x in range(w):
                    col[x] += k * a0[x]
        if replicate != 0:
            for x in range(pl):
                buf[x] = buf[pl]
            for x in range(rr):
                buf[pl + w + x] = buf[pl + w - 1]
        # along the row: out[yo, xo] = sum_t krow[t] * buf[pl + xo * step + rr - t], three taps
        # per pass, in the order of t
        row = out[yo]
        for t0 in range(0, nr, 3):
            o = max(pl + rr - t0, 2)      # >= 2 when three taps follow
            if t0 + 3 <= nr:
                k0, k1, k2 = krow[t0], krow[t0 + 1], krow[t0 + 2]
                b = buf[o - 2:]   # views at literal offsets, as col above
                if step == 1:
                    for xo in range(wo):
                        row[xo] = (((row[xo] + k0 * b[xo + 2]) + k1 * b[xo + 1]) + k2 * b[xo])
                elif step == 2:   # a stride known to the compiler: the loads vectorise
                    for xo in range(wo):
                        q = 2 * xo
                        row[xo] = (((row[xo] + k0 * b[q + 2]) + k1 * b[q + 1]) + k2 * b[q])
                else:
                    for xo in range(wo):
                        q = step * xo
                        row[xo] = (((row[xo] + k0 * b[q + 2]) + k1 * b[q + 1]) + k2 * b[q])
            else:
                for t in range(t0, nr):
                    b = buf[max(pl + rr - t, 0):]
                    k = krow[t]
                    if step == 1:
                        for xo in range(wo):
                            row[xo] += k * b[xo]
                    elif step == 2:
                        for xo in range(wo):
                            row[xo] += k * b[2 * xo]
                    else:
                        for xo in range(wo):
                            row[xo] += k * b[step * xo]


#pythran export pyramid5(float64[:,:] order(C), float64[:], int, int, float64[:,:] order(C))
#pythran export pyramid5(uint8[:,:] order(C), float64[:], int, int, float64[:,:] order(C))
def pyramid5(im, k, yo0, yo1, out):
    """``sepconv(im, k, k, 0, 2, ...)`` for a kernel of five taps (ipyramid's sigma = 1), output
    rows ``yo0 <= yo < yo1`` of the whole result, all of whose five source rows ``2 yo - 2 ..
    2 yo + 2`` lie inside the image; ``out`` holds the result's rows from ``yo0`` on. Each pass
    sums its five taps in one expression, in sepconv's order and from the same +0.0, so the
    results are the same to the bit; the column sums are stored once instead of twice, and
    every tap reads the image row directly."""
    w = im.shape[1]
    wo = out.shape[1]
    k0, k1, k2, k3, k4 = k[0], k[1], k[2], k[3], k[4]
    buf = np.zeros(w + 4)   # two zeros each side: the row kernel's reach beyond the image
    for yo in range(yo0, yo1):
        y = max(2 * yo, 2)  # >= 2: the rows y - 2 .. y + 2 below are known to be >= 0
        # 1-D row views: indexed im[y + 2, x] (an index not bounded by the loop), gcc found
        # control flow in the loop and did not vectorise it
        a0 = im[y + 2]
        a1 = im[y + 1]
        a2 = im[y]
        a3 = im[y - 1]
        a4 = im[y - 2]
        for x in range(w):
            buf[2 + x] = ((((0.0 + k0 * float(a0[x])) + k1 * float(a1[x])) + k2 * float(a2[x]))
                          + k3 * float(a3[x])) + k4 * float(a4[x])
        row = out[max(yo - yo0, 0)]
        for xo in range(wo):
            q = 2 * xo
            row[xo] = ((((0.0 + k0 * buf[q + 4]) + k1 * buf[q + 3]) + k2 * buf[q + 2])
                       + k3 * buf[q + 1]) + k4 * buf[q]
