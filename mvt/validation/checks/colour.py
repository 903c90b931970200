"""Colour and photometry against colour-science, OpenCV and the published reference totals."""

from __future__ import annotations

import contextlib
import warnings

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare

NM = 1e-9
h, c, k = 6.62607015e-34, 299792458.0, 1.380649e-23   # exact SI values


def _colour():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # colour warns about optional packages on import
        import colour
    return colour


@contextlib.contextmanager
def _quiet():
    """colour-science, with its ColourRuntimeWarnings silenced: it reports each spectral shape it
    aligns that way, which is information, not a fault (and the tests make warnings errors)."""
    colour = _colour()
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=colour.utilities.ColourRuntimeWarning)
        yield colour


@check
def blackbody_vs_colour_planck_law():
    planck_law = _colour().colorimetry.planck_law

    lam = np.arange(200, 3001, 5) * NM
    for T in (1000.0, 2856.0, 5778.0, 10000.0):
        # colour's c1 is the first radiation constant for exitance, 2 pi h c^2; planck_law
        # divides by pi. With the exact constants the two are the same formula.
        ref = planck_law(lam, T, c1=2 * np.pi * h * c**2, c2=h * c / k)
        yield compare("blackbody", "colour.colorimetry.planck_law (exact c1, c2)",
                      f"200..3000 nm, T={T:g} K", mvt.blackbody(lam, T), ref, tolerance=1e-13,
                      relative=True)
    # colour's defaults are CIE 015's rounded constants (c2 = 1.4388e-2 m K, 1.6e-5 above
    # hc/k): the radiance changes by about 1.6e-5 * hc/(lam k T), which is about 5 near the
    # peak, so by about 8e-5 of the peak value.
    ref = planck_law(lam, 2856.0)
    yield compare("blackbody", "colour.colorimetry.planck_law (CIE 015 rounded c2 = 1.4388e-2)",
                  "200..3000 nm, T=2856 K", mvt.blackbody(lam, 2856.0), ref, tolerance=1.2e-4,
                  relative=True)


@check
def blackbody_vs_release2_constants():
    # Release 2: E = 2 C1 / (lam^5 (exp(C2 / (lam T)) - 1)), C1 = 5.9634e-17, C2 = 1.4387e-2.
    lam = np.arange(380, 1001, 10) * NM
    for T in (2000.0, 2856.0, 6500.0):
        r2 = 2 * 5.9634e-17 / (lam**5 * np.expm1(1.4387e-2 / (lam * T)))
        yield compare("blackbody", "Release 2 formula (C1 = 5.9634e-17, C2 = 1.4387e-2)",
                      f"380..1000 nm, T={T:g} K", mvt.blackbody(lam, T), r2, tolerance=2.5e-3,
                      relative=True,
                      intended_difference="exact CODATA constants; R2's C1 is 0.14 % above h c^2")


@check
def cmfxyz_vs_colour_cie1931():
    colour = _colour()
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    wl = cmfs.wavelengths
    # Both tables are the CIE's 1 nm table (mvt's copy via CVRL/luxpy, colour's its own): they
    # agree to the printed digits; 1e-12 allows for the last decimal of the text files.
    yield compare("cmfxyz", "colour.MSDS_CMFS['CIE 1931 2 Degree Standard Observer']",
                  "360..830 nm, every 1 nm", mvt.cmfxyz(wl * NM), cmfs.values, tolerance=1e-12)
    # Between the nanometres mvt interpolates linearly, colour with Sprague's quintic: at a
    # midpoint they differ by linear interpolation's error h^2/8 |f''|, i.e. an eighth of the
    # table's second difference, largest (8.5e-4) on the steep blue side of z-bar at 420 nm.
    half = np.arange(360.5, 830, 1.0)
    bound = np.abs(np.diff(cmfs.values, 2, axis=0)).max() / 8
    yield compare("cmfxyz", "colour.MSDS_CMFS[...] (colour's Sprague interpolation)",
                  "360.5..829.5 nm, half nanometres", mvt.cmfxyz(half * NM), cmfs[half],
                  tolerance=float(1.1 * bound))
    outside = np.array([300.0, 350.0, 359.0, 831.0, 900.0, 1200.0])
    yield compare("cmfxyz", "0 outside the CIE table (R2's spline: x-bar(300 nm) = 0.13)",
                  "300..1200 nm outside 360..830", mvt.cmfxyz(outside * NM),
                  np.zeros((outside.size, 3)), tolerance=0,
                  intended_difference="R2's spline through zero pads gave spurious values outside "
                                      "its table; mvt returns 0")


