"""ilabel: the manual's example, exact partition (against scipy.ndimage.label value by value),
row-major numbering, the enclosure definition (against a flood-fill of the outside), both kernel
backends."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import ndimage

import mvt

STRUCT = {4: ndimage.generate_binary_structure(2, 1), 8: np.ones((3, 3), bool)}


def reference_partition(im, connect):
    """Label image from scipy.ndimage.label applied to each value separately."""
    out = np.zeros(im.shape, np.int64)
    count = 0
    for v in np.unique(im):
        lab, n = ndimage.label(im == v, structure=STRUCT[connect])
        out[lab > 0] = lab[lab > 0] + count
        count += n
    return out, count


def same_partition(a, b):
    pairs = set(zip(a.ravel().tolist(), b.ravel().tolist(), strict=True))
    return len(pairs) == len(np.unique(a)) == len(np.unique(b))


def reference_parents(L, connect):
    """Enclosure by definition: the regions met by the outside of each region (flood fill)."""
    n = L.max()
    h, w = L.shape
    parents = np.zeros(n, int)
    for k in range(1, n + 1):
        region = L == k
        rr, cc = np.nonzero(region)
        if rr.min() == 0 or cc.min() == 0 or rr.max() == h - 1 or cc.max() == w - 1:
            continue
        comp, _ = ndimage.label(~region, structure=STRUCT[connect])
        border = np.unique(np.concatenate([comp[0], comp[-1], comp[:, 0], comp[:, -1]]))
        outside = np.isin(comp, border[border > 0])
        ring = ndimage.binary_dilation(region, structure=STRUCT[connect]) & outside
        neighbours = np.unique(L[ring])
        if neighbours.size == 1:
            parents[k - 1] = neighbours[0]
    return parents


def manual_image():
    a = np.zeros((10, 9))
    a[2, 2] = a[4, 4] = 1
    return a


def test_manual_example(backend):
    L, lm, p = mvt.ilabel(manual_image(), backend=backend)
    expected = np.ones((10, 9), int)
    expected[2, 2], expected[4, 4] = 2, 3
    np.testing.assert_array_equal(L, expected)
    assert lm == 3
    np.testing.assert_array_equal(p, [0, 1, 1])
    assert L.dtype == np.int32
    # the manual's "binary image of all the pixels in region 2"
    assert np.argwhere(L == 2).tolist() == [[2, 2]]


def test_named_tuple_and_top_level():
    r = mvt.ilabel(manual_image())
    assert r.maxlabel == 3 and r.labels is r[0] and r.parents is r[2]


@pytest.mark.parametrize("connect", [4, 8])
def test_r2_8way_bug_fixed(backend, connect):
    # Release 2 made only one merge per pixel: the three 1s of this image stayed apart with 8-way
    im = np.array([[1, 0, 1], [0, 1, 0]])
    L, n, _ = mvt.ilabel(im, connect, backend=backend)
    if connect == 8:
        assert n == 2 and L[0, 0] == L[0, 2] == L[1, 1] and L[0, 1] == L[1, 0] == L[1, 2]
    else:
        assert n == 6


def test_u_shape_merges_late(backend):
    # the two arms of a U meet only on the last row: union-find must join them
    im = np.zeros((5, 7), np.uint8)
    im[:, 1] = im[:, 5] = im[4, 1:6] = 1
    L, n, p = mvt.ilabel(im, backend=backend)
    assert n == 4  # column 0, the inside of the U, column 6, the U
    assert L[0, 1] == L[0, 5] == L[4, 3]
    # inside of the U (rows 0..3, cols 2..4) touches the top border: its parent is 0
    assert p[L[1, 3] - 1] == 0


def test_nested_rings_parents(backend):
    im = np.zeros((11, 11), np.uint8)
    im[1:10, 1:10] = 1
    im[2:9, 2:9] = 0
    im[3:8, 3:8] = 1
    im[5, 5] = 0
    L, n, p = mvt.ilabel(im, backend=backend)
    assert n == 5
    # 1 background, 2 outer ring, 3 gap, 4 inner square, 5 centre hole
    for r, c, lab in [(0, 0, 1), (1, 1, 2), (2, 2, 3), (3, 3, 4), (5, 5, 5)]:
        assert L[r, c] == lab
    np.testing.assert_array_equal(p, [0, 1, 2, 3, 4])


def test_not_enclosed_by_a_single_region(backend):
    # a ring of value 1 holding two regions side by side, and a pixel touching both of them
    im = np.zeros((9, 9), np.int64)
    im[1:8, 1:8] = 1
    im[2:7, 2:7] = 5
    im[2:4, 2:7] = 6
    im[4, 4] = 7
    L, n, p = mvt.ilabel(im, backend=backend)
    lab = {v: L[r, c] for v, (r, c) in {1: (1, 1), 6: (2, 2), 5: (5, 5), 7: (4, 4)}.items()}
    assert p[lab[1] - 1] == 1
    assert p[lab[6] - 1] == 0 and p[lab[5] - 1] == 0 and p[lab[7] - 1] == 0
    np.testing.assert_array_equal(p, reference_parents(L, 4))


@pytest.mark.parametrize("dtype", [bool, np.uint8, np.int8, np.uint16, np.int32, np.uint64,
                                   np.float32, np.float64])
def test_every_dtype(backend, dtype):
    rng = np.random.default_rng(3)
    im = rng.integers(0, 2, (13, 17)).astype(dtype)
    L, n, _ = mvt.ilabel(im, backend=backend)
    ref, m = reference_partition(im.astype(np.int64), 4)
    assert n == m and same_partition(L, ref)


def test_uint64_above_int64():
    im = np.array([[2**64 - 1, 2**64 - 1, 0], [5, 2**64 - 2, 0]], dtype=np.uint64)
    L, n, _ = mvt.ilabel(im)
    assert n == 4 and L[0, 0] == L[0, 1] and L[0, 1] != L[1, 1]


def test_nan_is_a_value(backend):
    im = np.array([[np.nan, np.nan, 1.0], [0.0, np.nan, -0.0]])
    L, n, _ = mvt.ilabel(im, backend=backend)
    assert L[0, 0] == L[0, 1] == L[1, 1] and n == 4


@pytest.mark.parametrize("connect", [4, 8])
def test_backends_agree_on_a_real_image(backend, connect):
    im = mvt.loadpgm(mvt.data.path("coins.pgm"))[::3, ::3] > 100
    a = mvt.ilabel(im, connect, backend=backend)
    b = mvt.ilabel(im, connect, backend="python")
    np.testing.assert_array_equal(a.labels, b.labels)
    np.testing.assert_array_equal(a.parents, b.parents)
    ref, m = reference_partition(im, connect)
    assert a.maxlabel == m and same_partition(a.labels, ref)
    np.testing.assert_array_equal(a.parents, reference_parents(a.labels, connect))


images = arrays(np.uint8, st.tuples(st.integers(1, 9), st.integers(1, 9)),
                elements=st.integers(0, 2))


@given(im=images, connect=st.sampled_from([4, 8]))
def test_property_partition_numbering_parents(im, connect):
    L, n, p = mvt.ilabel(im, connect)
    ref, m = reference_partition(im, connect)
    # labels partition the image into exactly the connected regions of equal value
    assert n == m and same_partition(L, ref)
    assert set(np.unique(L)) == set(range(1, n + 1))
    # areas sum to the image size
    assert np.bincount(L.ravel())[1:].sum() == im.size
    # numbered in row-major order of the first pixel
    firsts = [np.flatnonzero(L.ravel() == k)[0] for k in range(1, n + 1)]
    assert firsts == sorted(firsts)
    np.testing.assert_array_equal(p, reference_parents(L, connect))


@given(im=images, connect=st.sampled_from([4, 8]))
def test_property_backends_identical(im, connect):
    a = mvt.ilabel(im, connect, backend="python")
    if mvt.BACKEND == "pythran":
        b = mvt.ilabel(im, connect, backend="pythran")
        np.testing.assert_array_equal(a.labels, b.labels)
        np.testing.assert_array_equal(a.parents, b.parents)


@given(im=images)
def test_property_relabelling_values_changes_nothing(im):
    # a one-to-one change of the pixel values gives the same labels
    perm = np.array([7, 3, 250], np.uint8)
    a, b = mvt.ilabel(im), mvt.ilabel(perm[im])
    np.testing.assert_array_equal(a.labels, b.labels)
    np.testing.assert_array_equal(a.parents, b.parents)


def test_errors():
    with pytest.raises(ValueError, match="ilabel: argument 'connect' must be 4 or 8"):
        mvt.ilabel(manual_image(), 6)
    with pytest.raises(ValueError, match="ilabel: argument 'im' must be a 2-D image"):
        mvt.ilabel(np.zeros((3, 3, 3)))
    with pytest.raises(TypeError, match="ilabel"):
        mvt.ilabel("image")
    with pytest.raises(TypeError, match="ilabel"):
        mvt.ilabel(np.zeros((2, 2), complex))
    with pytest.raises(ValueError, match="ilabel: argument 'backend'"):
        mvt.ilabel(manual_image(), backend="fortran")


# --- the run-based labelling: rows of many runs, runs that touch only at a corner -------------


@pytest.mark.parametrize("connect", [4, 8])
def test_checkerboard_corner_runs(backend, connect):
    # every run is one pixel; the runs of one colour touch only at corners
    im = (np.add.outer(np.arange(7), np.arange(11)) % 2).astype(np.uint8)
    L, n, p = mvt.ilabel(im, connect, backend=backend)
    if connect == 4:
        assert n == im.size
        np.testing.assert_array_equal(L.ravel(), np.arange(1, im.size + 1))
    else:
        assert n == 2
        np.testing.assert_array_equal(L, im + 1 if im[0, 0] == 0 else 2 - im)
    np.testing.assert_array_equal(p, np.zeros(n, np.int32))


@pytest.mark.parametrize("shape", [(1, 13), (13, 1), (1, 1), (2, 40)])
@pytest.mark.parametrize("connect", [4, 8])
def test_one_row_or_column(backend, shape, connect):
    im = np.random.default_rng(3).integers(0, 3, shape).astype(np.int16)
    L, n, p = mvt.ilabel(im, connect, backend=backend)
    ref, m = reference_partition(im, connect)
    assert n == m and same_partition(L, ref)
    np.testing.assert_array_equal(p, np.zeros(n, np.int32))  # everything touches the border


@pytest.mark.parametrize("connect", [4, 8])
def test_noise_rows_of_many_runs(backend, connect):
    # a wide noisy image with a few big blobs: long rows cut into many runs of two values,
    # regions joined late through rows below, and holes with parents
    rng = np.random.default_rng(11)
    im = ndimage.uniform_filter(rng.random((30, 300)), 5) > 0.5
    im[10:20, 40:60] = True
    im[13:17, 45:50] = False
    L, n, p = mvt.ilabel(im, connect, backend=backend)
    ref, m = reference_partition(im, connect)
    assert n == m and same_partition(L, ref)
    firsts = [np.flatnonzero(L.ravel() == k)[0] for k in range(1, n + 1)]
    assert firsts == sorted(firsts)
    np.testing.assert_array_equal(p, reference_parents(L, connect))
    assert p[L[15, 47] - 1] == L[12, 42]  # the hole in the square lies in the square


@pytest.mark.parametrize("connect", [4, 8])
def test_many_values_as_int64_codes(backend, connect):
    # float image of many levels: the int64 code path of the run extraction
    rng = np.random.default_rng(5)
    im = np.round(ndimage.uniform_filter(rng.random((25, 60)), 3) * 8) / 8 - 0.5
    L, n, p = mvt.ilabel(im, connect, backend=backend)
    ref, m = reference_partition(im, connect)
    assert n == m and same_partition(L, ref)
    np.testing.assert_array_equal(p, reference_parents(L, connect))
