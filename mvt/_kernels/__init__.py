"""The hot loops of mvt, as pythran-compatible Python, and the backends that run them.

Each ``NAME.py`` here is the source that meson compiles with pythran into the extension module
``mvt._kernels.NAME``; installed unchanged as ``mvt._kernels.NAME_py`` it is also the
interpreted form. ``NAME_np.py`` holds the same functions (same names, arguments and
results, outputs written into the same arguments) in vectorised NumPy/SciPy. :func:`load`
returns the module of one of three backends:

- ``"pythran"``: the compiled kernels, where the build made them (with a C++ compiler);
- ``"numpy"``: ``NAME_np``, the default where nothing was compiled. Measured at 512x512
  (``benchmarks/backends.py``, one thread each), each function the notebooks call takes
  1.0-9.5x its compiled time, 4x typically;
- ``"python"``: ``NAME_py``, the kernel source in the interpreter, 100-3000x slower than
  compiled (a 5x5 median of 512x512 takes a minute); for testing the kernel source.

All give the same results (CONVENTIONS 5; ``tests/test_backends_numpy.py`` and the backend
tests of each chapter compare them). The backend is chosen once, at the first use of a kernel:

- ``MVT_BACKEND=pythran|numpy|python`` chooses one (``pythran`` without a build is an
  :class:`ImportError`); ``MVT_PURE_PYTHON=1`` means ``python``;
- ``MVT_REQUIRE_COMPILED=1`` makes a missing compiled kernel an :class:`ImportError` (CI sets
  it);
- otherwise the compiled kernels are used when they were built (probed with ``_pnm``), else
  ``numpy``, with one ``UserWarning`` and one warning on ``logging.getLogger("mvt")`` that
  say how much slower that is and how to fix it (the wheel, ``pip install mvt-vision``, or a
  C++ compiler and a rebuild). A backend chosen explicitly is not warned about.

``BACKEND`` is the backend in use; ``load(name, backend)`` gives any other one by name.

Some kernels are also built for AVX2 (``NAME_avx2``) and some of those for AVX-512
(``NAME_avx512``, F/CD/DQ/BW/VL; see ``meson.build``). ``SIMD`` is the widest of ``"avx512"``,
``"avx2"`` and ``"baseline"`` that the processor runs (the ``_cpu`` probe) and that
``MVT_SIMD`` allows (``MVT_SIMD=avx2`` or ``baseline`` caps it); ``"none"`` with the numpy and
python backends. Every build gives the same numbers (no
fused multiply-adds), only faster.

Kernels do not check bounds when compiled: a kernel is only ever called by a wrapper that has
validated and normalised its arguments (dtype, contiguity, shape, index ranges).

Compiled kernels release the GIL, so a wrapper may run one on bands of output rows at once
(:func:`run_bands`), on up to :func:`get_num_threads` threads: by default the processors this
process may use, or ``MVT_NUM_THREADS``; :func:`set_num_threads` changes it. Only kernels whose
every output value is computed the same way whatever the band are run so: the result does not
depend on the number of threads.
"""

from __future__ import annotations

import functools
import importlib
import importlib.machinery
import logging
import operator
import os
import threading
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import ModuleType

__all__ = ["BACKEND", "BACKENDS", "SIMD", "get_num_threads", "load", "num_threads", "run_bands",
           "set_num_threads"]

# the names load() takes
BACKENDS = ("pythran", "pythran-avx2", "pythran-baseline", "numpy", "python")
# the names MVT_BACKEND takes
_CHOOSABLE = ("pythran", "numpy", "python")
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


def _numpy(name: str) -> ModuleType:
    return importlib.import_module(f"{__name__}.{name}_np")


def load(name: str, backend: str | None = None) -> ModuleType:
    """Return the kernel module ``name`` for ``backend`` (default: :data:`BACKEND`).

    Parameters
    ----------
    name : str
        Kernel module name, e.g. ``"_pnm"``.
    backend : {"pythran", "pythran-avx2", "pythran-baseline", "numpy", "python"}, optional
        Ask for one backend explicitly (the tests compare them). ``"pythran"`` is the fastest
        build this processor runs (as :data:`SIMD` says); ``"pythran-avx2"`` the fastest at
        most AVX2; ``"pythran-baseline"`` the build for every processor of the architecture;
        ``"numpy"`` the vectorised NumPy/SciPy module ``NAME_np``; ``"python"`` the kernel
        source run by the interpreter (``NAME_py``).

    Returns
    -------
    module
        A module with the functions of ``mvt/_kernels/NAME.py``, same signatures and results.

    Raises
    ------
    ImportError
        If the compiled kernel is asked for (or required by ``MVT_REQUIRE_COMPILED``) and was not
        built.
    ValueError
        If ``backend`` is not one of :data:`BACKENDS`.

    Examples
    --------
    >>> from mvt._kernels import load
    >>> load("_laplace", "numpy").__name__
    'mvt._kernels._laplace_np'
    """
    backend = BACKEND if backend is None else backend
    if backend == "python":
        return _plain(name)
    if backend == "numpy":
        return _numpy(name)
    if backend not in BACKENDS:
        raise ValueError(f"load: backend must be one of {BACKENDS}, got {backend!r}")
    top = _LEVELS.index(SIMD) if SIMD in _LEVELS else 0
    if backend == "pythran-avx2":
        top = min(top, 1)
    elif backend == "pythran-baseline":
        top = 0
    for level in reversed(_LEVELS[1:top + 1]):
        if name in _SIMD_BUILDS.get(level, ()):
            module = _compiled(f"{name}_{level}")
            if module is not None:
                return module
    module = _compiled(name)
    if module is None:
        raise ImportError(
            f"mvt: the compiled kernel mvt._kernels.{name} is not built; rebuild mvt with a C++ "
            "compiler and pythran, or set MVT_BACKEND=numpy to use the NumPy kernels"
        )
    return module