@check
def rluminos_vs_colour_photopic_lef():
    colour = _colour()
    lef = colour.colorimetry.SDS_LEFS_PHOTOPIC["CIE 1924 Photopic Standard Observer"]
    yield compare("rluminos", "colour.colorimetry.SDS_LEFS_PHOTOPIC['CIE 1924 Photopic ...']",
                  "360..830 nm, every 1 nm", mvt.rluminos(lef.wavelengths * NM), lef.values,
                  tolerance=1e-12)


@check
def ccxyz_vs_colour():
    with _quiet() as colour:
        cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
        wl = cmfs.wavelengths
        ref = colour.XYZ_to_xy(colour.wavelength_to_XYZ(wl, cmfs))
        # The two copies of the table differ by 5e-13 in their last digit; at 830 nm, where
        # X + Y + Z is 1.8e-6, that moves the chromaticity by up to 3e-7.
        yield compare("ccxyz", "colour.XYZ_to_xy(colour.wavelength_to_XYZ(lam))",
                      "spectral locus 360..830 nm", mvt.ccxyz(wl * NM)[:, :2], ref, tolerance=5e-7)
        yield compare("ccxyz", "colour.XYZ_to_xy(colour.wavelength_to_XYZ(lam))",
                      "spectral locus 380..780 nm", mvt.ccxyz(wl[20:421] * NM)[:, :2], ref[20:421],
                      tolerance=1e-10)

        # A 2856 K blackbody summed over the whole 1 nm table: colour's "Integration" method
        # resamples nothing here, so the two are the same sum; the only difference is colour's
        # rounded c2 (1.4388e-2), equivalent to a 0.05 K change of temperature: x changes 4e-6.
        shape = colour.SpectralShape(360, 830, 1)
        sd = colour.sd_blackbody(2856, shape)
        ref = colour.XYZ_to_xy(colour.sd_to_XYZ(sd, cmfs, method="Integration"))
        e = mvt.blackbody(wl * NM, 2856)
        yield compare("ccxyz", "colour.sd_to_XYZ(sd_blackbody(2856), method='Integration') -> xy",
                      "2856 K blackbody, 360..830 nm", mvt.ccxyz(wl * NM, e)[:2], ref,
                      tolerance=1e-5)

        # Against CIE illuminant A itself (colour's 300..780 nm / 5 nm table, ASTM E308 weights):
        # A is Planck at 2848 K with the old c2 = 1.435e-2, i.e. 2855.5 K today, so a 2856 K
        # blackbody is 4e-5 bluer in x; the summation schemes differ by another 1e-5.
        illum_a = colour.SDS_ILLUMINANTS["A"]
        ref = colour.XYZ_to_xy(colour.sd_to_XYZ(illum_a, cmfs))
        yield compare("ccxyz", "colour.sd_to_XYZ(SDS_ILLUMINANTS['A']) -> xy (x 0.4476, y 0.4074)",
                      "2856 K blackbody, 360..830 nm", mvt.ccxyz(wl * NM, e)[:2], ref,
                      tolerance=6e-5)
        t_a = 2848 * (h * c / k) / 1.435e-2
        yield compare("ccxyz", "colour.sd_to_XYZ(SDS_ILLUMINANTS['A']) -> xy",
                      f"{t_a:.2f} K blackbody (illuminant A's definition), 360..830 nm",
                      mvt.ccxyz(wl * NM, mvt.blackbody(wl * NM, t_a))[:2], ref, tolerance=2e-5)


def _linear_test_colours() -> np.ndarray:
    im = mvt.loadppm(data_path("astronaut.ppm")).astype(np.float64) / 255
    return im[::4, ::4]                                     # 128 x 128 x 3, values in 0..1


