"""testpattern, mkcube, mkcube2, and the transforms transl/trotx/troty/trotz."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mvt


def test_dots_manual_example():
    # testpattern('dots', 256, 50, 10): 25 dots of area 81 centred at 25, 75, ..., 225 (1-based)
    im = mvt.testpattern("dots", 256, 50, 10)
    assert im.shape == (256, 256) and set(np.unique(im)) == {0.0, 1.0}
    assert im.sum() == 25 * 81
    centres = [24, 74, 124, 174, 224]
    for r in centres:
        for c in centres:
            patch = im[r - 5:r + 6, c - 5:c + 6]
            np.testing.assert_array_equal(patch, mvt.kcircle(5))
    assert im[:19].sum() == 0 and im[:, 230:].sum() == 0


def test_squares_manual_hough_example():
    # testpattern('squares', 256, 256, 128): ones at rows and columns 64..192 (1-based)
    im = mvt.testpattern("squares", 256, 256, 128)
    expected = np.zeros((256, 256))
    expected[63:192, 63:192] = 1
    np.testing.assert_array_equal(im, expected)


def test_squares_grid_and_side():
    im = mvt.testpattern("squares", (64, 128), 32, 6)   # side 2*3+1 = 7
    assert im.sum() == 2 * 4 * 49
    assert im[15, 12:19].tolist() == [1] * 7 and im[15, 11] == 0 and im[15, 19] == 0


def test_rampx_and_rampy():
    np.testing.assert_allclose(mvt.testpattern("rampx", (2, 4)), [[0, .25, .5, .75]] * 2)
    np.testing.assert_allclose(mvt.testpattern("rampy", (4, 1))[:, 0], [0, .25, .5, .75])
    two = mvt.testpattern("rampx", 8, 2)[0]
    np.testing.assert_allclose(two, [0, .25, .5, .75, 0, .25, .5, .75])


def test_sinusoids_on_a_non_square_image():
    im = mvt.testpattern("siny", (8, 3), 1)     # R2 used the column count here
    np.testing.assert_allclose(im[:, 0], np.sin(2 * np.pi * np.arange(8) / 8), atol=1e-15)
    np.testing.assert_allclose(im[:, 0], im[:, 2])
    x = mvt.testpattern("sinx", (3, 10), 2)
    np.testing.assert_allclose(x[1], np.sin(4 * np.pi * np.arange(10) / 10), atol=1e-15)
    assert x.min() >= -1 and x.max() <= 1


def test_line_follows_its_equation():
    im = mvt.testpattern("line", (20, 30), math.atan(0.25), 3)
    u = np.arange(30)
    v = np.floor(0.25 * u + 3 + 0.5).astype(int)
    expected = np.zeros((20, 30))
    expected[v, u] = 1
    np.testing.assert_array_equal(im, expected)


def test_steep_line_has_one_pixel_per_row_and_clips():
    im = mvt.testpattern("line", 16, math.radians(80), -40)
    assert (im.sum(axis=1) <= 1).all() and 0 < im.sum() <= 16
    rows, cols = np.nonzero(im)
    t = math.tan(math.radians(80))
    np.testing.assert_array_equal(cols, np.floor((rows + 40) / t + 0.5).astype(int))


@given(st.integers(1, 40), st.integers(1, 40))
def test_every_pattern_has_the_requested_size(nr, nc):
    for args in (("rampx",), ("siny", 3), ("dots", 8, 3), ("squares", 4, 1), ("line", 0.3, 2)):
        assert mvt.testpattern(args[0], (nr, nc), *args[1:]).shape == (nr, nc)


@pytest.mark.parametrize("args, exc, words", [
    (("blobs", 64), ValueError, "testpattern: argument 'type' must be one of"),
    (("dots", 64, 15, 4), ValueError, "'pitch' must be even"),
    (("dots", 64), TypeError, "needs the argument 'pitch'"),
    (("rampx", 64, 1, 2), TypeError, "too many arguments"),
    (("rampx", 0), ValueError, "'w' must be >= 1"),
    (("rampx", "big"), TypeError, "testpattern: argument 'w'"),
    (("line", 32), TypeError, "'theta'"),
])
def test_bad_arguments(args, exc, words):
    with pytest.raises(exc, match=words):
        mvt.testpattern(*args)


def test_mkcube_vertices():
    v = mvt.mkcube(2, [1, 2, 3])
    assert v.shape == (8, 3)
    np.testing.assert_allclose(v.mean(axis=0), [1, 2, 3])
    assert len({tuple(p) for p in v}) == 8
    np.testing.assert_allclose(np.abs(v - [1, 2, 3]), 1.0)


def test_mkcube2_edges_are_the_cube_edges():
    s, c = 3.0, np.array([0.0, 0.0, 5.0])
    e = mvt.mkcube2(s, c)
    assert e.shape == (12, 6)
    np.testing.assert_allclose(np.linalg.norm(e[:, 3:] - e[:, :3], axis=1), s)
    vertices = {tuple(p) for p in mvt.mkcube(s, c)}
    assert {tuple(p) for p in e[:, :3]} | {tuple(p) for p in e[:, 3:]} == vertices
    assert len({frozenset([tuple(a[:3]), tuple(a[3:])]) for a in e}) == 12
    np.testing.assert_allclose(e[0], [-1.5, -1.5, 3.5, 1.5, -1.5, 3.5])   # R2's first edge: +x


@pytest.mark.parametrize("call", [lambda: mvt.mkcube(0), lambda: mvt.mkcube(1, [0, 0]),
                                  lambda: mvt.mkcube2(1, [0, np.nan, 0])])
def test_cube_bad_arguments(call):
    with pytest.raises(ValueError, match="mkcube"):
        call()


# -- transforms --------------------------------------------------------------------------------
angles = st.floats(-10, 10)


@given(angles)
def test_rotations_are_proper(theta):
    for rot in (mvt.trotx, mvt.troty, mvt.trotz):
        T = rot(theta)
        R = T[:3, :3]
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])


def test_rotation_directions_right_handed():
    q = np.pi / 2
    np.testing.assert_allclose(mvt.trotx(q) @ [0, 1, 0, 1], [0, 0, 1, 1], atol=1e-15)
    np.testing.assert_allclose(mvt.troty(q) @ [0, 0, 1, 1], [1, 0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(mvt.trotz(q) @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-15)


def test_transl_forms():
    np.testing.assert_array_equal(mvt.transl(1, 2, 3), mvt.transl([1, 2, 3]))
    np.testing.assert_array_equal(mvt.transl(1, 2, 3) @ [0, 0, 0, 1], [1, 2, 3, 1])
    with pytest.raises(ValueError, match="transl"):
        mvt.transl([1, 2])
    with pytest.raises(TypeError, match="transl: argument 'y'"):
        mvt.transl(1, "a", 3)


@given(angles)
def test_rotation_from_vector_is_rodrigues(theta):
    from mvt.cameras.transforms import rotation_from_vector

    for axis, rot in ((0, mvt.trotx), (1, mvt.troty), (2, mvt.trotz)):
        w = np.zeros(3)
        w[axis] = theta
        np.testing.assert_allclose(rotation_from_vector(w), rot(theta)[:3, :3], atol=1e-12)
