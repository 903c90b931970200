"""PNM image files: loadpgm, loadppm, savepnm.

Reads plain (P2, P3) and raw (P5, P6) files with any maxval from 1 to 65535; samples above 255
are 16-bit big-endian as the Netpbm format specifies. Comments (``#`` to the end of the line) may
stand anywhere in the header and, in plain files, between samples (as libnetpbm accepts them). A
malformed file raises :class:`~mvt.io.FormatError` with the byte offset; a reader allocates at
most a small multiple of the file's own size, whatever its header says.

References
----------
Machine Vision Toolbox Release 2 manual: loadpgm, loadppm, savepnm.
Netpbm format specifications: pgm(5), ppm(5).
"""

from __future__ import annotations

import glob
import math
import os
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from .._util import check_image, describe
from ._format import FormatError, atomic_write

__all__ = ["PGMImage", "loadpgm", "loadppm", "savepnm"]

_WHITESPACE = frozenset(b" \t\n\v\f\r")
_DIGITS = frozenset(b"0123456789")
_MAGIC = {b"P2": (1, False), b"P5": (1, True), b"P3": (3, False), b"P6": (3, True)}


class _Header(NamedTuple):
    magic: bytes
    width: int
    height: int
    maxval: int
    raster: int  # byte offset of the first sample
    timespec: float | None


class PGMImage(NamedTuple):
    """``loadpgm(..., timestamp=True)``: the image and its ``# TIMESPEC`` time in seconds
    (NaN where the file has none)."""

    im: np.ndarray
    t: float | np.ndarray


def _parse_header(data: bytes, fname: str) -> _Header:
    n = len(data)
    magic = data[:2]
    if n < 2 or magic not in _MAGIC:
        raise FormatError(fname, 0, f"not a PNM file: unknown magic number {magic!r} "
                                    "(expected P2, P3, P5 or P6)")
    pos = 2
    timespec = None
    values = []
    for field in ("width", "height", "maxval"):
        while pos < n:
            c = data[pos]
            if c in _WHITESPACE:
                pos += 1
            elif c == 35:  # '#'
                end = pos
                while end < n and data[end] not in (10, 13):
                    end += 1
                words = data[pos + 1:end].split()
                if field == "width" and len(words) == 3 and words[0] == b"TIMESPEC":
                    try:
                        timespec = int(words[1]) + int(words[2]) * 1e-9
                    except ValueError:
                        pass
                pos = end
            else:
                break
        if pos >= n:
            raise FormatError(fname, pos, f"file ends before the header's {field}")
        start = pos
        while pos < n and data[pos] in _DIGITS:
            pos += 1
        if pos == start:
            text = data[start:start + 12].split()[0] if data[start:start + 12].split() else b""
            raise FormatError(fname, start, f"the {field} must be a positive integer, got {text!r}")
        if pos < n and data[pos] not in _WHITESPACE and data[pos] != 35:
            raise FormatError(fname, pos, f"unexpected byte {data[pos:pos + 1]!r} after the "
                                          f"{field} {data[start:pos].decode()}")
        if pos - start > 10:
            raise FormatError(fname, start, f"the {field} has {pos - start} digits: too large")
        value = int(data[start:pos])
        if field == "maxval" and not 1 <= value <= 65535:
            raise FormatError(fname, start, f"maxval must be 1..65535, got {value}")
        if value == 0:
            raise FormatError(fname, start, f"the {field} must be at least 1, got 0")
        values.append(value)
    if pos >= n:
        raise FormatError(fname, pos, "file ends right after the header: no raster")
    if data[pos] not in _WHITESPACE:
        raise FormatError(fname, pos, "expected one whitespace character after maxval")
    return _Header(magic, values[0], values[1], values[2], pos + 1, timespec)


