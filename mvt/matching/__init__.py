"""Feature tracking and matching: ZNCC, template search, subpixel peaks."""

from . import similarity, subpix
from .similarity import *  # noqa: F403
from .subpix import *  # noqa: F403

__all__ = sorted(similarity.__all__ + subpix.__all__)
