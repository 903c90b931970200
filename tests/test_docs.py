"""The documentation site: built with warnings as errors, complete, and working in a browser.

The site is built once per session by ``docs/_tools/build.py`` (what ``make docs`` runs) into
``docs/_build/html``; ``MVT_DOCS_SITE=DIR`` tests an already built site instead. The browser
tests open it in Debian's headless Chromium through Playwright, from ``file://`` and from
``python -m http.server`` on 127.0.0.1, with every other request aborted and counted as a
failure. Without Chromium or Playwright they skip, unless ``CI=true``.
"""

from __future__ import annotations

import html.parser
import io
import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import mvt
import mvt.data
from tests import _chromium

pytest.importorskip("sphinx")
pytest.importorskip("myst_nb")
pytest.importorskip("numpydoc")
pytest.importorskip("pydata_sphinx_theme")

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
RUNTIME = {"BACKEND", "SIMD", "get_num_threads", "set_num_threads"}


@pytest.fixture(scope="session")
def site() -> Path:
    """The built site's folder (built here unless MVT_DOCS_SITE names one)."""
    given = os.environ.get("MVT_DOCS_SITE")
    if given:
        return Path(given)
    out = DOCS / "_build" / "html"
    env = dict(os.environ)
    # the notebooks' kernels and the validation run must import the mvt under test
    env["PYTHONPATH"] = os.pathsep.join(
        [str(Path(mvt.__file__).resolve().parents[1]), env.get("PYTHONPATH", "")]).rstrip(
        os.pathsep)
    proc = subprocess.run([sys.executable, str(DOCS / "_tools" / "build.py"), "--out",
                           str(out)], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=1800)
    if proc.returncode:
        pytest.fail(f"the docs build failed (exit {proc.returncode}):\n"
                    f"{proc.stdout[-4000:]}\n{proc.stderr[-8000:]}")
    assert "WARNING:" not in proc.stderr, proc.stderr[-8000:]  # (a kernel logs "WARNING |")
    return out


# ----------------------------------------------------------------------------------------------
# the pages


def test_build_writes_the_site(site):
    for page in ("index.html", "search.html", "searchindex.js", "reference/index.html",
                 "validation/index.html", "performance.html", "matlab.html",
                 "differences.html", "install.html", "guides/index.html"):
        assert (site / page).is_file(), page
    assert len(list((site / "guides").glob("[0-9][0-9]-*.html"))) == len(
        list((ROOT / "notebooks").glob("*.ipynb")))


def test_every_public_name_has_a_reference_page(site):
    pages = {p.stem for p in (site / "reference" / "api").glob("*.html")}
    top = {p.removeprefix("mvt.") for p in pages if p.count(".") == 1}
    assert top == set(mvt.__all__)
    assert {f"mvt.data.{n}" for n in mvt.data.__all__} <= pages
    for chapter in ("cameras", "features", "hough", "io", "display"):
        assert (site / "reference" / f"{chapter}.html").is_file()


def test_the_search_index_knows_every_function(site):
    text = (site / "searchindex.js").read_text()
    for name in ("iblobs", "ihough", "kgauss", "colorseg", "yuvread"):
        assert f'"mvt.{name}"' in text, name


def test_no_page_loads_anything_from_another_site(site):
    # scripts, styles, images and fonts only from the site itself
    for page in site.rglob("*.html"):
        parser = _Links()
        parser.feed(page.read_text(encoding="utf-8"))
        external = [u for tag, attr, u in parser.links
                    if attr == "src" or tag == "link" and "stylesheet" in parser.rel.get(u, "")
                    if urllib.parse.urlsplit(u).scheme in ("http", "https")
                    or u.startswith("//")]
        assert not external, (page, external)


class _Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[tuple[str, str, str]] = []
        self.ids: set[str] = set()
        self.rel: dict[str, str] = {}

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for attr in ("href", "src"):
            if a.get(attr) and tag in ("a", "link", "script", "img", "iframe"):
                self.links.append((tag, attr, a[attr]))
                if tag == "link":
                    self.rel[a[attr]] = a.get("rel") or ""


