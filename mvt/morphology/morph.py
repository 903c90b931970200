"""Greyscale morphology: imorph, iopen, iclose.

The minimum/maximum over a structuring element is computed by the kernel ``mvt._kernels._morph``
(hot: a naive loop costs one comparison per element of the window per pixel). The element is
decomposed into its horizontal runs; each padded row is reduced once per distinct run length, in
about log3(L) passes for a run of L samples (:func:`_row_plan`), and each output row is then the
minimum of its runs' reduced rows. Tall rectangles are reduced along the rows that way and down
the columns by the van Herk/Gil-Werman running minimum (3 comparisons per pixel whatever the
height). Small rectangles on uint8 images (up to 5x5) go down the columns first, two output
rows at a time from the rows their windows share, then along the rows
(``mvt._kernels._rect.min_rect``).

References
----------
Machine Vision Toolbox Release 2 manual: imorph, iopen, iclose.
M. van Herk, "A fast algorithm for local minimum and maximum filters on rectangular and
octagonal kernels", Pattern Recognition Letters 13(7), 1992, pp. 517-521.
J. Gil and M. Werman, "Computing 2-D min, median, and max filters", IEEE Trans. PAMI 15(5),
1993, pp. 504-507.
"""

from __future__ import annotations

import functools
import hashlib
from typing import Any

import numpy as np

from .._util import check_choice, check_image, check_int, new_image
from ._window import SE, check_edge, check_no_nan, out_shape, pad, pad_maps, parse_se, per_plane

__all__ = ["iclose", "imorph", "iopen"]

# A rectangle this tall or taller goes down the columns by van Herk (min_cols) rather than by
# gathering its n rows for every output row (n / 2 passes).
_TALL = 9
# A rectangle up to this size (rows and columns, from 2 rows) of a uint8 image goes to
# min_rect (uint8 only: each dtype exported is compiled again, and float minima keep
# min_runs' choice between -0.0 and 0.0). Its time per pixel on one thread, measured: 5x5 at
# 2048x2048 in ~0.13-0.17 ns (min_runs: ~0.24 ns).
_SMALL = 5
_RECT_NS = 0.17
# min_runs keeps the reduced rows of the last n padded rows; an element whose ring would be
# larger than this is done in bands of rows, each band's minimum taken with the ones before.
_RING_BYTES = 8 << 20
# Working dtypes of the kernel, and how every other dtype maps onto one of them exactly. Four, not
# six: each dtype the kernel exports is compiled again (int32 and float32 images cost one exact
# conversion each way instead).
_KERNEL_DTYPES = {np.dtype(t) for t in (np.uint8, np.uint16, np.int64, np.float64)}


def _to_work(plane: np.ndarray) -> np.ndarray:
    """An order-preserving exact copy of ``plane`` in a dtype the kernel exports."""
    dt = plane.dtype
    if dt in _KERNEL_DTYPES:
        return plane
    if dt.kind == "b":
        return plane.view(np.uint8)
    if dt == np.uint64:
        return (plane ^ np.uint64(1 << 63)).view(np.int64)
    if dt.kind == "f":
        return plane.astype(np.float64)  # float16, float32: exact
    return plane.astype(np.int64)  # int8 ... int32, uint32: exact


def _from_work(work: np.ndarray, dt: np.dtype) -> np.ndarray:
    if work.dtype == dt:
        return work
    if dt.kind == "b":
        return work.view(np.bool_)
    if dt == np.uint64:
        return work.view(np.uint64) ^ np.uint64(1 << 63)
    return work.astype(dt)


@functools.cache
def _reversal(dt: np.dtype) -> Any:
    """``c`` such that ``c - a`` is an exact order-reversing map of ``dt`` (its own inverse):
    ``-a`` for floats (-0.0 - a keeps signed zeros), ``~a`` for integers."""
    if dt.kind == "f":
        return -0.0
    return np.iinfo(dt).max if dt.kind == "u" else -1


def _reverse_inplace(work: np.ndarray) -> None:
    """:func:`_reversal`'s map on a working array, in place."""
    np.subtract(work.dtype.type(_reversal(work.dtype)), work, out=work)


# cached (as _reversal): np.iinfo costs ~2 us, and an erosion asked for it 8 times
@functools.cache
def _top(dt: np.dtype) -> Any:
    return np.inf if dt.kind == "f" else np.iinfo(dt).max


