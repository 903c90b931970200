"""webcam: images from network cameras over HTTP(S): stills and MJPEG streams.

A network camera serves either a still image per request (JPEG, PNG or PNM) or a continuous
MJPEG stream: one HTTP response of type ``multipart/x-mixed-replace`` whose parts are JPEG
images, separated by a boundary line, each part with its own headers (usually a
``Content-Length``).

Everything the server sends is treated as untrusted input: the body and every part are bounded
in size, and an image is decoded only after its header shows that its pixels fit in the
memory the compressed data can justify.

References
----------
Machine Vision Toolbox Release 2 manual: webcam.
RFC 2046 section 5.1 (multipart bodies); RFC 9110 (HTTP semantics).
"""

from __future__ import annotations

import http.client
import io
import socket
import time
import urllib.error
import urllib.parse
import urllib.request
import warnings
from collections.abc import Iterator
from typing import IO, Any

import numpy as np

from .._util import check_int, check_real, describe, log
from ._format import FormatError

__all__ = ["MJPEGStream", "webcam"]

_FORMATS = ("JPEG", "PNG", "PPM", "GIF", "BMP")  # what Pillow may try; never EPS (ghostscript)
_CHUNK = 1 << 16
_MAX_LINE = 8192  # longest multipart boundary or header line accepted
_MAX_HEADERS = 64  # header lines in one part
_MAX_PREAMBLE = 1 << 16  # bytes before the first boundary
# No image format in use compresses pixels by more than this (deflate's limit is about 1032:1).
_MAX_RATIO = 4096
_USER_AGENT = "mvt (Machine Vision Toolbox for Python)"


def _decode_image(data: bytes, name: str, max_pixels: int) -> np.ndarray:
    """Decode a JPEG, PNG, PNM, GIF or BMP image held in ``data`` with Pillow.

    Returns ``(H, W)`` for grey images (uint8, uint16 for 16-bit PNG/PNM, bool for bilevel) and
    ``(H, W, 3)`` uint8 otherwise (palette, alpha and CMYK images are converted to RGB).
    """
    from PIL import Image

    buf = io.BytesIO(data)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. odd metadata: the pixels are what count
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            try:
                img = Image.open(buf, formats=_FORMATS)
            except Image.UnidentifiedImageError:
                raise FormatError(name, 0, f"the content is not a JPEG, PNG, PNM, GIF or BMP "
                                           f"image (it starts with {data[:16]!r})") from None
            width, height = img.size
            pixels = width * height
            if pixels > max_pixels:
                raise FormatError(name, 0, f"the image claims {width}x{height} pixels, more than "
                                           f"max_pixels={max_pixels}")
            if 3 * pixels > _MAX_RATIO * len(data) + (1 << 16):  # 3 bytes: RGB out
                raise FormatError(name, 0, f"the image claims {width}x{height} pixels, more than "
                                           f"{len(data)} bytes of {img.format} can hold")
            img.load()
            if img.mode in ("L", "RGB"):
                out = np.asarray(img)
            elif img.mode == "1":
                out = np.asarray(img.convert("L")) > 0
            elif img.mode.startswith("I;16") or img.mode == "I":
                out = np.asarray(img, dtype=np.int64)
                if out.size and (out.min() < 0 or out.max() > 65535):
                    raise FormatError(name, 0, f"{img.mode} samples outside 0..65535")
                out = out.astype(np.uint16)
            elif img.mode in ("LA", "La"):
                out = np.asarray(img.convert("L"))
            else:
                out = np.asarray(img.convert("RGB"))
    except FormatError:
        raise
    except (Image.DecompressionBombError, Image.DecompressionBombWarning) as exc:
        raise FormatError(name, 0, f"the image claims too many pixels ({exc})") from None
    except MemoryError:
        raise FormatError(name, 0, "the image is too large to decode") from None
    except Exception as exc:  # any failure inside the decoder means malformed data
        raise FormatError(name, min(buf.tell(), len(data)),
                          f"the image data is malformed or truncated "
                          f"({type(exc).__name__}: {exc})") from None
    if out.ndim not in (2, 3) or out.shape[0] * out.shape[1] != pixels:
        raise FormatError(name, len(data), "the decoder returned an incomplete image")
    return np.ascontiguousarray(out)


def _boundary(content_type: str) -> bytes | None:
    """The boundary parameter of a multipart Content-Type, or None."""
    for param in content_type.split(";")[1:]:
        key, _, value = param.strip().partition("=")
        if key.strip().lower() == "boundary":
            value = value.strip().strip('"')
            return value.encode("latin-1") if value else None
    return None


