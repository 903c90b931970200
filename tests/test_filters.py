"""Linear filters: ismooth, ilaplace, isobel, ipyramid, ishrink (manual section "ismooth" etc.).

Expected values come from independent computations: scipy.signal.convolve2d (MATLAB conv2
'same' for odd kernels), hand-worked stencils, or closed forms.
"""


import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.signal import convolve2d

import mvt
import mvt.data
from mvt.filters._conv import sepconv_band

SOBEL_X = np.array([[-1.0, 0, 1], [-2, 0, 2], [-1, 0, 1]])  # the manual's kernel (correlation)


def same(im, k):
    """MATLAB conv2(im, k, 'same') for an odd kernel, by scipy.signal."""
    return convolve2d(np.asarray(im, float), k, mode="same", boundary="fill")


@pytest.fixture(scope="module")
def camera():
    return mvt.loadpgm(mvt.data.path("camera.pgm"))


# ---------------------------------------------------------------- ismooth
@pytest.mark.parametrize("sigma", [0.5, 1, 1.3, 2, 4])
def test_ismooth_is_conv2_with_kgauss(sigma):
    im = np.random.default_rng(0).integers(0, 256, (23, 31)).astype(np.uint8)
    np.testing.assert_allclose(mvt.ismooth(im, sigma), same(im, mvt.kgauss(sigma)), atol=1e-10)


def test_ismooth_manual_example(camera):
    out = mvt.ismooth(camera, 4)
    assert out.shape == (512, 512) and out.dtype == np.float64
    # away from the border, a unit-sum kernel keeps the mean; the zero border darkens the edge
    inner = same(camera, mvt.kgauss(4))
    np.testing.assert_allclose(out, inner, atol=1e-9)
    assert out[0, 0] < out[20, 20] or camera[0, 0] == 0


def test_ismooth_every_plane_and_dtypes():
    rng = np.random.default_rng(1)
    rgb = rng.integers(0, 65536, (9, 8, 3)).astype(np.uint16)
    out = mvt.ismooth(rgb, 1)
    assert out.dtype == np.float64 and out.shape == rgb.shape
    for p in range(3):
        np.testing.assert_allclose(out[..., p], same(rgb[..., p], mvt.kgauss(1)), atol=1e-8)
    # no wrap or saturation: a bright uint8 impulse keeps its full energy
    im = np.zeros((9, 9), np.uint8)
    im[4, 4] = 255
    assert mvt.ismooth(im, 1).sum() == pytest.approx(255.0)
    b = mvt.ismooth(np.eye(5, dtype=bool), 1)
    np.testing.assert_allclose(b, mvt.ismooth(np.eye(5), 1))
    np.testing.assert_allclose(mvt.ismooth(rgb.astype(np.float32), 1), out, rtol=1e-6)


def test_ismooth_kernel_larger_than_image():
    im = np.arange(6.0).reshape(2, 3)
    np.testing.assert_allclose(mvt.ismooth(im, 3), same(im, mvt.kgauss(3)), atol=1e-12)


def test_ismooth_errors():
    with pytest.raises(ValueError, match="ismooth: argument 'sigma' must be > 0"):
        mvt.ismooth(np.ones((3, 3)), 0)
    with pytest.raises(TypeError, match="ismooth: argument 'sigma'"):
        mvt.ismooth(np.ones((3, 3)), "2")
    with pytest.raises(ValueError, match="ismooth: argument 'im'"):
        mvt.ismooth(np.ones(3), 1)
    with pytest.raises(TypeError, match="ismooth: argument 'im'"):
        mvt.ismooth(np.ones((3, 3), complex), 1)


images = arrays(np.float64, st.tuples(st.integers(1, 12), st.integers(1, 12)),
                elements=st.floats(-1e3, 1e3))


@given(images, images.map(lambda a: a[::-1]), st.floats(-5, 5), st.floats(0.3, 3))
def test_ismooth_is_linear(a, b, alpha, sigma):
    if a.shape != b.shape:
        b = np.resize(b, a.shape)
    lhs = mvt.ismooth(alpha * a + b, sigma)
    rhs = alpha * mvt.ismooth(a, sigma) + mvt.ismooth(b, sigma)
    np.testing.assert_allclose(lhs, rhs, atol=1e-9 * (1 + np.abs(a).max() + np.abs(b).max()))


