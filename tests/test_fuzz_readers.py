"""Every reader against bad input: a mutation corpus built from valid files, and hypothesis.

Readers: PNM (loadpgm/loadppm), INRIMAGE (loadinr), YUV4MPEG2 (yuvopen/yuvread), the image
body of an HTTP response (webcam's decoder), an MJPEG multipart stream, and the PBM/PAM output
of a pnmfilt filter.

For each one, ``MVT_FUZZ_EXAMPLES`` mutated inputs (10,000 in ``make test``; ``make fuzz``
sets 200,000) are fed to the reader at byte level. The rule: a reader either returns a whole,
consistent result whose size the input justifies, or raises ``FormatError`` (with a byte
offset inside the input). Anything else (IndexError, OverflowError, MemoryError, a hang, a
partial array) fails. A watchdog alarm turns a hang into a failure.
"""

from __future__ import annotations

import io
import os
import random
import re
import signal
import tracemalloc
import zlib
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mvt
from mvt.io import FormatError, filter, inr, netcam, pnm, yuv

pytestmark = pytest.mark.fuzz

N = int(os.environ.get("MVT_FUZZ_EXAMPLES", "10000"))
SECONDS_PER_INPUT = 0.05  # the watchdog allows this on average (plus a minute), far above need


# -- the readers, at byte level, with the checks on what they return ----------------------------

def read_pnm(data: bytes) -> None:
    im = pnm._decode(data, "<fuzz>")[0]
    assert im.dtype in (np.uint8, np.uint16) and im.ndim in (2, 3)
    assert im.nbytes <= 2 * len(data)


def read_bitmap(data: bytes) -> None:
    """What pnmfilt reads from a filter besides PGM/PPM: PBM (P1, P4) and PAM (P7)."""
    decode = filter._decode_pam if data[:3] == b"P7\n" else filter._decode_pbm
    if data[:2] not in (b"P1", b"P4", b"P7"):
        return
    im = decode(data, "<fuzz>")
    assert im.ndim in (2, 3) and im.dtype in (bool, np.uint8, np.uint16)
    assert im.size <= 8 * len(data) + 8  # P4 packs 8 pixels in a byte


def read_inr(data: bytes) -> None:
    im = inr._decode(data, "<fuzz>")
    assert im.ndim in (2, 3, 4) and im.flags.c_contiguous
    assert im.nbytes <= len(data)


def read_yuv(data: bytes) -> None:
    s = yuv.YUVStream(io.BytesIO(data), "<fuzz>", owns=False)
    total = 0
    for frame in s:
        assert frame.y.shape == (s.height, s.width)
        if frame.u is not None:
            assert frame.u.shape == frame.v.shape == s.c_shape
        total += s.frame_bytes
    assert total <= len(data)


def read_image(data: bytes) -> None:
    im = netcam._decode_image(data, "<fuzz>", 1 << 22)
    assert im.ndim in (2, 3) and im.nbytes <= 4096 * len(data) + (1 << 16)


def read_mjpeg(data: bytes) -> None:
    frames = netcam.MJPEGStream(io.BytesIO(data), b"frame", "<fuzz>", timeout=60)
    for im in frames:
        assert im.ndim in (2, 3) and im.nbytes <= 4096 * len(data) + (1 << 16)


# -- the corpus of valid inputs ----------------------------------------------------------------

def _pil(im: np.ndarray, fmt: str, **kw) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(im).save(buf, format=fmt, **kw)
    return buf.getvalue()


def _file_bytes(tmp: str, write: Callable[[str], object]) -> bytes:
    write(tmp)
    with open(tmp, "rb") as f:
        return f.read()


