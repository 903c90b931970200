"""The CIE 1931 standard observer: cmfxyz, rluminos, ccxyz.

All three read the CIE 1931 2-degree colour matching functions at 1 nm from 360 to 830 nm
(``data/cie1931_2deg_1nm.csv``; provenance in ``data/README.md``), interpolate linearly between
the tabulated nanometres, and are 0 outside the table.

References
----------
Machine Vision Toolbox Release 2 manual: cmfxyz, rluminos, ccxyz.
CIE 015:2018 *Colorimetry*, 4th edition (summation of tristimulus values, chromaticity).
ISO/CIE 11664-1:2019 *Colorimetry - Part 1: CIE standard colorimetric observers*.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import check_array, describe
from ._tables import check_wavelengths, cie1931, to_nm

__all__ = ["ccxyz", "cmfxyz", "rluminos"]


def _cmf(lam_m: np.ndarray) -> np.ndarray:
    """The colour matching functions at the (checked) wavelengths ``lam_m``: shape + (3,)."""
    wl, cmf = cie1931()
    nm = to_nm(lam_m)
    out = np.empty(lam_m.shape + (3,))
    for i in range(3):
        out[..., i] = np.interp(nm, wl, cmf[:, i], left=0.0, right=0.0)
    return out


def cmfxyz(lam: Any) -> np.ndarray:
    """CIE 1931 colour matching functions x-bar, y-bar, z-bar.

    Parameters
    ----------
    lam : float or array_like
        Wavelength in metres, > 0 (``550e-9`` is 550 nm). Any shape.

    Returns
    -------
    ndarray of float64, shape ``lam.shape + (3,)``
        ``[x-bar, y-bar, z-bar]`` for each wavelength (one row per wavelength for a vector
        ``lam``, ``(3,)`` for a scalar). Linear interpolation of the CIE 1 nm table
        (360..830 nm); exactly the table's values at whole nanometres, and 0 outside the table.

    Raises
    ------
    TypeError
        If ``lam`` is not real.
    ValueError
        If a wavelength is not finite, not > 0, or 1 mm or more (probably given in nanometres).

    Notes
    -----
    The toolbox's own table (known from its 2009 version; the Release 2 file is lost) was the
    5 nm table (380..780 nm, 4 decimals) through a cubic spline padded with zeros at 0 m and
    1 m, which gave spurious values outside 380..780 nm (x-bar(300 nm) = 0.13, y-bar(1500 nm) =
    0.118); mvt uses the CIE 1 nm table and returns 0 outside it (docs/differences-from-r2.md).

    Examples
    --------
    The manual's plot data, 350..700 nm every 10 nm:

    >>> import numpy as np
    >>> lam = np.arange(350, 701, 10) * 1e-9
    >>> xyz = cmfxyz(lam)
    >>> xyz.shape
    (36, 3)
    >>> cmfxyz(555e-9).round(4)          # y-bar peaks at 1 at 555 nm
    array([0.5121, 1.    , 0.0057])
    >>> cmfxyz(300e-9)                   # outside the table
    array([0., 0., 0.])
    """
    return _cmf(check_wavelengths(lam, "cmfxyz"))


def rluminos(lam: Any) -> Any:
    """Relative photopic luminosity of the human eye, V(lambda).

    The CIE 1924 photopic luminous efficiency function, which is the y-bar colour matching function
    of the CIE 1931 observer (the same table as :func:`cmfxyz`), peaking at 1 at 555 nm.

    Parameters
    ----------
    lam : float or array_like
        Wavelength in metres, > 0. Any shape.

    Returns
    -------
    float or ndarray of float64
        V(lambda), between 0 and 1, of the shape of ``lam`` (a NumPy scalar for a scalar); 0
        outside 360..830 nm.

    Raises
    ------
    TypeError, ValueError
        As :func:`cmfxyz`.

    Notes
    -----
    Luminous flux in lumens is ``683 lm/W`` times the integral of V(lambda) times the spectral
    radiant flux in W per unit wavelength (683 lm/W at 540 THz, about 555 nm, is the SI
    definition of the candela). The manual's "673 lm/W" is a misprint for 683.

    Examples
    --------
    >>> float(rluminos(555e-9))
    1.0

    The luminous efficacy of monochromatic 600 nm light, in lm/W:

    >>> round(683 * float(rluminos(600e-9)), 2)
    430.97
    """
    return _y_bar(check_wavelengths(lam, "rluminos"))


def _y_bar(lam_m: np.ndarray) -> Any:
    """y-bar at checked wavelengths (a NumPy scalar for a 0-d input)."""
    y = _cmf(lam_m)[..., 1]
    return y[()] if y.ndim == 0 else y


def _sample_weights(lam: np.ndarray) -> np.ndarray:
    """Weights of a Riemann sum over the samples ``lam`` (1-D, strictly monotonic).

    Evenly spaced samples all weigh 1, so the sum is CIE 015's plain summation, as Release 2.
    Unevenly spaced samples weigh the width of wavelength each stands for: half the distance to
    each neighbour, and the distance to the single neighbour at either end.
    """
    n = lam.size
    if n < 3:
        return np.ones(n)
    d = np.abs(np.diff(lam))
    if np.all(np.abs(d - d[0]) <= 1e-9 * d[0]):
        return np.ones(n)
    w = np.empty(n)
    w[1:-1] = (d[:-1] + d[1:]) / 2
    w[0], w[-1] = d[0], d[-1]
    return w / d.mean()


def ccxyz(lam: Any, e: Any = None) -> np.ndarray:
    """CIE 1931 xyz chromaticity of monochromatic light, or of a spectrum.

    Parameters
    ----------
    lam : float or array_like
        Wavelength in metres, > 0. Without ``e``, any shape; with ``e``, a scalar or a 1-D
        ``(N,)`` array, strictly increasing or decreasing.
    e : array_like, optional
        A spectrum sampled at ``lam``: ``(N,)``, or ``(N, M)`` for ``M`` spectra in columns
        (e.g. ``blackbody(lam[:, None], T)``). Any units: chromaticity does not depend on scale.

    Returns
    -------
    ndarray of float64
        Without ``e``: shape ``lam.shape + (3,)``, the rows of ``cmfxyz(lam)`` each divided by
        its sum (the spectral locus); NaN outside 360..830 nm, where all three are 0.
        With ``e``: ``(3,)`` (or ``(M, 3)``), ``X, Y, Z`` divided by ``X + Y + Z``, where
        ``X = sum_i x-bar(lam_i) e_i w_i`` and likewise ``Y`` and ``Z``; NaN for a spectrum
        whose ``X + Y + Z`` is 0. The three values sum to 1.

    Raises
    ------
    TypeError
        If ``lam`` or ``e`` is not real.
    ValueError
        If a wavelength is not finite, not > 0, or 1 mm or more; if ``e`` does not have ``N``
        rows or is not finite; if ``lam`` is not 1-D and strictly monotonic when ``e`` is given.

    Notes
    -----
    For evenly spaced ``lam`` the weights ``w_i`` are all 1: the plain sum of CIE 015 and of
    Release 2. For unevenly spaced samples each weighs the width of wavelength it stands for
    (Release 2 summed them unweighted, which over-weights densely sampled parts of the spectrum).

    The manual's tungsten example prints ``0.4472 0.4077 0.1451`` for 2856 K over 380:2:700 nm;
    with the CIE 1 nm table that sum gives ``0.4471 0.4077 0.1453`` (so does Release 2's own
    4-decimal 5 nm table). The printed digits are exactly what the same sum gives over
    380:10:700 nm (``0.44721 0.40770 0.14509``), the grid of the manual's neighbouring
    examples. Over the full table (360..830 nm) 2856 K gives CIE illuminant A,
    ``x, y = 0.4476, 0.4074``.

    Examples
    --------
    Peak green, 550 nm (the manual prints ``0.3016 0.6924 0.0061``, from a 4-decimal table):

    >>> ccxyz(550e-9).round(4)
    array([0.3016, 0.6923, 0.0061])

    A tungsten lamp, a blackbody at 2856 K:

    >>> import numpy as np
    >>> from mvt.colour import blackbody
    >>> lam = np.arange(380, 701, 10) * 1e-9
    >>> ccxyz(lam, blackbody(lam, 2856)).round(4)
    array([0.4472, 0.4077, 0.1451])
    >>> lam = np.arange(380, 701, 2) * 1e-9
    >>> ccxyz(lam, blackbody(lam, 2856)).round(4)
    array([0.4471, 0.4077, 0.1453])
    """
    lam_m = check_wavelengths(lam, "ccxyz")
    if e is None:
        c = _cmf(lam_m)
        total = c.sum(axis=-1, keepdims=True)
        with np.errstate(invalid="ignore"):
            return c / total
    if lam_m.ndim > 1:
        raise ValueError(f"ccxyz: argument 'lam' must be a scalar or 1-D when a spectrum 'e' is "
                         f"given, got {describe(lam_m)}")
    lam_m = np.atleast_1d(lam_m)
    n = lam_m.size
    spec = check_array(e, "ccxyz", "e", "an (N,) or (N, M) array", kinds="iuf",
                       dtype=np.float64)
    if spec.ndim == 0 and n == 1:
        spec = spec.reshape(1)
    if spec.ndim not in (1, 2) or spec.shape[0] != n:
        raise ValueError(f"ccxyz: argument 'e' must have one row per wavelength, ({n},) or "
                         f"({n}, M), got {describe(spec)}")
    if not np.all(np.isfinite(spec)):
        raise ValueError("ccxyz: argument 'e' must be finite, got NaN or infinity")
    if n > 1:
        d = np.diff(lam_m)
        if not (np.all(d > 0) or np.all(d < 0)):
            raise ValueError("ccxyz: argument 'lam' must be strictly increasing or decreasing "
                             "when a spectrum 'e' is given (sort 'lam' and 'e' together)")
    w = _sample_weights(lam_m)
    cmf = _cmf(lam_m)                                   # (N, 3)
    # chromaticity does not depend on the spectrum's scale: each spectrum scaled to a largest
    # magnitude of 1, so that subnormal (or huge) values keep their precision in the sums
    scale = np.abs(spec).max(axis=0)
    spec = spec / np.where(scale > 0, scale, 1.0)
    weighted = spec * (w if spec.ndim == 1 else w[:, None])
    xyz = np.tensordot(weighted, cmf, axes=([0], [0]))  # (3,) or (M, 3)
    total = xyz.sum(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return xyz / total
