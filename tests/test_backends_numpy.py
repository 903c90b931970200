"""The numpy backend (``mvt/_kernels/NAME_np.py``): the same functions as the kernel sources,
the same results as the kernels (CONVENTIONS 5) on the cases the wrappers' own backend tests
reach least (error offsets, windows outside the image, long windows, adjacency pairs), the
choice of backend by ``MVT_BACKEND``, the warning when nothing is compiled, and every notebook
run on the numpy backend.

Each comparison runs the numpy module and a reference backend on the same small input, with
fresh outputs, and requires identical results: the python backend (the kernel source itself,
in the interpreter) always, and the compiled one where it is built.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

import mvt
from mvt._kernels import _compiled, load
from mvt.filters._conv import sepconv_band

ROOT = Path(__file__).resolve().parents[1]
# the kernels meson builds (mvt/_kernels/meson.build's list)
KERNELS = sorted(re.findall(r"'(\w+)'", re.search(
    r"^kernels = \[(.*?)\]", (ROOT / "mvt" / "_kernels" / "meson.build").read_text(),
    re.S | re.M).group(1)))
REFERENCES = ["python"] + (["pythran"] if _compiled("_pnm") is not None else [])


def _exports(name: str) -> dict[str, list[str]]:
    """The functions ``#pythran export``-ed by the kernel source NAME.py and their arguments."""
    text = (ROOT / "mvt" / "_kernels" / f"{name}.py").read_text()
    exported = set(re.findall(r"^#pythran export (\w+)\(", text, re.M))
    tree = ast.parse(text)
    return {f.name: [a.arg for a in f.args.args] for f in tree.body
            if isinstance(f, ast.FunctionDef) and f.name in exported}


def test_every_kernel_has_a_numpy_module():
    assert len(KERNELS) >= 15
    # _builds.py is what meson writes from _builds.py.in (a staged or hand-made tree has it)
    sources = {p.stem for p in (ROOT / "mvt" / "_kernels").glob("_*.py")
               if not p.stem.endswith(("_py", "_np")) and p.stem not in ("__init__", "_builds")}
    assert sources == set(KERNELS)
    for name in KERNELS:
        assert (ROOT / "mvt" / "_kernels" / f"{name}_np.py").is_file(), name


@pytest.mark.parametrize("name", KERNELS)
def test_numpy_module_mirrors_the_kernel_signatures(name):
    # a change to a kernel's exported functions or their arguments must be made here too
    exports = _exports(name)
    assert exports, name
    module = load(name, "numpy")
    assert module.__name__ == f"mvt._kernels.{name}_np"
    assert sorted(module.__all__) == sorted(exports)
    for func, args in exports.items():
        params = list(inspect.signature(getattr(module, func)).parameters)
        assert params == args, (name, func)


def _same(name: str, func: str, ref: str, *args, outs: tuple[int, ...] = ()) -> None:
    """Call ``func`` of the numpy module and of ``ref`` on copies of ``args`` (the arguments
    at the positions ``outs`` are outputs, written in place) and require identical results."""
    results = []
    for backend in ("numpy", ref):
        a = [x.copy() if isinstance(x, np.ndarray) else x for x in args]
        r = getattr(load(name, backend), func)(*a)
        results.append((r, [a[i] for i in outs]))
    (r0, o0), (r1, o1) = results
    for x, y in zip(o0, o1, strict=True):
        np.testing.assert_array_equal(x, y)
    r0 = r0 if isinstance(r0, tuple) else (r0,)
    r1 = r1 if isinstance(r1, tuple) else (r1,)
    assert len(r0) == len(r1)
    for x, y in zip(r0, r1, strict=True):
        if isinstance(y, np.ndarray):
            assert isinstance(x, np.ndarray) and x.dtype == y.dtype, (x, y)
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("ref", REFERENCES)
@pytest.mark.parametrize("text", [
    b"1 2 3\n4 5 6\n",
    b"  12\t0 7 # a comment 99 x\n 8 9 10 11",       # a comment, stray bytes inside it
    b"1 2 x 3",                                       # a stray byte
    b"1 2 300 4 5",                                   # a number above maxval
    b"1 2 0000000000000000000000000000007 8 9 10",    # leading zeros: 7
    b"1 2 99999999999999999999999 4",                 # far too large
    b"1 2 3 4 5 6 7 x",                               # the stray byte after the last number
    b"1 2",                                           # the buffer ends first
    b"#only a comment",
    b"1#2\r3 4 5 6 7",
    b"",
])
def test_pnm_parse_matches(ref, text):
    buf = np.frombuffer(b"P2 # header\n" + text, np.uint8)
    for count in (0, 1, 3, 6):
        _same("_pnm", "parse_ascii", ref, buf, np.int64(12), np.int64(count), np.int64(255))
    _same("_pnm", "parse_ascii", ref, buf, np.int64(len(buf)), np.int64(2), np.int64(255))


