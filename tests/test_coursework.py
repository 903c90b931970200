"""The coursework (issue 24): every assignment builds, and its grading is right.

For every master notebook in coursework/, built once per session (otter assign, no Docker, no
network): the reference solution scores 100 %; the student notebook with the reference answers
pasted into its answer cells scores 100 %; the untouched student notebook scores 0 and runs to
the end; one typical mistake per question (MISTAKES below) costs exactly that question's points;
the student version holds no solution and no hidden test; a notebook that raises or imports a
missing package is graded with a score and the error, one that loops forever is killed at the
time limit and scored 0; and the submissions folder is unchanged by grading. All submissions
are graded in one parallel batch (two processes at a time), the looping ones in a second batch
with a short limit, at the same time.
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
import re
import threading
import time
from pathlib import Path

import nbformat
import pytest

if os.environ.get("CI") != "true":
    pytest.importorskip("otter", reason="needs the coursework extra (otter-grader)")

from coursework import tools  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
NAMES = [p.stem for p in tools.masters()]
LOOP_LIMIT = 10.0      # seconds: the limit given to the notebooks that loop forever
JOBS = 2

# One typical mistake per question: the whole source of the answer cell, as a student would
# write it. Questions are split into two notebooks (odd and even questions), so that each
# notebook shows both that a mistaken question loses exactly its points and that the correct
# questions next to it keep theirs.
MISTAKES: dict[str, dict[str, str]] = {
    "01-filtering-and-edges": {
        # the kernel not normalised: peak 1 instead of unit sum
        "q1": "def gauss_kernel(sigma):\n    h = math.ceil(2 * sigma)\n"
              "    x = np.arange(-h, h + 1)\n"
              "    return np.exp(-(x[None, :] ** 2 + x[:, None] ** 2) / (2 * sigma**2))",
        # too little smoothing: the noise stays
        "q2": "smoothed = mvt.ismooth(noisy, 0.5)",
        # x and y swapped in atan2
        "q3": "gx, gy = mvt.isobel(step, gradients=True)\nmag = np.hypot(gx, gy)\n"
              "strong = mag >= 0.5 * mag.max()\n"
              "angle_deg = float(np.degrees(np.median(np.arctan2(gx[strong], gy[strong]))))",
        # the default thresholds: the faint rectangle is lost
        "q4": "edges = mvt.icanny(noisy)",
    },
    "02-morphology-and-segmentation": {
        # the middle of the grey range instead of the histogram's valley
        "q1": "t = 128",
        # opening only: the holes stay
        "q2": "clean = mvt.iopen(raw, mvt.kcircle(2)) > 0",
        # 1-based centroids (MATLAB habit)
        "q3": "blobs = mvt.iblobs(mask, area=(500, 5000))\nn_coins = len(blobs)\n"
              "centroids = np.column_stack([blobs.x + 1, blobs.y + 1])",
        # the table transposed: map[r, g] instead of map[g, r]
        "q4": "levels = np.arange(256) / 255\nredmap = np.zeros((256, 256))\n"
              "redmap[np.ix_(levels >= 0.5, levels <= 0.3)] = 1",
    },
    "03-features": {
        # [y, x] rows instead of [x, y]
        "q1": "F = mvt.iharris(scene, nfeat=8)\ncorners = np.column_stack([F.y, F.x])",
        # k times the trace, not its square
        "q2": "def harris_strength(Ix2, Iy2, Ixy, k=0.04):\n"
              "    return Ix2 * Iy2 - Ixy**2 - k * (Ix2 + Iy2)",
        # theta left in radians
        "q3": "peaks = mvt.houghpeaks(mvt.ihough(lines_im), 2)\n"
              "lines = np.column_stack([peaks[:, 1], peaks[:, 0]])\n"
              "lines = lines[np.argsort(lines[:, 0])]",
    },
    "04-matching": {
        # no mean subtraction: NCC, not ZNCC
        "q1": "def my_zncc(A, B):\n    a = np.asarray(A, float)\n    b = np.asarray(B, float)\n"
              "    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))",
        # (dy, dx) instead of (dx, dy)
        "q2": "m = mvt.imatch(frame1, frame2, 250, 180, 7, 10)\nshift = (m.xm[1], m.xm[0])",
        # the integer match, not refined
        "q3": "m = mvt.imatch(camera, frame3, 250, 180, 7, 5)\nshift_sub = (m.xm[0], m.xm[1])",
        # uint8 arithmetic wraps around
        "q4": "ssd = float(((P - Q) ** 2).sum())\nzncc_pq = mvt.zncc(P, Q)",
    },
    "05-camera-calibration": {
        # the transform passed as the camera's displacement instead of the object's
        "q1": "uv = mvt.camera(C, cube, None, T)",
        # [v, u] columns instead of [u, v]
        "q2": "C_est = mvt.camcald(np.hstack([world, image[:, ::-1]])).C",
        # (v0, u0) instead of (u0, v0)
        "q3": "r = mvt.invcamcal(C2)\nfocal_px = tuple(r.K)\nprincipal = tuple(r.uv0[::-1])",
        # the mean square, without the root
        "q4": "def reproj_rms(C, world, image):\n    world = np.asarray(world, float)\n"
              "    q = np.column_stack([world, np.ones(len(world))]) @ np.asarray(C, float).T\n"
              "    uv = q[:, :2] / q[:, 2:]\n"
              "    return float(((uv - np.asarray(image, float)) ** 2).sum(axis=1).mean())",
    },
    "06-two-view-geometry": {
        # least squares over all correspondences: the outliers pull the fit
        "q1": "H_est = mvt.homography(Pa, Pb)",
        # no division by the third homogeneous coordinate
        "q2": "def apply_h(H, P):\n    P = np.asarray(P, float)\n"
              "    q = np.column_stack([P, np.ones(len(P))]) @ np.asarray(H, float).T\n"
              "    return q[:, :2]",
        # the views swapped: F transposed
        "q3": "F_est = mvt.fmatrix(Pb, Pa)",
        # F.T: the epipolar line in the wrong view
        "q4": "l = F.T @ np.array([pa[0], pa[1], 1.0])\nl = l / np.hypot(l[0], l[1])\n"
              "line = tuple(l if l[1] > 0 else -l)",
    },
}

ERRORS = {  # question 1 raises, question 2 imports a package that does not exist
    "q1": "raise ValueError('a bug in the student code')",
    "q2": "import mvt_no_such_package",
}
LOOP = "while True:\n    pass"


def _check_name(source: str) -> str | None:
    m = re.fullmatch(r'\s*grader\.check\("(\w+)"\)\s*', source)
    return m.group(1) if m else None


def answer_cells(nb) -> dict[str, int]:
    """Question name -> index of its answer cell (the cell otter tags, before its check)."""
    out = {}
    for i, cell in enumerate(nb.cells):
        if "otter_answer_cell" in cell.metadata.get("tags", []):
            q = next(_check_name(c.source) for c in nb.cells[i + 1:] if _check_name(c.source))
            out[q] = i
    return out


def strip_markers(source: str) -> str:
    lines = [ln for ln in source.splitlines()
             if ln.strip() not in ("# BEGIN SOLUTION", "# END SOLUTION")]
    return "\n".join(re.sub(r"\s*# SOLUTION\s*$", "", ln) for ln in lines)


def solution_answers(out: Path, name: str) -> dict[str, str]:
    student = nbformat.read(out / "student" / f"{name}.ipynb", 4)
    solution = nbformat.read(out / "solutions" / f"{name}.ipynb", 4)
    assert len(student.cells) == len(solution.cells)
    return {q: strip_markers(solution.cells[i].source) for q, i in answer_cells(student).items()}


def make_submission(out: Path, name: str, answers: dict[str, str], dest: Path) -> Path:
    """The student notebook with the given answer cells filled in (others untouched)."""
    nb = nbformat.read(out / "student" / f"{name}.ipynb", 4)
    for q, i in answer_cells(nb).items():
        if q in answers:
            nb.cells[i].source = answers[q]
    dest.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, dest)
    return dest


def tree_digest(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("coursework")
    t0 = time.monotonic()
    report = tools.build(out, jobs=JOBS)
    return out, report, time.monotonic() - t0


@pytest.fixture(scope="session")
def graded(built, tmp_path_factory):
    out, _, _ = built
    base = tmp_path_factory.mktemp("submissions")
    subs, loops = base / "class", base / "looping"
    kinds = {}
    for name in NAMES:
        ref = solution_answers(out, name)
        qs = list(ref)
        kinds[name] = {"pasted": ref, "untouched": {},
                       "errors": {**ref, **ERRORS}}
        for parity, picked in (("odd", qs[0::2]), ("even", qs[1::2])):
            kinds[name][f"mistakes-{parity}"] = {**ref, **{q: MISTAKES[name][q] for q in picked}}
        for kind, answers in kinds[name].items():
            # the file names do not give the assignment away: grading reads otter's metadata
            make_submission(out, name, answers, subs / name[:2] / f"student-{kind}.ipynb")
        make_submission(out, name, {**ref, qs[0]: LOOP}, loops / f"{name[:2]}-loop.ipynb")
    before = {"class": tree_digest(subs), "looping": tree_digest(loops)}
    results, times = {}, {}

    def run(key, folder, timeout):
        t0 = time.monotonic()
        # relative paths, as `make grade SUB=...` passes them
        results[key] = tools.grade(os.path.relpath(folder), os.path.relpath(out / "autograder"),
                                   base / f"{key}.csv", timeout=timeout, jobs=JOBS)
        times[key] = time.monotonic() - t0

    threads = [threading.Thread(target=run, args=("class", subs, 600.0)),
               threading.Thread(target=run, args=("looping", loops, LOOP_LIMIT))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    after = {"class": tree_digest(subs), "looping": tree_digest(loops)}
    by_file = {r.file: r for r in results["class"] + results["looping"]}
    return {"by_file": by_file, "before": before, "after": after, "base": base,
            "times": times, "results": results}


def result(graded, name: str, kind: str) -> tools.Result:
    key = f"{name[:2]}-loop.ipynb" if kind == "loop" else f"{name[:2]}/student-{kind}.ipynb"
    return graded["by_file"][key]


def test_there_are_six_assignments():
    assert len(NAMES) >= 6
    assert set(NAMES) == set(MISTAKES)


@pytest.mark.parametrize("name", NAMES)
def test_build_and_reference_solution_full_marks(built, name):
    out, report, _ = built
    info = report[name]
    assert 3 <= len(info["questions"]) <= 6
    assert info["solution_score"] == sum(info["questions"].values()) > 0
    assert (out / "student" / f"{name}.ipynb").is_file()
    assert (out / "autograder" / f"{name}.zip").is_file()
    assert set(MISTAKES[name]) == set(info["questions"]), "one mistake per question"


@pytest.mark.parametrize("name", NAMES)
def test_pasted_reference_answers_full_marks(graded, name):
    r = result(graded, name, "pasted")
    assert r.assignment == name
    assert r.points > 0 and r.total == r.points, r.message


@pytest.mark.parametrize("name", NAMES)
def test_untouched_student_notebook_scores_zero_and_runs_to_end(graded, name):
    r = result(graded, name, "untouched")
    assert r.assignment == name and not r.timed_out
    assert r.ran_to_end, r.message
    assert r.points > 0 and r.total == 0
    assert set(r.scores) == set(r.possible), "every question graded"


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("parity", ["odd", "even"])
def test_one_mistake_costs_exactly_that_question(graded, built, name, parity):
    points = built[1][name]["questions"]
    qs = list(points)
    wrong = set(qs[0::2] if parity == "odd" else qs[1::2])
    r = result(graded, name, f"mistakes-{parity}")
    assert r.ran_to_end and not r.timed_out
    for q in qs:
        expected = 0.0 if q in wrong else points[q]
        assert r.scores[q] == expected, f"{q}: {r.scores[q]} != {expected} ({r.message})"
    assert r.total == r.points - sum(points[q] for q in wrong)


def _strings(obj):
    if isinstance(obj, str):
        yield obj
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield k
            yield from _strings(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _strings(v)


def _master_parts(name: str) -> dict[str, list[str]]:
    """The master's code cells sorted into given code, solutions and tests."""
    nb = nbformat.read(ROOT / "coursework" / f"{name}.ipynb", 4)
    parts: dict[str, list[str]] = {"given": [], "solution": [], "test": []}
    block = "given"
    for cell in nb.cells:
        if cell.cell_type == "raw":
            head = cell.source.strip().splitlines()[0]
            block = {"# BEGIN SOLUTION": "solution", "# BEGIN TESTS": "test"}.get(
                head, "given" if head.startswith("# END") else block)
        elif cell.cell_type == "code":
            parts[block].append(cell.source)
    return parts


