"""The NumPy backend of :mod:`mvt._kernels._pnm`: the numbers of a plain PNM raster found by
classifying every byte at once (digit, whitespace, comment, other), then converted by
``numpy.add.reduceat``. The first problem (a stray byte or a number above ``maxval``) is found
the same way and only its offsets are worked out one by one: identical results.
"""

from __future__ import annotations

import numpy as np

__all__ = ["parse_ascii"]

_POW10 = 10 ** np.arange(19, dtype=np.int64)


def _number_end(b: np.ndarray, first: int, maxval: int) -> int:
    """Where the kernel stops reading the number at ``first`` that exceeds ``maxval``: just
    past the digit that takes it above."""
    v = 0
    pos = first
    while pos < b.shape[0] and 48 <= b[pos] <= 57:
        v = v * 10 + int(b[pos]) - 48
        pos += 1
        if v > maxval:
            break
    return pos


def parse_ascii(buf: np.ndarray, start: int, count: int,
                maxval: int) -> tuple[np.ndarray, int, int, int]:
    """Parse ``count`` unsigned decimal numbers from ``buf[start:]`` (``#`` comments to the end
    of the line), as ``_pnm.parse_ascii``: returns ``(values, n, end, err)``."""
    start, count, maxval = int(start), int(count), int(maxval)
    values = np.zeros(count, dtype=np.int64)
    nbuf = buf.shape[0]
    b = buf[start:]
    if count <= 0 or b.size == 0:
        return values, 0, start, -1
    hashes = b == 35
    if hashes.any():   # a comment runs from '#' to the end of the line
        idx = np.arange(b.size)
        last_hash = np.maximum.accumulate(np.where(hashes, idx, -1))
        last_nl = np.maximum.accumulate(np.where((b == 10) | (b == 13), idx, -1))
        comment = last_hash > last_nl
        digit = (b >= 48) & (b <= 57) & ~comment
    else:
        comment = hashes
        digit = (b >= 48) & (b <= 57)
    space = (b == 32) | ((b >= 9) & (b <= 13))
    bad = ~(digit | space | comment)
    t0 = np.flatnonzero(digit[1:] & ~digit[:-1]) + 1   # the numbers: bytes t0 .. t1 - 1
    t1 = np.flatnonzero(digit[:-1] & ~digit[1:]) + 1
    if digit[0]:
        t0 = np.concatenate([[0], t0])
    if digit[-1]:
        t1 = np.append(t1, b.size)
    length = t1 - t0
    longest = int(length.max()) if t0.size else 0
    if longest <= 24:
        # digit by digit over all numbers at once, each value capped just above maxval (as
        # the kernel stops reading there): no overflow however many digits
        val = np.zeros(t0.size, dtype=np.int64)
        for q in range(longest):
            more = q < length
            d = b[np.minimum(t0 + q, b.size - 1)].astype(np.int64) - 48
            val = np.where(more, np.minimum(val * 10 + d, maxval + 1), val)
        over = val > maxval
    else:
        # each number's value; a digit 19 or more places from the end makes it too large
        place = np.repeat(t1, length) - 1 - np.flatnonzero(digit)
        dv = (b[digit] - 48).astype(np.int64)
        offs = np.concatenate([[0], np.cumsum(length)[:-1]]).astype(np.intp)
        contrib = np.where(place < 19, dv * _POW10[np.minimum(place, 18)], 0)
        val = np.add.reduceat(contrib, offs)
        far = np.logical_or.reduceat((place >= 19) & (dv > 0), offs)
        over = far | (val > maxval)
    # the first problem, and how many numbers come before it
    first_bad = int(np.argmax(bad)) if bad.any() else b.size
    first_over = int(np.argmax(over)) if over.any() else t0.size
    before = min(int(np.searchsorted(t0, first_bad)), first_over)
    if before >= count:
        values[:] = val[:count]
        return values, count, start + int(t1[count - 1]), -1
    values[:before] = val[:before]
    if first_over < t0.size and (first_bad >= b.size or t0[first_over] < first_bad):
        first = start + int(t0[first_over])
        return values, before, _number_end(buf, first, maxval), first
    if first_bad < b.size:
        return values, before, start + first_bad, start + first_bad
    return values, before, nbuf, -1
