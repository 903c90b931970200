"""Blob features and image moments against scikit-image (regionprops, moments) and OpenCV."""

from __future__ import annotations

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare


def _binary_images():
    coins = mvt.loadpgm(data_path("coins.pgm"))
    yield "coins.pgm > 100", coins > 100
    yield "dots pattern 256", mvt.testpattern("dots", 256, 50, 10) > 0
    rng = np.random.default_rng(8)
    yield "random 120x160 (p = 0.4)", rng.random((120, 160)) < 0.4


@check
def iblobs_vs_regionprops():
    import skimage.measure

    for name, im in _binary_images():
        F = mvt.iblobs(im)
        fg = F[F.value == 1]
        L = mvt.ilabel(im).labels
        # regionprops of the foreground regions, in the same label numbering
        props = skimage.measure.regionprops(np.where(im, L, 0))
        props = sorted(props, key=lambda p: p.label)
        assert [p.label for p in props] == fg.label.tolist()
        area = np.array([p.area for p in props], float)
        cy, cx = np.array([p.centroid for p in props]).T
        # skimage's axis lengths are full lengths: 4 sqrt(lambda) = 2 a; tolerance 1e-9 pixels
        major = np.array([p.axis_major_length for p in props])
        minor = np.array([p.axis_minor_length for p in props])
        # skimage's orientation is measured from the row axis, counter-clockwise in (row, col):
        # theta (from +x, y down) = pi/2 - orientation, taken modulo pi
        orient = np.array([p.orientation for p in props])
        dtheta = np.angle(np.exp(2j * (fg.theta - (np.pi / 2 - orient)))) / 2
        round_ = fg.a - fg.b < 1e-9  # a circle has no orientation
        yield compare("iblobs area", "skimage.measure.regionprops area", name, fg.area, area,
                      tolerance=0)
        yield compare("iblobs x, y", "regionprops centroid (col, row)", name,
                      np.stack([fg.x, fg.y]), np.stack([cx, cy]), tolerance=1e-9)
        yield compare("iblobs 2a, 2b", "regionprops axis_major_length, axis_minor_length", name,
                      np.stack([2 * fg.a, 2 * fg.b]), np.stack([major, minor]), tolerance=1e-7)
        yield compare("iblobs theta", "pi/2 - regionprops orientation (mod pi)",
                      f"{name} (non-circular blobs)", dtheta[~round_], 0 * dtheta[~round_],
                      tolerance=1e-9)
        bbox = np.array([p.bbox for p in props])  # (min_row, min_col, max_row + 1, max_col + 1)
        yield compare("iblobs bounding box", "regionprops bbox (exclusive max)", name,
                      np.stack([fg.miny, fg.minx, fg.maxy + 1, fg.maxx + 1], axis=1), bbox,
                      tolerance=0)


@check
def iblobs_vs_cv2_moments_and_stats():
    import cv2

    for name, im in _binary_images():
        F = mvt.iblobs(im)
        L = mvt.ilabel(im).labels
        fg = F[F.value == 1]
        ours, ref = [], []
        for blob in fg[:200]:
            m = cv2.moments((L == blob.label).astype(np.uint8), binaryImage=True)
            ours.append([blob.m00, blob.m10, blob.m01, blob.m20, blob.m02, blob.m11])
            ref.append([m["m00"], m["m10"], m["m01"], m["m20"], m["m02"], m["m11"]])
        # raw moments of 0-based pixel coordinates, x the column: the same definition.
        yield compare("iblobs m00..m11", "cv2.moments(binaryImage=True)", name, ours, ref,
                      tolerance=1e-9, relative=True)
        n, lab, stats, cent = cv2.connectedComponentsWithStats(im.astype(np.uint8), connectivity=4)
        order = np.argsort([np.flatnonzero(lab.ravel() == k)[0] for k in range(1, n)])
        st = stats[1:][order]
        yield compare("iblobs area, bbox", "cv2.connectedComponentsWithStats", name,
                      np.stack([fg.area, fg.minx, fg.miny, fg.maxx - fg.minx + 1,
                                fg.maxy - fg.miny + 1], axis=1),
                      st[:, [cv2.CC_STAT_AREA, cv2.CC_STAT_LEFT, cv2.CC_STAT_TOP,
                             cv2.CC_STAT_WIDTH, cv2.CC_STAT_HEIGHT]], tolerance=0)
        yield compare("iblobs x, y", "cv2.connectedComponentsWithStats centroids", name,
                      np.stack([fg.x, fg.y], axis=1), cent[1:][order], tolerance=1e-9)


@check
def imoments_vs_skimage_moments():
    import skimage.measure

    camera = mvt.loadpgm(data_path("camera.pgm")).astype(np.float64)
    inputs = [("camera.pgm (greyscale weights)", camera),
              ("camera.pgm > 128 (binary)", (camera > 128).astype(np.float64))]
    for name, im in inputs:
        f = mvt.imoments(im)
        M = skimage.measure.moments(im, order=2)  # M[i, j] = sum row^i col^j I
        ours = [f.m00, f.m10, f.m01, f.m20, f.m02, f.m11]
        ref = [M[0, 0], M[0, 1], M[1, 0], M[0, 2], M[2, 0], M[1, 1]]
        yield compare("imoments", "skimage.measure.moments(order=2)", name, ours, ref,
                      tolerance=1e-12, relative=True)
        mu = skimage.measure.moments_central(im, order=2)
        u = np.array([[mu[0, 2], mu[1, 1]], [mu[1, 1], mu[2, 0]]]) / mu[0, 0]
        lam = np.linalg.eigvalsh(u)
        yield compare("imoments a, b", "2 sqrt(eig(skimage moments_central) / m00)", name,
                      [f.a, f.b], 2 * np.sqrt(lam[::-1]), tolerance=1e-9, relative=True)
