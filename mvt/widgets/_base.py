"""What the widgets share: their JS/CSS assets and the translation of matplotlib overlays."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

_HERE = Path(__file__).resolve().parent


def asset(*names: str) -> str:
    """The concatenated text of the widget files ``names`` (JS modules are prefixed by the
    shared image view, ``_view.js``, because anywidget loads one module per widget)."""
    return "\n".join((_HERE / name).read_text(encoding="utf-8") for name in names)


def _hex(colour: Any) -> str | None:
    from matplotlib.colors import to_hex, to_rgba

    try:
        rgba = to_rgba(colour)
    except (ValueError, TypeError):
        return None
    return None if rgba[3] == 0 else to_hex(rgba)


def _coords(values: Any) -> list[float | None]:
    arr = np.asarray(values, dtype=np.float64).ravel()
    return [float(v) if math.isfinite(v) else None for v in arr]


def _line_overlay(x: Any, y: Any, *, color: Any = "b", marker: str | None = None,
                  markersize: float = 6.0, linestyle: str = "-", linewidth: float = 1.5,
                  fill: Any = None) -> dict[str, Any]:
    return {
        "kind": "line",
        "x": _coords(x),
        "y": _coords(y),
        "color": _hex(color) or "#0000ff",
        "marker": marker if marker not in (None, "None", "none", "", " ") else None,
        "markersize": float(markersize),
        "linestyle": linestyle if linestyle not in (None, "None", "none", "", " ") else "None",
        "linewidth": float(linewidth),
        "fill": _hex(fill) if fill is not None else None,
    }


_MARKERS = {"o": "o", ".": ".", ",": ".", "s": "s", "+": "+", "x": "x", "X": "x", "P": "+",
            "^": "^", "v": "^", "<": "^", ">": "^", "d": "d", "D": "d", "*": "+", "h": "o",
            "H": "o", "p": "s", "8": "o"}


def overlays_from_axes(ax: Any) -> list[dict[str, Any]]:
    """The drawable content of matplotlib axes (lines and markers, scatter points, line
    collections, patches, text) as widget overlays, in data (= pixel) coordinates."""
    from matplotlib.collections import LineCollection, PathCollection

    out: list[dict[str, Any]] = []
    for line in ax.lines:
        marker = line.get_marker()
        marker = _MARKERS.get(marker, "o") if isinstance(marker, str) and marker not in (
            "None", "none", "", " ") else None
        out.append(_line_overlay(line.get_xdata(), line.get_ydata(), color=line.get_color(),
                                 marker=marker, markersize=line.get_markersize(),
                                 linestyle=line.get_linestyle(),
                                 linewidth=line.get_linewidth(),
                                 fill=line.get_markerfacecolor() if marker else None))
    for coll in ax.collections:
        if isinstance(coll, LineCollection):
            xs: list[float] = []
            ys: list[float] = []
            for seg in coll.get_segments():
                xs.extend(list(seg[:, 0]) + [math.nan])
                ys.extend(list(seg[:, 1]) + [math.nan])
            colours = coll.get_colors()
            out.append(_line_overlay(xs, ys, color=colours[0] if len(colours) else "b",
                                     linewidth=float(np.ravel(coll.get_linewidths())[0])))
        elif isinstance(coll, PathCollection):
            offsets = np.asarray(coll.get_offsets(), dtype=np.float64)
            if offsets.size == 0:
                continue
            face = coll.get_facecolors()
            edge = coll.get_edgecolors()
            colour = edge[0] if len(edge) else (face[0] if len(face) else "b")
            sizes = coll.get_sizes()
            out.append(_line_overlay(offsets[:, 0], offsets[:, 1], color=colour, marker="o",
                                     markersize=math.sqrt(sizes[0]) if len(sizes) else 6.0,
                                     linestyle="None", fill=face[0] if len(face) else None))
    for patch in ax.patches:
        path = patch.get_path().transformed(patch.get_patch_transform())
        v = path.vertices
        if len(v):
            out.append(_line_overlay(v[:, 0], v[:, 1], color=patch.get_edgecolor(),
                                     linewidth=patch.get_linewidth() or 1.5))
    for text in ax.texts:
        x, y = text.get_position()
        out.append({"kind": "text", "x": float(x), "y": float(y), "text": text.get_text(),
                    "color": _hex(text.get_color()) or "#000000",
                    "size": float(text.get_fontsize())})
    return out


@contextlib.contextmanager
def capture_overlays(shape: tuple[int, ...]) -> Iterator[tuple[Any, list[dict[str, Any]]]]:
    """Run matplotlib drawing code on hidden axes laid out as the image (pixel centres at
    integer coordinates, ``y`` down), and collect what it drew as overlays."""
    import matplotlib.pyplot as plt

    previous = plt.get_fignums()
    current = plt.gcf() if previous else None
    fig = plt.figure()
    ax = fig.add_subplot()
    h, w = shape[:2]
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_aspect("equal")
    found: list[dict[str, Any]] = []
    try:
        yield ax, found
        found.extend(overlays_from_axes(ax))
    finally:
        plt.close(fig)
        if current is not None and plt.fignum_exists(current.number):
            plt.figure(current.number)
