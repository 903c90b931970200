"""Colour kernels: a 3x3 matrix applied to every row of an (N, 3) array (rgb2xyz), a
homography applied to points (homtrans) and BT.601 Y'CbCr to RGB with chroma replication
(yuv2rgb2): from tables of each code's term (yuv_rgb, 9 to 16 bits), and for 8-bit codes in
integer arithmetic with the same results (yuv_rgb8).

NumPy's ``rgb @ M.T`` on an ``(H, W, 3)`` image is a batch of tiny matrix products and several
times slower than one pass over the pixels; this is that pass. The other two are one pass each
where NumPy makes a dozen over temporaries of the image's size.
"""

import numpy as np


#pythran export apply3x3(float64[:, :] order(C), float64[:, :] order(C))
def apply3x3(rows, m):
    """``out[i] = m @ rows[i]`` for an ``(N, 3)`` C-contiguous float64 ``rows`` and a ``(3, 3)``
    ``m``; the sum in each element is taken left to right, as ``m[j, 0] r + m[j, 1] g + ...``."""
    n = rows.shape[0]
    out = np.empty((n, 3))
    m00, m01, m02 = m[0, 0], m[0, 1], m[0, 2]
    m10, m11, m12 = m[1, 0], m[1, 1], m[1, 2]
    m20, m21, m22 = m[2, 0], m[2, 1], m[2, 2]
    for i in range(n):
        r = rows[i, 0]
        g = rows[i, 1]
        b = rows[i, 2]
        out[i, 0] = m00 * r + m01 * g + m02 * b
        out[i, 1] = m10 * r + m11 * g + m12 * b
        out[i, 2] = m20 * r + m21 * g + m22 * b
    return out


#pythran export homtrans(float64[:, :] order(C), float64[:, :] order(C), float64[:, :] order(C))
def homtrans(pts, h, out):
    """``out[i] = (h[0] @ p, h[1] @ p) / (h[2] @ p)`` for the rows ``p = [x, y, w]`` of an
    ``(N, 3)`` ``pts`` (``w = 1`` for an ``(N, 2)`` one), each sum left to right; a point with
    ``h[2] @ p == 0`` gives ``inf`` or ``nan``, as IEEE division does."""
    h00, h01, h02 = h[0, 0], h[0, 1], h[0, 2]
    h10, h11, h12 = h[1, 0], h[1, 1], h[1, 2]
    h20, h21, h22 = h[2, 0], h[2, 1], h[2, 2]
    n = pts.shape[0]
    if pts.shape[1] == 3:
        for i in range(n):
            x = pts[i, 0]
            y = pts[i, 1]
            w = pts[i, 2]
            s = h20 * x + h21 * y + h22 * w
            out[i, 0] = (h00 * x + h01 * y + h02 * w) / s
            out[i, 1] = (h10 * x + h11 * y + h12 * w) / s
    else:
        for i in range(n):
            x = pts[i, 0]
            y = pts[i, 1]
            s = h20 * x + h21 * y + h22
            out[i, 0] = (h00 * x + h01 * y + h02) / s
            out[i, 1] = (h10 * x + h11 * y + h12) / s


#pythran export yuv_rgb(uint16[:, :] order(C), uint16[:, :] order(C), uint16[:, :] order(C), float64[:], float64[:], float64[:], float64[:], float64[:], int, int, float, uint16[:, :] order(C))  # noqa: E501
def yuv_rgb(y, u, v, luma, r_v, g_u, g_v, b_u, fy, fx, top, out):
    """RGB of luma ``y`` (H, W) and chroma ``u``, ``v``, each chroma sample covering ``fy x fx``
    luma samples, into ``out`` (H, 3 W), interleaved. The tables give each code's term:
    ``luma[y]``, the red gain times Cr ``r_v[v]``, the green ones ``g_u[u]`` and ``g_v[v]``, the
    blue one ``b_u[u]``. Per channel ``c = luma + ...`` (green: ``(luma - g_u) - g_v``), clipped
    to 0..1, times ``top``, plus 0.5, floored: the wrapper's NumPy arithmetic, in its order.
    Every code indexes its table (the wrapper checks that none exceeds it).

    Clipping the integer ``int(c * top + 0.5)`` to ``0..top`` gives what clipping ``c`` to
    0..1 first does (``c * top + 0.5`` is monotonic in ``c``, and truncation equals the floor
    from 0 up): pythran's ``min``/``max`` of floats made this loop 3.5x slower."""
    rows = y.shape[0]
    cols = y.shape[1]
    itop = int(top)
    for i in range(rows):
        ci = i // fy
        for cj in range(u.shape[1]):  # one chroma sample, then the luma samples it covers
            cu = u[ci, cj]
            cv = v[ci, cj]
            tr = r_v[cv]
            tgu = g_u[cu]
            tgv = g_v[cv]
            tb = b_u[cu]
            for j in range(cj * fx, min(cj * fx + fx, cols)):
                lum = luma[y[i, j]]
                r = int((lum + tr) * top + 0.5)
                g = int(((lum - tgu) - tgv) * top + 0.5)
                b = int((lum + tb) * top + 0.5)
                out[i, 3 * j] = min(max(r, 0), itop)
                out[i, 3 * j + 1] = min(max(g, 0), itop)
                out[i, 3 * j + 2] = min(max(b, 0), itop)


