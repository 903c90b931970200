"""PNM files against OpenCV and Pillow: what one writes, the other reads, bit for bit."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare


def _images():
    rng = np.random.default_rng(3)
    yield "camera.pgm (512x512 uint8)", mvt.loadpgm(data_path("camera.pgm"))
    yield "astronaut.ppm (512x512x3 uint8)", mvt.loadppm(data_path("astronaut.ppm"))
    yield "random 37x53 uint16", rng.integers(0, 65536, (37, 53), dtype=np.uint16)
    yield "random 20x31x3 uint16", rng.integers(0, 65536, (20, 31, 3), dtype=np.uint16)


def _bgr(im):
    return im[..., ::-1] if im.ndim == 3 else im


@check
def savepnm_read_by_opencv():
    import cv2

    with tempfile.TemporaryDirectory() as d:
        for name, im in _images():
            path = str(Path(d) / ("a.ppm" if im.ndim == 3 else "a.pgm"))
            mvt.savepnm(path, im)
            ref = _bgr(cv2.imread(path, cv2.IMREAD_UNCHANGED))
            yield compare("savepnm", "cv2.imread(IMREAD_UNCHANGED)", name, im, ref, tolerance=0)


@check
def loadpnm_of_opencv_files():
    import cv2

    with tempfile.TemporaryDirectory() as d:
        for name, im in _images():
            for binary in (1, 0):
                path = str(Path(d) / ("b.ppm" if im.ndim == 3 else "b.pgm"))
                cv2.imwrite(path, _bgr(im), [cv2.IMWRITE_PXM_BINARY, binary])
                got = mvt.loadppm(path) if im.ndim == 3 else mvt.loadpgm(path)
                kind = "raw" if binary else "plain (ASCII)"
                yield compare("loadppm" if im.ndim == 3 else "loadpgm", "cv2.imwrite", f"{name}, "
                              f"{kind}", got, im, tolerance=0)


@check
def pnm_against_pillow():
    from PIL import Image

    with tempfile.TemporaryDirectory() as d:
        for name, im in _images():
            if im.dtype != np.uint8:
                continue  # Pillow writes 16-bit PGM only through mode 'I;16', not RGB
            path = str(Path(d) / ("c.ppm" if im.ndim == 3 else "c.pgm"))
            Image.fromarray(im).save(path)
            got = mvt.loadppm(path) if im.ndim == 3 else mvt.loadpgm(path)
            yield compare("loadpgm/loadppm", "PIL.Image.save", name, got, im, tolerance=0)
            mvt.savepnm(path, im, comment="written by mvt")
            yield compare("savepnm", "PIL.Image.open", name, np.asarray(Image.open(path)), im,
                          tolerance=0)
