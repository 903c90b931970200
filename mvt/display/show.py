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
import io
import math
import numbers
import sys
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from .._util import check_image, check_int, check_points, describe, round_half_away

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["idisp", "idisp2"]


# ----------------------------------------------------------------------------------------------
# the display mapping, the readout and the line profile (shared by the widget and the figure)


def _check_clip(clip: Any, func: str) -> tuple[float | None, float | None]:
    """``clip`` as (lo, hi): None, a scalar (upper bound only) or a pair [lo, hi]."""
    if clip is None:
        return None, None
    if isinstance(clip, (str, bytes)) or not isinstance(clip, (numbers.Real, np.ndarray,
                                                                  list, tuple)):
        raise TypeError(f"{func}: argument 'clip' must be None, a number or a pair [lo, hi], "
                        f"got {describe(clip)}")
    if isinstance(clip, (bool, np.bool_)):
        raise TypeError(f"{func}: argument 'clip' must be None, a number or a pair [lo, hi], "
                        f"got {clip!r}")
    arr = np.asarray(clip)
    if arr.dtype.kind not in "iuf":
        raise TypeError(f"{func}: argument 'clip' must be None, a number or a pair [lo, hi], "
                        f"got {describe(arr)}")
    arr = arr.astype(np.float64).ravel()
    if arr.size == 0:  # the manual's clip = [] means no clipping
        return None, None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: argument 'clip' must be finite, got {arr.tolist()}")
    if arr.size == 1:
        return None, float(arr[0])
    if arr.size != 2:
        raise ValueError(f"{func}: argument 'clip' must be a number or a pair [lo, hi], "
                         f"got {arr.size} values")
    if arr[0] > arr[1]:
        raise ValueError(f"{func}: argument 'clip' must have lo <= hi, got {arr.tolist()}")
    return float(arr[0]), float(arr[1])


def _render(im: np.ndarray, clip: tuple[float | None, float | None] = (None, None),
            n: int = 256) -> np.ndarray:
    """The uint8 picture that idisp shows: ``(H, W)`` grey or ``(H, W, 3)`` colour.

    Grey images are clipped, then scaled as MATLAB's ``imagesc`` with a ``gray(n)`` colormap:
    level ``k = floor((v - min) / (max - min) * n)`` (clamped to ``0..n-1``), shown as
    ``round(255 * k / (n - 1))``. A constant image is mid grey (MATLAB widens equal limits by
    1 each way). NaN shows black; infinities take the end levels. Bool images use the fixed
    range 0..1. Colour images: uint8 as is, uint16 divided by 65535, bool as 0/1, others as
    Release 2 does (divided by 255 when their maximum exceeds 1), clipped to 0..1.
    """
    lo, hi = clip
    if im.ndim == 3:
        if im.dtype == np.uint8 and lo is None and hi is None:
            return np.ascontiguousarray(im[..., :3])
        f = im[..., :3].astype(np.float64)
        if lo is not None or hi is not None:
            f = np.clip(f, lo, hi)
        if im.dtype == np.uint8:
            f = f / 255.0
        elif im.dtype == np.uint16:
            f = f / 65535.0
        elif im.dtype.kind != "b":
            finite = f[np.isfinite(f)]
            if finite.size and finite.max() > 1:
                f = f / 255.0
        f = np.nan_to_num(f, nan=0.0, posinf=1.0, neginf=0.0)
        return np.asarray(round_half_away(np.clip(f, 0.0, 1.0) * 255.0), dtype=np.uint8)

    f = im.astype(np.float64)
    if lo is not None or hi is not None:
        f = np.clip(f, lo, hi)
    if im.dtype.kind == "b":
        cmin, cmax = 0.0, 1.0
    else:
        finite = f[np.isfinite(f)]
        cmin, cmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if cmin == cmax:
        cmin, cmax = cmin - 1.0, cmax + 1.0
    with np.errstate(invalid="ignore"):
        k = np.floor((f - cmin) / (cmax - cmin) * n)
    k = np.clip(np.nan_to_num(k, nan=0.0, posinf=n - 1, neginf=0.0), 0, n - 1)
    return np.asarray(round_half_away(k * (255.0 / (n - 1))), dtype=np.uint8)


