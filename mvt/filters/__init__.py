"""Image filtering (manual: linear filtering and edge detection): ismooth, ilaplace, isobel,
ipyramid, ishrink, icanny, zcross."""

from .linear import SobelGradients, ilaplace, ipyramid, ishrink, ismooth, isobel

__all__ = ["SobelGradients", "ilaplace", "ipyramid", "ishrink", "ismooth", "isobel"]
