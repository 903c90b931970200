"""End to end in Notebook 7 and Voila: the same private server as the Lab tests (conftest.py's
``lab``) serves Notebook 7 at ``/notebooks/...`` and Voila at ``/voila/render/...``. A notebook
showing ``mvt.idisp`` on a known image runs in a fresh kernel, Chromium clicks a known pixel and
the readout ``(x, y) = value`` is read from the page (and, in Notebook 7, from the kernel)."""

from __future__ import annotations

import os

import pytest
from _kernel import OPEN_AND_RUN, kernel_until

nbformat = pytest.importorskip("nbformat")
pytest.importorskip("anywidget")

# a 48 x 64 ramp: pixel (x, y) is (5 y + 3 x) mod 256; width=512 gives 8 CSS px per pixel
SETUP = ("import numpy as np, mvt\n"
         "im = ((np.arange(48)[:, None] * 5 + np.arange(64)[None, :] * 3) % 256)"
         ".astype(np.uint8)")
SHOW = "w = mvt.idisp(im, width=512)\nw"
CANVAS = ".mvt-idisp .mvt-canvas"
READOUT = ".mvt-idisp .mvt-readout"


def _need(module):
    """Skip (or, with CI=true, fail) when a front end is not installed."""
    try:
        __import__(module)
    except ImportError:
        msg = f"this test needs the {module} package (pip install {module}, or mvt[dev])"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(msg + " (CI=true: it must run)")
        pytest.skip(msg)


def write_notebook(lab, name, cells):
    """A fresh kernel, and notebook ``name`` with ``cells`` in the server's root folder."""
    lab.delete_sessions()
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nbformat.write(nb, lab.root / name)


def drawn(page, selector, timeout=90000):
    """The bounding box of a widget's canvas once its image is drawn."""
    page.wait_for_function(
        """(sel) => { const c = document.querySelector(sel);
           return c && c.getBoundingClientRect().width > 0 && c.width > 1; }""",
        arg=selector, timeout=timeout)
    page.locator(selector).first.scroll_into_view_if_needed()
    return page.locator(selector).first.bounding_box()


def click_pixel(page, box, x, y, dx=0.5, dy=0.5):
    """Click inside pixel (x, y) at the fraction (dx, dy) of it (8 CSS px per pixel)."""
    scale = box["width"] / 64
    assert abs(scale - 8) < 0.01, box
    page.mouse.click(box["x"] + (x + dx) * scale, box["y"] + (y + dy) * scale)


def readout_is(page, text, timeout=20000):
    page.wait_for_function("([sel, t]) => { const r = document.querySelector(sel);"
                           " return r && r.textContent === t; }",
                           arg=[READOUT, text], timeout=timeout)


def own_errors(page):
    """Collect the page's JavaScript errors, except Notebook 7's own bundle's (it throws
    "Cannot read properties of undefined (reading 'schema')" on a notebook holding only
    ``1 + 1``, too)."""
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(e.stack or str(e)))
    return lambda: [e for e in errors
                    if "/static/notebook/" not in (e.splitlines()[1:2] or [""])[0]]


def test_idisp_readout_in_notebook7(page, lab):
    _need("notebook")
    errors = own_errors(page)
    write_notebook(lab, "nb7.ipynb", [SETUP, SHOW])
    page.goto(f"{lab.url}/notebooks/nb7.ipynb?token={lab.token}")
    page.evaluate(OPEN_AND_RUN, "nb7.ipynb")
    box = drawn(page, CANVAS)
    # near the bottom-right corner of pixel (37, 21): floor, not round, picks (37, 21)
    click_pixel(page, box, 37, 21, 0.95, 0.05)
    value = (21 * 5 + 37 * 3) % 256
    readout_is(page, f"(37, 21) = {value}")
    kernel_until(page, "print(w.xy, w.value, w.readout)", f"(37, 21) {value} (37, 21) = {value}")
    click_pixel(page, box, 0, 47)  # the bottom-left pixel
    readout_is(page, f"(0, 47) = {47 * 5 % 256}")
    kernel_until(page, "print(w.xy)", "(0, 47)")
    assert errors() == []


def test_idisp_readout_in_voila(page, lab):
    _need("voila")
    errors = own_errors(page)
    # Voila shows outputs only, so a Label that the kernel fills from the widget's state shows
    # on the page what the kernel received.
    write_notebook(lab, "voila.ipynb", [
        SETUP, "import ipywidgets\nseen = ipywidgets.Label('none')\n"
        "w = mvt.idisp(im, width=512)\n"
        "w.observe(lambda _: setattr(seen, 'value', f'kernel: {w.xy} {w.value}'), 'readout')\n"
        "ipywidgets.VBox([w, seen])"])
    page.goto(f"{lab.url}/voila/render/voila.ipynb?token={lab.token}")
    box = drawn(page, CANVAS)
    click_pixel(page, box, 50, 3, 0.05, 0.95)
    value = (3 * 5 + 50 * 3) % 256
    readout_is(page, f"(50, 3) = {value}")
    page.get_by_text(f"kernel: (50, 3) {value}", exact=True).wait_for(timeout=20000)
    click_pixel(page, box, 63, 0)  # the top-right pixel
    readout_is(page, f"(63, 0) = {63 * 3}")
    page.get_by_text(f"kernel: (63, 0) {63 * 3}", exact=True).wait_for(timeout=20000)
    assert errors() == []
