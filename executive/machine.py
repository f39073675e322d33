"""The LGC as a discrete-event machine: one processor, its interrupts, the Executive and the Waitlist.

Time is ``env.now``: integer ticks of the 1.024 MHz master clock (``executive.clock``; SimPy accepts
ints and no float enters the scheduling path).  ``Machine`` is composed of one part per concern, each
in its own module and each naming the listing routines it models:

- ``executive.processor``: time accounting, interrupts, the DAP jask, the dispatcher (the hot path);
- ``executive.executive``: core sets, VACs, NEWJOB, NOVAC/FINDVAC, CHANJOB, PRIOCHNG, ENDOFJOB,
  JOBSLEEP/JOBWAKE, DUMMYJOB;
- ``executive.waitlist``: WAITLIST/TWIDDLE/VARDELAY/FIXDELAY/LONGCALL, T3RUPT, TASKOVER;
- ``executive.restart``: ALARM, POODOO, BAILOUT -> ENEMA -> GOPROG3 and the restart groups;
- ``executive.accounting``: the CPU ledger (processor time per activity and window).

They are parts of one object, not separate objects, because ENEMA resets every one of them and the
dispatcher reads NEWJOB and the interrupt horizon on every event: an attribute hop per access would
cost the hot path.  This module holds the state they share and its initial values.

The machine knows nothing of guidance: flight-program code comes in as generator functions (see
``executive.ops``) registered by name in ``entries`` (jobs, tasks) and ``vectors`` (interrupts).
"""
from __future__ import annotations

import simpy

from . import heap
from .accounting import Accounting
from .activities import Activity, Job, PhaseEntry, PhaseItem, Restart, Task
from .data_tables import Costs, machine_constants
from .executive import Executive
from .processor import NEVER, Processor
from .restart import Restarts
from .trace import Trace
from .waitlist import Waitlist

__all__ = ["Machine", "NEVER", "Activity", "Job", "Task", "Restart", "PhaseEntry", "PhaseItem"]


class Machine(Processor, Executive, Waitlist, Restarts, Accounting):
    """One LGC: processor, interrupts, Executive, Waitlist, alarms and restart, on a SimPy clock.

    ``tloss`` is the stolen-time model (``executive.stealing``: anything with ``P``, ``finish`` and
    ``changes``); ``trace`` receives every record (``executive.trace``); ``costs`` is the cost table.
    Flight-program code registers its entries in ``entries`` and its interrupt handlers in
    ``vectors`` (a generator function, or an int: a handler that only takes that many ticks).
    """

    def __init__(self, tloss, trace: Trace | None = None, costs: Costs | None = None, env=None):
        c = self.constants = machine_constants()
        self.env = env or simpy.Environment()
        self._push = heap.pusher(self.env)
        self.stealing = tloss
        self._P = tloss.P
        self._finish = tloss.finish
        self._p_tick = -1                               # P(t) memo: the last tick asked and its P
        self._p_value = 0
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
        self.order = c["interrupts"]["order"]
        self._rank = {v: i for i, v in enumerate(self.order)}
        ct = self.costs.ticks
        self._cost = {k: ct(s, k) for (s, k) in self.costs.mct if s in ("executive", "waitlist", "interrupts")}
        self._interp_check = self._cost["INTERP_CHECK"]
        # Executive state (spec 1.1): core set i holds a Job or None (PRIORITY = -0, free)
        self.sets: list[Job | None] = [None] * self.n_sets
        self.vacs = [False] * (self.n_vacs + 1)     # index 1..5: in use
        self.newjob = -1                            # -1: -0 (idle); 0: +0; k: switch to set k
        self.idle = Activity("IDLE", "DUMMYJOB", None, 4)
        self.idle.remaining = NEVER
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
        self._init_accounting()
        self._hold_last = None
        self.halted = False
        # the next tick at which a known interrupt request arrives (periodic counters, TIME3): a
        # job's end-of-work wake-up beyond it need not be queued, since that request will reschedule
        self._pnext: dict[str, int] = {}
        self._t3_at = NEVER
        self._horizon = NEVER
        self._suppressed = False
        self._fold_t = 0
        # TIME6 (processor.arm_t6): the tick of the pending T6RUPT request, or None when TIME6 is stopped
        self.t6_at: int | None = None
        self._t6_gen = 0
        self._record_tloss_changes(tloss)

    def _record_tloss_changes(self, tloss) -> None:
        """A ``tloss`` record at each tick where the stolen fraction changes (the model's ``changes``;
        records stay in tick order).  Those at or before now are emitted at once.  The later ones run
        exactly where one ``env.timeout`` per change, made now, would run them: their heap keys are
        taken now (``heap.reserve_keys``), and one walker event carries the changes of one tick at a time
        onto the heap under the first of that tick's keys (a counter train has tens of thousands of
        changes; all of them on the heap from the start made every push and pop of the run dearer)."""
        env, trace = self.env, self.trace
        tc = getattr(tloss, "trace_changes", None)
        changes = tc() if tc is not None else [(t, float(f)) for t, f in tloss.changes()]
        now = env._now
        later = []
        for t, f in changes:
            if t <= now:
                trace.emit(now, "tloss", "TLOSS", f)
            else:
                later.append((t, f))
        if not later:
            return
        keys = heap.reserve_keys(env, [t for t, _ in later])
        groups = []                                    # (key of the tick's first change, its fractions)
        for key, (t, f) in zip(keys, later):
            if groups and groups[-1][0][0] == t:
                groups[-1][1].append(f)
            else:
                groups.append((key, [f]))
        walk = iter(groups)

        def push_next():
            nxt = next(walk, None)
            if nxt is not None:
                key, fractions = nxt
                heap.push_keyed(env, key, heap.Wake(fractions, fire))

        def fire(event):
            for f in event._value:
                trace.emit(env._now, "tloss", "TLOSS", f)
            push_next()

        push_next()
