"""Intensity histogram: :func:`ihist`."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .._util import check_image, check_int, check_real, describe

__all__ = ["Histogram", "ihist"]


class Histogram(NamedTuple):
    """The result of :func:`ihist`: ``(counts, bins)``."""

    counts: np.ndarray
    """(nbins,) or (nbins, P) int64: pixels per bin (one column per plane)."""
    bins: np.ndarray
    """(nbins,) float64: the value at the centre of each bin."""


def ihist(
    im: Any,
    *,
    nbins: int = 256,
    range: tuple[float, float] | None = None,
    plot: bool = False,
) -> Histogram:
    """The intensity histogram of an image (of each plane of a colour image).

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        Image, any real dtype.
    nbins : int, default 256
        Number of bins, >= 1.
    range : (lo, hi), optional
        For float images, the span of the bins (default: the image's finite min and max).
        Values outside it are not counted. Not allowed for 8- and 16-bit images (their bins span
        the whole dtype).
    plot : bool, default False
        Also draw the histogram on the current matplotlib axes (bars for one plane, one line per
        plane coloured red, green, blue for three planes), with axis labels.

    Returns
    -------
    counts : ndarray of int64
        ``(nbins,)`` for a greyscale image, ``(nbins, P)`` for P planes.
    bins : (nbins,) ndarray of float64
        The centre value of every bin.

    Notes
    -----
    The bins depend on the dtype:

    - ``uint8`` and ``bool`` with the default 256 bins: one bin per value, ``bins = 0..255``
      (Release 2's histogram, which assumed values 0..255).
    - The other 8- and 16-bit integer dtypes (``uint16``, ``int16``, ``int8``): ``nbins`` bins
      over the whole range of the dtype (``uint16``: 256 bins of 256 values, bin k holds
      ``256k .. 256k + 255`` and ``bins[k] = 256k + 127.5``); uint8 with another ``nbins``
      likewise over 0..255. Integer value v goes to bin ``(v - min) * nbins // span``.
    - Floats and 32/64-bit integers: ``nbins`` equal bins over ``range`` (default ``[min, max]``
      of the finite pixels; the last bin includes ``max``), as :func:`numpy.histogram`; NaN and
      infinite pixels are not counted. This suits both [0, 1] images and computed images such
      as ``ismooth`` output.

    Release 2 truncated every value to an integer bin and clipped at 255 (negative values overran
    its buffer); mvt's bins are defined for every dtype and nothing is clipped.

    References
    ----------
    .. [1] P. I. Corke, *Machine Vision Toolbox for MATLAB, Release 2*, ``ihist``.

    Examples
    --------
    >>> im = np.array([[0, 0, 1], [255, 3, 3]], dtype=np.uint8)
    >>> n, x = ihist(im)
    >>> n.shape, n[[0, 1, 3, 255]].tolist(), x[:3].tolist()
    ((256,), [2, 1, 2, 1], [0.0, 1.0, 2.0])
    >>> ihist(np.array([[0.0, 0.5, 1.0]]), nbins=2).counts.tolist()
    [1, 2]
    """
    img = check_image(im, "ihist")
    nbins = check_int(nbins, "ihist", "nbins", min=1)
    if not isinstance(plot, (bool, np.bool_)):
        raise TypeError(f"ihist: argument 'plot' must be a bool, got {describe(plot)}")
    planes = [img] if img.ndim == 2 else [img[..., p] for p in np.arange(img.shape[2])]
    if img.dtype.kind == "b" or (img.dtype.kind in "iu" and img.dtype.itemsize <= 2):
        if range is not None:
            raise ValueError("ihist: argument 'range' is only for float and 32/64-bit integer "
                             "images; 8- and 16-bit images have bins over their whole dtype")
        lo, hi = (0, 255) if img.dtype.kind == "b" else (int(np.iinfo(img.dtype).min),
                                                         int(np.iinfo(img.dtype).max))
        span = hi - lo + 1
        # bin k holds the integer values v with (v - lo) * nbins // span == k
        k = np.arange(nbins + 1, dtype=np.int64)
        first = -((-k * span) // nbins)  # ceil(k * span / nbins)
        bins = lo + (first[:-1] + first[1:] - 1) / 2
        counts = np.stack([_count_int(p, lo, span, nbins) for p in planes], axis=-1)
    else:
        if range is None:
            finite = img[np.isfinite(img)] if img.dtype.kind == "f" else img.ravel()
            lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
        else:
            try:
                pair = not isinstance(range, (str, bytes, dict)) and len(range) == 2
            except TypeError:
                pair = False
            if not pair:
                raise ValueError(f"ihist: argument 'range' must be a pair (lo, hi), "
                                 f"got {describe(range)}")
            lo = check_real(range[0], "ihist", "range[0]")
            hi = check_real(range[1], "ihist", "range[1]")
            if not lo < hi:
                raise ValueError(f"ihist: argument 'range' must have lo < hi, got ({lo}, {hi})")
        if lo == hi:
            lo, hi = lo - 0.5, hi + 0.5
        edges = np.linspace(lo, hi, nbins + 1)
        bins = (edges[:-1] + edges[1:]) / 2
        counts = np.stack([np.histogram(p[np.isfinite(p)].astype(np.float64), bins=edges)[0]
                           for p in planes],
                          axis=-1)
    counts = counts.astype(np.int64)
    if img.ndim == 2:
        counts = counts[:, 0]
    bins = np.asarray(bins, dtype=np.float64)
    if plot:
        _plot(counts, bins)
    return Histogram(counts, bins)


def _count_int(p: np.ndarray, lo: int, span: int, nbins: int) -> np.ndarray:
    v = p.ravel()
    if v.dtype.kind == "b":
        v = v.view(np.uint8)
    if lo != 0:
        v = v.astype(np.int64) - lo
    per_value = np.bincount(v, minlength=span)
    if nbins == span:
        return per_value
    idx = (np.arange(span, dtype=np.int64) * nbins) // span
    return np.bincount(idx, weights=per_value, minlength=nbins)


def _plot(counts: np.ndarray, bins: np.ndarray) -> None:
    import matplotlib.pyplot as plt

    ax = plt.gca()
    if counts.ndim == 1:
        width = bins[1] - bins[0] if bins.size > 1 else 1.0
        ax.bar(bins, counts, width=width, color="0.3")
    else:
        colours = ["r", "g", "b"] if counts.shape[1] == 3 else [None] * counts.shape[1]
        for j in np.arange(counts.shape[1]):
            ax.plot(bins, counts[:, j], color=colours[j])
    ax.set_xlabel("pixel value")
    ax.set_ylabel("number of pixels")