@functools.cache
def _bottom(dt: np.dtype) -> Any:
    return -np.inf if dt.kind == "f" else np.iinfo(dt).min


def _row_plan(lengths: Any) -> tuple[np.ndarray, dict[int, int]]:
    """The steps by which ``min_runs`` makes, from a padded row, its minima over each length.

    Row 0 of a block holds the padded row (the minima over 1 sample). A step ``(d, s, s1, s2,
    L - 1)`` makes row d, the minima over L samples, as the minimum of row s at x, x + s1 and
    x + s2. Lengths 3, 9, 27, ... are made from the one before (s1, s2 = c, 2c), and any other
    length L in one step from the largest such c <= L (s2 = L - c, s1 = s2 // 2: the three
    windows of c samples cover [x, x + L) because s1 <= c and s2 - s1 <= c). Returns the steps
    (int64, (K, 5)) and the row that holds each length.
    """
    rows = {1: 0}
    steps = []
    c = 1
    for L in sorted({int(v) for v in lengths}):
        while 3 * c <= L:
            steps.append((len(rows), rows[c], c, 2 * c, 3 * c - 1))
            rows[3 * c] = len(rows)
            c *= 3
        if L not in rows:
            s2 = L - c
            steps.append((len(rows), rows[c], s2 // 2, s2, L - 1))
            rows[L] = len(rows)
    return np.array(steps, np.int64).reshape(-1, 5), rows


def _kernel_runs(runs: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """``min_runs``' plan, runs ``(i, j0, row of the length)`` and rows per block for ``runs``
    ``(i, j0, L)``."""
    plan, rows = _row_plan(runs[:, 2])
    kr = runs.copy()
    kr[:, 2] = [rows[int(L)] for L in runs[:, 2]]
    return plan, kr, len(rows)


def _bands(se: SE, width: int, itemsize: int) -> list[tuple[int, int, np.ndarray]]:
    """``se``'s runs cut into bands of whole rows, each band's ring (rows x reduced rows x
    padded ``width``) within ``_RING_BYTES``; rows count from the band's first."""
    bands = []
    runs = se.runs
    n = se.shape[0]
    i0 = 0
    while i0 < n:
        i1 = i0 + 1
        while i1 < n:
            band = runs[(runs[:, 0] >= i0) & (runs[:, 0] <= i1)]
            if (i1 + 1 - i0) * len(_row_plan(band[:, 2])[1]) * width * itemsize > _RING_BYTES:
                break
            i1 += 1
        band = runs[(runs[:, 0] >= i0) & (runs[:, 0] < i1)].copy()
        if band.size:  # rows of the element that are all off add nothing
            band[:, 0] -= i0
            bands.append((i0, i1, band))
        i0 = i1
    return bands


def _pass_ns(dt: np.dtype) -> float:
    """The time of one of ``min_runs``' passes over a row, per pixel, in ns (measured here:
    ~0.36 ns for float64, in proportion to the size of a sample), for ``run_bands``."""
    return 0.045 * dt.itemsize


def _min_plane(work: np.ndarray, se: SE, edge: str, backend: str | None, func: str,
               maximum: bool = False) -> np.ndarray:
    """The windowed minimum (or maximum) of one 2-D C-contiguous working plane; 'none'
    excludes outside pixels. A maximum is ``reverse(min(reverse(a)))``, the kernel reversing
    each row it reads and writes (:func:`_reversal`). A float plane holding NaN is refused
    (:func:`check_no_nan`), found by the kernel as it reads the image."""
    from .._kernels import load, run_bands

    k = load("_morph", backend)
    hout, wout = out_shape(work.shape, se, edge, func)
    dt = work.dtype
    rowmap, left, right = pad_maps(work.shape, se, edge)
    fills = np.array([_bottom(dt) if maximum else _top(dt), _reversal(dt)], dt)
    n, m = se.shape
    checks: list[np.ndarray] = []   # each band's NaN check (min_runs' chk)

    def chk() -> np.ndarray:
        c = np.zeros(work.shape[1] if dt.kind == "f" else 0)
        checks.append(c)
        return c

    # Each output row depends only on its window's padded rows, so bands of output rows are
    # computed apart, on several threads, with the same result.
    if se.is_rectangle and 2 <= n <= _SMALL and m <= _SMALL and dt == np.uint8:
        # down the columns two output rows at a time, then along the rows: a minimum is exact
        # in any order, so the same result as min_runs in fewer loads (min_rect)
        out = new_image((hout, wout), dt)
        rect = load("_rect", backend)
        run_bands(lambda y0, y1: rect.min_rect(work, rowmap[y0:y1 + n - 1], left, right,
                                               fills, maximum, n, m, out[y0:y1]),
                  hout, wout, _RECT_NS)
        return out
    if se.is_rectangle and n >= _TALL:
        # along the rows (the result still reversed for a maximum), then down the columns
        plan, runs, nh = _kernel_runs(np.array([[0, 0, m]], np.int64))
        rows = new_image((rowmap.size, wout), dt)
        out = new_image((hout, wout), dt)

        def tall(y0: int, y1: int) -> None:
            k.min_runs(work, rowmap[y0:y1], left, right, fills, maximum, False, False, plan,
                       runs, nh, chk(), rows[y0:y1])

        run_bands(tall, rowmap.size, wout, _pass_ns(dt) * (2 + len(plan)))
        _refuse_nan(work, checks, func)
        run_bands(lambda y0, y1: k.min_cols(rows[y0:y1 + n - 1], n, out[y0:y1]), hout, wout,
                  _pass_ns(dt) * 4)
        if maximum:
            _reverse_inplace(out)
        return out
    out = new_image((hout, wout), dt)
    bands = [(i0, i1, *_kernel_runs(band))
             for i0, i1, band in _bands(se, left.size + work.shape[1] + right.size, dt.itemsize)]

    def rows_of(y0: int, y1: int) -> None:
        c = chk()
        for b, (i0, i1, plan, runs, nh) in enumerate(bands):
            k.min_runs(work, rowmap[y0 + i0:y1 + i1 - 1], left, right, fills, maximum,
                       maximum and b == len(bands) - 1, b > 0, plan, runs, nh, c, out[y0:y1])

    passes = sum(1 + len(plan) + (len(runs) + 1) // 2 for _, _, plan, runs, _ in bands)
    run_bands(rows_of, hout, wout, _pass_ns(dt) * passes)
    _refuse_nan(work, checks, func)
    if edge == "none" and not se.origin_on:
        # A window may then miss the image entirely: refuse rather than invent a value.
        check_not_empty(work.shape, se, func)
    return out


def _refuse_nan(work: np.ndarray, checks: list[np.ndarray], func: str) -> None:
    """Raise :func:`check_no_nan`'s error if the kernel counted a NaN in some band (every
    image pixel is read by one)."""
    if any(c.any() for c in checks):
        check_no_nan(work, func)


def check_not_empty(shape: tuple[int, int], se: SE, func: str) -> None:
    """Raise ValueError if, with edge 'none', some output pixel's window misses the image."""
    outside = pad(np.zeros(shape, np.uint8), se, "none", 1)  # 1 outside the image
    empty = _min_plane(outside, se, "trim", None, func)
    if empty.any():
        y, x = np.argwhere(empty)[0]
        raise ValueError(
            f"{func}: with edge='none' the window of pixel (x={x}, y={y}) holds no image pixel "
            f"(the structuring element's origin is off); use another edge mode or a "
            f"structuring element whose origin element is on")


def _minmax(im: np.ndarray, se: SE, op: str, edge: str, backend: str | None,
            func: str) -> np.ndarray:
    """'min' or 'max' of a validated image, keeping its dtype."""

    def one(plane: np.ndarray) -> np.ndarray:
        work = np.ascontiguousarray(_to_work(plane))
        res = _min_plane(work, se, edge, backend, func, maximum=(op == "max"))
        return _from_work(res, plane.dtype)

    return per_plane(im, one)


def _diff(mx: np.ndarray, mn: np.ndarray) -> np.ndarray:
    """max - min without overflow: bool stays bool, signed integers become unsigned."""
    dt = mx.dtype
    if dt.kind == "b":
        return mx & ~mn
    if dt.kind == "i":
        udt = np.dtype(f"u{dt.itemsize}")
        return mx.view(udt) - mn.view(udt)  # modular difference = the true one, in [0, 2**bits)
    return mx - mn


def _imorph(im: Any, se: Any, op: str, edge: str = "border", backend: str | None = None,
            func: str = "imorph") -> np.ndarray:
    im = check_image(im, func)
    s = parse_se(se, func)
    op = check_choice(op, ("min", "max", "diff"), func, "op")
    edge = check_edge(edge, func)
    if op == "diff":
        return _diff(_minmax(im, s, "max", edge, backend, func),
                     _minmax(im, s, "min", edge, backend, func))
    return _minmax(im, s, op, edge, backend, func)


def imorph(im: Any, se: Any, op: str, edge: str = "border") -> np.ndarray:
    """Greyscale morphology: minimum, maximum or their difference over a neighbourhood.

    For every pixel the window is placed with its origin on the pixel and the output is the
    minimum (``'min'``, erosion), the maximum (``'max'``, dilation) or ``max - min``
    (``'diff'``, the morphological gradient) of the image pixels under the active elements of
    ``se``.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype (bool, integer, float); each plane is processed on its own.
        NaN is refused (its order is undefined); infinities are fine.
    se : (n, m) array_like
        Structuring element: the elements ``> 0`` are the window (``ones((n, m))``,
        ``kcircle(r)``). It is used as a correlation mask, as in Release 2: it is not reflected.
        The origin is element ``(n // 2, m // 2)``, the centre for odd sizes (the lower/right
        middle element for even sizes).
    op : {'min', 'max', 'diff'}
        The operation.
    edge : {'border', 'none', 'trim', 'wrap'}, default 'border'
        What lies beyond the image: ``'border'`` replicates the edge pixels; ``'none'`` leaves
        those window elements out (a window that would hold no pixel at all, possible only when
        the origin element of ``se`` is off, is an error); ``'trim'`` computes only the pixels
        whose window lies inside the image, so the result is ``(H - n + 1, W - m + 1)``;
        ``'wrap'`` repeats the image periodically.

    Returns
    -------
    ndarray
        Same shape as ``im`` (smaller for ``'trim'``). ``'min'`` and ``'max'`` keep the dtype of
        ``im``; ``'diff'`` too, except that a signed integer image gives the unsigned integer of
        the same size (``int8`` gives ``uint8``), which always holds ``max - min``; for bool,
        ``'diff'`` is ``max and not min``.

    Raises
    ------
    TypeError, ValueError
        For an argument of the wrong kind or value (the message names it).

    Notes
    -----
    Release 2 used the last edge mode given in the MATLAB session when ``edge`` was omitted and,
    for ``'none'``, stopped at the first outside element; see ``docs/differences-from-r2.md``.
    With ``'border'``, erosion and dilation equal ``scipy.ndimage.grey_erosion`` and
    ``grey_dilation`` (mode ``'nearest'``) of a symmetric footprint, and ``cv2.erode`` /
    ``cv2.dilate`` with ``BORDER_REPLICATE``.

    A large image (from ~750x750 for float64 and a 5x5 element, ~2100x2100 for uint8) is
    computed in bands of rows on up to ``mvt.get_num_threads()`` threads
    (``mvt.set_num_threads``, ``MVT_NUM_THREADS``); the result does not depend on the number.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, imorph.

    Examples
    --------
    >>> import numpy as np
    >>> im = np.zeros((5, 5), np.uint8); im[2, 2] = 9
    >>> imorph(im, np.ones((3, 3)), 'max')[1:4, 1:4]
    array([[9, 9, 9],
           [9, 9, 9],
           [9, 9, 9]], dtype=uint8)
    >>> imorph(im, np.ones((3, 3)), 'min').max()
    np.uint8(0)
    >>> imorph(np.arange(5.0)[None, :], np.ones((1, 3)), 'diff')
    array([[1., 2., 2., 2., 1.]])
    >>> imorph(im, np.ones((3, 3)), 'max', 'trim').shape
    (3, 3)
    """
    return _imorph(im, se, op, edge)


def _open_close(im: Any, se: Any, n: Any, edge: str, first: str, func: str,
                backend: str | None = None) -> np.ndarray:
    im = check_image(im, func)
    s = parse_se(np.ones((3, 3)) if se is None else se, func)
    n = check_int(n, func, "N", min=1)
    edge = check_edge(edge, func)
    second = "max" if first == "min" else "min"
    out = _repeat(lambda a: _minmax(a, s, first, edge, backend, func), im, n)
    # The second half uses the element reflected through its origin, so that the result is a
    # true opening (closing): idempotent, and below (above) the image. For a symmetric element
    # such as ones((3, 3)) or kcircle(r) this is the element itself.
    r = s.reflected()
    return _repeat(lambda a: _minmax(a, r, second, edge, backend, func), out, n)


def _repeat(step: Any, a: np.ndarray, n: int) -> np.ndarray:
    """``step`` applied ``n`` times, in at most as many steps as it takes ``a`` to come back to
    an image seen before: repeated erosion reaches a fixed point, or (an element off its
    origin, with edge 'wrap') a cycle. A huge N (10**20) took forever (issue 26). One step
    needs no cycle check: hashing a 2048x2048 uint8 image took ~3 ms, twice the erosion."""
    if n == 1:
        return step(a)
    seen: dict[tuple, int] = {}
    k = 0
    while k < n:
        key = (a.shape, a.dtype.str, hashlib.sha256(np.ascontiguousarray(a).data).digest())
        if key in seen:
            for _ in range((n - k) % (k - seen[key])):
                a = step(a)
            return a
        seen[key] = k
        a = step(a)
        k += 1
    return a


def iopen(im: Any, se: Any = None, N: int = 1, *, edge: str = "border") -> np.ndarray:
    """Greyscale morphological opening: ``N`` erosions followed by ``N`` dilations.

    Opening removes bright detail smaller than the structuring element (thin bridges between
    blobs, isolated bright pixels) and leaves larger shapes unchanged in size and shape.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype; NaN is refused.
    se : (n, m) array_like, default ``ones((3, 3))``
        Structuring element (elements ``> 0``), origin at ``(n // 2, m // 2)`` as in
        :func:`imorph`.
    N : int, default 1
        Number of erosions, and then of dilations.
    edge : {'border', 'none', 'trim', 'wrap'}, default 'border'
        Edge mode of every step (see :func:`imorph`); with ``'trim'`` each step shrinks the image.

    Returns
    -------
    ndarray
        Same shape and dtype as ``im`` (smaller for ``'trim'``).

    Notes
    -----
    The dilations use ``se`` reflected through its origin, which makes the result a true
    opening (the same as ``scipy.ndimage.grey_opening`` and ``cv2.morphologyEx(MORPH_OPEN)``);
    for the usual symmetric elements this is exactly Release 2's "imorph 'min' then 'max'".
    Large images use several threads, as in :func:`imorph`.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, iopen.

    Examples
    --------
    Two discs joined by a thin bridge come apart:

    >>> import numpy as np
    >>> im = np.zeros((9, 15), np.uint8)
    >>> im[2:7, 1:6] = im[2:7, 9:14] = 1; im[4, 6:9] = 1
    >>> int(iopen(im, np.ones((3, 3)))[4, 7])
    0
    >>> bool((iopen(im, np.ones((3, 3)))[2:7, 1:6] == 1).all())
    True
    """
    return _open_close(im, se, N, edge, "min", "iopen")


def iclose(im: Any, se: Any = None, N: int = 1, *, edge: str = "border") -> np.ndarray:
    """Greyscale morphological closing: ``N`` dilations followed by ``N`` erosions.

    Closing fills dark detail smaller than the structuring element: holes and gaps in a
    segmentation, thin dark cracks.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype; NaN is refused.
    se : (n, m) array_like, default ``ones((3, 3))``
        Structuring element (elements ``> 0``), origin at ``(n // 2, m // 2)``.
    N : int, default 1
        Number of dilations, and then of erosions.
    edge : {'border', 'none', 'trim', 'wrap'}, default 'border'
        Edge mode of every step (see :func:`imorph`).

    Returns
    -------
    ndarray
        Same shape and dtype as ``im`` (smaller for ``'trim'``).

    Notes
    -----
    The erosions use ``se`` reflected through its origin (a true closing, as
    ``scipy.ndimage.grey_closing``); the same as Release 2 for symmetric elements. Large
    images use several threads, as in :func:`imorph`.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, iclose.

    Examples
    --------
    A one-pixel hole in a square is filled:

    >>> import numpy as np
    >>> im = np.zeros((7, 7), np.uint8); im[1:6, 1:6] = 1; im[3, 3] = 0
    >>> int(iclose(im, np.ones((3, 3)))[3, 3])
    1
    """
    return _open_close(im, se, N, edge, "max", "iclose")
