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
- instants: alarms, omissions, restarts, PIPTIME, lateness tests, touchdown, PRIOCHNG, crew; an
  alarm's fields gain ``program`` (from the last ``program`` record, None before one) and, for a
  pool alarm, ``holders`` (the ``holders`` record just before it, as tloss.metrics.holders_dict);
- counters: pools in use, TLOSS %, commanded throttle %;
- ``stolen``: the stolen processor time (counter cycles, TLOSS) as segments ``(start, end,
  fraction)``: one per burst (fraction 1) for the discrete model ("bursts"), else one per stretch of
  the smooth models with the fraction of that stretch that was stolen.  They come from the
  stolen-time model the run used, rebuilt with executive.stealing from the trace header's
  ``checker.tloss`` description (tloss.recording) when the header is given, else from the ``tloss``
  records (the fraction's changes, taken as steps: a burst model then shows as its mean fraction).
  ``Timeline.stolen_ticks(a, b)`` gives the exact stolen ticks in ``[a, b)``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from executive.clock import ticks_to_seconds
from executive.trace import KINDS

from ..metrics import holders_dict, holders_words
from ..results import finite

__all__ = ["Timeline", "build", "cpu_class", "fields_of", "first_seen_order", "finite", "INSTANT_KINDS",
           "stolen_model", "MAX_BURSTS", "alarm_words"]

MAX_BURSTS = 200_000
"""At most this many bursts are drawn one by one in a window; beyond, the window's stolen time is
drawn as smooth stretches (one per 2 s), which the renderers label as the mean fraction."""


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
    stolen: list = field(default_factory=list)     # (start, end, fraction): bursts or smooth stretches
    stolen_kind: str | None = None                 # "bursts", "smooth" or None (no stolen time)
    stolen_source: str | None = None               # "header" or "records"
    tloss_model: object = None                     # the executive.stealing model (None: none stolen)

    def seconds(self, tick) -> float:
        return ticks_to_seconds(tick)

    def stolen_ticks(self, a: int, b: int) -> int:
        """Ticks stolen in ``[a, b)``: ``(b - a) - (P(b) - P(a))`` of the run's TLOSS model (exact)."""
        m = self.tloss_model
        if m is None or b <= a:
            return 0
        return (b - a) - (m.P(b) - m.P(a))


INSTANT_KINDS = ("alarm", "omission", "restart", "piptime", "p66_test", "touchdown", "prio",
                 "crew", "dap_bailout", "flush", "task_flush")


def alarm_words(f: dict) -> str:
    """An alarm instant's program and holders in rounded words ('' if neither is known), e.g.
    ``P66: core sets held by MAKEPLAY x5 (PRIO20), ...; VACs by SERVICER x2``."""
    h = f.get("holders")
    prog = f.get("program") or ""
    if not h:
        return prog
    return (f"{prog}: " if prog else "") + holders_words(h)


def _clip(iv, t0, t1):
    s, e = max(iv[0], t0), min(iv[1], t1)
    return (s, e) + tuple(iv[2:]) if e > s else None


class _Builder:
    """Reads the records once: one handler per record kind (``HANDLERS``, keyed on executive.trace
    KINDS) updates the open intervals; ``finish`` closes what is still open at the end of the trace,
    cuts the job lifetimes into states and clips everything to the window."""

    def __init__(self, tl: Timeline):
        self.tl = tl
        self.cpu_raw: list = []
        self.cur = None                  # (start, name, level, job_id) of the processor holder
        self.task_open: dict = {}
        self.rupt_open: dict = {}
        self.life: dict = {}
        self.sleeps: dict = {}
        self.sleep_open: dict = {}
        self.pool_open: dict = {}
        self.counters = {"coresets": [], "vacs": [], "tasks": [], "tloss_pct": [], "throttle_pct": []}
        self.last_test: dict = {}
        self.program = None              # the last program record's name (MODREG), given to each alarm
        self.holders = None              # (tick, code, holders dict) of the pool alarm that follows

    def read(self, records) -> None:
        handlers, tl = self.HANDLERS, self.tl
        for rec in records:
            tick, kind, name, _ = rec
            f = fields_of(rec)
            handler = handlers.get(kind)
            if handler is not None:
                handler(self, tick, name, f)
            if kind in INSTANT_KINDS:
                tl.instants.append((tick, kind, name, f))

    # --- one handler per kind ----------------------------------------------------------------
    def hold(self, tick, name, f):
        cur = self.cur
        if cur is not None and tick > cur[0]:
            self.cpu_raw.append((cur[0], tick, cur[1], cur[2], cur[3]))
        self.cur = (tick, name, f.get("level"), f.get("job_id", -1))

    def task_run(self, tick, name, f):
        self.task_open[(name, f.get("task_id"))] = tick

    def task_end(self, tick, name, f):
        key = (name, f.get("task_id"))
        if key not in self.task_open:  # tolerate a missing task_id match
            key = next((k for k in self.task_open if k[0] == name), None)
        if key is not None:
            self.tl.tasks.setdefault(name, []).append((self.task_open.pop(key), tick))

    def rupt(self, tick, name, f):
        self.rupt_open[name] = tick

    def rupt_end(self, tick, name, f):
        if name in self.rupt_open:
            self.tl.rupts.setdefault(name, []).append((self.rupt_open.pop(name), tick))

    def job_new(self, tick, name, f):
        tl, life, pool_open = self.tl, self.life, self.pool_open
        jid = f.get("job_id")
        life[jid] = {"name": name, "born": tick, "died": None, "end_how": None,
                     "coreset": f.get("coreset"), "vac": f.get("vac"), "prio": f.get("prio")}
        tl.prio_changes.append({"tick": tick, "job_id": jid, "name": name, "old": None, "new": f.get("prio")})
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

    def _job_gone(self, tick, name, f, how):
        life = self.life
        jid = f.get("job_id")
        if jid in life and life[jid]["died"] is None:
            life[jid]["died"] = tick
            life[jid]["end_how"] = how
            if jid in self.sleep_open:
                self.sleeps.setdefault(jid, []).append((self.sleep_open.pop(jid), tick))
            for key in [k for k in self.pool_open if k[2] == jid]:
                s = self.pool_open.pop(key)
                (self.tl.coresets if key[0] == "coreset" else self.tl.vacs).setdefault(key[1], []).append(
                    (s, tick, life[jid]["name"], jid))

    def job_end(self, tick, name, f):
        self._job_gone(tick, name, f, "job_end")

    def flush(self, tick, name, f):
        self._job_gone(tick, name, f, "flush")

    def sleep(self, tick, name, f):
        self.sleep_open[f.get("job_id")] = tick

    def wake(self, tick, name, f):
        jid = f.get("job_id")
        if jid in self.sleep_open:
            self.sleeps.setdefault(jid, []).append((self.sleep_open.pop(jid), tick))

    def prio(self, tick, name, f):
        jid = f.get("job_id")
        self.tl.prio_changes.append({"tick": tick, "job_id": jid,
                                     "name": self.life.get(jid, {}).get("name", name),
                                     "old": f.get("old"), "new": f.get("new")})
        if jid in self.life:
            self.life[jid]["prio"] = f.get("new")

    def pools(self, tick, name, f):
        for k in ("coresets", "vacs", "tasks"):
            self.counters[k].append((tick, f.get(k)))

    def tloss(self, tick, name, f):
        self.counters["tloss_pct"].append((tick, 100.0 * float(f.get("fraction") or 0.0)))

    def throttle(self, tick, name, f):
        self.counters["throttle_pct"].append((tick, f.get("fc_pct")))

    def p66_test(self, tick, name, f):
        p = {"tick": tick, "job_id": f.get("job_id"), "elapsed_cs": f.get("elapsed_cs"),
             "ok": bool(f.get("ok")), "omitted": False, "alarm": False, "old_cntthrot": None}
        self.tl.passes.append(p)
        self.last_test[f.get("job_id")] = p

    def omission(self, tick, name, f):
        p = self.last_test.get(f.get("job_id"))
        if p is None or p["omitted"]:
            p = {"tick": tick, "job_id": f.get("job_id"), "elapsed_cs": None, "ok": False,
                 "omitted": False, "alarm": False, "old_cntthrot": None}
            self.tl.passes.append(p)
        p["omitted"] = True
        p["alarm"] = bool(f.get("alarm"))
        p["old_cntthrot"] = f.get("old_cntthrot")

    def program(self, tick, name, f):
        self.program = name

    def holders(self, tick, name, f):
        try:
            self.holders = (tick, name, holders_dict((f.get("coresets") or (), f.get("vacs") or ())))
        except (TypeError, ValueError):  # a malformed record: the alarm shows no holders
            self.holders = None

    def alarm(self, tick, name, f):
        """An alarm instant carries the program it fell in and, for a pool alarm, its holders."""
        f["program"] = self.program
        if self.holders is not None and self.holders[:2] == (tick, name):
            f["holders"] = self.holders[2]
        self.holders = None

    HANDLERS = {"program": program, "holders": holders, "alarm": alarm,
                "hold": hold, "task_run": task_run, "task_end": task_end, "rupt": rupt, "rupt_end": rupt_end,
                "job_new": job_new, "job_end": job_end, "flush": flush, "sleep": sleep, "wake": wake,
                "prio": prio, "pools": pools, "tloss": tloss, "throttle": throttle, "p66_test": p66_test,
                "omission": omission}

    # --- the end of the trace ----------------------------------------------------------------
    def finish(self) -> Timeline:
        self._close_open(self.tl.end_tick)
        self._job_states(self.tl.end_tick)
        self._clip_to_window()
        return self.tl

    def _close_open(self, end: int) -> None:
        tl, cur = self.tl, self.cur
        if cur is not None and end > cur[0]:
            self.cpu_raw.append((cur[0], end, cur[1], cur[2], cur[3]))
        for (name, _), s in self.task_open.items():
            tl.tasks.setdefault(name, []).append((s, end))
        for name, s in self.rupt_open.items():
            tl.rupts.setdefault(name, []).append((s, end))
        for key, s in self.pool_open.items():
            jid = key[2]
            (tl.coresets if key[0] == "coreset" else tl.vacs).setdefault(key[1], []).append(
                (s, end, self.life[jid]["name"], jid))
        for jid, s in self.sleep_open.items():
            self.sleeps.setdefault(jid, []).append((s, end))

    def _job_states(self, end: int) -> None:
        """Job state segments: run (from the CPU track), sleep, and ready for the rest of the lifetime."""
        tl, cpu_raw = self.tl, self.cpu_raw
        running: dict = {}
        for s, e, name, level, jid in cpu_raw:
            if cpu_class(name, level) == "job" and jid is not None and jid != -1:
                running.setdefault(jid, []).append((s, e))
        for jid, info in self.life.items():
            born, died = info["born"], info["died"] if info["died"] is not None else end
            marks = [(s, e, "run") for s, e in running.get(jid, [])]
            marks += [(s, e, "sleep") for s, e in self.sleeps.get(jid, [])]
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
            if jid not in self.life:
                nm = next((c[2] for c in cpu_raw if c[4] == jid), f"job{jid}")
                tl.jobs.setdefault(nm, []).extend((s, e, "run", jid) for s, e in ivs)
        tl.job_info = self.life

    def _clip_to_window(self) -> None:
        tl = self.tl
        t0, t1 = tl.t0, tl.t1
        tl.cpu = [c for c in (_clip(iv, t0, t1) for iv in self.cpu_raw) if c]
        for d in (tl.jobs, tl.tasks, tl.rupts, tl.coresets, tl.vacs):
            for k in list(d):
                d[k] = sorted(c for c in (_clip(iv, t0, t1) for iv in d[k]) if c)
                if not d[k]:
                    del d[k]
        tl.instants = [i for i in tl.instants if t0 <= i[0] <= t1]
        tl.passes = [p for p in tl.passes if t0 <= p["tick"] <= t1]
        tl.prio_changes = [p for p in tl.prio_changes if t0 <= p["tick"] <= t1]
        for k, series in self.counters.items():
            before = [v for t, v in series if t < t0]
            inside = [(t, v) for t, v in series if t0 <= t <= t1]
            if before and (not inside or inside[0][0] > t0):
                inside.insert(0, (t0, before[-1]))
            if inside:
                tl.counters[k] = inside


def stolen_model(records, tloss: dict | None = None):
    """``(model, source)``: the run's stolen-time model (executive.stealing), from a header's
    ``checker.tloss`` description if given (source "header"), else rebuilt from the ``tloss`` records
    as steps of the recorded fraction (source "records"); ``(None, None)`` if nothing is stolen."""
    from executive.stealing import Constant, Profile, as_fraction

    if tloss:
        from ..check import tloss_from_description

        try:
            return tloss_from_description(tloss), "header"
        except (KeyError, TypeError, ValueError, ZeroDivisionError):
            pass                                      # a malformed description: use the records
    points: list = []
    for rec in records:
        if rec[1] == "tloss":
            f = fields_of(rec).get("fraction")
            try:
                fr = as_fraction(float(f or 0.0))
            except (TypeError, ValueError):
                continue
            if not 0 <= fr < 1:
                continue
            if points and points[-1][0] < rec[0]:
                points.append((rec[0], points[-1][1]))
            elif points and points[-1][0] == rec[0]:
                points.pop()
            points.append((rec[0], fr))
    if not points or all(f == 0 for _, f in points):
        return None, None
    if len(points) == 1 or all(f == points[0][1] for _, f in points):
        return Constant(points[0][1]), "records"
    return Profile(points), "records"


def _stolen_segments(tl: Timeline, model) -> None:
    """Fill ``tl.stolen``: bursts one by one (up to MAX_BURSTS), else stretches of the smooth model
    between its changes (a ramp every 2 s), each with its exact stolen fraction."""
    from executive.clock import TICKS_PER_SECOND
    from executive.stealing import Bursts

    t0, t1 = tl.t0, tl.t1
    if model is None or t1 <= t0:
        return
    if isinstance(model, Bursts):
        tl.stolen_kind = "bursts"
        if model.b == 0:
            return
        k = max(0, (t0 - model.phase) // model.period)
        first = model.phase + k * model.period
        if (t1 - first) // model.period + 1 <= MAX_BURSTS:
            s = first
            while s < t1:
                a, b = max(s, t0), min(s + model.b, t1)
                if b > a:
                    tl.stolen.append((a, b, 1.0))
                s += model.period
            return
        edges = list(range(t0, t1, 2 * TICKS_PER_SECOND)) + [t1]
    else:
        tl.stolen_kind = "smooth"
        edges = sorted({t0, t1} | {int(t) for t, _ in model.changes() if t0 < t < t1})
    for a, b in zip(edges, edges[1:]):
        stolen = tl.stolen_ticks(a, b)
        if stolen > 0:
            tl.stolen.append((a, b, stolen / (b - a)))


def build(records, t_from: int | None = None, t_to: int | None = None, tloss: dict | None = None) -> Timeline:
    """The timeline of `records` between ticks t_from and t_to (default: the whole trace).

    ``tloss``: the header's ``checker.tloss`` description of the run's stolen-time model (optional;
    without it the model is rebuilt from the ``tloss`` records)."""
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
    builder = _Builder(Timeline(t0, t1, end_tick=end))
    builder.read(records)
    tl = builder.finish()
    tl.tloss_model, tl.stolen_source = stolen_model(records, tloss)
    _stolen_segments(tl, tl.tloss_model)
    return tl


def first_seen_order(d: dict) -> list:
    """Keys of a track dict in order of their first interval."""
    return sorted(d, key=lambda k: (d[k][0][0] if d[k] else 0, str(k)))
