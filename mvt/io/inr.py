"""INRIMAGE-4 image files: loadinr, saveinr.

An INRIMAGE-4 file is a text header of 256 bytes (or a multiple of 256) followed by the raw
samples. The header starts with ``#INRIMAGE-4#{``, holds ``KEY=value`` lines and ends with the
line ``##}`` (the lines before it are padded with newlines to the block size)::

    #INRIMAGE-4#{
    XDIM=640          columns
    YDIM=480          rows
    ZDIM=1            planes (slices of a volume)
    VDIM=1            samples per pixel (interleaved, e.g. 3 for RGB)
    TYPE=float        float, unsigned fixed or signed fixed
    PIXSIZE=32 bits   bits per sample
    SCALE=2**0
    CPU=decm          byte order: decm, alpha, pc little-endian; sun, sgi, hp, ... big-endian

    ##}

The samples follow with the column index varying fastest, then the row, then the plane; the
``VDIM`` samples of one pixel are stored together.

References
----------
Machine Vision Toolbox Release 2 manual: loadinr, saveinr.
INRIA, "INRIMAGE-4 file format" (the header layout above, as read and written by ITK's
``itkINRImageIO`` and by CImg).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from .._util import check_image, describe, log
from ._format import FormatError, atomic_write

__all__ = ["loadinr", "saveinr"]

_MAGIC = b"#INRIMAGE-4#{"
_BLOCK = 256
_LITTLE = frozenset({"decm", "alpha", "pc", "x86", "intel", "i386", "x86_64"})
_BIG = frozenset({"sun", "sgi", "hp", "mips", "ppc", "powerpc", "sparc"})
_FIXED_BITS = (8, 16, 32, 64)
_FLOAT_BITS = (32, 64)
_MAX_DIGITS = 9  # dimensions below 10**9: bounded before any product is formed


def _inr_name(func: str, fname: Any) -> Path:
    if not isinstance(fname, (str, os.PathLike)):
        raise TypeError(f"{func}: argument 'fname' must be a file name, got {describe(fname)}")
    path = Path(os.fspath(fname))
    return path if path.suffix else path.with_name(path.name + ".inr")


def _parse_header(data: bytes, fname: str) -> tuple[dict[str, tuple[str, int]], int]:
    """Return the header's fields (``KEY -> (value, line offset)``) and the data offset."""
    if not data.startswith(_MAGIC):
        raise FormatError(fname, 0, f"not an INRIMAGE-4 file: it does not start with "
                                    f"{_MAGIC.decode()!r} (got {data[:len(_MAGIC)]!r})")
    nl = data.find(b"\n", 0, _BLOCK)
    if nl < 0:
        raise FormatError(fname, 0, "the first header line does not end within 256 bytes")
    if data[len(_MAGIC):nl].strip():
        raise FormatError(fname, len(_MAGIC), "unexpected text after '#INRIMAGE-4#{'")
    fields: dict[str, tuple[str, int]] = {}
    pos = nl + 1
    n = len(data)
    while True:
        if pos >= n:
            raise FormatError(fname, n, "the file ends inside the header (no '##}' line)")
        end = data.find(b"\n", pos, pos + _BLOCK)
        if end < 0:
            if data.find(b"\n", pos) < 0 and n - pos < _BLOCK:
                raise FormatError(fname, pos, "the file ends inside the header (no '##}' line)")
            raise FormatError(fname, pos, "a header line is longer than 256 bytes")
        line = data[pos:end]
        if line == b"##}":
            offset = end + 1
            if offset % _BLOCK:
                raise FormatError(fname, pos, f"the header ends at byte {offset}, which is not a "
                                              "multiple of 256 as INRIMAGE-4 requires")
            return fields, offset
        if line == b"#":
            # Release 2's saveinr: a bare '#' line, then zero bytes up to the 256-byte block.
            offset = -(-(end + 1) // _BLOCK) * _BLOCK
            pad = data[end + 1:offset]
            if len(pad) < offset - end - 1 or pad.strip(b"\0\n"):
                raise FormatError(fname, end + 1, "after the '#' line that ends a Release 2 "
                                                  "header, the block must be padded to 256 bytes")
            return fields, offset
        if not line.strip() or line.startswith(b"#"):
            pos = end + 1  # padding or a comment
            continue
        try:
            text = line.decode("ascii")
        except UnicodeDecodeError:
            raise FormatError(fname, pos, f"a header line is not ASCII text: {line[:40]!r}"
                              ) from None
        key, eq, value = text.partition("=")
        if not eq or not key.strip() or not key.strip().isidentifier():
            raise FormatError(fname, pos, f"expected a KEY=value header line, got {text[:40]!r}")
        fields[key.strip().upper()] = (value.strip(), pos)
        pos = end + 1


def _number(fields: dict[str, tuple[str, int]], key: str, default: int | None, fname: str,
            allowed: tuple[int, ...] | None = None) -> int:
    if key not in fields:
        if default is None:
            raise FormatError(fname, 0, f"the header has no {key}")
        return default
    text, at = fields[key]
    word = text.split()[0] if text.split() else ""
    if not word.isdigit() or not word.isascii():
        raise FormatError(fname, at, f"{key} must be a positive integer, got {text!r}")
    if len(word) > _MAX_DIGITS:
        raise FormatError(fname, at, f"{key}={text} is too large")
    value = int(word)
    if value < 1:
        raise FormatError(fname, at, f"{key} must be at least 1, got {value}")
    if allowed is not None and value not in allowed:
        raise FormatError(fname, at, f"{key} must be one of {', '.join(map(str, allowed))}, "
                                     f"got {value}")
    return value


def _sample_dtype(fields: dict[str, tuple[str, int]], fname: str) -> np.dtype:
    type_text, type_at = fields.get("TYPE", ("", 0))
    kind = " ".join(type_text.lower().split())
    if kind in ("float", "double"):
        bits = _number(fields, "PIXSIZE", 64 if kind == "double" else 32, fname, _FLOAT_BITS)
        code = "f"
    elif kind in ("unsigned fixed", "signed fixed"):
        bits = _number(fields, "PIXSIZE", None, fname, _FIXED_BITS)
        code = "u" if kind.startswith("unsigned") else "i"
    else:
        raise FormatError(fname, type_at, "TYPE must be 'float', 'unsigned fixed' or "
                                          f"'signed fixed', got {type_text!r}")
    if bits == 8:
        return np.dtype(f"{code}1")
    cpu_text, cpu_at = fields.get("CPU", ("", 0))
    cpu = cpu_text.lower()
    if cpu in _LITTLE:
        order = "<"
    elif cpu in _BIG:
        order = ">"
    else:
        raise FormatError(fname, cpu_at, f"CPU={cpu_text!r} does not name a byte order "
                                         f"(expected one of {', '.join(sorted(_LITTLE | _BIG))})")
    return np.dtype(f"{order}{code}{bits // 8}")


def _decode(data: bytes, fname: str) -> np.ndarray:
    """Decode an INRIMAGE-4 file held in ``data`` (the reader behind :func:`loadinr`)."""
    fields, offset = _parse_header(data, fname)
    cols = _number(fields, "XDIM", None, fname)
    rows = _number(fields, "YDIM", None, fname)
    planes = _number(fields, "ZDIM", 1, fname)
    vdim = _number(fields, "VDIM", 1, fname)
    dtype = _sample_dtype(fields, fname)
    count = cols * rows * planes * vdim
    need = count * dtype.itemsize
    have = len(data) - offset
    if need > have:
        raise FormatError(fname, len(data),
                          f"data truncated: the header ({cols}x{rows}, ZDIM={planes}, "
                          f"VDIM={vdim}, {dtype.itemsize * 8}-bit {fields['TYPE'][0]}) needs "
                          f"{need} bytes after the {offset}-byte header, the file has {have}")
    if need < have:
        log.info("loadinr: %s has %d bytes after the image data", fname, have - need)
    samples = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
    im = samples.reshape(planes, rows, cols, vdim).astype(dtype.newbyteorder("="))
    # (Z, Y, X, V) -> rows, columns, then samples per pixel, then planes (as loadppm stacks)
    im = np.moveaxis(im, 0, -1)
    if planes == 1:
        im = im[..., 0]
    if vdim == 1:
        im = im[:, :, 0] if planes == 1 else im[:, :, 0, :]
    return np.ascontiguousarray(im)


def loadinr(fname: str | os.PathLike) -> np.ndarray:
    """Read an INRIMAGE-4 image file.

    Parameters
    ----------
    fname : str or path
        File name; ``.inr`` is appended when it has no extension.

    Returns
    -------
    (H, W), (H, W, V), (H, W, Z) or (H, W, V, Z) ndarray
        ``H`` = YDIM rows, ``W`` = XDIM columns; ``V`` = VDIM samples per pixel and ``Z`` = ZDIM
        planes, each axis present only when larger than 1. The dtype is the file's:
        ``TYPE=float`` gives float32 or float64 (``PIXSIZE`` 32 or 64), ``unsigned fixed`` uint8 to
        uint64 and ``signed fixed`` int8 to int64, in the machine's byte order whatever ``CPU``
        the file was written on. ``SCALE`` is not applied (samples are returned as stored).

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    mvt.io.FormatError
        If it is not a well-formed INRIMAGE-4 file (bad magic, a header line that is not
        ``KEY=value``, missing or non-numeric XDIM/YDIM, an unknown TYPE, PIXSIZE or CPU, a header
        not ending on a 256-byte block, or fewer data bytes than the header describes).

    Notes
    -----
    Release 2 read only ``TYPE=float`` files written on a ``CPU=sun`` and crashed on the blank
    padding lines of the standard header; both are read here, and so are Release 2's own files,
    whose header ends with a bare ``#`` line and zero padding.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: loadinr.

    Examples
    --------
    >>> import mvt, tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "ramp")
    >>> mvt.saveinr(path, np.arange(6, dtype=np.float32).reshape(2, 3))
    >>> mvt.loadinr(path)
    array([[0., 1., 2.],
           [3., 4., 5.]], dtype=float32)
    """
    path = _inr_name("loadinr", fname)
    return _decode(path.read_bytes(), str(path))


def _header(im: np.ndarray, kind: str, bits: int, planes: int) -> bytes:
    lines = [
        "#INRIMAGE-4#{",
        f"XDIM={im.shape[1]}",
        f"YDIM={im.shape[0]}",
        "ZDIM=1",
        f"VDIM={planes}",
        f"TYPE={kind}",
        f"PIXSIZE={bits} bits",
        "SCALE=2**0",
        "CPU=sun",
    ]
    text = ("\n".join(lines) + "\n").encode("ascii")
    tail = b"##}\n"
    size = -(-(len(text) + len(tail)) // _BLOCK) * _BLOCK
    return text + b"\n" * (size - len(text) - len(tail)) + tail


def saveinr(fname: str | os.PathLike, im: Any) -> None:
    """Write an image as an INRIMAGE-4 file.

    Parameters
    ----------
    fname : str or path
        File name; ``.inr`` is appended when it has no extension.
    im : (H, W) or (H, W, V) array_like
        The image. XDIM is written as the number of columns ``W`` and YDIM as the number of rows
        ``H``; a third axis is written as VDIM samples per pixel (e.g. 3 for RGB; a single
        plane reads back as ``(H, W)``). float32 and
        float64 are written as ``TYPE=float`` (PIXSIZE 32 or 64), other floats as float32 when
        exact, else float64; unsigned integers as ``unsigned fixed``, signed integers as
        ``signed fixed``, bool as 8-bit ``unsigned fixed`` 0/1. Samples are big-endian
        (``CPU=sun``), as Release 2 wrote them.

    Raises
    ------
    TypeError
        If ``im`` is not a real numeric array.
    ValueError
        If it is not 2-D or 3-D.

    Notes
    -----
    The file is written to a temporary file and renamed, so a failed write never destroys an
    existing file. Release 2 wrote every image as float32 and swapped XDIM and YDIM, so its
    non-square images did not read back; :func:`loadinr` reads every file this writes back to
    the same array (bool comes back as uint8).

    References
    ----------
    Machine Vision Toolbox Release 2 manual: saveinr.

    Examples
    --------
    >>> import mvt, tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "tall.inr")
    >>> mvt.saveinr(path, np.zeros((4, 2), np.uint16))
    >>> im = mvt.loadinr(path)
    >>> im.shape, im.dtype
    ((4, 2), dtype('uint16'))
    >>> os.path.getsize(path)  # 256-byte header, 8 samples of 2 bytes
    272
    """
    path = _inr_name("saveinr", fname)
    im = check_image(im, "saveinr", "im")
    kind_code = im.dtype.kind
    if kind_code == "b":
        im = im.astype(np.uint8)
        kind_code = "u"
    if kind_code == "f":
        if im.dtype.itemsize not in (4, 8):
            wide = im.astype(np.float64)
            im = wide.astype(np.float32) if np.array_equal(
                wide.astype(np.float32), wide, equal_nan=True) else wide
        kind = "float"
    else:
        kind = "unsigned fixed" if kind_code == "u" else "signed fixed"
    planes = 1 if im.ndim == 2 else im.shape[2]
    big = im.astype(im.dtype.newbyteorder(">"), copy=False)
    with atomic_write(path) as f:
        f.write(_header(im, kind, im.dtype.itemsize * 8, planes))
        f.write(np.ascontiguousarray(big).tobytes())
