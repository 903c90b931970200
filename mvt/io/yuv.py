"""YUV4MPEG2 video streams and YUV colour: yuvopen, yuvread, yuvwrite, yuv2rgb, yuv2rgb2.

A YUV4MPEG2 stream (``.y4m``, written and read by mjpegtools, ffmpeg, mplayer and x264) is a
one-line text header, e.g. ``YUV4MPEG2 W640 H480 F25:1 Ip A1:1 C420jpeg``, then frames, each a
line ``FRAME`` (possibly with parameters) and the raw planes: Y (luma, H x W), then Cb (called U)
and Cr (called V) at the resolution the chroma tag ``C`` gives:

========================= ======================= =====================================
tag                       chroma planes           notes
========================= ======================= =====================================
``420jpeg`` (default)     ceil(H/2) x ceil(W/2)   chroma sited between the luma samples
``420mpeg2``, ``420paldv``, ``420``  same         other sitings of 4:2:0
``411``                   H x ceil(W/4)
``422``                   H x ceil(W/2)
``444``                   H x W
``mono``                  none                    luma only
``420p10``, ``mono16``...                         9- to 16-bit samples, 2 bytes little-endian
========================= ======================= =====================================

References
----------
Machine Vision Toolbox Release 2 manual: yuvopen, yuvread, yuv2rgb.
The YUV4MPEG2 format as documented by mjpegtools (``yuv4mpeg.h``) and the MultimediaWiki.
ITU-R BT.601-7, *Studio encoding parameters of digital television* (the colour equations).
"""

from __future__ import annotations

import functools
import os
import re
from collections.abc import Iterable, Iterator
from fractions import Fraction
from typing import IO, Any, NamedTuple

import numpy as np

from .._util import as_array, check_choice, check_int, describe, log
from ._format import FormatError, atomic_write

__all__ = ["YUVFrame", "YUVStream", "yuv2rgb", "yuv2rgb2", "yuvopen", "yuvread", "yuvwrite"]

_MAGIC = b"YUV4MPEG2"
_MAX_LINE = 4096  # a stream or frame header longer than this is not a header
_MAX_DIGITS = 6  # W and H below 10**6
_CHUNK = 1 << 20  # frame data is read in pieces of this size: memory follows what is there
_CHROMA = re.compile(r"^(?:(420jpeg|420mpeg2|420paldv|420|411|422|444|mono)"
                     r"|(420|422|444)p(\d{1,2})|mono(\d{1,2}))$")
# luma-to-chroma subsampling (rows, columns) of each chroma family
_SUBSAMPLING = {"420": (2, 2), "411": (1, 4), "422": (1, 2), "444": (1, 1), "mono": None}

# BT.601 luma weights; the colour-difference scales follow from them (Rec. 601, section 2.5).
_KR, _KB = 0.299, 0.114
_KG = 1.0 - _KR - _KB


class YUVFrame(NamedTuple):
    """One frame: the planes as stored, and the frame's header line.

    ``u`` is Cb and ``v`` is Cr, the order in which the file stores them; both are ``None`` for
    a ``mono`` stream.
    """

    y: np.ndarray
    u: np.ndarray | None
    v: np.ndarray | None
    hdr: str


def _chroma_info(tag: str) -> tuple[str, tuple[int, int] | None, int]:
    """``(family, subsampling, bits)`` of a chroma tag, or ValueError."""
    m = _CHROMA.match(tag)
    bits = int(m.group(3) or m.group(4) or 8) if m else 0
    if m is None or not 8 <= bits <= 16:
        raise ValueError(f"unsupported chroma tag {tag!r}: expected 420jpeg, 420mpeg2, 420paldv, "
                         "420, 411, 422, 444 or mono, or a bit depth 9..16 as in 420p10 or "
                         "mono16")
    name = m.group(1) or m.group(2) or "mono"
    family = name[:3] if name.startswith("420") else name
    return family, _SUBSAMPLING[family], bits