@given(images, st.floats(0.3, 3))
def test_ismooth_separable_equals_2d_kernel(a, sigma):
    np.testing.assert_allclose(mvt.ismooth(a, sigma), same(a, mvt.kgauss(sigma)),
                               atol=1e-10 * (1 + np.abs(a).max()))


# ---------------------------------------------------------------- ilaplace
def test_ilaplace_is_conv2_with_klaplace():
    rng = np.random.default_rng(2)
    im = rng.random((10, 13, 3))
    out = mvt.ilaplace(im)
    for p in range(3):
        np.testing.assert_allclose(out[..., p], same(im[..., p], mvt.klaplace()), atol=1e-13)


def test_ilaplace_hand_values():
    im = np.zeros((5, 5), np.uint8)
    im[2, 2] = 200
    out = mvt.ilaplace(im)
    assert out[2, 2] == 800 and out[1, 2] == out[2, 1] == out[3, 2] == out[2, 3] == -200
    assert out[1, 1] == 0 and out.dtype == np.float64
    np.testing.assert_array_equal(mvt.ilaplace(np.ones((1, 1))), [[4.0]])
    with pytest.raises(ValueError, match="ilaplace: argument 'im'"):
        mvt.ilaplace(np.ones((2, 2, 2, 2)))


# ---------------------------------------------------------------- isobel
def test_isobel_signs_and_values():
    ramp = np.tile(np.arange(6.0), (6, 1))           # increases to the right by 1/pixel
    ih, iv = mvt.isobel(ramp, gradients=True)
    assert np.all(ih[1:-1, 1:-1] == 8) and np.all(iv[1:-1, 1:-1] == 0)
    ih, iv = mvt.isobel(ramp.T.copy(), gradients=True)  # increases downward
    assert np.all(iv[1:-1, 1:-1] == 8) and np.all(ih[1:-1, 1:-1] == 0)
    g = mvt.isobel(ramp, gradients=True)
    assert isinstance(g, mvt.filters.SobelGradients) and g.ih is g[0] and g.iv is g[1]


def test_isobel_is_correlation_with_manual_kernel(camera):
    from scipy.signal import correlate2d

    im = camera[100:140, 200:260]
    ih, iv = mvt.isobel(im, gradients=True)
    np.testing.assert_allclose(ih, correlate2d(im.astype(float), SOBEL_X, "same"), atol=1e-9)
    np.testing.assert_allclose(iv, correlate2d(im.astype(float), SOBEL_X.T, "same"), atol=1e-9)
    np.testing.assert_allclose(mvt.isobel(im), np.hypot(ih, iv), atol=1e-9)


def test_isobel_user_kernel():
    rng = np.random.default_rng(3)
    im = rng.random((12, 15))
    k = mvt.kdgauss(1)
    ih, iv = mvt.isobel(im, k, gradients=True)
    np.testing.assert_allclose(ih, same(im, k), atol=1e-12)
    np.testing.assert_allclose(iv, same(im, k.T), atol=1e-12)
    # the default kernel passed explicitly gives the default result (conv2 flips it)
    sh = -SOBEL_X
    np.testing.assert_allclose(mvt.isobel(im, sh), mvt.isobel(im), atol=1e-12)
    # kdgauss is positive for intensity increasing to the right, as the default
    ramp = np.tile(np.arange(9.0), (9, 1))
    assert mvt.isobel(ramp, k, gradients=True).ih[4, 4] > 0


def test_isobel_errors():
    with pytest.raises(ValueError, match="isobel: argument 'im' must be a 2-D image"):
        mvt.isobel(np.ones((4, 4, 3)))
    with pytest.raises(ValueError, match="isobel: argument 'Dx'"):
        mvt.isobel(np.ones((4, 4)), np.ones(3))
    with pytest.raises(TypeError, match="isobel: argument 'Dx'"):
        mvt.isobel(np.ones((4, 4)), "sobel")
    with pytest.raises(TypeError, match="isobel: argument 'gradients'"):
        mvt.isobel(np.ones((4, 4)), gradients="yes")
    with pytest.raises(TypeError):
        mvt.isobel(np.ones((4, 4)), None, True)     # the keyword is keyword-only


