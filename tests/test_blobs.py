"""iblobs: the manual's dots example (0-based), filters, fields against imoments of each region
(an independent NumPy path), greyscale weights, aspect, invariances, both kernel backends."""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt

FIELDS = ("area", "x", "y", "a", "b", "theta", "m00", "m10", "m01", "m20", "m02", "m11",
          "minx", "maxx", "miny", "maxy", "touch", "shape", "label", "parent", "value")


def dots():
    im = mvt.testpattern("dots", 256, 50, 10)
    # the same image from kcircle stamps (the definition of the pattern)
    ref = np.zeros((256, 256))
    k = mvt.kcircle(5)
    for cy in range(24, 256, 50):
        for cx in range(24, 256, 50):
            ref[cy - 5:cy + 6, cx - 5:cx + 6] = k
    np.testing.assert_array_equal(im, ref)
    return im


def test_manual_example(backend, caplog):
    with caplog.at_level(logging.INFO, logger="mvt"):
        F = mvt.iblobs(dots(), backend=backend)
    assert "26 blobs in image, 26 after filtering" in caplog.text
    assert len(F) == 26 and F.fields == FIELDS
    b = F[0]  # the background; manual values are 1-based: convert its raw moments back
    assert b.area == 63511 and b.m00 == 63511 and b.touch and b.label == 1 and b.parent == 0
    assert round(b.x, 4) == round(b.y, 4) == 127.6116
    assert round(b.a, 4) == 147.9966 and round(b.b, 4) == 147.9857
    assert round(b.theta, 4) == -0.7854 and round(b.shape, 4) == 0.9999
    assert b.m10 + b.m00 == 8168251 == b.m01 + b.m00
    assert f"{b.m20 + 2 * b.m10 + b.m00:.4e}" == "1.3983e+09"
    assert f"{b.m11 + b.m10 + b.m01 + b.m00:.4e}" == "1.0505e+09"
    assert (b.minx, b.maxx, b.miny, b.maxy) == (0, 255, 0, 255)
    d = F[1]
    assert (d.area, d.x, d.y, d.theta, d.shape) == (81, 24, 24, 0, 1)
    assert round(d.a, 4) == round(d.b, 4) == 5.0966
    assert (d.m10, d.m01) == (2025 - 81, 2025 - 81)
    assert d.m20 == d.m02 == 51151 - 2 * 2025 + 81 and d.m11 == 50625 - 2 * 2025 + 81
    assert (d.minx, d.maxx, d.miny, d.maxy, d.touch) == (19, 29, 19, 29, False)
    assert d.parent == 1 and d.label == 2 and d.value == 1
    # dots in row-major order; [F.x] is F.x
    np.testing.assert_array_equal(F.x[1:], np.tile(np.arange(24, 256, 50), 5))
    np.testing.assert_array_equal(F.y[1:], np.repeat(np.arange(24, 256, 50), 5))


def test_filters():
    im = dots()
    im[0:3, 100:106] = 1  # a 3x6 bar touching the top border
    assert len(mvt.iblobs(im)) == 27
    assert len(mvt.iblobs(im, touch=False)) == 25
    assert [b.area for b in mvt.iblobs(im, touch=True)] == [63493, 18]
    assert len(mvt.iblobs(im, area=(10, 100))) == 26
    assert len(mvt.iblobs(im, area=(81, 81))) == 25
    bar = mvt.iblobs(im, shape=(0.3, 0.7))
    assert len(bar) == 1 and bar[0].area == 18
    assert len(mvt.iblobs(im, area=(0, 50), touch=False)) == 0


def test_single_pixel_shape_is_nan_and_kept():
    im = np.zeros((5, 5), np.uint8)
    im[2, 2] = 1
    F = mvt.iblobs(im, shape=(0.5, 1))
    assert len(F) == 2 and math.isnan(F[1].shape) and F[1].a == 0


def check_against_imoments(im, F, labels, greyscale=False):
    for blob in F:
        mask = labels == blob.label
        f = mvt.imoments(np.where(mask, im, 0) if greyscale else mask)
        for name in f._fields:
            np.testing.assert_allclose(getattr(blob, name), getattr(f, name), rtol=1e-9,
                                       atol=1e-9, err_msg=name)
        r, c = np.nonzero(mask)
        assert (blob.minx, blob.maxx, blob.miny, blob.maxy) == (c.min(), c.max(), r.min(), r.max())
        assert blob.value == im[r[0], c[0]]


