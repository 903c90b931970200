"""Helpers for the benchmark files (see benchmarks/conftest.py)."""

from __future__ import annotations

__all__ = ["bench"]


def bench(benchmark, group: str, lib: str, func, *args, **kwargs):
    """Benchmark ``func(*args, **kwargs)`` as implementation ``lib`` of comparison ``group``."""
    benchmark.group = group
    benchmark.extra_info["lib"] = lib
    if lib == "mvt-1t":
        import mvt

        previous = mvt.set_num_threads(1)
        try:
            return benchmark(func, *args, **kwargs)
        finally:
            mvt.set_num_threads(previous)
    if lib == "cv2-1t":
        import cv2

        previous = cv2.getNumThreads()
        cv2.setNumThreads(1)
        try:
            return benchmark(func, *args, **kwargs)
        finally:
            cv2.setNumThreads(previous)
    return benchmark(func, *args, **kwargs)