@pytest.mark.parametrize("ref", REFERENCES)
def test_rank_runs_matches_with_and_without_outside_samples(ref):
    rng = np.random.default_rng(5)
    runs = np.array([[0, 1, 2], [1, 0, 4], [2, 1, 2], [3, 2, 1]], np.int64)  # total 9
    for dtype, sentinel in ((np.uint8, 255), (np.uint16, 65535), (np.int32, -1)):
        a = rng.integers(0, 40, (12, 15)).astype(dtype)
        for order in (1, 5, 9):
            _same("_rank", "rank_runs", ref, a, runs, 40, 4, order, 9, sentinel,
                  np.zeros((9, 12), dtype), outs=(7,))
        b = a.copy()
        b[:2] = sentinel                 # edge 'none': outside samples, and empty windows
        b[:, :3] = sentinel
        for order in (1, 5, 9):
            _same("_rank", "rank_runs", ref, b, runs, 40, 4, order, 9, sentinel,
                  np.zeros((9, 12), dtype), outs=(7,))


@pytest.mark.parametrize("ref", REFERENCES)
def test_window_sums_and_minima_long_windows(ref):
    # windows longer than the kernel's SHORT take its block sums and van Herk minima
    rng = np.random.default_rng(6)
    a = rng.normal(size=(31, 40)) * 1e3
    for n in (3, 9, 12, 31):
        _same("_morph", "sum_rows", ref, a, n, np.zeros((31, 41 - n)), outs=(2,))
        _same("_morph", "sum_cols", ref, a, n, np.zeros((32 - n, 40)), outs=(2,))
        for dtype in (np.uint8, np.int64, np.float64):
            b = (a if dtype == np.float64 else np.abs(a) % 200).astype(dtype)
            _same("_morph", "min_cols", ref, b, n, np.zeros((32 - n, 40), dtype), outs=(2,))
    runs = np.array([[0, 2, 0], [1, 0, 1], [2, 0, 1], [3, 1, 2]], np.int64)
    lengths = np.array([3, 11, 9], np.int64)
    _same("_morph", "sum_runs", ref, a, runs, lengths, np.zeros((28, 29)), outs=(3,))