class MJPEGStream:
    """An open MJPEG (``multipart/x-mixed-replace``) stream, returned by
    ``webcam(url, stream=True)``.

    Iterating over it gives the frames as images until the server ends the stream; ``read()``
    gives the next frame or ``None`` at the end. It is a context manager that closes the
    connection.

    Attributes
    ----------
    url : str
        Where the stream comes from.
    frame : int
        How many frames have been read.
    """

    def __init__(self, fp: IO[bytes], boundary: bytes, url: str, *, timeout: float = 10.0,
                 max_bytes: int = 1 << 26, max_pixels: int = 1 << 26,
                 response: Any = None):
        self._fp = fp
        self._response = response
        self.url = url
        self.timeout = timeout
        self.max_bytes = max_bytes
        self.max_pixels = max_pixels
        self.frame = 0
        self.closed = False
        self._pos = 0
        self._at_part = False  # the boundary before the next part has been read already
        self._ended = False
        b = boundary
        self._delims = {b"--" + b} | ({b} if b.startswith(b"--") else set())
        self._deadline = 0.0

    def __repr__(self) -> str:
        return f"<MJPEGStream {self.url!r} ({self.frame} frames read)>"

    def _check_time(self) -> None:
        if time.monotonic() > self._deadline:
            raise TimeoutError(f"webcam: {self.url}: frame {self.frame} did not arrive within "
                               f"{self.timeout:g} s")

    def _readline(self) -> bytes:
        self._check_time()
        line = self._fp.readline(_MAX_LINE + 1)
        self._pos += len(line)
        if len(line) > _MAX_LINE:
            raise FormatError(self.url, self._pos - len(line),
                              f"a multipart line is longer than {_MAX_LINE} bytes")
        return line

    def _exact(self, n: int) -> bytes:
        chunks, got = [], 0
        while got < n:
            self._check_time()
            piece = self._fp.read(min(_CHUNK, n - got))
            if not piece:
                break
            chunks.append(piece)
            got += len(piece)
            self._pos += len(piece)
        if got < n:
            raise FormatError(self.url, self._pos, f"the stream stops inside frame {self.frame}: "
                                                   f"{got} of its {n} bytes arrived")
        return b"".join(chunks)

    def _to_boundary(self) -> bool:
        """Skip to the line after the next boundary; False at the end of the stream."""
        start = self._pos
        while True:
            line = self._readline()
            if not line:
                return False
            text = line.rstrip(b"\r\n")
            if text in self._delims:
                return True
            if any(text == d + b"--" for d in self._delims):
                return False
            if text.strip() and self._pos - start > _MAX_PREAMBLE:
                raise FormatError(self.url, start, "no multipart boundary line "
                                                   f"({min(self._delims)!r}) where a frame "
                                                   "should start")

    def _part(self) -> bytes | None:
        if self._ended:
            return None
        if not self._at_part and not self._to_boundary():
            self._ended = True
            return None
        self._at_part = False
        headers: dict[bytes, bytes] = {}
        for _ in range(_MAX_HEADERS):
            line = self._readline()
            if not line:
                raise FormatError(self.url, self._pos, f"the stream stops in the headers of "
                                                       f"frame {self.frame}")
            text = line.rstrip(b"\r\n")
            if not text:
                break
            key, colon, value = text.partition(b":")
            if not colon:
                raise FormatError(self.url, self._pos - len(line),
                                  f"expected a 'Name: value' part header, got {text[:40]!r}")
            headers[key.strip().lower()] = value.strip()
        else:
            raise FormatError(self.url, self._pos, f"more than {_MAX_HEADERS} header lines in "
                                                   f"frame {self.frame}")
        length = headers.get(b"content-length")
        if length is not None:
            if not length.isdigit() or len(length) > 12:
                raise FormatError(self.url, self._pos, f"bad Content-Length {length[:20]!r} in "
                                                       f"frame {self.frame}")
            n = int(length)
            if n > self.max_bytes:
                raise FormatError(self.url, self._pos, f"frame {self.frame} claims {n} bytes, "
                                                       f"more than max_bytes={self.max_bytes}")
            return self._exact(n)
        # No length: the part runs up to the CRLF before the next boundary line.
        lines, size = [], 0
        while True:
            line = self._fp.readline(_CHUNK)
            self._check_time()
            self._pos += len(line)
            if not line:
                raise FormatError(self.url, self._pos, f"the stream stops inside frame "
                                                       f"{self.frame} (no closing boundary)")
            text = line.rstrip(b"\r\n")
            if line.endswith(b"\n") and (text in self._delims
                                         or any(text == d + b"--" for d in self._delims)):
                self._at_part = text in self._delims
                self._ended = not self._at_part
                break
            lines.append(line)
            size += len(line)
            if size > self.max_bytes:
                raise FormatError(self.url, self._pos, f"frame {self.frame} is longer than "
                                                       f"max_bytes={self.max_bytes}")
        data = b"".join(lines)
        return data[:-2] if data.endswith(b"\r\n") else data.removesuffix(b"\n")

    def read(self) -> np.ndarray | None:
        """The next frame as an image, or ``None`` when the stream has ended."""
        if self.closed:
            raise ValueError(f"webcam: the stream {self.url!r} is closed")
        self._deadline = time.monotonic() + self.timeout
        start = self._pos
        try:
            data = self._part()
        except TimeoutError:
            raise TimeoutError(f"webcam: {self.url}: frame {self.frame} did not arrive within "
                               f"{self.timeout:g} s") from None
        except (http.client.HTTPException, ConnectionError) as exc:
            raise FormatError(self.url, self._pos, f"the connection failed inside frame "
                                                   f"{self.frame}: {type(exc).__name__}: {exc}"
                              ) from None
        if data is None:
            return None
        try:
            im = _decode_image(data, f"{self.url} frame {self.frame}", self.max_pixels)
        except FormatError as exc:
            raise FormatError(self.url, start + (exc.offset or 0),
                              f"frame {self.frame}: {exc.reason}") from None
        self.frame += 1
        return im

    def close(self) -> None:
        """Close the connection."""
        if not self.closed:
            for f in (self._response, self._fp):
                if f is not None:
                    f.close()
        self.closed = True

    def __enter__(self) -> MJPEGStream:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __iter__(self) -> Iterator[np.ndarray]:
        return self

    def __next__(self) -> np.ndarray:
        im = self.read()
        if im is None:
            raise StopIteration
        return im


