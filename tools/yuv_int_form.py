"""Find the integer form of ``_colour.chroma_k8`` for the two 8-bit level sets of ``yuv2rgb2``.

Run from the repository root: ``python tools/yuv_int_form.py`` prints the ``_YUV8_INT`` entries
of ``mvt/io/yuv.py`` (``--check``: only says whether they are the ones found here).

For each channel, ``m = floor(q c)`` of every chroma code (red: Cr, blue: Cb) or pair (green) is
taken from the float arithmetic of ``_yuv_tables``; with ``d = code - 128`` the kernel computes
it as ``I d + ((F d + B) >> 23)`` (green ``Iu du + Iv dv + ((Fu du + Fv dv + B) >> 23)``), ``I``
the coefficient rounded. Each code gives two linear inequalities on ``(F, B)``; for every ``F``
near ``2**23 (a - I)`` the feasible ``B`` is an interval, and the widest one's middle is taken.
Where ``q c`` lies within 1e-6 of an integer (a near tie, full range only) ``F d + B`` must lie
within ``W`` of the multiple of ``2**23`` on the same side, and everywhere else at least ``W``
from it, so that the kernel's test of ``F d + B`` finds exactly the ties. ``W = 128``: below
about 94 no integer ``F`` puts both of full range's blue ties (Cb = 3 and 253, ``1.772 d + 0.5``
exactly -221 and 222) within ``W``. The luma side (``K = kq m + kc``, ``P``, ``k0``, ``mh``)
is exact integer arithmetic, checked here on every value it can take.
"""

from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from mvt.io.yuv import _B_CB, _G_CB, _G_CR, _R_CR, _levels  # noqa: E402

S = 23
W = 128


def _floors(levels):
    """``p, q``, the coefficients of ``q c`` in ``d``, and ``floor(q c)`` and its near-tie
    flags (with the side) for red (by Cr), green (by pair) and blue (by Cb)."""
    y0, ys, c0, cs, top = levels
    gain = Fraction(int(top), int(ys))
    p, q = gain.numerator, gain.denominator
    ar, agu, agv, ab = (q * top * g / cs for g in (_R_CR, _G_CB, _G_CR, _B_CB))
    half = q / 2
    d = np.arange(256, dtype=np.float64) - c0
    du, dv = d[:, None], d[None, :]
    out = []
    for qc in (ar * d + half, half - (agu * du + agv * dv), ab * d + half):
        m = (qc + 32768.0).astype(np.int32).astype(np.int64) - 32768   # as _yuv_tables
        f = qc - m
        out.append((m, np.minimum(f, 1 - f) < 1e-6, f < 0.5))
    return p, q, (ar, -agu, -agv, ab), out


def _bounds(m, idx, near, low, w):
    """The interval of ``F d + B`` for each code: ``m`` after the integer part ``idx``."""
    base = (m - idx) << S
    one = 1 << S
    lo = np.where(near, np.where(low, base, base + one - w), base + w)
    hi = np.where(near, np.where(low, base + w - 1, base + one - 1), base + one - 1 - w)
    return lo, hi


def _fit(lo, hi, ds, coefs, span):
    """Integer ``F`` per coefficient (near ``coefs * 2**S``) and ``B`` with ``lo <= F . d + B
    <= hi`` everywhere, the widest interval of ``B``; None if none."""
    best = None
    centre = [int(round(c * 2**S)) for c in coefs]
    grids = np.meshgrid(*[np.arange(c - span, c + span + 1) for c in centre], indexing="ij")
    for fs in zip(*(g.ravel() for g in grids), strict=True):
        t = sum(int(f) * dd for f, dd in zip(fs, ds, strict=True))
        b0, b1 = int((lo - t).max()), int((hi - t).min())
        if b1 >= b0 and (best is None or b1 - b0 > best[0]):
            best = (b1 - b0, [int(f) for f in fs], (b0 + b1) // 2)
    return None if best is None else (best[1], best[2])


def int_form(color_range: str) -> tuple[tuple[int, ...], int]:
    """``(Ir, Fr, Br, Ib, Fb, Bb, Igu, Igv, Fgu, Fgv, Bg, kq, kc, w, P, k0)`` and ``mh`` for
    ``color_range`` (``_colour.yuv_rgb8`` says what they are)."""
    levels = _levels(color_range, 8)
    p, q, (ar, agu, agv, ab), ((mr, nr, lr), (mg, ng, lg), (mb, nb, lb)) = _floors(levels)
    w = W if (nr.any() or ng.any() or nb.any()) else 0
    d = np.arange(256, dtype=np.int64) - 128
    du, dv = np.broadcast_arrays(d[:, None], d[None, :])
    parts = []
    for m, near, low, a, dd in ((mr, nr, lr, ar, d), (mb, nb, lb, ab, d)):
        i = int(round(a))
        (f,), b = _fit(*_bounds(m, i * dd, near, low, w), [dd], [a - i], 64)
        parts += [i, f, b]
    iu, iv = int(round(agu)), int(round(agv))
    (fu, fv), bg = _fit(*_bounds(mg, iu * du + iv * dv, ng, lg, w), [du, dv],
                        [agu - iu, agv - iv], 24)
    # the luma side: x = s (p (Y - y0) + m + q k0) + h, floor(x mh / 2**22) = floor(n / q) + k0
    y0 = int(levels[0])
    s, h, mh = (64, 32, 65535) if q == 1 else (1, 0, -(-(1 << 22) // q))
    m_lo = min(mr.min(), mg.min(), mb.min())
    m_hi = max(mr.max(), mg.max(), mb.max())
    k0 = -(-(p * y0 - int(m_lo)) // q)
    n = np.arange(0, p * (255 - y0) + int(m_hi) + q * k0 + 1)
    x = s * n + h
    assert x.max() < 1 << 16 and ((x * mh) >> 22 == n // q).all(), color_range
    kq, kc = s, s * (q * k0 - p * y0) + h
    return tuple(parts + [iu, iv, fu, fv, bg, kq, kc, w, p * s, k0]), mh


def main(argv: list[str]) -> int:
    from mvt.io.yuv import _YUV8_INT

    found = {_levels(c, 8): int_form(c) for c in ("limited", "full")}
    if "--check" in argv:
        ok = found == _YUV8_INT
        print("yuv_int_form: _YUV8_INT is " + ("up to date" if ok else "NOT what is found here"))
        return 0 if ok else 1
    for levels, kp in found.items():
        print(f"    {levels}: {kp},")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