# ---------------------------------------------------------------- ipyramid, ishrink
def test_ipyramid_manual_example_to_1x1(camera):
    p = mvt.ipyramid(camera)
    assert [q.shape for q in p] == [(512 >> i, 512 >> i) for i in range(10)]
    # p[0] is the input (Release 2: p{1} = im), a copy in its own dtype; the rest computed
    assert p[0].dtype == camera.dtype and not np.shares_memory(p[0], camera)
    assert all(q.dtype == np.float64 for q in p[1:])
    np.testing.assert_array_equal(p[0], camera)
    # the manual's loop: the first 5 levels placed side by side fill 992 columns
    p5 = mvt.ipyramid(camera, 5)
    assert sum(q.shape[1] for q in p5[:5]) == 992


def test_ismooth_ipyramid_icanny_in_threads_are_the_same(camera, monkeypatch):
    # bands of output rows on 3 threads (bands of any size allowed here): the same sums
    from mvt import _kernels

    im = camera[:61, :45]
    one = mvt.set_num_threads(1)
    try:
        smooth, pyramid = mvt.ismooth(im, 2), mvt.ipyramid(im.astype(np.float32))
        edges = mvt.icanny(im)
        monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
        mvt.set_num_threads(3)
        np.testing.assert_array_equal(mvt.ismooth(im, 2), smooth)
        np.testing.assert_array_equal(mvt.icanny(im), edges)
        for got, want in zip(mvt.ipyramid(im.astype(np.float32)), pyramid, strict=True):
            np.testing.assert_array_equal(got, want)
    finally:
        mvt.set_num_threads(one)


def test_ipyramid_levels_are_smooth_then_decimate():
    rng = np.random.default_rng(4)
    im = rng.random((13, 10))
    p = mvt.ipyramid(im, 1.5, 3)
    assert len(p) == 4
    for a, b in zip(p[:-1], p[1:], strict=True):
        np.testing.assert_allclose(b, same(a, mvt.kgauss(1.5))[::2, ::2], atol=1e-12)
    assert [q.shape for q in p] == [(13, 10), (7, 5), (4, 3), (2, 2)]
    p0 = mvt.ipyramid(im, 1, 0)
    assert len(p0) == 1 and not np.shares_memory(p0[0], im)
    p0[0][0, 0] = -1.0     # the caller's image is not changed through the pyramid
    assert im[0, 0] >= 0
    assert mvt.ipyramid(np.ones((5, 1)))[-1].shape == (1, 1)


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32, np.int16, bool])
def test_ipyramid_of_any_dtype_equals_that_of_its_float64_copy(camera, dtype):
    # the first level is made from the input as it is, the others from float64 levels
    im = np.stack([camera[:40, :56], camera[100:140, 200:256]], axis=2) // 2
    im = (im > 60) if dtype is bool else im.astype(dtype)
    ref = mvt.ipyramid(im.astype(np.float64))
    p = mvt.ipyramid(im)
    assert len(p) == len(ref) == 7
    assert p[0].dtype == im.dtype
    np.testing.assert_array_equal(p[0], im)
    for a, b in zip(p[1:], ref[1:], strict=True):
        assert a.dtype == np.float64
        np.testing.assert_array_equal(a, b)


