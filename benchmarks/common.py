"""Helpers for the benchmark files (see benchmarks/conftest.py and benchmarks/results.py)."""

from __future__ import annotations

import gc
import re
import time
from collections.abc import Callable, Mapping
from functools import cache
from typing import Any, NamedTuple

import numpy as np

__all__ = ["alternate", "bench", "bench_rounds", "to_float64"]

_DTYPES = ("uint8", "uint16", "float32", "float64", "binary", "float")


def _one_thread(lib: str):
    """For ``"mvt-1t"`` / ``"cv2-1t"`` (and ``"cv2-1t+conv"``): a function that sets that
    library to one thread and returns one that restores it; None for every other ``lib``."""
    if lib == "mvt-1t":
        import mvt

        def single():
            previous = mvt.set_num_threads(1)
            return lambda: mvt.set_num_threads(previous)
        return single
    if lib.startswith("cv2-1t"):
        import cv2

        def single():
            previous = cv2.getNumThreads()
            cv2.setNumThreads(1)
            return lambda: cv2.setNumThreads(previous)
        return single
    return None


@cache
def copy_time(shape: tuple[int, ...], dtype: str) -> float:
    """Median time of ``np.copy`` of an array of ``shape`` and ``dtype`` into fresh memory (as a
    result is): the floor of an operation that reads that image and writes one like it."""
    a = np.ones(shape, dtype)
    number = max(1, int(4e6 // max(a.nbytes, 1)))  # ~4 MB per timing, one copy of a large one
    np.copy(a)
    times = []
    for _ in range(9):
        t0 = time.perf_counter()
        for _ in range(number):
            np.copy(a)
        times.append((time.perf_counter() - t0) / number)
    return float(np.median(times))


def _first_array(args, kwargs):
    for v in (*args, *kwargs.values()):
        if isinstance(v, np.ndarray) and v.size:
            return v
    return None


def _describe(benchmark, group: str, lib: str, args, kwargs, image=None):
    benchmark.group = group
    benchmark.extra_info["lib"] = lib
    im = image if image is not None else _first_array(args, kwargs)
    words = group.split()
    benchmark.extra_info["operation"] = words[0]
    size = next((int(m.group(1)) for w in words[1:] if (m := re.fullmatch(r"(\d{3,5})(x\d+)*",
                                                                          w))), None)
    dtype = next((w for w in words if w in _DTYPES), None)
    if im is not None:
        benchmark.extra_info["copy_s"] = copy_time(im.shape, im.dtype.str)
        size = size if size is not None else int(im.shape[0])
        dtype = dtype if dtype is not None else str(im.dtype)
    benchmark.extra_info["size"] = size
    benchmark.extra_info["dtype"] = dtype


def _note_result(benchmark, lib: str, result):
    if lib.startswith("mvt"):
        r = result[0] if isinstance(result, tuple) and result else result
        if isinstance(r, np.ndarray) and r.size:
            benchmark.extra_info["result_copy_s"] = copy_time(r.shape, r.dtype.str)


class _Call(NamedTuple):
    func: Callable[..., Any]
    args: tuple
    kwargs: dict
    single: Callable[[], Callable[[], Any]] | None


# every implementation benchmarked in this process, by (group, lib): alternate() times them again
_CALLS: dict[tuple[str, str], _Call] = {}


def _time_call(call: _Call, number: int, clock: Callable[[], float]) -> float:
    restore = call.single() if call.single is not None else None
    try:
        t0 = clock()
        for _ in range(number):
            call.func(*call.args, **call.kwargs)
        return (clock() - t0) / number
    finally:
        if restore is not None:
            restore()


# OpenCV on its default threads: its pool's threads go on spinning after a call, and slowed the
# next implementation in turn by ~20 % (iopen 5x5 2048 uint8: mvt 1.58 against mvt-1t 1.29 ms
# for the same one-band call, 1.32 against 1.31 without it). No ratio uses it.
_SEQUENTIAL = ("cv2",)


def alternate(estimates: Mapping[tuple[str, str], float], budget_s: float = 1.5,
              min_rounds: int = 3, max_rounds: int = 31, near: float = 3.0,
              clock: Callable[[], float] = time.perf_counter,
              calls: Mapping[tuple[str, str], _Call] | None = None,
              ) -> dict[tuple[str, str], tuple[float, int]]:
    """Time the implementations of each group again, one call of each in turn, and return the
    median of each, ``{(group, lib): (median_s, rounds)}``.

    pytest-benchmark times one implementation after the other; on a shared machine whose speed
    drifts within minutes that moved a ratio by up to 50 % (issue 27). Here every round calls
    each implementation once (the starting one rotating from round to round), so a drift
    touches all of them alike. Only the implementations within a factor ``near`` of mvt's time
    (``estimates``: pytest-benchmark's medians) take part: a ratio far from 1 is not changed by
    drift enough to matter, and the slow ones would leave few rounds for the rest; nor does
    OpenCV on its default threads (``"cv2"``, see ``_SEQUENTIAL``). A group is
    given ``budget_s`` over the estimated time of one round rounds, between ``min_rounds`` and
    ``max_rounds``; a call of under 0.2 ms is repeated within one timing so that the clock's
    resolution and overhead do not count.
    """
    calls = _CALLS if calls is None else calls
    groups: dict[str, list[str]] = {}
    for group, lib in calls:
        if lib not in _SEQUENTIAL:
            groups.setdefault(group, []).append(lib)
    out: dict[tuple[str, str], tuple[float, int]] = {}
    for group in sorted(groups):
        est = {lib: estimates.get((group, lib)) for lib in groups[group]}
        ref = est.get("mvt-1t") or est.get("mvt")
        if ref is None:
            continue
        libs = sorted(lib for lib, t in est.items()
                      if t is not None and ref / near <= t <= ref * near)
        if len(libs) < 2:
            continue
        number = {lib: max(1, int(2e-4 / max(est[lib], 1e-9))) for lib in libs}
        per_round = sum(est[lib] * number[lib] for lib in libs)
        rounds = int(min(max_rounds, max(min_rounds, budget_s // per_round)))
        times: dict[str, list[float]] = {lib: [] for lib in libs}
        gc.collect()
        for lib in libs:       # a warm-up call each: caches, lazily built plans
            _time_call(calls[(group, lib)], 1, clock)
        for k in range(rounds):
            s = k % len(libs)
            for lib in libs[s:] + libs[:s]:
                times[lib].append(_time_call(calls[(group, lib)], number[lib], clock))
        for lib in libs:
            out[(group, lib)] = (float(np.median(times[lib])), rounds)
    return out


def _run(benchmark, group: str, lib: str, func, args, kwargs, image, timed):
    """Record the call for :func:`alternate`, then time it with ``timed()`` on the threads that
    ``lib`` names, restoring them afterwards."""
    _describe(benchmark, group, lib, args, kwargs, image)
    single = _one_thread(lib)
    _CALLS[(group, lib)] = _Call(func, tuple(args), kwargs, single)
    restore = single() if single is not None else None
    try:
        result = timed()
    finally:
        if restore is not None:
            restore()
    _note_result(benchmark, lib, result)
    return result


def bench(benchmark, group: str, lib: str, func, *args, **kwargs):
    """Benchmark ``func(*args, **kwargs)`` as implementation ``lib`` of comparison ``group``.

    The first array argument is the image whose memory copy is the floor (results.py)."""
    return _run(benchmark, group, lib, func, args, kwargs, None,
                lambda: benchmark(func, *args, **kwargs))


def bench_rounds(benchmark, group: str, lib: str, func, args, rounds: int,
                 warmup_rounds: int = 0, image=None):
    """:func:`bench` with a fixed number of rounds (``benchmark.pedantic``): few for calls of
    seconds, many with warm-up for calls of microseconds. ``image``: the floor's image, when it
    is not the first array argument."""
    return _run(benchmark, group, lib, func, args, {}, image,
                lambda: benchmark.pedantic(func, args=args, rounds=rounds, iterations=1,
                                           warmup_rounds=warmup_rounds))


def to_float64(f):
    """``f`` followed by the conversion of its result to float64: OpenCV's time like for like
    where mvt returns float64 and OpenCV uint8 or float32 (lib ``"cv2-1t+conv"``)."""
    def g(*args, **kwargs):
        return np.asarray(f(*args, **kwargs), dtype=np.float64)
    return g
