"""The plain backends against the compiled kernels: the time of every kernel-backed function
the notebooks call, on a 512x512 image, with ``MVT_BACKEND=pythran`` and ``MVT_BACKEND=numpy``
(each in its own process, since the backend is chosen once per process), and their ratio.

Usage::

    python benchmarks/backends.py [--size 512] [--backends pythran numpy] [--repeat 7]

Prints a table: the fastest of ``--repeat`` runs after one warm-up call, as the CPU time of
one thread (``MVT_NUM_THREADS=1``; ``--wall``: wall-clock time with the default threads), and
``n/a`` where a partial build lacks the kernel. It is a measurement, not a test: nothing is
asserted. The ``python`` backend (the kernels' loops in the interpreter) is 100-3000x slower
and takes minutes here; ask for it explicitly.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _cases(size: int) -> dict:
    import numpy as np

    import mvt
    import mvt.data

    rng = np.random.default_rng(0)
    grey = mvt.data.camera()
    if grey.shape != (size, size):
        grey = np.resize(grey, (size, size))
    rgb = np.resize(mvt.data.astronaut(), (size, size, 3))
    f = grey.astype(np.float64)
    binary = grey > 100
    edges = mvt.isobel(f)
    dark = (grey // 4).astype(np.uint8)
    noisy = np.clip(f + rng.normal(0, 20, f.shape), 0, 255).astype(np.uint8)
    moved = np.roll(f, (3, -2), axis=(0, 1))
    xyz = rgb.astype(np.float64) / 255
    plain = ROOT / ".benchmarks" / "plain.pgm"
    plain.parent.mkdir(exist_ok=True)
    if not plain.exists():
        with open(plain, "w") as fh:
            fh.write(f"P2\n{size} {size}\n255\n")
            fh.write("\n".join(" ".join(map(str, row)) for row in grey.tolist()) + "\n")
    return {
        "ismooth(im, 2)": lambda: mvt.ismooth(grey, 2),
        "ismooth(rgb, 3)": lambda: mvt.ismooth(rgb, 3),
        "isobel(im)": lambda: mvt.isobel(f),
        "isobel(im, gradients)": lambda: mvt.isobel(f, gradients=True),
        "isobel(im, kdgauss(2))": lambda: mvt.isobel(f, mvt.kdgauss(2)),
        "ilaplace(im)": lambda: mvt.ilaplace(f),
        "icanny(im)": lambda: mvt.icanny(grey),
        "icanny(im, 2)": lambda: mvt.icanny(grey, 2, 0.3, 0.1),
        "ipyramid(im)": lambda: mvt.ipyramid(grey),
        "ishrink(im, 2, 4)": lambda: mvt.ishrink(grey, 2, 4),
        "imono(rgb)": lambda: mvt.imono(rgb),
        "inormhist(im)": lambda: mvt.inormhist(dark),
        "imorph 5x5 min": lambda: mvt.imorph(grey, np.ones((5, 5)), "min"),
        "imorph kcircle(6) max": lambda: mvt.imorph(grey, mvt.kcircle(6), "max"),
        "iopen kcircle(3)": lambda: mvt.iopen(grey, mvt.kcircle(3)),
        "iclose 5x5": lambda: mvt.iclose(grey, np.ones((5, 5))),
        "irank 5x5 median": lambda: mvt.irank(grey, 12, np.ones((5, 5))),
        "irank 3x3 median": lambda: mvt.irank(noisy, 5, np.ones((3, 3))),
        "irank kcircle(2)": lambda: mvt.irank(grey, 5, mvt.kcircle(2)),
        "ivar 5x5 var": lambda: mvt.ivar(f, np.ones((5, 5)), "var"),
        "iwindow 3x3 mean": lambda: mvt.iwindow(noisy, np.ones((3, 3)), np.mean),
        "ilabel(binary)": lambda: mvt.ilabel(binary),
        "ilabel(im // 32)": lambda: mvt.ilabel(grey // 32),
        "iblobs(binary)": lambda: mvt.iblobs(binary),
        "iharris(im)": lambda: mvt.iharris(f),
        "iharris nfeat=150": lambda: mvt.iharris(f, nfeat=150, distance=12),
        "ihough(isobel(im))": lambda: mvt.ihough(edges),
        "ihough Nd=256 Nth=180": lambda: mvt.ihough(edges, Nd=256, Nth=180, edgeThresh=0.3),
        "imatch 7x7, search 7": lambda: mvt.imatch(f, moved, 200, 250, 7, 5),
        "rgb2xyz(rgb)": lambda: mvt.rgb2xyz(xyz),
        "loadpgm(plain P2)": lambda: mvt.loadpgm(str(plain)),
    }


def _measure(size: int, repeat: int, cpu: bool) -> dict[str, float | None]:
    # CPU time of the process (one thread each): on a shared machine, wall time also counts
    # the time other processes had the core, more of it the longer a call runs
    clock = time.process_time if cpu else time.perf_counter
    times: dict[str, float | None] = {}
    for name, f in _cases(size).items():
        try:
            f()
        except ImportError:   # a partial build: this kernel was not compiled
            times[name] = None
            continue
        runs = []
        for _ in range(repeat):
            t0 = clock()
            f()
            runs.append(clock() - t0)
        times[name] = min(runs)   # the least disturbed run: the machine may be shared
    return times


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--backends", nargs="+", default=["pythran", "numpy"])
    ap.add_argument("--wall", action="store_true",
                    help="wall-clock time with the default threads, instead of the CPU time "
                         "of one thread")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        json.dump(_measure(args.size, args.repeat, not args.wall), sys.stdout)
        return
    results = {}
    for b in args.backends:
        env = dict(os.environ, MVT_BACKEND=b, PYTHONPATH=str(ROOT))
        if not args.wall:
            env["MVT_NUM_THREADS"] = "1"
        env.pop("MVT_PURE_PYTHON", None)
        env.pop("MVT_REQUIRE_COMPILED", None)
        out = subprocess.run([sys.executable, __file__, "--child", "--size", str(args.size),
                              "--repeat", str(args.repeat)] + (["--wall"] if args.wall else []),
                             env=env, check=True,
                             capture_output=True, text=True).stdout
        results[b] = json.loads(out)
    base = args.backends[0]
    head = f"{'function (' + str(args.size) + 'x' + str(args.size) + ')':28s}" + "".join(
        f"{b + ' ms':>14s}" for b in args.backends) + "".join(
        f"{b + '/' + base:>16s}" for b in args.backends[1:])
    print(head)
    def ms(t: float | None) -> str:
        return f"{'n/a':>14s}" if t is None else f"{1e3 * t:14.2f}"

    for name in results[base]:
        row = f"{name:28s}" + "".join(ms(results[b][name]) for b in args.backends)
        t0 = results[base][name]
        row += "".join(f"{'n/a':>16s}" if t0 is None or results[b][name] is None
                       else f"{results[b][name] / t0:16.2f}" for b in args.backends[1:])
        print(row)


if __name__ == "__main__":
    main()