@pytest.mark.parametrize("ref", REFERENCES)
def test_small_rectangle_kernels_match(ref):
    # min_rect with rows and columns outside the image (-1 in the maps, edge 'none': the
    # origin's row stands in, the fill is the identity) and an odd number of output rows;
    # var_rect with 'wrap' maps wider than the image and windows that take two passes.
    from mvt.morphology._window import pad_maps, parse_se

    rng = np.random.default_rng(8)
    a = rng.integers(0, 256, (9, 4)).astype(np.uint8)
    for maximum, fill in ((False, 255), (True, 0)):
        for n, m in ((4, 5), (2, 1), (3, 3), (5, 2)):
            rows, lft, rgt = pad_maps(a.shape, parse_se(np.ones((n, m)), "t"), "none")
            assert (rows < 0).any() and (m < 2 or (lft < 0).any() or (rgt < 0).any())
            _same("_rect", "min_rect", ref, a, rows, lft, rgt, np.array([fill], np.uint8),
                  maximum, n, m, np.zeros(a.shape, np.uint8), outs=(8,))
    b = rng.normal(size=(7, 5))
    b[:, 3:] += 1e6
    for n, m in ((5, 5), (8, 8), (2, 3)):
        rows, lft, rgt = pad_maps(b.shape, parse_se(np.ones((n, m)), "t"), "wrap")
        _same("_rect", "var_rect", ref, b, rows, lft, rgt, 0.5, 1e4, n, m, np.zeros((7, 5)),
              outs=(8,))


@pytest.mark.parametrize("ref", REFERENCES)
def test_moments_exact_matches(ref):
    rng = np.random.default_rng(7)
    a = rng.normal(size=(10, 12))
    valid = (rng.random((10, 12)) > 0.3).astype(np.uint8)
    valid[:3, :4] = 0                        # an empty window
    runs = np.array([[0, 0, 3], [1, 1, 2], [2, 0, 3]], np.int64)
    ys, xs = np.divmod(np.arange(80, dtype=np.int64), 10)
    _same("_morph", "moments_exact", ref, a, valid, runs, ys, xs, np.zeros((80, 5)), outs=(5,))


@pytest.mark.parametrize("ref", REFERENCES)
@pytest.mark.parametrize("seed", range(4))
def test_labelling_runs_pairs_and_enclosure_match(ref, seed):
    rng = np.random.default_rng(seed)
    im = (rng.random((13, 17)) < [[0.3], [0.5], [0.6]][seed % 3]).astype(np.uint8)
    im[4:9, 5:11] = 2
    im[6, 7] = 0                         # a hole in a region, enclosed
    flat = im.ravel()
    _same("_label", "row_runs", ref, flat, 13, 17)
    start, end, value, rowptr = load("_label", "python").row_runs(flat, 13, 17)
    for join in ("runs4", "runs8"):
        out = np.full(13 * 17, -1, np.int32)
        _same("_label", join, ref, start, end, value, rowptr, 13, 17, out, outs=(6,))
        n, pa, pb = getattr(load("_label", "python"), join)(start, end, value, rowptr, 13, 17,
                                                          out)
        assert out.min() == 1 and out.max() == n     # every pixel written
        _same("_regions", "enclosure", ref, pa, pb, int(n))


@pytest.mark.parametrize("ref", REFERENCES)
def test_moments_match(ref):
    rng = np.random.default_rng(8)
    lab = rng.integers(1, 6, (9, 14)).astype(np.int32)
    lab[lab == 4] = 3                    # label 4 absent
    _same("_moments", "moments", ref, lab, 5)
    _same("_moments", "moments_weighted", ref, lab, 5, rng.random((9, 14)))


@pytest.mark.parametrize("ref", REFERENCES)
def test_hough_vote_and_edge_points_match(ref):
    rng = np.random.default_rng(9)
    x, y, w = rng.random(300) * 30, rng.random(300) * 20, rng.random(300)
    th = np.linspace(-np.pi / 2, np.pi / 2, 17, endpoint=False)
    for dmin, dinc, nd in ((-30.0, 1.0, 80), (0.0, 0.7, 25), (-3.0, 1.3, 40)):
        _same("_hough", "hough_vote", ref, x, y, w, np.cos(th), np.sin(th), dmin, dinc, nd)
    mag = rng.normal(size=(11, 9))
    for border in (0, 1, 4, 6):
        _same("_hough", "edge_points", ref, mag, 0.5, border)


