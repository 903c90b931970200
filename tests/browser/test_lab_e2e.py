"""End to end in JupyterLab: a notebook runs in a fresh kernel, Chromium clicks the widgets, and
the kernel is asked what it received."""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

import pytest
from _kernel import OPEN_AND_RUN, kernel, kernel_until

nbformat = pytest.importorskip("nbformat")
pytest.importorskip("anywidget")

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


def run_notebook(page, lab, name, cells=None, source=None):
    """Write (or copy) notebook ``name`` into the server's root, open it in Lab with a fresh
    kernel and run every cell."""
    lab.delete_sessions()
    if source is not None:
        shutil.copy(source, lab.root / name)
    else:
        nb = nbformat.v4.new_notebook()
        nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nbformat.write(nb, lab.root / name)
    page.goto(f"{lab.url}/lab/tree/{name}?reset&token={lab.token}")
    page.evaluate(OPEN_AND_RUN, name)


def shown(page, selector):
    """The bounding box of a widget's canvas once it is drawn with its image."""
    page.wait_for_function(
        """(sel) => { const c = document.querySelector(sel);
           return c && c.getBoundingClientRect().width > 0 && c.width > 1; }""",
        arg=selector, timeout=120000)
    page.locator(selector).first.scroll_into_view_if_needed()
    return page.locator(selector).first.bounding_box()


SETUP = ("import numpy as np, mvt\n"
         "im = ((np.arange(48)[:, None] * 5 + np.arange(64)[None, :] * 3) % 256)"
         ".astype(np.uint8)")


def test_idisp_readout_zoom_unzoom(page, lab):
    run_notebook(page, lab, "idisp.ipynb", [SETUP, "w = mvt.idisp(im, width=512)\nw"])
    box = shown(page, ".mvt-idisp .mvt-canvas")  # 8 CSS px per pixel
    page.mouse.click(box["x"] + 37 * 8 + 7.6, box["y"] + 21 * 8 + 0.4)
    value = (21 * 5 + 37 * 3) % 256
    page.wait_for_function("(t) => document.querySelector('.mvt-idisp .mvt-readout')"
                           ".textContent === t", arg=f"(37, 21) = {value}", timeout=20000)
    kernel_until(page, "print(w.xy, w.value)", f"(37, 21) {value}")
    page.click(".mvt-idisp button.mvt-zoom")
    page.mouse.move(box["x"] + 10 * 8 + 4, box["y"] + 5 * 8 + 4)
    page.mouse.down()
    page.mouse.move(box["x"] + 20 * 8, box["y"] + 12 * 8, steps=5)
    page.mouse.move(box["x"] + 25 * 8 + 4, box["y"] + 20 * 8 + 4, steps=5)
    page.mouse.up()
    kernel_until(page, "print(w.view)", "[10, 5, 25, 20]")
    zoomed = shown(page, ".mvt-idisp .mvt-canvas")  # 16 x 16 pixels now fill 384 CSS px
    step = zoomed["width"] / 16
    page.mouse.click(zoomed["x"] + 3 * step + step - 0.5, zoomed["y"] + 2 * step + 0.5)
    kernel_until(page, "print(w.xy)", "(13, 7)")
    page.click(".mvt-idisp button.mvt-unzoom")
    kernel_until(page, "print(w.view)", "[0, 0, 63, 47]")


def test_idisp_line_profile(page, lab):
    run_notebook(page, lab, "line.ipynb", [SETUP, "w = mvt.idisp(im, width=512)\nw"])
    box = shown(page, ".mvt-idisp .mvt-canvas")
    page.click(".mvt-idisp button.mvt-line")
    page.mouse.click(box["x"] + 2 * 8 + 4, box["y"] + 30 * 8 + 4)
    page.mouse.click(box["x"] + 60 * 8 + 4, box["y"] + 30 * 8 + 4)
    kernel_until(page, "print(w.profile.values.tolist() == im[30, 2:61].tolist())", "True")
    page.wait_for_selector(".mvt-idisp .mvt-profile-line", timeout=20000)
    points = page.locator(".mvt-idisp .mvt-profile-line").get_attribute("points").split()
    assert len(points) == 59


def test_iroi_corners_reach_the_kernel(page, lab):
    run_notebook(page, lab, "roi.ipynb", [SETUP, "r = mvt.iroi(im, width=512)\nr"])
    box = shown(page, ".mvt-iroi .mvt-canvas")
    page.mouse.move(box["x"] + 40 * 8 + 7, box["y"] + 30 * 8 + 7)  # from pixel (40, 30) ...
    page.mouse.down()
    page.mouse.move(box["x"] + 20 * 8, box["y"] + 20 * 8, steps=5)
    page.mouse.move(box["x"] + 12 * 8 + 1, box["y"] + 9 * 8 + 1, steps=5)  # ... to (12, 9)
    page.mouse.up()
    kernel_until(page, "print(r.result.corners.tolist(), r.result.subimage.shape)",
                 "[[9, 12], [30, 40]] (22, 29)")
    kernel_until(page, "print(np.array_equal(r.result.subimage, im[9:31, 12:41]))", "True")


