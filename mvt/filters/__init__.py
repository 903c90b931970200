"""Image filtering: smoothing, gradients, pyramids, Canny, zero crossings."""

__all__: list[str] = []
