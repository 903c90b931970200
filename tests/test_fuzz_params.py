"""Parameter fuzzing of every public function (issue 26; the rules are in docs/security.md).

For each function of ``mvt.__all__`` that takes arrays or parameters, hypothesis draws the
arrays (every dtype, empty to 12x12, grey and RGB, NaN/inf, extremes) *and* the parameters
(window and element sizes from 1 to beyond the image, even and odd, non-symmetric elements,
every edge mode, sigma from 1e-3 to 1e3, thresholds outside the data's range, empty, repeated,
collinear and infinite point sets, wrong kinds: None, strings, lists, complex). A worker
subprocess (``fuzz_params_worker.py``) makes the call on a C-contiguous native-endian copy and
on the same values Fortran-ordered, with negative strides, strided, byte-swapped and read-only;
the rule: the same result every time (same dtype, bit for bit) or the same TypeError/ValueError,
whose message names the function; never another exception, a modified input, a non-native or
undocumented result dtype, or a call longer than ``CALL_SECONDS`` (the test kills the worker:
a kernel that released the GIL cannot be interrupted inside the process). On cases small enough
it also runs the plain Python kernels and requires the compiled ones to agree (CONVENTIONS 5).

Examples per function: ``MVT_FUZZ_PARAM_EXAMPLES``, default 12 in ``make test`` and 1000 in
``make fuzz`` (which sets ``MVT_FUZZ_EXAMPLES``).

Not fuzzed here, and why:

- ``loadpgm``, ``loadppm``, ``loadinr``, ``yuvopen``, ``yuvread``, ``webcam``, ``pnmfilt``: their
  input is a file, stream or HTTP response; tests/test_fuzz_readers.py fuzzes those bytes.
- ``firewire`` (a camera device), ``xv`` (starts an external viewer), ``idisp``, ``idisp2``,
  ``houghshow``, ``houghoverlay``, ``markfeatures``, ``epiline``, ``gcamera`` (draw on screen or
  into a matplotlib figure; their arrays are validated by the same helpers, and the figures
  cannot be compared bit for bit); ``iroi`` without ``corners`` (interactive).
- ``klaplace``, ``pulnix``, ``get_num_threads`` (no parameters), ``set_num_threads`` (state:
  it returns the previous setting; tests/test_kernels.py covers it), ``BACKEND``, ``SIMD``
  (strings), ``FormatError`` (an exception class), ``CameraParams``, ``HarrisParams``,
  ``HoughParams`` (frozen records of parameters, fuzzed through ``iharris``, ``ihough`` and the
  camera functions that take them).
"""

from __future__ import annotations

import os
import pickle
import select
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from fuzz_params_worker import Arr, Call, TmpFile
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import mvt

pytestmark = pytest.mark.fuzz

if os.environ.get("MVT_FUZZ_PARAM_EXAMPLES"):
    EXAMPLES = int(os.environ["MVT_FUZZ_PARAM_EXAMPLES"])
else:
    EXAMPLES = 1000 if os.environ.get("MVT_FUZZ_EXAMPLES") else 12
# One call on at most 12x12 pixels takes milliseconds; under the sanitizers tens of them.
CALL_SECONDS = float(os.environ.get("MVT_FUZZ_CALL_SECONDS", "20"))
# make test draws the same few examples every run (a red CI is never a new random draw); the
# fuzz runs draw fresh ones
DERANDOMIZE = not (os.environ.get("MVT_FUZZ_PARAM_EXAMPLES") or os.environ.get("MVT_FUZZ_EXAMPLES"))
HERE = Path(__file__).resolve().parent

EXCLUDED = {
    "loadpgm", "loadppm", "loadinr", "yuvopen", "yuvread", "webcam", "pnmfilt", "firewire", "xv",
    "idisp", "idisp2", "houghshow", "houghoverlay", "markfeatures", "epiline", "gcamera",
    "klaplace", "pulnix", "get_num_threads", "set_num_threads", "BACKEND", "SIMD", "FormatError",
    "CameraParams", "HarrisParams", "HoughParams",
}


# -- the worker ---------------------------------------------------------------------------------

class Hang(Exception):
    pass


