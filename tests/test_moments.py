"""imoments (the manual's example in 0-based form, the rows/cols and weighted forms, ellipse of
known shapes, invariances) and the polygon moments mpq, upq, npq (exact values of rectangles and
triangles, either vertex order, closing, invariance)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mvt


def dots():
    return mvt.testpattern("dots", 256, 50, 10)


def test_manual_example_region_3():
    L = mvt.ilabel(dots()).labels
    f = mvt.imoments(L == 3)
    # the manual (1-based): area 81, x 75, y 25, a = b = 5.0966, theta 0, m01 2025, m10 6075,
    # m02 51151, m20 456151, m11 151875. 0-based: x 74, y 24 and raw moments about (0, 0):
    assert (f.area, f.x, f.y, f.theta) == (81, 74, 24, 0)
    assert round(f.a, 4) == round(f.b, 4) == 5.0966
    assert (f.m00, f.m10, f.m01) == (81, 6075 - 81, 2025 - 81)
    assert f.m20 == 456151 - 2 * 6075 + 81 and f.m02 == 51151 - 2 * 2025 + 81
    assert f.m11 == 151875 - 6075 - 2025 + 81
    r, c = np.nonzero(L == 3)
    assert mvt.imoments(r, c) == f
    assert f._fields[:6] == ("area", "x", "y", "a", "b", "theta")


def test_weights_are_pixel_values():
    im = np.zeros((5, 5))
    im[1, 1], im[1, 3] = 1.0, 3.0
    f = mvt.imoments(im)
    assert f.area == 4 and f.x == 2.5 and f.y == 1
    g = mvt.imoments([1, 1], [1, 3], [1.0, 3.0])
    assert g == f
    # an integer image is weighted the same
    assert mvt.imoments(im.astype(np.uint8)) == f


def test_ellipse_of_a_bar_and_its_rotation():
    bar = np.zeros((21, 21), bool)
    bar[10, 3:18] = True  # 15 x 1, horizontal
    f = mvt.imoments(bar)
    np.testing.assert_allclose(f.a, 2 * math.sqrt((15**2 - 1) / 12), rtol=1e-12)
    assert f.b == 0 and f.theta == 0
    g = mvt.imoments(bar.T)  # vertical: theta = pi/2
    np.testing.assert_allclose([g.a, abs(g.theta)], [f.a, math.pi / 2], rtol=1e-12)
    diag = np.eye(15, dtype=bool)  # down-right on the screen: +45 degrees (y down)
    np.testing.assert_allclose(mvt.imoments(diag).theta, math.pi / 4, rtol=1e-12)
    np.testing.assert_allclose(mvt.imoments(diag[::-1]).theta, -math.pi / 4, rtol=1e-12)


def test_empty_image_is_nan():
    f = mvt.imoments(np.zeros((3, 3)))
    assert f.area == 0 and all(math.isnan(v) for v in (f.x, f.y, f.a, f.b, f.theta))


@given(dx=st.integers(0, 20), dy=st.integers(0, 20), seed=st.integers(0, 1000))
def test_property_centroid_translates(dx, dy, seed):
    blob = np.random.default_rng(seed).random((6, 7)) > 0.4
    if not blob.any():
        blob[0, 0] = True
    a = np.zeros((30, 30), bool)
    a[:6, :7] = blob
    b = np.zeros((30, 30), bool)
    b[dy:dy + 6, dx:dx + 7] = blob
    fa, fb = mvt.imoments(a), mvt.imoments(b)
    np.testing.assert_allclose([fb.x - fa.x, fb.y - fa.y], [dx, dy], atol=1e-12)
    np.testing.assert_allclose([fb.a, fb.b, fb.area], [fa.a, fa.b, fa.area], atol=1e-9)


def test_imoments_errors():
    with pytest.raises(ValueError, match="imoments: argument 'im' must have no negative"):
        mvt.imoments(-np.ones((2, 2)))
    with pytest.raises(ValueError, match="same length"):
        mvt.imoments([1, 2], [1])
    with pytest.raises(ValueError, match="imoments: argument 'w'"):
        mvt.imoments([1, 2], [1, 2], [1])
    with pytest.raises(TypeError, match="imoments: argument 'w' needs"):
        mvt.imoments(np.ones((2, 2)), w=[1])
    with pytest.raises(ValueError, match="imoments: argument 'im' must be a 2-D"):
        mvt.imoments(np.ones((2, 2, 3)))


# --- polygons ---------------------------------------------------------------------------------

RECT = np.array([[1.0, 2.0], [5.0, 2.0], [5.0, 5.0], [1.0, 5.0]])  # [1, 5] x [2, 5]


def rect_moment(p, q, x0=1, x1=5, y0=2, y1=5):
    return (x1 ** (p + 1) - x0 ** (p + 1)) / (p + 1) * (y1 ** (q + 1) - y0 ** (q + 1)) / (q + 1)


@pytest.mark.parametrize("p,q", [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (3, 1), (2, 3)])
def test_mpq_rectangle(p, q):
    expected = rect_moment(p, q)
    for v in (RECT, RECT[::-1], np.roll(RECT, 1, axis=0), np.vstack([RECT, RECT[:1]])):
        np.testing.assert_allclose(mvt.mpq(v, p, q), expected, rtol=1e-12)


def test_upq_npq_rectangle_and_triangle():
    w, h = 4.0, 3.0
    np.testing.assert_allclose(mvt.upq(RECT, 2, 0), w**3 * h / 12, rtol=1e-12)
    np.testing.assert_allclose(mvt.upq(RECT, 0, 2), w * h**3 / 12, rtol=1e-12)
    assert abs(mvt.upq(RECT, 1, 1)) < 1e-9 and abs(mvt.upq(RECT, 1, 0)) < 1e-9
    np.testing.assert_allclose(mvt.npq(RECT, 2, 0), (w**3 * h / 12) / (w * h) ** 2, rtol=1e-12)
    assert mvt.npq(RECT, 0, 0) == pytest.approx(1.0)
    # a right triangle (0,0), (a,0), (0,b): area ab/2, centroid (a/3, b/3), u11 = -a^2 b^2 / 72
    a, b = 6.0, 3.0
    tri = [[0, 0], [a, 0], [0, b]]
    np.testing.assert_allclose(mvt.mpq(tri, 0, 0), a * b / 2)
    np.testing.assert_allclose(mvt.mpq(tri, 1, 0) / mvt.mpq(tri, 0, 0), a / 3)
    np.testing.assert_allclose(mvt.upq(tri, 1, 1), -(a**2) * b**2 / 72, rtol=1e-12)
    np.testing.assert_allclose(mvt.upq(tri, 2, 0), a**3 * b / 36, rtol=1e-12)


@given(s=st.floats(0.1, 10), tx=st.floats(-50, 50), ty=st.floats(-50, 50),
       p=st.integers(0, 3), q=st.integers(0, 3))
def test_property_npq_invariant_to_scale_and_translation(s, tx, ty, p, q):
    poly = np.array([[0, 0], [4, 1], [5, 4], [2, 6], [-1, 3]], float)
    np.testing.assert_allclose(mvt.npq(poly * s + [tx, ty], p, q), mvt.npq(poly, p, q),
                               rtol=1e-6, atol=1e-9)


def test_polygon_moments_match_pixel_moments_of_a_fine_raster():
    # a triangle rasterised at 0.01 pixel: its pixel moments tend to the polygon's
    n = 800
    y, x = np.mgrid[0:n, 0:n] + 0.5
    inside = (x + y < n)
    f = mvt.imoments(inside)
    tri = np.array([[0, 0], [n, 0], [0, n]], float) - 0.5  # pixel centres at integers
    np.testing.assert_allclose(f.area, mvt.mpq(tri, 0, 0), rtol=3e-3)
    np.testing.assert_allclose(f.x, mvt.mpq(tri, 1, 0) / mvt.mpq(tri, 0, 0), rtol=3e-3)


def test_polygon_errors():
    with pytest.raises(ValueError, match="mpq: argument 'iv' needs at least 3"):
        mvt.mpq([[0, 0], [1, 1]], 0, 0)
    with pytest.raises(ValueError, match="mpq: argument 'p' must be >= 0"):
        mvt.mpq(RECT, -1, 0)
    with pytest.raises(ValueError, match="upq: the polygon 'iv' has zero area"):
        mvt.upq([[0, 0], [1, 1], [2, 2]], 1, 1)
    with pytest.raises(ValueError, match="npq: argument 'iv'"):
        mvt.npq(np.ones((4, 3)), 1, 1)