def test_every_internal_link_and_anchor_resolves(site):
    parsed: dict[Path, _Links] = {}

    def parse(path: Path) -> _Links:
        if path not in parsed:
            p = _Links()
            p.feed(path.read_text(encoding="utf-8", errors="replace"))
            parsed[path] = p
        return parsed[path]

    broken = []
    checked = 0
    for page in sorted(site.rglob("*.html")):
        if "_static" in page.parts:
            continue
        for _tag, _attr, url in parse(page).links:
            parts = urllib.parse.urlsplit(url)
            if parts.scheme or url.startswith("//"):
                continue  # external (links only: the test above keeps resources local)
            target = page if not parts.path else (page.parent / urllib.parse.unquote(
                parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            checked += 1
            if not target.exists():
                broken.append(f"{page.relative_to(site)}: {url} (no file)")
            elif parts.fragment and target.suffix == ".html" and \
                    urllib.parse.unquote(parts.fragment) not in parse(target).ids:
                broken.append(f"{page.relative_to(site)}: {url} (no anchor)")
    assert checked > 1000
    assert not broken, "\n".join(broken[:50])


# ----------------------------------------------------------------------------------------------
# in the browser

ARGS = [*_chromium.ARGS, "--allow-file-access-from-files", _chromium.offline("127.0.0.1")]


@pytest.fixture(scope="session")
def server(site):
    """``python -m http.server`` serving the site on 127.0.0.1, stopped by its PID."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen([sys.executable, "-m", "http.server", str(port), "--bind",
                             "127.0.0.1", "--directory", str(site)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                urllib.request.urlopen(url, timeout=2).close()
                break
            except OSError:
                if time.monotonic() > deadline or proc.poll() is not None:
                    pytest.fail("python -m http.server did not answer")
                time.sleep(0.2)
        yield url
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=10)


# one module's Playwright at a time: the sync API will not start a second one in this thread
# while tests/browser's is open, so this one closes when the module's tests are done (they run
# first, tests/conftest.py)
@pytest.fixture(scope="module")
def browser():
    with _chromium.persistent_context("the docs browser tests", "mvt-docs-chromium-", ARGS,
                                      viewport={"width": 1400, "height": 1000},
                                      device_scale_factor=1) as context:
        yield context


@pytest.fixture(params=["file", "http"])
def open_page(request, browser, site):
    """open_page(path) -> a loaded page of the site, from file:// or from the local server.
    Every request outside the site is aborted and recorded; the test fails on any of them, on
    any failed request and on any script error."""
    base = site.resolve().as_uri() + "/" if request.param == "file" else \
        request.getfixturevalue("server")
    blocked: list[str] = []
    failed: list[str] = []
    errors: list[str] = []

    def route(r):
        url = r.request.url
        if url.startswith((base, "data:", "blob:")):
            r.continue_()
        else:
            blocked.append(url)
            r.abort()

    page = browser.new_page()
    page.route("**/*", route)
    page.on("requestfailed", lambda r: failed.append(f"{r.url} {r.failure}"))
    page.on("response", lambda r: failed.append(f"{r.url} {r.status}") if r.status >= 400
            else None)
    page.on("pageerror", lambda e: errors.append(str(e)))

    def go(path: str):
        page.goto(base + path, wait_until="load")
        return page

    go.page = page
    yield go
    try:
        assert not blocked, f"requests outside the site: {blocked}"
        assert not failed, f"failed requests: {failed}"
        assert not errors, f"script errors: {errors}"
    finally:
        page.close()


def test_numpy_inventory_names_only_numpys_own():
    # docs/_intersphinx/numpy.inv is written from NumPy's names by rule (no packaged inventory):
    # each entry must be a public NumPy object, and the names the docstrings use must be there
    import importlib

    from sphinx.util.inventory import InventoryFile

    with open(DOCS / "_intersphinx" / "numpy.inv", "rb") as f:
        inv = InventoryFile.load(f, "https://numpy.org/doc/stable/", lambda base, uri: base + uri)
    names = {role: set(items) for role, items in inv.items()}
    for role, found in names.items():
        if not role.startswith("py:") or role == "py:module":
            continue
        for name in found:
            module, _, attr = name.rpartition(".")
            obj = getattr(importlib.import_module(module), attr, None)
            assert obj is not None, name
    assert {"numpy.ndarray", "numpy.dtype", "numpy.uint8", "numpy.random.Generator"} <= \
        names["py:class"]
    assert {"numpy.histogram", "numpy.linalg.svd"} <= names["py:function"]
    assert names["std:term"] == {"array_like"} and names["py:module"] == {"numpy"}
    page = inv["py:function"]["numpy.histogram"]
    assert page.uri == ("https://numpy.org/doc/stable/reference/generated/numpy.histogram.html"
                        "#numpy.histogram")


def test_parameter_types_link_to_numpy_and_python(site):
    html = (site / "reference" / "api" / "mvt.ismooth.html").read_text()
    assert 'href="https://numpy.org/doc/stable/reference/generated/numpy.ndarray.html' in html
    assert 'href="https://numpy.org/doc/stable/glossary.html#term-array_like' in html
    assert 'href="https://docs.python.org/3/library/functions.html#float' in html


def test_index_loads(open_page):
    page = open_page("index.html")
    assert "mvt" in page.title()
    assert page.locator("a[href*='reference/index.html']").count() > 0


def _loaded_images(page, selector: str) -> int:
    page.wait_for_function(
        "s => [...document.querySelectorAll(s)].every(i => i.complete)", arg=selector)
    return page.evaluate(
        "s => [...document.querySelectorAll(s)].filter(i => i.naturalWidth > 0).length", selector)


def test_iblobs_page_shows_its_example_figure_and_validation_box(open_page, site):
    page = open_page("reference/api/mvt.iblobs.html")
    assert page.locator("dt#mvt\\.iblobs").count() == 1
    assert _loaded_images(page, "img.mvt-example-figure") >= 1
    box = page.locator(".mvt-validated")
    assert box.is_visible()
    summary = json.loads((DOCS / "_build" / "validation" / "summary.json").read_text()) \
        if not os.environ.get("MVT_DOCS_SITE") else None
    rows = box.locator("tbody tr").count()
    if summary is not None:
        # a row's function may add what was compared: "iblobs area, bbox"
        assert rows == sum(r["function"].split()[0] == "iblobs" for r in summary) > 0
    else:
        assert rows > 0
    assert "pass" in box.inner_text()


def test_search_for_hough_finds_ihough(open_page):
    page = open_page("search.html?q=hough")
    link = page.locator("#search-results a[href*='mvt.ihough.html']")
    link.first.wait_for(timeout=30000)
    assert link.count() >= 1


def test_notebook_05_page_shows_its_figures(open_page):
    page = open_page("guides/05-segmentation-and-blobs.html")
    assert _loaded_images(page, "div.cell_output img") >= 4


def test_notebook_09_page_renders_idisp_from_saved_state(open_page):
    page = open_page("guides/09-interactive.html")
    canvas = page.locator("canvas.mvt-canvas").first
    canvas.wait_for(timeout=30000)
    page.wait_for_function("() => { const c = document.querySelector('canvas.mvt-canvas');"
                           " return c && c.width >= 256; }", timeout=30000)
    page.wait_for_timeout(300)  # the PNG is decoded, then drawn
    from PIL import Image

    from mvt._imview import _render

    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    clip = {"x": round(box["x"]), "y": round(box["y"]), "width": 512, "height": 512}
    shot = np.asarray(Image.open(io.BytesIO(page.screenshot(clip=clip))).convert("RGB"))
    lena = mvt.loadpgm(mvt.data.path("camera.pgm"))
    picture = _render(lena)
    # the widget shows the 512x512 image in a 512x512 CSS box: one screen pixel per image
    # pixel (device scale 1); sample away from the overlays the notebook adds
    assert (round(box["width"]), round(box["height"])) == (512, 512)
    for x, y in [(50, 50), (200, 120), (480, 20), (30, 470)]:
        assert shot[y, x].tolist() == [picture[y, x]] * 3, (x, y)
    assert len(set(shot[::16, ::16].ravel().tolist())) > 50  # a photograph, not a fill


def test_notebook_09_idisp_works_with_no_kernel(open_page):
    # the page's widgets run from saved state: readout, zoom, unzoom and line profile must work
    # in the browser alone (the readout is Python's text for that pixel)
    page = open_page("guides/09-interactive.html")
    widget = page.locator(".mvt-idisp").first
    canvas = widget.locator("canvas.mvt-canvas")
    canvas.wait_for(timeout=30000)
    page.wait_for_function("() => { const c = document.querySelector('.mvt-idisp canvas');"
                           " return c && c.width >= 256; }", timeout=30000)
    page.wait_for_timeout(300)
    from PIL import Image

    from mvt._imview import _readout, _render

    lena = mvt.loadpgm(mvt.data.path("camera.pgm"))
    canvas.evaluate("c => c.scrollIntoView({block: 'center'})")  # all of it in the viewport
    box = canvas.bounding_box()
    assert (round(box["width"]), round(box["height"])) == (512, 512)  # a CSS px a pixel
    readout = widget.locator(".mvt-readout")
    for x, y in [(100, 60), (2, 509), (433, 7)]:
        page.mouse.click(box["x"] + x + 0.5, box["y"] + y + 0.5)
        assert readout.inner_text() == _readout(lena, x, y)

    def picture():
        b = canvas.bounding_box()
        clip = {"x": round(b["x"]), "y": round(b["y"]), "width": 512, "height": 512}
        return np.asarray(Image.open(io.BytesIO(page.screenshot(clip=clip))).convert("L"))

    # zoom by a drag from pixel (300, 200) to (427, 327): 128 pixels in 512 CSS px, 4 each
    widget.locator("button.mvt-zoom").click()
    page.mouse.move(box["x"] + 300.5, box["y"] + 200.5)
    page.mouse.down()
    page.mouse.move(box["x"] + 380.5, box["y"] + 260.5, steps=4)
    page.mouse.move(box["x"] + 427.5, box["y"] + 327.5, steps=4)
    page.mouse.up()
    page.wait_for_timeout(200)
    shown, full = picture(), _render(lena)
    # sample the middle of each 4x4 block, away from the overlays the notebook drew
    for dx, dy in [(5, 5), (60, 10), (100, 120), (20, 90)]:
        assert shown[4 * dy + 2, 4 * dx + 2] == full[200 + dy, 300 + dx], (dx, dy)
    page.mouse.click(box["x"] + 4 * 10 + 1, box["y"] + 4 * 20 + 1)  # pixel (310, 220) now
    assert readout.inner_text() == _readout(lena, 310, 220)
    widget.locator("button.mvt-unzoom").click()
    page.wait_for_timeout(200)
    shown = picture()
    for x, y in [(50, 50), (200, 120), (480, 20)]:
        assert shown[y, x] == full[y, x], (x, y)
    # a line profile: drawn under the image with one point per sample
    widget.locator("button.mvt-line").click()
    page.mouse.click(box["x"] + 10.5, box["y"] + 40.5)
    page.mouse.click(box["x"] + 110.5, box["y"] + 60.5)
    line = widget.locator(".mvt-profile-line")
    assert line.count() == 1 and len(line.get_attribute("points").split()) == 101
    assert "(10, 40) to (110, 60)" in widget.locator(".mvt-profile-box").inner_text()


def test_notebook_02_animation_player_works_offline(open_page):
    # matplotlib's to_jshtml links Font Awesome from a CDN; the site serves its own copy
    page = open_page("guides/02-camera-and-geometry.html")
    assert page.locator(".animation").count() >= 1
    assert page.evaluate("() => [...document.styleSheets].some(s => s.href && "
                         "s.href.includes('_static/font-awesome/css/font-awesome.min.css'))")


def test_validation_page_lists_every_manual_function(open_page):
    page = open_page("validation/index.html")
    listed = page.evaluate("() => [...document.querySelectorAll("
                           "'table.mvt-validation-summary tbody tr')]"
                           ".map(r => r.cells[0].textContent.trim())")
    assert sorted(listed) == sorted(set(mvt.__all__) - RUNTIME)
    page.locator("table.mvt-validation-summary a[href^='features.html#val-features-iblobs']"
                 ).first.click()
    page.wait_for_load_state("load")
    assert page.url.endswith("features.html#val-features-iblobs")
    assert page.locator("section:has(> #val-features-iblobs) table tbody tr").count() > 0


def test_performance_page_shows_tables_and_charts_or_says_why_not(open_page):
    page = open_page("performance.html")
    if (ROOT / "benchmarks" / "results.json").is_file():
        assert _loaded_images(page, "img.mvt-bench-chart") == 1
        groups = json.loads((ROOT / "benchmarks" / "results.json").read_text())["groups"]
        assert page.locator("table.mvt-bench-table tbody tr").count() == len(groups)
    else:
        assert "results.json is not in this checkout" in page.inner_text("article")


def test_differences_page_filters_its_tables(open_page):
    page = open_page("differences.html")
    rows = page.locator("article table tbody tr")
    total = rows.count()
    assert total > 50
    page.fill("#mvt-filter-page", "ihough")
    visible = page.evaluate("() => [...document.querySelectorAll('article table tbody tr')]"
                            ".filter(r => r.style.display !== 'none').length")
    assert 0 < visible < total


# ----------------------------------------------------------------------------------------------
# the generators on inputs of the shared formats (no build needed)


@pytest.fixture
def gen():
    sys.path.insert(0, str(DOCS / "_ext"))
    try:
        import mvt_docs

        yield mvt_docs
    finally:
        sys.path.remove(str(DOCS / "_ext"))


def test_performance_page_from_a_results_file(gen, tmp_path):
    results = tmp_path / "results.json"
    groups = [{"name": f"ismooth sigma=2 uint8 {n}x{n}", "operation": "ismooth", "size": n,
               "dtype": "uint8", "peer": "cv2-1t",
               "times_s": {"mvt": 0.0071, "mvt-1t": 0.0102, "cv2-1t": 0.0061},
               "mvt_ratio": 1.16, "mvt1t_ratio": 1.67, "floor_multiple": 3.2}
              for n in (512, 2048)]
    results.write_text(json.dumps({"date": "2026-12-18T04:00:00Z", "commit": "abc123",
                                   "cpu": "Some CPU @ 2.0GHz", "machine": "2 cores, 24 GiB",
                                   "simd": "avx2", "python": "3.11.7", "groups": groups}))
    gen.write_performance(tmp_path, results)
    text = (tmp_path / "performance.rst").read_text()
    assert "Some CPU @ 2.0GHz" in text and "``abc123``" in text
    assert text.count("ismooth sigma=2 uint8") == 2 and "1.16" in text and "1.67" in text
    from PIL import Image

    with Image.open(tmp_path / "performance" / "ratios.png") as im:
        assert im.width > 300


def test_performance_page_without_results_says_so(gen, tmp_path):
    gen.write_performance(tmp_path, tmp_path / "missing.json")
    assert "is not in this checkout" in (tmp_path / "performance.rst").read_text()


def test_matlab_page_renders_whatever_the_table_holds(gen, tmp_path):
    table = tmp_path / "matlab.csv"
    table.write_text("manual_name,matlab_call,mvt_call,notes\n"
                     'iblobs,"F = iblobs(im, \'area\', [300 Inf])",'
                     '"F = mvt.iblobs(im, area=(300, np.inf))",'
                     "options become keywords; F(2) is F[1]\n")
    gen.write_matlab(tmp_path, table)
    text = (tmp_path / "matlab.rst").read_text()
    assert "``F = mvt.iblobs(im, area=(300, np.inf))``" in text
    assert "F(2) is F\\[1\\]" in text


def test_no_notebook_or_guide_uses_a_private_name():
    import re

    import nbformat

    private = re.compile(r"\bmvt(\.\w+)*\._\w+|from\s+mvt(\.\w+)*\s+import\s+[^#\n]*\b_\w+")
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "code":
                assert not private.search(cell.source), (path.name, cell.source[:200])
    for page in ("index.md", "install.md", "widgets.md"):
        assert not private.search((DOCS / page).read_text()), page


def test_the_dev_extra_holds_the_docs_extra():
    # make test installs the dev extra and runs this file, which builds the site
    import re

    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]

    def names(reqs):
        return {re.match(r"[A-Za-z0-9_.-]+", r).group().lower() for r in reqs}

    assert names(extras["docs"]) <= names(extras["dev"])
