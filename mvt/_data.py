"""Where mvt's data files (tables, images) are: ``mvt/data`` in an installed wheel, the
repository's ``data/`` folder in a source tree or an editable install."""

from __future__ import annotations

from pathlib import Path

__all__ = ["data_path"]

_HERE = Path(__file__).resolve().parent


def data_path(name: str) -> Path:
    """The path of the data file ``name`` (e.g. ``"camera.pgm"``).

    Raises
    ------
    FileNotFoundError
        If no such file is shipped.
    """
    for base in (_HERE / "data", _HERE.parent / "data"):
        path = base / name
        if path.is_file():
            return path
    raise FileNotFoundError(f"data_path: mvt ships no data file named {name!r}")
