"""loadinr / saveinr: INRIMAGE-4 files (manual: loadinr, saveinr)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import mvt
from mvt.io import FormatError


def inr_file(lines: list[str], data: bytes, block: int = 256, terminator: bytes = b"##}\n"
             ) -> bytes:
    """An INRIMAGE-4 file laid out as the standard says, built independently of mvt."""
    text = ("#INRIMAGE-4#{\n" + "".join(line + "\n" for line in lines)).encode()
    pad = block - (len(text) + len(terminator)) % block
    return text + b"\n" * (pad % block) + terminator + data


def write(tmp_path, content: bytes, name: str = "f.inr"):
    path = tmp_path / name
    path.write_bytes(content)
    return path


# -- reading files laid out by hand ------------------------------------------------------------

def test_reads_standard_header_with_padding_lines(tmp_path):
    # R2 crashed on the blank lines before '##}'; XDIM is columns, YDIM rows.
    data = np.arange(6, dtype=">f4").tobytes()
    path = write(tmp_path, inr_file(["XDIM=3", "YDIM=2", "ZDIM=1", "VDIM=1", "TYPE=float",
                                     "PIXSIZE=32 bits", "SCALE=2**0", "CPU=sun"], data))
    im = mvt.loadinr(path)
    assert im.dtype == np.float32
    np.testing.assert_array_equal(im, [[0, 1, 2], [3, 4, 5]])


def test_little_endian_cpu_names(tmp_path):
    for cpu in ("decm", "alpha", "pc"):
        data = np.array([1, 256, 65535], dtype="<u2").tobytes()
        path = write(tmp_path, inr_file(["XDIM=3", "YDIM=1", "TYPE=unsigned fixed",
                                         "PIXSIZE=16 bits", f"CPU={cpu}"], data))
        np.testing.assert_array_equal(mvt.loadinr(path), [[1, 256, 65535]])


def test_big_endian_cpu_names(tmp_path):
    for cpu in ("sun", "sgi"):
        data = np.array([-2, 70000], dtype=">i4").tobytes()
        path = write(tmp_path, inr_file(["XDIM=1", "YDIM=2", "TYPE=signed fixed",
                                         "PIXSIZE=32 bits", f"CPU={cpu}"], data))
        im = mvt.loadinr(path)
        assert im.dtype == np.int32
        np.testing.assert_array_equal(im, [[-2], [70000]])


def test_double_and_byte_types(tmp_path):
    path = write(tmp_path, inr_file(["XDIM=2", "YDIM=1", "TYPE=float", "PIXSIZE=64 bits",
                                     "CPU=decm"], np.array([0.5, -1e300], "<f8").tobytes()))
    np.testing.assert_array_equal(mvt.loadinr(path), [[0.5, -1e300]])
    # 8-bit samples have no byte order: CPU may be absent
    path = write(tmp_path, inr_file(["XDIM=2", "YDIM=2", "TYPE=unsigned fixed",
                                     "PIXSIZE=8 bits"], bytes([0, 1, 254, 255])))
    np.testing.assert_array_equal(mvt.loadinr(path), np.array([[0, 1], [254, 255]], np.uint8))


def test_vector_and_volume_axes(tmp_path):
    # VDIM samples of a pixel are stored together; ZDIM planes one after another.
    raw = np.arange(2 * 2 * 3 * 2, dtype=np.uint8)  # Z=2, Y=2, X=3, V=2 in file order
    path = write(tmp_path, inr_file(["XDIM=3", "YDIM=2", "ZDIM=2", "VDIM=2",
                                     "TYPE=unsigned fixed", "PIXSIZE=8 bits"], raw.tobytes()))
    im = mvt.loadinr(path)
    assert im.shape == (2, 3, 2, 2)  # rows, columns, V, Z
    # pixel (row 1, column 2) of plane 1, component 0: file index ((1*2 + 1)*3 + 2)*2 + 0
    assert im[1, 2, 0, 1] == ((1 * 2 + 1) * 3 + 2) * 2
    path = write(tmp_path, inr_file(["XDIM=3", "YDIM=2", "VDIM=3", "TYPE=unsigned fixed",
                                     "PIXSIZE=8 bits"], bytes(range(18))))
    rgb = mvt.loadinr(path)
    assert rgb.shape == (2, 3, 3)
    np.testing.assert_array_equal(rgb[0, 1], [3, 4, 5])


def test_header_of_two_blocks(tmp_path):
    comment = ["#" + "c" * 200]  # comments are allowed and push the header past 256 bytes
    data = np.array([7], ">f4").tobytes()
    content = inr_file(comment + ["XDIM=1", "YDIM=1", "TYPE=float", "PIXSIZE=32 bits",
                                  "CPU=sun"], data)
    assert len(content) == 512 + 4
    assert mvt.loadinr(write(tmp_path, content))[0, 0] == 7


def test_reads_release2_files(tmp_path):
    # R2's saveinr: a bare '#' line and zero padding, float32 on CPU=sun (square: no swap).
    text = b"#INRIMAGE-4#{\nXDIM=2\nYDIM=2\nZDIM=1\nVDIM=1\nTYPE=float\nPIXSIZE=32\n" \
           b"SCALE=2**0\nCPU=sun\n#\n"
    content = text + bytes(256 - len(text)) + np.array([1, 2, 3, 4], ">f4").tobytes()
    np.testing.assert_array_equal(mvt.loadinr(write(tmp_path, content)), [[1, 2], [3, 4]])


def test_extension_appended(tmp_path):
    write(tmp_path, inr_file(["XDIM=1", "YDIM=1", "TYPE=unsigned fixed", "PIXSIZE=8 bits"],
                             b"\x05"), "img.inr")
    assert mvt.loadinr(tmp_path / "img")[0, 0] == 5
    with pytest.raises(FileNotFoundError):
        mvt.loadinr(tmp_path / "missing")


# -- writing -----------------------------------------------------------------------------------

def test_saveinr_header_layout(tmp_path):
    im = np.arange(6, dtype=np.float32).reshape(2, 3)  # non-square: 2 rows, 3 columns
    mvt.saveinr(tmp_path / "a", im)
    content = (tmp_path / "a.inr").read_bytes()
    assert len(content) == 256 + 6 * 4
    header = content[:256]
    assert header.startswith(b"#INRIMAGE-4#{\n") and header.endswith(b"\n##}\n")
    lines = header.decode().split("\n")
    assert "XDIM=3" in lines and "YDIM=2" in lines  # R2 swapped these
    assert "TYPE=float" in lines and "PIXSIZE=32 bits" in lines and "CPU=sun" in lines
    np.testing.assert_array_equal(np.frombuffer(content[256:], ">f4"), np.arange(6))


def test_saveinr_types(tmp_path):
    cases = {np.uint8: ("unsigned fixed", 8), np.uint16: ("unsigned fixed", 16),
             np.int16: ("signed fixed", 16), np.float64: ("float", 64), np.bool_: (
                 "unsigned fixed", 8)}
    for dtype, (kind, bits) in cases.items():
        mvt.saveinr(tmp_path / "t.inr", np.zeros((1, 2), dtype))
        lines = (tmp_path / "t.inr").read_bytes()[:256].decode().split("\n")
        assert f"TYPE={kind}" in lines and f"PIXSIZE={bits} bits" in lines, dtype


def test_single_plane_reads_back_2d(tmp_path):
    mvt.saveinr(tmp_path / "p.inr", np.ones((2, 3, 1), np.uint8))
    assert mvt.loadinr(tmp_path / "p.inr").shape == (2, 3)


def test_saveinr_keeps_old_file_on_error(tmp_path):
    mvt.saveinr(tmp_path / "k.inr", np.ones((2, 2), np.uint8))
    before = (tmp_path / "k.inr").read_bytes()
    with pytest.raises(TypeError):
        mvt.saveinr(tmp_path / "k.inr", np.array([["a"]]))
    assert (tmp_path / "k.inr").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.inr"]


def test_saveinr_errors(tmp_path):
    with pytest.raises(TypeError, match="saveinr: argument 'fname'"):
        mvt.saveinr(3, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="saveinr: argument 'im'"):
        mvt.saveinr(tmp_path / "x", np.zeros(4))
    with pytest.raises(TypeError, match="saveinr: argument 'im'"):
        mvt.saveinr(tmp_path / "x", np.zeros((2, 2), complex))


@given(hnp.arrays(st.sampled_from([np.uint8, np.uint16, np.uint32, np.int8, np.int16, np.int32,
                                   np.int64, np.float32, np.float64]),
                  st.tuples(st.integers(1, 7), st.integers(1, 7)) | st.tuples(
                      st.integers(1, 5), st.integers(1, 5), st.integers(2, 4))))
def test_round_trip(tmp_path_factory, im):
    path = tmp_path_factory.mktemp("rt") / "r.inr"
    mvt.saveinr(path, im)
    back = mvt.loadinr(path)
    assert back.dtype == im.dtype and back.shape == im.shape
    np.testing.assert_array_equal(back, im)


@given(hnp.arrays(np.bool_, st.tuples(st.integers(1, 6), st.integers(1, 6))))
def test_round_trip_bool_as_uint8(tmp_path_factory, im):
    path = tmp_path_factory.mktemp("rb") / "b.inr"
    mvt.saveinr(path, im)
    back = mvt.loadinr(path)
    assert back.dtype == np.uint8
    np.testing.assert_array_equal(back, im.astype(np.uint8))


# -- bad files ---------------------------------------------------------------------------------

GOOD = ["XDIM=2", "YDIM=2", "TYPE=float", "PIXSIZE=32 bits", "CPU=sun"]
DATA = np.arange(4, dtype=">f4").tobytes()


@pytest.mark.parametrize("content, match", [
    (b"#INRIMAGE-3#{\n" + bytes(300), "not an INRIMAGE-4 file"),
    (b"", "not an INRIMAGE-4 file"),
    (inr_file(GOOD, DATA)[:100], "ends inside the header"),
    (inr_file(GOOD, DATA)[:-1], "data truncated"),
    (inr_file(GOOD, b""), "data truncated"),
    (inr_file(["XDIM=2", "TYPE=float", "PIXSIZE=32", "CPU=sun"], DATA), "no YDIM"),
    (inr_file(["XDIM=-2", "YDIM=2", "TYPE=float", "CPU=sun"], DATA), "XDIM must be a positive"),
    (inr_file(["XDIM=two", "YDIM=2", "TYPE=float", "CPU=sun"], DATA), "XDIM must be a positive"),
    (inr_file(["XDIM=0", "YDIM=2", "TYPE=float", "CPU=sun"], DATA), "XDIM must be at least 1"),
    (inr_file(["XDIM=99999999999999", "YDIM=2", "TYPE=float", "CPU=sun"], DATA), "too large"),
    (inr_file(["XDIM=100000000", "YDIM=100000000", "TYPE=float", "CPU=sun"], DATA),
     "data truncated"),
    (inr_file(["XDIM=2", "YDIM=2", "TYPE=complex", "CPU=sun"], DATA), "TYPE must be"),
    (inr_file(["XDIM=2", "YDIM=2", "TYPE=float", "PIXSIZE=16 bits", "CPU=sun"], DATA),
     "PIXSIZE must be one of 32, 64"),
    (inr_file(["XDIM=2", "YDIM=2", "TYPE=float", "PIXSIZE=32 bits", "CPU=vax"], DATA),
     "does not name a byte order"),
    (inr_file(["XDIM=2", "YDIM=2", "TYPE=float", "PIXSIZE=32 bits"], DATA),
     "does not name a byte order"),
    (inr_file(["XDIM 2", "YDIM=2"], DATA), "expected a KEY=value"),
    (inr_file(["XDIM=\xe92"], DATA), "expected a KEY=value|not ASCII"),
    (inr_file(GOOD, DATA, block=200), "not a multiple of 256"),
    (b"#INRIMAGE-4#{" + b"x" * 300, "does not end within 256 bytes|unexpected text"),
    (b"#INRIMAGE-4#{\nXDIM=1\n" + b"Y" * 400 + b"\n##}\n", "longer than 256 bytes"),
])
def test_malformed_files(tmp_path, content, match):
    path = write(tmp_path, content)
    with pytest.raises(FormatError, match=match) as info:
        mvt.loadinr(path)
    assert info.value.filename == str(path)
    assert isinstance(info.value.offset, int) and 0 <= info.value.offset <= len(content)


def test_truncation_offset_is_the_file_end(tmp_path):
    content = inr_file(GOOD, DATA)[:-3]
    with pytest.raises(FormatError) as info:
        mvt.loadinr(write(tmp_path, content))
    assert info.value.offset == len(content)
    assert "needs 16 bytes" in info.value.reason and "has 13" in info.value.reason


def test_field_error_offset_points_at_the_line(tmp_path):
    content = inr_file(["XDIM=2", "YDIM=abc", "TYPE=float", "CPU=sun"], DATA)
    with pytest.raises(FormatError) as info:
        mvt.loadinr(write(tmp_path, content))
    assert content[info.value.offset:].startswith(b"YDIM=abc")


def test_loadinr_argument_type():
    with pytest.raises(TypeError, match="loadinr: argument 'fname'"):
        mvt.loadinr(None)
