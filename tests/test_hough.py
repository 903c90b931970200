"""ihough, ihough_xy, houghpeaks, houghshow, houghoverlay (manual: ihough)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mvt
from mvt._kernels import load
from mvt.filters._conv import conv2

# The manual's printed result of houghpeaks(ihough(isobel(testpattern('squares',256,256,128))),4)
MANUAL_P = np.array([[191.2381, 0, 1.0000],
                     [190.9003, 1.5647, 1.0000],
                     [69.8095, 0.0491, 0.6455],
                     [70.1650, 1.5239, 0.6455]])


def _sobel(im):
    # Release 2's isobel: conv2 with [1 0 -1; 2 0 -2; 1 0 -1] and its transpose (semantics §5)
    sh = np.array([[1, 0, -1], [2, 0, -2], [1, 0, -1]], float)
    return np.hypot(conv2(im, sh), conv2(im, sh.T))


@pytest.fixture(scope="module")
def squares():
    im = mvt.testpattern("squares", 256, 256, 128)
    expected = np.zeros((256, 256))
    expected[63:192, 63:192] = 1  # one square, rows and columns 63..191 (0-based)
    assert np.array_equal(im, expected)
    return im


def test_manual_example_release2_coordinates(squares):
    # Voting with Release 2's 1-based coordinates and offset range 1..nrows reproduces the
    # printed numbers exactly: the accumulator, the peak search and the refinement are R2's.
    e = _sobel(squares)
    r, c = np.nonzero(e > 0.1 * e.max())
    keep = (c >= 8) & (c < 256 - 8) & (r >= 8) & (r < 256 - 8)
    r, c = r[keep], c[keep]
    H = mvt.ihough_xy(np.column_stack([c + 1, r + 1, e[r, c]]), [1, 256, 64], 64)
    np.testing.assert_allclose(mvt.houghpeaks(H, 4), MANUAL_P, atol=5e-5)


def test_manual_example_zero_based(squares):
    p = mvt.houghpeaks(mvt.ihough(mvt.isobel(squares)), 4)
    assert p.shape == (4, 3)
    # 0-based pixels: the same lines, one pixel less in d. The vote offsets shift by
    # 1 - cos(theta) - sin(theta) (up to 0.1 px near the vertical peaks), so the refined d moves
    # by a few hundredths of a pixel; theta and strengths agree to the manual's 4 decimals.
    np.testing.assert_allclose(p[:, 0], MANUAL_P[:, 0] - 1, atol=0.05)
    np.testing.assert_allclose(p[:, 1], MANUAL_P[:, 1], atol=2e-4)
    np.testing.assert_allclose(p[:, 2], MANUAL_P[:, 2], atol=5e-5)
    # rows 0 and 2 are exactly horizontal lines: d is exactly one less
    np.testing.assert_allclose(p[[0, 2], 0], MANUAL_P[[0, 2], 0] - 1, atol=5e-5)


def test_accumulator_layout(squares):
    H = mvt.ihough(mvt.isobel(squares))
    assert H.h.shape == (64, 64) and H.theta.shape == (64,) and H.d.shape == (64,)
    np.testing.assert_allclose(H.theta, np.arange(64) * math.pi / 64)
    np.testing.assert_allclose(H.d, np.linspace(0, 255, 64))
    assert "64x64" in repr(H)
    H2 = mvt.ihough(mvt.isobel(squares), Nd=32, Nth=90)
    assert H2.h.shape == (32, 90)


def test_defaults():
    assert mvt.ihough() == mvt.HoughParams()
    p = mvt.HoughParams()
    assert (p.Nd, p.Nth, p.edgeThresh, p.border, p.houghThresh, p.radius, p.interpWidth) == \
        (64, 64, 0.10, 8, 0.40, 5, 5)
    assert mvt.ihough(Nd=10).Nd == 10


def _reference_vote(pts, w, dmin, dinc, nd, nth):
    # an independent NumPy accumulator: every (point, angle) vote with np.add.at
    th = np.arange(nth) * math.pi / nth
    d = pts[:, 1:2] * np.cos(th) + pts[:, 0:1] * np.sin(th)
    t = (d - dmin) / dinc
    r = (np.sign(t) * np.floor(np.abs(t) + 0.5)).astype(int)
    h = np.zeros((nd, nth))
    ok = (r >= 0) & (r < nd)
    kk = np.broadcast_to(np.arange(nth), r.shape)
    np.add.at(h, (r[ok], kk[ok]), np.broadcast_to(w[:, None], r.shape)[ok])
    return h


def test_ihough_xy_against_reference():
    rng = np.random.default_rng(1)
    pts = rng.uniform(-5, 60, size=(300, 2))
    w = rng.uniform(0, 2, size=300)
    H = mvt.ihough_xy(np.column_stack([pts, w]), [-10, 80, 37], 50)
    np.testing.assert_allclose(H.h, _reference_vote(pts, w, -10, 90 / 36, 37, 50), atol=1e-12)
    H1 = mvt.ihough_xy(pts, [-10, 80], 50)  # step 1, unit votes
    assert H1.h.shape == (91, 50)
    np.testing.assert_allclose(H1.h, _reference_vote(pts, np.ones(300), -10, 1, 91, 50))


def test_ihough_xy_rounding_and_clipping():
    # theta = 0 only (Nth = 1): d = y. Offsets are rounded half away from zero as MATLAB:
    # -0.5 -> -1 (dropped), -0.4 -> 0, 0.5 -> 1, 9.4 -> 9, 9.5 -> 10 (dropped).
    ys = np.array([-0.5, -0.4, 0.5, 9.4, 9.5])
    H = mvt.ihough_xy(np.column_stack([np.zeros(5), ys]), [0, 9], 1)
    assert H.h[:, 0].tolist() == [1, 1, 0, 0, 0, 0, 0, 0, 0, 1]


def test_kernel_backends_identical(backend):
    rng = np.random.default_rng(2)
    x, y, w = (np.ascontiguousarray(v) for v in rng.uniform(0, 40, size=(3, 200)))
    th = np.arange(16) * math.pi / 16
    a = load("_hough", backend).hough_vote(x, y, w, np.cos(th), np.sin(th), -3.0, 1.3, 40)
    b = load("_hough", "python").hough_vote(x, y, w, np.cos(th), np.sin(th), -3.0, 1.3, 40)
    assert np.array_equal(a, b)
    np.testing.assert_allclose(a, _reference_vote(np.column_stack([x, y]), w, -3.0, 1.3, 40, 16),
                               atol=1e-12)


@given(st.lists(st.tuples(st.integers(0, 30), st.integers(0, 30)), min_size=1, max_size=40),
       st.integers(1, 40))
def test_votes_conserved(points, nth):
    # With an offset range covering every line through the points, each point casts exactly
    # one vote per angle.
    H = mvt.ihough_xy(np.array(points, float), [-31, 62], nth)
    assert H.h.sum() == len(points) * nth
    assert np.all(H.h.sum(axis=0) == len(points))


def test_border_and_threshold():
    im = np.zeros((40, 40))
    im[20, 20] = 1.0
    im[2, 20] = 1.0      # inside the 8-pixel border: does not vote
    im[30, 30] = 0.05    # below edgeThresh * max: does not vote
    # Nth = 2: theta = 0 (d = y) and pi/2 (d = x), always inside the offset range 0..39
    H = mvt.ihough(im, Nd=40, Nth=2)
    assert H.h.sum() == pytest.approx(2.0)
    H0 = mvt.ihough(im, Nd=40, Nth=2, border=0, edgeThresh=0.0)
    assert H0.h.sum() == pytest.approx(2 * 2.05)
    # the border is the same on every side: a pixel at 8 votes, one at 7 or at 40-8 does not
    for rc, votes in (((8, 20), 4), ((7, 20), 0), ((20, 31), 4), ((20, 32), 0)):
        im = np.zeros((40, 40))
        im[rc] = 1
        assert mvt.ihough(im, Nd=40, Nth=2, edgeThresh=0).h.sum() == votes / 2


def test_negative_edges_vote_with_magnitude():
    im = np.zeros((30, 30))
    im[15, 10:20] = -2.0
    H = mvt.ihough(im, Nd=30, Nth=8, border=0)
    # for theta <= pi/2 every offset is inside 0..29: each angle gets the 10 pixels' weight 2
    np.testing.assert_allclose(H.h[:, :5].sum(axis=0), 20.0)


def test_houghpeaks_known_lines():
    pts = [[x, 12] for x in range(40)] + [[25, y] for y in range(40)]
    H = mvt.ihough_xy(pts, [0, 39], 32)
    p = mvt.houghpeaks(H, 5)
    # the horizontal line y = 12 and the vertical line x = 25, then nothing above 40 %
    assert p.shape == (2, 3)
    np.testing.assert_allclose(p[0], [12, 0, 1], atol=1e-9)
    np.testing.assert_allclose(p[1, :2], [25, math.pi / 2], atol=0.05)


def _accumulator(shape, cells):
    h = np.zeros(shape)
    for (r, c), v in cells.items():
        h[r, c] = v
    return mvt.hough.HoughAccumulator(h, np.arange(shape[1]) * math.pi / shape[1],
                                      np.arange(shape[0], dtype=float))


def test_houghpeaks_suppression_non_square():
    # A 20x60 accumulator. Release 2's mask, built for a square array and applied by linear
    # index, cleared the wrong cells here; the circle must be around the peak.
    H = _accumulator((20, 60), {(10, 40): 10, (10, 44): 9, (10, 45): 8, (3, 40): 7})
    p = mvt.houghpeaks(H, 5, interpWidth=1, houghThresh=0)
    # (10, 44) is 4 cells from the first peak: cleared; (10, 45) at 5 is not (strict <)
    np.testing.assert_allclose(p[:, 0], [10, 10, 3])
    np.testing.assert_allclose(p[:, 1], H.theta[[40, 45, 40]])
    np.testing.assert_allclose(p[:, 2], [1, 0.8, 0.7])
    assert np.array_equal(H.h[10, 44], 9)  # the input is not modified


def test_houghpeaks_threshold_ties_and_refinement():
    # ties: the first maximum in column-major order (lowest column first)
    H = _accumulator((10, 10), {(7, 2): 5, (2, 6): 5})
    p = mvt.houghpeaks(H, 1, interpWidth=1)
    assert p[0, 0] == 7 and p[0, 1] == H.theta[2]
    # weighted mean over the interpWidth square
    H = _accumulator((10, 10), {(5, 5): 4, (6, 5): 2, (5, 6): 2})
    p = mvt.houghpeaks(H, 1)
    np.testing.assert_allclose(p[0, :2], [5 + 2 / 8, np.interp(5 + 2 / 8, range(10), H.theta)])
    # a window that leaves the array: no refinement (integer cell)
    H = _accumulator((10, 10), {(0, 5): 4, (1, 5): 2})
    assert mvt.houghpeaks(H, 1)[0, 0] == 0
    # threshold: the second peak is below 40 % of the first
    H = _accumulator((10, 10), {(2, 2): 10, (8, 8): 3.9})
    assert mvt.houghpeaks(H, 5).shape == (1, 3)
    assert mvt.houghpeaks(H, 0).shape == (0, 3)
    assert mvt.houghpeaks(_accumulator((4, 4), {}), 3).shape == (0, 3)


def test_errors():
    with pytest.raises(TypeError, match="houghpeaks.*HoughAccumulator"):
        mvt.houghpeaks(np.zeros((4, 4)))
    with pytest.raises(TypeError, match="ihough.*unknown parameter.*nd"):
        mvt.ihough(np.zeros((4, 4)), nd=3)
    with pytest.raises(TypeError, match="ihough.*params"):
        mvt.ihough(np.zeros((4, 4)), params={"Nd": 3})
    with pytest.raises(ValueError, match="ihough.*Nd"):
        mvt.ihough(np.zeros((4, 4)), Nd=0)
    with pytest.raises(ValueError, match="ihough.*2-D"):
        mvt.ihough(np.zeros((4, 4, 3)))
    with pytest.raises(ValueError, match="NaN"):
        mvt.ihough(np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="ihough_xy.*drange"):
        mvt.ihough_xy([[1, 2]], [5, 1], 8)
    with pytest.raises(ValueError, match="ihough_xy.*integer"):
        mvt.ihough_xy([[1, 2]], [0, 1.5], 8)
    with pytest.raises(ValueError, match="ihough_xy.*Nd"):
        mvt.ihough_xy([[1, 2]], [0, 1, 1], 8)
    with pytest.raises(ValueError, match="ihough_xy.*xyz"):
        mvt.ihough_xy(np.zeros((3, 4)), [0, 9], 8)
    with pytest.raises(ValueError, match="ihough_xy.*Nth"):
        mvt.ihough_xy([[1, 2]], [0, 9], 0)
    with pytest.raises(ValueError, match="houghoverlay"):
        mvt.houghoverlay(np.zeros((2, 5)))


def test_houghshow_and_overlay(squares):
    import matplotlib.pyplot as plt

    H = mvt.ihough(mvt.isobel(squares))
    img = mvt.houghshow(H)
    assert img.get_array().max() == 1.0
    x0, x1, y0, y1 = img.get_extent()
    assert x0 < 0 < H.theta[-1] < x1 and y1 < 0 < 255 < y0
    assert img.axes.get_ylabel() == "intercept"
    plt.figure()
    plt.imshow(squares, cmap="gray")
    lim = plt.gca().get_xlim(), plt.gca().get_ylim()
    lines = mvt.houghoverlay(mvt.houghpeaks(H, 4), "g")
    assert len(lines) == 4 and (plt.gca().get_xlim(), plt.gca().get_ylim()) == lim
    # a horizontal and a vertical line are drawn at their offsets
    np.testing.assert_allclose(lines[0].get_ydata(), 190.2381, atol=1e-3)
    v = mvt.houghoverlay([[100, math.pi / 2]])[0]
    np.testing.assert_allclose(v.get_xdata(), 100, atol=1e-9)


@pytest.mark.parametrize("dinc", [1.0, 0.7])
def test_vote_angle_groups_and_point_blocks(backend, dinc):
    # The kernel votes four angles per pass over blocks of 2048 points (and skips the division
    # for dinc == 1.0): every Nth remainder, more than one block, and the cells' sums in point
    # order, so the accumulator is the NumPy backend's (bincount in point order) bit for bit.
    rng = np.random.default_rng(27)
    n = 4500
    x, y = rng.uniform(-5, 60, n), rng.uniform(-5, 45, n)
    w = rng.uniform(0, 1, n)
    for nth in (1, 2, 3, 4, 5, 6, 7, 9):
        th = np.arange(nth) * math.pi / nth
        args = (x, y, w, np.cos(th), np.sin(th), -10.0, dinc, 90)
        got = load("_hough", backend).hough_vote(*args)
        ref = load("_hough", "numpy").hough_vote(*args)
        assert got.shape == (90, nth)
        assert np.array_equal(got.view(np.int64), ref.view(np.int64)), nth
        assert 0 < got.sum() < n * nth   # some votes dropped, most kept


def test_vote_rounding_at_halves(backend):
    # Offsets at, and one ulp either side of, every half from -3.5 to 40.5, plus the double just
    # below 0.5, where ti + 0.5 rounds up to 1.0: each must land in MATLAB's round(d) row.
    halves = np.arange(-4, 41) + 0.5
    d = np.concatenate([halves, np.nextafter(halves, np.inf), np.nextafter(halves, -np.inf),
                        [0.49999999999999994, -0.49999999999999994, 0.0, -0.0]])
    w = np.arange(1.0, d.size + 1)
    h = load("_hough", backend).hough_vote(np.zeros(d.size), d, w, np.ones(1), np.zeros(1),
                                           0.0, 1.0, 40)
    rows = mvt._util.round_half_away(d).astype(int)
    keep = (rows >= 0) & (rows < 40)
    expected = np.bincount(rows[keep], weights=w[keep], minlength=40)
    assert np.array_equal(h[:, 0], expected)


def test_edge_points_backends(backend):
    rng = np.random.default_rng(3)
    mag = rng.normal(size=(23, 31))
    for border in (0, 1, 4, 12, 16):
        x, y, w = load("_hough", backend).edge_points(mag, 0.8, border)
        inner = np.zeros(mag.shape, bool)
        inner[border:23 - border, border:31 - border] = True
        rows, cols = np.nonzero((np.abs(mag) > 0.8) & inner)
        assert np.array_equal(x, cols) and np.array_equal(y, rows)
        assert np.array_equal(w, np.abs(mag[rows, cols]))


def test_ihough_same_on_both_paths(monkeypatch):
    # ihough picks its edge points in the kernel when compiled and in NumPy otherwise.
    import mvt.hough.transform as T

    im = mvt.isobel(mvt.testpattern("squares", 64, 16, 8))
    im[3, 5] = -im.max()  # a negative edge value votes with its magnitude
    a = mvt.ihough(im, Nd=64, Nth=30, border=2)
    monkeypatch.setattr(T, "BACKEND", "python" if T.BACKEND == "pythran" else "pythran")
    b = mvt.ihough(im, Nd=64, Nth=30, border=2)
    assert np.array_equal(a.h, b.h)