class WorkerProcess:
    """The subprocess that makes the calls; restarted after a hang or a crash."""

    def __init__(self):
        self.proc = None
        self.log = None

    def start(self):
        self.stop()
        if self.log is not None:
            self.log.close()
        env = _child_env()
        self.log = tempfile.TemporaryFile()  # noqa: SIM115 - the worker's stderr, for reports
        self.proc = subprocess.Popen(
            [sys.executable, "-c", "import fuzz_params_worker as w; w.main()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, env=env,
            cwd=str(HERE))
        kind, backend = self.recv(120)
        assert kind == "ready"
        self.backend = backend

    def stderr_tail(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read().decode(errors="replace")[-4000:]

    def _read(self, n: int, deadline: float) -> bytes:
        fd = self.proc.stdout.fileno()
        buf = b""
        while len(buf) < n:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                raise Hang
            chunk = os.read(fd, n - len(buf))
            if not chunk:
                self.proc.wait(10)
                raise RuntimeError(f"the worker died (exit {self.proc.returncode}):\n"
                                   + self.stderr_tail())
            buf += chunk
        return buf

    def recv(self, seconds: float):
        deadline = time.monotonic() + seconds
        n = int.from_bytes(self._read(8, deadline), "little")
        return pickle.loads(self._read(n, deadline))

    def run(self, case: dict) -> list[str]:
        if self.proc is None or self.proc.poll() is not None:
            self.start()
        data = pickle.dumps(case)
        self.proc.stdin.write(len(data).to_bytes(8, "little") + data)
        self.proc.stdin.flush()
        label = "?"
        try:
            while True:
                kind, value = self.recv(CALL_SECONDS)
                if kind == "done":
                    return value
                label = value
        except Hang:
            self.stop()
            return [f"[{label}] no answer within {CALL_SECONDS} s: killed"]
        except RuntimeError as e:
            self.stop()
            return [str(e)]

    def stop(self):
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc.stdin.close()
            self.proc.stdout.close()
            self.proc = None


@pytest.fixture(scope="module")
def worker():
    w = WorkerProcess()
    yield w
    w.stop()
    if w.log is not None:
        w.log.close()


# -- strategies ---------------------------------------------------------------------------------

REAL = [np.bool_, np.uint8, np.uint16, np.int16, np.int32, np.int64, np.float32, np.float64]
ODD = [np.int8, np.uint32, np.uint64, np.float16, np.complex128]
MAX_SIDE = 12

# wrong kinds of argument, for any parameter
junk = st.sampled_from([None, "x", "", [1, [2]], (), 1j, float("nan"), float("inf"), -1, 0,
                        10**20, True, b"\x00", {"a": 1}])
any_dtype = st.one_of(st.sampled_from(REAL), st.sampled_from(REAL), st.sampled_from(ODD))


def arrays(shape_st, dtype_st=any_dtype, *, finite: bool = False, lo=None, hi=None):
    @st.composite
    def make(draw):
        dtype = np.dtype(draw(dtype_st))
        shape = draw(shape_st)
        if lo is not None and dtype.kind in "iuf":
            # values in [lo, hi], drawn as float64 or int64 and converted (float16 may round)
            if dtype.kind == "f":
                a = draw(hnp.arrays(np.float64, shape, elements=st.floats(lo, hi))).astype(dtype)
            else:
                info = np.iinfo(dtype)
                a = draw(hnp.arrays(np.int64, shape, elements=st.integers(
                    max(int(lo), int(info.min)), min(int(hi), int(info.max))))).astype(dtype)
        elif finite and dtype.kind in "fc":
            a = draw(hnp.arrays(dtype, shape, elements={"allow_nan": False,
                                                         "allow_infinity": False}))
        else:
            a = draw(hnp.arrays(dtype, shape))
        return Arr(a)
    return make()


side = st.integers(0, MAX_SIDE)
side1 = st.integers(1, MAX_SIDE)
grey_shape = st.tuples(side, side)
img_shape = st.one_of(grey_shape, grey_shape, st.tuples(side, side, st.sampled_from([1, 3])),
                      st.tuples(side1), st.tuples(side1, side1, side1, side1))
images = arrays(img_shape)
grey = st.one_of(arrays(st.tuples(side, side)), arrays(st.tuples(side, side)), images)
grey_nonneg = st.one_of(arrays(st.tuples(side, side), lo=0, hi=300), grey)
rgb = st.one_of(arrays(st.tuples(side, side, st.just(3)), lo=0, hi=300),
                arrays(st.tuples(side, side, st.just(3))), images)


def maybe(strategy):
    """A valid value most of the time, else a wrong kind of argument."""
    return st.one_of(strategy, strategy, strategy, junk)


sigma = maybe(st.one_of(st.floats(1e-3, 1e3), st.floats(0.05, 4),
                        st.sampled_from([0.0, -1.0, 1e-300, float("nan"), float("inf")])))
small_int = maybe(st.integers(-2, 2 * MAX_SIDE))
thresh = maybe(st.one_of(st.floats(-1e3, 1e3), st.floats(-0.5, 1.5),
                         st.sampled_from([float("nan"), float("inf"), -float("inf")])))
edge = maybe(st.sampled_from(["border", "none", "trim", "wrap", "WRAP", "bogus"]))


@st.composite
def structuring_elements(draw):
    kind = draw(st.sampled_from(["ones", "random", "random", "bad"]))
    h, w = draw(st.integers(1, MAX_SIDE + 3)), draw(st.integers(1, MAX_SIDE + 3))
    if kind == "ones":
        return Arr(np.ones((h, w), draw(st.sampled_from([bool, np.uint8, float]))))
    if kind == "random":                               # non-symmetric, holes, origin off
        return Arr(draw(hnp.arrays(np.uint8, (h, w), elements=st.integers(0, 1))).astype(
            draw(st.sampled_from([bool, np.int64, np.float64]))))
    return draw(st.one_of(arrays(st.tuples(st.integers(0, 4), st.integers(0, 4))),
                          arrays(st.tuples(side1)), junk,
                          st.just(Arr(np.zeros((3, 3)))), st.just(Arr(np.full((2, 2), 0.5)))))


se = structuring_elements()


@st.composite
def point_pairs(draw, dims: int = 2, min_n: int = 0, max_n: int = 12):
    """Point sets ``(N, dims)``, often degenerate: empty, repeated, collinear, infinite."""
    n = draw(st.integers(min_n, max_n))
    kind = draw(st.sampled_from(["random", "random", "repeated", "collinear", "infinite", "int"]))
    coords = st.floats(-1e3, 1e3, allow_nan=False)
    if kind == "int":
        p = draw(hnp.arrays(np.int32, (n, dims), elements=st.integers(-50, 50)))
    else:
        p = draw(hnp.arrays(np.float64, (n, dims), elements=coords))
    if kind == "repeated" and n:
        p[:] = p[0]
    elif kind == "collinear" and n:
        t = np.arange(n, dtype=float)
        p[:, 0] = t
        p[:, 1] = 2 * t + 1
    elif kind == "infinite" and n:
        p[draw(st.integers(0, n - 1)), 0] = draw(st.sampled_from([np.inf, -np.inf, np.nan]))
    return Arr(p)


points2 = maybe(st.one_of(point_pairs(), arrays(st.tuples(st.integers(0, 6), st.integers(1, 4)))))
points2_many = maybe(point_pairs(min_n=4, max_n=14))


@st.composite
def matrices(draw, shape):
    kind = draw(st.sampled_from(["random", "random", "eye", "singular", "bad"]))
    if kind == "eye":
        return Arr(np.eye(*shape) if len(shape) == 2 else np.ones(shape))
    if kind == "singular":
        return Arr(np.zeros(shape))
    if kind == "bad":
        return draw(arrays(st.tuples(st.integers(0, 5), st.integers(0, 5))))
    return Arr(draw(hnp.arrays(np.float64, shape, elements=st.floats(-1e3, 1e3))))


H3 = maybe(matrices((3, 3)))
T4 = maybe(st.one_of(matrices((4, 4)), st.just(Arr(np.eye(4)))))
C34 = maybe(st.one_of(matrices((3, 4)), st.just(Arr(np.hstack([np.eye(3), np.ones((3, 1))])))))
lam = maybe(st.one_of(st.floats(1e-8, 2e-6), st.floats(-1.0, 1e-2),
                      arrays(st.tuples(st.integers(0, 8)), lo=3e-7, hi=9e-7),
                      arrays(st.tuples(st.integers(0, 8)))))
ints01 = st.integers(0, 1)


def kw(**strategies):
    """A dict strategy in which each keyword may also be left out (its default)."""
    return st.fixed_dictionaries({}, optional=strategies)


def call(*args, **kwargs):
    return st.tuples(st.tuples(*args), kw(**kwargs))


# name -> (strategy of (args, kwargs), options). Options: "dtype" (the documented dtype of an
# array result: "float64", "same" as the first array argument, or None), "backends": False
# where the function has no compiled kernel, "rtol" (documented looser bound).
F64, SAME = {"dtype": "float64"}, {"dtype": "same"}
CASES: dict[str, tuple] = {
    # filters
    "ismooth": (call(grey, sigma), F64),
    "ishrink": (call(grey, sigma, small_int), F64),
    "ipyramid": (call(grey, sigma, maybe(st.one_of(st.none(), st.integers(-1, 6)))), {}),
    "icanny": (call(grey, sigma, thresh, thresh), {}),
    "ilaplace": (call(grey), F64),
    "isobel": (call(grey, maybe(st.one_of(st.none(), matrices((3, 3)), matrices((1, 3)),
                                          matrices((2, 2))))),
               {}),
    "zcross": (call(grey), {}),
    # monadic
    "igamma": (call(grey_nonneg, maybe(st.one_of(st.floats(1e-3, 10), st.just("sRGB"),
                                                 st.just("srgb"), st.floats(-5, 5))),
                    maybe(st.one_of(st.none(), st.floats(-10, 1e6)))), {}),
    "imono": (call(rgb, method=maybe(st.sampled_from(["rec601", "rec709", "cie", "bogus"]))),
              F64),
    "inormhist": (call(grey_nonneg), {}),
    "istretch": (call(grey, thresh), F64),
    # morphology
    "imorph": (call(grey, se, maybe(st.sampled_from(["min", "max", "diff", "plusmin", "bogus"])),
                    edge), {}),
    "iopen": (call(grey, se, small_int, edge=edge), {}),
    "iclose": (call(grey, se, small_int, edge=edge), {}),
    "irank": (call(grey, small_int, se, maybe(st.one_of(st.integers(-1, 300),
                                                        st.just("exact"), st.just("bogus"))),
                   edge), {}),
    "ivar": (call(grey, se, maybe(st.sampled_from(["var", "skew", "kurt", "k", "bogus"])), edge),
             {"rtol": 1e-9}),
    "iwindow": (call(grey, se, maybe(st.sampled_from(["mean", "median", "max", "min", "sum",
                                                      "std", "var", "prod", "ptp", "bogus",
                                                      np.median, np.max, np.ptp])), edge),
                {"rtol": 1e-12}),
    # segmentation
    "ilabel": (call(grey, maybe(st.sampled_from([4, 8, 6, 0]))), {}),
    "kmeans": (call(maybe(st.one_of(arrays(st.tuples(st.integers(0, 20))),
                                    arrays(st.tuples(side, side)),
                                    arrays(st.tuples(side, side, st.just(3))))),
                    maybe(st.integers(-1, 6)),
                    max_iter=maybe(st.integers(0, 50))), {"backends": False}),
    "colorseg": (call(rgb, maybe(st.one_of(
        arrays(st.just((256, 256)), st.sampled_from([np.uint8, np.float64, bool])),
        arrays(st.tuples(side, side))))), {}),
    "colordistance": (call(rgb, maybe(st.one_of(
        st.tuples(st.floats(-1, 2), st.floats(-1, 2)), arrays(st.tuples(st.integers(0, 4)))))),
        F64),
    "trainseg": (call(rgb, maybe(st.one_of(st.none(), points2)),
                      mask=maybe(arrays(st.tuples(side, side), st.just(bool)))).filter(
        lambda c: c[0][1] is not None or c[1].get("mask") is not None), {}),  # no widget
    # features
    "iblobs": (call(grey, maybe(st.sampled_from([4, 8, 6])),
                    area=maybe(st.one_of(st.none(), st.tuples(st.floats(-1, 50),
                                                              st.floats(-1, 200)))),
                    shape=maybe(st.one_of(st.none(), st.tuples(st.floats(-1, 2),
                                                               st.floats(-1, 2)))),
                    touch=maybe(st.one_of(st.none(), st.booleans())),
                    greyscale=maybe(st.booleans()),
                    aspect=maybe(st.floats(-1, 10))), {}),
    "imoments": (call(grey_nonneg), {}),
    "mpq": (call(grey_nonneg, small_int, small_int), {}),
    "upq": (call(grey_nonneg, small_int, small_int), {}),
    "npq": (call(grey_nonneg, small_int, small_int), {}),
    "ihist": (call(grey, nbins=maybe(st.integers(-1, 300)),
                   range=maybe(st.one_of(st.none(), st.tuples(thresh, thresh)))), {}),
    "iharris": (call(grey, k=maybe(st.floats(-1, 1)), sigma=sigma,
                     nfeat=maybe(st.one_of(st.none(), st.integers(-1, 30))),
                     tiling=maybe(st.integers(-1, 5)), distance=maybe(st.floats(-1, 20)),
                     edgegap=small_int, cMinThresh=thresh, cmin=thresh,
                     harris=maybe(st.booleans())), {}),
    "max2d": (call(grey), {}),
    # hough
    "ihough": (call(grey, Nd=maybe(st.integers(-1, 100)), Nth=maybe(st.integers(-1, 100)),
                    edgeThresh=thresh, border=small_int, houghThresh=thresh,
                    radius=maybe(st.floats(-1, 20)), interpWidth=maybe(st.integers(-1, 9))), {}),
    "houghpeaks": (st.tuples(
        st.tuples(st.builds(lambda im, nd, nth: Call("ihough", (im,), {"Nd": nd, "Nth": nth}),
                            arrays(st.tuples(side1, side1), lo=0, hi=1),
                            st.integers(2, 40), st.integers(1, 40)),
                  small_int),
        kw(houghThresh=thresh, radius=maybe(st.floats(-1, 20)),
           interpWidth=maybe(st.integers(-1, 9)))), {}),
    "ihough_xy": (call(maybe(st.one_of(point_pairs(), point_pairs(dims=3))),
                       maybe(st.one_of(st.tuples(st.integers(-20, 0), st.integers(0, 20)),
                                       st.tuples(st.floats(-20, 0), st.floats(-5, 20),
                                                 st.integers(-1, 40)))),
                       maybe(st.integers(-1, 60))), {}),
    # matching
    "zncc": (call(grey, grey), {}),
    "isimilarity": (call(grey, grey, maybe(st.tuples(small_int, small_int)),
                         maybe(st.tuples(small_int, small_int)), small_int), {}),
    "imatch": (call(grey, grey, small_int, small_int, maybe(st.integers(-1, 6)),
                    maybe(st.one_of(st.integers(-1, 6),
                                    st.tuples(*[st.integers(-6, 6)] * 4)))), {}),
    "subpixel": (call(grey, maybe(st.one_of(st.none(), small_int)),
                      maybe(st.one_of(st.none(), small_int))), {}),
    # colour
    "rgb2xyz": (st.one_of(call(rgb, split=maybe(st.booleans())),
                          call(grey, grey, grey)), {"backends": True}),
    "yuv2rgb": (call(grey, maybe(st.one_of(st.none(), grey)), maybe(st.one_of(st.none(), grey)),
                     color_range=maybe(st.sampled_from(["limited", "full", "bogus"])),
                     bits=maybe(st.sampled_from([8, 10, 16, 0, 7]))), {}),
    "yuv2rgb2": (call(grey, maybe(st.one_of(st.none(), grey)), maybe(st.one_of(st.none(), grey)),
                      color_range=maybe(st.sampled_from(["limited", "full", "bogus"])),
                      bits=maybe(st.sampled_from([8, 10, 16, 0, 7]))), {}),
    "blackbody": (call(lam, maybe(st.one_of(st.floats(-10, 1e5),
                                             arrays(st.tuples(st.integers(0, 4)))))), {}),
    "ccdresponse": (call(lam), {}),
    "ccxyz": (call(lam, maybe(st.one_of(st.none(), arrays(st.tuples(st.integers(0, 8)))))), {}),
    "cmfxyz": (call(lam), {}),
    "rluminos": (call(lam), {}),
    "solar": (call(lam, maybe(st.sampled_from(["global", "direct", "extraterrestrial", "x"]))),
              {}),
    # kernels
    "kgauss": (call(sigma, maybe(st.one_of(st.none(), st.integers(-1, 20)))), {}),
    "kdgauss": (call(sigma, maybe(st.one_of(st.none(), st.integers(-1, 20)))), {}),
    "klog": (call(sigma, maybe(st.one_of(st.none(), st.integers(-1, 20)))), {}),
    "kdog": (call(sigma, sigma, maybe(st.one_of(st.none(), st.integers(-1, 20)))), {}),
    "kcircle": (call(maybe(st.one_of(st.floats(-2, 30), st.tuples(st.floats(-2, 10),
                                                                   st.floats(-2, 10)))),
                     maybe(st.one_of(st.none(), st.integers(-1, 40)))), {}),
    # multiview
    "homography": (call(points2_many, points2_many,
                        maybe(st.sampled_from(["lsq", "svd", "pinv", "eig", "ransac", "x"])),
                        maybe(st.integers(-1, 50)), thresh, rng=st.just(0)), {}),
    "fmatrix": (call(points2_many, points2_many,
                     maybe(st.sampled_from(["lsq", "svd", "eig", "ransac", "x"])),
                     maybe(st.integers(-1, 50)), thresh, rng=st.just(0)), {}),
    "frefine": (call(H3, points2_many, points2_many), {}),
    "epidist": (call(H3, points2, points2), {}),
    "homtrans": (call(maybe(st.one_of(matrices((3, 3)), matrices((4, 4)))),
                      maybe(st.one_of(point_pairs(), point_pairs(dims=3)))), {}),
    "invhomog": (call(H3, maybe(st.one_of(st.none(), st.tuples(thresh, thresh)))), {}),
    # cameras
    "camera": (call(C34, maybe(point_pairs(dims=3)), maybe(st.one_of(st.none(), T4)),
                    maybe(st.one_of(st.none(), T4))), {}),
    "camcalp": (st.tuples(st.one_of(st.tuples(st.builds(mvt.pulnix)),
                                    st.tuples(st.builds(mvt.pulnix), T4),
                                    st.tuples(junk, T4)), st.just({})), {}),
    "camcalp_c": (st.tuples(st.one_of(st.tuples(st.builds(mvt.pulnix)),
                                      st.tuples(st.builds(mvt.pulnix), T4)), st.just({})), {}),
    "camcald": (call(maybe(st.one_of(point_pairs(dims=5, max_n=10),
                                     arrays(st.tuples(st.integers(0, 9), st.integers(0, 6)))))),
                {}),
    "camcalt": (call(maybe(point_pairs(dims=5, max_n=10)),
                     maybe(st.one_of(arrays(st.just((6,)), lo=-1, hi=1000),
                                     arrays(st.tuples(st.integers(0, 8)))))), {}),
    "invcamcal": (call(C34), {}),
    "visjac_p": (call(maybe(st.one_of(point_pairs(), arrays(st.just((2,))))),
                      maybe(st.one_of(st.floats(-1, 10), arrays(st.tuples(st.integers(0, 12))))),
                      maybe(st.one_of(st.none(), st.floats(-1, 1e3), st.builds(mvt.pulnix)))),
                 {}),
    "transl": (call(maybe(st.one_of(st.floats(), arrays(st.tuples(st.integers(0, 4))))),
                    maybe(st.floats()), maybe(st.floats())), {}),
    "trotx": (call(maybe(st.floats())), {}),
    "troty": (call(maybe(st.floats())), {}),
    "trotz": (call(maybe(st.floats())), {}),
    "mkcube": (call(maybe(st.floats(-1e3, 1e3)),
                    maybe(st.one_of(st.tuples(st.floats(), st.floats(), st.floats()),
                                    arrays(st.tuples(st.integers(0, 4)))))), {}),
    "mkcube2": (call(maybe(st.floats(-1e3, 1e3)),
                     maybe(st.one_of(st.tuples(st.floats(), st.floats(), st.floats()),
                                     arrays(st.tuples(st.integers(0, 4)))))), {}),
    # patterns
    "testpattern": (st.tuples(st.tuples(
        maybe(st.sampled_from(["rampx", "rampy", "sinx", "siny", "dots", "squares", "line", "x"])),
        maybe(st.one_of(st.integers(-1, 40), st.tuples(st.integers(-1, 30),
                                                       st.integers(-1, 30)))),
        *[st.floats(-10, 40)] * 2), st.just({})), {}),
    # display without interaction
    "iroi": (call(images, maybe(st.one_of(
        st.tuples(st.tuples(small_int, small_int), st.tuples(small_int, small_int)),
        arrays(st.just((2, 2)), lo=-3, hi=20)))).filter(lambda c: c[0][1] is not None),
        {"dtype": "same"}),                                   # corners=None is interactive
    # writers: the result is the bytes written
    "savepnm": (call(st.just(TmpFile()), images,
                     maybe(st.one_of(st.none(), st.text(max_size=5)))), {}),
    "saveinr": (call(st.just(TmpFile()), images), {}),
    "yuvwrite": (call(st.just(TmpFile()), st.lists(grey, min_size=0, max_size=3),
                      chroma=maybe(st.sampled_from(["420jpeg", "444", "422", "mono", "x"])),
                      fps=maybe(st.floats(-1, 100)),
                      interlace=maybe(st.sampled_from(["p", "t", "b", "m", "x"]))), {}),
}


def test_every_public_function_is_fuzzed_or_excluded():
    names = set(mvt.__all__)
    assert names - EXCLUDED - set(CASES) == set(), "add a strategy or an exclusion with a reason"
    assert set(CASES) <= names and EXCLUDED <= names


def _small(args) -> bool:
    """Is the case small enough to run the plain Python kernels as well?"""
    stack, total = [args], 0
    while stack:
        v = stack.pop()
        if isinstance(v, Arr):
            total += v.a.size
        elif isinstance(v, (tuple, list)):
            stack.extend(v)
        elif isinstance(v, dict):
            stack.extend(v.values())
    return total <= 400


@pytest.mark.parametrize("name", sorted(CASES))
def test_fuzz_params(name, worker):
    strategy, options = CASES[name]

    @settings(max_examples=EXAMPLES, deadline=None, database=None, derandomize=DERANDOMIZE,
              suppress_health_check=list(HealthCheck))
    @given(strategy)
    def run(case):
        args, kwargs = case
        problems = worker.run({"func": name, "args": args, "kwargs": kwargs,
                               "dtype": options.get("dtype"),
                               "rtol": options.get("rtol", 1e-12),
                               "backends": options.get("backends", True) and _small(args)})
        assume(problems != ["__invalid__"])
        assert not problems, f"{name}(*{args!r}, **{kwargs!r}):\n" + "\n".join(problems)

    run()


def _child_env() -> dict:
    """The environment of a Python child under test: this folder (the worker) and the folder of
    the mvt under test (a source tree, an editable build or an installed wheel: never the
    repository's root in front of an installed mvt) on its path; under make sanitize, with the
    runtime. Run it from this folder (``cwd=HERE``), which holds no mvt."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(HERE), str(Path(mvt.__file__).resolve().parents[1]), env.get("PYTHONPATH", "")])
    if env.get("MVT_SANITIZE_PRELOAD"):
        env["LD_PRELOAD"] = env["MVT_SANITIZE_PRELOAD"]
    return env


# -- regression tests of what the fuzzing found -------------------------------------------------

@pytest.mark.parametrize("func", [
    lambda a: mvt.imorph(a, np.ones((1, 1)), "max"),
    lambda a: mvt.iopen(a, np.ones((1, 1))),
    lambda a: mvt.iclose(a, np.ones((1, 1))),
])
@pytest.mark.parametrize("values, dtype", [([[0.1, 1e300]], ">f8"), ([[2**40 + 1, -3]], ">i8")])
def test_byte_swapped_input_keeps_its_values_and_gives_a_native_result(func, values, dtype):
    # found by test_fuzz_params: a big-endian float64 went through imorph as float32 (0.1 and
    # 1e300 -> inf), a big-endian int64 as int32 (wrapped), and the result came back big-endian
    a = np.array(values, dtype=dtype)
    got = func(a)
    assert got.dtype == np.dtype(dtype).newbyteorder("=") and got.dtype.isnative
    np.testing.assert_array_equal(got, np.array(values, dtype=dtype[1:]))


RAGGED = [1, [2]]


@pytest.mark.parametrize("call, name", [
    (lambda: mvt.homtrans(RAGGED, np.zeros((1, 2))), "homtrans"),
    (lambda: mvt.blackbody(RAGGED, 5000), "blackbody"),
    (lambda: mvt.yuv2rgb(np.zeros((2, 2), np.uint8), RAGGED, RAGGED), "yuv2rgb"),
    (lambda: mvt.rgb2xyz(RAGGED), "rgb2xyz"),
    (lambda: mvt.ihough_xy(np.zeros((1, 2)), [0, RAGGED], 4), "ihough_xy"),
    (lambda: mvt.ihist(np.zeros((2, 2)), range=(0.0, RAGGED)), "ihist"),
    (lambda: mvt.kcircle(RAGGED), "kcircle"),
    (lambda: mvt.iblobs(np.zeros((2, 2), bool), area=RAGGED), "iblobs"),
    (lambda: mvt.isobel(np.zeros((3, 3)), RAGGED), "isobel"),
    (lambda: mvt.imatch(np.zeros((5, 5)), np.zeros((5, 5)), 2, 2, 1, RAGGED), "imatch"),
    (lambda: mvt.testpattern("rampx", RAGGED), "testpattern"),
    (lambda: mvt.mkcube(1, RAGGED), "mkcube"),
    (lambda: mvt.trainseg(np.ones((2, 2, 3)), mask=RAGGED), "trainseg"),
    (lambda: mvt.visjac_p([1.0, 2.0], RAGGED), "visjac_p"),
])
def test_ragged_lists_are_refused_naming_the_function(call, name):
    # found by test_fuzz_params: NumPy's "setting an array element with a sequence" came
    # through, naming neither the function nor the argument
    with pytest.raises((TypeError, ValueError), match=f"^{name}: argument"):
        call()


@pytest.mark.parametrize("call, name", [
    (lambda: mvt.kcircle(0.0, 10**20), "kcircle: argument 'w' must be <="),
    (lambda: mvt.kgauss(1e300), "kgauss: argument 'w' must be <="),
    (lambda: mvt.kdog(1, 2, 10**12), "kdog: argument 'w' must be <="),
    (lambda: mvt.ihough_xy(np.zeros((0, 2)), (0, 1), 10**20), "ihough_xy: an accumulator"),
    (lambda: mvt.ihough(np.ones((4, 4)), Nd=10**10, Nth=10**10), "ihough: an accumulator"),
    (lambda: mvt.kmeans(np.arange(5.0), 10**20), "kmeans: argument 'N' must be <="),
    # found by the atheris filters harness
    (lambda: mvt.ismooth(np.ones((3, 3)), 1e300), "ismooth: argument 'sigma'"),
    (lambda: mvt.ipyramid(np.ones((3, 3)), 1e300), "ipyramid: argument 'sigma'"),
    (lambda: mvt.ishrink(np.ones((3, 3)), 1e300), "ishrink: argument 'sigma'"),
    (lambda: mvt.icanny(np.ones((3, 3)), 1e300), "icanny: argument 'sigma'"),
    (lambda: mvt.iharris(np.ones((9, 9)), sigma=1e300), "iharris: argument 'sigma'"),
])
def test_huge_sizes_are_refused_naming_the_function(call, name):
    # found by test_fuzz_params: NumPy's "Maximum allowed size exceeded", naming no function
    with pytest.raises(ValueError, match=f"^{name}"):
        call()


@pytest.mark.parametrize("sigma", [1e-300, 1e-80, 1e100])
def test_klog_sigma_beyond_float64_is_a_value_error(sigma):
    # found by test_fuzz_params: ZeroDivisionError (sigma**4 underflowed) or OverflowError
    with pytest.raises(ValueError, match="^klog: argument 'sigma'"):
        mvt.klog(sigma, 2)


def test_trainseg_errors_name_trainseg():
    # found by test_fuzz_params: the messages named the helper rgmap_add
    with pytest.raises(ValueError, match="^trainseg: argument 'rgb'"):
        mvt.trainseg(np.zeros((0, 0, 3)), np.zeros((0, 2)))
    with pytest.raises(ValueError, match="^trainseg: argument 'pixels'"):
        mvt.trainseg(np.ones((2, 2, 3)), [[5, 5]])


@pytest.mark.parametrize("func", ["iopen", "iclose"])
def test_huge_repeat_counts_finish(func):
    # found by test_fuzz_params: iclose(im, se, 10**20) looped 10**20 times (killed after 20 s)
    code = ("import numpy as np, mvt; im = np.arange(20, dtype=np.uint8).reshape(4, 5); "
            f"a = mvt.{func}(im, np.ones((3, 3)), 10**20); b = mvt.{func}(im, np.ones((3, 3)), 9); "
            f"c = mvt.{func}(im, [[0, 0, 1]], 10**20 + 3, edge='wrap'); "
            "assert np.array_equal(a, b) and c.shape == im.shape; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, cwd=str(HERE), env=_child_env())
    assert out.stdout.strip() == "ok", out.stderr


def test_repeat_uses_the_period_of_a_cycle():
    from mvt.morphology.morph import _repeat

    calls = []

    def step(a):
        calls.append(1)
        return np.roll(a, 1)                               # period 5

    a = np.arange(5)
    assert np.array_equal(_repeat(step, a, 10**20 + 3), np.roll(a, 3))
    assert len(calls) <= 10


def test_iharris_huge_tiling_is_the_same_as_one_tile_per_pixel():
    # found by test_fuzz_params: tiling=10**20 looped over 10**40 tiles
    im = mvt.testpattern("squares", 24, 8, 3)
    a = mvt.iharris(im, tiling=10**20, nfeat=None)
    b = mvt.iharris(im, tiling=24, nfeat=None)
    assert len(a) == len(b) > 0 and np.array_equal(a.x, b.x) and np.array_equal(a.y, b.y)


def test_zncc_does_not_depend_on_memory_layout():
    # found by test_fuzz_params: the last bit of the score differed for Fortran-ordered input
    a = np.array([[0, 1, 1], [1, 1, 1], [1, 1, 1], [1, 1, 1]], np.uint8)
    b = np.array([[1, 1, 0], [1, 1, 1], [1, 1, 1], [1, 1, 1]], np.uint8)
    assert mvt.zncc(np.asfortranarray(a), np.asfortranarray(b)) == mvt.zncc(a, b)


@pytest.mark.parametrize("op", ["var", "skew", "kurt"])
@pytest.mark.parametrize("edge", ["none", "trim", "border"])
def test_ivar_of_a_fortran_ordered_image(op, edge):
    # found by the atheris morphology harness (compiled kernels): an (11, 5, 1) Fortran-ordered
    # image, a 13x16 element, edge 'none': the two-pass kernel got a Fortran-ordered plane and
    # pythran refused it (TypeError naming no function)
    im = np.asfortranarray(np.full((11, 5, 1), 5.0))          # constant: the two-pass path
    se = np.ones((13, 16)) if edge == "none" else np.ones((1, 2))
    got = mvt.ivar(im, se, op, edge)
    np.testing.assert_array_equal(got, mvt.ivar(np.ascontiguousarray(im), se, op, edge))
    assert op != "var" or not got.any()                       # skew, kurt: 0/0


HOUGH_FAR = """
import numpy as np, mvt
from mvt._kernels import load
pts = np.array([[-2.35e-185, -4.3179110103331720e42], [-4.318e42, -4.318e42], [3.0, 4.0]])
H = mvt.ihough_xy(pts, [-10.8, 39.2, 93], 93)
theta = np.arange(93) * (np.pi / 93)
h = load("_hough", "python").hough_vote(pts[:, 0].copy(), pts[:, 1].copy(), np.ones(3),
                                        np.cos(theta), np.sin(theta), -10.8, 50.0 / 92, 93)
assert np.array_equal(H.h, h), "differs from the plain Python kernel"
print("ok")
"""


def test_hough_votes_of_far_points_stay_inside_the_accumulator():
    # found by the atheris hough harness under ASan: a point at 4e42 made int(d) overflow
    # int64 in the compiled kernel, a negative row, and a write before the accumulator
    out = subprocess.run([sys.executable, "-c", HOUGH_FAR], capture_output=True, text=True,
                         timeout=300, cwd=str(HERE), env=_child_env())
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_second_campaign_findings():
    # atheris (compiled kernels): irank of a Fortran-ordered image reached its kernel (TypeError
    # from pythran); ihough with Nd=1 divided by zero; iharris distance=1e300 overflowed int64
    im = np.asfortranarray(np.arange(24, dtype=np.uint8).reshape(4, 6))
    np.testing.assert_array_equal(mvt.irank(im, 1, np.ones((1, 1)), 256, "trim"), im)
    with pytest.raises(ValueError, match="^ihough: argument 'Nd' must be >= 2"):
        mvt.ihough(np.eye(6), Nd=1)
    sq = mvt.testpattern("squares", 24, 8, 3)
    far = mvt.iharris(sq, distance=1e300, nfeat=None)
    assert len(far) == 1 and len(far) == len(mvt.iharris(sq, distance=1e3, nfeat=None))


def test_houghpeaks_huge_radius_suppresses_all_but_the_strongest():
    # found by the atheris hough harness: radius=1e300 raised OverflowError (radius ** 2)
    H = mvt.ihough(mvt.testpattern("squares", 32, 16, 5), Nd=20, Nth=20)
    p = mvt.houghpeaks(H, 5, radius=1e300)
    assert p.shape == (1, 3) and np.array_equal(p, mvt.houghpeaks(H, 1, radius=1e300))
    # found by test_fuzz_params: interpWidth=10**20 reached NumPy ("Maximum allowed size")
    np.testing.assert_array_equal(mvt.houghpeaks(H, 3, interpWidth=10**20 + 1),
                                  mvt.houghpeaks(H, 3, interpWidth=41))
