"""Build and grade the mvt coursework (otter-grader 7), offline and without Docker.

``build`` turns every master notebook ``coursework/NN-name.ipynb`` into::

    OUT/student/NN-name.ipynb       the notebook to hand out (no solutions, no hidden tests)
    OUT/autograder/NN-name.zip      otter's autograder (all tests), for grading
    OUT/solutions/NN-name.ipynb     the reference solution (teachers only)
    OUT/build.json                  per assignment: questions, points, the solution's score, times

and fails unless the reference solution scores 100 %. ``grade`` grades a folder of submitted
notebooks against those zips and writes a CSV (file, assignment, score per question, total,
possible, message). Each submission is graded in its own process, killed with everything it
started when it exceeds the time limit (scored 0 with the reason), on a copy of the folder, so
the submissions are never modified.

Local grading runs student code with the teacher's permissions, in the teacher's environment:
use otter's Docker grading (``otter grade``) for untrusted work (docs/coursework.md).

Usage::

    python coursework/tools.py build [--out build/coursework] [--jobs N] [NAME ...]
    python coursework/tools.py grade SUBMISSIONS [--autograders build/coursework/autograder]
                                    [--csv build/coursework/grades.csv] [--timeout 300] [--jobs N]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DEFAULT_OUT = ROOT / "build" / "coursework"
DEFAULT_TIMEOUT = 300.0

__all__ = ["Result", "build", "grade", "grade_files", "masters", "write_csv"]


@dataclass
class Result:
    """The grade of one submission.

    ``scores`` maps question name to points scored, ``possible`` question name to points
    available; ``message`` says what went wrong (failed questions, cell errors, time limit).
    """

    file: str
    assignment: str = ""
    scores: dict[str, float] = field(default_factory=dict)
    possible: dict[str, float] = field(default_factory=dict)
    message: str = ""
    seconds: float = 0.0
    ran_to_end: bool = False
    timed_out: bool = False

    @property
    def total(self) -> float:
        return float(sum(self.scores.values()))

    @property
    def points(self) -> float:
        return float(sum(self.possible.values()))


def masters(names: list[str] | None = None) -> list[Path]:
    """The master notebooks ``coursework/NN-*.ipynb``, all or those whose stem is in ``names``."""
    found = sorted(HERE.glob("[0-9][0-9]-*.ipynb"))
    if names:
        unknown = set(names) - {p.stem for p in found}
        if unknown:
            raise ValueError(f"masters: no assignment named {sorted(unknown)}; "
                             f"there are {[p.stem for p in found]}")
        found = [p for p in found if p.stem in names]
    return found


def _child_env(tmp: Path | None = None) -> dict[str, str]:
    """Environment of the otter processes: mvt importable, one thread each, private TMPDIR."""
    env = dict(os.environ)
    # Several submissions run at once: one kernel thread each keeps the cores from being
    # oversubscribed (CONVENTIONS 5, threads).
    env["MVT_NUM_THREADS"] = "1"
    env.setdefault("MPLBACKEND", "Agg")
    env["PYDEVD_DISABLE_FILE_VALIDATION"] = "1"
    if tmp is not None:
        # otter makes its working folders with tempfile: a killed run must not leave them in /tmp.
        env["TMPDIR"] = str(tmp)
    probe = subprocess.run([sys.executable, "-c", "import mvt"], env=env,
                           capture_output=True, cwd=tempfile.gettempdir())
    if probe.returncode != 0 and (ROOT / "mvt" / "__init__.py").is_file():
        # A source checkout used without installing (tests run with pytest's pythonpath).
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    return env


def _descendants(pid: int) -> list[int]:
    """Every process started by ``pid``, however deep (Jupyter kernels start a new session)."""
    try:
        import psutil

        return [p.pid for p in psutil.Process(pid).children(recursive=True)]
    except ImportError:
        pass
    except Exception:  # the process is already gone
        return []
    parents: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parents.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = [], [pid]
    while todo:
        for child in parents.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def _kill_tree(proc: subprocess.Popen) -> None:
    pids = _descendants(proc.pid)
    for pid in [proc.pid, *pids]:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def _run(cmd: list[str], env: dict[str, str], timeout: float, cwd: Path) -> tuple[int | None, str]:
    """Run ``cmd``; kill it and its descendants after ``timeout`` s. (returncode or None, log)."""
    log = cwd / f"log-{os.getpid()}-{time.monotonic_ns()}.txt"
    with open(log, "wb") as out:
        proc = subprocess.Popen(cmd, env=env, cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            rc: int | None = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill_tree(proc)
            rc = None
        finally:
            # A finished run can still leave its kernel behind for a moment.
            if proc.poll() is None:
                _kill_tree(proc)
    text = log.read_text(errors="replace")
    log.unlink()
    return rc, text


def _grade_one(submission: str, zip_path: str, out_json: str) -> None:
    """Child process: grade one notebook with otter and write the result as JSON."""
    import otter.api

    result: dict = {"scores": {}, "possible": {}, "failures": {}, "errors": []}
    graded = otter.api.grade_submission(submission, zip_path, quiet=True)
    for name, test_file in sorted(graded.results.items()):
        result["scores"][name] = float(test_file.score)
        result["possible"][name] = float(test_file.possible)
        failed = [r.message for r in test_file.test_case_results if not r.passed]
        if failed:
            lines = [ln for ln in (failed[0] or "").strip().splitlines() if ln.strip()]
            result["failures"][name] = lines[-1] if lines else "failed"
    nb = graded.notebook
    code = [c for c in nb.cells if c.cell_type == "code"] if nb is not None else []
    result["ran_to_end"] = bool(code) and all(c.get("execution_count") for c in code)
    for cell in code:
        if re.match(r'\s*(# Initialize Otter|grader\.check\()', cell.source):
            # otter's own cells: a renamed notebook fails otter.Notebook(...), which does
            # not matter for grading (the tests run at the end) and is not the student's error
            continue
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                first = (cell.source.strip().splitlines() or [""])[0][:40]
                result["errors"].append(
                    f"{out.get('ename')}: {out.get('evalue')} (in the cell {first!r})")
    Path(out_json).write_text(json.dumps(result))


def _assignment_of(path: Path, known: set[str]) -> str:
    """The assignment a submission belongs to: otter's metadata, else its file name."""
    try:
        meta = json.loads(path.read_text(encoding="utf-8")).get("metadata", {})
        name = meta.get("otter", {}).get("assignment_name")
        if name in known:
            return name
    except (ValueError, UnicodeDecodeError, AttributeError):
        pass
    matches = [k for k in known if path.stem.startswith(k) or k in path.stem]
    return matches[0] if len(matches) == 1 else ""


