"""Similarity of image patches and template search: zncc, isimilarity, imatch.

All three use the zero-mean normalised cross-correlation

    ZNCC(A, B) = sum((A - mean A) (B - mean B)) / sqrt(sum((A - mean A)**2) sum((B - mean B)**2))

which is 1 for identical patterns and unchanged by a gain ``a > 0`` and an offset ``b`` applied to
either patch (``a A + b``), so it is insensitive to illumination changes. (The manual prints the
denominator without the squares; that is a typo, the standard definition is used.)

References
----------
Machine Vision Toolbox Release 2 manual: zncc, isimilarity, imatch.
"""

from __future__ import annotations

import threading
from typing import Any, NamedTuple

import numpy as np

from .. import _kernels
from .._util import as_array, check_array, check_image, check_int, check_points, describe

__all__ = ["MatchResult", "imatch", "isimilarity", "zncc"]


def _patch(a: Any, func: str, name: str) -> np.ndarray:
    return check_array(a, func, name, "an array", dtype=np.float64, finite=True)


def zncc(A: Any, B: Any) -> float:
    """Zero-mean normalised cross-correlation of two equally sized patches.

    Parameters
    ----------
    A, B : array_like, same shape, any real dtype
        The patches (usually ``(2w+1, 2w+1)``).

    Returns
    -------
    float
        In ``[-1, 1]``; 1 for identical patterns. If either patch is constant (the
        denominator is below 1e-10) the ZNCC is undefined and 0 is returned, as Release 2.

    Raises
    ------
    ValueError
        If the shapes differ or the patches are empty.

    Examples
    --------
    >>> a = np.array([[1, 2], [3, 4]])
    >>> zncc(a, 10 * a + 5), zncc(a, -a), zncc(a, np.ones((2, 2)))
    (1.0, -1.0, 0.0)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: zncc.
    """
    # C order: NumPy sums a Fortran-ordered array in another order, and the last bit of the
    # score depended on the caller's memory layout (issue 26)
    a = np.ascontiguousarray(_patch(A, "zncc", "A"))
    b = np.ascontiguousarray(_patch(B, "zncc", "B"))
    if a.shape != b.shape:
        raise ValueError(f"zncc: arguments 'A' and 'B' must have the same shape, got {a.shape} "
                         f"and {b.shape}")
    if a.size == 0:
        raise ValueError("zncc: the patches are empty")
    a = a - a.mean()
    b = b - b.mean()
    den = np.sqrt(np.sum(a * a) * np.sum(b * b))
    if den < 1e-10:
        return 0.0
    return float(np.clip(np.sum(a * b) / den, -1.0, 1.0))


def _centre(c: Any, func: str, name: str) -> tuple[int, int]:
    p = check_points(c, func, name, ncols=2)
    if p.shape[0] != 1:
        raise ValueError(f"{func}: argument {name!r} must be one point [x, y], got {p.shape[0]}")
    x, y = p[0]
    if not (float(x).is_integer() and float(y).is_integer()):
        raise ValueError(f"{func}: argument {name!r} must be integer pixel coordinates [x, y], "
                         f"got [{x}, {y}]")
    return int(x), int(y)


def isimilarity(im1: Any, im2: Any, c1: Any, c2: Any, w: int) -> float:
    """ZNCC similarity of the ``(2w+1, 2w+1)`` windows around ``c1`` in ``im1`` and ``c2`` in
    ``im2``.

    Parameters
    ----------
    im1, im2 : (H, W) array_like, any real dtype
        Greyscale images (they may differ in size).
    c1, c2 : sequence of 2 ints
        Window centres ``[x, y]`` (column, row; 0-based).
    w : int
        Half-width of the windows, >= 0.

    Returns
    -------
    float
        :func:`zncc` of the two windows, in ``[-1, 1]``. If either window does not lie wholly
        inside its image the similarity is **0** (as Release 2), so corners near the image
        edge simply do not match.

    Examples
    --------
    >>> im = np.arange(100.0).reshape(10, 10) ** 2
    >>> round(isimilarity(im, im, [4, 4], [4, 4], 2), 12), isimilarity(im, im, [1, 4], [4, 4], 2)
    (1.0, 0.0)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: isimilarity.
    """
    a = check_image(im1, "isimilarity", "im1", ndim=(2,))
    b = check_image(im2, "isimilarity", "im2", ndim=(2,))
    x1, y1 = _centre(c1, "isimilarity", "c1")
    x2, y2 = _centre(c2, "isimilarity", "c2")
    w = check_int(w, "isimilarity", "w", min=0)

    def inside(im: np.ndarray, x: int, y: int) -> bool:
        return w <= x < im.shape[1] - w and w <= y < im.shape[0] - w

    if not (inside(a, x1, y1) and inside(b, x2, y2)):
        return 0.0
    return zncc(a[y1 - w:y1 + w + 1, x1 - w:x1 + w + 1], b[y2 - w:y2 + w + 1, x2 - w:x2 + w + 1])