def _png(picture: np.ndarray) -> bytes:
    """PNG bytes of a uint8 ``(H, W)`` or ``(H, W, 3)`` picture."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(picture).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def _format_value(v: Any, dtype: np.dtype) -> str:
    """One sample as the readout prints it: integers and bool as integers, floats as ``%f``."""
    if dtype.kind in "biu":
        return str(int(v))
    v = float(v)
    return f"{v:f}" if math.isfinite(v) else str(v)


def _readout(im: np.ndarray, x: int, y: int) -> str:
    """The manual's readout ``(x, y) = value`` of pixel column ``x``, row ``y`` (0-based)."""
    v = im[y, x]
    if im.ndim == 3:
        value = "(" + ", ".join(_format_value(c, im.dtype) for c in v) + ")"
    else:
        value = _format_value(v, im.dtype)
    return f"({x}, {y}) = {value}"


class Profile(NamedTuple):
    """A line profile: the samples (``(N,)`` or ``(N, P)``, the image dtype) and where they
    were taken (``(N, 2)`` array of ``[x, y]`` pixel coordinates)."""

    values: np.ndarray
    points: np.ndarray


def _line_profile(im: np.ndarray, p0: tuple[int, int], p1: tuple[int, int]) -> Profile:
    """Intensity along the segment ``p0 -> p1`` (``[x, y]`` pixels), one sample per column or
    per row, whichever the segment spans more (as Release 2), at the nearest pixel."""
    (x0, y0), (x1, y1) = p0, p1
    count = max(abs(x1 - x0), abs(y1 - y0)) + 1
    t = np.linspace(0.0, 1.0, count)
    xs = round_half_away(x0 + t * (x1 - x0)).astype(np.intp)
    ys = round_half_away(y0 + t * (y1 - y0)).astype(np.intp)
    return Profile(im[ys, xs], np.column_stack([xs, ys]))


def _check_pixel(p: Any, shape: tuple[int, ...], func: str, name: str) -> tuple[int, int]:
    """A pixel ``[x, y]`` inside an image of ``shape`` as a pair of ints."""
    arr = check_points(p, func, name)
    if arr.shape[0] != 1:
        raise ValueError(f"{func}: argument {name!r} must be one [x, y] pixel, "
                         f"got {arr.shape[0]} points")
    x, y = arr[0]
    if not (x.is_integer() and y.is_integer()):
        raise ValueError(f"{func}: argument {name!r} must be integer pixel coordinates, "
                         f"got {[float(x), float(y)]}")
    h, w = shape[:2]
    if not (0 <= x < w and 0 <= y < h):
        raise ValueError(f"{func}: argument {name!r} = {[int(x), int(y)]} is outside the "
                         f"{w}x{h} image")
    return int(x), int(y)


def _check_args(im: Any, clip: Any, n: Any, func: str) -> tuple[np.ndarray, tuple, int]:
    arr = check_image(im, func, planes=(1, 3, 4))
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[..., 0]
    return arr, _check_clip(clip, func), check_int(n, func, "n", min=2)


def _in_jupyter() -> bool:
    """True when running in a Jupyter kernel (an IPython shell with a kernel attached)."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    shell = ipython.get_ipython()
    return shell is not None and getattr(shell, "kernel", None) is not None


def _corners_view(view: Any, shape: tuple[int, ...], func: str) -> list[int]:
    """A view ``[left, top, right, bottom]`` (inclusive pixels), clamped to the image."""
    arr = np.asarray(view)
    if arr.shape != (4,) or arr.dtype.kind not in "iuf" or not np.all(np.isfinite(arr)):
        raise ValueError(f"{func}: a view is [left, top, right, bottom] in pixels, "
                         f"got {describe(view)}")
    left, top, right, bottom = (int(v) for v in np.floor(arr))
    h, w = shape[:2]
    left, right = sorted((min(max(left, 0), w - 1), min(max(right, 0), w - 1)))
    top, bottom = sorted((min(max(top, 0), h - 1), min(max(bottom, 0), h - 1)))
    return [left, top, right, bottom]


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
