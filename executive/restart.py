"""Alarms and the software restart (ALARM_AND_ABORT, FRESH_START_AND_RESTART, PHASE_TABLE_MAINTENANCE).

ALARM fills FAILREG, then FAILREG+1 only if empty, always FAILREG+2, and lights PROG (Errata B11).
POODOO always restarts (B7); BAILOUT goes through ENEMA.  ENEMA flushes every job (the sleeping
display jobs too), the whole waitlist and the jask, and sets NEWJOB := -0; GOPROG3 then rebuilds
every active restart group from its phase-table entry (PHASCHNG, FASTCHNG).
"""
from __future__ import annotations

from . import ops
from .clock import TICKS_PER_CS
from .activities import Activity, PhaseEntry, Restart
from .ops import W

__all__ = ["Restarts"]


class Restarts:
    """ALARM, BAILOUT, POODOO, PHASCHNG/FASTCHNG, ENEMA and GOPROG3."""

    __slots__ = ()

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
        yield (W, self._cost["ALARM"], 0)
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
        yield (W, self._cost["PHASCHNG_A" if entry is None or entry.kind == "A" else "PHASCHNG_BC"], 0)
        self.set_phase(group, entry)
        yield ops.REL_OP

    def set_phase(self, group: int, entry: PhaseEntry | None) -> None:
        self.phases[group] = entry if entry is not None and entry.phase != 0 else None
        if self._detail:
            self.trace.emit(self.env._now, "phase", f"G{group}", group, 0 if entry is None else entry.phase)

    def fastchng(self, group: int, entry: PhaseEntry | None):
        """FASTCHNG / QUIKFAZ5: only the restart address of a group is rewritten."""
        yield (W, self._cost["FASTCHNG"], 0)
        self.set_phase(group, entry)

    def _enema(self, r: Restart) -> None:
        """ENEMA: empty the Waitlist, free every core set and VAC, NEWJOB := -0; then GOPROG3."""
        self.restarts += 1
        now = self.env._now
        tr = self.trace
        self._spend_all()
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
        self.idle.overhead = 0
        self.cur = self.idle
        # the restart code runs with interrupts inhibited, as an interrupt-level activity
        groups = [g for g in sorted(self.phases) if self.phases[g] is not None]
        tr.emit(now, "restart", f"{r.code:05o}", tuple(groups))
        if self.on_restart is not None:
            self.on_restart(self)
        ra = Activity("RUPT", "RESTART", self._goprog3(groups), 1)
        ra.vector = "GOJAM"
        ra.inhint = True
        ra.p_start = self._P(now)
        self.rupt = ra
        self._begin(self.idle)

    def _goprog3(self, groups):
        """GOPROG3: rebuild every active restart group from its phase-table entry."""
        yield (W, self._cost["ENEMA"], 0)
        for g in groups:
            e = self.phases[g]
            if e is None:
                continue
            yield (W, self._cost["RESTART_GROUP"], 0)
            for it in e.items:
                if it.what == "job":
                    self._create(it.prio, it.name, it.findvac, it.args)
                elif it.what == "task":
                    base = self.tbase.get(g, self.env._now)
                    due_cs = base // TICKS_PER_CS + it.delay_cs
                    delay = due_cs - self.env._now // TICKS_PER_CS
                    if delay < 1:
                        delay = 1        # RESTART_TABLES: "IN 10 MS" if already past (1 cs here)
                    self._add_task(delay, it.name, self.entries[it.name], it.args, None)
