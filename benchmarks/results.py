"""The benchmark results file ``benchmarks/results.json``: summary, writer, reader, comparison.

``make bench`` times every implementation of every group (benchmarks/conftest.py), and this
module turns the medians into one summary per group, prints the table and writes the JSON that
the docs' performance page reads. ``make bench-compare`` runs the benchmarks again into
``.benchmarks/new.json`` and compares that run with the committed file::

    python -m benchmarks.results compare benchmarks/results.json .benchmarks/new.json

This module imports only the standard library, so the unit tests (tests/test_bench_results.py)
check it on made-up numbers without timing anything.

Per group (one operation, size and dtype; the format is shared with the docs, keys may be added,
never renamed or removed):

- ``times_s``: the median time of each implementation (``"mvt"``, ``"mvt-1t"``, ``"cv2"``,
  ``"cv2-1t"``, ``"cv2-1t+conv"``, ``"scipy"``, ``"skimage"``, ...). ``"cv2-1t+conv"`` is
  OpenCV on one thread followed by the conversion of its result to mvt's dtype (float64 where
  OpenCV gives uint8 or float32): the like-for-like time.
- ``peer``: the fastest single-threaded peer (``SINGLE_THREADED_PEERS``, the like-for-like
  OpenCV time in place of the raw one where both exist); ``mvt_ratio`` / ``mvt1t_ratio``: mvt's
  time on the default threads / on one thread over the peer's. mvt-1t is timed only for the
  functions that use threads; for the others mvt runs on one thread and ``mvt1t_ratio`` is
  ``mvt_ratio``.
- ``floor_multiple``: mvt's one-thread time over that of a memory copy of the input image
  (``np.copy``, into fresh memory as the results are): the physical floor.
- added: ``cv2_ratio`` (one thread over like-for-like OpenCV on one thread), ``cv2_raw_ratio``
  (over OpenCV's own output dtype), ``sci_peer`` / ``sci_ratio`` (the best of SciPy and
  scikit-image), ``threads_ratio`` (default threads over one thread), ``copy_s``,
  ``result_floor_multiple`` (over a copy of an array of the result's shape and dtype),
  ``opencv_equivalent`` and ``targets`` (issue 27: ``cv2`` ratio <= 1.5 where OpenCV has the
  operation, ``sci`` ratio < 1, ``threads`` ratio <= 1.1; None where not measured).
- added: ``sequential_times_s``, pytest-benchmark's medians of the implementations that were
  then timed again alternating (benchmarks/common.py, ``alternate``), whose medians are the
  ``times_s`` of those, and ``alternating_rounds``, how many rounds that took (None: no
  implementation was timed alternating).

Regressions (``compare``): the machine is shared by several engineers and its load changes by
the minute. Between two runs the time of a single-threaded function changed by up to 60 % (issue
27), while a ratio of two implementations timed one after the other in the same run moves far
less. So a group is a regression only when both its ratio to the peer (mvt on one thread over
the same run's peer) and mvt's own one-thread time grew by more than ``THRESHOLD`` (30 %); a
change of only one of them is load, and is shown as such.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["OPENCV_EQUIVALENTS", "REQUIRED_KEYS", "SINGLE_THREADED_PEERS", "THRESHOLD",
           "compare", "format_comparison", "format_table", "read_results", "summarise",
           "write_results"]

# the implementations that run on one thread: what "mvt-1t" is compared with
SINGLE_THREADED_PEERS = ("cv2-1t+conv", "cv2-1t", "scipy", "skimage")
SCI = ("scipy", "skimage")

# The operations of `make bench` that OpenCV has (issue 27's 1.5x target applies to these), and
# the OpenCV call each is timed against. The others (iwindow, istretch, igamma, ilabel of a
# multi-level image, yuvread, the spectral functions) are compared with SciPy/scikit-image only.
OPENCV_EQUIVALENTS = {
    "ismooth": "cv2.GaussianBlur",
    "isobel": "cv2.Sobel x2 + cv2.magnitude",
    "ilaplace": "cv2.Laplacian",
    "icanny": "cv2.GaussianBlur + cv2.Canny",
    "ipyramid": "cv2.pyrDown",
    "inormhist": "cv2.equalizeHist",
    "imono": "cv2.cvtColor(RGB2GRAY)",
    "imorph": "cv2.erode / cv2.dilate",
    "iopen": "cv2.morphologyEx(MORPH_OPEN)",
    "irank": "cv2.medianBlur (5x5 square only)",
    "ivar": "cv2.boxFilter + cv2.sqrBoxFilter formula (inexact)",
    "ilabel": "cv2.connectedComponents (binary only)",
    "iblobs": "cv2.connectedComponentsWithStats",
    "kmeans": "cv2.kmeans",
    "iharris": "cv2.cornerHarris + cv2.dilate",
    "ihough": "cv2.HoughLines",
    "imatch": "cv2.matchTemplate(TM_CCOEFF_NORMED)",
    "rgb2xyz": "cv2.cvtColor(RGB2XYZ)",
    "yuv2rgb2": "cv2.cvtColor(YUV2RGB_I420)",
    "homography": "cv2.findHomography",
    "fmatrix": "cv2.findFundamentalMat",
    "homtrans": "cv2.perspectiveTransform",
}

REQUIRED_KEYS = ("name", "operation", "size", "dtype", "peer", "times_s", "mvt_ratio",
                 "mvt1t_ratio", "floor_multiple")
TOP_KEYS = ("date", "commit", "cpu", "machine", "simd", "python", "groups")

THRESHOLD = 0.30
TARGET_CV2 = 1.5
TARGET_SCI = 1.0
TARGET_THREADS = 1.10


def _ratio(a: float | None, b: float | None) -> float | None:
    if a is None or b is None or not b > 0:
        return None
    return a / b


def _round(x: float | None, digits: int = 4) -> float | None:
    if x is None:
        return None
    return float(f"{x:.{digits}g}")


def summarise(records: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One summary per group from the benchmark records.

    Parameters
    ----------
    records : iterable of mappings
        One per benchmark: ``group`` (str), ``lib`` (str), ``median_s`` (float), and optionally
        ``operation``, ``size``, ``dtype``, ``copy_s`` (a memory copy of the input) and
        ``result_copy_s`` (a copy of the result), which the mvt records carry, and
        ``sequential_median_s`` and ``rounds`` where ``median_s`` was timed alternating.

    Returns
    -------
    list of dict
        The groups, sorted by name, in the format of the module documentation. A group without
        an ``"mvt"`` time is left out (there is nothing to compare).
    """
    groups: dict[str, dict[str, Any]] = {}
    for r in records:
        g = groups.setdefault(r["group"], {"times": {}, "info": {}, "seq": {}})
        g["times"][r["lib"]] = float(r["median_s"])
        if r.get("sequential_median_s") is not None:
            g["seq"][r["lib"]] = float(r["sequential_median_s"])
            g["info"]["rounds"] = r.get("rounds")
        for key in ("operation", "size", "dtype", "copy_s", "result_copy_s"):
            if r.get(key) is not None and (key not in g["info"] or r["lib"].startswith("mvt")):
                g["info"][key] = r[key]
    out = []
    for name in sorted(groups):
        times, info = groups[name]["times"], groups[name]["info"]
        if "mvt" not in times:
            continue
        t_mvt = times["mvt"]
        threaded = "mvt-1t" in times
        t_1t = times["mvt-1t"] if threaded else t_mvt
        peers = {lib: t for lib, t in times.items() if lib in SINGLE_THREADED_PEERS}
        if "cv2-1t+conv" in peers:
            peers.pop("cv2-1t", None)  # like for like replaces the raw time
        peer = min(peers, key=peers.__getitem__) if peers else None
        t_peer = peers.get(peer) if peer else None
        cv2_lfl = times.get("cv2-1t+conv", times.get("cv2-1t"))
        sci = {lib: times[lib] for lib in SCI if lib in times}
        sci_peer = min(sci, key=sci.__getitem__) if sci else None
        operation = info.get("operation") or name.split()[0]
        has_cv2 = operation in OPENCV_EQUIVALENTS and cv2_lfl is not None
        copy_s = info.get("copy_s")
        g = {
            "name": name,
            "operation": operation,
            "size": info.get("size"),
            "dtype": info.get("dtype"),
            "peer": peer,
            "times_s": {lib: _round(t) for lib, t in sorted(times.items())},
            "mvt_ratio": _round(_ratio(t_mvt, t_peer), 3),
            "mvt1t_ratio": _round(_ratio(t_1t, t_peer), 3),
            "floor_multiple": _round(_ratio(t_1t, copy_s), 3),
            "threaded": threaded,
            "cv2_ratio": _round(_ratio(t_1t, cv2_lfl), 3),
            "cv2_raw_ratio": _round(_ratio(t_1t, times.get("cv2-1t")), 3),
            "sci_peer": sci_peer,
            "sci_ratio": _round(_ratio(t_1t, sci.get(sci_peer) if sci_peer else None), 3),
            "threads_ratio": _round(_ratio(t_mvt, t_1t), 3) if threaded else None,
            "copy_s": _round(copy_s),
            "result_floor_multiple": _round(_ratio(t_1t, info.get("result_copy_s")), 3),
            "opencv_equivalent": operation in OPENCV_EQUIVALENTS,
            "alternating_rounds": info.get("rounds"),
            "sequential_times_s": {lib: _round(t) for lib, t in
                                   sorted(groups[name]["seq"].items())},
        }
        g["targets"] = {
            "cv2": (g["cv2_ratio"] <= TARGET_CV2) if has_cv2 else None,
            "sci": (g["sci_ratio"] < TARGET_SCI) if g["sci_ratio"] is not None else None,
            "threads": (g["threads_ratio"] <= TARGET_THREADS) if threaded else None,
        }
        out.append(g)
    return out


