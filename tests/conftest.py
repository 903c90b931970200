"""Shared test set-up.

- ``backend`` fixture: runs a test once with each kernel backend that is available
  (``mvt._kernels.load(name, backend)``); with ``MVT_REQUIRE_COMPILED=1`` the compiled ones must
  be. Where the AVX2 builds run, ``"pythran"`` is those and ``"pythran-baseline"`` the others.
- hypothesis profiles: ``default`` for ``make test``, ``fuzz`` (``MVT_FUZZ_EXAMPLES``) for
  ``make fuzz``.
"""

from __future__ import annotations

import os

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")  # headless: figures are drawn, never shown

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
    from mvt._kernels import SIMD, _compiled

    names = ["python"]
    if _compiled("_pnm") is not None or os.environ.get("MVT_REQUIRE_COMPILED") == "1":
        names.insert(0, "pythran")
        # "pythran" is the widest build the processor runs: test the narrower ones too
        if SIMD == "avx512":
            names.insert(1, "pythran-avx2")
        if SIMD in ("avx2", "avx512"):
            names.insert(-1, "pythran-baseline")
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
