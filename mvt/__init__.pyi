"""Type stub for mvt's lazily loaded top-level names (kept in step with mvt/__init__.py)."""

from .camera import (
    CameraParams as CameraParams,
    camcald as camcald,
    camcalp as camcalp,
    camcalp_c as camcalp_c,
    camcalt as camcalt,
    camera as camera,
    gcamera as gcamera,
    invcamcal as invcamcal,
    pulnix as pulnix,
    transl as transl,
    trotx as trotx,
    troty as troty,
    trotz as trotz,
    visjac_p as visjac_p,
)
from .colour import (
    blackbody as blackbody,
    ccdresponse as ccdresponse,
    ccxyz as ccxyz,
    cmfxyz as cmfxyz,
    rgb2xyz as rgb2xyz,
    rluminos as rluminos,
    solar as solar,
)
from .display import (
    idisp as idisp,
    idisp2 as idisp2,
    iroi as iroi,
    xv as xv,
)
from .features import (
    HarrisParams as HarrisParams,
    iblobs as iblobs,
    iharris as iharris,
    ihist as ihist,
    imoments as imoments,
    markfeatures as markfeatures,
    max2d as max2d,
    mpq as mpq,
    npq as npq,
    upq as upq,
)
from .filters import (
    icanny as icanny,
    ilaplace as ilaplace,
    ipyramid as ipyramid,
    ishrink as ishrink,
    ismooth as ismooth,
    isobel as isobel,
    zcross as zcross,
)
from .hough import (
    HoughParams as HoughParams,
    houghoverlay as houghoverlay,
    houghpeaks as houghpeaks,
    houghshow as houghshow,
    ihough as ihough,
    ihough_xy as ihough_xy,
)
from .io import (
    FormatError as FormatError,
    firewire as firewire,
    loadinr as loadinr,
    loadpgm as loadpgm,
    loadppm as loadppm,
    pnmfilt as pnmfilt,
    saveinr as saveinr,
    savepnm as savepnm,
    webcam as webcam,
    yuv2rgb as yuv2rgb,
    yuv2rgb2 as yuv2rgb2,
    yuvopen as yuvopen,
    yuvread as yuvread,
    yuvwrite as yuvwrite,
)
from .kernels import (
    kcircle as kcircle,
    kdgauss as kdgauss,
    kdog as kdog,
    kgauss as kgauss,
    klaplace as klaplace,
    klog as klog,
)
from .matching import (
    imatch as imatch,
    isimilarity as isimilarity,
    subpixel as subpixel,
    zncc as zncc,
)
from .monadic import (
    igamma as igamma,
    imono as imono,
    inormhist as inormhist,
    istretch as istretch,
)
from .morphology import (
    iclose as iclose,
    imorph as imorph,
    iopen as iopen,
    irank as irank,
    ivar as ivar,
    iwindow as iwindow,
)
from .multiview import (
    epidist as epidist,
    epiline as epiline,
    fmatrix as fmatrix,
    frefine as frefine,
    homography as homography,
    homtrans as homtrans,
    invhomog as invhomog,
)
from .patterns import (
    mkcube as mkcube,
    mkcube2 as mkcube2,
    testpattern as testpattern,
)
from .segmentation import (
    colordistance as colordistance,
    colorseg as colorseg,
    ilabel as ilabel,
    kmeans as kmeans,
    trainseg as trainseg,
)

from . import camera, colour, display, features, filters, hough, io, kernels, matching, monadic, morphology, multiview, patterns, segmentation, widgets

__version__: str
BACKEND: str
__all__: list[str]
