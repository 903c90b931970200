"""Separable 2-D convolution, MATLAB ``conv2(kcol, krow, im, 'same')`` (mvt.filters._conv).

One pass over the image: for each output row, the column kernel is accumulated into a one-row
buffer, which the row kernel then filters, so the intermediate never exceeds one row.

``out[y, x] = sum_t krow[t] * col[y, x + rr - t]`` and
``col[y, x] = sum_t kcol[t] * im[y + rc - t, x]`` with ``rc = len(kcol) // 2``,
``rr = len(krow) // 2`` (MATLAB's 'same' crop, also for even lengths). Outside the image the
value is 0 (``replicate == 0``) or the nearest border pixel (``replicate != 0``). Only rows and
columns ``0, step, 2 step, ...`` are computed (decimation for ipyramid/ishrink).

The wrapper passes a C-contiguous 2-D image with H, W >= 1, 1-D kernels of length >= 1,
step >= 1, and ``out``, zeros of shape ``(ceil(H / step), ceil(W / step))``: allocated by NumPy,
which puts a large array on huge pages (one allocated here faults every 4 KiB: a fresh 2048x2048
float64 array costs ~14 ms against ~5.5 ms).
"""

import numpy as np


#pythran export sepconv(float64[:,:] order(C), float64[:], float64[:], int, int, float64[:,:] order(C))  # noqa: E501
#pythran export sepconv(uint8[:,:] order(C), float64[:], float64[:], int, int, float64[:,:] order(C))  # noqa: E501
#pythran export sepconv(uint16[:,:] order(C), float64[:], float64[:], int, int, float64[:,:] order(C))  # noqa: E501
#pythran export sepconv(float32[:,:] order(C), float64[:], float64[:], int, int, float64[:,:] order(C))  # noqa: E501
def sepconv(im, kcol, krow, replicate, step, out):
    h, w = im.shape
    nc = kcol.shape[0]
    nr = krow.shape[0]
    rc = nc // 2
    rr = nr // 2
    ho, wo = out.shape
    buf = np.zeros(w)
    for yo in range(ho):
        y = yo * step
        buf[:] = 0.0
        for t in range(nc):
            yy = y + rc - t
            if yy < 0 or yy >= h:
                if replicate == 0:
                    continue
                yy = 0 if yy < 0 else h - 1
            yy = max(yy, 0)       # known >= 0: the loop vectorises
            k = kcol[t]
            for x in range(w):    # float(): float32 pixels are weighted in double precision
                buf[x] += k * float(im[yy, x])
        for t in range(nr):
            d = rr - t
            kt = krow[t]
            # outputs xo whose source x = xo * step + d lies inside 0..w-1
            lo = 0 if d >= 0 else (-d + step - 1) // step
            hi = (w - 1 - d) // step if w - 1 - d >= 0 else -1
            if lo > wo:
                lo = wo
            if hi > wo - 1:
                hi = wo - 1
            if hi >= lo:
                out[yo, lo:hi + 1] += kt * buf[lo * step + d:hi * step + d + 1:step]
            if replicate != 0:
                if lo > 0:
                    out[yo, 0:lo] += kt * buf[0]
                start = hi + 1 if hi + 1 > lo else lo
                if start < wo:
                    out[yo, start:wo] += kt * buf[w - 1]
