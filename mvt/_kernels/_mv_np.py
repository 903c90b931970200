"""NumPy form of ``_mv.py`` (same functions, arguments and results): the conditioning of a
pair of point sets and the 8-point design matrix, as ``mvt.multiview._estimate.condition``
and ``fundamental._design`` compute them."""

from __future__ import annotations

import numpy as np

from ..multiview._estimate import apply_batch, normaliser_batch

__all__ = ["fmatrix_design", "homography_bases", "homography_design", "homography_scale_bases",
           "homography_within", "points_spread", "replay_choice", "scale_unit33"]


def _condition(p: np.ndarray, rows: bool, n: int, T: np.ndarray, k: int,
               q: np.ndarray) -> bool:
    if not (np.abs(p) <= 1e100).all():  # inf, NaN, or squares that could overflow
        return False
    P = p.reshape(n, 2).T if rows else p.reshape(2, n)  # (2, n): the x and y of each point
    # the centroid as NumPy's mean(axis=0) sums it for that layout of the (n, 2) points
    c = (np.add.accumulate(P, axis=1)[:, -1] if rows else np.add.reduce(P, axis=1)) / n
    D = P - c[:, None]
    d2 = D * D
    dist = float(np.add.reduce(np.sqrt(d2[0] + d2[1])) / n)
    sxx, sxy, syy = float(D[0] @ D[0]), float(D[0] @ D[1]), float(D[1] @ D[1])
    t = 1e-10 + 8.0 * n * np.finfo(np.float64).eps
    if not (dist > 0 and sxx * syy - sxy * sxy > t * (sxx + syy) ** 2):
        return False
    s = float(np.sqrt(2.0) / dist)
    tx, ty = -s * float(c[0]), -s * float(c[1])
    q[2 * k] = P[0] * s + tx
    q[2 * k + 1] = P[1] * s + ty
    T[k] = [[s, 0.0, tx], [0.0, s, ty], [0.0, 0.0, 1.0]]
    return True


def fmatrix_design(a: np.ndarray, a_rows: bool, b: np.ndarray, b_rows: bool, T: np.ndarray,
                   At: np.ndarray) -> bool:
    """Condition the flat point sets ``a``, ``b`` into ``T`` (2, 3, 3) and write the 8-point
    design matrix, transposed, into ``At`` (9, N); True when both are usable (see ``_mv.py``)."""
    n = At.shape[1]
    if not (_condition(a, a_rows, n, T, 0, At) and _condition(b, b_rows, n, T, 1, At)):
        return False
    xa, ya, xb, yb = At[0].copy(), At[1].copy(), At[2].copy(), At[3].copy()
    np.multiply(xb, xa, out=At[0])
    np.multiply(xb, ya, out=At[1])
    At[2] = xb
    np.multiply(yb, xa, out=At[3])
    np.multiply(yb, ya, out=At[4])
    At[5] = yb
    At[6] = xa
    At[7] = ya
    At[8] = 1.0
    return True


def homography_bases(pa: np.ndarray, pb: np.ndarray, idx: np.ndarray, S: np.ndarray,
                     X: np.ndarray) -> None:
    """The samples ``idx`` (B, k) of pa, pb conditioned: similarities into ``S[:2B]``, the
    conditioned homogeneous points as the columns of ``X`` (2B, 3, k)."""
    B = len(idx)
    p = np.concatenate([pa[idx], pb[idx]])
    T = S[:2 * B]
    T[:] = normaliser_batch(p)
    X[:, :2] = np.swapaxes(apply_batch(T, p), 1, 2)
    X[:, 2] = 1.0


def homography_scale_bases(X: np.ndarray, lam: np.ndarray, S: np.ndarray,
                           ok: np.ndarray) -> None:
    """The bases ``X[:, :, :3]·diag(lam)`` into ``S[2B:4B]``, the identity where ``ok`` is
    False."""
    B = len(ok)
    with np.errstate(invalid="ignore"):  # NaN: a singular basis, not ok
        a = np.abs(lam)
        good = np.minimum(a.min(axis=1), 1.0) > 1e-10 * np.maximum(a.max(axis=1), 1.0)
    ok[:] = good[:B] & good[B:]
    M = S[2 * B:]
    np.multiply(X[:, :, :3], lam[:, None, :], out=M)
    M[:B][~ok] = np.eye(3)
    M[B:][~ok] = np.eye(3)


def scale_unit33(M: np.ndarray, out: np.ndarray, other: np.ndarray) -> None:
    """``M[j] / M[j, 2, 2]`` into ``out``; ``other``: where that element is too small."""
    with np.errstate(divide="ignore", invalid="ignore"):
        big = np.abs(M).reshape(len(M), 9).max(axis=1)
        np.divide(M, M[:, 2:3, 2:3], out=out)
        other[:] = ~(np.abs(M[:, 2, 2]) > 1e-10 * big)


