"""The per-thread kernel thread count (mvt._kernels.num_threads), which mvt.dask relies on."""

from __future__ import annotations

import threading

import pytest

import mvt
from mvt._kernels import get_num_threads, num_threads


def test_two_threads_hold_different_settings():
    previous = mvt.set_num_threads(3)
    try:
        inside = threading.Barrier(2)
        seen: dict[str, list[int]] = {}

        def worker(name: str, n: int | None) -> None:
            with num_threads(n):
                inside.wait()          # both blocks are open at once
                seen[name] = [get_num_threads()]
                inside.wait()
            seen[name].append(get_num_threads())

        ts = [threading.Thread(target=worker, args=("one", 1)),
              threading.Thread(target=worker, args=("five", 5))]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        assert seen == {"one": [1, 3], "five": [5, 3]}
        assert get_num_threads() == 3          # the main thread never saw either override
    finally:
        mvt.set_num_threads(previous)


def test_nesting_restores_and_set_num_threads_is_process_wide():
    previous = mvt.set_num_threads(4)
    try:
        with num_threads(2):
            with num_threads(1):
                assert get_num_threads() == 1
            assert get_num_threads() == 2
            # the process-wide value changes underneath, and is what set_num_threads returns
            assert mvt.set_num_threads(6) == 4
            assert get_num_threads() == 2
            with num_threads(None):
                assert get_num_threads() == 6
        assert get_num_threads() == 6
        with pytest.raises(RuntimeError), num_threads(1):
            raise RuntimeError
        assert get_num_threads() == 6
    finally:
        mvt.set_num_threads(previous)


@pytest.mark.parametrize("bad, exc", [(0, ValueError), (True, TypeError), (1.5, TypeError),
                                      ("2", TypeError)])
def test_bad_thread_counts(bad, exc):
    with pytest.raises(exc, match="num_threads: argument 'n'"), num_threads(bad):
        pass
