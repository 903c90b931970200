"""The browser-camera widget: frames from the user's camera (getUserMedia) into the kernel."""

from __future__ import annotations

import io
import time
from collections.abc import Callable
from typing import Any

import anywidget
import numpy as np
import traitlets as t
from ipywidgets.widgets.trait_types import bytes_serialization

from .._util import check_choice, check_int, check_real, log
from ._base import asset

__all__ = ["CameraWidget"]


class CameraWidget(anywidget.AnyWidget):
    """A live preview of the browser's camera, with ``grab`` and ``stream`` buttons.

    The camera is the one of the machine running the *browser* (the user's), so this works
    when the kernel runs elsewhere; for cameras the kernel can reach use :func:`mvt.webcam`.
    The browser must see the page as a secure context (https, or http on localhost) and ask
    the user for permission. Each frame reaches the kernel as an ``(H, W, 3)`` uint8 array:
    :attr:`frame` holds the last one, :attr:`frame_count` counts them, and every function
    registered with :meth:`on_frame` is called with it. ``grab`` sends one frame; ``stream``
    (or :meth:`start`) sends frames continuously at :attr:`rate` frames per second at most,
    never more than one in flight (the next leaves the browser only after the kernel has
    processed the last), so a slow callback or a remote kernel lowers the rate instead of
    queueing frames.

    Parameters
    ----------
    width, height : int, default 320, 240
        Requested frame size in pixels; frames are drawn at exactly this size (the camera's
        picture is scaled). ``0, 0`` keeps the camera's own size.
    rate : float, default 5
        Streaming rate in frames per second, ``0 < rate <= 15``.
    encoding : {'rgba', 'jpeg'}, default 'rgba'
        How frames travel: raw RGBA bytes (exact, ``4 W H`` bytes a frame) or JPEG (lossy,
        about ten times smaller: for a kernel on another machine).

    Attributes
    ----------
    frame : (H, W, 3) uint8 ndarray or None
        The last frame received.
    frame_count : int
        Frames received so far.
    frame_time : float
        ``time.time()`` when the last frame arrived.
    ready : bool
        ``True`` once the browser's camera runs (a synced trait).
    error : str
        The browser's error (no camera, permission refused, not a secure context), or ``""``.
    streaming : bool
        Whether frames are being streamed (a synced trait).
    """

    _esm = asset("_view.js", "camera.js")
    _css = asset("widgets.css")

    width = t.Int(320).tag(sync=True)
    height = t.Int(240).tag(sync=True)
    rate = t.Float(5.0).tag(sync=True)
    encoding = t.Unicode("rgba").tag(sync=True)
    streaming = t.Bool(False).tag(sync=True)
    ready = t.Bool(False).tag(sync=True)
    error = t.Unicode("").tag(sync=True)
    frame_count = t.Int(0)
    _frame = t.Bytes(None, allow_none=True).tag(sync=True, **bytes_serialization)
    _frame_info = t.List([]).tag(sync=True)
    _received = t.Int(0).tag(sync=True)

    def __init__(self, width: int = 320, height: int = 240, *, rate: float = 5.0,
                 encoding: str = "rgba", **kwargs: Any):
        width = check_int(width, "CameraWidget", "width", min=0, max=4096)
        height = check_int(height, "CameraWidget", "height", min=0, max=4096)
        if (width == 0) != (height == 0):
            raise ValueError("CameraWidget: arguments 'width' and 'height' must both be 0 (the "
                             f"camera's own size) or both positive, got {width}, {height}")
        rate = self._check_rate(rate)
        encoding = check_choice(encoding, ("rgba", "jpeg"), "CameraWidget", "encoding")
        self.frame: np.ndarray | None = None
        self.frame_time = float("nan")
        self._callbacks: list[Callable[[np.ndarray], Any]] = []
        super().__init__(width=width, height=height, rate=rate, encoding=encoding, **kwargs)

    @staticmethod
    def _check_rate(rate: Any) -> float:
        rate = check_real(rate, "CameraWidget", "rate", positive=True)
        if rate > 15:
            raise ValueError(f"CameraWidget: argument 'rate' must be at most 15 frames/s, "
                             f"got {rate}")
        return rate

    def on_frame(self, callback: Callable[[np.ndarray], Any]) -> None:
        """Call ``callback(frame)`` with every frame received (an ``(H, W, 3)`` uint8 array)."""
        if not callable(callback):
            raise TypeError(f"CameraWidget.on_frame: argument 'callback' must be callable, "
                            f"got {type(callback).__name__}")
        self._callbacks.append(callback)

    def start(self, rate: float | None = None) -> None:
        """Stream frames at ``rate`` (default :attr:`rate`) frames per second."""
        if rate is not None:
            self.rate = self._check_rate(rate)
        self.streaming = True

    def stop(self) -> None:
        """Stop streaming."""
        self.streaming = False

    def grab(self) -> None:
        """Ask the browser for one frame. It arrives asynchronously (the kernel cannot wait for
        it inside a cell): read :attr:`frame` in a later cell, or use :meth:`on_frame`."""
        self.send({"cmd": "grab"})

    @t.validate("rate")
    def _valid_rate(self, proposal: dict) -> float:
        return self._check_rate(proposal["value"])

    @t.observe("_frame_info")
    def _on_frame(self, change: dict) -> None:
        info = change["new"]
        data = self._frame
        try:
            frame = self._decode(data, info)
        except ValueError as e:
            log.warning("CameraWidget: ignored a frame: %s", e)
            frame = None
        if frame is not None:
            self.frame = frame
            self.frame_time = time.time()
            self.frame_count += 1
            for callback in self._callbacks:
                try:
                    callback(frame)
                except Exception:
                    log.exception("CameraWidget: the frame callback %r raised", callback)
        if len(info) >= 3 and isinstance(info[2], int):
            self._received = info[2]

    @staticmethod
    def _decode(data: bytes | None, info: list) -> np.ndarray:
        """One frame message as an ``(H, W, 3)`` uint8 array."""
        if data is None or len(info) < 4:
            raise ValueError("a frame message needs _frame bytes and [height, width, n, "
                             "encoding]")
        h, w, _, encoding = info[:4]
        if not (isinstance(h, int) and isinstance(w, int) and 0 < h <= 8192 and 0 < w <= 8192):
            raise ValueError(f"bad frame size {h!r} x {w!r}")
        if encoding == "rgba":
            if len(data) != h * w * 4:
                raise ValueError(f"an RGBA frame of {w}x{h} needs {h * w * 4} bytes, "
                                 f"got {len(data)}")
            return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4)[..., :3].copy()
        if encoding == "jpeg":
            from PIL import Image

            try:
                with Image.open(io.BytesIO(data)) as img:
                    arr = np.asarray(img.convert("RGB"))
            except OSError as e:
                raise ValueError(f"not a readable JPEG frame: {e}") from None
            if arr.shape != (h, w, 3):
                raise ValueError(f"a JPEG frame of shape {arr.shape}, announced {h}x{w}")
            return arr.copy()
        raise ValueError(f"unknown frame encoding {encoding!r}")