def _read_body(resp: Any, url: str, timeout: float, max_bytes: int) -> bytes:
    length = resp.headers.get("Content-Length")
    expected = None
    if length is not None:
        if not length.strip().isdigit():
            raise FormatError(url, 0, f"bad Content-Length header {length[:20]!r}")
        expected = int(length)
        if expected > max_bytes:
            raise FormatError(url, 0, f"the response is {expected} bytes, more than "
                                      f"max_bytes={max_bytes}")
    deadline = time.monotonic() + timeout
    chunks, got = [], 0
    while True:
        try:
            piece = resp.read1(_CHUNK)
        except http.client.IncompleteRead as exc:
            got += len(exc.partial)
            raise FormatError(url, got, f"the body is truncated: the connection closed after "
                                        f"{got} bytes") from None
        if not piece:
            break
        chunks.append(piece)
        got += len(piece)
        if got > max_bytes:
            raise FormatError(url, got, f"the response is longer than max_bytes={max_bytes}")
        if time.monotonic() > deadline:
            raise TimeoutError(f"webcam: {url}: the response did not complete within "
                               f"{timeout:g} s ({got} bytes arrived)")
    if expected is not None and got < expected:
        raise FormatError(url, got, f"the body is truncated: {got} of the {expected} bytes of "
                                    "Content-Length arrived")
    return b"".join(chunks)


