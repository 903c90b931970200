"""blackbody, cmfxyz, rluminos, ccxyz, rgb2xyz, ccdresponse, solar: the manual's examples,
published reference values (CIE, ITU-R BT.709, ASTM G173), physical laws, and error cases."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import mvt
import mvt.colour.cie
import mvt.colour.planck
import mvt.colour.rgb
import mvt.colour.spectra
from mvt.colour import _tables

NM = 1e-9
# Exact SI constants, written out here so the tests do not lean on the module's own.
h, c, k = 6.62607015e-34, 299792458.0, 1.380649e-23
SIGMA = 5.670374419e-8       # Stefan-Boltzmann constant, W m^-2 K^-4 (CODATA 2018)
WIEN_B = 2.897771955e-3      # Wien's displacement constant, m K (CODATA 2018)


# -- the data tables -------------------------------------------------------------------------
def test_cie_table_is_the_1nm_360_830_table_and_read_only():
    wl, cmf = _tables.cie1931()
    np.testing.assert_array_equal(wl, np.arange(360, 831))
    assert cmf.shape == (471, 3) and not cmf.flags.writeable and not wl.flags.writeable
    with pytest.raises(ValueError):
        cmf[0, 0] = 1.0


def test_astm_table_covers_280_to_4000_nm_in_its_steps():
    wl, spectra = _tables.astm_g173()
    assert wl[0] == 280 and wl[-1] == 4000 and wl.size == 2002
    # 0.5 nm to 400 nm, 1 nm to 1700 nm, then 1702 and every 5 nm from 1705 nm
    np.testing.assert_array_equal(wl[:241], np.arange(280, 400.1, 0.5))
    np.testing.assert_array_equal(wl[241:1541], np.arange(401, 1701))
    np.testing.assert_array_equal(wl[1541:], np.r_[1702, np.arange(1705, 4001, 5)])
    assert set(spectra) == {"global", "direct", "extraterrestrial"}
    assert all(not s.flags.writeable and s.shape == wl.shape for s in spectra.values())


# -- blackbody ------------------------------------------------------------------------------
def test_blackbody_manual_example_tungsten_2500K_rises_across_the_visible():
    lam = np.arange(380, 701, 10) * NM
    e = mvt.blackbody(lam, 2500)
    assert e.shape == (33,) and e.dtype == np.float64
    assert np.all(np.diff(e) > 0)      # "energy concentrated at the red end"


@pytest.mark.parametrize("T", [300.0, 1000.0, 2856.0, 5778.0, 10000.0])
def test_blackbody_integrates_to_stefan_boltzmann(T):
    # pi * integral of the spectral radiance over all wavelengths is the exitance sigma T^4.
    lam = np.geomspace(WIEN_B / T / 50, WIEN_B / T * 2000, 200001)
    exitance = np.pi * np.trapezoid(mvt.blackbody(lam, T), lam)
    assert exitance == pytest.approx(SIGMA * T**4, rel=1e-5)


@settings(max_examples=40, deadline=None)
@given(st.floats(min_value=500.0, max_value=20000.0))
def test_blackbody_peak_follows_wiens_law(T):
    peak = WIEN_B / T
    lam = np.linspace(0.5 * peak, 2 * peak, 30001)
    found = lam[np.argmax(mvt.blackbody(lam, T))]
    assert abs(found - peak) <= 2 * (lam[1] - lam[0])


def test_blackbody_rayleigh_jeans_limit():
    # At long wavelengths B -> 2 c k T / lam^4 (relative correction -x/2, x = hc/(lam k T)).
    lam, T = 0.1, 300.0
    x = h * c / (lam * k * T)
    assert mvt.blackbody(lam, T) == pytest.approx(2 * c * k * T / lam**4 * (1 - x / 2), rel=1e-8)


def test_blackbody_wien_limit():
    lam, T = 300 * NM, 2000.0
    x = h * c / (lam * k * T)           # about 24: exp(-x) is 4e-11, Wien's law is exact enough
    assert mvt.blackbody(lam, T) == pytest.approx(2 * h * c**2 / lam**5 * np.exp(-x), rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.floats(min_value=100e-9, max_value=1e-3), st.floats(min_value=50.0, max_value=5e4),
       st.floats(min_value=1.001, max_value=3.0))
def test_blackbody_increases_with_temperature_at_every_wavelength(lam, T, factor):
    assume(h * c / (lam * k * T) < 600)          # not underflowed to 0
    assert mvt.blackbody(lam, factor * T) > mvt.blackbody(lam, T)


def test_blackbody_broadcasts_and_returns_scalars_for_scalars():
    lam = np.array([400, 500, 600]) * NM
    T = np.array([2000.0, 3000.0, 6000.0, 9000.0])
    grid = mvt.blackbody(lam[:, None], T[None, :])
    assert grid.shape == (3, 4)
    assert grid[1, 2] == mvt.blackbody(500 * NM, 6000.0)
    assert isinstance(mvt.blackbody(500e-9, 5000), np.floating)
    assert mvt.blackbody(400e-9, 5) == 0.0    # underflow, no warning
    assert mvt.blackbody(1e-70, 5000.0) == 0.0   # lam**5 underflows too: still 0, not NaN
    # just below the overflow of exp: tiny but not 0
    assert 0 < mvt.blackbody(h * c / (705 * k * 1000.0), 1000.0) < 1e-250


@pytest.mark.parametrize("lam, T, exc", [
    ("500e-9", 5000, TypeError), (500e-9, "hot", TypeError), (500e-9, None, TypeError),
    (-500e-9, 5000, ValueError), (0.0, 5000, ValueError), (np.nan, 5000, ValueError),
    (500e-9, 0.0, ValueError), (500e-9, -3.0, ValueError), (500e-9, np.inf, ValueError),
    (np.ones(3) * 5e-7, np.ones(2) * 5000, ValueError), (1j, 5000, TypeError),
])
def test_blackbody_errors(lam, T, exc):
    with pytest.raises(exc, match="blackbody"):
        mvt.blackbody(lam, T)


# -- cmfxyz and rluminos --------------------------------------------------------------------
def test_cmfxyz_spot_values_of_the_cie_table():
    # CIE 1931 2-degree values (also the spot values of the 4-decimal table of the 2009 toolbox).
    np.testing.assert_allclose(mvt.cmfxyz(380e-9), [0.0014, 0.0000, 0.0065], atol=5e-5)
    np.testing.assert_allclose(mvt.cmfxyz(600e-9), [1.0622, 0.6310, 0.0008], atol=5e-5)
    np.testing.assert_allclose(mvt.cmfxyz(555e-9)[1], 1.0, atol=1e-6)


def test_cmfxyz_manual_example_shape_and_zero_outside_the_table():
    lam = np.arange(350, 701, 10) * NM
    xyz = mvt.cmfxyz(lam)
    assert xyz.shape == (36, 3) and xyz.dtype == np.float64
    np.testing.assert_array_equal(xyz[:1], 0.0)           # 350 nm is below the table
    assert np.all(xyz[1:, 1] > 0)
    for lam in (100e-9, 359.5e-9, 830.5e-9, 1500e-9, 100e-6):
        np.testing.assert_array_equal(mvt.cmfxyz(lam), [0.0, 0.0, 0.0])


def test_cmfxyz_interpolates_linearly_between_nanometres():
    a, b = mvt.cmfxyz(500e-9), mvt.cmfxyz(501e-9)
    np.testing.assert_allclose(mvt.cmfxyz(500.25e-9), 0.75 * a + 0.25 * b, rtol=1e-12)


def test_cmfxyz_shapes():
    assert mvt.cmfxyz(550e-9).shape == (3,)
    assert mvt.cmfxyz([550e-9]).shape == (1, 3)
    assert mvt.cmfxyz(np.full((2, 4), 550e-9)).shape == (2, 4, 3)
    assert mvt.cmfxyz(np.array([], dtype=float)).shape == (0, 3)


def test_cmfxyz_equal_energy_sums_are_equal():
    # The CIE normalised the 1931 functions so that an equal-energy spectrum has X = Y = Z.
    sums = mvt.cmfxyz(np.arange(360, 831) * NM).sum(axis=0)
    np.testing.assert_allclose(sums / sums[1], 1.0, atol=5e-4)
    assert sums[1] == pytest.approx(106.857, abs=5e-3)     # integral of V(lambda) in nm


def test_cmfxyz_results_are_fresh_arrays():
    first = mvt.cmfxyz(np.array([500e-9, 600e-9]))
    first[:] = -1
    assert np.all(mvt.cmfxyz(np.array([500e-9, 600e-9])) >= 0)


def test_rluminos_is_y_bar_and_peaks_at_555nm():
    lam = np.arange(360, 831) * NM
    v = mvt.rluminos(lam)
    np.testing.assert_array_equal(v, mvt.cmfxyz(lam)[:, 1])
    assert lam[np.argmax(v)] == pytest.approx(555e-9)
    assert isinstance(mvt.rluminos(555e-9), np.floating)
    assert mvt.rluminos(300e-9) == 0.0


@pytest.mark.parametrize("func", [mvt.cmfxyz, mvt.rluminos, mvt.ccxyz, mvt.ccdresponse,
                                  mvt.solar], ids=lambda f: f.__name__)
@pytest.mark.parametrize("lam, exc", [
    ("550e-9", TypeError), (None, TypeError), ([1j], TypeError), (True, TypeError),
    (-550e-9, ValueError), (0.0, ValueError), (np.nan, ValueError), ([550e-9, np.inf], ValueError),
    (550, ValueError),        # nanometres, not metres
])
def test_wavelength_errors(func, lam, exc):
    with pytest.raises(exc, match=func.__name__):
        func(lam)


def test_wavelength_in_nanometres_message_says_what_to_do():
    with pytest.raises(ValueError, match="1e-9"):
        mvt.cmfxyz(np.arange(380, 700))


# -- ccxyz ----------------------------------------------------------------------------------
def test_ccxyz_manual_peak_green_550nm():
    # The manual prints 0.3016 0.6924 0.0061, from a table rounded to 4 decimals (0.4334,
    # 0.9950, 0.0087); the CIE's 7-digit values give y = 0.69231. Each is within one unit of
    # the manual's last printed digit.
    np.testing.assert_allclose(mvt.ccxyz(550e-9), [0.3016, 0.6924, 0.0061], atol=1e-4)
    np.testing.assert_allclose(mvt.ccxyz(550e-9), [0.30160, 0.69231, 0.00609], atol=5e-6)


def test_ccxyz_manual_tungsten_2856K():
    # The manual prints 0.4472 0.4077 0.1451 for lambda = 380:2:700 nm. Those digits are exactly
    # the 10 nm sum; the manual's 2 nm grid gives 0.44707 0.40767 0.14526 with the CIE table
    # (and 0.4470 0.4077 0.1453 with Release 2's 5 nm table): see docs/differences-from-r2.md.
    lam = np.arange(380, 701, 10) * NM
    np.testing.assert_array_equal(mvt.ccxyz(lam, mvt.blackbody(lam, 2856)).round(4),
                                  [0.4472, 0.4077, 0.1451])
    lam = np.arange(380, 701, 2) * NM
    cc = mvt.ccxyz(lam, mvt.blackbody(lam, 2856))
    np.testing.assert_allclose(cc, [0.44707, 0.40767, 0.14526], atol=5e-6)
    np.testing.assert_allclose(cc, [0.4472, 0.4077, 0.1451], atol=2e-4)


def test_ccxyz_of_a_blackbody_over_the_whole_table_is_illuminant_A():
    # CIE illuminant A (x, y = 0.44757, 0.40745) is Planck's law at 2848 K with c2 = 1.435e-2
    # m K, the same spectrum as 2848 * c2 / 1.435e-2 = 2855.5 K with today's exact c2 = hc/k.
    lam = np.arange(360, 831) * NM
    # (The CIE's 5 decimals were summed over a different range and step: 2e-5 allows for that.)
    x, y, _ = mvt.ccxyz(lam, mvt.blackbody(lam, 2848 * (h * c / k) / 1.435e-2))
    assert (x, y) == (pytest.approx(0.44757, abs=2e-5), pytest.approx(0.40745, abs=2e-5))
    # the nominal 2856 K is half a kelvin hotter: x smaller by about 4e-5
    x, y, _ = mvt.ccxyz(lam, mvt.blackbody(lam, 2856))
    assert (x, y) == (pytest.approx(0.44757, abs=6e-5), pytest.approx(0.40745, abs=6e-5))


@pytest.mark.parametrize("nm, xy", [
    (450, (0.15664, 0.01771)), (520, (0.07430, 0.83380)), (700, (0.73469, 0.26531)),
])
def test_ccxyz_spectral_locus_published_chromaticities(nm, xy):
    # CIE 015 table of the spectrum locus, 1931 observer.
    np.testing.assert_allclose(mvt.ccxyz(nm * NM)[:2], xy, atol=2e-5)


def test_ccxyz_equal_energy_white_is_one_third():
    lam = np.arange(360, 831) * NM
    np.testing.assert_allclose(mvt.ccxyz(lam, np.ones(lam.size)), 1 / 3, atol=2e-4)


def test_ccxyz_monochromatic_shapes_and_nan_outside():
    lam = np.arange(350, 701, 10) * NM
    cc = mvt.ccxyz(lam)
    assert cc.shape == (36, 3)
    assert np.all(np.isnan(cc[0])) and not np.any(np.isnan(cc[1:]))
    assert mvt.ccxyz(np.full((2, 2), 500e-9)).shape == (2, 2, 3)


def test_ccxyz_of_a_single_wavelength_spectrum_is_the_locus_point():
    np.testing.assert_allclose(mvt.ccxyz(500e-9, 3.0), mvt.ccxyz(500e-9), rtol=1e-14)
    np.testing.assert_allclose(mvt.ccxyz([500e-9], [3.0]), mvt.ccxyz(500e-9), rtol=1e-14)


def test_ccxyz_several_spectra_in_columns_match_one_at_a_time():
    lam = np.arange(380, 781, 5) * NM
    T = np.arange(1000, 10001, 1000)
    e = mvt.blackbody(lam[:, None], T[None, :])
    cc = mvt.ccxyz(lam, e)
    assert cc.shape == (10, 3)
    for j, t in enumerate(T):
        np.testing.assert_allclose(cc[j], mvt.ccxyz(lam, mvt.blackbody(lam, t)), rtol=1e-13)
    # the blackbody locus moves from red towards blue-white as T rises
    assert np.all(np.diff(cc[:, 0]) < 0)


def test_ccxyz_is_independent_of_order_and_scale():
    lam = np.arange(400, 701, 5) * NM
    e = mvt.solar(lam)
    cc = mvt.ccxyz(lam, e)
    np.testing.assert_allclose(mvt.ccxyz(lam[::-1], e[::-1]), cc, rtol=1e-13)
    np.testing.assert_allclose(mvt.ccxyz(lam, 1e6 * e), cc, rtol=1e-13)


def test_ccxyz_weights_uneven_samples_by_the_width_they_stand_for():
    # A smooth spectrum sampled unevenly must give (nearly) what the even 1 nm sampling gives;
    # an unweighted sum would over-weight the densely sampled blue end.
    fine = np.arange(380, 781) * NM
    ref = mvt.ccxyz(fine, mvt.blackbody(fine, 4000))
    uneven = np.r_[np.arange(380, 500, 1), np.arange(500, 781, 10)] * NM
    got = mvt.ccxyz(uneven, mvt.blackbody(uneven, 4000))
    np.testing.assert_allclose(got, ref, atol=1e-3)
    naive = mvt.cmfxyz(uneven).T @ mvt.blackbody(uneven, 4000)
    assert np.abs(naive / naive.sum() - ref).max() > 3 * np.abs(got - ref).max()


def test_ccxyz_of_a_zero_spectrum_is_nan():
    lam = np.arange(400, 701, 10) * NM
    assert np.all(np.isnan(mvt.ccxyz(lam, np.zeros(lam.size))))


@settings(max_examples=60, deadline=None)
@given(hnp.arrays(np.float64, st.integers(1, 40),
                  elements=st.floats(min_value=360e-9, max_value=830e-9)))
def test_ccxyz_locus_sums_to_one(lam):
    cc = mvt.ccxyz(lam)
    np.testing.assert_allclose(cc.sum(axis=-1), 1.0, rtol=1e-12)
    assert np.all(cc >= 0)


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 60).flatmap(lambda n: st.tuples(
    st.just(n), hnp.arrays(np.float64, n, elements=st.floats(0.0, 1e3)))))
def test_ccxyz_of_a_spectrum_sums_to_one_and_lies_inside_the_locus(args):
    n, e = args
    lam = np.linspace(400e-9, 700e-9, n)
    cc = mvt.ccxyz(lam, e)
    if np.all(e == 0):
        assert np.all(np.isnan(cc))
        return
    np.testing.assert_allclose(cc.sum(), 1.0, rtol=1e-12)
    assert np.all(cc >= 0)
    # a non-negative mixture of monochromatic lights lies in their convex hull: its x is
    # between the smallest and largest x of the wavelengths that contribute
    x = mvt.ccxyz(lam[e > 0])[:, 0]
    assert x.min() - 1e-12 <= cc[0] <= x.max() + 1e-12


@pytest.mark.parametrize("lam, e, match", [
    (np.arange(400, 701, 10) * NM, np.ones(30), "one row per wavelength"),
    (np.arange(400, 701, 10) * NM, np.ones((31, 2, 2)), "one row per wavelength"),
    (np.full((2, 2), 5e-7), np.ones(4), "1-D"),
    (np.array([400, 500, 450]) * NM, np.ones(3), "strictly"),
    (np.array([400, 500, 500]) * NM, np.ones(3), "strictly"),
    (np.arange(400, 701, 10) * NM, np.full(31, np.nan), "finite"),
])
def test_ccxyz_spectrum_errors(lam, e, match):
    with pytest.raises(ValueError, match=match):
        mvt.ccxyz(lam, e)


@pytest.mark.parametrize("e", ["bright", {"a": 1}, np.array(["a", "b"]), np.ones(2) * 1j])
def test_ccxyz_spectrum_type_errors(e):
    with pytest.raises(TypeError, match="ccxyz: argument 'e'"):
        mvt.ccxyz(np.array([500e-9, 600e-9]), e)


# -- rgb2xyz --------------------------------------------------------------------------------
def _xy(xyz):
    xyz = np.asarray(xyz)
    return xyz[..., :2] / xyz.sum(axis=-1, keepdims=True)


def test_rgb2xyz_primaries_and_white_have_the_bt709_chromaticities():
    np.testing.assert_allclose(_xy(mvt.rgb2xyz(np.eye(3))),
                               [[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]], atol=1e-12)
    white = mvt.rgb2xyz([1, 1, 1])
    np.testing.assert_allclose(_xy(white), [0.3127, 0.3290], atol=1e-12)
    assert white[1] == pytest.approx(1.0, abs=1e-12)


def test_rgb2xyz_matches_the_published_srgb_matrix_and_bt709_luma():
    published = [[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]
    np.testing.assert_allclose(mvt.rgb2xyz(np.eye(3)).T, published, atol=5e-5)
    np.testing.assert_allclose(mvt.rgb2xyz(np.eye(3))[:, 1], [0.2126, 0.7152, 0.0722], atol=5e-5)


def test_rgb2xyz_does_not_have_the_release2_typo():
    # Release 2 inverted a matrix whose first element was 3.40479 (for 3.240479): its red gave
    # X = 0.3863. The standard gives 0.4124.
    assert mvt.rgb2xyz(1, 0, 0)[0] == pytest.approx(0.4124, abs=1e-4)


def test_rgb2xyz_forms_agree():
    rng = np.random.default_rng(8)
    rows = rng.random((7, 3))
    xyz = mvt.rgb2xyz(rows)
    assert xyz.shape == (7, 3) and xyz.dtype == np.float64
    np.testing.assert_array_equal(mvt.rgb2xyz(rows[:, 0], rows[:, 1], rows[:, 2]), xyz)
    X, Y, Z = mvt.rgb2xyz(rows, split=True)
    np.testing.assert_array_equal(np.stack([X, Y, Z], axis=-1), xyz)
    assert mvt.rgb2xyz(rows, split=True).Y is not None
    np.testing.assert_allclose(mvt.rgb2xyz(rows[2]), xyz[2], rtol=1e-15)
    image = rng.random((4, 5, 3))
    np.testing.assert_allclose(mvt.rgb2xyz(image).reshape(-1, 3),
                               mvt.rgb2xyz(image.reshape(-1, 3)), rtol=1e-15)
    # broadcasting r, g, b: a grey ramp
    ramp = np.linspace(0, 1, 5)
    np.testing.assert_allclose(mvt.rgb2xyz(ramp, ramp, ramp),
                               np.outer(ramp, mvt.rgb2xyz([1, 1, 1])), atol=1e-15)
    np.testing.assert_allclose(mvt.rgb2xyz(1, 0.5, [0, 1])[:, 1],
                               [0.2126 + 0.5 * 0.7152, 0.2126 + 0.5 * 0.7152 + 0.0722], atol=1e-4)


def test_rgb2xyz_integer_input_keeps_its_scale_and_input_is_untouched():
    rgb = np.array([[255, 255, 255], [0, 0, 0]], dtype=np.uint8)
    xyz = mvt.rgb2xyz(rgb)
    assert xyz.dtype == np.float64 and xyz[0, 1] == pytest.approx(255.0)
    np.testing.assert_array_equal(rgb, [[255, 255, 255], [0, 0, 0]])
    np.testing.assert_array_equal(mvt.rgb2xyz(np.ones(3, dtype=bool)), mvt.rgb2xyz([1, 1, 1]))


@settings(max_examples=50, deadline=None)
@given(hnp.arrays(np.float64, st.tuples(st.integers(1, 6), st.just(3)),
                  elements=st.floats(-2, 2)),
       hnp.arrays(np.float64, st.tuples(st.integers(1, 6), st.just(3)),
                  elements=st.floats(-2, 2)))
def test_rgb2xyz_is_linear(a, b):
    n = min(len(a), len(b))
    a, b = a[:n], b[:n]
    np.testing.assert_allclose(mvt.rgb2xyz(a + 2 * b), mvt.rgb2xyz(a) + 2 * mvt.rgb2xyz(b),
                               atol=1e-12)


@pytest.mark.parametrize("args, exc", [
    (([1, 2],), ValueError), ((np.ones((4, 4)),), ValueError), ((1.0,), ValueError),
    (("red",), TypeError), ((None,), TypeError), ((np.ones(3) * 1j,), TypeError),
    ((1, 2), TypeError), ((np.ones(3), np.ones(2), np.ones(4)), ValueError),
    ((1, "g", 3), TypeError),
])
def test_rgb2xyz_errors(args, exc):
    with pytest.raises(exc, match="rgb2xyz"):
        mvt.rgb2xyz(*args)


# -- ccdresponse ----------------------------------------------------------------------------
def test_ccdresponse_passes_through_the_release2_data_points():
    nm = np.array([300, 350, 400, 500, 600, 700, 800, 900, 1000])
    percent = np.array([0, 0, 5, 30, 60, 85, 100, 85, 50])
    np.testing.assert_allclose(mvt.ccdresponse(nm * NM), percent / 100, atol=1e-12)


def test_ccdresponse_manual_example_more_sensitive_than_the_eye_in_the_red():
    lam = np.arange(380, 701, 10) * NM
    eye, ccd = mvt.rluminos(lam), mvt.ccdresponse(lam)
    assert ccd.shape == eye.shape == (33,)
    red = lam >= 650 * NM
    assert np.all(ccd[red] > eye[red])
    assert np.all(np.diff(ccd) > 0)     # rising all the way to its 800 nm peak


def test_ccdresponse_stays_in_0_1_and_is_nan_outside_the_data():
    r = mvt.ccdresponse(np.arange(300, 1000.1, 0.5) * NM)
    assert np.all((r >= 0) & (r <= 1))
    assert mvt.ccdresponse(325e-9) == 0.0      # the spline dips below 0 here: clipped
    assert mvt.ccdresponse(805e-9) == 1.0      # and overshoots 1 here
    for lam in (250e-9, 299e-9, 1001e-9, 1100e-9):
        assert np.isnan(mvt.ccdresponse(lam))
    assert isinstance(mvt.ccdresponse(500e-9), np.floating)


def test_ccdresponse_is_smooth_between_the_points():
    # a cubic spline, not straight lines: at 450 nm it is not the mean of 5 % and 30 %
    assert abs(mvt.ccdresponse(450e-9) - 0.175) > 1e-3
    assert 0.05 < mvt.ccdresponse(450e-9) < 0.30


# -- solar ----------------------------------------------------------------------------------
@pytest.mark.parametrize("spectrum, total", [
    ("global", 1000.37), ("direct", 900.14), ("extraterrestrial", 1348.0),
])
def test_solar_integrals_are_the_astm_g173_totals(spectrum, total):
    # ASTM G173-03: the integrated irradiance of each reference spectrum, in W/m^2.
    wl, _ = _tables.astm_g173()
    p = mvt.solar(wl * NM, spectrum)
    assert np.trapezoid(p, wl) == pytest.approx(total, abs=1.0)


@pytest.mark.parametrize("nm, spectrum, value", [
    (500, "global", 1.5451), (800, "global", 1.0725), (300, "extraterrestrial", 0.45794),
    (1100, "direct", 0.46113), (280, "extraterrestrial", 0.082), (4000, "global", 0.0071043),
])
def test_solar_table_values(nm, spectrum, value):
    assert mvt.solar(nm * NM, spectrum) == pytest.approx(value, rel=1e-12)


def test_solar_interpolates_linearly_and_is_nan_outside():
    mid = mvt.solar(500.5e-9)
    assert mid == pytest.approx((mvt.solar(500e-9) + mvt.solar(501e-9)) / 2, rel=1e-12)
    assert np.isnan(mvt.solar(279e-9)) and np.isnan(mvt.solar(4001e-9))
    lam = np.arange(350, 1001, 50) * NM
    p = mvt.solar(lam)
    assert p.shape == lam.shape and not np.any(np.isnan(p))
    assert np.all(mvt.solar(lam, "extraterrestrial") > p)    # the atmosphere only removes


def test_solar_spectrum_choice_errors():
    with pytest.raises(ValueError, match="solar: argument 'spectrum'"):
        mvt.solar(500e-9, "AM0")
    with pytest.raises(TypeError, match="solar: argument 'spectrum'"):
        mvt.solar(500e-9, 3)
    assert mvt.solar(500e-9, "GLOBAL") == mvt.solar(500e-9)


# -- the rgb2xyz kernel ---------------------------------------------------------------------
def test_rgb2xyz_kernel_backends_agree_with_each_other_and_numpy(backend):
    from mvt.colour.rgb import RGB709_TO_XYZ, _apply

    rng = np.random.default_rng(3)
    for shape in [(3,), (1, 3), (5, 3), (4, 6, 3), (0, 3)]:
        rgb = rng.random(shape) * 4 - 1
        got = _apply(rgb, RGB709_TO_XYZ, backend)
        assert got.shape == rgb.shape and got.dtype == np.float64
        np.testing.assert_array_equal(got, _apply(rgb, RGB709_TO_XYZ, "python"))
        np.testing.assert_allclose(got, rgb @ RGB709_TO_XYZ.T, rtol=1e-15, atol=1e-15)
    # a non-contiguous view is read correctly and left untouched
    image = rng.random((6, 8, 3))
    view = image[::2, ::-3]
    before = view.copy()
    np.testing.assert_allclose(_apply(view, RGB709_TO_XYZ, backend), before @ RGB709_TO_XYZ.T,
                               rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(view, before)
