"""Scheduling invariants of the LGC machine, checked on an event trace (issue 6).

The library reads nothing but the trace: a list of records ``(tick, kind, name, data)`` as
``executive.trace`` defines them (kept in ``Trace.records``, or read back with
``executive.tracefile.load_trace``).  Every checker returns a list of ``Violation`` s, each with the
tick where it happened, a one-line message and the records involved.

**Detail tracing is required.**  The checkers reconstruct the processor holder, the job states and
the pools from the detail kinds (``hold``, ``dispatch``, ``rupt``/``rupt_end``, ``inhint``/``relint``,
``task_run``, ``pools``), so the trace must come from a run with ``Trace(detail=True)``.  ``check``
raises ``NoDetailError`` when it is given a summary-only trace.

Usage::

    from executive.invariants import check
    for v in check(trace.records, tloss=model, too_few=3):
        print(v)

One function per invariant (all take ``records`` and keyword options, and ignore options they do
not use):

- ``time_monotonic``      ticks never decrease;
- ``account_balance``     busy + idle + stolen = elapsed (the ``account`` record); with ``tloss``
                          also stolen = elapsed - P(elapsed) and idle = the DUMMYJOB hold intervals;
- ``one_holder``          one processor holder at a time: the ``hold`` records agree with the open
                          interrupt, the DAP jask and the running job;
- ``switch_points``       no job switch except at a check point (CHANG, only to a strictly more
                          urgent job), PRIOCHNG, ENDOFJOB, JOBSLEEP, or out of the idle loop;
- ``most_urgent``         the dispatched job is the most urgent ready job at every dispatch; with
                          ``max_check_gap`` (processor ticks) also: a job that stays on the processor
                          while a more urgent job waits is displaced within that much processor time;
- ``pool_limits``         at most 8 core sets, 5 VACs, 9 tasks; 31201/31202/31203 exactly when the
                          VAC / core-set / task pool is full;
- ``readaccs_period``     READACCS due exactly every 2 s (a restart starts a new chain: REREADAC);
- ``rodcomp_exclusive``   at most one job inside RODCOMP (only with ``rodcomp_exclusive=True``: for
                          revisions that promise it, LM131R1 and later with PRIO23);
- ``rule_01466``          with ``too_few``: an omission raises 01466 iff at most TOOFEW throttlings
                          completed since P66 began or since the previous omission (CNTTHROT
                          survives a restart);
- ``no_nesting``          interrupts do not nest (a restart's GOJAM code counts as one);
- ``inhint_exclusive``    while a job holds INHINT nothing else runs (only counters steal cycles).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .clock import TICKS_PER_CS
from .data_tables import machine_constants

_MACHINE = machine_constants()
PRIO_SHIFT: int = _MACHINE["priority_word"]["prio_shift"]
"""The nominal priority (PRIOnn) sits above the low 9 bits of the priority word (machine.toml)."""
NOVAC_LOW9: int = _MACHINE["priority_word"]["novac_low9"]
"""The low 9 bits of a NOVAC job's priority word; VACRLEAS makes a job NOVAC (machine.toml)."""
DEFAULT_POOLS: tuple[int, int, int] = (_MACHINE["pools"]["core_sets"], _MACHINE["pools"]["vac_areas"],
                                       _MACHINE["pools"]["waitlist_tasks"])
"""Core sets, VAC areas, waitlist tasks (machine.toml [pools])."""
READACCS_PERIOD: int = 200 * TICKS_PER_CS
"""READACCS's VARDELAY 2SECS: 200 cs (LM131R1 SERVICER READACCS); a trace header gives its own."""
DETAIL_KINDS = frozenset({"hold", "dispatch", "rupt", "rupt_end", "jask_end", "pools", "task_run"})


class NoDetailError(ValueError):
    """The trace holds no detail records: it was recorded with ``Trace(detail=False)``."""


