"""The rendering shared by mvt.display and mvt.widgets lives in one module below both."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

import mvt

# a child that imports the mvt under test (installed, editable or this tree), from a folder
# that holds no other
OUTSIDE = tempfile.gettempdir()
ENV = dict(os.environ, PYTHONPATH=str(Path(mvt.__file__).resolve().parents[1]))


def test_widgets_do_not_import_display():
    pytest.importorskip("anywidget")
    code = ("import sys, mvt.widgets; "
            "print(sorted(m for m in sys.modules if m.startswith('mvt.display')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=OUTSIDE, env=ENV, capture_output=True,
                         text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_imview_imports_neither_display_nor_widgets():
    code = ("import sys, mvt._imview; print(sorted(m for m in sys.modules "
            "if m.startswith(('mvt.display', 'mvt.widgets'))))")
    out = subprocess.run([sys.executable, "-c", code], cwd=OUTSIDE, env=ENV, capture_output=True,
                         text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_display_and_widgets_share_the_same_helpers():
    pytest.importorskip("anywidget")
    import mvt._imview as core
    from mvt.display import roi, show
    from mvt.widgets import image, trainseg

    for name in ("_render", "_png", "_readout", "_check_pixel", "_line_profile", "Profile"):
        assert getattr(show, name) is getattr(core, name)
    for name in ("_render", "_png", "_readout", "_check_pixel", "Roi", "_cut"):
        assert getattr(image, name) is getattr(core, name)
    assert roi.Roi is core.Roi and trainseg._render is core._render
