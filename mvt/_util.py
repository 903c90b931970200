"""Argument checking and conversions shared by every mvt function (CONVENTIONS sections 3 and 4).

Every error names the function and the argument, says what was expected and what was given, e.g.
``ValueError: iblobs: argument 'connect' must be 4 or 8, got 6``.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import numbers
import os
from collections.abc import Iterable
from typing import Any

import numpy as np

log = logging.getLogger("mvt")

__all__ = [
    "as_array",
    "as_float",
    "check_array",
    "check_choice",
    "check_image",
    "check_int",
    "check_out",
    "check_points",
    "check_real",
    "merge_params",
    "new_image",
    "describe",
    "dtype_range",
    "log",
    "round_half_away",
]


def describe(x: Any) -> str:
    """A short description of ``x`` for an error message: its type, and shape/dtype for arrays."""
    if isinstance(x, np.ndarray):
        return f"an array of shape {x.shape} and dtype {x.dtype}"
    if isinstance(x, (str, bytes)):
        return repr(x) if len(x) < 40 else f"a {type(x).__name__} of length {len(x)}"
    if isinstance(x, numbers.Number) or x is None:
        return repr(x)
    return f"a {type(x).__name__}"


def as_array(x: Any, func: str, name: str) -> np.ndarray:
    """``np.asarray(x)``, but a ragged nested sequence (which NumPy refuses with a message that
    names neither function nor argument) raises a TypeError that names both."""
    try:
        return np.asarray(x)
    except (ValueError, TypeError) as e:
        raise TypeError(f"{func}: argument {name!r} must be an array, got {describe(x)} ({e})"
                        ) from None


def check_array(
    x: Any,
    func: str,
    name: str,
    what: str,
    *,
    kinds: str = "biuf",
    shape: tuple[int, ...] | None = None,
    dtype: Any = None,
    finite: bool = False,
) -> np.ndarray:
    """Return ``x`` as a NumPy array after checking it is a real numeric array.

    Parameters
    ----------
    x : array_like
        The argument.
    func, name : str
        Function and argument names for the error message.
    what : str
        What the argument should be, for the message: ``"a 3x3 matrix"``.
    kinds : str, default "biuf"
        Allowed dtype kinds (bool, signed, unsigned, float).
    shape : tuple of int, optional
        The exact shape required.
    dtype : dtype, optional
        Convert to this dtype.
    finite : bool, default False
        Reject NaN and infinite values.

    Raises
    ------
    TypeError
        For None, strings, mappings, or arrays of another kind (objects, complex numbers).
    ValueError
        For the wrong shape, or non-finite values when ``finite``.
    """
    if x is None or isinstance(x, (str, bytes, dict, set)):
        raise TypeError(f"{func}: argument {name!r} must be {what}, got {describe(x)}")
    try:
        arr = np.asarray(x)
    except (ValueError, TypeError) as e:    # ragged nested lists: NumPy's message names neither
        raise TypeError(f"{func}: argument {name!r} must be {what}, got {describe(x)} ({e})"
                        ) from None
    if arr.dtype.kind not in kinds:
        raise TypeError(f"{func}: argument {name!r} must be {what} of real numbers, "
                        f"got {describe(arr)}")
    if shape is not None and arr.shape != tuple(shape):
        raise ValueError(f"{func}: argument {name!r} must be {what}, got {describe(arr)}")
    if not arr.dtype.isnative:
        # The same values in native byte order: code that maps dtypes onto the kernels' own
        # (np.dtype('>f8') != np.float64) would otherwise take a byte-swapped float64 for
        # another dtype (imorph rounded it to float32, cut int64 to int32), and results would
        # come back byte-swapped.
        arr = arr.astype(arr.dtype.newbyteorder("="))
    if dtype is not None:
        arr = arr.astype(dtype)
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument {name!r} contains NaN or infinite values")
    return arr


def check_image(
    im: Any,
    func: str,
    name: str = "im",
    *,
    ndim: tuple[int, ...] = (2, 3),
    planes: int | tuple[int, ...] | None = None,
    min_size: int = 1,
) -> np.ndarray:
    """Return ``im`` as a NumPy array after checking it is an image.

    Parameters
    ----------
    im : array_like
        The candidate image: ``(H, W)`` or ``(H, W, P)``, any real dtype (bool, integer, float).
    func, name : str
        Function and argument names for the error message.
    ndim : tuple of int, default (2, 3)
        Allowed numbers of dimensions.
    planes : int or tuple of int, optional
        Allowed sizes of the third axis of a 3-D image (e.g. ``3`` for RGB only).
    min_size : int, default 1
        Smallest allowed height and width.

    Raises
    ------
    TypeError
        If ``im`` is not a real numeric array (strings, objects, complex numbers, None).
    ValueError
        If it has the wrong number of dimensions or planes, or is smaller than ``min_size``.
    """
    arr = check_array(im, func, name, "an image array (bool, integer or float)")
    if arr.ndim not in ndim:
        want = " or ".join(f"{d}-D" for d in ndim)
        raise ValueError(f"{func}: argument {name!r} must be a {want} image, got {describe(arr)}")
    if planes is not None and arr.ndim == 3:
        allowed = (planes,) if isinstance(planes, int) else tuple(planes)
        if arr.shape[2] not in allowed:
            want = " or ".join(str(p) for p in allowed)
            raise ValueError(
                f"{func}: argument {name!r} must have {want} planes on its third axis, "
                f"got {describe(arr)}"
            )
    if arr.ndim >= 2 and (arr.shape[0] < min_size or arr.shape[1] < min_size):
        raise ValueError(
            f"{func}: argument {name!r} must be at least {min_size}x{min_size} pixels, "
            f"got {describe(arr)}"
        )
    return arr


def check_out(out: Any, func: str, shape: tuple[int, ...], dtype: Any,
              *inputs: np.ndarray) -> np.ndarray:
    """Return ``out`` after checking it can take a result of ``shape`` and ``dtype``.

    ``out`` must be a writeable C-contiguous NumPy array of exactly that shape and dtype (no
    conversion: a result written into a converted copy would be lost), sharing no memory with
    any of ``inputs`` (the kernels read the input while they write the output).

    Raises
    ------
    TypeError
        If ``out`` is not a NumPy array or has another dtype.
    ValueError
        If it has another shape, is not C-contiguous or not writeable, or overlaps an input.
    """
    dtype = np.dtype(dtype)
    if not isinstance(out, np.ndarray):
        raise TypeError(f"{func}: argument 'out' must be a NumPy array, got {describe(out)}")
    if out.dtype != dtype:
        raise TypeError(f"{func}: argument 'out' must have dtype {dtype}, got {describe(out)}")
    if out.shape != tuple(shape):
        raise ValueError(f"{func}: argument 'out' must have shape {tuple(shape)}, "
                         f"got {describe(out)}")
    if not (out.flags.c_contiguous and out.flags.writeable):
        raise ValueError(f"{func}: argument 'out' must be a writeable C-contiguous array")
    if any(np.may_share_memory(out, x) for x in inputs):
        raise ValueError(f"{func}: argument 'out' must not share memory with the input")
    return out


# glibc serves an allocation of 32 MiB or more (its largest mmap threshold) with fresh pages
# from the system every time, and NumPy asks for 2 MiB pages for it
_FRESH_BYTES = 32 << 20
_HUGE_PAGE = 2 << 20


def new_image(shape: tuple[int, ...], dtype: Any = np.float64, *, zero: bool = False
              ) -> np.ndarray:
    """A new C-contiguous array for a result, as ``np.empty`` (``np.zeros`` if ``zero``), whose
    data starts on a 2 MiB boundary when it takes 32 MiB or more.

    Only whole aligned 2 MiB pieces of an allocation get huge pages, so an unaligned array that
    large has its first and last ~1 MiB on 4 KiB pages: a fresh 2048x2048 float64 image took
    528 page faults instead of 17 (imono of a 2048x2048 uint8 image, two threads: 6.0-6.8 ->
    4.8-5.6 ms). The aligned array is then a view of one 2 MiB longer (its ``base``), whose
    margin is never touched.

    ``MVT_NO_ALIGN_MARGIN=1`` (set by ``make sanitize``) turns the margin off: a kernel that ran
    past the end of its output would land in the margin, where AddressSanitizer cannot see it.
    """
    dtype = np.dtype(dtype)
    n = math.prod(shape)
    alloc = np.zeros if zero else np.empty
    if n * dtype.itemsize < _FRESH_BYTES or os.environ.get("MVT_NO_ALIGN_MARGIN", "") not in (
            "", "0"):
        return alloc(shape, dtype)
    buf = alloc(n + _HUGE_PAGE // dtype.itemsize, dtype)
    skip = (-buf.ctypes.data % _HUGE_PAGE) // dtype.itemsize
    return buf[skip:skip + n].reshape(shape)


def as_float(im: np.ndarray) -> np.ndarray:
    """``im`` as float64 (no copy if it already is): integers keep their values, bool is 0/1."""
    return np.asarray(im, dtype=np.float64)


def dtype_range(dtype: Any) -> tuple[float, float]:
    """The nominal value range of an image dtype: bool and floats (0, 1), integers their limits."""
    dtype = np.dtype(dtype)
    if dtype.kind == "b" or dtype.kind == "f":
        return 0.0, 1.0
    if dtype.kind in "iu":
        info = np.iinfo(dtype)
        return float(info.min), float(info.max)
    raise TypeError(f"dtype_range: not an image dtype: {dtype}")


def check_real(
    x: Any,
    func: str,
    name: str,
    *,
    positive: bool = False,
    nonnegative: bool = False,
    finite: bool = True,
) -> float:
    """Return ``x`` as a Python float after checking it is a real scalar with the given sign."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (numbers.Real, np.ndarray)):
        raise TypeError(f"{func}: argument {name!r} must be a real number, got {describe(x)}")
    if isinstance(x, np.ndarray):
        if x.size != 1 or x.dtype.kind not in "iuf":
            raise TypeError(f"{func}: argument {name!r} must be a real number, got {describe(x)}")
        x = x.item()
    value = float(x)
    if finite and not math.isfinite(value):
        raise ValueError(f"{func}: argument {name!r} must be finite, got {value!r}")
    if positive and not value > 0:
        raise ValueError(f"{func}: argument {name!r} must be > 0, got {x!r}")
    if nonnegative and not value >= 0:
        raise ValueError(f"{func}: argument {name!r} must be >= 0, got {x!r}")
    return value


