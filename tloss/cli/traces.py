"""Trace files on the command line: writing them (``run --trace``), reading them (``--input``, ``-`` is stdin)."""
from __future__ import annotations

import os
import sys

from ..errors import InputError
from .common import _write_output

__all__ = ['trace_text', 'write_trace_file', 'read_trace_file']


def trace_text(records, path: str, meta: dict) -> str:
    """The trace written by `tloss run --trace FILE`, in the format of its extension: .csv, .json
    (perfetto), .vcd, .html, .txt, else JSON lines of records [tick, kind, name, [data...]]."""
    from .. import timeline

    ext = os.path.splitext(path)[1].lower()
    fmt = timeline.EXTENSIONS.get(ext)
    if fmt:
        return timeline.render(fmt, records, meta=meta)
    return None  # the trace-file format (executive.tracefile), written by write_trace_file


def write_trace_file(records, path: str, meta: dict) -> None:
    text = trace_text(records, path, meta)
    if text is not None:
        _write_output(path, text)
        return
    from executive.tracefile import write_trace

    try:
        write_trace(records, path, header=meta)
    except OSError as e:
        raise InputError(f"cannot write {path}: {e.strerror or e}") from None


def read_trace_file(path: str) -> list:
    """Records from a trace file: .csv (tloss timeline --format csv) or a trace file
    (executive.tracefile JSON lines)."""
    from ..timeline import csvfmt

    if path == "-":
        return _records_from_stdin()
    if path.lower().endswith(".csv"):
        try:
            with open(path, encoding="utf-8", newline="") as f:
                return csvfmt.read(f.read())
        except OSError as e:
            raise InputError(f"cannot read {path}: {e.strerror or e}") from None
        except (KeyError, ValueError, TypeError) as e:
            raise InputError(f"{path}: not a trace CSV ({e})") from None
    from executive.tracefile import TraceFileError, load_trace

    try:
        return load_trace(path)
    except TraceFileError as e:
        raise InputError(str(e)) from None


def _recorded_tloss(path: str):
    """The stolen-time model a trace file's header recorded (None for a CSV, stdin or an old header):
    with it a timeline draws discrete bursts as bursts, without it as their mean fraction."""
    if path == "-" or path.lower().endswith(".csv"):
        return None
    from executive.tracefile import TraceFileError, load_trace_with_header

    try:
        header = load_trace_with_header(path)[0]
    except TraceFileError as e:
        raise InputError(str(e)) from None
    return (header.get("checker") or {}).get("tloss")


def _records_from_stdin() -> list:
    """Records of a trace file (or a trace CSV) read from stdin (`--input -`)."""
    import tempfile

    from executive.tracefile import TraceFileError, load_trace

    from ..timeline import csvfmt

    data = sys.stdin.read()
    if data.startswith("tick,") or data.startswith("\ufefftick,"):
        try:
            return csvfmt.read(data)
        except (KeyError, ValueError, TypeError) as e:
            raise InputError(f"stdin: not a trace CSV ({e})") from None
    with tempfile.TemporaryDirectory(prefix="tloss-stdin-") as d:
        path = os.path.join(d, "stdin.jsonl")
        with open(path, "w", encoding="utf-8") as f:
            f.write(data)
        try:
            return load_trace(path)
        except TraceFileError as e:
            raise InputError(str(e).replace(path, "stdin")) from None


def _trace_file_text(records, header) -> str:
    """The trace-file format (executive.tracefile) as text, through a temporary file."""
    import tempfile

    from executive.tracefile import write_trace

    with tempfile.TemporaryDirectory(prefix="tloss-trace-") as d:
        path = os.path.join(d, "trace.jsonl")
        write_trace(records, path, header=header)
        with open(path, encoding="utf-8") as f:
            return f.read()
