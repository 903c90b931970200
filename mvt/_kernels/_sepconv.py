"""Separable 2-D convolution, MATLAB ``conv2(kcol, krow, im, 'same')`` (mvt.filters._conv).

One pass over the image: for each output row, the column kernel is accumulated into a one-row
buffer, which the row kernel then filters, so the intermediate never exceeds one row. The
buffer has room for the row kernel's reach beyond the image (zeros, or the border values), so
every tap of the row kernel runs over the whole output row; three taps are summed per pass.
Without decimation the column sums of two output rows are made in the same pass, from the rows
they share (each loaded once for both).

``out[y, x] = sum_t krow[t] * col[y, x + rr - t]`` and
``col[y, x] = sum_t kcol[t] * im[y + rc - t, x]`` with ``rc = len(kcol) // 2``,
``rr = len(krow) // 2`` (MATLAB's 'same' crop, also for even lengths). Outside the image the
value is 0 (``replicate == 0``) or the nearest border pixel (``replicate != 0``). Only rows and
columns ``0, step, 2 step, ...`` are computed (decimation for ipyramid/ishrink).

``out`` holds the output rows from ``yo0`` on (a band of the whole result: the wrappers run
bands on several threads). The wrapper (``mvt.filters._conv.sepconv_band``) passes a
C-contiguous 2-D image (float64, or uint8 with a ring of ``len(kcol) + 1`` float64 rows) with
H, W >= 1, 1-D kernels of length >= 1, step >= 1, ``yo0 >= 0`` and ``out`` of shape ``(n,
ceil(W / step))`` with ``yo0 + n <= ceil(H / step)``, whatever it holds (every value is
written), allocated by NumPy, which puts a large array on huge pages (one allocated here
faults every 4 KiB: a fresh 2048x2048 float64 array costs ~14 ms against ~5.5 ms).
"""

import numpy as np


