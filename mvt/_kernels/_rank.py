"""Kernel: exact rank filter with a sliding histogram (irank, and iwindow's median).

Hot because sorting every window costs N log N per pixel. Here the histogram of the window is
updated as the window slides one pixel along a row: for each horizontal run of the structuring
element one sample leaves and one enters (2 updates per run and pixel). The k-th value is then
found by moving a pointer ``v`` from its position at the previous pixel (the rank changes little
between neighbours), keeping ``lt``, the number of window samples below ``v``. A coarse histogram
(bins of ``1 << shift`` values) lets the pointer skip empty stretches of a large histogram
(uint16 images, or float images mapped to the indices of their sorted distinct values).

Samples equal to ``sentinel`` are outside the image (edge mode 'none') and are not counted; in a
window that holds only ``cnt < total`` samples the rank is scaled to
``1 + round((order - 1) * (cnt - 1) / (total - 1))``, so that 1 stays the minimum, ``total`` the
maximum and the median the median.

The wrapper guarantees: ``a`` C-contiguous with shape ``(out.shape[0] + n - 1,
out.shape[1] + m - 1)``; every run (i, j0, L) inside the window; every sample not equal to
``sentinel`` in ``0 .. nbins - 1``; ``1 <= order <= total``.

Small full rectangles (irank's 3x3 and 5x5 medians) take ``select_net`` instead: a selection
network, held as data (``mvt.morphology._network`` builds it), run on whole rows so that every
compare-exchange is one vectorised pass over a row. See that function. The 5x5 median of a
uint8 image takes ``median5``: the same kind of network in four stages whose values stay in
vector registers (its stage functions are written by ``tools/gen_median5.py``).
"""

#pythran export rank_runs(uint8[:,:] order(C), int64[:,:] order(C), int, int, int, int, int, uint8[:,:] order(C))  # noqa: E501
#pythran export rank_runs(uint16[:,:] order(C), int64[:,:] order(C), int, int, int, int, int, uint16[:,:] order(C))  # noqa: E501
#pythran export rank_runs(int32[:,:] order(C), int64[:,:] order(C), int, int, int, int, int, int32[:,:] order(C))  # noqa: E501
#pythran export select_net(uint8[:,:] order(C),int64[:],int64[:],int64[:],int64[:,:] order(C),uint8[:],int,int,int,uint8[:,:] order(C))  # noqa: E501
#pythran export select_net(uint16[:,:] order(C),int64[:],int64[:],int64[:],int64[:,:] order(C),uint16[:],int,int,int,uint16[:,:] order(C))  # noqa: E501
#pythran export select_net(int32[:,:] order(C),int64[:],int64[:],int64[:],int64[:,:] order(C),int32[:],int,int,int,int32[:,:] order(C))  # noqa: E501
#pythran export median5(uint8[:,:] order(C), int64[:], int, uint8[:,:] order(C), uint8[:] order(C), uint8[:,:] order(C))  # noqa: E501
import numpy as np


