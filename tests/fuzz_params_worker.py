"""The worker process of tests/test_fuzz_params.py (not a test module: pytest does not collect it).

It reads cases from stdin and answers on stdout, each message a pickle preceded by its length
(8 bytes, little-endian). Before each call it sends ``("call", label)``, so that the test can
kill it when that one call exceeds its time limit: a compiled kernel releases the GIL, and no
signal handler inside this process could interrupt it. After a case it sends ``("done",
problems)``, the list of rule violations found (empty when the case passed).

A case is a dict: ``func`` (a name of ``mvt.__all__``), ``args`` and ``kwargs``, in which an
:class:`Arr` stands for an array to be presented in every layout of ``LAYOUTS`` and a
:class:`Call` for the result of another mvt call on clean inputs; ``backends`` (compare the
compiled and plain Python kernels too) and ``dtype`` (a rule for the result's dtype, or None).
"""

from __future__ import annotations

import copy
import dataclasses
import os
import pickle
import sys
import tempfile
import traceback
import warnings
from typing import Any

import numpy as np


@dataclasses.dataclass
class Arr:
    """An array argument; the worker presents it in each layout."""

    a: np.ndarray


@dataclasses.dataclass
class Call:
    """The result of ``mvt.<func>(*args, **kwargs)`` on clean inputs, e.g. a Hough accumulator."""

    func: str
    args: tuple
    kwargs: dict


@dataclasses.dataclass
class TmpFile:
    """A fresh temporary file name; the case's result is then the file's bytes."""


# How an array reaches the function: the reference is "C" (C-contiguous, native byte order,
# writeable, owning its data); the others must give the same result.
LAYOUTS = ("F", "neg", "strided", "swap", "ro", "swap+neg+ro")


def present(a: np.ndarray, layout: str) -> np.ndarray:
    """``a``'s values in memory layout ``layout``."""
    a = np.array(a, copy=True, order="C")
    for part in layout.split("+"):
        if part == "C":
            pass
        elif part == "F":
            a = np.asfortranarray(a)
        elif part == "neg" and a.ndim:
            a = np.flip(np.flip(a).copy())            # negative strides on every axis
        elif part == "strided" and a.ndim:
            big = np.zeros(tuple(2 * n for n in a.shape), a.dtype)
            view = big[(slice(None, None, 2),) * a.ndim]
            view[...] = a
            a = view
        elif part == "swap" and a.dtype.kind in "iufc" and a.dtype.itemsize > 1:
            a = a.astype(a.dtype.newbyteorder())     # the same values, other byte order
        elif part == "ro":
            a = a.copy() if a.base is not None and not a.flags.writeable else a
            a.flags.writeable = False
    return a


def _materialise(obj: Any, layout: str, mvt: Any, files: list) -> Any:
    if isinstance(obj, Arr):
        return present(obj.a, layout)
    if isinstance(obj, Call):
        args = _materialise(obj.args, "C", mvt, files)
        kwargs = _materialise(obj.kwargs, "C", mvt, files)
        return getattr(mvt, obj.func)(*args, **kwargs)
    if isinstance(obj, TmpFile):
        fd, name = tempfile.mkstemp(prefix="mvt-fuzz-")
        os.close(fd)
        os.unlink(name)
        files.append(name)
        return name
    if isinstance(obj, tuple):
        return tuple(_materialise(v, layout, mvt, files) for v in obj)
    if isinstance(obj, list):
        return [_materialise(v, layout, mvt, files) for v in obj]
    if isinstance(obj, dict):
        return {k: _materialise(v, layout, mvt, files) for k, v in obj.items()}
    return obj


def _arrays(obj: Any) -> list[np.ndarray]:
    """The arrays inside an argument structure (to check that none was modified)."""
    if isinstance(obj, np.ndarray):
        return [obj]
    if isinstance(obj, (tuple, list)):
        return [a for v in obj for a in _arrays(v)]
    if isinstance(obj, dict):
        return [a for v in obj.values() for a in _arrays(v)]
    return []


def _fields(x: Any) -> dict | None:
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: getattr(x, f.name) for f in dataclasses.fields(x)}
    owner_fields = getattr(x, "_fields", None)
    if isinstance(owner_fields, dict):                       # mvt._records.RecordArray
        return owner_fields
    return None


