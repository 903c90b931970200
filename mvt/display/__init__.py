"""Image display and utilities."""

__all__: list[str] = []
