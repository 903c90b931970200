"""Colour kernels: a 3x3 matrix applied to every row of an (N, 3) array (rgb2xyz), a
homography applied to points (homtrans) and BT.601 Y'CbCr to RGB with chroma replication
(yuv2rgb2): from tables of each code's term (yuv_rgb, 9 to 16 bits), and for 8-bit codes in
integer arithmetic with the same results (yuv_rgb8, its chroma terms from chroma_k8).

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


#pythran export chroma_k8(uint8[:], uint8[:], int32[:], uint16[:], uint16[:], uint16[:], int)
def chroma_k8(ur, vr, kp, xr, xg, xb, fx):
    """The chroma term ``K`` of :func:`yuv_rgb8` for one row of codes ``ur`` (Cb), ``vr`` (Cr),
    each written ``fx`` times into ``xr``, ``xg``, ``xb`` (red, green, blue; ``fx`` times the
    row's length); returns how many of the samples are near ties (see :func:`yuv_rgb8`).

    With ``d = code - 128``, a channel's ``m = floor(q c)`` is ``I d + ((F d + B) >> 23)``
    (green: ``Iu du + Iv dv + ((Fu du + Fv dv + B) >> 23)``) and ``K = kq m + kc``; ``kp`` holds
    ``[Ir, Fr, Br, Ib, Fb, Bb, Igu, Igv, Fgu, Fgv, Bg, kq, kc, w, P, k0]``, which the wrapper
    found for its levels and the tests compare with the float arithmetic on every code and
    pair. A sample is a near tie where some channel's ``F d + B`` lies within ``w`` of a
    multiple of ``2**23`` (``w = 0``: none). Every product and sum fits in int32, so gcc
    vectorises the loop over 8 samples at a time, where the table look-ups it replaces stayed
    scalar (1024x1024 4:2:0, AVX2: 0.34 -> 0.19 ms for the 512 chroma rows)."""
    c128 = np.int32(128)
    ir, fr, br = np.int32(kp[0]), np.int32(kp[1]), np.int32(kp[2])
    ib, fb, bb = np.int32(kp[3]), np.int32(kp[4]), np.int32(kp[5])
    igu, igv = np.int32(kp[6]), np.int32(kp[7])
    fgu, fgv, bg = np.int32(kp[8]), np.int32(kp[9]), np.int32(kp[10])
    kq, kc = np.int32(kp[11]), np.int32(kp[12])
    w = np.int32(kp[13])
    s = np.int32(23)
    wc = ur.shape[0]
    if fx == 2:   # literal strides: gcc stores each pair as one word
        for cj in range(wc):
            cb = np.int32(ur[cj]) - c128
            cr = np.int32(vr[cj]) - c128
            kr = np.uint16(kq * (ir * cr + ((fr * cr + br) >> s)) + kc)
            kg = np.uint16(kq * (igu * cb + igv * cr + ((fgu * cb + fgv * cr + bg) >> s)) + kc)
            kb = np.uint16(kq * (ib * cb + ((fb * cb + bb) >> s)) + kc)
            xr[2 * cj] = kr
            xr[2 * cj + 1] = kr
            xg[2 * cj] = kg
            xg[2 * cj + 1] = kg
            xb[2 * cj] = kb
            xb[2 * cj + 1] = kb
    else:
        for cj in range(wc):
            cb = np.int32(ur[cj]) - c128
            cr = np.int32(vr[cj]) - c128
            kr = np.uint16(kq * (ir * cr + ((fr * cr + br) >> s)) + kc)
            kg = np.uint16(kq * (igu * cb + igv * cr + ((fgu * cb + fgv * cr + bg) >> s)) + kc)
            kb = np.uint16(kq * (ib * cb + ((fb * cb + bb) >> s)) + kc)
            for j in range(cj * fx, cj * fx + fx):
                xr[j] = kr
                xg[j] = kg
                xb[j] = kb
    ties = 0
    if w > 0:   # a loop of its own: limited range has no ties, and pays nothing for them
        mask = np.int32(8388607)
        w2 = w + w
        for cj in range(wc):
            cb = np.int32(ur[cj]) - c128
            cr = np.int32(vr[cj]) - c128
            ties += np.int32((((fr * cr + br + w) & mask) < w2)
                             | (((fgu * cb + fgv * cr + bg + w) & mask) < w2)
                             | (((fb * cb + bb + w) & mask) < w2))
    return ties


#pythran export yuv_rgb8(uint8[:, :] order(C), uint8[:, :] order(C), uint8[:, :] order(C), float64[:], float64[:], float64[:], float64[:], float64[:], int32[:], int, int, int, uint8[:, :] order(C))  # noqa: E501
def yuv_rgb8(y, u, v, luma, r_v, g_u, g_v, b_u, kp, mh, fy, fx, out):
    """:func:`yuv_rgb` for 8-bit codes, in exact 16-bit integer arithmetic: the same results
    (tested on every ``(Y, Cb, Cr)``), without a table look-up per pixel, which gcc does not
    vectorise.

    A channel of :func:`yuv_rgb` is ``floor(p (Y - y0) / q + c)``: ``p / q = top / ys`` in
    lowest terms (85/73 limited, 1/1 full) and ``c = 0.5 + top * t`` with ``t`` the chroma
    term (red ``r_cr (Cr - c0) / cs``). As ``p (Y - y0)`` is an integer, that is ``floor((p
    (Y - y0) + m) / q)`` with ``m = floor(q c)``. With a scale ``s`` and an offset ``k0`` that
    make it non-negative, ``x = P Y + K`` (``P = p s``, ``K = s (m - p y0 + q k0) + h`` from
    :func:`chroma_k8`) is below 2**16, and ``floor(x mh / 2**22) - k0`` is the channel:
    limited ``s = 1, h = 0, mh = ceil(2**22 / 73) = 57457`` (exact for every ``x < 73584``),
    full ``s = 64, h = 32, mh = 65535``. ``(x mh) >> 16`` is one ``vpmulhuw`` (gcc finds it only
    when ``mh`` comes from an int argument, not from ``kp``); clipping it to ``64 k0 .. 64 (k0 +
    255) + 63`` before the last shift by 6 clips the channel to 0..255. Near ties (``q c`` of
    some channel within 1e-6 of an integer, full range only: then the float arithmetic's
    rounding decides) are recomputed from the float tables, as :func:`yuv_rgb` does.
    Each row's channels go to planar rows, then interleaved into ``out``: one loop doing both
    stays scalar in the SSE2 build. 1024x1024 4:2:0: AVX2 0.85 -> 0.57 ms, SSE2 3.2 -> 1.65
    (int32 ``(A Y + K) >> 20``, one loop, before)."""
    pm = np.uint16(kp[14])
    mul = np.uint16(mh)
    k0 = np.uint16(kp[15])
    lo = np.uint16(kp[15] * 64)
    hv = np.uint16(kp[15] * 64 + 255 * 64 + 63)
    six = np.uint16(6)
    s16 = np.uint32(16)
    rows = y.shape[0]
    cols = y.shape[1]
    wc = u.shape[1]
    xr = np.zeros(wc * fx, np.uint16)      # K of each luma column of the current chroma row
    xg = np.zeros(wc * fx, np.uint16)
    xb = np.zeros(wc * fx, np.uint16)
    rr = np.zeros(cols, np.uint8)         # the current row's channels
    gg = np.zeros(cols, np.uint8)
    bb = np.zeros(cols, np.uint8)
    ties = 0
    for i in range(rows):
        if i % fy == 0:   # rows as 1-D views: with v[ci, cj] beside u[ci, cj], gcc found
            ties = chroma_k8(u[i // fy], v[i // fy], kp, xr, xg, xb, fx)  # "control flow"
        for j in range(cols):   # planar rows first: SSE2 vectorises this loop too
            py = pm * np.uint16(y[i, j])
            vr = min(max(np.uint16((np.uint32(np.uint16(py + xr[j])) * np.uint32(mul)) >> s16),
                         lo), hv)
            vg = min(max(np.uint16((np.uint32(np.uint16(py + xg[j])) * np.uint32(mul)) >> s16),
                         lo), hv)
            vb = min(max(np.uint16((np.uint32(np.uint16(py + xb[j])) * np.uint32(mul)) >> s16),
                         lo), hv)
            rr[j] = (vr >> six) - k0
            gg[j] = (vg >> six) - k0
            bb[j] = (vb >> six) - k0
        o = out[i]
        for j in range(cols):   # then interleaved (vpshufb in the AVX2 build)
            o[3 * j] = rr[j]
            o[3 * j + 1] = gg[j]
            o[3 * j + 2] = bb[j]
        if ties > 0:
            ci = max(i // fy, 0)
            c128 = np.int32(128)
            mask = np.int32(8388607)
            w = np.int32(kp[13])
            for cj in range(wc):
                cu = u[ci, cj]
                cv = v[ci, cj]
                cb = np.int32(cu) - c128
                cr = np.int32(cv) - c128
                if ((((np.int32(kp[1]) * cr + np.int32(kp[2]) + w) & mask) < w + w)
                        or (((np.int32(kp[8]) * cb + np.int32(kp[9]) * cr + np.int32(kp[10]) + w)
                             & mask) < w + w)
                        or (((np.int32(kp[4]) * cb + np.int32(kp[5]) + w) & mask) < w + w)):
                    for j in range(cj * fx, min(cj * fx + fx, cols)):
                        lum = luma[y[i, j]]
                        r = int((lum + r_v[cv]) * 255.0 + 0.5)
                        g = int(((lum - g_u[cu]) - g_v[cv]) * 255.0 + 0.5)
                        b = int((lum + b_u[cu]) * 255.0 + 0.5)
                        out[i, 3 * j] = min(max(r, 0), 255)
                        out[i, 3 * j + 1] = min(max(g, 0), 255)
                        out[i, 3 * j + 2] = min(max(b, 0), 255)
