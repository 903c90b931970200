"""Coverage-guided fuzz harnesses (atheris/libFuzzer) for mvt's readers and kernel families.

Each harness is a function of the fuzzer's bytes. Readers get the bytes as a file or stream;
kernel-family harnesses turn them into an image (shape, dtype, memory layout, values) and
parameters (window sizes, structuring elements, sigma, thresholds, connectivity, search
ranges). The rule is the one of docs/security.md: a result, or ``FormatError`` (readers) /
``TypeError``/``ValueError`` naming the function; anything else is a crash for libFuzzer, and
so is any sanitizer report from the compiled kernels.

Run one with ``python fuzz/run.py NAME [libFuzzer options] [CORPUS_DIR]``; the campaign of all
of them is ``make fuzz-cov FUZZ_SECONDS=N`` (fuzz/campaign.sh). Seeds: tests/corpus/NAME/.
"""

from __future__ import annotations

import io
from collections.abc import Callable

import numpy as np

# -- helpers -------------------------------------------------------------------------------------

DTYPES = [np.bool_, np.uint8, np.uint16, np.int16, np.int32, np.int64, np.float32, np.float64,
          np.int8, np.uint32, np.uint64, np.float16]


class Bytes:
    """A little reader of the fuzzer's bytes (atheris' FuzzedDataProvider without atheris, so
    that the regression tests can replay an input without it)."""

    def __init__(self, data: bytes):
        self.data = data
        self.pos = 0

    def byte(self) -> int:
        if self.pos >= len(self.data):
            return 0
        self.pos += 1
        return self.data[self.pos - 1]

    def int(self, lo: int, hi: int) -> int:
        span = hi - lo + 1
        v = self.byte() | (self.byte() << 8)
        return lo + v % span

    def choice(self, seq):
        return seq[self.int(0, len(seq) - 1)]

    def float(self) -> float:
        raw = bytes(self.byte() for _ in range(8))
        return float(np.frombuffer(raw, np.float64)[0])

    def real(self, lo: float, hi: float) -> float:
        """Mostly a value in [lo, hi], sometimes any float64 (NaN, inf, huge, tiny)."""
        if self.byte() < 32:
            return self.float()
        return lo + (hi - lo) * self.int(0, 65535) / 65535

    def rest(self, n: int) -> bytes:
        out = self.data[self.pos:self.pos + n]
        self.pos += len(out)
        return out + bytes(n - len(out))


def image(b: Bytes, max_side: int = 16, planes=(None, None, None, 3, 1)) -> np.ndarray:
    """An image of fuzzed shape, dtype, values and memory layout."""
    dtype = np.dtype(b.choice(DTYPES))
    h, w = b.int(0, max_side), b.int(0, max_side)
    p = b.choice(planes)
    shape = (h, w) if p is None else (h, w, p)
    n = int(np.prod(shape))
    a = np.frombuffer(b.rest(n * dtype.itemsize), dtype=dtype).reshape(shape).copy()
    if dtype.kind == "b":
        a = np.frombuffer(b.rest(n), np.uint8).reshape(shape) & 1 == 1
    layout = b.int(0, 5)
    if layout == 1:
        a = np.asfortranarray(a)
    elif layout == 2 and a.ndim:
        a = np.flip(np.flip(a).copy())
    elif layout == 3 and a.dtype.itemsize > 1:
        a = a.astype(a.dtype.newbyteorder())
    elif layout == 4:
        big = np.zeros(tuple(2 * s for s in a.shape), a.dtype)
        big[(slice(None, None, 2),) * a.ndim] = a
        a = big[(slice(None, None, 2),) * a.ndim]
    elif layout == 5:
        a.flags.writeable = False
    return a


