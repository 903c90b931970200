"""kgauss, kdgauss, kdog, klog, klaplace, kcircle: the manual's examples, exact properties, and
the analytic responses each kernel must give."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mvt
from mvt.filters._conv import conv2

sigmas = st.floats(min_value=0.3, max_value=6.0)


# -- kgauss ----------------------------------------------------------------------------------
@given(sigmas)
def test_kgauss_unit_sum_symmetry_and_size(sigma):
    k = mvt.kgauss(sigma)
    w = math.ceil(2 * sigma)
    assert k.shape == (2 * w + 1, 2 * w + 1) and k.dtype == np.float64
    assert k.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(k, k.T, atol=1e-15)
    np.testing.assert_allclose(k, k[::-1, ::-1], atol=1e-15)
    assert k[w, w] == k.max()


@given(sigmas, st.integers(0, 8))
def test_kgauss_is_separable_and_follows_the_formula(sigma, w):
    x = np.arange(-w, w + 1)
    g1 = np.exp(-(x**2) / (2 * sigma**2))
    expected = np.outer(g1, g1) / np.outer(g1, g1).sum()
    np.testing.assert_allclose(mvt.kgauss(sigma, w), expected, rtol=1e-12, atol=1e-300)


def test_kgauss_manual_default_width():
    assert mvt.kgauss(1).shape == (5, 5)      # w = 2 sigma
    assert mvt.kgauss(1.2).shape == (7, 7)    # ceil(2.4) = 3


# -- kdgauss ---------------------------------------------------------------------------------
@given(sigmas)
def test_kdgauss_is_odd_in_x_and_even_in_y(sigma):
    k = mvt.kdgauss(sigma)
    np.testing.assert_allclose(k, -k[:, ::-1], atol=1e-15)
    np.testing.assert_allclose(k, k[::-1, :], atol=1e-15)
    assert abs(k.sum()) < 1e-12


@pytest.mark.parametrize("sigma", [1.0, 1.5, 2.0, 3.0])
def test_kdgauss_gives_the_gradient_of_a_ramp(sigma):
    # With a wide enough window the kernel is the derivative of the unit-volume Gaussian, so
    # convolving the ramp f = x (increasing to the right) gives df/dx = 1 in the interior.
    w = math.ceil(6 * sigma)
    ramp = np.tile(np.arange(6 * w, dtype=float), (6 * w, 1))
    out = conv2(ramp, mvt.kdgauss(sigma, w))
    assert out[3 * w, 3 * w] == pytest.approx(1.0, abs=1e-6)
    out_y = conv2(ramp.T, mvt.kdgauss(sigma, w).T)  # y-derivative, positive downward
    assert out_y[3 * w, 3 * w] == pytest.approx(1.0, abs=1e-6)


def test_kdgauss_sigma_one_equals_release2_formula():
    # R2: -x/(2 pi sigma^2) exp(-(x^2+y^2)/(2 sigma^2)); the same as mvt's for sigma = 1.
    x, y = np.meshgrid(np.arange(-2, 3), np.arange(-2, 3))
    r2 = -x / (2 * math.pi) * np.exp(-(x**2 + y**2) / 2)
    np.testing.assert_allclose(mvt.kdgauss(1), r2, rtol=1e-14)


# -- kdog ------------------------------------------------------------------------------------
@given(sigmas, sigmas)
def test_kdog_is_a_zero_sum_difference_of_unit_gaussians(s1, s2):
    k = mvt.kdog(s1, s2)
    w = math.ceil(2 * max(s1, s2))
    assert k.shape == (2 * w + 1,) * 2
    assert abs(k.sum()) < 1e-12
    np.testing.assert_allclose(k, mvt.kgauss(s1, w) - mvt.kgauss(s2, w), atol=1e-16)


def test_kdog_narrow_minus_wide_has_positive_centre_and_negative_surround():
    k = mvt.kdog(1, 2)
    assert k[4, 4] > 0 and k[4, 0] < 0


# -- klog ------------------------------------------------------------------------------------
@given(sigmas)
def test_klog_centre_value_and_symmetry(sigma):
    k = mvt.klog(sigma)
    w = math.ceil(2 * sigma)
    assert k.shape == (2 * w + 1,) * 2
    assert k[w, w] == pytest.approx(-1 / (math.pi * sigma**4), rel=1e-12)
    np.testing.assert_allclose(k, k.T, atol=1e-15)
    np.testing.assert_allclose(k, k[::-1, ::-1], atol=1e-15)


@pytest.mark.parametrize("sigma", [1.5, 2.0, 3.0])  # at sigma=1 sampling alone errs by 4e-6
def test_klog_gives_the_laplacian_of_a_paraboloid(sigma):
    # The Laplacian of (x - c)^2 + (y - c)^2 is 4 (centred at the pixel read, so that the
    # truncated kernel's tiny non-zero sum multiplies zero).
    w = math.ceil(8 * sigma)
    n = 2 * w + 1
    y, x = np.mgrid[0:n, 0:n].astype(float) - w
    out = conv2(x**2 + y**2, mvt.klog(sigma, w))
    assert out[w, w] == pytest.approx(4.0, abs=1e-6)


def test_klog_noninteger_two_sigma_is_still_centred():
    k = mvt.klog(1.2)          # R2 gave an asymmetric 5x5 grid from -2.4 to 1.6
    assert k.shape == (7, 7)
    assert np.unravel_index(np.argmin(k), k.shape) == (3, 3)


# -- klaplace --------------------------------------------------------------------------------
def test_klaplace_manual_example():
    assert mvt.klaplace().tolist() == [[0, -1, 0], [-1, 4, -1], [0, -1, 0]]


# -- kcircle ---------------------------------------------------------------------------------
def test_kcircle_manual_example():
    expected = np.array([
        [0, 0, 0, 1, 0, 0, 0],
        [0, 1, 1, 1, 1, 1, 0],
        [0, 1, 1, 1, 1, 1, 0],
        [1, 1, 1, 1, 1, 1, 1],
        [0, 1, 1, 1, 1, 1, 0],
        [0, 1, 1, 1, 1, 1, 0],
        [0, 0, 0, 1, 0, 0, 0],
    ])
    np.testing.assert_array_equal(mvt.kcircle(3), expected)


@given(st.floats(0, 12), st.integers(1, 30))
def test_kcircle_inclusion_rule(r, w):
    k = mvt.kcircle(r, w)
    c = (w - 1) // 2
    i, j = np.indices((w, w))
    np.testing.assert_array_equal(k, (np.hypot(i - c, j - c) <= r).astype(float))


def test_kcircle_default_width_and_area():
    assert mvt.kcircle(5).shape == (11, 11)
    assert mvt.kcircle(5).sum() == 81          # the manual's dot area
    assert mvt.kcircle(2.7).shape == (5, 5)


def test_kcircle_annulus():
    a = mvt.kcircle([2, 4])
    assert a.shape == (9, 9)
    np.testing.assert_array_equal(a, mvt.kcircle(4) - mvt.kcircle(2, 9))
    assert a[4, 4] == 0 and a[4, 0] == 1 and a[4, 2] == 0 and a[4, 1] == 1


def test_kcircle_even_width_is_off_centre_as_release2():
    k = mvt.kcircle(1, 4)
    assert k.tolist() == [[0, 1, 0, 0], [1, 1, 1, 0], [0, 1, 0, 0], [0, 0, 0, 0]]


# -- errors ----------------------------------------------------------------------------------
@pytest.mark.parametrize("call, exc, words", [
    (lambda: mvt.kgauss(0), ValueError, "kgauss: argument 'sigma' must be > 0"),
    (lambda: mvt.kgauss(-1), ValueError, "'sigma'"),
    (lambda: mvt.kgauss("2"), TypeError, "kgauss: argument 'sigma' must be a real number"),
    (lambda: mvt.kgauss(1, 2.5), ValueError, "kgauss: argument 'w' must be an integer"),
    (lambda: mvt.kgauss(1, -1), ValueError, "'w' must be >= 0"),
    (lambda: mvt.kdgauss(float("nan")), ValueError, "finite"),
    (lambda: mvt.kdog(1, 0), ValueError, "kdog: argument 'sigma2'"),
    (lambda: mvt.klog(None), TypeError, "klog"),
    (lambda: mvt.kcircle(-1), ValueError, "kcircle: argument 'r' must be >= 0"),
    (lambda: mvt.kcircle([4, 2]), ValueError, "inner radius"),
    (lambda: mvt.kcircle([1, 2, 3]), ValueError, "kcircle: argument 'r'"),
    (lambda: mvt.kcircle("a"), TypeError, "kcircle"),
    (lambda: mvt.kcircle(3, 0), ValueError, "'w' must be >= 1"),
])
def test_bad_arguments(call, exc, words):
    with pytest.raises(exc, match=words.replace("(", r"\(").replace(")", r"\)")):
        call()


def test_median5_stages_are_generated_from_the_network():
    # _rank.median5's stages are written by tools/gen_median5.py from the Batcher network;
    # an edit by hand (or to the network) without regenerating fails here
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    r = subprocess.run([sys.executable, str(root / "tools" / "gen_median5.py"), "--check"],
                       capture_output=True, text=True, cwd=root)
    assert r.returncode == 0, r.stdout + r.stderr
