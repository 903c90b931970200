"""The spectral tables behind cmfxyz, rluminos, ccxyz and solar, and the wavelength checks the
colour functions share.

The CSV files live in ``data/`` (installed as ``mvt/data``); their source, licence and processing
are in ``data/README.md``. Each table is read on first use, cached, and returned read-only, so a
caller can never change what the next caller gets.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from .._util import as_array, describe
from ..data import path as data_path

__all__ = ["astm_g173", "check_wavelengths", "cie1931", "readonly", "to_nm"]

# A wavelength of 1 mm or more handed to a function whose data stops at 4 um is almost certainly
# in nanometres, not metres: such a call is an error, not a row of zeros.
_MAX_TABLE_WAVELENGTH = 1e-3


def readonly(a: np.ndarray) -> np.ndarray:
    """``a`` with its write flag cleared (returned for chaining)."""
    a.flags.writeable = False
    return a


def check_wavelengths(lam: Any, func: str, name: str = "lam", *, table: bool = True) -> np.ndarray:
    """Return ``lam`` (metres) as a float64 array after checking it is real, finite and > 0.

    With ``table`` true (functions that look wavelengths up in a table of visible or near
    infrared data), values of 1 mm or more are rejected as probably being in nanometres.
    """
    if lam is None or isinstance(lam, (str, bytes, dict, set)):
        raise TypeError(f"{func}: argument {name!r} must be a wavelength in metres (a real number "
                        f"or array), got {describe(lam)}")
    arr = as_array(lam, func, name)
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{func}: argument {name!r} must be a wavelength in metres (a real number "
                        f"or array), got {describe(arr)}")
    arr = np.asarray(arr, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument {name!r} must be finite, got NaN or infinity")
    if arr.size and not np.all(arr > 0):
        raise ValueError(f"{func}: argument {name!r} must be > 0 (metres), got minimum "
                         f"{arr.min()!r}")
    if table and arr.size and arr.max() >= _MAX_TABLE_WAVELENGTH:
        raise ValueError(f"{func}: argument {name!r} is in metres, got {arr.max()!r}: for "
                         f"nanometres multiply by 1e-9 (e.g. 550e-9 for 550 nm)")
    return arr


def to_nm(lam_m: np.ndarray) -> np.ndarray:
    """Metres to nanometres, rounded to 1e-9 nm so that ``700e-9`` is exactly 700 (``lam * 1e9``
    alone can land one ulp beyond a table's last wavelength and miss it)."""
    return np.round(lam_m * 1e9, 9)


@functools.cache
def cie1931() -> tuple[np.ndarray, np.ndarray]:
    """The CIE 1931 2-degree colour matching functions at 1 nm, 360..830 nm.

    Returns
    -------
    wavelength : (471,) ndarray of float64
        In nanometres.
    cmf : (471, 3) ndarray of float64
        The columns x-bar, y-bar, z-bar.
    """
    table = np.loadtxt(data_path("cie1931_2deg_1nm.csv"), delimiter=",", skiprows=1)
    return readonly(np.ascontiguousarray(table[:, 0])), readonly(np.ascontiguousarray(table[:, 1:]))


#: The columns of the ASTM G173-03 table, by the names ``solar`` accepts.
ASTM_G173_SPECTRA = ("global", "direct", "extraterrestrial")


@functools.cache
def astm_g173() -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The ASTM G173-03 reference solar spectra, 280..4000 nm (0.5 nm, then 1 nm, then 5 nm).

    Returns
    -------
    wavelength : (2002,) ndarray of float64
        In nanometres.
    spectra : dict
        ``"extraterrestrial"``, ``"global"`` (hemispherical on a 37 degree tilted surface) and
        ``"direct"`` (direct normal plus circumsolar), each ``(2002,)`` in W/m^2/nm.
    """
    table = np.loadtxt(data_path("astm_g173.csv"), delimiter=",", skiprows=1)
    spectra = {
        "extraterrestrial": readonly(np.ascontiguousarray(table[:, 1])),
        "global": readonly(np.ascontiguousarray(table[:, 2])),
        "direct": readonly(np.ascontiguousarray(table[:, 3])),
    }
    return readonly(np.ascontiguousarray(table[:, 0])), spectra