@pytest.mark.parametrize("ref", REFERENCES)
def test_harris_kernels_match(ref):
    rng = np.random.default_rng(10)
    im = rng.random((2, 19, 23))
    kc, kr = np.array([1.0, 2.0, 1.0]) / 4, np.array([0.5, 0.0, -0.5])
    g = np.exp(-np.arange(-3.0, 4.0) ** 2 / 2)
    g /= g.sum()
    for harris in (True, False):
        _same("_harris", "harris_separable", ref, im, kc, kr, g, 0.04, harris,
              *(np.zeros((19, 23)) for _ in range(4)), outs=(6, 7, 8, 9))
    _same("_harris", "conv_rows", ref, im[0], g)
    _same("_harris", "conv_cols", ref, im[0], np.arange(1.0, 7.0))
    _same("_harris", "local_maxima", ref, im[0], 2, 0.3)
    order = rng.permutation(200)
    xs, ys = rng.integers(0, 50, 200)[order], rng.integers(0, 40, 200)[order]
    for distance, nfeat in ((5.0, 30), (0.0, 10), (12.0, 1000)):
        _same("_harris", "select_separated", ref, xs, ys, distance, nfeat, 40, 50,
              max(int(np.ceil(distance)), 1))


@pytest.mark.parametrize("ref", REFERENCES)
@pytest.mark.parametrize("sigma", [0.5, 1.0])
def test_harris_one_pass_smoothing_matches(ref, sigma):
    # kgauss of sigma 0.5 and 1 (3 and 5 taps) takes the kernel's one-pass smoothing loops
    # (_vsmooth, _hsmooth, issue 27); the numpy module adds the taps a pass at a time: the
    # same sums, bit for bit, also on images narrower or shorter than the kernel, at the ends
    # of the rows and at the edges of the kernel's bands of 16 rows
    rng = np.random.default_rng(11)
    w = int(np.ceil(2 * sigma))
    g = np.exp(-np.arange(-w, w + 1.0) ** 2 / (2 * sigma**2))
    g /= g.sum()
    kc, kr = np.ones(3) / 3, np.array([-1.0, 0.0, 1.0])
    for shape in ((1, 1, 1), (1, 2, 7), (1, 5, 5), (1, 6, 4), (2, 37, 41), (1, 40, 3)):
        im = rng.random(shape) * 255
        for harris in (True, False):
            _same("_harris", "harris_separable", ref, im, kc, kr, g, 0.04, harris,
                  *(np.zeros(shape[1:]) for _ in range(4)), outs=(6, 7, 8, 9))


@pytest.mark.parametrize("ref", REFERENCES)
def test_match_kernels_match(ref):
    rng = np.random.default_rng(11)
    t = rng.random((5, 7))
    t -= t.mean()
    region = rng.random((5 + 8, 7 + 6))
    region[:6, :9] = 0.25                 # windows with no variation
    _same("_match", "zncc_search", ref, t, float((t * t).sum()), region, np.zeros((9, 7)),
          outs=(3,))


def _run(code: str, **env: str) -> subprocess.CompletedProcess:
    base = {k: v for k, v in os.environ.items()
            if k not in ("MVT_BACKEND", "MVT_PURE_PYTHON", "MVT_REQUIRE_COMPILED")}
    # the mvt under test (a source tree, an editable build or an installed wheel), from a
    # working directory where no other mvt is found first
    base["PYTHONPATH"] = str(Path(mvt.__file__).resolve().parents[1])
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**base, **env}, cwd=tempfile.gettempdir(), timeout=120)


# No compiled kernels: every import of mvt._kernels.NAME (but the plain copies) fails, as in
# a build without a compiler.
_NO_COMPILER = """
import importlib.abc, sys
class _Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.startswith("mvt._kernels._") and not name.endswith(("_py", "_np")):
            raise ImportError(name)
sys.meta_path.insert(0, _Block())
"""

