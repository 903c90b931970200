"""The validation harness: a registry of checks, the rows they produce, and the report."""

from __future__ import annotations

import dataclasses
import html
import importlib
import json
import math
import pkgutil
import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Row", "check", "compare", "discover", "run", "write_report"]

# Where the report goes unless the caller names a folder: below the current directory, never
# inside the installed package.
DEFAULT_REPORT_DIR = Path("mvt-validation-report")


@dataclasses.dataclass(frozen=True)
class Row:
    """One line of the report: one function compared with one reference on one input.

    ``intended_difference`` is ``None`` for an ordinary comparison, or the reason why mvt
    deliberately differs from the reference (CONVENTIONS 1.3); such a row still passes or fails
    against its own tolerance, which then states how large the known difference is allowed to be.
    """

    function: str
    reference: str
    input: str
    max_error: float
    tolerance: float
    passed: bool
    intended_difference: str | None = None
    check: str = ""
    detail: str = ""

    def asdict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        if not math.isfinite(d["max_error"]):
            d["max_error"] = str(d["max_error"])
        return d


_REGISTRY: dict[str, Callable[[], Iterable[Row]]] = {}


def check(func: Callable[[], Iterable[Row]]) -> Callable[[], Iterable[Row]]:
    """Register a check: a function of no arguments that yields (or returns) rows."""
    key = f"{func.__module__.rsplit('.', 1)[-1]}.{func.__name__}"
    if key in _REGISTRY:
        raise ValueError(f"validation check {key} registered twice")
    _REGISTRY[key] = func
    return func


def compare(
    function: str,
    reference: str,
    input: str,
    actual: Any,
    expected: Any,
    tolerance: float,
    *,
    relative: bool = False,
    intended_difference: str | None = None,
    detail: str = "",
) -> Row:
    """Compare two arrays (or scalars) and make a row.

    ``max_error`` is ``max |actual - expected|`` over all elements, divided by
    ``max |expected|`` when ``relative`` is true. A shape mismatch, or NaN in one but not the
    other, is an infinite error. Booleans compare as 0/1.
    """
    a = np.asarray(actual, dtype=np.float64)
    e = np.asarray(expected, dtype=np.float64)
    if a.shape != e.shape:
        err = math.inf
        detail = detail or f"shape {a.shape} vs reference {e.shape}"
    elif a.size == 0:
        err = 0.0
    else:
        nan_a, nan_e = np.isnan(a), np.isnan(e)
        if np.any(nan_a != nan_e):
            err = math.inf
            detail = detail or "NaN in one result but not the other"
        else:
            ok = ~nan_a
            err = float(np.max(np.abs(a[ok] - e[ok]))) if ok.any() else 0.0
            if relative:
                scale = float(np.max(np.abs(e[ok]))) if ok.any() else 0.0
                err = err / scale if scale > 0 else err
    tolerance = float(tolerance)
    return Row(function, reference, input, float(err), tolerance, bool(err <= tolerance),
               intended_difference, detail=detail)


def discover() -> dict[str, Callable[[], Iterable[Row]]]:
    """Import every module of ``mvt.validation.checks`` and return the registered checks."""
    from . import checks

    for info in pkgutil.iter_modules(checks.__path__):
        importlib.import_module(f"{checks.__name__}.{info.name}")
    return dict(_REGISTRY)


def run_check(key: str, func: Callable[[], Iterable[Row]]) -> Iterator[Row]:
    """Run one check; an exception becomes a failed row instead of stopping the report."""
    try:
        for row in func() or ():
            yield dataclasses.replace(row, check=key)
    except Exception as exc:  # a broken check is reported, never hidden
        yield Row(key.split(".")[-1], "(check raised)", "", math.inf, 0.0, False, None, key,
                  "".join(traceback.format_exception_only(type(exc), exc)).strip())


def run(only: str | None = None) -> list[Row]:
    """Run all checks (or those whose key contains ``only``)."""
    rows: list[Row] = []
    for key, func in sorted(discover().items()):
        if only is None or only in key:
            rows.extend(run_check(key, func))
    return rows


