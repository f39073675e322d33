"""Sweep result rows: run summaries flattened to one flat row per run, written as Parquet and CSV.

Row schema (column order is fixed; see ``COLUMNS``):

- ``run_id`` (16 hex digits: sha256 of the run's canonical config), ``replicate`` (0-based seed
  index), ``status`` ('ok' or 'failed'), ``error`` (one line, failed runs only);
- the summary fields flattened with dotted names: ``program``, ``scenario``, ``tloss_percent``,
  ``seed``, ``sim_end_s``, ``p66.servicer_passes``, ``p66.omissions``, ``p66.throttlings``,
  ``p66.lateness_s.max``, ``p66.lateness_s.mean``, ``restarts``, ``rodcomp_max_concurrency``,
  ``touchdown.t_s``, ``touchdown.vz_mps``, ``touchdown.vh_mps``, ``touchdown.tilt_deg`` (null
  without a touchdown), ``cpu.busy``, ``cpu.idle``, ``cpu.stolen``, ``throttle.max_step_pct``;
- alarms as ``alarms`` (the codes in order, space separated, e.g. "01466 01466"),
  ``alarm_count``, ``alarm_01466_count`` and ``alarm_first_t_s``;
- ``touchdown.outcome``: 'soft', 'hard' or 'none' (see ``touchdown_outcome``);
- any further summary field, flattened the same way (lists as JSON text), after these.
"""
from __future__ import annotations

import csv
import io
import json
import math

from .atomic import atomic_open, atomic_path

# Touchdown envelope used to call a touchdown 'soft'.  Estimated: the LM landing-gear design
# envelope usually quoted for Apollo (vertical <= 10 ft/s, horizontal <= 4 ft/s, and a total
# attitude + slope of 12 degrees); not from the project's spec, which states no limits.
SOFT_VZ_MPS = 3.048
SOFT_VH_MPS = 1.2192
SOFT_TILT_DEG = 12.0

ALARM_WORDS = {
    "01466": "a lateness omission with CNTTHROT <= 0: fewer than TOOFEW throttlings since the last one",
    "31201": "1201 in its BAILOUT form: no VAC area free (FINDVAC); a software restart",
    "31202": "1202 in its BAILOUT form: no core set free (NOVAC/FINDVAC); a software restart",
    "31203": "BAILOUT 31203: the waitlist is full (no room for another task); a software restart",
    "32000": "BAILOUT 32000: T5RUPT found the last DAP pass still running (DAP overrun); a restart",
    "21204": "POODOO 21204: a waitlist call with a delay <= 0",
}
"""What each alarm code the emulator raises means (human output and README glossary).  LM131R1's
EXECUTIVE calls BAILOUT1 with OCT 31201 / 31202 (machine.toml no_vac / no_coreset), where Luminary
099 (Apollo 11) had OCT 1201 / 1202: the same alarms."""


LEAD = [("run_id", "string"), ("replicate", "int64"), ("status", "string"), ("error", "string")]
KNOWN = [
    ("program", "string"), ("scenario", "string"), ("tloss_percent", "float64"), ("seed", "int64"),
    ("sim_end_s", "float64"),
    ("p66.servicer_passes", "int64"), ("p66.omissions", "int64"), ("p66.throttlings", "int64"),
    ("p66.lateness_s.max", "float64"), ("p66.lateness_s.mean", "float64"),
    ("alarms", "string"), ("alarm_count", "int64"), ("alarm_01466_count", "int64"),
    ("alarm_first_t_s", "float64"),
    ("restarts", "int64"), ("rodcomp_max_concurrency", "int64"),
    ("touchdown.outcome", "string"), ("touchdown.t_s", "float64"), ("touchdown.vz_mps", "float64"),
    ("touchdown.vh_mps", "float64"), ("touchdown.tilt_deg", "float64"),
    ("cpu.busy", "float64"), ("cpu.idle", "float64"), ("cpu.stolen", "float64"),
    ("throttle.max_step_pct", "float64"),
]
COLUMNS = [c for c, _ in LEAD + KNOWN]
TYPES = dict(LEAD + KNOWN)


TOUCHDOWN_CRITERIA = (("vz_mps", "|vz|", SOFT_VZ_MPS, "m/s"), ("vh_mps", "|vh|", SOFT_VH_MPS, "m/s"),
                      ("tilt_deg", "tilt", SOFT_TILT_DEG, "deg"))
"""The one statement of the soft-touchdown test: (summary key, word, limit, unit); every output that
calls a touchdown soft or hard (run summary, regime table, results rows, README) uses it."""