#pythran export sepconv(uint8[:,:] order(C), float64[:,:] order(C), float64[:], float64[:], int, int, int, float64[:,:] order(C))  # noqa: E501
def sepconv(im8, rows, kcol, krow, replicate, step, yo0, out):
    """The image is ``rows`` (float64, H x W) when ``im8`` has no rows; otherwise it is the
    uint8 image ``im8`` and ``rows`` a ring of at least ``len(kcol) + 1`` rows of W samples,
    into which each image row is converted to float64 once, where it first enters a column
    window (image row ``r`` in ring row ``r % len(rows)``). The taps then read float64 rows
    either way, so the sums are the same as converting each sample at each tap, to the bit; a
    2048 x 2048 uint8 ismooth(sigma=2) took 14.0 -> 10.2 ms (one thread, AVX2). One function
    for both: a second instantiation costs as much compile time as the first.

    With ``step == 1`` the column sums of two output rows are made in one pass over the ring
    where all their rows are inside the image (or replicated): three taps of each, from the
    four rows they read, each loaded once for both (the same sums in the same order). Every
    value of ``out`` is written: each row pass sums from +0.0, as into zeros, and stores, so
    the wrapper need not zero the output (``np.zeros`` of it was ~10 % of a 512x512 uint8
    ismooth)."""
    w = rows.shape[1]
    h = im8.shape[0] if im8.shape[0] > 0 else rows.shape[0]
    nring = rows.shape[0]
    nc = kcol.shape[0]
    nr = krow.shape[0]
    rc = nc // 2
    rr = nr // 2
    ho, wo = out.shape
    # the column sums of one output row, with nr - 1 - rr places before and rr after for the
    # row kernel's reach beyond the image: zeros, or the border values when replicating; two
    # such rows one after the other (one 1-D array: its slices are all of one type, which
    # keeps pythran's C++ small)
    pl = max(nr - 1 - rr, 0)
    nb = w + nr - 1
    buf = np.zeros(2 * nb)
    col0 = buf[pl:pl + w]             # views: indexed buf[pl + x], the loops were not vectorised
    col1 = buf[nb + pl:nb + pl + w]
    buf0 = buf[0:nb]
    buf1 = buf[nb:2 * nb]
    last = -1   # the last image row converted into the ring
    m2 = 2 if step == 1 else 1        # output rows per column pass
    for yg in range(0, ho, m2):
        m = min(m2, ho - yg)
        y = (yo0 + yg) * step
        for x in range(m * nb):
            buf[x] = 0.0
        if im8.shape[0] > 0:
            top = min(y + m - 1 + rc, h - 1)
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
            if m == 2 and t0 + 3 <= nc and (replicate != 0 or (y0 - 2 >= 0 and y0 + 1 < h)):
                # output rows y and y + 1: taps t0.. t0 + 2 read rows y0 + 1 .. y0 - 2
                rm = min(max(y0 + 1, 0), h - 1)
                r0 = min(max(y0, 0), h - 1)
                r1 = min(max(y0 - 1, 0), h - 1)
                r2 = min(max(y0 - 2, 0), h - 1)
                k0, k1, k2 = kcol[t0], kcol[t0 + 1], kcol[t0 + 2]
                am = rows[max(rm - nring * (rm // nring), 0)]
                a0 = rows[max(r0 - nring * (r0 // nring), 0)]
                a1 = rows[max(r1 - nring * (r1 // nring), 0)]
                a2 = rows[max(r2 - nring * (r2 // nring), 0)]
                for x in range(w):
                    v0 = a0[x]
                    v1 = a1[x]
                    col0[x] = (((col0[x] + k0 * v0) + k1 * v1) + k2 * a2[x])
                    col1[x] = (((col1[x] + k0 * am[x]) + k1 * v0) + k2 * v1)
                continue
            _column_taps(rows, nring, h, col0, kcol, t0, y + rc - t0, replicate)
            if m == 2:
                _column_taps(rows, nring, h, col1, kcol, t0, y + 1 + rc - t0, replicate)
        _row_taps(buf0, out[yg], krow, pl, w, replicate, step)
        if m == 2:
            _row_taps(buf1, out[yg + 1], krow, pl, w, replicate, step)


def _column_taps(rows, nring, h, col, kcol, t0, y0, replicate):
    """sepconv's column sums of one output row: ``col`` += taps ``t0 .. t0 + 2`` of ``kcol``
    (those there are) times the rows ``y0, y0 - 1, y0 - 2`` of an image of ``h`` rows, held in
    the ring ``rows`` of ``nring`` rows"""
    nc = kcol.shape[0]
    w = col.shape[0]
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
        return
    for t in range(t0, min(t0 + 3, nc)):
        yy = y0 + t0 - t
        if yy < 0 or yy >= h:
            if replicate == 0:
                continue
            yy = 0 if yy < 0 else h - 1
        a0 = rows[max(yy - nring * (yy // nring), 0)]
        k = kcol[t]
        for x in range(w):
            col[x] += k * a0[x]


def _row_taps(buf, row, krow, pl, w, replicate, step):
    """sepconv's row pass of one output row: ``row[xo] = sum_t krow[t] * buf[pl + xo * step +
    rr - t]`` (summed from +0.0) over the column sums ``buf[pl:pl + w]``, extended by their
    border values first when replicating, three taps per pass, in the order of t"""
    nr = krow.shape[0]
    rr = nr // 2
    wo = row.shape[0]
    if replicate != 0:
        for x in range(pl):
            buf[x] = buf[pl]
        for x in range(rr):
            buf[pl + w + x] = buf[pl + w - 1]
    if nr < 3:
        for xo in range(wo):
            row[xo] = 0.0
    for t0 in range(0, nr, 3):
        o = max(pl + rr - t0, 2)      # >= 2 when three taps follow
        if t0 == 0 and nr >= 3:
            # the first three taps are summed from +0.0, as into a row of zeros, and stored:
            # ``out`` need not be zeros (a memset of it was ~10 % of ismooth at 512x512)
            k0, k1, k2 = krow[0], krow[1], krow[2]
            b = buf[o - 2:]
            if step == 1:
                for xo in range(wo):
                    row[xo] = (((0.0 + k0 * b[xo + 2]) + k1 * b[xo + 1]) + k2 * b[xo])
            elif step == 2:
                for xo in range(wo):
                    q = 2 * xo
                    row[xo] = (((0.0 + k0 * b[q + 2]) + k1 * b[q + 1]) + k2 * b[q])
            else:
                for xo in range(wo):
                    q = step * xo
                    row[xo] = (((0.0 + k0 * b[q + 2]) + k1 * b[q + 1]) + k2 * b[q])
        elif t0 + 3 <= nr:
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
    """``sepconv(im, k, k, 0, 2, ...)`` for a kernel of five taps (ipyramid's sigma = 1): output
    rows ``yo0 <= yo < yo1`` of the whole result into ``out`` (its rows from ``yo0`` on; any
    values before, all overwritten).

    Each image row is converted to float64 once, into a ring of five rows, with its even and
    its odd samples apart, ``[0, im[r, 0::2], 0, 0, im[r, 1::2], 0...]``; a sixth ring row of
    zeros stands for the rows outside the image. The column sums of one output row are then
    one contiguous pass over that layout, and the decimated row pass reads the even and odd
    sums at unit stride, the zeros placed where sepconv's buffer has its zero border. Each pass
    sums its five taps in one expression, in sepconv's order and from the same +0.0 (a zero
    row or border adds exactly nothing to a sum that is never -0.0), so the results are the
    same to the bit. Against five u8 conversions per column sum and stride-2 loads in the row
    pass (and sepconv for the border rows) before: the first level of a 2048x2048 uint8
    image 4.2 -> 3.6 ms (one thread, AVX2); rows outside the image no longer need sepconv."""
    h, w = im.shape
    wo = out.shape[1]
    no = w // 2
    k0, k1, k2, k3, k4 = k[0], k[1], k[2], k[3], k[4]
    nb = 2 * wo + 3
    # six ring rows one after the other in one 1-D array: the views below are then all of one
    # kind (slices of a 1-D array), which keeps pythran's C++ smaller: with a 2-D ring and
    # views of its row views this function alone took 30 s to compile by hand, now 14 s
    ring = np.zeros(6 * nb)   # the zeros at 0, wo + 1, wo + 2 and after the odd samples stay
    col = np.empty(nb)
    last = -1                 # the last image row converted into the ring
    for yo in range(yo0, yo1):
        y = max(2 * yo, 0)
        top = min(y + 2, h - 1)
        for r in range(max(last + 1, y - 2, 0), top + 1):
            # r % 5 written out (pythran 0.19's modulo bug, see sepconv)
            d = max(r - 5 * (r // 5), 0) * nb
            even = ring[d + 1:d + 1 + wo]
            odd = ring[d + wo + 3:d + wo + 3 + no]
            src = im[max(r, 0)]
            # one pass over the row for both halves (two stride-2 passes were 2-4 % slower)
            for x in range(no):
                even[x] = float(src[2 * x])
                odd[x] = float(src[2 * x + 1])
            if wo > no:
                even[wo - 1] = float(src[w - 1])
        last = max(last, top)
        # the ring rows of image rows y + 2, y + 1, .. y - 2 (sepconv's tap order), or row 5
        s0 = 5 if y + 2 >= h else (y + 2) - 5 * ((y + 2) // 5)
        s1 = 5 if y + 1 >= h else (y + 1) - 5 * ((y + 1) // 5)
        s2 = y - 5 * (y // 5)
        s3 = 5 if y < 1 else (y - 1) - 5 * ((y - 1) // 5)
        s4 = 5 if y < 2 else (y - 2) - 5 * ((y - 2) // 5)
        a0 = ring[max(s0, 0) * nb:max(s0, 0) * nb + nb]
        a1 = ring[max(s1, 0) * nb:max(s1, 0) * nb + nb]
        a2 = ring[max(s2, 0) * nb:max(s2, 0) * nb + nb]
        a3 = ring[max(s3, 0) * nb:max(s3, 0) * nb + nb]
        a4 = ring[max(s4, 0) * nb:max(s4, 0) * nb + nb]
        for x in range(nb):
            col[x] = ((((0.0 + k0 * a0[x]) + k1 * a1[x]) + k2 * a2[x]) + k3 * a3[x]) + k4 * a4[x]
        # out[yo, xo] = sum_t k[t] * colsum[2 xo + 2 - t]: even sums at col[1 + j], odd ones
        # at col[wo + 3 + j]
        ev = col[0:nb]
        od = col[wo + 2:nb]
        row = out[max(yo - yo0, 0)]
        for xo in range(wo):
            row[xo] = ((((0.0 + k0 * ev[xo + 2]) + k1 * od[xo + 1]) + k2 * ev[xo + 1])
                       + k3 * od[xo]) + k4 * ev[xo]
