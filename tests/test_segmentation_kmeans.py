"""kmeans: Release 2's initial centres, scalar / vector / colour data, the histogram path equals
plain Lloyd on the pixels, empty clusters, progress, errors."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import mvt


def lloyd(x, centres):
    """An independent, plain Lloyd loop (samples as rows) for comparison."""
    x = np.asarray(x, float)
    c = np.asarray(centres, float).copy()
    while True:
        d = np.array([[np.sum((p - q) ** 2) for q in c] for p in x])
        lab = d.argmin(axis=1)
        new = np.array([x[lab == k].mean(axis=0) if np.any(lab == k) else c[k]
                        for k in range(len(c))])
        if np.array_equal(new, c):
            return c, lab
        c = new


def test_simple_scalar():
    c, s = mvt.kmeans([1, 2, 3, 10, 11, 12], 2)
    np.testing.assert_array_equal(c, [2, 11])
    np.testing.assert_array_equal(s, [0, 0, 0, 1, 1, 1])
    assert c.dtype == np.float64


def test_initial_centres_spread_over_range():
    # with one iteration's worth of data the result is the R2 start: min + l/(N-1) (max - min)
    x = np.array([0.0, 5.0, 10.0])
    c, s = mvt.kmeans(x, 3)
    np.testing.assert_array_equal(c, [0, 5, 10])
    np.testing.assert_array_equal(s, [0, 1, 2])


def test_one_cluster_is_the_mean():
    c, s = mvt.kmeans([1.0, 2.0, 6.0], 1)
    np.testing.assert_array_equal(c, [3.0])
    np.testing.assert_array_equal(s, [0, 0, 0])


def test_manual_form_on_an_image_matches_plain_lloyd():
    im = mvt.loadpgm(mvt.data.path("camera.pgm"))[::8, ::8]
    c, s = mvt.kmeans(im, 4)
    assert s.shape == im.shape and c.shape == (4,)
    lo, hi = float(im.min()), float(im.max())
    ref_c, ref_s = lloyd(im.reshape(-1, 1), [[lo + k / 3 * (hi - lo)] for k in range(4)])
    np.testing.assert_allclose(c, ref_c[:, 0], rtol=1e-12)
    np.testing.assert_array_equal(s.ravel(), ref_s)
    # the quantised image
    assert np.abs(c[s] - im).max() < 60


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.int16, bool])
def test_histogram_path_equals_float_path(dtype):
    rng = np.random.default_rng(0)
    hi = 2 if dtype is bool else 200
    im = rng.integers(0, hi, (40, 50)).astype(dtype)
    if dtype is np.int16:
        im = im - 100
    n = 2 if dtype is bool else 5
    a = mvt.kmeans(im, n)
    b = mvt.kmeans(im.astype(np.float64), n)
    np.testing.assert_allclose(a.centres, b.centres, rtol=1e-12)
    np.testing.assert_array_equal(a.labels, b.labels)


def test_vectors_and_colour_image():
    pts = np.array([[0, 0], [0, 1], [5, 5], [6, 5]])
    # farthest-point seeds: (5, 5), the sample nearest the mean, then (0, 0), the farthest
    c, s = mvt.kmeans(pts, 2, rows=True)
    np.testing.assert_array_equal(c, [[5.5, 5], [0, 0.5]])
    np.testing.assert_array_equal(s, [1, 1, 0, 0])
    np.testing.assert_array_equal(mvt.kmeans(pts, 2, [[0, 0], [9, 9]], rows=True).centres,
                                  [[0, 0.5], [5.5, 5]])
    rgb = np.zeros((4, 6, 3), np.uint8)
    rgb[:, :3] = [200, 20, 20]
    rgb[:, 3:] = [20, 20, 200]
    rgb[0, 0] = [210, 25, 15]
    c, s = mvt.kmeans(rgb, 2)
    assert c.shape == (2, 3) and s.shape == (4, 6)
    assert (s[:, :3] == s[1, 1]).all() and (s[:, 3:] == s[0, 5]).all() and s[1, 1] != s[0, 5]
    np.testing.assert_allclose(c[s[0, 5]], [20, 20, 200])


def test_separated_vector_clusters_are_found():
    rng = np.random.default_rng(4)
    true = np.array([[0, 0, 0], [10, 0, 0], [0, 10, 0], [0, 0, 10], [10, 10, 10]], float)
    data = np.concatenate([t + rng.normal(0, 0.5, (50, 3)) for t in true])
    c, s = mvt.kmeans(data, 5, rows=True)
    for t in true:
        assert np.min(np.abs(c - t).max(axis=1)) < 0.5
    assert len(np.unique(s)) == 5


def test_explicit_start_and_empty_cluster():
    # the third centre attracts nothing: it stays where it is instead of becoming NaN
    c, s = mvt.kmeans([1.0, 2.0, 10.0, 11.0], 3, [1.0, 10.0, 100.0])
    np.testing.assert_array_equal(c, [1.5, 10.5, 100.0])
    np.testing.assert_array_equal(s, [0, 0, 1, 1])


def test_ties_go_to_the_lower_index():
    c, s = mvt.kmeans([5.0], 2, [4.0, 6.0], max_iter=1)
    assert s[0] == 0


def test_progress_callback_and_log(caplog):
    calls = []
    mvt.kmeans(np.linspace(0, 1, 200), 3, progress=lambda it, changed: calls.append((it, changed)))
    assert calls and calls[0][0] == 1 and calls[-1][1] == 0
    assert [it for it, _ in calls] == list(range(1, len(calls) + 1))
    with caplog.at_level(logging.WARNING, logger="mvt"):
        mvt.kmeans(np.linspace(0, 1, 200) ** 3, 4, max_iter=1)
    assert "no convergence" in caplog.text


@given(x=arrays(np.float64, st.integers(1, 40), elements=st.floats(-1e3, 1e3)),
       n=st.integers(1, 4))
def test_property_matches_plain_lloyd(x, n):
    c, s = mvt.kmeans(x, n)
    lo, hi = x.min(), x.max()
    start = [[(lo + hi) / 2]] if n == 1 else [[lo + k / (n - 1) * (hi - lo)] for k in range(n)]
    ref_c, ref_s = lloyd(x.reshape(-1, 1), start)
    np.testing.assert_array_equal(s, ref_s)
    np.testing.assert_allclose(c, ref_c[:, 0], rtol=1e-12, atol=1e-9)
    # every sample is at least as close to its own centre as to any other
    d = np.abs(x[:, None] - c[None, :])
    assert np.all(d[np.arange(x.size), s] <= d.min(axis=1) + 1e-9)


def test_errors():
    with pytest.raises(ValueError, match="kmeans: argument 'N' must be >= 1"):
        mvt.kmeans([1, 2], 0)
    with pytest.raises(ValueError, match=r"kmeans: argument 'x0' must have shape \(2,\)"):
        mvt.kmeans([1, 2, 3], 2, [1, 2, 3])
    with pytest.raises(ValueError, match="NaN"):
        mvt.kmeans([1, np.nan], 2)
    with pytest.raises(TypeError, match="kmeans: argument 'x'"):
        mvt.kmeans("abc", 2)
    with pytest.raises(ValueError, match="no samples"):
        mvt.kmeans(np.zeros(0), 2)
    with pytest.raises(ValueError, match="rows=True"):
        mvt.kmeans(np.zeros(5), 2, rows=True)
    with pytest.raises(TypeError, match="progress"):
        mvt.kmeans([1, 2], 2, progress=3)