def differ(a: Any, b: Any, rtol: float = 0.0, path: str = "result") -> str | None:
    """Why ``a`` and ``b`` differ (None if they do not). Floats within ``rtol`` of the largest
    magnitude involved; everything else exactly. Dtypes must match."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        if not (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)):
            return f"{path}: {type(a).__name__} vs {type(b).__name__}"
        if a.dtype != b.dtype:
            return f"{path}: dtype {a.dtype.str} vs {b.dtype.str}"
        if a.shape != b.shape:
            return f"{path}: shape {a.shape} vs {b.shape}"
        if a.dtype == object:
            for i, (u, v) in enumerate(zip(a.ravel(), b.ravel(), strict=True)):
                why = differ(u, v, rtol, f"{path}[{i}]")
                if why:
                    return why
            return None
        if a.dtype.kind in "fc":
            nan_a, nan_b = np.isnan(a), np.isnan(b)
            if not np.array_equal(nan_a, nan_b):
                return f"{path}: NaN at different places"
            fa, fb = a[~nan_a], b[~nan_b]
            if rtol == 0.0 or fa.size == 0:
                ok = np.array_equal(fa, fb)
            else:
                with np.errstate(all="ignore"):
                    inf = ~np.isfinite(fa) | ~np.isfinite(fb)
                    if not np.array_equal(fa[inf], fb[inf]):
                        return f"{path}: inf at different places"
                    fin_a, fin_b = fa[~inf], fb[~inf]
                    scale = max(float(np.max(np.abs(fin_a), initial=0)),
                                float(np.max(np.abs(fin_b), initial=0)))
                    ok = bool(np.all(np.abs(fin_a - fin_b) <= rtol * scale))
            if not ok:
                with np.errstate(all="ignore"):
                    err = np.max(np.abs(fa.astype(complex) - fb.astype(complex)))
                return f"{path}: values differ (max abs difference {err!r})"
            return None
        return None if np.array_equal(a, b) else f"{path}: values differ"
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        if type(a) is not type(b) or len(a) != len(b):
            return f"{path}: {type(a).__name__}[{len(a)}] vs {type(b).__name__}[{len(b)}]"
        for i, (u, v) in enumerate(zip(a, b, strict=True)):
            why = differ(u, v, rtol, f"{path}[{i}]")
            if why:
                return why
        return None
    fa, fb = _fields(a), _fields(b)
    if fa is not None or fb is not None:
        if type(a) is not type(b) or fa is None or fb is None or fa.keys() != fb.keys():
            return f"{path}: {type(a).__name__} vs {type(b).__name__}"
        for k in fa:
            why = differ(fa[k], fb[k], rtol, f"{path}.{k}")
            if why:
                return why
        return None
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return f"{path}: keys differ"
        for k in a:
            why = differ(a[k], b[k], rtol, f"{path}[{k!r}]")
            if why:
                return why
        return None
    if isinstance(a, (float, complex, np.floating, np.complexfloating)) and isinstance(
            b, (float, complex, np.floating, np.complexfloating)):
        if type(a) is not type(b):
            return f"{path}: {type(a).__name__} vs {type(b).__name__}"
        if (a != a) and (b != b):
            return None
        if a == b or (rtol and abs(a - b) <= rtol * max(abs(a), abs(b))):
            return None
        return f"{path}: {a!r} vs {b!r}"
    if type(a) is not type(b):
        return f"{path}: {type(a).__name__} vs {type(b).__name__}"
    try:
        return None if a == b else f"{path}: {a!r} vs {b!r}"
    except Exception:                                       # noqa: BLE001 - incomparable
        return None


def _result_dtype_problem(rule: str | None, result: Any, args: tuple) -> str | None:
    """Check the dtype of an array result against the function's documented rule."""
    if rule is None or not isinstance(result, np.ndarray):
        return None
    if not result.dtype.isnative:
        return f"result has non-native byte order {result.dtype.str}"
    if rule == "float64" and result.dtype != np.float64:
        return f"result dtype {result.dtype}, documented float64"
    if rule == "same":
        first = next(a for a in _arrays(args))
        if result.dtype != first.dtype.newbyteorder("="):
            return f"result dtype {result.dtype}, documented the input's ({first.dtype})"
    return None


