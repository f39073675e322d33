"""Chrome Trace Event JSON for ui.perfetto.dev (and chrome://tracing).

One process "LGC" (pid 1).  Thread tracks (complete 'X' slices, never overlapping on a track):
CPU (tid 1), one per interrupt vector, one per waitlist task, one per job name (its running
slices), 8 core-set and 5 VAC occupancy tracks.  Async 'b'/'e' events (cat "job", id = job id)
give each job instance's lifetime with its sleeps nested, since lifetimes overlap.  Instants:
alarms, restarts, touchdown (global), P66 lateness tests, omissions and PIPTIME (on the "P66"
track), PRIOCHNG (on the "PRIOCHNG" track).  Counters: pools in use, TLOSS %, throttle %.
Timestamps are in microseconds: tick x 0.9765625, exact in binary floating point.
"""
from __future__ import annotations

import json

from .model import Timeline, cpu_class, finite, first_seen_order

US_PER_TICK = 0.9765625  # 1e6 / 1_024_000
PID = 1
TID_CPU, TID_P66, TID_PRIO = 1, 2, 3


def us(tick: int) -> float:
    return tick * US_PER_TICK


def events(tl: Timeline, meta: dict | None = None) -> list[dict]:
    ev: list[dict] = [{"ph": "M", "pid": PID, "tid": 0, "name": "process_name", "args": {"name": "LGC"}}]
    tracks: list[tuple[int, str]] = [(TID_CPU, "CPU"), (TID_P66, "P66"), (TID_PRIO, "PRIOCHNG")]
    tid = 10
    rupt_tid, task_tid, job_tid, cs_tid, vac_tid = {}, {}, {}, {}, {}
    for v in sorted(tl.rupts):
        rupt_tid[v] = tid; tracks.append((tid, f"RUPT {v}")); tid += 1
    for n in first_seen_order(tl.tasks):
        task_tid[n] = tid; tracks.append((tid, f"TASK {n}")); tid += 1
    for n in first_seen_order(tl.jobs):
        job_tid[n] = tid; tracks.append((tid, f"JOB {n}")); tid += 1
    for i in sorted(tl.coresets):
        cs_tid[i] = tid; tracks.append((tid, f"core set lane {i}")); tid += 1
    for i in sorted(tl.vacs):
        vac_tid[i] = tid; tracks.append((tid, f"VAC {i}")); tid += 1
    for order, (t, name) in enumerate(tracks):
        ev.append({"ph": "M", "pid": PID, "tid": t, "name": "thread_name", "args": {"name": name}})
        ev.append({"ph": "M", "pid": PID, "tid": t, "name": "thread_sort_index", "args": {"sort_index": order}})

    def X(t, s, e, name, cat, args=None):
        if e > s:
            d = {"ph": "X", "pid": PID, "tid": t, "ts": us(s), "dur": us(e) - us(s), "name": name, "cat": cat}
            if args:
                d["args"] = args
            ev.append(d)

    for s, e, name, level, jid in tl.cpu:
        X(TID_CPU, s, e, name, cpu_class(name, level), {"level": level, "job_id": jid})
    for v, ivs in tl.rupts.items():
        for s, e in ivs:
            X(rupt_tid[v], s, e, v, "rupt")
    for n, ivs in tl.tasks.items():
        for s, e in ivs:
            X(task_tid[n], s, e, n, "task")
    for n, segs in tl.jobs.items():
        for s, e, st, jid in segs:
            if st == "run":
                X(job_tid[n], s, e, n, "job", {"job_id": jid})
    for d, tids in ((tl.coresets, cs_tid), (tl.vacs, vac_tid)):
        for i, ivs in d.items():
            for s, e, n, jid in ivs:
                X(tids[i], s, e, n, "pool", {"job_id": jid})
    # job lifetimes (async; they may overlap each other)
    for n, segs in tl.jobs.items():
        by: dict = {}
        for s, e, st, jid in segs:
            by.setdefault(jid, []).append((s, e, st))
        for jid, ss in by.items():
            info = tl.job_info.get(jid, {})
            base = {"pid": PID, "tid": job_tid[n], "cat": "job", "id": f"job{jid}"}
            ev.append({**base, "ph": "b", "ts": us(ss[0][0]), "name": f"{n} #{jid}",
                       "args": {"coreset": info.get("coreset"), "vac": info.get("vac"),
                                "prio": oct(info["prio"]) if isinstance(info.get("prio"), int) else None}})
            for s, e, st in ss:
                if st == "sleep":
                    ev.append({**base, "ph": "b", "ts": us(s), "name": "sleep"})
                    ev.append({**base, "ph": "e", "ts": us(e), "name": "sleep"})
            ev.append({**base, "ph": "e", "ts": us(ss[-1][1]), "name": f"{n} #{jid}"})
    for t, kind, name, f in tl.instants:
        args = {k: (list(v) if isinstance(v, tuple) else v) for k, v in f.items()}
        if kind in ("alarm", "restart", "touchdown", "dap_bailout"):
            label = {"alarm": f"ALARM {name}", "restart": "RESTART", "touchdown": "TOUCHDOWN",
                     "dap_bailout": "DAP BAILOUT"}[kind]
            ev.append({"ph": "i", "s": "g", "pid": PID, "tid": TID_CPU, "ts": us(t), "name": label,
                       "cat": kind, "args": args})
        elif kind in ("omission", "piptime", "p66_test"):
            if kind == "p66_test":
                label = "2LATE466 ok" if f.get("ok") else "2LATE466 late"
            else:
                label = "OMISSION" + (" 01466" if f.get("alarm") else "") if kind == "omission" else "PIPTIME"
            ev.append({"ph": "i", "s": "t", "pid": PID, "tid": TID_P66, "ts": us(t), "name": label,
                       "cat": kind, "args": args})
        elif kind == "prio":
            ev.append({"ph": "i", "s": "t", "pid": PID, "tid": TID_PRIO, "ts": us(t),
                       "name": f"{name} {f.get('old', 0):o}->{f.get('new', 0):o}"
                       if isinstance(f.get("old"), int) and isinstance(f.get("new"), int) else f"{name} PRIOCHNG",
                       "cat": "prio", "args": args})
    series = {"pools": ("coresets", "vacs", "tasks"), "TLOSS %": ("tloss_pct",), "throttle %": ("throttle_pct",)}
    for cname, keys in series.items():
        pts = sorted({t for k in keys for t, _ in tl.counters.get(k, [])})
        if not pts:
            continue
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


def render(tl: Timeline, meta: dict | None = None) -> str:
    doc = {"traceEvents": events(tl, meta), "displayTimeUnit": "ms",
           "otherData": {"generator": "lgc-tloss", **(meta or {}),
                         "window_s": [tl.t0 / 1_024_000, tl.t1 / 1_024_000]}}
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
