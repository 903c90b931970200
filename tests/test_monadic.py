"""Monadic operations: igamma, imono, inormhist, istretch."""


import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt
import mvt.data


@pytest.fixture(scope="module")
def camera():
    return mvt.loadpgm(mvt.data.path("camera.pgm"))


@pytest.fixture(scope="module")
def astronaut():
    return mvt.loadppm(mvt.data.path("astronaut.ppm"))


# ---------------------------------------------------------------- igamma
def test_igamma_default_maxval_by_dtype():
    u8 = np.array([[0, 51, 255]], np.uint8)
    np.testing.assert_allclose(mvt.igamma(u8, 2), [[0, 255 * 0.2**2, 255]])
    u16 = np.array([[0, 65535]], np.uint16)
    np.testing.assert_allclose(mvt.igamma(u16, 0.45), [[0, 65535]])
    f = np.array([[0.0, 0.5, 1.0]])
    np.testing.assert_allclose(mvt.igamma(f, 1 / 2.2), [[0, 0.5 ** (1 / 2.2), 1]])
    np.testing.assert_array_equal(mvt.igamma(np.array([[True, False]]), 3), [[1.0, 0.0]])


def test_igamma_explicit_maxval_and_planes():
    rgb = np.arange(12, dtype=np.uint8).reshape(2, 2, 3) * 20
    out = mvt.igamma(rgb, 1.5, 256)           # Release 2's default for 0..255 images
    np.testing.assert_allclose(out, 256 * (rgb / 256.0) ** 1.5)
    assert out.dtype == np.float64 and out.shape == rgb.shape


@given(arrays(np.float64, (4, 5), elements=st.floats(0, 1)), st.floats(0.1, 5))
def test_igamma_round_trip_and_monotone(a, gamma):
    back = mvt.igamma(mvt.igamma(a, gamma), 1 / gamma)
    np.testing.assert_allclose(back, a, atol=1e-9)
    order = np.argsort(a, axis=None, kind="stable")
    g = mvt.igamma(a, gamma).ravel()[order]
    assert np.all(np.diff(g) >= -1e-15)


def test_igamma_errors():
    with pytest.raises(ValueError, match="igamma: argument 'gamma' must be > 0"):
        mvt.igamma(np.ones((2, 2)), 0)
    with pytest.raises(ValueError, match="igamma: argument 'maxval' must be > 0"):
        mvt.igamma(np.ones((2, 2)), 1, 0)
    with pytest.raises(ValueError, match="igamma: argument 'im' must be non-negative"):
        mvt.igamma(np.array([[-0.5, 1]]), 2)
    with pytest.raises(TypeError, match="igamma: argument 'gamma'"):
        mvt.igamma(np.ones((2, 2)), "sRGB")


# ---------------------------------------------------------------- imono
def test_imono_rec601_values():
    px = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255]]], np.uint8)
    np.testing.assert_allclose(mvt.imono(px), [[0.299 * 255, 0.587 * 255, 0.114 * 255, 255]])
    np.testing.assert_allclose(mvt.imono(px, method="rec709"),
                               [[0.2125 * 255, 0.7154 * 255, 0.0721 * 255, 255]], atol=1e-9)
    v = mvt.imono(px, method="value")
    assert v.dtype == np.uint8 and v.tolist() == [[255, 255, 255, 255]]


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
@pytest.mark.parametrize("method, weights, denom", [("rec601", (299, 587, 114), 1000),
                                                    ("rec709", (2125, 7154, 721), 10000)])
def test_imono_of_integer_levels_is_the_exact_luma_to_an_ulp(dtype, method, weights, denom):
    # the weights are decimal fractions: the exact luma is an integer sum over the denominator,
    # which float64 division rounds once (three float64 products and two sums were up to
    # 2 ulp away)
    rgb = np.random.default_rng(3).integers(0, np.iinfo(dtype).max, (700, 600, 3),
                                            endpoint=True).astype(dtype)
    x = rgb.astype(np.int64)
    exact = (weights[0] * x[..., 0] + weights[1] * x[..., 1] + weights[2] * x[..., 2]) / denom
    np.testing.assert_array_max_ulp(mvt.imono(rgb, method=method), exact, maxulp=1)


