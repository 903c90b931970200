"""What every mvt file reader and writer shares: FormatError and atomic writes."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

__all__ = ["FormatError", "atomic_write"]

# mkstemp makes files readable by their owner only; a saved image should get the usual mode.
_UMASK = os.umask(0)
os.umask(_UMASK)


class FormatError(ValueError):
    """A malformed or truncated file: names the file and the byte offset where it went wrong.

    Attributes
    ----------
    filename : str
        The file (or stream) being read.
    offset : int or None
        Byte offset from the start of the file of the problem.
    reason : str
        What was wrong there.

    Examples
    --------
    A PGM header whose maxval is 0: the 0 is the eighth byte of ``b"P5 2 2 0"``, offset 7.

    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "bad.pgm")
    >>> with open(path, "wb") as f:
    ...     _ = f.write(b"P5 2 2 0\\n")
    >>> try:
    ...     mvt.loadpgm(path)
    ... except mvt.FormatError as err:
    ...     print(err.offset, isinstance(err, ValueError), err.filename == path)
    7 True True
    """

    def __init__(self, filename: str | os.PathLike | None, offset: int | None, reason: str):
        self.filename = str(filename) if filename is not None else "<stream>"
        self.offset = offset
        self.reason = reason
        where = f" at byte offset {offset}" if offset is not None else ""
        super().__init__(f"{self.filename}{where}: {reason}")

    def __reduce__(self):  # keep pickling (multiprocessing, pytest-xdist) working
        return (type(self), (self.filename, self.offset, self.reason))


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike, mode: str = "wb") -> Iterator[IO]:
    """Open a temporary file beside ``path``; on success it replaces ``path`` in one step.

    A write that fails part way (an exception, a full disk) leaves any existing ``path`` as it
    was and removes the temporary file.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        try:
            os.chmod(tmp, path.stat().st_mode & 0o7777)
        except FileNotFoundError:
            os.chmod(tmp, 0o666 & ~_UMASK)
        with os.fdopen(fd, mode) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