def grade_files(tasks: list[tuple[Path, str, float]], autograders: Path, jobs: int | None = None,
                labels: list[str] | None = None) -> list[Result]:
    """Grade ``(notebook, assignment, timeout)`` tasks, ``jobs`` at a time, in subprocesses.

    The notebooks must already be copies: otter reads them and this function never writes to
    them. Returns one :class:`Result` per task, in order.
    """
    jobs = jobs or os.cpu_count() or 1
    labels = labels or [str(t[0]) for t in tasks]
    # The grading processes run in a folder of their own: relative paths would miss.
    autograders = Path(autograders).resolve()
    tasks = [(Path(nb).resolve(), a, t) for nb, a, t in tasks]
    work = Path(tempfile.mkdtemp(prefix="mvt-grade-"))
    try:
        env = _child_env(work)

        def one(i: int) -> Result:
            nb, assignment, timeout = tasks[i]
            res = Result(file=labels[i], assignment=assignment)
            zip_path = autograders / f"{assignment}.zip"
            if not assignment or not zip_path.is_file():
                res.message = ("unknown assignment: no autograder zip in " + str(autograders)
                               if not assignment else f"no autograder {zip_path}")
                return res
            with zipfile.ZipFile(zip_path) as z:
                for name in z.namelist():
                    m = re.fullmatch(r"tests/(\w+)\.py", name)
                    if m:
                        text = z.read(name).decode()
                        pts = re.search(r"^points = ([0-9.]+)", text, flags=re.M)
                        res.possible[m.group(1)] = float(pts.group(1)) if pts else 0.0
            res.possible = dict(sorted(res.possible.items(), key=lambda kv: (len(kv[0]), kv[0])))
            res.scores = dict.fromkeys(res.possible, 0.0)
            out = work / f"result-{i}.json"
            t0 = time.monotonic()
            rc, log = _run([sys.executable, str(Path(__file__).resolve()), "_grade_one",
                            str(nb), str(zip_path), str(out)], env, timeout, work)
            res.seconds = round(time.monotonic() - t0, 2)
            if rc is None:
                res.timed_out = True
                res.message = f"killed at the time limit of {timeout:g} s: scored 0"
                return res
            if rc != 0 or not out.is_file():
                tail = [ln for ln in log.strip().splitlines() if ln.strip()][-1:] or ["no output"]
                res.message = f"grading failed: {tail[0]}"
                return res
            data = json.loads(out.read_text())
            res.scores.update(data["scores"])
            res.possible.update(data["possible"])
            res.ran_to_end = data["ran_to_end"]
            parts = [f"{q}: {msg}" for q, msg in data["failures"].items()]
            parts += data["errors"]
            res.message = "; ".join(parts)
            return res

        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            return list(pool.map(one, range(len(tasks))))
    finally:
        shutil.rmtree(work, ignore_errors=True)


