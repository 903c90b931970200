"""The widget behind interactive :func:`mvt.trainseg`: click target pixels, watch the rg map."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import anywidget
import numpy as np
import traitlets as t
from ipywidgets.widgets.trait_types import bytes_serialization

from .._imview import _check_pixel, _png, _render
from .._util import check_image, check_int, log
from ._base import asset

__all__ = ["TrainSegWidget"]


def _map_picture(m: np.ndarray) -> np.ndarray:
    """The rg map as a uint8 picture: 0 black, 1 (or more) white, fuzzy values grey."""
    f = np.clip(np.nan_to_num(np.asarray(m, dtype=np.float64)), 0.0, 1.0)
    return np.asarray(np.floor(f * 255.0 + 0.5), dtype=np.uint8)


class TrainSegWidget(anywidget.AnyWidget):
    """Interactive training of an rg colour segmentation map (the manual's ``trainseg``).

    The colour image is on the left: each click adds the pixel under the pointer (floor of the
    pointer position, 0-based ``[x, y]``) to :attr:`pixels`. The 256x256 rg map built from
    those pixels by :func:`mvt.trainseg` (the non-interactive core) is on the right, redrawn
    after every click. ``undo`` removes the last pixel; ``finish`` (or Enter, Release 2's
    empty click) ends training: :attr:`done` becomes ``True``, further clicks are ignored and
    the callbacks of :meth:`on_finish` are called with the map.

    Parameters
    ----------
    rgb : (H, W, 3) array_like
        The colour image, any real dtype.
    width : int, optional
        Displayed width of the image in CSS pixels (default: the longer side 512).
    title : str, optional
        Shown above the panes.

    Attributes
    ----------
    pixels : list of [x, y]
        The clicked pixels, in order (a synced trait).
    map : (256, 256) ndarray
        The map for :func:`mvt.colorseg` (rows ``g``, columns ``r``), built by the
        segmentation chapter's core ``mvt.segmentation.colour.rgmap_add``: exactly
        ``mvt.trainseg(rgb, pixels)``; all zero before the first click.
    done : bool
        ``True`` once finished.
    """

    _esm = asset("_view.js", "trainseg.js")
    _css = asset("widgets.css")

    shape = t.List(t.Int(), [1, 1]).tag(sync=True)
    _png = t.Bytes(b"").tag(sync=True, **bytes_serialization)
    _map_png = t.Bytes(b"").tag(sync=True, **bytes_serialization)
    _map_shape = t.List(t.Int(), [256, 256]).tag(sync=True)
    _map_marks = t.List(t.List(t.Int())).tag(sync=True)
    width = t.Int(0).tag(sync=True)
    title = t.Unicode("").tag(sync=True)
    readout = t.Unicode("").tag(sync=True)
    pixels = t.List(t.List(t.Int())).tag(sync=True)
    done = t.Bool(False).tag(sync=True)
    _click = t.List([]).tag(sync=True)
    _command = t.List([]).tag(sync=True)

    def __init__(self, rgb: Any, *, width: int | None = None, title: str | None = None,
                 **kwargs: Any):
        arr = check_image(rgb, "TrainSegWidget", "rgb", ndim=(3,), planes=3)
        width_ = 0 if width is None else check_int(width, "TrainSegWidget", "width", min=16)
        h, w = arr.shape[:2]
        self.image = arr
        self.map = np.zeros((256, 256))
        self._callbacks: list[Callable[[np.ndarray], Any]] = []
        super().__init__(shape=[h, w], _png=_png(_render(arr)),
                         _map_png=_png(_map_picture(self.map)), width=width_,
                         title=title or "", readout="click pixels of the target colour",
                         **kwargs)

    # --- actions ----------------------------------------------------------------------------

    def add(self, x: int, y: int) -> np.ndarray:
        """Add pixel ``(x, y)`` to the training set, as a click does; returns the new map."""
        if self.done:
            raise ValueError("TrainSegWidget.add: training is finished")
        x, y = _check_pixel([x, y], self.image.shape, "TrainSegWidget.add", "(x, y)")
        self.pixels = [*self.pixels, [x, y]]
        r, g, b = (float(v) for v in self.image[y, x])
        s = r + g + b
        colour = f"rg = ({r / s:.3f}, {g / s:.3f})" if s > 0 else "black: no chromaticity"
        self.readout = f"{len(self.pixels)} pixels; last ({x}, {y}): {colour}"
        return self.map

    def undo(self) -> None:
        """Remove the last pixel added."""
        if self.pixels and not self.done:
            self.pixels = self.pixels[:-1]
            self.readout = f"{len(self.pixels)} pixels"

    def finish(self) -> np.ndarray:
        """End training and return :attr:`map`."""
        if not self.done:
            self.done = True
            self.readout = f"finished: {len(self.pixels)} pixels, " \
                           f"{int(np.count_nonzero(self.map))} rg cells set"
            for callback in self._callbacks:
                callback(self.map)
        return self.map

    def on_finish(self, callback: Callable[[np.ndarray], Any]) -> None:
        """Call ``callback(map)`` when training is finished."""
        self._callbacks.append(callback)

    # --- the map ----------------------------------------------------------------------------

    @t.observe("pixels")
    def _on_pixels(self, change: dict) -> None:
        # rebuilt from all pixels (so that undo is exact) with the segmentation chapter's core
        from ..segmentation.colour import rgmap_add

        pts = np.asarray(change["new"], dtype=np.float64).reshape(-1, 2)
        fresh = np.zeros((256, 256))
        self.map = rgmap_add(fresh, self.image, pts) if len(pts) else fresh
        self._map_png = _png(_map_picture(self.map))
        # single cells are hard to see in a 256x256 picture: mark the set cells ([r, g])
        self._map_marks = [[int(r), int(g)] for g, r in np.argwhere(self.map > 0)[:1000]]

    # --- messages from the browser ----------------------------------------------------------

    @t.observe("_click")
    def _on_click(self, change: dict) -> None:
        msg = change["new"]
        if len(msg) >= 2 and not self.done:
            try:
                self.add(int(msg[0]), int(msg[1]))
            except (TypeError, ValueError) as e:
                log.warning("TrainSegWidget: ignored a click message %r: %s", msg, e)

    @t.observe("_command")
    def _on_command(self, change: dict) -> None:
        msg = change["new"]
        if msg and msg[0] == "undo":
            self.undo()
        elif msg and msg[0] == "finish":
            self.finish()
