"""Test patterns and synthetic objects (manual chapter "Test patterns"): testpattern, mkcube,
mkcube2."""

from .cube import mkcube, mkcube2
from .testpattern import testpattern

__all__ = ["mkcube", "mkcube2", "testpattern"]
