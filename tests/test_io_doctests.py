"""The Examples sections of the file, video and acquisition functions run as written."""

from __future__ import annotations

import doctest
import importlib

import numpy as np
import pytest

MODULES = ["mvt.io.inr", "mvt.io.yuv", "mvt.io.netcam", "mvt.io.capture", "mvt.io.filter",
           "mvt.display.viewer"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, extraglobs={"np": np}, optionflags=doctest.ELLIPSIS
                             | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0
