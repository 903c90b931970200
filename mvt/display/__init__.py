"""Image display and utilities (manual chapter "Image utilities"): idisp, idisp2, iroi, xv."""

from . import roi, show, viewer
from .roi import *  # noqa: F403
from .show import *  # noqa: F403
from .viewer import *  # noqa: F403

__all__ = sorted(roi.__all__ + show.__all__ + viewer.__all__)
