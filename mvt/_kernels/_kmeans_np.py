"""The NumPy backend of :mod:`mvt._kernels._kmeans`: one Lloyd step as whole-array operations
in blocks of samples, the squared distances summed as NumPy sums the last axis (the order the
kernel follows), the nearest centre by ``argmin`` (the first of the smallest) and the cluster
sums by ``np.bincount`` (in sample order): the same labels, sums and counts bit for bit."""

from __future__ import annotations

import numpy as np

__all__ = ["assign"]

# samples per block: a (block, k, d) float64 array of differences stays a few MiB for small k
_BLOCK = 65536


def assign(data: np.ndarray, centres: np.ndarray, weights: np.ndarray, labels: np.ndarray,
           sums: np.ndarray, total: np.ndarray) -> int:
    """Nearest centre of every sample into ``labels``, the per-cluster (weighted) sums into
    ``sums`` and ``total``; returns how many labels changed, as ``_kmeans.assign``."""
    m = data.shape[0]
    k, d = centres.shape
    new = np.empty(m, dtype=np.int64)
    for s in range(0, m, _BLOCK):
        block = data[s:s + _BLOCK]
        d2 = ((block[:, np.newaxis, :] - centres[np.newaxis, :, :]) ** 2).sum(axis=2)
        new[s:s + _BLOCK] = np.argmin(d2, axis=1)
    changed = int(np.count_nonzero(new != labels))
    labels[:] = new
    if weights.shape[0] > 0:
        total[:] = np.bincount(new, weights=weights, minlength=k)
        for t in range(d):
            sums[:, t] = np.bincount(new, weights=weights * data[:, t], minlength=k)
    else:
        total[:] = np.bincount(new, minlength=k)
        for t in range(d):
            sums[:, t] = np.bincount(new, weights=data[:, t], minlength=k)
    return changed