@dataclass(frozen=True)
class Violation:
    """One broken invariant: which, when (tick), what, and the trace records involved."""

    name: str
    tick: int
    message: str
    records: tuple = field(default=(), compare=False)

    def __str__(self) -> str:
        return f"{self.name} at tick {self.tick}: {self.message}"


def _rec(r) -> tuple:
    """A record as a tuple with a tuple of data (JSON gives lists)."""
    t, k, n, d = r
    return (t, k, n, tuple(d))


# ------------------------------------------------------------------ shared job-state replay
class _Jobs:
    """Job states rebuilt from job_new/prio/sleep/wake/job_end/flush/dispatch/vacrleas/restart."""

    def __init__(self, prio_shift: int = PRIO_SHIFT, novac_low9: int = NOVAC_LOW9):
        self.prio_shift = prio_shift
        self.low9 = (1 << prio_shift) - 1
        self.novac_low9 = novac_low9
        self.word: dict[int, int] = {}
        self.name: dict[int, str] = {}
        self.vac: dict[int, int] = {}
        self.asleep: set[int] = set()
        self.running: int = -1            # the job in core set 0 that holds level 3, -1: none/idle
        self.born: dict[int, tuple] = {}

    def active(self):
        return [j for j in self.word if j not in self.asleep]

    def apply(self, r) -> None:
        t, k, n, d = r
        if k == "job_new":
            jid = d[0]
            self.word[jid] = d[4]
            self.vac[jid] = d[2]
            self.name[jid] = n
            self.born[jid] = r
        elif k == "prio":
            jid = d[0]
            if jid in self.word:
                self.word[jid] = (d[2] << self.prio_shift) | (self.word[jid] & self.low9)
        elif k == "sleep":
            self.asleep.add(d[0])
            if self.running == d[0]:
                self.running = -1
        elif k == "wake":
            self.asleep.discard(d[0])
        elif k in ("job_end", "flush"):
            jid = d[0]
            self.word.pop(jid, None)
            self.vac.pop(jid, None)
            self.asleep.discard(jid)
            if self.running == jid:
                self.running = -1
        elif k == "dispatch":
            self.running = d[0]
        elif k == "vacrleas":
            jid = d[0]
            if jid in self.word:
                self.vac[jid] = 0
                self.word[jid] = (self.word[jid] & ~self.low9) | self.novac_low9
        elif k == "restart":
            self.word.clear()
            self.vac.clear()
            self.asleep.clear()
            self.running = -1


class _Processor:
    """Who holds the processor above the jobs, rebuilt from rupt/rupt_end/hold/jask_end/restart: the
    open interrupt (``open``: its ``rupt`` record, or the ``restart`` record while the restart code,
    vector GOJAM, runs; ``vector``: its name) and whether the DAP jask (level 2) has not ended."""

    __slots__ = ("open", "vector", "jask")

    def __init__(self):
        self.open = None
        self.vector = None
        self.jask = False

    def apply(self, r) -> None:
        k = r[1]
        if k == "rupt":
            self.open, self.vector = r, r[2]
        elif k == "rupt_end":
            self.open = self.vector = None
        elif k == "restart":
            self.open, self.vector, self.jask = r, "GOJAM", False
        elif k == "jask_end":
            self.jask = False
        elif k == "hold" and r[3][0] == 2:
            self.jask = True


def _has_detail(records) -> bool:
    return any(r[1] in DETAIL_KINDS for r in records)


# ------------------------------------------------------------------ checkers
def time_monotonic(records, **_) -> list[Violation]:
    """Record ticks never decrease (time never goes backwards)."""
    out = []
    prev = None
    for r in records:
        if prev is not None and r[0] < prev[0]:
            out.append(Violation("time_monotonic", r[0], f"tick {r[0]} after tick {prev[0]}", (prev, r)))
        prev = r
    return out