# What the plain backends cost, measured at 512x512 against the compiled kernels
# (benchmarks/bench_backends.py): the warning says it.
_NUMPY_COST = "about 4x (1-10x) slower than the compiled kernels"

_NOT_COMPILED = (
    "mvt: the compiled kernels are not built, so mvt runs its NumPy kernels, {cost} "
    "(measured on 512x512 images). To fix it, install the wheel (`pip install mvt-vision`), "
    "or install a C++ compiler (g++ or clang++) and rebuild mvt from source "
    "(`pip install --force-reinstall --no-binary mvt-vision mvt-vision`, or `pip install .` "
    "in a clone). Set MVT_BACKEND=numpy to choose this backend and silence this warning."
)


def _chosen() -> str | None:
    """The backend the user chose by environment variable, or None."""
    name = os.environ.get("MVT_BACKEND", "").strip().lower()
    if name:
        if name not in _CHOOSABLE:
            raise ValueError(f"mvt: MVT_BACKEND must be one of {_CHOOSABLE} (MVT_SIMD caps the "
                             f"compiled build), got {name!r}")
        if _flag("MVT_PURE_PYTHON") and name != "python":
            raise ValueError(f"mvt: MVT_PURE_PYTHON=1 and MVT_BACKEND={name} disagree")
        return name
    return "python" if _flag("MVT_PURE_PYTHON") else None


def _decide_backend() -> str:
    chosen = _chosen()
    if chosen is not None and not chosen.startswith("pythran"):
        if _flag("MVT_REQUIRE_COMPILED"):
            raise ImportError(f"mvt: MVT_BACKEND={chosen} (or MVT_PURE_PYTHON) and "
                              "MVT_REQUIRE_COMPILED are both set")
        return chosen
    if _compiled("_pnm") is not None:
        return "pythran"
    if chosen is not None or _flag("MVT_REQUIRE_COMPILED"):
        raise ImportError(
            f"mvt: {'MVT_BACKEND=' + chosen if chosen else 'MVT_REQUIRE_COMPILED=1'} but the "
            "compiled kernels are not built (was mvt built without a C++ compiler or pythran?)"
        )
    message = _NOT_COMPILED.format(cost=_NUMPY_COST)
    logging.getLogger("mvt").warning(message)
    # stacklevel: past this module's import machinery, towards the user's first call
    warnings.warn(message, UserWarning, stacklevel=2)
    return "numpy"


BACKEND: str = _decide_backend()


def _simd_builds() -> dict[str, tuple[str, ...]]:
    """The kernels built for each SIMD level, as meson wrote them into ``_builds.py``."""
    try:
        from ._builds import SIMD_BUILDS
    except ImportError:  # a source tree used without a build: the baseline only
        return {}
    return {level: tuple(names) for level, names in SIMD_BUILDS.items() if names}


_SIMD_BUILDS = _simd_builds()


def _decide_simd() -> str:
    if BACKEND not in BACKENDS[:3]:
        return "none"
    cap = os.environ.get("MVT_SIMD", "").strip().lower()
    cap = _LEVELS.index(cap) if cap in _LEVELS else len(_LEVELS) - 1
    try:
        from . import _cpu
    except ImportError:  # not x86-64, or built without the SIMD variants
        return "baseline"
    runs = [True, _cpu.avx2(), _cpu.avx2() and _cpu.avx512()]
    # a level counts only if the build has it (a source build may have AVX2 and not AVX-512)
    return _LEVELS[max(i for i in range(cap + 1)
                       if runs[i] and (i == 0 or _LEVELS[i] in _SIMD_BUILDS))]


SIMD: str = _decide_simd()


# A band is given at least this much work (ns, as the caller estimates it): a thread costs ~40 us
# to start and join here, and one that starts on the other core finds its half of the image in
# none of its caches, so below ~0.5 ms a band is quicker done in the calling thread.
_MIN_BAND_NS = 500_000
_num_threads: int | None = None  # None: the default, decided on first use
# A per-thread override of _num_threads (num_threads()): the threads of a Dask worker or a
# thread pool each run their own task, and set_num_threads is process-wide.
_local = threading.local()