def grade(submissions: str | os.PathLike, autograders: str | os.PathLike = DEFAULT_OUT /
          "autograder", csv_path: str | os.PathLike | None = None,
          timeout: float = DEFAULT_TIMEOUT, jobs: int | None = None) -> list[Result]:
    """Grade every ``*.ipynb`` under ``submissions`` (recursively) and write the CSV.

    The folder is copied first and only the copy is graded, so it is left byte for byte as it
    was. Each notebook's assignment is read from otter's metadata (``assignment_name``), else
    from its file name. Returns the results sorted by file name.
    """
    src = Path(submissions)
    if not src.is_dir():
        raise ValueError(f"grade: submissions must be a folder, got {str(src)!r}")
    autograders = Path(autograders)
    known = {p.stem for p in autograders.glob("*.zip")}
    if not known:
        raise ValueError(f"grade: no autograder zips in {str(autograders)!r}: "
                         "run `make coursework`")
    with tempfile.TemporaryDirectory(prefix="mvt-submissions-") as tmp:
        copy = Path(tmp) / "submissions"
        shutil.copytree(src, copy, symlinks=True)
        files = sorted(p for p in copy.rglob("*.ipynb")
                       if p.is_file() and ".ipynb_checkpoints" not in p.parts)
        labels = [str(p.relative_to(copy)) for p in files]
        tasks = [(p, _assignment_of(p, known), timeout) for p in files]
        results = grade_files(tasks, autograders, jobs, labels)
    if csv_path is not None:
        write_csv(results, csv_path)
    return results


