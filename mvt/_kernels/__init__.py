"""The hot loops of mvt, as pythran-compatible Python.

Each ``NAME.py`` here is both the source that meson compiles with pythran into the extension
module ``mvt._kernels.NAME`` and, installed unchanged as ``mvt._kernels.NAME_py``, the plain Python
fallback. :func:`load` picks one:

- ``MVT_PURE_PYTHON=1`` forces the plain Python copies;
- ``MVT_REQUIRE_COMPILED=1`` makes a missing compiled kernel an :class:`ImportError` (CI sets it);
- otherwise the compiled kernel is used when it was built, else the plain copy.

``BACKEND`` is ``"pythran"`` when the compiled kernels are in use and ``"python"`` otherwise. It is
decided once, from the probe kernel ``_pnm``, so that every kernel of a session uses one backend.

Some kernels are also built for AVX2 (``NAME_avx2``) and some of those for AVX-512
(``NAME_avx512``, F/CD/DQ/BW/VL; see ``meson.build``). ``SIMD`` is the widest of ``"avx512"``,
``"avx2"`` and ``"baseline"`` that the processor runs (the ``_cpu`` probe) and that
``MVT_SIMD`` allows (``MVT_SIMD=avx2`` or ``baseline`` caps it); ``"none"`` with the plain Python
kernels. Every build gives the same numbers (no fused multiply-adds), only faster.

Kernels do not check bounds when compiled: a kernel is only ever called by a wrapper that has
validated and normalised its arguments (dtype, contiguity, shape, index ranges).
"""

from __future__ import annotations

import functools
import importlib
import importlib.machinery
import os
from types import ModuleType

__all__ = ["BACKEND", "BACKENDS", "SIMD", "load"]

# the names load() takes
BACKENDS = ("pythran", "pythran-avx2", "pythran-baseline", "python")
# SIMD levels, narrowest first, and the suffix of their builds
_LEVELS = ("baseline", "avx2", "avx512")

_EXTENSION_SUFFIXES = tuple(importlib.machinery.EXTENSION_SUFFIXES)


def _flag(name: str) -> bool:
    return os.environ.get(name, "").strip().lower() not in ("", "0", "false", "no")


@functools.cache  # a failed import is not cached by Python, and is slow: an editable install
def _compiled(name: str) -> ModuleType | None:  # runs its rebuild check on every attempt
    try:
        module = importlib.import_module(f"{__name__}.{name}")
    except ImportError:
        return None
    # In a source tree the plain NAME.py itself may be importable under the compiled name:
    # only an extension module counts as compiled.
    if not str(getattr(module, "__file__", "")).endswith(_EXTENSION_SUFFIXES):
        return None
    return module


def _plain(name: str) -> ModuleType:
    return importlib.import_module(f"{__name__}.{name}_py")


def load(name: str, backend: str | None = None) -> ModuleType:
    """Return the kernel module ``name`` for ``backend`` (default: :data:`BACKEND`).

    Parameters
    ----------
    name : str
        Kernel module name, e.g. ``"_pnm"``.
    backend : {"pythran", "pythran-avx2", "pythran-baseline", "python"}, optional
        Ask for one backend explicitly (the tests compare them). ``"pythran"`` is the fastest
        build this processor runs (as :data:`SIMD` says); ``"pythran-avx2"`` the fastest at
        most AVX2; ``"pythran-baseline"`` the build for every processor of the architecture.

    Raises
    ------
    ImportError
        If the compiled kernel is asked for (or required by ``MVT_REQUIRE_COMPILED``) and was not
        built.
    """
    backend = BACKEND if backend is None else backend
    if backend == "python":
        return _plain(name)
    if backend not in BACKENDS:
        raise ValueError(f"load: backend must be one of {BACKENDS}, got {backend!r}")
    top = _LEVELS.index(SIMD) if SIMD in _LEVELS else 0
    if backend == "pythran-avx2":
        top = min(top, 1)
    elif backend == "pythran-baseline":
        top = 0
    for level in reversed(_LEVELS[1:top + 1]):
        module = _compiled(f"{name}_{level}")
        if module is not None:
            return module  # else: a kernel with narrower builds only
    module = _compiled(name)
    if module is None:
        raise ImportError(
            f"mvt: the compiled kernel mvt._kernels.{name} is not built; rebuild mvt with a C++ "
            "compiler and pythran, or set MVT_PURE_PYTHON=1 to use the plain Python kernels"
        )
    return module


def _decide_backend() -> str:
    if _flag("MVT_PURE_PYTHON"):
        if _flag("MVT_REQUIRE_COMPILED"):
            raise ImportError("mvt: MVT_PURE_PYTHON and MVT_REQUIRE_COMPILED are both set")
        return "python"
    if _compiled("_pnm") is not None:
        return "pythran"
    if _flag("MVT_REQUIRE_COMPILED"):
        raise ImportError(
            "mvt: MVT_REQUIRE_COMPILED=1 but the compiled kernels are not built "
            "(was mvt built without a C++ compiler or pythran?)"
        )
    return "python"


BACKEND: str = _decide_backend()


def _decide_simd() -> str:
    if BACKEND != "pythran":
        return "none"
    cap = os.environ.get("MVT_SIMD", "").strip().lower()
    cap = _LEVELS.index(cap) if cap in _LEVELS else len(_LEVELS) - 1
    try:
        from . import _cpu
    except ImportError:  # not x86-64, or built without the SIMD variants
        return "baseline"
    runs = [True, _cpu.avx2(), _cpu.avx2() and _cpu.avx512()]
    return _LEVELS[max(i for i in range(cap + 1) if runs[i])]


SIMD: str = _decide_simd()
