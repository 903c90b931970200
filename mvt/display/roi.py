"""Region of interest: iroi.

``iroi(im, corners)`` cuts a region out of every plane; ``iroi(im)`` lets the user draw it: in
Jupyter with the :class:`mvt.widgets.IRoi` widget, elsewhere in a matplotlib figure
(:class:`RoiFigure`). The interactive forms cannot block a notebook kernel until the mouse is
released, so they return an object whose ``result`` becomes the ``(subimage, corners)`` pair
once a rubber band has been drawn.

References
----------
Machine Vision Toolbox Release 2 manual: iroi.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .._imview import Roi, _check_corners, _cut
from .._util import check_image

__all__ = ["iroi"]


def _band_corners(p0: tuple[int, int], p1: tuple[int, int]) -> np.ndarray:
    """Corners of the rubber band between two ``(x, y)`` pixels, drawn in any direction."""
    (x0, y0), (x1, y1) = p0, p1
    return np.array([[min(y0, y1), min(x0, x1)], [max(y0, y1), max(x0, x1)]], dtype=np.intp)


class RoiFigure:
    """The matplotlib form of interactive :func:`iroi` (outside Jupyter).

    Press on one corner of the region, drag, release on the opposite corner. ``result`` is then
    the :class:`Roi` ``(subimage, corners)``; callbacks registered with :meth:`on_result` are
    called with it. :meth:`select` does the same from code.
    """

    def __init__(self, im: np.ndarray, title: str | None = None):
        from matplotlib.patches import Rectangle

        from .show import idisp2

        self.image = im
        self.result: Roi | None = None
        self._callbacks: list[Callable[[Roi], Any]] = []
        self._start: tuple[int, int] | None = None
        self.ax = idisp2(im, title=title if title is not None
                         else "drag a rubber band around the region")
        self.fig = self.ax.figure
        self._band = Rectangle((0, 0), 0, 0, fill=False, edgecolor="yellow", linewidth=1.5,
                               visible=False)
        self.ax.add_patch(self._band)
        self.fig.canvas.mpl_connect("button_press_event", self._on_press)
        self.fig.canvas.mpl_connect("motion_notify_event", self._on_move)
        self.fig.canvas.mpl_connect("button_release_event", self._on_release)

    def on_result(self, callback: Callable[[Roi], Any]) -> None:
        """Call ``callback(result)`` each time a region is selected."""
        self._callbacks.append(callback)

    def select(self, corners: Any) -> Roi:
        """Select the region ``corners`` (``[[top, left], [bottom, right]]``) as a drag would."""
        c = _check_corners(corners, self.image.shape, "RoiFigure.select")
        self.result = _cut(self.image, c)
        (top, left), (bottom, right) = c
        self._band.set_bounds(left - 0.5, top - 0.5, right - left + 1, bottom - top + 1)
        self._band.set_visible(True)
        self.fig.canvas.draw_idle()
        for callback in self._callbacks:
            callback(self.result)
        return self.result

    def _pixel(self, event: Any) -> tuple[int, int] | None:
        if event.inaxes is not self.ax or event.xdata is None:
            return None
        h, w = self.image.shape[:2]
        x, y = math.floor(event.xdata + 0.5), math.floor(event.ydata + 0.5)
        return (min(max(x, 0), w - 1), min(max(y, 0), h - 1))

    def _on_press(self, event: Any) -> None:
        self._start = self._pixel(event)

    def _on_move(self, event: Any) -> None:
        p = self._pixel(event)
        if self._start is None or p is None:
            return
        (top, left), (bottom, right) = _band_corners(self._start, p)
        self._band.set_bounds(left - 0.5, top - 0.5, right - left + 1, bottom - top + 1)
        self._band.set_visible(True)
        self.fig.canvas.draw_idle()

    def _on_release(self, event: Any) -> None:
        p = self._pixel(event)
        start, self._start = self._start, None
        if start is not None and p is not None:
            self.select(_band_corners(start, p))


def iroi(im: Any, corners: Any = None, *, widget: bool | None = None,
         width: int | None = None, title: str | None = None) -> Any:
    """Select a region of interest, or cut out a given one.

    ``iroi(im, corners)`` returns the :class:`Roi` named tuple ``(subimage, corners)`` at once:
    ``im[top:bottom+1, left:right+1, ...]`` (every plane, the input dtype, a copy).

    ``iroi(im)`` shows the image for the user to click on one corner of the region and drag a
    rubber band to the opposite corner. In Jupyter it returns an :class:`mvt.widgets.IRoi`
    widget, elsewhere a matplotlib :class:`RoiFigure`; either has ``result``, ``None`` until a
    band is drawn, then the ``(subimage, corners)`` tuple (and calls the functions registered
    with ``on_result``). Corners are the pixels under the pointer (floor of the pointer
    position), whichever way the band is drawn.

    Parameters
    ----------
    im : (H, W) or (H, W, P) array_like
        The image, any real dtype and number of planes.
    corners : (2, 2) array_like of int, optional
        ``[[top, left], [bottom, right]]``: rows and columns of the first and last pixel of the
        region, inclusive, 0-based (Release 2's layout, one less in every entry).
    widget : bool, optional
        Interactive form only: force the Jupyter widget (``True``) or the matplotlib figure
        (``False``); default: the widget in a Jupyter kernel.
    width : int, optional
        Widget only: displayed width in CSS pixels.
    title : str, optional
        Interactive form only: a title above the image.

    Returns
    -------
    Roi or mvt.widgets.IRoi or RoiFigure
        ``(subimage, corners)`` with ``corners`` a ``(2, 2)`` int array; or the interactive
        object whose ``result`` is that pair once selected.

    Raises
    ------
    TypeError
        If ``im`` is not an image or ``corners`` not a numeric array.
    ValueError
        If ``corners`` is not 2x2 integer, has top > bottom or left > right, or reaches outside
        the image.

    Examples
    --------
    >>> import numpy as np, mvt
    >>> im = np.arange(20).reshape(4, 5)
    >>> sub, corners = mvt.iroi(im, [[1, 2], [2, 4]])
    >>> sub
    array([[ 7,  8,  9],
           [12, 13, 14]])
    >>> mvt.iroi(np.dstack([im, im, im]), corners).subimage.shape
    (2, 3, 3)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: iroi.
    """
    arr = check_image(im, "iroi", ndim=(2, 3))
    if corners is not None:
        return _cut(arr, _check_corners(corners, arr.shape, "iroi"))
    from .show import _in_jupyter

    if widget is None:
        widget = _in_jupyter()
        if widget:
            try:
                import anywidget  # noqa: F401
            except ImportError:
                from .._util import log

                log.warning("iroi: anywidget is not installed (pip install mvt[lab]); "
                            "showing a matplotlib figure")
                widget = False
    if widget:
        from ..widgets import IRoi

        return IRoi(arr, width=width, title=title)
    return RoiFigure(arr, title=title)