def write_csv(results: list[Result], path: str | os.PathLike) -> Path:
    """Write the results as CSV (one row per submission), atomically."""
    path = Path(path)
    questions = sorted({q for r in results for q in r.possible},
                       key=lambda q: (len(q), q))
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(["file", "assignment", *questions, "total", "possible", "percent",
                        "seconds", "message"])
            for r in results:
                w.writerow([r.file, r.assignment,
                            *[f"{r.scores[q]:g}" if q in r.scores else "" for q in questions],
                            f"{r.total:g}", f"{r.points:g}",
                            f"{100 * r.total / r.points:.1f}" if r.points else "0.0",
                            f"{r.seconds:.1f}", r.message])
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _build_one(master: Path, out: Path, env: dict[str, str], timeout: float) -> dict:
    name = master.stem
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix=f"mvt-assign-{name}-") as tmp:
        dist = Path(tmp) / "dist"
        # The solution is graded below, with a time limit, instead of by otter assign.
        rc, log = _run([sys.executable, "-m", "otter", "assign", "--no-pdfs", "--no-run-tests",
                        str(master), str(dist)], env, timeout, Path(tmp))
        if rc != 0:
            raise RuntimeError(f"build: otter assign failed for {name}:\n{log}")
        zips = sorted((dist / "autograder").glob("*-autograder_*.zip"))
        if len(zips) != 1:
            raise RuntimeError(f"build: expected one autograder zip for {name}, found {zips}")
        for sub in ("student", "autograder", "solutions"):
            (out / sub).mkdir(parents=True, exist_ok=True)
        shutil.copyfile(dist / "student" / f"{name}.ipynb", out / "student" / f"{name}.ipynb")
        shutil.copyfile(zips[0], out / "autograder" / f"{name}.zip")
        shutil.copyfile(dist / "autograder" / f"{name}.ipynb",
                        out / "solutions" / f"{name}.ipynb")
    assign_s = time.monotonic() - t0
    with tempfile.TemporaryDirectory(prefix=f"mvt-solution-{name}-") as tmp:
        copy = Path(tmp) / f"{name}.ipynb"
        shutil.copyfile(out / "solutions" / f"{name}.ipynb", copy)
        (res,) = grade_files([(copy, name, timeout)], out / "autograder", jobs=1)
    if res.points == 0 or res.total != res.points:
        raise RuntimeError(f"build: the reference solution of {name} scores {res.total:g} of "
                           f"{res.points:g}: {res.message}")
    return {"questions": res.possible, "solution_score": res.total,
            "assign_seconds": round(assign_s, 2), "solution_seconds": res.seconds}


def build(out: str | os.PathLike = DEFAULT_OUT, names: list[str] | None = None,
          jobs: int | None = None, timeout: float = DEFAULT_TIMEOUT) -> dict[str, dict]:
    """Build student notebooks and autograder zips for every master (or ``names``) into ``out``.

    Raises RuntimeError if otter assign fails or a reference solution scores under 100 %.
    Returns (and writes to ``out/build.json``) per assignment its questions with their points,
    the solution's score and the times taken.
    """
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    todo = masters(names)
    env = _child_env()
    jobs = jobs or os.cpu_count() or 1
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        done = dict(zip([m.stem for m in todo],
                        pool.map(lambda m: _build_one(m, out, env, timeout), todo),
                        strict=True))
    report_path = out / "build.json"
    report = json.loads(report_path.read_text()) if report_path.is_file() else {}
    report.update(done)
    tmp = report_path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(report, indent=1, sort_keys=True))
    os.replace(tmp, report_path)
    return done


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["_grade_one"]:
        _grade_one(*argv[1:4])
        return 0
    ap = argparse.ArgumentParser(prog="coursework/tools.py", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("build", help="student notebooks and autograder zips")
    b.add_argument("names", nargs="*", help="assignments (default: all)")
    b.add_argument("--out", default=str(DEFAULT_OUT))
    b.add_argument("--jobs", type=int, default=None)
    g = sub.add_parser("grade", help="grade a folder of submitted notebooks into a CSV")
    g.add_argument("submissions")
    g.add_argument("--autograders", default=str(DEFAULT_OUT / "autograder"))
    g.add_argument("--csv", default=str(DEFAULT_OUT / "grades.csv"))
    g.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT,
                   help="seconds per submission (default %(default)s)")
    g.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args(argv)
    if args.cmd == "build":
        t0 = time.monotonic()
        done = build(args.out, args.names or None, args.jobs)
        for name, info in done.items():
            pts = ", ".join(f"{q} {p:g}" for q, p in info["questions"].items())
            print(f"{name}: solution {info['solution_score']:g}/"
                  f"{sum(info['questions'].values()):g} ({pts})")
        print(f"built {len(done)} assignments into {args.out} in {time.monotonic() - t0:.0f} s")
        return 0
    results = grade(args.submissions, args.autograders, args.csv, args.timeout, args.jobs)
    for r in results:
        print(f"{r.file}: {r.total:g}/{r.points:g} {r.message}")
    print(f"graded {len(results)} submissions: {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
