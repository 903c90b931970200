"""benchmarks/results.py on made-up numbers: the summary, the JSON writer and reader, the
comparison of two runs (no timing here)."""

from __future__ import annotations

import json

import pytest

from benchmarks import results as R


def _records():
    # group A: threaded, OpenCV returns uint8 (like-for-like row present), SciPy slower
    a = "ismooth sigma=2 2048 uint8"
    yield {"group": a, "lib": "mvt", "median_s": 0.006, "operation": "ismooth", "size": 2048,
           "dtype": "uint8", "copy_s": 0.002, "result_copy_s": 0.008}
    yield {"group": a, "lib": "mvt-1t", "median_s": 0.010, "copy_s": 0.002}
    yield {"group": a, "lib": "cv2", "median_s": 0.003}
    yield {"group": a, "lib": "cv2-1t", "median_s": 0.005}
    yield {"group": a, "lib": "cv2-1t+conv", "median_s": 0.008}
    yield {"group": a, "lib": "scipy", "median_s": 0.080}
    yield {"group": a, "lib": "skimage", "median_s": 0.090}
    # group B: no threads, no OpenCV, slower than SciPy
    b = "iwindow np.mean 5x5 2048 float64"
    yield {"group": b, "lib": "mvt", "median_s": 0.030, "copy_s": 0.010}
    yield {"group": b, "lib": "scipy", "median_s": 0.020}
    # group C: only peers (no mvt): left out
    yield {"group": "other", "lib": "scipy", "median_s": 1.0}


def test_summarise_ratios_and_targets():
    groups = R.summarise(_records())
    assert [g["name"] for g in groups] == ["ismooth sigma=2 2048 uint8",
                                           "iwindow np.mean 5x5 2048 float64"]
    a, b = groups
    # the like-for-like OpenCV time (8 ms) is the peer, not the raw 5 ms
    assert a["peer"] == "cv2-1t+conv"
    assert a["mvt_ratio"] == pytest.approx(0.75)
    assert a["mvt1t_ratio"] == pytest.approx(1.25)
    assert a["cv2_ratio"] == pytest.approx(1.25)
    assert a["cv2_raw_ratio"] == pytest.approx(2.0)
    assert a["sci_peer"] == "scipy" and a["sci_ratio"] == pytest.approx(0.125)
    assert a["threads_ratio"] == pytest.approx(0.6)
    assert a["floor_multiple"] == pytest.approx(5.0)
    assert a["result_floor_multiple"] == pytest.approx(1.25)
    assert (a["size"], a["dtype"], a["operation"]) == (2048, "uint8", "ismooth")
    assert a["targets"] == {"cv2": True, "sci": True, "threads": True}
    # no mvt-1t: mvt ran on one thread, the two ratios are the same
    assert b["mvt1t_ratio"] == b["mvt_ratio"] == pytest.approx(1.5)
    assert b["threads_ratio"] is None
    assert b["targets"] == {"cv2": None, "sci": False, "threads": None}
    assert b["operation"] == "iwindow" and not b["opencv_equivalent"]


def test_summarise_misses_the_cv2_target():
    recs = [{"group": "irank median 5x5 2048 uint8", "lib": "mvt", "median_s": 0.016},
            {"group": "irank median 5x5 2048 uint8", "lib": "cv2-1t", "median_s": 0.010}]
    (g,) = R.summarise(recs)
    assert g["cv2_ratio"] == pytest.approx(1.6)
    assert g["targets"]["cv2"] is False
    assert g["floor_multiple"] is None  # no copy time recorded


META = {"date": "2026-12-18T04:00:00Z", "commit": "abc123", "cpu": "Some CPU",
        "machine": "2 cores, 24 GiB, Linux", "simd": "avx2", "python": "3.11.7"}


