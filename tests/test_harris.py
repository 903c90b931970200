"""iharris, HarrisParams, max2d, markfeatures (manual: iharris, max2d, markfeatures)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import convolve2d

import mvt
from mvt._kernels import load
from mvt.features.harris import _harris, _NumpyKernels, _params


def _camera():
    return mvt.loadpgm(mvt.data.path("camera.pgm"))


def _reference_strength(im, k=0.04, sigma=1.0, harris=True):
    """Independent reference: MATLAB conv2 'same' (scipy convolve2d, odd kernels) and kgauss."""
    im = np.asarray(im, float)
    planes = im[..., None] if im.ndim == 2 else im
    dx = np.array([[-1, 0, 1]] * 3) / 3
    a = b = c = 0
    for q in range(planes.shape[2]):
        ix = convolve2d(planes[..., q], dx, mode="same")
        iy = convolve2d(planes[..., q], dx.T, mode="same")
        a, b, c = a + ix * ix, b + iy * iy, c + ix * iy
    g = mvt.kgauss(sigma)
    a, b, c = (convolve2d(v, g, mode="same") for v in (a, b, c))
    if harris:
        return a * b - c * c - k * (a + b) ** 2, (a, b, c)
    tr = a + b
    return np.where(tr != 0, (a * b - c * c) / np.where(tr != 0, tr, 1), 0), (a, b, c)


def test_defaults():
    p = mvt.iharris()
    assert p == mvt.HarrisParams()
    assert (p.k, p.cmin, p.cMinThresh, p.sigma, p.edgegap, p.nfeat, p.harris, p.tiling,
            p.distance) == (0.04, 0, 0.01, 1, 2, None, True, 1, 0)
    np.testing.assert_allclose(np.asarray(p.deriv), np.array([[-1, 0, 1]] * 3) / 3)
    assert mvt.iharris(nfeat=5).nfeat == 5


@pytest.mark.parametrize("harris", [True, False])
def test_strength_against_reference(harris):
    im = _camera()[100:228, 150:278]
    F, C = mvt.iharris(im, raw=True, harris=harris)
    Cref, (a, b, c) = _reference_strength(im, harris=harris)
    np.testing.assert_allclose(C, Cref, rtol=1e-10, atol=1e-9 * np.abs(Cref).max())
    # the grad field is the smoothed [Ix2, Iy2, Ixy] at each corner
    np.testing.assert_allclose(F.grad, np.column_stack([a[F.y, F.x], b[F.y, F.x], c[F.y, F.x]]),
                               rtol=1e-10)
    np.testing.assert_allclose(F.c, Cref[F.y, F.x], rtol=1e-9, atol=1e-9 * np.abs(Cref).max())


def test_corner_selection_matches_brute_force():
    im = _camera()[0:160, 0:200].astype(float)
    F, C = mvt.iharris(im, raw=True, distance=6, nfeat=40)
    # brute force: strict 8-neighbour maxima (edge replicated), edgegap 2, strongest first
    P = np.pad(C, 1, mode="edge")
    nb = np.stack([P[1 + di:1 + di + C.shape[0], 1 + dj:1 + dj + C.shape[1]]
                   for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)])
    peak = C > nb.max(axis=0)
    peak[:2], peak[-2:], peak[:, :2], peak[:, -2:] = False, False, False, False
    xs, ys = np.nonzero(peak.T)
    order = np.argsort(-C[ys, xs], kind="stable")
    cmax = C[ys[order[0]], xs[order[0]]]
    got = []
    for i in order:
        if C[ys[i], xs[i]] < 0 or C[ys[i], xs[i]] < 0.01 * cmax or len(got) == 40:
            break
        if all((xs[i] - x) ** 2 + (ys[i] - y) ** 2 >= 36 for x, y in got):
            got.append((xs[i], ys[i]))
    assert list(zip(F.x.tolist(), F.y.tolist(), strict=True)) == [(int(x), int(y)) for x, y in got]
    assert np.all(np.diff(F.c) <= 0)


def test_checkerboard_corners():
    # 8x8 squares of 12 pixels: the 49 inner junctions are at x, y = 12k - 0.5, k = 1..7. An
    # ideal board is symmetric about each junction, so the strength has a flat 2x2 top there and
    # no strict maximum; a little noise (as in any real picture) breaks the tie.
    board = (np.add.outer(np.arange(96) // 12, np.arange(96) // 12) % 2) * 200.0
    board += np.random.default_rng(5).normal(0, 1, board.shape)
    F = mvt.iharris(board, distance=6)
    assert len(F) == 49
    jx = np.round((F.x + 0.5) / 12)
    jy = np.round((F.y + 0.5) / 12)
    assert np.all(np.abs(F.x + 0.5 - 12 * jx) <= 0.5) and np.all(np.abs(F.y + 0.5 - 12 * jy) <= 0.5)
    assert len(set(zip(jx.tolist(), jy.tolist(), strict=True))) == 49
    assert jx.min() == 1 and jx.max() == 7


def test_square_corners_symmetric():
    im = np.zeros((40, 40))
    im[10:30, 10:30] = 1
    F = mvt.iharris(im, nfeat=4)
    assert sorted(zip(F.x.tolist(), F.y.tolist(), strict=True)) == [(10, 10), (10, 29), (29, 10),
                                                                   (29, 29)]
    assert np.allclose(F.c, F.c[0])
    assert F.x.dtype == np.int64 and F.grad.shape == (4, 3)
    assert isinstance(F[0].c, float) and F[0].grad.shape == (3,)


def test_colour_sums_planes():
    im = _camera()[200:300, 200:300].astype(float)
    rgb = np.dstack([im, im, im])
    F1, C1 = mvt.iharris(im, raw=True)
    F3, C3 = mvt.iharris(rgb, raw=True)
    # every squared gradient triples, so the Harris strength grows 9 times
    np.testing.assert_allclose(C3, 9 * C1, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(F3.grad, 3 * F1.grad, rtol=1e-12)
    astro = mvt.loadppm(mvt.data.path("astronaut.ppm"))[100:200, 100:200]
    Cref, _ = _reference_strength(astro)
    np.testing.assert_allclose(mvt.iharris(astro, raw=True).rawC, Cref, rtol=1e-10,
                               atol=1e-9 * np.abs(Cref).max())


def test_sigma_is_a_real_gaussian():
    im = _camera()[50:150, 50:150]
    for sigma in (0.7, 2.5):
        C = mvt.iharris(im, raw=True, sigma=sigma).rawC
        np.testing.assert_allclose(C, _reference_strength(im, sigma=sigma)[0], rtol=1e-10,
                                   atol=1e-9 * np.abs(C).max())


def test_thresholds_and_nfeat():
    im = _camera()
    F = mvt.iharris(im)
    assert np.all(F.c >= 0.01 * F.c[0]) and np.all(F.c >= 0)
    Fn = mvt.iharris(im, nfeat=10)
    assert Fn == F[:10]
    Fc = mvt.iharris(im, cmin=float(F.c[5]))
    assert len(Fc) == 6
    assert len(mvt.iharris(im, cMinThresh=0.5)) < len(F)
    assert len(mvt.iharris(im, nfeat=math.inf)) == len(F)
    for edgegap in (0, 5):
        G = mvt.iharris(im, edgegap=edgegap, cMinThresh=0)
        g = max(edgegap, 1)
        assert G.x.min() >= g and G.y.min() >= g
        assert G.x.max() <= 511 - g and G.y.max() <= 511 - g
    assert len(mvt.iharris(np.zeros((20, 20)))) == 0


@pytest.mark.parametrize("shape,T", [((50, 47), 3), ((64, 64), 2), ((31, 70), 4)])
def test_tiling_covers_every_pixel_once(shape, T):
    rng = np.random.default_rng(3)
    im = rng.random(shape)
    whole = mvt.iharris(im, cMinThresh=0, cmin=-np.inf, edgegap=1)
    tiled = mvt.iharris(im, cMinThresh=0, cmin=-np.inf, edgegap=1, tiling=T)
    # with no thresholds every candidate is reported exactly once, whatever the tiling
    assert len(tiled) == len(whole)
    assert set(zip(tiled.x.tolist(), tiled.y.tolist(), strict=True)) == \
        set(zip(whole.x.tolist(), whole.y.tolist(), strict=True))
    # tiles in order, rows outer: the tile index never decreases
    rows = np.array([(shape[0] * i) // T for i in range(T + 1)])
    cols = np.array([(shape[1] * i) // T for i in range(T + 1)])
    tile = (np.searchsorted(rows, tiled.y, side="right") - 1) * T + \
        np.searchsorted(cols, tiled.x, side="right") - 1
    assert np.all(np.diff(tile) >= 0)


def test_tiling_nfeat_per_tile():
    F = mvt.iharris(_camera(), tiling=3, nfeat=10, distance=20)
    assert len(F) <= 90
    edges = np.array([0, 170, 341, 512])  # floor(512 i / 3)
    tile = (np.searchsorted(edges, F.y, side="right") - 1) * 3 + \
        np.searchsorted(edges, F.x, side="right") - 1
    counts = np.bincount(tile, minlength=9)
    assert counts.max() <= 10 and len(F) > 60
    for t in range(9):
        pts = np.column_stack([F.x[tile == t], F.y[tile == t]]).astype(float)
        d = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))
        assert np.all(d[np.triu_indices(len(pts), 1)] >= 20)


def test_general_deriv_kernel():
    im = _camera()[0:80, 0:80].astype(float)
    sobel = np.array([[-1, 0, 1], [-2, 0, 2], [-1, 0, 1]], float)     # rank 1: separable path
    skew = np.array([[-1, 0, 1], [-2, 0, 2], [-1, 1, 1]], float)      # rank 3: 2-D path
    for dk in (sobel, skew):
        C = mvt.iharris(im, raw=True, deriv=dk).rawC
        ix, iy = convolve2d(im, dk, mode="same"), convolve2d(im, dk.T, mode="same")
        g = mvt.kgauss(1)
        a, b, c = (convolve2d(v, g, mode="same") for v in (ix * ix, iy * iy, ix * iy))
        ref = a * b - c * c - 0.04 * (a + b) ** 2
        np.testing.assert_allclose(C, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_numpy_and_compiled_paths_agree():
    im = mvt.loadppm(mvt.data.path("astronaut.ppm"))[::2, ::2]
    for kw in ({}, {"harris": False}, {"sigma": 2, "tiling": 2, "distance": 5}):
        p = _params(None, kw)
        F1, C1 = _harris(im, p, load("_harris"))
        F2, C2 = _harris(im, p, _NumpyKernels(load("_harris", "python")))
        np.testing.assert_allclose(C1, C2, rtol=1e-12, atol=1e-12 * np.abs(C1).max())
        assert np.array_equal(F1.x, F2.x) and np.array_equal(F1.y, F2.y)


def test_kernels_backends_identical(backend):
    rng = np.random.default_rng(4)
    k, kp = load("_harris", backend), load("_harris", "python")
    im = rng.random((2, 23, 19)) * 255
    kc, kr, g = np.ones(3) / 3, np.array([-1.0, 0, 1]), mvt.kgauss(1)[2] / mvt.kgauss(1)[2].sum()
    outs = [np.full((23, 19), np.nan) for _ in range(8)]  # every element must be written
    k.harris_separable(im, kc, kr, g, 0.04, True, *outs[:4])
    kp.harris_separable(im, kc, kr, g, 0.04, True, *outs[4:])
    for a, b in zip(outs[:4], outs[4:], strict=True):
        assert np.array_equal(a, b)
    a2 = np.ascontiguousarray(im[0])
    for f in ("conv_rows", "conv_cols"):
        for kern in (g, np.array([1.0, 2.0]), np.array([3.0])):
            assert np.array_equal(getattr(k, f)(a2, kern), getattr(kp, f)(a2, kern))
    np.testing.assert_allclose(k.conv_cols(a2, g), convolve2d(a2, g[:, None], mode="same"))
    np.testing.assert_allclose(k.conv_rows(a2, np.array([1.0, 2.0])),
                               mvt.filters._conv.conv2(a2, np.array([[1.0, 2.0]])))
    C = rng.random((15, 17))
    for lower in (-np.inf, 0.9):
        assert all(np.array_equal(u, v) for u, v in zip(k.local_maxima(C, 2, lower),
                                                       kp.local_maxima(C, 2, lower), strict=True))
    r, c = k.local_maxima(C, 2, 0.9)
    assert np.all(C[r, c] >= 0.9) and len(r) < len(k.local_maxima(C, 2, -np.inf)[0])
    D = rng.random((15, 17))
    for harris in (True, False):
        assert np.array_equal(k.strength(C, D, C * D, 0.04, harris),
                              kp.strength(C, D, C * D, 0.04, harris))
    x = rng.integers(0, 30, 80).astype(np.int64)
    y = rng.integers(0, 30, 80).astype(np.int64)
    assert np.array_equal(k.select_separated(x, y, 4.5, 20, 30, 30, 5),
                          kp.select_separated(x, y, 4.5, 20, 30, 30, 5))


@settings(max_examples=30)
@given(st.lists(st.tuples(st.integers(0, 49), st.integers(0, 49)), min_size=1, max_size=60),
       st.floats(0.5, 15), st.integers(1, 60))
def test_select_separated_property(pts, distance, nfeat):
    x = np.array([p[0] for p in pts], np.int64)
    y = np.array([p[1] for p in pts], np.int64)
    got = load("_harris").select_separated(x, y, distance, nfeat, 50, 50,
                                           max(math.ceil(distance), 1))
    want = []
    for i in range(len(x)):  # the greedy rule, brute force
        if len(want) < nfeat and all((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 >= distance ** 2
                                     for j in want):
            want.append(i)
    assert got.tolist() == want


def test_errors():
    im = np.zeros((10, 10))
    with pytest.raises(TypeError, match="iharris.*unknown parameter.*sigmaa"):
        mvt.iharris(im, sigmaa=1)
    with pytest.raises(TypeError, match="iharris.*params"):
        mvt.iharris(im, {"k": 1})
    with pytest.raises(ValueError, match="iharris.*sigma"):
        mvt.iharris(im, sigma=-1)
    with pytest.raises(ValueError, match="iharris.*nfeat"):
        mvt.iharris(im, nfeat=0)
    with pytest.raises(ValueError, match="iharris.*deriv"):
        mvt.iharris(im, deriv=[1, 2, 3])
    with pytest.raises(ValueError, match="iharris.*NaN"):
        mvt.iharris(np.full((5, 5), np.nan))
    with pytest.raises(TypeError, match="iharris.*harris"):
        mvt.iharris(im, harris="noble")
    with pytest.raises(TypeError, match="iharris.*im"):
        mvt.iharris("image.pgm")


def test_max2d():
    im = np.zeros((6, 7))
    im[2, 4], im[2, 5], im[3, 4] = 4, 2, 2
    r, c = mvt.max2d(im)
    assert (r, c) == (2 + 2 / 8, 4 + 2 / 8)
    assert mvt.max2d(im).r == r
    # ties: the first maximum in column-major order (lowest column, then row)
    t = np.zeros((5, 5))
    t[3, 1], t[1, 3] = 1, 1
    assert mvt.max2d(t) == (3.0, 1.0)
    # on the edge: the integer peak
    e = np.zeros((5, 5))
    e[0, 2] = 1
    assert mvt.max2d(e) == (0.0, 2.0)
    with pytest.raises(ValueError, match="max2d"):
        mvt.max2d(np.zeros(5))


@given(st.floats(-0.45, 0.45), st.floats(-0.45, 0.45))
def test_max2d_symmetric_peak(dr, dc):
    # a peak made of one pixel and its 4 neighbours in proportion: the centroid is exact
    im = np.zeros((7, 7))
    im[3, 3] = 1
    im[2, 3], im[4, 3] = max(-dr, 0), max(dr, 0)
    im[3, 2], im[3, 4] = max(-dc, 0), max(dc, 0)
    r, c = mvt.max2d(im)
    s = im.sum()
    assert r == pytest.approx(3 + (max(dr, 0) - max(-dr, 0)) / s)
    assert c == pytest.approx(3 + (max(dc, 0) - max(-dc, 0)) / s)


def test_markfeatures():
    import matplotlib.pyplot as plt

    plt.imshow(np.zeros((100, 100)), cmap="gray")
    lim = plt.gca().get_xlim(), plt.gca().get_ylim()
    im = np.zeros((100, 100))
    im[20:60, 30:80] = 1
    F = mvt.iharris(im)
    a = mvt.markfeatures(F, 2, "wd", (10, "w"))
    assert len(a) == 3
    np.testing.assert_array_equal(a[0].get_xdata(), F.x[:2])
    np.testing.assert_array_equal(a[0].get_ydata(), F.y[:2])
    assert a[2].get_text() == "1" and a[2].get_position() == (F.x[1] + 6, F.y[1] + 1)
    assert (plt.gca().get_xlim(), plt.gca().get_ylim()) == lim
    b = mvt.markfeatures(np.array([[1.5, 2.5], [3, 4], [5, 6]]), 0, "b*")
    assert len(b) == 1 and len(b[0].get_xdata()) == 3
    with pytest.raises(ValueError, match="markfeatures.*xy"):
        mvt.markfeatures(np.zeros((3, 3)))
    with pytest.raises(TypeError, match="markfeatures.*label"):
        mvt.markfeatures([[1, 2]], 0, "b*", "big")
    with pytest.raises(ValueError, match="markfeatures.*N"):
        mvt.markfeatures([[1, 2]], -1)