class Worker:
    def __init__(self, out):
        self.out = out
        import mvt
        import mvt._kernels

        self.mvt = mvt
        self.kernels = mvt._kernels

    def send(self, msg: Any) -> None:
        data = pickle.dumps(msg)
        self.out.write(len(data).to_bytes(8, "little") + data)
        self.out.flush()

    def outcome(self, func: str, args: tuple, kwargs: dict, label: str, files: list):
        self.send(("call", label))
        f = getattr(self.mvt, func)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                result = f(*args, **kwargs)
        except (TypeError, ValueError) as e:
            return ("raised", type(e).__name__, str(e))
        except Exception as e:                               # noqa: BLE001 - the finding
            return ("other", type(e).__name__, "".join(traceback.format_exception(e))[-1500:])
        if files:                                            # a writer: its result is the file
            result = tuple(open(p, "rb").read() if os.path.exists(p) else None for p in files)
            for p in files:
                if os.path.exists(p):
                    os.unlink(p)
        return ("ok", result)

    def run_case(self, case: dict) -> list[str]:
        func = case["func"]
        problems: list[str] = []
        files: list = []
        try:
            ref_args = _materialise(case["args"], "C", self.mvt, files)
            ref_kwargs = _materialise(case["kwargs"], "C", self.mvt, files)
        except (TypeError, ValueError):
            return ["__invalid__"]        # a Call on drawn inputs refused them: not a case
        ref = self.outcome(func, ref_args, ref_kwargs, "C", files)
        files.clear()

        def check(out, label):
            if out[0] == "other":
                problems.append(f"[{label}] raised {out[1]}, not TypeError/ValueError:\n{out[2]}")
            elif out[0] == "raised" and func not in out[2]:
                problems.append(f"[{label}] {out[1]} does not name {func}: {out[2]!r}")

        check(ref, "C")
        if ref[0] == "ok":
            why = _result_dtype_problem(case.get("dtype"), ref[1], ref_args)
            if why:
                problems.append(f"[C] {why}")
        for layout in LAYOUTS:
            args = _materialise(case["args"], layout, self.mvt, files)
            kwargs = _materialise(case["kwargs"], layout, self.mvt, files)
            before = [a.copy() for a in _arrays((args, kwargs))]
            out = self.outcome(func, args, kwargs, layout, files)
            files.clear()
            check(out, layout)
            for a, b in zip(_arrays((args, kwargs)), before, strict=True):
                if differ(a, b.astype(b.dtype), 0.0, "input") is not None or (
                        a.dtype != b.dtype):
                    problems.append(f"[{layout}] modified its input")
                    break
            if out[0] != ref[0] or (out[0] == "raised" and out[1] != ref[1]):
                problems.append(f"[{layout}] {out[:2]} but on the C-contiguous copy {ref[:2]}"
                                + (f": {out[2]!r}" if out[0] != "ok" else "")
                                + (f" / {ref[2]!r}" if ref[0] != "ok" else ""))
            elif out[0] == "ok":
                why = differ(out[1], ref[1])
                if why:
                    problems.append(f"[{layout}] result differs from the C-contiguous copy's: "
                                    f"{why}")
        fresh = _arrays(_materialise((case["args"], case["kwargs"]), "C", self.mvt, []))
        for a, b in zip(_arrays((ref_args, ref_kwargs)), fresh, strict=True):
            if differ(a, b, 0.0, "input") is not None:
                problems.append("[C] modified its input")
                break
        if case.get("backends") and self.kernels.BACKEND == "pythran" and ref[0] != "other":
            saved = self.kernels.BACKEND
            self.kernels.BACKEND = "python"
            try:
                args = _materialise(case["args"], "C", self.mvt, files)
                kwargs = _materialise(case["kwargs"], "C", self.mvt, files)
                plain = self.outcome(func, args, kwargs, "python backend", files)
                files.clear()
            finally:
                self.kernels.BACKEND = saved
            if plain[0] != ref[0] or (plain[0] == "raised" and plain[1] != ref[1]):
                problems.append(f"[backends] compiled {ref[:2]}, plain Python {plain[:2]}")
            elif plain[0] == "ok":
                why = differ(plain[1], ref[1], case.get("rtol", 1e-12))
                if why:
                    problems.append(f"[backends] compiled and plain Python differ: {why}")
        return problems


def main() -> None:
    out = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())     # nothing else may write on the pipe
    sys.stdout = sys.stderr
    worker = Worker(out)
    inp = sys.stdin.buffer
    worker.send(("ready", worker.kernels.BACKEND))
    while True:
        head = inp.read(8)
        if len(head) < 8:
            return
        case = pickle.loads(inp.read(int.from_bytes(head, "little")))
        try:
            problems = worker.run_case(copy.deepcopy(case))
        except Exception as e:                               # noqa: BLE001 - reported
            problems = ["worker error: " + "".join(traceback.format_exception(e))[-2000:]]
        worker.send(("done", problems))


if __name__ == "__main__":
    sys.exit("run as: python -c 'import fuzz_params_worker; fuzz_params_worker.main()'")
