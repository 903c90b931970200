"""Labelling and k-means against scikit-image, OpenCV and SciPy."""

from __future__ import annotations

import warnings

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare, no_equivalent


def _canonical(labels: np.ndarray) -> np.ndarray:
    """Relabel 1..n in row-major order of first pixel: equal iff the partitions are equal."""
    flat = labels.ravel()
    _, first, inverse = np.unique(flat, return_index=True, return_inverse=True)
    rank = np.empty(first.size, np.int64)
    rank[np.argsort(first)] = np.arange(1, first.size + 1)
    return rank[inverse].reshape(labels.shape)


def _images():
    coins = mvt.loadpgm(data_path("coins.pgm"))
    camera = mvt.loadpgm(data_path("camera.pgm"))
    rng = np.random.default_rng(5)
    yield "coins.pgm > 100 (binary)", coins > 100
    yield "camera.pgm // 64 (4 levels)", camera // 64
    yield "random 200x300, 3 values", rng.integers(0, 3, (200, 300)).astype(np.uint8)
    yield "dots pattern 256", mvt.testpattern("dots", 256, 50, 10)


@check
def ilabel_vs_skimage_label():
    import skimage.measure

    for name, im in _images():
        for connect, conn in ((4, 1), (8, 2)):
            ours = mvt.ilabel(im, connect).labels
            ref = skimage.measure.label(np.asarray(im, np.int64), background=-1,
                                        connectivity=conn)
            # tolerance 0: the same partition, and both number regions in row-major order
            yield compare("ilabel", f"skimage.measure.label(background=-1, connectivity={conn})",
                          f"{name}, connect={connect}", ours, _canonical(ref), tolerance=0)


@check
def ilabel_vs_cv2_connected_components():
    import cv2

    for name, im in _images():
        if len(np.unique(im)) != 2:
            continue
        fg = (np.asarray(im) == np.asarray(im).max()).astype(np.uint8)
        for connect in (4, 8):
            ours = mvt.ilabel(fg, connect).labels
            # OpenCV labels the non-zero pixels only: label the background as a second image
            nf, lf = cv2.connectedComponents(fg, connectivity=connect, ltype=cv2.CV_32S)
            _, lb = cv2.connectedComponents(1 - fg, connectivity=connect, ltype=cv2.CV_32S)
            both = np.where(fg == 1, lf, lb + nf)
            yield compare("ilabel", "cv2.connectedComponents (foreground and background)",
                          f"{name}, connect={connect}", ours, _canonical(both), tolerance=0)


@check
def kmeans_vs_cv2_and_scipy():
    import cv2
    from scipy.cluster.vq import kmeans2

    rng = np.random.default_rng(11)
    true = np.array([[20.0, 30.0, 200.0], [200.0, 40.0, 30.0], [90.0, 180.0, 60.0],
                     [240.0, 240.0, 240.0]])
    data = np.concatenate([c + rng.normal(0, 6, (500, 3)) for c in true])
    c, s = mvt.kmeans(data, 4, rows=True)
    # cv2.kmeans starts from k-means++ seeds: on well-separated clusters it finds the same
    # clusters, in another order. float32 arithmetic: tolerance 1e-3 grey levels.
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 300, 1e-6)
    cv2.setRNGSeed(1)
    _, lab, cc = cv2.kmeans(data.astype(np.float32), 4, None, crit, 3, cv2.KMEANS_PP_CENTERS)
    order = np.argsort(cc[:, 0])
    yield compare("kmeans", "cv2.kmeans (k-means++, 3 attempts)", "4 separated RGB clusters",
                  c[np.argsort(c[:, 0])], cc[order], tolerance=1e-3)
    # cv2's cluster j is mvt's cluster with the nearest centre
    remap = np.argmin(((cc[:, None, :] - c[None, :, :]) ** 2).sum(axis=2), axis=1)
    yield compare("kmeans", "cv2.kmeans labels", "4 separated RGB clusters (mismatches)",
                  np.count_nonzero(remap[lab.ravel()] != s), 0, tolerance=0)
    # SciPy's kmeans2 from the same start (mvt's farthest-point seeds) is the same Lloyd
    # iteration: only rounding differs
    from mvt.segmentation.clustering import _maximin

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an empty cluster would warn: it must not happen here
        cs, ls = kmeans2(data, _maximin(data, 4), iter=100, minit="matrix")
    yield compare("kmeans", "scipy.cluster.vq.kmeans2(minit='matrix', same start)",
                  "4 separated RGB clusters", c, cs, tolerance=1e-9)
    yield compare("kmeans", "scipy.cluster.vq.kmeans2 labels",
                  "4 separated RGB clusters (mismatches)", np.count_nonzero(ls != s), 0,
                  tolerance=0)
    im = mvt.loadpgm(data_path("camera.pgm"))
    c1, s1 = mvt.kmeans(im, 4)
    lo, hi = float(im.min()), float(im.max())
    start = (lo + np.arange(4) / 3 * (hi - lo))[:, None]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cs, ls = kmeans2(im.reshape(-1, 1).astype(np.float64), start, iter=200, minit="matrix")
    # the histogram path of mvt against SciPy on every pixel: same sums, rounding only
    yield compare("kmeans", "scipy.cluster.vq.kmeans2(minit='matrix', same start)",
                  "camera.pgm uint8, 4 clusters (histogram path)", c1, cs[:, 0], tolerance=1e-9)
    yield compare("kmeans", "scipy.cluster.vq.kmeans2 labels",
                  "camera.pgm uint8, 4 clusters (mismatches)",
                  np.count_nonzero(ls.reshape(im.shape) != s1), 0, tolerance=0)


