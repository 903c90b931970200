"""Image feature extraction: blobs, moments, histograms, Harris corners, peaks."""

__all__: list[str] = []