def account_balance(records, tloss=None, require_account=True, **_) -> list[Violation]:
    """The ``account`` record: busy + idle + stolen = elapsed exactly, elapsed = its tick, none negative.

    With ``tloss`` (the run's TLOSS model) also: stolen = elapsed - P(elapsed), and idle = the processor
    time of the DUMMYJOB ``hold`` intervals (needs detail tracing).
    """
    out = []
    acc = [r for r in records if r[1] == "account"]
    if not acc:
        if require_account:
            t = records[-1][0] if records else 0
            out.append(Violation("account_balance", t, "no account record (the run was not finished)"))
        return out
    if len(acc) > 1:
        out.append(Violation("account_balance", acc[1][0], "more than one account record", tuple(acc)))
    a = acc[-1]
    busy, idle, stolen, elapsed = a[3][:4]
    if min(busy, idle, stolen) < 0:
        out.append(Violation("account_balance", a[0], f"negative total in {a[3]}", (a,)))
    if busy + idle + stolen != elapsed:
        out.append(Violation("account_balance", a[0],
                             f"busy {busy} + idle {idle} + stolen {stolen} = {busy + idle + stolen} "
                             f"!= elapsed {elapsed}", (a,)))
    if elapsed != a[0]:
        out.append(Violation("account_balance", a[0], f"elapsed {elapsed} != account tick {a[0]}", (a,)))
    if tloss is not None:
        if stolen != elapsed - tloss.P(elapsed):
            out.append(Violation("account_balance", a[0],
                                 f"stolen {stolen} != elapsed - P(elapsed) = {elapsed - tloss.P(elapsed)}", (a,)))
        holds = [r for r in records if r[1] == "hold" and r[0] <= a[0]]
        if holds:
            got = 0
            for h, nxt in zip(holds, holds[1:] + [a]):
                if h[2] == "DUMMYJOB":
                    got += tloss.P(nxt[0]) - tloss.P(h[0])
            if got != idle:
                out.append(Violation("account_balance", a[0],
                                     f"idle {idle} != processor time of the DUMMYJOB holds {got}", (a,)))
    return out


def no_nesting(records, **_) -> list[Violation]:
    """Interrupts do not nest: every ``rupt`` finds no interrupt open; ``rupt_end`` closes the open one.

    A ``restart`` abandons the open interrupt and opens the restart code (vector GOJAM), which its
    ``rupt_end`` closes.
    """
    out = []
    cpu = _Processor()
    for r in records:
        k = r[1]
        if k == "rupt" and cpu.open is not None:
            out.append(Violation("no_nesting", r[0], f"interrupt {r[2]} taken while {cpu.vector} is in progress",
                                 (cpu.open, r)))
        elif k == "rupt_end" and (cpu.open is None or cpu.vector != r[2]):
            what = "none" if cpu.open is None else cpu.vector
            out.append(Violation("no_nesting", r[0], f"end of interrupt {r[2]} while {what} is open",
                                 (r,) if cpu.open is None else (cpu.open, r)))
        cpu.apply(r)
    return out


def one_holder(records, prio_shift=PRIO_SHIFT, novac_low9=NOVAC_LOW9, **_) -> list[Violation]:
    """One processor holder at a time, and the ``hold`` records say which (needs detail tracing).

    While an interrupt (or the restart code) is open only level-1 holders appear; a level-2 holder
    (the DAP jask) only outside interrupts; a level-3 holder only for the running job (the last
    dispatched, still alive) and only when no interrupt or jask holds; DUMMYJOB (level 4) only with no
    job running and nothing else holding.
    """
    out = []
    jobs = _Jobs(prio_shift, novac_low9)
    cpu = _Processor()
    for r in records:
        t, k, n, d = r
        if k == "hold":
            level, jid = d[0], d[1]
            if level == 1:
                if cpu.open is None:
                    out.append(Violation("one_holder", t, f"interrupt-level holder {n} with no interrupt open", (r,)))
            elif cpu.open is not None:
                out.append(Violation("one_holder", t, f"{n} (level {level}) holds the processor while "
                                     f"{cpu.open[2]} is in progress", (cpu.open, r)))
            if level not in (1, 2):
                if cpu.jask:
                    out.append(Violation("one_holder", t, f"{n} (level {level}) holds the processor while "
                                         "the DAP jask has not ended", (r,)))
                if level == 3:
                    if jid != jobs.running or jid not in jobs.word:
                        out.append(Violation("one_holder", t, f"{n} (job {jid}) holds level 3 but the running "
                                             f"job is {jobs.running}", (r,)))
                elif level == 4 and n == "DUMMYJOB" and jobs.running != -1 and jobs.running in jobs.word:
                    out.append(Violation("one_holder", t, f"DUMMYJOB holds while job {jobs.running} is running",
                                         (r,)))
        cpu.apply(r)
        jobs.apply(r)
    return out


