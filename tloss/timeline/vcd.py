"""VCD for GTKWave (pyvcd), with the signals of the other timeline formats.

Timescale 1 ns; a tick (1/1.024 MHz = 976.5625 ns) is written rounded to the nearest ns (exact
to 0.5 ns, monotonic).  Signals (scope.name):

- ``lgc.cpu.holder`` (string), ``lgc.cpu.level`` (integer 1-4, 0 before the first holder);
- ``lgc.rupt.<vector>``, ``lgc.task.<name>`` (wire: 1 while it runs);
- ``lgc.job.<name>`` (string: run, ready, sleep or empty; over all instances of the name) and
  ``lgc.job.<name>_prio`` (integer: PRIO of the latest instance, octal value as int);
- ``lgc.pools.coresets|vacs|tasks`` (integer), ``lgc.tloss_pct``, ``lgc.throttle_pct`` (real);
- ``lgc.cpu.stolen_pct`` (real): the stolen share of the processor from the run's model (100 during
  a burst, 0 between; a smooth model's fraction over each stretch), when the run stole time;
- ``lgc.event.alarm`` / ``omission`` / ``restart`` / ``piptime`` / ``touchdown`` (event) with
  ``lgc.event.alarm_code`` (string) and ``lgc.event.p66_pass`` (string: ok, late, omitted,
  omitted_01466).
"""
from __future__ import annotations

import io
import re

from .model import Timeline, first_seen_order


def ns(tick: int) -> int:
    return (tick * 15625 + 8) // 16


def ident(name: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_]", "_", str(name))
    return s if s and not s[0].isdigit() else "_" + s


def _state_changes(segs):
    """Change points of the aggregated state of overlapping instance segments."""
    pts = []
    for s, e, st, _ in segs:
        pts.append((s, 1, st))
        pts.append((e, -1, st))
    pts.sort(key=lambda p: (p[0], p[1]))
    counts = {"run": 0, "ready": 0, "sleep": 0}
    out, last, i = [], None, 0
    while i < len(pts):
        t = pts[i][0]
        while i < len(pts) and pts[i][0] == t:
            counts[pts[i][2]] += pts[i][1]
            i += 1
        st = next((k for k in ("run", "ready", "sleep") if counts[k] > 0), "")
        if st != last:
            out.append((t, st))
            last = st
    return out


def render(tl: Timeline, meta: dict | None = None) -> str:
    from vcd import VCDWriter

    changes: list[tuple[int, int, object, object]] = []  # (ns, seq, var, value)
    seq = 0
    buf = io.StringIO()
    comment = " ".join(f"{k}={v}" for k, v in sorted((meta or {}).items()))
    with VCDWriter(buf, timescale="1 ns", date="", comment=comment, version="lgc-tloss") as w:
        def add(t, var, val):
            nonlocal seq
            changes.append((ns(t), seq, var, val))
            seq += 1

        holder = w.register_var("lgc.cpu", "holder", "string", init="")
        level = w.register_var("lgc.cpu", "level", "integer", size=3, init=0)
        for s, e, name, lv, jid in tl.cpu:
            add(s, holder, str(name))
            add(s, level, int(lv) if isinstance(lv, int) and 0 <= lv < 8 else 0)
        if tl.cpu:
            add(tl.cpu[-1][1], holder, "")
            add(tl.cpu[-1][1], level, 0)
        if tl.tloss_model is not None:
            stolen = w.register_var("lgc.cpu", "stolen_pct", "real", init=0.0)
            for s, e, f in tl.stolen:
                add(s, stolen, 100.0 * f)
                add(e, stolen, 0.0)
        for group, d in (("lgc.rupt", tl.rupts), ("lgc.task", tl.tasks)):
            for n in sorted(d, key=str):
                v = w.register_var(group, ident(n), "wire", size=1, init=0)
                for s, e in d[n]:
                    add(s, v, 1)
                    add(e, v, 0)
        for n in first_seen_order(tl.jobs):
            v = w.register_var("lgc.job", ident(n), "string", init="")
            for t, st in _state_changes(tl.jobs[n]):
                add(t, v, st)
        prio_vars = {}
        for p in tl.prio_changes:
            if not isinstance(p.get("new"), int):
                continue
            n = p["name"]
            if n not in prio_vars:
                prio_vars[n] = w.register_var("lgc.job", ident(n) + "_prio", "integer", size=16, init=0)
            add(p["tick"], prio_vars[n], p["new"])
        for k in ("coresets", "vacs", "tasks"):
            v = w.register_var("lgc.pools", k, "integer", size=8, init=0)
            for t, val in tl.counters.get(k, []):
                if isinstance(val, int):
                    add(t, v, val)
        for k in ("tloss_pct", "throttle_pct"):
            v = w.register_var("lgc", k, "real", init=0.0)
            for t, val in tl.counters.get(k, []):
                if val is not None:
                    add(t, v, float(val))
        evs = {k: w.register_var("lgc.event", k, "event")
               for k in ("alarm", "omission", "restart", "piptime", "touchdown")}
        code = w.register_var("lgc.event", "alarm_code", "string", init="")
        p66 = w.register_var("lgc.event", "p66_pass", "string", init="")
        for t, kind, name, f in tl.instants:
            if kind in evs:
                add(t, evs[kind], True)
            if kind == "alarm":
                add(t, code, str(name))
        for p in tl.passes:
            st = "ok" if p["ok"] else "late"
            if p["omitted"]:
                st = "omitted_01466" if p["alarm"] else "omitted"
            add(p["tick"], p66, st)
        changes.sort(key=lambda c: (c[0], c[1]))
        for t, _, var, val in changes:
            w.change(var, t, val)
    return buf.getvalue()