def write_results(path: str | os.PathLike, groups: Sequence[Mapping[str, Any]],
                  meta: Mapping[str, Any]) -> None:
    """Write the results file atomically (a temporary file in the same folder, then renamed).

    ``meta`` gives ``date``, ``commit``, ``cpu``, ``machine``, ``simd`` and ``python``.
    """
    missing = [k for k in TOP_KEYS[:-1] if k not in meta]
    if missing:
        raise ValueError(f"write_results: argument 'meta' lacks {missing}")
    for g in groups:
        lacking = [k for k in REQUIRED_KEYS if k not in g]
        if lacking:
            raise ValueError(f"write_results: group {g.get('name')!r} lacks {lacking}")
    doc = {k: meta[k] for k in TOP_KEYS[:-1]}
    doc.update({k: v for k, v in meta.items() if k not in doc})
    doc["groups"] = [dict(g) for g in groups]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    from mvt.io._format import atomic_write  # the file keeps its mode (mkstemp's is 0600)

    with atomic_write(path, "w") as f:
        json.dump(doc, f, indent=1, allow_nan=False)
        f.write("\n")


def read_results(path: str | os.PathLike) -> dict[str, Any]:
    """Read and check a results file; ValueError names the file and what is wrong."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ValueError(f"read_results: {path} is not JSON: {e}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"read_results: {path} does not hold an object")
    missing = [k for k in TOP_KEYS if k not in doc]
    if missing:
        raise ValueError(f"read_results: {path} lacks {missing}")
    for i, g in enumerate(doc["groups"]):
        lacking = [k for k in REQUIRED_KEYS if k not in g]
        if lacking:
            raise ValueError(f"read_results: {path}: group {i} ({g.get('name')!r}) lacks "
                             f"{lacking}")
    return doc


def compare(old: Mapping[str, Any], new: Mapping[str, Any],
            threshold: float = THRESHOLD) -> list[dict[str, Any]]:
    """Compare two results documents, group by group (those in both).

    Returns one row per common group: ``name``, ``old_s`` / ``new_s`` (mvt's one-thread time),
    ``time_change`` and ``ratio_change`` (new / old - 1, the ratio being ``mvt1t_ratio``),
    and ``status``: ``"regression"`` when both grew by more than ``threshold``, ``"faster"``
    when both fell by more than ``threshold / (1 + threshold)`` (the same factor the other
    way), else ``"same"``. Groups in one file only get the status ``"new"`` or ``"gone"``.
    """
    def by_name(doc):
        return {g["name"]: g for g in doc["groups"]}

    a, b = by_name(old), by_name(new)
    rows = []
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b:
            rows.append({"name": name, "status": "new" if name in b else "gone"})
            continue
        ga, gb = a[name], b[name]

        def one_thread(g):
            t = g["times_s"]
            return t.get("mvt-1t", t.get("mvt"))

        ta, tb = one_thread(ga), one_thread(gb)
        ra, rb = ga.get("mvt1t_ratio"), gb.get("mvt1t_ratio")
        dt = tb / ta - 1 if ta and tb else None
        dr = rb / ra - 1 if ra and rb else None
        down = threshold / (1 + threshold)
        status = "same"
        if dt is not None and dt > threshold and (dr is None or dr > threshold):
            status = "regression"
        elif dt is not None and dt < -down and (dr is None or dr < -down):
            status = "faster"
        rows.append({"name": name, "old_s": ta, "new_s": tb, "time_change": dt,
                     "ratio_change": dr, "old_ratio": ra, "new_ratio": rb, "status": status})
    return rows


def _pct(x: float | None) -> str:
    return "" if x is None else f"{x * 100:+.0f}%"


def _num(x: float | None, fmt: str = "6.2f") -> str:
    return " " * len(format(1.0, fmt)) if x is None else format(x, fmt)


def format_comparison(rows: Sequence[Mapping[str, Any]], threshold: float = THRESHOLD) -> str:
    """The comparison as a text table, regressions first."""
    order = {"regression": 0, "faster": 1, "same": 2, "new": 3, "gone": 4}
    lines = [f"{'group':<46} {'old ms':>9} {'new ms':>9} {'time':>6} {'ratio old':>9} "
             f"{'new':>6} {'change':>6}  status (threshold {threshold:.0%} on both)"]
    for r in sorted(rows, key=lambda r: (order[r["status"]], r["name"])):
        if r["status"] in ("new", "gone"):
            lines.append(f"{r['name']:<46} {'':>9} {'':>9} {'':>6} {'':>9} {'':>6} {'':>6}  "
                         f"{r['status']}")
            continue
        lines.append(f"{r['name']:<46} {r['old_s'] * 1e3:9.3f} {r['new_s'] * 1e3:9.3f} "
                     f"{_pct(r['time_change']):>6} {_num(r['old_ratio'], '9.2f')} "
                     f"{_num(r['new_ratio'])} {_pct(r['ratio_change']):>6}  {r['status']}")
    n = sum(r["status"] == "regression" for r in rows)
    lines.append(f"{n} regression(s) among {len(rows)} groups")
    return "\n".join(lines)


def format_table(groups: Sequence[Mapping[str, Any]]) -> str:
    """The summary table that ``make bench`` prints (one line per group)."""
    head = (f"{'group':<46} {'mvt ms':>9} {'1t ms':>9} {'cv2-1t':>7} {'(raw)':>6} "
            f"{'sci':>6} {'thr/1t':>6} {'floor':>6}  peer / misses")
    lines = [head, "ratios: mvt-1t / like-for-like cv2-1t (raw: over OpenCV's own dtype), "
             "mvt-1t / best of SciPy+skimage, mvt / mvt-1t; floor: mvt-1t / copy of the input"]
    for g in groups:
        t = g["times_s"]
        miss = [k for k, ok in g.get("targets", {}).items() if ok is False]
        raw = g.get("cv2_raw_ratio") if "cv2-1t+conv" in t else None
        lines.append(
            f"{g['name']:<46} {t['mvt'] * 1e3:9.3f} "
            f"{(t['mvt-1t'] * 1e3) if 'mvt-1t' in t else float('nan'):9.3f} "
            f"{_num(g.get('cv2_ratio'), '7.2f')} {_num(raw)} {_num(g.get('sci_ratio'))} "
            f"{_num(g.get('threads_ratio'))} {_num(g.get('floor_multiple'), '6.1f')}  "
            f"{g['peer'] or '-'}{'  MISS ' + ','.join(miss) if miss else ''}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.results",
                                description="Show or compare benchmark results files.")
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare", help="compare a new run with the committed results")
    c.add_argument("old")
    c.add_argument("new")
    c.add_argument("--threshold", type=float, default=THRESHOLD,
                   help="relative growth of both the time and the ratio that is a regression")
    s = sub.add_parser("show", help="print the summary table of a results file")
    s.add_argument("path")
    args = p.parse_args(argv)
    if args.cmd == "show":
        doc = read_results(args.path)
        print(f"{doc['date']}  {doc['commit'][:10]}  {doc['cpu']}  simd {doc['simd']}")
        print(format_table(doc["groups"]))
        return 0
    rows = compare(read_results(args.old), read_results(args.new), args.threshold)
    print(format_comparison(rows, args.threshold))
    return 1 if any(r["status"] == "regression" for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