def check_int(
    x: Any, func: str, name: str, *, min: int | None = None, max: int | None = None
) -> int:
    """Return ``x`` as a Python int; floats with an integral value (``5.0``) are accepted."""
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{func}: argument {name!r} must be an integer, got {describe(x)}")
    if isinstance(x, np.ndarray) and x.size == 1:
        x = x.item()
    if type(x) is int:     # the common case, before the slow test against the Integral ABC
        value = x
    elif isinstance(x, numbers.Integral):
        value = int(x)
    elif isinstance(x, numbers.Real) and math.isfinite(float(x)) and float(x).is_integer():
        value = int(x)
    elif isinstance(x, numbers.Real):
        raise ValueError(f"{func}: argument {name!r} must be an integer, got {x!r}")
    else:
        raise TypeError(f"{func}: argument {name!r} must be an integer, got {describe(x)}")
    if min is not None and value < min:
        raise ValueError(f"{func}: argument {name!r} must be >= {min}, got {value}")
    if max is not None and value > max:
        raise ValueError(f"{func}: argument {name!r} must be <= {max}, got {value}")
    return value


def check_choice(value: Any, choices: Iterable[str], func: str, name: str) -> str:
    """Return ``value`` (case-insensitive) if it is one of ``choices``; one message lists them."""
    choices = tuple(choices)
    if not isinstance(value, str):
        raise TypeError(
            f"{func}: argument {name!r} must be one of {', '.join(map(repr, choices))}, "
            f"got {describe(value)}"
        )
    lowered = {c.lower(): c for c in choices}
    try:
        return lowered[value.lower()]
    except KeyError:
        raise ValueError(
            f"{func}: argument {name!r} must be one of {', '.join(map(repr, choices))}, "
            f"got {value!r}"
        ) from None


