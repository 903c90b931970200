"""Jupyter widgets behind the interactive display functions (anywidget: ``pip install mvt[lab]``).

- :class:`IDisp` — :func:`mvt.idisp` in Jupyter: readout, zoom, unzoom, line profile, overlays.
- :class:`IRoi` — interactive :func:`mvt.iroi`: a rubber band gives ``(subimage, corners)``.
- :class:`TrainSegWidget` — interactive :func:`mvt.trainseg`: clicks build the rg map live.
- :class:`CameraWidget` — frames from the browser's camera as ``(H, W, 3)`` uint8 arrays.

The JavaScript is plain ES modules shipped beside this file; nothing is built at install time.
"""

from __future__ import annotations

try:
    import anywidget  # noqa: F401
except ImportError as e:  # pragma: no cover - depends on the installation
    raise ImportError("mvt.widgets needs anywidget and ipywidgets: pip install mvt[lab]") from e

from .camera import CameraWidget
from .image import IDisp, IRoi
from .trainseg import TrainSegWidget

__all__ = ["CameraWidget", "IDisp", "IRoi", "TrainSegWidget"]
