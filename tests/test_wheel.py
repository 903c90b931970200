"""The wheel and sdist that `make wheel` builds: their contents, and the wheel working where it
is installed with no compiler, on the oldest NumPy it supports.

CI builds the wheel once (`make wheel`) and runs the whole suite against it
(`make test MVT_TEST_WHEEL=1`); without a wheel in dist/ these tests skip, except in that mode.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tarfile
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WHEELS = sorted((ROOT / "dist").glob("mvt_vision-*.whl"))
SDISTS = sorted((ROOT / "dist").glob("mvt_vision-*.tar.gz"))
MUST_HAVE = os.environ.get("MVT_TEST_INSTALLED") == "1"

needs_wheel = pytest.mark.skipif(not WHEELS and not MUST_HAVE,
                                 reason="no wheel in dist/ (make wheel)")


def _wheel() -> Path:
    assert len(WHEELS) == 1, f"expected one wheel in dist/, found {WHEELS}"
    return WHEELS[0]


def _kernel_names() -> tuple[list[str], dict[str, list[str]]]:
    """The kernels and, per SIMD level, those built for it, as mvt/_kernels/meson.build lists."""
    text = (ROOT / "mvt" / "_kernels" / "meson.build").read_text()
    kernels = re.findall(r"'(_\w+)'", text[text.index("kernels = ["):text.index("]")])
    gain = text[text.index("simd_gain = {"):]
    gain = gain[:gain.index("}")]
    levels = {level: re.findall(r"'(_\w+)'", names)
              for level, names in re.findall(r"'(\w+)': \[([^\]]*)\]", gain)}
    return kernels, levels


def _tracked_files() -> list[str]:
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
    return [f for f in out.stdout.decode().split("\0") if f and (ROOT / f).is_file()]


@needs_wheel
def test_wheel_is_manylinux_and_built_for_numpy2():
    name = _wheel().name
    assert re.search(r"-cp3\d+-cp3\d+-manylinux_2_\d+_x86_64", name), name
    with zipfile.ZipFile(_wheel()) as z:
        meta = z.read(next(n for n in z.namelist() if n.endswith(".dist-info/METADATA"))).decode()
    assert "Name: mvt-vision" in meta
    assert "Requires-Dist: numpy>=1.25" in meta


@needs_wheel
def test_wheel_carries_every_module_kernel_build_widget_file_and_data_file():
    with zipfile.ZipFile(_wheel()) as z:
        names = set(z.namelist())
    kernels, levels = _kernel_names()
    expected = set()
    for path in (ROOT / "mvt").rglob("*"):
        rel = path.relative_to(ROOT).as_posix()
        if path.suffix in (".py", ".pyi", ".js", ".css") or path.name == "py.typed":
            if path.parent.name == "_kernels" and path.stem in kernels:
                continue  # the kernel sources are installed as NAME_py.py, beside NAME.so
            expected.add(rel)
    for k in kernels:
        expected.add(f"mvt/_kernels/{k}_py.py")
    expected |= {f"mvt/data/{p.name}" for p in (ROOT / "data").iterdir()
                 if p.is_file() and p.name != "README.md"}
    assert expected - names == set()
    so = {n.split("/")[-1].split(".")[0] for n in names if n.startswith("mvt/_kernels/")
          and ".cpython-" in n and n.endswith(".so")}
    want = set(kernels) | {"_cpu"} | {f"{k}_{level}" for level, ks in levels.items() for k in ks}
    assert so == want


@needs_wheel
def test_sdist_holds_every_tracked_file():
    assert len(SDISTS) == 1, SDISTS
    with tarfile.open(SDISTS[0]) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    missing = set(_tracked_files()) - names
    assert missing == set()


def _no_compiler_path(bindir: Path) -> str:
    # only the virtual environment's scripts: no cc, c++, g++ or clang can be found
    return str(bindir)


@pytest.mark.slow
@needs_wheel
def test_wheel_in_a_fresh_venv_without_a_compiler_on_numpy_1_26(tmp_path):
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    bindir = env_dir / "bin"
    env = {k: v for k, v in os.environ.items()
           if k not in ("CC", "CXX", "PYTHONPATH", "VIRTUAL_ENV", "MVT_REQUIRE_COMPILED")}
    env["PATH"] = _no_compiler_path(bindir)
    for compiler in ("cc", "c++", "g++", "gcc", "clang"):
        assert shutil.which(compiler, path=env["PATH"]) is None
    pip = [str(bindir / "python"), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    # the oldest NumPy line the wheel supports, then the wheel itself (no build: it is a wheel)
    subprocess.run(pip + ["numpy==1.26.4", "pytest", f"{_wheel()}"], cwd=tmp_path, env=env,
                   check=True, timeout=600)
    run = [str(bindir / "python"), "-c",
           "import numpy, mvt; assert mvt.BACKEND == 'pythran', mvt.BACKEND; "
           "print(numpy.__version__, mvt.SIMD, mvt.__file__)"]
    out = subprocess.run(run, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    version, simd, where = out.stdout.split()
    assert version == "1.26.4"
    assert str(env_dir) in where  # the installed package, not a source tree
    smoke = tmp_path / "smoke"
    shutil.copytree(ROOT / "tests" / "smoke", smoke)
    out = subprocess.run([str(bindir / "python"), "-m", "pytest", "-q", "-p", "no:cacheprovider",
                          str(smoke)], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert re.search(r"\b7 passed\b", out.stdout), out.stdout


def test_tests_run_against_the_installed_package_when_asked():
    import mvt

    where = Path(mvt.__file__).resolve()
    if MUST_HAVE:
        assert where.parent != ROOT / "mvt", f"MVT_TEST_INSTALLED=1 but mvt came from {where}"
        assert where.parent.parent.name in ("site-packages", "dist-packages"), where
    else:
        pytest.skip("editable or source-tree run")
