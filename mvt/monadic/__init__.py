"""Monadic operations (manual: monadic operations): igamma, imono, inormhist, istretch."""

from .ops import igamma, imono, inormhist, istretch

__all__ = ["igamma", "imono", "inormhist", "istretch"]
