"""markfeatures: mark point features on the current matplotlib axes.

References
----------
Machine Vision Toolbox Release 2 manual: markfeatures.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import check_int, check_points, describe

__all__ = ["markfeatures"]


def markfeatures(xy: Any, N: int = 0, marker: str = "sb", label: Any = None,
                 ax: Any = None) -> list[Any]:
    """Mark features at their ``(x, y)`` positions on the current axes.

    Parameters
    ----------
    xy : (n, 2) array_like or a collection with ``x`` and ``y`` fields
        Points ``[x, y]`` (column, row; 0-based), or features such as the corners of
        :func:`iharris` (anything with ``.x`` and ``.y`` arrays).
    N : int, default 0
        Mark only the first ``N`` features; 0 marks them all.
    marker : str, default 'sb'
        A matplotlib format string (marker and colour, as MATLAB's line specification:
        ``'wd'`` white diamonds, ``'b*'`` blue stars).
    label : (fontsize, colour), optional
        Also number each feature with its index (0-based, as ``F[i]``), drawn 6 pixels right
        of and 1 pixel below it.
    ax : matplotlib Axes, optional
        Where to draw; default the current axes. The axis limits are kept.

    Returns
    -------
    list of matplotlib artists
        The marker line first, then the text labels.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> _ = plt.imshow(np.zeros((50, 50)), cmap="gray")
    >>> artists = markfeatures([[10, 20], [30, 40]], 0, "wd", (10, "w"))
    >>> artists[0].get_xdata().tolist(), artists[2].get_text()
    ([10.0, 30.0], '1')
    >>> plt.close("all")

    References
    ----------
    Machine Vision Toolbox Release 2 manual: markfeatures.
    """
    import matplotlib.pyplot as plt

    if hasattr(xy, "x") and hasattr(xy, "y") and not isinstance(xy, np.ndarray):
        pts = check_points(np.column_stack([np.asarray(xy.x, dtype=np.float64).ravel(),
                                            np.asarray(xy.y, dtype=np.float64).ravel()]),
                           "markfeatures", "xy")
    else:
        pts = check_points(xy, "markfeatures", "xy", ncols=2)
    N = check_int(N, "markfeatures", "N", min=0)
    if not isinstance(marker, str):
        raise TypeError(f"markfeatures: argument 'marker' must be a format string, "
                        f"got {describe(marker)}")
    if N > 0:
        pts = pts[:N]
    fontsize = colour = None
    if label is not None:
        if isinstance(label, (str, bytes)) or not hasattr(label, "__len__") or len(label) != 2:
            raise TypeError("markfeatures: argument 'label' must be (fontsize, colour), "
                            f"got {describe(label)}")
        fontsize, colour = label
    ax = plt.gca() if ax is None else ax
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    had_data = ax.has_data()
    artists: list[Any] = list(ax.plot(pts[:, 0], pts[:, 1], marker, linestyle="none"))
    if label is not None:
        for i, (x, y) in enumerate(pts):
            artists.append(ax.text(x + 6, y + 1, str(i), fontsize=fontsize, color=colour))
    if had_data:
        ax.set_xlim(xlim)
        ax.set_ylim(ylim)
    return artists
