"""firewire: grab frames from a camera (V4L2, IIDC/DCAM, or a video file) through OpenCV.

Release 2 drove IEEE 1394 (FireWire) IIDC cameras through libdc1394 on Linux. Today the same
cameras, and USB (UVC) cameras, are reached through the operating system's video interface,
which OpenCV's ``VideoCapture`` wraps (V4L2 on Linux, AVFoundation, Media Foundation). OpenCV is
an optional dependency: ``pip install mvt[camera]``.

References
----------
Machine Vision Toolbox Release 2 manual: firewire.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any, NamedTuple

import numpy as np

from .._util import check_choice, check_real, describe, log

__all__ = ["Camera", "YUVImage", "firewire"]

_RATES = (60.0, 30.0, 15.0, 7.5, 3.75, 1.875)  # the DC1394 frame rates of the manual


class YUVImage(NamedTuple):
    """A ``'yuv'`` frame: ``y`` (H, W) and ``u`` = Cb, ``v`` = Cr (H, W/2), 4:2:2 as IIDC
    cameras deliver it, uint8 at BT.601 studio levels."""

    y: np.ndarray
    u: np.ndarray
    v: np.ndarray


def _cv2():
    try:
        import cv2
    except ImportError:
        raise ImportError("firewire needs OpenCV, which is not installed: "
                          "pip install 'mvt[camera]' (or opencv-python-headless)") from None
    return cv2


def _rate(framerate: Any) -> float:
    rate = check_real(framerate, "firewire", "framerate", positive=True)
    for r in _RATES:
        if r <= rate:
            return r
    raise ValueError(f"firewire: argument 'framerate' must be at least {_RATES[-1]} (the lowest "
                     f"standard rate), got {framerate!r}")


class Camera:
    """An open camera, returned by :func:`firewire`; ``firewire(cam)`` or ``cam.read()`` grabs
    the next frame.

    It is a context manager (releasing the device) and an iterator of frames.

    Attributes
    ----------
    device : int or str
        What was opened.
    color : str
        ``'mono'``, ``'rgb'`` or ``'yuv'``.
    framerate : float
        The standard rate chosen (the largest of 60, 30, 15, 7.5, 3.75, 1.875 that is at most
        the request); the device may not support it, see ``actual_framerate``.
    actual_framerate : float
        The rate the device reports after the request (0 when it does not say).
    width, height : int
        The frame size the device reports.
    frame : int
        How many frames have been grabbed.
    """

    def __init__(self, device: int | str, color: str, framerate: float):
        cv2 = _cv2()
        self.device = device
        self.color = color
        self.framerate = framerate
        self.frame = 0
        self.closed = False
        logging = getattr(cv2, "utils", None) and getattr(cv2.utils, "logging", None)
        level = logging.getLogLevel() if logging else None
        if logging:  # OpenCV's own warnings would print; the error below says it instead
            logging.setLogLevel(logging.LOG_LEVEL_SILENT)
        try:
            self._cap = cv2.VideoCapture(device)
        finally:
            if logging:
                logging.setLogLevel(level)
        if not self._cap.isOpened():
            self._cap.release()
            what = f"/dev/video{device}" if isinstance(device, int) else repr(device)
            raise OSError(f"firewire: cannot open the camera {what}: no such device, or it is "
                          "busy or not readable (OpenCV's VideoCapture failed)")
        self._cap.set(cv2.CAP_PROP_FPS, framerate)
        self.actual_framerate = float(self._cap.get(cv2.CAP_PROP_FPS))
        self.width = int(self._cap.get(cv2.CAP_PROP_FRAME_WIDTH))
        self.height = int(self._cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
        log.info("firewire: opened %r, %dx%d, %s, %g fps requested, %g reported", device,
                 self.width, self.height, color, framerate, self.actual_framerate)

    def __repr__(self) -> str:
        state = "closed" if self.closed else f"{self.frame} frames grabbed"
        return (f"<Camera {self.device!r} {self.width}x{self.height} {self.color} "
                f"{self.framerate:g} fps ({state})>")

    def read(self) -> np.ndarray | YUVImage | None:
        """Grab the next frame (see :func:`firewire`); ``None`` when the source has no more."""
        if self.closed:
            raise ValueError(f"firewire: the camera {self.device!r} is closed")
        cv2 = _cv2()
        ok, bgr = self._cap.read()
        if not ok or bgr is None:
            return None
        self.frame += 1
        if bgr.ndim == 2:
            bgr = cv2.cvtColor(bgr, cv2.COLOR_GRAY2BGR)
        if self.color == "mono":
            return cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
        rgb = np.ascontiguousarray(bgr[..., ::-1])
        if self.color == "rgb":
            return rgb
        from .yuv import _rgb2yuv

        y, u, v = _rgb2yuv(rgb, (1, 2))
        return YUVImage(y, u, v)

    def close(self) -> None:
        """Release the device."""
        if not self.closed:
            self._cap.release()
        self.closed = True

    def __enter__(self) -> Camera:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __iter__(self) -> Iterator[np.ndarray | YUVImage]:
        return self

    def __next__(self) -> np.ndarray | YUVImage:
        im = self.read()
        if im is None:
            raise StopIteration
        return im


def firewire(device: int | str | os.PathLike | Camera, color: str = "rgb",
             framerate: float = 30) -> Camera | np.ndarray | YUVImage | None:
    """Open a camera, or grab the next frame from an open one.

    ``firewire(device, color, framerate)`` opens the camera and returns a :class:`Camera`
    handle; ``firewire(cam)`` returns the camera's next frame.

    Parameters
    ----------
    device : int, str, path or Camera
        A camera index (0 is ``/dev/video0`` on Linux), a device path, a video file or stream
        URL that OpenCV can read (useful for testing), or an open :class:`Camera`.
    color : {'rgb', 'mono', 'yuv'}, default 'rgb'
        What each frame is: ``'mono'`` an ``(H, W)`` uint8 image, ``'rgb'`` ``(H, W, 3)`` uint8,
        ``'yuv'`` a :class:`YUVImage` record with ``y`` (H, W) and ``u``, ``v`` (H, W/2)
        (4:2:2, BT.601 studio levels).
    framerate : float, default 30
        Requested rate in frames per second; the largest of the standard rates 60, 30, 15, 7.5,
        3.75, 1.875 that is at most the request is asked of the device.

    Returns
    -------
    Camera, or the frame (ndarray or YUVImage), or None
        A frame is ``None`` when the source has no more (the end of a video file, a camera
        that stopped).

    Raises
    ------
    ImportError
        If OpenCV is not installed (``pip install 'mvt[camera]'``).
    OSError
        If the device cannot be opened.
    ValueError
        For an unknown ``color`` or a ``framerate`` below 1.875.

    Notes
    -----
    Release 2 supported only FireWire IIDC cameras in 640x480 VGA mode through libdc1394 on
    Linux; any camera OpenCV can open, at its own size, is accepted here. Frames come back as
    uint8 rather than double.

    References
    ----------
    Machine Vision Toolbox Release 2 manual: firewire.

    Examples
    --------
    A camera (not run here)::

        cam = mvt.firewire(0, "rgb", 30)
        im = mvt.firewire(cam)            # (480, 640, 3) uint8
        cam.close()

    >>> import mvt
    >>> mvt.firewire(0, color="bgr")
    Traceback (most recent call last):
    ...
    ValueError: firewire: argument 'color' must be one of 'mono', 'rgb', 'yuv', got 'bgr'
    """
    if isinstance(device, Camera):
        return device.read()
    color = check_choice(color, ("mono", "rgb", "yuv"), "firewire", "color")
    rate = _rate(framerate)
    if isinstance(device, (bool, np.bool_)):
        raise TypeError(f"firewire: argument 'device' must be a camera index, a device or file "
                        f"name, or a Camera, got {describe(device)}")
    if isinstance(device, (int, np.integer)):
        device = int(device)
        if device < 0:
            raise ValueError(f"firewire: argument 'device' must be a camera index >= 0, "
                             f"got {device}")
    elif isinstance(device, (str, os.PathLike)):
        device = os.fspath(device)
    else:
        raise TypeError(f"firewire: argument 'device' must be a camera index, a device or file "
                        f"name, or a Camera, got {describe(device)}")
    return Camera(device, color, rate)
