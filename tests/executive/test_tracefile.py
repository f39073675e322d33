"""Trace files: round trip, atomic write, streaming sink with bounded memory, clear errors."""
from __future__ import annotations

import json
import os

import pytest

from executive import ops
from executive.invariants import check
from executive.trace import Trace
from executive.tracefile import TraceFileError, TraceSink, load_trace, load_trace_with_header, write_trace
from executive.stealing import Constant

from conftest import make


def _run(trace=None):
    def low(m, job):
        yield ops.work(5000, 320)

    def task(m, t):
        yield from m.findvac(0o22, "LOW")
        yield from m.alarm(0o1466)

    tr = trace or Trace(detail=True)
    from executive.machine import Machine
    m = Machine(Constant("0.15"), tr)
    m.entries.update(LOW=low, TASK=task)
    m.start()
    m.spawn(0o20, "LOW")
    m.schedule_task(10, "TASK")
    m.schedule_task(20, "TASK")
    m.run(500_000)
    m.finish()
    return tr


def test_round_trip_is_exact(tmp_path):
    tr = _run()
    p = tmp_path / "t.jsonl"
    write_trace(tr.records, p, header={"scenario": "x", "seed": 1})
    header, back = load_trace_with_header(p)
    assert back == tr.records
    assert header == {"lgc_tloss_trace": 1, "scenario": "x", "seed": 1}
    assert check(back, tloss=Constant("0.15")) == []
    lines = p.read_text().splitlines()
    assert json.loads(lines[0])["lgc_tloss_trace"] == 1
    assert json.loads(lines[-1]) == {"lgc_tloss_trace_end": len(tr.records)}
    assert json.loads(lines[1]) == [0, "tloss", "TLOSS", [0.15]]
    assert not [f for f in os.listdir(tmp_path) if f != "t.jsonl"]        # no temporary left


def test_streaming_sink_matches_in_memory_trace(tmp_path):
    p = tmp_path / "s.jsonl"
    with TraceSink(p, header={"run": 1}) as sink:
        tr = _run(Trace(detail=True, keep=False, sink=sink))
        assert tr.records == []                       # nothing kept in memory
        assert not p.exists() and (tmp_path / "s.jsonl.part").exists()
    assert load_trace(p) == _run().records
    assert not (tmp_path / "s.jsonl.part").exists()


def test_sink_aborted_leaves_no_file(tmp_path):
    p = tmp_path / "a.jsonl"
    with pytest.raises(RuntimeError):
        with TraceSink(p) as sink:
            sink((0, "tloss", "TLOSS", (0.0,)))
            raise RuntimeError("run crashed")
    assert os.listdir(tmp_path) == []


def test_write_failure_leaves_previous_file(tmp_path):
    p = tmp_path / "w.jsonl"
    write_trace([(0, "tloss", "TLOSS", (0.0,))], p)
    before = p.read_bytes()
    with pytest.raises(ValueError):
        write_trace([(0, "tloss", "TLOSS", (float("nan"),))], p)
    assert p.read_bytes() == before
    assert os.listdir(tmp_path) == ["w.jsonl"]


def _good(tmp_path):
    p = tmp_path / "g.jsonl"
    write_trace(_run().records, p)
    return p


@pytest.mark.parametrize("mutate,msg", [
    (lambda L: L[:len(L) // 2], "truncated trace"),                     # cut at a line boundary
    (lambda L: L[:-2] + [L[-2][: len(L[-2]) // 2]], "incomplete last line"),   # cut inside a record
    (lambda L: [], "empty file"),
    (lambda L: ["{\"something\": 1}"] + L[1:], "not an lgc-tloss trace header"),
    (lambda L: ["[1,2,3]"] + L[1:], "not an lgc-tloss trace header"),
    (lambda L: ["{\"lgc_tloss_trace\": 9}"] + L[1:], "version 9"),
    (lambda L: L[:3] + ["[1, \"hold\", \"X\""] + L[3:], "malformed JSON"),
    (lambda L: L[:3] + ["[1, \"nosuchkind\", \"X\", []]"] + L[3:], "unknown record kind"),
    (lambda L: L[:3] + ["[1, \"hold\", \"X\", [1]]"] + L[3:], "data fields"),
    (lambda L: L[:3] + ["{\"x\": 1}"] + L[3:], "unexpected object"),
    (lambda L: L[:3] + ["[\"a\", \"hold\", \"X\", [1, 2]]"] + L[3:], "not a record"),
    (lambda L: L[:-1] + ["{\"lgc_tloss_trace_end\": 3}"], "end line says 3"),
    (lambda L: L + ["[5, \"hold\", \"X\", [1, 2]]"], "data after the end line"),
    (lambda L: L[:-1] + ["[0, \"hold\", \"X\", [1, 2]]", L[-1]], "goes backwards"),
])
def test_bad_trace_files_raise_one_line_error(tmp_path, mutate, msg):
    p = _good(tmp_path)
    lines = p.read_text().splitlines()
    new = mutate(lines)
    text = "\n".join(new) + ("\n" if new and msg != "incomplete last line" else "")
    p.write_text(text)
    with pytest.raises(TraceFileError) as e:
        load_trace(p)
    s = str(e.value)
    assert msg in s and "\n" not in s and str(p) in s


def test_missing_and_binary_files(tmp_path):
    with pytest.raises(TraceFileError, match="cannot read"):
        load_trace(tmp_path / "nope.jsonl")
    b = tmp_path / "b.jsonl"
    b.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(TraceFileError):
        load_trace(b)
    with pytest.raises(TraceFileError, match="cannot read"):
        load_trace(tmp_path)


def _emitted_kinds() -> dict[str, list[str]]:
    """Every ``<trace>.emit(tick, "<kind>", ...)`` in the packages: kind -> where (file:line)."""
    import ast
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    found: dict[str, list[str]] = {}
    for pkg in ("executive", "jobs", "tasks", "guidance", "tloss"):
        for path in sorted((root / pkg).rglob("*.py")):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "emit"
                        and len(node.args) >= 2 and isinstance(node.args[1], ast.Constant)
                        and isinstance(node.args[1].value, str)):
                    found.setdefault(node.args[1].value, []).append(f"{path.relative_to(root)}:{node.lineno}")
    return found


def test_every_declared_kind_is_emitted_or_reserved():
    from executive.trace import KINDS, RESERVED_KINDS

    emitted = _emitted_kinds()
    assert len(emitted) > 30                               # the scan sees the emit sites
    never = set(KINDS) - set(emitted) - RESERVED_KINDS
    assert not never, f"declared but never emitted (remove them or list them in RESERVED_KINDS): {sorted(never)}"
    undeclared = set(emitted) - set(KINDS)
    assert not undeclared, {k: emitted[k] for k in undeclared}
    assert not RESERVED_KINDS & set(emitted), "a reserved kind is emitted: drop it from RESERVED_KINDS"
    assert "idle" not in KINDS                             # DUMMYJOB time is the account's idle total