_HOWS = {"CHANG", "PRIOCHNG", "ENDOFJOB", "JOBSLEEP", "IDLE", "DIRECT"}


def switch_points(records, prio_shift=PRIO_SHIFT, novac_low9=NOVAC_LOW9, **_) -> list[Violation]:
    """No job switch except at a check point or PRIOCHNG/ENDOFJOB/JOBSLEEP (``dispatch`` records' how).

    - CHANG: the outgoing job is still running and the new job's priority word is strictly greater;
    - PRIOCHNG: at the tick of the outgoing job's ``prio`` record, to a strictly greater word;
    - ENDOFJOB / JOBSLEEP: right after the outgoing job's ``job_end`` / ``sleep``;
    - IDLE / DIRECT: only from the idle loop (no job running);
    - never while an interrupt, the restart code or the DAP jask holds the processor.
    """
    out = []
    jobs = _Jobs(prio_shift, novac_low9)
    cpu = _Processor()
    last = {}                      # job id -> last record of kinds prio/job_end/sleep
    for r in records:
        t, k, n, d = r
        if k in ("prio", "job_end", "sleep"):
            last[d[0]] = r
        elif k == "dispatch":
            jid, prev, how = d[0], d[1], d[2]
            bad = None
            if how not in _HOWS:
                bad = f"unknown switch {how!r}"
            elif cpu.open is not None:
                bad = f"job switch ({how}) while {cpu.open[2]} is in progress"
            elif cpu.jask:
                bad = f"job switch ({how}) while the DAP jask holds the processor"
            elif jid not in jobs.word:
                bad = f"dispatch of job {jid}, which does not exist"
            elif jid in jobs.asleep:
                bad = f"dispatch of job {jid}, which is asleep"
            elif how == "CHANG":
                if prev != jobs.running or prev not in jobs.word:
                    bad = f"CHANG from job {prev}, which is not the running job"
                elif not jobs.word[jid] > jobs.word[prev]:
                    bad = (f"CHANG to job {jid} (word {jobs.word[jid]:o}) that is not strictly more urgent "
                           f"than job {prev} (word {jobs.word[prev]:o})")
            elif how == "PRIOCHNG":
                p = last.get(prev)
                if p is None or p[1] != "prio" or p[0] != t:
                    bad = f"PRIOCHNG switch from job {prev} without its PRIOCHNG at this tick"
                elif prev in jobs.word and not jobs.word[jid] > jobs.word[prev]:
                    bad = f"PRIOCHNG switch to job {jid} that is not strictly more urgent than job {prev}"
            elif how in ("ENDOFJOB", "JOBSLEEP"):
                want = "job_end" if how == "ENDOFJOB" else "sleep"
                p = last.get(prev)
                if p is None or p[1] != want or p[0] != t:
                    bad = f"{how} switch from job {prev} without its {want} at this tick"
            elif how in ("IDLE", "DIRECT"):
                if jobs.running != -1 and jobs.running in jobs.word and jobs.running not in jobs.asleep:
                    bad = f"{how} dispatch while job {jobs.running} is running"
            if bad:
                out.append(Violation("switch_points", t, bad, (r,)))
        cpu.apply(r)
        jobs.apply(r)
    return out


