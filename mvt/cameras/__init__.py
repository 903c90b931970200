"""Camera modelling and calibration (manual chapter "Camera modeling and calibration"), and the
homogeneous transforms its examples use."""

from .calibration import camcald, camcalt, invcamcal
from .gcamera import CameraView, gcamera
from .params import CameraParams, pulnix
from .projection import camcalp, camcalp_c, camera, visjac_p
from .transforms import transl, trotx, troty, trotz

__all__ = ["CameraParams", "CameraView", "camcald", "camcalp", "camcalp_c", "camcalt", "camera",
           "gcamera", "invcamcal", "pulnix", "transl", "trotx", "troty", "trotz", "visjac_p"]
