"""Drawing Hough results with matplotlib: houghshow (the accumulator), houghoverlay (lines).

References
----------
Machine Vision Toolbox Release 2 manual: ihough (houghshow, houghoverlay).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._util import describe, log
from .transform import HoughAccumulator

__all__ = ["houghoverlay", "houghshow"]


def houghshow(H: HoughAccumulator, ax: Any = None) -> Any:
    """Show a Hough accumulator as a grey image, angle across and offset down.

    Parameters
    ----------
    H : HoughAccumulator
        From :func:`ihough` or :func:`ihough_xy`.
    ax : matplotlib Axes, optional
        Where to draw; default the current axes.

    Returns
    -------
    matplotlib.image.AxesImage
        The image, scaled so the largest cell is white, with the horizontal axis in radians
        ("theta (rad)") and the vertical axis in pixels ("intercept").

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from mvt import ihough_xy
    >>> img = houghshow(ihough_xy([[3, 4], [5, 6]], [0, 9], 16))
    >>> img.axes.get_xlabel()
    'theta (rad)'
    >>> plt.close("all")

    References
    ----------
    Machine Vision Toolbox Release 2 manual: ihough (houghshow).
    """
    import matplotlib.pyplot as plt

    if not isinstance(H, HoughAccumulator):
        raise TypeError(f"houghshow: argument 'H' must be a HoughAccumulator, got {describe(H)}")
    ax = plt.gca() if ax is None else ax
    h = np.asarray(H.h, dtype=np.float64)
    top = h.max() if h.size and h.max() > 0 else 1.0
    th, d = H.theta, H.d
    dth = th[1] - th[0] if th.size > 1 else np.pi
    dd = d[1] - d[0] if d.size > 1 else 1.0
    extent = (th[0] - dth / 2, th[-1] + dth / 2, d[-1] + dd / 2, d[0] - dd / 2)
    img = ax.imshow(h / top, cmap="gray", vmin=0, vmax=1, extent=extent, aspect="auto",
                    interpolation="nearest")
    ax.set_xlabel("theta (rad)")
    ax.set_ylabel("intercept")
    return img


def houghoverlay(p: Any, ls: str = "b", ax: Any = None, **kwargs: Any) -> list[Any]:
    """Draw the lines ``d = y cos(theta) + x sin(theta)`` across the current axes.

    Parameters
    ----------
    p : (N, 2) or (N, 3) array_like
        One line per row ``[d, theta]`` (a third column, as returned by :func:`houghpeaks`, is
        ignored); ``d`` in pixels, ``theta`` in radians, ``x`` the column and ``y`` the row.
    ls : str, default 'b'
        A matplotlib format string (colour, line style), as MATLAB's line specification.
    ax : matplotlib Axes, optional
        Where to draw; default the current axes. The axis limits are not changed.
    **kwargs
        Passed to ``Axes.plot`` (``linewidth=2``, ...).

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per row of ``p``. A line mostly horizontal (``|cos theta| > 0.5``) is drawn as
        ``y(x)`` over the x limits, otherwise as ``x(y)`` over the y limits. Each line's
        ``theta`` and ``d`` go to the ``mvt`` logger, as Release 2 printed them.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> _ = plt.imshow(np.zeros((100, 100)), cmap="gray")
    >>> lines = houghoverlay([[30, 0], [60, np.pi / 2]], "g")
    >>> lines[0].get_ydata()[:2], lines[1].get_xdata()[:2]
    (array([30., 30.]), array([60., 60.]))
    >>> plt.close("all")

    References
    ----------
    Machine Vision Toolbox Release 2 manual: ihough (houghoverlay).
    """
    import matplotlib.pyplot as plt

    lines = np.asarray(p, dtype=np.float64) if not isinstance(p, (str, bytes)) else None
    if lines is None or lines.dtype.kind != "f":
        raise TypeError(f"houghoverlay: argument 'p' must be an (N, 2) array of [d, theta], "
                        f"got {describe(p)}")
    if lines.ndim == 1 and lines.size in (2, 3):
        lines = lines[np.newaxis]
    if lines.ndim != 2 or lines.shape[1] not in (2, 3):
        raise ValueError(f"houghoverlay: argument 'p' must be an (N, 2) or (N, 3) array of "
                         f"[d, theta], got {describe(np.asarray(p))}")
    if not isinstance(ls, str):
        raise TypeError(f"houghoverlay: argument 'ls' must be a format string, got {describe(ls)}")
    ax = plt.gca() if ax is None else ax
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    x0, x1 = sorted(xlim)
    y0, y1 = sorted(ylim)
    handles = []
    for d, theta in lines[:, :2]:
        log.info("theta = %f, d = %f", theta, d)
        c, s = np.cos(theta), np.sin(theta)
        if abs(c) > 0.5:
            x = np.arange(x0, x1 + 1.0)
            y = d / c - x * (s / c)
        else:
            y = np.arange(y0, y1 + 1.0)
            x = d / s - y * (c / s)
        handles += ax.plot(x, y, ls, **kwargs)
    ax.set_xlim(xlim)
    ax.set_ylim(ylim)
    return handles
