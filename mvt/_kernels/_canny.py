"""Canny edges (mvt.filters.canny.icanny): the smoothed gradients, their magnitude and the
non-maximum suppression along the gradient direction in one pass over the image (``edges``),
then hysteresis in place (``hysteresis``). The NumPy reference functions of
mvt/filters/canny.py give the same numbers, bit for bit.

``edges`` keeps three rows of the gradients and of their magnitude: no image-sized
intermediate. The wrapper passes a C-contiguous image with H, W >= 1 (as ``im8`` if it is
uint8, else as ``imf`` in float64, the other an empty ``(0, 0)`` array), the two 1-D factors
``ks`` (smoothing) and ``kd`` (difference) of one odd length, the band of rows ``0 <= y0 <= y1
<= H`` to compute, and ``out``, float64 zeros of the image's shape allocated by NumPy (huge
pages).

Compile time: pythran types a variable by every expression assigned to it anywhere in the
function, and g++ instantiates those chains of types; a name used in both the gradients and the
suppression (``t``, ``c0``, ``yc`` had been) ties the two chains together. With distinct names
the AVX2 build took 64 s of CPU instead of 95 (g++ spends ~87 % of it in template
instantiation, not in optimisation), with the same code. One exported form for both dtypes,
with only the column pass written once per dtype, halves it again (both builds 57.5 + 50.6 s
-> 32.2 + 21.6 s, `ninja -j1`, the baseline one with `pythran -E`): an export per dtype
instantiates all of ``edges`` twice.
"""

import numpy as np


