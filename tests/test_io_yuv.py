"""yuvopen / yuvread / yuvwrite / yuv2rgb / yuv2rgb2: YUV4MPEG2 streams (manual: yuvopen,
yuvread, yuv2rgb)."""

from __future__ import annotations

import functools
import io
import os
import threading

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mvt
from mvt.io import FormatError, YUVFrame

# chroma plane size for a luma of H x W, written out per tag (not taken from mvt)
CHROMA_SHAPE = {
    "420jpeg": lambda h, w: ((h + 1) // 2, (w + 1) // 2),
    "420mpeg2": lambda h, w: ((h + 1) // 2, (w + 1) // 2),
    "420paldv": lambda h, w: ((h + 1) // 2, (w + 1) // 2),
    "420": lambda h, w: ((h + 1) // 2, (w + 1) // 2),
    "411": lambda h, w: (h, (w + 3) // 4),
    "422": lambda h, w: (h, (w + 1) // 2),
    "444": lambda h, w: (h, w),
    "mono": None,
}


def stream(header: bytes, *frames: bytes) -> io.BytesIO:
    return io.BytesIO(header + b"\n" + b"".join(b"FRAME\n" + f for f in frames))


# -- reading -----------------------------------------------------------------------------------

@pytest.mark.parametrize("tag", sorted(CHROMA_SHAPE))
def test_chroma_tags_are_honoured(tag):
    h, w = 3, 5
    y = bytes(range(1, h * w + 1))
    shape = CHROMA_SHAPE[tag]
    if shape is None:
        body = y
    else:
        n = shape(h, w)[0] * shape(h, w)[1]
        body = y + bytes([200]) * n + bytes([100]) * n  # the file stores Cb, then Cr
    with mvt.yuvopen(stream(f"YUV4MPEG2 W{w} H{h} C{tag}".encode(), body)) as s:
        frame = mvt.yuvread(s)
        assert mvt.yuvread(s) is None
    assert isinstance(frame, YUVFrame)
    np.testing.assert_array_equal(frame.y, np.arange(1, 16, dtype=np.uint8).reshape(3, 5))
    if shape is None:
        assert frame.u is None and frame.v is None
    else:
        assert frame.u.shape == frame.v.shape == shape(h, w)
        assert np.all(frame.u == 200) and np.all(frame.v == 100)  # u = Cb (R2 swapped them)


def test_default_chroma_is_420jpeg():
    s = mvt.yuvopen(stream(b"YUV4MPEG2 W4 H2", bytes(8 + 2 + 2)))
    assert s.chroma == "420jpeg"
    assert s.read().u.shape == (1, 2)


def test_header_fields():
    s = mvt.yuvopen(io.BytesIO(b"YUV4MPEG2 W720 H576 F30000:1001 It A128:117 C420mpeg2 "
                               b"XYSCSS=420MPEG2 XCOLORRANGE=FULL\n"))
    assert (s.w, s.h, s.width, s.height) == (720, 576, 720, 576)
    assert s.fps == mvt.io.yuv.Fraction(30000, 1001)
    assert s.aspect == mvt.io.yuv.Fraction(128, 117)
    assert s.interlace == "t" and s.chroma == "420mpeg2" and s.bits == 8
    assert s.params == ["YSCSS=420MPEG2", "COLORRANGE=FULL"]
    assert s.color_range == "full"
    assert s.hdr.startswith("YUV4MPEG2 W720 H576")
    assert mvt.yuvopen(io.BytesIO(b"YUV4MPEG2 W2 H2 F0:0 A0:0\n")).fps is None


def test_frames_skip_iterate_and_frame_params():
    frames = [bytes([k]) * 6 for k in range(5)]  # 2x2 luma + 1 + 1 chroma
    data = b"YUV4MPEG2 W2 H2\n" + b"".join(
        (b"FRAME Ixyz\n" if k == 3 else b"FRAME\n") + f for k, f in enumerate(frames))
    s = mvt.yuvopen(io.BytesIO(data))
    assert mvt.yuvread(s, skip=2).y[0, 0] == 2
    y, u, v, hdr = mvt.yuvread(s)
    assert y[0, 0] == 3 and hdr == "FRAME Ixyz"
    assert [f.y[0, 0] for f in s] == [4]
    assert s.frame == 5
    s = mvt.yuvopen(io.BytesIO(data))
    assert mvt.yuvread(s, 9) is None  # skipping past the end


def test_file_and_context_manager(tmp_path):
    path = tmp_path / "a.y4m"
    path.write_bytes(b"YUV4MPEG2 W2 H2 C444\nFRAME\n" + bytes(12))
    with mvt.yuvopen(path) as s:
        assert s.read().y.shape == (2, 2)
        f = s._file
    assert f.closed and s.closed
    with pytest.raises(ValueError, match="closed"):
        s.read()


def test_reads_from_a_pipe_and_leaves_it_open():
    r, w = os.pipe()
    data = b"YUV4MPEG2 W4 H4 Cmono\n" + b"FRAME\n" + bytes(range(16)) * 1

    def writer():
        with os.fdopen(w, "wb") as f:
            for k in range(0, len(data), 5):  # arrives in small pieces
                f.write(data[k:k + 5])
                f.flush()

    t = threading.Thread(target=writer)
    t.start()
    with os.fdopen(r, "rb") as f:
        s = mvt.yuvopen(f)
        frame = s.read()
        assert s.read() is None
        s.close()
        assert not f.closed
    t.join()
    np.testing.assert_array_equal(frame.y.ravel(), np.arange(16))


def test_high_bit_depth_is_little_endian_uint16():
    y = np.array([[0, 1023], [512, 64]], "<u2").tobytes()
    c = np.array([[512]], "<u2").tobytes()
    s = mvt.yuvopen(stream(b"YUV4MPEG2 W2 H2 C420p10", y + c + c))
    assert s.bits == 10
    f = s.read()
    assert f.y.dtype == np.uint16
    np.testing.assert_array_equal(f.y, [[0, 1023], [512, 64]])


@pytest.mark.parametrize("data, match", [
    (b"", "not a YUV4MPEG2 stream"),
    (b"YUV4MPEG W2 H2\n", "not a YUV4MPEG2 stream"),
    (b"YUV4MPEG2X W2 H2\n", "not a YUV4MPEG2 stream"),
    (b"YUV4MPEG2 W2 H2", "ends inside the stream header"),
    (b"YUV4MPEG2 H2\n", "no W"),
    (b"YUV4MPEG2 W2\n", "no H"),
    (b"YUV4MPEG2 W-2 H2\n", "width must be a positive"),
    (b"YUV4MPEG2 W2 Hx\n", "height must be a positive"),
    (b"YUV4MPEG2 W0 H2\n", "width must be a positive"),
    (b"YUV4MPEG2 W99999999999 H2\n", "width must be a positive integer below"),
    (b"YUV4MPEG2 W2 H2 C410\n", "unsupported chroma tag"),
    (b"YUV4MPEG2 W2 H2 C420p99\n", "unsupported chroma tag"),
    (b"YUV4MPEG2 W2 H2 F25\n", "field F"),
    (b"YUV4MPEG2 W2 H2 F25:0\n", "field F"),
    (b"YUV4MPEG2 W2 H2 Aa:b\n", "field A"),
    (b"YUV4MPEG2 W2 H2 Iq\n", "interlace"),
    (b"YUV4MPEG2 W2 H2 \xff\n", "not ASCII"),
    (b"YUV4MPEG2 W2 H2 " + b"X" * 5000 + b"\n", "longer than 4096"),
])
def test_malformed_stream_headers(data, match):
    with pytest.raises(FormatError, match=match) as info:
        mvt.yuvopen(io.BytesIO(data))
    assert 0 <= info.value.offset <= len(data)


@pytest.mark.parametrize("body, match, offset", [
    (b"FRAME\n" + bytes(5), "stops in the middle of frame 0: 5 of its 6", 27),
    (b"FRAME\n", "stops in the middle of frame 0: 0 of its 6", 22),
    (b"FRAM", "ends inside the header of frame 0", 20),
    (b"FRAMX\n" + bytes(6), "expected a FRAME header", 16),
    (b"FRAME\n" + bytes(6) + b"GARBAGE\n", "expected a FRAME header for frame 1", 28),
    (b"FRAME" + b" " * 5000, "longer than 4096", 16),
])
def test_malformed_frames(body, match, offset):
    s = mvt.yuvopen(io.BytesIO(b"YUV4MPEG2 W2 H2\n" + body))  # the header is 16 bytes
    with pytest.raises(FormatError, match=match) as info:
        while s.read() is not None:
            pass
    assert info.value.offset == offset


def test_sample_beyond_bit_depth_is_an_error():
    y = np.array([0, 0, 0, 4095], "<u2").tobytes()
    s = mvt.yuvopen(stream(b"YUV4MPEG2 W2 H2 Cmono10", y))
    with pytest.raises(FormatError, match="exceeds the 10-bit range"):
        s.read()


def test_huge_header_allocates_nothing():
    # W and H of nearly 10**6 each promise a terabyte; the stream holds 10 bytes.
    s = mvt.yuvopen(io.BytesIO(b"YUV4MPEG2 W999999 H999999\nFRAME\n" + bytes(10)))
    with pytest.raises(FormatError, match="10 of its"):
        s.read()


def test_yuvread_and_yuvopen_argument_errors():
    with pytest.raises(TypeError, match="yuvread: argument 'h'"):
        mvt.yuvread("file.y4m")
    with pytest.raises(TypeError, match="yuvopen: argument 'file'"):
        mvt.yuvopen(42)
    s = mvt.yuvopen(io.BytesIO(b"YUV4MPEG2 W2 H2\n"))
    with pytest.raises(ValueError, match="yuvread: argument 'skip' must be >= 0"):
        mvt.yuvread(s, -1)
    with pytest.raises(FileNotFoundError):
        mvt.yuvopen("/nonexistent/x.y4m")


# -- writing -----------------------------------------------------------------------------------

def planes_for(tag, h, w, rng):
    y = rng.integers(0, 256, (h, w), dtype=np.uint8)
    if CHROMA_SHAPE[tag] is None:
        return (y,)
    shape = CHROMA_SHAPE[tag](h, w)
    return y, rng.integers(0, 256, shape, dtype=np.uint8), rng.integers(0, 256, shape,
                                                                        dtype=np.uint8)


@given(st.sampled_from(sorted(CHROMA_SHAPE)), st.integers(1, 9), st.integers(1, 9),
       st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_write_read_round_trip(tag, h, w, nframes, seed):
    rng = np.random.default_rng(seed)
    frames = [planes_for(tag, h, w, rng) for _ in range(nframes)]
    buf = io.BytesIO()
    assert mvt.yuvwrite(buf, frames, chroma=tag, fps=(30000, 1001)) == nframes
    s = mvt.yuvopen(io.BytesIO(buf.getvalue()))
    assert (s.width, s.height, s.chroma) == (w, h, tag)
    assert s.fps == mvt.io.yuv.Fraction(30000, 1001)
    back = list(s)
    assert len(back) == nframes
    for got, want in zip(back, frames, strict=True):
        np.testing.assert_array_equal(got.y, want[0])
        if len(want) == 3:
            np.testing.assert_array_equal(got.u, want[1])
            np.testing.assert_array_equal(got.v, want[2])


def test_write_high_bit_depth_round_trip(tmp_path):
    y = np.array([[0, 1023, 7]], np.uint16)
    u = v = np.array([[512, 3]], np.uint16)
    mvt.yuvwrite(tmp_path / "h.y4m", [(y, u, v)], chroma="422p10")
    with mvt.yuvopen(tmp_path / "h.y4m") as s:
        f = mvt.yuvread(s)
    np.testing.assert_array_equal(f.y, y)
    np.testing.assert_array_equal(f.v, v)
    with pytest.raises(ValueError, match="0..1023"):
        mvt.yuvwrite(io.BytesIO(), [(y + 1024, u, v)], chroma="422p10")


def test_write_rgb_frames_and_header(tmp_path):
    rgb = mvt.loadppm(mvt.data.path("astronaut.ppm"))[:64, :96]
    path = tmp_path / "rgb.y4m"
    mvt.yuvwrite(path, np.stack([rgb, rgb[::-1]]), fps=25, chroma="444")
    assert path.read_bytes().startswith(b"YUV4MPEG2 W96 H64 F25:1 Ip A1:1 C444\nFRAME\n")
    frames = list(mvt.yuvopen(path))  # iterating to the end closes the file
    back = mvt.yuv2rgb2(frames[1])
    # 8-bit studio levels keep 219 luma steps: an RGB -> YUV -> RGB round trip is within 2
    assert np.abs(back.astype(int) - rgb[::-1]).max() <= 2


def test_write_grey_frames_get_neutral_chroma():
    buf = io.BytesIO()
    mvt.yuvwrite(buf, [np.full((3, 3), 50, np.uint8)])
    f = mvt.yuvread(mvt.yuvopen(io.BytesIO(buf.getvalue())))
    assert f.u.shape == (2, 2) and np.all(f.u == 128) and np.all(f.v == 128)


def test_write_full_range_tag():
    buf = io.BytesIO()
    mvt.yuvwrite(buf, [np.full((2, 2, 3), 255, np.uint8)], color_range="full")
    s = mvt.yuvopen(io.BytesIO(buf.getvalue()))
    assert s.color_range == "full"
    assert np.all(s.read().y == 255)  # full range: white is 255, not 235


def test_write_keeps_old_file_on_error(tmp_path):
    path = tmp_path / "k.y4m"
    mvt.yuvwrite(path, [np.zeros((2, 2), np.uint8)])
    before = path.read_bytes()
    with pytest.raises(ValueError, match="frame 1 is 3x3, frame 0 was 2x2"):
        mvt.yuvwrite(path, [np.zeros((2, 2), np.uint8), np.zeros((3, 3), np.uint8)])
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["k.y4m"]


@pytest.mark.parametrize("frames, kw, exc, match", [
    ([], {}, ValueError, "no frames"),
    ([np.zeros((2, 2), np.uint8)], {"chroma": "410"}, ValueError, "unsupported chroma"),
    ([np.zeros((2, 2), np.uint8)], {"chroma": 420}, TypeError, "'chroma' must be a string"),
    ([np.zeros((2, 2), np.uint8)], {"fps": 0}, ValueError, "'fps' must be positive"),
    ([np.zeros((2, 2), np.uint8)], {"fps": "25"}, TypeError, "'fps'"),
    ([np.zeros((2, 2), np.uint8)], {"interlace": "x"}, ValueError, "'interlace'"),
    ([np.full((2, 2), 300)], {}, ValueError, "must lie in 0..255"),
    ([np.zeros((2, 2, 3)) + 2.0], {}, ValueError, "float RGB frame must lie in"),
    ([np.zeros((2, 2), np.float64)], {}, ValueError, "must be integer"),
    ([np.zeros((2, 2, 4), np.uint8)], {}, ValueError, "must be \\(H, W, 3\\) RGB"),
    ([(np.zeros((2, 2), np.uint8), np.zeros((2, 2), np.uint8), np.zeros((2, 2), np.uint8))],
     {}, ValueError, "chroma planes must be \\(1, 1\\)"),
    ([(np.zeros((2, 2), np.uint8),)], {}, ValueError, "must be \\(y, u, v\\)"),
    ("abc", {}, TypeError, "iterable of frames"),
])
def test_write_errors(frames, kw, exc, match):
    with pytest.raises(exc, match="yuvwrite: .*" + match):
        mvt.yuvwrite(io.BytesIO(), frames, **kw)


# -- colour ------------------------------------------------------------------------------------

def test_yuv2rgb_known_colours():
    # BT.601 studio levels: black Y=16, white Y=235; pure red is Y=81, Cb=90, Cr=240
    # (Y = 16 + 219*0.299, Cb = 128 - 224*0.168736, Cr = 128 + 224*0.5)
    y = np.array([[16, 235, 81]], np.uint8)
    u = np.array([[128, 128, 90]], np.uint8)
    v = np.array([[128, 128, 240]], np.uint8)
    rgb = mvt.yuv2rgb2(y, u, v).astype(int)
    np.testing.assert_array_equal(rgb[0, 0], [0, 0, 0])
    np.testing.assert_array_equal(rgb[0, 1], [255, 255, 255])
    assert rgb[0, 2, 0] >= 254 and rgb[0, 2, 1] <= 1 and rgb[0, 2, 2] <= 1
    full = mvt.yuv2rgb2(np.array([[0, 255]], np.uint8), np.array([[128, 128]], np.uint8),
                        np.array([[128, 128]], np.uint8), color_range="full")
    np.testing.assert_array_equal(full[0], [[0, 0, 0], [255, 255, 255]])
    ten = mvt.yuv2rgb2(np.array([[64, 940]], np.uint16), np.array([[512]], np.uint16),
                       np.array([[512]], np.uint16), bits=10)
    assert ten.dtype == np.uint16
    np.testing.assert_array_equal(ten[0], [[0, 0, 0], [1023, 1023, 1023]])


def test_yuv2rgb_out_of_gamut_is_clipped():
    rgb = mvt.yuv2rgb2(np.array([[255]], np.uint8), np.array([[255]], np.uint8),
                       np.array([[255]], np.uint8))
    assert rgb.dtype == np.uint8 and rgb[0, 0, 0] == 255 and rgb[0, 0, 2] == 255


def test_yuv2rgb_is_half_resolution_and_accepts_a_frame():
    rng = np.random.default_rng(1)
    y, u, v = planes_for("420jpeg", 5, 7, rng)
    half = mvt.yuv2rgb(y, u, v)
    assert half.shape == (3, 4, 3)
    np.testing.assert_array_equal(mvt.yuv2rgb(YUVFrame(y, u, v, "FRAME")), half)


@given(st.sampled_from(["420jpeg", "411", "422", "444"]), st.integers(1, 12),
       st.integers(1, 12), st.integers(0, 2**32 - 1))
def test_half_resolution_is_the_full_one_subsampled(tag, h, w, seed):
    y, u, v = planes_for(tag, h, w, np.random.default_rng(seed))
    full = mvt.yuv2rgb2(y, u, v)
    assert full.shape == (h, w, 3)
    fx = {"420jpeg": 2, "411": 4, "422": 2, "444": 1}[tag]
    fy = 2 if tag == "420jpeg" else 1
    np.testing.assert_array_equal(mvt.yuv2rgb(y, u, v), full[::fy, ::fx])


def test_yuv2rgb_matches_opencv_i420():
    cv2 = pytest.importorskip("cv2")
    rng = np.random.default_rng(7)
    # legal studio levels (OpenCV clamps Y - 16 at 0, so sub-black luma differs by design)
    y = rng.integers(16, 236, (32, 48), dtype=np.uint8)
    u, v = rng.integers(16, 241, (2, 16, 24), dtype=np.uint8)
    i420 = np.concatenate([y.ravel(), u.ravel(), v.ravel()]).reshape(48, 48)
    ref = cv2.cvtColor(i420, cv2.COLOR_YUV2RGB_I420).astype(int)
    # OpenCV computes in 20-bit fixed point: results within 1 of the exact rounding
    assert np.abs(mvt.yuv2rgb2(y, u, v).astype(int) - ref).max() <= 1
    assert np.abs(mvt.yuv2rgb(y, u, v).astype(int) - ref[::2, ::2]).max() <= 1


@pytest.mark.parametrize("args, kw, exc, match", [
    ((np.zeros((2, 2)), np.zeros((1, 1)), np.zeros((2, 1))), {}, ValueError, "same shape"),
    ((np.zeros((4, 4)), np.zeros((3, 3)), np.zeros((3, 3))), {}, ValueError, "not the luma"),
    ((np.zeros((2, 2)), None, np.zeros((1, 1))), {}, TypeError, "argument 'u'"),
    ((np.zeros(4), np.zeros((1, 1)), np.zeros((1, 1))), {}, ValueError, "argument 'y'"),
    ((np.zeros((2, 2), complex), np.zeros((1, 1)), np.zeros((1, 1))), {}, TypeError, "'y'"),
    ((np.zeros((2, 2)), np.zeros((1, 1)), np.zeros((1, 1))), {"color_range": "tv"}, ValueError,
     "'color_range'"),
    ((np.zeros((2, 2)), np.zeros((1, 1)), np.zeros((1, 1))), {"bits": 7}, ValueError, "'bits'"),
])
@pytest.mark.parametrize("func", ["yuv2rgb", "yuv2rgb2"])
def test_yuv2rgb_errors(func, args, kw, exc, match):
    with pytest.raises(exc, match=f"{func}: .*{match}"):
        getattr(mvt, func)(*args, **kw)


# -- the _colour.yuv_rgb kernel (issue 27) ----------------------------------------------------
def _random_planes(rng, rows, cols, fy, fx, bits, dtype):
    top = (1 << bits) - 1
    hc, wc = -(-rows // fy), -(-cols // fx)
    return [rng.integers(0, top + 1, shape).astype(dtype)
            for shape in ((rows, cols), (hc, wc), (hc, wc))]


@pytest.mark.parametrize("color_range", ["limited", "full"])
def test_yuv_kernel_is_the_numpy_conversion_bit_for_bit(backend, color_range):
    # int16 planes are not codes to _codes, so they take the NumPy path of _to_rgb: the
    # reference for the kernel, which every backend must match exactly (clipped colours too)
    from mvt.io.yuv import _levels, _to_rgb_kernel

    rng = np.random.default_rng(27)
    for rows, cols in [(1, 1), (5, 7), (6, 8), (9, 33)]:
        for fy, fx in [(1, 1), (2, 2), (2, 1), (1, 2), (4, 4), (1, 4)]:
            for bits, dtype in [(8, np.uint8), (10, np.uint16)]:
                y, u, v = _random_planes(rng, rows, cols, fy, fx, bits, dtype)
                ref = mvt.yuv2rgb2(*(p.astype(np.int16) for p in (y, u, v)),
                                   color_range=color_range, bits=bits)
                got = _to_rgb_kernel(y, u, v, _levels(color_range, bits), bits, fy, fx,
                                     backend)
                assert got.dtype == ref.dtype == (np.uint8 if bits == 8 else np.uint16)
                np.testing.assert_array_equal(got, ref)
                np.testing.assert_array_equal(mvt.yuv2rgb2(y, u, v, color_range=color_range,
                                                           bits=bits), ref)
                # yuv2rgb's subsampled luma is a strided view: the kernel gets a copy
                np.testing.assert_array_equal(
                    mvt.yuv2rgb(y, u, v, color_range=color_range, bits=bits),
                    mvt.yuv2rgb(*(p.astype(np.int16) for p in (y, u, v)),
                                color_range=color_range, bits=bits))


def test_yuv_kernel_mixed_plane_dtypes_and_thread_count():
    rng = np.random.default_rng(28)
    y, u, v = _random_planes(rng, 600, 500, 2, 2, 8, np.uint8)
    ref = mvt.yuv2rgb2(y.astype(np.int16), u.astype(np.int16), v.astype(np.int16))
    np.testing.assert_array_equal(mvt.yuv2rgb2(y.astype(np.uint16), u, v), ref)
    from mvt._kernels import num_threads

    y10, u10, v10 = _random_planes(rng, 600, 500, 2, 2, 10, np.uint16)
    ref10 = mvt.yuv2rgb2(y10.astype(np.int16), u10.astype(np.int16), v10.astype(np.int16),
                         bits=10)
    for n in (1, 2, 3):  # 300k pixels: 10-bit codes in bands of chroma rows on 2 and 3 threads
        with num_threads(n):
            np.testing.assert_array_equal(mvt.yuv2rgb2(y, u, v), ref)
            np.testing.assert_array_equal(mvt.yuv2rgb2(y10, u10, v10, bits=10), ref10)


@functools.cache
def _every_code_triple(color_range):
    """4:4:4 frames of all 2**24 (Y, Cb, Cr) triples, 16 values of Y a frame (rows run over Y
    and Cb, columns over Cr), each with its RGB from the float64 NumPy conversion."""
    codes = np.arange(256, dtype=np.uint8)
    u = np.tile(np.repeat(codes, 256).reshape(256, 256), (16, 1))   # (4096, 256)
    v = np.tile(codes, (4096, 1))
    frames = []
    for y0 in range(0, 256, 16):
        y = np.repeat(np.arange(y0, y0 + 16, dtype=np.uint8), 65536).reshape(4096, 256)
        ref = mvt.yuv2rgb2(*(p.astype(np.int16) for p in (y, u, v)), color_range=color_range)
        frames.append((y0, y, ref))
    return u, v, frames


@pytest.mark.parametrize("color_range", ["limited", "full"])
def test_yuv_integer_kernel_on_every_8bit_code_triple(backend, color_range):
    # yuv_rgb8's integer arithmetic against the float64 NumPy conversion on every 8-bit
    # (Y, Cb, Cr). Full range has exact ties (Cb = 3 puts blue exactly halfway between two
    # levels: 1.772 * (3 - 128) = -221.5), which the kernel must leave to the table
    # arithmetic; without that, 15 pixels of the first frame differ.
    if backend == "python":
        pytest.skip("2**24 pixels in plain Python; the compiled kernel is the same source")
    from mvt.io.yuv import _levels, _to_rgb_kernel

    u, v, frames = _every_code_triple(color_range)
    for y0, y, ref in frames:
        got = _to_rgb_kernel(y, u, v, _levels(color_range, 8), 8, 1, 1, backend)
        np.testing.assert_array_equal(got, ref, err_msg=f"Y = {y0}..{y0 + 15}")


@pytest.mark.parametrize("color_range", ["limited", "full"])
def test_yuv_integer_chroma_form_equals_the_float_tables(backend, color_range):
    # chroma_k8's int32 multiply-add-shift form of each chroma sample's K (red by Cr, blue by
    # Cb, green by the pair) and its near-tie flags, against the tables that _yuv_tables makes
    # from the float arithmetic (floor(q c), the 1e-6 tie test): every code and every pair,
    # with the literal-stride branch (fx = 2) and the general one (fx = 1). Every K is a
    # uint16 (yuv_rgb8's luma arithmetic needs P Y + K < 2**16)
    from mvt._kernels import load
    from mvt.io.yuv import _levels, _yuv_tables

    kern = load("_colour", backend)
    _, (_, kp, k_cr, k_pair, k_cb, tie) = _yuv_tables(_levels(color_range, 8))
    k_pair, tie = k_pair.reshape(256, 256), tie.reshape(256, 256)
    assert tie.any() == (color_range == "full")   # full range has ties (Cb = 3), limited none
    assert 0 <= min(k_cr.min(), k_pair.min(), k_cb.min())
    assert int(kp[14]) * 255 + max(k_cr.max(), k_pair.max(), k_cb.max()) < 1 << 16
    codes = np.arange(256, dtype=np.uint8)
    for fx in (1, 2):
        xs = [np.full(256 * fx, 65535, np.uint16) for _ in range(3)]
        for cb in range(256):
            n = kern.chroma_k8(np.full(256, cb, np.uint8), codes, kp, *xs, fx)
            for x, want in zip(xs, (k_cr, k_pair[cb], np.full(256, k_cb[cb])), strict=True):
                for o in range(fx):
                    np.testing.assert_array_equal(x[o::fx], want, err_msg=f"Cb = {cb}")
            assert n == int(tie[cb].sum()), f"Cb = {cb}"
            if fx == 1 and 0 < n < 256:   # which samples: one at a time
                one = [np.zeros(1, np.uint16) for _ in range(3)]
                flags = [kern.chroma_k8(np.array([cb], np.uint8), codes[cr:cr + 1], kp, *one, 1)
                         for cr in range(256)]
                np.testing.assert_array_equal(flags, tie[cb], err_msg=f"Cb = {cb}")
