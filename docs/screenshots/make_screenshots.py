"""Regenerate the widget screenshots in this folder (python docs/screenshots/make_screenshots.py).

Each widget is built in Python exactly as a notebook would (its state: image, readout, profile,
overlays), then rendered by its own JavaScript in headless Chromium with the fake model of
tests/browser/test_widgets_js.py, and photographed. The camera shows Chromium's fake device.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

import mvt  # noqa: E402
from mvt.widgets import CameraWidget, IDisp, IRoi, TrainSegWidget  # noqa: E402
from tests.browser.conftest import ARGS, CHROMIUM  # noqa: E402
from tests.browser.test_widgets_js import mount  # noqa: E402


def state_of(widget):
    state = {}
    binary = []
    for key, value in widget.get_state().items():
        if key.startswith("_model") or key.startswith("_view") or key in ("_esm", "_css",
                                                                         "layout", "tabbable",
                                                                         "tooltip", "_dom_classes"):
            continue
        if isinstance(value, (bytes, memoryview)):
            state[key] = bytes(value)
            binary.append(key)
        else:
            state[key] = value
    return state, binary


def shoot(page, widget, name, before=None):
    state, binary = state_of(widget)
    cls = next(c for c in type(widget).__mro__ if isinstance(c.__dict__.get("_esm"), str))
    mount(page, cls, state, binary)
    page.wait_for_timeout(400)
    if before:
        before(page)
    page.locator(".mvt-widget").first.screenshot(path=str(HERE / name))
    print("wrote", name)


def main():
    from playwright.sync_api import sync_playwright

    lena = mvt.loadpgm(mvt.data.path("camera.pgm"))
    view = IDisp(lena, title="idisp(lena): readout, zoom, unzoom, line", width=420)
    view.click(300, 180)
    view.line(0, 300, 511, 300)
    with view.overlay():
        mvt.markfeatures(np.array([[120, 90], [300, 160], [420, 380]]), 0, "sy")
        mvt.houghoverlay([[300, 0]], "r")

    zoomed = IDisp(lena, title="idisp after zoom", width=420)
    zoomed.zoom(200, 150, 330, 260)
    zoomed.click(250, 200)

    roi = IRoi(lena, title="iroi(lena): a rubber band", width=420)
    roi.select([[150, 200], [260, 330]])

    scene = mvt.loadppm(mvt.data.path("chelsea.ppm")).astype(float)
    yy, xx = np.mgrid[:scene.shape[0], :scene.shape[1]]
    for cx, cy, shade in [(60, 60, 1.0), (390, 70, 0.55), (80, 240, 0.75), (380, 250, 0.9)]:
        scene[(xx - cx) ** 2 + (yy - cy) ** 2 <= 22 ** 2] = np.array([235, 205, 30]) * shade
    scene = scene.astype(np.uint8)
    trainer = TrainSegWidget(scene, title="trainseg(scene)", width=420)
    for x, y in [(60, 60), (390, 70), (80, 240), (380, 250)]:
        trainer.add(x, y)

    with sync_playwright() as pw, tempfile.TemporaryDirectory() as profile:
        ctx = pw.chromium.launch_persistent_context(
            profile, executable_path=str(CHROMIUM), headless=True, args=ARGS,
            viewport={"width": 1100, "height": 900}, device_scale_factor=1)
        page = ctx.new_page()
        shoot(page, view, "idisp.png")
        shoot(page, zoomed, "idisp-zoom.png")
        shoot(page, roi, "iroi.png")
        shoot(page, trainer, "trainseg.png")
        cam = CameraWidget()
        shoot(page, cam, "camera.png", before=lambda p: (
            p.wait_for_function("() => window.model.get('ready')", timeout=15000),
            p.wait_for_timeout(800), p.click("button.mvt-grab"), p.wait_for_timeout(300)))
        ctx.close()


if __name__ == "__main__":
    main()
