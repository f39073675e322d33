"""Chrome Trace Event JSON for ui.perfetto.dev (and chrome://tracing).

One process "LGC" (pid 1).  Thread tracks (complete 'X' slices, never overlapping on a track):
CPU (tid 1), one per interrupt vector, one per waitlist task, one per job name (its running
slices), 8 core-set and 5 VAC occupancy tracks.  Async 'b'/'e' events (cat "job", id = job id)
give each job instance's lifetime with its sleeps nested, since lifetimes overlap.  Instants:
alarms, restarts, touchdown (global), P66 lateness tests, omissions and PIPTIME (on the "P66"
track), PRIOCHNG (on the "PRIOCHNG" track).  Counters: pools in use, TLOSS % (the recorded
fraction), throttle %, and "stolen %", the stolen share of the processor from the run's model
(100 during a burst and 0 between bursts for the discrete model).  Stolen time also has its own
track "STOLEN" (tid 4): a slice per burst, or per stretch of a smooth model ("STOLEN 25 %").
Timestamps are in microseconds: tick x 0.9765625, exact in binary floating point.
"""
from __future__ import annotations

import json

from executive.clock import TICKS_PER_SECOND

from ..results import finite
from .model import Timeline, cpu_class, first_seen_order

US_PER_TICK = 1_000_000 / TICKS_PER_SECOND  # 0.9765625, exact in binary
PID = 1
TID_CPU, TID_P66, TID_PRIO, TID_STOLEN = 1, 2, 3, 4


def us(tick: int) -> float:
    return tick * US_PER_TICK


def _prio_label(name, f) -> str:
    if isinstance(f.get("old"), int) and isinstance(f.get("new"), int):
        return f"{name} {f.get('old', 0):o}->{f.get('new', 0):o}"
    return f"{name} PRIOCHNG"


INSTANTS = {
    "alarm": ("g", TID_CPU, lambda name, f: f"ALARM {name}"),
    "restart": ("g", TID_CPU, lambda name, f: "RESTART"),
    "touchdown": ("g", TID_CPU, lambda name, f: "TOUCHDOWN"),
    "dap_bailout": ("g", TID_CPU, lambda name, f: "DAP BAILOUT"),
    "omission": ("t", TID_P66, lambda name, f: "OMISSION" + (" 01466" if f.get("alarm") else "")),
    "piptime": ("t", TID_P66, lambda name, f: "PIPTIME"),
    "p66_test": ("t", TID_P66, lambda name, f: "2LATE466 ok" if f.get("ok") else "2LATE466 late"),
    "prio": ("t", TID_PRIO, _prio_label),
}
"""Instant events per trace kind: scope ('g' global, 't' thread), track and label."""
COUNTERS = {"pools": ("coresets", "vacs", "tasks"), "TLOSS %": ("tloss_pct",), "throttle %": ("throttle_pct",)}
"""Counter tracks and the timeline counter series each shows."""


def _tracks(tl: Timeline) -> tuple[list, dict]:
    """The thread tracks in display order and the tid of each (kind, key)."""
    tracks: list[tuple[int, str]] = [(TID_CPU, "CPU"), (TID_P66, "P66"), (TID_PRIO, "PRIOCHNG")]
    if tl.tloss_model is not None:
        tracks.insert(1, (TID_STOLEN, "STOLEN"))
    tids: dict = {}
    tid = 10
    for kind, keys, label in (("rupt", sorted(tl.rupts), "RUPT {}"), ("task", first_seen_order(tl.tasks), "TASK {}"),
                              ("job", first_seen_order(tl.jobs), "JOB {}"),
                              ("coreset", sorted(tl.coresets), "core set lane {}"), ("vac", sorted(tl.vacs), "VAC {}")):
        for k in keys:
            tids[(kind, k)] = tid
            tracks.append((tid, label.format(k)))
            tid += 1
    return tracks, tids


def _slices(tl: Timeline, tids: dict) -> list[dict]:
    """Complete 'X' slices: CPU holders, interrupts, tasks, running jobs, core-set and VAC holders."""
    ev: list[dict] = []

    def X(t, s, e, name, cat, args=None):
        if e > s:
            d = {"ph": "X", "pid": PID, "tid": t, "ts": us(s), "dur": us(e) - us(s), "name": name, "cat": cat}
            if args:
                d["args"] = args
            ev.append(d)

    for s, e, name, level, jid in tl.cpu:
        X(TID_CPU, s, e, name, cpu_class(name, level), {"level": level, "job_id": jid})
    burst = tl.stolen_kind == "bursts"
    for s, e, f in tl.stolen:
        X(TID_STOLEN, s, e, "STOLEN" if burst and f == 1.0 else f"STOLEN {100 * f:.4g} %", "stolen",
          {"fraction": f})
    for v, ivs in tl.rupts.items():
        for s, e in ivs:
            X(tids[("rupt", v)], s, e, v, "rupt")
    for n, ivs in tl.tasks.items():
        for s, e in ivs:
            X(tids[("task", n)], s, e, n, "task")
    for n, segs in tl.jobs.items():
        for s, e, st, jid in segs:
            if st == "run":
                X(tids[("job", n)], s, e, n, "job", {"job_id": jid})
    for d, kind in ((tl.coresets, "coreset"), (tl.vacs, "vac")):
        for i, ivs in d.items():
            for s, e, n, jid in ivs:
                X(tids[(kind, i)], s, e, n, "pool", {"job_id": jid})
    return ev


