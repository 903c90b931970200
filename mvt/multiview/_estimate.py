"""Shared machinery of ``homography`` and ``fmatrix``: conditioning, the four linear solvers of
Release 2 ('eig', 'svd', 'pinv', 'lsq') and RANSAC."""

from __future__ import annotations

import functools
import math
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.linalg import lapack

from .._util import check_choice, check_int, check_points, check_real, describe

METHODS = ("lsq", "svd", "pinv", "eig")


def normaliser(p: np.ndarray) -> np.ndarray:
    """Hartley's conditioning of 2-D points: centroid to the origin, mean distance sqrt(2)."""
    return similarity(*conditioning(p))


def conditioning(p: np.ndarray) -> tuple[float, float, float]:
    """``(s, tx, ty)`` of Hartley's conditioning ``p·s + (tx, ty)`` of (N, 2) points.

    The sums are NumPy's of ``p.mean(axis=0)`` and of ``mean()`` of the distances, in the same
    order (one add.reduce each, without the temporaries of the (N, 2) expressions)."""
    n = p.shape[0]
    c, dx, dy = centred_xy(p)
    dx = dx * dx
    dx += dy * dy
    np.sqrt(dx, out=dx)
    dist = np.add.reduce(dx) / n
    s = float(np.sqrt(2.0) / dist) if dist > 0 else 1.0
    return s, -s * float(c[0]), -s * float(c[1])