def test_imono_real_image(astronaut):
    g = mvt.imono(astronaut)
    assert g.shape == astronaut.shape[:2] and g.dtype == np.float64
    x = astronaut.astype(float)
    np.testing.assert_allclose(g, 0.299 * x[..., 0] + 0.587 * x[..., 1] + 0.114 * x[..., 2],
                               atol=1e-9)
    assert 0 <= g.min() and g.max() <= 255
    np.testing.assert_array_equal(mvt.imono(astronaut, method="VALUE"), astronaut.max(axis=2))


def test_imono_in_threads_is_the_same(astronaut, monkeypatch):
    # bands of rows on 3 threads (any band size allowed here): every pixel as on one thread
    from mvt import _kernels

    im = astronaut[:61, :45]
    one = mvt.set_num_threads(1)
    try:
        want = [mvt.imono(x) for x in (im, im.astype(np.uint16), im.astype(np.float64))]
        monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
        mvt.set_num_threads(3)
        for x, w in zip((im, im.astype(np.uint16), im.astype(np.float64)), want, strict=True):
            np.testing.assert_array_equal(mvt.imono(x), w)
    finally:
        mvt.set_num_threads(one)


def test_imono_into_out(astronaut):
    for method in ("rec601", "rec709"):
        out = np.full(astronaut.shape[:2], np.nan)
        assert mvt.imono(astronaut, method=method, out=out) is out
        np.testing.assert_array_equal(out, mvt.imono(astronaut, method=method))
    out = np.zeros(astronaut.shape[:2], np.uint8)
    assert mvt.imono(astronaut, method="value", out=out) is out
    np.testing.assert_array_equal(out, astronaut.max(axis=2))
    rgb = astronaut[:5, :7].astype(np.float32)       # converted inside: out stays float64
    out = np.zeros((5, 7))
    mvt.imono(rgb, out=out)
    np.testing.assert_allclose(out, 0.299 * rgb[..., 0] + 0.587 * rgb[..., 1]
                               + 0.114 * rgb[..., 2], rtol=1e-6)


def test_imono_out_errors():
    rgb = np.ones((4, 6, 3))
    with pytest.raises(TypeError, match="imono: argument 'out' must be a NumPy array, got a list"):
        mvt.imono(rgb, out=[[0.0] * 6] * 4)
    with pytest.raises(TypeError, match="imono: argument 'out' must have dtype float64"):
        mvt.imono(rgb, out=np.empty((4, 6), np.float32))
    with pytest.raises(TypeError, match="imono: argument 'out' must have dtype uint8"):
        mvt.imono(rgb.astype(np.uint8), method="value", out=np.empty((4, 6)))
    with pytest.raises(ValueError, match=r"imono: argument 'out' must have shape \(4, 6\)"):
        mvt.imono(rgb, out=np.empty((6, 4)))
    with pytest.raises(ValueError, match="imono: argument 'out' must be a writeable C-contiguous"):
        mvt.imono(rgb, out=np.empty((6, 4)).T)
    frozen = np.empty((4, 6))
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="imono: argument 'out' must be a writeable C-contiguous"):
        mvt.imono(rgb, out=frozen)
    with pytest.raises(ValueError, match="imono: argument 'out' must not share memory"):
        mvt.imono(rgb, out=rgb.reshape(-1)[:24].reshape(4, 6))
    np.testing.assert_array_equal(rgb, 1.0)           # nothing written by a refused call


def test_imono_errors(camera):
    with pytest.raises(ValueError, match="imono: argument 'rgb' must be a 3-D image"):
        mvt.imono(camera)
    with pytest.raises(ValueError, match="imono: argument 'rgb' must have 3 planes"):
        mvt.imono(np.ones((4, 4, 4)))
    with pytest.raises(ValueError, match="imono: argument 'method' must be one of"):
        mvt.imono(np.ones((4, 4, 3)), method="average")


