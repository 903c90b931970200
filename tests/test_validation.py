"""Every validation check (validation/checks) passes: the report's rows are tests too."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

pytest.importorskip("skimage")
pytest.importorskip("cv2")

from mvt.validation.harness import discover, run_check  # noqa: E402

CHECKS = discover()


@pytest.mark.parametrize("key", sorted(CHECKS))
def test_validation_check(key):
    rows = list(run_check(key, CHECKS[key]))
    assert rows, f"check {key} produced no comparison"
    failed = [r for r in rows if not r.passed]
    assert not failed, "\n".join(
        f"{r.function} vs {r.reference} on {r.input}: {r.max_error:.3g} > {r.tolerance:.3g} "
        f"{r.detail}" for r in failed)


def test_python_m_mvt_validation_writes_its_report_where_asked(tmp_path):
    # run as a user would, from a folder of their own, against the mvt that is installed
    out = subprocess.run([sys.executable, "-m", "mvt.validation", "-k", "kernels.", "-o", "rep"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert re.search(r"^\d+ passed, 0 failed: report in rep/index.html$", out.stdout, re.M), (
        out.stdout)
    summary = json.loads((tmp_path / "rep" / "summary.json").read_text())
    assert summary and all(row["passed"] and row["function"] for row in summary)
    assert {"index.html", "summary.json"} <= {p.name for p in (tmp_path / "rep").iterdir()}


def test_the_default_report_folder_is_below_the_current_directory(tmp_path, monkeypatch):
    from mvt.validation.harness import Row, write_report

    monkeypatch.chdir(tmp_path)
    path = write_report([Row("kcircle", "skimage.morphology.disk", "r=1", 0.0, 0.0, True)])
    assert path.resolve() == tmp_path / "mvt-validation-report" / "index.html"
