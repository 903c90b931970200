"""mvt.filters._conv.conv2 is MATLAB's conv2(A, K, 'same'): the full convolution, cropped from
index floor(size(K)/2)."""

import numpy as np
import pytest
from scipy.signal import convolve2d

from mvt.filters._conv import conv2, conv2_separable, sepconv_band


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


# ---------------------------------------------------------------- the _sepconv kernel
from mvt._kernels import load  # noqa: E402
from mvt.filters._conv import separable  # noqa: E402

SHAPES = [(1, 1), (2, 3), (7, 9), (13, 4), (4, 13)]
KLENS = [(1, 1), (2, 4), (3, 5), (9, 1), (11, 12), (15, 15)]


def _replicate_reference(im, kc, kr):
    pad = np.pad(im, ((len(kc), len(kc)), (len(kr), len(kr))), mode="edge")
    full = convolve2d(pad, np.outer(kc, kr), "full")
    r0, c0 = len(kc) // 2 + len(kc), len(kr) // 2 + len(kr)
    return full[r0:r0 + im.shape[0], c0:c0 + im.shape[1]]


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("klens", KLENS)
def test_sepconv_kernel_matches_matlab_crop(backend, shape, klens):
    rng = np.random.default_rng(hash((shape, klens)) % 2**32)
    im, kc, kr = rng.random(shape), rng.random(klens[0]), rng.random(klens[1])
    r0, c0 = klens[0] // 2, klens[1] // 2
    zero = convolve2d(im, np.outer(kc, kr), "full")[r0:r0 + shape[0], c0:c0 + shape[1]]
    rep = _replicate_reference(im, kc, kr)
    k, py = load("_sepconv", backend), load("_sepconv", "python")

    def run(kern, replicate, step, nbands=1):
        # in bands of output rows, each from its first row yo0 on, as the threads do
        out = np.zeros((-(-shape[0] // step), -(-shape[1] // step)))
        edges = np.linspace(0, out.shape[0], nbands + 1).astype(int)
        for y0, y1 in zip(edges[:-1], edges[1:], strict=True):
            sepconv_band(kern, im, kc, kr, replicate, step, int(y0), out[y0:y1])
        return out

    for step in (1, 2, 3):
        for replicate, ref in ((0, zero), (1, rep)):
            out = run(k, replicate, step)
            np.testing.assert_allclose(out, ref[::step, ::step], atol=1e-12)
            np.testing.assert_array_equal(out, run(py, replicate, step))
            np.testing.assert_array_equal(out, run(k, replicate, step, 3))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32, np.float64, np.int16, bool])
def test_separable_dtypes_and_planes(backend, dtype):
    rng = np.random.default_rng(2)
    im = rng.integers(0, 200, (6, 7, 3)).astype(dtype)
    kc, kr = np.array([1.0, 2, 1]), np.array([1.0, 0, -1])
    before = im.copy()
    out = separable(im, kc, kr, backend=backend)
    assert out.dtype == np.float64 and out.shape == im.shape
    np.testing.assert_array_equal(im, before)                 # the input is never written
    for p in range(3):
        np.testing.assert_allclose(out[..., p], conv2(im[..., p], np.outer(kc, kr)), atol=1e-12)


def test_separable_weights_float32_pixels_in_double_precision(backend):
    # float32 pixels times float64 weights: products and sums in float64, as for float64 pixels
    # (the compiled kernel once multiplied in float32, 4e-8 away)
    im = np.random.default_rng(4).random((9, 11)).astype(np.float32)
    kc, kr = np.array([0.1, 0.3, 0.2, 0.4]), np.array([0.7, 0.05, 0.25])
    for step in (1, 2):
        np.testing.assert_array_equal(separable(im, kc, kr, step=step, backend=backend),
                                      separable(im.astype(np.float64), kc, kr, step=step,
                                                backend=backend))
