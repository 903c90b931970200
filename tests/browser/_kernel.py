"""Running code in the notebook's kernel from the page (JupyterLab and Notebook 7 alike: both
expose the app and the test puts the notebook panel in ``window.mvtPanel``)."""

from __future__ import annotations

import time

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