_USE = """
import logging, warnings
logging.basicConfig(format="LOG %(name)s %(levelname)s %(message)s")
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import numpy as np
    import mvt
    backend = mvt.BACKEND
    mvt.ismooth(np.ones((9, 9)), 1)
    mvt.irank(np.ones((9, 9)), 2, np.ones((3, 3)))
print(backend, mvt.SIMD, mvt._kernels.load("_sepconv").__name__)
for w in caught:
    print("WARN", w.category.__name__, w.message)
"""


def test_no_compiler_warns_once_and_uses_numpy():
    out = _run(_NO_COMPILER + _USE)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "numpy none mvt._kernels._sepconv_np"
    warned = [s for s in lines if s.startswith("WARN")]
    assert len(warned) == 1 and warned[0].startswith("WARN UserWarning mvt: the compiled")
    logged = [s for s in out.stderr.splitlines() if s.startswith("LOG mvt WARNING")]
    assert len(logged) == 1
    for text in (warned[0], logged[0]):
        assert "slower" in text and "pip install mvt-vision" in text
        assert "C++ compiler" in text and "MVT_BACKEND=numpy" in text


@pytest.mark.parametrize(("env", "expected"), [
    ({"MVT_BACKEND": "numpy"}, "numpy none mvt._kernels._sepconv_np"),
    ({"MVT_BACKEND": " NumPy "}, "numpy none mvt._kernels._sepconv_np"),
    ({"MVT_BACKEND": "python"}, "python none mvt._kernels._sepconv_py"),
    ({"MVT_PURE_PYTHON": "1"}, "python none mvt._kernels._sepconv_py"),
    ({"MVT_PURE_PYTHON": "1", "MVT_BACKEND": "python"}, "python none mvt._kernels._sepconv_py"),
])
def test_a_chosen_backend_is_used_without_a_warning(env, expected):
    for prefix in ("", _NO_COMPILER):
        out = _run(prefix + _USE, **env)
        assert out.returncode == 0, out.stderr
        assert out.stdout.splitlines() == [expected]
        assert "LOG" not in out.stderr


@pytest.mark.parametrize(("env", "message"), [
    ({"MVT_BACKEND": "fortran"}, "MVT_BACKEND must be one of"),
    ({"MVT_BACKEND": "numpy", "MVT_PURE_PYTHON": "1"}, "disagree"),
    ({"MVT_BACKEND": "numpy", "MVT_REQUIRE_COMPILED": "1"}, "MVT_REQUIRE_COMPILED"),
])
def test_bad_backend_settings_are_refused(env, message):
    out = _run("import mvt; mvt.BACKEND", **env)
    assert out.returncode != 0 and message in out.stderr


def test_compiled_backend_asked_for_but_not_built():
    out = _run(_NO_COMPILER + "import mvt; mvt.BACKEND", MVT_BACKEND="pythran")
    assert out.returncode != 0
    assert "MVT_BACKEND=pythran but the compiled kernels are not built" in out.stderr


def test_compiled_backend_chosen_where_built():
    if "pythran" not in REFERENCES:
        pytest.skip("the compiled kernels are not built here")
    out = _run("import mvt; print(mvt.BACKEND)", MVT_BACKEND="pythran")
    assert out.stdout.strip() == "pythran"


def test_load_names_the_backend_modules():
    assert load("_laplace", "numpy").__name__ == "mvt._kernels._laplace_np"
    assert load("_laplace", "python").__name__ == "mvt._kernels._laplace_py"
    with pytest.raises(ValueError, match="load: backend must be one of"):
        load("_laplace", "cuda")
    assert importlib.import_module("mvt._kernels").BACKENDS[-2:] == ("numpy", "python")


NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs_on_the_numpy_backend(path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    monkeypatch.setenv("MVT_BACKEND", "numpy")
    monkeypatch.delenv("MVT_REQUIRE_COMPILED", raising=False)
    monkeypatch.delenv("MVT_PURE_PYTHON", raising=False)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]))
    nb = nbformat.read(path, as_version=4)
    # the first cell reports the backend, so that a run on another one cannot pass unseen
    nb.cells.insert(0, nbformat.v4.new_code_cell(
        "import mvt\nassert mvt.BACKEND == 'numpy', mvt.BACKEND"))
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(path.parent)}})
    client.execute()


def test_sobel_bands_do_not_change_the_result(monkeypatch):
    module = load("_sobel", "numpy")
    p = np.pad(np.random.default_rng(13).random((37, 300)) * 255, 1)
    results = []
    for band_bytes in (1, 1 << 14, 1 << 40):
        monkeypatch.setattr(module, "_BAND_BYTES", band_bytes)
        ih, iv, mag = (np.full((37, 300), np.nan) for _ in range(3))
        module.sobel_xy(p, ih, iv)
        module.sobel_mag(p, mag)
        results.append((ih, iv, mag))
    for got in results[1:]:
        for a, b in zip(got, results[0], strict=True):
            np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(results[0][2], np.hypot(results[0][0], results[0][1]),
                               rtol=1e-15)


@pytest.mark.parametrize("name", ["_sepconv", "_canny"])
def test_inner_bands_do_not_change_the_result(name, monkeypatch):
    # the numpy forms work through the image in cache-sized bands of rows: any band height
    # gives the same numbers (the python reference is too slow for images that wide)
    module = load(name, "numpy")
    rng = np.random.default_rng(12)
    im = (rng.random((45, 700)) * 255).astype(np.uint8)
    g = np.exp(-np.arange(-3.0, 4.0) ** 2 / 4)
    d = np.array([0.5, 0.25, 0.0, -0.25, -0.5])
    results = []
    for band_bytes in (1, 1 << 14, 1 << 40):
        monkeypatch.setattr(module, "_BAND_BYTES", band_bytes)
        out = np.zeros(im.shape)
        if name == "_sepconv":
            sepconv_band(module, im, g, g[:5], 1, 1, 0, out)
            results.append((out, None))
        else:
            s = np.array([0.1, 0.2, 0.4, 0.2, 0.1])
            results.append((out, module.edges(im, np.zeros((0, 0)), s, d, 0, im.shape[0], out)))
    for out, best in results[1:]:
        np.testing.assert_array_equal(out, results[0][0])
        assert best == results[0][1]
    if "pythran" in REFERENCES:
        out = np.zeros(im.shape)
        if name == "_sepconv":
            sepconv_band(load(name, "pythran"), im, g, g[:5], 1, 1, 0, out)
        else:
            load(name, "pythran").edges(im, np.zeros((0, 0)), np.array([0.1, 0.2, 0.4, 0.2, 0.1]),
                                        d, 0, 45, out)
        np.testing.assert_array_equal(out, results[0][0])


@pytest.mark.parametrize("ref", REFERENCES)
@pytest.mark.parametrize(("d", "k", "weighted"), [(1, 1, False), (1, 4, False), (1, 3, True),
                                                  (3, 5, False), (3, 2, True), (5, 7, False)])
def test_kmeans_step_matches(ref, d, k, weighted):
    rng = np.random.default_rng(d * 10 + k)
    # runs of one cluster (as neighbouring pixels are), exact ties between centres, and labels
    # that change or not from the previous step
    data = np.repeat(rng.integers(0, 6, (60, d)).astype(np.float64), 3, axis=0)
    centres = rng.integers(0, 6, (k, d)).astype(np.float64)
    centres[-1] = centres[0]  # a tie: the first centre wins
    weights = rng.integers(1, 4, data.shape[0]).astype(np.float64) if weighted else np.empty(0)
    labels = rng.integers(-1, k, data.shape[0]).astype(np.int64)
    _same("_kmeans", "assign", ref, data, centres, weights, labels, np.empty((k, d)),
          np.empty(k), outs=(3, 4, 5))
