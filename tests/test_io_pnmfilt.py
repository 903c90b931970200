"""pnmfilt: images through external PNM filters, over real pipes (manual: pnmfilt)."""

from __future__ import annotations

import shutil
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import mvt
from mvt.io import FormatError

# A filter program written for the tests: reads a raw PGM/PPM on stdin, writes it back with the
# rows reversed (or misbehaves as asked on its command line).
FILTER = textwrap.dedent("""
    import sys, time
    mode = sys.argv[1] if len(sys.argv) > 1 else "flip"
    data = sys.stdin.buffer.read()
    if mode == "fail":
        sys.stderr.write("bad option -q\\n")
        sys.exit(3)
    if mode == "sleep":
        time.sleep(30)
    if mode == "garbage":
        sys.stdout.buffer.write(b"not an image")
        sys.exit(0)
    if mode == "nothing":
        sys.exit(0)
    if mode == "emit":  # write the bytes given (as a Python literal) on the command line
        import ast
        sys.stdout.buffer.write(ast.literal_eval(sys.argv[2]))
        sys.exit(0)
    if mode == "args":
        sys.stdout.buffer.write(("P2\\n%d 1\\n255\\n" % (len(sys.argv) - 2)).encode()
                                + " ".join(str(len(a)) for a in sys.argv[2:]).encode() + b"\\n")
        sys.exit(0)
    # header: magic, width, height, maxval, one whitespace byte
    fields, pos = [], 2
    while len(fields) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while data[pos:pos + 1].isdigit():
            pos += 1
        fields.append(int(data[start:pos]))
    pos += 1
    w, h, maxval = fields
    row = w * (3 if data[:2] == b"P6" else 1) * (2 if maxval > 255 else 1)
    rows = [data[pos + r * row: pos + (r + 1) * row] for r in range(h)]
    sys.stdout.buffer.write(data[:pos] + b"".join(reversed(rows)))
""")


@pytest.fixture(scope="module")
def flipper(tmp_path_factory):
    path = tmp_path_factory.mktemp("filter") / "flip.py"
    path.write_text(FILTER)
    return [sys.executable, str(path)]


def test_own_filter_grey_and_colour(flipper):
    grey = mvt.loadpgm(mvt.data.path("coins.pgm"))
    np.testing.assert_array_equal(mvt.pnmfilt(grey, flipper), grey[::-1])
    rgb = mvt.loadppm(mvt.data.path("coffee.ppm"))
    out = mvt.pnmfilt(rgb, flipper)
    assert out.dtype == np.uint8 and out.shape == rgb.shape
    np.testing.assert_array_equal(out, rgb[::-1])


@settings(max_examples=15)  # each example starts a Python process
@given(hnp.arrays(st.sampled_from([np.uint8, np.uint16]),
                  st.tuples(st.integers(1, 9), st.integers(1, 9))
                  | st.tuples(st.integers(1, 6), st.integers(1, 6), st.just(3))))
def test_round_trip_through_a_filter(flipper, im):
    out = mvt.pnmfilt(im, flipper)
    assert out.dtype == im.dtype
    np.testing.assert_array_equal(out, im[::-1])


def test_encoding_follows_savepnm(flipper):
    out = mvt.pnmfilt(np.array([[0.0, 0.5, 1.0]]), flipper)
    np.testing.assert_array_equal(out, np.array([[0, 128, 255]], np.uint8))
    np.testing.assert_array_equal(mvt.pnmfilt(np.array([[True, False]]), flipper), [[255, 0]])


def test_string_command_is_split_without_a_shell(flipper):
    # quoting keeps "a b" one word; '|' and '$HOME' reach the program as plain words
    cmd = f"{flipper[0]} {flipper[1]} args 'a b' '|' $HOME"
    out = mvt.pnmfilt(np.zeros((1, 1), np.uint8), cmd)
    np.testing.assert_array_equal(out, [[3, 1, 5]])


