"""Image plane points and motion: homographies, the fundamental matrix, epipolar geometry."""

__all__: list[str] = []