def _lifetimes(tl: Timeline, tids: dict) -> list[dict]:
    """Async 'b'/'e' events: each job instance's lifetime with its sleeps nested (they may overlap)."""
    ev: list[dict] = []
    for n, segs in tl.jobs.items():
        by: dict = {}
        for s, e, st, jid in segs:
            by.setdefault(jid, []).append((s, e, st))
        for jid, ss in by.items():
            info = tl.job_info.get(jid, {})
            base = {"pid": PID, "tid": tids[("job", n)], "cat": "job", "id": f"job{jid}"}
            ev.append({**base, "ph": "b", "ts": us(ss[0][0]), "name": f"{n} #{jid}",
                       "args": {"coreset": info.get("coreset"), "vac": info.get("vac"),
                                "prio": oct(info["prio"]) if isinstance(info.get("prio"), int) else None}})
            for s, e, st in ss:
                if st == "sleep":
                    ev.append({**base, "ph": "b", "ts": us(s), "name": "sleep"})
                    ev.append({**base, "ph": "e", "ts": us(e), "name": "sleep"})
            ev.append({**base, "ph": "e", "ts": us(ss[-1][1]), "name": f"{n} #{jid}"})
    return ev


def _instants(tl: Timeline) -> list[dict]:
    ev: list[dict] = []
    for t, kind, name, f in tl.instants:
        if kind in INSTANTS:
            scope, tid, label = INSTANTS[kind]
            args = {k: (list(v) if isinstance(v, tuple) else v) for k, v in f.items()}
            ev.append({"ph": "i", "s": scope, "pid": PID, "tid": tid, "ts": us(t), "name": label(name, f),
                       "cat": kind, "args": args})
    return ev


def _counters(tl: Timeline) -> list[dict]:
    ev: list[dict] = []
    for cname, keys in COUNTERS.items():
        pts = sorted({t for k in keys for t, _ in tl.counters.get(k, [])})
        cur = {}
        idx = {k: 0 for k in keys}
        for t in pts:
            for k in keys:
                s = tl.counters.get(k, [])
                while idx[k] < len(s) and s[idx[k]][0] <= t:
                    cur[k] = s[idx[k]][1]
                    idx[k] += 1
            ev.append({"ph": "C", "pid": PID, "tid": 0, "ts": us(t), "name": cname,
                       "args": {k.replace("_pct", ""): v for k, v in cur.items() if v is not None}})
    return ev


def _stolen_counter(tl: Timeline) -> list[dict]:
    """The "stolen %" counter: the stolen share at each change (0 between stretches and bursts)."""
    ev: list[dict] = []
    if tl.tloss_model is None:
        return ev

    def C(t, v):
        if ev and ev[-1]["ts"] == us(t):
            ev.pop()
        if not ev or ev[-1]["args"]["stolen"] != v:
            ev.append({"ph": "C", "pid": PID, "tid": 0, "ts": us(t), "name": "stolen %", "args": {"stolen": v}})

    C(tl.t0, 0.0)
    for s, e, f in tl.stolen:
        C(s, 100 * f)
        C(e, 0.0)
    return ev


def events(tl: Timeline, meta: dict | None = None) -> list[dict]:
    """The Chrome Trace Events of a timeline: metadata, slices, lifetimes, instants, counters."""
    ev: list[dict] = [{"ph": "M", "pid": PID, "tid": 0, "name": "process_name", "args": {"name": "LGC"}}]
    tracks, tids = _tracks(tl)
    for order, (t, name) in enumerate(tracks):
        ev.append({"ph": "M", "pid": PID, "tid": t, "name": "thread_name", "args": {"name": name}})
        ev.append({"ph": "M", "pid": PID, "tid": t, "name": "thread_sort_index", "args": {"sort_index": order}})
    return ev + _slices(tl, tids) + _lifetimes(tl, tids) + _instants(tl) + _counters(tl) + _stolen_counter(tl)


def render(tl: Timeline, meta: dict | None = None) -> str:
    doc = {"traceEvents": events(tl, meta), "displayTimeUnit": "ms",
           "otherData": {"generator": "lgc-tloss", **(meta or {}),
                         "window_s": [tl.t0 / TICKS_PER_SECOND, tl.t1 / TICKS_PER_SECOND]}}
    return json.dumps(finite(doc), separators=(",", ":"), sort_keys=True, allow_nan=False) + "\n"


def overlaps(trace_events: list[dict]) -> list[tuple]:
    """Pairs of complete slices that overlap on one (pid, tid) track (they must be disjoint)."""
    by: dict = {}
    for e in trace_events:
        if e.get("ph") == "X":
            by.setdefault((e["pid"], e["tid"]), []).append(e)
    bad = []
    for k, es in by.items():
        es.sort(key=lambda e: (e["ts"], e["dur"]))
        for a, b in zip(es, es[1:]):
            if b["ts"] < a["ts"] + a["dur"]:
                bad.append((k, a, b))
    return bad
