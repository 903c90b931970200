"""``gcamera``: a matplotlib view of a virtual camera's image plane that successive calls redraw."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .._util import check_points, describe
from .projection import camera, check_camera_matrix

__all__ = ["CameraView", "gcamera"]


@dataclasses.dataclass(eq=False)
class CameraView:
    """The handle returned by ``gcamera(name, C, dims)``.

    Attributes
    ----------
    name : str
        The view's title.
    C : (3, 4) ndarray
        The camera calibration matrix.
    ax : matplotlib.axes.Axes
        The axes showing the image plane (``v`` increasing downwards).
    points : matplotlib.lines.Line2D
        The marker line that point-mode calls update.
    segments : matplotlib.collections.LineCollection
        The line segments that segment-mode calls update.
    """

    name: str
    C: np.ndarray
    ax: Any
    points: Any
    segments: Any

    @property
    def figure(self) -> Any:
        """The matplotlib figure holding the view."""
        return self.ax.figure


def _create(name: str, C: Any, dims: Any, ax: Any) -> CameraView:
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    C = check_camera_matrix(C, "gcamera")
    d = np.asarray(dims)
    if d.dtype.kind not in "biuf" or d.shape != (4,) or not np.all(np.isfinite(d)):
        raise ValueError(f"gcamera: argument 'dims' must be [umin, umax, vmin, vmax], "
                         f"got {describe(dims)}")
    d = d.astype(np.float64)
    if not (d[0] < d[1] and d[2] < d[3]):
        raise ValueError(f"gcamera: argument 'dims' needs umin < umax and vmin < vmax, got {d}")
    if ax is None:
        fig, ax = plt.subplots(num=None)
        if fig.canvas.manager is not None:
            fig.canvas.manager.set_window_title(name)
    ax.set_title(name)
    ax.set_xlim(d[0], d[1])
    ax.set_ylim(d[3], d[2])  # v increases downwards, as an image
    ax.set_aspect("equal")
    ax.grid(True)
    ax.set_xlabel("u (pixels)")
    ax.set_ylabel("v (pixels)")
    (points,) = ax.plot([], [], "o", color="C0")
    segments = LineCollection([], colors="C0")
    ax.add_collection(segments)
    return CameraView(name, C, ax, points, segments)


def gcamera(h: str | CameraView, p: Any, *args: Any, ax: Any = None) -> Any:
    """Graphical camera: display points or line segments on a virtual camera's image plane.

    Two call forms, as in the manual:

    ``h = gcamera(name, C, dims)`` creates the view: a new figure (or the axes ``ax``) titled
    ``name``, showing image-plane coordinates ``dims = [umin, umax, vmin, vmax]`` (pixels) with
    ``v`` downwards, for the camera matrix ``C``. It returns a :class:`CameraView`.

    ``uv = gcamera(h, p, Tobj=None, Tcam=None)`` images the points ``p`` (N×3) or the segments
    ``p`` (N×6, rows ``[x1 y1 z1 x2 y2 z2]``) with :func:`camera` and redraws the view, replacing
    what the previous call drew, so successive calls animate (the figure is redrawn with
    ``draw_idle``; in a notebook use an interactive backend, or call it from a
    ``matplotlib.animation.FuncAnimation`` update function).

    Parameters
    ----------
    h : str or CameraView
        The view's name (create) or the handle of an existing view (draw).
    p : (3, 4) array_like or (N, 3) or (N, 6) array_like
        ``C`` when creating; the points or segments when drawing.
    *args
        Creating: ``dims``. Drawing: optional ``Tobj`` and ``Tcam`` (4×4), as for :func:`camera`.
    ax : matplotlib.axes.Axes, optional
        Creating only: draw into these axes instead of a new figure.

    Returns
    -------
    CameraView, or uv : (N, 2) or (N, 4) ndarray of float64
        The handle (create); the image-plane points, or ``[u1 v1 u2 v2]`` per segment (draw).

    Raises
    ------
    ValueError
        If ``dims`` is not 4 increasing limits, or ``p`` has neither 3 nor 6 columns.

    References
    ----------
    Machine Vision Toolbox Release 2 manual, ``gcamera``.

    Examples
    --------
    >>> h = gcamera("Pulnix", camcalp(pulnix()), [0, 511, 0, 511])
    >>> uv = gcamera(h, [[0, 0, 0], [0.5, 0.5, 0]], transl(0, 0, 5))
    >>> uv.round(2)
    array([[274.  , 210.  ],
           [335.87, 304.14]])
    >>> h.points.get_xydata().round(2).tolist()
    [[274.0, 210.0], [335.87, 304.14]]
    """
    if isinstance(h, str):
        if len(args) != 1:
            raise TypeError("gcamera: creating a view takes (name, C, dims)")
        return _create(h, p, args[0], ax)
    if not isinstance(h, CameraView):
        raise TypeError(f"gcamera: argument 'h' must be a view name or the CameraView returned by "
                        f"gcamera(name, C, dims), got {describe(h)}")
    if ax is not None:
        raise TypeError("gcamera: 'ax' is only used when creating a view")
    if len(args) > 2:
        raise TypeError("gcamera: drawing takes (h, p, Tobj=None, Tcam=None)")
    pts = check_points(p, "gcamera", "p", ncols=(3, 6))
    Tobj = args[0] if len(args) > 0 else None
    Tcam = args[1] if len(args) > 1 else None
    if pts.shape[1] == 3:
        uv = camera(h.C, pts, Tobj, Tcam)
        h.points.set_data(uv[:, 0], uv[:, 1])
        h.segments.set_segments([])
    else:
        n = pts.shape[0]
        both = camera(h.C, np.vstack([pts[:, :3], pts[:, 3:]]), Tobj, Tcam)
        uv = np.hstack([both[:n], both[n:]])
        h.segments.set_segments([[(a, b), (c, d)] for a, b, c, d in uv])
        h.points.set_data([], [])
    h.figure.canvas.draw_idle()
    return uv