def touchdown_criteria_text() -> str:
    """The soft-touchdown criteria in words: 'soft: |vz| <= 3.05 m/s, |vh| <= 1.22 m/s, tilt <= 12 deg
    at touchdown; else hard'."""
    parts = [f"{word} <= {limit:.3g} {unit}" for _, word, limit, unit in TOUCHDOWN_CRITERIA]
    return f"soft: {', '.join(parts)} at touchdown; else hard"


def touchdown_exceeded(td) -> list[str]:
    """The criteria a touchdown breaks, as words ('|vz|', '|vh|', 'tilt'); [] for a soft one."""
    out = []
    for key, word, limit, _ in TOUCHDOWN_CRITERIA:
        try:
            v = abs(float(td.get(key) or 0.0))
        except (TypeError, ValueError):
            out.append(word)
            continue
        if not v <= limit:
            out.append(word)
    return out


def touchdown_outcome(td) -> str:
    """'none' (no touchdown in the run), 'soft' (inside every criterion of TOUCHDOWN_CRITERIA) or 'hard'."""
    if not td:
        return "none"
    return "hard" if touchdown_exceeded(td) else "soft"


def _flat(d: dict, prefix: str, out: dict) -> None:
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            _flat(v, key + ".", out)
        elif isinstance(v, (list, tuple)):
            out[key] = json.dumps(v, sort_keys=True, separators=(",", ":"))
        else:
            out[key] = v


def flatten_summary(summary: dict) -> dict:
    """One run summary as a flat dict with the column names above."""
    s = dict(summary)
    alarms = s.pop("alarms", None) or []
    td = s.pop("touchdown", None)
    out: dict = {}
    _flat(s, "", out)
    codes = [str(a.get("code")) for a in alarms]
    out["alarms"] = " ".join(codes)
    out["alarm_count"] = len(codes)
    out["alarm_01466_count"] = codes.count("01466")
    out["alarm_first_t_s"] = alarms[0].get("t_s") if alarms else None
    out["touchdown.outcome"] = touchdown_outcome(td)
    for f in ("t_s", "vz_mps", "vh_mps", "tilt_deg"):
        out[f"touchdown.{f}"] = td.get(f) if td else None
    if td:
        for k, v in td.items():
            if k not in ("t_s", "vz_mps", "vh_mps", "tilt_deg"):
                out[f"touchdown.{k}"] = v
    return out


def make_row(run: dict, entry: dict | None) -> dict:
    """The row of planned run `run` ({run_id, replicate, tloss_percent, seed, ...}) from its
    journal entry (None when it never ran)."""
    row = {"run_id": run["run_id"], "replicate": run["replicate"]}
    if entry and entry.get("status") == "ok":
        row["status"] = "ok"
        row["error"] = None
        row.update(flatten_summary(entry["summary"]))
    else:
        row["status"] = "failed" if entry else "missing"
        row["error"] = (entry or {}).get("error")
        row["tloss_percent"] = float(run["tloss_percent"])
        row["seed"] = run["seed"]
        row["program"] = run.get("program")
        row["scenario"] = run.get("scenario")
    return row


def columns_of(rows: list[dict]) -> list[str]:
    extra = sorted({k for r in rows for k in r} - set(COLUMNS))
    return COLUMNS + extra


def finite(obj):
    """``obj`` with every NaN or infinite float replaced by None (JSON has no NaN); tuples become lists."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite(v) for v in obj]
    return obj


def _extra_type(values) -> str:
    """The column type of a field outside ``KNOWN``, from its values (None aside): 'null' when all
    are None, 'bool', 'int64', 'float64' (ints and floats), else 'string' (each value as text)."""
    kinds = {type(v) for v in values if v is not None}
    if not kinds:
        return "null"
    if kinds == {bool}:
        return "bool_"
    if kinds == {int}:
        return "int64"
    if kinds <= {int, float}:
        return "float64"
    return "string"


def _cell_value(v, text: bool):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if text and v is not None and not isinstance(v, str):
        return str(v)
    return v


def write_parquet(path, rows: list[dict]) -> None:
    """The rows as a Parquet table: the ``KNOWN`` columns with their types, the others typed from
    their values."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols = columns_of(rows)
    types = {c: TYPES.get(c) or _extra_type([r.get(c) for r in rows]) for c in cols}
    schema = pa.schema([pa.field(c, getattr(pa, types[c])()) for c in cols])
    table = pa.Table.from_pylist([{c: _cell_value(r.get(c), types[c] == "string") for c in cols} for r in rows],
                                 schema=schema)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    return str(v)


def csv_text(rows: list[dict]) -> str:
    cols = columns_of(rows)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in cols])
    return buf.getvalue()


def write_csv(path, rows: list[dict]) -> None:
    with atomic_open(path, "w", newline="") as f:
        f.write(csv_text(rows))