def test_failure_quotes_stderr(flipper):
    with pytest.raises(RuntimeError, match="exited with status 3: bad option -q"):
        mvt.pnmfilt(np.zeros((2, 2), np.uint8), flipper + ["fail"])


def test_timeout_kills_the_program(flipper):
    with pytest.raises(TimeoutError, match="did not finish within 0.5 s"):
        mvt.pnmfilt(np.zeros((2, 2), np.uint8), flipper + ["sleep"], timeout=0.5)


def test_output_that_is_not_pnm(flipper):
    with pytest.raises(FormatError, match="not a PNM file") as info:
        mvt.pnmfilt(np.zeros((2, 2), np.uint8), flipper + ["garbage"])
    assert "garbage" in info.value.filename  # the command stands for the file name
    with pytest.raises(FormatError, match="wrote nothing"):
        mvt.pnmfilt(np.zeros((2, 2), np.uint8), flipper + ["nothing"])


@pytest.mark.parametrize("output, expected", [
    # PBM: 1 is black; the result is True where white. P4 packs 8 pixels a byte, rows padded.
    (b"P4\n# bitmap\n10 2\n" + bytes([0b10100000, 0b01000000, 0b11111111, 0b11000000]),
     [[0, 1, 0, 1, 1, 1, 1, 1, 1, 0], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]]),
    (b"P1\n3 2\n1 0 1\n001\n", [[0, 1, 0], [1, 1, 0]]),
    # PAM: BLACKANDWHITE 1 is white
    (b"P7\nWIDTH 3\nHEIGHT 1\nDEPTH 1\nMAXVAL 1\nTUPLTYPE BLACKANDWHITE\nENDHDR\n"
     + bytes([1, 0, 1]), [[1, 0, 1]]),
])
def test_bitmap_output_is_bool_white_true(flipper, output, expected):
    out = mvt.pnmfilt(np.zeros((1, 1), np.uint8), flipper + ["emit", repr(output)])
    assert out.dtype == bool
    np.testing.assert_array_equal(out, np.array(expected, bool))


def test_pam_output(flipper):
    rgba = (b"P7\nWIDTH 2\nHEIGHT 1\nDEPTH 4\nMAXVAL 65535\nTUPLTYPE RGB_ALPHA\nENDHDR\n"
            + np.array([1, 2, 3, 65535, 400, 500, 600, 0], ">u2").tobytes())
    out = mvt.pnmfilt(np.zeros((1, 1), np.uint8), flipper + ["emit", repr(rgba)])
    assert out.dtype == np.uint16
    np.testing.assert_array_equal(out, [[[1, 2, 3], [400, 500, 600]]])  # alpha dropped
    grey = b"P7\nWIDTH 2\nHEIGHT 2\nDEPTH 1\nMAXVAL 255\nTUPLTYPE GRAYSCALE\nENDHDR\n" + \
        bytes([9, 8, 7, 6])
    np.testing.assert_array_equal(mvt.pnmfilt(np.zeros((1, 1)), flipper + ["emit", repr(grey)]),
                                  np.array([[9, 8], [7, 6]], np.uint8))


@pytest.mark.parametrize("output, match", [
    (b"P4\n10 2\n\x00", "raster truncated"),
    (b"P1\n3 2\n1 0 1\n0", "raster truncated: 4 of 6"),
    (b"P4\n0 2\n", "width must be a positive"),
    (b"P7\nWIDTH 2\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\n", "ENDHDR"),
    (b"P7\nWIDTH x\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nENDHDR\n", "WIDTH must be a positive"),
    (b"P7\nWIDTH 2\nHEIGHT 1\nDEPTH 9\nMAXVAL 255\nENDHDR\n", "unsupported PAM"),
    (b"P7\nWIDTH 2\nHEIGHT 9\nDEPTH 1\nMAXVAL 255\nENDHDR\n\x00", "raster truncated"),
])
def test_malformed_bitmap_and_pam_output(flipper, output, match):
    with pytest.raises(FormatError, match=match):
        mvt.pnmfilt(np.zeros((1, 1), np.uint8), flipper + ["emit", repr(output)])


