"""Homogeneous transforms used by the manual's examples: transl, trotx, troty, trotz.

They follow Peter Corke's Robotics Toolbox, which the Release 2 examples assume: each returns a
4x4 float64 array, angles in radians.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._util import check_real, describe

__all__ = ["transl", "trotx", "troty", "trotz"]


def transl(x: float | Any = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    """Pure translation: a 4x4 homogeneous transform.

    Parameters
    ----------
    x, y, z : float
        Translation; ``x`` may also be a 3-vector ``[x, y, z]``.

    Returns
    -------
    (4, 4) ndarray of float64

    Examples
    --------
    >>> transl(1, 2, 3)[:3, 3]
    array([1., 2., 3.])
    """
    if np.ndim(x) == 1:
        v = np.asarray(x, dtype=np.float64)
        if v.shape != (3,):
            raise ValueError(f"transl: a vector argument must have 3 elements, got {describe(v)}")
        if not np.all(np.isfinite(v)):
            raise ValueError("transl: the translation must be finite")
    else:
        v = np.array([check_real(x, "transl", "x"), check_real(y, "transl", "y"),
                      check_real(z, "transl", "z")])
    T = np.eye(4)
    T[:3, 3] = v
    return T


def rotation_from_vector(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: the 3x3 rotation by ``|w|`` radians about the axis ``w``.

    Near ``w = 0`` it is the first-order ``I + [w]x``, so optimisers over ``w`` stay smooth.
    """
    theta = float(np.sqrt(w @ w))
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if theta < 1e-12:
        return np.eye(3) + K
    K = K / theta
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * (K @ K)


def _rot(func: str, theta: float, i: int, j: int) -> np.ndarray:
    theta = check_real(theta, func, "theta")
    c, s = math.cos(theta), math.sin(theta)
    T = np.eye(4)
    T[i, i] = T[j, j] = c
    T[i, j], T[j, i] = -s, s
    return T


def trotx(theta: float) -> np.ndarray:
    """Rotation by ``theta`` radians about the x-axis, as a 4x4 homogeneous transform.

    Examples
    --------
    >>> np.round(trotx(np.pi / 2) @ [0, 1, 0, 1], 12)
    array([0., 0., 1., 1.])
    """
    return _rot("trotx", theta, 1, 2)


def troty(theta: float) -> np.ndarray:
    """Rotation by ``theta`` radians about the y-axis, as a 4x4 homogeneous transform.

    Examples
    --------
    >>> np.round(troty(np.pi / 2) @ [0, 0, 1, 1], 12)
    array([1., 0., 0., 1.])
    """
    return _rot("troty", theta, 2, 0)


def trotz(theta: float) -> np.ndarray:
    """Rotation by ``theta`` radians about the z-axis, as a 4x4 homogeneous transform.

    Examples
    --------
    >>> np.round(trotz(np.pi / 2) @ [1, 0, 0, 1], 12)
    array([0., 1., 0., 1.])
    """
    return _rot("trotz", theta, 0, 1)
