"""Image file input/output and acquisition (manual chapter "Image file input/output").

Every reader raises :class:`FormatError` (a ``ValueError``) for a malformed file, naming the file
and the byte offset; every writer writes a temporary file and renames it.
"""

from ._format import FormatError, atomic_write
from .capture import Camera, YUVImage, firewire
from .filter import pnmfilt
from .inr import loadinr, saveinr
from .netcam import MJPEGStream, webcam
from .pnm import PGMImage, loadpgm, loadppm, savepnm
from .yuv import YUVFrame, YUVStream, yuv2rgb, yuv2rgb2, yuvopen, yuvread, yuvwrite

__all__ = ["Camera", "FormatError", "MJPEGStream", "PGMImage", "YUVFrame", "YUVImage",
           "YUVStream", "atomic_write", "firewire", "loadinr", "loadpgm", "loadppm", "pnmfilt",
           "saveinr", "savepnm", "webcam", "yuv2rgb", "yuv2rgb2", "yuvopen", "yuvread",
           "yuvwrite"]
