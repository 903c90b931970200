"""The validation harness: a registry of checks, the rows they produce, and the report."""

from __future__ import annotations

import dataclasses
import html
import importlib
import json
import math
import pkgutil
import re
import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Row", "check", "compare", "discover", "function_table", "functions_of", "manual_names",
           "no_equivalent", "run", "write_report"]

# What kind of row: a measured comparison, or the statement that no independent equivalent
# exists (the function is then covered by the tests the row names).
COMPARISON = "comparison"
NO_EQUIVALENT = "no equivalent"

# Where the report goes unless the caller names a folder: below the current directory, never
# inside the installed package.
DEFAULT_REPORT_DIR = Path("mvt-validation-report")


@dataclasses.dataclass(frozen=True)
class Row:
    """One line of the report: one function compared with one reference on one input.

    ``intended_difference`` is ``None`` for an ordinary comparison, or the reason why mvt
    deliberately differs from the reference (CONVENTIONS 1.3); such a row still passes or fails
    against its own tolerance, which then states how large the known difference is allowed to be.

    ``kind`` is ``"comparison"``, or ``"no equivalent"`` for a function that no reference
    library computes (a display, a camera, a file of the toolbox's own): such a row measures
    nothing, says why in ``detail`` and names the tests that cover the function in ``tests``
    (``"tests/test_x.py::test_name"``).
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
    kind: str = COMPARISON
    tests: tuple[str, ...] = ()

    def asdict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        if not math.isfinite(d["max_error"]):
            d["max_error"] = str(d["max_error"])
        d["tests"] = list(d["tests"])
        return d


def no_equivalent(function: str, reason: str, tests: Iterable[str]) -> Row:
    """A row saying that ``function`` has no independent equivalent, and which tests cover it."""
    tests = tuple(tests)
    if not tests:
        raise ValueError(f"no_equivalent: {function} needs the tests that cover it")
    return Row(function, "(no independent equivalent)", "", 0.0, 0.0, True, None,
               detail=reason, kind=NO_EQUIVALENT, tests=tests)


def manual_names() -> list[str]:
    """Every public name of mvt that the report must cover: ``mvt.__all__`` without the four
    names that say how the kernels run (``BACKEND``, ``SIMD``, ``get/set_num_threads``)."""
    import mvt

    return [n for n in mvt.__all__ if n not in _NOT_VALIDATED]


_NOT_VALIDATED = frozenset({"BACKEND", "SIMD", "get_num_threads", "set_num_threads"})


def functions_of(row: Row, names: Iterable[str] | None = None) -> list[str]:
    """The mvt names a row is about: the words of its ``function`` text that are public names
    (``"camera (camcalp_c)"`` is about ``camera`` and ``camcalp_c``)."""
    known = set(manual_names() if names is None else names)
    found: list[str] = []
    for word in re.findall(r"[A-Za-z_][A-Za-z0-9_]*", row.function):
        if word in known and word not in found:
            found.append(word)
    return found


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
    """Run one check; an exception becomes a failed row instead of stopping the report.

    NumPy's print options are restored afterwards: importing colour-science switches them to
    legacy="1.13" for the whole process.
    """
    rows: list[Row] = []
    failure = None
    with np.printoptions(**np.get_printoptions()):
        try:
            rows.extend(func() or ())
        except Exception as exc:  # a broken check is reported, never hidden
            failure = Row(key.split(".")[-1], "(check raised)", "", math.inf, 0.0, False, None,
                          key, "".join(traceback.format_exception_only(type(exc), exc)).strip())
    for row in rows:
        yield dataclasses.replace(row, check=key)
    if failure is not None:
        yield failure


def run(only: str | None = None) -> list[Row]:
    """Run all checks (or those whose key contains ``only``)."""
    rows: list[Row] = []
    for key, func in sorted(discover().items()):
        if only is None or only in key:
            rows.extend(run_check(key, func))
    return rows


def _ratio(r: Row) -> float:
    if r.max_error <= r.tolerance:
        return r.max_error / r.tolerance if r.tolerance > 0 else 0.0
    return r.max_error / r.tolerance if r.tolerance > 0 else math.inf


def _json_float(x: float) -> float | str:
    return x if math.isfinite(x) else str(x)


def _chapter(name: str) -> str:
    import mvt

    # the subpackage that defines the name: mvt.features.histogram -> "features"
    return getattr(mvt, name).__module__.split(".")[1]


_ROW_KEYS = ("function", "reference", "input", "max_error", "tolerance", "passed",
             "intended_difference", "kind", "tests", "detail", "check")


def function_table(rows: list[Row]) -> list[dict[str, Any]]:
    """One entry per public name (:func:`manual_names`), in alphabetical order: its chapter,
    the checks and rows about it (each row as in ``summary.json``, with its check and note), the
    worst row (largest error / tolerance), the intended differences with their reasons, and for
    a name with no equivalent the reason and tests. A name no row is about has
    ``"n_rows": 0`` and ``"covered": false``."""
    names = manual_names()
    about: dict[str, list[Row]] = {n: [] for n in names}
    for r in rows:
        for n in functions_of(r, names):
            about[n].append(r)
    table = []
    for n in sorted(names):
        rs = about[n]
        measured = [r for r in rs if r.kind == COMPARISON]
        none = [r for r in rs if r.kind == NO_EQUIVALENT]
        worst = max(measured, key=_ratio) if measured else None
        table.append({
            "function": n,
            "chapter": _chapter(n),
            "covered": bool(rs),
            "checks": sorted({r.check for r in rs}),
            "n_rows": len(rs),
            "rows": [{k: r.asdict()[k] for k in _ROW_KEYS} for r in rs],
            "comparisons": len(measured),
            "passed": all(r.passed for r in rs),
            "failed": sum(not r.passed for r in rs),
            "worst": None if worst is None else {
                "reference": worst.reference, "input": worst.input,
                "max_error": _json_float(worst.max_error), "tolerance": worst.tolerance,
                "passed": worst.passed, "check": worst.check},
            "intended_differences": [
                {"reference": r.reference, "input": r.input, "reason": r.intended_difference,
                 "max_error": _json_float(r.max_error), "tolerance": r.tolerance}
                for r in measured if r.intended_difference is not None],
            "no_equivalent": None if not none else " ".join(r.detail for r in none),
            "tests": sorted({t for r in none for t in r.tests}),
        })
    return table


def write_report(rows: list[Row], directory: Path = DEFAULT_REPORT_DIR,
                 elapsed: float = 0.0) -> Path:
    """Write ``index.html``, ``summary.json`` (one entry per row) and ``functions.json`` (one
    entry per public name, :func:`function_table`) into ``directory``; return the HTML path."""
    directory.mkdir(parents=True, exist_ok=True)
    summary = [{k: r.asdict()[k] for k in _ROW_KEYS[:-2]} for r in rows]
    (directory / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    functions = function_table(rows)
    (directory / "functions.json").write_text(json.dumps(functions, indent=1) + "\n")
    n_fail = sum(not r.passed for r in rows)
    n_int = sum(r.intended_difference is not None for r in rows)
    body = []
    for r in rows:
        cls = "fail" if not r.passed else ("intended" if r.intended_difference else "pass")
        status = "PASS" if r.passed else "FAIL"
        note = html.escape(r.intended_difference or "")
        if r.detail:
            note += (" " if note else "") + f"<small>{html.escape(r.detail)}</small>"
        if r.kind == NO_EQUIVALENT:
            cls, status = "none", "no equivalent"
            note += "<br><small>tested by " + ", ".join(
                f"<code>{html.escape(t)}</code>" for t in r.tests) + "</small>"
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
    per_function = []
    for f in functions:
        only_none = bool(f["no_equivalent"]) and not f["comparisons"]
        cls = "fail" if not (f["passed"] and f["covered"]) else ("none" if only_none else "pass")
        worst = (f"{float(f['worst']['max_error']):.3g} / {f['worst']['tolerance']:.3g}"
                 if f["worst"] else "")
        note = f["no_equivalent"] or ("" if f["covered"] else "NOT COVERED")
        tested = "".join(f" <code>{html.escape(t)}</code>" for t in f["tests"])
        tested = f"<br><small>tested by{tested}</small>" if tested else ""
        per_function.append(
            f"<tr class='{cls}'><td>{html.escape(f['function'])}</td>"
            f"<td>{html.escape(f['chapter'])}</td><td>{f['comparisons']}</td><td>{worst}</td>"
            f"<td>{len(f['intended_differences'])}</td><td>{html.escape(note)}{tested}</td></tr>")
    n_none = sum(1 for f in functions if f["no_equivalent"] and not f["comparisons"])
    page = f"""<!doctype html>
