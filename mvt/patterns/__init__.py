"""Test patterns and synthetic objects."""

__all__: list[str] = []
