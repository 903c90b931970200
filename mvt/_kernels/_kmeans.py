"""Kernel: one Lloyd step of k-means (kmeans): nearest centres and the sums for the next centres.

Hot because NumPy's form of the step (``mvt.segmentation.clustering._assign``: a (chunk, k, d)
array of squared differences, summed, then ``argmin`` over k) makes several passes over
k-times-larger arrays, and ``argmin`` over an axis of 4 is one call per sample. Here each sample
is read once: its squared distance to every centre is summed in the order NumPy sums the last
axis of a C-contiguous array (``0 + e0*e0 + e1*e1 + ...``, left to right), the nearest centre
is the first of the smallest (``argmin``'s tie rule, by a strict ``<``), and the sample is added
to the sums of its new cluster in sample order, as ``np.bincount(labels, weights)`` adds (for
scalar samples of weight one, ``(x - c)**2`` alone: the sum of one square is the square). So
the labels, counts, sums and therefore the centres are bit-identical to the NumPy form.

The wrapper guarantees: ``data`` (M, d) float64, finite; ``centres`` (k, d) float64, k >= 1;
``labels`` (M,) int64, overwritten (it holds the previous labels, or -1); ``sums`` (k, d) and
``total`` (k,) float64, overwritten; ``weights`` (M,) float64, or empty for weights of one.
"""

#pythran export assign(float64[:,:] order(C), float64[:,:] order(C), float64[:], int64[:], float64[:,:] order(C), float64[:])  # noqa: E501


def assign(data, centres, weights, labels, sums, total):
    """Nearest centre of every sample into ``labels``; the per-cluster weighted sums of the
    samples and of the weights into ``sums`` and ``total``; returns the number of samples whose
    label changed."""
    m = data.shape[0]
    d = data.shape[1]
    k = centres.shape[0]
    weighted = weights.shape[0] > 0
    for c in range(k):
        total[c] = 0.0
        for t in range(d):
            sums[c, t] = 0.0
    if d == 1 and not weighted:
        return _assign_scalar(data, centres, labels, sums, total)
    changed = 0
    for i in range(m):
        best = 0
        bd = 0.0
        for t in range(d):
            e = data[i, t] - centres[0, t]
            bd += e * e
        for c in range(1, k):
            s = 0.0
            for t in range(d):
                e = data[i, t] - centres[c, t]
                s += e * e
            if s < bd:
                bd = s
                best = c
        if labels[i] != best:
            changed += 1
            labels[i] = best
        if weighted:
            w = weights[i]
            total[best] += w
            for t in range(d):
                sums[best, t] += w * data[i, t]
        else:
            total[best] += 1.0
            for t in range(d):
                sums[best, t] += data[i, t]
    return changed


def _assign_scalar(data, centres, labels, sums, total):
    """``assign`` for scalar samples of weight one. Neighbouring pixels mostly fall in the same
    cluster, and adding each sample to ``sums[best]`` in memory makes every add wait for the
    store of the one before: the sum and the count of the current run of one cluster are kept
    in registers instead, and stored when the cluster changes. The same additions in the same
    order, so the same sums."""
    m = data.shape[0]
    k = centres.shape[0]
    changed = 0
    run = 0
    acc = sums[0, 0]
    cnt = total[0]
    for i in range(m):
        x = data[i, 0]
        e = x - centres[0, 0]
        bd = e * e
        best = 0
        for c in range(1, k):
            e = x - centres[c, 0]
            s = e * e
            if s < bd:
                bd = s
                best = c
        if labels[i] != best:
            changed += 1
            labels[i] = best
        if best != run:
            sums[run, 0] = acc
            total[run] = cnt
            run = best
            acc = sums[run, 0]
            cnt = total[run]
        acc += x
        cnt += 1.0
    sums[run, 0] = acc
    total[run] = cnt
    return changed
