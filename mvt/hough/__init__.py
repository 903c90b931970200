"""The Hough transform for lines."""

__all__: list[str] = []
