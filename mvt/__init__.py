"""mvt: the Machine Vision Toolbox for Python.

A port of Peter Corke's *Machine Vision Toolbox, Release 2 for MATLAB*. Every function of the
manual is available at top level under its own name (``mvt.iblobs``, ``mvt.ihough``, ...) and works
on plain NumPy arrays. The rules every function follows (0-based coordinates, dtypes, named-tuple
outputs, errors) are in ``CONVENTIONS.md`` of the project.

``import mvt`` is cheap: each chapter's subpackage is imported on first use of one of its names.
``mvt.BACKEND`` says whether the compiled (``"pythran"``) or plain Python (``"python"``) kernels
are in use, ``mvt.SIMD`` which compiled build (``"avx512"``, ``"avx2"`` or ``"baseline"``;
``"none"``). ``mvt.set_num_threads(n)`` sets how many threads a kernel may use for one image
(``mvt.get_num_threads()``; default ``MVT_NUM_THREADS`` or the processors available).
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# name -> subpackage that defines it (the manual's chapters, CONVENTIONS section 2). The camera
# chapter is `cameras`, not `camera`: `mvt.camera` is the manual's function camera().
_SUBPACKAGE_OF: dict[str, str] = {}
for _pkg, _names in {
    "cameras": "pulnix CameraParams camcalp camcalp_c camera gcamera camcald camcalt invcamcal "
              "visjac_p transl trotx troty trotz",
    "multiview": "homography homtrans invhomog fmatrix frefine epidist epiline",
    "kernels": "kgauss kdgauss kdog klaplace klog kcircle",
    "filters": "ismooth ilaplace isobel ipyramid ishrink icanny zcross",
    "monadic": "igamma imono inormhist istretch",
    "morphology": "imorph iopen iclose irank ivar iwindow",
    "segmentation": "ilabel kmeans colorseg colordistance trainseg",
    "features": "iblobs imoments mpq upq npq ihist iharris HarrisParams max2d markfeatures",
    "hough": "ihough ihough_xy houghpeaks houghshow houghoverlay HoughParams",
    "matching": "zncc isimilarity imatch subpixel",
    "colour": "blackbody ccdresponse ccxyz cmfxyz rgb2xyz rluminos solar",
    "io": "FormatError loadpgm loadppm savepnm loadinr saveinr yuvopen yuvread yuvwrite yuv2rgb "
          "yuv2rgb2 webcam firewire pnmfilt",
    "patterns": "testpattern mkcube mkcube2",
    "display": "idisp idisp2 iroi xv",
}.items():
    for _name in _names.split():
        _SUBPACKAGE_OF[_name] = _pkg
del _pkg, _names, _name

_SUBPACKAGES = sorted(set(_SUBPACKAGE_OF.values()) | {"data", "validation", "widgets"})
_PRIVATE_MODULES = {"_kernels", "_records", "_util"}

# not functions of the manual: how the kernels run (mvt._kernels)
_FROM_KERNELS = ("BACKEND", "SIMD", "get_num_threads", "set_num_threads")

__all__ = sorted(_SUBPACKAGE_OF) + list(_FROM_KERNELS)


def __getattr__(name: str) -> Any:
    if name in _FROM_KERNELS:
        from . import _kernels

        return getattr(_kernels, name)
    if name in _SUBPACKAGES or name in _PRIVATE_MODULES:
        return importlib.import_module(f"{__name__}.{name}")
    try:
        pkg = _SUBPACKAGE_OF[name]
    except KeyError:
        raise AttributeError(f"module 'mvt' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"{__name__}.{pkg}"), name)
    globals()[name] = value  # later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | set(_SUBPACKAGES))
