"""Shared test set-up.

- ``backend`` fixture: runs a test once with each kernel backend that is available
  (``mvt._kernels.load(name, backend)``): the compiled ones, the vectorised ``"numpy"`` and the
  interpreted ``"python"``; with ``MVT_REQUIRE_COMPILED=1`` the compiled ones must be. Where the
  AVX2 builds run, ``"pythran"`` is those and ``"pythran-baseline"`` the others.
- hypothesis profiles: ``default`` for ``make test``, ``fuzz`` (``MVT_FUZZ_EXAMPLES``) for
  ``make fuzz``.
"""

from __future__ import annotations

import os
import sys
import warnings
from pathlib import Path

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")  # headless: figures are drawn, never shown

# The repository's own packages that tests import (benchmarks, coursework), found after every
# installed one: against an installed wheel (make test MVT_TEST_WHEEL=1) the tree's mvt/ must
# not shadow the installed mvt.
sys.path.append(str(Path(__file__).resolve().parents[1]))

# make sanitize (.ci/sanitize, docs/security.md) preloads the ASan/UBSan runtime into this
# process only: not into Chromium, Node, Jupyter or netpbm children, which inherit os.environ.
# The parameter-fuzz workers put it back from MVT_SANITIZE_PRELOAD.
if os.environ.get("MVT_SANITIZE_PRELOAD") and (
        os.environ.get("LD_PRELOAD") == os.environ["MVT_SANITIZE_PRELOAD"]):
    del os.environ["LD_PRELOAD"]

settings.register_profile("default", deadline=None, max_examples=100,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("fuzz", deadline=None,
                          max_examples=int(os.environ.get("MVT_FUZZ_EXAMPLES", "100000")),
                          suppress_health_check=list(HealthCheck))
settings.load_profile("fuzz" if os.environ.get("MVT_FUZZ_EXAMPLES") else "default")


def pytest_configure(config):
    config.addinivalue_line("markers", "fuzz: long fuzz runs (make fuzz)")


def _backends() -> list[str]:
    with warnings.catch_warnings():
        # nothing compiled (and no MVT_BACKEND): the session runs on numpy, as the warning says
        # (tests/test_backends_numpy.py tests the warning itself)
        warnings.simplefilter("ignore", UserWarning)
        from mvt._kernels import SIMD, _compiled

    names = ["numpy", "python"]
    if _compiled("_pnm") is not None or os.environ.get("MVT_REQUIRE_COMPILED") == "1":
        names.insert(0, "pythran")
        # "pythran" is the widest build the processor runs: test the narrower ones too
        if SIMD == "avx512":
            names.insert(1, "pythran-avx2")
        if SIMD in ("avx2", "avx512"):
            names.insert(-2, "pythran-baseline")
    return names


@pytest.fixture(params=_backends(), scope="session")  # a name, safe to share with @given
def backend(request) -> str:
    """The name of a kernel backend: every test that takes it runs on each one."""
    return request.param


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


# --- mvt.dask (issue 25): one two-process LocalCluster for the whole session -------------------
@pytest.fixture(scope="session")
def dask_client():
    """A ``distributed.Client`` on two worker processes with one thread each (the dask tests).

    Created once per session; it is the default scheduler while it lives. The dashboard gets a
    free port: several sessions share this machine.
    """
    pytest.importorskip("dask")
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", memory_limit="2GiB")
    client = distributed.Client(cluster, set_as_default=True)
    yield client
    client.close()
    cluster.close()


@pytest.fixture
def dask_threads():
    """Dask's threaded scheduler for one test (the wide chunking matrices: a task costs ~10 ms
    on a busy distributed cluster here, a thread ~0.1 ms), even while dask_client lives."""
    dask = pytest.importorskip("dask")
    with dask.config.set(scheduler="threads"):
        yield


def pytest_collection_modifyitems(config, items):
    # The tests that drive Chromium first, the site's and then tests/browser: Playwright's sync
    # API refuses to start while another Playwright is open in this thread, or once a test has
    # left an asyncio loop running in it, as the later notebook, grading and Dask tests may.
    items.sort(key=lambda item: 0 if item.path.name == "test_docs.py"
               else 1 if "browser" in item.path.parts else 2)



# --- CI's time shares (DEVELOPERS.md: the test suite <= 10 min, docs, coursework and Dask <= 6
# each): the time of each part, summed over its tests' set-up, call and tear-down.
_SHARES = {"docs": ("test_docs.py",), "coursework": ("test_coursework.py",),
           "dask": ("test_dask_",), "browser": ("browser", "test_widgets.py"),
           "notebooks": ("test_notebooks.py",)}
_share_s: dict[str, float] = {}


def _share(nodeid: str) -> str:
    parts = nodeid.split("::", 1)[0].split("/")
    for share, marks in _SHARES.items():
        if any(p.startswith(m) for p in parts for m in marks):
            return share
    return "library"


def pytest_runtest_logreport(report):
    share = _share(report.nodeid)
    _share_s[share] = _share_s.get(share, 0.0) + report.duration


def pytest_terminal_summary(terminalreporter):
    if _share_s:
        terminalreporter.write_line(
            "time by part: " + ", ".join(f"{k} {v:.0f} s" for k, v in sorted(_share_s.items())))