#pythran export yuv_rgb8(uint8[:, :] order(C), uint8[:, :] order(C), uint8[:, :] order(C), float64[:], float64[:], float64[:], float64[:], float64[:], float64[:], int, int, uint8[:, :] order(C))  # noqa: E501
def yuv_rgb8(y, u, v, luma, r_v, g_u, g_v, b_u, par, fy, fx, out):
    """:func:`yuv_rgb` for 8-bit codes, in integers: the same results (tested on every
    ``(Y, Cb, Cr)``), without a table look-up per pixel, which gcc does not vectorise.

    A channel of :func:`yuv_rgb` is ``floor(p (Y - y0) / q + c)``: ``p / q = top / ys`` in
    lowest terms (85/73 limited, 1/1 full) and ``c = 0.5 + top * t`` with ``t`` the chroma
    term (red ``r_cr (Cr - c0) / cs``). As ``p (Y - y0)`` is an integer, that is ``floor((p
    (Y - y0) + m) / q)`` with ``m = floor(q c)``, computed here as ``(A Y + K) >> 20`` with
    ``A = 2**20 p / q`` and ``K = 2**20 (m + 0.5 - p y0) / q`` rounded: their error, at most
    129 / 2**20, is below the distance ``0.5 / q`` of ``(p (Y - y0) + m + 0.5) / q`` from
    the integers. The float arithmetic rounds like this except where ``q c`` lies within 1e-6
    of an integer (a tie, or nearly: then its rounding errors decide); a chroma sample where a
    channel is that close has its pixels recomputed from the tables, as :func:`yuv_rgb` does.

    ``par`` holds ``(A, q / 2, q top r_cr / cs, q top g_cb / cs, q top g_cr / cs, q top b_cb /
    cs, 2**20 / q, 2**20 (0.5 - p y0) / q, c0, top)``: ``q c`` is ``q / 2 + q top r_cr (Cr -
    c0) / cs`` for red, ``q / 2 - (... g_cb (Cb - c0) + ... g_cr (Cr - c0))`` for green."""
    a = np.int32(par[0])
    half, ar, agu, agv, ab = par[1], par[2], par[3], par[4], par[5]
    kscale, koff, c0, top = par[6], par[7], par[8], par[9]
    rows = y.shape[0]
    cols = y.shape[1]
    wc = u.shape[1]
    zero = np.int32(0)
    hi = np.int32(255)
    kr = np.zeros(wc, np.int32)           # K of each chroma sample of the current row
    kg = np.zeros(wc, np.int32)
    kb = np.zeros(wc, np.int32)
    xr = np.zeros(wc * fx, np.int32)      # the same, repeated over the luma columns
    xg = np.zeros(wc * fx, np.int32)
    xb = np.zeros(wc * fx, np.int32)
    near = np.zeros(wc)
    ties = False
    for i in range(rows):
        if i % fy == 0:
            ur = u[i // fy]   # rows as 1-D views: with v[ci, cj] beside u[ci, cj], gcc
            vr = v[i // fy]   # found "control flow in loop" and did not vectorise it
            for cj in range(wc):
                du = float(ur[cj]) - c0
                dv = float(vr[cj]) - c0
                qr = ar * dv + half
                qg = half - (agu * du + agv * dv)
                qb = ab * du + half
                mr = float(np.int32(qr + 32768.0)) - 32768.0    # floor(): |q c| < 2**15
                mg = float(np.int32(qg + 32768.0)) - 32768.0
                mb = float(np.int32(qb + 32768.0)) - 32768.0
                er = (qr - mr) * (1.0 - (qr - mr))       # < 1e-6 when q c is that close to
                eg = (qg - mg) * (1.0 - (qg - mg))       # an integer; each is <= 1/4, so the
                eb = (qb - mb) * (1.0 - (qb - mb))       # product is < 1e-6 / 16 then
                near[cj] = (er * eg) * eb
                kr[cj] = np.int32(kscale * mr + koff)
                kg[cj] = np.int32(kscale * mg + koff)
                kb[cj] = np.int32(kscale * mb + koff)
            ties = np.min(near) < 6.25e-8
            if fx == 1:
                for j in range(wc):
                    xr[j] = kr[j]
                    xg[j] = kg[j]
                    xb[j] = kb[j]
            elif fx == 2:   # literal strides: the stores vectorise
                for j in range(wc):
                    xr[2 * j] = kr[j]
                    xr[2 * j + 1] = kr[j]
                    xg[2 * j] = kg[j]
                    xg[2 * j + 1] = kg[j]
                    xb[2 * j] = kb[j]
                    xb[2 * j + 1] = kb[j]
            else:
                for j in range(wc * fx):
                    xr[j] = kr[j // fx]
                    xg[j] = kg[j // fx]
                    xb[j] = kb[j // fx]
        for j in range(cols):
            ay = a * np.int32(y[i, j])
            out[i, 3 * j] = min(max((ay + xr[j]) >> 20, zero), hi)
            out[i, 3 * j + 1] = min(max((ay + xg[j]) >> 20, zero), hi)
            out[i, 3 * j + 2] = min(max((ay + xb[j]) >> 20, zero), hi)
        if ties:
            ci = max(i // fy, 0)
            itop = int(top)
            for cj in range(wc):
                if near[cj] < 6.25e-8:
                    cu = u[ci, cj]
                    cv = v[ci, cj]
                    for j in range(cj * fx, min(cj * fx + fx, cols)):
                        lum = luma[y[i, j]]
                        r = int((lum + r_v[cv]) * top + 0.5)
                        g = int(((lum - g_u[cu]) - g_v[cv]) * top + 0.5)
                        b = int((lum + b_u[cu]) * top + 0.5)
                        out[i, 3 * j] = min(max(r, 0), itop)
                        out[i, 3 * j + 1] = min(max(g, 0), itop)
                        out[i, 3 * j + 2] = min(max(b, 0), itop)
