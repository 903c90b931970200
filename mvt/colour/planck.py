"""Planck's law: blackbody.

References
----------
Machine Vision Toolbox Release 2 manual: blackbody.
CODATA 2018 (exact SI values of h, c and k since the 2019 redefinition of the SI).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import check_array
from ._tables import check_wavelengths

__all__ = ["C1", "C2", "H", "K", "SPEED_OF_LIGHT", "blackbody"]

#: Planck constant, J s (exact).
H = 6.62607015e-34
#: Speed of light in vacuum, m/s (exact).
SPEED_OF_LIGHT = 299792458.0
#: Boltzmann constant, J/K (exact).
K = 1.380649e-23
#: First radiation constant for spectral radiance, ``2 h c**2`` in W m^2 / sr.
C1 = 2 * H * SPEED_OF_LIGHT**2
#: Second radiation constant, ``h c / k`` in m K.
C2 = H * SPEED_OF_LIGHT / K


def blackbody(lam: Any, T: Any) -> Any:
    """Spectral radiance of a blackbody (Planck's law).

    ``E = 2 h c**2 / lam**5 / (exp(h c / (lam k T)) - 1)``, with the exact SI values of the
    Planck constant ``h``, the speed of light ``c`` and the Boltzmann constant ``k``.

    Parameters
    ----------
    lam : float or array_like
        Wavelength in metres, > 0 (``550e-9`` is 550 nm).
    T : float or array_like
        Temperature in kelvin, > 0. ``lam`` and ``T`` broadcast against each other, so
        ``blackbody(lam[:, None], T[None, :])`` gives one column per temperature.

    Returns
    -------
    float or ndarray of float64
        Spectral radiance in W/m^3 per steradian (W sr^-1 m^-2 per metre of wavelength), of the
        broadcast shape of ``lam`` and ``T`` (a NumPy scalar if both are scalars). Multiply by
        1e-9 for W sr^-1 m^-2 nm^-1, or by pi for the exitance of a flat emitter.

    Raises
    ------
    TypeError
        If ``lam`` or ``T`` is not real.
    ValueError
        If a value is not finite or not > 0, or the shapes do not broadcast.

    Notes
    -----
    Release 2 used the constants ``C1 = 5.9634e-17`` (close to, but 0.14 % above, ``h c**2``) and
    ``C2 = 1.4387e-2``; mvt uses the exact values (docs/differences-from-r2.md). The result
    underflows to 0 where ``h c / (lam k T)`` exceeds about 709 (short wavelengths at low
    temperature), without a warning.

    Examples
    --------
    The manual's tungsten lamp at 2500 K over the visible spectrum, brightest at the red end:

    >>> import numpy as np
    >>> lam = np.arange(380, 701, 10) * 1e-9
    >>> e = blackbody(lam, 2500)
    >>> e.shape, bool(np.all(np.diff(e) > 0))
    ((33,), True)

    The peak of a 5000 K spectrum is at 580 nm (Wien's law, ``2.898e-3 / T`` m):

    >>> nm = np.arange(400, 801)
    >>> int(nm[np.argmax(blackbody(nm * 1e-9, 5000))])
    580
    """
    lam = check_wavelengths(lam, "blackbody", "lam", table=False)
    T = check_array(T, "blackbody", "T", "a temperature in kelvin (a number or array)",
                    kinds="iuf", dtype=np.float64)
    if not np.all(np.isfinite(T)):
        raise ValueError("blackbody: argument 'T' must be finite, got NaN or infinity")
    if T.size and not np.all(T > 0):
        raise ValueError(f"blackbody: argument 'T' must be > 0 (kelvin), got minimum {T.min()!r}")
    try:
        lam, T = np.broadcast_arrays(lam, T)
    except ValueError:
        raise ValueError(f"blackbody: arguments 'lam' and 'T' must broadcast, got shapes "
                         f"{lam.shape} and {T.shape}") from None
    # Where exp(x) overflows (x > 709) the radiance is below 1e-290 of its peak: inf in the
    # denominator gives exactly 0. Only absurdly short wavelengths (< 1e-61 m) make lam**5
    # underflow too, giving inf/inf: their radiance is 0 as well.
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        e = np.asarray(C1 / lam**5 / np.expm1(C2 / (lam * T)))
    if np.isnan(e).any():
        e[np.isnan(e)] = 0.0
    return e[()] if e.ndim == 0 else e