def element(b: Bytes) -> np.ndarray:
    """A structuring element: 1 to 19 each way, even or odd, holes, not symmetric."""
    h, w = b.int(1, 19), b.int(1, 19)
    bits = np.frombuffer(b.rest((h * w + 7) // 8), np.uint8)
    se = np.unpackbits(bits)[:h * w].reshape(h, w)
    return se if b.byte() & 1 else np.ones((h, w))


def call(func_name: str, f: Callable, *args, **kwargs):
    """Run ``f``; TypeError/ValueError must name ``func_name``, anything else propagates."""
    try:
        return f(*args, **kwargs)
    except (TypeError, ValueError) as e:
        if func_name not in str(e):
            raise AssertionError(f"{func_name}: message does not name it: {e!r}") from e
        return None


# -- readers -------------------------------------------------------------------------------------

def read_pnm(data: bytes) -> None:
    from mvt.io import FormatError, pnm

    try:
        im = pnm._decode(data, "<fuzz>")[0]
    except FormatError:
        return
    assert im.dtype in (np.uint8, np.uint16) and im.ndim in (2, 3)
    assert im.nbytes <= 2 * len(data)


def read_pnmfilt(data: bytes) -> None:
    """What pnmfilt reads back from a filter besides PGM/PPM: PBM (P1, P4) and PAM (P7)."""
    from mvt.io import FormatError, filter

    decode = filter._decode_pam if data[:3] == b"P7\n" else filter._decode_pbm
    try:
        im = decode(data, "<fuzz>")
    except FormatError:
        return
    assert im.ndim in (2, 3) and im.dtype in (bool, np.uint8, np.uint16)
    assert im.size <= 8 * len(data) + 8


def read_inr(data: bytes) -> None:
    from mvt.io import FormatError, inr

    try:
        im = inr._decode(data, "<fuzz>")
    except FormatError:
        return
    assert im.ndim in (2, 3, 4) and im.nbytes <= len(data)


def read_yuv(data: bytes) -> None:
    from mvt.io import FormatError, yuv

    try:
        s = yuv.YUVStream(io.BytesIO(data), "<fuzz>", owns=False)
        total = 0
        for frame in s:
            assert frame.y.shape == (s.height, s.width)
            total += s.frame_bytes
        assert total <= len(data)
    except FormatError:
        return


def read_webcam(data: bytes) -> None:
    """webcam's parsers: an MJPEG multipart stream (first byte odd) or one HTTP body."""
    from mvt.io import FormatError, netcam

    try:
        if data[:1] and data[0] & 1:
            for im in netcam.MJPEGStream(io.BytesIO(data[1:]), b"frame", "<fuzz>", timeout=60):
                assert im.ndim in (2, 3) and im.nbytes <= 4096 * len(data) + (1 << 16)
        else:
            im = netcam._decode_image(data[1:], "<fuzz>", 1 << 22)
            assert im.ndim in (2, 3) and im.nbytes <= 4096 * len(data) + (1 << 16)
    except FormatError:
        return


# -- kernel families ------------------------------------------------------------------------------

EDGES = ["border", "none", "trim", "wrap"]


def k_filters(data: bytes) -> None:
    """_sepconv, _sobel, _laplace, _canny: ismooth, ishrink, ipyramid, isobel, ilaplace, icanny,
    zcross."""
    import mvt

    b = Bytes(data)
    im = image(b)
    which = b.int(0, 6)
    if which == 0:
        call("ismooth", mvt.ismooth, im, b.real(1e-3, 20))
    elif which == 1:
        call("ishrink", mvt.ishrink, im, b.real(1e-3, 10), b.int(-1, 20))
    elif which == 2:
        call("ipyramid", mvt.ipyramid, im, b.real(1e-3, 10), b.int(-1, 8))
    elif which == 3:
        call("isobel", mvt.isobel, im, gradients=bool(b.byte() & 1))
    elif which == 4:
        call("ilaplace", mvt.ilaplace, im)
    elif which == 5:
        call("icanny", mvt.icanny, im, b.real(1e-3, 10), b.real(-1, 2), b.real(-1, 2))
    else:
        call("zcross", mvt.zcross, im)


def k_morphology(data: bytes) -> None:
    """_morph, _rank: imorph, iopen, iclose, irank, ivar, iwindow."""
    import mvt

    b = Bytes(data)
    im = image(b)
    se = element(b)
    edge = b.choice(EDGES)
    which = b.int(0, 5)
    if which == 0:
        call("imorph", mvt.imorph, im, se, b.choice(["min", "max", "diff"]), edge)
    elif which == 1:
        call("iopen", mvt.iopen, im, se, b.int(0, 3), edge=edge)
    elif which == 2:
        call("iclose", mvt.iclose, im, se, b.int(0, 3), edge=edge)
    elif which == 3:
        call("irank", mvt.irank, im, b.int(-1, 400), se, b.choice([256, 2, 65536, "exact"]),
             edge)
    elif which == 4:
        call("ivar", mvt.ivar, im, se, b.choice(["var", "skew", "kurt"]), edge)
    else:
        call("iwindow", mvt.iwindow, im, se,
             b.choice(["mean", "median", "max", "min", "sum", "std", "ptp"]), edge)


def k_monadic(data: bytes) -> None:
    """_mono: imono, igamma, inormhist, istretch."""
    import mvt

    b = Bytes(data)
    im = image(b, planes=(3, 3, None))
    which = b.int(0, 3)
    if which == 0:
        call("imono", mvt.imono, im, method=b.choice(["rec601", "rec709"]))
    elif which == 1:
        call("igamma", mvt.igamma, im, b.choice([b.real(1e-3, 5), "sRGB"]))
    elif which == 2:
        call("inormhist", mvt.inormhist, im)
    else:
        call("istretch", mvt.istretch, im, b.real(-5, 300))


def k_labels(data: bytes) -> None:
    """_label, _regions, _moments: ilabel, iblobs, imoments."""
    import mvt

    b = Bytes(data)
    im = image(b, max_side=24, planes=(None,))
    which = b.int(0, 2)
    if which == 0:
        call("ilabel", mvt.ilabel, im, b.choice([4, 8]))
    elif which == 1:
        call("iblobs", mvt.iblobs, im, b.choice([4, 8]), greyscale=bool(b.byte() & 1))
    else:
        call("imoments", mvt.imoments, im)


def k_hough(data: bytes) -> None:
    """_hough: ihough, ihough_xy, houghpeaks."""
    import mvt

    b = Bytes(data)
    if b.byte() & 1:
        n = b.int(0, 40)
        pts = np.frombuffer(b.rest(16 * n), np.float64).reshape(n, 2).copy()
        call("ihough_xy", mvt.ihough_xy, pts, [b.real(-50, 0), b.real(0, 50), b.int(-1, 100)],
             b.int(-1, 100))
        return
    im = image(b, planes=(None,))
    H = call("ihough", mvt.ihough, im, Nd=b.int(-1, 80), Nth=b.int(-1, 80),
             edgeThresh=b.real(-0.5, 1.5), border=b.int(-1, 10), houghThresh=b.real(-0.5, 1.5))
    if H is not None:
        call("houghpeaks", mvt.houghpeaks, H, b.int(-1, 10), radius=b.real(-1, 10),
             interpWidth=b.int(-1, 9))


def k_harris(data: bytes) -> None:
    """_harris: iharris, max2d."""
    import mvt

    b = Bytes(data)
    im = image(b, max_side=20, planes=(None, None, 3))
    if b.byte() & 1:
        call("max2d", mvt.max2d, im)
        return
    call("iharris", mvt.iharris, im, k=b.real(-0.1, 0.3), sigma=b.real(1e-3, 5),
         nfeat=b.choice([None, b.int(-1, 30)]), tiling=b.int(0, 4), distance=b.real(-1, 20),
         edgegap=b.int(-1, 10))


def k_matching(data: bytes) -> None:
    """_match: imatch, isimilarity, zncc, subpixel."""
    import mvt

    b = Bytes(data)
    im1 = image(b, planes=(None,))
    im2 = image(b, planes=(None,))
    which = b.int(0, 3)
    if which == 0:
        search = b.choice([b.int(-1, 8), [b.int(-9, 9) for _ in range(4)]])
        call("imatch", mvt.imatch, im1, im2, b.int(-2, 18), b.int(-2, 18), b.int(-1, 8), search)
    elif which == 1:
        call("isimilarity", mvt.isimilarity, im1, im2, [b.int(-2, 18), b.int(-2, 18)],
             [b.int(-2, 18), b.int(-2, 18)], b.int(-1, 8))
    elif which == 2:
        call("zncc", mvt.zncc, im1, im2)
    else:
        call("subpixel", mvt.subpixel, im1, b.choice([None, b.int(-2, 18)]),
             b.choice([None, b.int(-2, 18)]))


def k_colour(data: bytes) -> None:
    """_colour: rgb2xyz; the colour segmentation of rg chromaticity."""
    import mvt

    b = Bytes(data)
    im = image(b, planes=(3,))
    which = b.int(0, 2)
    if which == 0:
        call("rgb2xyz", mvt.rgb2xyz, im)
    elif which == 1:
        call("colordistance", mvt.colordistance, im, [b.real(0, 1), b.real(0, 1)])
    else:
        m = np.frombuffer(b.rest(256 * 256 // 8), np.uint8)
        call("colorseg", mvt.colorseg, im, np.unpackbits(m).reshape(256, 256))


READERS = {"pnm": read_pnm, "pnmfilt": read_pnmfilt, "inr": read_inr, "yuv": read_yuv,
           "webcam": read_webcam}
KERNELS = {"filters": k_filters, "morphology": k_morphology, "monadic": k_monadic,
           "labels": k_labels, "hough": k_hough, "harris": k_harris, "matching": k_matching,
           "colour": k_colour}
HARNESSES = {**READERS, **KERNELS}