def _colour_images():
    rng = np.random.default_rng(9)
    yield "astronaut.ppm uint8", mvt.loadppm(data_path("astronaut.ppm"))
    im = rng.uniform(0, 1, (60, 80, 3))
    im[::7, ::5] = 0  # black pixels: no chromaticity
    yield "random float 60x80 with black pixels", im


@check
def colordistance_vs_numpy_definition():
    for name, im in _colour_images():
        x = np.asarray(im, np.float64)
        s = x.sum(axis=2)
        with np.errstate(invalid="ignore", divide="ignore"):
            r, g = x[..., 0] / s, x[..., 1] / s  # NaN for black pixels, as colordistance
        for rg in ((0.5, 0.3), (1 / 3, 1 / 3)):
            ref = np.sqrt((r - rg[0]) ** 2 + (g - rg[1]) ** 2)
            # the same ratios and a hypot instead of sqrt of squares: 1e-15 of sqrt(2)
            yield compare("colordistance", "sqrt((R/S - r0)^2 + (G/S - g0)^2), S = R+G+B",
                          f"{name}, rg={rg[0]:.3g},{rg[1]:.3g}", mvt.colordistance(im, rg), ref,
                          tolerance=1e-15)


@check
def colorseg_vs_numpy_definition():
    rng = np.random.default_rng(10)
    table = rng.random((256, 256))
    for name, im in _colour_images():
        x = np.asarray(im, np.float64)
        s = x.sum(axis=2)
        safe = np.where(s == 0, 1, s)
        # round half away from zero of non-negative values: floor(v + 0.5)
        ri = np.floor(255 * x[..., 0] / safe + 0.5).astype(int)
        gi = np.floor(255 * x[..., 1] / safe + 0.5).astype(int)
        ref = np.where(s == 0, 0.0, table[gi, ri])
        # a table look-up: the same entries (tolerance 0)
        yield compare("colorseg", "table[floor(255 G/S + 0.5), floor(255 R/S + 0.5)], 0 if "
                      "black", f"{name}, random fuzzy table", mvt.colorseg(im, table), ref,
                      tolerance=0)


@check
def segmentation_without_equivalent():
    yield no_equivalent(
        "trainseg", "builds the colorseg table from clicks in a widget or from given pixels; "
        "the table it builds is checked through colorseg",
        ["tests/test_segmentation_colour.py::test_trainseg_then_colorseg_classifies_the_training"
         "_pixels", "tests/test_segmentation_colour.py::test_property_training_every_pixel",
         "tests/test_widgets.py::test_trainseg_clicks_build_the_core_map"])
