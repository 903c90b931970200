"""mvt.dask's neighbourhood and pixel-wise operations against the in-memory functions.

Random, uneven chunkings with chunks smaller than the ghost zone (and a last chunk smaller),
every edge mode including 'wrap'. The wide matrices run on dask's threaded scheduler; one
chunking of every operation family runs on the two-process LocalCluster with one thread per
worker (test_on_cluster). Filters and selections must be bit for bit equal.
"""

from __future__ import annotations

import numpy as np
import pytest

da = pytest.importorskip("dask.array")
import mvt  # noqa: E402
import mvt.dask as md  # noqa: E402

pytestmark = pytest.mark.usefixtures("dask_threads")

# (rows, cols): uneven, with chunks of 1 and 2 pixels (smaller than every ghost zone tested),
# a last chunk smaller than the ghost zone, and at least 3x3 blocks
CHUNKINGS = [
    ((9, 1, 14, 2, 10, 1), (3, 17, 2, 9, 2)),
    ((2,) * 18 + (1,), (5, 5, 5, 5, 5, 8)),
    ((37,), (33,)),
]
H, W = 37, 33


def _image(dtype, seed=0):
    rng = np.random.default_rng(seed)
    if dtype == np.uint8:
        return rng.integers(0, 256, (H, W), dtype=np.uint8)
    return rng.standard_normal((H, W))


def _assert_same(got, want):
    assert got.dtype == want.dtype and got.shape == want.shape
    np.testing.assert_array_equal(got, want)


def test_chunkings_are_the_intended_ones():
    for rows, cols in CHUNKINGS:
        assert sum(rows) == H and sum(cols) == W


@pytest.mark.parametrize("chunks", CHUNKINGS)
@pytest.mark.parametrize("dtype", [np.uint8, np.float64])
def test_linear_filters_bit_for_bit(chunks, dtype):
    a = _image(dtype)
    x = da.from_array(a, chunks=chunks)
    for sigma in (0.7, 2.5):
        _assert_same(md.ismooth(x, sigma).compute(), mvt.ismooth(a, sigma))
    _assert_same(md.ilaplace(x).compute(), mvt.ilaplace(a))
    _assert_same(md.isobel(x).compute(), mvt.isobel(a))
    ih, iv = md.isobel(x, gradients=True)
    _assert_same(iv.compute(), mvt.isobel(a, gradients=True).iv)
    dx = np.array([[-1, 0, 0, 1]])   # an even user kernel: asymmetric reach
    _assert_same(md.isobel(x, dx).compute(), mvt.isobel(a, dx))


def test_smoothing_colour_planes():
    a = np.random.default_rng(3).random((20, 19, 3))
    x = da.from_array(a, chunks=(3, 4, 1))
    out = md.ismooth(x, 1.2)
    assert out.chunks[:2] == x.chunks[:2]
    _assert_same(out.compute(), mvt.ismooth(a, 1.2))


@pytest.mark.parametrize("edge, chunks", [(e, CHUNKINGS[0]) for e in ("border", "none", "trim")]
                         + [("wrap", CHUNKINGS[0]), ("wrap", CHUNKINGS[1])])
def test_morphology_every_edge(edge, chunks):
    a = _image(np.uint8, seed=1)
    x = da.from_array(a, chunks=chunks)
    se = np.ones((5, 3))
    disc = mvt.kcircle(2)
    for op in ("min", "max", "diff"):
        _assert_same(md.imorph(x, se, op, edge).compute(), mvt.imorph(a, se, op, edge))
    even = np.ones((2, 4))  # origin (1, 2): an asymmetric window
    _assert_same(md.imorph(x, even, "min", edge).compute(), mvt.imorph(a, even, "min", edge))
    _assert_same(md.iopen(x, disc, 2, edge=edge).compute(), mvt.iopen(a, disc, 2, edge=edge))
    _assert_same(md.iclose(x, se, edge=edge).compute(), mvt.iclose(a, se, edge=edge))
    _assert_same(md.irank(x, 7, np.ones((3, 3)), edge).compute(),
                 mvt.irank(a, 7, np.ones((3, 3)), edge))
    _assert_same(md.irank(x, 3, disc, 256, edge).compute(), mvt.irank(a, 3, disc, 256, edge))
    _assert_same(md.iwindow(x, disc, np.max, edge).compute(), mvt.iwindow(a, disc, np.max, edge))
    got = md.ivar(x, se, "var", edge).compute()
    want = mvt.ivar(a, se, "var", edge)
    assert got.shape == want.shape
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.nanmax(np.abs(want)))


