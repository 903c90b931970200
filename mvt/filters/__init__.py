"""Image filtering (manual: linear filtering and edge detection): ismooth, ilaplace, isobel,
ipyramid, ishrink, icanny, zcross."""

from .canny import icanny
from .crossings import zcross
from .linear import SobelGradients, ilaplace, ipyramid, ishrink, ismooth, isobel

__all__ = ["SobelGradients", "icanny", "ilaplace", "ipyramid", "ishrink", "ismooth", "isobel",
           "zcross"]
