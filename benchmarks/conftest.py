"""Benchmarks side by side with OpenCV, scikit-image and SciPy (``make bench``).

Convention: every benchmark of one comparison shares a ``group`` (function, size, dtype) and
names its implementation in ``benchmark.extra_info["lib"]``: ``"mvt"``, ``"mvt-1t"``
(``mvt.set_num_threads(1)``, for the functions that use threads), ``"cv2"`` (default threads),
``"cv2-1t"`` (``cv2.setNumThreads(1)``), ``"scipy"``, ``"skimage"``. Use
:func:`benchmarks.common.bench` in files named ``bench_<chapter>.py``::

    from benchmarks.common import bench

    def test_ismooth_mvt(benchmark, camera512):
        bench(benchmark, "ismooth 512 uint8", "mvt", mvt.ismooth, camera512, 2)

After the run a table of ratios ``median(mvt) / median(other)`` is printed per group (below 1.0:
mvt is faster; ``mvt-1t`` is compared with the single-threaded others too) and written to
``.benchmarks/ratios.json``. The machines are shared and noisy: quote the medians and ratios of
one run.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

# the implementations that use one thread (what "mvt-1t" is compared with)
_SINGLE_THREADED = ("cv2-1t", "scipy", "skimage")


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


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    session = getattr(config, "_benchmarksession", None)
    if session is None or not session.benchmarks:
        return
    medians: dict[str, dict[str, float]] = defaultdict(dict)
    for b in session.benchmarks:
        lib = b.extra_info.get("lib")
        if lib and b.stats is not None:
            medians[b.group][lib] = b.stats.median
    rows = []
    for group in sorted(medians):
        libs = medians[group]
        pairs = [("mvt", lib) for lib in sorted(libs) if lib != "mvt" and "mvt" in libs]
        if "mvt-1t" in libs:
            pairs += [("mvt-1t", lib) for lib in sorted(libs) if lib in _SINGLE_THREADED]
        for ours, lib in pairs:
            rows.append({"group": group, "mvt": ours, "other": lib, "mvt_median_s": libs[ours],
                         "other_median_s": libs[lib], "ratio": libs[ours] / libs[lib]})
    if not rows:
        return
    tr = terminalreporter
    tr.section("mvt / other: ratio of medians (< 1 means mvt is faster)")
    for r in rows:
        tr.write_line(f"{r['group']:<34} {r['mvt']:>6} vs {r['other']:<8} "
                      f"mvt {r['mvt_median_s'] * 1e3:9.3f} ms"
                      f"  other {r['other_median_s'] * 1e3:9.3f} ms  ratio {r['ratio']:6.2f}")
    out = Path(config.rootpath) / ".benchmarks" / "ratios.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(rows, indent=1) + "\n")