def centred_xy(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The centroid ``c`` of (N, 2) points, ``p.mean(axis=0)`` (its own reduction, whose order of
    summation depends on the memory layout of p), and the centred columns ``x - cx, y - cy``."""
    c = point_sums(p, p, 0) / p.shape[0]
    return c, p[:, 0] - c[0], p[:, 1] - c[1]


def point_sums(p: np.ndarray, a: np.ndarray, axis: int) -> np.ndarray:
    """The sums of x and of y over the (N, 2) points p, in the order that NumPy's
    ``p.mean(axis=0)`` adds them for p's memory layout; ``a`` holds p's values with the points
    along ``axis`` (p itself, or the (2, N) rows of a copy of its columns)."""
    if p.flags.c_contiguous and not p.flags.f_contiguous:
        # add.reduce down the rows of C-ordered points runs an inner loop of 2 elements per
        # row (35 us for 1000 points); accumulate sums in the same order, row after row, in
        # a quarter of the time (the same bits: tested up to 2e6 points)
        return np.add.accumulate(a, axis=axis).take(-1, axis=axis)
    return np.add.reduce(a, axis=axis)  # pairwise down each contiguous column (or one point)


def similarity(s: float, tx: float, ty: float) -> np.ndarray:
    """The 3x3 matrix of ``p·s + (tx, ty)``."""
    return np.array([[s, 0.0, tx], [0.0, s, ty], [0.0, 0.0, 1.0]])


def apply(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Apply a 3x3 similarity ``T`` to (N, 2) points."""
    return p @ T[:2, :2].T + T[:2, 2]


def check_pair(func: str, Pa: Any, Pb: Any, min_rows: int) -> tuple[np.ndarray, np.ndarray]:
    """Two (N, 2) point sets of equal length with at least ``min_rows`` points, not
    collinear."""
    if usable(Pa) and usable(Pb) and Pa.shape[0] == Pb.shape[0] >= max(min_rows, 3):
        # finite and certainly spread, both by one kernel pass each (else decided below)
        K = kernel()
        n = Pa.shape[0]
        if K.points_spread(Pa.ravel("K"), Pa.flags.c_contiguous, n) and \
                K.points_spread(Pb.ravel("K"), Pb.flags.c_contiguous, n):
            return Pa, Pb
    pa = _points(Pa, func, "Pa")
    pb = _points(Pb, func, "Pb")
    if pa.shape[0] != pb.shape[0]:
        raise ValueError(f"{func}: 'Pa' and 'Pb' must have the same number of points, got "
                         f"{pa.shape[0]} and {pb.shape[0]}")
    if pa.shape[0] < min_rows:
        raise ValueError(f"{func}: needs at least {min_rows} corresponding points, "
                         f"got {pa.shape[0]}")
    for name, p in (("Pa", pa), ("Pb", pb)):
        centred = centred_xy(p)
        if not _spread(p.shape[0], centred[1], centred[2]):
            _collinear(func, name, p)
    return pa, pb


def _collinear(func: str, name: str, p: np.ndarray) -> None:
    """Raise when the singular values of the centred points p say they are collinear."""
    s = np.linalg.svd(p - p.mean(axis=0), compute_uv=False)
    if s[0] == 0 or s[1] <= 1e-9 * s[0]:
        raise ValueError(f"{func}: the points of {name!r} are all collinear (or identical)")


def usable(P: Any) -> bool:
    """Whether ``P`` is a contiguous (N, 2) float64 array, which :func:`_points` takes as it
    is when it is finite."""
    return type(P) is np.ndarray and P.dtype == np.float64 and P.dtype.isnative and \
        P.ndim == 2 and P.shape[1] == 2 and (P.flags.c_contiguous or P.flags.f_contiguous)


def conditioned_pair(func: str, Pa: Any, Pb: Any, min_rows: int) -> tuple[Any, ...]:
    """:func:`check_pair` and the Hartley conditioning of both sets: ``(pa, pb, q, ca, cb)``,
    ``q`` (2, 3, N) the conditioned homogeneous coordinates ``[x, y, 1]`` of pa (``q[0]``)
    and pb, ``ca``, ``cb`` the :func:`conditioning` of each.

    The two sets are the rows of one (4, N) array, so that each step is one NumPy call for
    both, with the bits of :func:`check_pair` and :func:`conditioning` (the same sums in the
    same order; the scatter matrices of the collinearity test are one product, whose rounding
    the test's margin covers whatever its order). The coordinates are ``x·s + tx`` (``x·s``
    is what ``apply(similarity(s, tx, ty), p)`` sums, ``x·s + y·0``)."""
    if usable(Pa) and usable(Pb) and Pa.shape[0] == Pb.shape[0] >= min_rows:
        P = np.concatenate((Pa.T, Pb.T))
        fast = bool(np.isfinite(P).all())
    else:
        fast = False
    if not fast:  # the argument checks raise, with check_pair's messages
        Pa, Pb = check_pair(func, Pa, Pb, min_rows)
        P = np.concatenate((Pa.T, Pb.T))
    q, ca, cb, D = condition(P, Pa, Pb)
    if fast:
        n = P.shape[1]
        G = D @ D.T  # x·x, x·y, y·y of each set: the scatter matrices of _spread
        for k, (name, p) in enumerate((("Pa", Pa), ("Pb", Pb))):
            i = 2 * k
            if not _spread_of(n, float(G[i, i]), float(G[i, i + 1]), float(G[i + 1, i + 1])):
                _collinear(func, name, p)
    return Pa, Pb, q, ca, cb


def condition(P: np.ndarray, pa: np.ndarray, pb: np.ndarray
              ) -> tuple[np.ndarray, tuple[float, float, float], tuple[float, float, float],
                         np.ndarray]:
    """The conditioning of the point sets pa, pb of the (4, N) rows ``P = [pa.T; pb.T]``:
    ``(q, ca, cb, D)``, as :func:`conditioned_pair` (``D`` the centred rows). The centroid of
    each set is summed as :func:`centred_xy` sums it for its layout."""
    n = P.shape[1]
    c = np.empty(4)
    for k, p in enumerate((pa, pb)):
        c[2 * k:2 * k + 2] = point_sums(p, P[2 * k:2 * k + 2], 1)
    c /= n
    D = P - c[:, None]
    d2 = D * D
    r = np.add(d2[0::2], d2[1::2], out=np.empty((2, n)))  # C-ordered: each row one sum
    np.sqrt(r, out=r)
    dist = (np.add.reduce(r, axis=1) / n).tolist()
    cx = c.tolist()
    sa = float(np.sqrt(2.0) / dist[0]) if dist[0] > 0 else 1.0
    sb = float(np.sqrt(2.0) / dist[1]) if dist[1] > 0 else 1.0
    ca, cb = (sa, -sa * cx[0], -sa * cx[1]), (sb, -sb * cx[2], -sb * cx[3])
    q = np.empty((2, 3, n))
    q[:, 2] = 1.0
    np.multiply(P.reshape(2, 2, n), np.array([sa, sb])[:, None, None], out=q[:, :2])
    q[:, :2] += np.array([ca[1:], cb[1:]])[:, :, None]
    return q, ca, cb, D


def _points(P: Any, func: str, name: str) -> np.ndarray:
    """``check_points(P, func, name)``; a finite, contiguous (N, 2) float64 array as it is
    (check_points' copy keeps its layout, so the sums over it are the same; nothing here writes
    to it)."""
    if usable(P) and np.isfinite(P).all():
        return P
    return check_points(P, func, name, ncols=2)


def _spread(n: int, x: np.ndarray, y: np.ndarray) -> bool:
    """True when the n points with centred coordinates x, y are certainly not collinear by
    check_pair's test (singular values of the centred points ``s1 > 1e-9·s0``), from the 2x2
    scatter matrix ``G = qᵀq``: ``det G = s0²·s1²`` and ``trace G = s0² + s1²``, so
    ``det G > t·trace²`` means ``s1/s0 > sqrt(t)`` (t >= 1e-10) up to the rounding of G's sums,
    which is below ``4·N·eps·trace²``, and t exceeds that by 1e-10 (against the 1e-18 the test
    needs). False (and NaN from overflow) leaves the decision to the SVD, as before."""
    return _spread_of(n, float(x @ x), float(x @ y), float(y @ y))


def _spread_of(n: int, a: float, b: float, d: float) -> bool:
    """:func:`_spread` from the scatter matrix ``[[a, b], [b, d]]``."""
    t = 1e-10 + 8.0 * n * np.finfo(np.float64).eps
    return bool(a * d - b * b > t * (a + d) ** 2)


# Rows per Householder QR. OpenBLAS runs the matrix-vector products of a QR of 9 columns on
# several threads from about 1024 rows on; on a loaded machine a 2000-row QR then took 68 ms
# instead of 0.1 ms (threads waiting for cores). Blocks of 1000 rows stay on one thread.
_QR_ROWS = 1000


def triangular(A: np.ndarray) -> np.ndarray:
    """The (n, n) upper-triangular R of ``A = QR`` for an (m, n) ``A`` (zero rows below the m-th
    when m < n), by Householder QR of blocks of at most ``_QR_ROWS`` rows, whose factors are
    stacked and factored again (``RᵀR = AᵀA``: R is A's, up to the signs of its rows)."""
    n = A.shape[1]
    while True:
        parts = []
        for i in range(0, A.shape[0], _QR_ROWS):
            r = lapack.dgeqrf(A[i:i + _QR_ROWS])[0][:n]
            r[_below(r.shape, n)] = 0.0  # np.triu
            parts.append(r)
        A = parts[0] if len(parts) == 1 else np.vstack(parts)
        if len(parts) == 1:
            break
    if A.shape[0] < n:
        A = np.vstack([A, np.zeros((n - A.shape[0], n))])
    return A


@functools.lru_cache(maxsize=8)
def _below(shape: tuple[int, int], n: int) -> np.ndarray:
    """The mask of the elements below the diagonal of a (rows, n) array."""
    return ~np.triu(np.ones(shape, dtype=bool))


def _lapack(name: str, signature: str, fallback: Callable[[np.ndarray], Any], failure: str,
            doc: str) -> Callable[[np.ndarray], Any]:
    """``fallback`` (a ``numpy.linalg`` function) of float64 (..., n, n) arrays by its gufunc
    ``name`` called directly: the same LAPACK call, without the checks and conversions of the
    wrapper (a third of its time on 9x9), raising ``LinAlgError(failure)`` where it would."""
    gufunc = getattr(_GUFUNCS, name, None)

    def failed(*_: Any) -> None:
        raise np.linalg.LinAlgError(failure)

    def call(A: np.ndarray) -> Any:
        if gufunc is None:  # pragma: no cover - another NumPy: the public function
            return fallback(A)
        with np.errstate(call=failed, invalid="call", over="ignore", divide="ignore",
                         under="ignore"):
            return gufunc(A, signature=signature)

    call.__doc__ = doc
    return call


try:  # the gufuncs behind numpy.linalg (the same LAPACK calls, so the same bits: tested)
    from numpy.linalg import _umath_linalg as _GUFUNCS
except ImportError:  # pragma: no cover - another NumPy: the public functions
    _GUFUNCS = None

svd = _lapack("svd_f", "d->ddd", np.linalg.svd, "SVD did not converge",
              "``numpy.linalg.svd(A)`` (``?gesdd``) of float64 (..., m, n) ``A``.")
inv = _lapack("inv", "d->d", np.linalg.inv, "Singular matrix",
              "``numpy.linalg.inv(A)`` (``?gesv``) of float64 (..., n, n) ``A``.")
eigh = _lapack("eigh_lo", "d->dd", np.linalg.eigh, "Eigenvalues did not converge",
               "``numpy.linalg.eigh(A)`` (``?syevd``, lower triangle) of float64 (..., n, n) "
               "``A``: ascending eigenvalues and the eigenvectors as columns.")


def solve(A: np.ndarray, how: str, func: str, what: str, normal: bool = False) -> np.ndarray:
    """The solution ``h`` (9,) of ``A @ h ≈ 0`` by one of Release 2's methods.

    'eig': the eigenvector of ``AᵀA`` with the smallest eigenvalue (computed as the last right
    singular vector of ``A``). 'lsq', 'svd', 'pinv': one element of ``h`` is fixed to 1 and the
    other 8 are the least-squares solution of the inhomogeneous system, by
    ``numpy.linalg.lstsq``, the SVD pseudo-inverse, or the normal equations ``inv(AᵀA) Aᵀ b``.
    Release 2 fixed element (3, 3) in pixel coordinates, where it is normally the largest; in
    the conditioned coordinates used here the fixed element is the largest one of the 'eig'
    solution, which keeps the problem well posed (an element near 0, such as ``F[2, 2]`` of a
    rectified stereo pair, cannot be fixed to 1).

    ``normal``: 'eig' of more than 9 equations takes the eigenvector of ``AᵀA`` itself where
    its eigenvalues are well separated (fmatrix: its conditioned systems are, and its results
    move by 1e-16 relative; homography's 2N x 9 systems less so, 1e-11, and keep the SVD).
    """
    if A.shape[0] < 8:
        raise ValueError(f"{func}: too few equations to determine a {what}")
    if normal and how == "eig" and A.shape[0] > _NORMAL_ROWS:
        # The eigenvector itself, of the 9x9 AᵀA (one product and ?syevd: half the time of
        # the QR and the SVD of its factor). Its error is about eps·λ₉/(λ₂ - λ₁) (λ ascending),
        # the SVD's eps·σ₁/σ₈; a gap of 1e-4·λ₉ or more bounds it by 2e-12 and means
        # σ₈ > 1e-2·σ₁, far from the degeneracy below. A smaller gap goes the SVD's way.
        w, V = eigh(A.T @ A)
        if w[1] - w[0] > 1e-4 * w[8]:
            return V[:, 0]
    # Every method depends on A only through AᵀA: replacing A by its (9, 9) triangular factor
    # (A = QR, |A h| = |R h| for every h) gives the same solutions from 9 rows instead of 2N.
    A = triangular(A)
    _, s, Vt = svd(A)
    if s[7] <= 1e-12 * s[0]:
        raise ValueError(f"{func}: the points do not determine a unique {what} (degenerate "
                         "configuration, e.g. repeated points or too many on one line)")
    h = Vt[-1]
    if how == "eig":
        return h
    k = int(np.argmax(np.abs(h)))
    cols = [j for j in range(9) if j != k]
    M, b = A[:, cols], -A[:, k]
    if how == "lsq":
        x = _lstsq_batch(M, b[:, None])[:, 0]  # numpy.linalg.lstsq(M, b, rcond=None)[0]
    elif how == "svd":
        x = np.linalg.pinv(M) @ b
    else:  # pinv: normal equations, as Release 2's inv(A'A)A'
        x = np.linalg.solve(M.T @ M, M.T @ b)
    out = np.empty(9)
    out[cols] = x
    out[k] = 1.0
    return out


# 'eig' solves on AᵀA from this many equations (a minimal sample keeps the SVD: RANSAC's
# stacked fits have its bits)
_NORMAL_ROWS = 9


def fit_conditioned(pa: np.ndarray, pb: np.ndarray, design: Callable[[np.ndarray], np.ndarray],
                    how: str, func: str, what: str, q: np.ndarray | None = None,
                    ca: tuple[float, float, float] | None = None,
                    cb: tuple[float, float, float] | None = None, normal: bool = False
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The linear fit shared by ``homography`` and ``fmatrix`` on all of pa, pb: both point
    sets conditioned (``q, ca, cb``: from :func:`conditioned_pair`, when known), the system
    ``design(q)`` solved by :func:`solve` (with ``normal``). Returns the solution (9,) and the
    two conditioning similarities (3, 3), ``Ta`` and ``Tb``."""
    if q is None or ca is None or cb is None:
        q, ca, cb, _ = condition(np.concatenate((pa.T, pb.T)), pa, pb)
    h = solve(design(q), how, func, what, normal)
    return h, similarity(*ca), similarity(*cb)


def scale_unit33(M: np.ndarray) -> np.ndarray:
    """Scale a 3x3 matrix so that ``M[2, 2] == 1``, or to unit Frobenius norm when that element
    is (nearly) 0, with a non-negative largest element."""
    flat = M.ravel().tolist()  # Python floats: a fifth of the time of the NumPy calls
    # the test of np.abs(M).max(), which is NaN (and the test False) where an element is
    if abs(flat[8]) > 1e-10 * max(map(abs, flat)) and not math.isnan(sum(flat)):
        return M / flat[8]
    M = M / np.linalg.norm(M)
    return M if M.flat[np.argmax(np.abs(M))] > 0 else -M


def check_how(how: Any, func: str, allow_ransac: bool = True, name: str = "how") -> str:
    if type(how) is str and (how in METHODS or (allow_ransac and how == "ransac")):
        return how  # as check_choice returns it, in a fraction of its time
    return check_choice(how, METHODS + (("ransac",) if allow_ransac else ()), func, name)


def ransac_args(func: str, iter: Any, thresh: Any, how2: Any) -> tuple[int, float, str]:
    n = check_int(iter, func, "iter", min=1)
    th = check_real(thresh, func, "thresh", positive=True)
    h2 = check_how(how2, func, allow_ransac=False, name="how2")
    return n, th, h2


def normaliser_batch(p: np.ndarray) -> np.ndarray:
    """:func:`normaliser` of each of a stack of point sets (B, k, 2): (B, 3, 3), the same
    operations in the same order (so the same bits)."""
    k = p.shape[1]
    c = np.add.reduce(p, axis=1) / k  # mean(axis=1) without its Python layer
    d = p - c[:, None, :]
    d *= d
    r = np.add.reduce(d, axis=2)
    np.sqrt(r, out=r)
    dist = np.add.reduce(r, axis=1) / k
    s = np.ones_like(dist)
    pos = dist > 0
    s[pos] = np.sqrt(2.0) / dist[pos]
    T = np.zeros((p.shape[0], 3, 3))
    T[:, 0, 0] = T[:, 1, 1] = s
    T[:, :2, 2] = -s[:, None] * c
    T[:, 2, 2] = 1.0
    return T


def apply_batch(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """:func:`apply` of each similarity of (B, 3, 3) to its point set of (B, k, 2). T's 2x2 part
    is ``s·I``, so ``p @ T[:2, :2].T`` is ``p·s`` exactly, whatever order the product sums in."""
    return p * T[:, 0, 0, None, None] + T[:, None, :2, 2]


# The column indices of A other than k, for each k: the unknowns of 'lsq', 'svd' and 'pinv'.
_OTHER = np.array([[j for j in range(9) if j != k] for k in range(9)])


def solve_conditioned_batch(pa: np.ndarray, pb: np.ndarray,
                            design: Callable[[np.ndarray, np.ndarray], np.ndarray], how: str
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Each of a stack of minimal samples (B, k, 2) conditioned (both point sets by one
    stacked call: half the NumPy calls), its design matrix ``design(qa, qb)`` solved by
    :func:`solve_batch`: ``(Ta, Tb, solutions, ok)``, the conditionings (B, 3, 3) of the
    two sets, the solutions (B, 9) and the (B,) mask."""
    both = np.concatenate([pa, pb])
    T = normaliser_batch(both)
    q = apply_batch(T, both)
    B = len(pa)
    x, ok = solve_batch(design(q[:B], q[B:]), how)
    return T[:B], T[B:], x, ok


def solve_batch(A: np.ndarray, how: str) -> tuple[np.ndarray, np.ndarray]:
    """:func:`solve` of each of a stack of design matrices (B, m, 9), m <= 9 (minimal samples):
    the solutions (B, 9) and a (B,) mask, False where :func:`solve` would raise.

    NumPy's linear-algebra functions on a stack call the LAPACK routine of the single-matrix call
    once per matrix (the same ``?geqrf``, ``?gesdd``, ``?gelsd``, ``?gesv``), so each solution
    has the bits of :func:`solve` on its matrix (tested). Raises ``LinAlgError`` when LAPACK
    fails on any matrix of the stack (the caller then solves them one by one)."""
    B, m = A.shape[:2]
    R = np.zeros((B, 9, 9))
    R[:, :m] = np.linalg.qr(A, mode="r")  # triangular(A): the same ?geqrf, rows m.. zero
    _, s, Vt = svd(R)
    ok = ~(s[:, 7] <= 1e-12 * s[:, 0])
    h = Vt[:, -1]
    if how == "eig":
        return h, ok
    k = np.argmax(np.abs(h), axis=1)
    cols = _OTHER[k]
    rows = np.arange(B)
    # A[:, cols] of solve() is Fortran-ordered, and the matrix products of 'pinv' sum in
    # another order for another layout: each M here has the same strides
    M = np.swapaxes(np.swapaxes(R, 1, 2)[rows[:, None], cols], 1, 2)
    b = -R[rows, :, k][:, :, None]  # (B, 9, 1)
    if how == "lsq":
        x = _lstsq_batch(M, b)
    elif how == "svd":
        x = np.linalg.pinv(M) @ b
    else:
        Mt = np.swapaxes(M, 1, 2)
        x = np.linalg.solve(Mt @ M, Mt @ b)
    out = np.empty((B, 9))
    out[rows[:, None], cols] = x[:, :, 0]
    out[rows, k] = 1.0
    return out, ok


def _lstsq_batch(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``numpy.linalg.lstsq(M[i], b[i], rcond=None)[0]`` for each (m, n) ``M[i]`` and (m, 1)
    ``b[i]`` of stacks (or of one), as (B, n, 1). ``lstsq`` takes one matrix; the gufunc behind
    it (``?gelsd``) takes a stack."""
    gufunc = getattr(_GUFUNCS, "lstsq", None)
    if gufunc is None:  # another NumPy: one call per matrix
        if M.ndim == 2:
            return np.linalg.lstsq(M, b, rcond=None)[0]
        return np.stack([np.linalg.lstsq(Mi, bi, rcond=None)[0]
                         for Mi, bi in zip(M, b, strict=True)])

    def fail(*_: Any) -> None:
        raise np.linalg.LinAlgError("SVD did not converge in Linear Least Squares")

    rcond = np.finfo(np.float64).eps * max(M.shape[-2:])
    with np.errstate(call=fail, invalid="call", over="ignore", divide="ignore",
                     under="ignore"):
        return gufunc(M, b, rcond, signature="ddd->ddid")[0]


def scale_unit33_batch(M: np.ndarray) -> np.ndarray:
    """:func:`scale_unit33` of each of a stack (B, 3, 3): the divisions by one kernel call,
    the rare matrices scaled to unit norm by :func:`scale_unit33` itself."""
    M = np.ascontiguousarray(M)
    out = np.empty_like(M)
    other = np.empty(len(M), dtype=bool)
    kernel().scale_unit33(M, out, other)
    for i in np.flatnonzero(other):
        out[i] = scale_unit33(M[i])
    return out


def kernel() -> Any:
    """The ``_mv`` kernel module (loaded at the first call)."""
    if not _KERNEL:
        from .._kernels import load

        _KERNEL.append(load("_mv"))
    return _KERNEL[0]


_KERNEL: list[Any] = []


def draw_samples(gen: np.random.Generator, n: int, k: int, m: int) -> np.ndarray:
    """(m, k) int64: the rows ``gen.choice(n, size=k, replace=False)`` of m calls in turn,
    leaving ``gen`` where those calls leave it.

    For NumPy's default bit generator (PCG64) the calls are replayed in NumPy from the 32-bit
    words they would draw (Generator.choice without replacement, n <= 10000 or k small: Floyd's
    algorithm with Lemire's bounded integers, then a Fisher-Yates shuffle, 2k - 1 words a
    sample). A draw Lemire's method would reject (probability below n·2⁻³² a word) or any other
    generator makes it call ``choice`` itself; so does a NumPy whose ``choice`` the replay does
    not match (checked once per process)."""
    bg = gen.bit_generator
    if n > k and (n <= 10000 or k <= n // 50) and type(bg) is np.random.PCG64 and \
            _replay_matches():
        out = _replay_choice(bg, n, k, m)
        if out is not None:
            return out
    out = np.empty((m, k), dtype=np.int64)
    for j in range(m):
        out[j] = gen.choice(n, size=k, replace=False)
    return out


def _replay_choice(bg: Any, n: int, k: int, m: int) -> np.ndarray | None:
    """The replay of :func:`draw_samples`, or None (``bg`` untouched) when a word is rejected."""
    state = bg.state
    pending = int(state["has_uint32"])
    need = (2 * k - 1) * m
    raw = bg.random_raw((need - pending + 1) // 2)
    held = int(state["uinteger"])
    if n < 2 ** 31 and sys.byteorder == "little":  # the words are the uint32 halves of raw
        idx = np.empty((m, k), dtype=np.int64)
        if not kernel().replay_choice(raw.view(np.uint32), held, pending, n, k, idx):
            idx = None
    else:
        replay = _replay_few if m <= _FEW else _replay_many
        idx = replay(raw, held, pending, n, k, m)
    if idx is None:
        bg.state = state
        return None
    # a high half drawn and not used is kept for the next draw; the last one kept stays in the
    # state when used (as NumPy leaves it)
    state = bg.state
    state["has_uint32"] = pending + 2 * len(raw) - need
    state["uinteger"] = int(raw[-1] >> np.uint64(32))
    bg.state = state
    return idx


# Up to this many samples the replay runs as Python ints (a NumPy call costs more than a sample)
_FEW = 16


def _tops(n: int, k: int) -> list[int]:
    """The inclusive upper bounds of the 2k - 1 draws of a sample: Floyd's j = n - k .. n - 1,
    then the shuffle's i = k - 1 .. 1."""
    return [n - k + t for t in range(k)] + list(range(k - 1, 0, -1))


def _replay_few(raw: np.ndarray, held: int, pending: int, n: int, k: int,
                m: int) -> np.ndarray | None:
    words = [held] if pending else []
    for r in raw.tolist():
        words += (r & 0xFFFFFFFF, r >> 32)
    # Lemire's method rejects a word whose low half is below (2^32 - top - 1) mod (top + 1)
    bounds = [(top + 1, (0xFFFFFFFF - top) % (top + 1)) for top in _tops(n, k)]
    out, pos = [], 0
    for _ in range(m):
        idx: list[int] = []
        for t in range(2 * k - 1):
            mult, reject = bounds[t]
            prod = words[pos] * mult
            pos += 1
            if prod & 0xFFFFFFFF < reject:
                return None
            val = prod >> 32
            if t < k:  # Floyd: a value drawn before is replaced by j
                idx.append(n - k + t if val in idx else val)
            else:  # Fisher-Yates: swap i and val
                i = 2 * k - 1 - t
                idx[i], idx[val] = idx[val], idx[i]
        out.append(idx)
    return np.array(out, dtype=np.int64)


def _replay_many(raw: np.ndarray, held: int, pending: int, n: int, k: int,
                 m: int) -> np.ndarray | None:
    need = (2 * k - 1) * m
    words = np.empty(pending + 2 * len(raw), dtype=np.uint64)
    words[0] = held  # overwritten when nothing is pending
    np.bitwise_and(raw, 0xFFFFFFFF, out=words[pending::2])
    np.right_shift(raw, 32, out=words[pending + 1::2])
    W = words[:need].reshape(m, 2 * k - 1)
    top = np.array(_tops(n, k), dtype=np.uint64)
    prod = W * (top + np.uint64(1))
    if ((prod & np.uint64(0xFFFFFFFF)) < (np.uint64(0xFFFFFFFF) - top) % (top + np.uint64(1))
            ).any():
        return None
    val = (prod >> np.uint64(32)).astype(np.int64)
    idx = val[:, :k]
    for t in range(1, k):
        dup = (idx[:, :t] == idx[:, t:t + 1]).any(axis=1)
        idx[dup, t] = n - k + t
    rows = np.arange(m)
    for t in range(k, 2 * k - 1):
        i, j = 2 * k - 1 - t, val[:, t]
        here = idx[:, i].copy()
        idx[:, i] = idx[rows, j]
        idx[rows, j] = here
    return idx


_REPLAY_OK: list[bool] = []


def _replay_matches() -> bool:
    """Whether the replay gives the samples and final state of ``Generator.choice`` here."""
    if not _REPLAY_OK:
        ok = True
        for seed, n, k, m in ((1, 500, 4, 40), (2, 37, 8, 25), (3, 9, 8, 10),
                              (4, 500, 4, 5), (5, 20, 8, 3)):
            a, b = np.random.default_rng(seed), np.random.default_rng(seed)
            a.integers(0, 10)  # a pending half word
            b.integers(0, 10)
            want = np.array([a.choice(n, size=k, replace=False) for _ in range(m)])
            got = _replay_choice(b.bit_generator, n, k, m)
            ok = ok and got is not None and np.array_equal(got, want) and \
                a.bit_generator.state == b.bit_generator.state
        _REPLAY_OK.append(ok)
    return _REPLAY_OK[0]


def fit_each(fit_batch: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
             fit: Callable[[np.ndarray], np.ndarray | None],
             idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``fit_batch(idx)``, or, when LAPACK fails on a matrix of the block (which makes the
    stacked call raise for all of them), ``fit`` of each sample of the block in turn."""
    try:
        with np.errstate(all="ignore"):  # the models of degenerate samples are dropped
            return fit_batch(idx)
    except (ValueError, np.linalg.LinAlgError):
        models = np.zeros((len(idx), 3, 3))
        valid = np.zeros(len(idx), dtype=bool)
        for j, ix in enumerate(idx):
            model = fit(ix)
            if model is not None:
                models[j], valid[j] = model, True
        return models, valid


def ransac(
    func: str,
    n: int,
    sample_size: int,
    fit: Callable[[np.ndarray], np.ndarray | None],
    errors: Callable[[np.ndarray], np.ndarray],
    iterations: int,
    thresh: float,
    rng: Any,
    fit_batch: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    inliers_batch: Callable[[np.ndarray], np.ndarray],
    inliers_of: Callable[[np.ndarray], np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Generic RANSAC. ``fit(idx)`` returns a model (or None for a degenerate sample);
    ``errors(model)`` returns an (N, 2) array of the two per-correspondence distances (both must
    be within ``thresh``). Returns the final model, refitted on all inliers, and the inlier mask.

    The number of iterations adapts: it stops when, with 99.9 % confidence, a sample free of
    outliers has been drawn, and never exceeds ``iterations``.

    The samples are drawn one by one, ``gen.choice(n, sample_size, replace=False)``, and fitted
    and scored in blocks: ``fit_batch(idx)`` of a (B, sample_size) block returns the B models
    (B, 3, 3), each the bits of ``fit``'s, with a (B,) mask of the samples ``fit`` accepts, and
    ``inliers_batch(models)`` their (B, N) masks ``np.all(errors(model) <= thresh, axis=1)``.
    The hypotheses of a block are then taken in order, with the stopping rule after each, so
    the samples tried, the model kept and the iteration RANSAC stops at are those of one sample
    at a time. A block is never longer than the iterations still allowed, and a generator passed
    in is left where one sample at a time leaves it. ``inliers_of(model)``, when given, is the
    mask ``np.all(errors(model) <= thresh, axis=1)`` of the refits on the consensus set, decided
    the same way in less time.
    """
    if inliers_of is None:
        def inliers_of(model: np.ndarray) -> np.ndarray:
            return np.all(errors(model) <= thresh, axis=1)

    try:
        gen = np.random.default_rng(rng)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{func}: argument 'rng' must be None, an int seed or a numpy "
                        f"Generator, got {describe(rng)}") from exc
    # a generator (or bit generator) of the caller's is shared: it must end where it would
    shared = rng is not None and not isinstance(rng, (int, np.integer))

    def total_error(model: np.ndarray, ok: np.ndarray) -> float:
        return float(errors(model)[ok].sum())

    # hypotheses per block: the (block, N) distances of a block stay within 2 MB
    max_block = int(min(_RANSAC_BLOCK, max(1, 2 ** 18 // max(n, 1))))
    block = min(16, max_block)
    best_count, best = -1, None
    best_err: float | None = np.inf
    best_model: np.ndarray | None = None  # its total error, best_err, is computed on a tie
    needed, i = iterations, 0
    while i < min(iterations, needed):
        # Until a consensus bounds `needed`, blocks grow from 16 (a block may run past where
        # RANSAC stops, and the hypotheses beyond it are fitted for nothing); then a block
        # runs to `needed`, which better hypotheses only lower: a few fits wasted cost less
        # than another block's NumPy calls.
        if needed < iterations:
            m = min(max_block, needed - i)
        else:
            m = min(block, iterations - i)
            block = min(2 * block, max_block)
        state = gen.bit_generator.state if shared else None
        idx = draw_samples(gen, n, sample_size, m)
        models, valid = fit_batch(idx)
        rows = np.flatnonzero(valid)
        masks = inliers_batch(models[rows]) if len(rows) else np.zeros((0, n), dtype=bool)
        counts = masks.sum(axis=1).tolist()
        used, r = m, 0
        for j in range(m):
            i += 1
            if valid[j]:
                count = counts[r]
                better = count > best_count
                if not better and count == best_count:
                    if best_model is not None and best_err is None:
                        best_err = total_error(best_model, best)
                    err = total_error(models[j], masks[r])
                    better = err < best_err
                    if better:
                        best_err = err
                elif better:
                    best_err = None
                if better:
                    best_count, best, best_model = count, masks[r], models[j]
                    w = count / n
                    if w >= 1:
                        needed = i
                    elif w > 0:
                        denom = np.log1p(-w ** sample_size)
                        needed = int(np.ceil(np.log(1e-3) / denom)) if denom < 0 \
                            else iterations
                r += 1
            if i >= min(iterations, needed):
                used = j + 1
                break
        if shared and used < m:  # draw again only the samples tried
            gen.bit_generator.state = state
            draw_samples(gen, n, sample_size, used)
    # a sample always agrees with itself: a consensus needs at least one more point
    if best is None or best_count < min(sample_size + 1, n):
        raise ValueError(f"{func}: RANSAC found no consensus larger than a {sample_size}-point "
                         f"sample within thresh={thresh} (try a larger threshold or more "
                         "iterations)")
    inliers = best
    for _ in range(10):  # refit on the consensus set until it is stable
        model = fit(np.flatnonzero(inliers))
        if model is None:
            break
        new = inliers_of(model)
        if new.sum() < sample_size or np.array_equal(new, inliers):
            # the final fit below would be this one again, on the same set
            return model, new
        inliers = new
    model = fit(np.flatnonzero(inliers))
    if model is None:
        raise ValueError(f"{func}: RANSAC's consensus set is degenerate")
    return model, inliers_of(model)


# Largest number of RANSAC hypotheses fitted and scored at once.
_RANSAC_BLOCK = 64