def test_sepconv_uint8_ring_is_the_float64_path(backend):
    # a uint8 image reaches sepconv with a ring of float64 rows, each image row converted once
    # when it enters the column window; the float64 image is read directly: the same sums, to
    # the bit, for every kernel length (odd, even, longer than the image), step, edge mode and
    # band of output rows (a band starts with an empty ring)
    from mvt._kernels import load

    kernel = load("_sepconv", backend)
    rng = np.random.default_rng(8)
    for h, w in [(1, 1), (2, 9), (7, 5), (23, 17)]:
        im = rng.integers(0, 256, (h, w)).astype(np.uint8)
        for nc in (1, 2, 5, 9, 13):
            kcol, krow = rng.standard_normal(nc), rng.standard_normal(max(nc - 2, 1))
            for step in (1, 2, 3):
                for replicate in (0, 1):
                    ho, wo = -(-h // step), -(-w // step)
                    ref = np.zeros((ho, wo))
                    sepconv_band(kernel, im.astype(np.float64), kcol, krow, replicate, step,
                                 0, ref)
                    for cut in sorted({0, 1, ho // 2, ho - 1}):
                        got = np.zeros((ho, wo))
                        sepconv_band(kernel, im, kcol, krow, replicate, step, 0, got[:cut])
                        sepconv_band(kernel, im, kcol, krow, replicate, step, cut, got[cut:])
                        np.testing.assert_array_equal(got, ref, err_msg=f"{h}x{w} {nc} {step}")
    # and ismooth of a uint8 image is ismooth of the same values as float64
    im = rng.integers(0, 256, (40, 31)).astype(np.uint8)
    np.testing.assert_array_equal(mvt.ismooth(im, 2), mvt.ismooth(im.astype(np.float64), 2))


def test_pyramid5_is_sepconv_bit_for_bit(backend):
    # ipyramid's five-tap levels (sigma = 1) use _sepconv.pyramid5 for the rows whose source
    # rows are all inside the image: the same sums as sepconv, to the bit, for both dtypes
    # the kernel takes, odd and even sizes, negative zeros, and any split into bands
    from mvt._kernels import load
    from mvt.filters.linear import _gauss1d

    kernel = load("_sepconv", backend)
    g = _gauss1d(1.0)
    rng = np.random.default_rng(5)
    for h, w in [(5, 5), (6, 9), (11, 8), (40, 33), (3, 7)]:
        for im in (rng.integers(0, 256, (h, w)).astype(np.uint8),
                   rng.standard_normal((h, w)) * np.where(rng.random((h, w)) < 0.2, 0.0, 1.0)
                   * -1.0):
            ho, wo = (h + 1) // 2, (w + 1) // 2
            ref = np.zeros((ho, wo))
            sepconv_band(kernel, im, g, g, 0, 2, 0, ref)
            hi = (h - 3) // 2 + 1         # rows 1 .. hi - 1 have all five source rows
            for a, b in [(1, hi), (1, max(hi - 1, 1)), (min(2, hi), hi)]:
                if a >= b:
                    continue
                got = ref.copy()
                got[a:b] = 0.0
                kernel.pyramid5(im, g, a, b, got[a:b])
                np.testing.assert_array_equal(got, ref)
                assert np.array_equal(np.signbit(got), np.signbit(ref))
    # and through ipyramid, whose other sigmas still go to sepconv alone
    im = rng.integers(0, 256, (37, 52)).astype(np.uint8)
    for sigma in (1, 1.5):
        plain = mvt.ipyramid(im.astype(np.float64), sigma)
        for a, b in zip(mvt.ipyramid(im, sigma)[1:], plain[1:], strict=True):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_allclose(plain[1], same(im, mvt.kgauss(sigma))[::2, ::2], atol=1e-12)


def test_pyramid5_tiny_shapes_and_any_bands_are_the_numpy_reference(backend):
    # every shape of 1..6 rows and columns (odd widths end on an even sample of their own),
    # uint8 and float64 with signed zeros, each band split, into NaN-filled outputs: the
    # NumPy form (sepconv's sums, one tap at a time) bit for bit, signs of zero included
    from mvt._kernels import load
    from mvt.filters.linear import _gauss1d

    kern, ref = load("_sepconv", backend), load("_sepconv", "numpy")
    g = _gauss1d(1.0)
    rng = np.random.default_rng(15)
    for h in range(1, 7):
        for w in range(1, 7):
            f64 = rng.standard_normal((h, w))
            f64[rng.random((h, w)) < 0.3] = -0.0
            for im in (rng.integers(0, 256, (h, w)).astype(np.uint8), f64):
                ho, wo = (h + 1) // 2, (w + 1) // 2
                want = np.full((ho, wo), np.nan)
                ref.pyramid5(im, g, 0, ho, want)
                for cut in range(ho + 1):
                    got = np.full((ho, wo), np.nan)
                    if cut:
                        kern.pyramid5(im, g, 0, cut, got[:cut])
                    if cut < ho:
                        kern.pyramid5(im, g, cut, ho, got[cut:])
                    np.testing.assert_array_equal(got, want, err_msg=f"{im.dtype} {h}x{w} {cut}")
                    assert np.array_equal(np.signbit(got), np.signbit(want))


def test_ishrink_manual_example(camera):
    s = mvt.ishrink(camera, 2, 4)
    assert s.shape == (128, 128)
    np.testing.assert_allclose(s, same(camera, mvt.kgauss(2))[::4, ::4], atol=1e-9)
    # the manual's defaults: sigma 2, N 2
    np.testing.assert_allclose(mvt.ishrink(camera), same(camera, mvt.kgauss(2))[::2, ::2],
                               atol=1e-9)


def test_ishrink_colour_and_errors():
    rgb = np.random.default_rng(5).integers(0, 256, (10, 11, 3)).astype(np.uint8)
    s = mvt.ishrink(rgb, 1, 3)
    assert s.shape == (4, 4, 3)
    np.testing.assert_allclose(s[..., 1], same(rgb[..., 1], mvt.kgauss(1))[::3, ::3], atol=1e-9)
    with pytest.raises(ValueError, match="ishrink: argument 'N' must be >= 1"):
        mvt.ishrink(rgb, 1, 0)
    with pytest.raises(ValueError, match="ishrink: argument 'N' must be an integer"):
        mvt.ishrink(rgb, 1, 2.5)
    with pytest.raises(ValueError, match="ipyramid: argument 'N' must be >= 0"):
        mvt.ipyramid(rgb, 1, -1)
    with pytest.raises(ValueError, match="ipyramid: argument 'sigma'"):
        mvt.ipyramid(rgb, -1)


@pytest.mark.parametrize("shape", [(1, 1), (2, 5), (9, 7)])
def test_sobel_kernel_backends_agree(backend, shape):
    from mvt._kernels import load

    rng = np.random.default_rng(13)
    p = np.pad(rng.random(shape) * 255, 1)
    k, ref = load("_sobel", backend), load("_sobel", "python")
    ih, iv, rih, riv, mag, rmag = (np.full(shape, np.nan) for _ in range(6))
    k.sobel_xy(p, ih, iv)
    ref.sobel_xy(p, rih, riv)
    np.testing.assert_array_equal(ih, rih)
    np.testing.assert_array_equal(iv, riv)
    k.sobel_mag(p, mag)
    ref.sobel_mag(p, rmag)
    np.testing.assert_array_equal(mag, rmag)
    np.testing.assert_allclose(mag, np.hypot(ih, iv), rtol=1e-15)
    im = p[1:-1, 1:-1]
    np.testing.assert_allclose(ih, same(im, -SOBEL_X), atol=1e-10)     # conv2 with sh = -SOBEL_X
    np.testing.assert_allclose(iv, same(im, -SOBEL_X.T), atol=1e-10)


def test_isobel_dtypes():
    rng = np.random.default_rng(14)
    im = rng.integers(0, 256, (8, 9))
    ref = mvt.isobel(im.astype(np.float64))
    for dtype in (np.uint8, np.uint16, np.int16, np.float32, bool):
        x = im.astype(dtype)
        np.testing.assert_allclose(mvt.isobel(x), mvt.isobel(x.astype(np.float64)), atol=1e-9)
    np.testing.assert_allclose(mvt.isobel(im.astype(np.uint8)), ref, atol=1e-9)


@pytest.mark.parametrize("shape", [(1, 1), (3, 2), (8, 11)])
def test_laplace_kernel_backends_agree(backend, shape):
    from mvt._kernels import load

    p = np.pad(np.random.default_rng(15).random(shape) * 100, 1)
    out, ref = np.full(shape, np.nan), np.full(shape, np.nan)
    load("_laplace", backend).laplace(p, out)
    load("_laplace", "python").laplace(p, ref)
    np.testing.assert_array_equal(out, ref)
    np.testing.assert_allclose(out, same(p[1:-1, 1:-1], mvt.klaplace()), atol=1e-12)


def test_ishrink_with_a_step_past_the_image_keeps_its_first_pixel():
    # found by the parameter fuzz: N = 1e20 overflowed the kernel's C long
    im = np.arange(12.0).reshape(3, 4)
    np.testing.assert_array_equal(mvt.ishrink(im, 1.0, 10**20), mvt.ishrink(im, 1.0, 4))
    assert mvt.ishrink(im, 1.0, 10**20).shape == (1, 1)
