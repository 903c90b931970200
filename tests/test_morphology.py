"""imorph, iopen, iclose, irank, ivar, iwindow (manual chapter "Non-linear filtering").

Every result is checked against a brute-force reference written here from the definition (pad
the image for the edge mode, cut out each window, apply the NumPy function), on both kernel
backends; plus the manual's examples, the morphological properties (hypothesis) and the errors.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest
import scipy.stats
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt
from mvt.data import path as data_path
from mvt.morphology import _network as network
from mvt.morphology import morph, rank, stats
from mvt.morphology._window import parse_se
from mvt.morphology.morph import _imorph, _open_close
from mvt.morphology.rank import _irank
from mvt.morphology.stats import _ivar
from mvt.morphology.window import _iwindow

ANNULUS = mvt.kcircle([1, 2])  # origin off
SES = {
    "ones3": np.ones((3, 3)),
    "row5": np.ones((1, 5)),
    "col4": np.ones((4, 1)),
    "even4x2": np.ones((4, 2)),
    "circle2": mvt.kcircle(2),
    "asym": np.array([[1, 0, 2], [0, -1, 1]]),  # -1 is off, as in Release 2
    "annulus": ANNULUS,
    "one": np.ones((1, 1)),
    "big9": np.ones((9, 9)),  # morph._TALL rows: van Herk down the columns
    "circle5": mvt.kcircle(5),
}
EDGES = ["border", "none", "trim", "wrap"]


def windows(im, se, edge):
    """Brute force: the list of window vectors (raster order) for every output pixel."""
    im = np.asarray(im)
    mask = np.asarray(se) > 0
    n, m = mask.shape
    h, w = im.shape
    oy, ox = n // 2, m // 2
    if edge == "trim":
        ys, xs = range(h - n + 1), range(w - m + 1)
        oy = ox = 0
    else:
        ys, xs = range(h), range(w)
    out = []
    for y in ys:
        row = []
        for x in xs:
            vals = []
            for i in range(n):
                for j in range(m):
                    if not mask[i, j]:
                        continue
                    r, c = y - oy + i, x - ox + j
                    if edge == "border":
                        r, c = min(max(r, 0), h - 1), min(max(c, 0), w - 1)
                    elif edge == "wrap":
                        r, c = r % h, c % w
                    elif edge == "none" and not (0 <= r < h and 0 <= c < w):
                        continue
                    vals.append(im[r, c])
            row.append(np.array(vals, dtype=im.dtype))
        out.append(row)
    return out


def brute(im, se, f, edge, dtype=None):
    ws = windows(im, se, edge)
    return np.array([[f(v) for v in row] for row in ws], dtype=dtype)


def scaled_rank(order, c, total):
    return 1 if total == 1 else 1 + int(np.floor((order - 1) * (c - 1) / (total - 1) + 0.5))


def image(dtype, shape=(7, 9), seed=0):
    rng = np.random.default_rng(seed)
    if dtype == np.bool_:
        return rng.random(shape) > 0.5
    if np.dtype(dtype).kind == "f":
        return (rng.standard_normal(shape) * 50).astype(dtype)
    info = np.iinfo(dtype)
    return rng.integers(max(info.min, -1000), min(info.max, 1000), shape, endpoint=True
                        ).astype(dtype)


def usable(se, edge, shape=(7, 9)):
    s = np.asarray(se) > 0
    if edge == "trim" and (s.shape[0] > shape[0] or s.shape[1] > shape[1]):
        return False
    return not (edge == "none" and not s[s.shape[0] // 2, s.shape[1] // 2])


# ---------------------------------------------------------------------------------------------
# imorph


@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("name", sorted(SES))
def test_imorph_matches_brute_force(backend, name, edge):
    se = SES[name]
    if not usable(se, edge):
        pytest.skip("window can miss the image")
    im = image(np.int16)
    for op, f in (("min", np.min), ("max", np.max)):
        got = _imorph(im, se, op, edge, backend)
        assert got.dtype == np.int16
        np.testing.assert_array_equal(got, brute(im, se, f, edge, np.int16))
    np.testing.assert_array_equal(_imorph(im, se, "diff", edge, backend),
                                  brute(im, se, np.ptp, edge).astype(np.uint16))


@pytest.mark.parametrize("dtype", [np.uint8, np.float64])
@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("name", ["ones3", "row5", "col4", "even4x2", "one", "big9"])
def test_imorph_rectangles_match_brute_force(backend, name, edge, dtype):
    # Rectangles up to 8 rows are gathered row by row, taller ones go down the columns by van
    # Herk; a 3x11 image makes the padding wider than the image for some elements.
    se = SES[name]
    for shape in ((7, 9), (3, 11)):
        if not usable(se, edge, shape):
            continue
        im = image(dtype, shape)
        for op, f in (("min", np.min), ("max", np.max)):
            got = _imorph(im, se, op, edge, backend)
            assert got.dtype == dtype
            np.testing.assert_array_equal(got, brute(im, se, f, edge, dtype))


@pytest.mark.parametrize("dtype", [np.bool_, np.uint8, np.int8, np.uint16, np.int16, np.int32,
                                   np.uint32, np.int64, np.uint64, np.float16, np.float32,
                                   np.float64])
def test_imorph_keeps_every_dtype(backend, dtype):
    im = image(dtype)
    if dtype == np.uint64:
        im = im.astype(np.uint64) + np.uint64(2**63)  # values above the int64 range
    se = mvt.kcircle(1)
    for op, f in (("min", np.min), ("max", np.max)):
        got = _imorph(im, se, op, "border", backend)
        assert got.dtype == im.dtype
        np.testing.assert_array_equal(got, brute(im, se, f, "border", im.dtype))


def test_imorph_diff_never_wraps(backend):
    im = np.array([[-128, 127, -128]], np.int8)
    d = _imorph(im, np.ones((1, 3)), "diff", "border", backend)
    assert d.dtype == np.uint8 and d.tolist() == [[255, 255, 255]]
    b = np.array([[False, True, True]])
    assert _imorph(b, np.ones((1, 2)), "diff", "border", backend).tolist() == [[False, True,
                                                                                 False]]


def test_imorph_colour_planes_are_independent(backend):
    rgb = np.stack([image(np.uint8, seed=s) for s in range(3)], axis=2)
    got = _imorph(rgb, np.ones((3, 3)), "max", "wrap", backend)
    for p in range(3):
        np.testing.assert_array_equal(got[..., p], _imorph(rgb[..., p], np.ones((3, 3)), "max",
                                                           "wrap", backend))


@pytest.mark.parametrize("lengths", [[1], [2], [3], [4], [5], [8], [9], [10], [26], [27], [28],
                                     [80], [81], [3, 5, 7], [1, 2, 3, 9, 10], list(range(1, 31))])
def test_row_plan_makes_the_minimum_over_every_length(lengths):
    # The plan run here with NumPy, on a row long enough for every length, against np.min.
    plan, rows = morph._row_plan(lengths)
    row = np.random.default_rng(1).permutation(200).astype(np.float64)
    work = np.full((len(rows), row.size), np.nan)
    work[0] = row
    for d, s, s1, s2, shrink in plan:
        n = row.size - shrink
        assert 0 <= s1 <= s2 and s2 + n <= row.size
        work[d, :n] = np.minimum(np.minimum(work[s, :n], work[s, s1:s1 + n]), work[s, s2:s2 + n])
    for L in lengths:
        n = row.size - L + 1
        expected = [row[x:x + L].min() for x in range(n)]
        np.testing.assert_array_equal(work[rows[L], :n], expected)
    # one step per power of three up to the longest length, and one for each other length
    powers = {3**k for k in range(1, 6) if 3**k <= max(lengths)}
    assert len(plan) == len(powers | set(lengths) - {1})


@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("name", ["circle2", "asym", "annulus", "ones3", "circle5"])
def test_imorph_in_bands_of_rows_matches_brute_force(backend, name, edge, monkeypatch):
    # A ring budget of one row cuts every element into bands, each band's minimum taken with
    # those before; the maximum is reversed back once, after the last band.
    monkeypatch.setattr(morph, "_RING_BYTES", 20 * 8 + 1)  # one row of 20 float64 samples
    se = SES[name]
    assert len(morph._bands(parse_se(se, "t"), 20, 8)) > 1
    if not usable(se, edge):
        pytest.skip("window can miss the image")
    for dtype in (np.uint8, np.float64):
        im = image(dtype)
        for op, f in (("min", np.min), ("max", np.max)):
            np.testing.assert_array_equal(_imorph(im, se, op, edge, backend),
                                          brute(im, se, f, edge, dtype))


@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("name", ["circle2", "asym", "ones3", "row5", "big9", "annulus"])
def test_imorph_in_threads_matches_brute_force(backend, name, edge, monkeypatch):
    # Bands of output rows on 3 threads (bands of any size allowed here), also with the element
    # cut into bands of its rows, and down the columns for the tall rectangle.
    from mvt import _kernels

    se = SES[name]
    if not usable(se, edge, (23, 17)):
        pytest.skip("window can miss the image")
    monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
    previous = mvt.set_num_threads(3)
    try:
        for ring in (morph._RING_BYTES, 30 * 8 + 1):
            monkeypatch.setattr(morph, "_RING_BYTES", ring)
            for dtype in (np.uint8, np.float64):
                im = image(dtype, (23, 17), seed=3)
                for op, f in (("min", np.min), ("max", np.max)):
                    np.testing.assert_array_equal(_imorph(im, se, op, edge, backend),
                                                  brute(im, se, f, edge, dtype))
    finally:
        mvt.set_num_threads(previous)


@pytest.mark.parametrize("edge", EDGES)
def test_imorph_small_uint8_rectangles_match_brute_force(backend, edge, monkeypatch):
    # Every rectangle of 2-5 rows and 1-5 columns (uint8: the kernel's min_rect, two output
    # rows at a time), and 6 rows (min_runs); odd and even heights, narrower than the padding,
    # on 3 threads with bands of any size: pairs start at every band's first row.
    from mvt import _kernels

    monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
    for threads in (1, 3):
        previous = mvt.set_num_threads(threads)
        try:
            for n in range(2, 7):
                for m in range(1, 6):
                    se = np.ones((n, m))
                    for shape in ((7, 9), (8, 3), (13, 2)):
                        if not usable(se, edge, shape):
                            continue
                        im = image(np.uint8, shape, seed=n * 10 + m)
                        for op, f in (("min", np.min), ("max", np.max)):
                            np.testing.assert_array_equal(
                                _imorph(im, se, op, edge, backend),
                                brute(im, se, f, edge, np.uint8), err_msg=f"{n}x{m} {op}")
        finally:
            mvt.set_num_threads(previous)


def test_bands_skip_rows_that_are_all_off(monkeypatch):
    se = parse_se(np.array([[1, 1], [0, 0], [0, 1]]), "t")
    assert [(i0, i1) for i0, i1, _ in morph._bands(se, 10, 1)] == [(0, 3)]
    monkeypatch.setattr(morph, "_RING_BYTES", 10)
    assert [(i0, i1) for i0, i1, _ in morph._bands(se, 10, 1)] == [(0, 1), (2, 3)]
    im = image(np.int16)
    np.testing.assert_array_equal(_imorph(im, se.mask, "min", "border", None),
                                  brute(im, se.mask, np.min, "border", np.int16))


def test_imorph_origin_of_even_element():
    # (1, 2) element: origin is column 1 (floor(2/2)), so the window is columns x-1 and x
    im = np.array([[0.0, 5.0, 1.0, 7.0]])
    assert mvt.imorph(im, np.ones((1, 2)), "max").tolist() == [[0, 5, 5, 7]]


def test_imorph_does_not_reflect_the_element():
    im = np.zeros((1, 5))
    im[0, 2] = 1
    # se [1 1 0]: the window at x holds x-1 and x, so the spike moves right
    assert mvt.imorph(im, np.array([[1, 1, 0]]), "max").tolist() == [[0, 0, 1, 1, 0]]


def test_imorph_does_not_modify_input():
    im = image(np.uint8)
    copy = im.copy()
    for op in ("min", "max", "diff"):
        for se in (np.ones((1, 1)), np.ones((3, 3)), mvt.kcircle(2)):
            out = mvt.imorph(im, se, op, "trim")
            assert out is not im
    np.testing.assert_array_equal(im, copy)


def test_imorph_none_with_empty_window_is_an_error():
    with pytest.raises(ValueError, match="holds no image pixel"):
        mvt.imorph(np.ones((3, 3)), np.array([[1, 0, 0]]), "min", "none")
    # the same element is fine when every window reaches the image
    out = mvt.imorph(np.arange(4.0)[None, :], np.array([[1, 0, 1]]), "min", "none")
    assert out.tolist() == [[1, 0, 1, 2]]


@pytest.mark.parametrize("name", ["ones3", "circle2", "big9", "annulus"])
def test_nan_anywhere_is_refused(backend, name, monkeypatch):
    # The kernel finds NaN as it reads the image (every pixel, whatever the band, the edge mode
    # or the path: runs, van Herk down the columns, the element in bands, threads).
    from mvt import _kernels

    monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
    monkeypatch.setattr(morph, "_RING_BYTES", 30 * 8 + 1)
    se = SES[name]
    previous = mvt.set_num_threads(3)
    try:
        for dtype in (np.float32, np.float64):
            for y, x in ((0, 0), (10, 16), (22, 0), (5, 7), (22, 16)):
                im = image(dtype, (23, 17))
                im[y, x] = np.nan
                for edge in ("border", "trim", "wrap"):
                    with pytest.raises(ValueError, match="imorph: argument 'im' contains NaN"):
                        _imorph(im, se, "max", edge, backend)
                with pytest.raises(ValueError, match="iclose: argument 'im' contains NaN"):
                    _open_close(im, se, 1, "border", "max", "iclose", backend)
        rgb = np.zeros((23, 17, 3))
        rgb[4, 5, 2] = np.nan
        with pytest.raises(ValueError, match="contains NaN"):
            _imorph(rgb, se, "diff", "border", backend)
        inf = image(np.float64, (23, 17))
        inf[3, 3], inf[9, 16] = np.inf, -np.inf   # values: no error
        np.testing.assert_array_equal(_imorph(inf, se, "min", "border", backend),
                                      brute(inf, se, np.min, "border", np.float64))
    finally:
        mvt.set_num_threads(previous)


def test_imorph_infinities_are_values():
    im = np.array([[np.inf, 1.0, -np.inf]])
    assert mvt.imorph(im, np.ones((1, 3)), "min").tolist() == [[1, -np.inf, -np.inf]]


# ---------------------------------------------------------------------------------------------
# iopen, iclose


def test_iopen_separates_touching_blobs_manual_example():
    # The manual: "morphological opening to separate two blobs without changing their size or
    # shape". Two blobs that are unions of kcircle(3) discs (so an opening keeps them), joined by
    # a bridge 3 pixels wide, narrower than the disc.
    seed = np.zeros((30, 50), np.uint8)
    seed[11:18, 11:18] = seed[11:18, 32:39] = 1
    blobs = mvt.imorph(seed, mvt.kcircle(3), "max")
    im = blobs.copy()
    im[13:16, 17:34] = 1
    out = mvt.iopen(im, mvt.kcircle(3))
    assert (out[blobs == 1] == 1).all()  # blobs keep their size and shape
    assert (out[:, 22:28] == 0).all()  # the bridge is gone: two separate blobs
    assert (out <= im).all() and (out != blobs).sum() <= 8  # only pixels in the junctions remain


def test_iclose_fills_segmentation_gaps_manual_example():
    rng = np.random.default_rng(3)
    cs = np.zeros((40, 40), bool)
    cs[5:35, 5:35] = True
    holes = rng.random((40, 40)) < 0.1
    cs_noisy = cs & ~holes
    closed = mvt.iclose(cs_noisy, np.ones((5, 5)))
    assert closed.dtype == np.bool_
    np.testing.assert_array_equal(closed[7:33, 7:33], True)


def test_iopen_iclose_default_and_N(backend):
    im = image(np.float64, (11, 12))
    se3 = np.ones((3, 3))
    once = _open_close(im, None, 1, "border", "min", "iopen", backend)
    np.testing.assert_array_equal(
        once, _imorph(_imorph(im, se3, "min", "border", backend), se3, "max", "border", backend))
    twice = _open_close(im, se3, 2, "border", "max", "iclose", backend)
    steps = im
    for op in ("max", "max", "min", "min"):
        steps = _imorph(steps, se3, op, "border", backend)
    np.testing.assert_array_equal(twice, steps)
    assert mvt.iopen(im, se3, 2, edge="trim").shape == (11 - 8, 12 - 8)


def test_iopen_asymmetric_element_is_a_true_opening():
    im = image(np.float64, (9, 9), seed=5)
    se = np.array([[1, 1, 0], [0, 1, 1]])
    op = mvt.iopen(im, se, edge="wrap")
    assert np.all(op <= im)
    np.testing.assert_array_equal(mvt.iopen(op, se, edge="wrap"), op)


small_images = arrays(np.int16, st.tuples(st.integers(1, 8), st.integers(1, 8)),
                      elements=st.integers(-50, 50))
ses = st.sampled_from([np.ones((3, 3)), np.ones((1, 4)), np.ones((2, 3)), mvt.kcircle(1),
                       mvt.kcircle(2), np.array([[1, 1, 0], [0, 1, 1]])])


@given(small_images, ses, st.sampled_from(["border", "none", "wrap"]))
def test_erosion_below_image_below_dilation(im, se, edge):
    assert np.all(mvt.imorph(im, se, "min", edge) <= im)
    assert np.all(im <= mvt.imorph(im, se, "max", edge))


@given(small_images, ses, st.sampled_from(["none", "wrap", "border"]))
def test_opening_and_closing_are_idempotent_and_bounded(im, se, edge):
    centred = se.shape[0] % 2 == 1 and se.shape[1] % 2 == 1 and np.array_equal(se, se[::-1, ::-1])
    if edge == "border" and not centred:
        # replicating the border between the steps breaks this unless the element is its own
        # reflection about its origin (odd sizes, point-symmetric)
        return
    o = mvt.iopen(im, se, edge=edge)
    c = mvt.iclose(im, se, edge=edge)
    assert np.all(o <= im) and np.all(c >= im)
    np.testing.assert_array_equal(mvt.iopen(o, se, edge=edge), o)
    np.testing.assert_array_equal(mvt.iclose(c, se, edge=edge), c)


@given(small_images, ses, st.sampled_from(EDGES))
def test_duality_of_min_and_max(im, se, edge):
    if not usable(se, edge, im.shape):
        return
    f = im.astype(np.float64)
    np.testing.assert_array_equal(mvt.imorph(f, se, "min", edge),
                                  -mvt.imorph(-f, se, "max", edge))


@given(small_images, ses, st.sampled_from(["border", "wrap", "trim"]))
def test_rank_1_and_N_are_min_and_max(im, se, edge):
    if not usable(se, edge, im.shape):
        return
    n = int((se > 0).sum())
    np.testing.assert_array_equal(mvt.irank(im, 1, se, edge=edge), mvt.imorph(im, se, "min", edge))
    np.testing.assert_array_equal(mvt.irank(im, n, se, edge=edge), mvt.imorph(im, se, "max", edge))


# ---------------------------------------------------------------------------------------------
# irank


@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("name", ["ones3", "row5", "even4x2", "circle2", "asym", "annulus",
                                  "big9"])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.int16, np.float64])
def test_irank_every_order_matches_sorting(backend, name, edge, dtype):
    se = SES[name]
    if not usable(se, edge):
        pytest.skip("window can miss the image")
    im = image(dtype)
    total = int((se > 0).sum())
    for order in sorted({1, 2, (total + 1) // 2, total}):
        expected = brute(im, se, lambda v, k=order: np.sort(v)[scaled_rank(k, v.size, total) - 1],
                         edge, dtype)
        got = _irank(im, order, se, 256, edge, backend)
        assert got.dtype == np.dtype(dtype)
        np.testing.assert_array_equal(got, expected)


def run_network(prog, top, rows):
    """Reference interpreter of a selection-network program (mvt._kernels._rank.select_net)."""
    wp = rows.shape[1]
    t = np.zeros((int(prog[:, 1:3].max(initial=0)) + rows.shape[0] + 1, wp), rows.dtype)
    t[:rows.shape[0]] = rows
    for code, d, s, shift, shrink in prog:
        n = wp - shrink
        if code == network.COPY:
            t[d, :n] = t[s, shift:shift + n]
            continue
        lo, hi = np.minimum(t[d, :n], t[s, :n]), np.maximum(t[d, :n], t[s, :n])
        if code in (network.CE, network.MIN):
            t[d, :n] = lo
        if code in (network.CE, network.MAX):
            t[s, :n] = hi
    return t[top]


@pytest.mark.parametrize("shape", [(1, 1), (1, 5), (5, 1), (2, 2), (3, 3), (2, 5), (4, 3),
                                   (5, 5), (4, 4)])
def test_network_gives_every_rank(shape):
    n, m = shape
    rng = np.random.default_rng(n * 10 + m)
    for order in range(n * m):
        prog, nrows, top = network.program(n, m, order)
        assert prog[:, 1:3].max(initial=0) < nrows
        for trial in range(40):
            # few distinct values (ties) half of the time
            rows = rng.integers(0, 3 if trial % 2 else 256, (n, 30 + m - 1)).astype(np.uint8)
            got = run_network(prog, top, rows)[:30]
            windows5 = np.lib.stride_tricks.sliding_window_view(rows, (n, m))[0]
            expected = np.sort(windows5.reshape(30, -1), axis=1)[:, order]
            np.testing.assert_array_equal(got, expected, err_msg=f"{shape} order {order}")


def test_network_is_pruned_and_shares_work():
    # the 5x5 median: 9 compare-exchanges sort each column, 20 copies shift columns into line
    prog, nrows, _ = network.program(5, 5, 12)
    codes = np.bincount(prog[:, 0], minlength=4)
    assert codes[network.COPY] == 20
    assert 2 * codes[network.CE] + codes[network.MIN] + codes[network.MAX] < 140
    # a full odd-even merge sort of 25 values, unpruned, is 5 columns of 9 + far more merges
    assert len(prog) < len(network._comparators(32, 1))


@pytest.mark.parametrize("edge", ["border", "trim", "wrap"])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.int16, np.int32, np.float32,
                                   np.float64, np.bool_])
def test_irank_network_every_order_5x5(backend, edge, dtype):
    im = image(dtype, (8, 11), seed=3)
    se = np.ones((5, 5))
    assert rank.uses_network(parse_se(se, "irank"), edge)
    for order in range(1, 26):
        expected = brute(im, se, lambda v, k=order: np.sort(v)[k - 1], edge, dtype)
        np.testing.assert_array_equal(_irank(im, order, se, 256, edge, backend), expected)


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float64])
@pytest.mark.parametrize("shape", [(23, 17), (9, 130), (40, 61)])
def test_irank_network_in_bands_and_threads(backend, dtype, shape, monkeypatch):
    # select_net does several output rows per pass (rank._work_layout: 2048 // 64 = 32 rows
    # of a 17-wide uint8 image, 3 of a 130-wide float64 one, as int32 indices): bands of
    # other heights, on 1 to 7 threads, must end their last pass where their rows end
    from mvt import _kernels

    monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
    im = image(dtype, shape, seed=shape[1])
    se = np.ones((5, 5))
    expected = brute(im, se, lambda v: np.sort(v)[12], "border", dtype)
    previous = mvt.get_num_threads()
    try:
        for threads in (1, 2, 3, 7):
            mvt.set_num_threads(threads)
            np.testing.assert_array_equal(_irank(im, 13, se, 256, "border", backend), expected)
    finally:
        mvt.set_num_threads(previous)


def median5_by_sorting(im, edge):
    """The 5x5 median by sorting every window (np.pad's 'edge' and 'wrap' are irank's 'border'
    and 'wrap', also on images smaller than the window)."""
    p = im if edge == "trim" else np.pad(im, 2, mode="edge" if edge == "border" else "wrap")
    win = np.lib.stride_tricks.sliding_window_view(p, (5, 5))
    return np.sort(win.reshape(win.shape[:2] + (25,)), axis=-1)[..., 12]


@pytest.mark.parametrize("edge", ["border", "trim", "wrap"])
def test_irank_median5_odd_sizes(backend, edge):
    # _rank.median5 works in tiles of 256 output columns; the tiles that reach past an image
    # edge read strips made by the wrapper: widths around the tile (and strip) boundaries,
    # 1-row and 1-column images, images smaller than the window, views that are not
    # C-contiguous, and bool images
    assert rank.uses_median5(parse_se(np.ones((5, 5)), "irank"), 13, np.dtype(np.uint8), edge)
    shapes = [(1, 1), (1, 9), (9, 1), (3, 4), (5, 5), (6, 255), (5, 256), (4, 257), (3, 258),
              (5, 259), (6, 260), (2, 261), (3, 262), (4, 511), (3, 513), (2, 515), (3, 770)]
    if backend == "python":  # a Python loop over every sample of every tile
        shapes = [(1, 1), (9, 1), (3, 4), (5, 260), (2, 261)]
    rng = np.random.default_rng(27)
    for h, w in shapes:
        if edge == "trim" and (h < 5 or w < 5):
            continue
        for values in (256, 3):  # ties half of the time
            im = rng.integers(0, values, (h, w)).astype(np.uint8)
            got = _irank(im, 13, np.ones((5, 5)), 256, edge, backend)
            np.testing.assert_array_equal(got, median5_by_sorting(im, edge),
                                          err_msg=f"{(h, w)} {edge}")
    big = rng.integers(0, 256, (12, 600)).astype(np.uint8)
    for view in (big[::2, ::-1], np.asfortranarray(big), big[1:, 3:]):
        np.testing.assert_array_equal(_irank(view, 13, np.ones((5, 5)), 256, edge, backend),
                                      median5_by_sorting(view, edge))
    b = big[:, :300] > 128
    got = _irank(b, 13, np.ones((5, 5)), 256, edge, backend)
    assert got.dtype == np.bool_
    np.testing.assert_array_equal(got, median5_by_sorting(b, edge))


def test_median5_layout_agrees_with_the_kernel():
    # the wrapper sizes median5's strips and work array from constants of its own
    from mvt._kernels import _rank_np, load

    src = load("_rank", "python")
    assert (rank._M5_TILE, rank._M5_WORK) == (src._TW, src._NROWS * src._ST)
    assert _rank_np._TW == src._TW


def test_irank_network_and_histogram_agree_on_an_image(backend):
    # the 5x5 median of a real image both ways: edge 'none' takes the histogram, 'border' the
    # network, and away from the border the two edge modes agree
    im = mvt.loadpgm(data_path("camera.pgm"))[100:160, 200:280]
    se = np.ones((5, 5))
    assert not rank.uses_network(parse_se(se, "irank"), "none")
    net = _irank(im, 13, se, 256, "border", backend)
    hist = _irank(im, 13, se, 256, "none", backend)
    np.testing.assert_array_equal(net[2:-2, 2:-2], hist[2:-2, 2:-2])
    np.testing.assert_array_equal(net, brute(im, se, np.median, "border", np.uint8))


def test_irank_int64_beyond_float64(backend):
    im = (np.int64(2) ** 62 + np.arange(30).reshape(5, 6)[::-1]).astype(np.int64)
    np.testing.assert_array_equal(_irank(im, 5, np.ones((3, 3)), 256, "border", backend),
                                  brute(im, np.ones((3, 3)), lambda v: np.sort(v)[4], "border"))


def test_irank_float_is_exact_not_a_bin_edge(backend):
    im = np.random.default_rng(1).random((6, 6)) * 1e-3 + 0.5
    med = _irank(im, 5, np.ones((3, 3)), 256, "border", backend)
    assert np.isin(med, im).all()
    np.testing.assert_array_equal(med, brute(im, np.ones((3, 3)), np.median, "border"))


def test_irank_bool_and_large_uint16(backend):
    b = image(np.bool_)
    np.testing.assert_array_equal(_irank(b, 5, np.ones((3, 3)), 256, "wrap", backend),
                                  brute(b, np.ones((3, 3)), lambda v: np.sort(v)[4], "wrap"))
    u = np.random.default_rng(2).integers(0, 65536, (6, 7)).astype(np.uint16)
    np.testing.assert_array_equal(_irank(u, 3, np.ones((2, 2)), 256, "border", backend),
                                  brute(u, np.ones((2, 2)), lambda v: np.sort(v)[2], "border"))


def test_irank_manual_example(caplog):
    # ri = irank(lena, 12, ones(5,5)): order 12 of 25, just below the median (order 13)
    lena = mvt.loadpgm(data_path("camera.pgm"))
    with caplog.at_level(logging.DEBUG, logger="mvt"):
        ri = mvt.irank(lena, 12, np.ones((5, 5)))
    assert f"image pixel values: {lena.min():f} to {lena.max():f}" in caplog.text
    assert "25 non-zero mask elements" in caplog.text
    assert ri.dtype == np.uint8 and ri.shape == lena.shape
    # an independent reference: sort each window of a patch
    patch = lena[100:140, 200:240]
    p = np.pad(lena, 2, mode="edge")[100:144, 200:244]
    win = np.lib.stride_tricks.sliding_window_view(p, (5, 5)).reshape(40, 40, 25)
    np.testing.assert_array_equal(ri[100:140, 200:240], np.sort(win, axis=-1)[..., 11])
    assert patch.shape == (40, 40)


def test_irank_median_removes_salt_and_pepper():
    rng = np.random.default_rng(4)
    clean = np.full((32, 32), 100, np.uint8)
    noisy = clean.copy()
    noisy[rng.random(clean.shape) < 0.05] = 255
    noisy[rng.random(clean.shape) < 0.05] = 0
    np.testing.assert_array_equal(mvt.irank(noisy, 5, np.ones((3, 3))), clean)


def test_irank_edge_in_nbins_position():
    im = image(np.uint8)
    np.testing.assert_array_equal(mvt.irank(im, 3, np.ones((3, 3)), "wrap"),
                                  mvt.irank(im, 3, np.ones((3, 3)), 256, "wrap"))
    # nbins has no effect on the exact result
    np.testing.assert_array_equal(mvt.irank(im, 3, np.ones((3, 3)), 7),
                                  mvt.irank(im, 3, np.ones((3, 3))))


# ---------------------------------------------------------------------------------------------
# ivar


def _central(v, p):
    return np.mean((v - v.mean()) ** p)


@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("name", ["ones3", "row5", "even4x2", "circle2", "asym", "big9"])
def test_ivar_matches_definitions(backend, name, edge):
    se = SES[name]
    if not usable(se, edge):
        pytest.skip("window can miss the image")
    im = image(np.float64)
    var = brute(im, se, lambda v: np.var(v, ddof=1) if v.size > 1 else np.nan, edge)
    np.testing.assert_allclose(_ivar(im, se, "var", edge, backend), var, rtol=1e-12, atol=1e-9)
    skew = brute(im, se, lambda v: _central(v, 3) / _central(v, 2) ** 1.5, edge)
    np.testing.assert_allclose(_ivar(im, se, "skew", edge, backend), skew, rtol=1e-9, atol=1e-12)
    kurt = brute(im, se, lambda v: _central(v, 4) / _central(v, 2) ** 2, edge)
    np.testing.assert_allclose(_ivar(im, se, "kurtosis", edge, backend), kurt, rtol=1e-9)


def test_ivar_against_scipy_stats():
    im = image(np.float64, (6, 6), seed=9)
    w = windows(im, np.ones((3, 3)), "trim")
    np.testing.assert_allclose(mvt.ivar(im, np.ones((3, 3)), "skew", "trim"),
                               [[scipy.stats.skew(v) for v in row] for row in w], rtol=1e-10)
    np.testing.assert_allclose(mvt.ivar(im, np.ones((3, 3)), "kurt", "trim"),
                               [[scipy.stats.kurtosis(v, fisher=False) for v in row] for row in w],
                               rtol=1e-10)


def test_ivar_large_offset_no_cancellation(backend):
    rng = np.random.default_rng(6)
    noise = rng.standard_normal((20, 20))
    im = 1e6 + noise
    se = mvt.kcircle(2)
    expected = brute(noise, se, lambda v: np.var(v, ddof=1), "border")
    np.testing.assert_allclose(_ivar(im, se, "var", "border", backend), expected, rtol=1e-9)
    # two regions far apart: windows in each are still accurate
    im2 = np.where(np.arange(20)[None, :] < 10, 0.0, 1e6) + noise
    got = _ivar(im2, np.ones((3, 3)), "kurt", "trim", backend)
    exp = brute(im2, np.ones((3, 3)), lambda v: _central(v, 4) / _central(v, 2) ** 2, "trim")
    np.testing.assert_allclose(got[:, :6], exp[:, :6], rtol=1e-8)
    np.testing.assert_allclose(got[:, 10:], exp[:, 10:], rtol=1e-6)


def test_ivar_constant_windows_are_exact(backend):
    im = np.full((6, 6), 123.456)
    assert (_ivar(im, np.ones((3, 3)), "var", "border", backend) == 0).all()
    assert np.isnan(_ivar(im, np.ones((3, 3)), "skew", "border", backend)).all()
    one = _ivar(im, np.ones((1, 1)), "var", "border", backend)
    assert np.isnan(one).all()


def _ivar_by_power_sums(im, se, edge, backend):
    """ivar 'var' by the general path (stats.moments: whole-image power sums, the two-pass
    fallback for the windows it does not trust): the small-rectangle kernel must give it."""
    s = parse_se(se, "t")
    with np.errstate(invalid="ignore"):  # the numpy moments_exact's inf - inf warns
        count, _, m = stats.moments(np.asarray(im), s, edge, 2, backend, "t", want_mean=False)
    return m[0] * count / (count - 1)


@pytest.mark.parametrize("edge", ["border", "trim", "wrap"])
def test_ivar_small_rectangles_bit_identical_to_power_sums(backend, edge, monkeypatch, caplog):
    # ivar 'var' of a rectangle up to 8x8 is one pass of the kernel's var_rect: the same
    # numbers, bit for bit, as the power sums and fallback of the general path, on any bands
    # of rows. The images have windows the power sums do not trust (a step of 1e6 beside
    # noise, a constant region: two passes), NaN and infinities.
    from mvt import _kernels

    rng = np.random.default_rng(11)
    step = np.where(np.arange(23)[None, :] < 12, 0.0, 1e6) + rng.standard_normal((19, 23))
    flat = np.round(rng.standard_normal((19, 23)) * 3) + 100
    flat[4:12, 5:15] = 7.25
    odd = rng.standard_normal((19, 23)) * 1e3
    odd[3, 4], odd[10, 17], odd[15, 2] = np.nan, np.inf, -np.inf
    ints = rng.integers(0, 255, (19, 23)).astype(np.uint8)
    monkeypatch.setattr(_kernels, "_MIN_BAND_NS", 1)
    with caplog.at_level(logging.DEBUG, logger="mvt"):
        _ivar_by_power_sums(step, np.ones((3, 3)), edge, backend)
    assert "recomputed with two passes" in caplog.text   # the fallback is exercised
    for threads in (1, 3):
        previous = mvt.set_num_threads(threads)
        try:
            for im in (step, flat, odd, ints):
                for shape in ((5, 5), (3, 3), (2, 7), (1, 4), (6, 1), (8, 8)):
                    se = np.ones(shape)
                    got = _ivar(im, se, "var", edge, backend)
                    want = _ivar_by_power_sums(im, se, edge, backend)
                    assert got.shape == want.shape
                    same = (got.view(np.int64) == want.view(np.int64)) | (
                        np.isnan(got) & np.isnan(want))
                    assert same.all(), (shape, np.argwhere(~same)[:3])
        finally:
            mvt.set_num_threads(previous)


def test_ivar_integer_input_and_nan_propagation():
    im = image(np.uint8).astype(float)
    np.testing.assert_allclose(mvt.ivar(im.astype(np.uint8), np.ones((3, 3)), "var"),
                               mvt.ivar(im, np.ones((3, 3)), "var"))
    im[3, 4] = np.nan
    v = mvt.ivar(im, np.ones((3, 3)), "var")
    assert np.isnan(v[2:5, 3:6]).all() and np.isfinite(v[0, 0])


# ---------------------------------------------------------------------------------------------
# iwindow


FAST_FUNCS = [np.min, np.max, np.ptp, np.median, np.mean, np.sum, np.var, np.std, np.amax]


@pytest.mark.parametrize("edge", EDGES)
@pytest.mark.parametrize("f", FAST_FUNCS, ids=lambda f: f.__name__)
def test_iwindow_fast_path_equals_calling_func(backend, f, edge):
    for name in ("ones3", "even4x2", "circle2", "big9"):
        se = SES[name]
        if not usable(se, edge):
            continue
        im = image(np.uint8)
        fast = _iwindow(im, se, f, edge, backend)
        slow = _iwindow(im, se, f, edge, backend, fast=False)
        ref = brute(im.astype(np.float64), se, f, edge)
        assert fast.dtype == np.float64
        if f in (np.min, np.max, np.ptp, np.median, np.amax):
            np.testing.assert_array_equal(fast, slow)
            np.testing.assert_array_equal(slow, ref)
        else:  # sums in another order: equal to rounding
            np.testing.assert_allclose(fast, slow, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(slow, ref, rtol=1e-14, atol=1e-12)


def test_iwindow_raster_order_and_first_element():
    im = np.arange(16.0).reshape(4, 4)
    se = np.array([[1, 1], [0, 1]])  # origin (1, 1): window rows y-1..y, columns x-1..x
    got = mvt.iwindow(im, se, lambda v: v, "trim")  # first element: the top-left sample
    np.testing.assert_array_equal(got, im[:3, :3])
    got = mvt.iwindow(im, se, lambda v: v[2], "trim")  # third: bottom-right
    np.testing.assert_array_equal(got, im[1:, 1:])


def test_iwindow_manual_example_annulus_mean():
    image = np.random.default_rng(0).random((30, 30))
    se = mvt.kcircle([5, 10])
    out = mvt.iwindow(image, se, "mean")
    np.testing.assert_allclose(out, brute(image, se, np.mean, "border"), rtol=1e-12)


def test_iwindow_other_reductions_and_none():
    im = image(np.float64, (6, 7))
    for f in (np.prod, np.nanmean, lambda v: v.max() - 2 * v.min()):
        for edge in EDGES:
            np.testing.assert_allclose(mvt.iwindow(im, mvt.kcircle(1), f, edge),
                                       brute(im, mvt.kcircle(1), f, edge), rtol=1e-12)
    np.testing.assert_array_equal(mvt.iwindow(im, np.ones((3, 3)), len, "none")[0, :2], [4, 6])


def test_iwindow_bad_results():
    with pytest.raises(ValueError, match="empty"):
        mvt.iwindow(np.ones((3, 3)), np.ones((3, 3)), lambda v: [])
    with pytest.raises(TypeError, match="real number"):
        mvt.iwindow(np.ones((3, 3)), np.ones((3, 3)), lambda v: "x")
    with pytest.raises(TypeError, match="'func'"):
        mvt.iwindow(np.ones((3, 3)), np.ones((3, 3)), 3)
    with pytest.raises(ValueError, match="'func'"):
        mvt.iwindow(np.ones((3, 3)), np.ones((3, 3)), "average")


# ---------------------------------------------------------------------------------------------
# both backends, errors, docs


def test_backends_agree_on_a_real_image():
    from tests.conftest import _backends

    names = _backends()
    if len(names) < 2:
        pytest.skip("only one backend built")
    lena = mvt.loadpgm(data_path("camera.pgm"))[200:248, 100:160]
    for edge in EDGES:
        for se in (np.ones((5, 5)), mvt.kcircle(3), np.ones((1, 9))):
            outs = [(_imorph(lena, se, "diff", edge, b), _irank(lena, 7, se, 256, edge, b),
                     _irank(lena.astype(float), 7, se, 256, edge, b),
                     _ivar(lena, se, "kurt", edge, b)) for b in names]
            for a, b in zip(outs[0], outs[1], strict=True):
                np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("call, exc, match", [
    (lambda: mvt.imorph(None, np.ones((3, 3)), "min"), TypeError, "imorph: argument 'im'"),
    (lambda: mvt.imorph(np.ones((3, 3)), "ones", "min"), TypeError, "argument 'se'"),
    (lambda: mvt.imorph(np.ones((3, 3)), np.ones((3, 3, 3)), "min"), ValueError, "'se'"),
    (lambda: mvt.imorph(np.ones((3, 3)), np.zeros((3, 3)), "min"), ValueError, "no element > 0"),
    (lambda: mvt.imorph(np.ones((3, 3)), np.ones((3, 3)), "median"), ValueError, "'op'"),
    (lambda: mvt.imorph(np.ones((3, 3)), np.ones((3, 3)), "min", "zero"), ValueError, "'edge'"),
    (lambda: mvt.imorph(np.ones((2, 2)), np.ones((3, 3)), "min", "trim"), ValueError, "trim"),
    (lambda: mvt.imorph(np.array([[np.nan]]), np.ones((3, 3)), "min"), ValueError, "NaN"),
    (lambda: mvt.imorph(np.ones((3, 3), complex), np.ones((3, 3)), "min"), TypeError, "real"),
    (lambda: mvt.iopen(np.ones((3, 3)), None, 0), ValueError, "iopen: argument 'N'"),
    (lambda: mvt.iclose(np.ones((3, 3)), None, 1.5), ValueError, "iclose: argument 'N'"),
    (lambda: mvt.irank(np.ones((3, 3)), 10, np.ones((3, 3))), ValueError, "'order' must be <= 9"),
    (lambda: mvt.irank(np.ones((3, 3)), 0, np.ones((3, 3))), ValueError, "'order'"),
    (lambda: mvt.irank(np.ones((3, 3)), 1, np.ones((3, 3)), 0), ValueError, "'nbins'"),
    (lambda: mvt.irank(np.ones((1, 1)), 1, ANNULUS, "none"), ValueError, "holds no image"),
    (lambda: mvt.ivar(np.ones((3, 3)), np.ones((3, 3)), "mean"), ValueError, "ivar: argument"),
    (lambda: mvt.ivar(np.ones((3, 3)), np.ones((3, 3)), "va"), ValueError, "'op'"),
    (lambda: mvt.ivar(np.ones((3, 3)), np.ones((3, 3)), 2), TypeError, "'op'"),
    (lambda: mvt.iwindow(np.ones((1, 1)), ANNULUS, np.mean, "none"), ValueError, "no image"),
])
def test_errors(call, exc, match):
    with pytest.raises(exc, match=match):
        call()
