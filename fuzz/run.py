"""Run one atheris harness: ``python fuzz/run.py NAME [libFuzzer options] [CORPUS_DIR ...]``.

NAME is one of fuzz/harnesses.py's HARNESSES. The mvt Python code is instrumented for coverage
(atheris.instrument_imports); the compiled kernels add their own edges when they were built
with clang's ``-fsanitize=fuzzer-no-link,address`` (fuzz/campaign.sh does that into
build/fuzz and preloads atheris' ``asan_with_fuzzer.so``).
"""

from __future__ import annotations

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.environ.get("MVT_FUZZ_TREE", os.path.dirname(HERE)))

import atheris  # noqa: E402
import harnesses  # noqa: E402

import mvt  # noqa: E402
import mvt.colour  # noqa: E402, F401
import mvt.features  # noqa: E402, F401
import mvt.filters  # noqa: E402, F401
import mvt.hough  # noqa: E402, F401
import mvt.io.filter  # noqa: E402, F401
import mvt.io.inr  # noqa: E402, F401
import mvt.io.netcam  # noqa: E402, F401
import mvt.io.pnm  # noqa: E402, F401
import mvt.io.yuv  # noqa: E402, F401
import mvt.matching  # noqa: E402, F401
import mvt.monadic  # noqa: E402, F401
import mvt.morphology  # noqa: E402, F401
import mvt.segmentation  # noqa: E402, F401


def main() -> None:
    name = sys.argv.pop(1)
    # Python coverage of mvt's own code: instrument its functions' bytecode (after import,
    # so that lazily imported subpackages are instrumented too)
    for mod in list(sys.modules.values()):
        if getattr(mod, "__name__", "").startswith("mvt"):
            for obj in list(vars(mod).values()):
                if callable(obj) and getattr(obj, "__module__", "").startswith("mvt"):
                    try:
                        atheris.instrument_func(obj)
                    except Exception:  # noqa: BLE001, S110 - classes, builtins, extensions
                        pass
    target = harnesses.HARNESSES[name]
    # libFuzzer's -merge=1 and -fork run argv[0] again: a script that restarts this harness
    sys.argv[0] = os.environ.get("MVT_FUZZ_SELF", sys.argv[0])
    print(f"mvt fuzz: {name}, backend {mvt.BACKEND}, SIMD {mvt.SIMD}", file=sys.stderr)
    atheris.Setup(sys.argv, target)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
