"""Put the JavaScript the pages need into the site, so that no page loads anything from a CDN.

- A notebook page with widgets needs require.js, the Jupyter widgets HTML manager
  (``@jupyter-widgets/html-manager``, which also defines ``@jupyter-widgets/base`` and
  ``controls``) and anywidget's front end (mvt's widgets are anywidgets; their own modules travel
  inside the saved widget state as ``_esm`` text).
- A page with mathematics needs MathJax; matplotlib's animation player needs Font Awesome.

require.js, the HTML manager, MathJax and Font Awesome come from the npm registry with
``npm pack``, at the versions and sha512 integrity pinned in ``docs/site-js.lock.json`` (a pack
that does not match stops the build). anywidget's front end is the AMD build that the installed
anywidget wheel ships (``anywidget/nbextension/index.js``), so it always matches the Python side
that wrote the state. The files land in ``docs/_build/site-js/`` (served from ``_static/``); the
packs are kept in ``docs/_build/npm-cache/``, so a rebuild needs no network.

``python docs/_tools/site_js.py`` does it; ``make docs`` runs it first.
"""

from __future__ import annotations

import base64
import hashlib
import json
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
LOCK = DOCS / "site-js.lock.json"
CACHE = DOCS / "_build" / "npm-cache"
OUT = DOCS / "_build" / "site-js"
# pack -> (folder in the site, the pack's folder whose files are used, the parts of it used);
# the rest is sources, maps, and bundles the pages do not load (MathJax's speech engine).
USE = {
    "requirejs": ("widgets/requirejs", "", ["require.js"]),
    "@jupyter-widgets/html-manager": ("widgets/html-manager", "dist/",
                                      ["embed-amd.js", "*.woff2", "*.woff", "*.ttf", "*.eot",
                                       "*.svg"]),
    "mathjax": ("mathjax", "es5/", ["tex-chtml.js", "output/chtml/", "input/tex/extensions/",
                                    "ui/", "a11y/"]),
    # the icons of matplotlib's animation player (to_jshtml links them from a CDN; mvt_docs
    # points that link here)
    "font-awesome": ("font-awesome", "", ["css/font-awesome.min.css", "fonts/"]),
}


def _sri(data: bytes) -> str:
    return "sha512-" + base64.b64encode(hashlib.sha512(data).digest()).decode()


def _pack(name: str, version: str, integrity: str) -> Path:
    CACHE.mkdir(parents=True, exist_ok=True)
    tgz = CACHE / f"{name.lstrip('@').replace('/', '-')}-{version}.tgz"
    if not tgz.exists() or _sri(tgz.read_bytes()) != integrity:
        subprocess.run(["npm", "pack", f"{name}@{version}", "--silent",
                        "--pack-destination", str(CACHE)], check=True, stdout=subprocess.DEVNULL)
    got = _sri(tgz.read_bytes())
    if got != integrity:
        raise SystemExit(f"site_js: {tgz.name} has integrity {got}, "
                         f"{LOCK.name} says {integrity}")
    return tgz


def _used(rel: str, parts: list[str]) -> bool:
    for part in parts:
        if part.endswith("/"):
            if rel.startswith(part):
                return True
        elif rel == part or "/" not in rel and Path(rel).match(part):
            return True
    return False


def build() -> Path:
    lock = json.loads(LOCK.read_text())
    if OUT.exists():
        shutil.rmtree(OUT)
    versions = []
    for name, entry in lock["npm"].items():
        tgz = _pack(name, entry["version"], entry["integrity"])
        folder, strip, parts = USE[name]
        with tarfile.open(tgz) as tar:
            for member in tar.getmembers():
                rel = member.name.removeprefix("package/")
                if not (member.isfile() and rel.startswith(strip)):
                    continue
                rel = rel[len(strip):]
                if _used(rel, parts):
                    dest = OUT / folder / rel
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    dest.write_bytes(tar.extractfile(member).read())
        versions.append(f"{name} {entry['version']} (npm {entry['integrity']})\n")
    import anywidget

    amd = Path(anywidget.__file__).parent / "nbextension" / "index.js"
    (OUT / "widgets" / "anywidget").mkdir(parents=True)
    shutil.copyfile(amd, OUT / "widgets" / "anywidget" / "index.js")
    versions.append(f"anywidget {anywidget.__version__} (the installed wheel's "
                    "nbextension/index.js)\n")
    (OUT / "widgets" / "VERSIONS.txt").write_text("".join(versions))
    return OUT


if __name__ == "__main__":
    print(build(), file=sys.stderr)
