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
        The program's output image (a PGM or PPM, plain or raw), uint8 when its maxval is below
        256, else uint16.

    Raises
    ------
    FileNotFoundError
        If the program is not installed.
    TimeoutError
        If it runs longer than ``timeout``.
    RuntimeError
        If it exits with a non-zero status; the message quotes its standard error.
    mvt.io.FormatError
        If its output is not a PGM or PPM image (the file name in the message is the command).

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
    return _decode(result.stdout, name)[0]
