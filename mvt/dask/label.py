"""Connected regions and blob features of a dask image: :func:`ilabel`, :func:`iblobs`.

The method (one pass over the image to plan, then lazy per-block work):

1. Every block is labelled on its own, in parallel, with the in-memory kernel (labels
   ``1..n_b`` in the raster order of each region's first pixel). A task returns only what the
   plan needs: ``n_b``, the global raster index and value of each label's first pixel, the
   block's region adjacency pairs and its four edge rows/columns (labels and pixel codes).
2. Block-unique ids are ``offset_b + local``; the equivalences are read from the seams between
   block rows and block columns as whole image-wide rows/columns, so that ``connect=8``
   corner contacts between diagonal blocks are found like any other. One sparse
   connected-components solve joins them.
3. The regions are numbered by the raster index of their first pixel, which is the in-memory
   numbering: the labels are not only the same partition but the same numbers. The region
   adjacency graph (blocks, seams, the image border) gives ``parents`` by the in-memory
   function's own enclosure kernel.
4. The label image is lazy: each block is labelled again and mapped through its slice of the
   table (cheaper than keeping every block's labels in worker memory).

:func:`iblobs` sums the moments and bounding boxes of every block's regions relative to the
block's origin (the in-memory kernel on the block), shifts them to image coordinates in
float64 when combining (no integer products at all, so nothing overflows at 10^5-pixel
coordinates), reduces them by global label in a tree, and computes the ellipse and shape
from the sums as :func:`mvt.iblobs` does.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._kernels import load
from ..features.blobs import _FIELDS, _check_filters, _region_sums
from ..features.moments import _ellipse
from ..segmentation.label import _as_kernel_image, _check_connect
from ._core import as_dask_image, block_array, block_delayed, da, dask

__all__ = ["Labels", "LabelPlan", "iblobs", "ilabel"]


class LabelPlan(NamedTuple):
    """What :func:`ilabel` computed before the lazy label image (used by :func:`iblobs`)."""

    tables: list[np.ndarray]   # per block (raster order of blocks): local label - 1 -> label
    origins: list[tuple[int, int]]
    maxlabel: int
    parents: np.ndarray        # (maxlabel,) int32
    values: np.ndarray         # (maxlabel,) float64: each region's pixel value
    seeded: np.ndarray         # (maxlabel + 1,) bool: the region holds a pixel of ``seeds``


class _LabelsTuple(NamedTuple):
    labels: Any
    maxlabel: int
    parents: np.ndarray


class Labels(_LabelsTuple):
    """The result of :func:`ilabel`: ``(labels, maxlabel, parents)``, as :class:`mvt.ilabel`'s.

    ``labels`` is a lazy ``(H, W)`` dask array (int32, or int64 beyond 2**31 - 1 regions);
    ``maxlabel`` and ``parents`` are computed. It also keeps the plan that :func:`iblobs`
    can reuse (``iblobs(im, connect, labels=L)``: one pass over ``im`` less).
    """

    _plan: LabelPlan | None = None
    _source: tuple[str, int] | None = None


def _label_block(block: np.ndarray, connect: int, runs: bool = False) -> Any:
    """The in-memory labelling kernel on one block: (labels (h, w) int32, n, pa, pb), and
    with ``runs`` the flat index of every run's first pixel (raster order)."""
    h, w = block.shape
    k = load("_label")
    start, end, value, rowptr = k.row_runs(_as_kernel_image(block).ravel(), h, w)
    join = k.runs8 if connect == 8 else k.runs4
    labels = np.empty((h, w), np.int32)
    n, pa, pb = join(start, end, value, rowptr, h, w, labels.reshape(-1))
    if not runs:
        return labels, int(n), pa, pb
    row = np.repeat(np.arange(h, dtype=np.int64), np.diff(rowptr))
    return labels, int(n), pa, pb, row * w + start


def _codes(a: np.ndarray) -> np.ndarray:
    """Pixel values as an array whose elements are equal exactly when the pixels are, and
    the same for every block (``-0.0 == 0.0``, NaN equals NaN, as :func:`mvt.ilabel`)."""
    if a.dtype.kind == "f":
        f = a.astype(np.float64) + 0.0
        f[np.isnan(f)] = np.nan
        return f.view(np.int64)
    if a.dtype.kind == "b":
        return a.view(np.uint8)
    return np.ascontiguousarray(a)