@pytest.mark.parametrize("name", NAMES)
def test_student_version_has_no_solution_and_no_hidden_test(built, name):
    out = built[0]
    raw = (out / "student" / f"{name}.ipynb").read_text(encoding="utf-8")
    student = nbformat.reads(raw, 4)
    strings = list(_strings(json.loads(raw)))          # cells, metadata and outputs
    text = "\n".join(strings)
    text_lines = {ln.strip() for s in strings for ln in s.splitlines()}
    skeletons = {ln.strip() for i in answer_cells(student).values()
                 for ln in student.cells[i].source.splitlines()}
    parts = _master_parts(name)
    given = {ln.strip() for src in parts["given"] for ln in src.splitlines()}
    solution_lines = {ln.strip() for src in parts["solution"] for ln in strip_markers(src)
                      .splitlines()} - skeletons - given
    solution_lines = {ln for ln in solution_lines if len(ln) >= 10}
    assert solution_lines, "the check must have something to look for"
    leaked = sorted(solution_lines & text_lines)
    assert not leaked, f"solution text in the student notebook: {leaked}"
    hidden = [src for src in parts["test"] if src.lstrip().startswith("# HIDDEN")]
    public = {ln.strip() for src in parts["test"] if src not in hidden for ln in src.splitlines()}
    assert hidden, "every assignment has hidden tests"
    for src in hidden:
        fname = re.search(r"def (\w+)\(", src).group(1)
        assert fname not in text, f"hidden test {fname} in the student notebook"
        lines = {ln.strip() for ln in src.splitlines()} - public - given
        leaked = sorted(ln for ln in lines & text_lines if len(ln) >= 12)
        assert not leaked, f"hidden test text in the student notebook: {leaked}"
    # ... but the hidden tests are in the autograder zip, which is what grades.
    import zipfile

    with zipfile.ZipFile(out / "autograder" / f"{name}.zip") as z:
        zipped = "\n".join(z.read(n).decode() for n in z.namelist() if n.startswith("tests/"))
    for src in hidden:
        assert re.search(r"def (\w+)\(", src).group(1) in zipped