def homography_within(p: np.ndarray, q: np.ndarray, H: np.ndarray, lo: float, hi: float,
                      both: bool, mask: np.ndarray) -> int:
    """``mask[r, i]``: 1 where ``H[r]`` maps p[i] with a squared distance to q[i] of at most
    ``lo``, 0 where beyond ``hi``, 2 between them or NaN (and 0 where ``mask`` is 0 already,
    with ``both``). Returns the number of 2s."""
    x, y = p[:, 0], p[:, 1]
    h = H[..., None]
    with np.errstate(all="ignore"):  # NaN and inf: for hypot to decide
        s = h[:, 2, 0] * x
        s += h[:, 2, 1] * y
        s += h[:, 2, 2]
        u = h[:, 0, 0] * x
        u += h[:, 0, 1] * y
        u += h[:, 0, 2]
        u /= s
        u -= q[:, 0]
        v = h[:, 1, 0] * x
        v += h[:, 1, 1] * y
        v += h[:, 1, 2]
        v /= s
        v -= q[:, 1]
        d2 = np.multiply(u, u, out=s)
        d2 += v * v
    code = np.where(d2 <= lo, 1, np.where(d2 > hi, 0, 2))
    if both:
        code[mask == 0] = 0
    mask[:] = code
    return int(np.count_nonzero(code == 2))


def homography_design(a: np.ndarray, a_rows: bool, b: np.ndarray, b_rows: bool, T: np.ndarray,
                      q: np.ndarray, At: np.ndarray) -> bool:
    """Condition the flat point sets into ``T`` and write the homography's design matrix,
    transposed, into ``At`` (9, 2N); ``q`` (4, N) scratch. True when both are usable."""
    n = q.shape[1]
    if not (_condition(a, a_rows, n, T, 0, q) and _condition(b, b_rows, n, T, 1, q)):
        return False
    xe, ye, xd, yd = q
    At[:] = 0.0
    At[0, 0::2], At[1, 0::2], At[2, 0::2] = xe, ye, 1.0
    At[3, 1::2], At[4, 1::2], At[5, 1::2] = xe, ye, 1.0
    nxe, nye = -xe, -ye
    np.multiply(nxe, xd, out=At[6, 0::2])
    np.multiply(nye, xd, out=At[7, 0::2])
    np.negative(xd, out=At[8, 0::2])
    np.multiply(nxe, yd, out=At[6, 1::2])
    np.multiply(nye, yd, out=At[7, 1::2])
    np.negative(yd, out=At[8, 1::2])
    return True


def points_spread(p: np.ndarray, rows: bool, n: int) -> bool:
    """True when the n flat points are finite (within 1e100) and certainly not collinear."""
    if not (np.abs(p) <= 1e100).all():
        return False
    P = p.reshape(n, 2).T if rows else p.reshape(2, n)
    c = (np.add.accumulate(P, axis=1)[:, -1] if rows else np.add.reduce(P, axis=1)) / n
    D = P - c[:, None]
    sxx, sxy, syy = float(D[0] @ D[0]), float(D[0] @ D[1]), float(D[1] @ D[1])
    t = 1e-10 + 8.0 * n * np.finfo(np.float64).eps
    return bool(sxx * syy - sxy * sxy > t * (sxx + syy) ** 2)


def replay_choice(words: np.ndarray, held: int, pending: int, n: int, k: int,
                  out: np.ndarray) -> bool:
    """The samples of ``len(out)`` calls of ``Generator.choice(n, size=k, replace=False)``
    from the 32-bit words they draw (after ``held`` when ``pending``); False on a word that
    Lemire's method rejects."""
    m = out.shape[0]
    w = np.concatenate([np.array([held] if pending else [], dtype=np.int64),
                        words.astype(np.int64)])[:(2 * k - 1) * m].reshape(m, 2 * k - 1)
    top = np.array([n - k + t for t in range(k)] + list(range(k - 1, 0, -1)), dtype=np.int64)
    prod = w * (top + 1)
    if ((prod & 0xFFFFFFFF) < (0xFFFFFFFF - top) % (top + 1)).any():
        return False
    val = prod >> 32
    idx = val[:, :k].copy()
    for t in range(1, k):  # Floyd: a value drawn before is replaced by n - k + t
        dup = (idx[:, :t] == idx[:, t:t + 1]).any(axis=1)
        idx[dup, t] = n - k + t
    rows = np.arange(m)
    for t in range(k, 2 * k - 1):  # Fisher-Yates: swap i and val
        i, j = 2 * k - 1 - t, val[:, t]
        here = idx[:, i].copy()
        idx[:, i] = idx[rows, j]
        idx[rows, j] = here
    out[:] = idx
    return True
