"""idisp, idisp2, iroi outside Jupyter: the display mapping, the readout, zoom, the line profile,
the rubber band, and the matplotlib figures driven by real mouse events."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from matplotlib.backend_bases import MouseEvent

import mvt
from mvt.display.roi import RoiFigure
from mvt.display.show import IDispFigure, _line_profile, _readout, _render

# ---------------------------------------------------------------------------------------------
# the display mapping (imagesc with gray(n))


def test_full_range_uint8_is_shown_unchanged():
    im = np.arange(256, dtype=np.uint8).reshape(16, 16)
    np.testing.assert_array_equal(_render(im, (None, None), 256), im)


def test_gray_n_levels():
    # a ramp 0..99 with gray(4): MATLAB index fix((v - 0) / 99 * 4) clamped to 0..3, shown as
    # 0, 85, 170, 255
    im = np.arange(100, dtype=np.float64).reshape(10, 10)
    out = _render(im, (None, None), 4)
    k = np.minimum(np.floor(im / 99 * 4), 3)
    np.testing.assert_array_equal(out, (k * 85).astype(np.uint8))
    assert sorted(np.unique(out).tolist()) == [0, 85, 170, 255]


def test_scalar_clip_limits_above_only():
    im = np.array([[0.0, 1.0], [2.0, 100.0]])
    out = _render(im, mvt.display.show._check_clip(2, "t"), 256)
    # clipped to [0, 2]: 0 -> 0, 1 -> index floor(128) = 128, 2 and 100 -> 255
    assert out.tolist() == [[0, 128], [255, 255]]


def test_pair_clip_limits_both_ends():
    im = np.array([[-5.0, 1.0], [2.0, 9.0]])
    out = _render(im, mvt.display.show._check_clip([1, 2], "t"), 256)
    assert out.tolist() == [[0, 0], [255, 255]]


def test_empty_clip_means_no_clipping():
    assert mvt.display.show._check_clip([], "t") == (None, None)


def test_constant_and_nan_images():
    assert np.unique(_render(np.full((3, 3), 7.0))).tolist() == [128]
    im = np.array([[np.nan, 0.0], [1.0, np.inf]])
    out = _render(im)
    assert out[0, 0] == 0 and out[1, 1] == 255 and out[1, 0] == 255


def test_bool_uses_fixed_range():
    assert _render(np.ones((2, 2), bool)).tolist() == [[255, 255], [255, 255]]


def test_colour_mappings():
    rgb8 = np.array([[[10, 20, 30]]], dtype=np.uint8)
    assert _render(rgb8).tolist() == [[[10, 20, 30]]]
    # doubles over 1 are divided by 255 (Release 2); doubles in 0..1 are used as they are
    assert _render(np.array([[[10.0, 20.0, 255.0]]])).tolist() == [[[10, 20, 255]]]
    assert _render(np.array([[[0.5, 0.0, 1.0]]])).tolist() == [[[128, 0, 255]]]
    assert _render(np.array([[[65535, 0, 32768]]], dtype=np.uint16)).tolist() == [[[255, 0, 128]]]


@given(arrays(np.float64, (5, 6), elements=st.floats(-1e6, 1e6)), st.integers(2, 300))
def test_mapping_is_monotonic(im, n):
    out = _render(im, (None, None), n).astype(int).ravel()
    order = np.argsort(im.ravel(), kind="stable")
    assert np.all(np.diff(out[order]) >= 0)
    assert out.min() >= 0 and out.max() <= 255


# ---------------------------------------------------------------------------------------------
# idisp2


def test_idisp2_pixel_centres_at_integers():
    im = np.zeros((3, 5), np.uint8)
    ax = mvt.idisp2(im, title="t")
    assert ax.get_xlim() == (-0.5, 4.5) and ax.get_ylim() == (2.5, -0.5)
    assert plt.gca() is ax and ax.get_title() == "t"
    assert ax.format_coord(3.4, 1.6) == "(3, 2) = 0"


def test_idisp2_draws_on_given_axes_and_colour():
    _, ax = plt.subplots()
    rgb = np.zeros((4, 4, 3), np.uint8)
    rgb[1, 2] = (255, 0, 0)
    assert mvt.idisp2(rgb, ax=ax) is ax
    assert np.asarray(ax.images[0].get_array())[1, 2].tolist() == [255, 0, 0]


@pytest.mark.parametrize("bad, exc", [
    ("abc", TypeError), (np.zeros((2, 2, 2)), ValueError), (np.zeros(4), ValueError),
    (np.zeros((2, 2), complex), TypeError),
])
def test_idisp2_rejects_non_images(bad, exc):
    with pytest.raises(exc, match="idisp2: argument 'im'"):
        mvt.idisp2(bad)


@pytest.mark.parametrize("clip, exc, msg", [
    ("x", TypeError, "clip"), ([3, 1], ValueError, "lo <= hi"), ([1, 2, 3], ValueError, "pair"),
    ([np.nan], ValueError, "finite"), (True, TypeError, "clip"),
])
def test_bad_clip(clip, exc, msg):
    with pytest.raises(exc, match=msg):
        mvt.idisp2(np.zeros((2, 2)), clip)


def test_bad_n():
    with pytest.raises(ValueError, match="idisp2: argument 'n' must be >= 2"):
        mvt.idisp2(np.zeros((2, 2)), None, 1)
    with pytest.raises(TypeError, match="'n'"):
        mvt.idisp(np.zeros((2, 2)), None, "64", widget=False)


# ---------------------------------------------------------------------------------------------
# the readout


def test_readout_formats():
    assert _readout(np.array([[0, 200]], np.uint8), 1, 0) == "(1, 0) = 200"
    assert _readout(np.array([[0.5, 0.25]]), 1, 0) == "(1, 0) = 0.250000"
    assert _readout(np.array([[True]]), 0, 0) == "(0, 0) = 1"
    rgb = np.zeros((2, 3, 3), np.uint8)
    rgb[1, 2] = (1, 2, 3)
    assert _readout(rgb, 2, 1) == "(2, 1) = (1, 2, 3)"


def test_readout_is_of_the_unclipped_value():
    d = mvt.idisp(np.array([[0.0, 1000.0]]), 10, widget=False)
    assert d.click(1, 0) == "(1, 0) = 1000.000000" and d.value == 1000.0


def test_outside_jupyter_gives_a_figure():
    d = mvt.idisp(np.zeros((4, 4)))
    assert isinstance(d, IDispFigure)
    assert d.view == [0, 0, 3, 3]


# ---------------------------------------------------------------------------------------------
# the matplotlib figure, driven by mouse events at known data coordinates


def _mouse(fig, ax, kind, xdata, ydata):
    x, y = ax.transData.transform((xdata, ydata))
    MouseEvent(kind, fig.canvas, x, y, button=1)._process()


def _click(fig, ax, xdata, ydata):
    _mouse(fig, ax, "button_press_event", xdata, ydata)
    _mouse(fig, ax, "button_release_event", xdata, ydata)


def test_figure_click_takes_the_pixel_under_the_pointer():
    im = np.arange(100, dtype=np.uint8).reshape(10, 10)
    d = mvt.idisp(im, widget=False)
    d.fig.canvas.draw()
    # pixel 3 covers 2.5 .. 3.5: 3.45 is still pixel 3 (not rounded up), 3.55 is pixel 4
    _click(d.fig, d.ax, 3.45, 6.2)
    assert d.xy == (3, 6) and d.readout == "(3, 6) = 63"
    _click(d.fig, d.ax, 3.55, 5.6)
    assert d.xy == (4, 6)
    _click(d.fig, d.ax, 2.6, 4.49)
    assert d.xy == (3, 4)


def test_figure_zoom_by_two_clicks_and_drag_and_unzoom():
    im = np.zeros((20, 30), np.uint8)
    d = mvt.idisp(im, widget=False)
    d.fig.canvas.draw()
    d.buttons["zoom"].eventson = True
    d._button("zoom")
    _click(d.fig, d.ax, 12.0, 3.0)
    assert d.view == [0, 0, 29, 19]  # one click: waiting for the second
    _click(d.fig, d.ax, 5.0, 9.0)
    assert d.view == [5, 3, 12, 9] and d.mode == "point"
    assert d.ax.get_xlim() == (4.5, 12.5) and d.ax.get_ylim() == (9.5, 2.5)
    d.fig.canvas.draw()
    d._button("zoom")
    _mouse(d.fig, d.ax, "button_press_event", 6.0, 4.0)
    _mouse(d.fig, d.ax, "button_release_event", 8.0, 8.0)
    assert d.view == [6, 4, 8, 8]
    d._button("unzoom")
    assert d.view == [0, 0, 29, 19]


def test_figure_line_profile():
    im = np.arange(50, dtype=np.float64).reshape(5, 10)
    d = mvt.idisp(im, widget=False)
    d.fig.canvas.draw()
    d._button("line")
    _mouse(d.fig, d.ax, "button_press_event", 1.0, 1.0)
    _mouse(d.fig, d.ax, "button_release_event", 7.0, 1.0)
    assert d.profile.values.tolist() == list(range(11, 18))
    assert d.profile_fig is not None
    assert d.profile_fig.axes[0].lines[0].get_ydata().tolist() == list(range(11, 18))


def test_figure_overlay_draws_on_the_image_axes():
    d = mvt.idisp(np.zeros((8, 8)), widget=False)
    with d.overlay() as ax:
        plt.plot([1, 5], [2, 2], "sb")
    assert ax is d.ax and len(d.ax.lines) == 1
    assert d.ax.get_xlim() == (-0.5, 7.5)


# ---------------------------------------------------------------------------------------------
# the line profile


@given(st.integers(0, 19), st.integers(0, 14), st.integers(0, 19), st.integers(0, 14))
def test_profile_properties(x0, y0, x1, y1):
    im = np.arange(300).reshape(15, 20)
    p = _line_profile(im, (x0, y0), (x1, y1))
    n = max(abs(x1 - x0), abs(y1 - y0)) + 1
    assert p.values.shape == (n,) and p.points.shape == (n, 2)
    assert p.points[0].tolist() == [x0, y0] and p.points[-1].tolist() == [x1, y1]
    steps = np.abs(np.diff(p.points, axis=0))
    assert np.all(steps <= 1) and (n == 1 or np.all(steps.max(axis=1) == 1))
    np.testing.assert_array_equal(p.values, im[p.points[:, 1], p.points[:, 0]])


def test_profile_colour_and_errors():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    d = mvt.idisp(rgb, widget=False)
    assert d.line(0, 1, 2, 1).values.tolist() == rgb[1].tolist()
    with pytest.raises(ValueError, match="outside"):
        d.line(0, 0, 3, 0)
    with pytest.raises(ValueError, match="integer"):
        d.click(0.5, 0)


# ---------------------------------------------------------------------------------------------
# iroi


def test_iroi_given_corners_every_plane():
    im = np.arange(4 * 5 * 3, dtype=np.uint16).reshape(4, 5, 3)
    sub, corners = mvt.iroi(im, np.array([[1, 0], [3, 2]]))
    np.testing.assert_array_equal(sub, im[1:4, 0:3, :])
    assert sub.dtype == np.uint16 and corners.tolist() == [[1, 0], [3, 2]]
    sub[0, 0, 0] = 999
    assert im[1, 0, 0] != 999  # a copy


@given(st.data())
def test_iroi_properties(data):
    h, w = data.draw(st.integers(1, 12)), data.draw(st.integers(1, 12))
    top, bottom = sorted(data.draw(st.lists(st.integers(0, h - 1), min_size=2, max_size=2)))
    left, right = sorted(data.draw(st.lists(st.integers(0, w - 1), min_size=2, max_size=2)))
    im = np.arange(h * w).reshape(h, w)
    r = mvt.iroi(im, [[top, left], [bottom, right]])
    assert r.subimage.shape == (bottom - top + 1, right - left + 1)
    assert r.subimage[0, 0] == im[top, left] and r.subimage[-1, -1] == im[bottom, right]
    assert r.corners.dtype.kind == "i"


@pytest.mark.parametrize("corners, exc, msg", [
    (None, TypeError, "2x2"), ("ab", TypeError, "2x2"), ([[1, 2, 3]], ValueError, "2x2"),
    ([[2, 0], [1, 1]], ValueError, "top <= bottom"), ([[0, 2], [1, 1]], ValueError, "left"),
    ([[0, 0], [4, 1]], ValueError, "outside"), ([[-1, 0], [1, 1]], ValueError, "outside"),
    ([[0, 0], [1.5, 1]], ValueError, "integer"), ([["a", "b"], ["c", "d"]], TypeError, "numeric"),
])
def test_iroi_bad_corners(corners, exc, msg):
    with pytest.raises(exc, match=f"iroi: argument 'corners'.*{msg}|{msg}"):
        mvt.iroi(np.zeros((4, 4)), np.array(corners, dtype=object) if corners is None else corners)


def test_iroi_bad_image():
    with pytest.raises(TypeError, match="iroi: argument 'im'"):
        mvt.iroi(None, [[0, 0], [0, 0]])


def test_iroi_figure_rubber_band():
    im = np.arange(64).reshape(8, 8)
    r = mvt.iroi(im)
    assert isinstance(r, RoiFigure) and r.result is None
    got = []
    r.on_result(got.append)
    r.fig.canvas.draw()
    # drawn from bottom-right to top-left: the corners come out ordered
    _mouse(r.fig, r.ax, "button_press_event", 5.4, 6.45)
    _mouse(r.fig, r.ax, "motion_notify_event", 3.0, 3.0)
    _mouse(r.fig, r.ax, "button_release_event", 1.55, 2.2)
    assert r.result.corners.tolist() == [[2, 2], [6, 5]]
    np.testing.assert_array_equal(r.result.subimage, im[2:7, 2:6])
    assert len(got) == 1 and got[0] is r.result


def test_pointer_near_the_top_left_edge_is_pixel_0():
    # 0.45 left of and above pixel 0's centre is still pixel (0, 0)
    d = mvt.idisp(np.zeros((3, 3)), widget=False)
    d.fig.canvas.draw()
    _click(d.fig, d.ax, -0.45, -0.45)
    assert d.xy == (0, 0)


def test_jupyter_without_anywidget_falls_back_to_matplotlib(monkeypatch, caplog):
    import sys

    monkeypatch.setattr(mvt.display.show, "_in_jupyter", lambda: True)
    monkeypatch.setitem(sys.modules, "anywidget", None)  # import anywidget -> ImportError
    assert isinstance(mvt.idisp(np.zeros((2, 2))), IDispFigure)
    assert isinstance(mvt.iroi(np.zeros((2, 2))), RoiFigure)
    assert "pip install mvt[lab]" in caplog.text
