"""Every validation check (mvt/validation/checks) passes: the report's rows are tests too; and
the report covers every public name of mvt (a comparison, or a row saying there is no
independent equivalent and naming the tests that cover the function, which must exist)."""

from __future__ import annotations

import ast
import functools
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("skimage")
pytest.importorskip("cv2")

import mvt  # noqa: E402
from mvt.validation.harness import (  # noqa: E402
    NO_EQUIVALENT,
    discover,
    function_table,
    functions_of,
    manual_names,
    run_check,
    write_report,
)

CHECKS = discover()
TESTS = Path(__file__).resolve().parent


@functools.cache
def _rows(key: str) -> tuple:
    return tuple(run_check(key, CHECKS[key]))


def _all_rows() -> list:
    return [r for key in sorted(CHECKS) for r in _rows(key)]


@pytest.mark.parametrize("key", sorted(CHECKS))
def test_validation_check(key):
    rows = _rows(key)
    assert rows, f"check {key} produced no comparison"
    failed = [r for r in rows if not r.passed]
    assert not failed, "\n".join(
        f"{r.function} vs {r.reference} on {r.input}: {r.max_error:.3g} > {r.tolerance:.3g} "
        f"{r.detail}" for r in failed)


def test_python_m_mvt_validation_writes_its_report_where_asked(tmp_path):
    # run as a user would, from a folder of their own, against the mvt that is installed
    import mvt

    # the mvt under test (installed, editable or a source tree), whatever the working directory
    env = dict(os.environ, PYTHONPATH=str(Path(mvt.__file__).resolve().parents[1]))
    out = subprocess.run([sys.executable, "-m", "mvt.validation", "-k", "kernels.", "-o", "rep"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert re.search(r"^\d+ passed, 0 failed: report in rep/index.html \(", out.stdout, re.M), (
        out.stdout)
    summary = json.loads((tmp_path / "rep" / "summary.json").read_text())
    assert summary and all(row["passed"] and row["function"] for row in summary)
    assert {"index.html", "summary.json"} <= {p.name for p in (tmp_path / "rep").iterdir()}


def test_the_default_report_folder_is_below_the_current_directory(tmp_path, monkeypatch):
    from mvt.validation.harness import Row, write_report

    monkeypatch.chdir(tmp_path)
    path = write_report([Row("kcircle", "skimage.morphology.disk", "r=1", 0.0, 0.0, True)])
    assert path.resolve() == tmp_path / "mvt-validation-report" / "index.html"


def test_manual_names_are_all_but_the_kernel_settings():
    names = manual_names()
    assert len(names) == len(mvt.__all__) - 4
    assert not {"BACKEND", "SIMD", "get_num_threads", "set_num_threads"} & set(names)


def test_every_public_name_is_in_the_report():
    covered = {n for r in _all_rows() for n in functions_of(r)}
    assert sorted(set(manual_names()) - covered) == []


def test_functions_of_reads_the_row_text():
    from mvt.validation.harness import Row

    row = Row("camera (camcalp_c)", "cv2", "", 0.0, 0.0, True)
    assert functions_of(row) == ["camera", "camcalp_c"]
    assert functions_of(Row("saveinr + loadinr", "", "", 0, 0, True)) == ["saveinr", "loadinr"]
    assert functions_of(Row("ivar kurt * sigma^4", "", "", 0, 0, True)) == ["ivar"]


def _test_exists(node_id: str) -> bool:
    path, _, name = node_id.partition("::")
    file = TESTS.parent / path
    if not file.is_file() or not name:
        return False
    tree = ast.parse(file.read_text())
    return any(isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.name == name
               for n in tree.body)


def test_no_equivalent_rows_name_existing_tests():
    rows = [r for r in _all_rows() if r.kind == NO_EQUIVALENT]
    assert rows
    for r in rows:
        assert r.detail and r.tests, r
        missing = [t for t in r.tests if not _test_exists(t)]
        assert not missing, f"{r.function}: no such test {missing}"


def test_report_files(tmp_path):
    rows = _all_rows()
    write_report(rows, tmp_path, elapsed=1.0)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert len(summary) == len(rows)
    assert {"function", "reference", "input", "max_error", "tolerance", "passed",
            "intended_difference"} <= set(summary[0])
    functions = json.loads((tmp_path / "functions.json").read_text())
    assert [f["function"] for f in functions] == sorted(manual_names())
    by_name = {f["function"]: f for f in functions}
    assert all(f["covered"] and f["passed"] and f["chapter"] for f in functions)
    # a compared function: its worst row; an intended difference keeps its reason
    assert by_name["ihist"]["comparisons"] > 0 and by_name["ihist"]["worst"] is not None
    assert by_name["ihist"]["n_rows"] == len(by_name["ihist"]["rows"])
    assert {r["reference"] for r in by_name["ihist"]["rows"]} >= {
        "cv2.calcHist(256 bins over [0, 256))"}
    assert by_name["iharris"]["intended_differences"][0]["reason"]
    assert by_name["xv"]["no_equivalent"] and by_name["xv"]["tests"]
    assert by_name["iblobs"]["chapter"] == "features"
    page = (tmp_path / "index.html").read_text()
    assert page.count("<tr class=") >= len(rows) + len(functions)
    assert function_table(rows) == functions
