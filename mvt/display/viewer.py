"""xv: show an image in an external viewer program, without waiting for it.

Module names differ from function names so that the star imports of __init__ cannot shadow a
submodule.

References
----------
Machine Vision Toolbox Release 2 manual: xv.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from typing import Any

from .._util import check_image, check_real, describe

__all__ = ["xv"]

#: Viewers tried in order when no command is given and ``MVT_VIEWER`` is not set.
VIEWERS = ("xv", "display", "eog", "feh", "xdg-open", "open")

# Run by a detached Python: start the viewer, wait for it to exit (and at least `linger`
# seconds, for launchers such as xdg-open that hand the file on and exit at once), then remove
# the file and its folder. Detached, it outlives the Python session that called xv, as Release
# 2's `(xv file; rm file) &` did.
_HELPER = """
import os, subprocess, sys, time
if hasattr(os, "fork") and os.fork():
    os._exit(0)  # the parent returns at once; the child carries on, adopted by init
linger, path, argv = float(sys.argv[1]), sys.argv[2], sys.argv[3:]
start = time.monotonic()
try:
    subprocess.run(argv + [path], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, check=False)
except OSError:
    pass
finally:
    time.sleep(max(0.0, start + linger - time.monotonic()))
    try:
        os.unlink(path)
        os.rmdir(os.path.dirname(path))
    except OSError:
        pass
"""


def _viewer(command: Any) -> list[str]:
    if command is None:
        command = os.environ.get("MVT_VIEWER") or None
    if command is None:
        for name in VIEWERS:
            if shutil.which(name):
                return [name]
        raise FileNotFoundError("xv: no image viewer found: install one of "
                                f"{', '.join(VIEWERS[:-1])}, or name one with the MVT_VIEWER "
                                "environment variable or the 'command' argument")
    if isinstance(command, str):
        args = shlex.split(command)
    elif isinstance(command, Sequence) and all(isinstance(a, str) for a in command):
        args = list(command)
    else:
        raise TypeError(f"xv: argument 'command' must be a command string or a list of strings, "
                        f"got {describe(command)}")
    if not args:
        raise ValueError("xv: argument 'command' is empty")
    if shutil.which(args[0]) is None:
        raise FileNotFoundError(f"xv: the image viewer {args[0]!r} is not installed (not found "
                                "on PATH)")
    return args


def xv(im: Any, command: str | Sequence[str] | None = None, *, linger: float = 10.0) -> None:
    """Show an image in an external viewer program, in the background.

    The image is written as a PGM or PPM file (as :func:`savepnm` writes it) to a new temporary
    folder and the viewer is started on it; ``xv`` returns at once. The file is removed when the
    viewer exits, but not before ``linger`` seconds have passed.

    Parameters
    ----------
    im : (H, W) or (H, W, 3) array_like
        The image: uint8/uint16 as they are, a float image in [0, 1], bool as 0/255.
    command : str or list of str, optional
        The viewer and its arguments; the file name is appended. A string is split with
        :func:`shlex.split`. Default: the ``MVT_VIEWER`` environment variable, else the first
        of ``xv``, ``display`` (ImageMagick), ``eog``, ``feh``, ``xdg-open`` found on PATH.
    linger : float, default 10
        Seconds the file is kept at least, for launchers (``xdg-open``) that pass the file to
        another program and exit before it has been read.

    Raises
    ------
    FileNotFoundError
        If no viewer is installed, or the one named is not.
    ValueError
        For an image ``savepnm`` cannot write (e.g. a float image outside [0, 1]).

    Notes
    -----
    Release 2 ran ``(xv file; rm file) &`` through the shell; the viewer is run here without a
    shell, and a detached helper removes the file, so it is removed even after Python exits.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: xv.

    Examples
    --------
    Not run here (it opens a window)::

        mvt.xv(mvt.loadpgm("camera"))
        mvt.xv(im, "display -resize 200%")

    >>> import mvt
    >>> mvt.xv(np.zeros((4, 4)), command=[])
    Traceback (most recent call last):
    ...
    ValueError: xv: argument 'command' is empty
    """
    from ..io import savepnm

    im = check_image(im, "xv", "im", planes=3)
    linger = check_real(linger, "xv", "linger", nonnegative=True)
    args = _viewer(command)
    folder = tempfile.mkdtemp(prefix="mvt-xv-")
    path = os.path.join(folder, "image.ppm" if im.ndim == 3 else "image.pgm")
    try:
        savepnm(path, im)
        helper = subprocess.Popen([sys.executable, "-c", _HELPER, repr(linger), path, *args],
                                  stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, start_new_session=True,
                                  close_fds=True)
        if hasattr(os, "fork"):
            helper.wait()  # it forks and exits at once: only the grandchild waits for the viewer
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
