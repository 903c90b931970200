"""The sanitizer build is live (issue 26): under ``make sanitize`` a kernel called with
arguments no wrapper would pass must be caught by AddressSanitizer. Skipped elsewhere.

This is what makes "zero reports" mean something: if the runtime were not preloaded, or the
kernels were built without ``-Dsanitize``, this test fails.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

PRELOAD = os.environ.get("MVT_SANITIZE_PRELOAD")

pytestmark = pytest.mark.skipif(not PRELOAD, reason="only under make sanitize (.ci/sanitize)")

# _mono.mono loops over its output's shape and reads three input values per output pixel: an
# output larger than the input makes it read past the input's end (the wrapper never does so).
OVERRUN = """
import numpy as np
from mvt._kernels import load
load("_mono", "pythran-baseline").mono(np.ones((2, 3)), 0.2, 0.3, 0.5, np.zeros((64, 64)))
print("not caught")
"""


def test_asan_catches_a_kernel_reading_past_its_input():
    env = dict(os.environ, LD_PRELOAD=PRELOAD)
    out = subprocess.run([sys.executable, "-c", OVERRUN], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode != 0 and "not caught" not in out.stdout
    assert "AddressSanitizer: heap-buffer-overflow" in out.stderr
    assert "_mono" in out.stderr


def test_the_pytest_process_runs_the_sanitized_kernels():
    from mvt._kernels import load

    path = load("_mono").__file__
    with open("/proc/self/maps") as f:
        maps = f.read()
    assert "libasan" in maps or "libclang_rt.asan" in maps
    assert "LD_PRELOAD" not in os.environ            # children do not inherit it (conftest)
    with open(path, "rb") as f:
        assert b"__asan_report" in f.read()
