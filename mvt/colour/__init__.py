"""Colour and photometry (manual chapter "Color space/photometry"): blackbody, ccdresponse,
ccxyz, cmfxyz, rgb2xyz, rluminos, solar.

Wavelengths are in metres throughout (``550e-9`` is 550 nm), as in the manual. The spectral
tables (the CIE 1931 colour matching functions, the ASTM G173-03 solar spectra) are shipped in
``mvt/data`` and read on first use.
"""

from .cie import ccxyz, cmfxyz, rluminos
from .planck import blackbody
from .rgb import RGB709_TO_XYZ, XYZ, rgb2xyz
from .spectra import CCD_RESPONSE_POINTS, ccdresponse, solar

__all__ = ["CCD_RESPONSE_POINTS", "RGB709_TO_XYZ", "XYZ", "blackbody", "ccdresponse", "ccxyz",
           "cmfxyz", "rgb2xyz", "rluminos", "solar"]
