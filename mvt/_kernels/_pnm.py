"""Kernel: the raster of a plain (ASCII) PNM file, P2 or P3.

Hot because a plain file holds one decimal number per sample: a 2048x2048 P2 file is about
4 million numbers, far too many for a loop in the interpreter.
"""

#pythran export parse_ascii(uint8[:], int64, int64, int64)
import numpy as np


def parse_ascii(buf, start, count, maxval):
    """Parse ``count`` unsigned decimal numbers from ``buf[start:]``.

    Numbers are separated by whitespace; as in libnetpbm, ``#`` starts a comment that runs to the
    end of the line. Returns ``(values, n, end, err)``: the values (int64, length ``count``), how
    many were read, the offset just past the last one, and ``-1`` or the byte offset of the first
    problem (a byte that is not a digit, whitespace or comment, or a number above ``maxval``).
    Parsing stops at the first problem or when the buffer ends (then ``n < count``).
    """
    values = np.zeros(count, dtype=np.int64)
    nbuf = buf.shape[0]
    pos = start
    n = 0
    err = -1
    while n < count and pos < nbuf:
        c = buf[pos]
        if c == 35:  # '#': comment to the end of the line
            while pos < nbuf and buf[pos] != 10 and buf[pos] != 13:
                pos += 1
        elif c == 32 or (9 <= c <= 13):
            pos += 1
        elif 48 <= c <= 57:
            first = pos
            v = 0
            while pos < nbuf and 48 <= buf[pos] <= 57:
                # int(): in plain Python buf[pos] is a NumPy uint8, whose arithmetic wraps
                v = v * 10 + (int(buf[pos]) - 48)
                pos += 1
                if v > maxval:
                    break
            if v > maxval:
                err = first
                break
            values[n] = v
            n += 1
        else:
            err = pos
            break
    return values, n, pos, err
