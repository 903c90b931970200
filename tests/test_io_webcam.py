"""webcam: stills and MJPEG streams from a real HTTP server on 127.0.0.1 (manual: webcam).

The server runs in a thread of the test process on an ephemeral port; no other network traffic.
"""

from __future__ import annotations

import io
import socket
import threading
import time
import zlib
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qs, urlsplit

import numpy as np
import pytest

import mvt
from mvt.io import FormatError, MJPEGStream

PIL = pytest.importorskip("PIL")
from PIL import Image  # noqa: E402

RNG = np.random.default_rng(3)
RGB = mvt.loadppm(mvt.data.path("astronaut.ppm"))[100:148, 200:264]  # 48 x 64
GREY = mvt.loadpgm(mvt.data.path("camera.pgm"))[:40, :30]
# a top-to-bottom ramp: row 0 dark, so a vertical flip (as Release 2 did) would show
RAMP = np.repeat(np.arange(0, 250, 10, dtype=np.uint8)[:, None], 8, axis=1)


def encode(im: np.ndarray, fmt: str, **kw) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(im).save(buf, format=fmt, **kw)
    return buf.getvalue()


def pnm_bytes(im: np.ndarray) -> bytes:
    h, w = im.shape[:2]
    return f"P5\n{w} {h}\n255\n".encode() + im.tobytes()


JPEGS = [encode(np.roll(RGB, 8 * k, axis=1), "JPEG", quality=90) for k in range(3)]
STILLS = {
    "/still.jpg": ("image/jpeg", JPEGS[0]),
    "/still.png": ("image/png", encode(RGB, "PNG")),
    "/grey.png": ("image/png", encode(GREY, "PNG")),
    "/ramp.png": ("image/png", encode(RAMP, "PNG")),
    "/deep.png": ("image/png", encode(np.array([[0, 300], [65535, 7]], np.uint16), "PNG")),
    "/grey.pgm": ("image/x-portable-graymap", pnm_bytes(GREY)),
    "/wrongtype.png": ("application/octet-stream", encode(RGB, "PNG")),
    "/page.html": ("text/html", b"<html><body>login required</body></html>"),
}


def png_claiming(width: int, height: int) -> bytes:
    """A PNG whose header claims width x height (with a valid CRC) but whose data is tiny."""
    data = bytearray(encode(np.zeros((2, 2), np.uint8), "PNG"))
    assert data[12:16] == b"IHDR"
    data[16:24] = width.to_bytes(4, "big") + height.to_bytes(4, "big")
    data[29:33] = zlib.crc32(bytes(data[12:29])).to_bytes(4, "big")
    return bytes(data)


class Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def log_message(self, *args):  # keep the test output clean
        pass

    def send_body(self, ctype: str, body: bytes, length: int | None = None) -> None:
        self.send_response(200)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body) if length is None else length))
        self.send_header("Connection", "close")
        self.end_headers()
        self.wfile.write(body)

    def multipart(self, parts: list[bytes], *, lengths: bool = True, cut: int | None = None,
                  boundary: str = "frame", close_marker: bool = True) -> None:
        self.send_response(200)
        self.send_header("Content-Type", f"multipart/x-mixed-replace; boundary={boundary}")
        self.send_header("Connection", "close")
        self.end_headers()
        out = b""
        for p in parts:
            out += f"--{boundary}\r\nContent-Type: image/jpeg\r\n".encode()
            if lengths:
                out += f"Content-Length: {len(p)}\r\n".encode()
            out += b"\r\n" + p + b"\r\n"
        if close_marker:
            out += f"--{boundary}--\r\n".encode()
        self.wfile.write(out if cut is None else out[:cut])

    def do_GET(self):  # noqa: N802 -- the http.server API
        url = urlsplit(self.path)
        query = parse_qs(url.query)
        path = url.path
        if path in STILLS:
            self.send_body(*STILLS[path])
        elif path == "/mjpeg":
            self.multipart(JPEGS[: int(query.get("n", ["3"])[0])])
        elif path == "/mjpeg-nolength":
            self.multipart(JPEGS, lengths=False, boundary="--myboundary")
        elif path == "/mjpeg-cut":
            self.multipart(JPEGS, cut=len(JPEGS[0]) + 200)
        elif path == "/mjpeg-bad":
            self.multipart([JPEGS[0], b"this is not a jpeg"])
        elif path == "/mjpeg-nomarker":
            self.multipart(JPEGS[:2], close_marker=False)
        elif path in ("/chunked", "/chunked-cut"):
            body = STILLS["/still.png"][1]
            self.send_response(200)
            self.send_header("Content-Type", "image/png")
            self.send_header("Transfer-Encoding", "chunked")
            self.send_header("Connection", "close")
            self.end_headers()
            out = b"".join(b"%x\r\n" % len(body[k:k + 500]) + body[k:k + 500] + b"\r\n"
                           for k in range(0, len(body), 500)) + b"0\r\n\r\n"
            self.wfile.write(out if path == "/chunked" else out[: len(out) // 2])
            self.close_connection = True
        elif path == "/mjpeg-stall":
            self.send_response(200)
            self.send_header("Content-Type", "multipart/x-mixed-replace; boundary=frame")
            self.end_headers()
            self.wfile.write(b"--frame\r\nContent-Length: %d\r\n\r\n" % len(JPEGS[0])
                             + JPEGS[0] + b"\r\n")
            self.wfile.flush()
            time.sleep(3)
        elif path == "/slow":
            time.sleep(3)
            self.send_body("image/png", STILLS["/still.png"][1])
        elif path == "/trickle":
            self.send_response(200)
            self.send_header("Content-Type", "image/png")
            self.send_header("Content-Length", "1000")
            self.end_headers()
            for _ in range(30):
                self.wfile.write(b"x")
                self.wfile.flush()
                time.sleep(0.1)
        elif path == "/truncated":
            body = STILLS["/still.png"][1]
            self.send_body("image/png", body[: len(body) // 2], length=len(body))
        elif path == "/bomb.png":
            size = int(query["size"][0])
            self.send_body("image/png", png_claiming(size, size))
        elif path == "/big":
            self.send_body("image/jpeg", JPEGS[0])
        elif path == "/error":
            self.send_error(500, "camera on fire")
        else:
            self.send_error(404, "no such camera")

    def handle_one_request(self):
        try:
            super().handle_one_request()
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up (the timeout tests)


@pytest.fixture(scope="module")
def server():
    srv = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    srv.daemon_threads = True
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{srv.server_address[1]}"
    srv.shutdown()
    srv.server_close()
    thread.join()


def pillow(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)))


# -- stills ------------------------------------------------------------------------------------

def test_png_still_is_exact_and_not_flipped(server):
    np.testing.assert_array_equal(mvt.webcam(server + "/still.png"), RGB)
    ramp = mvt.webcam(server + "/ramp.png")
    np.testing.assert_array_equal(ramp, RAMP)  # R2 returned RAMP[::-1]
    assert ramp[0, 0] < ramp[-1, 0]


def test_jpeg_still_decodes_as_pillow_does(server):
    im = mvt.webcam(server + "/still.jpg")
    assert im.dtype == np.uint8 and im.shape == RGB.shape
    np.testing.assert_array_equal(im, pillow(JPEGS[0]))
    assert np.abs(im.astype(int) - RGB).mean() < 4  # and it is the picture that was sent


def test_grey_and_deep_stills(server):
    grey = mvt.webcam(server + "/grey.png")
    assert grey.shape == GREY.shape and grey.dtype == np.uint8
    np.testing.assert_array_equal(grey, GREY)
    np.testing.assert_array_equal(mvt.webcam(server + "/grey.pgm"), GREY)
    deep = mvt.webcam(server + "/deep.png")
    assert deep.dtype == np.uint16
    np.testing.assert_array_equal(deep, [[0, 300], [65535, 7]])


def test_content_type_is_not_trusted(server):
    # the bytes decide, as for a camera that labels its PNGs wrongly
    np.testing.assert_array_equal(mvt.webcam(server + "/wrongtype.png"), RGB)


# -- MJPEG -------------------------------------------------------------------------------------

def test_mjpeg_stream_frames(server):
    with mvt.webcam(server + "/mjpeg", stream=True) as frames:
        assert isinstance(frames, MJPEGStream)
        got = list(frames)
    assert len(got) == 3 and frames.frame == 3
    for im, data in zip(got, JPEGS, strict=True):
        np.testing.assert_array_equal(im, pillow(data))


def test_mjpeg_first_frame_as_still(server):
    np.testing.assert_array_equal(mvt.webcam(server + "/mjpeg"), pillow(JPEGS[0]))


def test_mjpeg_without_content_length_and_dashed_boundary(server):
    with mvt.webcam(server + "/mjpeg-nolength", stream=True) as frames:
        got = [frames.read(), frames.read(), frames.read(), frames.read()]
    assert got[3] is None
    for im, data in zip(got[:3], JPEGS, strict=True):
        np.testing.assert_array_equal(im, pillow(data))


def test_mjpeg_without_close_marker_ends_cleanly(server):
    with mvt.webcam(server + "/mjpeg-nomarker", stream=True) as frames:
        assert len(list(frames)) == 2


def test_mjpeg_stream_stopping_mid_frame(server):
    with mvt.webcam(server + "/mjpeg-cut", stream=True) as frames:
        assert frames.read().shape == RGB.shape
        with pytest.raises(FormatError, match="stops inside frame 1") as info:
            frames.read()
    assert info.value.offset > len(JPEGS[0])


def test_mjpeg_part_that_is_not_an_image(server):
    with mvt.webcam(server + "/mjpeg-bad", stream=True) as frames:
        frames.read()
        with pytest.raises(FormatError, match="frame 1: the content is not a JPEG"):
            frames.read()


def test_stream_needs_mjpeg(server):
    with pytest.raises(FormatError, match="stream=True needs an MJPEG stream.*image/png"):
        mvt.webcam(server + "/still.png", stream=True)


# -- failures ----------------------------------------------------------------------------------

def test_http_404_and_500(server):
    with pytest.raises(ConnectionError, match="HTTP 404"):
        mvt.webcam(server + "/nothing-here.jpg")
    with pytest.raises(ConnectionError, match="HTTP 500"):
        mvt.webcam(server + "/error")


def test_slow_server_times_out(server):
    t0 = time.monotonic()
    with pytest.raises(TimeoutError, match="within 0.5 s"):
        mvt.webcam(server + "/slow", timeout=0.5)
    assert time.monotonic() - t0 < 2.5


def test_trickling_server_times_out_as_a_whole(server):
    # every byte arrives within the socket timeout, but the image never completes in time
    t0 = time.monotonic()
    with pytest.raises(TimeoutError, match="did not complete within 0.5 s"):
        mvt.webcam(server + "/trickle", timeout=0.5)
    assert time.monotonic() - t0 < 2.5


def test_truncated_body(server):
    n = len(STILLS["/still.png"][1])
    with pytest.raises(FormatError, match=f"truncated: {n // 2} of the {n} bytes") as info:
        mvt.webcam(server + "/truncated")
    assert info.value.offset == n // 2


def test_chunked_transfer(server):
    np.testing.assert_array_equal(mvt.webcam(server + "/chunked"), RGB)
    with pytest.raises(FormatError, match="truncated"):
        mvt.webcam(server + "/chunked-cut")


def test_stalled_mjpeg_stream_times_out_per_frame(server):
    with mvt.webcam(server + "/mjpeg-stall", stream=True, timeout=0.5) as frames:
        assert frames.read().shape == RGB.shape
        t0 = time.monotonic()
        with pytest.raises(TimeoutError, match="frame 1 did not arrive within 0.5 s"):
            frames.read()
        assert time.monotonic() - t0 < 2.5


def test_not_an_image_says_what_it_was(server):
    with pytest.raises(FormatError, match="not a JPEG, PNG.*text/html") as info:
        mvt.webcam(server + "/page.html")
    assert info.value.offset == 0


@pytest.mark.parametrize("size, match", [
    (60000, "claims too many pixels"),  # Pillow's own limit
    (9000, "claims 9000x9000 pixels, more than max_pixels"),
    (4000, "claims 4000x4000 pixels, more than [0-9]+ bytes of PNG can hold"),
])
def test_decompression_bomb_is_refused_before_decoding(server, size, match):
    with pytest.raises(FormatError, match=match):
        mvt.webcam(f"{server}/bomb.png?size={size}")


def test_max_bytes(server):
    with pytest.raises(FormatError, match="more than max_bytes=100"):
        mvt.webcam(server + "/big", max_bytes=100)
    with pytest.raises(FormatError, match="more than max_bytes=100"):
        mvt.webcam(server + "/mjpeg", max_bytes=100)


def test_connection_refused():
    with socket.socket() as s:  # a port that nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ConnectionError, match="cannot connect"):
        mvt.webcam(f"http://127.0.0.1:{port}/x.jpg", timeout=2)


@pytest.mark.parametrize("args, kw, exc, match", [
    ((42,), {}, TypeError, "argument 'url' must be a string"),
    (("file:///etc/passwd",), {}, ValueError, "http:// or https://"),
    (("http://",), {}, ValueError, "http:// or https://"),
    (("http://127.0.0.1/",), {"timeout": 0}, ValueError, "'timeout' must be > 0"),
    (("http://127.0.0.1/",), {"max_bytes": 0}, ValueError, "'max_bytes' must be >= 1"),
    (("http://127.0.0.1/",), {"headers": {"a": 1}}, TypeError, "'headers'"),
])
def test_argument_errors(args, kw, exc, match):
    with pytest.raises(exc, match="webcam: .*" + match):
        mvt.webcam(*args, **kw)


# -- the MJPEG parser on its own -----------------------------------------------------------------

def multipart_bytes(parts: list[bytes], boundary: bytes = b"b") -> bytes:
    return b"".join(b"--" + boundary + b"\r\nContent-Length: " + str(len(p)).encode()
                    + b"\r\n\r\n" + p + b"\r\n" for p in parts) + b"--" + boundary + b"--\r\n"


def test_parser_preamble_and_blank_lines():
    data = b"preamble text\r\n\r\n" + multipart_bytes(JPEGS[:2])
    frames = list(MJPEGStream(io.BytesIO(data), b"b", "<test>"))
    assert len(frames) == 2


@pytest.mark.parametrize("data, match", [
    (b"--b\r\nContent-Length: 12x\r\n\r\n", "bad Content-Length"),
    (b"--b\r\nContent-Length: 99999999999\r\n\r\n", "more than max_bytes"),
    (b"--b\r\nno colon here\r\n\r\n", "Name: value"),
    (b"--b\r\nContent-Length: 10\r\n", "stops in the headers"),
    (b"--b\r\n" + b"X-A: b\r\n" * 100, "more than 64 header lines"),
    (b"--b\r\n" + b"x" * 10000, "longer than 8192"),
    (b"x\r\n" * 30000, "no multipart boundary"),
    (b"--b\r\n\r\n" + JPEGS[0][:100], "stops inside frame 0"),
])
def test_parser_errors(data, match):
    with pytest.raises(FormatError, match=match):
        MJPEGStream(io.BytesIO(data), b"b", "<test>").read()
