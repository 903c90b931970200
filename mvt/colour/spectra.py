"""Tabulated spectra: ccdresponse (a silicon CCD) and solar (the ASTM G173-03 sun).

References
----------
Machine Vision Toolbox Release 2 manual: ccdresponse, solar.
ASTM G173-03 (2020) *Standard Tables for Reference Solar Spectral Irradiances: Direct Normal and
Hemispherical on 37 degree Tilted Surface*, ASTM International.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline

from .._util import check_choice
from ._tables import ASTM_G173_SPECTRA, astm_g173, check_wavelengths, to_nm

__all__ = ["CCD_RESPONSE_POINTS", "ccdresponse", "solar"]

#: Release 2's CCD response data (from a Fairchild CCD data book, no infrared filter):
#: wavelength in nm and relative response in percent.
CCD_RESPONSE_POINTS = np.array([
    [300, 0], [350, 0], [400, 5], [500, 30], [600, 60], [700, 85], [800, 100], [900, 85],
    [1000, 50],
], dtype=np.float64)
CCD_RESPONSE_POINTS.flags.writeable = False


@functools.lru_cache(maxsize=1)
def _ccd_spline() -> CubicSpline:
    nm, percent = CCD_RESPONSE_POINTS[:, 0], CCD_RESPONSE_POINTS[:, 1]
    return CubicSpline(nm, percent / 100, bc_type="not-a-knot", extrapolate=False)


def ccdresponse(lam: Any) -> Any:
    """Relative spectral response of a silicon CCD sensor (no infrared filter).

    Parameters
    ----------
    lam : float or array_like
        Wavelength in metres, > 0. Any shape.

    Returns
    -------
    float or ndarray of float64
        Relative response between 0 and 1 (1 at 800 nm), of the shape of ``lam`` (a NumPy
        scalar for a scalar); NaN outside 300..1000 nm, where there is no data.

    Raises
    ------
    TypeError
        If ``lam`` is not real.
    ValueError
        If a wavelength is not finite, not > 0, or 1 mm or more (probably given in nanometres).

    Notes
    -----
    The not-a-knot cubic spline of Release 2 through its data points
    (:data:`CCD_RESPONSE_POINTS`: 0 % at 300 and 350 nm, 5 % at 400 nm, ... 100 % at 800 nm,
    50 % at 1000 nm), clipped to the manual's range 0..1: the spline dips to -0.005 near 325 nm
    and overshoots to 1.0002 near 805 nm. Release 2 also extrapolated the spline polynomial
    outside 300..1000 nm; mvt returns NaN there (docs/differences-from-r2.md). The data are
    "somewhat characteristic of silicon CCD sensors in general" (the manual).

    Examples
    --------
    The manual's comparison with the eye, 380..700 nm every 10 nm:

    >>> import numpy as np
    >>> lam = np.arange(380, 701, 10) * 1e-9
    >>> ccd = ccdresponse(lam)
    >>> float(ccdresponse(500e-9)), float(ccdresponse(800e-9))
    (0.3, 1.0)
    >>> bool(np.isnan(ccdresponse(1100e-9)))
    True
    """
    nm = to_nm(check_wavelengths(lam, "ccdresponse"))
    r = _ccd_spline()(nm)                       # NaN outside the data (extrapolate=False)
    r = np.clip(r, 0.0, 1.0)
    return r[()] if r.ndim == 0 else r


def solar(lam: Any, spectrum: str = "global") -> Any:
    """Solar spectral irradiance, from the ASTM G173-03 reference spectra.

    Parameters
    ----------
    lam : float or array_like
        Wavelength in metres, > 0. Any shape.
    spectrum : {"global", "direct", "extraterrestrial"}, default "global"
        Which of the three reference spectra: ``"global"``, sunlight on the ground (direct and
        diffuse, on a surface tilted 37 degrees towards the sun, air mass 1.5: about 1000 W/m^2
        in all); ``"direct"``, the direct normal beam plus the circumsolar sky (about 900 W/m^2);
        ``"extraterrestrial"``, above the atmosphere at 1 astronomical unit (about 1348 W/m^2).

    Returns
    -------
    float or ndarray of float64
        Spectral irradiance in W/m^2/nm, of the shape of ``lam`` (a NumPy scalar for a scalar):
        the table's values at its wavelengths (every 0.5 nm from 280 to 400 nm, every 1 nm to
        1700 nm, then 1702 nm and every 5 nm from 1705 to 4000 nm), linearly interpolated
        between them; NaN outside 280..4000 nm.

    Raises
    ------
    TypeError
        If ``lam`` is not real or ``spectrum`` is not a string.
    ValueError
        If a wavelength is not finite, not > 0, or 1 mm or more; if ``spectrum`` is unknown.

    Notes
    -----
    Release 2's data came from a web page of ASD Inc. (350..2215 nm) and are no longer
    available; mvt uses the ASTM standard spectra, computed with the SMARTS 2.9.2 radiative
    transfer model for the U.S. standard atmosphere (provenance in ``data/README.md``). As the
    manual says, real irradiance depends on cloud, time, location and more: a rough guide only.

    Examples
    --------
    >>> float(solar(500e-9))
    1.5451
    >>> float(solar(500e-9, "extraterrestrial"))
    1.916

    The total irradiance on the ground, integrating over the table's whole range:

    >>> import numpy as np
    >>> lam = np.arange(280, 4000.5, 0.5)
    >>> round(float(np.trapezoid(solar(lam * 1e-9), lam)))
    1000
    """
    nm = to_nm(check_wavelengths(lam, "solar"))
    spectrum = check_choice(spectrum, ASTM_G173_SPECTRA, "solar", "spectrum")
    wl, spectra = astm_g173()
    p = np.interp(nm, wl, spectra[spectrum], left=np.nan, right=np.nan)
    p = np.asarray(p, dtype=np.float64)
    return p[()] if p.ndim == 0 else p
