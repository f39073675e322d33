"""The processor: who holds it, how its time is accounted, and the dispatcher (the hot path).

Who holds the processor, most urgent first (luminary_scheduling.md 3.1, 9.1):

0. counter increments (cycle stealing): not an activity; the stolen-time model
   (``executive.stealing``) takes them out of every level's processor time;
1. interrupt code (``rupt``): T3 (Waitlist tasks), T4, the T5 front end, DOWNRUPT, MARKRUPT ...;
   interrupts do not nest, and a request waits while INHINT is set;
2. the DAP jask (``jask``): the rest of a T5RUPT after its front end, interruptible, ahead of jobs;
3. the Executive's running job (the one in core set 0) or the idle loop DUMMYJOB (``cur``).

Nothing is stepped.  The end of a piece of work is computed from the stolen-time model
(``finish(t0, w)``: the first tick by which ``w`` ticks of processor time have been available) and
pushed on SimPy's heap through ``executive.heap``; a NEWJOB check point is scheduled only while a
more urgent job waits (NEWJOB > 0).  Work is rescheduled only where something can change: an
interrupt request or the end of a piece of work.

Flight-program code is a generator that yields operations (``executive.ops``); ``_go`` runs the top
activity's generator until it asks for processor time, then schedules the end of that work.
"""
from __future__ import annotations

from heapq import heappush

from . import heap
from .clock import TICKS_PER_CS, time6_fire_tick
from .activities import Activity, Restart
from .heap import NORMAL, Wake
from .ops import CHK, END, INH, JASK, PRIO, REL, SLEEP, W

__all__ = ["Processor", "NEVER"]

NEVER = 1 << 62
"""A tick no run reaches: the remaining work of the idle loop, the TIME3 of an empty waitlist."""
_HALF_NEVER = NEVER // 2