def most_urgent(records, max_check_gap=None, tloss=None, prio_shift=PRIO_SHIFT, novac_low9=NOVAC_LOW9,
                **_) -> list[Violation]:
    """The running job is the most urgent ready job except between check points.

    Always: at every ``dispatch`` the dispatched job's priority word is >= that of every other active
    (not sleeping) job.  With ``max_check_gap`` (processor ticks: the longest stretch of the workload's
    job code without a NEWJOB check, including the Executive's switch overhead), also: once a strictly
    more urgent job is ready, the running job gives up the processor (switch, PRIOCHNG, ENDOFJOB,
    JOBSLEEP) within ``max_check_gap`` ticks of its own processor time (measured on the ``hold``
    records through ``tloss.P``; without ``tloss`` wall ticks are used, which is right only with no
    TLOSS).  Needs detail tracing.
    """
    out = []
    jobs = _Jobs(prio_shift, novac_low9)
    P = tloss.P if tloss is not None else (lambda x: x)
    waiting_since = None           # tick a more urgent job became ready while the running job held on
    used = 0                       # running job's processor ticks since then
    holding = None                 # tick the running job's current level-3 hold interval began
    flagged = False

    def more_urgent_waiting():
        rj = jobs.running
        if rj == -1 or rj not in jobs.word or rj in jobs.asleep:
            return False
        w = jobs.word[rj]
        return any(jobs.word[j] > w for j in jobs.active() if j != rj)

    for r in records:
        t, k, n, d = r
        if holding is not None and t > holding:
            used += P(t) - P(holding)
            holding = t
        if max_check_gap is not None and waiting_since is not None and not flagged and used > max_check_gap:
            flagged = True
            out.append(Violation("most_urgent", t,
                                 f"job {jobs.running} {jobs.name.get(jobs.running)} ran {used} processor ticks "
                                 f"(> {max_check_gap}) past a NEWJOB check while a more urgent job waited "
                                 f"since tick {waiting_since[0]}", (waiting_since, r)))
        if k == "dispatch":
            jid = d[0]
            if jid in jobs.word:
                w = jobs.word[jid]
                better = [j for j in jobs.active() if j != jid and jobs.word[j] > w]
                if better:
                    b = max(better, key=jobs.word.__getitem__)
                    out.append(Violation("most_urgent", t,
                                         f"dispatched job {jid} {jobs.name.get(jid)} (word {w:o}) while job {b} "
                                         f"{jobs.name.get(b)} (word {jobs.word[b]:o}) is ready",
                                         (r, jobs.born[b])))
        jobs.apply(r)
        if k == "hold":
            holding = t if (d[0] == 3 and d[1] == jobs.running and jobs.running != -1) else None
        if max_check_gap is None:
            continue
        if k in ("dispatch", "prio", "job_end", "sleep", "restart", "flush"):
            waiting_since, used, flagged = None, 0, False
        if waiting_since is None:
            if more_urgent_waiting():
                waiting_since, used, flagged = r, 0, False
        elif not more_urgent_waiting():
            waiting_since, used, flagged = None, 0, False
    return out


# the pool each BAILOUT code names (0 core sets, 1 VACs, 2 waitlist tasks), for every alarm table of
# machine.toml: 31202/31201/31203 and Luminary 099's 01202/01201/01203
_POOL_ALARMS = {f"{_MACHINE[table][key]:05o}": pool for table in ("alarms", "alarms_4digit")
                for pool, key in enumerate(("no_coreset", "no_vac", "waitlist_full"))}
_POOL_NAMES = ("core sets", "VACs", "waitlist tasks")


