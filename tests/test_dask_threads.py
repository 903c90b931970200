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


def _threads_in_task(block):
    import numpy as np

    return np.full(block.shape, get_num_threads())


def test_mvt_dask_tasks_run_one_kernel_thread(dask_client):
    """Inside mvt.dask's tasks mvt's kernels get one thread, on the threaded scheduler (while
    the calling thread keeps its own setting) and on the distributed workers."""
    dask = pytest.importorskip("dask")
    da = pytest.importorskip("dask.array")
    from mvt.dask._core import blockwise_apply

    previous = mvt.set_num_threads(4)
    try:
        x = da.zeros((8, 8), chunks=2)
        seen = blockwise_apply(x, _threads_in_task, int)
        with dask.config.set(scheduler="threads", num_workers=4):
            assert set(seen.compute().ravel()) == {1}
        assert get_num_threads() == 4
        with dask.config.set(scheduler=dask_client.get):
            assert set(seen.compute().ravel()) == {1}
        # without the wrapper a task sees the process-wide number (here: this process's 4)
        plain = x.map_blocks(_threads_in_task, dtype=int)
        with dask.config.set(scheduler="threads"):
            assert set(plain.compute().ravel()) == {4}
    finally:
        mvt.set_num_threads(previous)


def test_import_mvt_does_not_import_dask():
    import pathlib
    import subprocess
    import sys

    code = ("import sys, mvt; mvt.ilabel; mvt.ismooth; mvt.get_num_threads(); "
            "assert not any(m == 'dask' or m.startswith('dask.') for m in sys.modules), "
            "'dask imported'; assert 'mvt.dask' not in sys.modules")
    # the mvt under test (installed, editable or a source tree), from a folder with no other
    import os
    import tempfile

    env = dict(os.environ, PYTHONPATH=str(pathlib.Path(mvt.__file__).resolve().parents[1]))
    subprocess.run([sys.executable, "-c", code], check=True, env=env, cwd=tempfile.gettempdir())
