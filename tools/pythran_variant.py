"""Make the C++ of a kernel's SIMD build from the C++ that pythran wrote for its baseline build.

    python tools/pythran_variant.py NAME SUFFIX IN.cpp OUT.cpp

pythran names everything after the module: the extension's ``PyInit_NAME``, its ``m_name`` and
the C++ namespace ``__pythran_NAME`` that holds the kernel's code. The AVX2/AVX-512 builds
(``NAME_avx2``, ...) are the same C++ compiled with other flags, under other names (another
namespace, so that two builds loaded in one process never bind to each other's symbols). Renaming
the text costs milliseconds; running pythran again for each build cost 2-18 s per kernel.
"""

from __future__ import annotations

import re
import sys


def rename(text: str, name: str, suffix: str) -> str:
    new = f"{name}_{suffix}"
    out, n_ns = re.subn(rf"\b__pythran_{re.escape(name)}\b", f"__pythran_{new}", text)
    out, n_init = re.subn(rf"\bPyInit_{re.escape(name)}\b", f"PyInit_{new}", out)
    out, n_name = re.subn(rf'"{re.escape(name)}"(,\s*/\* m_name \*/)', rf'"{new}"\1', out)
    if not (n_ns and n_init and n_name == 1):
        raise SystemExit(f"pythran_variant: {name}: unexpected C++ (namespace {n_ns}, "
                         f"PyInit {n_init}, m_name {n_name}); has pythran's output changed?")
    return out


def main(argv: list[str]) -> None:
    name, suffix, src, dst = argv
    with open(src, encoding="utf-8") as f:
        text = f.read()
    with open(dst, "w", encoding="utf-8") as f:
        f.write(rename(text, name, suffix))


if __name__ == "__main__":
    main(sys.argv[1:])
