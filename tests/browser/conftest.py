"""Fixtures for the browser tests: Debian's headless Chromium through Playwright, and a private
JupyterLab on 127.0.0.1.

- Chromium and Playwright come through ``tests/_chromium.py``: without them the tests skip with a
  message, unless ``CI=true``, where they fail (CI installs Chromium, ``.ci/run``).
- Nothing leaves the machine: host names other than 127.0.0.1/localhost do not resolve in the
  browser, and every request to another origin is aborted.
- The same server serves Notebook 7 (``/notebooks/...``) and Voila (``/voila/render/...``) when
  the packages ``notebook`` and ``voila`` are installed; Notebook 7's app is exposed as
  ``window.jupyterapp`` like Lab's.
- One JupyterLab per test session (random free port, random token, a temporary root folder),
  stopped by its PID; every end-to-end test gets a fresh kernel.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest

from tests import _chromium

WHO = "browser tests"
ARGS = [*_chromium.ARGS, "--use-fake-device-for-media-stream", "--use-fake-ui-for-media-stream",
        _chromium.offline("127.0.0.1", "localhost")]
LOCAL = ("http://127.0.0.1", "https://127.0.0.1", "http://localhost", "https://localhost",
         "data:", "blob:", "ws://127.0.0.1", "ws://localhost")


def pytest_collection_modifyitems(config, items):
    here = Path(__file__).parent
    for item in items:
        if Path(str(item.fspath)).parent == here:
            item.add_marker(pytest.mark.browser)


@pytest.fixture(scope="session")
def browser_context():
    """A persistent Chromium context in a temporary profile, offline except for 127.0.0.1."""
    with _chromium.persistent_context(WHO, "mvt-chromium-", ARGS,
                                      viewport={"width": 1280, "height": 1000}) as context:
        context.route("**/*", lambda route: route.continue_()
                      if route.request.url.startswith(LOCAL) else route.abort())
        yield context


@pytest.fixture
def page(browser_context):
    p = browser_context.new_page()
    errors: list[str] = []
    p.on("pageerror", lambda e: errors.append(str(e)))
    p.js_errors = errors
    yield p
    p.close()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Lab:
    """A running JupyterLab: its URL, token and root folder, and helpers to talk to it."""

    def __init__(self, root: Path, port: int, token: str, proc: subprocess.Popen):
        self.root, self.port, self.token, self.proc = root, port, token, proc
        self.url = f"http://127.0.0.1:{port}"

    def api(self, path: str, method: str = "GET") -> object:
        req = urllib.request.Request(f"{self.url}{path}", method=method,
                                     headers={"Authorization": f"token {self.token}"})
        with urllib.request.urlopen(req, timeout=10) as r:
            body = r.read()
        return json.loads(body) if body else None

    def delete_sessions(self) -> None:
        for s in self.api("/api/sessions"):
            self.api(f"/api/sessions/{s['id']}", "DELETE")


@pytest.fixture(scope="session")
def lab():
    """JupyterLab on 127.0.0.1 (random port and token), stopped by PID at the end."""
    _chromium.need_browser(WHO)
    root = Path(tempfile.mkdtemp(prefix="mvt-lab-"))
    port, token = _free_port(), secrets.token_hex(16)
    env = dict(os.environ, JUPYTER_CONFIG_DIR=str(root / ".config"),
               JUPYTER_RUNTIME_DIR=str(root / ".runtime"), MPLBACKEND="Agg",
               JUPYTERLAB_WORKSPACES_DIR=str(root / ".workspaces"))
    cmd = [sys.executable, "-m", "jupyter", "lab", "--allow-root", "--no-browser",
           "--ip=127.0.0.1", f"--port={port}", f"--IdentityProvider.token={token}",
           f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True",
           "--JupyterNotebookApp.expose_app_in_browser=True",
           "--ServerApp.port_retries=0", "--LabApp.news_url=", "--LabApp.check_for_updates_class="
           "jupyterlab.NeverCheckForUpdate"]
    log = open(root / "lab.log", "wb")  # noqa: SIM115
    proc = subprocess.Popen(cmd, cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    server = Lab(root, port, token, proc)
    try:
        deadline = time.monotonic() + 120
        while True:
            if proc.poll() is not None:
                pytest.fail(f"jupyter lab exited: {(root / 'lab.log').read_text()[-2000:]}")
            try:
                server.api("/api/status")
                break
            except OSError:
                if time.monotonic() > deadline:
                    pytest.fail("jupyter lab did not answer in 120 s")
                time.sleep(0.5)
        yield server
    finally:
        os.killpg(proc.pid, signal.SIGTERM)  # the server and its kernels (its own session)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        log.close()
        shutil.rmtree(root, ignore_errors=True)
