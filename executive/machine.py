"""The LGC as a discrete-event machine: one processor, its interrupts, the Executive and the Waitlist.

Time is ``env.now``: integer ticks of the 1.024 MHz master clock (SimPy accepts ints; no float ever
enters the scheduling path).  SimPy provides the event heap; the processor itself is one state
machine driven by two kinds of events: the arrival of an interrupt request and the end of the piece
of work the current activity is doing.  Nothing is stepped: the end of a piece of work is computed
from the TLOSS model (``finish``), and a NEWJOB check point is only scheduled while a more urgent
job waits.

Who holds the processor, most urgent first (spec 3.1, 9.1):

0. counter increments (cycle stealing) - not an activity: the TLOSS model takes them out of every
   level's processor time;
1. interrupt code (``rupt``): T3 (Waitlist tasks), T4, the T5 front end, DOWNRUPT, MARKRUPT ...;
   interrupts do not nest, and a request waits while INHINT is set;
2. the DAP jask (``jask``): the rest of a T5RUPT after its front end, interruptible, ahead of jobs;
3. the Executive's running job (the one in core set 0) or the idle loop DUMMYJOB (``cur``).

The Executive (core sets, VACs, NEWJOB, NOVAC/FINDVAC, CHANG, PRIOCHNG, ENDOFJOB, JOBSLEEP/JOBWAKE),
the Waitlist (WAITLIST/TWIDDLE/VARDELAY/FIXDELAY/LONGCALL, T3RUPT, TASKOVER), alarms and the software
restart (ALARM, POODOO, BAILOUT -> ENEMA -> GOPROG3 and the restart groups) are methods of this one
class because they share the processor's state; each method names the listing routine it models.
The machine knows nothing of guidance: flight-program code comes in as generator functions (see
``executive.ops``) registered by name.
"""
from __future__ import annotations

import bisect

import simpy

from . import ops
from .activities import Activity, Job, PhaseEntry, PhaseItem, Restart, Task
from . import heap
from .heap import Wake as _Wake
from .ops import CHK, DELAY, END, INH, JASK, PRIO, REL, SLEEP, W
from .data_tables import Costs, machine_constants
from .trace import Trace

NEVER = 1 << 62
_HALF_NEVER = NEVER // 2


