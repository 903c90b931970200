"""Edge detection: icanny (gradient-direction NMS + hysteresis) and zcross."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt
import mvt.data
from mvt._kernels import load
from mvt.filters import canny
from mvt.filters._conv import kernel_input


@pytest.fixture(scope="module")
def camera():
    return mvt.loadpgm(mvt.data.path("camera.pgm"))


# ---------------------------------------------------------------- icanny
def disc(n=41, r=12.3):
    y, x = np.mgrid[:n, :n]
    return (np.hypot(x - n // 2, y - n // 2) <= r).astype(np.uint8) * 200


def test_icanny_square_outline():
    im = np.zeros((20, 20))
    im[5:15, 5:15] = 1.0
    e = mvt.icanny(im)
    edge = e > 0
    # one-pixel-wide outline: one edge pixel per row (per column) on each side
    for r in range(7, 13):
        assert edge[r].sum() == 2
        assert edge[:, r].sum() == 2
    # on the step between columns 4 and 5 the larger of the two equal magnitudes is kept
    cols = np.flatnonzero(edge[10])
    assert cols[0] in (4, 5) and cols[1] in (14, 15)
    assert e.max() == 1.0 and e.min() == 0.0 and e.dtype == np.float64


def test_icanny_disc_is_thin_and_closed():
    e = mvt.icanny(disc())
    edge = e > 0
    y, x = np.nonzero(edge)
    d = np.hypot(x - 20, y - 20)
    assert np.all(np.abs(d - 12.3) < 1.5)         # every edge pixel lies on the circle
    # closed: all 8 compass directions from the centre hit the outline
    for dy, dx in [(0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1)]:
        ray = [edge[20 + k * dy, 20 + k * dx] for k in range(8, 15)]
        assert any(ray), (dy, dx)
    # thin: no 2x2 block of edge pixels
    blocks = edge[:-1, :-1] & edge[1:, :-1] & edge[:-1, 1:] & edge[1:, 1:]
    assert not blocks.any()


def test_icanny_manual_example(camera):
    # >> ic = icanny(lena);   defaults sigma 1, th1 0.5, th0 0.1
    ic = mvt.icanny(camera)
    assert ic.shape == camera.shape and ic.dtype == np.float64
    assert ic.max() == 1.0 and ic.min() == 0.0
    edge = ic > 0
    assert 0.005 < edge.mean() < 0.1
    assert np.all(ic[edge] > 0.1)                  # nothing below the lower threshold survives
    # edges are thin: almost no 2x2 blocks of edge pixels
    blocks = edge[:-1, :-1] & edge[1:, :-1] & edge[:-1, 1:] & edge[1:, 1:]
    assert blocks.sum() < 0.01 * edge.sum()
    np.testing.assert_array_equal(mvt.icanny(camera, 1, 0.5, 0.1), ic)


def test_icanny_output_is_normalised_strength_at_edge_pixels(camera):
    im = camera[100:228, 150:278]
    e0 = mvt.icanny(im, 1.5, 0)                   # th1 = 0: no hysteresis
    e = mvt.icanny(im, 1.5, 0.4, 0.1)
    assert e0.max() == 1.0
    kept = e > 0
    # hysteresis only removes pixels; the kept ones hold the un-thresholded strength
    np.testing.assert_array_equal(e[kept], e0[kept])
    assert np.all(e[kept] > 0.1) and kept.sum() < (e0 > 0).sum()
    # every connected piece holds a seed >= th1
    from scipy import ndimage

    labels, n = ndimage.label(kept, structure=np.ones((3, 3)))
    assert n > 0
    assert np.all(ndimage.maximum(e, labels, np.arange(1, n + 1)) >= 0.4)
    # and a pixel > th0 8-adjacent to an accepted one is accepted
    grown = ndimage.binary_dilation(kept, structure=np.ones((3, 3))) & (e0 > 0.1)
    np.testing.assert_array_equal(grown, kept)


def test_icanny_thresholds_scale_free(camera):
    im = camera[:96, :96]
    np.testing.assert_allclose(mvt.icanny(im), mvt.icanny(3.5 * im.astype(float) + 7), atol=1e-12)


def test_icanny_sigma_smooths(camera):
    im = camera[200:328, 200:328]
    assert (mvt.icanny(im, 3) > 0).sum() < (mvt.icanny(im, 1) > 0).sum()


def test_icanny_direction_matters():
    # A diagonal step: per-axis suppression (Release 2) keeps a doubled edge, this gives one
    y, x = np.mgrid[:30, :30]
    im = (x + y > 29).astype(float)
    edge = mvt.icanny(im) > 0
    for r in range(8, 22):
        assert edge[r].sum() in (1, 2)
        cols = np.flatnonzero(edge[r])
        assert np.all(np.abs(cols + r - 29) <= 1)


def test_icanny_border_not_an_edge():
    im = np.full((15, 15), 200, np.uint8)
    im[:, 7:] = 50                                 # one vertical edge, the border replicated
    edge = mvt.icanny(im) > 0
    assert np.all(edge[1:-1].sum(axis=1) == 1)
    assert not edge[0].any() and not edge[-1].any() and not edge[:, 0].any()


def test_icanny_flat_and_tiny():
    assert not mvt.icanny(np.full((6, 6), 3, np.uint8)).any()
    assert mvt.icanny(np.ones((1, 1))).shape == (1, 1)
    assert mvt.icanny(np.eye(2, dtype=bool)).shape == (2, 2)


def test_icanny_errors():
    with pytest.raises(ValueError, match="icanny: argument 'im' must be a 2-D image"):
        mvt.icanny(np.ones((5, 5, 3)))
    with pytest.raises(ValueError, match="icanny: argument 'sigma' must be > 0"):
        mvt.icanny(np.ones((5, 5)), 0)
    with pytest.raises(ValueError, match="icanny: argument 'th1' must be in"):
        mvt.icanny(np.ones((5, 5)), 1, 1.5)
    with pytest.raises(ValueError, match="icanny: argument 'th0' must be >= 0"):
        mvt.icanny(np.ones((5, 5)), 1, 0.5, -0.1)
    with pytest.raises(ValueError, match="must not exceed 'th1'"):
        mvt.icanny(np.ones((5, 5)), 1, 0.2, 0.3)
    with pytest.raises(ValueError, match="NaN"):
        mvt.icanny(np.full((5, 5), np.nan))
    with pytest.raises(TypeError, match="icanny: argument 'th1'"):
        mvt.icanny(np.ones((5, 5)), 1, "high")


def _edges(backend, im, sigma, nbands=1):
    # in bands of rows, as the threads do: each band's maximum, then the largest
    out = np.zeros(im.shape)
    smooth, diff = canny._factors(sigma)
    kern = load("_canny", backend)
    edges = np.linspace(0, im.shape[0], nbands + 1).astype(int)
    im8, imf = canny._edge_images(im)
    best = max(kern.edges(im8, imf, smooth, diff, int(y0), int(y1), out)
               for y0, y1 in zip(edges[:-1], edges[1:], strict=True))
    return out, best


def _reference_edges(im, sigma):
    gx, gy = canny._gradients(im, sigma)
    return canny._nms(gx, gy, np.sqrt(gx * gx + gy * gy))


@pytest.mark.parametrize("dtype", [np.uint8, np.float64])  # the dtypes the kernel exports
def test_edges_kernel_matches_numpy_reference(backend, dtype, camera):
    rng = np.random.default_rng(11)
    images = [camera[200:260, 100:171], rng.random((17, 23)) * 200, np.zeros((6, 7)),
              camera[:3, :4], camera[:1, :1], camera[:2, :9], camera[:9, :2]]
    for im in images:
        im = im.astype(dtype)
        for sigma in (0.5, 1.0, 1.7):
            out, best = _edges(backend, im, sigma)
            # the gradients, the magnitude and the suppression equal the NumPy steps, bit for bit
            np.testing.assert_array_equal(out, _reference_edges(im, sigma))
            assert best == out.max()
            assert not out[0].any() and not out[-1].any()
            assert not out[:, 0].any() and not out[:, -1].any()
            for nbands in (2, 3, min(5, im.shape[0])):
                banded, top = _edges(backend, im, sigma, nbands)
                np.testing.assert_array_equal(banded, out)
                assert top == best


def _special_cases():
    # small float64 images of special values, with the factors pairs the kernel takes
    # (ks symmetric, kd antisymmetric); a negative ks (centre included) makes gy = -0.0 where
    # the column sums are +0.0, the case the floating-point flags of the kernel treat
    # differently from `dy >= 0.0` (issue 27)
    rng = np.random.default_rng(27)
    values = [0.0, -0.0, 1.0, -1.0, 2.0, 5e-324, -5e-324, 1e-300, 1e-160, 1e150, -1e150]
    factors = [(np.array([0.25, 0.5, 0.25]), np.array([0.5, 0.0, -0.5])),
               (np.array([-0.5, -1.0, -0.5]), np.array([0.5, 0.0, -0.5])),
               (np.array([-1.0, 0.0, -1.0]), np.array([-1.0, 0.0, 1.0])),
               (np.array([0.0, -0.5, -1.0, -0.5, 0.0]), np.array([1.0, 0.5, 0.0, -0.5, -1.0]))]
    for i in range(240):
        h, w = (int(n) for n in rng.integers(3, 9, 2))
        if i % 3 == 0:
            im = rng.choice(values, (h, w))
        elif i % 3 == 1:      # few levels: zero gradients, ties |gx| == |gy|, plateaus
            im = rng.choice([0.0, -0.0, 1.0, 2.0], (h, w))
        else:                 # diagonal ramps: |gx| == |gy| everywhere inside
            im = np.add.outer(np.arange(h), rng.choice([1, -1]) * np.arange(w)) * rng.choice(
                [1.0, -0.0, 1e-310, 1e100])
        ks, kd = factors[i % len(factors)]
        yield np.ascontiguousarray(im, dtype=np.float64), ks, kd


def test_edges_kernel_special_values_match_numpy_reference(backend):
    # -0.0 in the image and in the gradients, subnormals, zero gradients, ties |gx| == |gy|:
    # every backend gives the NumPy reference's edges (np.where selections) bit for bit
    ref = load("_canny", "numpy")
    kern = load("_canny", backend)
    empty8 = np.zeros((0, 0), np.uint8)
    seen = {"negative zero": 0, "tie": 0, "kept": 0, "zero gradient": 0}
    for im, ks, kd in _special_cases():
        h = im.shape[0]
        with np.errstate(under="ignore"):
            gx, gy = ref._gradients(im, ks, kd, 0, h)
            mag = np.sqrt(gx * gx + gy * gy)
        assert np.isfinite(mag).all()   # the NumPy form selects, the kernel multiplies by 0/1
        want, got = np.zeros(im.shape), np.zeros(im.shape)
        best_want = ref.edges(empty8, im, ks, kd, 0, h, want)
        best_got = kern.edges(empty8, im, ks, kd, 0, h, got)
        np.testing.assert_array_equal(got, want)
        assert not np.signbit(got).any() and best_got == best_want
        inner = (slice(1, -1), slice(1, -1))
        zero = (gx == 0) | (gy == 0)
        seen["negative zero"] += int((np.signbit(gy) & zero & (mag > 0))[inner].sum())
        seen["tie"] += int(((np.abs(gx) == np.abs(gy)) & (mag > 0))[inner].sum())
        seen["zero gradient"] += int((mag == 0)[inner].sum())
        seen["kept"] += int((want > 0).sum())
    assert min(seen.values()) > 20, seen       # every special case is exercised


def test_edges_kernel_never_keeps_nan(backend):
    # inf and NaN pixels (icanny refuses them; the kernel must still not keep a NaN)
    kern = load("_canny", backend)
    rng = np.random.default_rng(3)
    ks, kd = canny._factors(1.0)
    for _ in range(20):
        im = rng.choice([0.0, -0.0, 1.0, 3.0, np.inf, -np.inf, np.nan], (9, 11))
        out = np.zeros(im.shape)
        with np.errstate(invalid="ignore", over="ignore"):
            best = kern.edges(np.zeros((0, 0), np.uint8), im, ks, kd, 0, 9, out)
        assert not np.isnan(out).any() and not np.isnan(best)


@pytest.mark.parametrize("dtype", [np.float32, np.uint16, np.int32, np.bool_])
def test_other_dtypes_give_the_edges_of_their_float64_copy(dtype, camera):
    # pixels are widened before they are weighted: the same result as float64 pixels, and the
    # same as the NumPy steps on the image as it is
    im = (camera[100:160, 50:131] > 100) if dtype is np.bool_ else camera[100:160, 50:131]
    im = im.astype(dtype) * (1 if dtype is np.bool_ else 7)
    im = im.astype(dtype)
    np.testing.assert_array_equal(mvt.icanny(im), mvt.icanny(im.astype(np.float64)))
    out, _ = _edges(None, np.ascontiguousarray(kernel_input(im)), 1.0)
    np.testing.assert_array_equal(out, _reference_edges(im, 1.0))


def test_nms_hand_case():
    # a horizontal gradient ridge: mag peaks at column 2 in every row
    mag = np.tile(np.array([0.0, 1, 3, 1, 0]), (4, 1))
    out = canny._nms(np.ones_like(mag), np.zeros_like(mag), mag)
    expected = np.zeros_like(mag)
    expected[1:3, 2] = 3
    np.testing.assert_array_equal(out, expected)
    # a plateau of two equal maxima keeps exactly one: the first, whose neighbour down the
    # gradient (to the left here) is smaller; the second is not greater than the first
    mag = np.tile(np.array([0.0, 1, 3, 3, 1, 0]), (3, 1))
    out = canny._nms(np.ones_like(mag), np.zeros_like(mag), mag)
    np.testing.assert_array_equal(np.flatnonzero(out[1]), [2])
    # a diagonal gradient: the neighbours are the diagonal ones, (r+sy, c+sx) and (r-sy, c-sx),
    # whatever the pixels beside are
    def centre(gx, gy, mag):
        return canny._nms(np.full((3, 3), float(gx)), np.full((3, 3), float(gy)), mag)[1, 1]

    mag = np.array([[0.5, 5, 0], [5, 1, 5], [0, 5, 0.5]])
    assert centre(1, 1, mag) == 1.0 and centre(-1, -1, mag) == 1.0
    mag[2, 2] = 1.5
    assert centre(1, 1, mag) == 0.0 and centre(-1, -1, mag) == 0.0
    assert centre(1, -1, mag) == 1.0 and centre(-1, 1, mag) == 1.0    # (r-1, c+1), (r+1, c-1)
    mag[2, 0] = 1.5
    assert centre(-1, 1, mag) == 0.0
    # interpolation: gradient (2, 1), up-neighbour (1 - 1/2) mag[r, c+1] + 1/2 mag[r+1, c+1]
    mag = np.zeros((3, 3))
    mag[1, 1], mag[1, 2], mag[2, 2] = 1.0, 0.5, 1.5           # up = 0.25 + 0.75 = 1.0: kept
    assert canny._nms(np.full((3, 3), 2.0), np.ones((3, 3)), mag)[1, 1] == 1.0
    mag[2, 2] = 1.5 + 1e-9                                    # up > 1: suppressed
    assert canny._nms(np.full((3, 3), 2.0), np.ones((3, 3)), mag)[1, 1] == 0.0


def test_gaussian_derivative_units():
    ramp = np.tile(np.arange(20.0) * 2.5, (20, 1))
    gx, gy = canny._gradients(ramp, 1.7)
    np.testing.assert_allclose(gx[7:13, 7:13], 2.5, atol=1e-12)   # w + 1 = 6 from the border
    np.testing.assert_allclose(gy, 0, atol=1e-12)


# ---------------------------------------------------------------- zcross
def test_zcross_rules():
    im = np.array([[-1.0, 1, -1, -1],
                   [2.0, -1, -1, 0],
                   [-1.0, -1, 3, -2]])
    expected = np.array([[True, False, False, True],     # (0,3): below is 0 >= 0
                         [False, False, True, False],     # (1,1): -1 right and below
                         [False, True, False, False]])    # (2,3): nothing outside the image
    np.testing.assert_array_equal(mvt.zcross(im), expected)


def test_zcross_of_log_marks_a_circle():
    from mvt.filters._conv import conv2

    im = disc(51, 15).astype(float)
    zc = mvt.zcross(conv2(im, mvt.klog(2)))
    y, x = np.nonzero(zc[5:-5, 5:-5])
    d = np.hypot(x + 5 - 25, y + 5 - 25)
    assert d.size > 40 and np.all(np.abs(d - 15) < 2)


def test_zcross_manual_example(camera):
    from mvt.filters._conv import conv2

    log = conv2(camera, mvt.klog(1))
    zc = mvt.zcross(log)
    assert zc.shape == camera.shape and zc.dtype == bool
    neg = log < 0
    assert np.all(neg[zc])                       # marked on the negative side
    assert 0.02 < zc.mean() < 0.5


@given(arrays(np.float64, st.tuples(st.integers(1, 8), st.integers(1, 8)),
              elements=st.floats(-10, 10) | st.just(np.nan)))
def test_zcross_matches_definition(a):
    h, w = a.shape
    expected = np.zeros((h, w), bool)
    for r in range(h):
        for c in range(w):
            if a[r, c] < 0:
                expected[r, c] = (c + 1 < w and a[r, c + 1] >= 0) or (r + 1 < h and
                                                                       a[r + 1, c] >= 0)
    np.testing.assert_array_equal(mvt.zcross(a), expected)


def test_zcross_errors():
    with pytest.raises(ValueError, match="zcross: argument 'im' must be a 2-D image"):
        mvt.zcross(np.ones((3, 3, 3)))
    with pytest.raises(TypeError, match="zcross"):
        mvt.zcross("image")


def test_hysteresis_kernel_matches_label_reference(backend):
    rng = np.random.default_rng(12)
    for shape in [(1, 1), (3, 1), (9, 13), (40, 37)]:
        raw = 7.5 * rng.random(shape) ** 3
        raw[rng.random(shape) < 0.3] = 0
        emax = raw.max()
        e = raw / emax
        for th1, th0 in [(0.5, 0.1), (0.3, 0.3), (0.9, 0.0), (1.0, 0.05)]:
            out = raw.copy()
            load("_canny", backend).hysteresis(out, emax, th1, th0)   # in place
            np.testing.assert_array_equal(out, np.where(canny._hysteresis(e, th1, th0), e, 0.0))


def test_hysteresis_kernel_tiny_magnitudes(backend):
    # edge strengths among the subnormal floats: the seed test stays exact, and dividing an
    # accepted (negated) value by emax again would overflow
    e = np.array([[0, 7, 0], [0, 2, 0], [0, 8, 0]]) * 5e-324
    emax = e.max()
    out = e.copy()
    load("_canny", backend).hysteresis(out, emax, 0.8, 0.1)
    np.testing.assert_array_equal(out, np.where(canny._hysteresis(e / emax, 0.8, 0.1),
                                                e / emax, 0.0))
    assert out[0, 1] == 7 / 8 and out[2, 1] == 1.0