def pool_limits(records, pools=DEFAULT_POOLS, **_) -> list[Violation]:
    """Pools within 8 core sets, 5 VACs, 9 tasks; 31202/31201/31203 exactly when that pool is full.

    Occupancy is rebuilt from job_new/job_end/flush (core sets, VACs) and task_sched/task_run/
    task_flush (tasks); where the trace carries ``pools`` records they must agree.  An alarm 31201
    (no VAC) needs 5 VACs in use, 31202 (no core set) 8 core sets, 31203 (waitlist full) 9 tasks.
    Needs detail tracing (``task_run``).
    """
    out = []
    sets = 0
    vacs = 0
    vac_of = {}
    tasks = set()
    limits = tuple(pools)
    for r in records:
        t, k, n, d = r
        if k == "job_new":
            sets += 1
            vac_of[d[0]] = d[2]
            vacs += 1 if d[2] else 0
        elif k in ("job_end", "flush"):
            if d[0] in vac_of:
                sets -= 1
                vacs -= 1 if vac_of.pop(d[0]) else 0
        elif k == "vacrleas":
            if vac_of.get(d[0]):
                vac_of[d[0]] = 0
                vacs -= 1
        elif k == "task_sched":
            tasks.add(d[0])
        elif k in ("task_run", "task_flush"):
            tasks.discard(d[0])
        elif k == "restart":
            sets, vacs, vac_of, tasks = 0, 0, {}, set()
        elif k == "pools":
            if (d[0], d[1], d[2]) != (sets, vacs, len(tasks)):
                out.append(Violation("pool_limits", t, f"pools record says {tuple(d[:3])} but the trace gives "
                                     f"{(sets, vacs, len(tasks))}", (r,)))
        elif k == "alarm" and n in _POOL_ALARMS:
            i = _POOL_ALARMS[n]
            have = (sets, vacs, len(tasks))[i]
            if have != limits[i]:
                out.append(Violation("pool_limits", t, f"alarm {n} with {have} of {limits[i]} {_POOL_NAMES[i]} "
                                     "in use (not exhausted)", (r,)))
        for i, have in enumerate((sets, vacs, len(tasks))):
            if have > limits[i]:
                out.append(Violation("pool_limits", t, f"{have} {_POOL_NAMES[i]} in use (limit {limits[i]})", (r,)))
    return out