class Processor:
    """The processor's state machine: time accounting, interrupts, the jask and the dispatcher."""

    __slots__ = ()

    @property
    def now(self) -> int:
        return self.env._now

    def time_cs(self) -> int:
        """TIME2/TIME1 in centiseconds, as the LGC reads it (truncated)."""
        return self.env._now // TICKS_PER_CS

    def _top(self) -> Activity:
        return self.rupt or self.jask or self.cur

    def _charge(self) -> None:
        """Account the processor time the top activity has had since its interval began."""
        a = self.rupt or self.jask or self.cur
        now = self.env._now
        if now == self._p_tick:
            p = self._p_value
        else:
            p = self._p_value = self._P(now)
            self._p_tick = now
        dp = p - a.p_start
        if dp:
            a.p_start = p
            overhead = a.overhead
            if overhead:
                take = dp if dp < overhead else overhead
                a.overhead = overhead - take
                self.exec_ticks += take
                dp -= take
            if dp:
                if a is self.idle:
                    self.idle_ticks += dp
                else:
                    a.remaining -= dp
                    a.done += dp
                    a.used += dp

    def _begin(self, a: Activity) -> None:
        now = self.env._now
        if now == self._p_tick:
            a.p_start = self._p_value
        else:
            a.p_start = self._p_value = self._P(now)
            self._p_tick = now

    def _at_check(self, a: Activity) -> bool:
        """True if the running job stands at a NEWJOB check point of interpretive code."""
        return a.check_every > 0 and a.done > 0 and a.done != a.no_check_at and (a.remaining == 0 or a.done % a.check_every == 0)

    def _schedule(self, a: Activity) -> None:
        overhead = a.overhead
        if overhead:
            target = overhead
        else:
            target = a.remaining
            check_every = a.check_every
            if check_every and a is self.cur and self.newjob > 0:
                to_check = check_every - a.done % check_every
                if to_check < target:
                    target = to_check
        env = self.env
        now = self._fold_t
        if now:
            # resuming after a cost-only interrupt accounted in one step (_take_interrupt)
            self._fold_t = 0
            a.p_start = self._P(now)
        else:
            now = env._now
        if self._detail:
            label = "EXEC" if overhead else a.name
            if label != self._hold_last:
                self._hold_last = label
                self.trace.emit(now, "hold", label, a.level, a.id)
        g = self._gen = self._gen + 1
        if target >= _HALF_NEVER:
            return
        # The work ends at or after the horizon, where the interrupt request queued for it comes first and
        # reschedules this work: no wake-up is queued.  The end is at least now + target (no stealing
        # model gives more processor ticks than elapse: P(t) - P(now) <= t - now), so that test comes
        # first and finish() is asked only when it cannot decide.
        horizon = self._horizon
        if now + target >= horizon and a is not self.rupt and not (a is self.cur and a.inhint):
            self._suppressed = True
            return
        t = self._finish(now, target)
        if t >= horizon and a is not self.rupt and not (a is self.cur and a.inhint):
            self._suppressed = True
            return
        self._suppressed = False
        self._push(t, Wake(g, self._on_done))

    def _on_done(self, ev) -> None:
        if ev._value != self._gen or self.halted:
            return
        self._charge()
        self._go()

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
                overhead = a.overhead
                if overhead or a.remaining > 0:
                    if a is self.cur:
                        if a.kind == "JOB":
                            if self.newjob > 0 and not overhead and self._at_check(a):
                                self._chang()
                                continue
                        elif a is idle and self.newjob != -1 and not overhead:
                            self._leave_idle()
                            continue
                    self._schedule(a)
                    return
                # the current operation is complete
                if a.check_every and a is self.cur and self.newjob > 0 and a.kind == "JOB":
                    a.check_every = 0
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
                    a.remaining = op[1]
                    a.check_every = op[2]
                    a.done = 0
                    a.no_check_at = -1
                    a.p_start = self._p_value              # P(now): _go always runs after _charge or _begin at now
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
        a.check_every = 0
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
            if (not self.pending and (top.overhead or top.remaining > 0)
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
                    self._folded[v] += fn
                    return
            r = Activity("RUPT", "RUPT:" + v, None, 1)
            r.remaining = fn
        else:
            r = Activity("RUPT", "RUPT:" + v, fn(self), 1)
        r.vector = v
        r.inhint = True
        r.p_start = self._P(self.env._now)
        self.rupt = r
        if self._detail:
            self.trace.emit(self.env._now, "rupt", v, v)

    def _rupt_end(self) -> None:
        r = self.rupt
        self._spend(r)
        self.rupt = None
        if self._detail:
            self.trace.emit(self.env._now, "rupt_end", r.vector, r.vector)
        self._begin(self._top())

    def _to_jask(self, a: Activity) -> None:
        if a is not self.rupt:
            raise ValueError("JASK outside an interrupt")
        self._spend(a)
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
        self._spend(self.jask)
        self.jask = None
        self._begin(self._top())

    def start_periodic(self, vector: str, period: int, first: int) -> None:
        """A counter that requests ``vector`` every ``period`` ticks from tick ``first`` on.

        With tracing off, a cost-only handler taken at once and accounted in one step is handled inline
        (what ``request`` -> ``_go`` -> ``_take_interrupt`` do then), and when the next request of the
        counter is then the very next event on the heap (by its full key, taken where its push would
        take it) it is handled at once at its own tick instead of being queued (``requests_inline``
        counts them): the same steps in the same order, one SimPy event fewer each."""
        env = self.env
        queue, eid = heap.queue_and_eids(env)
        pnext = self._pnext
        vectors = self.vectors
        finish = self._finish

        def fire(ev, vector=vector, period=period):
            while True:
                if self.halted:
                    return
                t = pnext[vector] = env._now + period
                h = self._t3_at
                for x in pnext.values():
                    if x < h:
                        h = x
                self._horizon = h
                # the next request's heap key, taken where the explicit push takes it; the push itself
                # waits until it is known whether that request is the very next event (below)
                key = (t, NORMAL, next(eid))
                fn = vectors.get(vector)
                if fn.__class__ is int and not self.pending and self.rupt is None and not self._detail:
                    # the common case of a cost-only handler (DOWNRUPT, T4RUPT) inline: what request() ->
                    # _go() -> _take_interrupt() do when it is taken at once and accounted in one step
                    top = self.jask or self.cur
                    if self.jask is not None or not top.inhint:
                        self._charge()
                        now = env._now
                        if ((top.overhead or top.remaining > 0)
                                and not (self.newjob > 0 and top is self.cur and top.kind == "JOB")
                                and not (top is self.idle and self.newjob != -1)):
                            t_end = finish(now, fn)
                            if t_end < t and (not queue or t_end < queue[0][0]):
                                self._fold_t = t_end
                                self._folded[vector] += fn
                                self._schedule(top)
                                if queue and key < queue[0]:
                                    # the next request is the next event: handled here, at its tick,
                                    # exactly as its own event would be (no event is queued for it)
                                    env._now = t
                                    self.requests_inline += 1
                                    continue
                                heappush(queue, key + (Wake(None, fire),))
                                return
                        # taken, but not in one step: the general path (the charge above is not repeated:
                        # _charge at the same tick adds nothing)
                        heappush(queue, key + (Wake(None, fire),))
                        self.pending.append(vector)
                        self._go()
                        return
                heappush(queue, key + (Wake(None, fire),))
                self.request(vector)
                return
        ev = self.env.timeout(first - self.env._now)
        ev.callbacks.append(fire)
        pnext[vector] = first
        self._set_horizon()

    def arm_t6(self, counts: int) -> int:
        """TIME6 := ``counts`` (>= 0) and the counter enabled (channel 13 bit 15), now: a one-shot timer that
        requests T6RUPT at the exact tick ``executive.clock.time6_fire_tick`` gives (returned).  Arming
        again replaces the pending request; the counter stops when it fires (T6-RUPT_PROGRAMS p.1395).
        TIME6 := +0 (T6JOB re-arming for a second event at the same instant) requests on the next pulse.

        The request is an ordinary heap event and not part of the interrupt horizon, so runs that never
        arm TIME6 take exactly the dispatcher path they took before it existed."""
        if counts < 0:
            raise ValueError(f"TIME6 must be loaded with a count >= 0, not {counts}")
        t = time6_fire_tick(self.env._now, counts)
        g = self._t6_gen = self._t6_gen + 1
        self.t6_at = t
        self._push(t, Wake(g, self._t6_fire))
        return t

    def disarm_t6(self) -> None:
        """Channel 13 bit 15 cleared: TIME6 stops; a request not yet made is not made."""
        self._t6_gen += 1
        self.t6_at = None

    def _t6_fire(self, ev) -> None:
        if ev._value != self._t6_gen or self.halted:
            return
        self.t6_at = None
        self.request("T6")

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

    def start(self) -> None:
        """Begin: the processor idles until the first request or job."""
        self.vectors.setdefault("T3", self._t3rupt)
        self._begin(self.idle)
        self._go()

    def run(self, until: int) -> None:
        """Process every event before tick ``until`` (``env.run(until)``, through ``heap.run_until``)."""
        self.events_run += heap.run_until(self.env, until)

    def finish(self) -> dict:
        """Stop: account the processor time and emit the totals (busy + idle + stolen = elapsed)."""
        self._charge()
        self._close_window()
        now = self.env._now
        p = self._P(now)
        stolen = now - p
        busy = p - self.idle_ticks
        self.trace.emit(now, "account", "CPU", busy, self.idle_ticks, stolen, now)
        self.halted = True
        return {"busy": busy, "idle": self.idle_ticks, "stolen": stolen, "elapsed": now}

    # small helpers for flight-program code

    def w(self, section: str, name: str, interp: bool = False) -> tuple:
        """The work operation for cost-table entry ``section.name`` (interpretive: check points)."""
        return (W, self.costs.ticks(section, name), self._interp_check if interp else 0)
