"""Files, video and acquisition against OpenCV (and its FFmpeg), Pillow and netpbm.

- YUV4MPEG2: streams written by OpenCV's FFmpeg back end are read by yuvopen/yuvread, and
  streams written by yuvwrite are read by OpenCV; yuv2rgb/yuv2rgb2 against
  ``cv2.cvtColor(COLOR_YUV2RGB_I420)``.
- INRIMAGE: round trips of every dtype, and files laid out independently of mvt's writer.
- webcam: the images from a local HTTP server against Pillow decoding the same bytes.
- pnmfilt: netpbm's pamflip against the NumPy flip.
"""

from __future__ import annotations

import io
import shutil
import tempfile
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.io.yuv import _rgb2yuv
from mvt.validation.harness import Row, check, compare, no_equivalent

# OpenCV's YUV420 -> RGB works in 20-bit fixed point: its results are within one level of the
# exactly rounded BT.601 conversion.
_FIXED_POINT = 1.0


def _skipped(function: str, reference: str, why: str) -> Row:
    """A row that says plainly that a comparison could not run here (and why)."""
    return Row(function, reference, "(not run)", 0.0, 0.0, True, detail=f"skipped: {why}")


def _colour_images():
    for name in ("astronaut.ppm", "chelsea.ppm", "coffee.ppm"):
        rgb = mvt.loadppm(data_path(name))
        h, w = rgb.shape[0] // 2 * 2, rgb.shape[1] // 2 * 2  # I420 needs even sizes
        yield f"{name} ({h}x{w})", np.ascontiguousarray(rgb[:h, :w])


