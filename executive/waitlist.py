"""The Waitlist (WAITLIST.agc): 9 timed tasks run at interrupt level by T3RUPT.

WAITLIST, TWIDDLE, VARDELAY, FIXDELAY (the continuation is the rest of the task's generator) and
LONGCALL in 8,192-cs chunks (Errata B12).  A delay must be 1..16,250 cs; a delay <= 0 is POODOO 21204
and a 10th task BAILOUT 31203.  Due times follow the listing's TIME3 arithmetic: a delay counts from
the present centisecond (WAIT2), so a late task moves its successor by whole centiseconds.  T3RUPT
decides RUPTAGN at dispatch; TASKOVER runs an already-due task inside the same interrupt.
"""
from __future__ import annotations

import bisect

from . import ops
from .clock import TICKS_PER_CS
from .activities import Restart, Task
from .heap import Wake
from .processor import NEVER
from .ops import DELAY, W

__all__ = ["Waitlist"]


class Waitlist:
    """WAITLIST/TWIDDLE/LONGCALL, the task list, TIME3 and T3RUPT/TASKOVER."""

    __slots__ = ()

    def _add_task(self, delay_cs: int, name: str, fn, args, gen) -> Task:
        lim = self.constants["waitlist"]
        if delay_cs < lim["min_delay_cs"]:
            self._poodoo(self.codes["bad_delay"])
        if delay_cs > lim["max_delay_cs"]:
            raise ValueError(f"WAITLIST delay {delay_cs} cs exceeds 16250 cs: use LONGCALL")
        if len(self.tasks) >= self.n_tasks:
            self._holders(self.codes["waitlist_full"])     # who held the core sets (executive.executive)
            self._bailout(self.codes["waitlist_full"])
        due = (self.env._now // TICKS_PER_CS + delay_cs) * TICKS_PER_CS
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
        self._push(t, Wake(g, self._t3_fire))

    def _t3_fire(self, ev) -> None:
        if ev._value != self._t3_gen or self.halted:
            return
        self._t3_at = NEVER
        self._set_horizon()
        self.request("T3")

    def waitlist(self, delay_cs: int, name: str, *args, fn=None, cost="WAITLIST"):
        """WAITLIST (WAITLIST.agc): schedule task ``name`` ``delay_cs`` from now; returns INHINTed."""
        yield ops.INH_OP
        yield (W, self._cost[cost], 0)
        return self._add_task(delay_cs, name, fn or self.entries[name], args, None)

    def twiddle(self, delay_cs: int, name: str, *args, fn=None):
        """TWIDDLE: WAITLIST with a one-word ADRES (same bank)."""
        return (yield from self.waitlist(delay_cs, name, *args, fn=fn, cost="TWIDDLE"))

    def longcall(self, delay_cs: int, name: str, *args, fn=None):
        """LONGCALL (WAITLIST LONGCYCL): any positive delay, served in 81.92-s chunks."""
        if delay_cs <= 0:
            yield ops.INH_OP
            self._poodoo(self.codes["bad_delay"])
        chunk = self.constants["waitlist"]["longcall_chunk_cs"]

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
        c = self._cost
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
                self._spend(self.rupt)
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
                self._spend(self.rupt)
                self.rupt.name = "RUPT:T3"
            if ruptagn:
                yield (W, c["TASKOVER_NEXT"], 0)
                continue
            break
        yield (W, c["TASKOVER"], 0)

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