@pytest.mark.parametrize("name", NAMES)
def test_exception_and_missing_import_graded_with_message(graded, built, name):
    points = built[1][name]["questions"]
    r = result(graded, name, "errors")
    assert r.ran_to_end and not r.timed_out
    assert r.scores["q1"] == 0 and r.scores["q2"] == 0
    assert all(r.scores[q] == points[q] for q in points if q not in ERRORS)
    assert "ValueError: a bug in the student code" in r.message
    assert "ModuleNotFoundError" in r.message and "mvt_no_such_package" in r.message


@pytest.mark.parametrize("name", NAMES)
def test_infinite_loop_killed_at_the_limit(graded, name):
    r = result(graded, name, "loop")
    assert r.assignment == name
    assert r.timed_out and r.total == 0 and r.points > 0
    assert "time limit" in r.message
    assert LOOP_LIMIT <= r.seconds < LOOP_LIMIT + 15


@pytest.mark.skipif(not Path("/proc/self/environ").exists(), reason="needs Linux /proc")
def test_no_process_left_behind(graded):
    # The kernels run in sessions of their own and outlive a killed parent as orphans: find
    # them by the private TMPDIR every grading process and its kernel inherit.
    left = []
    for env in Path("/proc").glob("[0-9]*/environ"):
        try:
            if re.search(rb"TMPDIR=[^\0]*mvt-grade-", env.read_bytes()):
                left.append(env.parent.name)
        except OSError:
            continue
    assert left == []