def _summary(block: np.ndarray, connect: int, r0: int, c0: int, width: int,
             seed: np.ndarray | None = None) -> dict[str, Any]:
    lab, n, pa, pb, run0 = _label_block(block, connect, runs=True)
    seeded = np.unique(lab[seed]) if seed is not None else np.empty(0, np.int32)
    h, w = lab.shape
    flat = lab.ravel()
    # labels are numbered in the order of their first pixel, which starts a run: over the runs
    # (raster order) the running maximum of their labels steps there (a pass over the runs,
    # not over the pixels: it was 3x the labelling itself)
    rl = flat[run0]
    idx = run0[np.flatnonzero(np.diff(np.maximum.accumulate(rl), prepend=0))]
    first = (r0 + idx // w) * width + (c0 + idx % w)
    inner = pa > 0  # pairs (0, label) are the block's border, not necessarily the image's
    a, b = pa[inner], pb[inner]
    # distinct pairs by one int64 key (a 1-D sort: several times faster than unique rows)
    key = np.unique(np.minimum(a, b) * (n + 1) + np.maximum(a, b))
    pairs = np.stack([key // (n + 1), key % (n + 1)], axis=1)
    return {
        "n": n, "first": first.astype(np.int64),
        "value": block.ravel()[idx].astype(np.float64),
        "pairs": pairs.astype(np.int64), "seeded": seeded.astype(np.int64),
        "lab": (lab[0].copy(), lab[-1].copy(), lab[:, 0].copy(), lab[:, -1].copy()),
        "code": (_codes(block[0]), _codes(block[-1]), _codes(block[:, 0]),
                 _codes(block[:, -1])),
    }


def _summary_seeded(block: np.ndarray, seed: np.ndarray, connect: int, r0: int, c0: int,
                    width: int) -> dict[str, Any]:
    return _summary(block, connect, r0, c0, width, seed)


def _seam_pairs(ia: np.ndarray, ca: np.ndarray, ib: np.ndarray, cb: np.ndarray,
                connect: int) -> tuple[np.ndarray, np.ndarray]:
    """Equal and different neighbouring pixel pairs across one seam (two parallel lines of
    ids and codes, pixel k of one touching pixel k of the other, and k +- 1 for 8)."""
    shifts = [(slice(None), slice(None))]
    if connect == 8:
        shifts += [(slice(0, -1), slice(1, None)), (slice(1, None), slice(0, -1))]
    same, diff = [], []
    for sa, sb in shifts:
        a, b = ia[sa], ib[sb]
        eq = ca[sa] == cb[sb]
        same.append(np.stack([a[eq], b[eq]], axis=1))
        diff.append(np.stack([a[~eq], b[~eq]], axis=1))
    return np.concatenate(same), np.concatenate(diff)


def _block_grid(im: da.Array) -> tuple[list[int], list[int]]:
    r = np.concatenate([[0], np.cumsum(im.chunks[0])]).astype(int).tolist()
    c = np.concatenate([[0], np.cumsum(im.chunks[1])]).astype(int).tolist()
    return r, c


def _plan(im: da.Array, connect: int, seeds: da.Array | None = None) -> LabelPlan:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    rows, cols = _block_grid(im)
    nbr, nbc = im.numblocks
    width = im.shape[1]
    arrays = [im] if seeds is None else [im, seeds.rechunk(im.chunks)]
    tasks = block_delayed(arrays, _summary if seeds is None else _summary_seeded,
                          lambda i, j: (connect, rows[i], cols[j], width), "mvt-label-plan")
    tasks = [tasks[i, j] for i in range(nbr) for j in range(nbc)]
    summaries = dask.compute(*tasks)
    counts = np.array([s["n"] for s in summaries], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(counts)])  # node id = offsets[b] + local - 1
    total = int(offsets[-1])

    def ids(b: int, line: int) -> np.ndarray:
        return summaries[b]["lab"][line].astype(np.int64) + (offsets[b] - 1)

    def code(b: int, line: int) -> np.ndarray:
        return summaries[b]["code"][line]

    same, diff = [np.empty((0, 2), np.int64)], [np.empty((0, 2), np.int64)]
    for i in range(nbr - 1):  # the seam below block row i: whole image-wide rows
        up = [i * nbc + j for j in range(nbc)]
        down = [(i + 1) * nbc + j for j in range(nbc)]
        s, d = _seam_pairs(np.concatenate([ids(b, 1) for b in up]),
                           np.concatenate([code(b, 1) for b in up]),
                           np.concatenate([ids(b, 0) for b in down]),
                           np.concatenate([code(b, 0) for b in down]), connect)
        same.append(s)
        diff.append(d)
    for j in range(nbc - 1):  # the seam right of block column j: whole columns
        left = [i * nbc + j for i in range(nbr)]
        right = [i * nbc + j + 1 for i in range(nbr)]
        s, d = _seam_pairs(np.concatenate([ids(b, 3) for b in left]),
                           np.concatenate([code(b, 3) for b in left]),
                           np.concatenate([ids(b, 2) for b in right]),
                           np.concatenate([code(b, 2) for b in right]), connect)
        same.append(s)
        diff.append(d)
    eq = np.concatenate(same)
    graph = coo_matrix((np.ones(len(eq), np.int8), (eq[:, 0], eq[:, 1])), shape=(total, total))
    ncomp, comp = connected_components(graph, directed=False)
    # number the regions as in memory: by the raster index of their first pixel
    first = np.concatenate([s["first"] for s in summaries])
    cfirst = np.full(ncomp, np.iinfo(np.int64).max)
    np.minimum.at(cfirst, comp, first)
    order = np.argsort(cfirst, kind="stable")
    ltype = np.int32 if ncomp < 2**31 - 1 else np.int64
    number = np.empty(ncomp, ltype)
    number[order] = np.arange(1, ncomp + 1, dtype=ltype)
    final = number[comp]
    values = np.empty(ncomp)
    values[final - 1] = np.concatenate([s["value"] for s in summaries])

    # region adjacency: inside blocks, across seams, and the image border (node 0)
    adj = [final[s["pairs"] + (offsets[b] - 1)] for b, s in enumerate(summaries)]
    if len(diff) > 1:
        adj.append(final[np.concatenate(diff)])
    border = [final[ids(j, 0)] for j in range(nbc)]
    border += [final[ids((nbr - 1) * nbc + j, 1)] for j in range(nbc)]
    border += [final[ids(i * nbc, 2)] for i in range(nbr)]
    border += [final[ids(i * nbc + nbc - 1, 3)] for i in range(nbr)]
    b = np.unique(np.concatenate(border)).astype(np.int64)
    adj.append(np.stack([np.zeros_like(b), b], axis=1))
    pairs = np.unique(np.concatenate([p.reshape(-1, 2).astype(np.int64) for p in adj]), axis=0)
    parents = load("_regions").enclosure(np.ascontiguousarray(pairs[:, 0]),
                                         np.ascontiguousarray(pairs[:, 1]), int(ncomp))[1:]
    tables = [final[offsets[k]:offsets[k + 1]] for k in range(len(summaries))]
    seeded = np.zeros(ncomp + 1, bool)
    for k, s in enumerate(summaries):
        seeded[tables[k][s["seeded"] - 1]] = True
    origins = [(rows[i], cols[j]) for i in range(nbr) for j in range(nbc)]
    return LabelPlan(tables, origins, int(ncomp), parents.astype(np.int32), values, seeded)


def _relabel(block: np.ndarray, connect: int, table: np.ndarray) -> np.ndarray:
    lab = _label_block(block, connect)[0]
    return table[lab - 1]


def _check(im: Any, connect: Any, func: str) -> tuple[da.Array, int]:
    im = as_dask_image(im, func, ndim=(2,))
    connect = _check_connect(connect, func)
    if max(im.chunks[0]) * max(im.chunks[1]) >= 2**31 - 1:  # the kernel's int32 labels
        raise ValueError(f"{func}: argument 'im' has a block of 2**31 pixels or more; "
                         "rechunk it into smaller blocks")
    if im.size == 0:
        raise ValueError(f"{func}: argument 'im' is empty, got shape {im.shape}")
    return im, connect


def ilabel(im: Any, connect: int = 4) -> Labels:
    """Label the connected regions of a dask image, as :func:`mvt.ilabel`.

    Every region of equal value (background included) is labelled across chunks, with the
    in-memory numbering: ``labels`` is equal to ``mvt.ilabel(im.compute(), connect).labels``
    element for element, and ``maxlabel`` and ``parents`` are the same.

    Parameters
    ----------
    im : (H, W) dask array
        The image, any real dtype, any chunks (each block below 2**31 pixels).
    connect : {4, 8}, default 4
        Connectivity, as in :func:`mvt.ilabel`.

    Returns
    -------
    Labels
        ``(labels, maxlabel, parents)``: ``labels`` a lazy dask array with the chunks of ``im``
        (int32 up to 2**31 - 2 regions), ``maxlabel`` an int, ``parents`` a NumPy int32 array.

    Notes
    -----
    ``maxlabel`` and ``parents`` are global, so calling this function computes one pass over
    ``im`` (each block labelled once, in parallel; only its edges and per-region summaries
    come back); the label image is computed again, lazily, when it is used. Persist or store
    ``im`` first when it is expensive to compute. See the module notes for the method.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> a = np.zeros((10, 9)); a[2, 2] = a[4, 4] = 1
    >>> L, n, p = mvt.dask.ilabel(da.from_array(a, chunks=3))
    >>> n, p.tolist()
    (3, [0, 1, 1])
    >>> bool((L.compute() == mvt.ilabel(a).labels).all())
    True

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``ilabel``.
    """
    im, connect = _check(im, connect, "ilabel")
    plan = _plan(im, connect)
    out = Labels(_labels_from_plan(im, connect, plan), plan.maxlabel, plan.parents)
    out._plan, out._source = plan, (im.name, connect)
    return out


def _labels_from_plan(im: da.Array, connect: int, plan: LabelPlan) -> da.Array:
    nbc = im.numblocks[1]
    return block_array([im], _relabel, lambda i, j: (connect, plan.tables[i * nbc + j]),
                       "mvt-relabel", plan.tables[0].dtype)


# ------------------------------------------------------------------------------------ blobs

def _block_moments(block: np.ndarray, connect: int, table: np.ndarray, r0: int, c0: int,
                   greyscale: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(labels, sums (k, 6) in image coordinates, boxes (k, 4)) of one block's regions."""
    lab, n, _, _ = _label_block(block, connect)
    m, box = _region_sums(lab, n, block, greyscale)
    # sums about the block origin, shifted to image coordinates in float64
    m00, m10, m01, m20, m02, m11 = m.T
    x0, y0 = float(c0), float(r0)
    g = np.stack([m00, m10 + x0 * m00, m01 + y0 * m00,
                  m20 + 2 * x0 * m10 + x0 * x0 * m00,
                  m02 + 2 * y0 * m01 + y0 * y0 * m00,
                  m11 + x0 * m01 + y0 * m10 + x0 * y0 * m00], axis=1)
    b = box[:, :4] + np.array([c0, c0, r0, r0], np.int64)
    return table.astype(np.int64), g, b


def _reduce(parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]]
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Partial sums and boxes grouped by label."""
    lab = np.concatenate([p[0] for p in parts])
    m = np.concatenate([p[1] for p in parts])
    box = np.concatenate([p[2] for p in parts])
    order = np.argsort(lab, kind="stable")
    lab, m, box = lab[order], m[order], box[order]
    starts = np.flatnonzero(np.diff(lab, prepend=-1))
    return (lab[starts], np.add.reduceat(m, starts, axis=0),
            np.stack([np.minimum.reduceat(box[:, 0], starts),
                      np.maximum.reduceat(box[:, 1], starts),
                      np.minimum.reduceat(box[:, 2], starts),
                      np.maximum.reduceat(box[:, 3], starts)], axis=1))


def _frame(part: tuple[np.ndarray, np.ndarray, np.ndarray], shape: tuple[int, int],
           parents: np.ndarray, values: np.ndarray, aspect: float,
           filters: tuple[float, float, float, float, bool | None]) -> Any:
    import pandas as pd

    lab, m, box = part
    n = parents.size
    assert lab.size == n and (lab == np.arange(1, n + 1)).all(), "every label has a part"
    m00, m10, m01, m20, m02, m11 = m.T
    x, y, a, b, theta = _ellipse(m00, m10, m01, m20, m02, m11, aspect)
    with np.errstate(divide="ignore", invalid="ignore"):
        shp = np.where(a > 0, b / a, np.nan)
    h, w = shape
    minx, maxx, miny, maxy = box.T
    touches = (minx == 0) | (miny == 0) | (maxx == w - 1) | (maxy == h - 1)
    amin, amax, smin, smax, touch = filters
    keep = (m00 >= amin) & (m00 <= amax) & (np.isnan(shp) | ((shp >= smin) & (shp <= smax)))
    if touch is not None:
        keep &= touches == touch
    cols = dict(area=m00, x=x, y=y, a=a, b=b, theta=theta, m00=m00, m10=m10, m01=m01, m20=m20,
                m02=m02, m11=m11, minx=minx, maxx=maxx, miny=miny, maxy=maxy, touch=touches,
                shape=shp, label=np.arange(1, n + 1, dtype=np.int32), parent=parents,
                value=values)
    return pd.DataFrame({f: np.ascontiguousarray(cols[f][keep]) for f in _FIELDS})


def _meta() -> Any:
    import pandas as pd

    kinds = dict.fromkeys(_FIELDS, np.float64)
    kinds.update(minx=np.int64, maxx=np.int64, miny=np.int64, maxy=np.int64, touch=np.bool_,
                 label=np.int32, parent=np.int32)
    return pd.DataFrame({f: np.empty(0, kinds[f]) for f in _FIELDS})


def iblobs(im: Any, connect: int = 4, area: tuple[float, float] | None = None,
           shape: tuple[float, float] | None = None, touch: bool | None = None,
           greyscale: bool = False, aspect: float = 1.0, *, labels: Labels | None = None
           ) -> Any:
    """Blob features of every region of a dask image, as :func:`mvt.iblobs`, as a dataframe.

    Parameters
    ----------
    im : (H, W) dask array
        The image, any real dtype and chunks.
    connect, area, shape, touch, greyscale, aspect
        As :func:`mvt.iblobs`.
    labels : Labels, optional
        The result of :func:`ilabel` of the same ``im`` and ``connect``: its plan is used
        instead of a new one (one pass over ``im`` less).

    Returns
    -------
    dask.dataframe.DataFrame
        One row per blob that passes the filters, in label order, with the columns of
        :func:`mvt.iblobs`'s fields (``area``, ``x``, ``y``, ..., ``label``, ``parent``,
        ``value``). Areas, bounding boxes, labels, parents, touch and values are exactly the
        in-memory ones; the moments (and the ellipse from them) agree to 1e-12 relative.

    Notes
    -----
    Labelling plans one pass over ``im`` now (see :func:`ilabel`); the moments are lazy: per
    block, the in-memory kernel's sums about the block origin, shifted to image coordinates in
    float64 and reduced by label in a tree of tasks.

    Examples
    --------
    >>> import numpy as np, dask.array as da, mvt, mvt.dask
    >>> im = mvt.testpattern('dots', 256, 50, 10)
    >>> df = mvt.dask.iblobs(da.from_array(im, chunks=60)).compute()
    >>> len(df), df.area[0], float(df.x[1]), int(df.minx[1])
    (26, np.float64(63511.0), 24.0, 19)

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``iblobs``.
    """
    import dask.dataframe as dd

    im, connect = _check(im, connect, "iblobs")
    (amin, amax), (smin, smax), touch, aspect = _check_filters(area, shape, touch, greyscale,
                                                               aspect)
    if labels is not None:
        if not isinstance(labels, Labels) or labels._plan is None:
            raise TypeError("iblobs: argument 'labels' must be the result of mvt.dask.ilabel, "
                            f"got {type(labels).__name__}")
        if labels._source != (im.name, connect):
            raise ValueError("iblobs: argument 'labels' is ilabel of another image or "
                             "connectivity")
        plan = labels._plan
    else:
        plan = _plan(im, connect)
    nbc = im.numblocks[1]
    grid = block_delayed([im], _block_moments,
                         lambda i, j: (connect, plan.tables[i * nbc + j],
                                       *plan.origins[i * nbc + j], bool(greyscale)),
                         "mvt-blob-sums")
    parts = list(grid.ravel())
    blocks = parts
    while len(parts) > 1:  # a tree: no task holds more than 16 blocks' parts
        parts = [dask.delayed(_reduce)(parts[i:i + 16]) for i in range(0, len(parts), 16)]
    if len(blocks) == 1:
        parts = [dask.delayed(_reduce)(parts)]
    frame = dask.delayed(_frame)(parts[0], im.shape, plan.parents, plan.values, aspect,
                                 (amin, amax, smin, smax, touch))
    return dd.from_delayed([frame], meta=_meta(), verify_meta=False)
