"""k-means clustering: :func:`kmeans`."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from .._util import check_array, check_int, describe, log

__all__ = ["KMeans", "kmeans"]

class KMeans(NamedTuple):
    """The result of :func:`kmeans`: ``(centres, labels)``."""

    centres: np.ndarray
    """(N,) for scalar data, (N, d) for vectors: the cluster centres, float64."""
    labels: np.ndarray
    """Cluster index 0..N-1 of every sample (``centres[labels]`` is the quantised data)."""


def _initial(lo: float, hi: float, n: int) -> np.ndarray:
    # Release 2 (scalars): spread uniformly over [min, max]
    if n == 1:
        return np.array([[(lo + hi) / 2]])
    return (lo + np.arange(n, dtype=np.float64) / (n - 1) * (hi - lo))[:, np.newaxis]


def _maximin(data: np.ndarray, n: int) -> np.ndarray:
    # Vectors: the sample nearest the mean, then repeatedly the sample farthest from the
    # centres chosen so far (ties to the first sample). Deterministic, and one seed per cluster
    # when the clusters are well separated.
    d2 = ((data - data.mean(axis=0)) ** 2).sum(axis=1)
    centres = [data[np.argmin(d2)]]
    nearest = ((data - centres[0]) ** 2).sum(axis=1)
    for _ in range(1, n):
        centres.append(data[np.argmax(nearest)])
        nearest = np.minimum(nearest, ((data - centres[-1]) ** 2).sum(axis=1))
    return np.array(centres, dtype=np.float64)


def _lloyd(data: np.ndarray, weights: np.ndarray | None, centres: np.ndarray, max_iter: int,
           progress: Callable[[int, int], Any] | None) -> tuple[np.ndarray, np.ndarray]:
    """Lloyd iterations on ``data`` (M, d) with optional sample weights (counts).

    Each step is the kernel ``_kmeans.assign``: one pass over the data per iteration instead of
    several over k-times-larger arrays (at 2048x2048 float64 grey, k = 4: see the kernel), the
    same labels and centres as the NumPy form bit for bit (the kernel says why). With the
    interpreted kernels (the ``python`` backend, for testing kernel sources) the step is the
    NumPy form itself."""
    from .._kernels import BACKEND, load

    k = load("_kmeans", "numpy" if BACKEND == "python" else None)
    n, d = centres.shape
    data = np.ascontiguousarray(data, dtype=np.float64)
    w = np.empty(0) if weights is None else np.ascontiguousarray(weights, dtype=np.float64)
    labels = np.full(data.shape[0], -1, dtype=np.int64)
    sums = np.empty((n, d))
    total = np.empty(n)
    centres = np.ascontiguousarray(centres, dtype=np.float64)
    k.assign(data, centres, w, labels, sums, total)
    t0 = last_log = time.monotonic()
    for it in range(1, max_iter + 1):
        new = centres.copy()
        full = total > 0  # an empty cluster keeps its centre
        new[full] = sums[full] / total[full][:, np.newaxis]
        changed = int(k.assign(data, new, w, labels, sums, total))
        if progress is not None:
            progress(it, changed)
        now = time.monotonic()
        if now - t0 > 2.0 and now - last_log > 1.0:
            log.info("kmeans: iteration %d, %d samples changed cluster", it, changed)
            last_log = now
        if np.array_equal(new, centres) and changed == 0:
            return new, labels.astype(np.intp, copy=False)
        centres = new
    log.warning("kmeans: no convergence after %d iterations", max_iter)
    return centres, labels.astype(np.intp, copy=False)


def kmeans(
    x: Any,
    N: int,
    x0: Any = None,
    *,
    rows: bool = False,
    max_iter: int = 1000,
    progress: Callable[[int, int], Any] | None = None,
) -> KMeans:
    """k-means clustering of values, vectors or the pixels of a colour image.

    Lloyd's algorithm: every sample goes to the nearest centre (Euclidean distance, ties to
    the lower index), every centre moves to the mean of its samples, until nothing changes.

    Parameters
    ----------
    x : array_like
        The data, any real dtype, no NaN:

        - ``(n,)`` or a greyscale image ``(H, W)``: scalar values (the manual's use, clustering
          grey levels; only values count, not position);
        - a colour image ``(H, W, P)``: every pixel is a P-vector;
        - ``(n, d)`` with ``rows=True``: every row is a d-vector.
    N : int
        Number of clusters, >= 1.
    x0 : array_like, optional
        Initial centres, ``(N,)`` for scalars or ``(N, d)`` for vectors. Default for scalars (as
        Release 2): spread uniformly from the minimum to the maximum of the data, ``min + l /
        (N - 1) * (max - min)`` for l = 0..N-1 (the midpoint when N = 1). For vectors (which
        Release 2 did not cluster), farthest-point seeding: the sample nearest the mean, then
        each time the sample farthest from the centres chosen so far. Both are deterministic:
        the same data always gives the same clusters.
    rows : bool, default False
        Treat a 2-D ``x`` as ``(n, d)`` vectors instead of a greyscale image.
    max_iter : int, default 1000
        Stop after this many iterations (a warning is logged); Lloyd's algorithm normally
        converges long before.
    progress : callable, optional
        Called as ``progress(iteration, changed)`` after every iteration, ``changed`` being the
        number of samples (of distinct values, on the histogram path) that moved to another
        cluster: hook a progress bar here. Independently,
        a run longer than 2 s logs its progress at INFO level on the ``"mvt"`` logger, at most
        once a second.

    Returns
    -------
    centres : ndarray of float64
        ``(N,)`` for scalar data, ``(N, d)`` for vectors.
    labels : ndarray of intp
        The cluster index 0..N-1 of every sample, shaped like the data (``(H, W)`` for an image,
        ``(n,)`` for rows), so that ``centres[labels]`` is the quantised data.

    Notes
    -----
    An empty cluster keeps its previous centre (Release 2 made it NaN and could loop forever).
    Integer scalar data with a small range (bool, uint8, uint16, or any integers spanning at most
    65536 values) is clustered through its histogram: the iterations then cost the same whatever
    the number of pixels, and the result is the same as clustering the pixels one by one.

    Release 2 flattened every input to scalars and returned 1-based labels; mvt clusters vectors
    too and returns 0-based cluster indices (``docs/differences-from-r2.md``).

    References
    ----------
    .. [1] J. T. Tou and R. C. Gonzalez, *Pattern Recognition Principles*, Addison-Wesley,
       1974, p. 94.
    .. [2] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``kmeans``.

    Examples
    --------
    >>> c, s = kmeans([1, 2, 3, 10, 11, 12], 2)
    >>> c
    array([ 2., 11.])
    >>> s
    array([0, 0, 0, 1, 1, 1])
    >>> kmeans([[0, 0], [0, 1], [5, 5], [6, 5]], 2, rows=True).centres
    array([[5.5, 5. ],
           [0. , 0.5]])

    The manual segments an image into 4 grey levels:

    >>> import mvt
    >>> im = mvt.loadpgm(mvt.data.path("camera.pgm"))
    >>> c, s = kmeans(im, 4)
    >>> s.shape, c.round(1).tolist()
    ((512, 512), [26.0, 112.7, 154.9, 205.4])
    """
    arr = check_array(x, "kmeans", "x", "an array")
    # 2**24 centres at most: 10**20 reached NumPy's "Maximum allowed size exceeded" (issue 26)
    N = check_int(N, "kmeans", "N", min=1, max=1 << 24)
    max_iter = check_int(max_iter, "kmeans", "max_iter", min=1)
    if progress is not None and not callable(progress):
        raise TypeError(f"kmeans: argument 'progress' must be callable, got {describe(progress)}")
    if rows:
        if arr.ndim != 2:
            raise ValueError(f"kmeans: with rows=True argument 'x' must be (n, d), "
                             f"got {describe(arr)}")
        data, shape = arr, arr.shape[:1]
    elif arr.ndim == 3:
        data, shape = arr.reshape(-1, arr.shape[2]), arr.shape[:2]
    elif arr.ndim in (0, 1, 2):
        data, shape = arr.reshape(-1, 1), arr.shape
    else:
        raise ValueError(f"kmeans: argument 'x' must be 1-D, 2-D or a 3-D image, "
                         f"got {describe(arr)}")
    if data.shape[0] == 0 or data.shape[1] == 0:
        raise ValueError(f"kmeans: argument 'x' has no samples, got {describe(arr)}")
    scalar = data.shape[1] == 1 and not rows
    if data.dtype.kind == "f" and not np.isfinite(data).all():
        raise ValueError("kmeans: argument 'x' contains NaN or infinite values")

    if x0 is None and scalar:
        centres = _initial(float(data.min()), float(data.max()), N)
    elif x0 is None:
        centres = _maximin(data.astype(np.float64), N)
    else:
        c0 = np.asarray(x0)
        if c0.dtype.kind not in "biuf":
            raise TypeError(f"kmeans: argument 'x0' must be real numbers, got {describe(c0)}")
        c0 = c0.astype(np.float64).reshape(N, -1) if c0.size == N * data.shape[1] else None
        if c0 is None:
            want = f"({N},)" if scalar else f"({N}, {data.shape[1]})"
            raise ValueError(f"kmeans: argument 'x0' must have shape {want}, "
                             f"got {describe(np.asarray(x0))}")
        if not np.isfinite(c0).all():
            raise ValueError("kmeans: argument 'x0' contains NaN or infinite values")
        centres = c0

    if scalar and data.dtype.kind in "biu":
        vals = data[:, 0]
        if vals.dtype.kind == "b":
            vals = vals.view(np.uint8)
        lo = int(vals.min())
        span = int(vals.max()) - lo + 1
        if span <= 65536:
            # cluster the histogram: each distinct value once, weighted by its count
            index = vals.astype(np.int64) - lo if lo else vals
            counts = np.bincount(index, minlength=span)
            present = np.flatnonzero(counts)
            values = (present + lo).astype(np.float64)[:, np.newaxis]
            centres, vlab = _lloyd(values, counts[present].astype(np.float64), centres, max_iter,
                                   progress)
            lut = np.zeros(span, dtype=np.intp)
            lut[present] = vlab
            labels = lut[index]
            return KMeans(centres[:, 0], labels.reshape(shape))
    centres, labels = _lloyd(data.astype(np.float64), None, centres, max_iter, progress)
    return KMeans(centres[:, 0] if scalar else centres, labels.reshape(shape))
