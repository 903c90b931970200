"""Monadic operations: gamma, greyscale, histogram normalisation, stretching."""

__all__: list[str] = []