def check_points(
    p: Any, func: str, name: str, *, ncols: int | tuple[int, ...] = 2, min_rows: int = 0
) -> np.ndarray:
    """Return a point set as a float64 ``(N, ncols)`` array (a single point may be 1-D).

    NaN and infinite coordinates are rejected: they would silently poison every fit.
    """
    allowed = (ncols,) if isinstance(ncols, int) else tuple(ncols)
    arr = check_array(p, func, name, f"an (N, {allowed[0]}) array of points", dtype=np.float64)
    if arr.ndim == 1 and arr.shape[0] in allowed:
        arr = arr[np.newaxis, :]
    want = " or ".join(f"(N, {c})" for c in allowed)
    if arr.ndim != 2 or arr.shape[1] not in allowed:
        raise ValueError(f"{func}: argument {name!r} must be an {want} array of points, "
                         f"got {describe(np.asarray(p))}")
    if arr.shape[0] < min_rows:
        raise ValueError(f"{func}: argument {name!r} needs at least {min_rows} points, "
                         f"got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument {name!r} contains NaN or infinite coordinates")
    return arr


def merge_params(cls: type, params: Any, kw: dict[str, Any], func: str) -> Any:
    """An options dataclass (CONVENTIONS 2): ``params`` (default ``cls()``) with the keyword
    arguments ``kw`` replacing its fields; unknown names are a TypeError listing the valid ones."""
    if params is None:
        params = cls()
    elif not isinstance(params, cls):
        raise TypeError(f"{func}: argument 'params' must be a {cls.__name__}, "
                        f"got {describe(params)}")
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(kw) - names)
    if unknown:
        raise TypeError(f"{func}: unknown parameter(s) {', '.join(unknown)}; "
                        f"valid names are {', '.join(sorted(names))}")
    return dataclasses.replace(params, **kw)


def round_half_away(x: Any) -> np.ndarray:
    """Round halves away from zero, as MATLAB's ``round`` (``numpy.round`` rounds them to even).

    Exact for every double: ``floor(|x| + 0.5)`` is not, as ``0.49999999999999994 + 0.5`` rounds
    up to 1.0, while ``x - trunc(x)`` is always exact.
    """
    x = np.asarray(x, dtype=np.float64)
    t = np.trunc(x)
    with np.errstate(invalid="ignore"):  # inf - inf: infinities stay as they are
        return t + np.where(np.abs(x - t) >= 0.5, np.sign(x), 0.0)
