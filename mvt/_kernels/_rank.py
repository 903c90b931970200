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
compare-exchange is one vectorised pass over a row. See that function.
"""

#pythran export rank_runs(uint8[:,:] order(C), int64[:,:] order(C), int, int, int, int, int, uint8[:,:] order(C))  # noqa: E501
#pythran export rank_runs(uint16[:,:] order(C), int64[:,:] order(C), int, int, int, int, int, uint16[:,:] order(C))  # noqa: E501
#pythran export rank_runs(int32[:,:] order(C), int64[:,:] order(C), int, int, int, int, int, int32[:,:] order(C))  # noqa: E501
#pythran export select_net(uint8[:,:] order(C),int64[:],int64[:],int64[:],int64[:,:] order(C),int,int,uint8[:,:] order(C))  # noqa: E501
#pythran export select_net(uint16[:,:] order(C),int64[:],int64[:],int64[:],int64[:,:] order(C),int,int,uint16[:,:] order(C))  # noqa: E501
#pythran export select_net(int32[:,:] order(C),int64[:],int64[:],int64[:],int64[:,:] order(C),int,int,int32[:,:] order(C))  # noqa: E501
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


def select_net(a, rowmap, left, right, prog, nrows, top, out):
    """out[y, :] = row ``top`` of ``t`` after running ``prog`` on the padded rows y .. y+n-1.

    The padded image is not made: padded row ``r`` is image row ``rowmap[r]``, its first
    ``len(left)`` samples are the image columns ``left`` and its last ``len(right)`` the
    columns ``right`` (as ``mvt.morphology._window.pad_maps`` says; no fill value, so not for
    edge 'none'). For each output row the n padded rows are copied into rows 0 .. n-1 of the
    work array ``t`` (``nrows`` rows) and every instruction ``(code, d, s, shift, shrink)`` of
    ``prog`` is applied to the first ``wp - shrink`` samples of its rows, ``wp`` being the
    padded width: code 0 compare-exchange (``t[d] = min``, ``t[s] = max``), 1 only the
    minimum into ``t[d]``, 2 only the maximum into ``t[s]``, 3 copy ``t[d, x] = t[s, x +
    shift]``. Only ``min``/``max`` of two samples: exact for every dtype.
    """
    w = a.shape[1]
    hout, wout = out.shape
    n = rowmap.shape[0] - hout + 1
    nl = left.shape[0]
    nr = right.shape[0]
    wp = nl + w + nr
    t = np.empty((nrows, wp), a.dtype)
    for y in range(hout):
        for r in range(n):
            src = max(rowmap[y + r], 0)
            for j in range(nl):
                t[r, j] = a[src, max(left[j], 0)]
            for x in range(w):
                t[r, nl + x] = a[src, x]
            for j in range(nr):
                t[r, nl + w + j] = a[src, max(right[j], 0)]
        for k in range(prog.shape[0]):
            code = prog[k, 0]
            d = max(prog[k, 1], 0)
            s = max(prog[k, 2], 0)
            length = wp - prog[k, 4]
            if code == 0:
                for x in range(length):
                    u = t[d, x]
                    v = t[s, x]
                    t[d, x] = u if u < v else v
                    t[s, x] = v if u < v else u
            elif code == 1:
                for x in range(length):
                    u = t[d, x]
                    v = t[s, x]
                    t[d, x] = u if u < v else v
            elif code == 2:
                for x in range(length):
                    u = t[d, x]
                    v = t[s, x]
                    t[s, x] = v if u < v else u
            else:
                sh = max(prog[k, 3], 0)  # non-negative, so the copy vectorises
                for x in range(length):
                    t[d, x] = t[s, x + sh]
        tp = max(top, 0)  # non-negative indices throughout, so that every loop vectorises
        for x in range(wout):
            out[y, x] = t[tp, x]
