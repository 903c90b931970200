"""ihist: one bin per value for uint8, documented bins for uint16 / int16 / float, planes, plot."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt


def test_uint8_one_bin_per_value():
    im = mvt.loadpgm(mvt.data.path("camera.pgm"))
    n, x = mvt.ihist(im)
    assert n.shape == (256,) and x.shape == (256,) and n.dtype == np.int64
    np.testing.assert_array_equal(x, np.arange(256))
    np.testing.assert_array_equal(n, np.bincount(im.ravel(), minlength=256))
    np.testing.assert_array_equal(n, np.histogram(im, bins=256, range=(-0.5, 255.5))[0])


def test_uint16_bins_of_256_values():
    im = np.array([[0, 255, 256, 65535]], dtype=np.uint16)
    n, x = mvt.ihist(im)
    assert n.shape == (256,) and n[0] == 2 and n[1] == 1 and n[255] == 1
    assert x[0] == 127.5 and x[1] == 256 + 127.5 and x[-1] == 65535 - 127.5
    n, x = mvt.ihist(im, nbins=65536)
    assert n[256] == 1 and x[256] == 256


def test_int16_and_unequal_bins():
    im = np.array([[-32768, -1, 0, 32767]], dtype=np.int16)
    n, x = mvt.ihist(im, nbins=2)
    assert n.tolist() == [2, 2] and x.tolist() == [-16384.5, 16383.5]
    # 3 bins over 256 values: 0..85, 86..170, 171..255
    n, x = mvt.ihist(np.array([[85, 86, 170, 171]], np.uint8), nbins=3)
    assert n.tolist() == [1, 2, 1] and x.tolist() == [42.5, 128.0, 213.0]


def test_float_bins_over_the_data_or_a_range():
    im = np.array([[0.0, 0.25, 0.5, 1.0, np.nan]])
    n, x = mvt.ihist(im, nbins=4)
    assert n.tolist() == [1, 1, 1, 1] and np.allclose(x, [0.125, 0.375, 0.625, 0.875])
    n, x = mvt.ihist(im * 255, nbins=4)
    assert n.tolist() == [1, 1, 1, 1] and x[0] == 255 / 8
    n, x = mvt.ihist(im, nbins=2, range=(0, 0.5))
    assert n.tolist() == [1, 2]
    n, x = mvt.ihist(np.full((2, 2), 3.0))
    assert n.sum() == 4


def test_colour_planes():
    rgb = mvt.loadppm(str(mvt.data.path("astronaut.ppm")))
    n, x = mvt.ihist(rgb)
    assert n.shape == (256, 3)
    for p in range(3):
        np.testing.assert_array_equal(n[:, p], np.bincount(rgb[..., p].ravel(), minlength=256))


@given(im=arrays(np.uint8, st.tuples(st.integers(1, 8), st.integers(1, 8))),
       nbins=st.integers(1, 300))
def test_property_counts_sum_to_size(im, nbins):
    n, x = mvt.ihist(im, nbins=nbins)
    assert n.sum() == im.size and n.shape == x.shape == (nbins,)
    assert np.all(np.diff(x) > 0)


def test_plot_draws_on_current_axes():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    n, x = mvt.ihist(np.arange(256, dtype=np.uint8).reshape(16, 16), plot=True)
    assert len(ax.patches) == 256 and ax.get_xlabel() == "pixel value"
    fig, ax = plt.subplots()
    mvt.ihist(np.zeros((2, 2, 3), np.uint8), plot=True)
    assert len(ax.lines) == 3


def test_errors():
    with pytest.raises(ValueError, match="ihist: argument 'nbins' must be >= 1"):
        mvt.ihist(np.zeros((2, 2)), nbins=0)
    with pytest.raises(ValueError, match="ihist: argument 'range'"):
        mvt.ihist(np.zeros((2, 2), np.uint8), range=(0, 1))
    with pytest.raises(ValueError, match="lo < hi"):
        mvt.ihist(np.zeros((2, 2)), range=(1, 1))
    with pytest.raises(TypeError, match="ihist: argument 'plot'"):
        mvt.ihist(np.zeros((2, 2)), plot="yes")
    with pytest.raises(TypeError, match="ihist"):
        mvt.ihist(None)
