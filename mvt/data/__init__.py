"""The data files that ship with mvt: test images and spectral tables.

Each file is listed in :data:`FILES` with what it is, where it came from and its licence (the
same table as the repository's ``data/README.md``). :func:`path` gives a file's location, and
the image loaders (:func:`camera`, :func:`coins`, :func:`astronaut`, :func:`coffee`,
:func:`chelsea`) read one as a NumPy array, as ``skimage.data`` does.

Examples
--------
>>> import mvt
>>> im = mvt.data.camera()
>>> im.shape, im.dtype
((512, 512), dtype('uint8'))
>>> mvt.data.path("coins.pgm").name
'coins.pgm'
>>> sorted(mvt.data.FILES)[:3]
['astm_g173.csv', 'astronaut.ppm', 'camera.pgm']
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np

__all__ = ["FILES", "DataFile", "astronaut", "camera", "chelsea", "coffee", "coins", "path"]

_HERE = Path(__file__).resolve().parent


class DataFile(NamedTuple):
    """What one shipped file is, where it came from, and its licence."""

    what: str
    source: str
    licence: str


_SKIMAGE = "scikit-image 0.26 skimage/data/{}.png"
FILES: dict[str, DataFile] = {
    "camera.pgm": DataFile("512x512 uint8 greyscale photograph ('cameraman')",
                           _SKIMAGE.format("camera"), "CC0 (photographer Lav Varshney)"),
    "coins.pgm": DataFile("303x384 uint8 greyscale, Greek coins from Pompeii",
                          _SKIMAGE.format("coins") + ", originally the Brooklyn Museum",
                          "no known copyright restrictions"),
    "astronaut.ppm": DataFile("512x512x3 uint8 colour, astronaut Eileen Collins",
                              _SKIMAGE.format("astronaut") + ", originally NASA",
                              "public domain (NASA)"),
    "coffee.ppm": DataFile("400x600x3 uint8 colour, a cup of coffee",
                           _SKIMAGE.format("coffee"), "CC0 (photographer Rachel Michetti)"),
    "chelsea.ppm": DataFile("300x451x3 uint8 colour, a cat", _SKIMAGE.format("chelsea"),
                            "CC0 (photographer Stefan van der Walt)"),
    "cie1931_2deg_1nm.csv": DataFile(
        "CIE 1931 2-degree colour matching functions, 360-830 nm at 1 nm",
        "CIE 018:2019 table as distributed by CVRL (UCL), via luxpy 1.12.5's copy",
        "CIE standard reference data, free for use in colorimetry"),
    "astm_g173.csv": DataFile(
        "ASTM G173-03 reference solar spectral irradiance, 280-4000 nm, W/m^2/nm",
        "NREL's distribution of the ASTM G173-03 tables (SMARTS v2.9.2), via pvlib 0.16.1",
        "U.S. government laboratory public distribution"),
}


def path(name: str) -> Path:
    """The path of the shipped data file ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`FILES`, e.g. ``"camera.pgm"``.

    Returns
    -------
    pathlib.Path
        The file inside the installed package (``mvt/data``), or the repository's ``data/``
        folder in a source tree or an editable install.

    Raises
    ------
    FileNotFoundError
        If mvt ships no such file.

    Examples
    --------
    >>> import mvt
    >>> mvt.loadpgm(mvt.data.path("camera.pgm")).shape
    (512, 512)
    """
    if not isinstance(name, str):
        raise TypeError(f"path: name must be a str, got {type(name).__name__}")
    for base in (_HERE, _HERE.parent.parent / "data"):
        candidate = base / name
        if name in FILES and candidate.is_file():
            return candidate
    raise FileNotFoundError(
        f"path: mvt ships no data file named {name!r}; the files are {sorted(FILES)}")


def _pgm(name: str) -> np.ndarray:
    from ..io import loadpgm

    return loadpgm(path(name))


def _ppm(name: str) -> np.ndarray:
    from ..io import loadppm

    return loadppm(path(name))


def camera() -> np.ndarray:
    """The 512x512 uint8 greyscale 'cameraman' photograph (``camera.pgm``).

    Examples
    --------
    >>> import mvt
    >>> int(mvt.data.camera()[0, 0])
    200
    """
    return _pgm("camera.pgm")


def coins() -> np.ndarray:
    """The 303x384 uint8 greyscale image of Greek coins (``coins.pgm``).

    Examples
    --------
    >>> import mvt
    >>> mvt.data.coins().shape
    (303, 384)
    """
    return _pgm("coins.pgm")


def astronaut() -> np.ndarray:
    """The 512x512x3 uint8 colour photograph of astronaut Eileen Collins (``astronaut.ppm``).

    Examples
    --------
    >>> import mvt
    >>> mvt.data.astronaut().shape
    (512, 512, 3)
    """
    return _ppm("astronaut.ppm")


def coffee() -> np.ndarray:
    """The 400x600x3 uint8 colour photograph of a cup of coffee (``coffee.ppm``).

    Examples
    --------
    >>> import mvt
    >>> mvt.data.coffee().shape
    (400, 600, 3)
    """
    return _ppm("coffee.ppm")


def chelsea() -> np.ndarray:
    """The 300x451x3 uint8 colour photograph of a cat (``chelsea.ppm``).

    Examples
    --------
    >>> import mvt
    >>> mvt.data.chelsea().shape
    (300, 451, 3)
    """
    return _ppm("chelsea.ppm")