def _default_threads() -> int:
    text = os.environ.get("MVT_NUM_THREADS", "").strip()
    if text:
        if not text.isdigit() or int(text) < 1:
            raise ValueError(f"mvt: MVT_NUM_THREADS must be a positive integer, got {text!r}")
        return int(text)
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):  # no sched_getaffinity (macOS, Windows)
        return os.cpu_count() or 1


def get_num_threads() -> int:
    """The number of threads a kernel may use for one image.

    By default the number of processors this process may run on (``os.sched_getaffinity``),
    or ``MVT_NUM_THREADS`` if that is set; :func:`set_num_threads` changes it for the process,
    :func:`num_threads` for the calling thread within a ``with`` block.

    Examples
    --------
    >>> import mvt
    >>> previous = mvt.set_num_threads(1)
    >>> mvt.get_num_threads()
    1
    >>> _ = mvt.set_num_threads(previous)
    """
    override = getattr(_local, "n", None)
    if override is not None:
        return override
    return _process_threads()


def _process_threads() -> int:
    global _num_threads
    if _num_threads is None:
        _num_threads = _default_threads()
    return _num_threads


def _check_threads(n: object, func: str) -> int:
    if isinstance(n, bool):
        raise TypeError(f"{func}: argument 'n' must be an integer or None, got bool")
    try:
        n = operator.index(n)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(f"{func}: argument 'n' must be an integer or None, "
                        f"got {type(n).__name__}") from None
    if n < 1:
        raise ValueError(f"{func}: argument 'n' must be at least 1, got {n}")
    return n


@contextmanager
def num_threads(n: int | None) -> Iterator[int]:
    """Within the ``with`` block, let the kernels use ``n`` threads in *this* thread only.

    :func:`set_num_threads` is process-wide; code that runs several images at once in threads
    of one process (Dask's threaded scheduler, a distributed worker with several threads, a
    ``ThreadPoolExecutor``) gives each task one thread this way, so that cores are not
    oversubscribed, while other threads keep their own setting. Blocks nest; on leaving one
    the setting before it is restored, also after an exception.

    Parameters
    ----------
    n : int or None
        A positive number of threads, or None for no override (the process-wide number).

    Yields
    ------
    int
        The number in force inside the block.

    Raises
    ------
    TypeError
        If ``n`` is not an integer or None.
    ValueError
        If ``n`` is less than 1.

    Examples
    --------
    >>> from mvt._kernels import get_num_threads, num_threads
    >>> with num_threads(1):
    ...     get_num_threads()
    1
    """
    if n is not None:
        n = _check_threads(n, "num_threads")
    before = getattr(_local, "n", None)
    _local.n = n
    try:
        yield get_num_threads()
    finally:
        _local.n = before


def set_num_threads(n: int | None) -> int:
    """Let the kernels use up to ``n`` threads for one image; return the previous number.

    Parameters
    ----------
    n : int or None
        A positive number of threads, or None for the default (``MVT_NUM_THREADS`` or the
        processors available). 1 runs everything in the calling thread.

    Returns
    -------
    int
        The process-wide number in force before, so that it can be restored (a
        :func:`num_threads` block of the calling thread neither changes nor hides it).

    Raises
    ------
    TypeError
        If ``n`` is not an integer or None.
    ValueError
        If ``n`` is less than 1.

    Notes
    -----
    The functions that use several threads (``imorph``, ``iopen``, ``iclose``, ``ismooth``,
    ``ishrink``, ``ipyramid``, ``icanny``'s gradients and suppression, and ``iwindow`` with
    ``np.min``, ``np.max`` or ``np.ptp``) split the output rows into bands, one per thread, each
    computed exactly as in one thread: the results are the same for any number. Each band gets
    about 0.5 ms of work or more, so small images (below ~800x800 for ``ismooth(im, 2)``) use
    one thread.
    """
    global _num_threads
    previous = _process_threads()
    if n is None:
        _num_threads = _default_threads()
        return previous
    _num_threads = _check_threads(n, "set_num_threads")
    return previous


def run_bands(body: Callable[[int, int], None], rows: int, width: int,
              ns_per_pixel: float) -> None:
    """Call ``body(y0, y1)`` on bands of ``range(rows)`` that cover it once, in threads.

    ``body`` computes output rows ``y0:y1`` (of ``width`` pixels each), writing only those;
    it must be safe to call at once from several threads. ``ns_per_pixel`` is the caller's
    estimate of its time per output pixel in one thread, so that each band gets at least
    ~0.5 ms of work. The calling thread does the first band; an exception in any band is
    raised here once all have ended.
    """
    n = min(get_num_threads(), int(rows * width * ns_per_pixel) // _MIN_BAND_NS, rows)
    if n <= 1:
        body(0, rows)
        return
    edges = [rows * i // n for i in range(n + 1)]
    errors: list[BaseException] = []

    def band(y0: int, y1: int) -> None:
        try:
            body(y0, y1)
        except BaseException as e:  # re-raised in the calling thread
            errors.append(e)

    workers = [threading.Thread(target=band, args=(edges[i], edges[i + 1]), daemon=True)
               for i in range(1, n)]
    for w in workers:
        w.start()
    band(edges[0], edges[1])
    for w in workers:
        w.join()
    if errors:
        raise errors[0]
