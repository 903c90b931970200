"""Image segmentation (manual chapter "Segmentation"): region labelling, k-means clustering,
rg-chromaticity colour segmentation."""

from . import clustering, colour, label
from .clustering import *  # noqa: F403
from .colour import *  # noqa: F403
from .label import *  # noqa: F403

__all__ = sorted(clustering.__all__ + colour.__all__ + label.__all__)
