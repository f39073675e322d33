"""Trace files: the event trace on disk as JSON Lines, for ``tloss check`` and long runs.

Format (version 1)::

    {"lgc_tloss_trace": 1, ...free header fields...}
    [tick, kind, name, [data...]]
    [tick, kind, name, [data...]]
    ...
    {"lgc_tloss_trace_end": N}

The first line is a JSON object with ``"lgc_tloss_trace": 1`` (more keys may describe the run); then
one record per line as a JSON array ``[tick, kind, name, [data...]]`` (tuples inside the data, such as
a restart's groups, become arrays); the last line ``{"lgc_tloss_trace_end": N}`` gives the number of
records and marks the file complete.  A file without it is truncated.

- ``write_trace(records, path, header=None)`` writes a whole trace atomically (a temporary file in
  the same directory, then ``os.replace``): a reader never sees a partial file under ``path``;
- ``TraceSink(path, header=None)`` streams records as they are emitted, for bounded memory:
  ``Trace(detail=True, keep=False, sink=TraceSink(path))``; it writes to ``path + ".part"`` and
  renames on ``close()`` (or leaving a ``with`` block), so only a finished trace bears the name;
- ``load_trace(path)`` reads a file back as a list of ``(tick, kind, name, data_tuple)`` records and
  returns ``(header, records)`` with ``load_trace_with_header``; a missing, truncated or malformed file
  raises ``TraceFileError`` with a one-line message.
"""
from __future__ import annotations

import json
import math
import os
import tempfile

from .trace import KINDS

FORMAT_KEY = "lgc_tloss_trace"
END_KEY = "lgc_tloss_trace_end"
VERSION = 1


class TraceFileError(ValueError):
    """A trace file that cannot be read: missing, truncated or malformed (one-line message)."""


