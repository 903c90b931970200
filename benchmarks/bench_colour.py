"""Colour: rgb2xyz on an image and the spectral functions on long wavelength vectors, beside
OpenCV and colour-science (the issue asks for no particular speed; these keep it visible)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import mvt
from benchmarks.common import bench

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    colour = pytest.importorskip("colour")


@pytest.fixture(scope="module")
def rgb1024(rng):
    return rng.random((1024, 1024, 3))


@pytest.fixture(scope="module")
def lam1e5():
    return np.linspace(360e-9, 830e-9, 100_000)


G_RGB = "rgb2xyz 1024x1024x3 float"


def test_rgb2xyz_mvt(benchmark, rgb1024):
    bench(benchmark, G_RGB, "mvt", mvt.rgb2xyz, rgb1024)


def test_rgb2xyz_cv2_float32(benchmark, rgb1024):
    cv2 = pytest.importorskip("cv2")
    im = rgb1024.astype(np.float32)      # cvtColor takes no float64
    bench(benchmark, G_RGB, "cv2", cv2.cvtColor, im, cv2.COLOR_RGB2XYZ)


def test_rgb2xyz_colour(benchmark, rgb1024):
    bench(benchmark, G_RGB, "colour", colour.RGB_to_XYZ, rgb1024, "sRGB")


G_BB = "blackbody 1e5 wavelengths"


def test_blackbody_mvt(benchmark, lam1e5):
    bench(benchmark, G_BB, "mvt", mvt.blackbody, lam1e5, 5000.0)


def test_blackbody_colour(benchmark, lam1e5):
    bench(benchmark, G_BB, "colour", colour.colorimetry.planck_law, lam1e5, 5000.0)


G_CMF = "cmfxyz 1e5 wavelengths"


def test_cmfxyz_mvt(benchmark, lam1e5):
    bench(benchmark, G_CMF, "mvt", mvt.cmfxyz, lam1e5)


def test_cmfxyz_colour(benchmark, lam1e5):
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    nm = lam1e5 * 1e9
    bench(benchmark, G_CMF, "colour", cmfs.__getitem__, nm)
