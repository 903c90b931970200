"""Write the starting seeds of tests/corpus/NAME/ (valid files of each format, a few byte
strings for the kernel harnesses). The campaign then adds what the fuzzer finds, minimised
(libFuzzer -merge=1). Run once: ``python fuzz/make_seeds.py``."""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import harnesses  # noqa: E402
from test_fuzz_readers import corpus  # noqa: E402


class _Factory:
    def mktemp(self, name):
        import tempfile

        return Path(tempfile.mkdtemp(prefix=name))


def write(name: str, seeds: list[bytes]) -> None:
    d = ROOT / "tests" / "corpus" / name
    d.mkdir(parents=True, exist_ok=True)
    for s in seeds:
        (d / hashlib.sha1(s).hexdigest()).write_bytes(s)


def main() -> None:
    c = corpus(_Factory())
    write("pnm", c["pnm"])
    write("pnmfilt", c["bitmap"])
    write("inr", c["inr"])
    write("yuv", c["yuv"])
    write("webcam", [b"\x00" + x for x in c["image"]] + [b"\x01" + x for x in c["mjpeg"]])
    rng = np.random.default_rng(26)
    for name in harnesses.KERNELS:
        write(name, [rng.integers(0, 256, n, dtype=np.uint8).tobytes() for n in (8, 64, 600)])


if __name__ == "__main__":
    os.chdir(ROOT)
    main()