def _decode(data: bytes, fname: str, header: _Header | None = None) -> tuple[np.ndarray, _Header]:
    """Decode one PNM image from ``data``: ``(H, W)`` or ``(H, W, 3)``, uint8 or uint16."""
    h = _parse_header(data, fname) if header is None else header
    planes, raw = _MAGIC[h.magic]
    count = h.width * h.height * planes
    dtype = np.uint8 if h.maxval < 256 else np.uint16
    avail = len(data) - h.raster
    if raw:
        size = 1 if h.maxval < 256 else 2
        if count * size > avail:
            raise FormatError(fname, len(data),
                              f"raster truncated: the header ({h.width}x{h.height}, "
                              f"{planes} plane(s), maxval {h.maxval}) needs {count * size} bytes, "
                              f"the file has {avail}")
        samples = np.frombuffer(data, dtype=">u2" if size == 2 else np.uint8, count=count,
                                offset=h.raster).astype(dtype)
        if h.maxval not in (255, 65535):
            bad = np.flatnonzero(samples > h.maxval)
            if bad.size:
                raise FormatError(fname, h.raster + int(bad[0]) * size,
                                  f"sample {int(samples[bad[0]])} exceeds maxval {h.maxval}")
    else:
        # Each plain sample takes a digit and a separator (but the last): bound the allocation
        # by the file's size before trusting the header.
        if count > (avail + 1) // 2:
            raise FormatError(fname, len(data),
                              f"raster truncated: the header ({h.width}x{h.height}, "
                              f"{planes} plane(s)) needs {count} samples, the file can hold at "
                              f"most {(avail + 1) // 2}")
        from .._kernels import load

        buf = np.frombuffer(data, dtype=np.uint8)
        values, got, end, err = load("_pnm").parse_ascii(buf, h.raster, count, h.maxval)
        if err >= 0:
            raise FormatError(fname, int(err),
                              f"expected a sample 0..{h.maxval}, got {data[err:err + 12]!r}")
        if got < count:
            raise FormatError(fname, int(end),
                              f"raster truncated: {got} of {count} samples present")
        samples = values.astype(dtype)
    shape = (h.height, h.width) if planes == 1 else (h.height, h.width, 3)
    return samples.reshape(shape), h


def _files(func: str, fname: Any, suffixes: tuple[str, ...]) -> list[Path]:
    if not isinstance(fname, (str, os.PathLike)):
        raise TypeError(f"{func}: argument 'fname' must be a file name, got {describe(fname)}")
    name = os.fspath(fname)
    candidates = [name] if Path(name).suffix else [name + s for s in suffixes]
    for candidate in candidates:
        if glob.has_magic(candidate):
            matches = sorted(glob.glob(candidate))
            if matches:
                return [Path(m) for m in matches]
        elif Path(candidate).is_file():
            return [Path(candidate)]
    raise FileNotFoundError(f"{func}: no file matches {' or '.join(map(repr, candidates))}")


def _read(func: str, path: Path, planes: int) -> tuple[np.ndarray, _Header]:
    data = path.read_bytes()
    header = _parse_header(data, str(path))
    if _MAGIC[header.magic][0] != planes:
        other = "loadppm" if planes == 1 else "loadpgm"
        raise FormatError(str(path), 0, f"{func} reads {'P2/P5' if planes == 1 else 'P3/P6'} "
                          f"files; this is {header.magic.decode()}: use {other}")
    return _decode(data, str(path), header)


def _stack(func: str, images: list[np.ndarray], paths: list[Path]) -> np.ndarray:
    if len(images) == 1:
        return images[0]
    first = images[0]
    for im, p in zip(images, paths, strict=True):
        if im.shape != first.shape or im.dtype != first.dtype:
            raise ValueError(f"{func}: the matched files differ in size or depth: {paths[0]} is "
                             f"{first.shape} {first.dtype}, {p} is {im.shape} {im.dtype}")
    return np.stack(images, axis=-1)


def loadpgm(fname: str | os.PathLike, *, timestamp: bool = False) -> np.ndarray | PGMImage:
    """Read a PGM (greyscale) image file, plain (P2) or raw (P5).

    Parameters
    ----------
    fname : str or path
        File name; ``.pgm`` is appended when it has no extension. A glob pattern (``"seq*.pgm"``)
        that matches several files reads them all, in sorted order.
    timestamp : bool, default False
        Also return the time of a ``# TIMESPEC <sec> <nsec>`` header comment, as Release 2's
        second output did.

    Returns
    -------
    im : (H, W) or (H, W, K) ndarray
        uint8 when maxval < 256, else uint16 (sample values as stored, 0..maxval). Several files
        are stacked on a third axis, K the file index.
    t : float or (K,) ndarray
        Only with ``timestamp=True`` (a :class:`PGMImage` named tuple): seconds, NaN when absent.

    Raises
    ------
    FileNotFoundError
        If no file matches.
    mvt.io.FormatError
        If a file is not a well-formed PGM file (the message gives the byte offset).

    Examples
    --------
    >>> import mvt, tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> mvt.savepnm(os.path.join(d, "a.pgm"), np.array([[0, 128], [255, 7]], np.uint8))
    >>> mvt.loadpgm(os.path.join(d, "a"))
    array([[  0, 128],
           [255,   7]], dtype=uint8)
    """
    paths = _files("loadpgm", fname, (".pgm",))
    read = [_read("loadpgm", p, 1) for p in paths]
    im = _stack("loadpgm", [r[0] for r in read], paths)
    if not timestamp:
        return im
    times = [math.nan if r[1].timespec is None else r[1].timespec for r in read]
    return PGMImage(im, times[0] if len(times) == 1 else np.array(times))


