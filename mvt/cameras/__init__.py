"""Camera modelling and calibration (manual chapter "Camera modeling and calibration"), and the
homogeneous transforms its examples use."""

from .transforms import transl, trotx, troty, trotz

__all__ = ["transl", "trotx", "troty", "trotz"]
