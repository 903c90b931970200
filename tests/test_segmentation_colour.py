"""colordistance, colorseg, trainseg, rgmap_add: rg chromaticity, the map index convention shared
by trainseg and colorseg, black pixels, errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis.extra.numpy import arrays

import mvt
from mvt.segmentation import rgmap_add


def test_colordistance_is_euclidean():
    im = np.array([[[30, 60, 10], [0, 0, 90], [0, 0, 0]]], dtype=np.uint8)
    d = mvt.colordistance(im, (0.2, 0.5))
    # pixel 0: r = 0.3, g = 0.6 -> sqrt(0.01 + 0.01); pixel 1: r = g = 0 -> sqrt(0.04 + 0.25)
    np.testing.assert_allclose(d[0, :2], [np.sqrt(0.02), np.sqrt(0.29)], rtol=1e-12)
    assert np.isnan(d[0, 2])  # black: no chromaticity
    assert d.shape == (1, 3) and d.dtype == np.float64


def test_colordistance_ignores_brightness_and_dtype():
    rng = np.random.default_rng(2)
    im = rng.integers(1, 120, (5, 6, 3)).astype(np.uint8)
    a = mvt.colordistance(im, [0.4, 0.3])
    np.testing.assert_allclose(mvt.colordistance(im * 2, [0.4, 0.3]), a, atol=1e-12)
    np.testing.assert_allclose(mvt.colordistance(im / 255.0, [0.4, 0.3]), a, atol=1e-12)


def test_trainseg_then_colorseg_classifies_the_training_pixels():
    rgb = mvt.loadppm(str(mvt.data.path("coffee.ppm")))[::8, ::8]
    rng = np.random.default_rng(0)
    h, w = rgb.shape[:2]
    pix = np.column_stack([rng.integers(0, w, 30), rng.integers(0, h, 30)])
    m = mvt.trainseg(rgb, pix)
    assert m.shape == (256, 256) and m.dtype == np.float64
    assert set(np.unique(m)) <= {0.0, 1.0}
    seg = mvt.colorseg(rgb, m)
    assert seg.shape == (h, w)
    assert np.all(seg[pix[:, 1], pix[:, 0]] == 1)
    # every pixel classified 1 has the chromaticity of some training pixel
    s = rgb.astype(float).sum(axis=2)
    ri = np.floor(rgb[..., 0] / s * 255 + 0.5).astype(int)
    gi = np.floor(rgb[..., 1] / s * 255 + 0.5).astype(int)
    trained = {(gi[y, x], ri[y, x]) for x, y in pix}
    assert {(gi[y, x], ri[y, x]) for y, x in np.argwhere(seg == 1)} == trained


def test_map_index_and_primaries():
    # pure blue has r = g = 0 (Release 2's trainseg failed on it); pure red r = 1
    im = np.array([[[0, 0, 255], [255, 0, 0], [0, 255, 0]]], dtype=np.uint8)
    m = mvt.trainseg(im, [[0, 0], [1, 0], [2, 0]])
    assert m[0, 0] == 1 and m[0, 255] == 1 and m[255, 0] == 1 and m.sum() == 3


def test_rounding_halves_away_from_zero():
    # r = 1/6: 255 r = 42.5 exactly; MATLAB's round gives 43 (numpy.round would give 42)
    im = np.array([[[1, 0, 5]]], dtype=np.float64)
    m = mvt.trainseg(im, [[0, 0]])
    assert m[0, 43] == 1 and m.sum() == 1


def test_mask_form_and_black_pixels_ignored():
    im = np.zeros((3, 3, 3), np.uint8)
    im[0] = [10, 200, 10]
    m = mvt.trainseg(im, mask=np.ones((3, 3), bool))
    assert m.sum() == 1  # the black rows add nothing
    assert mvt.colorseg(im, m).tolist() == [[1, 1, 1], [0, 0, 0], [0, 0, 0]]


def test_colorseg_keeps_map_dtype_and_fuzzy_values():
    m = np.zeros((256, 256), np.float32)
    m[85, 85] = 0.25
    out = mvt.colorseg(np.full((2, 2, 3), 7, np.uint8), m)
    assert out.dtype == np.float32 and np.all(out == 0.25)


def test_rgmap_add_in_place():
    m = np.zeros((256, 256))
    im = np.full((2, 2, 3), 100, np.uint8)
    assert rgmap_add(m, im, [[1, 1]], value=2) is m
    assert m[85, 85] == 2 and m.sum() == 2


@given(rgb=arrays(np.uint8, (4, 5, 3)))
def test_property_training_every_pixel(rgb):
    m = mvt.trainseg(rgb, mask=np.ones((4, 5), bool))
    seg = mvt.colorseg(rgb, m)
    black = rgb.astype(int).sum(axis=2) == 0
    np.testing.assert_array_equal(seg, np.where(black, 0.0, 1.0))
    d = mvt.colordistance(rgb, (1 / 3, 1 / 3))
    assert np.all(np.isnan(d) == black) and np.all(d[~black] <= np.sqrt(2) / 1.5 + 1e-12)


def test_no_pixels_means_the_widget():
    try:
        import mvt.widgets as w
    except ImportError:  # pragma: no cover
        pytest.skip("no widgets")
    if not hasattr(w, "TrainSegWidget"):
        with pytest.raises(ImportError):
            mvt.trainseg(np.zeros((2, 2, 3)))
    else:
        assert isinstance(mvt.trainseg(np.ones((2, 2, 3))), w.TrainSegWidget)


def test_errors():
    im = np.ones((3, 4, 3), np.uint8)
    with pytest.raises(ValueError, match="colordistance: argument 'rgb' must have 3 planes"):
        mvt.colordistance(np.ones((3, 4, 4)), (0.3, 0.3))
    with pytest.raises(ValueError, match="colordistance: argument 'rgb' must be a 3-D image"):
        mvt.colordistance(np.ones((3, 4)), (0.3, 0.3))
    with pytest.raises(ValueError, match="colordistance: argument 'rg'"):
        mvt.colordistance(im, (0.3,))
    with pytest.raises(ValueError, match="negative"):
        mvt.colorseg(-np.ones((2, 2, 3)), np.zeros((256, 256)))
    with pytest.raises(ValueError, match="colorseg: argument 'map' must be 256x256"):
        mvt.colorseg(im, np.zeros((255, 256)))
    with pytest.raises(ValueError, match=r"row 1 = \[4, 0\] is outside the 4x3 image"):
        mvt.trainseg(im, [[0, 0], [4, 0]])
    with pytest.raises(ValueError, match="integer coordinates"):
        mvt.trainseg(im, [[0.5, 0]])
    with pytest.raises(ValueError, match="mask"):
        mvt.trainseg(im, mask=np.ones((2, 2), bool))
    with pytest.raises(TypeError, match="rgmap_add: argument 'map'"):
        rgmap_add([[0]], im, [[0, 0]])


def test_colordistance_refuses_a_ragged_pair_by_name():
    # found by the parameter fuzz: NumPy's own message named neither function nor argument
    with pytest.raises(TypeError, match="colordistance: argument 'rg'"):
        mvt.colordistance(np.zeros((1, 1, 3), bool), [1, [2]])
