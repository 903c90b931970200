"""The shared pieces: argument checks (mvt._util), record collections (mvt._records),
atomic writes and FormatError (mvt.io._format), data files (mvt.data), the kernels' threads
(mvt._kernels)."""

from __future__ import annotations

import doctest
import os
import pickle
import threading

import numpy as np
import pytest

import mvt
from mvt import _kernels
from mvt._records import RecordArray
from mvt._util import (
    check_choice,
    check_image,
    check_int,
    check_points,
    check_real,
    new_image,
    round_half_away,
)
from mvt.data import path as data_path
from mvt.io import FormatError, atomic_write


def test_check_image_accepts_every_real_dtype():
    for dt in (bool, np.uint8, np.uint16, np.int32, np.int64, np.float32, np.float64):
        assert check_image(np.zeros((2, 3), dt), "f").dtype == dt


@pytest.mark.parametrize("im, exc, words", [
    (None, TypeError, "f: argument 'im' must be an image array \\(bool, integer or float\\), "
                      "got None"),
    ("x.png", TypeError, "got 'x.png'"),
    (np.zeros((2, 2), complex), TypeError, "of real numbers, got an array .* complex128"),
    (np.zeros(4), ValueError, "must be a 2-D or 3-D image, got an array of shape \\(4,\\)"),
    (np.zeros((0, 3)), ValueError, "at least 1x1"),
])
def test_check_image_errors(im, exc, words):
    with pytest.raises(exc, match=words):
        check_image(im, "f")


def test_check_image_planes():
    with pytest.raises(ValueError, match="3 planes"):
        check_image(np.zeros((2, 2, 4)), "f", planes=3)


def test_scalar_checks():
    assert check_int(5.0, "f", "n") == 5 and isinstance(check_int(np.int16(3), "f", "n"), int)
    with pytest.raises(ValueError, match="f: argument 'n' must be >= 2, got 1"):
        check_int(1, "f", "n", min=2)
    with pytest.raises(TypeError):
        check_int(True, "f", "n")
    assert check_real(np.float32(2.5), "f", "x") == 2.5
    with pytest.raises(ValueError, match="finite"):
        check_real(float("inf"), "f", "x")
    assert check_choice("BORDER", ("border", "wrap"), "f", "edge") == "border"
    with pytest.raises(ValueError, match="'border', 'wrap'"):
        check_choice("zero", ("border", "wrap"), "f", "edge")


def test_check_points():
    assert check_points([1, 2], "f", "p").shape == (1, 2)
    with pytest.raises(ValueError, match="NaN"):
        check_points([[1, np.nan]], "f", "p")
    with pytest.raises(ValueError, match="at least 4 points"):
        check_points(np.zeros((3, 2)), "f", "p", min_rows=4)


def test_new_image_small_is_numpys():
    a = new_image((3, 4), np.uint16)
    assert a.shape == (3, 4) and a.dtype == np.uint16 and a.flags.owndata
    z = new_image((5, 2), zero=True)
    assert z.dtype == np.float64 and z.flags.owndata and not z.any()


def test_new_image_margin_off_for_sanitizers(monkeypatch):
    # issue 26: with the margin, an overrun of the result lands in memory ASan thinks is valid
    from mvt import _util

    monkeypatch.setattr(_util, "_FRESH_BYTES", 1 << 10)
    monkeypatch.setenv("MVT_NO_ALIGN_MARGIN", "1")
    a = new_image((64, 64), np.float64)
    assert a.flags.owndata and a.base is None and a.shape == (64, 64)
    monkeypatch.setenv("MVT_NO_ALIGN_MARGIN", "0")
    assert new_image((64, 64), np.float64).base is not None


@pytest.mark.parametrize("shape, dtype", [((2048, 2048), np.float64), ((1030, 1029, 3), np.uint8),
                                          ((4096, 1025), np.float32)])
