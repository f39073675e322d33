"""From an event trace (executive.trace records) to a timeline: intervals per activity, instants
and counters, clipped to a window.  Every renderer (text, perfetto, vcd, html) reads this.

Tracks:

- ``cpu``: the processor holder from ``hold`` records, strictly non-overlapping by construction;
- ``jobs``: per job name, the state segments of every instance of that name ('run', 'ready',
  'sleep'); running segments of one name never overlap (one processor);
- ``tasks`` (task_run..task_end) and ``rupts`` (rupt..rupt_end) per name;
- ``coresets``: core-set occupancy in *lanes* (a job takes the lowest free lane at job_new and keeps
  it to job_end|flush; physical core sets move under CHANJOB, lanes do not), so the lanes in use
  are the core sets in use; ``vacs``: which job holds each VAC area (1..5);
- instants: alarms, omissions, restarts, PIPTIME, lateness tests, touchdown, PRIOCHNG, crew;
- counters: pools in use, TLOSS %, commanded throttle %.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from executive.trace import KINDS

TICKS_PER_S = 1_024_000
TICKS_PER_CS = 10_240


def fields_of(rec) -> dict:
    tick, kind, name, data = rec
    k = KINDS.get(kind)
    return dict(zip(k.fields, data)) if k else {}


def cpu_class(name: str, level) -> str:
    """'rupt', 'task', 'dap', 'job', 'exec' or 'idle' for a processor holder."""
    if name == "DUMMYJOB" or level == 4:
        return "idle"
    if name == "EXEC":
        return "exec"
    if name.startswith("TASK:"):
        return "task"
    if name.startswith("JASK:") or level == 2:
        return "dap"
    if name.startswith("RUPT:") or level == 1:
        return "rupt"
    return "job"


@dataclass
class Timeline:
    t0: int
    t1: int
    cpu: list = field(default_factory=list)        # (start, end, name, level, job_id)
    jobs: dict = field(default_factory=dict)       # name -> [(start, end, state, job_id)]
    job_info: dict = field(default_factory=dict)   # job_id -> {name, born, died, end_how, coreset, vac, prio}
    tasks: dict = field(default_factory=dict)      # name -> [(start, end)]
    rupts: dict = field(default_factory=dict)      # vector -> [(start, end)]
    coresets: dict = field(default_factory=dict)   # index -> [(start, end, job name, job_id)]
    vacs: dict = field(default_factory=dict)       # index -> [(start, end, job name, job_id)]
    instants: list = field(default_factory=list)   # (tick, kind, name, fields)
    counters: dict = field(default_factory=dict)   # series -> [(tick, value)]
    passes: list = field(default_factory=list)     # {tick, job_id, elapsed_cs, ok, omitted, alarm, old_cntthrot}
    prio_changes: list = field(default_factory=list)  # {tick, job_id, name, old, new}
    end_tick: int = 0

    def seconds(self, tick) -> float:
        return tick / TICKS_PER_S


INSTANT_KINDS = ("alarm", "omission", "restart", "piptime", "p66_test", "touchdown", "prio",
                 "crew", "dap_bailout", "flush", "task_flush")


def _clip(iv, t0, t1):
    s, e = max(iv[0], t0), min(iv[1], t1)
    return (s, e) + tuple(iv[2:]) if e > s else None


def build(records, t_from: int | None = None, t_to: int | None = None) -> Timeline:
    """The timeline of `records` between ticks t_from and t_to (default: the whole trace)."""
    records = list(records)
    end = 0
    for r in records:
        end = max(end, r[0])
        if r[1] == "account":
            end = max(end, int(fields_of(r).get("elapsed") or 0))
    t0 = 0 if t_from is None else max(0, t_from)
    t1 = end if t_to is None else min(t_to, end) if end else t_to
    if t1 < t0:
        t1 = t0
    tl = Timeline(t0, t1, end_tick=end)

    cpu_raw = []
    cur = None  # (start, name, level, job_id)
    task_open: dict = {}
    rupt_open: dict = {}
    life: dict = {}
    sleeps: dict = {}
    sleep_open: dict = {}
    pool_open: dict = {}
    counters = {"coresets": [], "vacs": [], "tasks": [], "tloss_pct": [], "throttle_pct": []}
    last_test: dict = {}
    for rec in records:
        tick, kind, name, _ = rec
        f = fields_of(rec)
        if kind == "hold":
            if cur is not None and tick > cur[0]:
                cpu_raw.append((cur[0], tick, cur[1], cur[2], cur[3]))
            cur = (tick, name, f.get("level"), f.get("job_id", -1))
        elif kind == "task_run":
            task_open[(name, f.get("task_id"))] = tick
        elif kind == "task_end":
            key = (name, f.get("task_id"))
            if key not in task_open:  # tolerate a missing task_id match
                key = next((k for k in task_open if k[0] == name), None)
            if key is not None:
                tl.tasks.setdefault(name, []).append((task_open.pop(key), tick))
        elif kind == "rupt":
            rupt_open[name] = tick
        elif kind == "rupt_end":
            if name in rupt_open:
                tl.rupts.setdefault(name, []).append((rupt_open.pop(name), tick))
        elif kind == "job_new":
            jid = f.get("job_id")
            life[jid] = {"name": name, "born": tick, "died": None, "end_how": None,
                         "coreset": f.get("coreset"), "vac": f.get("vac"), "prio": f.get("prio")}
            tl.prio_changes.append({"tick": tick, "job_id": jid, "name": name, "old": None,
                                    "new": f.get("prio")})
            # core sets move (CHANJOB swaps set 0 with the job's set), so a job is drawn in the
            # lowest free *lane*: the lanes in use are the core sets in use
            used = {k[1] for k in pool_open if k[0] == "coreset"}
            lane = next(i for i in range(len(used) + 1) if i not in used)
            pool_open[("coreset", lane, jid)] = tick
            v = f.get("vac")
            if v:
                # VACs stay put; one given out again was released untraced (VACRLEAS): close it
                for key in [k for k in pool_open if k[0] == "vac" and k[1] == v]:
                    s = pool_open.pop(key)
                    tl.vacs.setdefault(v, []).append((s, tick, life[key[2]]["name"], key[2]))
                pool_open[("vac", v, jid)] = tick
        elif kind in ("job_end", "flush"):
            jid = f.get("job_id")
            if jid in life and life[jid]["died"] is None:
                life[jid]["died"] = tick
                life[jid]["end_how"] = kind
                if jid in sleep_open:
                    sleeps.setdefault(jid, []).append((sleep_open.pop(jid), tick))
                for key in [k for k in pool_open if k[2] == jid]:
                    s = pool_open.pop(key)
                    (tl.coresets if key[0] == "coreset" else tl.vacs).setdefault(key[1], []).append(
                        (s, tick, life[jid]["name"], jid))
        elif kind == "sleep":
            sleep_open[f.get("job_id")] = tick
        elif kind == "wake":
            jid = f.get("job_id")
            if jid in sleep_open:
                sleeps.setdefault(jid, []).append((sleep_open.pop(jid), tick))
        elif kind == "prio":
            jid = f.get("job_id")
            tl.prio_changes.append({"tick": tick, "job_id": jid,
                                    "name": life.get(jid, {}).get("name", name),
                                    "old": f.get("old"), "new": f.get("new")})
            if jid in life:
                life[jid]["prio"] = f.get("new")
        elif kind == "pools":
            for k in ("coresets", "vacs", "tasks"):
                counters[k].append((tick, f.get(k)))
        elif kind == "tloss":
            counters["tloss_pct"].append((tick, 100.0 * float(f.get("fraction") or 0.0)))
        elif kind == "throttle":
            counters["throttle_pct"].append((tick, f.get("fc_pct")))
        elif kind == "p66_test":
            p = {"tick": tick, "job_id": f.get("job_id"), "elapsed_cs": f.get("elapsed_cs"),
                 "ok": bool(f.get("ok")), "omitted": False, "alarm": False, "old_cntthrot": None}
            tl.passes.append(p)
            last_test[f.get("job_id")] = p
        elif kind == "omission":
            p = last_test.get(f.get("job_id"))
            if p is None or p["omitted"]:
                p = {"tick": tick, "job_id": f.get("job_id"), "elapsed_cs": None, "ok": False,
                     "omitted": False, "alarm": False, "old_cntthrot": None}
                tl.passes.append(p)
            p["omitted"] = True
            p["alarm"] = bool(f.get("alarm"))
            p["old_cntthrot"] = f.get("old_cntthrot")
        if kind in INSTANT_KINDS:
            tl.instants.append((tick, kind, name, f))
    if cur is not None and end > cur[0]:
        cpu_raw.append((cur[0], end, cur[1], cur[2], cur[3]))
    for (name, _), s in task_open.items():
        tl.tasks.setdefault(name, []).append((s, end))
    for name, s in rupt_open.items():
        tl.rupts.setdefault(name, []).append((s, end))
    for key, s in pool_open.items():
        jid = key[2]
        (tl.coresets if key[0] == "coreset" else tl.vacs).setdefault(key[1], []).append(
            (s, end, life[jid]["name"], jid))
    for jid, s in sleep_open.items():
        sleeps.setdefault(jid, []).append((s, end))

    # job state segments: run (from the CPU track), sleep, and ready for the rest of the lifetime
    running: dict = {}
    for s, e, name, level, jid in cpu_raw:
        if cpu_class(name, level) == "job" and jid is not None and jid != -1:
            running.setdefault(jid, []).append((s, e))
    for jid, info in life.items():
        born, died = info["born"], info["died"] if info["died"] is not None else end
        marks = [(s, e, "run") for s, e in running.get(jid, [])]
        marks += [(s, e, "sleep") for s, e in sleeps.get(jid, [])]
        marks.sort()
        segs, t = [], born
        for s, e, st in marks:
            s, e = max(s, t), min(e, died)
            if e <= s:
                continue
            if s > t:
                segs.append((t, s, "ready", jid))
            segs.append((s, e, st, jid))
            t = e
        if died > t:
            segs.append((t, died, "ready", jid))
        tl.jobs.setdefault(info["name"], []).extend(segs)
    # jobs running without a job_new record (e.g. the trace started later): run segments only
    for jid, ivs in running.items():
        if jid not in life:
            nm = next((c[2] for c in cpu_raw if c[4] == jid), f"job{jid}")
            tl.jobs.setdefault(nm, []).extend((s, e, "run", jid) for s, e in ivs)
    tl.job_info = life

    # clip everything to the window
    tl.cpu = [c for c in (_clip(iv, t0, t1) for iv in cpu_raw) if c]
    for d in (tl.jobs, tl.tasks, tl.rupts, tl.coresets, tl.vacs):
        for k in list(d):
            d[k] = sorted(c for c in (_clip(iv, t0, t1) for iv in d[k]) if c)
            if not d[k]:
                del d[k]
    tl.instants = [i for i in tl.instants if t0 <= i[0] <= t1]
    tl.passes = [p for p in tl.passes if t0 <= p["tick"] <= t1]
    tl.prio_changes = [p for p in tl.prio_changes if t0 <= p["tick"] <= t1]
    for k, series in counters.items():
        before = [v for t, v in series if t < t0]
        inside = [(t, v) for t, v in series if t0 <= t <= t1]
        if before and (not inside or inside[0][0] > t0):
            inside.insert(0, (t0, before[-1]))
        if inside:
            tl.counters[k] = inside
    return tl


def finite(obj):
    """`obj` with every NaN or infinite float replaced by None (JSON has no NaN)."""
    if isinstance(obj, float):
        return obj if obj == obj and obj not in (float("inf"), float("-inf")) else None
    if isinstance(obj, dict):
        return {k: finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite(v) for v in obj]
    return obj


def first_seen_order(d: dict) -> list:
    """Keys of a track dict in order of their first interval."""
    return sorted(d, key=lambda k: (d[k][0][0] if d[k] else 0, str(k)))