# Up to this many multiply-adds (rows of offsets x region width x template pixels: the
# direct kernel sweeps whole rows) the direct sum is used; beyond it the correlation is done
# with FFTs, O(region log region) instead. Chosen where the two cost the same (0.7-0.8 M)
# before the FFT path lost ~60 us of call overhead (issue 27); measured after (one thread,
# AVX2 build, 48 sizes w2 = 3..15, search 4..28) they cost the same at 0.46-0.53 M, and at
# 0.77 M the FFT takes 44 us, the sums 64 (w2=15, s=8). Not moved: the calls in between would
# get the FFT's scores, up to 2.2e-12 from the direct ones (300 random cases, the same best
# offsets; against long-double ZNCC as accurate: max error 2.22e-12 direct, 2.23e-12 FFT).
_DIRECT_MAX = 3 << 18


def _direct_is_quicker(ny: int, region_width: int, tsize: int) -> bool:
    """Whether imatch sums ``ny`` rows of offsets directly rather than by FFT."""
    return ny * region_width * tsize <= _DIRECT_MAX


def _pocketfft_binding() -> Any:
    """scipy's own binding of pocketfft, or None if it is missing or differs from what
    :func:`_correlate` expects (then scipy.fft's public functions are used).

    The binding is private (``scipy.fft._pocketfft.pypocketfft``; the same ``c2c``, ``r2c``,
    ``c2r`` since scipy 1.4), so it is taken only once it has given the public functions'
    bits on a small case. Each public call costs ~5 us of argument handling (uarray dispatch,
    the checks and normalisation of dtype, shape and norm) and allocates its result; at
    w2=15, search=32 the four transforms are ~85 us of work, and with the binding writing into
    arrays made once the correlations took 104 instead of 148 us, the same bits.
    """
    global _POCKETFFT
    if _POCKETFFT is False:
        _POCKETFFT = None
        try:
            from scipy.fft._pocketfft import pypocketfft as pp

            rng = np.random.default_rng(0)
            t = rng.random((3, 4))
            region = rng.random((9, 11))
            if np.array_equal(_correlations_fft(t, region, pp), _correlations_fft(t, region)):
                _POCKETFFT = pp
        except Exception:  # noqa: BLE001 -- any failure of a private API: the public path
            _POCKETFFT = None
    return _POCKETFFT


_POCKETFFT: Any = False  # not looked for yet
# the _match kernel module by backend name: load() costs ~0.6 us of a 40-250 us call
_KERNEL: dict[str, Any] = {}


def _match_kernel() -> Any:
    """``_kernels.load("_match")`` for the backend in use, kept in :data:`_KERNEL`."""
    kern = _KERNEL.get(_kernels.BACKEND)
    if kern is None:
        kern = _KERNEL[_kernels.BACKEND] = _kernels.load("_match")
    return kern

_FFT_LENGTHS: dict[tuple[int, int], tuple[int, int]] = {}
_AXIS0, _AXIS1 = (0,), (1,)
_NO_ROWS = np.zeros((0, 0))  # zncc_template's rows on the direct path: no reversed copy
# The FFT path's two arrays, kept per thread for the next call of the same layout: imatch is
# called once per feature, many times in a row, and arrays of 100-400 KiB made and freed at
# every call were paged in again at every call in some processes (glibc returns the top of
# the heap to the system): w2=20, s=60 took 1026 us in the pytest-benchmark process, 450 us
# with its arrays kept. At most this many bytes are kept per thread.
_KEEP = threading.local()
_KEEP_MAX = 1 << 24