# ---------------------------------------------------------------- inormhist
def test_inormhist_hand_values():
    im = np.array([[0, 0, 0, 1], [1, 2, 7, 7]], np.uint8)
    # cdf at 0,1,2,7 = 3,5,6,8; cdf_min 3, N 8: (cdf - 3) * 255 / 5
    expected = np.array([[0, 0, 0, 102], [102, 153, 255, 255]], float)
    np.testing.assert_allclose(mvt.inormhist(im), expected)
    # the same levels as floats, on another scale, give the same result
    np.testing.assert_allclose(mvt.inormhist(im / 7.0), expected)
    np.testing.assert_allclose(mvt.inormhist(im.astype(np.int32) - 100), expected)
    np.testing.assert_allclose(mvt.inormhist(im.astype(np.uint16) * 300), expected)


def test_inormhist_flat_histogram(camera):
    out = mvt.inormhist(camera)
    assert out.min() == 0 and out.max() == 255 and out.dtype == np.float64
    # the cumulative histogram of the result is (close to) a straight line
    frac_below = [(out <= t).mean() for t in (64, 128, 192)]
    np.testing.assert_allclose(frac_below, [0.25, 0.5, 0.75], atol=0.03)
    # monotone: the order of grey levels is kept
    order = np.argsort(camera, axis=None, kind="stable")
    assert np.all(np.diff(out.ravel()[order]) >= 0)


def test_inormhist_special_values():
    assert not mvt.inormhist(np.full((3, 3), 9, np.uint8)).any()
    im = np.array([[0.1, np.nan, 0.3]])
    out = mvt.inormhist(im)
    assert np.isnan(out[0, 1]) and out[0, 0] == 0 and out[0, 2] == 255
    assert np.isnan(mvt.inormhist(np.full((2, 2), np.nan))).all()
    np.testing.assert_array_equal(mvt.inormhist(np.array([[True, False]])), [[255.0, 0.0]])


def test_inormhist_errors(astronaut):
    with pytest.raises(ValueError, match="inormhist: argument 'im' must be a 2-D image"):
        mvt.inormhist(astronaut)
    with pytest.raises(ValueError, match="inormhist: argument 'im' contains infinite"):
        mvt.inormhist(np.array([[1.0, np.inf]]))


# ---------------------------------------------------------------- istretch
def test_istretch_values_and_joint_planes():
    rgb = np.zeros((1, 2, 3), np.uint8)
    rgb[0, 0] = (10, 20, 30)
    rgb[0, 1] = (50, 60, 110)
    out = mvt.istretch(rgb)
    np.testing.assert_allclose(out, (rgb - 10.0) / 100)          # min 10, max 110 over planes
    np.testing.assert_allclose(mvt.istretch(rgb, 255), (rgb - 10.0) / 100 * 255)
    np.testing.assert_allclose(mvt.istretch(np.array([[-2.0, 2.0]]), -1), [[0.0, -1.0]])


def test_istretch_constant_and_nan():
    assert np.array_equal(mvt.istretch(np.full((3, 2), 5.0)), np.zeros((3, 2)))
    out = mvt.istretch(np.array([[1.0, np.nan, 3.0]]))
    assert out[0, 0] == 0 and np.isnan(out[0, 1]) and out[0, 2] == 1
    assert np.isnan(mvt.istretch(np.full((2, 2), np.nan))).all()
    with pytest.raises(ValueError, match="istretch: argument 'im' contains infinite"):
        mvt.istretch(np.array([[1.0, -np.inf]]))
    with pytest.raises(ValueError, match="istretch: argument 'newmax' must be finite"):
        mvt.istretch(np.ones((2, 2)), np.nan)


@given(arrays(st.sampled_from([np.uint8, np.int16, np.float64]),
              st.tuples(st.integers(1, 6), st.integers(1, 6), st.sampled_from([1, 3])),
              elements=st.integers(0, 200)),
       st.floats(0.5, 1000))