@pytest.mark.parametrize("connect", [4, 8])
def test_fields_equal_imoments_of_each_region(backend, connect):
    im = mvt.loadpgm(mvt.data.path("coins.pgm"))[::4, ::4] // 90
    F = mvt.iblobs(im, connect, backend=backend)
    L, n, p = mvt.ilabel(im, connect)
    assert len(F) == n
    np.testing.assert_array_equal(F.parent, p)
    check_against_imoments(im, F, L)
    G = mvt.iblobs(im, connect, greyscale=True, backend=backend)
    check_against_imoments(im.astype(float), G, L, greyscale=True)


@pytest.mark.parametrize("greyscale", [False, True])
def test_backends_identical(backend, greyscale):
    im = mvt.loadpgm(mvt.data.path("coins.pgm"))[::3, ::3] // 60
    a = mvt.iblobs(im, greyscale=greyscale, backend="python")
    b = mvt.iblobs(im, greyscale=greyscale, backend=backend)
    assert a.fields == b.fields and len(a) == len(b) > 50
    for name in a.fields:  # identical, NaN where NaN
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_aspect_scales_the_ellipse_only():
    im = np.zeros((20, 20), bool)
    im[5:8, 4:16] = True  # 12 wide, 3 high
    f1 = mvt.iblobs(im)[1]
    f2 = mvt.iblobs(im, aspect=4.0)[1]  # pixels 4 times taller: the bar is 12 x 12
    assert (f2.x, f2.y, f2.area, f2.m01) == (f1.x, f1.y, f1.area, f1.m01)
    np.testing.assert_allclose(f2.b, 2 * math.sqrt(4**2 * (3**2 - 1) / 12), rtol=1e-12)
    np.testing.assert_allclose(f1.b, 2 * math.sqrt((3**2 - 1) / 12), rtol=1e-12)


images = arrays(np.uint8, st.tuples(st.integers(1, 12), st.integers(1, 12)),
                elements=st.integers(0, 2))


@given(im=images, connect=st.sampled_from([4, 8]))
def test_property_areas_and_moments(im, connect):
    F = mvt.iblobs(im, connect)
    assert F.area.sum() == im.size
    np.testing.assert_allclose(F.m10.sum(), im.shape[0] * np.arange(im.shape[1]).sum())
    # relabelling the values one-to-one changes no moment
    G = mvt.iblobs(np.array([9, 4, 1], np.uint8)[im], connect)
    for name in ("area", "x", "y", "a", "b", "theta", "m20", "m11", "parent"):
        np.testing.assert_array_equal(getattr(F, name), getattr(G, name))
    assert np.all((F.shape[~np.isnan(F.shape)] >= 0) & (F.shape[~np.isnan(F.shape)] <= 1))


@given(dx=st.integers(0, 10), dy=st.integers(0, 10), seed=st.integers(0, 10_000))
def test_property_centroid_of_a_translated_blob_translates(dx, dy, seed):
    blob = np.random.default_rng(seed).random((5, 6)) > 0.3
    blob[2, :] = blob[:, 3] = True  # one 4-connected blob
    a = np.zeros((20, 20), np.uint8)
    a[2:7, 2:8] = blob
    b = np.zeros((20, 20), np.uint8)
    b[2 + dy:7 + dy, 2 + dx:8 + dx] = blob
    fa = mvt.iblobs(a, area=(1, 100), touch=False)
    fb = mvt.iblobs(b, area=(1, 100), touch=False)
    big_a = fa[np.argmax(fa.area)]
    big_b = fb[np.argmax(fb.area)]
    np.testing.assert_allclose([big_b.x - big_a.x, big_b.y - big_a.y], [dx, dy], atol=1e-9)
    np.testing.assert_allclose([big_b.a, big_b.b, big_b.theta], [big_a.a, big_a.b, big_a.theta],
                               atol=1e-9)


def test_errors():
    im = dots()
    with pytest.raises(ValueError, match="iblobs: argument 'connect' must be 4 or 8"):
        mvt.iblobs(im, 5)
    with pytest.raises(ValueError, match=r"iblobs: argument 'area' must be \(min, max\)"):
        mvt.iblobs(im, area=(10, 1))
    with pytest.raises(ValueError, match="iblobs: argument 'shape' must be a pair"):
        mvt.iblobs(im, shape=0.5)
    with pytest.raises(TypeError, match="iblobs: argument 'touch'"):
        mvt.iblobs(im, touch="yes")
    with pytest.raises(ValueError, match="iblobs: argument 'aspect' must be > 0"):
        mvt.iblobs(im, aspect=0)
    with pytest.raises(ValueError, match="greyscale=True"):
        mvt.iblobs(im - 1, greyscale=True)
    with pytest.raises(ValueError, match="iblobs: argument 'im' must be a 2-D"):
        mvt.iblobs(np.zeros((3, 3, 3)))