def _fft_buffers(src: np.ndarray, th: int, tw: int) -> tuple[np.ndarray, ...]:
    """The arrays of :func:`_correlate` for a ``th x tw`` template over the region ``src``
    (``(rh, rw)``, any real dtype), with ``src`` converted into them: ``rows``, ``spec``,
    ``num``, then views of them that the call uses (see below).

    ``rows`` is ``(rh + th, n1)`` float64, zero but for the region, converted here into its top
    left; the caller puts the reversed template into ``rows[rh:, :tw]`` (the view ``[5]``).
    ``rows[:rh]`` (C-contiguous, zero beyond column ``rw``; the view ``[4]``) is also the region
    the normalisation reads: it makes the same column and running sums up to column ``rw``, so
    one float64 copy of the region serves both. ``spec`` (``(2, n0, n1 // 2 + 1)`` complex)
    holds the row spectra, transformed in place, so :func:`_correlate` zeroes the rows the row
    transforms do not write (the views ``[10]`` and ``[11]``) first. ``num``
    (``(rh - th + 1, n1)`` float64) is the memory of ``spec[1]``, free once the product is
    made. The arrays of the thread's previous call are reused when the layout is the same, and
    the views are made with them, not at every call (~0.3 us each, eight of them).
    """
    rh, rw = src.shape
    key = (rh, rw, th, tw)
    kept = getattr(_KEEP, "arrays", None)
    if kept is not None and kept[0] == key:
        bufs = kept[1]
    else:
        n = _FFT_LENGTHS.get((rh, rw))
        if n is None:   # next_fast_len costs ~1.4 us a call
            from scipy import fft

            if len(_FFT_LENGTHS) > 1024:
                _FFT_LENGTHS.clear()
            # a circular correlation as long as the region (not region + template - 1): every
            # valid offset's sum stays inside it without wrapping
            n = _FFT_LENGTHS[rh, rw] = (fft.next_fast_len(rh, real=True),
                                        fft.next_fast_len(rw, real=True))
        n0, m = n[0], n[1] // 2 + 1
        rows = np.zeros((rh + th, n[1]))
        spec = np.zeros((2, n0, m), np.complex128)
        num = spec[1].view(np.float64).reshape(-1)[:(rh - th + 1) * n[1]].reshape(
            rh - th + 1, n[1])
        # The layout of _correlate's transforms: the region's row spectra at the end of the
        # first n0 rows of spec (shifted down by d, which shifts the result by d), the
        # template's at the start of the second n0; of the product (in spec[0]) only the
        # valid rows are transformed back.
        d = n0 - rh
        prod = spec[0]
        bufs = (rows, spec, num, rows[:rh, :rw], rows[:rh], rows[rh:, :tw],
                spec.reshape(2 * n0, m)[d:n0 + th], prod, spec[1], prod[d + th - 1:],
                spec[0, :d], spec[1, th:])
        if rows.nbytes + spec.nbytes <= _KEEP_MAX:
            _KEEP.arrays = (key, bufs)
    bufs[3][...] = src
    return bufs


def _correlate(bufs: tuple[np.ndarray, ...], pp: Any = None) -> np.ndarray:
    """``num[i, tw - 1 + j] = sum(t * region[i:i+th, j:j+tw])`` at every offset, by FFT, with
    the arrays and views of :func:`_fft_buffers`, the reversed template in ``rows`` (columns
    of ``num`` outside ``tw - 1 .. rw - 1`` are not correlations). ``pp``: scipy's pocketfft
    binding (see :func:`_pocketfft_binding`), which writes into ``num``; else scipy.fft's
    public functions, which give the same bits in a new array."""
    rows, spec, num, _, _, _, spec_rows, prod, tspec, valid, zero0, zero1 = bufs
    # Circular correlation of the zero-padded region with the reversed template. The rows of
    # both are transformed in one call (padded by _fft_buffers: scipy's own padding costs
    # more), then the columns of both in one call, in place, and of the product only the
    # valid rows are transformed back. In place, the arrays of a call are 422 KiB at w2=15,
    # search=40, which stay in this machine's 512 KiB L2, not 735 with the column spectra in
    # an array of their own: 235 -> 224 us a call (cv2 + conversion 167), although the rows
    # that must be zero are refilled here (96 KiB, ~3 us).
    zero0.fill(0)
    zero1.fill(0)
    if pp is not None:
        # scipy.fft's norm="backward": no factor forward, 1/n back (inorm=2). The arguments
        # by position, (a, axes, [lastsize,] forward, inorm, out), nthreads left at its
        # default of 1: pybind11 takes keywords ~0.8 us a call slower (2.07 against 1.25 us
        # for a tiny r2c)
        pp.r2c(rows, _AXIS1, True, 0, spec_rows)
        pp.c2c(spec, _AXIS1, True, 0, spec)
        prod *= tspec
        pp.c2c(prod, _AXIS0, False, 2, prod)
        return pp.c2r(valid, _AXIS1, rows.shape[1], False, 2, num)
    from scipy import fft

    spec_rows[...] = fft.rfft(rows, axis=1)
    both = fft.fft(spec, axis=1)
    p = both[0]
    p *= both[1]
    p = fft.ifft(p, axis=0, overwrite_x=True)
    return fft.irfft(p[p.shape[0] - valid.shape[0]:], rows.shape[1], axis=1)