def readaccs_period(records, readaccs_period=READACCS_PERIOD, ticks_per_cs=TICKS_PER_CS,
                    names=("READACCS", "REREADAC"), **_) -> list[Violation]:
    """READACCS runs exactly every 2 s of TIME3: each run re-schedules itself with VARDELAY 2SECS, and
    the next run is due exactly 200 cs after the TIME3 count at that VARDELAY, and runs as due.

    The WAITLIST delay counts from the current TIME3 value (centiseconds, WAITLIST.agc), so a READACCS
    whose VARDELAY comes more than a whole centisecond after its due time moves its successor by those
    whole centiseconds: successive runs are due ``period`` + that lateness apart, never less, never
    otherwise.  A restart starts a new chain (the REREADAC re-creation, due after TBASE5 or in 10 ms),
    so the first run after a restart is not compared with the last one before it.  Needs detail tracing.
    """
    period, cs = readaccs_period, ticks_per_cs
    out = []
    prev = None          # the previous run of the chain (task_run record)
    sched = {}           # task_id -> its task_sched record
    cont = None          # the task_sched made during the previous run (its VARDELAY continuation)
    running = None       # task_id of the chain's task now running
    for r in records:
        k = r[1]
        if k == "restart":
            prev = cont = running = None
            sched.clear()
        elif k == "task_sched" and r[2] in names:
            sched[r[3][0]] = r
            if running is not None:
                cont = r
        elif k == "task_end" and r[2] in names:
            running = None
        elif k == "task_run" and r[2] in names:
            tid, due = r[3][0], r[3][1]
            s = sched.pop(tid, None)
            bad = None
            if s is not None and s[3][1] != due:
                bad = f"{r[2]} runs as due at tick {due} but was scheduled due at tick {s[3][1]}"
            elif prev is not None:
                if cont is None or s is None or cont[3][0] != tid:
                    bad = f"{r[2]} (task {tid}) is not the continuation of the previous READACCS"
                elif s[3][2] * cs != period:
                    bad = f"{r[2]} re-scheduled with a {s[3][2]}-cs delay (not {period // cs} cs)"
                else:
                    want = (s[0] // cs) * cs + period
                    if due != want:
                        bad = (f"{r[2]} due {due - prev[3][1]} ticks after the previous one (not {period} "
                               f"+ {want - period - prev[3][1]} of whole-centisecond lateness)")
            if bad is not None:
                out.append(Violation("readaccs_period", r[0], bad, tuple(x for x in (prev, cont, r) if x)))
            prev, cont, running = r, None, tid
    return out


def rodcomp_exclusive(records, **_) -> list[Violation]:
    """At most one job in RODCOMP: between a job's ``rodcomp`` 'enter' and its 'throttle' (or its end,
    flush or a restart) no other job enters.  Only for revisions that promise it (PRIO23 in RODCOMP)."""
    out = []
    inside = {}
    for r in records:
        t, k, n, d = r
        if k == "rodcomp":
            if d[1] == "enter":
                others = [x for j, x in inside.items() if j != d[0]]
                if others:
                    out.append(Violation("rodcomp_exclusive", t, f"job {d[0]} {n} enters RODCOMP while job "
                                         f"{others[0][3][0]} {others[0][2]} is inside", (others[0], r)))
                inside[d[0]] = r
            else:
                inside.pop(d[0], None)
        elif k in ("job_end", "flush"):
            inside.pop(d[0], None)
        elif k == "restart":
            inside.clear()
    return out


def rule_01466(records, too_few=None, **_) -> list[Violation]:
    """The 01466 rule (LM131R1 and later; needs ``too_few``, the pad-loaded TOOFEW, else nothing is
    checked): an omission raises alarm 01466 iff at most TOOFEW throttlings completed since P66 began
    (its first ``p66_test``) or since the previous omission.  CNTTHROT survives a restart, so restarts
    do not reset the count.  Each omission's ``alarm`` flag and ``old_cntthrot`` (= count - TOOFEW,
    -0 for zero) must agree, and an 01466 ``alarm`` record must follow exactly the flagged omissions
    (before the next omission or p66_test)."""
    if too_few is None:
        return []
    out = []
    started = False
    count = 0
    expect = None                 # the last omission that must be followed by its 01466
    for r in records:
        t, k, n, d = r
        if k == "p66_test":
            if expect is not None:
                out.append(Violation("rule_01466", t, "omission flagged for 01466 but no 01466 alarm followed",
                                     (expect,)))
                expect = None
            started = True
        elif k == "throttle" and started:
            count += 1
        elif k == "omission":
            if expect is not None:
                out.append(Violation("rule_01466", t, "omission flagged for 01466 but no 01466 alarm followed",
                                     (expect,)))
                expect = None
            started = True
            want = count <= too_few
            old, flag = d[1], bool(d[2])
            if flag != want:
                out.append(Violation("rule_01466", t, f"omission after {count} throttlings (TOOFEW {too_few}) "
                                     f"{'raised' if flag else 'did not raise'} 01466", (r,)))
            if old is not None and old != count - too_few:
                out.append(Violation("rule_01466", t, f"old CNTTHROT {old} != {count} - TOOFEW {too_few}", (r,)))
            if flag:
                expect = r
            count = 0
        elif k == "alarm" and n == "01466":
            if expect is None:
                out.append(Violation("rule_01466", t, "alarm 01466 without an omission that calls for it", (r,)))
            expect = None
    return out


def inhint_exclusive(records, **_) -> list[Violation]:
    """Nothing runs while a job holds INHINT except counter increments (TLOSS): between a job's
    ``inhint`` and its ``relint`` (or its PRIOCHNG, which releases, its end, sleep or switch-out, or a
    restart) no interrupt is taken and no other activity holds the processor.  Needs detail tracing."""
    out = []
    cur = None                      # the inhint record in force
    for r in records:
        t, k, n, d = r
        if k == "inhint":
            cur = r
        elif cur is None:
            continue
        elif k == "relint" or (k in ("prio", "job_end", "sleep", "flush") and d[0] == cur[3][0]):
            cur = None
        elif k in ("restart", "dispatch"):
            cur = None
        elif k == "rupt":
            out.append(Violation("inhint_exclusive", t, f"interrupt {n} taken while job {cur[3][0]} {cur[2]} "
                                 "holds INHINT", (cur, r)))
            cur = None
        elif k == "hold" and not (d[0] == 3 and d[1] == cur[3][0]):
            out.append(Violation("inhint_exclusive", t, f"{n} holds the processor while job {cur[3][0]} {cur[2]} "
                                 "holds INHINT", (cur, r)))
            cur = None
    return out


CHECKS = {
    "time_monotonic": time_monotonic,
    "account_balance": account_balance,
    "one_holder": one_holder,
    "switch_points": switch_points,
    "most_urgent": most_urgent,
    "pool_limits": pool_limits,
    "readaccs_period": readaccs_period,
    "rodcomp_exclusive": rodcomp_exclusive,
    "rule_01466": rule_01466,
    "no_nesting": no_nesting,
    "inhint_exclusive": inhint_exclusive,
}


def check(records, *, only=None, skip=(), tloss=None, max_check_gap=None, too_few=None,
          rodcomp_exclusive=False, pools=DEFAULT_POOLS, readaccs=True, require_account=True,
          require_detail=True, readaccs_period=READACCS_PERIOD, ticks_per_cs=TICKS_PER_CS,
          prio_shift=PRIO_SHIFT, novac_low9=NOVAC_LOW9) -> list[Violation]:
    """Run the invariants on a detail trace; returns every violation, in tick order.

    ``only``/``skip``: names from ``CHECKS``.  ``tloss``: the run's TLOSS model (sharpens
    account_balance and most_urgent).  ``max_check_gap``: see ``most_urgent``.  ``too_few``: TOOFEW
    for the 01466 rule (None: not checked).  ``rodcomp_exclusive``: check it (revisions that promise
    one job in RODCOMP).  ``readaccs``: check the 2-s READACCS period.  The machine constants
    (``pools``, ``readaccs_period`` and ``ticks_per_cs`` in ticks, the priority word's ``prio_shift``
    and ``novac_low9``) default to machine.toml's; a trace header gives the ones it was recorded with.
    Raises ``NoDetailError`` on a trace recorded without detail (unless ``require_detail=False``).
    """
    recs = [_rec(r) for r in records]
    if require_detail and recs and not _has_detail(recs):
        raise NoDetailError("the trace has no detail records: record it with Trace(detail=True)")
    names = list(only) if only is not None else [n for n in CHECKS if n not in skip]
    if only is None:
        if not rodcomp_exclusive:
            names = [n for n in names if n != "rodcomp_exclusive"]
        if not readaccs:
            names = [n for n in names if n != "readaccs_period"]
    unknown = [n for n in names if n not in CHECKS]
    if unknown:
        raise KeyError(f"unknown invariant(s): {', '.join(unknown)}")
    opts = dict(tloss=tloss, max_check_gap=max_check_gap, too_few=too_few, pools=pools,
                require_account=require_account, readaccs_period=readaccs_period, ticks_per_cs=ticks_per_cs,
                prio_shift=prio_shift, novac_low9=novac_low9)
    out = []
    for n in names:
        out.extend(CHECKS[n](recs, **opts))
    out.sort(key=lambda v: v.tick)
    return out


def format_violations(violations, limit=50) -> str:
    """Violations as text, one per line (for ``tloss check``), at most ``limit`` of them."""
    lines = [str(v) for v in violations[:limit]]
    if len(violations) > limit:
        lines.append(f"... and {len(violations) - limit} more")
    return "\n".join(lines)
