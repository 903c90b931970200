"""Image display: idisp (interactive) and idisp2 (non-interactive).

``idisp`` in Jupyter returns an :class:`mvt.widgets.IDisp` widget (a browser-side image view
with the manual's pixel readout, zoom, unzoom and line profile); anywhere else it opens a
matplotlib figure with the same readout and buttons (:class:`IDispFigure`). Both share the
display mapping and the readout of this module, so they show the same picture and the same
numbers. ``idisp2`` draws into matplotlib axes and returns them, so that matplotlib overlays
(``markfeatures``, ``houghoverlay``, ``epiline``) draw on it.

Module names differ from function names so that the star imports of ``mvt.display`` cannot
shadow a submodule.

References
----------
Machine Vision Toolbox Release 2 manual: idisp, idisp2.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from .._imview import (  # noqa: F401 (the shared helpers stay importable from here)
    Profile,
    _check_args,
    _check_clip,
    _check_pixel,
    _corners_view,
    _format_value,
    _in_jupyter,
    _line_profile,
    _png,
    _readout,
    _render,
)
from .._util import check_int

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["idisp", "idisp2"]


# ----------------------------------------------------------------------------------------------
# idisp2


def idisp2(im: Any, clip: Any = None, n: int = 256, *, ax: Axes | None = None,
           title: str | None = None) -> Axes:
    """Display an image without interaction (matplotlib), and return the axes.

    The same picture as :func:`idisp` (clipping, ``gray(n)`` scaling of grey images, colour
    images), drawn with ``imshow`` so that pixel centres sit at integer coordinates: pixel
    ``(x, y)`` (column, row, 0-based) is centred on the point ``(x, y)`` of the axes, which
    cover ``-0.5 .. W-0.5`` across and ``H-0.5 .. -0.5`` down. Overlay functions such as
    ``markfeatures``, ``houghoverlay`` and ``epiline`` draw on the returned axes (they are the
    current axes afterwards).

    Parameters
    ----------
    im : (H, W) or (H, W, 3) array_like
        The image, any real dtype (an alpha plane of ``(H, W, 4)`` is ignored).
    clip : float or (2,) array_like, optional
        A scalar limits the displayed values to at most ``clip``; a pair ``[lo, hi]`` to
        ``lo .. hi``; ``None`` or ``[]`` for no clipping.
    n : int, default 256
        The length of the grey colormap (number of displayed grey levels), at least 2.
    ax : matplotlib Axes, optional
        Where to draw; default a new figure.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes showing the image (also made the current axes).

    Raises
    ------
    TypeError, ValueError
        For an argument that is not an image, or a bad ``clip`` or ``n``.

    Examples
    --------
    >>> import numpy as np, mvt
    >>> im = np.arange(12, dtype=np.uint8).reshape(3, 4)
    >>> ax = mvt.idisp2(im)
    >>> ax.get_xlim(), ax.get_ylim()
    ((np.float64(-0.5), np.float64(3.5)), (np.float64(2.5), np.float64(-0.5)))
    >>> _ = ax.plot([1], [2], "sb")   # a marker on the centre of pixel x=1, y=2

    References
    ----------
    Machine Vision Toolbox Release 2 manual: idisp2.
    """
    arr, clip_, n_ = _check_args(im, clip, n, "idisp2")
    return _draw(arr, clip_, n_, ax, title)


def _draw(arr: np.ndarray, clip: tuple, n: int, ax: Axes | None, title: str | None) -> Axes:
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots()
    else:
        plt.sca(ax)
    picture = _render(arr, clip, n)
    kw: dict[str, Any] = {"cmap": "gray", "vmin": 0, "vmax": 255} if picture.ndim == 2 else {}
    ax.imshow(picture, interpolation="nearest", **kw)
    ax.format_coord = lambda xd, yd: _format_coord(arr, xd, yd)  # type: ignore[method-assign]
    if title is not None:
        ax.set_title(title)
    return ax


def _format_coord(im: np.ndarray, xdata: float, ydata: float) -> str:
    x, y = math.floor(xdata + 0.5), math.floor(ydata + 0.5)
    if 0 <= x < im.shape[1] and 0 <= y < im.shape[0]:
        return _readout(im, x, y)
    return ""


# ----------------------------------------------------------------------------------------------
# the matplotlib fallback of idisp


class IDispFigure:
    """The matplotlib form of :func:`idisp` (outside Jupyter): a figure with the buttons
    ``line``, ``zoom`` and ``unzoom`` along the top and the readout above the image.

    Clicking a pixel shows ``(x, y) = value``. ``zoom``: two clicks or a drag give the corners
    of the region to show; ``unzoom`` shows the whole image again; ``line``: two clicks or a
    drag give a segment whose intensity profile opens in a new figure. The same actions are
    methods (:meth:`click`, :meth:`zoom`, :meth:`unzoom`, :meth:`line`), and the results are
    attributes with the same names as on the :class:`mvt.widgets.IDisp` widget.

    Attributes
    ----------
    xy : tuple of int or None
        The last clicked pixel ``(x, y)``.
    value : scalar or ndarray or None
        Its value (a sample, or the ``(3,)`` colour).
    readout : str
        The text shown, ``"(x, y) = value"``.
    view : list of int
        The shown region ``[left, top, right, bottom]`` (inclusive pixels).
    profile : Profile or None
        The last line profile (``values``, ``points``).
    fig, ax : matplotlib Figure and Axes
    """

    def __init__(self, im: Any, clip: Any = None, n: int = 256, *, title: str | None = None):
        import matplotlib.pyplot as plt
        from matplotlib.widgets import Button

        im, clip_, n_ = _check_args(im, clip, n, "IDispFigure")
        self.image = im
        self.xy: tuple[int, int] | None = None
        self.value: Any = None
        self.readout = ""
        self.profile: Profile | None = None
        self.profile_fig: Any = None
        self.mode = "point"
        self._pending: tuple[int, int] | None = None
        self._press: tuple[int, int] | None = None
        self.fig = plt.figure()
        self.ax = self.fig.add_axes((0.05, 0.05, 0.9, 0.8))
        _draw(im, clip_, n_, self.ax, None)
        self.view = [0, 0, im.shape[1] - 1, im.shape[0] - 1]
        self._text = self.fig.text(0.05, 0.87, "", family="monospace")
        if title is not None:
            self.ax.set_title(title)
        self.buttons = {}
        for i, name in enumerate(("line", "zoom", "unzoom")):
            bax = self.fig.add_axes((0.05 + 0.16 * i, 0.92, 0.14, 0.06))
            button = Button(bax, name)
            button.on_clicked(lambda _event, name=name: self._button(name))
            self.buttons[name] = button
        self.fig.canvas.mpl_connect("button_press_event", self._on_press)
        self.fig.canvas.mpl_connect("button_release_event", self._on_release)

    # --- actions, callable directly ---------------------------------------------------------

    def click(self, x: int, y: int) -> str:
        """Show the readout of pixel ``(x, y)``; returns it."""
        x, y = _check_pixel([x, y], self.image.shape, "IDispFigure.click", "(x, y)")
        self.xy = (x, y)
        self.value = self.image[y, x]
        self.readout = _readout(self.image, x, y)
        self._text.set_text(self.readout)
        self.fig.canvas.draw_idle()
        return self.readout

    def zoom(self, x0: int, y0: int, x1: int, y1: int) -> None:
        """Show the region with corners ``(x0, y0)`` and ``(x1, y1)`` (inclusive pixels)."""
        self.view = _corners_view([x0, y0, x1, y1], self.image.shape, "IDispFigure.zoom")
        left, top, right, bottom = self.view
        self.ax.set_xlim(left - 0.5, right + 0.5)
        self.ax.set_ylim(bottom + 0.5, top - 0.5)
        self.fig.canvas.draw_idle()

    def unzoom(self) -> None:
        """Show the whole image again."""
        self.zoom(0, 0, self.image.shape[1] - 1, self.image.shape[0] - 1)

    def line(self, x0: int, y0: int, x1: int, y1: int) -> Profile:
        """The intensity profile from ``(x0, y0)`` to ``(x1, y1)``, plotted in a new figure."""
        import matplotlib.pyplot as plt

        p0 = _check_pixel([x0, y0], self.image.shape, "IDispFigure.line", "(x0, y0)")
        p1 = _check_pixel([x1, y1], self.image.shape, "IDispFigure.line", "(x1, y1)")
        self.profile = _line_profile(self.image, p0, p1)
        self.profile_fig, pax = plt.subplots()
        values = self.profile.values
        if values.ndim == 2:
            for c, colour in zip(range(values.shape[1]), ("r", "g", "b", "k"), strict=False):
                pax.plot(values[:, c], colour)
        else:
            pax.plot(values, "k")
        pax.set_xlabel(f"sample along ({p0[0]}, {p0[1]}) - ({p1[0]}, {p1[1]})")
        pax.set_ylabel("value")
        pax.grid(True)
        plt.figure(self.fig.number)
        plt.sca(self.ax)
        return self.profile

    @contextlib.contextmanager
    def overlay(self) -> Iterator[Axes]:
        """Make the image axes current, so matplotlib overlays draw on the image::

            with d.overlay():
                mvt.markfeatures(corners, 10, "sb")
        """
        import matplotlib.pyplot as plt

        plt.figure(self.fig.number)
        plt.sca(self.ax)
        view = list(self.view)
        yield self.ax
        self.zoom(*view)  # overlay functions may have changed the limits

    # --- mouse ------------------------------------------------------------------------------

    def _button(self, name: str) -> None:
        if name == "unzoom":
            self.unzoom()
            self.mode = "point"
        else:
            self.mode = name
            self._text.set_text(f"{name}: two clicks or a drag")
            self.fig.canvas.draw_idle()
        self._pending = None

    def _pixel(self, event: Any) -> tuple[int, int] | None:
        if event.inaxes is not self.ax or event.xdata is None:
            return None
        x, y = math.floor(event.xdata + 0.5), math.floor(event.ydata + 0.5)
        h, w = self.image.shape[:2]
        return (min(max(x, 0), w - 1), min(max(y, 0), h - 1))

    def _on_press(self, event: Any) -> None:
        self._press = self._pixel(event)
        if self._press is not None and self.mode == "point":
            self.click(*self._press)

    def _on_release(self, event: Any) -> None:
        p = self._pixel(event)
        start, self._press = self._press, None
        if p is None or start is None or self.mode == "point":
            return
        if p != start:
            first = start
        elif self._pending is not None:
            first = self._pending
        else:
            self._pending = p
            return
        self._pending = None
        mode, self.mode = self.mode, "point"
        if mode == "zoom":
            self.zoom(*first, *p)
        else:
            self.line(*first, *p)


# ----------------------------------------------------------------------------------------------
# idisp


def idisp(im: Any, clip: Any = None, n: int = 256, *, widget: bool | None = None,
          width: int | None = None, title: str | None = None) -> Any:
    """Interactive image display: pixel readout, zoom, unzoom and line profile.

    In Jupyter (a running IPython kernel) this returns an :class:`mvt.widgets.IDisp` widget,
    which displays itself; elsewhere a matplotlib :class:`IDispFigure`. Both have buttons
    ``line``, ``zoom`` and ``unzoom`` and show ``(x, y) = value`` for the clicked pixel:
    ``x`` the column and ``y`` the row, 0-based, the pixel under the pointer (the floor of the
    pointer position in pixel units, never rounded to a neighbour). uint8 (and every integer
    and bool) value prints as an integer, other values as ``%f``; a colour pixel as
    ``(r, g, b)``. The readout shows the image's own value, before clipping.

    - ``zoom``: two clicks or a drag give two corners; that region then fills the view. A
      zoomed view can be zoomed again.
    - ``unzoom``: the whole image again.
    - ``line``: two clicks or a drag give a segment; the intensity along it (one sample per
      column or per row, whichever the segment spans more, at the nearest pixel) is plotted.

    The results are attributes: ``xy``, ``value``, ``readout``, ``view``
    (``[left, top, right, bottom]``), ``profile`` (a :class:`Profile` of ``values`` and
    ``points``). The same actions are methods: ``click(x, y)``, ``zoom(x0, y0, x1, y1)``,
    ``unzoom()``, ``line(x0, y0, x1, y1)``. Overlays: ``with d.overlay(): mvt.markfeatures(...)``
    draws any matplotlib overlay (points, lines, text) on the view; the widget also takes
    ``points`` and ``lines`` directly (:meth:`mvt.widgets.IDisp.add_points`).

    Parameters
    ----------
    im : (H, W) or (H, W, 3) array_like
        The image, any real dtype. Colour uint8 shows as is; other colour images as described
        in :func:`idisp2`.
    clip : float or (2,) array_like, optional
        A scalar limits the displayed values to at most ``clip``; a pair ``[lo, hi]`` to
        ``lo .. hi``; ``None`` or ``[]`` for no clipping. Use it to see small variations in an
        image of high dynamic range.
    n : int, default 256
        Length of the grey colormap (the manual's text says 64; Release 2's code used 256).
    widget : bool, optional
        Force the Jupyter widget (``True``) or the matplotlib figure (``False``); default: the
        widget when running in a Jupyter kernel.
    width : int, optional
        Widget only: the displayed width in CSS pixels (default: the longer side 512).
    title : str, optional
        A title above the image.

    Returns
    -------
    mvt.widgets.IDisp or IDispFigure

    Raises
    ------
    TypeError, ValueError
        For an argument that is not an image, or a bad ``clip``, ``n`` or ``width``.
    ImportError
        With ``widget=True`` when anywidget is not installed (``pip install mvt[lab]``).

    Examples
    --------
    >>> import numpy as np, mvt
    >>> im = np.array([[0, 50], [100, 255]], dtype=np.uint8)
    >>> d = mvt.idisp(im, widget=False)
    >>> d.click(1, 0)
    '(1, 0) = 50'
    >>> d.line(0, 1, 1, 1).values
    array([100, 255], dtype=uint8)

    References
    ----------
    Machine Vision Toolbox Release 2 manual: idisp.
    """
    arr, _, _ = _check_args(im, clip, n, "idisp")
    if width is not None:
        width = check_int(width, "idisp", "width", min=16)
    if widget is None:
        widget = _in_jupyter()
        if widget:
            try:
                import anywidget  # noqa: F401
            except ImportError:
                from .._util import log

                log.warning("idisp: anywidget is not installed (pip install mvt[lab]); "
                            "showing a matplotlib figure")
                widget = False
    if widget:
        from ..widgets import IDisp

        return IDisp(arr, clip, n, width=width, title=title)
    return IDispFigure(arr, clip, n, title=title)
