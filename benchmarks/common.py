"""Helpers for the benchmark files (see benchmarks/conftest.py)."""

from __future__ import annotations

__all__ = ["bench"]


def _one_thread(lib: str):
    """For ``"mvt-1t"`` / ``"cv2-1t"``: a function that sets that library to one thread and
    returns one that restores it; None for every other ``lib``."""
    if lib == "mvt-1t":
        import mvt

        def single():
            previous = mvt.set_num_threads(1)
            return lambda: mvt.set_num_threads(previous)
        return single
    if lib == "cv2-1t":
        import cv2

        def single():
            previous = cv2.getNumThreads()
            cv2.setNumThreads(1)
            return lambda: cv2.setNumThreads(previous)
        return single
    return None


def bench(benchmark, group: str, lib: str, func, *args, **kwargs):
    """Benchmark ``func(*args, **kwargs)`` as implementation ``lib`` of comparison ``group``."""
    benchmark.group = group
    benchmark.extra_info["lib"] = lib
    single = _one_thread(lib)
    if single is None:
        return benchmark(func, *args, **kwargs)
    restore = single()
    try:
        return benchmark(func, *args, **kwargs)
    finally:
        restore()
