"""NumPy form of ``_mv.py`` (same functions, arguments and results): the conditioning of a
pair of point sets and the 8-point design matrix, as ``mvt.multiview._estimate.condition``
and ``fundamental._design`` compute them."""

from __future__ import annotations

import numpy as np

__all__ = ["fmatrix_design"]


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