#pythran export edges(uint8[:,:] order(C), float64[:,:] order(C), float64[:], float64[:], int, int, float64[:,:] order(C))  # noqa: E501
def edges(im8, imf, ks, kd, y0, y1, out):
    """out[y0:y1] = the gradient magnitude where it is a maximum along the gradient direction,
    0 elsewhere; returns the largest value of ``out[y0:y1]``. The other rows of ``out`` are not
    written (bands of rows are run on several threads).

    The image is ``im8`` (uint8) if it has rows, else ``imf`` (float64): the other one is an
    empty ``(0, 0)`` array. ``out`` has the image's shape.

    The gradients are ``gx = kd along the rows of ks down the columns`` and
    ``gy = ks along the rows of kd down the columns``, true convolutions with the image border
    replicated; ``ks`` must be symmetric and ``kd`` antisymmetric (``kd[r] == 0``), and the sums
    are made in the order of the NumPy reference ``mvt.filters.canny._gradients``. The two
    neighbours one pixel away along ``(gx, gy)`` (x along columns, y down rows) are linearly
    interpolated between the two nearest of the 8 neighbours. A pixel is kept when
    ``mag > 0``, ``mag >= the neighbour up the gradient`` and ``mag > the one down it``, so a
    two-pixel plateau gives one edge pixel, not two. The outermost rows and columns stay 0.
    """
    h, w = out.shape
    is8 = im8.shape[0] > 0
    n = ks.shape[0]
    r = max(n // 2, 0)
    cs = np.zeros(w + 2 * r)          # ks down the columns, border-replicated along the row
    cd = np.zeros(w + 2 * r)          # kd down the columns
    gx = np.zeros((3, w))             # rows y - 2, y - 1, y of the gradients, by y % 3
    gy = np.zeros((3, w))
    mg = np.zeros((3, w))
    # the largest kept value of each column (a max-reduction into one scalar would keep the
    # loop from vectorising)
    best = np.zeros(w)
    c0 = ks[r]
    # gradient row y is made at step y, and row yc = y - 1 suppressed: the band needs the
    # gradients of rows y0 - 1 to y1 (each band makes the two beyond it again)
    for y in range(max(y0 - 1, 0), min(y1 + 1, h + 1)):
        if y < h:
            j = y % 3
            # Down the columns, written once per dtype (one instantiation of the rest: half
            # the compile time of a generic image argument). The factors are symmetric (ks)
            # and antisymmetric (kd) about their centre r: each pair of rows y + r - t,
            # y - r + t is added (subtracted) once and weighted once. Two pairs per pass over
            # the row, so that the partial sums are loaded and stored half as often. Order of
            # the sums: the centre term, then t = 0, 1, ..., r - 1.
            if is8:
                for x in range(w):
                    cs[x + r] = c0 * float(im8[y, x])
                    cd[x + r] = 0.0
                for t8 in range(0, r, 2):
                    ra8 = min(max(y + r - t8, 0), h - 1)
                    rb8 = max(y - r + t8, 0)
                    if t8 + 2 <= r:
                        rc8 = min(max(y + r - t8 - 1, 0), h - 1)
                        rd8 = max(y - r + t8 + 1, 0)
                        e0, e1, f0, f1 = ks[t8], ks[t8 + 1], kd[t8], kd[t8 + 1]
                        for x in range(w):
                            pa8 = float(im8[ra8, x])
                            pb8 = float(im8[rb8, x])
                            pc8 = float(im8[rc8, x])
                            pd8 = float(im8[rd8, x])
                            cs[x + r] = (cs[x + r] + e0 * (pa8 + pb8)) + e1 * (pc8 + pd8)
                            cd[x + r] = (cd[x + r] + f0 * (pa8 - pb8)) + f1 * (pc8 - pd8)
                    else:
                        e0, f0 = ks[t8], kd[t8]
                        for x in range(w):
                            pa8 = float(im8[ra8, x])
                            pb8 = float(im8[rb8, x])
                            cs[x + r] += e0 * (pa8 + pb8)
                            cd[x + r] += f0 * (pa8 - pb8)
            else:
                for x in range(w):
                    cs[x + r] = c0 * imf[y, x]
                    cd[x + r] = 0.0
                for tf in range(0, r, 2):
                    raf = min(max(y + r - tf, 0), h - 1)
                    rbf = max(y - r + tf, 0)
                    if tf + 2 <= r:
                        rcf = min(max(y + r - tf - 1, 0), h - 1)
                        rdf = max(y - r + tf + 1, 0)
                        g0, g1, k0, k1 = ks[tf], ks[tf + 1], kd[tf], kd[tf + 1]
                        for x in range(w):
                            paf = imf[raf, x]
                            pbf = imf[rbf, x]
                            pcf = imf[rcf, x]
                            pdf = imf[rdf, x]
                            cs[x + r] = (cs[x + r] + g0 * (paf + pbf)) + g1 * (pcf + pdf)
                            cd[x + r] = (cd[x + r] + k0 * (paf - pbf)) + k1 * (pcf - pdf)
                    else:
                        g0, k0 = ks[tf], kd[tf]
                        for x in range(w):
                            paf = imf[raf, x]
                            pbf = imf[rbf, x]
                            cs[x + r] += g0 * (paf + pbf)
                            cd[x + r] += k0 * (paf - pbf)
            for x in range(r):   # replicate the border
                cs[x] = cs[r]
                cd[x] = cd[r]
                cs[w + r + x] = cs[w + r - 1]
                cd[w + r + x] = cd[w + r - 1]
            # along the row: gx from cs with kd, gy from cd with ks, the same pairing
            for x in range(w):
                gx[j, x] = 0.0
                gy[j, x] = c0 * cd[x + r]
            for t in range(0, r - 1, 2):
                o = max(2 * r - t, 1)
                if t + 2 <= r - 1:
                    a0, a1, b0, b1 = ks[t], ks[t + 1], kd[t], kd[t + 1]
                    for x in range(w):
                        q = x + o
                        p = x + t
                        gx[j, x] = ((gx[j, x] + b0 * (cs[q] - cs[p]))
                                    + b1 * (cs[q - 1] - cs[p + 1]))
                        gy[j, x] = ((gy[j, x] + a0 * (cd[q] + cd[p]))
                                    + a1 * (cd[q - 1] + cd[p + 1]))
                else:
                    a0, b0 = ks[t], kd[t]
                    for x in range(w):
                        q = x + o
                        p = x + t
                        gx[j, x] += b0 * (cs[q] - cs[p])
                        gy[j, x] += a0 * (cd[q] + cd[p])
            # The last tap and the magnitude in one loop (gx, gy still in registers; 2048
            # 38.6 -> 37.2 ms). Apart from it, so that `mg` is assigned at this level only:
            # the same fusion inside the loop over t doubled the compile time (README).
            if r > 0:     # (r = 0: gx = gy = 0, and mg keeps its zeros)
                tl = max(r - 1, 0)
                ol = max(2 * r - tl, 1)
                al, bl = ks[tl], kd[tl]
                for x in range(w):
                    ql = x + ol
                    pl = x + tl
                    gx[j, x] += bl * (cs[ql] - cs[pl])
                    gy[j, x] += al * (cd[ql] + cd[pl])
                    mg[j, x] = np.sqrt(gx[j, x] * gx[j, x] + gy[j, x] * gy[j, x])
        yc = max(y - 1, 0)            # max: an index pythran knows is >= 0 (the loop vectorises)
        if yc < 1 or yc > h - 2 or yc < y0:
            continue
        ju = (yc + 2) % 3
        jc = yc % 3
        jl = (yc + 1) % 3
        # names distinct from the gradients' (module docstring: compile time)
        for c in range(1, w - 1):
            m = mg[jc, c]
            dx = gx[jc, c]
            dy = gy[jc, c]
            u0 = mg[ju, c - 1]
            u1 = mg[ju, c]
            u2 = mg[ju, c + 1]
            m0 = mg[jc, c - 1]
            m2 = mg[jc, c + 1]
            l0 = mg[jl, c - 1]
            l1 = mg[jl, c]
            l2 = mg[jl, c + 1]
            ax = abs(dx)
            ay = abs(dy)
            # The neighbours up the gradient (sx, sy) and down it (-sx, -sy), chosen by
            # multiplying with flags of 0.0 or 1.0 (exact for finite values): a conditional
            # expression here makes pythran load inside the branches, which stops gcc.
            # The flags are made in floating point: `1.0 * (dx >= 0.0)` went through a bool
            # vector converted to int32 and then to double (some 30 of the ~200 instructions
            # of the AVX2 loop). copysign(0.5, z) + 0.5 is exactly 1.0 for z > 0 or z = +0.0,
            # 0.0 for z < 0 or z = -0.0. It differs from `z >= 0.0` only for z = -0.0 (and
            # NaN), where the result does not depend on the flag: with dx = +-0.0 and m > 0,
            # ay > 0, so fh = 0 and f = 0, and fr enters only as `0.0 * (fr * a + nr * b)`,
            # which is 0.0 if a and b are finite and NaN otherwise, whatever fr is (likewise
            # fd when dy = +-0.0, through fh = 1); a NaN dx or dy makes m NaN, not kept. For
            # fh, ax - ay is +0.0 at a tie (exact, subnormals included), so ties give 1.0.
            fr = np.copysign(0.5, dx) + 0.5    # sx = +1
            nr = 1.0 - fr
            fd = np.copysign(0.5, dy) + 0.5    # sy = +1
            nd = 1.0 - fd
            fh = np.copysign(0.5, ax - ay) + 0.5   # nearer the x axis: along the column
            nh = 1.0 - fh
            au = fh * (fr * m2 + nr * m0) + nh * (fd * l1 + nd * u1)
            ad = fh * (fr * m0 + nr * m2) + nh * (fd * u1 + nd * l1)
            du = fd * (fr * l2 + nr * l0) + nd * (fr * u2 + nr * u0)
            dd = fd * (fr * u0 + nr * u2) + nd * (fr * l0 + nr * l2)
            # f = ay / ax or ax / ay; a pixel with max(ax, ay) < 1e-200 has mag 0 (ax**2 and
            # ay**2 underflow) and is not kept, whatever f is
            f = min(ax, ay) / max(ax, ay, 1e-200)
            up = (1.0 - f) * au + f * du
            dn = (1.0 - f) * ad + f * dd
            keep = (m > 0.0) & (m >= up) & (m > dn)   # &, not and: no branch
            v = m if keep else 0.0
            out[yc, c] = v
            best[c] = max(best[c], v)
    return np.max(best)


#pythran export hysteresis(float64[:,:] order(C), float64, float64, float64)
def hysteresis(e, emax, th1, th0):
    """In place: ``e / emax`` where the pixel is 8-connected to a seed (``e / emax >= th1``)
    through pixels with ``e / emax > th0`` (seeds included), else 0. ``e >= 0``, ``emax > 0``,
    ``th1 > 0``.

    A depth-first flood fill from every seed. An accepted pixel is marked by storing its
    normalised value negated (so it is never pushed twice and needs no mask image), and a last
    pass makes the marked values positive and the rest 0.
    """
    h, w = e.shape
    stack = np.empty(h * w, dtype=np.int64)   # only the used part is touched
    # below lo, v / emax < th1 surely: a test that is nearly always true and so well predicted
    # (v > 0, the first test one might write, is true at random for a third of the pixels)
    lo = th1 * emax * (1.0 - 1e-9)
    for r in range(h):
        # a row without a seed is skipped after one vectorised count (values only ever become
        # negative, so it never gets one): 512² 0.31 -> 0.21 ms. The same per 64 pixels was
        # faster at 2048² (5.9 -> 4.5 ms) but made `pythran -E` take 25 s instead of 9.
        k = 0
        for c in range(w):
            k += 1 if e[r, c] >= lo else 0
        for c in range(w if k > 0 else 0):
            v = e[r, c]
            if v < lo or v / emax < th1:
                continue
            e[r, c] = -(v / emax)
            stack[0] = r * w + c
            n = 1
            while n > 0:
                n -= 1
                pr = stack[n] // w
                pc = stack[n] % w
                for rr in range(max(pr - 1, 0), min(pr + 2, h)):
                    for cc in range(max(pc - 1, 0), min(pc + 2, w)):
                        q = e[rr, cc]
                        if q <= 0.0:      # accepted already (negative), or no edge
                            continue
                        q /= emax
                        if q > th0 or q >= th1:
                            e[rr, cc] = -q
                            stack[n] = rr * w + cc
                            n += 1
    for r in range(h):
        for c in range(w):
            v = e[r, c]
            e[r, c] = -v if v < 0.0 else 0.0
