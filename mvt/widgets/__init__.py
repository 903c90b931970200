"""Jupyter widgets behind the interactive display functions."""

__all__: list[str] = []
