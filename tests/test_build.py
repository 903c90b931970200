"""The build configuration: no silent fallback without a compiler, the plain build when asked
for, and the SIMD variants' C++ made by renaming the baseline's.

These run meson's configure step only (seconds), never a compile.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import pythran_variant  # noqa: E402

meson = shutil.which("meson", path=str(Path(sys.executable).parent)) or shutil.which("meson")
needs_meson = pytest.mark.skipif(meson is None, reason="meson is not installed")


def _setup(tmp_path: Path, *options: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, CXX=str(tmp_path / "no-such-c++"))  # as if no compiler were installed
    return subprocess.run([meson, "setup", str(tmp_path / "build"), str(ROOT), *options],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)


@needs_meson
def test_without_a_compiler_the_build_stops_and_says_what_to_install(tmp_path):
    out = _setup(tmp_path)
    assert out.returncode != 0
    text = out.stdout + out.stderr
    assert "mvt compiles its kernels with a C++17 compiler, and none was found" in text
    for advice in ("pip install mvt-vision", "apt-get install g++", "-Dpythran=disabled"):
        assert advice in text


@needs_meson
def test_the_plain_build_is_there_when_asked_for(tmp_path):
    out = _setup(tmp_path, "-Dpythran=disabled")
    assert out.returncode == 0, out.stdout + out.stderr
    assert re.search(r"pythran kernels\s*: false", out.stdout), out.stdout
    ninja = (tmp_path / "build" / "build.ninja").read_text()
    assert "cc1plus" not in ninja and ".cpp.o" not in ninja


@needs_meson
def test_a_simd_level_the_option_does_not_know_is_refused(tmp_path):
    out = _setup(tmp_path, "-Dsimd=avx3")
    assert out.returncode != 0
    assert "avx3" in out.stdout + out.stderr


CPP = """
namespace __pythran__k
{
  struct f { };
}
static PyObject* g() { return __pythran__k::f(); }
static PyModuleDef moduledef = {
  PyModuleDef_HEAD_INIT,
  "_k",            /* m_name */
};
PyMODINIT_FUNC PyInit__k(void);
PyInit__k(void) { }
"""


def test_the_variant_renames_the_module_its_init_and_its_namespace():
    out = pythran_variant.rename(CPP, "_k", "avx2")
    assert "namespace __pythran__k_avx2" in out and "__pythran__k_avx2::f()" in out
    assert '"_k_avx2",            /* m_name */' in out
    assert "PyInit__k_avx2(void);" in out and "PyInit__k(" not in out
    assert "__pythran__k\n" not in out and "__pythran__k::" not in out


def test_the_variant_refuses_unexpected_cpp():
    with pytest.raises(SystemExit, match="unexpected C\\+\\+"):
        pythran_variant.rename(CPP.replace("/* m_name */", ""), "_k", "avx2")


def test_the_build_progress_names_each_kernel_and_keeps_the_whole_log(tmp_path):
    lines = [
        "  + meson compile",
        "WARNING: Location 'file:///opt/x' is ignored",
        "  [1/60] Generating mvt/_kernels/_canny_cpp with a custom command",
        "  [2/60] Generating mvt/_kernels/_canny_avx2_cpp with a custom command",
        "  [3/60] Compiling C++ object mvt/_kernels/_morph_avx2.cpython-311-x86_64-linux-gnu.so"
        ".p/meson-generated_..__morph_avx2.cpp.o",
        "  [4/60] Linking target mvt/_kernels/_pnm.cpython-311-x86_64-linux-gnu.so",
        "  [5/60] Copying file mvt/_kernels/_pnm_py.py",
        "../mvt/_kernels/x.cpp:1:1: error: expected unqualified-id",
        "Successfully installed mvt-vision-0.1.0",
    ]
    log = tmp_path / "build.log"
    out = subprocess.run([sys.executable, str(ROOT / "tools" / "build_progress.py"), str(log)],
                         input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    shown = [re.sub(r"  \(\d+ s\)$", "", line) for line in out.stdout.splitlines()]
    assert shown == [
        "[1/60] translating kernel _canny",
        "[2/60] translating kernel _canny (avx2)",
        "[3/60] compiling kernel _morph (avx2)",
        "[4/60] linking kernel _pnm",
        "../mvt/_kernels/x.cpp:1:1: error: expected unqualified-id",
        "Successfully installed mvt-vision-0.1.0",
        f"the whole build log: {log}",
    ]
    assert log.read_text().splitlines() == lines