def test_missing_program():
    with pytest.raises(FileNotFoundError, match="program 'no-such-pnm-tool' not found"):
        mvt.pnmfilt(np.zeros((2, 2), np.uint8), "no-such-pnm-tool -x")


@pytest.mark.parametrize("cmd, exc, match", [
    ("", ValueError, "'cmd' is empty"),
    ([], ValueError, "'cmd' is empty"),
    ("pnmflip 'unclosed", ValueError, "cannot be split"),
    (42, TypeError, "'cmd' must be a command string"),
    (["pnmflip", 3], TypeError, "'cmd' must be a command string"),
])
def test_command_errors(cmd, exc, match):
    with pytest.raises(exc, match="pnmfilt: .*" + match):
        mvt.pnmfilt(np.zeros((2, 2), np.uint8), cmd)


def test_image_and_timeout_errors(flipper):
    with pytest.raises(ValueError, match="pnmfilt: argument 'im'"):
        mvt.pnmfilt(np.zeros((2, 2, 2)), flipper)
    with pytest.raises(ValueError, match="pnmfilt: argument 'timeout'"):
        mvt.pnmfilt(np.zeros((2, 2)), flipper, timeout=-1)
    with pytest.raises(ValueError, match="lie in \\[0, 1\\]"):
        mvt.pnmfilt(np.full((2, 2), 3.0), flipper)


@pytest.mark.skipif(shutil.which("pamflip") is None, reason="netpbm not installed")
def test_netpbm_pamflip():
    im = mvt.loadpgm(mvt.data.path("camera.pgm"))[:50, :70]
    np.testing.assert_array_equal(mvt.pnmfilt(im, "pamflip -lr"), im[:, ::-1])
    np.testing.assert_array_equal(mvt.pnmfilt(im, ["pamflip", "-cw"]), np.rot90(im, -1))
    rgb = mvt.loadppm(mvt.data.path("chelsea.ppm"))[:40, :30]
    np.testing.assert_array_equal(mvt.pnmfilt(rgb, "pamflip -tb"), rgb[::-1])
    deep = (np.arange(12, dtype=np.uint16) * 5000).reshape(3, 4)
    np.testing.assert_array_equal(mvt.pnmfilt(deep, "pamflip -lr"), deep[:, ::-1])


@pytest.mark.skipif(shutil.which("pamthreshold") is None, reason="netpbm not installed")
def test_netpbm_thresholds_give_bool_images():
    im = mvt.loadpgm(mvt.data.path("coins.pgm"))
    expected = im >= 128  # threshold 0.5 of maxval 255: 127.5
    np.testing.assert_array_equal(mvt.pnmfilt(im, "pamthreshold -simple -threshold 0.5"),
                                  expected)  # PAM BLACKANDWHITE
    np.testing.assert_array_equal(mvt.pnmfilt(im, "pgmtopbm -threshold -value 0.5"),
                                  expected)  # raw PBM
    np.testing.assert_array_equal(mvt.pnmfilt(im, "pgmtopbm -threshold -value 0.5 -plain"),
                                  expected)  # plain PBM


@pytest.mark.skipif(shutil.which("pnmrotate") is None, reason="netpbm not installed")
def test_manual_example_pnmrotate():
    # rlena = pnmfilt(lena, 'pnmrotate 30'): the image grows to hold the rotated square
    lena = mvt.loadpgm(mvt.data.path("camera.pgm"))[::4, ::4]  # 128 x 128
    out = mvt.pnmfilt(lena, "pnmrotate 30")
    side = 128 * (np.cos(np.pi / 6) + np.sin(np.pi / 6))  # 174.8
    assert out.ndim == 2 and abs(out.shape[0] - side) <= 3 and abs(out.shape[1] - side) <= 3
    # the centre pixel stays where it was
    c = np.array(out.shape) // 2
    assert abs(int(out[c[0], c[1]]) - int(lena[64, 64])) < 40
