"""Image plane points and motion: homographies, the fundamental matrix, epipolar geometry."""

from .fundamental import epidist, epiline, fmatrix, frefine
from .homography import RansacResult, homography, homtrans, invhomog

__all__ = ["RansacResult", "epidist", "epiline", "fmatrix", "frefine", "homography", "homtrans",
           "invhomog"]
