"""Image file input/output and acquisition (manual chapter "Image file input/output").

Every reader raises :class:`FormatError` (a ``ValueError``) for a malformed file, naming the file
and the byte offset; every writer writes a temporary file and renames it.
"""

from ._format import FormatError, atomic_write
from .pnm import PGMImage, loadpgm, loadppm, savepnm

__all__ = ["FormatError", "PGMImage", "atomic_write", "loadpgm", "loadppm", "savepnm"]
