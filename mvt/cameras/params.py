"""Camera parameters: the :class:`CameraParams` record and the Pulnix TN-6 camera, ``pulnix``."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .._util import check_real, describe

__all__ = ["CameraParams", "pulnix", "as_camera_params"]


@dataclasses.dataclass(frozen=True)
class CameraParams:
    """Intrinsic parameters of a camera: the manual's camera parameter object ``cp``.

    Attributes
    ----------
    f : float
        Focal length in metres.
    u0, v0 : float
        Principal point in pixels: the image-plane coordinates defined by the calibration matrix
        (``camcalp``), not 0-based array indices; ``pulnix().u0 == 274`` as in the manual.
    px, py : float
        Pixel scale factors in pixels per metre. They are negative for the thin-lens model of
        ``camcalp``, where they undo the image inversion of the lens.

    Examples
    --------
    >>> cp = CameraParams(f=8e-3, u0=320, v0=240, px=-1e5, py=-1e5)
    >>> cp.f
    0.008
    """

    f: float
    u0: float
    v0: float
    px: float
    py: float

    def __post_init__(self) -> None:
        for name in ("f", "u0", "v0", "px", "py"):
            value = check_real(getattr(self, name), "CameraParams", name)
            object.__setattr__(self, name, value)
        for name in ("f", "px", "py"):
            if getattr(self, name) == 0:
                raise ValueError(f"CameraParams: argument {name!r} must be non-zero")


def pulnix() -> CameraParams:
    """Parameters of a Pulnix TN-6 camera with an 8 mm lens and a Datacube Digimax digitiser.

    Returns
    -------
    CameraParams
        ``f = 7.8e-3`` m, ``u0 = 274``, ``v0 = 210`` pixels, ``px = -79.2e3`` and
        ``py = -120.5e3`` pixels/m. Both scale factors are negative on purpose: they undo the image
        inversion of the thin-lens model of :func:`camcalp`.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``pulnix``.

    Examples
    --------
    >>> cp = pulnix()
    >>> cp.u0, cp.v0, cp.f
    (274.0, 210.0, 0.0078)
    """
    return CameraParams(f=7.8e-3, u0=274.0, v0=210.0, px=-79.2e3, py=-120.5e3)


def as_camera_params(cp: Any, func: str, name: str = "cp", *, vector: bool = False) -> CameraParams:
    """``cp`` as a :class:`CameraParams`.

    Accepts a :class:`CameraParams` or any object with the attributes ``f, u0, v0, px, py``; a
    mapping with those keys; and, when ``vector`` is true (``camcalp_c``), Release 2's old
    parameter vector ``[f, px, py, u0, v0]``, or ``[f, px, py]`` with the principal point at
    (0, 0).
    """
    if isinstance(cp, CameraParams):
        return cp
    fields = ("f", "u0", "v0", "px", "py")
    if isinstance(cp, dict):
        missing = [k for k in fields if k not in cp]
        if missing:
            raise ValueError(f"{func}: argument {name!r} lacks the keys {missing}")
        return CameraParams(**{k: cp[k] for k in fields})
    if all(hasattr(cp, k) for k in fields) and not isinstance(cp, np.ndarray):
        return CameraParams(**{k: getattr(cp, k) for k in fields})
    if vector and not isinstance(cp, (str, bytes)) and cp is not None:
        v = np.asarray(cp)
        if v.dtype.kind in "biuf" and v.ndim == 1 and v.size in (3, 5):
            v = v.astype(np.float64)
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{func}: argument {name!r} must be finite")
            u0, v0 = (v[3], v[4]) if v.size == 5 else (0.0, 0.0)
            return CameraParams(f=v[0], u0=u0, v0=v0, px=v[1], py=v[2])
        want = "CameraParams or a vector [f, px, py, u0, v0]"
        raise ValueError(f"{func}: argument {name!r} must be a {want}, got {describe(cp)}")
    raise TypeError(f"{func}: argument {name!r} must be a CameraParams (e.g. pulnix()), "
                    f"got {describe(cp)}")

