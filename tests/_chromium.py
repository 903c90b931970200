"""Debian's headless Chromium through Playwright, for the browser tests of ``tests/browser`` and
``tests/test_docs.py``.

Without the browser (``/usr/bin/chromium``, or another named by ``MVT_CHROMIUM``, as the GitHub
workflow's Chrome) or Playwright the tests skip with a message, unless ``CI=true``, where they
fail: CI installs Chromium (``.ci/run``).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

import pytest

CHROMIUM = Path(os.environ.get("MVT_CHROMIUM", "/usr/bin/chromium"))
CI = os.environ.get("CI", "").lower() == "true"

# no background traffic, and no name resolves except the hosts the caller keeps (``offline``)
ARGS = [
    "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-dev-shm-usage",
]


def offline(*hosts: str) -> str:
    """The switch that makes every host name but ``hosts`` fail to resolve."""
    return "--host-resolver-rules=MAP * ~NOTFOUND" + "".join(f", EXCLUDE {h}" for h in hosts)


def need_browser(who: str) -> None:
    """Skip (fail on CI) the test of ``who`` when Chromium or Playwright is missing."""
    missing = []
    if not CHROMIUM.exists():
        missing.append(f"{CHROMIUM} (apt-get install chromium)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("playwright (pip install playwright)")
    if missing:
        msg = f"{who} need " + " and ".join(missing)
        if CI:
            pytest.fail(msg + " (CI=true: they must run)")
        pytest.skip(msg)


@contextlib.contextmanager
def persistent_context(who: str, prefix: str, args: list[str], **options):
    """A persistent Chromium context in a fresh temporary profile, removed afterwards."""
    need_browser(who)
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix=prefix)
    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            profile, executable_path=str(CHROMIUM), headless=True, args=args, **options)
        try:
            yield context
        finally:
            context.close()
            shutil.rmtree(profile, ignore_errors=True)
