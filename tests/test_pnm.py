"""loadpgm, loadppm, savepnm: round trips, the Netpbm rules, and malformed files."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import mvt
from mvt._kernels import load
from mvt.data import path as data_path
from mvt.io import FormatError

shapes = st.tuples(st.integers(1, 12), st.integers(1, 12))


def write(path, data: bytes):
    path.write_bytes(data)
    return str(path)


# -- round trips -----------------------------------------------------------------------------
@given(hnp.arrays(st.sampled_from([np.uint8, np.uint16]), shapes))
def test_grey_round_trip_is_bit_exact(tmp_path_factory, im):
    path = tmp_path_factory.mktemp("rt") / "a.pgm"
    mvt.savepnm(path, im)
    out = mvt.loadpgm(path)
    assert out.dtype == im.dtype
    np.testing.assert_array_equal(out, im)


@given(hnp.arrays(st.sampled_from([np.uint8, np.uint16]), shapes.map(lambda s: (*s, 3))))
def test_colour_round_trip_is_bit_exact(tmp_path_factory, im):
    path = tmp_path_factory.mktemp("rt") / "a.ppm"
    mvt.savepnm(path, im, comment="colour\nsecond line")
    out = mvt.loadppm(path)
    assert out.dtype == im.dtype
    np.testing.assert_array_equal(out, im)


def test_sixteen_bit_samples_are_big_endian(tmp_path):
    path = tmp_path / "b.pgm"
    mvt.savepnm(path, np.array([[0x0102, 0xA0B0]], np.uint16))
    assert path.read_bytes() == b"P5\n2 1\n65535\n\x01\x02\xa0\xb0"


def test_header_and_comment_layout(tmp_path):
    path = tmp_path / "c.pgm"
    mvt.savepnm(path, np.array([[1, 2, 3]], np.uint8), comment="made by mvt")
    assert path.read_bytes() == b"P5\n# made by mvt\n3 1\n255\n\x01\x02\x03"


def test_float_image_scaled_by_255(tmp_path):
    path = tmp_path / "f.pgm"
    mvt.savepnm(path, np.array([[0.0, 0.2, 0.5, 1.0]]))
    np.testing.assert_array_equal(mvt.loadpgm(path), [[0, 51, 128, 255]])
    mvt.savepnm(path, np.zeros((2, 2)))           # R2 gave NaN for a constant image
    np.testing.assert_array_equal(mvt.loadpgm(path), np.zeros((2, 2)))


def test_bool_and_other_integer_types(tmp_path):
    path = tmp_path / "g.pgm"
    mvt.savepnm(path, np.array([[True, False]]))
    np.testing.assert_array_equal(mvt.loadpgm(path), [[255, 0]])
    mvt.savepnm(path, np.array([[7, 200]], np.int64))
    assert mvt.loadpgm(path).dtype == np.uint8
    mvt.savepnm(path, np.array([[7, 2000]], np.int32))
    np.testing.assert_array_equal(mvt.loadpgm(path), [[7, 2000]])


@pytest.mark.parametrize("im, words", [
    (np.array([[0.0, 1.5]]), r"must lie in \[0, 1\]"),
    (np.array([[-0.1, 0.5]]), r"\[-0.1, 0.5\]"),
    (np.array([[np.nan]]), "NaN"),
    (np.array([[-1, 3]]), "0..65535"),
    (np.array([[70000]]), "0..65535"),
    (np.zeros((2, 2, 4), np.uint8), "3 planes"),
    (np.zeros(5, np.uint8), "2-D or 3-D"),
])
def test_savepnm_refuses_what_it_cannot_write_faithfully(tmp_path, im, words):
    path = tmp_path / "x.pgm"
    path.write_bytes(b"precious")
    with pytest.raises(ValueError, match=words):
        mvt.savepnm(path, im)
    assert path.read_bytes() == b"precious"


def test_failed_write_leaves_existing_file(tmp_path, monkeypatch):
    path = tmp_path / "keep.pgm"
    mvt.savepnm(path, np.full((4, 4), 9, np.uint8))
    before = path.read_bytes()

    def fail(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr("mvt.io.pnm.np.ascontiguousarray", fail)
    with pytest.raises(OSError, match="disk full"):
        mvt.savepnm(path, np.zeros((4, 4), np.uint8))
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["keep.pgm"]


def test_savepnm_argument_types(tmp_path):
    with pytest.raises(TypeError, match="savepnm: argument 'fname'"):
        mvt.savepnm(3, np.zeros((2, 2), np.uint8))
    with pytest.raises(TypeError, match="savepnm: argument 'comment'"):
        mvt.savepnm(tmp_path / "a.pgm", np.zeros((2, 2), np.uint8), comment=5)


# -- reading the format's variants -----------------------------------------------------------
def test_plain_pgm_with_comments_everywhere(tmp_path):
    data = (b"P2\n# first\n3 # width then\n# more\n 2\n# maxval next\n15\n"
            b"0 1 2\n# in raster\n13 14 15\n")
    im = mvt.loadpgm(write(tmp_path / "p.pgm", data))
    assert im.dtype == np.uint8
    np.testing.assert_array_equal(im, [[0, 1, 2], [13, 14, 15]])


def test_plain_ppm(tmp_path):
    data = b"P3 2 1 1000 1 2 3   999 1000 0"
    im = mvt.loadppm(write(tmp_path / "p.ppm", data))
    assert im.dtype == np.uint16 and im.shape == (1, 2, 3)
    np.testing.assert_array_equal(im[0], [[1, 2, 3], [999, 1000, 0]])


def test_raw_with_small_maxval(tmp_path):
    im = mvt.loadpgm(write(tmp_path / "s.pgm", b"P5 2 2 7\n\x00\x07\x03\x01"))
    np.testing.assert_array_equal(im, [[0, 7], [3, 1]])


def test_raw_raster_may_start_with_whitespace_bytes(tmp_path):
    # exactly one whitespace ends the header: the next byte (here '\n' = 10) is a sample
    im = mvt.loadpgm(write(tmp_path / "w.pgm", b"P5 2 1 255\n\n\x20"))
    np.testing.assert_array_equal(im, [[10, 32]])


def test_timespec_comment(tmp_path):
    data = b"P5\n# TIMESPEC 1700000000 500000000\n1 1 255\n\x05"
    im, t = mvt.loadpgm(write(tmp_path / "t.pgm", data), timestamp=True)
    assert im.tolist() == [[5]] and t == pytest.approx(1700000000.5)
    _, t2 = mvt.loadpgm(write(tmp_path / "u.pgm", b"P5 1 1 255\n\x05"), timestamp=True)
    assert np.isnan(t2)


def test_extension_is_appended_and_glob_stacks(tmp_path):
    for k in range(3):
        mvt.savepnm(tmp_path / f"seq{k}.pgm", np.full((2, 3), k, np.uint8))
    assert mvt.loadpgm(tmp_path / "seq1").tolist() == [[1] * 3] * 2
    stack = mvt.loadpgm(str(tmp_path / "seq*.pgm"))
    assert stack.shape == (2, 3, 3)
    np.testing.assert_array_equal(stack[0, 0], [0, 1, 2])
    im, t = mvt.loadpgm(str(tmp_path / "seq*"), timestamp=True)
    assert im.shape == (2, 3, 3) and t.shape == (3,)


def test_ppm_glob_gives_4d_and_n_selects(tmp_path):
    for k in range(2):
        mvt.savepnm(tmp_path / f"c{k}.ppm", np.full((2, 2, 3), k + 1, np.uint8))
    assert mvt.loadppm(str(tmp_path / "c*.ppm")).shape == (2, 2, 3, 2)
    assert mvt.loadppm(str(tmp_path / "c*.ppm"), 1)[0, 0, 0] == 2
    mvt.savepnm(tmp_path / "d.ppm", np.zeros((1, 1, 3), np.uint8))
    assert mvt.loadppm(tmp_path / "d").shape == (1, 1, 3)
    with pytest.raises(ValueError, match="loadppm: argument 'n' must be <= 1"):
        mvt.loadppm(str(tmp_path / "c*.ppm"), 2)


def test_glob_of_different_sizes_is_an_error(tmp_path):
    mvt.savepnm(tmp_path / "a1.pgm", np.zeros((2, 2), np.uint8))
    mvt.savepnm(tmp_path / "a2.pgm", np.zeros((3, 2), np.uint8))
    with pytest.raises(ValueError, match="differ in size"):
        mvt.loadpgm(str(tmp_path / "a*.pgm"))


def test_missing_file_and_wrong_kind(tmp_path):
    with pytest.raises(FileNotFoundError, match="loadpgm: no file matches"):
        mvt.loadpgm(tmp_path / "nothing")
    mvt.savepnm(tmp_path / "rgb.ppm", np.zeros((2, 2, 3), np.uint8))
    with pytest.raises(FormatError, match="use loadppm"):
        mvt.loadpgm(tmp_path / "rgb.ppm")
    with pytest.raises(TypeError, match="loadpgm: argument 'fname'"):
        mvt.loadpgm(None)


def test_real_image_reads_as_the_original():
    im = mvt.loadpgm(data_path("camera.pgm"))
    assert im.shape == (512, 512) and im.dtype == np.uint8
    assert 0 <= im.min() < 20 and im.max() > 240


# -- malformed files -------------------------------------------------------------------------
@pytest.mark.parametrize("data, offset, words", [
    (b"", 0, "unknown magic"),
    (b"P7 1 1 255\n\x00", 0, "unknown magic"),
    (b"P5", 2, "ends before the header's width"),
    (b"P5 2", 4, "ends before the header's height"),
    (b"P5 2 x 255\n", 5, "height must be a positive integer, got b'x'"),
    (b"P5 -2 2 255\n", 3, "width must be a positive integer"),
    (b"P5 2 2 0\n", 7, "maxval must be 1..65535, got 0"),
    (b"P5 2 2 65536\n", 7, "maxval must be 1..65535, got 65536"),
    (b"P5 0 2 255\n", 3, "width must be at least 1"),
    (b"P5 2 2 255", 10, "no raster"),
    (b"P5 2 2 255x\x00\x00\x00\x00", 10, "unexpected byte b'x' after the maxval 255"),
    (b"P5 2a 2 255\n", 4, "unexpected byte b'a' after the width 2"),
    (b"P5 2 2 255\n\x00\x00\x00", 14, "raster truncated.*needs 4 bytes, the file has 3"),
    (b"P5 2 2 65535\n" + b"\x00" * 7, 20, "needs 8 bytes"),
    (b"P5 99999 99999 255\n\x00", 20, "raster truncated"),
    (b"P5 12345678901 1 255\n", 3, "11 digits"),
    (b"P5 2 1 7\n\x03\x09", 10, "sample 9 exceeds maxval 7"),
    (b"P2 2 2 255\n1 2 3", 16, "needs 4 samples, the file can hold at most 3"),
    (b"P2 2 2 255\n1 2 3   ", 19, "raster truncated: 3 of 4 samples present"),
    (b"P2 2 1 255\n1 256", 13, "expected a sample 0..255, got b'256'"),
    (b"P2 2 1 255\n1 -2", 13, "expected a sample"),
    (b"P2 3 1 255\n1 2 x3", 15, "expected a sample"),
    (b"P2 100000 100000 255\n1 2", 24, "the file can hold at most"),
])
def test_malformed_files_raise_format_error_with_offset(tmp_path, data, offset, words):
    path = write(tmp_path / "bad.pgm", data)
    with pytest.raises(FormatError) as info:
        mvt.loadpgm(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.filename == path and err.offset == offset, str(err)
    assert re.search(words, err.reason), err.reason
    assert f"byte offset {offset}" in str(err) and path in str(err)


# -- the kernel: compiled and plain Python agree -----------------------------------------------
def _reference_parse(data: bytes, start: int, count: int, maxval: int):
    """An independent reading of the plain raster with regular expressions."""
    values, pos = [], start
    token = re.compile(rb"(?:[ \t\n\v\f\r]+|#[^\r\n]*)*")
    while len(values) < count:
        pos = token.match(data, pos).end()
        if pos >= len(data):
            return values, pos, -1
        m = re.compile(rb"\d+").match(data, pos)
        if not m:
            return values, pos, pos
        if int(m.group()) > maxval:
            return values, pos, pos
        values.append(int(m.group()))
        pos = m.end()
    return values, pos, -1


@given(st.binary(max_size=60) | st.lists(
    st.sampled_from([b"0", b"7", b"255", b"256", b" ", b"\n", b"#c\n", b"12", b"x", b"\t"]),
    max_size=30).map(b"".join), st.integers(0, 12), st.sampled_from([1, 255, 65535]))
def test_ascii_kernel_backends_agree_with_reference(backend, data, count, maxval):
    kernel = load("_pnm", backend)
    buf = np.frombuffer(data, np.uint8) if data else np.zeros(0, np.uint8)
    values, n, end, err = kernel.parse_ascii(buf, 0, count, maxval)
    ref_values, ref_end, ref_err = _reference_parse(data, 0, count, maxval)
    assert values.tolist()[:n] == ref_values and n == len(ref_values)
    assert err == ref_err
    if err < 0:
        assert end == ref_end
    other = load("_pnm", "python").parse_ascii(buf, 0, count, maxval)
    assert [v.tolist() if hasattr(v, "tolist") else v for v in other] == \
           [values.tolist(), n, end, err]
