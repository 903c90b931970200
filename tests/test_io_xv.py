"""xv: the image in an external viewer, without blocking (manual: xv).

The viewer is a fake one written by the test: it copies the file it is given and records its
arguments, so the test can see what a real viewer would have shown.
"""

from __future__ import annotations

import os
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import mvt

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX viewers and scripts")

VIEWER = textwrap.dedent("""\
    #!{python}
    import os, shutil, sys, time
    out = {out!r}
    shutil.copy(sys.argv[-1], os.path.join(out, "shown" + os.path.splitext(sys.argv[-1])[1]))
    with open(os.path.join(out, "args.tmp"), "w") as f:
        f.write("\\n".join(sys.argv))
    os.replace(os.path.join(out, "args.tmp"), os.path.join(out, "args"))
    time.sleep({sleep})
""")


def fake_viewer(folder: Path, name: str, out: Path, sleep: float = 0.0) -> Path:
    folder.mkdir(exist_ok=True)
    out.mkdir(exist_ok=True)
    path = folder / name
    path.write_text(VIEWER.format(python=sys.executable, out=str(out), sleep=sleep))
    path.chmod(0o755)
    return path


def wait_for(predicate, seconds: float = 15.0) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def test_shows_the_image_without_blocking_and_removes_the_file(tmp_path):
    out = tmp_path / "out"
    viewer = fake_viewer(tmp_path / "bin", "myviewer", out, sleep=2.0)
    im = mvt.loadpgm(mvt.data.path("coins.pgm"))
    t0 = time.monotonic()
    mvt.xv(im, [str(viewer), "-geometry", "+0+0"], linger=0)
    assert time.monotonic() - t0 < 1.5  # the viewer sleeps for 2 s; xv does not wait
    assert wait_for(lambda: (out / "args").exists())
    args = (out / "args").read_text().split("\n")
    assert args[1:3] == ["-geometry", "+0+0"]
    shown = Path(args[-1])
    assert shown.suffix == ".pgm"
    np.testing.assert_array_equal(mvt.loadpgm(out / "shown.pgm"), im)
    assert shown.exists()  # still there while the viewer runs
    assert wait_for(lambda: not shown.exists())  # and removed when it has exited
    # then its folder: a separate step of the helper, so it may lag the file by a moment
    assert wait_for(lambda: not shown.parent.exists())


def test_colour_image_is_a_ppm(tmp_path):
    out = tmp_path / "out"
    viewer = fake_viewer(tmp_path / "bin", "v", out)
    rgb = mvt.loadppm(mvt.data.path("chelsea.ppm"))
    mvt.xv(rgb, f"'{viewer}' --title 'a cat'", linger=0)  # a string is split with shlex
    assert wait_for(lambda: (out / "args").exists())
    args = (out / "args").read_text().split("\n")
    assert args[1:3] == ["--title", "a cat"] and args[-1].endswith(".ppm")
    np.testing.assert_array_equal(mvt.loadppm(out / "shown.ppm"), rgb)


def test_linger_keeps_the_file_for_launchers(tmp_path):
    # a launcher (like xdg-open) exits at once; the file must outlive it by `linger` seconds
    out = tmp_path / "out"
    viewer = fake_viewer(tmp_path / "bin", "launcher", out, sleep=0)
    mvt.xv(np.zeros((3, 3), np.uint8), [str(viewer)], linger=3)
    assert wait_for(lambda: (out / "args").exists())
    shown = Path((out / "args").read_text().split("\n")[-1])
    time.sleep(0.5)
    assert shown.exists()
    assert wait_for(lambda: not shown.exists())


def test_default_viewer_search_and_environment(tmp_path, monkeypatch):
    out = tmp_path / "out"
    fake_viewer(tmp_path / "bin", "eog", out)
    monkeypatch.setenv("PATH", str(tmp_path / "bin"))
    monkeypatch.delenv("MVT_VIEWER", raising=False)
    mvt.xv(np.ones((2, 2), np.uint8), linger=0)  # finds 'eog' on PATH
    assert wait_for(lambda: (out / "args").exists())
    assert Path((out / "args").read_text().split("\n")[0]).name == "eog"
    os.unlink(out / "args")
    other = fake_viewer(tmp_path / "bin2", "mine", out)
    monkeypatch.setenv("MVT_VIEWER", f"{other} --big")
    mvt.xv(np.ones((2, 2), np.uint8), linger=0)
    assert wait_for(lambda: (out / "args").exists())
    assert (out / "args").read_text().split("\n")[1] == "--big"


def test_no_viewer_installed(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))  # an empty folder
    monkeypatch.delenv("MVT_VIEWER", raising=False)
    before = set(Path(os.environ.get("TMPDIR", "/tmp")).glob("mvt-xv-*"))
    with pytest.raises(FileNotFoundError, match="xv: no image viewer found: install one of xv"):
        mvt.xv(np.zeros((2, 2)))
    with pytest.raises(FileNotFoundError, match="xv: the image viewer 'display' is not installed"):
        mvt.xv(np.zeros((2, 2)), "display")
    assert set(Path(os.environ.get("TMPDIR", "/tmp")).glob("mvt-xv-*")) == before


def test_argument_errors(tmp_path):
    viewer = fake_viewer(tmp_path / "bin", "v", tmp_path / "out")
    with pytest.raises(TypeError, match="xv: argument 'command'"):
        mvt.xv(np.zeros((2, 2)), 42)
    with pytest.raises(ValueError, match="xv: argument 'im'"):
        mvt.xv(np.zeros((2, 2, 2)), [str(viewer)])
    with pytest.raises(ValueError, match="lie in \\[0, 1\\]"):
        mvt.xv(np.full((2, 2), 7.0), [str(viewer)])
    with pytest.raises(ValueError, match="xv: argument 'linger'"):
        mvt.xv(np.zeros((2, 2)), [str(viewer)], linger=-1)
    assert not (tmp_path / "out" / "args").exists()
