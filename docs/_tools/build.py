"""Build the documentation site: ``make docs`` runs ``python docs/_tools/build.py``.

1. The pages' JavaScript into ``docs/_build/site-js`` (:mod:`site_js`: npm packs pinned by
   sha512, anywidget's front end from its wheel).
2. ``python -m mvt.validation -o docs/_build/validation`` for the validation pages and the
   "Validated against" boxes (``--reuse-validation`` keeps an existing ``summary.json``).
3. ``sphinx-build -W --keep-going`` into ``docs/_build/html`` (or ``--out DIR``); the notebooks
   are executed through jupyter-cache (``docs/_build/jupyter_cache``).

It prints the time taken and the number of pages.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
DOCS = HERE.parent
sys.path.insert(0, str(HERE))

import site_js  # noqa: E402


def pages(html: Path) -> int:
    """The site's pages: HTML files other than Sphinx's search, index and 404 pages."""
    skip = {"search.html", "genindex.html", "py-modindex.html"}
    return sum(1 for p in html.rglob("*.html")
               if "_static" not in p.parts and "_sources" not in p.parts and p.name not in skip)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DOCS / "_build" / "html")
    ap.add_argument("--reuse-validation", action="store_true",
                    help="keep docs/_build/validation/summary.json when it exists")
    args = ap.parse_args(argv)
    args.out = args.out.resolve()
    t0 = time.perf_counter()
    site_js.build()
    summary = DOCS / "_build" / "validation" / "summary.json"
    if not (args.reuse_validation and summary.is_file()):
        # exit status 1 means some comparison failed: the pages show which, the build goes on
        # run from docs/: `python -m` puts the working directory first on sys.path, and the
        # repository's root would import the source tree rather than the installed mvt
        rc = subprocess.run([sys.executable, "-m", "mvt.validation", "-o",
                             str(summary.parent)], cwd=DOCS, stdout=subprocess.DEVNULL).returncode
        if rc not in (0, 1) or not summary.is_file():
            print(f"docs: python -m mvt.validation failed (exit {rc})", file=sys.stderr)
            return 2
    t1 = time.perf_counter()
    rc = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                         "html", str(DOCS), str(args.out)], cwd=DOCS).returncode
    t2 = time.perf_counter()
    if rc:
        return rc
    print(f"docs: {pages(args.out)} pages in {args.out} ({t2 - t0:.0f} s: validation and "
          f"JavaScript {t1 - t0:.0f} s, Sphinx {t2 - t1:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