def corpus(tmp_path_factory) -> dict[str, list[bytes]]:
    rng = np.random.default_rng(0)
    tmp = str(tmp_path_factory.mktemp("corpus") / "f")
    grey = rng.integers(0, 256, (5, 7), dtype=np.uint8)
    rgb = rng.integers(0, 256, (4, 3, 3), dtype=np.uint8)
    deep = rng.integers(0, 65536, (3, 4), dtype=np.uint16)
    pnms = [_file_bytes(tmp, lambda p, im=im: mvt.savepnm(p, im, comment="fuzz"))
            for im in (grey, rgb, deep)]
    pnms += [b"P2\n# plain\n3 2\n15\n0 1 2\n3 4 15\n",
             b"P3\n2 1\n255\n255 0 0  0 255 0\n",
             b"P5 2 2 100 " + bytes([0, 50, 99, 100])]
    inrs = [_file_bytes(tmp + ".inr", lambda p, im=im: mvt.saveinr(p, im))
            for im in (grey, rgb, deep, grey.astype(np.float32), deep.astype(np.int32))]
    yuvs = []
    for chroma in ("420jpeg", "444", "mono", "422", "411", "420p10"):
        buf = io.BytesIO()
        if chroma == "420p10":
            frames = [(deep[:2, :2], deep[:1, :1], deep[:1, :1] % 1024)]
            frames = [tuple(p % 1024 for p in f) for f in frames]
        else:
            frames = [rgb, rgb[::-1]]
        mvt.yuvwrite(buf, frames, chroma=chroma, fps=(30000, 1001))
        yuvs.append(buf.getvalue())
    images = [_pil(grey, "PNG"), _pil(rgb, "PNG"), _pil(deep, "PNG"), _pil(grey, "JPEG"),
              _pil(np.tile(rgb, (4, 4, 1)), "JPEG", quality=80), _pil(grey, "PPM"),
              _pil(rgb, "GIF"), _pil(rgb, "BMP")]
    jpegs = [_pil(np.roll(grey, k), "JPEG") for k in range(3)]
    mjpegs = [b"".join(b"--frame\r\nContent-Type: image/jpeg\r\nContent-Length: "
                       + str(len(j)).encode() + b"\r\n\r\n" + j + b"\r\n" for j in jpegs)
              + b"--frame--\r\n",
              b"".join(b"--frame\r\nContent-Type: image/jpeg\r\n\r\n" + j + b"\r\n"
                       for j in jpegs[:2]) + b"--frame--\r\n"]
    bitmaps = [b"P4\n# bitmap\n10 2\n" + bytes([0b10100000, 0b01000000, 0xFF, 0xC0]),
               b"P1\n3 2\n1 0 1\n001\n",
               b"P7\nWIDTH 3\nHEIGHT 1\nDEPTH 1\nMAXVAL 1\nTUPLTYPE BLACKANDWHITE\nENDHDR\n"
               + bytes([1, 0, 1]),
               b"P7\nWIDTH 2\nHEIGHT 1\nDEPTH 4\nMAXVAL 65535\nTUPLTYPE RGB_ALPHA\nENDHDR\n"
               + bytes(16)]
    return {"pnm": pnms, "inr": inrs, "yuv": yuvs, "image": images, "mjpeg": mjpegs,
            "bitmap": bitmaps}


READERS = {"pnm": read_pnm, "inr": read_inr, "yuv": read_yuv, "image": read_image,
           "mjpeg": read_mjpeg, "bitmap": read_bitmap}

_NUMBER = re.compile(rb"\d+")
_NASTY_NUMBERS = [b"0", b"-1", b"-99999", b"4294967296", b"18446744073709551617",
                  b"99999999999999999999999999", b"1e9", b"0x10", b"3.5", b"NaN", b"", b" ",
                  b"65536", b"65535", b"256", b"2147483648", b"\xff"]


def mutate(data: bytes, others: list[bytes], rnd: random.Random) -> bytes:
    """One to three random edits of ``data``."""
    b = bytearray(data)
    for _ in range(rnd.randint(1, 3)):
        op = rnd.randrange(9)
        n = len(b)
        if op == 0 and n:  # flip bits
            i = rnd.randrange(n)
            b[i] ^= 1 << rnd.randrange(8)
        elif op == 1 and n:  # a random byte
            b[rnd.randrange(n)] = rnd.randrange(256)
        elif op == 2:  # truncate
            del b[rnd.randrange(n + 1):]
        elif op == 3:  # insert random bytes
            i = rnd.randrange(n + 1)
            b[i:i] = rnd.randbytes(rnd.randint(1, 8))
        elif op == 4 and n:  # delete a range
            i = rnd.randrange(n)
            del b[i:i + rnd.randint(1, 16)]
        elif op == 5 and n:  # duplicate a range
            i = rnd.randrange(n)
            b[i:i] = b[i:i + rnd.randint(1, 64)]
        elif op in (6, 7):  # a header number made huge, negative or not a number
            numbers = list(_NUMBER.finditer(bytes(b[:300])))
            if numbers:
                m = rnd.choice(numbers)
                b[m.start():m.end()] = rnd.choice(_NASTY_NUMBERS)
        elif op == 8 and others:  # splice with another input
            other = rnd.choice(others)
            i, j = rnd.randrange(n + 1), rnd.randrange(len(other) + 1)
            b = b[:i] + other[j:]
    return bytes(b)


