"""Non-linear neighbourhood operations (manual chapter "Non-linear filtering"): imorph, iopen,
iclose, irank, ivar, iwindow.

All share the structuring element conventions (elements ``> 0`` are active, origin at
``(n // 2, m // 2)``, no reflection) and the edge modes 'border', 'none', 'trim' and 'wrap'
(:mod:`mvt.morphology._window`). The hot loops are the kernels ``mvt._kernels._morph`` (van
Herk/Gil-Werman minimum and window sums) and ``mvt._kernels._rank`` (sliding histogram).
"""

from .morph import iclose, imorph, iopen
from .rank import irank
from .stats import ivar
from .window import iwindow

__all__ = ["iclose", "imorph", "iopen", "irank", "ivar", "iwindow"]
