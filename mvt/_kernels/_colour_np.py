"""The NumPy backend of :mod:`mvt._kernels._colour`: the 3x3 matrix applied to blocks of
pixels, one output column at a time, in the kernel's order of sums (bit-identical results).
Blocks of 32768 pixels keep the strided reads of the channels and the temporaries in the cache
(a 512x512 image 1.5x faster than in one block). ``homtrans``, ``yuv_rgb`` and ``yuv_rgb8`` are the
kernels' arithmetic on whole arrays, in the same order.
"""

from __future__ import annotations

import numpy as np

__all__ = ["apply3x3", "chroma_k8", "homtrans", "yuv_rgb", "yuv_rgb8"]

_BLOCK = 32768


def apply3x3(rows: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``out[i] = m @ rows[i]`` for ``(N, 3)`` float64 ``rows``, each sum left to right
    (``(m[j, 0] r + m[j, 1] g) + m[j, 2] b``)."""
    n = rows.shape[0]
    out = np.empty((n, 3))
    acc = np.empty(min(n, _BLOCK))
    tmp = np.empty_like(acc)
    for s in range(0, n, _BLOCK):
        c = rows[s:s + _BLOCK].T
        a, t = acc[:c.shape[1]], tmp[:c.shape[1]]
        for j in range(3):
            np.multiply(m[j, 0], c[0], out=a)
            np.multiply(m[j, 1], c[1], out=t)
            a += t
            np.multiply(m[j, 2], c[2], out=t)
            a += t
            out[s:s + c.shape[1], j] = a
    return out


def homtrans(pts: np.ndarray, h: np.ndarray, out: np.ndarray) -> None:
    """``out[i] = (h[0] @ p, h[1] @ p) / (h[2] @ p)`` for the rows ``p`` of ``pts`` (N, 3), or
    ``[x, y, 1]`` for (N, 2), each sum left to right."""
    x, y = pts[:, 0], pts[:, 1]
    w = pts[:, 2] if pts.shape[1] == 3 else 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = h[2, 0] * x + h[2, 1] * y + h[2, 2] * w
        out[:, 0] = (h[0, 0] * x + h[0, 1] * y + h[0, 2] * w) / s
        out[:, 1] = (h[1, 0] * x + h[1, 1] * y + h[1, 2] * w) / s


def yuv_rgb(y: np.ndarray, u: np.ndarray, v: np.ndarray, luma: np.ndarray, r_v: np.ndarray,
            g_u: np.ndarray, g_v: np.ndarray, b_u: np.ndarray, fy: int, fx: int, top: float,
            out: np.ndarray) -> None:
    """RGB of ``y`` (H, W) and the ``fy x fx``-subsampled ``u``, ``v`` into ``out`` (H, 3 W):
    per channel the table terms (green ``(luma - g_u) - g_v``), clipped to 0..1, times ``top``,
    plus 0.5, floored."""
    rows, cols = y.shape
    lum = luma[y]
    uu = np.repeat(np.repeat(u, fy, axis=0), fx, axis=1)[:rows, :cols]
    vv = np.repeat(np.repeat(v, fy, axis=0), fx, axis=1)[:rows, :cols]
    rgb = out.reshape(rows, cols, 3)
    for c, plane in enumerate((lum + r_v[vv], (lum - g_u[uu]) - g_v[vv], lum + b_u[uu])):
        np.clip(plane, 0.0, 1.0, out=plane)
        plane *= top
        plane += 0.5
        np.floor(plane, out=plane)
        rgb[..., c] = plane


def _k8_terms(cb: np.ndarray, cr: np.ndarray, kp: np.ndarray) -> tuple[np.ndarray, ...]:
    """The chroma terms ``K`` of red, green, blue and the near-tie flags of chroma codes ``cb``,
    ``cr``: the integer form of ``_colour.chroma_k8``, here in int64 (the kernel's int32 never
    overflows, so the results are the same)."""
    ir, fr, br, ib, fb, bb, igu, igv, fgu, fgv, bg, kq, kc, w = (int(k) for k in kp[:14])
    db = cb.astype(np.int64) - 128
    dr = cr.astype(np.int64) - 128
    tr, tg, tb = fr * dr + br, fgu * db + fgv * dr + bg, fb * db + bb
    mask = (1 << 23) - 1
    near = np.zeros(db.shape, bool)
    if w > 0:
        for t in (tr, tg, tb):
            near |= ((t + w) & mask) < 2 * w
    return (kq * (ir * dr + (tr >> 23)) + kc, kq * (igu * db + igv * dr + (tg >> 23)) + kc,
            kq * (ib * db + (tb >> 23)) + kc, near)


def chroma_k8(ur: np.ndarray, vr: np.ndarray, kp: np.ndarray, xr: np.ndarray, xg: np.ndarray,
              xb: np.ndarray, fx: int) -> int:
    """``K`` of one chroma row, each repeated ``fx`` times into ``xr``, ``xg``, ``xb``; returns
    the count of near ties (``_colour.chroma_k8``)."""
    *ks, near = _k8_terms(ur, vr, kp)
    for x, k in zip((xr, xg, xb), ks, strict=True):
        x[:] = np.repeat(k, fx)
    return int(np.count_nonzero(near))


def yuv_rgb8(y: np.ndarray, u: np.ndarray, v: np.ndarray, luma: np.ndarray, r_v: np.ndarray,
             g_u: np.ndarray, g_v: np.ndarray, b_u: np.ndarray, kp: np.ndarray, mh: int, fy: int,
             fx: int, out: np.ndarray) -> None:
    """:func:`yuv_rgb` for 8-bit codes in the kernel's integer arithmetic (its docstring says
    why the results are the same): per chroma sample ``K`` from the integer form ``kp``
    (:func:`_k8_terms`), per pixel ``x = P Y + K``, ``(x mh) >> 22`` minus ``k0`` clipped to
    0..255; the near ties recomputed from the float tables."""
    top = 255.0
    rows, cols = y.shape
    *kk, near = _k8_terms(u, v, kp)
    pm, k0 = int(kp[14]), int(kp[15])
    ks = [np.repeat(np.repeat(k, fy, axis=0), fx, axis=1)[:rows, :cols] for k in kk]
    py = pm * y.astype(np.int64)
    rgb = out.reshape(rows, cols, 3)
    for c, k in enumerate(ks):
        rgb[..., c] = np.clip((((py + k) * int(mh)) >> 22) - k0, 0, 255)
    ti, tj = np.nonzero(near)
    if ti.size:   # near ties: the table arithmetic of yuv_rgb on the pixels they cover
        mask = np.zeros(u.shape, bool)
        mask[ti, tj] = True
        mask = np.repeat(np.repeat(mask, fy, axis=0), fx, axis=1)[:rows, :cols]
        iy, ix = np.nonzero(mask)
        cu8, cv8 = u[iy // fy, ix // fx], v[iy // fy, ix // fx]
        lum = luma[y[iy, ix]]
        for c, plane in enumerate((lum + r_v[cv8], (lum - g_u[cu8]) - g_v[cv8], lum + b_u[cu8])):
            np.clip(plane, 0.0, 1.0, out=plane)
            plane *= top
            plane += 0.5
            np.floor(plane, out=plane)
            rgb[iy, ix, c] = plane
