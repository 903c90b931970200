"""pnmfilt: pipe an image through an external PNM filter program (Netpbm, ImageMagick, ...).

References
----------
Machine Vision Toolbox Release 2 manual: pnmfilt.
Netpbm (https://netpbm.sourceforge.net): pnmrotate, pamflip, pnmscale and many more.
"""

from __future__ import annotations

import shlex
import subprocess
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._util import check_image, check_real, describe
from ._format import FormatError
from .pnm import _decode, _encode

__all__ = ["pnmfilt"]

_STDERR_SHOWN = 2000  # characters of the program's stderr quoted in an error


def _pnm_bytes(im: np.ndarray) -> bytes:
    """The image as a raw PGM (P5) or PPM (P6) file in memory, encoded as :func:`savepnm` does."""
    samples, maxval = _encode(im)
    magic = b"P5" if im.ndim == 2 else b"P6"
    header = magic + f"\n{im.shape[1]} {im.shape[0]}\n{maxval}\n".encode()
    raster = np.ascontiguousarray(samples.astype(">u2" if maxval > 255 else np.uint8, copy=False))
    return header + raster.tobytes()


_SPACE = b" \t\n\v\f\r"


def _decode_pbm(data: bytes, name: str) -> np.ndarray:
    """A PBM bitmap (P1 plain, P4 raw) as a bool image, True where the bitmap is white (0)."""
    pos, fields = 2, []
    n = len(data)
    while len(fields) < 2:
        while pos < n and (data[pos] in _SPACE or data[pos] == 35):
            if data[pos] == 35:  # a comment to the end of the line
                while pos < n and data[pos] not in b"\r\n":
                    pos += 1
            else:
                pos += 1
        start = pos
        while pos < n and 48 <= data[pos] <= 57 and pos - start <= 10:
            pos += 1
        if pos == start or pos - start > 10 or int(data[start:pos]) == 0:
            raise FormatError(name, start, f"the PBM {('width', 'height')[len(fields)]} must "
                                           f"be a positive integer, got {data[start:start + 12]!r}")
        fields.append(int(data[start:pos]))
    width, height = fields
    if pos >= n or data[pos] not in _SPACE:
        raise FormatError(name, pos, "expected whitespace after the PBM header")
    pos += 1
    if data[:2] == b"P4":
        stride = -(-width // 8)
        if stride * height > n - pos:
            raise FormatError(name, n, f"raster truncated: a {width}x{height} PBM needs "
                                       f"{stride * height} bytes, the output has {n - pos}")
        rows = np.frombuffer(data, np.uint8, stride * height, pos).reshape(height, stride)
        bits = np.unpackbits(rows, axis=1)[:, :width]
    else:
        if width * height > n - pos:
            raise FormatError(name, n, f"raster truncated: a {width}x{height} PBM needs "
                                       f"{width * height} samples")
        raw = np.frombuffer(data, np.uint8, offset=pos)
        digits = raw[(raw == 48) | (raw == 49)]  # separators (and comments) carry no 0/1 bits
        if digits.size < width * height:
            raise FormatError(name, n, f"raster truncated: {digits.size} of "
                                       f"{width * height} PBM samples")
        bits = (digits[:width * height] - 48).reshape(height, width)
    return bits == 0


def _decode_pam(data: bytes, name: str) -> np.ndarray:
    """A PAM image (P7), the output of the newer Netpbm ``pam*`` programs.

    GRAYSCALE and RGB tuples give uint8/uint16 images as PGM/PPM do; an alpha channel is
    dropped; BLACKANDWHITE (maxval 1) gives a bool image, True for white.
    """
    end = data.find(b"\nENDHDR\n", 0, 4096)
    if end < 0:
        raise FormatError(name, 0, "a PAM header must end with an ENDHDR line within 4096 "
                                   "bytes")
    fields: dict[bytes, bytes] = {}
    pos = 3
    for line in data[3:end].split(b"\n"):
        words = line.split(None, 1)
        if words and not words[0].startswith(b"#"):
            fields[words[0]] = words[1].strip() if len(words) > 1 else b""
        pos += len(line) + 1
    values = {}
    for key in (b"WIDTH", b"HEIGHT", b"DEPTH", b"MAXVAL"):
        text = fields.get(key, b"")
        if not text.isdigit() or len(text) > 10 or int(text) == 0:
            raise FormatError(name, 0, f"the PAM header's {key.decode()} must be a positive "
                                       f"integer, got {text[:12]!r}")
        values[key] = int(text)
    width, height, depth, maxval = (values[k] for k in (b"WIDTH", b"HEIGHT", b"DEPTH",
                                                          b"MAXVAL"))
    if maxval > 65535 or depth > 4:
        raise FormatError(name, 0, f"unsupported PAM: DEPTH {depth}, MAXVAL {maxval} (expected "
                                   "DEPTH 1 to 4, MAXVAL up to 65535)")
    start = end + len(b"\nENDHDR\n")
    size = 1 if maxval < 256 else 2
    count = width * height * depth
    if count * size > len(data) - start:
        raise FormatError(name, len(data), f"raster truncated: a {width}x{height}x{depth} PAM "
                                           f"needs {count * size} bytes, the output has "
                                           f"{len(data) - start}")
    samples = np.frombuffer(data, ">u2" if size == 2 else np.uint8, count, start)
    im = samples.astype(np.uint16 if size == 2 else np.uint8).reshape(height, width, depth)
    im = im[..., :3] if depth >= 3 else im[..., 0]
    if fields.get(b"TUPLTYPE", b"").startswith(b"BLACKANDWHITE") and maxval == 1:
        return im > 0
    return np.ascontiguousarray(im)


def _command(cmd: Any) -> list[str]:
    if isinstance(cmd, str):
        try:
            args = shlex.split(cmd)
        except ValueError as exc:
            raise ValueError(f"pnmfilt: argument 'cmd' cannot be split into words: {exc}") from None
    elif isinstance(cmd, Sequence) and not isinstance(cmd, bytes) and all(
            isinstance(a, str) for a in cmd):
        args = list(cmd)
    else:
        raise TypeError(f"pnmfilt: argument 'cmd' must be a command string or a list of strings, "
                        f"got {describe(cmd)}")
    if not args:
        raise ValueError("pnmfilt: argument 'cmd' is empty")
    return args


def pnmfilt(im: Any, cmd: str | Sequence[str], *, timeout: float = 30.0) -> np.ndarray:
    """Pipe an image through an external filter program that reads and writes PNM.

    The image is written in PGM (P5) or PPM (P6) format to the program's standard input, and
    its standard output, a PNM image, is read back. The program is run directly, without a
    shell, and nothing is written to disk.

    Parameters
    ----------
    im : (H, W) or (H, W, 3) array_like
        The image, encoded as :func:`savepnm` writes it: uint8 and uint16 as they are, a float
        image in [0, 1] scaled by 255 to 8 bits, bool as 0/255.
    cmd : str or list of str
        The program and its arguments, e.g. ``'pnmrotate 30'``. A string is split into words
        with :func:`shlex.split` (shell quoting rules, but no pipes, redirections or variables);
        a list is used as it is.
    timeout : float, default 30
        Seconds to wait for the program; it is killed after that.

    Returns
    -------
    (H2, W2) or (H2, W2, 3) ndarray
        The program's output image: a PGM or PPM (plain or raw) as uint8 when its maxval is
        below 256, else uint16; a PBM bitmap (e.g. from ``pgmtopbm``) as bool, True where
        the bitmap is white (PBM's 0), so that it shows as the intensity it stands for; a PAM
        image (from the ``pam*`` programs) likewise, an alpha channel dropped and a
        BLACKANDWHITE one as bool (True for white).

    Raises
    ------
    FileNotFoundError
        If the program is not installed.
    TimeoutError
        If it runs longer than ``timeout``.
    RuntimeError
        If it exits with a non-zero status; the message quotes its standard error.
    mvt.io.FormatError
        If its output is not a PBM, PGM, PPM or PAM image (the file name in the message is the
        command).

    Notes
    -----
    Release 2 wrote the image to a temporary file, ran ``cmd < in > out`` through the shell and
    returned the result as double; here there is no shell, no temporary file, and the result keeps
    the dtype of the PNM data.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: pnmfilt.

    Examples
    --------
    >>> import mvt, shutil
    >>> im = np.array([[1, 2, 3], [4, 5, 6]], np.uint8)
    >>> if shutil.which("pnmflip"):
    ...     out = mvt.pnmfilt(im, "pnmflip -lr")
    ... else:
    ...     out = im[:, ::-1]
    >>> out
    array([[3, 2, 1],
           [6, 5, 4]], dtype=uint8)
    """
    im = check_image(im, "pnmfilt", "im", planes=3)
    args = _command(cmd)
    timeout = check_real(timeout, "pnmfilt", "timeout", positive=True)
    data = _pnm_bytes(im)
    name = shlex.join(args)
    try:
        result = subprocess.run(args, input=data, capture_output=True, timeout=timeout,
                                check=False)
    except FileNotFoundError:
        raise FileNotFoundError(f"pnmfilt: program {args[0]!r} not found (is it installed and "
                                "on PATH? Netpbm's programs are in the 'netpbm' package)"
                                ) from None
    except PermissionError:
        raise PermissionError(f"pnmfilt: program {args[0]!r} cannot be executed") from None
    except subprocess.TimeoutExpired as exc:
        err = (exc.stderr or b"").decode("utf-8", "replace").strip()
        raise TimeoutError(f"pnmfilt: {name!r} did not finish within {timeout:g} s and was "
                           f"killed" + (f"; its stderr: {err[:_STDERR_SHOWN]}" if err else "")
                           ) from None
    err = result.stderr.decode("utf-8", "replace").strip()
    if result.returncode != 0:
        how = (f"was killed by signal {-result.returncode}" if result.returncode < 0
               else f"exited with status {result.returncode}")
        raise RuntimeError(f"pnmfilt: {name!r} {how}: "
                           + (err[:_STDERR_SHOWN] if err else "(nothing on stderr)"))
    if not result.stdout:
        raise FormatError(name, 0, "the program wrote nothing on its standard output"
                          + (f"; its stderr: {err[:_STDERR_SHOWN]}" if err else ""))
    if result.stdout[:2] in (b"P1", b"P4"):
        return _decode_pbm(result.stdout, name)
    if result.stdout[:3] == b"P7\n":
        return _decode_pam(result.stdout, name)
    return _decode(result.stdout, name)[0]