def _plane_shapes(height: int, width: int, sub: tuple[int, int] | None
                  ) -> tuple[tuple[int, int], tuple[int, int] | None]:
    if sub is None:
        return (height, width), None
    return (height, width), (-(-height // sub[0]), -(-width // sub[1]))


def _ratio(text: str) -> Fraction | None:
    num, colon, den = text.partition(":")
    if not colon or not num.isdigit() or not den.isdigit() or len(num) > 9 or len(den) > 9:
        raise ValueError(f"expected two integers n:d, got {text!r}")
    if int(den) == 0:
        if int(num) == 0:
            return None  # 0:0 means unknown
        raise ValueError(f"the denominator of {text!r} is zero")
    return Fraction(int(num), int(den))


class YUVStream:
    """An open YUV4MPEG2 stream, returned by :func:`yuvopen`.

    It is a context manager (closing the file) and an iterator of :class:`YUVFrame`; iterating
    to the end of the stream closes it too (then :meth:`read` keeps returning ``None``).

    Attributes
    ----------
    width, height : int
        Frame size in pixels (``w`` and ``h`` are the same, as in Release 2's handle).
    chroma : str
        The chroma tag (``'420jpeg'`` when the header has none, as the format specifies).
    bits : int
        Bits per sample (8, or 9..16 for the ``p10``-style tags).
    fps : fractions.Fraction or None
        Frame rate from the ``F`` field (``None`` when absent or ``0:0``).
    interlace : str or None
        ``'p'`` progressive, ``'t'`` top field first, ``'b'`` bottom first, ``'m'`` mixed.
    aspect : fractions.Fraction or None
        Pixel aspect ratio from the ``A`` field.
    color_range : str or None
        ``'limited'`` or ``'full'`` from an ``XCOLORRANGE=`` field (``None`` when absent: video
        is limited range unless it says otherwise); pass it to :func:`yuv2rgb`.
    params : list of str
        The header's ``X`` extension fields, without the ``X``.
    hdr : str
        The whole header line.
    frame : int
        How many frames have been read (or skipped) so far.
    """

    def __init__(self, file: IO[bytes], name: str, owns: bool):
        self._file = file
        self.name = name
        self._owns = owns
        self._pos = 0
        self.frame = 0
        self.closed = False
        self._ended = False
        line = self._line("the stream header")
        if line is None or not line.startswith(_MAGIC):
            raise FormatError(name, 0, f"not a YUV4MPEG2 stream: it starts with "
                                       f"{(line or b'')[:12]!r}, not {_MAGIC.decode()!r}")
        self.hdr = line.decode("latin-1")
        self._parse(line)
        self.y_shape, self.c_shape = _plane_shapes(self.height, self.width, self._sub)
        self._dtype = np.dtype(np.uint8) if self.bits == 8 else np.dtype("<u2")
        n = self.height * self.width + (0 if self.c_shape is None else
                                        2 * self.c_shape[0] * self.c_shape[1])
        self.frame_bytes = n * self._dtype.itemsize

    def _parse(self, line: bytes) -> None:
        fields: dict[str, str] = {}
        self.params: list[str] = []
        offset = len(_MAGIC)
        for token in line[len(_MAGIC):].split(b" "):
            if token:
                try:
                    text = token.decode("ascii")
                except UnicodeDecodeError:
                    raise FormatError(self.name, offset, f"header field {token[:20]!r} is not "
                                                         "ASCII") from None
                if text[0] == "X":
                    self.params.append(text[1:])
                else:
                    fields[text[0]] = text[1:]
                fields.setdefault("@" + text[0], str(offset))
            offset += len(token) + 1
        if line[len(_MAGIC):len(_MAGIC) + 1] not in (b" ", b""):
            raise FormatError(self.name, 0, f"not a YUV4MPEG2 stream: the magic is "
                                            f"{line[:12]!r}")

        def where(key: str) -> int:
            return int(fields.get("@" + key, "0"))

        for key, name in (("W", "width"), ("H", "height")):
            text = fields.get(key)
            if text is None:
                raise FormatError(self.name, len(line), f"the stream header has no {key} "
                                                        f"({name}) field")
            if not text.isdigit() or not text.isascii() or len(text) > _MAX_DIGITS \
                    or int(text) < 1:
                raise FormatError(self.name, where(key), f"the {name} must be a positive integer "
                                                         f"below 10**{_MAX_DIGITS}, got {text!r}")
            setattr(self, name, int(text))
        self.chroma = fields.get("C", "420jpeg")
        try:
            _, self._sub, self.bits = _chroma_info(self.chroma)
            self.fps = _ratio(fields["F"]) if "F" in fields else None
            self.aspect = _ratio(fields["A"]) if "A" in fields else None
        except ValueError as exc:
            key = "C" if "chroma" in str(exc) else ("F" if "F" in fields else "A")
            raise FormatError(self.name, where(key), f"in field {key}: {exc}") from None
        self.interlace = fields.get("I")
        if self.interlace is not None and self.interlace not in ("p", "t", "b", "m", "?"):
            raise FormatError(self.name, where("I"), f"the interlace field must be Ip, It, Ib or "
                                                     f"Im, got I{self.interlace!r}")
        self.color_range = None
        for p in self.params:
            if p.upper().startswith("COLORRANGE="):
                value = p.split("=", 1)[1].upper()
                self.color_range = {"FULL": "full", "LIMITED": "limited"}.get(value)

    @property
    def w(self) -> int:
        return self.width

    @property
    def h(self) -> int:
        return self.height

    def __repr__(self) -> str:
        state = "closed" if self.closed else f"{self.frame} frames read"
        return (f"<YUVStream {self.name!r} {self.width}x{self.height} C{self.chroma} "
                f"fps={self.fps} ({state})>")

    # -- reading ---------------------------------------------------------------------------

    def _line(self, what: str) -> bytes | None:
        """One header line without its newline; None at a clean end of stream."""
        start = self._pos
        line = self._file.readline(_MAX_LINE + 1)
        self._pos += len(line)
        if not line:
            return None
        if not line.endswith(b"\n"):
            if len(line) > _MAX_LINE:
                raise FormatError(self.name, start, f"{what} is longer than {_MAX_LINE} bytes "
                                                    "(no newline)")
            raise FormatError(self.name, self._pos, f"the stream ends inside {what} "
                                                    f"({line[:20]!r}...)")
        return line[:-1]

    def _exact(self, n: int, keep: bool) -> bytes:
        chunks = []
        got = 0
        while got < n:
            piece = self._file.read(min(n - got, _CHUNK))
            if not piece:
                break
            got += len(piece)
            if keep:
                chunks.append(piece)
        self._pos += got
        if got < n:
            raise FormatError(self.name, self._pos,
                              f"the stream stops in the middle of frame {self.frame}: "
                              f"{got} of its {n} data bytes are present")
        return b"".join(chunks)

    def _frame(self, keep: bool) -> YUVFrame | None:
        if self.closed:
            if self._ended:
                return None
            raise ValueError(f"yuvread: the stream {self.name!r} is closed")
        start = self._pos
        line = self._line(f"the header of frame {self.frame}")
        if line is None:
            self._ended = True
            return None
        if not (line == b"FRAME" or line.startswith(b"FRAME ")):
            raise FormatError(self.name, start, f"expected a FRAME header for frame {self.frame}, "
                                                f"got {line[:20]!r}")
        data = self._exact(self.frame_bytes, keep)
        self.frame += 1
        hdr = line.decode("latin-1")
        log.debug("yuvread: %s frame %d: %s", self.name, self.frame - 1, hdr)
        if not keep:
            return YUVFrame(np.empty((0, 0), np.uint8), None, None, hdr)
        samples = np.frombuffer(data, dtype=self._dtype)
        if self._dtype.itemsize > 1:
            samples = samples.astype(np.uint16)
            top = (1 << self.bits) - 1
            if self.bits < 16 and samples.size and int(samples.max()) > top:
                bad = int(np.argmax(samples > top))
                raise FormatError(self.name, self._pos - self.frame_bytes + 2 * bad,
                                  f"sample {int(samples[bad])} exceeds the {self.bits}-bit "
                                  f"range of chroma tag {self.chroma}")
        ny = self.height * self.width
        y = samples[:ny].reshape(self.y_shape)
        if self.c_shape is None:
            return YUVFrame(y, None, None, hdr)
        nc = self.c_shape[0] * self.c_shape[1]
        u = samples[ny:ny + nc].reshape(self.c_shape)
        v = samples[ny + nc:].reshape(self.c_shape)
        return YUVFrame(y, u, v, hdr)

    def read(self, skip: int = 0) -> YUVFrame | None:
        """The next frame after skipping ``skip`` frames; ``None`` at the end of the stream
        (see :func:`yuvread`)."""
        skip = check_int(skip, "yuvread", "skip", min=0)
        for _ in range(skip):
            if self._frame(keep=False) is None:
                return None
        return self._frame(keep=True)

    def close(self) -> None:
        """Close the stream (and its file, if :func:`yuvopen` opened it)."""
        if not self.closed and self._owns:
            self._file.close()
        self.closed = True

    def __enter__(self) -> YUVStream:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __iter__(self) -> Iterator[YUVFrame]:
        return self

    def __next__(self) -> YUVFrame:
        frame = self.read()
        if frame is None:
            self.close()  # the end: release the file even if the loop was not in a with block
            raise StopIteration
        return frame


def yuvopen(file: str | os.PathLike | IO[bytes]) -> YUVStream:
    """Open a YUV4MPEG2 stream for reading.

    Parameters
    ----------
    file : str, path or binary file object
        A file name, or an open binary stream (e.g. the stdout pipe of ``ffmpeg -f yuv4mpegpipe``),
        which the handle reads but does not close.

    Returns
    -------
    YUVStream
        The handle: ``width``, ``height`` (also ``w``, ``h``), ``chroma``, ``bits``, ``fps``,
        ``interlace``, ``aspect``, ``color_range``, ``params`` and the header line ``hdr``. Read
        frames with :func:`yuvread` or by iterating over it; use it in a ``with`` block to close
        it.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    mvt.io.FormatError
        If the header is not a YUV4MPEG2 header (wrong magic, no or non-numeric W/H, an
        unsupported chroma tag, a malformed F/A/I field, no newline within 4096 bytes).

    Notes
    -----
    Release 2 ignored the chroma tag and assumed 4:2:0; the tag is honoured here.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: yuvopen.

    Examples
    --------
    >>> import io, mvt
    >>> h = mvt.yuvopen(io.BytesIO(b"YUV4MPEG2 W4 H2 F25:1 C444\\n"))
    >>> h.width, h.height, h.chroma, h.fps
    (4, 2, '444', Fraction(25, 1))
    """
    if isinstance(file, (str, os.PathLike)):
        name = os.fspath(file)
        f = open(name, "rb")  # noqa: SIM115 -- the handle owns it and closes it
        owns = True
    elif hasattr(file, "readline") and hasattr(file, "read"):
        f = file
        name = str(getattr(file, "name", "<stream>"))
        owns = False
    else:
        raise TypeError(f"yuvopen: argument 'file' must be a file name or a binary file object, "
                        f"got {describe(file)}")
    try:
        stream = YUVStream(f, name, owns)
    except BaseException:
        if owns:
            f.close()
        raise
    log.info("yuvopen: %s: %s", name, stream.hdr)
    return stream


def yuvread(h: YUVStream, skip: int = 0) -> YUVFrame | None:
    """Read the next frame of a YUV4MPEG2 stream.

    Parameters
    ----------
    h : YUVStream
        A handle from :func:`yuvopen`.
    skip : int, default 0
        Frames to skip before the one returned.

    Returns
    -------
    YUVFrame or None
        A named tuple ``(y, u, v, hdr)``: ``y`` the ``(H, W)`` luma, ``u`` = Cb and ``v`` = Cr
        at the stream's chroma resolution (``(ceil(H/2), ceil(W/2))`` for 4:2:0; ``None`` for
        ``mono``), uint8 (uint16 for a 9- to 16-bit tag), and ``hdr`` the frame's header line.
        ``None`` at the end of the stream.

    Raises
    ------
    mvt.io.FormatError
        If a frame header is malformed or the stream stops inside a frame (the message gives the
        byte offset and how many bytes were present): a partial frame is never returned.

    Notes
    -----
    Release 2 read the file's Cb plane into ``v`` and Cr into ``u`` (its ``yuv2rgb`` swapped them
    back); here ``u`` is Cb and ``v`` is Cr, as the format and every other tool name them.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: yuvread.

    Examples
    --------
    >>> import io, mvt
    >>> data = b"YUV4MPEG2 W2 H2 C420jpeg\\nFRAME\\n" + bytes([1, 2, 3, 4, 100, 200])
    >>> with mvt.yuvopen(io.BytesIO(data)) as h:
    ...     y, u, v, hdr = mvt.yuvread(h)
    ...     end = mvt.yuvread(h)
    >>> y
    array([[1, 2],
           [3, 4]], dtype=uint8)
    >>> u, v, hdr, end
    (array([[100]], dtype=uint8), array([[200]], dtype=uint8), 'FRAME', None)
    """
    if not isinstance(h, YUVStream):
        raise TypeError(f"yuvread: argument 'h' must be a stream from yuvopen, got {describe(h)}")
    return h.read(skip)


# -- colour ---------------------------------------------------------------------------------

def _levels(color_range: str, bits: int) -> tuple[float, float, float, float, int]:
    """``(y0, yscale, c0, cscale, maxval)``: code = level0 + scale * signal."""
    top = (1 << bits) - 1
    s = float(1 << (bits - 8))
    if color_range == "limited":
        return 16 * s, 219 * s, 128 * s, 224 * s, top
    return 0.0, float(top), float(1 << (bits - 1)), float(top), top


def _factor(func: str, full: int, sub: int, axis: str) -> int:
    for f in (1, 2, 4):
        if -(-full // f) == sub:
            return f
    raise ValueError(f"{func}: the chroma planes have {sub} {axis}, which is not the luma's "
                     f"{full} divided by 1, 2 or 4 (rounded up)")


def _planes(func: str, y: Any, u: Any, v: Any, bits: int):
    if u is None and v is None and hasattr(y, "y") and hasattr(y, "u"):
        y, u, v = y.y, y.u, y.v  # a YUVFrame
    planes = []
    for name, p in (("y", y), ("u", u), ("v", v)):
        if p is None or isinstance(p, (str, bytes)):
            raise TypeError(f"{func}: argument {name!r} must be a 2-D array, got {describe(p)}")
        a = as_array(p, func, name)
        if a.dtype.kind not in "biuf":
            raise TypeError(f"{func}: argument {name!r} must be a real array, got {describe(a)}")
        if a.ndim != 2 or 0 in a.shape:
            raise ValueError(f"{func}: argument {name!r} must be a non-empty 2-D plane, "
                             f"got {describe(a)}")
        planes.append(a)
    y, u, v = planes
    if u.shape != v.shape:
        raise ValueError(f"{func}: 'u' and 'v' must have the same shape, got {u.shape} and "
                         f"{v.shape}")
    fy = _factor(func, y.shape[0], u.shape[0], "rows")
    fx = _factor(func, y.shape[1], u.shape[1], "columns")
    bits = check_int(bits, func, "bits", min=8, max=16)
    return y, u, v, fy, fx, bits


_R_CR = 2 * (1 - _KR)
_G_CB = 2 * _KB * (1 - _KB) / _KG
_G_CR = 2 * _KR * (1 - _KR) / _KG
_B_CB = 2 * (1 - _KB)


def _scaled(p: np.ndarray, zero: float, scale: float, gain: float, top: int) -> np.ndarray:
    """``gain * (p - zero) / scale`` in float64; a table look-up for unsigned integer samples
    (the same arithmetic on each of the ``top + 1`` codes, so the results are identical)."""
    if p.dtype.kind in "ub" and p.dtype.itemsize <= 2 and (p.size == 0 or int(p.max()) <= top):
        codes = (np.arange(top + 1, dtype=np.float64) - zero) / scale
        return (codes if gain == 1 else gain * codes)[p]
    signal = (p.astype(np.float64) - zero) / scale
    return signal if gain == 1 else gain * signal


def _codes(p: np.ndarray, top: int) -> bool:
    """Whether ``p`` holds unsigned codes of at most 16 bits, none above ``top``."""
    if p.dtype.kind not in "ub" or p.dtype.itemsize > 2:
        return False
    # every uint8 is <= 255: no pass over the plane (50 us of yuv2rgb2's 1024x1024 frame)
    return (p.dtype.itemsize == 1 and top >= 255) or int(p.max()) <= top


# the _colour.yuv_rgb kernel's time per output pixel, in ns, for run_bands (measured here at
# 1024x1024 4:2:0, one thread; 10-bit codes: 8-bit ones go to yuv_rgb8 on one thread)
_YUV_NS = 6.0


# The integer form of _colour.yuv_rgb8 for the two 8-bit level sets (``(y0, ys, c0, cs, top)``
# of _levels): ``[Ir, Fr, Br, Ib, Fb, Bb, Igu, Igv, Fgu, Fgv, Bg, kq, kc, w, P, k0]`` and the
# multiplier ``mh``, found by tools/yuv_int_form.py (integer feasibility over all 256 codes and
# 65536 pairs: each channel's ``I d + ((F d + B) >> 23)`` is ``floor(q c)``, and ``F d + B``
# lies within ``w`` of a multiple of 2**23 exactly where ``q c`` lies within 1e-6 of an
# integer). The tests compare it with _yuv_tables on every code and pair, every backend.
_YUV8_INT = {
    (16.0, 219.0, 128.0, 224.0, 255): ((117, -4110856, 306184191, 147, 2163875, 306184191, -29,
                                        -59, 3366794, -2907815, 306184191, 1, 18861, 0, 85, 277),
                                       57457),
    (0.0, 255.0, 128.0, 255.0, 255): ((1, 3372284, 4194303, 2, -1912603, 4194367, 0, -1,
                                       -2886829, 2397994, 4194367, 64, 14560, 128, 64, 227),
                                      65535),
}


@functools.lru_cache(maxsize=8)
def _yuv_tables(levels: tuple[float, float, float, float, int]) -> tuple[tuple[np.ndarray, ...],
                                                                      tuple[Any, ...]]:
    """The tables of the ``_colour`` kernels for one set of levels, made once (1 ms for 8-bit
    codes; 60 us a call before they were kept), read-only.

    The float terms of every code (luma, red, green Cb and Cr, blue), and for 8-bit codes
    ``(mh, kp, k_cr, k_pair, k_cb, tie)``: the integer form ``mh``, ``kp`` that
    ``_colour.yuv_rgb8`` takes, and, for the tests, what that form must give, from the float
    arithmetic: the chroma term ``K = kq m + kc`` of ``yuv_rgb8`` (its docstring says why its
    arithmetic is the float conversion) for each chroma code, red's from Cr, blue's from Cb,
    green's from the pair (index ``256 Cb + Cr``), and the pairs where some channel's ``q c``
    lies within 1e-6 of an integer, whose pixels the kernel takes from the float terms. ``q c``
    is ``q / 2 + q top r_cr (Cr - c0) / cs`` for red, ``q / 2 - (... g_cb (Cb - c0) + ... g_cr
    (Cr - c0))`` for green; ``m = floor(q c)``."""
    y0, ys, c0, cs, top = levels
    luma = (np.arange(top + 1, dtype=np.float64) - y0) / ys
    chroma = (np.arange(top + 1, dtype=np.float64) - c0) / cs
    tables = (luma, _R_CR * chroma, _G_CB * chroma, _G_CR * chroma, _B_CB * chroma)
    eight: tuple[Any, ...] = ()
    if top == 255:
        gain = Fraction(int(top), int(ys))            # the luma gain in lowest terms
        q = gain.denominator
        form, mh = _YUV8_INT[levels]
        kp = np.array(form, np.int32)
        kq, kc = int(kp[11]), int(kp[12])
        ar, agu, agv, ab = (q * top * g / cs for g in (_R_CR, _G_CB, _G_CR, _B_CB))
        half = q / 2
        d = np.arange(256, dtype=np.float64) - c0
        du, dv = d[:, None], d[None, :]

        def k_of(qc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            m = (qc + 32768.0).astype(np.int32).astype(np.float64) - 32768.0  # floor
            return kq * m.astype(np.int64) + kc, (qc - m) * (1.0 - (qc - m))

        k_cr, e_cr = k_of(ar * d + half)
        k_pair, e_pair = k_of(half - (agu * du + agv * dv))
        k_cb, e_cb = k_of(ab * d + half)
        # each (x - m) (1 - (x - m)) is <= 1/4: one under 1e-6 makes the product < 1e-6 / 16
        tie = ((e_cr[None, :] * e_pair) * e_cb[:, None] < 6.25e-8).astype(np.uint8)
        eight = (mh, kp, k_cr, k_pair.reshape(-1), k_cb, tie.reshape(-1))
    for t in tables + eight[1:]:
        t.flags.writeable = False
    return tables, eight


def _to_rgb_kernel(y: np.ndarray, u: np.ndarray, v: np.ndarray,
                   levels: tuple[float, float, float, float, int], bits: int, fy: int,
                   fx: int, backend: str | None = None) -> np.ndarray:
    """:func:`_to_rgb` for planes of codes (the usual case): one pass of a ``_colour`` kernel
    over the pixels. Above 8 bits ``yuv_rgb`` looks up each code's term in the tables that
    ``_scaled`` makes and does the NumPy code's arithmetic in its order; 8-bit codes go to
    ``yuv_rgb8``, integer arithmetic that gives the same results (tested on every (Y, Cb, Cr)
    code triple) and vectorises."""
    from .._kernels import load, run_bands

    tables, eight = _yuv_tables(levels)
    top = levels[4]
    code = np.uint8 if bits == 8 else np.uint16   # every code is <= top (checked by _codes)
    y, u, v = (np.ascontiguousarray(p, dtype=code) for p in (y, u, v))
    rows, cols = y.shape
    out = np.empty((rows, cols, 3), np.uint8 if bits == 8 else np.uint16)
    flat = out.reshape(rows, 3 * cols)
    kernels = load("_colour", backend)

    def body(k0: int, k1: int) -> None:  # chroma rows k0:k1, luma rows k0*fy:k1*fy
        r0, r1 = k0 * fy, min(k1 * fy, rows)
        if bits == 8:
            kernels.yuv_rgb8(y[r0:r1], u[k0:k1], v[k0:k1], *tables, eight[1], eight[0], fy,
                             fx, flat[r0:r1])
        else:
            kernels.yuv_rgb(y[r0:r1], u[k0:k1], v[k0:k1], *tables, fy, fx, float(top),
                            flat[r0:r1])

    if bits == 8:
        # one thread: two were slower at every size measured (wall time, medians of 40
        # alternating calls, load average 3.5 on 2 cores: 1024x1024 1.73 -> 6.3 ms, 2048x2048
        # 11.0 -> 15.5 ms; the best calls 1.60 -> 1.30 and 6.7 -> 8.7 ms): the kernel is about
        # as fast as the page faults of the fresh output, which threads do not share out
        body(0, u.shape[0])
    else:
        run_bands(body, u.shape[0], cols * fy, _YUV_NS)
    return out


def _to_rgb(y: np.ndarray, u: np.ndarray, v: np.ndarray, color_range: str, bits: int,
            fy: int = 1, fx: int = 1) -> np.ndarray:
    """BT.601 RGB of luma ``y`` and chroma ``u``, ``v``; each chroma sample covers ``fy x fx``
    luma samples (1 x 1 when ``y`` is already at the chroma resolution)."""
    y0, ys, c0, cs, top = _levels(color_range, bits)
    rows, cols = y.shape
    hc, wc = u.shape
    if _codes(y, top) and _codes(u, top) and _codes(v, top):
        return _to_rgb_kernel(y, u, v, (y0, ys, c0, cs, top), bits, fy, fx)
    luma = _scaled(y, y0, ys, 1.0, top)
    if (hc * fy, wc * fx) != (rows, cols):  # odd sizes: the last chroma block is partial
        luma = np.pad(luma, ((0, hc * fy - rows), (0, wc * fx - cols)), mode="edge")
    luma = luma.reshape(hc, fy, wc * fx)

    def term(p: np.ndarray, gain: float) -> np.ndarray:  # repeated along rows, broadcast down
        t = _scaled(p, c0, cs, gain, top)
        return (np.repeat(t, fx, axis=1) if fx > 1 else t)[:, None, :]

    out = np.empty((hc, fy, wc * fx, 3), np.uint8 if bits == 8 else np.uint16)
    plane = np.empty(luma.shape, np.float64)  # one contiguous channel at a time
    for channel, terms in enumerate((((v, _R_CR, 1),), ((u, _G_CB, -1), (v, _G_CR, -1)),
                                     ((u, _B_CB, 1),))):
        plane[...] = luma
        for p, gain, sign in terms:
            if sign > 0:
                plane += term(p, gain)
            else:
                plane -= term(p, gain)
        np.clip(plane, 0.0, 1.0, out=plane)
        plane *= top
        plane += 0.5
        np.floor(plane, out=plane)
        out[..., channel] = plane
    return np.ascontiguousarray(out.reshape(hc * fy, wc * fx, 3)[:rows, :cols])


def yuv2rgb(y: Any, u: Any = None, v: Any = None, *, color_range: str = "limited",
            bits: int = 8) -> np.ndarray:
    """Convert a YUV (Y'CbCr) frame to RGB at the chroma resolution (luma subsampled).

    Parameters
    ----------
    y : (H, W) array_like or YUVFrame
        Luma. A :class:`YUVFrame` from :func:`yuvread` may be passed alone.
    u, v : (h, w) array_like
        Cb and Cr, with ``h = ceil(H/fy)`` and ``w = ceil(W/fx)`` for subsampling factors
        ``fy, fx`` of 1, 2 or 4 (4:2:0, 4:2:2, 4:1:1, 4:4:4).
    color_range : {'limited', 'full'}, default 'limited'
        ``'limited'``: BT.601 studio levels (Y 16..235, Cb/Cr 16..240 at 8 bits), what video
        streams and cameras deliver; ``'full'``: JPEG levels (0..255).
    bits : int, default 8
        Bits per sample (10 for ``420p10`` streams); the levels scale by ``2**(bits-8)``.

    Returns
    -------
    (h, w, 3) ndarray
        RGB, uint8 (uint16 when ``bits > 8``), rounded and clipped to the valid range (colours
        outside the RGB gamut, which YUV can represent, are clipped).

    Raises
    ------
    TypeError, ValueError
        For non-numeric planes, planes that are not 2-D, or chroma sizes that do not fit the luma.

    Notes
    -----
    R = Y' + 1.402 Cr, G = Y' - 0.344136 Cb - 0.714136 Cr, B = Y' + 1.772 Cb (BT.601, with Y' in
    0..1 and Cb, Cr in -0.5..0.5 after removing the offsets). Luma is subsampled by taking every
    ``fy``-th row and ``fx``-th column from the first, as Release 2 did. Release 2 used the
    approximate coefficients 1.366, 0.700, 0.334, 1.732 with no level offsets.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: yuv2rgb. ITU-R BT.601-7.

    Examples
    --------
    >>> import mvt
    >>> y = np.full((2, 4), 235, np.uint8)        # white
    >>> u = v = np.full((1, 2), 128, np.uint8)    # no colour
    >>> mvt.yuv2rgb(y, u, v)[0, 0]
    array([255, 255, 255], dtype=uint8)
    >>> mvt.yuv2rgb(y, u, v).shape
    (1, 2, 3)
    """
    color_range = check_choice(color_range, ("limited", "full"), "yuv2rgb", "color_range")
    y, u, v, fy, fx, bits = _planes("yuv2rgb", y, u, v, bits)
    return _to_rgb(y[::fy, ::fx], u, v, color_range, bits)


def yuv2rgb2(y: Any, u: Any = None, v: Any = None, *, color_range: str = "limited",
             bits: int = 8) -> np.ndarray:
    """Convert a YUV (Y'CbCr) frame to RGB at full resolution (chroma replicated).

    The same conversion as :func:`yuv2rgb`, but each chroma sample is repeated over the
    ``fy x fx`` luma samples it covers (pixel replication), so the result is ``(H, W, 3)``.

    Parameters
    ----------
    y, u, v, color_range, bits
        As for :func:`yuv2rgb`.

    Returns
    -------
    (H, W, 3) ndarray
        RGB, uint8 (uint16 when ``bits > 8``).

    References
    ----------
    Machine Vision Toolbox Release 2 manual: yuv2rgb (the ``yuv2rgb2`` form).

    Examples
    --------
    >>> import mvt
    >>> y = np.array([[16, 235]], np.uint8)
    >>> u = v = np.array([[128]], np.uint8)
    >>> mvt.yuv2rgb2(y, u, v)[..., 0]
    array([[  0, 255]], dtype=uint8)
    """
    color_range = check_choice(color_range, ("limited", "full"), "yuv2rgb2", "color_range")
    y, u, v, fy, fx, bits = _planes("yuv2rgb2", y, u, v, bits)
    return _to_rgb(y, u, v, color_range, bits, fy, fx)


def _rgb2yuv(rgb: np.ndarray, sub: tuple[int, int] | None, bits: int = 8,
             color_range: str = "limited") -> tuple[np.ndarray, np.ndarray | None,
                                                    np.ndarray | None]:
    """BT.601 Y'CbCr of an RGB image (integers on ``bits``, or floats in 0..1), chroma averaged
    over each ``sub`` block (the inverse of :func:`yuv2rgb2`'s replication)."""
    if rgb.dtype.kind == "f":
        x = rgb.astype(np.float64)
    else:
        x = rgb.astype(np.float64) / (255.0 if rgb.dtype.itemsize == 1 else 65535.0)
    r, g, b = x[..., 0], x[..., 1], x[..., 2]
    luma = _KR * r + _KG * g + _KB * b
    cb = (b - luma) / (2 * (1 - _KB))
    cr = (r - luma) / (2 * (1 - _KR))
    y0, ys, c0, cs, top = _levels(color_range, bits)
    dtype = np.uint8 if bits == 8 else np.uint16

    def code(signal: np.ndarray, zero: float, scale: float) -> np.ndarray:
        return np.clip(np.floor(zero + scale * signal + 0.5), 0, top).astype(dtype)

    y = code(luma, y0, ys)
    if sub is None:
        return y, None, None
    fy, fx = sub
    rows, cols = luma.shape
    pad_r, pad_c = -rows % fy, -cols % fx
    out = []
    for c in (cb, cr):
        c = np.pad(c, ((0, pad_r), (0, pad_c)), mode="edge")
        c = c.reshape(c.shape[0] // fy, fy, c.shape[1] // fx, fx).mean(axis=(1, 3))
        out.append(code(c, c0, cs))
    return y, out[0], out[1]


# -- writing --------------------------------------------------------------------------------

def _fraction(value: Any, func: str, name: str) -> Fraction:
    if isinstance(value, tuple) and len(value) == 2:
        return Fraction(check_int(value[0], func, name, min=1), check_int(value[1], func, name,
                                                                          min=1))
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, Fraction,
                                                                     np.integer, np.floating)):
        raise TypeError(f"{func}: argument {name!r} must be a number or an (n, d) tuple, "
                        f"got {describe(value)}")
    if not np.isfinite(float(value)) or value <= 0:
        raise ValueError(f"{func}: argument {name!r} must be positive, got {value!r}")
    return Fraction(value).limit_denominator(1001)


def _frame_planes(frame: Any, index: int, sub: tuple[int, int] | None, bits: int,
                  levels: str) -> list[np.ndarray]:
    """The planes to write for one frame (an RGB image, a grey image, or (y, u, v))."""
    func = "yuvwrite"
    top = (1 << bits) - 1
    if isinstance(frame, tuple):
        parts = [p for p in frame[:3] if not isinstance(p, str)]
        if len(parts) != 3 and not (sub is None and len(parts) >= 1):
            raise ValueError(f"{func}: frame {index} must be (y, u, v), got {len(parts)} parts")
        planes = [as_array(p, func, f"frames[{index}]")
                  for p in (parts[:1] if sub is None else parts)]
        if sub is None and len(parts) == 3 and parts[1] is not None:
            raise ValueError(f"{func}: frame {index} has chroma planes, but the chroma is 'mono'")
        for p in planes:
            if p.ndim != 2 or p.dtype.kind not in "biu":
                raise ValueError(f"{func}: the planes of frame {index} must be 2-D integer "
                                 f"arrays, got {describe(p)}")
        if sub is not None:
            rows, cols = planes[0].shape
            want = (-(-rows // sub[0]), -(-cols // sub[1]))
            if planes[1].shape != want or planes[2].shape != want:
                raise ValueError(f"{func}: frame {index}: the chroma planes must be {want} for "
                                 f"{rows}x{cols} luma, got {planes[1].shape} and "
                                 f"{planes[2].shape}")
    else:
        im = as_array(frame, func, f"frames[{index}]")
        if im.dtype.kind not in "biuf":
            raise TypeError(f"{func}: frame {index} must be an image, got {describe(im)}")
        if im.ndim == 3 and im.shape[2] == 3:
            if im.dtype.kind == "f" and im.size and not (0 <= im.min() and im.max() <= 1):
                raise ValueError(f"{func}: a float RGB frame must lie in [0, 1] "
                                 f"(frame {index})")
            if im.dtype.kind in "iu" and im.dtype.itemsize > 2:
                raise ValueError(f"{func}: an RGB frame must be uint8, uint16 or float, got "
                                 f"{describe(im)} (frame {index})")
            planes = [p for p in _rgb2yuv(im, sub, bits, levels) if p is not None]
        elif im.ndim == 2:
            if im.dtype.kind not in "biu":
                raise ValueError(f"{func}: a 2-D frame is luma and must be integer, got "
                                 f"{describe(im)} (frame {index})")
            planes = [im]
            if sub is not None:  # grey: neutral chroma
                shape = (-(-im.shape[0] // sub[0]), -(-im.shape[1] // sub[1]))
                planes += [np.full(shape, 1 << (bits - 1), np.int64)] * 2
        else:
            raise ValueError(f"{func}: frame {index} must be (H, W, 3) RGB, (H, W) luma or a "
                             f"(y, u, v) tuple, got {describe(im)}")
    for p in planes:
        if p.size and (int(p.min()) < 0 or int(p.max()) > top):
            raise ValueError(f"{func}: the samples of frame {index} must lie in 0..{top} for "
                             f"{bits}-bit chroma tag, got {int(p.min())}..{int(p.max())}")
    return planes


def yuvwrite(file: str | os.PathLike | IO[bytes], frames: Iterable[Any], *,
             fps: float | tuple[int, int] | Fraction = 25, chroma: str = "420jpeg",
             interlace: str = "p", aspect: tuple[int, int] | None = (1, 1),
             color_range: str | None = None) -> int:
    """Write frames as a YUV4MPEG2 stream (the writer that pairs with :func:`yuvopen`).

    Parameters
    ----------
    file : str, path or binary file object
        A file name (written to a temporary file and renamed when complete) or an open binary
        stream, e.g. the stdin pipe of an encoder.
    frames : iterable
        The frames, all the same size. Each is a :class:`YUVFrame` or ``(y, u, v)`` tuple of
        integer planes at the chroma tag's resolution (stored as given; ``(y,)`` for ``mono``),
        an ``(H, W, 3)`` RGB image (uint8, or float in [0, 1]; converted with BT.601 at the
        ``color_range`` levels and chroma averaged over each block), or an ``(H, W)`` integer
        luma image (written with neutral chroma). A 4-D ``(N, H, W, 3)`` array is N RGB frames.
    fps : float, (n, d) tuple or Fraction, default 25
        Frame rate (the ``F`` field).
    chroma : str, default '420jpeg'
        Chroma tag (see the module documentation); ``'420p10'`` etc. write 16-bit samples.
    interlace : {'p', 't', 'b', 'm'}, default 'p'
        The ``I`` field.
    aspect : (n, d) tuple or None, default (1, 1)
        Pixel aspect ratio (the ``A`` field), omitted when None.
    color_range : {'limited', 'full'} or None
        Levels for RGB frames (default limited) and, when given, an ``XCOLORRANGE`` field.

    Returns
    -------
    int
        The number of frames written.

    Raises
    ------
    TypeError, ValueError
        For a bad argument or a frame of the wrong size, type or range (the frame is named).

    References
    ----------
    Machine Vision Toolbox Release 2 manual: yuvopen, yuvread (Release 2 had no writer).

    Examples
    --------
    >>> import io, mvt
    >>> buf = io.BytesIO()
    >>> mvt.yuvwrite(buf, [np.zeros((2, 2, 3), np.uint8)] * 3, fps=30)
    3
    >>> buf.getvalue()[:40]
    b'YUV4MPEG2 W2 H2 F30:1 Ip A1:1 C420jpeg\\nF'
    >>> [frame.y[0, 0] for frame in mvt.yuvopen(io.BytesIO(buf.getvalue()))]
    [np.uint8(16), np.uint8(16), np.uint8(16)]
    """
    func = "yuvwrite"
    if not isinstance(chroma, str):
        raise TypeError(f"{func}: argument 'chroma' must be a string, got {describe(chroma)}")
    try:
        _, sub, bits = _chroma_info(chroma)
    except ValueError as exc:
        raise ValueError(f"{func}: argument 'chroma': {exc}") from None
    rate = _fraction(fps, func, "fps")
    interlace = check_choice(interlace, ("p", "t", "b", "m"), func, "interlace")
    fields = ["YUV4MPEG2", None, None, f"F{rate.numerator}:{rate.denominator}", f"I{interlace}"]
    if aspect is not None:
        par = _fraction(aspect, func, "aspect")
        fields.append(f"A{par.numerator}:{par.denominator}")
    fields.append(f"C{chroma}")
    levels = "limited"
    if color_range is not None:
        levels = check_choice(color_range, ("limited", "full"), func, "color_range")
        fields.append(f"XCOLORRANGE={levels.upper()}")
    if isinstance(frames, np.ndarray) and frames.ndim not in (3, 4):
        raise ValueError(f"{func}: an array of frames must be (N, H, W) or (N, H, W, 3), "
                         f"got {describe(frames)}")
    if isinstance(frames, (str, bytes)) or not hasattr(frames, "__iter__"):
        raise TypeError(f"{func}: argument 'frames' must be an iterable of frames, "
                        f"got {describe(frames)}")
    dtype = np.dtype(np.uint8) if bits == 8 else np.dtype("<u2")

    def write(f: IO[bytes]) -> int:
        count = 0
        size = None
        for frame in frames:
            if hasattr(frame, "y") and hasattr(frame, "u") and hasattr(frame, "v"):
                frame = (frame.y, frame.u, frame.v)
            planes = _frame_planes(frame, count, sub, bits, levels)
            if size is None:
                size = planes[0].shape
                fields[1], fields[2] = f"W{size[1]}", f"H{size[0]}"
                f.write(" ".join(fields).encode("ascii") + b"\n")
            elif planes[0].shape != size:
                raise ValueError(f"{func}: frame {count} is {planes[0].shape[0]}x"
                                 f"{planes[0].shape[1]}, frame 0 was {size[0]}x{size[1]}")
            f.write(b"FRAME\n")
            for p in planes:
                f.write(np.ascontiguousarray(p, dtype=dtype).tobytes())
            count += 1
        if size is None:
            raise ValueError(f"{func}: no frames to write (a YUV4MPEG2 stream needs one to "
                             "know its size)")
        return count

    if isinstance(file, (str, os.PathLike)):
        with atomic_write(file) as f:
            return write(f)
    if hasattr(file, "write"):
        return write(file)
    raise TypeError(f"{func}: argument 'file' must be a file name or a binary file object, "
                    f"got {describe(file)}")