def _correlations_fft(t: np.ndarray, region: np.ndarray, pp: Any = None) -> np.ndarray:
    """:func:`_correlate` of the zero-mean template ``t`` over ``region``, in a new array."""
    th, tw = t.shape
    bufs = _fft_buffers(region, th, tw)
    bufs[5][...] = t[::-1, ::-1]
    return _correlate(bufs, pp).copy()


def _zncc_search_fft(kern: Any, t: np.ndarray, tss: float, region: np.ndarray,
                     out: np.ndarray) -> None:
    """The same scores as the kernel ``_match.zncc_search``, into ``out``, with the
    correlations computed by FFT; the kernel normalises them."""
    th, tw = t.shape
    bufs = _fft_buffers(region, th, tw)
    bufs[5][...] = t[::-1, ::-1]
    kern.zncc_normalise(_correlate(bufs, _pocketfft_binding()), tw - 1, tss, bufs[4], th, tw,
                        out)


class MatchResult(NamedTuple):
    """The result of :func:`imatch`."""

    xm: np.ndarray
    """``[dx, dy, cc]``: the best offset and its ZNCC score."""
    s: np.ndarray
    """The ZNCC score at every offset: ``s[dy - ymin, dx - xmin]``."""


def _search(search: Any) -> tuple[int, int, int, int]:
    if type(search) is int and search >= 0:
        return -search, search, -search, search
    s = as_array(search, "imatch", "search")
    if s.dtype.kind not in "iuf" or s.ndim > 1 or s.size not in (1, 4):
        raise ValueError("imatch: argument 'search' must be an integer s or "
                         f"[xmin, xmax, ymin, ymax], got {describe(search)}")
    v = [check_int(e, "imatch", "search") for e in s.ravel()]
    if len(v) == 1:
        if v[0] < 0:
            raise ValueError(f"imatch: argument 'search' must be >= 0, got {v[0]}")
        v = [-v[0], v[0], -v[0], v[0]]
    xmin, xmax, ymin, ymax = v
    if xmax < xmin or ymax < ymin:
        raise ValueError(f"imatch: argument 'search' needs xmin <= xmax and ymin <= ymax, got {v}")
    return xmin, xmax, ymin, ymax


