"""Colour space and photometry."""

__all__: list[str] = []
