"""Selection networks for rank filters over small rectangles (irank's 3x3 and 5x5 medians).

A sorting network is a fixed list of compare-exchanges; the order-th output of one is the
order-th smallest input, whatever the data. Run on whole image rows, each compare-exchange is
one vectorised ``min``/``max`` pass, with no branch on the data: for the 5x5 median this is
several times faster than the sliding histogram of ``mvt._kernels._rank.rank_runs``.

The network built here for an n x m window works on the n padded image rows of one output
row and shares work between neighbouring windows, as a median filter can:

1. every column of the n rows is sorted once (it belongs to m windows);
2. every pair of neighbouring sorted columns is merged once (it belongs to two windows);
3. each window merges its pairs (and the odd column left over) and keeps one rank.

The sorts and merges are Batcher's odd-even merge sort and merge, on lists padded to a power
of two with +infinity: a comparison with a padding wire is decided when the network is built,
so it costs nothing. Then everything the wanted rank does not depend on is removed, working
back from the output: a compare-exchange of which one output is used becomes a single ``min``
or ``max``. The 5x5 median keeps 54 compare-exchanges, 24 single ``min``/``max`` and 20 row
copies (the shifts that bring neighbouring columns into line).

References
----------
K. E. Batcher, "Sorting networks and their applications", AFIPS Spring Joint Computer
Conference, 1968, pp. 307-314.
D. E. Knuth, The Art of Computer Programming, vol. 3, section 5.3.4.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["CE", "COPY", "MAX", "MIN", "program"]

# instruction codes of mvt._kernels._rank.select_net
CE, MIN, MAX, COPY = 0, 1, 2, 3


def _comparators(n: int, first: int) -> list[tuple[int, int]]:
    """Batcher's odd-even merge sort on ``n`` (a power of two) positions, from merge size
    ``first`` on: ``first = 1`` sorts, ``first = n // 2`` merges two sorted halves."""
    pairs = []
    p = first
    while p < n:
        k = p
        while k >= 1:
            for j in range(k % p, n - k, 2 * k):
                for i in range(min(k, n - j - k)):
                    if (i + j) // (2 * p) == (i + j + k) // (2 * p):
                        pairs.append((i + j, i + j + k))
            k //= 2
        p *= 2
    return pairs


def _pow2(n: int) -> int:
    return 1 << max(n - 1, 0).bit_length()


def _apply(pairs: list[tuple[int, int]],
           pos: list[int | None]) -> tuple[list[tuple[int, int]], list[int]]:
    """Compare-exchanges on the wires at positions (None: +infinity, decided now); returns
    the (low, high) wire pairs and the wires in sorted order."""
    pos = list(pos)
    ops = []
    for i, j in pairs:
        lo, hi = pos[i], pos[j]
        if hi is None:
            continue
        if lo is None:
            pos[i], pos[j] = hi, None
            continue
        ops.append((lo, hi))
    return ops, [w for w in pos if w is not None]


def _sort(wires: list[int]) -> tuple[list[tuple[int, int]], list[int]]:
    n = _pow2(len(wires))
    return _apply(_comparators(n, 1), wires + [None] * (n - len(wires)))


def _merge(a: list[int], b: list[int]) -> tuple[list[tuple[int, int]], list[int]]:
    n = _pow2(max(len(a), len(b)))
    pos = a + [None] * (n - len(a)) + b + [None] * (n - len(b))
    return _apply(_comparators(2 * n, n), pos)


@lru_cache(maxsize=64)
def program(n: int, m: int, order: int) -> tuple[np.ndarray, int, int]:
    """The instructions giving the ``order``-th smallest (0-based) of every n x m window.

    Returns ``(prog, nrows, top)`` for ``select_net``: ``prog`` (K, 5) int64 rows ``(code,
    d, s, shift, shrink)``, the number of work rows, and the row that holds the result. Rows
    ``0 .. n-1`` hold the padded image rows, ``wp`` samples each; the result is valid for the
    first ``wp - m + 1`` samples (one per window).
    """
    prog: list[tuple[int, int, int, int, int]] = []
    rows = [n]

    def new(k: int) -> list[int]:
        rows[0] += k
        return list(range(rows[0] - k, rows[0]))

    ops, col = _sort(list(range(n)))
    prog += [(CE, lo, hi, 0, 0) for lo, hi in ops]
    lists = []  # sorted lists of wires, each valid for the first wp - (m - 1) samples
    if m % 2:  # the odd last column, copied before the pair merge below sorts it in place
        last = new(n)
        prog += [(COPY, d, s, m - 1, m - 1) for d, s in zip(last, col, strict=True)]
    if m >= 2:
        nxt = new(n)  # the next column, brought into line
        prog += [(COPY, d, s, 1, 1) for d, s in zip(nxt, col, strict=True)]
        ops, pair = _merge(col, nxt)
        prog += [(CE, lo, hi, 0, 1) for lo, hi in ops]
        lists.append(pair)
        for k in range(1, m // 2):
            shifted = new(2 * n)
            prog += [(COPY, d, s, 2 * k, m - 1) for d, s in zip(shifted, pair, strict=True)]
            lists.append(shifted)
    if m % 2:
        lists.append(last)
    while len(lists) > 1:
        merged = []
        for a, b in zip(lists[::2], lists[1::2], strict=False):
            ops, ab = _merge(a, b)
            prog += [(CE, lo, hi, 0, m - 1) for lo, hi in ops]
            merged.append(ab)
        lists = merged + lists[len(merged) * 2:]
    top = lists[0][order]

    # Keep only what the result depends on, from the last instruction back.
    need = {top}
    kept = []
    for code, d, s, shift, shrink in reversed(prog):
        if code == COPY:
            if d in need:
                need.discard(d)
                need.add(s)
                kept.append((COPY, d, s, shift, shrink))
            continue
        low, high = d in need, s in need
        if low or high:
            kept.append((CE if low and high else MIN if low else MAX, d, s, shift, shrink))
            need |= {d, s}
    prog_a = np.array(kept[::-1], np.int64).reshape(-1, 5)
    prog_a.flags.writeable = False
    return prog_a, rows[0], top
