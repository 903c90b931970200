"""The Hough transform (ihough, ihough_xy, houghpeaks) against scikit-image."""

from __future__ import annotations

import math

import numpy as np

import mvt
from mvt.data import path as data_path
from mvt.validation.harness import check, compare, no_equivalent


def _edge_images():
    im = mvt.loadpgm(data_path("camera.pgm"))[::2, ::2]
    e = mvt.isobel(im)
    yield "camera.pgm/2 Sobel > 25 %", e > 0.25 * e.max()
    rng = np.random.default_rng(21)
    yield "random 90x130 (p = 0.02)", rng.random((90, 130)) < 0.02


@check
def ihough_vs_skimage_hough_line():
    from skimage.transform import hough_line

    for name, edges in _edge_images():
        nr, nc = edges.shape
        nth = 90
        theta = np.arange(nth) * math.pi / nth
        # d = y cos(theta) + x sin(theta) is skimage's rho = x cos(t) + y sin(t), t = pi/2 - theta
        H_sk, _, dists = hough_line(edges, theta=np.pi / 2 - theta)
        rows, cols = np.nonzero(edges)
        D = int(-dists[0])
        H = mvt.ihough_xy(np.column_stack([cols, rows]), [-D, D], nth)
        # Both round half away from zero, with unit weights (a binary edge image). A vote whose
        # offset is exactly a half-integer (theta = 30 deg: x sin(theta) = x/2) may go either way,
        # because skimage's cos(pi/2 - theta) is not sin(theta) to the last bit. So the check is:
        # the votes in a different cell are no more than the votes on exact half-integers.
        moved = float(np.abs(H.h - H_sk).sum() / 2)
        d = rows[:, None] * np.cos(theta) + cols[:, None] * np.sin(theta)
        ties = float(np.sum(np.abs(d - np.floor(d) - 0.5) < 1e-9))
        yield compare("ihough_xy", "skimage.transform.hough_line", f"{name}, 90 angles, step 1",
                      moved, 0, ties, detail=f"votes in a different cell, of {H.h.sum():.0f}; "
                      f"tolerance = votes on exact half-integer offsets ({ties:.0f})")
        # ihough itself: the offsets 0..nr-1 of the same accumulator (weights |edges| = 1)
        Hi = mvt.ihough(edges.astype(float), Nd=nr, Nth=nth, border=0, edgeThresh=0)
        np.testing.assert_allclose(Hi.d, np.arange(nr))
        yield compare("ihough", "skimage.transform.hough_line, rows d = 0..H-1", name, Hi.h,
                      H_sk[D:D + nr], 0)


def _line_image():
    from skimage.draw import line

    im = np.zeros((200, 240), dtype=bool)
    truth = []
    for r0, c0, r1, c1 in ((20, 10, 180, 230), (150, 5, 30, 235), (10, 60, 190, 60),
                           (100, 0, 100, 239)):
        rr, cc = line(r0, c0, r1, c1)
        im[rr, cc] = True
        # d = y cos(theta) + x sin(theta) with the normal (cos, sin) perpendicular to the line
        th = math.atan2(c1 - c0, r1 - r0) + math.pi / 2
        th = th % math.pi
        truth.append((r0 * math.cos(th) + c0 * math.sin(th), th))
    return im, truth


def _normalise(d, th):
    # (d, theta) and (-d, theta - pi) are the same line: bring theta into [0, pi)
    th = np.asarray(th, float)
    d = np.asarray(d, float)
    flip = th < 0
    return np.where(flip, -d, d), np.where(flip, th + math.pi, th)


@check
def houghpeaks_vs_skimage_hough_line_peaks():
    from skimage.transform import hough_line, hough_line_peaks

    im, truth = _line_image()
    nth = 180
    theta = np.arange(nth) * math.pi / nth
    H_sk, angles, dists = hough_line(im, theta=np.pi / 2 - theta)
    _, a_sk, d_sk = hough_line_peaks(H_sk, angles, dists, num_peaks=4)
    d_sk, th_sk = _normalise(d_sk, np.pi / 2 - a_sk)
    rows, cols = np.nonzero(im)
    D = int(-dists[0])
    p = mvt.houghpeaks(mvt.ihough_xy(np.column_stack([cols, rows]), [-D, D], nth), 4,
                       radius=8, houghThresh=0.3)
    d_mv, th_mv = _normalise(p[:, 0], p[:, 1])
    # pair each line with the nearest of the other set (same line: theta within 5 degrees)
    for name, (dd, tt) in (("skimage.transform.hough_line_peaks", (d_sk, th_sk)),
                           ("the drawn lines", tuple(np.array(truth).T))):
        err_d, err_t = [], []
        for d0, t0 in zip(dd, tt, strict=True):
            dt = np.abs(np.angle(np.exp(1j * (th_mv - t0))))
            k = int(np.argmin(dt))
            err_t.append(dt[k])
            err_d.append(abs(d_mv[k] - d0) if abs(th_mv[k] - t0) < 1 else abs(d_mv[k] + d0))
        # 1 degree cells, 1 pixel offsets: lines agree to a cell; ours are refined
        yield compare("houghpeaks", name, "4 drawn lines 200x240, d (pixels)",
                      np.max(err_d), 0, 1.5)
        yield compare("houghpeaks", name, "4 drawn lines 200x240, theta (rad)",
                      np.max(err_t), 0, math.radians(1.5))


@check
def houghoverlay_vs_line_equation():
    from matplotlib.figure import Figure

    ax = Figure().add_subplot()
    ax.imshow(np.zeros((120, 160)))
    p = np.array([[30.0, 0.0], [60.0, np.pi / 2], [80.0, 0.4], [50.0, 1.2], [-20.0, -0.9]])
    lines = mvt.houghoverlay(p, "g", ax=ax)
    err = []
    for (d, theta), h in zip(p, lines, strict=True):
        x, y = np.asarray(h.get_xdata(), float), np.asarray(h.get_ydata(), float)
        # every drawn point satisfies d = y cos(theta) + x sin(theta), x the column
        err.append(np.max(np.abs(y * np.cos(theta) + x * np.sin(theta) - d)))
    yield compare("houghoverlay", "d = y cos(theta) + x sin(theta) at the drawn points",
                  "5 lines on a 160x120 image (pixels)", np.array(err), np.zeros(len(p)),
                  tolerance=1e-12)


@check
def hough_without_equivalent():
    yield no_equivalent(
        "houghshow", "draws the accumulator as an image; the accumulator is ihough's rows",
        ["tests/test_hough.py::test_houghshow_and_overlay"])
    yield no_equivalent(
        "HoughParams", "the documented defaults of ihough's options, checked against the manual",
        ["tests/test_hough.py::test_defaults"])