<html><head><meta charset="utf-8"><title>mvt validation report</title>
<style>
body {{ font-family: sans-serif; margin: 2em; }}
table {{ border-collapse: collapse; }}
td, th {{ border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }}
th {{ background: #eee; }}
tr.fail {{ background: #fdd; }} tr.intended {{ background: #ffd; }} tr.none {{ background: #eef; }}
</style></head><body>
<h1>mvt validation report</h1>
<p>{len(rows)} comparisons, {len(rows) - n_fail} passed, {n_fail} failed;
{n_int} rows are intended differences (yellow), explained in the last column and in
<code>docs/differences-from-r2.md</code>. Run time {elapsed:.1f} s.</p>
<table><thead><tr><th>checks</th><th>functions</th><th>rows</th><th>passed</th>
<th>intended differences</th></tr></thead><tbody>{summary_rows}</tbody></table>
<h2>Every function</h2>
<p>{len(functions)} public names: {len(functions) - n_none} compared with a reference,
{n_none} with no independent equivalent (blue; the tests that cover them are named below).</p>
<table><thead><tr><th>function</th><th>chapter</th><th>comparisons</th>
<th>worst error / tolerance</th><th>intended differences</th><th>no equivalent</th></tr>
</thead><tbody>{''.join(per_function)}</tbody></table>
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
    uncovered = [] if args.only else [
        f["function"] for f in function_table(rows) if not f["covered"]]
    if uncovered:
        print(f"NOT COVERED (no row names them): {', '.join(uncovered)}")
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed: report in {path} "
          f"({time.perf_counter() - t0:.1f} s)")
    return 1 if failed or uncovered else 0