def rank_runs(a, runs, nbins, shift, order, total, sentinel, out):
    """out[y, x] = the order-th smallest window sample; returns the number of empty windows."""
    hout, wout = out.shape
    nr = runs.shape[0]
    width = 1 << shift
    ncoarse = (nbins + width - 1) // width
    hist = np.zeros(ncoarse * width, np.int32)
    coarse = np.zeros(ncoarse, np.int32)
    empty = 0
    for y in range(hout):
        cnt = 0
        for t in range(nr):
            r = y + runs[t, 0]
            j0 = runs[t, 1]
            for c in range(j0, j0 + runs[t, 2]):
                p = a[r, c]
                if p != sentinel:
                    hist[p] += 1
                    coarse[p >> shift] += 1
                    cnt += 1
        v = 0
        lt = 0
        for x in range(wout):
            if x > 0:
                for t in range(nr):
                    r = y + runs[t, 0]
                    c = x - 1 + runs[t, 1]
                    p = a[r, c]
                    if p != sentinel:
                        hist[p] -= 1
                        coarse[p >> shift] -= 1
                        cnt -= 1
                        if p < v:
                            lt -= 1
                    p = a[r, c + runs[t, 2]]
                    if p != sentinel:
                        hist[p] += 1
                        coarse[p >> shift] += 1
                        cnt += 1
                        if p < v:
                            lt += 1
            if cnt == 0:
                empty += 1
                out[y, x] = 0
                continue
            k = order
            if cnt < total:
                k = 1 + ((order - 1) * (cnt - 1) * 2 + (total - 1)) // (2 * (total - 1))
            # move up while the k-th sample is above v
            while lt + hist[v] < k:
                if (v & (width - 1)) == 0 and lt + coarse[v // width] < k:
                    lt += coarse[v // width]
                    v += width
                else:
                    lt += hist[v]
                    v += 1
            # move down while at least k samples are below v
            while lt >= k:
                if (v & (width - 1)) == 0 and lt - coarse[v // width - 1] >= k:
                    v -= width
                    lt -= coarse[v // width]
                else:
                    v -= 1
                    lt -= hist[v]
            out[y, x] = v
        # empty the histogram for the next row
        for t in range(nr):
            r = y + runs[t, 0]
            j0 = wout - 1 + runs[t, 1]
            for c in range(j0, j0 + runs[t, 2]):
                p = a[r, c]
                if p != sentinel:
                    hist[p] -= 1
                    coarse[p >> shift] -= 1
    return empty


def select_net(a, rowmap, left, right, prog, t, stride, nb, top, out):
    """out[y, :] = row ``top`` of the work rows after ``prog`` ran on the padded rows y .. y+n-1.

    The padded image is not made: padded row ``r`` is image row ``rowmap[r]``, its first
    ``len(left)`` samples are the image columns ``left`` and its last ``len(right)`` the
    columns ``right`` (as ``mvt.morphology._window.pad_maps`` says; no fill value, so not for
    edge 'none'). ``nb`` output rows are done at once: work row ``i`` (one per wire of the
    program) is ``t[i * nb * stride : (i + 1) * nb * stride]``, and its segment ``b`` (``stride
    >= wp`` samples from ``b * stride``) belongs to output row ``y + b``. The n padded rows of
    each output row are copied into the segments of work rows 0 .. n-1, and every instruction
    ``(code, d, s, shift, shrink)`` of ``prog`` is applied in one pass over its rows, up to
    ``shrink`` samples before the end of the last segment, ``wp`` being the padded width: code
    0 compare-exchange (``t[d] = min``, ``t[s] = max``), 1 only the minimum into ``t[d]``, 2
    only the maximum into ``t[s]``, 3 copy ``t[d, x] = t[s, x + shift]``. What a pass computes
    past ``wp - shrink`` in a segment, from the next segment, is never used (that is what
    ``shrink`` says). Only ``min``/``max`` of two samples: exact for every dtype.

    The caller (``mvt.morphology.rank``) gives ``t`` 64-byte aligned and ``stride`` a multiple
    of 64 bytes: with rows of ``wp`` samples packed one after the other, most vector loads and
    stores of a pass straddle two cache lines, and the 5x5 median of a 2048x2048 uint8 image
    took 17.1 instead of 12.1 ms (one thread, AVX2). ``nb`` makes the passes of a narrow image
    long enough to pay for their start (512 wide: 0.81 -> 0.71 ms, 97: 0.10 -> 0.05 ms). A 2-D
    work array passed in (``t[i, x]``) took the C++ compiler over 6 minutes and 3 GB; this flat
    one, seconds. Every offset is written ``max(..., 0)`` so that the loops vectorise.
    """
    w = a.shape[1]
    hout, wout = out.shape
    n = rowmap.shape[0] - hout + 1
    nl = left.shape[0]
    nr = right.shape[0]
    wp = nl + w + nr
    st = max(stride, 0)
    nb = max(nb, 1)
    sup = st * nb
    for y0 in range(0, hout, nb):
        rows = min(nb, hout - y0)
        for b in range(rows):
            for r in range(n):
                src = max(rowmap[y0 + b + r], 0)
                o = max(r * sup + b * st, 0)
                for j in range(nl):
                    t[o + j] = a[src, max(left[j], 0)]
                for x in range(w):
                    t[o + nl + x] = a[src, x]
                for j in range(nr):
                    t[o + nl + w + j] = a[src, max(right[j], 0)]
        for k in range(prog.shape[0]):
            code = prog[k, 0]
            d = max(prog[k, 1] * sup, 0)
            s = max(prog[k, 2] * sup, 0)
            length = max((rows - 1) * st + wp - prog[k, 4], 0)
            if code == 0:
                for x in range(length):
                    u = t[d + x]
                    v = t[s + x]
                    t[d + x] = u if u < v else v
                    t[s + x] = v if u < v else u
            elif code == 1:
                for x in range(length):
                    u = t[d + x]
                    v = t[s + x]
                    t[d + x] = u if u < v else v
            elif code == 2:
                for x in range(length):
                    u = t[d + x]
                    v = t[s + x]
                    t[s + x] = v if u < v else u
            else:
                src = s + max(prog[k, 3], 0)
                for x in range(length):
                    t[d + x] = t[src + x]
        for b in range(rows):
            o = max(top * sup + b * st, 0)
            for x in range(wout):
                out[y0 + b, x] = t[o + x]


def median5(a, rowmap, nl, strips, t, out):
    """out[y, x] = the median (13th smallest) of the 5x5 window of the padded image, uint8.

    The padded image is not made: padded row ``r`` is image row ``rowmap[r]`` and padded
    column ``j`` is image column ``j - nl`` (``nl`` = 2, or 0 for edge 'trim'). The output row
    is done in tiles of ``_TW`` columns, in four stages that share work between neighbouring
    windows: each column of 5 samples is sorted once (it lies in 5 windows), neighbouring
    sorted columns are merged into sorted pairs, a pair and the next column into sorted triples
    (only ranks 2 .. 12 are kept: no other can be the median of a triple and a pair), and the
    median of window x is the 13th of triple x and pair x + 3. A tile whose padded columns
    ``c0 .. c0 + _TW + 3`` are not all inside the image reads them from ``strips`` instead: the
    ``s``-th such tile of a row (in order) is rows ``s * H .. s * H + H - 1``, image rows with
    the tile's padded columns (the caller makes them). Work row ``i`` is ``t[i * _ST : (i + 1) *
    _ST]`` (``_NROWS`` rows; the caller aligns ``t`` on 64 bytes). Per output pixel: 5 + 10 + 15
    + 21 loads and 5 + 10 + 11 + 1 stores, against 98 passes of ``select_net``. Only min/max of
    samples: exact.
    """
    h, w = a.shape
    hout, wout = out.shape
    for y in range(hout):
        s = 0
        for c0 in range(0, wout, _TW):
            if c0 >= nl and c0 - nl + _TW + 4 <= w:
                _m5_sort_columns(a, rowmap[y], rowmap[y + 1], rowmap[y + 2], rowmap[y + 3],
                                 rowmap[y + 4], c0 - nl, t)
            else:
                o = s * h
                _m5_sort_columns(strips, o + rowmap[y], o + rowmap[y + 1], o + rowmap[y + 2],
                                 o + rowmap[y + 3], o + rowmap[y + 4], 0, t)
                s += 1
            _m5_merge_pairs(t)
            _m5_merge_triples(t)
            _m5_select(t, out[y], c0, min(_TW, wout - c0))


# The stages of median5: see tools/gen_median5.py for why each output is one expression.
# BEGIN generated by tools/gen_median5.py
_TW = 256  # output columns per tile
_ST = 320  # work-row stride
_NROWS = 26  # work rows


def _m5_sort_columns(a, i0, i1, i2, i3, i4, off, t):
    """Work rows 0-4 = columns off .. off + TW + 3 of rows i0 .. i4 of a, each sorted."""
    r0 = a[max(i0, 0)]
    r1 = a[max(i1, 0)]
    r2 = a[max(i2, 0)]
    r3 = a[max(i3, 0)]
    r4 = a[max(i4, 0)]
    o = max(off, 0)
    for x in range(260):
        t[0 + x], t[320 + x], t[640 + x], t[960 + x], t[1280 + x] = np.minimum(np.minimum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x])), r4[o + x]), np.minimum(np.minimum(np.minimum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x]))), np.minimum(np.maximum(np.minimum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x]))), np.maximum(np.minimum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x])), r4[o + x]))), np.maximum(np.minimum(np.minimum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x]))), np.minimum(np.maximum(np.minimum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x]))), np.maximum(np.minimum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x])), r4[o + x]))), np.minimum(np.maximum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.maximum(np.minimum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x]))), np.maximum(np.minimum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x])), r4[o + x]))), np.maximum(np.maximum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.maximum(np.minimum(np.maximum(r0[o + x], r1[o + x]), np.maximum(r2[o + x], r3[o + x])), np.maximum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x]))), np.maximum(np.minimum(np.minimum(r0[o + x], r1[o + x]), np.minimum(r2[o + x], r3[o + x])), r4[o + x])))  # noqa: E501


