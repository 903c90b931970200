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


# ------------------------------------- sepconv's two-row column pass and written outputs
_SHAPES_2ROW = [(1, 1), (1, 5), (2, 1), (2, 2), (3, 3), (3, 8), (4, 7), (5, 2), (8, 9), (17, 6)]


def _signed_zeros(rng, shape):
    # standard normal values with a fifth of them -0.0 or +0.0
    im = rng.standard_normal(shape)
    zero = rng.random(shape) < 0.2
    im[zero] = np.where(rng.random(zero.sum()) < 0.5, -0.0, 0.0)
    return im


@pytest.mark.parametrize("shape", _SHAPES_2ROW)
def test_sepconv_two_row_pass_is_the_numpy_reference_bit_for_bit(backend, shape):
    # Without decimation the kernel makes the column sums of output rows y, y + 1 in one pass
    # where their rows are inside the image, one row at a time elsewhere, and it writes every
    # value of its output. Against the NumPy form (one whole-image pass per tap, the same sums
    # in the same order): bit for bit, signs of zero included, for 1..3 rows and columns, odd
    # and even sizes, kernels longer than the image, both dtypes the kernel reads, both edge
    # modes, steps 1..3, and bands of output rows that start on even and odd rows, into
    # outputs full of NaN.
    rng = np.random.default_rng(sum(shape) * 31 + shape[0])
    kern, ref = load("_sepconv", backend), load("_sepconv", "numpy")
    images = (rng.integers(0, 256, shape).astype(np.uint8), _signed_zeros(rng, shape))
    for im in images:
        for nc, nr in ((1, 1), (2, 3), (3, 2), (4, 4), (5, 5), (6, 9), (9, 9), (13, 7)):
            kc, kr = rng.standard_normal(nc), rng.standard_normal(nr)
            for step in (1, 2, 3):
                ho, wo = -(-shape[0] // step), -(-shape[1] // step)
                for replicate in (0, 1):
                    want = np.full((ho, wo), np.nan)
                    sepconv_band(ref, im, kc, kr, replicate, step, 0, want)
                    cuts = sorted({0, 1, 2, 3, ho // 2, ho - 1, ho} & set(range(ho + 1)))
                    for a, b in zip([0, *cuts], [*cuts, ho], strict=True):
                        got = np.full((ho, wo), np.nan)
                        for y0, y1 in ((0, a), (a, b), (b, ho)):
                            if y1 > y0:
                                sepconv_band(kern, im, kc, kr, replicate, step, y0, got[y0:y1])
                        msg = f"{im.dtype} {shape} {nc}x{nr} step {step} rep {replicate} {a}:{b}"
                        np.testing.assert_array_equal(got, want, err_msg=msg)
                        assert np.array_equal(np.signbit(got), np.signbit(want)), msg
    # the uint8 image and its float64 copy: the same sums (the ring holds exact conversions)
    u8 = images[0]
    g = np.array([0.1, 0.2, 0.4, 0.2, 0.1])
    a, b = np.full(shape, np.nan), np.full(shape, np.nan)
    sepconv_band(kern, u8, g, g, 0, 1, 0, a)
    sepconv_band(kern, u8.astype(np.float64), g, g, 0, 1, 0, b)
    np.testing.assert_array_equal(a, b)


def test_separable_never_depends_on_the_thread_count_or_band_edges(monkeypatch):
    # run_bands splits the output rows into 1..4 bands (here at any size: the minimum band
    # time set to 1 ns), so a band may start on an odd row inside a two-row group
    import mvt
    from mvt import _kernels

    rng = np.random.default_rng(21)
    im8 = rng.integers(0, 256, (37, 29)).astype(np.uint8)
    imf = _signed_zeros(rng, (37, 29))
    g = np.exp(-np.arange(-4.0, 5.0) ** 2 / 8)
    before = mvt.set_num_threads(1)
    try:
        want = [separable(im, g, g[::-1] * 0.5, replicate=rep, step=step)
                for im in (im8, imf) for rep in (False, True) for step in (1, 2)]
        monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
        for n in (2, 3, 4):
            mvt.set_num_threads(n)
            got = [separable(im, g, g[::-1] * 0.5, replicate=rep, step=step)
                   for im in (im8, imf) for rep in (False, True) for step in (1, 2)]
            for a, b in zip(got, want, strict=True):
                np.testing.assert_array_equal(a, b)
    finally:
        mvt.set_num_threads(before)