class Machine:
    """One LGC: processor, interrupts, Executive, Waitlist, alarms and restart, on a SimPy clock."""

    def __init__(self, tloss, trace: Trace | None = None, costs: Costs | None = None, env=None):
        c = machine_constants()
        self.K = c
        self.TPC = c["clock"]["ticks_per_cs"]
        self.TPS = c["clock"]["ticks_per_second"]
        self.env = env or simpy.Environment()
        self._push = heap.pusher(self.env)
        self.tl = tloss
        self._P = tloss.P
        self._finish = tloss.finish
        self._pt = -1                               # P(t) memo: the last tick asked and its P
        self._pv = 0
        self.trace = trace if trace is not None else Trace(detail=False)
        self._detail = self.trace.detail
        self.costs = costs or Costs()
        pools = c["pools"]
        self.n_sets = pools["core_sets"]
        self.n_vacs = pools["vac_areas"]
        self.n_tasks = pools["waitlist_tasks"]
        pw = c["priority_word"]
        self.prio_shift = pw["prio_shift"]
        self.vac_low9 = pw["vac_low9"]
        self.novac_low9 = pw["novac_low9"]
        self.codes = c["alarms"]
        self.order = c["interrupts"]["order"]["value"] if isinstance(c["interrupts"]["order"], dict) else c["interrupts"]["order"]
        self._rank = {v: i for i, v in enumerate(self.order)}
        ct = self.costs.ticks
        self._c = {k: ct(s, k) for (s, k) in self.costs.mct if s in ("executive", "waitlist", "interrupts")}
        self._gran = self._c["INTERP_CHECK"]
        # Executive state (spec 1.1): core set i holds a Job or None (PRIORITY = -0, free)
        self.sets: list[Job | None] = [None] * self.n_sets
        self.vacs = [False] * (self.n_vacs + 1)     # index 1..5: in use
        self.newjob = -1                            # -1: -0 (idle); 0: +0; k: switch to set k
        self.idle = Activity("IDLE", "DUMMYJOB", None, 4)
        self.idle.rem = NEVER
        self.cur: Activity = self.idle
        self.jask: Activity | None = None
        self.rupt: Activity | None = None
        self.pending: list[str] = []                # interrupt requests waiting, by hardware order
        # Waitlist (spec 2)
        self.tasks: list[Task] = []
        self._seq = 0
        self._t3_gen = 0
        # alarms and restart (spec 1.7)
        self.failreg = [0, 0, 0]
        self.prog_light = False
        self.phases: dict[int, PhaseEntry | None] = {g: None for g in range(1, 7)}
        self.tbase: dict[int, int] = {}
        self.restarts = 0
        self.on_restart = None                      # flight-program hook (GOPROG3 flag clearing)
        self.on_alarm = None
        # code registry: entry name -> generator function
        self.entries: dict[str, object] = {}
        # interrupt vector -> handler generator function, or an int: a handler that only takes that
        # many ticks of processor time
        self.vectors: dict[str, object] = {}
        # bookkeeping
        self._gen = 0
        self._ids = 0
        self._tids = 0
        self.idle_ticks = 0
        self._hold_last = None
        self.halted = False
        self._last_p = 0
        # the next tick at which a known interrupt request arrives (periodic counters, TIME3): a
        # job's end-of-work wake-up beyond it need not be queued, since that request will reschedule
        self._pnext: dict[str, int] = {}
        self._t3_at = NEVER
        self._horizon = NEVER
        self._suppressed = False
        self._fold_t = 0
        for t, f in self.tl.changes():
            # each TLOSS change is recorded at its own tick (records stay in tick order)
            if t <= self.env._now:
                self.trace.emit(self.env._now, "tloss", "TLOSS", float(f))
            else:
                self.env.timeout(t - self.env._now).callbacks.append(
                    lambda _e, f=float(f): self.trace.emit(self.env._now, "tloss", "TLOSS", f))

    # ------------------------------------------------------------------ time and processor
    @property
    def now(self) -> int:
        return self.env._now

    def time_cs(self) -> int:
        """TIME2/TIME1 in centiseconds, as the LGC reads it (truncated)."""
        return self.env._now // self.TPC

    def _top(self) -> Activity:
        return self.rupt or self.jask or self.cur

    def _charge(self) -> None:
        """Account the processor time the top activity has had since its interval began."""
        a = self.rupt or self.jask or self.cur
        now = self.env._now
        if now == self._pt:
            p = self._pv
        else:
            p = self._pv = self._P(now)
            self._pt = now
        dp = p - a.p0
        if dp:
            a.p0 = p
            pre = a.pre
            if pre:
                take = dp if dp < pre else pre
                a.pre = pre - take
                dp -= take
            if dp:
                if a is self.idle:
                    self.idle_ticks += dp
                else:
                    a.rem -= dp
                    a.done += dp

    def _begin(self, a: Activity) -> None:
        now = self.env._now
        if now == self._pt:
            a.p0 = self._pv
        else:
            a.p0 = self._pv = self._P(now)
            self._pt = now

    def _at_check(self, a: Activity) -> bool:
        """True if the running job stands at a NEWJOB check point of interpretive code."""
        return a.gran > 0 and a.done > 0 and a.done != a.skip and (a.rem == 0 or a.done % a.gran == 0)

    def _schedule(self, a: Activity) -> None:
        pre = a.pre
        if pre:
            target = pre
        else:
            target = a.rem
            gran = a.gran
            if gran and a is self.cur and self.newjob > 0:
                to_chk = gran - a.done % gran
                if to_chk < target:
                    target = to_chk
        env = self.env
        now = self._fold_t
        if now:
            # resuming after a cost-only interrupt accounted in one step (_take_interrupt)
            self._fold_t = 0
            a.p0 = self._P(now)
        else:
            now = env._now
        if self._detail:
            label = "EXEC" if pre else a.name
            if label != self._hold_last:
                self._hold_last = label
                self.trace.emit(now, "hold", label, a.level, a.id)
        if target >= _HALF_NEVER:
            self._gen += 1
            return
        t = self._finish(now, target)
        g = self._gen = self._gen + 1
        if t >= self._horizon and a is not self.rupt and not (a is self.cur and a.inhint):
            # the interrupt request queued for the horizon comes first and reschedules this work
            self._suppressed = True
            return
        self._suppressed = False
        self._push(t, _Wake(g, self._on_done))

    def _on_done(self, ev) -> None:
        if ev._value != self._gen or self.halted:
            return
        self._charge()
        self._go()

    def _can_take(self) -> bool:
        return bool(self.pending) and self.rupt is None and (self.jask is not None or not self.cur.inhint)

    def request(self, vector: str) -> None:
        """An interrupt request arrives (TIME3/4/5 overflow, DOWNRUPT, a key, the ROD switch ...)."""
        if self.halted:
            return
        if vector not in self.pending:
            self.pending.append(vector)
            if len(self.pending) > 1:
                self.pending.sort(key=self._rank.__getitem__)
        if self.rupt is None and (self.jask is not None or not self.cur.inhint):     # _can_take()
            self._charge()
            self._go()
        elif self._suppressed:
            self._charge()
            self._schedule(self.rupt or self.jask or self.cur)

    # ------------------------------------------------------------------ the dispatcher
    def _go(self) -> None:
        """Run the top activity until it needs processor time, then schedule the end of that work."""
        idle = self.idle
        while True:
            try:
                rupt = self.rupt
                if self.pending and rupt is None and (self.jask is not None or not self.cur.inhint):
                    self._take_interrupt()
                    continue
                a = rupt or self.jask or self.cur
                pre = a.pre
                if pre or a.rem > 0:
                    if a is self.cur:
                        if a.kind == "JOB":
                            if self.newjob > 0 and not pre and self._at_check(a):
                                self._chang()
                                continue
                        elif a is idle and self.newjob != -1 and not pre:
                            self._leave_idle()
                            continue
                    self._schedule(a)
                    return
                # the current operation is complete
                if a.gran and a is self.cur and self.newjob > 0 and a.kind == "JOB":
                    a.gran = 0
                    self._chang()
                    continue
                # advance the activity's code by one operation; work is the common case
                gen = a.gen
                if gen is None:                 # a cost-only interrupt handler has ended
                    self._rupt_end()
                    continue
                try:
                    op = gen.send(None)
                except StopIteration:
                    self._gen_end(a)
                    continue
                if op[0] == W:
                    a.rem = op[1]
                    a.gran = op[2]
                    a.done = 0
                    a.skip = -1
                    now = self.env._now          # _begin(a), written out: once per work operation
                    if now == self._pt:
                        a.p0 = self._pv
                    else:
                        a.p0 = self._pv = self._P(now)
                        self._pt = now
                    continue
                self._op(a, op)
            except Restart as r:
                self._enema(r)

    def _gen_end(self, a: Activity) -> None:
        """Activity ``a``'s code returned: RESUME, the end of the jask, or ENDOFJOB."""
        if a.kind == "RUPT":
            self._rupt_end()
        elif a.kind == "JASK":
            self._jask_end()
        else:
            self._endofjob()

    def _op(self, a: Activity, op: tuple) -> None:
        """Carry out an operation other than work (``_go`` handles work itself) that ``a`` yielded."""
        code = op[0]
        a.gran = 0
        if code == CHK:
            if a is self.cur and self.newjob > 0:
                self._chang()
        elif code == INH:
            a.inhint = True
            if self._detail and a.kind == "JOB":
                self.trace.emit(self.env._now, "inhint", a.name, a.id)
        elif code == REL:
            a.inhint = False
            if self._detail and a.kind == "JOB":
                self.trace.emit(self.env._now, "relint", a.name, a.id)
        elif code == PRIO:
            self._priochng(a, op[1])
        elif code == END:
            self._endofjob()
        elif code == SLEEP:
            self._jobsleep(op[1])
        elif code == JASK:
            self._to_jask(a)
        else:
            raise ValueError(f"{a.name}: operation {op!r} not allowed here")

    # ------------------------------------------------------------------ interrupts
    def _take_interrupt(self) -> None:
        v = self.pending.pop(0)
        fn = self.vectors.get(v)
        if v == "T5" and self.jask is not None:
            # PAXIS finds DAPZRUPT positive: the previous DAP pass is still running
            self.trace.emit(self.env._now, "dap_bailout", "T5")
            self._bailout(self.codes["dap_overrun"])
        if fn is None:
            return
        if fn.__class__ is int:
            # a handler that only takes processor time (DOWNRUPT, T4RUPT): no generator needed.  When
            # nothing else is queued before its end, it is accounted in one step: the interrupted
            # activity simply gets no processor time until then (same ticks, same records, one event less)
            env = self.env
            now = env._now
            top = self.jask or self.cur
            if (not self.pending and (top.pre or top.rem > 0)
                    and not (self.newjob > 0 and top is self.cur and top.kind == "JOB")
                    and not (top is self.idle and self.newjob != -1)):
                t_end = self._finish(now, fn)
                first = heap.next_time(env)
                if first is None or t_end < first:
                    if self._detail:
                        tr = self.trace
                        tr.emit(now, "rupt", v, v)
                        label = "RUPT:" + v
                        if label != self._hold_last:
                            tr.emit(now, "hold", label, 1, -1)
                            self._hold_last = label
                        tr.emit(t_end, "rupt_end", v, v)
                    self._fold_t = t_end
                    return
            r = Activity("RUPT", "RUPT:" + v, None, 1)
            r.rem = fn
        else:
            r = Activity("RUPT", "RUPT:" + v, fn(self), 1)
        r.vector = v
        r.inhint = True
        r.p0 = self._P(self.env._now)
        self.rupt = r
        if self._detail:
            self.trace.emit(self.env._now, "rupt", v, v)

    def _rupt_end(self) -> None:
        r = self.rupt
        self.rupt = None
        if self._detail:
            self.trace.emit(self.env._now, "rupt_end", r.vector, r.vector)
        self._begin(self._top())

    def _to_jask(self, a: Activity) -> None:
        if a is not self.rupt:
            raise ValueError("JASK outside an interrupt")
        a.kind = "JASK"
        a.level = 2
        a.name = "JASK:" + a.vector
        a.inhint = False
        self.rupt = None
        self.jask = a
        if self._detail:
            self.trace.emit(self.env._now, "rupt_end", a.vector, a.vector)

    def _jask_end(self) -> None:
        if self._detail:
            self.trace.emit(self.env._now, "jask_end", self.jask.vector, self.jask.vector)
        self.jask = None
        self._begin(self._top())

    def start_periodic(self, vector: str, period: int, first: int) -> None:
        """A counter that requests ``vector`` every ``period`` ticks from tick ``first`` on."""
        env = self.env
        push = self._push
        pnext = self._pnext

        def fire(ev, vector=vector, period=period):
            if self.halted:
                return
            t = pnext[vector] = env._now + period
            h = self._t3_at
            for x in pnext.values():
                if x < h:
                    h = x
            self._horizon = h
            push(t, _Wake(None, fire))
            pending = self.pending
            if not pending and self.rupt is None and (self.jask is not None or not self.cur.inhint):
                pending.append(vector)            # request(vector), its common case written out
                self._charge()
                self._go()
            else:
                self.request(vector)
        ev = self.env.timeout(first - self.env._now)
        ev.callbacks.append(fire)
        pnext[vector] = first
        self._set_horizon()

    def _set_horizon(self) -> None:
        h = self._t3_at
        for t in self._pnext.values():
            if t < h:
                h = t
        self._horizon = h

    def at(self, tick: int, fn, *args) -> None:
        """Call ``fn(*args)`` at ``tick`` (scenario events: crew inputs, TLOSS breakpoints)."""
        ev = self.env.timeout(max(0, tick - self.env._now))
        ev.callbacks.append(lambda _e: None if self.halted else fn(*args))

    # ------------------------------------------------------------------ Executive (spec 1)
    def _word_of(self, j: Job | None) -> int:
        """A core set's PRIORITY word as a signed number: -0 (free) and asleep (negative) lose."""
        if j is None:
            return -1
        return -j.word if j.asleep else j.word

    def _create(self, prio: int, name: str, findvac: bool, args: tuple, entry: str | None = None,
                fn=None) -> Job:
        """NOVAC / FINDVAC: reserve a VAC (FINDVAC), the lowest free core set, then SETLOC."""
        vac = 0
        if findvac:
            for n in range(1, self.n_vacs + 1):
                if not self.vacs[n]:
                    vac = n
                    break
            else:
                self._bailout(self.codes["no_vac"])
        for i in range(self.n_sets):
            if self.sets[i] is None:
                break
        else:
            self._bailout(self.codes["no_coreset"])
        if vac:
            self.vacs[vac] = True
        low9 = self.vac_low9[vac - 1] if vac else self.novac_low9
        word = (prio << self.prio_shift) | low9
        self._ids += 1
        job = Job(self._ids, name, prio, word, vac, entry or name, self.env._now)
        fn = fn or self.entries[entry or name]
        job.gen = fn(self, job, *args)
        self.sets[i] = job
        if i == 0:
            # SPECTEST: set 0 is free only while idle: the job starts directly (NUDIRECT)
            if self.newjob == -1:
                self.newjob = 0
            elif self.newjob > 0 and word > self._word_of(self.sets[self.newjob]):
                self.newjob = 0
        else:
            ref = self.sets[self.newjob] if self.newjob > 0 else self.sets[0]
            if word > self._word_of(ref):
                self.newjob = i
        tr = self.trace
        tr.emit(self.env._now, "job_new", name, job.id, i, vac, prio, word)
        if self._detail:
            self._pools()
        return job

    def _pools(self) -> None:
        self.trace.emit(self.env._now, "pools", "POOLS", sum(1 for s in self.sets if s is not None),
                        sum(self.vacs), len(self.tasks))

    def _scanned(self) -> int:
        """How many occupied core sets NOVAC3's lowest-first scan passes before a free one (its cost)."""
        n = 0
        for s in self.sets:
            if s is None:
                break
            n += 1
        return n

    def novac(self, prio: int, name: str, *args, entry=None, fn=None):
        """NOVAC (EXECUTIVE p.1097): a job with no VAC area; returns with INHINT still set (Errata B3)."""
        occupied = self._scanned()
        yield ops.INH_OP
        yield (W, self._c["NOVAC_BASE"] + occupied * self._c["NOVAC_PER_SET"], 0)
        return self._create(prio, name, False, args, entry, fn)

    def findvac(self, prio: int, name: str, *args, entry=None, fn=None):
        """FINDVAC (EXECUTIVE p.1097-1101): a job with a VAC area; returns with INHINT still set."""
        occupied = self._scanned()
        yield ops.INH_OP
        yield (W, self._c["FINDVAC_BASE"] + sum(self.vacs) * self._c["FINDVAC_PER_VAC"]
               + occupied * self._c["NOVAC_PER_SET"], 0)
        return self._create(prio, name, True, args, entry, fn)

    def jobwake(self, key):
        """JOBWAKE (EXECUTIVE JOBWAKE2): wake the sleeping job whose LOC is ``key``; None if none."""
        yield ops.INH_OP
        yield (W, self._c["JOBWAKE"], 0)
        for i, j in enumerate(self.sets):
            if j is not None and j.asleep and j.wake_key == key:
                j.asleep = False
                j.wake_key = None
                self.trace.emit(self.env._now, "wake", j.name, j.id)
                if i == 0:
                    if self.newjob == -1:
                        self.newjob = 0
                    elif self.newjob > 0 and j.word > self._word_of(self.sets[self.newjob]):
                        self.newjob = 0
                else:
                    ref = self.sets[self.newjob] if self.newjob > 0 else self.sets[0]
                    if j.word > self._word_of(ref):
                        self.newjob = i
                return j
        return None

    def vacrleas(self, job: Job) -> None:
        """VACRLEAS (Luminary 173 on): release the job's VAC; it becomes a NOVAC job (low 9 bits FAKEPRET)."""
        if job.vac:
            self.vacs[job.vac] = False
            job.vac = 0
            job.word = (job.word & ~((1 << self.prio_shift) - 1)) | self.novac_low9
            self.trace.emit(self.env._now, "vacrleas", job.name, job.id)
            if self._detail:
                self._pools()

    def _ejscan(self, high: int) -> int:
        """EJSCAN: the core set (1..7) with the highest active word strictly above ``high``, or 0."""
        best = 0
        for k in range(1, self.n_sets):
            j = self.sets[k]
            if j is not None and not j.asleep and j.word > high:
                high = j.word
                best = k
        return best

    def _chanjob(self, k: int, how: str, pre: int) -> None:
        """CHANJOB: swap core set 0 with set ``k``; the job now in set 0 runs (with RELINT)."""
        out = self.cur
        s = self.sets
        s[0], s[k] = s[k], s[0]
        self.newjob = 0
        j = s[0]
        j.inhint = False
        j.pre = pre
        j.skip = j.done
        self.cur = j
        self._begin(j)
        if self._detail:
            self.trace.emit(self.env._now, "dispatch", j.name, j.id, out.id, how)

    def _chang(self) -> None:
        """CHANG1/CHANG2: the running job meets NEWJOB > 0 at a check point and gives way."""
        self._chanjob(self.newjob, "CHANG", self._c["CHANG"])

    def _priochng(self, a: Activity, nn: int) -> None:
        """PRIOCHNG (EXECUTIVE PRIOCH2/EJSCAN): switch at once only if a job is strictly more urgent."""
        if a is not self.cur or a.kind != "JOB":
            raise ValueError("PRIOCHNG outside a job")
        old = a.prio
        a.prio = nn
        a.word = (nn << self.prio_shift) | (a.word & ((1 << self.prio_shift) - 1))
        self.trace.emit(self.env._now, "prio", a.name, a.id, old, nn)
        k = self._ejscan(a.word)
        a.inhint = False                      # ENDPRCHG RELINT
        if k:
            self.newjob = k
            self._chanjob(k, "PRIOCHNG", self._c["PRIOCHNG_SWITCH"])
        else:
            self.newjob = 0                   # ENDPRCHG -1: TS NEWJOB with +0
            a.rem = self._c["PRIOCHNG"]
            a.gran = 0
            a.done = 0
            self._begin(a)

    def _release(self, j: Job) -> None:
        if j.vac:
            self.vacs[j.vac] = False

    def _endofjob(self) -> None:
        """ENDOFJOB (ENDJOB1): free core set 0 and the VAC, then EJSCAN or DUMMYJOB."""
        j = self.cur
        if j.kind != "JOB":
            raise ValueError("ENDOFJOB outside a job")
        self.trace.emit(self.env._now, "job_end", j.name, j.id)
        self.sets[0] = None
        self._release(j)
        k = self._ejscan(-1)
        if k:
            self._chanjob(k, "ENDOFJOB", self._c["ENDOFJOB_SWITCH"])
        else:
            self._to_idle(self._c["ENDOFJOB_IDLE"])
        if self._detail:
            self._pools()

    def _jobsleep(self, key) -> None:
        """JOBSLEEP (JOBSLP1): complement PRIORITY (asleep), keep core set and VAC, then EJSCAN."""
        j = self.cur
        j.asleep = True
        j.wake_key = key
        self.trace.emit(self.env._now, "sleep", j.name, j.id)
        k = self._ejscan(-1)
        if k:
            self._chanjob(k, "JOBSLEEP", self._c["JOBSLEEP_SWITCH"])
        else:
            self._to_idle(self._c["JOBSLEEP_IDLE"])

    def _to_idle(self, pre: int) -> None:
        """DUMMYJOB: NEWJOB := -0, RELINT, loop at ADVAN."""
        self.newjob = -1
        self.idle.pre = pre
        self.idle.inhint = False
        self.cur = self.idle
        self._begin(self.idle)

    def _leave_idle(self) -> None:
        """ADVAN sees NEWJOB: +0 -> NUDIRECT (job already in set 0), positive -> NUCHANG2/CHANJOB."""
        self._charge()
        if self.newjob == 0:
            j = self.sets[0]
            j.inhint = False
            j.pre = self._c["ADVAN_START"]
            self.cur = j
            self._begin(j)
            if self._detail:
                self.trace.emit(self.env._now, "dispatch", j.name, j.id, -1, "DIRECT")
        else:
            self._chanjob(self.newjob, "IDLE", self._c["NUCHANG2"])

    # ------------------------------------------------------------------ Waitlist (spec 2)
    def _add_task(self, delay_cs: int, name: str, fn, args, gen) -> Task:
        lim = self.K["waitlist"]
        if delay_cs < lim["min_delay_cs"]:
            self._poodoo(self.codes["bad_delay"])
        if delay_cs > lim["max_delay_cs"]:
            raise ValueError(f"WAITLIST delay {delay_cs} cs exceeds 16250 cs: use LONGCALL")
        if len(self.tasks) >= self.n_tasks:
            self._bailout(self.codes["waitlist_full"])
        due = (self.env._now // self.TPC + delay_cs) * self.TPC
        self._seq += 1
        self._tids += 1
        t = Task(due, self._seq, name, fn, args, gen, self._tids)
        first = self.tasks[0].due if self.tasks else None
        bisect.insort(self.tasks, t, key=Task.key)
        self.trace.emit(self.env._now, "task_sched", name, t.id, due, delay_cs)
        if first is None or due < first:
            self._arm_t3()
        if self._detail:
            self._pools()
        return t

    def _arm_t3(self) -> None:
        """TIME3 is set to overflow when the first task is due."""
        self._t3_gen += 1
        if not self.tasks:
            self._t3_at = NEVER
            self._set_horizon()
            return
        g = self._t3_gen
        env = self.env
        now = env._now
        t = self._t3_at = now + max(0, self.tasks[0].due - now)
        self._set_horizon()
        self._push(t, _Wake(g, self._t3_fire))

    def _t3_fire(self, ev) -> None:
        if ev._value != self._t3_gen or self.halted:
            return
        self._t3_at = NEVER
        self._set_horizon()
        self.request("T3")

    def waitlist(self, delay_cs: int, name: str, *args, fn=None, cost="WAITLIST"):
        """WAITLIST (WAITLIST.agc): schedule task ``name`` ``delay_cs`` from now; returns INHINTed."""
        yield ops.INH_OP
        yield (W, self._c[cost], 0)
        return self._add_task(delay_cs, name, fn or self.entries[name], args, None)

    def twiddle(self, delay_cs: int, name: str, *args, fn=None):
        """TWIDDLE: WAITLIST with a one-word ADRES (same bank)."""
        return (yield from self.waitlist(delay_cs, name, *args, fn=fn, cost="TWIDDLE"))

    def longcall(self, delay_cs: int, name: str, *args, fn=None):
        """LONGCALL (WAITLIST LONGCYCL): any positive delay, served in 81.92-s chunks."""
        if delay_cs <= 0:
            yield ops.INH_OP
            self._poodoo(self.codes["bad_delay"])
        chunk = self.K["waitlist"]["longcall_chunk_cs"]

        # express as a chain of WAITLIST chunks ending at the target
        target_fn = fn or self.entries[name]
        remaining = delay_cs

        def cycle(m, task, left):
            if left > chunk:
                yield from m.waitlist(chunk, "LONGCYCL", left - chunk, fn=cycle)
            else:
                yield from m.waitlist(left, name, *args, fn=target_fn)

        if remaining > chunk:
            return (yield from self.waitlist(chunk, "LONGCYCL", remaining - chunk, fn=cycle))
        return (yield from self.waitlist(remaining, name, *args, fn=target_fn))

    def _t3rupt(self, m):
        """T3RUPT: run every task already due, in one interrupt (T3RUPT2, TASKOVER with RUPTAGN)."""
        c = self._c
        yield (W, c["T3RUPT"], 0)
        while True:
            if not self.tasks or self.tasks[0].due > self.env._now:
                break
            t = self.tasks.pop(0)
            # T3RUPT2: RUPTAGN := +1 if the next task is already due now (TASKOVER then runs it in
            # this interrupt, TIME3 is loaded for the one after); otherwise TIME3 is set for it
            ruptagn = bool(self.tasks) and self.tasks[0].due <= self.env._now
            if not ruptagn:
                self._arm_t3()
            if self._detail:
                self.trace.emit(self.env._now, "task_run", t.name, t.id, t.due)
            if self.rupt is not None:
                self.rupt.name = "TASK:" + t.name
            gen = t.gen if t.gen is not None else t.fn(self, t, *t.args)
            try:
                op = gen.send(None)
                while True:
                    if op[0] == DELAY:
                        cost = c["FIXDELAY" if op[2] else "VARDELAY"] - c["TASKOVER"]
                        yield (W, cost, 0)
                        self._add_task(op[1], t.name, t.fn, t.args, gen)
                        break
                    r = yield op
                    op = gen.send(r)
            except StopIteration:
                pass
            if self._detail:
                self.trace.emit(self.env._now, "task_end", t.name, t.id)
            if self.rupt is not None:
                self.rupt.name = "RUPT:T3"
            if ruptagn:
                yield (W, c["TASKOVER_NEXT"], 0)
                continue
            break
        yield (W, c["TASKOVER"], 0)

    # ------------------------------------------------------------------ alarms and restart (spec 1.7)
    def _failreg(self, code: int) -> None:
        """ALARM's FAILREG rule (Errata B11): FAILREG if empty, else FAILREG+1 if empty; +2 always."""
        if self.failreg[0] == 0:
            self.failreg[0] = code
        elif self.failreg[1] == 0:
            self.failreg[1] = code
        self.failreg[2] = code
        self.prog_light = True

    def _record(self, code: int, how: str) -> None:
        self._failreg(code)
        self.trace.emit(self.env._now, "alarm", f"{code:05o}", how, *self.failreg)
        if self.on_alarm is not None:
            self.on_alarm(code, how)

    def alarm(self, code: int):
        """ALARM (ALARM_AND_ABORT): record the code, PROG light, return (non-abortive)."""
        yield ops.INH_OP
        yield (W, self._c["ALARM"], 0)
        self._record(code, "ALARM")
        yield ops.REL_OP

    def _bailout(self, code: int):
        self._record(code, "BAILOUT")
        raise Restart(code, "BAILOUT")

    def _poodoo(self, code: int):
        self._record(code, "POODOO")
        raise Restart(code, "POODOO")

    def bailout(self, code: int):
        """BAILOUT: record, then WHIMPER -> ENEMA (software restart)."""
        yield ops.INH_OP
        self._bailout(code)

    def poodoo(self, code: int):
        """POODOO: record, then always a software restart (Errata B7)."""
        yield ops.INH_OP
        self._poodoo(code)

    def phaschng(self, group: int, entry: PhaseEntry | None):
        """PHASCHNG: set restart group ``group`` to ``entry`` (None or phase 0: inactive)."""
        yield ops.INH_OP
        yield (W, self._c["PHASCHNG_A" if entry is None or entry.kind == "A" else "PHASCHNG_BC"], 0)
        self.set_phase(group, entry)
        yield ops.REL_OP

    def set_phase(self, group: int, entry: PhaseEntry | None) -> None:
        self.phases[group] = entry if entry is not None and entry.phase != 0 else None
        if self._detail:
            self.trace.emit(self.env._now, "phase", f"G{group}", group, 0 if entry is None else entry.phase)

    def fastchng(self, group: int, entry: PhaseEntry | None):
        """FASTCHNG / QUIKFAZ5: only the restart address of a group is rewritten."""
        yield (W, self._c["FASTCHNG"], 0)
        self.set_phase(group, entry)

    def _enema(self, r: Restart) -> None:
        """ENEMA: empty the Waitlist, free every core set and VAC, NEWJOB := -0; then GOPROG3."""
        self.restarts += 1
        now = self.env._now
        tr = self.trace
        for j in self.sets:
            if j is not None:
                tr.emit(now, "flush", j.name, j.id)
        if self.cur.kind == "JOB" and self.cur not in self.sets:
            tr.emit(now, "flush", self.cur.name, self.cur.id)
        for t in self.tasks:
            tr.emit(now, "task_flush", t.name, t.id)
        self.sets = [None] * self.n_sets
        self.vacs = [False] * (self.n_vacs + 1)
        self.tasks = []
        self._arm_t3()
        self.newjob = -1
        self.jask = None
        self.pending = []
        self.idle.pre = 0
        self.cur = self.idle
        # the restart code runs with interrupts inhibited, as an interrupt-level activity
        groups = [g for g in sorted(self.phases) if self.phases[g] is not None]
        tr.emit(now, "restart", f"{r.code:05o}", tuple(groups))
        if self.on_restart is not None:
            self.on_restart(self)
        ra = Activity("RUPT", "RESTART", self._goprog3(groups), 1)
        ra.vector = "GOJAM"
        ra.inhint = True
        ra.p0 = self.tl.P(now)
        self.rupt = ra
        self._begin(self.idle)

    def _goprog3(self, groups):
        """GOPROG3: rebuild every active restart group from its phase-table entry."""
        yield (W, self._c["ENEMA"], 0)
        for g in groups:
            e = self.phases[g]
            if e is None:
                continue
            yield (W, self._c["RESTART_GROUP"], 0)
            for it in e.items:
                if it.what == "job":
                    self._create(it.prio, it.name, it.findvac, it.args)
                elif it.what == "task":
                    base = self.tbase.get(g, self.env._now)
                    due_cs = base // self.TPC + it.delay_cs
                    delay = due_cs - self.env._now // self.TPC
                    if delay < 1:
                        delay = 1        # RESTART_TABLES: "IN 10 MS" if already past (1 cs here)
                    self._add_task(delay, it.name, self.entries[it.name], it.args, None)

    # ------------------------------------------------------------------ running
    def start(self) -> None:
        """Begin: the processor idles until the first request or job."""
        self.vectors.setdefault("T3", self._t3rupt)
        self._begin(self.idle)
        self._go()

    def spawn(self, prio: int, name: str, *args, findvac=True, fn=None) -> Job:
        """Create a job from outside any code (a scenario's initial state), at no processor cost.

        A full pool is handled as inside code: alarm 1201/1202 and a restart (returns None)."""
        self._charge()
        try:
            j = self._create(prio, name, findvac, args, None, fn)
        except Restart as r:
            self._enema(r)
            j = None
        self._go()
        return j

    def schedule_task(self, delay_cs: int, name: str, *args, fn=None) -> Task:
        """Put a task on the Waitlist from outside any code (initial state), at no processor cost.

        A full waitlist or a bad delay is handled as inside code: 1203/21204 and a restart (None)."""
        try:
            return self._add_task(delay_cs, name, fn or self.entries[name], args, None)
        except Restart as r:
            self._charge()
            self._enema(r)
            self._go()
            return None

    def run(self, until: int) -> None:
        self.env.run(until=until)

    def finish(self) -> dict:
        """Stop: account the processor time and emit the totals (busy + idle + stolen = elapsed)."""
        self._charge()
        now = self.env._now
        p = self.tl.P(now)
        stolen = now - p
        busy = p - self.idle_ticks
        self.trace.emit(now, "account", "CPU", busy, self.idle_ticks, stolen, now)
        self.halted = True
        return {"busy": busy, "idle": self.idle_ticks, "stolen": stolen, "elapsed": now}

    # small helpers for flight-program code
    def w(self, section: str, name: str, interp: bool = False) -> tuple:
        """The work operation for cost-table entry ``section.name`` (interpretive: check points)."""
        return (W, self.costs.ticks(section, name), self._gran if interp else 0)