def test_trainseg_clicks_train_the_map(page, lab):
    cells = [
        "import numpy as np, mvt\n"
        "rgb = np.zeros((40, 60, 3), np.uint8); rgb[...] = (40, 90, 160)\n"
        "rgb[10:20, 10:20] = (230, 210, 20); rgb[25:35, 40:50] = (200, 180, 40)",
        "w = mvt.trainseg(rgb, width=480)\nw" if _trainseg_takes_width()
        else "w = mvt.trainseg(rgb)\nw",
    ]
    run_notebook(page, lab, "trainseg.ipynb", cells)
    box = shown(page, ".mvt-trainseg .mvt-pane-image .mvt-canvas")
    s = box["width"] / 60
    for x, y in [(12, 15), (45, 30)]:
        page.mouse.click(box["x"] + (x + 0.5) * s, box["y"] + (y + 0.5) * s)
        time.sleep(0.3)
    kernel_until(page, "print(w.pixels)", "[[12, 15], [45, 30]]")
    kernel_until(page, "print(np.array_equal(w.map, mvt.trainseg(rgb, np.array(w.pixels))),"
                       " int(np.count_nonzero(w.map)))", "True 2")
    page.click(".mvt-trainseg button.mvt-finish")
    kernel_until(page, "print(w.done)", "True")
    seg = "print(int(mvt.colorseg(rgb, w.map)[10:20, 10:20].min()))"
    kernel_until(page, seg, "1")


def _trainseg_takes_width():
    import inspect

    import mvt

    try:
        return "width" in inspect.signature(mvt.trainseg).parameters
    except AttributeError:
        return False


def test_camera_frame_reaches_the_kernel(page, lab):
    run_notebook(page, lab, "camera.ipynb", [
        "import numpy as np\nfrom mvt.widgets import CameraWidget\ncam = CameraWidget()\ncam"])
    page.wait_for_selector(".mvt-camera button.mvt-grab", timeout=60000)
    kernel_until(page, "print(cam.ready, repr(cam.error))", "True ''", timeout=30)
    page.click(".mvt-camera button.mvt-grab")
    kernel_until(page, "print(cam.frame is not None and cam.frame.shape, "
                       "cam.frame is not None and cam.frame.dtype)",
                 "(240, 320, 3) uint8")
    assert float(kernel(page, "print(cam.frame.std())")) > 5  # a test card, not a constant


def test_interactive_notebook_in_lab(page, lab):
    path = NOTEBOOKS / "09-interactive.ipynb"
    if not path.exists():
        pytest.fail("notebooks/09-interactive.ipynb is missing")
    run_notebook(page, lab, "09-interactive.ipynb", source=path)
    shown(page, ".mvt-idisp .mvt-canvas")
    try:
        page.wait_for_function("() => window.mvtPanel.content.widgets.every("
                               "(c) => c.model.type !== 'code' || c.model.executionCount !== null)",
                               timeout=240000)
    except Exception:
        state = page.evaluate("() => window.mvtPanel.content.widgets.map((c, i) => [i,"
                              " c.model.type, c.model.executionCount,"
                              " c.model.sharedModel.getSource().slice(0, 40)])")
        pytest.fail(f"the notebook did not finish: {state}")
    errors = page.evaluate("""() => window.mvtPanel.content.widgets.flatMap((c) =>
        c.model.type === 'code' ? c.model.outputs.toJSON().filter((o) => o.output_type ===
        'error').map((o) => o.ename + ': ' + o.evalue) : [])""")
    assert errors == []
    for cls in ("mvt-idisp", "mvt-iroi", "mvt-trainseg", "mvt-camera"):
        assert page.locator(f".{cls}").count() >= 1, cls
    box = shown(page, ".mvt-idisp .mvt-canvas")  # measured once every output is in place
    # click the middle of the first image: the readout is the kernel's own value there
    page.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    # (the notebook itself clicked (100, 50) from code; wait for the readout of this click)
    page.wait_for_function("() => { const t = document.querySelector('.mvt-idisp .mvt-readout')"
                           ".textContent; return /^\\(\\d+, \\d+\\) = /.test(t) &&"
                           " !t.startsWith('(100, 50)'); }", timeout=20000)
    text = page.locator(".mvt-idisp .mvt-readout").first.inner_text()
    # the notebook's first widget is `view = mvt.idisp(lena)`
    expected = kernel(page, "from mvt.display.show import _readout\n"
                            "print(_readout(view.image, *view.xy))")
    assert text == expected
    x, y = json.loads(kernel(page, "import json; print(json.dumps(list(view.xy)))"))
    assert abs(x - 256) <= 1 and abs(y - 256) <= 1
