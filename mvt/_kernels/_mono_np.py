"""The NumPy backend of :mod:`mvt._kernels._mono`: whole-array forms of imono's weighted sum
and inormhist's histogram and look-up table (bit-identical results)."""

from __future__ import annotations

import numpy as np

__all__ = ["apply_lut", "level_counts", "mono", "mono_int"]


def mono_int(rgb: np.ndarray, ir: int, ig: int, ib: int, scale: float, out: np.ndarray) -> None:
    """out = ``scale * (ir * R + ig * G + ib * B)``, the sum exact in integers; ``rgb`` is the
    ``(H, W, 3)`` image seen as ``(H, 3 W)``."""
    s = ir * rgb[:, 0::3].astype(np.int64)
    s += ig * rgb[:, 1::3].astype(np.int64)
    s += ib * rgb[:, 2::3].astype(np.int64)
    np.multiply(scale, s, out=out)


def mono(rgb: np.ndarray, wr: float, wg: float, wb: float, out: np.ndarray) -> None:
    """out = ``wr * R + wg * G + wb * B`` (in that order), ``rgb`` as in :func:`mono_int`."""
    np.multiply(wr, rgb[:, 0::3], out=out)
    out += wg * rgb[:, 1::3]
    out += wb * rgb[:, 2::3]


def level_counts(a: np.ndarray, nbins: int) -> np.ndarray:
    """How many pixels hold each level ``0 .. nbins - 1`` (int64)."""
    return np.bincount(a.ravel(), minlength=nbins).astype(np.int64, copy=False)


def apply_lut(a: np.ndarray, lut: np.ndarray, out: np.ndarray) -> None:
    """out = ``lut[a]``."""
    np.take(lut, a, out=out)