def check_one(read: Callable[[bytes], None], data: bytes) -> None:
    try:
        read(data)
    except FormatError as exc:
        assert exc.offset is None or 0 <= exc.offset <= len(data) + 1, (exc, len(data))


class Watchdog:
    """SIGALRM after ``seconds``: a hanging reader fails the test instead of stopping the run."""

    def __init__(self, seconds: float):
        self.seconds = seconds

    def __enter__(self):
        if hasattr(signal, "SIGALRM"):
            def fire(signum, frame):
                raise TimeoutError(f"a reader hung: no result after {self.seconds:.0f} s")

            self.previous = signal.signal(signal.SIGALRM, fire)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)
        return self

    def __exit__(self, *exc):
        if hasattr(signal, "SIGALRM"):
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.previous)


@pytest.fixture(scope="module")
def valid(tmp_path_factory):
    return corpus(tmp_path_factory)


@pytest.mark.parametrize("reader", sorted(READERS))
def test_corpus_is_valid(valid, reader):
    # the mutations start from inputs the reader accepts
    for data in valid[reader]:
        READERS[reader](data)


@pytest.mark.parametrize("reader", sorted(READERS))
def test_mutations(valid, reader):
    read = READERS[reader]
    seeds = valid[reader]
    others = [d for v in valid.values() for d in v]
    rnd = random.Random(f"mvt-{reader}-{N}")
    with Watchdog(60 + SECONDS_PER_INPUT * N):
        for k in range(N):
            data = mutate(rnd.choice(seeds), others, rnd)
            try:
                check_one(read, data)
            except Exception as exc:
                raise AssertionError(f"{reader} input {k} ({len(data)} bytes, "
                                     f"{data[:80]!r}...) raised {type(exc).__name__}: {exc}"
                                     ) from exc


# -- hypothesis: structured headers with arbitrary fields ---------------------------------------

numbers = st.one_of(st.integers(-10, 10**12).map(lambda i: str(i).encode()),
                    st.sampled_from(_NASTY_NUMBERS), st.binary(max_size=6))


@given(st.sampled_from([b"P2", b"P3", b"P5", b"P6", b"P4", b"P7"]), numbers, numbers, numbers,
       st.sampled_from([b" ", b"\n", b"#c\n", b"\t"]), st.binary(max_size=300))
def test_pnm_headers(magic, w, h, maxval, sep, raster):
    check_one(read_pnm, magic + sep + w + sep + h + sep + maxval + b"\n" + raster)


@given(st.dictionaries(st.sampled_from(["XDIM", "YDIM", "ZDIM", "VDIM", "TYPE", "PIXSIZE",
                                        "CPU", "SCALE"]),
                       st.one_of(numbers.map(lambda b: b.decode("latin-1")),
                                 st.sampled_from(["float", "unsigned fixed", "signed fixed",
                                                  "8 bits", "16 bits", "32 bits", "64 bits",
                                                  "sun", "decm", "pc", "vax"]))),
       st.integers(0, 600), st.booleans(), st.binary(max_size=400))
def test_inr_headers(fields, pad, release2, data):
    text = "#INRIMAGE-4#{\n" + "".join(f"{k}={v}\n" for k, v in fields.items())
    head = text.encode("latin-1")
    if release2:
        head += b"#\n" + bytes(pad)
    else:
        head += b"\n" * pad + b"##}\n"
    check_one(read_inr, head + data)