def webcam(url: str, timeout: float = 10.0, *, stream: bool = False,
           max_bytes: int = 1 << 26, max_pixels: int = 1 << 26,
           headers: dict[str, str] | None = None) -> np.ndarray | MJPEGStream:
    """Read an image from a network (web) camera over HTTP or HTTPS.

    Parameters
    ----------
    url : str
        ``http://`` or ``https://`` URL of a still image (JPEG, PNG, PNM, GIF or BMP) or of an
        MJPEG stream (``multipart/x-mixed-replace``). Camera controls go in the query string, as
        the camera documents them.
    timeout : float, default 10
        Seconds: for connecting, for any pause in the data, and for the whole image (or each
        frame of a stream).
    stream : bool, default False
        False: return one image (for an MJPEG URL, its first frame). True: return an
        :class:`MJPEGStream`, an iterator of frames (the URL must serve MJPEG).
    max_bytes : int, default 64 MiB
        Largest response (or stream part) accepted.
    max_pixels : int, default 2**26
        Largest image accepted, checked from its header before it is decoded.
    headers : dict, optional
        Extra HTTP request headers (e.g. ``Authorization``).

    Returns
    -------
    ndarray or MJPEGStream
        The image: ``(H, W, 3)`` uint8 RGB for colour images, ``(H, W)`` uint8 (uint16 for
        16-bit PNG or PNM) for grey ones, rows top to bottom as the camera sends them.

    Raises
    ------
    TimeoutError
        If the camera does not answer, or the data stops, within ``timeout``.
    ConnectionError
        If the connection fails or the server answers with an HTTP error (the message gives the
        status, e.g. ``HTTP 404 Not Found``).
    mvt.io.FormatError
        If the body is truncated (fewer bytes than its ``Content-Length``), too large, or not
        an image that decodes; for a stream, a malformed part. The offset is in the body.

    Notes
    -----
    Release 2 returned the image flipped upside down (its rows reversed); here row 0 is the top
    of the picture, as for every other image.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: webcam.

    Examples
    --------
    A camera on the local network (not run here)::

        im = mvt.webcam("http://10.0.0.80/-wvhttp-01-/GetStill")
        with mvt.webcam("http://10.0.0.80/video.mjpg", stream=True) as frames:
            for im in frames:
                ...

    >>> import mvt
    >>> mvt.webcam("ftp://example.com/a.jpg")
    Traceback (most recent call last):
    ...
    ValueError: webcam: argument 'url' must be an http:// or https:// URL, got 'ftp://example.com/a.jpg'
    """
    if not isinstance(url, str):
        raise TypeError(f"webcam: argument 'url' must be a string, got {describe(url)}")
    parts = urllib.parse.urlsplit(url)
    if parts.scheme.lower() not in ("http", "https") or not parts.netloc:
        raise ValueError(f"webcam: argument 'url' must be an http:// or https:// URL, got {url!r}")
    timeout = check_real(timeout, "webcam", "timeout", positive=True)
    max_bytes = check_int(max_bytes, "webcam", "max_bytes", min=1)
    max_pixels = check_int(max_pixels, "webcam", "max_pixels", min=1)
    if headers is not None and not (isinstance(headers, dict) and all(
            isinstance(k, str) and isinstance(v, str) for k, v in headers.items())):
        raise TypeError(f"webcam: argument 'headers' must be a dict of strings, "
                        f"got {describe(headers)}")
    request = urllib.request.Request(url, headers={"User-Agent": _USER_AGENT, **(headers or {})})
    try:
        resp = urllib.request.urlopen(request, timeout=timeout)  # noqa: S310 -- scheme checked
    except urllib.error.HTTPError as exc:
        exc.close()
        raise ConnectionError(f"webcam: {url}: the server answered HTTP {exc.code} {exc.reason}"
                              ) from None
    except urllib.error.URLError as exc:
        if isinstance(exc.reason, (socket.timeout, TimeoutError)):
            raise TimeoutError(f"webcam: {url}: no answer within {timeout:g} s") from None
        raise ConnectionError(f"webcam: {url}: cannot connect: {exc.reason}") from None
    except TimeoutError:
        raise TimeoutError(f"webcam: {url}: no answer within {timeout:g} s") from None
    except (http.client.HTTPException, OSError) as exc:
        raise ConnectionError(f"webcam: {url}: the connection failed: "
                              f"{type(exc).__name__}: {exc}") from None
    content_type = resp.headers.get("Content-Type", "")
    log.info("webcam: %s: HTTP %s, %s", url, resp.status, content_type)
    if content_type.lower().startswith("multipart/"):
        boundary = _boundary(content_type)
        if boundary is None:
            resp.close()
            raise FormatError(url, 0, f"a multipart response without a boundary: "
                                      f"{content_type!r}")
        frames = MJPEGStream(resp, boundary, url, timeout=timeout, max_bytes=max_bytes,
                             max_pixels=max_pixels)
        if stream:
            return frames
        with frames:
            im = frames.read()
        if im is None:
            raise FormatError(url, frames._pos, "the MJPEG stream ended before its first frame")
        return im
    try:
        if stream:
            raise FormatError(url, 0, f"stream=True needs an MJPEG stream "
                                      f"(multipart/x-mixed-replace), the server sent "
                                      f"{content_type or 'no Content-Type'!r}")
        try:
            data = _read_body(resp, url, timeout, max_bytes)
        except TimeoutError as exc:
            if isinstance(exc, TimeoutError) and str(exc).startswith("webcam:"):
                raise
            raise TimeoutError(f"webcam: {url}: the data stopped for {timeout:g} s") from None
        except (http.client.HTTPException, ConnectionError) as exc:
            raise FormatError(url, None, f"the connection failed while reading the body: "
                                         f"{type(exc).__name__}: {exc}") from None
    finally:
        resp.close()
    try:
        return _decode_image(data, url, max_pixels)
    except FormatError as exc:
        if exc.offset == 0 and "not a JPEG" in exc.reason:
            raise FormatError(url, 0, f"{exc.reason}; the server said Content-Type "
                                      f"{content_type or '(none)'!r}") from None
        raise