def imatch(im1: Any, im2: Any, x: int, y: int, w2: int, search: Any) -> MatchResult:
    """Find where the window of ``im1`` around ``(x, y)`` best matches in ``im2``.

    The template is the ``(2 w2 + 1)``-square window of ``im1`` centred at ``(x, y)``. It is
    compared by ZNCC with the window of ``im2`` centred at ``(x + dx, y + dy)`` for every offset
    ``xmin <= dx <= xmax``, ``ymin <= dy <= ymax``.

    Parameters
    ----------
    im1, im2 : (H, W) array_like, any real dtype
        Greyscale images (they may differ in size).
    x, y : int
        Template centre: column and row in ``im1`` (0-based).
    w2 : int
        Half-width of the template, >= 0.
    search : int or sequence of 4 ints
        ``[xmin, xmax, ymin, ymax]``, offsets relative to ``(x, y)``; a scalar ``s`` means
        ``[-s, s, -s, s]``.

    Returns
    -------
    MatchResult(xm, s)
        ``xm`` is ``[dx, dy, cc]`` (float64): the offset of the best match and its score, the
        first maximum with ``dx`` varying slowest (ties go to the smallest ``dx``, then ``dy``);
        ``s`` is the ``(ymax - ymin + 1, xmax - xmin + 1)`` float64 score surface, rows ``dy``
        and columns ``dx``. A window of ``im2`` (or the template) with no variation has no ZNCC
        and scores -1.

    Raises
    ------
    ValueError
        If the template does not lie inside ``im1``, or a searched window leaves ``im2``
        (Release 2 returned empty results); the message gives the allowed range.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> im = rng.random((40, 40))
    >>> shifted = np.roll(im, (2, -3), axis=(0, 1))     # content moves down 2, left 3
    >>> imatch(im, shifted, 20, 20, 3, 5).xm
    array([-3.,  2.,  1.])

    References
    ----------
    Machine Vision Toolbox Release 2 manual: imatch.
    """
    a = check_image(im1, "imatch", "im1", ndim=(2,))
    # the same image twice (as in the manual's example) is checked once
    b = a if im2 is im1 else check_image(im2, "imatch", "im2", ndim=(2,))
    # check_int's own first test, here (~0.5 us each of a call of 40-250 us)
    x = x if type(x) is int else check_int(x, "imatch", "x")
    y = y if type(y) is int else check_int(y, "imatch", "y")
    w2 = w2 if type(w2) is int and w2 >= 0 else check_int(w2, "imatch", "w2", min=0)
    xmin, xmax, ymin, ymax = _search(search)
    if not (w2 <= x < a.shape[1] - w2 and w2 <= y < a.shape[0] - w2):
        raise ValueError(f"imatch: the template window (half-width {w2}) at (x, y) = ({x}, {y}) "
                         f"leaves im1 of shape {a.shape}")
    r0, r1 = y + ymin - w2, y + ymax + w2
    c0, c1 = x + xmin - w2, x + xmax + w2
    if r0 < 0 or c0 < 0 or r1 >= b.shape[0] or c1 >= b.shape[1]:
        raise ValueError(f"imatch: the searched windows cover rows {r0}..{r1} and columns "
                         f"{c0}..{c1}, outside im2 of shape {b.shape}; reduce 'search' or 'w2'")
    th = tw = 2 * w2 + 1
    ny, nx = ymax - ymin + 1, xmax - xmin + 1
    traw = a[y - w2:y + w2 + 1, x - w2:x + w2 + 1].astype(np.float64).ravel()
    direct = _direct_is_quicker(ny, c1 - c0 + 1, traw.size)
    if direct:
        region = np.ascontiguousarray(b[r0:r1 + 1, c0:c1 + 1], dtype=np.float64)
    else:   # the FFT's padded rows hold the one float64 copy of the region
        bufs = _fft_buffers(b[r0:r1 + 1, c0:c1 + 1], th, tw)
        region = bufs[4]
    if (a.dtype.kind == "f" or b.dtype.kind == "f") and not (
            np.isfinite(traw).all() and np.isfinite(region).all()):
        raise ValueError("imatch: the template or the search region contains NaN or infinite "
                         "values")
    # np.dot calls the same BLAS ddot as np.vdot, in 0.9 against 1.5 us. The kernel takes the
    # mean out in place (NumPy's np.add.reduce(traw) / traw.size to the bit) and writes the
    # reversed template into the FFT's rows: one call instead of a reduction, a subtraction
    # and a copy (~9 us after an OpenCV call, when NumPy's code is no longer in the caches)
    raw = float(np.dot(traw, traw))
    kern = _match_kernel()
    kern.zncc_template(traw, th, tw, _NO_ROWS if direct else bufs[0], r1 - r0 + 1)
    tss = float(np.dot(traw, traw))
    if tss <= 1e-12 * raw:
        tss = 0.0  # a constant template: no ZNCC anywhere
    s = np.empty((ny, nx))
    if direct:
        kern.zncc_search(traw.reshape(th, tw), tss, region, s)
    else:
        kern.zncc_normalise(_correlate(bufs, _pocketfft_binding()), tw - 1, tss, region, th, tw,
                            s)
    # first maximum with dx slowest, as Release 2's loops (the method: np.argmax's dispatch
    # costs 1.2 us of a 43 us call at w2=7, search=7; the column maxima's argmax and then the
    # column's took 5.5 against 3.7 us at 65x65)
    k = int(s.T.argmax())
    j, i = divmod(k, ny)
    xm = np.array((float(xmin + j), float(ymin + i), s[i, j]))
    return MatchResult(xm, s)