def test_write_read_round_trip(tmp_path):
    groups = R.summarise(_records())
    path = tmp_path / "sub" / "results.json"
    R.write_results(path, groups, {**META, "load_average": [3.0, 2.0, 1.0]})
    doc = json.loads(path.read_text())
    # the shared format: these top-level keys and, per group, these keys
    for key in ("date", "commit", "cpu", "machine", "simd", "python", "groups"):
        assert key in doc
    assert doc["load_average"] == [3.0, 2.0, 1.0]
    g = doc["groups"][0]
    assert g["times_s"] == {"cv2": 0.003, "cv2-1t": 0.005, "cv2-1t+conv": 0.008, "mvt": 0.006,
                            "mvt-1t": 0.01, "scipy": 0.08, "skimage": 0.09}
    assert R.read_results(path) == doc
    assert [p.name for p in path.parent.iterdir()] == ["results.json"]  # no temporary left


def test_write_refuses_incomplete(tmp_path):
    with pytest.raises(ValueError, match="meta"):
        R.write_results(tmp_path / "r.json", [], {"date": "x"})
    with pytest.raises(ValueError, match="lacks"):
        R.write_results(tmp_path / "r.json", [{"name": "g"}], META)
    assert not (tmp_path / "r.json").exists()


def test_read_refuses_bad_files(tmp_path):
    p = tmp_path / "r.json"
    p.write_text("{not json")
    with pytest.raises(ValueError, match="not JSON"):
        R.read_results(p)
    p.write_text(json.dumps({**META, "groups": [{"name": "g", "peer": None}]}))
    with pytest.raises(ValueError, match="group 0"):
        R.read_results(p)


def _doc(groups):
    return {**META, "groups": groups}


def _g(name, t1, ratio):
    return {"name": name, "operation": name, "size": 2048, "dtype": "uint8", "peer": "cv2-1t",
            "times_s": {"mvt": t1, "mvt-1t": t1, "cv2-1t": t1 / ratio}, "mvt_ratio": ratio,
            "mvt1t_ratio": ratio, "floor_multiple": 3.0}


def test_compare_statuses():
    old = _doc([_g("slower", 0.010, 1.0), _g("load", 0.010, 1.0), _g("faster", 0.010, 1.0),
                _g("same", 0.010, 1.0), _g("gone", 0.010, 1.0)])
    new = _doc([_g("slower", 0.014, 1.4),   # both +40 %: regression
                _g("load", 0.016, 1.05),    # time +60 %, ratio +5 %: the machine, not mvt
                _g("faster", 0.007, 0.7),   # both -30 %
                _g("same", 0.0105, 1.05),
                _g("new", 0.001, 0.5)])
    rows = {r["name"]: r for r in R.compare(old, new)}
    assert {k: r["status"] for k, r in rows.items()} == {
        "slower": "regression", "load": "same", "faster": "faster", "same": "same",
        "gone": "gone", "new": "new"}
    assert rows["slower"]["time_change"] == pytest.approx(0.4)
    assert rows["slower"]["ratio_change"] == pytest.approx(0.4)
    text = R.format_comparison(list(rows.values()))
    assert text.splitlines()[1].startswith("slower")  # regressions first
    assert "1 regression(s) among 6 groups" in text


def test_compare_threshold_and_cli(tmp_path, capsys):
    old = _doc([_g("g", 0.010, 1.0)])
    new = _doc([_g("g", 0.012, 1.2)])
    assert R.compare(old, new)[0]["status"] == "same"
    assert R.compare(old, new, threshold=0.1)[0]["status"] == "regression"
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(old))
    b.write_text(json.dumps(new))
    assert R.main(["compare", str(a), str(b)]) == 0
    assert R.main(["compare", str(a), str(b), "--threshold", "0.1"]) == 1
    assert "regression" in capsys.readouterr().out


def test_table_marks_misses():
    groups = R.summarise([{"group": "irank median 5x5 2048 uint8", "lib": "mvt",
                           "median_s": 0.02},
                          {"group": "irank median 5x5 2048 uint8", "lib": "cv2-1t",
                           "median_s": 0.01}])
    line = R.format_table(groups).splitlines()[-1]
    assert line.startswith("irank median 5x5 2048 uint8") and "MISS cv2" in line