def _jsonable(x):
    if isinstance(x, tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        raise ValueError(f"non-finite number {x!r} in a trace record")
    if isinstance(x, (bool, int, float, str)) or x is None:
        return x
    if isinstance(x, list):
        return [_jsonable(v) for v in x]
    # Fractions and other numbers: as float (display only; the machine's ints stay ints)
    return float(x)


def _line(rec) -> str:
    tick, kind, name, data = rec
    return json.dumps([tick, kind, name, _jsonable(tuple(data))], separators=(",", ":"),
                      allow_nan=False)


def _header(header) -> str:
    h = {FORMAT_KEY: VERSION}
    if header:
        h.update({k: v for k, v in header.items() if k != FORMAT_KEY})
    return json.dumps(h, separators=(",", ":"), sort_keys=True)


def write_trace(records, path, header: dict | None = None) -> None:
    """Write ``records`` to ``path`` atomically (temporary file + ``os.replace``)."""
    path = os.fspath(path)
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".trace-", suffix=".part", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(_header(header) + "\n")
            n = 0
            for r in records:
                fh.write(_line(r) + "\n")
                n += 1
            fh.write(json.dumps({END_KEY: n}) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


class TraceSink:
    """A streaming trace writer usable as ``Trace(sink=TraceSink(path))``: constant memory.

    Records go to ``path + '.part'``; ``close()`` writes the end line and renames the file to
    ``path``.  ``abort()`` (or an exception in a ``with`` block) removes the partial file.
    """

    def __init__(self, path, header: dict | None = None, buffering: int = 1 << 16):
        self.path = os.fspath(path)
        self.part = self.path + ".part"
        self._fh = open(self.part, "w", encoding="utf-8", buffering=buffering)
        self._fh.write(_header(header) + "\n")
        self.count = 0
        self.closed = False

    def __call__(self, rec) -> None:
        self._fh.write(_line(rec) + "\n")
        self.count += 1

    def close(self) -> None:
        if self.closed:
            return
        self._fh.write(json.dumps({END_KEY: self.count}) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()
        os.replace(self.part, self.path)
        self.closed = True

    def abort(self) -> None:
        if self.closed:
            return
        self._fh.close()
        try:
            os.unlink(self.part)
        except FileNotFoundError:
            pass
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, et, ev, tb):
        if et is None:
            self.close()
        else:
            self.abort()
        return False


def _tuplify(x):
    return tuple(_tuplify(v) for v in x) if isinstance(x, list) else x


def load_trace_with_header(path) -> tuple[dict, list]:
    """``(header, records)`` from a trace file; ``TraceFileError`` if it is missing, truncated or malformed."""
    p = os.fspath(path)
    try:
        fh = open(p, "r", encoding="utf-8")
    except OSError as e:
        raise TraceFileError(f"{p}: cannot read trace file: {e.strerror or e}") from None
    records = []
    end = None
    with fh:
        try:
            first = fh.readline()
        except UnicodeDecodeError:
            raise TraceFileError(f"{p}: not a trace file (not UTF-8 text)") from None
        if not first.strip():
            raise TraceFileError(f"{p}: empty file, not an lgc-tloss trace")
        try:
            header = json.loads(first)
        except json.JSONDecodeError:
            raise TraceFileError(f"{p}: line 1: not an lgc-tloss trace header") from None
        if not isinstance(header, dict) or FORMAT_KEY not in header:
            raise TraceFileError(f"{p}: line 1: not an lgc-tloss trace header (no {FORMAT_KEY!r} key)")
        if header[FORMAT_KEY] != VERSION:
            raise TraceFileError(f"{p}: trace format version {header[FORMAT_KEY]!r} is not supported (want {VERSION})")
        prev = None
        lineno = 1
        try:
            for line in fh:
                lineno += 1
                if end is not None:
                    if line.strip():
                        raise TraceFileError(f"{p}: line {lineno}: data after the end line")
                    continue
                if not line.endswith("\n"):
                    raise TraceFileError(f"{p}: line {lineno}: truncated (incomplete last line)")
                try:
                    obj = json.loads(line)
                except json.JSONDecodeError as e:
                    raise TraceFileError(f"{p}: line {lineno}: malformed JSON ({e.msg})") from None
                if isinstance(obj, dict):
                    if END_KEY not in obj:
                        raise TraceFileError(f"{p}: line {lineno}: unexpected object, not a record")
                    end = obj[END_KEY]
                    continue
                if not (isinstance(obj, list) and len(obj) == 4 and isinstance(obj[0], int)
                        and not isinstance(obj[0], bool) and isinstance(obj[1], str)
                        and isinstance(obj[2], str) and isinstance(obj[3], list)):
                    raise TraceFileError(f"{p}: line {lineno}: not a record [tick, kind, name, [data...]]")
                tick, kind, name, data = obj
                k = KINDS.get(kind)
                if k is None:
                    raise TraceFileError(f"{p}: line {lineno}: unknown record kind {kind!r}")
                if len(data) != len(k.fields):
                    raise TraceFileError(f"{p}: line {lineno}: {kind} record has {len(data)} data fields, "
                                         f"want {len(k.fields)}")
                if tick < 0 or (prev is not None and tick < prev):
                    raise TraceFileError(f"{p}: line {lineno}: tick {tick} goes backwards")
                prev = tick
                records.append((tick, kind, name, _tuplify(data)))
        except UnicodeDecodeError:
            raise TraceFileError(f"{p}: line {lineno + 1}: not UTF-8 text") from None
    if end is None:
        raise TraceFileError(f"{p}: truncated trace ({len(records)} records, no end line)")
    if end != len(records):
        raise TraceFileError(f"{p}: end line says {end} records but the file holds {len(records)}")
    return header, records


def load_trace(path) -> list:
    """The records of a trace file as ``(tick, kind, name, data_tuple)``; ``TraceFileError`` if the
    file is missing, truncated or malformed."""
    return load_trace_with_header(path)[1]
