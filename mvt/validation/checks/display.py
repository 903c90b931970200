"""Display and region of interest against scikit-image: iroi's crop, idisp's line profile and
the grey-level display mapping (idisp, idisp2)."""

from __future__ import annotations

import math

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.display.show import _line_profile, _render
from mvt.validation.harness import check, compare, no_equivalent


def _images():
    yield "camera.pgm", mvt.loadpgm(data_path("camera.pgm"))
    yield "astronaut.ppm", mvt.loadppm(data_path("astronaut.ppm"))


@check
def iroi_vs_skimage_crop():
    from skimage.util import crop

    for name, im in _images():
        h, w = im.shape[:2]
        for (top, left), (bottom, right) in ([[0, 0], [h - 1, w - 1]], [[10, 20], [200, 311]],
                                             [[h - 1, 0], [h - 1, w - 1]], [[37, 5], [37, 5]]):
            widths = ((top, h - 1 - bottom), (left, w - 1 - right)) + ((0, 0),) * (im.ndim - 2)
            sub = mvt.iroi(im, [[top, left], [bottom, right]]).subimage
            # a selection: exactly the same pixels (tolerance 0)
            yield compare("iroi", "skimage.util.crop", f"{name} [[{top}, {left}], "
                          f"[{bottom}, {right}]]", sub, crop(im, widths), tolerance=0)


@check
def line_profile_vs_skimage_profile_line():
    from skimage.measure import profile_line

    im = mvt.loadpgm(data_path("camera.pgm")).astype(np.float64)
    # horizontal and vertical segments: both sample every pixel once, nearest neighbour
    for p0, p1 in (((3, 100), (500, 100)), ((256, 0), (256, 511)), ((400, 300), (20, 300))):
        ours = _line_profile(im, p0, p1).values
        ref = profile_line(im, p0[::-1], p1[::-1], order=0, mode="constant")
        yield compare("idisp 'line'", "skimage.measure.profile_line(order=0)",
                      f"camera.pgm {p0} to {p1}", ours, ref, tolerance=0)
    # a diagonal: Release 2 takes one sample per column or row (max(|dx|, |dy|) + 1 samples);
    # profile_line takes ceil(length) + 1 samples along the Euclidean length. Compared at the
    # same positions: the nearest pixels of our samples are where the line passes.
    p0, p1 = (10, 20), (310, 420)
    ours = _line_profile(im, p0, p1)
    t = np.linspace(0, 1, len(ours.values))
    xs = p0[0] + t * (p1[0] - p0[0])
    ys = p0[1] + t * (p1[1] - p0[1])
    dist = np.hypot(ours.points[:, 0] - xs, ours.points[:, 1] - ys)
    yield compare("idisp 'line'", "the exact segment", "camera.pgm diagonal: sample to line "
                  "distance (pixels)", dist.max(), 0.0, tolerance=np.sqrt(0.5),
                  detail="nearest-pixel sampling is within half a pixel in x and y")
    ref = profile_line(im, p0[::-1], p1[::-1], order=0, mode="constant")
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    known = math.ceil(math.hypot(dx, dy)) - max(abs(dx), abs(dy))  # 500 - 400 samples
    yield compare("idisp 'line'", "skimage.measure.profile_line(order=0)",
                  "camera.pgm diagonal: number of samples", len(ours.values), len(ref),
                  tolerance=known,
                  intended_difference="one sample per column or row, whichever the line spans "
                                      "more (Release 2); skimage samples every unit of length")


@check
def display_mapping_vs_skimage_rescale_intensity():
    from skimage.exposure import rescale_intensity

    rng = np.random.default_rng(3)
    cases = [("camera.pgm", mvt.loadpgm(data_path("camera.pgm")).astype(np.float64)),
             ("random floats -3..7", rng.uniform(-3, 7, (64, 80))),
             ("coins.pgm", mvt.loadpgm(data_path("coins.pgm")).astype(np.float64))]
    for name, im in cases:
        ref = rescale_intensity(im, out_range=(0.0, 255.0))
        # imagesc with gray(256) bins values into 256 equal intervals (index floor(256 t));
        # a linear rescale rounds 255 t: the two differ by at most one grey level
        yield compare("idisp2 (n=256)", "skimage.exposure.rescale_intensity", name,
                      _render(im, (None, None), 256), ref, tolerance=1.0)
        lo, hi = np.percentile(im, [10, 90])
        ref = rescale_intensity(np.clip(im, lo, hi), out_range=(0.0, 255.0))
        yield compare("idisp2 clip [lo, hi]", "skimage.exposure.rescale_intensity(clipped)",
                      f"{name}, 10th..90th percentile", _render(im, (lo, hi), 256), ref,
                      tolerance=1.0)


@check
def display_without_equivalent():
    yield no_equivalent(
        "xv", "starts an external viewer program on a temporary PNM file (the file is savepnm's, "
        "checked in the pnm rows)",
        ["tests/test_io_xv.py::test_shows_the_image_without_blocking_and_removes_the_file",
         "tests/test_io_xv.py::test_colour_image_is_a_ppm"])