@pytest.mark.parametrize("zero", [False, True])
def test_new_image_large_starts_on_a_huge_page(monkeypatch, shape, dtype, zero):
    from mvt import _util

    monkeypatch.delenv("MVT_NO_ALIGN_MARGIN", raising=False)   # make sanitize sets it
    if np.prod(shape) * np.dtype(dtype).itemsize < _util._FRESH_BYTES:
        monkeypatch.setattr(_util, "_FRESH_BYTES", 1 << 20)   # keep the test small
    a = new_image(shape, dtype, zero=zero)
    assert a.shape == shape and a.dtype == dtype
    assert a.flags.c_contiguous and a.flags.writeable
    assert a.ctypes.data % (2 << 20) == 0
    base = a.base
    assert base.nbytes == a.nbytes + (2 << 20) and np.shares_memory(a, base)
    if zero:
        assert not a.any()
    a[...] = 7                                   # the whole view is usable memory
    assert a.reshape(-1)[-1] == 7 and a.reshape(-1)[0] == 7


def test_round_half_away_matches_matlab():
    np.testing.assert_array_equal(round_half_away([-2.5, -1.5, -0.5, 0.5, 1.5, 2.5, 0.4]),
                                  [-3, -2, -1, 1, 2, 3, 0])
    # the doubles next to 0.5, and 2^52 - 0.5, where adding 0.5 before flooring rounds wrongly
    below = 0.49999999999999994
    np.testing.assert_array_equal(round_half_away([below, -below, 2.0**52 - 0.5, np.inf, -np.inf]),
                                  [0, 0, 2.0**52, np.inf, -np.inf])


def test_record_array():
    r = RecordArray({"area": [3, 4, 5], "x": [1.0, 2.0, 3.0], "grad": np.eye(3)},
                    record_name="Blob")
    assert len(r) == 3 and r[1].area == 4 and isinstance(r[1].area, int)
    np.testing.assert_array_equal(r.x, [1, 2, 3])
    np.testing.assert_array_equal(r[2].grad, [0, 0, 1])
    assert r[-1].x == 3.0
    sub = r[r.area > 3]
    assert isinstance(sub, RecordArray) and len(sub) == 2 and sub[0].area == 4
    assert [b.area for b in r] == [3, 4, 5]
    assert "Blob" in repr(r[0]) and "<table>" in r._repr_html_() and "area" in repr(r)
    nan = RecordArray({"shape": [np.nan, 0.5], "label": [1, 2]})
    assert nan == RecordArray({"shape": [np.nan, 0.5], "label": [1, 2]}) and nan[0] == nan[0]
    assert nan != RecordArray({"shape": [np.nan, 0.6], "label": [1, 2]})
    with pytest.raises(AttributeError, match="no field 'perimeter'"):
        _ = r.perimeter
    with pytest.raises(IndexError):
        r[3]
    with pytest.raises(ValueError, match="different lengths"):
        RecordArray({"a": [1, 2], "b": [1]})
    with pytest.raises(ValueError):
        r.x[0] = 7      # read-only results
    with pytest.raises(AttributeError):
        r.x = [0, 0, 0]


def test_format_error_names_file_and_offset():
    e = FormatError("a.pgm", 17, "bad")
    assert isinstance(e, ValueError) and str(e) == "a.pgm at byte offset 17: bad"
    e2 = pickle.loads(pickle.dumps(e))
    assert (e2.filename, e2.offset, e2.reason) == ("a.pgm", 17, "bad")


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    target = tmp_path / "f.bin"
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError):
        with atomic_write(target) as f:
            f.write(b"new, half written")
            raise RuntimeError("disk full")
    assert target.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["f.bin"]
    with atomic_write(target) as f:
        f.write(b"new")
    assert target.read_bytes() == b"new"
    assert os.listdir(tmp_path) == ["f.bin"]


def test_atomic_write_new_file_gets_normal_permissions(tmp_path):
    with atomic_write(tmp_path / "g.bin") as f:
        f.write(b"x")
    assert (tmp_path / "g.bin").stat().st_mode & 0o044  # readable by others, not 0600


def test_data_files():
    assert data_path("camera.pgm").is_file()
    with pytest.raises(FileNotFoundError, match="no data file"):
        data_path("lena.pgm")


def test_unknown_top_level_name():
    with pytest.raises(AttributeError, match="no attribute 'nosuch'"):
        _ = mvt.nosuch


