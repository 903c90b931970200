"""mvt.filters._conv.conv2 is MATLAB's conv2(A, K, 'same'): the full convolution, cropped from
index floor(size(K)/2)."""

import numpy as np
import pytest
from scipy.signal import convolve2d

from mvt.filters._conv import conv2, conv2_separable


def test_matlab_even_kernel_example():
    # MATLAB: conv([1 2 3], [1 1], 'same') = [3 5 3]; scipy.signal's 'same' crop gives [1 3 5]
    assert conv2(np.array([[1.0, 2, 3]]), np.array([[1.0, 1]])).tolist() == [[3, 5, 3]]


@pytest.mark.parametrize("kshape", [(1, 2), (2, 2), (3, 4), (4, 3), (5, 5), (6, 6), (1, 7)])
def test_crop_of_the_full_convolution(kshape):
    rng = np.random.default_rng(1)
    im, k = rng.random((7, 9)), rng.random(kshape)
    r0, c0 = kshape[0] // 2, kshape[1] // 2
    expected = convolve2d(im, k, "full")[r0:r0 + 7, c0:c0 + 9]
    np.testing.assert_allclose(conv2(im, k), expected, atol=1e-13)
    np.testing.assert_allclose(
        conv2_separable(im, k[:, 0], k[0, :]), conv2(im, np.outer(k[:, 0], k[0, :])), atol=1e-13)


def test_every_plane_and_integer_input():
    im = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    k = np.ones((3, 3))
    out = conv2(im, k)
    assert out.dtype == np.float64 and out.shape == im.shape
    for p in range(3):
        np.testing.assert_array_equal(out[..., p], convolve2d(im[..., p].astype(float), k, "same"))
