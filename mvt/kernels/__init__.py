"""Image kernels and structuring elements (manual chapter "Image kernels and structuring
elements"): kgauss, kdgauss, kdog, klaplace, klog, kcircle."""

from .gaussian import kdgauss, kdog, kgauss, klog
from .shapes import kcircle, klaplace

__all__ = ["kcircle", "kdgauss", "kdog", "kgauss", "klaplace", "klog"]
