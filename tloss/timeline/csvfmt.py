"""The raw event trace as CSV: one record per row.

Columns: ``tick``, ``t_s`` (seconds, for reading), ``kind``, ``name``, then every data field
name of executive.trace.KINDS (in declaration order, each once); a row fills the fields of its
kind and leaves the others empty.  A string value is written as is unless it would read back as
something else, then (and for every non-string value) it is written as JSON, so ``read``
restores the records exactly (lists come back as tuples).
"""
from __future__ import annotations

import csv
import io
import json

from executive.clock import TICKS_PER_SECOND
from executive.trace import KINDS

FIELD_COLUMNS: list[str] = []
for _k in KINDS.values():
    for _f in _k.fields:
        if _f not in FIELD_COLUMNS:
            FIELD_COLUMNS.append(_f)
COLUMNS = ["tick", "t_s", "kind", "name"] + FIELD_COLUMNS


def _enc(v) -> str:
    if isinstance(v, str):
        try:
            json.loads(v)
        except ValueError:
            return v
        return json.dumps(v)
    if isinstance(v, tuple):
        v = list(v)
    return json.dumps(v, separators=(",", ":"))


def _dec(s: str):
    try:
        v = json.loads(s)
    except ValueError:
        return s
    return _tup(v)


def _tup(v):
    return tuple(_tup(x) for x in v) if isinstance(v, list) else v


def render(records, t_from: int | None = None, t_to: int | None = None) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for tick, kind, name, data in records:
        if (t_from is not None and tick < t_from) or (t_to is not None and tick > t_to):
            continue
        row = {"tick": str(tick), "t_s": repr(tick / TICKS_PER_SECOND), "kind": kind, "name": str(name)}
        k = KINDS.get(kind)
        names = k.fields if k else tuple(f"field{i}" for i in range(len(data)))
        for f, v in zip(names, data):
            row[f] = _enc(v)
        w.writerow([row.get(c, "") for c in COLUMNS])
    return buf.getvalue()


def read(text: str) -> list[tuple]:
    """Records back from `render`'s CSV."""
    rd = csv.DictReader(io.StringIO(text))
    out = []
    for row in rd:
        kind = row["kind"]
        fields = KINDS[kind].fields
        out.append((int(row["tick"]), kind, row["name"], tuple(_dec(row[f]) for f in fields)))
    return out