@given(st.lists(st.tuples(st.sampled_from("WHCFAIXQ"), numbers), max_size=8),
       st.sampled_from(["420jpeg", "444", "mono", "422", "411", "420p10", "mono16", "bogus"]),
       st.lists(st.tuples(st.sampled_from([b"FRAME\n", b"FRAME Ixx\n", b"FRAM", b"FRAMEX\n",
                                           b""]), st.binary(max_size=64)), max_size=4))
def test_yuv_headers(tokens, chroma, frames):
    head = b"YUV4MPEG2 " + b" ".join(k.encode() + v for k, v in tokens) + b" C" + \
        chroma.encode() + b"\n"
    check_one(read_yuv, head + b"".join(f + d for f, d in frames))


@given(st.lists(st.tuples(st.sampled_from([b"--frame\r\n", b"--frame--\r\n", b"--other\r\n",
                                           b"\r\n"]),
                          st.lists(st.sampled_from([b"Content-Length: ", b"Content-Type: ",
                                                    b"X: ", b"bad"]).flatmap(
                              lambda k: numbers.map(lambda v: k + v + b"\r\n")), max_size=3),
                          st.binary(max_size=80)), max_size=4))
def test_mjpeg_parts(parts):
    data = b"".join(d + b"".join(h) + b"\r\n" + body for d, h, body in parts)
    check_one(read_mjpeg, data)


# -- memory: a header may promise anything, the reader allocates what the input holds ---------

def _png_claiming(width: int, height: int) -> bytes:
    data = bytearray(_pil(np.zeros((1, 1), np.uint8), "PNG"))
    data[16:24] = width.to_bytes(4, "big") + height.to_bytes(4, "big")
    data[29:33] = zlib.crc32(bytes(data[12:29])).to_bytes(4, "big")
    return bytes(data)


HUGE = {
    "pnm P5": (read_pnm, b"P5 60000 60000 255\n" + bytes(1000)),
    "pnm P2": (read_pnm, b"P2 60000 60000 255\n" + b"1 " * 500),
    "pnm P6 16-bit": (read_pnm, b"P6 30000 30000 65535\n" + bytes(1000)),
    "inr": (read_inr, b"#INRIMAGE-4#{\nXDIM=99999\nYDIM=99999\nZDIM=999\nTYPE=float\n"
                      b"PIXSIZE=64 bits\nCPU=pc\n" + b"\n" * 170 + b"##}\n" + bytes(1000)),
    "yuv": (read_yuv, b"YUV4MPEG2 W999999 H999999 C444\nFRAME\n" + bytes(1000)),
    "png": (read_image, _png_claiming(20000, 20000)),
    "mjpeg": (read_mjpeg, b"--frame\r\nContent-Length: 999999999\r\n\r\n" + bytes(1000)),
}


@pytest.mark.parametrize("name", sorted(HUGE))
def test_huge_headers_allocate_little(name):
    read, data = HUGE[name]
    tracemalloc.start()
    try:
        with pytest.raises(FormatError):
            read(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # far below what the header promises (gigabytes): a few copies of the input at most
    assert peak < 50 * len(data) + (4 << 20), peak


def read_yuv_file(path) -> None:
    with mvt.yuvopen(path) as s:
        for _ in s:
            pass


def test_file_level_readers_on_mutants(valid, tmp_path):
    # the same inputs through the public file readers, fewer of them (they touch the disk)
    rnd = random.Random("mvt-files")
    others = [d for v in valid.values() for d in v]
    readers = {"pnm": lambda p: (mvt.loadpgm if p.read_bytes()[:2] in (b"P2", b"P5")
                                 else mvt.loadppm)(p),
               "inr": mvt.loadinr,
               "yuv": read_yuv_file}
    for kind, read in readers.items():
        for k in range(max(200, N // 50)):
            data = mutate(rnd.choice(valid[kind]), others, rnd)
            path = tmp_path / f"m{k % 7}.{'pgm' if kind == 'pnm' else kind}"
            path.write_bytes(data)
            try:
                read(path)
            except FormatError as exc:
                assert exc.filename == str(path)
            except Exception as exc:
                raise AssertionError(f"{kind} {data[:60]!r}: {type(exc).__name__}: {exc}"
                                     ) from exc