def test_signed_diff_dtype_and_window_larger_than_image():
    a = np.random.default_rng(2).integers(-100, 100, (6, 40)).astype(np.int16)
    x = da.from_array(a, chunks=(2, 7))
    se = np.ones((9, 9))  # reach 4 > the 6-row image's chunks: one row of blocks in the end
    _assert_same(md.imorph(x, se, "diff", "wrap").compute(), mvt.imorph(a, se, "diff", "wrap"))
    _assert_same(md.imorph(x, se, "max").compute(), mvt.imorph(a, se, "max"))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.bool_, np.float64, np.int32])
def test_pointwise_and_global(dtype):
    rng = np.random.default_rng(4)
    if dtype == np.float64:
        a = np.round(rng.random((23, 17)) * 20, 1)
        a[3, 4] = np.nan
    elif dtype == np.bool_:
        a = rng.random((23, 17)) > 0.3
    else:
        a = rng.integers(5, 90, (23, 17)).astype(dtype)
    x = da.from_array(a, chunks=((5, 1, 17), (4, 4, 9)))
    _assert_same(md.inormhist(x).compute(), mvt.inormhist(a))
    _assert_same(md.istretch(x, 255).compute(), mvt.istretch(a, 255))
    if dtype != np.bool_:
        _assert_same(md.igamma(x, 0.45).compute(), mvt.igamma(a, 0.45))
    rgb = rng.integers(0, 256, (23, 17, 3), dtype=np.uint8)
    xr = da.from_array(rgb, chunks=(5, 6, 1))
    for method in ("rec601", "value"):
        _assert_same(md.imono(xr, method=method).compute(), mvt.imono(rgb, method=method))


def test_bad_input():
    x = da.zeros((10, 10), chunks=5)
    with pytest.raises(TypeError, match="ismooth: argument 'im'"):
        md.ismooth([[1, 2]], 1)
    with pytest.raises(ValueError, match="ismooth: argument 'sigma'"):
        md.ismooth(x, -1)
    with pytest.raises(ValueError, match="imorph: argument 'op'"):
        md.imorph(x, np.ones((3, 3)), "median")
    with pytest.raises(ValueError, match="imorph: argument 'edge'"):
        md.imorph(x, np.ones((3, 3)), "min", "mirror")
    with pytest.raises(ValueError, match="iopen: with edge='trim'"):
        md.iopen(x, np.ones((5, 5)), 3, edge="trim")
    with pytest.raises(ValueError, match="irank: argument 'order'"):
        md.irank(x, 10, np.ones((3, 3)))
    with pytest.raises(ValueError, match="isobel: argument 'im' must be 2-D"):
        md.isobel(da.zeros((4, 4, 3), chunks=2))
    with pytest.raises(ValueError, match="istretch: argument 'im' contains infinite"):
        md.istretch(da.from_array(np.array([[1.0, np.inf]])))
    with pytest.raises(ValueError, match="unknown chunk sizes"):
        y = da.zeros(10, chunks=5)
        md.ismooth(y[y > 1][:, None] * y[None, :], 1)


def test_merge_small_chunks():
    assert md.merge_small_chunks((9, 1, 14, 2, 10, 1), 4) == (9, 15, 13)
    assert md.merge_small_chunks((2, 2, 2), 8) == (6,)
    assert md.merge_small_chunks((5, 5), 5) == (5, 5)


def test_on_cluster(dask_client):
    import dask

    with dask.config.set(scheduler=dask_client.get):  # the cluster, not the threads
        a = _image(np.uint8, seed=7)
        x = da.from_array(a, chunks=CHUNKINGS[0])
        got = dask.compute(md.ismooth(x, 1.5), md.imorph(x, mvt.kcircle(2), "max", "wrap"),
                           md.iopen(x, np.ones((3, 3)), edge="none"),
                           md.irank(x, 4, np.ones((3, 3))), md.inormhist(x), md.isobel(x))
        want = (mvt.ismooth(a, 1.5), mvt.imorph(a, mvt.kcircle(2), "max", "wrap"),
                mvt.iopen(a, np.ones((3, 3)), edge="none"), mvt.irank(a, 4, np.ones((3, 3))),
                mvt.inormhist(a), mvt.isobel(a))
        for g, w in zip(got, want, strict=True):
            _assert_same(g, w)