def test_validation_report_files(tmp_path):
    import json

    from mvt.validation.harness import Row, compare, write_report

    rows = [compare("f", "ref.f", "input a", [1.0, 2.0], [1.0, 2.5], tolerance=0.1),
            compare("g", "ref.g", "input b", np.float32(1), 1.0, tolerance=np.float64(0),
                    intended_difference="documented")]
    rows = [Row(**{**r.asdict(), "check": f"chap.{r.function}"}) for r in rows]
    assert rows[0].max_error == 0.5 and not rows[0].passed and rows[1].passed
    write_report(rows, tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert [s["function"] for s in summary] == ["f", "g"]
    assert set(summary[0]) == {"function", "reference", "input", "max_error", "tolerance",
                               "passed", "intended_difference", "kind", "tests"}
    assert summary[0]["passed"] is False and summary[1]["intended_difference"] == "documented"
    page = (tmp_path / "index.html").read_text()
    assert "FAIL" in page and "documented" in page and "2 comparisons, 1 passed, 1 failed" in page
    assert compare("h", "r", "i", np.zeros(2), np.zeros(3), 1.0).max_error == float("inf")


@pytest.fixture
def threads():
    previous = mvt.get_num_threads()
    yield
    mvt.set_num_threads(previous)


@pytest.mark.parametrize("rows, ns, n, bands", [
    (10, 5.0, 3, [(0, 3), (3, 6), (6, 10)]),
    (10, 5.0, 1, [(0, 10)]),
    (2, 5.0, 4, [(0, 1), (1, 2)]),              # no more bands than rows
    (64, 0.1, 8, [(0, 64)]),                    # 0.64 ms: too little for two bands
    (64, 0.2, 8, [(0, 32), (32, 64)]),          # each band at least 0.5 ms
])
def test_run_bands_covers_the_rows_once_in_threads(threads, rows, ns, n, bands):
    mvt.set_num_threads(n)
    seen = []
    lock = threading.Lock()

    def body(y0, y1):
        with lock:
            seen.append((y0, y1, threading.current_thread()))  # kept: never reused

    _kernels.run_bands(body, rows, 100_000, ns)
    assert sorted(b[:2] for b in seen) == bands
    assert len({b[2] for b in seen}) == len(bands)
    assert (0, bands[0][1], threading.current_thread()) in seen  # the first band in the caller


def test_run_bands_raises_what_a_band_raised(threads):
    mvt.set_num_threads(2)

    def body(y0, y1):
        if y0 > 0:
            raise ZeroDivisionError(f"band {y0}")

    with pytest.raises(ZeroDivisionError, match="band 5"):
        _kernels.run_bands(body, 10, 100_000, 5.0)


def test_set_num_threads(threads, monkeypatch):
    assert mvt.set_num_threads(3) >= 1
    assert mvt.set_num_threads(np.int64(2)) == 3
    assert mvt.get_num_threads() == 2
    monkeypatch.setenv("MVT_NUM_THREADS", "5")
    assert mvt.set_num_threads(None) == 2
    assert mvt.get_num_threads() == 5
    monkeypatch.delenv("MVT_NUM_THREADS")
    mvt.set_num_threads(None)
    assert mvt.get_num_threads() == len(os.sched_getaffinity(0))


@pytest.mark.parametrize("n, exc, words", [
    ("2", TypeError, "set_num_threads: argument 'n' must be an integer or None, got str"),
    (2.0, TypeError, "got float"),
    (True, TypeError, "got bool"),
    (0, ValueError, "set_num_threads: argument 'n' must be at least 1, got 0"),
])
def test_set_num_threads_errors(threads, n, exc, words):
    with pytest.raises(exc, match=words):
        mvt.set_num_threads(n)


@pytest.mark.parametrize("text", ["0", "-1", "two", "1.5"])
def test_bad_num_threads_variable(threads, monkeypatch, text):
    monkeypatch.setenv("MVT_NUM_THREADS", text)
    words = f"mvt: MVT_NUM_THREADS must be a positive integer, got '{text}'"
    with pytest.raises(ValueError, match=words):
        mvt.set_num_threads(None)


def test_kernels_doctests(threads):
    result = doctest.testmod(_kernels)
    assert result.attempted >= 3 and result.failed == 0
