"""Benchmarks side by side with OpenCV, scikit-image and SciPy (``make bench``).

Convention: every benchmark of one comparison shares a ``group`` (function, size, dtype) and
names its implementation in ``benchmark.extra_info["lib"]``: ``"mvt"``, ``"mvt-1t"``
(``mvt.set_num_threads(1)``, for the functions that use threads), ``"cv2"`` (default threads),
``"cv2-1t"`` (``cv2.setNumThreads(1)``), ``"scipy"``, ``"skimage"``. Use
:func:`benchmarks.common.bench` in files named ``bench_<chapter>.py``::

    from benchmarks.common import bench

    def test_ismooth_mvt(benchmark, camera512):
        bench(benchmark, "ismooth 512 uint8", "mvt", mvt.ismooth, camera512, 2)

After the run the implementations of each group that are near mvt's time are timed again, one
call of each in turn (:func:`benchmarks.common.alternate`), so that the machine's drift does not
move the ratios; then a table per group is printed (the ratios of ``benchmarks/results.py``: mvt on
one thread against single-threaded OpenCV like for like and the best of SciPy/scikit-image, the
default thread count against one thread, the time as a multiple of a memory copy of the image)
and the summary is written as JSON: to ``--bench-json PATH`` (``make bench``:
benchmarks/results.json, ``make bench-compare``: .benchmarks/new.json), by default to
``.benchmarks/results.json`` so that a partial run by hand does not replace the committed file.
The machines are shared and noisy: quote the medians and ratios of one run.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest


def pytest_addoption(parser):
    parser.addoption("--bench-json", default=None,
                     help="where to write the benchmark summary (default .benchmarks/results.json)")
    parser.addoption("--bench-sequential", action="store_true",
                     help="take pytest-benchmark's medians as they are, without timing the "
                          "implementations of each group again alternating (benchmarks.common."
                          "alternate)")


@pytest.fixture(scope="session")
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def camera512():
    import mvt

    return mvt.loadpgm(str(Path(__file__).resolve().parents[1] / "data" / "camera.pgm"))


@pytest.fixture(scope="session")
def camera2048(camera512):
    # A real 2048x2048 picture: the 512x512 photograph upsampled (np.kron) with a little noise,
    # so it is not piecewise constant.
    rng = np.random.default_rng(7)
    big = np.kron(camera512, np.ones((4, 4), np.uint8)).astype(np.int16)
    big += rng.integers(-3, 4, size=big.shape, dtype=np.int16)
    return np.clip(big, 0, 255).astype(np.uint8)


def _meta(root: Path) -> dict:
    import platform
    import subprocess
    from datetime import datetime, timezone

    import mvt

    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                                text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit, dirty = "unknown", ""
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2 ** 30
    return {"date": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "commit": commit, "cpu": cpu,
            "machine": f"{os.cpu_count()} cores, {mem:.0f} GiB, {platform.system()}",
            "simd": mvt._kernels.SIMD, "python": platform.python_version(),
            "dirty": bool(dirty), "backend": mvt.BACKEND,
            "threads": mvt.get_num_threads(), "load_average": list(os.getloadavg())}


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    session = getattr(config, "_benchmarksession", None)
    if session is None or not session.benchmarks:
        return
    from benchmarks.common import alternate
    from benchmarks.results import format_table, summarise, write_results

    records = []
    for b in session.benchmarks:
        info = b.extra_info
        if info.get("lib") and b.stats is not None:
            records.append({**info, "group": b.group, "median_s": b.stats.median})
    tr = terminalreporter
    if records and not config.getoption("--bench-sequential"):
        tr.write_line("timing each group's implementations again, alternating ...")
        again = alternate({(r["group"], r["lib"]): r["median_s"] for r in records})
        for r in records:
            if (r["group"], r["lib"]) in again:
                r["sequential_median_s"] = r["median_s"]
                r["median_s"], r["rounds"] = again[(r["group"], r["lib"])]
    groups = summarise(records)
    if not groups:
        return
    tr.section("mvt against OpenCV (one thread), SciPy/scikit-image and its floor")
    for line in format_table(groups).splitlines():
        tr.write_line(line)
    root = Path(config.rootpath)
    out = config.getoption("--bench-json") or root / ".benchmarks" / "results.json"
    write_results(out, groups, _meta(root))
    tr.write_line(f"written: {out}")
