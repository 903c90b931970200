"""Show a build's progress as one line per compiled kernel, and keep the whole log.

    pip install -v ... 2>&1 | python tools/build_progress.py build/build.log

pip shows a build backend's output only with ``-v``, and then shows everything. This filter
prints ninja's steps as ``[n/N] kernel _morph (avx2)``, meson's configure summary lines and
anything that looks like an error, writes every line to the log file, and on an error points
to the log. It never changes the exit status: make runs it with ``pipefail``.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

STEP = re.compile(r"^\s*\[(\d+)/(\d+)\]\s+(.*)$")
# meson's "Compiling C++ object mvt/_kernels/_morph_avx2.cpython-311-....so.p/..._morph_avx2.cpp.o"
OBJECT = re.compile(r"Compiling C\+\+ object .*?/(_[a-z0-9]+?)(?:_(avx2|avx512))?\.cpython")
GENERATE = re.compile(r"Generating mvt/_kernels/(_[a-z0-9]+?)(?:_(avx2|avx512))?_cpp ")
LINK = re.compile(r"Linking target .*?/(_[a-z0-9]+?)(?:_(avx2|avx512))?\.cpython")
SHOW = re.compile(r"error|Error|ERROR|Successfully installed|Successfully built|"
                  r"Build targets in project|pythran kernels|SIMD builds|^\S+\.whl$")


def describe(text: str) -> str | None:
    for pattern, verb in ((OBJECT, "compiling"), (GENERATE, "translating"), (LINK, "linking")):
        m = pattern.search(text)
        if m:
            name, level = m.groups()
            return f"{verb} kernel {name}" + (f" ({level})" if level else "")
    return None


def main(argv: list[str]) -> int:
    log_path = Path(argv[0]) if argv else Path("build/build.log")
    log_path.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    saw_error = False
    with log_path.open("w", encoding="utf-8") as log:
        for line in sys.stdin:
            log.write(line)
            log.flush()
            text = line.rstrip("\n")
            m = STEP.match(text)
            if m:
                what = describe(m.group(3))
                if what:
                    n, total = m.group(1), m.group(2)
                    print(f"[{n}/{total}] {what}  ({time.monotonic() - t0:.0f} s)", flush=True)
                continue
            if SHOW.search(text):
                saw_error |= "rror" in text
                print(text.strip(), flush=True)
    if saw_error:
        print(f"the whole build log: {log_path}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
