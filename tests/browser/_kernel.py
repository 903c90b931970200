"""Running code in the notebook's kernel from the page (JupyterLab and Notebook 7 alike: both
expose the app and the test puts the notebook panel in ``window.mvtPanel``)."""

from __future__ import annotations

import time

# Open notebook `path` (already in the server's root and its tree), wait for its kernel, put its
# panel in window.mvtPanel and run every cell.
OPEN_AND_RUN = """async (path) => {
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  let app = null;
  for (let i = 0; i < 1800 && !(app = window.jupyterapp); i++) await sleep(100);
  if (!app) throw new Error("window.jupyterapp missing: is expose_app_in_browser set?");
  await app.started; await app.restored;
  let panel = null;
  for (let i = 0; i < 1800 && !panel; i++) {
    for (const w of app.shell.widgets("main")) if (w.context && w.context.path === path) panel = w;
    if (!panel) await sleep(100);
  }
  if (!panel) throw new Error("no notebook panel for " + path);
  await panel.context.ready;
  await panel.sessionContext.ready;
  let kernel = null;
  for (let i = 0; i < 1800 && !(kernel = panel.sessionContext.session?.kernel); i++) {
    await sleep(100);
  }
  await kernel.info;
  app.shell.activateById(panel.id);
  window.mvtPanel = panel;
  await app.commands.execute("notebook:run-all-cells");
}"""

EXECUTE = """async (code) => {
  const kernel = window.mvtPanel.sessionContext.session.kernel;
  const future = kernel.requestExecute({ code, store_history: false });
  let out = "", err = "";
  future.onIOPub = (m) => {
    if (m.header.msg_type === "stream") out += m.content.text;
    if (m.header.msg_type === "error") err += m.content.ename + ": " + m.content.evalue;
  };
  await future.done;
  return [out, err];
}"""


def kernel(page, code):
    out, err = page.evaluate(EXECUTE, code)
    assert not err, err
    return out.strip()


def kernel_until(page, code, expected, timeout=60.0):
    """Ask the kernel until ``code`` prints ``expected`` (widget messages are asynchronous)."""
    deadline = time.monotonic() + timeout
    while True:
        got = kernel(page, code)
        if got == expected or time.monotonic() > deadline:
            assert got == expected
            return
        time.sleep(0.2)