def _m5_merge_pairs(t):
    """Work rows 5-14 = columns x and x + 1 merged (10 sorted)."""
    for x in range(259):
        t[1600 + x], t[1920 + x], t[2240 + x], t[2560 + x], t[2880 + x], t[3200 + x], t[3520 + x], t[3840 + x], t[4160 + x], t[4480 + x] = np.minimum(t[0 + x], t[1 + x]), np.minimum(np.minimum(t[320 + x], t[321 + x]), np.minimum(np.minimum(t[640 + x], t[641 + x]), np.minimum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.maximum(np.minimum(t[320 + x], t[321 + x]), np.minimum(np.minimum(t[640 + x], t[641 + x]), np.minimum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.minimum(np.minimum(np.minimum(t[960 + x], t[961 + x]), np.maximum(t[320 + x], t[321 + x])), np.maximum(np.minimum(t[640 + x], t[641 + x]), np.minimum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.maximum(np.minimum(np.minimum(t[960 + x], t[961 + x]), np.maximum(t[320 + x], t[321 + x])), np.maximum(np.minimum(t[640 + x], t[641 + x]), np.minimum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.minimum(np.maximum(np.minimum(t[960 + x], t[961 + x]), np.maximum(t[320 + x], t[321 + x])), np.minimum(np.maximum(t[640 + x], t[641 + x]), np.maximum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.maximum(np.maximum(np.minimum(t[960 + x], t[961 + x]), np.maximum(t[320 + x], t[321 + x])), np.minimum(np.maximum(t[640 + x], t[641 + x]), np.maximum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.minimum(np.maximum(t[960 + x], t[961 + x]), np.maximum(np.maximum(t[640 + x], t[641 + x]), np.maximum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.maximum(np.maximum(t[960 + x], t[961 + x]), np.maximum(np.maximum(t[640 + x], t[641 + x]), np.maximum(np.minimum(t[1280 + x], t[1281 + x]), np.maximum(t[0 + x], t[1 + x])))), np.maximum(t[1280 + x], t[1281 + x])  # noqa: E501


def _m5_merge_triples(t):
    """Work rows 15-25 = ranks 2 .. 12 of columns x, x + 1, x + 2 merged (15)."""
    for x in range(256):
        t[4800 + x], t[5120 + x], t[5440 + x], t[5760 + x], t[6080 + x], t[6400 + x], t[6720 + x], t[7040 + x], t[7360 + x], t[7680 + x], t[8000 + x] = np.maximum(np.minimum(t[1920 + x], t[322 + x]), np.minimum(np.minimum(t[2240 + x], t[642 + x]), np.minimum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.minimum(np.minimum(np.minimum(t[2560 + x], t[962 + x]), np.minimum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.maximum(np.minimum(t[2240 + x], t[642 + x]), np.minimum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.maximum(np.minimum(np.minimum(t[2560 + x], t[962 + x]), np.minimum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.maximum(np.minimum(t[2240 + x], t[642 + x]), np.minimum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.minimum(np.maximum(np.minimum(t[2560 + x], t[962 + x]), np.minimum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.minimum(np.minimum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.maximum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.maximum(np.maximum(np.minimum(t[2560 + x], t[962 + x]), np.minimum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.minimum(np.minimum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.maximum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.minimum(np.minimum(np.minimum(t[3840 + x], np.maximum(t[2560 + x], t[962 + x])), np.maximum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.maximum(np.minimum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.maximum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.maximum(np.minimum(np.minimum(t[3840 + x], np.maximum(t[2560 + x], t[962 + x])), np.maximum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.maximum(np.minimum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.maximum(np.minimum(t[2880 + x], t[1282 + x]), np.minimum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.minimum(np.maximum(np.minimum(t[3840 + x], np.maximum(t[2560 + x], t[962 + x])), np.maximum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.minimum(np.maximum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.minimum(np.maximum(t[2880 + x], t[1282 + x]), np.maximum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.maximum(np.maximum(np.minimum(t[3840 + x], np.maximum(t[2560 + x], t[962 + x])), np.maximum(t[3200 + x], np.minimum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x])))), np.minimum(np.maximum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.minimum(np.maximum(t[2880 + x], t[1282 + x]), np.maximum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.minimum(np.minimum(np.maximum(t[3840 + x], np.maximum(t[2560 + x], t[962 + x])), np.maximum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x]))), np.maximum(np.maximum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.minimum(np.maximum(t[2880 + x], t[1282 + x]), np.maximum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x]))))), np.maximum(np.minimum(np.maximum(t[3840 + x], np.maximum(t[2560 + x], t[962 + x])), np.maximum(t[4480 + x], np.maximum(t[1920 + x], t[322 + x]))), np.maximum(np.maximum(t[3520 + x], np.maximum(t[2240 + x], t[642 + x])), np.minimum(np.maximum(t[2880 + x], t[1282 + x]), np.maximum(t[4160 + x], np.maximum(t[1600 + x], t[2 + x])))))  # noqa: E501


def _m5_select(t, orow, c0, n):
    """orow[c0 + x] = the 13th of triple x (15 sorted) and pair x + 3 (10 sorted)."""
    o = max(c0, 0)
    for x in range(n):
        orow[o + x] = np.minimum(np.minimum(np.minimum(t[8000 + x], np.maximum(t[7680 + x], t[1603 + x])), np.minimum(np.maximum(t[7360 + x], t[1923 + x]), np.minimum(np.maximum(t[7040 + x], t[2243 + x]), np.maximum(t[6720 + x], t[2563 + x])))), np.minimum(np.minimum(np.maximum(t[6400 + x], t[2883 + x]), np.minimum(np.maximum(t[6080 + x], t[3203 + x]), np.maximum(t[5760 + x], t[3523 + x]))), np.minimum(np.maximum(t[5440 + x], t[3843 + x]), np.minimum(np.maximum(t[5120 + x], t[4163 + x]), np.maximum(t[4800 + x], t[4483 + x])))))  # noqa: E501
# END generated