@check
def rgb2xyz_vs_colour_and_opencv():
    colour = _colour()
    import cv2

    rgb = _linear_test_colours()
    xyz = mvt.rgb2xyz(rgb)
    space = colour.RGB_COLOURSPACES["sRGB"]
    # The matrix from the primaries and white point in full precision: the same computation.
    npm = colour.normalised_primary_matrix(space.primaries, space.whitepoint)
    yield compare("rgb2xyz", "colour.normalised_primary_matrix(sRGB primaries, D65) @ rgb",
                  "astronaut.ppm / 255 as linear RGB", xyz, rgb @ npm.T, tolerance=1e-15)
    # colour's sRGB space uses the 4-decimal matrix printed in IEC 61966-2-1: each element is
    # within 5e-5 of the exact one, so a colour in 0..1 is within 3 * 5e-5.
    ref = colour.RGB_to_XYZ(rgb, "sRGB", apply_cctf_decoding=False)
    yield compare("rgb2xyz", "colour.RGB_to_XYZ(rgb, 'sRGB') (IEC 4-decimal matrix)",
                  "astronaut.ppm / 255 as linear RGB", xyz, ref, tolerance=1.5e-4)
    # OpenCV uses the (corrected) colour-FAQ matrix, whose white point is rounded: it differs
    # by up to 3.05e-4 (the Z of blue, 0.950227 vs 0.950532); float32 adds 1e-7.
    ref = cv2.cvtColor(rgb.astype(np.float32), cv2.COLOR_RGB2XYZ)
    yield compare("rgb2xyz", "cv2.cvtColor(float32, COLOR_RGB2XYZ)",
                  "astronaut.ppm / 255 as linear RGB", xyz, ref, tolerance=3.5e-4,
                  intended_difference="BT.709 primaries and D65 in full precision; OpenCV's "
                                      "FAQ matrix rounds the white point (Z differs by 3e-4)")
    # Release 2 inverted the FAQ matrix with the typo 3.40479 for 3.240479.
    r2 = np.linalg.inv(np.array([[3.40479, -1.537150, -0.498535],
                                 [-0.969256, 1.875992, 0.041556],
                                 [0.055648, -0.204043, 1.057311]]))
    yield compare("rgb2xyz", "Release 2 matrix (inverse with the 3.40479 typo)",
                  "astronaut.ppm / 255 as linear RGB", xyz, rgb @ r2.T, tolerance=0.07,
                  intended_difference="R2's typo made X about 6 % too small; mvt uses the "
                                      "standard matrix")


@check
def solar_vs_astm_g173_totals():
    # The integrated irradiance of each ASTM G173-03 reference spectrum, as the standard (and
    # NREL's distribution of it) states it, in W/m^2; the trapezoid rule over the table's own
    # wavelengths reproduces it to within 0.1 W/m^2 (the extraterrestrial total is stated to
    # 1 decimal, 1348.0).
    wl = np.r_[np.arange(280, 400, 0.5), np.arange(400, 1700), 1700, 1702,
               np.arange(1705, 4001, 5)]
    for spectrum, total in (("global", 1000.37), ("direct", 900.14),
                            ("extraterrestrial", 1348.0)):
        got = np.trapezoid(mvt.solar(wl * NM, spectrum), wl)
        yield compare("solar", f"ASTM G173-03 stated total, {spectrum}", "280..4000 nm",
                      got, total, tolerance=0.1)


@check
def ccdresponse_vs_scipy_bspline():
    from scipy.interpolate import make_interp_spline

    # Release 2's not-a-knot cubic through its data points, built another way: the B-spline
    # interpolant of make_interp_spline (k=3 is not-a-knot), clipped to 0..1 as ccdresponse
    pts = mvt.colour.CCD_RESPONSE_POINTS
    spl = make_interp_spline(pts[:, 0], pts[:, 1] / 100, k=3)
    lam = np.arange(300, 1001, 1.0)
    yield compare("ccdresponse", "scipy make_interp_spline(k=3) clipped to [0, 1]",
                  "300..1000 nm every 1 nm", mvt.ccdresponse(lam * NM),
                  np.clip(spl(lam), 0, 1), tolerance=1e-12)
    # the data points themselves, from the manual's table (percent)
    yield compare("ccdresponse", "the data points (interpolated exactly)", "the 9 data points",
                  mvt.ccdresponse(pts[:, 0] * NM), pts[:, 1] / 100, tolerance=1e-12)
