"""mvt.data: the shipped files, their provenance, and the loaders."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import mvt
import mvt.data

ROOT = Path(__file__).resolve().parents[1]


def test_every_shipped_file_is_listed_with_its_provenance():
    shipped = {p.name for p in (ROOT / "data").iterdir() if p.is_file() and p.name != "README.md"}
    assert set(mvt.data.FILES) == shipped
    readme = (ROOT / "data" / "README.md").read_text()
    for name, info in mvt.data.FILES.items():
        assert re.search(rf"^\| `{re.escape(name)}` \|", readme, re.M), name
        assert info.what and info.source and info.licence
        assert mvt.data.path(name).is_file()


@pytest.mark.parametrize(("loader", "shape"), [
    ("camera", (512, 512)), ("coins", (303, 384)), ("astronaut", (512, 512, 3)),
    ("coffee", (400, 600, 3)), ("chelsea", (300, 451, 3))])
def test_image_loaders_read_the_documented_images(loader, shape):
    name = loader + (".pgm" if len(shape) == 2 else ".ppm")
    im = getattr(mvt.data, loader)()
    assert im.shape == shape and im.dtype == np.uint8
    assert mvt.data.FILES[name].what.startswith("x".join(map(str, shape)))
    # the loader reads the file itself: the same pixels as the file's own reader
    reader = mvt.loadpgm if len(shape) == 2 else mvt.loadppm
    np.testing.assert_array_equal(im, reader(mvt.data.path(name)))


def test_unknown_names_and_wrong_types_are_refused():
    with pytest.raises(FileNotFoundError, match="no data file named 'lena.pgm'"):
        mvt.data.path("lena.pgm")
    with pytest.raises(FileNotFoundError):
        mvt.data.path("../pyproject.toml")  # only the listed files, never a path outside
    with pytest.raises(TypeError, match="path: name must be a str"):
        mvt.data.path(3)


def test_data_is_public_and_lazy():
    assert "data" in dir(mvt)
    assert mvt.data is mvt.__getattr__("data")
