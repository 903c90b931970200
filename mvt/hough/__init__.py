"""The Hough transform for lines: ihough, ihough_xy, houghpeaks, houghshow, houghoverlay."""

from . import peaks, show, transform
from .peaks import *  # noqa: F403
from .show import *  # noqa: F403
from .transform import *  # noqa: F403

__all__ = sorted(peaks.__all__ + show.__all__ + transform.__all__)