def _i420_planes(i420: np.ndarray, h: int, w: int):
    flat = i420.ravel()
    n, c = h * w, (h // 2) * (w // 2)
    return (flat[:n].reshape(h, w), flat[n:n + c].reshape(h // 2, w // 2),
            flat[n + c:].reshape(h // 2, w // 2))


@check
def yuv2rgb_vs_opencv():
    import cv2

    for name, rgb in _colour_images():
        h, w = rgb.shape[:2]
        i420 = cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV_I420)
        y, u, v = _i420_planes(i420, h, w)
        ref = cv2.cvtColor(i420, cv2.COLOR_YUV2RGB_I420)
        yield compare("yuv2rgb2", "cv2.cvtColor(COLOR_YUV2RGB_I420)", name,
                      mvt.yuv2rgb2(y, u, v), ref, _FIXED_POINT)
        yield compare("yuv2rgb", "cv2.cvtColor(COLOR_YUV2RGB_I420)[::2, ::2]", name,
                      mvt.yuv2rgb(y, u, v), ref[::2, ::2], _FIXED_POINT)
    rng = np.random.default_rng(5)
    y = rng.integers(0, 256, (64, 64), dtype=np.uint8)
    u, v = rng.integers(0, 256, (2, 32, 32), dtype=np.uint8)
    i420 = np.concatenate([y.ravel(), u.ravel(), v.ravel()]).reshape(96, 64)
    ref = cv2.cvtColor(i420, cv2.COLOR_YUV2RGB_I420)
    legal = (y >= 16)[..., None].repeat(3, axis=2)
    yield compare("yuv2rgb2", "cv2.cvtColor(COLOR_YUV2RGB_I420)", "random planes, Y >= 16",
                  np.where(legal, mvt.yuv2rgb2(y, u, v), 0), np.where(legal, ref, 0),
                  _FIXED_POINT)
    yield compare("yuv2rgb2", "cv2.cvtColor(COLOR_YUV2RGB_I420)", "random planes, Y < 16",
                  np.where(legal, 0, mvt.yuv2rgb2(y, u, v)), np.where(legal, 0, ref), 30,
                  intended_difference="OpenCV clamps Y - 16 at 0 before scaling, so luma below "
                  "the BT.601 black level (illegal in studio range) is treated as black; mvt "
                  "applies the BT.601 equation as written (as FFmpeg does)")


@check
def yuv_encoder_vs_opencv():
    import cv2

    for name, rgb in _colour_images():
        h, w = rgb.shape[:2]
        y, u, v = _i420_planes(cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV_I420), h, w)
        y1, u1, v1 = _rgb2yuv(rgb, (1, 1))  # per-pixel chroma
        yield compare("yuvwrite (RGB to Y)", "cv2.cvtColor(COLOR_RGB2YUV_I420)", name, y1, y,
                      _FIXED_POINT)
        yield compare("yuvwrite (RGB to Cb, Cr)", "cv2.cvtColor(COLOR_RGB2YUV_I420)",
                      f"{name}, top-left sample of each 2x2 block", np.stack([u1, v1])[:, ::2, ::2],
                      np.stack([u, v]), _FIXED_POINT)
        _, u2, v2 = _rgb2yuv(rgb, (2, 2))
        yield compare("yuvwrite (RGB to 4:2:0 chroma)", "cv2.cvtColor(COLOR_RGB2YUV_I420)", name,
                      np.stack([u2, v2]), np.stack([u, v]), 40,
                      intended_difference="OpenCV takes each 2x2 block's chroma from its "
                      "top-left pixel; mvt averages the block (the 4:2:0 chroma the format "
                      "describes, and the inverse of yuv2rgb2's replication)")


@check
def yuv4mpeg2_files_with_opencv_ffmpeg():
    import cv2

    with tempfile.TemporaryDirectory() as d:
        for name, rgb in _colour_images():
            h, w = rgb.shape[:2]
            # a stream written by OpenCV's FFmpeg back end (yuv4mpegpipe muxer) ...
            theirs = str(Path(d) / "opencv.y4m")
            level = cv2.utils.logging.getLogLevel()
            cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)  # FFmpeg's fourcc note
            try:
                writer = cv2.VideoWriter(theirs, cv2.CAP_FFMPEG, 0, 25, (w, h))
            finally:
                cv2.utils.logging.setLogLevel(level)
            if not writer.isOpened():
                yield _skipped("yuvopen/yuvread", "cv2.VideoWriter (FFmpeg yuv4mpegpipe)",
                               "this OpenCV has no FFmpeg back end")
                return
            for k in range(3):
                writer.write(np.ascontiguousarray(np.roll(rgb, 16 * k, axis=1)[..., ::-1]))
            writer.release()
            cap = cv2.VideoCapture(theirs)
            with mvt.yuvopen(theirs) as s:
                frames = list(s)
            yield compare("yuvopen/yuvread", "cv2.VideoWriter (FFmpeg yuv4mpegpipe)",
                          f"{name}: frame count and size", [len(frames), *frames[0].y.shape],
                          [3, h, w], 0)
            for k, frame in enumerate(frames):
                ok, bgr = cap.read()
                # FFmpeg's swscale converts in 15-bit fixed point: within 3 levels of BT.601
                yield compare("yuvread + yuv2rgb2", "cv2.VideoCapture (FFmpeg)",
                              f"{name}, OpenCV-written frame {k}", mvt.yuv2rgb2(frame),
                              bgr[..., ::-1] if ok else None, 3)
            cap.release()
            # ... and one written by mvt, read by OpenCV
            ours = str(Path(d) / "mvt.y4m")
            mvt.yuvwrite(ours, [rgb], fps=25)
            cap = cv2.VideoCapture(ours)
            ok, bgr = cap.read()
            cap.release()
            with mvt.yuvopen(ours) as s:
                frame = s.read()
            yield compare("yuvwrite", "cv2.VideoCapture (FFmpeg)", f"{name}, mvt-written frame",
                          mvt.yuv2rgb2(frame), bgr[..., ::-1] if ok else None, 3)


def _inr_by_hand(im: np.ndarray, kind: str, cpu: str, order: str) -> bytes:
    lines = [f"XDIM={im.shape[1]}", f"YDIM={im.shape[0]}", "ZDIM=1",
             f"VDIM={1 if im.ndim == 2 else im.shape[2]}", f"TYPE={kind}",
             f"PIXSIZE={im.dtype.itemsize * 8} bits", "SCALE=2**0", f"CPU={cpu}"]
    text = ("#INRIMAGE-4#{\n" + "".join(x + "\n" for x in lines)).encode()
    header = text + b"\n" * (256 - 4 - len(text)) + b"##}\n"
    return header + im.astype(im.dtype.newbyteorder(order)).tobytes()


@check
def inrimage_round_trips():
    grey = mvt.loadpgm(data_path("camera.pgm"))
    rgb = mvt.loadppm(data_path("chelsea.ppm"))
    cases = [("camera.pgm uint8 (512x512)", grey),
             ("camera.pgm as float32, non-square crop 300x200", grey[:300, :200] / np.float32(255)),
             ("camera.pgm as float64", grey / 255.0),
             ("camera.pgm x 257 uint16", grey.astype(np.uint16) * 257),
             ("camera.pgm - 128 int16", grey.astype(np.int16) - 128),
             ("chelsea.ppm RGB uint8 (VDIM=3)", rgb)]
    with tempfile.TemporaryDirectory() as d:
        for name, im in cases:
            path = Path(d) / "r.inr"
            mvt.saveinr(path, im)
            back = mvt.loadinr(path)
            yield compare("saveinr + loadinr", "the array written", name,
                          back if back.dtype == im.dtype else np.full(im.shape, np.nan), im, 0)
        kinds = {"u": "unsigned fixed", "i": "signed fixed", "f": "float"}
        for name, im in cases:
            for cpu, order in (("decm", "<"), ("sun", ">")):
                path = Path(d) / "h.inr"
                path.write_bytes(_inr_by_hand(im, kinds[im.dtype.kind], cpu, order))
                yield compare("loadinr", f"a file laid out by hand (CPU={cpu})", name,
                              mvt.loadinr(path), im, 0)


class _Camera(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    bodies: dict[str, tuple[str, bytes]] = {}

    def log_message(self, *args):
        pass

    def do_GET(self):  # noqa: N802 -- the http.server API
        ctype, body = self.bodies.get(self.path, ("text/plain", b""))
        self.send_response(200 if body else 404)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Connection", "close")
        self.end_headers()
        self.wfile.write(body)


@check
def webcam_vs_pillow():
    from PIL import Image

    def encode(im, fmt, **kw):
        buf = io.BytesIO()
        Image.fromarray(im).save(buf, format=fmt, **kw)
        return buf.getvalue()

    rgb = mvt.loadppm(data_path("astronaut.ppm"))
    grey = mvt.loadpgm(data_path("coins.pgm"))
    jpegs = [encode(np.roll(rgb, 40 * k, axis=0), "JPEG", quality=85) for k in range(3)]
    stills = {"/a.jpg": ("image/jpeg", jpegs[0]), "/a.png": ("image/png", encode(rgb, "PNG")),
              "/coins.png": ("image/png", encode(grey, "PNG")),
              "/coins.jpg": ("image/jpeg", encode(grey, "JPEG")),
              "/coins.pgm": ("image/x-portable-graymap", encode(grey, "PPM"))}
    boundary = b"mvtframe"
    mjpeg = b"".join(b"--" + boundary + b"\r\nContent-Type: image/jpeg\r\nContent-Length: "
                     + str(len(j)).encode() + b"\r\n\r\n" + j + b"\r\n" for j in jpegs)
    _Camera.bodies = dict(stills)
    _Camera.bodies["/video"] = (f"multipart/x-mixed-replace; boundary={boundary.decode()}",
                                mjpeg + b"--" + boundary + b"--\r\n")
    server = ThreadingHTTPServer(("127.0.0.1", 0), _Camera)
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    url = f"http://127.0.0.1:{server.server_address[1]}"
    try:
        for path, (_, body) in stills.items():
            yield compare("webcam", "PIL.Image.open on the same bytes", f"local HTTP {path}",
                          mvt.webcam(url + path, timeout=10),
                          np.asarray(Image.open(io.BytesIO(body))), 0)
        with mvt.webcam(url + "/video", stream=True) as frames:
            got = list(frames)
        yield compare("webcam (MJPEG)", "number of parts sent", "local HTTP /video", len(got),
                      len(jpegs), 0)
        for k, (im, body) in enumerate(zip(got, jpegs, strict=False)):
            yield compare("webcam (MJPEG)", "PIL.Image.open on the part's bytes",
                          f"local HTTP /video frame {k}", im,
                          np.asarray(Image.open(io.BytesIO(body))), 0)
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


@check
def pnmfilt_vs_numpy():
    if shutil.which("pamflip") is None:
        yield _skipped("pnmfilt", "netpbm pamflip", "netpbm is not installed")
        return
    grey = mvt.loadpgm(data_path("camera.pgm"))
    rgb = mvt.loadppm(data_path("coffee.ppm"))
    deep = grey.astype(np.uint16) * 257
    for name, im in (("camera.pgm", grey), ("coffee.ppm", rgb), ("camera.pgm x 257 uint16",
                                                                 deep)):
        yield compare("pnmfilt", "numpy flip (im[:, ::-1])", f"{name} through 'pamflip -lr'",
                      mvt.pnmfilt(im, "pamflip -lr"), im[:, ::-1], 0)
        yield compare("pnmfilt", "numpy rot90(im, -1)", f"{name} through 'pamflip -cw'",
                      mvt.pnmfilt(im, "pamflip -cw"), np.rot90(im, -1), 0)


@check
def io_without_equivalent():
    yield no_equivalent(
        "firewire", "frames come from an IEEE 1394 camera; the tests drive it with a simulated "
        "capture device", ["tests/test_io_firewire.py::test_rgb_grab_loop",
                           "tests/test_io_firewire.py::test_yuv_frames_are_422"])
    yield no_equivalent(
        "FormatError", "the exception every reader raises for a malformed file, with its byte "
        "offset", ["tests/test_pnm.py::test_malformed_files_raise_format_error_with_offset",
                   "tests/test_io_inr.py::test_malformed_files"])
