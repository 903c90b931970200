"""Struct arrays (blobs, corners): a sequence of records, and every field over the whole sequence.

MATLAB's ``F(2).area`` is ``F[1].area`` here and ``[F.area]`` is ``F.area`` (an array). Indexing
with a slice, a boolean mask or an index array gives a smaller collection of the same kind. In a
notebook a collection shows as a table.
"""

from __future__ import annotations

import html
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["Record", "RecordArray"]


def _scalar(v: Any) -> Any:
    return v.item() if isinstance(v, np.generic) else v


class Record:
    """One element of a :class:`RecordArray`: its fields read as attributes (``blob.area``)."""

    __slots__ = ("_owner", "_index")

    def __init__(self, owner: RecordArray, index: int):
        self._owner = owner
        self._index = index

    def __getattr__(self, name: str) -> Any:
        fields = object.__getattribute__(self, "_owner")._fields
        if name not in fields:
            raise AttributeError(f"{type(self._owner).__name__} record has no field {name!r}")
        return _scalar(fields[name][self._index])

    def __dir__(self) -> list[str]:
        return list(self._owner._fields)

    def _asdict(self) -> dict[str, Any]:
        return {k: _scalar(v[self._index]) for k, v in self._owner._fields.items()}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Record):
            return NotImplemented
        a, b = self._asdict(), other._asdict()
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        body = ", ".join(f"{k}={_fmt(v)}" for k, v in self._asdict().items())
        return f"{self._owner._record_name}({body})"


def _same(a: Any, b: Any) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    nan_ok = a.dtype.kind in "fc" and b.dtype.kind in "fc"  # a NaN field (shape) equals itself
    return bool(np.array_equal(a, b, equal_nan=nan_ok))


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, np.ndarray):
        return np.array2string(v, precision=4, separator=", ")
    return repr(v)


class RecordArray(Sequence):
    """A collection of records sharing the same fields, stored column-wise.

    Parameters
    ----------
    fields : mapping of str to array_like
        The columns, each with the same length along its first axis (a field may have more axes,
        e.g. a 3-vector per record).
    record_name : str
        What one record is called in its ``repr`` (``"Blob"``, ``"Corner"``).

    Examples
    --------
    >>> r = RecordArray({"x": [1.0, 2.0], "area": [3, 4]}, record_name="Blob")
    >>> r[1].area
    4
    >>> r.x
    array([1., 2.])
    """

    _record_name = "Record"

    def __init__(self, fields: Mapping[str, Any], record_name: str | None = None):
        cols = {k: np.asarray(v) for k, v in fields.items()}
        lengths = {v.shape[0] if v.ndim else 1 for v in cols.values()}
        if len(lengths) > 1:
            raise ValueError(f"RecordArray: fields have different lengths {sorted(lengths)}")
        for k, v in cols.items():
            if v.ndim == 0:
                cols[k] = v.reshape(1)
            v.flags.writeable = False  # records are results, not state to edit in place
        object.__setattr__(self, "_fields", cols)
        object.__setattr__(self, "_n", lengths.pop() if lengths else 0)
        if record_name is not None:
            object.__setattr__(self, "_record_name", record_name)

    @property
    def fields(self) -> tuple[str, ...]:
        """The field names, in order."""
        return tuple(self._fields)

    def __len__(self) -> int:
        return self._n

    def __getattr__(self, name: str) -> np.ndarray:
        fields = object.__getattribute__(self, "_fields")
        try:
            return fields[name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no field {name!r}") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self._fields))

    def __getitem__(self, index: Any) -> Any:
        if isinstance(index, (int, np.integer)):
            i = int(index)
            if not -self._n <= i < self._n:
                raise IndexError(f"{type(self).__name__} index {i} out of range for {self._n}")
            return Record(self, i % self._n)
        if isinstance(index, str):
            return self._fields[index]
        sel = {k: v[index] for k, v in self._fields.items()}
        new = object.__new__(type(self))
        RecordArray.__init__(new, sel, self._record_name)
        return new

    def __iter__(self) -> Iterator[Record]:
        return (Record(self, i) for i in range(self._n))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RecordArray):
            return NotImplemented
        return self.fields == other.fields and all(
            _same(self._fields[k], other._fields[k]) for k in self.fields
        )

    __hash__ = None  # type: ignore[assignment]

    def _table(self, limit: int = 50) -> tuple[list[str], list[list[str]]]:
        scalar_fields = [k for k, v in self._fields.items() if v.ndim == 1]
        rows = [
            [_fmt(_scalar(self._fields[k][i])) for k in scalar_fields]
            for i in range(min(self._n, limit))
        ]
        return scalar_fields, rows

    def __repr__(self) -> str:
        head, rows = self._table(limit=20)
        widths = [max([len(h)] + [len(r[j]) for r in rows]) for j, h in enumerate(head)]
        lines = [f"{type(self).__name__} of {self._n} {self._record_name.lower()}(s)"]
        lines.append("  ".join(h.rjust(w) for h, w in zip(head, widths, strict=True)))
        lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
        if self._n > len(rows):
            lines.append(f"... {self._n - len(rows)} more")
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        head, rows = self._table()
        th = "".join(f"<th>{html.escape(h)}</th>" for h in head)
        trs = "".join(
            "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rows
        )
        more = f"<p>... {self._n - len(rows)} more</p>" if self._n > len(rows) else ""
        title = f"<p>{type(self).__name__} of {self._n} {self._record_name.lower()}(s)</p>"
        return f"{title}<table><thead><tr>{th}</tr></thead><tbody>{trs}</tbody></table>{more}"