def loadppm(fname: str | os.PathLike, n: int | None = None) -> np.ndarray:
    """Read a PPM (colour) image file, plain (P3) or raw (P6).

    Parameters
    ----------
    fname : str or path
        File name; when it has no extension ``.ppm`` then ``.pnm`` are tried. A glob pattern
        that matches several files reads them all, in sorted order.
    n : int, optional
        Read only the ``n``-th matching file (0-based).

    Returns
    -------
    (H, W, 3) or (H, W, 3, K) ndarray
        uint8 when maxval < 256, else uint16; several files stacked on a fourth axis.

    Raises
    ------
    FileNotFoundError, mvt.io.FormatError

    Examples
    --------
    >>> import mvt, tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "c.ppm")
    >>> mvt.savepnm(path, np.zeros((2, 3, 3), np.uint8))
    >>> mvt.loadppm(path).shape
    (2, 3, 3)
    """
    paths = _files("loadppm", fname, (".ppm", ".pnm"))
    if n is not None:
        from .._util import check_int

        n = check_int(n, "loadppm", "n", min=0, max=len(paths) - 1)
        paths = [paths[n]]
    images = [_read("loadppm", p, 3)[0] for p in paths]
    return _stack("loadppm", images, paths)


def _encode(im: np.ndarray) -> tuple[np.ndarray, int]:
    """The samples to write and their maxval, following CONVENTIONS section 3."""
    kind = im.dtype.kind
    if im.dtype == np.uint8:
        return im, 255
    if im.dtype == np.uint16:
        return im, 65535
    if kind == "b":
        return im.astype(np.uint8) * np.uint8(255), 255
    if kind == "f":
        if not np.all(np.isfinite(im)):
            raise ValueError("savepnm: argument 'im' contains NaN or infinite values")
        lo, hi = (float(im.min()), float(im.max())) if im.size else (0.0, 0.0)
        if lo < 0 or hi > 1:
            raise ValueError(f"savepnm: a float image must lie in [0, 1] (it is scaled by 255), "
                             f"got values in [{lo:g}, {hi:g}]; convert it to uint8 or uint16 "
                             "for another range")
        return np.round(im * 255).astype(np.uint8), 255
    lo, hi = int(im.min()), int(im.max())
    if lo < 0 or hi > 65535:
        raise ValueError(f"savepnm: integer samples must lie in 0..65535, got {lo}..{hi}")
    return (im.astype(np.uint8), 255) if hi <= 255 else (im.astype(np.uint16), 65535)


def savepnm(fname: str | os.PathLike, im: Any, comment: str | None = None) -> None:
    """Write an image as a raw PGM (P5, greyscale) or PPM (P6, colour) file.

    Parameters
    ----------
    fname : str or path
        File name, used as given.
    im : (H, W) or (H, W, 3) array_like
        uint8 and uint16 are written as they are (8- and 16-bit samples). A float image must lie
        in [0, 1] and is scaled by 255 to 8 bits; bool is written as 0/255; other integer types
        are written as 8-bit when they fit in 0..255, else as 16-bit when they fit in 0..65535.
    comment : str, optional
        Written into the header as ``#`` comment lines.

    Raises
    ------
    ValueError
        For a float image outside [0, 1], NaN, or integers outside 0..65535 (no silent clipping).

    Notes
    -----
    The file is written to a temporary file and renamed, so a failed write never destroys an
    existing file. Release 2 stretched every image with ``max <= 1`` from its min..max to 0..255
    (docs/differences-from-r2.md).

    Examples
    --------
    >>> import mvt, tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "r.pgm")
    >>> savepnm(path, np.array([[0.0, 0.5, 1.0]]), comment="a ramp")
    >>> mvt.loadpgm(path)
    array([[  0, 128, 255]], dtype=uint8)
    """
    if not isinstance(fname, (str, os.PathLike)):
        raise TypeError(f"savepnm: argument 'fname' must be a file name, got {describe(fname)}")
    im = check_image(im, "savepnm", "im", planes=3)
    if comment is not None and not isinstance(comment, str):
        raise TypeError(f"savepnm: argument 'comment' must be a string, got {describe(comment)}")
    samples, maxval = _encode(im)
    header = [b"P5" if im.ndim == 2 else b"P6"]
    if comment:
        header += [b"# " + line.encode("utf-8") for line in comment.replace("\r", "").split("\n")]
    header += [f"{im.shape[1]} {im.shape[0]}".encode(), str(maxval).encode()]
    raster = samples.astype(">u2" if maxval > 255 else np.uint8, copy=False)
    with atomic_write(fname) as f:
        f.write(b"\n".join(header) + b"\n")
        f.write(np.ascontiguousarray(raster).tobytes())
