"""Image segmentation: labelling, k-means, rg colour segmentation."""

__all__: list[str] = []