def test_istretch_range(a, newmax):
    if a.dtype != np.uint8:
        a = a - 100                                   # negative values too
    out = mvt.istretch(a, newmax)
    assert out.dtype == np.float64 and out.shape == a.shape
    assert out.min() == 0
    if a.max() > a.min():
        assert out.max() == pytest.approx(newmax)
        # affine: order and ratios of differences are kept
        x = a.astype(float).ravel()
        np.testing.assert_allclose(out.ravel(), (x - x.min()) / (x.max() - x.min()) * newmax)
    else:
        assert out.max() == 0


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float64])
def test_mono_kernel_backends_agree(backend, dtype):
    from mvt._kernels import load

    top = 65535 if dtype == np.uint16 else 255          # 16-bit levels: the largest sums
    rgb = np.random.default_rng(9).integers(0, top, (5, 37, 3), endpoint=True).astype(dtype)
    rgb[0, 0] = top
    out, ref = np.full((5, 37), np.nan), np.full((5, 37), np.nan)   # NaN: every pixel written
    rows = rgb.reshape(5, -1)                                        # the kernel's (H, 3 W) view
    x = rgb.astype(np.int64) if dtype != np.float64 else rgb
    if dtype == np.float64:
        load("_mono", backend).mono(rows, 0.299, 0.587, 0.114, out)
        load("_mono", "python").mono(rows, 0.299, 0.587, 0.114, ref)
        # the same products and the same order of additions as NumPy's expression: equal
        want = 0.299 * x[..., 0] + 0.587 * x[..., 1] + 0.114 * x[..., 2]
    else:
        w = (np.int32(2125), np.int32(7154), np.int32(721))
        load("_mono", backend).mono_int(rows, *w, 1e-4, out)
        load("_mono", "python").mono_int(rows, *w, 1e-4, ref)
        # the integer sum without overflow, then one product
        want = (2125 * x[..., 0] + 7154 * x[..., 1] + 721 * x[..., 2]) * 1e-4
    np.testing.assert_array_equal(out, ref)
    np.testing.assert_array_equal(out, want)


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.bool_])
def test_inormhist_kernels_agree_with_numpy(backend, dtype, monkeypatch):
    # the level histogram and look-up table of mvt/_kernels/_mono.py against np.bincount
    import mvt._kernels as K

    load = K.load
    monkeypatch.setattr(K, "load", lambda name, b=None: load(name, backend))
    rng = np.random.default_rng(4)
    for shape in [(37, 53), (6, 8), (3, 3), (2, 1)]:   # widths 4k + 1, 4k, 3 and 1
        im = rng.integers(0, 3000, shape)
        im = (im > 1500) if dtype == np.bool_ else (im % (256 if dtype == np.uint8 else 3000))
        im = im.astype(dtype)
        if im.min() == im.max():
            im.flat[0] = not im.flat[0] if dtype == np.bool_ else im.flat[0] + 1
        counts = np.bincount(im.ravel().astype(np.intp))
        cdf = np.cumsum(counts)
        c0 = cdf[counts > 0][0]
        expected = ((cdf - c0) * (255.0 / (cdf[-1] - c0)))[im.astype(np.intp)]
        np.testing.assert_array_equal(mvt.inormhist(im), expected)
        np.testing.assert_array_equal(mvt.inormhist(np.asfortranarray(im)), expected)


def test_imono_other_dtypes_and_views():
    rgb = np.random.default_rng(10).integers(0, 100, (4, 6, 3))
    ref = mvt.imono(rgb.astype(np.float64))
    for dtype in (np.int16, np.int64, np.float32, bool):
        np.testing.assert_allclose(mvt.imono(rgb.astype(dtype)),
                                   mvt.imono(rgb.astype(dtype).astype(np.float64)), rtol=1e-15)
    np.testing.assert_allclose(mvt.imono(rgb[:, ::-2]), ref[:, ::-2])   # a non-contiguous view
