"""Image feature extraction (manual chapter "Image feature extraction"): blobs, moments,
histograms, Harris corners, peaks, feature marking."""

from . import blobs, harris, histogram, marks, moments, peaks
from .blobs import *  # noqa: F403
from .harris import *  # noqa: F403
from .histogram import *  # noqa: F403
from .marks import *  # noqa: F403
from .moments import *  # noqa: F403
from .peaks import *  # noqa: F403

__all__ = sorted(blobs.__all__ + harris.__all__ + histogram.__all__ + marks.__all__
                 + moments.__all__ + peaks.__all__)
