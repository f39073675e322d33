"""Terminal strips: one row per activity, at most 100 columns wide.

Rows: an event row (R restart, A alarm, O omission, T touchdown), the P66 lateness tests
(o passed, X omitted, ! omitted with 01466), PIPTIME, the CPU holder (I interrupt, T task,
D DAP, E Executive, J job, . idle, S a burst of stolen time over at least half the column; with a
smooth TLOSS model the stolen cycles are spread evenly and the row keeps the holder), the CPU busy
fraction (0-9 tenths, # all; the holder's time, stolen cycles included), the STOLEN fraction (counter
cycles, TLOSS: 0-9 tenths, # all, blank none; bursts show as bursts once a column is shorter than
the burst period), each interrupt vector and task (| ran), each job name (# running most of the
column, + running, - ready, z sleeping).  Then the legend and the list of alarms and omissions; a
pool alarm (core sets, VACs, waitlist) has its program and holders on the lines under it.
"""
from __future__ import annotations

import math
import textwrap

from executive.clock import TICKS_PER_SECOND

from ..metrics import holders_words
from .model import Timeline, cpu_class, first_seen_order

LABEL_W = 16
WIDTH = 100
STRIP_W = WIDTH - LABEL_W - 4  # "label |strip|"


def _buckets(t0, t1, n):
    span = max(1, t1 - t0)
    return [t0 + span * i // n for i in range(n + 1)]


def _occupancy(intervals, edges, key=None):
    """Per bucket: time covered by `intervals` [(s, e, ...)], optionally per key(iv)."""
    n = len(edges) - 1
    out = [dict() for _ in range(n)] if key else [0] * n
    b = 0
    for iv in sorted(intervals, key=lambda x: x[0]):
        s, e = iv[0], iv[1]
        while b > 0 and edges[b] > s:
            b -= 1
        i = b
        while i < n and edges[i] < e:
            lo, hi = max(s, edges[i]), min(e, edges[i + 1])
            if hi > lo:
                if key:
                    k = key(iv)
                    out[i][k] = out[i].get(k, 0) + hi - lo
                else:
                    out[i] += hi - lo
            if edges[i + 1] >= e:
                break
            i += 1
        b = i
    return out


def _mark_row(ticks_marks, edges, prio):
    n = len(edges) - 1
    row = [" "] * n
    for t, ch in ticks_marks:
        i = _bucket_of(t, edges)
        if prio.index(ch) < prio.index(row[i]):  # the more important mark wins the column
            row[i] = ch
    return "".join(row)


def _bucket_of(t, edges):
    n = len(edges) - 1
    lo, hi = 0, n - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if edges[mid] <= t:
            lo = mid
        else:
            hi = mid - 1
    return lo


def _line(label, strip):
    return f"{label[:LABEL_W]:<{LABEL_W}} |{strip}|"


EVENT_MARKS = {"restart": "R", "alarm": "A", "omission": "O", "touchdown": "T"}
"""The 'events' row: the letter of each instant kind shown there."""
CPU_LETTERS = {"rupt": "I", "task": "T", "dap": "D", "exec": "E", "job": "J", "idle": ".", "stolen": "S"}
NOTE_DETAILS = {
    "alarm": lambda f: f" ({f.get('how')}" + (f", {f['program']})" if f.get("program") else ")"),
    "omission": lambda f: f" job {f.get('job_id')} CNTTHROT {f.get('old_cntthrot')}"
                          + (" -> 01466" if f.get("alarm") else ""),
    "touchdown": lambda f: f" vz {f.get('vz_mps')} m/s vh {f.get('vh_mps')} m/s tilt {f.get('tilt_deg')} deg",
    "restart": lambda f: "",
}
"""The notable instants listed under the chart, and what each kind's line adds to tick, kind and name."""
NOTES_SHOWN = 30


def _axis_lines(tl: Timeline, n: int, col_ticks: float, width: int) -> list[str]:
    s0, s1 = tl.t0 / TICKS_PER_SECOND, tl.t1 / TICKS_PER_SECOND
    span = max(s1 - s0, 1e-9)
    dec = max(2, min(7, 1 - math.floor(math.log10(span / 4))))
    lines = [f"{s0:.{dec}f} s to {s1:.{dec}f} s, {col_ticks / TICKS_PER_SECOND * 1e6:.1f} us per column"[:width]]
    axis = [" "] * n
    labels = [" "] * n
    for frac in (0, 0.25, 0.5, 0.75):
        i = int(frac * n)
        axis[i] = "+"
        txt = f"{s0 + frac * (s1 - s0):.{dec}f}s"
        for j, ch in enumerate(txt):
            if i + j < n:
                labels[i + j] = ch
    axis[n - 1] = "+"
    lines.append(_line("t", "".join(labels)))
    lines.append(_line("", "".join(axis).replace(" ", "-")))
    return lines


def _instant_lines(tl: Timeline, edges) -> list[str]:
    ev = [(t, EVENT_MARKS[kind]) for t, kind, _, _ in tl.instants if kind in EVENT_MARKS]
    pm = [(p["tick"], "!" if p["alarm"] else "X" if p["omitted"] else "o") for p in tl.passes]
    pip = [(t, "|") for t, kind, _, _ in tl.instants if kind == "piptime"]
    return [_line("events", _mark_row(ev, edges, "RAOT ")),
            _line("P66 passes", _mark_row(pm, edges, "!Xo ")),
            _line("PIPTIME", _mark_row(pip, edges, "| "))]


def _tenths(frac: float) -> str:
    return "#" if frac >= 0.999 else str(min(9, int(frac * 10)))


def _cpu_lines(tl: Timeline, edges) -> list[str]:
    occ = _occupancy(tl.cpu, edges, key=lambda iv: cpu_class(iv[2], iv[3]))
    cpu_row, busy_row, stolen_row = [], [], []
    bursts = tl.stolen_kind == "bursts"
    for i, d in enumerate(occ):
        width_i = max(1, edges[i + 1] - edges[i])
        stolen = tl.stolen_ticks(edges[i], edges[i + 1])
        stolen_row.append(_tenths(stolen / width_i) if stolen else " ")
        if not d:
            cpu_row.append("S" if bursts and stolen and stolen * 2 >= width_i else " ")
            busy_row.append(" ")
            continue
        busy = sum(v for k, v in d.items() if k != "idle")
        non_idle = {k: v for k, v in d.items() if k != "idle"}
        top = max(non_idle, key=lambda k: (non_idle[k], k)) if busy * 2 >= sum(d.values()) and non_idle else "idle"
        if bursts and stolen * 2 >= width_i:
            top = "stolen"
        cpu_row.append(CPU_LETTERS[top])
        busy_row.append(_tenths(busy / width_i))
    lines = [_line("CPU", "".join(cpu_row)), _line("CPU busy", "".join(busy_row))]
    if tl.tloss_model is not None:
        lines.append(_line("STOLEN", "".join(stolen_row)))
    return lines


def _job_char(d: dict, w: int) -> str:
    if d.get("run"):
        return "#" if d["run"] * 2 >= w else "+"
    if d.get("ready"):
        return "-"
    if d.get("sleep"):
        return "z"
    return " "


def _track_lines(tl: Timeline, edges) -> list[str]:
    def ran_row(ivs):
        return "".join("|" if v > 0 else " " for v in _occupancy(ivs, edges))

    lines = [_line(f"RUPT {v}", ran_row(tl.rupts[v])) for v in sorted(tl.rupts)]
    lines += [_line(f"TASK {name}", ran_row(tl.tasks[name])) for name in first_seen_order(tl.tasks)]
    for name in first_seen_order(tl.jobs):
        o = _occupancy(tl.jobs[name], edges, key=lambda iv: iv[2])
        lines.append(_line(name, "".join(_job_char(d, max(1, edges[i + 1] - edges[i])) for i, d in enumerate(o))))
    return lines


def _legend_lines(width: int) -> list[str]:
    return ["",
            "legend: events R restart A alarm O omission T touchdown | P66 o ok X omitted "
            "! omitted+01466"[:width],
            "CPU I interrupt T task D DAP E Executive J job . idle S stolen | busy 0-9 tenths # full"[:width],
            "STOLEN counter cycles (TLOSS) 0-9 tenths of the column # all"[:width],
            "jobs # running + partly running - ready z sleeping | rupt/task | ran"[:width]]


def _note_lines(tl: Timeline, width: int) -> list[str]:
    notable = [(t, k, n, f) for t, k, n, f in tl.instants if k in NOTE_DETAILS]
    lines = [""] if notable else []
    for t, kind, name, f in notable[:NOTES_SHOWN]:
        lines.append((f"{t / TICKS_PER_SECOND:10.4f} s  {kind:<9} {name}" + NOTE_DETAILS[kind](f))[:width])
        if kind == "alarm" and f.get("holders"):
            lines += textwrap.wrap(holders_words(f["holders"]), max(20, width), initial_indent=" " * 14,
                                   subsequent_indent=" " * 16)
    if len(notable) > NOTES_SHOWN:
        lines.append(f"... and {len(notable) - NOTES_SHOWN} more")
    return lines


def _stolen_note(tl: Timeline) -> str:
    """One line naming the stolen-time model drawn and where it came from."""
    m = tl.tloss_model
    what = m.describe() if hasattr(m, "describe") else type(m).__name__
    src = "the trace header" if tl.stolen_source == "header" else "the tloss records (as steps)"
    return f"stolen time: {what}, from {src}"


def render(tl: Timeline, title: str = "", width: int = WIDTH) -> str:
    """The timeline as text: title, time axis, instants, CPU, one row per interrupt, task and job,
    legend and the notable instants."""
    n = max(1, min(max(10, width - LABEL_W - 4), tl.t1 - tl.t0))  # never a column under one tick
    edges = _buckets(tl.t0, tl.t1, n)
    col_ticks = max(1, (tl.t1 - tl.t0) / n)
    lines = [title[:width]] if title else []
    lines += _axis_lines(tl, n, col_ticks, width)
    lines += _instant_lines(tl, edges)
    lines += _cpu_lines(tl, edges)
    lines += _track_lines(tl, edges)
    lines += _legend_lines(width)
    if tl.stolen_kind:
        lines.append(_stolen_note(tl)[:width])
    lines += _note_lines(tl, width)
    return "\n".join(l.rstrip() for l in lines) + "\n"