def _fake(lib, cost, order, now, state=None):
    """A call that costs ``cost`` seconds of the fake clock, more as the machine slows down
    (1 % per call made so far), and records its name (and, with ``state``, the thread
    setting it ran with)."""
    def f():
        order.append(lib if state is None else (lib, state["threads"]))
        now[0] += cost * (1 + len(order) / 100)
    return f


def test_alternate_interleaves_so_drift_cancels():
    from benchmarks import common as C

    order, now = [], [0.0]
    costs = {"mvt-1t": 2e-3, "cv2-1t": 1e-3, "scipy": 1e-1, "cv2": 1e-3}
    calls = {("g", lib): C._Call(_fake(lib, c, order, now), (), {}, None)
             for lib, c in costs.items()}
    got = C.alternate({("g", lib): c for lib, c in costs.items()}, budget_s=0.061, calls=calls,
                      clock=lambda: now[0])
    # SciPy is 50x slower than mvt, and OpenCV's thread pool would slow the next call: both
    # left to pytest-benchmark's time, never called here
    assert set(got) == {("g", "mvt-1t"), ("g", "cv2-1t")}
    assert "scipy" not in order and "cv2" not in order
    rounds = got[("g", "mvt-1t")][1]
    assert rounds == 20                      # 61 ms over 3 ms per round
    warm, timed = order[:2], order[2:]
    assert sorted(warm) == ["cv2-1t", "mvt-1t"] and len(timed) == 2 * rounds
    assert all(sorted(timed[2 * k:2 * k + 2]) == ["cv2-1t", "mvt-1t"] for k in range(rounds))
    assert timed[0] != timed[2]              # the first of a round rotates
    # the machine slowed by 40 % during the run; timed in turn, the ratio stays 2
    assert got[("g", "mvt-1t")][0] / got[("g", "cv2-1t")][0] == pytest.approx(2.0, rel=0.02)


def test_alternate_repeats_short_calls_and_sets_threads():
    from benchmarks import common as C

    order, now, state = [], [0.0], {"threads": 2}

    def single():
        state["threads"] = 1
        return lambda: state.update(threads=2)

    calls = {("g", "mvt"): C._Call(_fake("mvt", 1e-5, order, now, state), (), {}, None),
             ("g", "mvt-1t"): C._Call(_fake("mvt-1t", 1e-5, order, now, state), (), {}, single)}
    got = C.alternate({("g", "mvt"): 1e-5, ("g", "mvt-1t"): 1e-5}, budget_s=1.0,
                      max_rounds=7, calls=calls, clock=lambda: now[0])
    assert got[("g", "mvt")][1] == 7
    # 20 calls per timing (0.2 ms of 10 us calls), after one warm-up call each
    assert len(order) == 2 * (1 + 7 * 20)
    assert {t for lib, t in order if lib == "mvt-1t"} == {1}
    assert {t for lib, t in order if lib == "mvt"} == {2}
    assert state["threads"] == 2             # restored


def test_summarise_keeps_the_sequential_times():
    recs = [{"group": "g 512 uint8", "lib": "mvt", "median_s": 0.002,
             "sequential_median_s": 0.003, "rounds": 9},
            {"group": "g 512 uint8", "lib": "cv2-1t", "median_s": 0.001,
             "sequential_median_s": 0.0012, "rounds": 9},
            {"group": "g 512 uint8", "lib": "scipy", "median_s": 0.05}]
    (g,) = R.summarise(recs)
    assert g["times_s"] == {"cv2-1t": 0.001, "mvt": 0.002, "scipy": 0.05}
    assert g["sequential_times_s"] == {"cv2-1t": 0.0012, "mvt": 0.003}
    assert g["alternating_rounds"] == 9
    assert g["mvt_ratio"] == pytest.approx(2.0)