def test_submissions_folder_unchanged(graded):
    assert graded["before"] == graded["after"]
    assert len(graded["before"]["class"]) == 5 * len(NAMES)


def test_csv_has_a_row_per_submission(graded):
    with open(graded["base"] / "class.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 5 * len(NAMES)
    assert {"file", "assignment", "q1", "q2", "q3", "total", "possible", "message"} <= set(rows[0])
    for row in rows:
        r = graded["by_file"][row["file"]]
        assert float(row["total"]) == r.total
        assert sum(float(row[q]) for q in r.scores) == r.total
    with open(graded["base"] / "looping.csv", newline="", encoding="utf-8") as f:
        loops = list(csv.DictReader(f))
    assert all(float(r["total"]) == 0 and "time limit" in r["message"] for r in loops)


def test_unknown_notebook_gets_a_row_not_a_crash(built, tmp_path):
    out = built[0]
    (tmp_path / "subs").mkdir()
    (tmp_path / "subs" / "essay.ipynb").write_text("not a notebook")
    (r,) = tools.grade(tmp_path / "subs", out / "autograder", tmp_path / "g.csv", timeout=60)
    assert r.total == 0 and "unknown assignment" in r.message


def test_grade_rejects_a_missing_folder(built, tmp_path):
    with pytest.raises(ValueError, match="grade: submissions"):
        tools.grade(tmp_path / "nowhere", built[0] / "autograder")


def test_masters_use_public_names_and_no_pdfs():
    for name in NAMES:
        text = (ROOT / "coursework" / f"{name}.ipynb").read_text(encoding="utf-8")
        assert not re.search(r"\bmvt\._", text), f"{name}: a private mvt name"
        assert "export_cell: false" in text and "pdf: false" in text


def test_teachers_page_names_the_docker_route():
    page = (ROOT / "docs" / "coursework.md").read_text(encoding="utf-8")
    for phrase in ("make coursework", "make grade SUB=", "student/", "otter grade",
                   "Docker", "untrusted", "BEGIN QUESTION", "# HIDDEN"):
        assert phrase in page, phrase