def write_report(rows: list[Row], directory: Path = DEFAULT_REPORT_DIR,
                 elapsed: float = 0.0) -> Path:
    """Write ``index.html`` and ``summary.json`` into ``directory``; return the HTML path."""
    directory.mkdir(parents=True, exist_ok=True)
    summary = [
        {k: r.asdict()[k] for k in ("function", "reference", "input", "max_error", "tolerance",
                                     "passed", "intended_difference")}
        for r in rows
    ]
    (directory / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    n_fail = sum(not r.passed for r in rows)
    n_int = sum(r.intended_difference is not None for r in rows)
    body = []
    for r in rows:
        cls = "fail" if not r.passed else ("intended" if r.intended_difference else "pass")
        status = "PASS" if r.passed else "FAIL"
        note = html.escape(r.intended_difference or "")
        if r.detail:
            note += (" " if note else "") + f"<small>{html.escape(r.detail)}</small>"
        body.append(
            f"<tr class='{cls}'><td>{html.escape(r.function)}</td>"
            f"<td><code>{html.escape(r.reference)}</code></td><td>{html.escape(r.input)}</td>"
            f"<td>{r.max_error:.3g}</td><td>{r.tolerance:.3g}</td><td>{status}</td>"
            f"<td>{note}</td></tr>"
        )
    chapters: dict[str, list[Row]] = {}
    for r in rows:
        chapters.setdefault(r.check.split(".")[0] or "?", []).append(r)
    summary_rows = "".join(
        f"<tr class='{'fail' if any(not r.passed for r in rs) else 'pass'}'>"
        f"<td><a href='#{html.escape(ch)}'>{html.escape(ch)}</a></td>"
        f"<td>{html.escape(', '.join(sorted({r.function for r in rs})))}</td>"
        f"<td>{len(rs)}</td><td>{sum(r.passed for r in rs)}</td>"
        f"<td>{sum(r.intended_difference is not None for r in rs)}</td></tr>"
        for ch, rs in sorted(chapters.items()))
    anchors = {id(rs[0]): ch for ch, rs in chapters.items()}
    body = [
        (f"<tr id='{html.escape(anchors[id(r)])}'><th colspan='7'>{html.escape(anchors[id(r)])}"
         f"</th></tr>" if id(r) in anchors else "") + line
        for r, line in zip(rows, body, strict=True)
    ]
    page = f"""<!doctype html>
<html><head><meta charset="utf-8"><title>mvt validation report</title>
<style>
body {{ font-family: sans-serif; margin: 2em; }}
table {{ border-collapse: collapse; }}
td, th {{ border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }}
th {{ background: #eee; }}
tr.fail {{ background: #fdd; }} tr.intended {{ background: #ffd; }}
</style></head><body>
<h1>mvt validation report</h1>
<p>{len(rows)} comparisons, {len(rows) - n_fail} passed, {n_fail} failed;
{n_int} rows are intended differences (yellow), explained in the last column and in
<code>docs/differences-from-r2.md</code>. Run time {elapsed:.1f} s.</p>
<table><thead><tr><th>checks</th><th>functions</th><th>rows</th><th>passed</th>
<th>intended differences</th></tr></thead><tbody>{summary_rows}</tbody></table>
<h2>Every comparison</h2>
<table><thead><tr><th>function</th><th>reference</th><th>input</th><th>max error</th>
<th>tolerance</th><th>result</th><th>intended difference / note</th></tr></thead>
<tbody>
{chr(10).join(body)}
</tbody></table></body></html>
"""
    path = directory / "index.html"
    path.write_text(page)
    return path


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m mvt.validation", description=__doc__)
    parser.add_argument("-k", dest="only", help="run only checks whose name contains this")
    parser.add_argument("-o", "--output", dest="out", type=Path, default=DEFAULT_REPORT_DIR,
                        help="the report's folder (default: ./mvt-validation-report)")
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    rows = run(args.only)
    path = write_report(rows, args.out, time.perf_counter() - t0)
    failed = [r for r in rows if not r.passed]
    for r in failed:
        print(f"FAIL {r.check}: {r.function} vs {r.reference} on {r.input}: "
              f"error {r.max_error:.3g} > {r.tolerance:.3g} {r.detail}")
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed: report in {path}")
    return 1 if failed else 0
