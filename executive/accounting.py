"""Where the processor's time goes: ticks of processor time per activity, per accounting window.

The processor charges every tick it runs to the activity that holds it (``Processor._charge``): an
activity collects its ticks in ``used`` and hands them to this ledger (``_spend``) whenever its name
or level is about to change and when it ends.  Executive overhead (CHANJOB, ENDOFJOB, JOBSLEEP,
PRIOCHNG's switch, leaving DUMMYJOB) is charged to ``EXEC`` at job level; the idle loop to
``DUMMYJOB``; stolen cycles to ``STOLEN`` at level 0.

At the end of every window (``account_every``) and at the end of the run the ledger is written to
the trace as one ``cpu`` summary record per activity that ran: ``(level, ticks, window_start,
window_end)``.  Within one window the ticks of its records add up to the window's length exactly.
Reports (the run summary's CPU budget, ``tloss budget``) read those records only.

Levels: 0 stolen, 1 interrupt (a waitlist task is ``TASK:<name>`` inside T3RUPT), 2 the DAP jask,
3 jobs and the Executive, 4 the idle loop.
"""
from __future__ import annotations

from collections import defaultdict

from .heap import Wake

__all__ = ["Accounting", "LEVEL_NAMES"]

LEVEL_NAMES = {0: "stolen", 1: "interrupt", 2: "jask", 3: "job", 4: "idle"}
"""The processor levels of a ``cpu`` record, most urgent first."""


class Accounting:
    """The CPU ledger of the machine (a part of ``executive.machine.Machine``)."""

    __slots__ = ()

    def _init_accounting(self) -> None:
        self._ledger: defaultdict[tuple[int, str], int] = defaultdict(int)
        self._folded: defaultdict[str, int] = defaultdict(int)   # ticks of cost-only interrupts accounted in one step, by vector
        self.exec_ticks = 0                 # Executive overhead, all run
        self._window_start = 0
        self._window_p = 0                  # P(t) at the window's start
        self._window_idle = 0               # idle_ticks at the window's start
        self._window_exec = 0
        self._window_period = 0
        self.events_run = 0                 # SimPy events processed by Processor.run (the benchmark reads it)
        self.requests_inline = 0            # periodic requests handled without an event of their own (fire)

    def _spend(self, a) -> None:
        """Move the ticks ``a`` has used under its present name into the ledger."""
        used = a.used
        if used:
            a.used = 0
            key = (a.level, a.name)
            self._ledger[key] += used

    def _spend_all(self) -> None:
        """Spend every live activity's ticks (at a window's end, a restart, the end of the run)."""
        seen = set()
        for a in (self.rupt, self.jask, self.cur, *self.sets):
            if a is not None and id(a) not in seen:
                seen.add(id(a))
                self._spend(a)

    def account_every(self, period: int, first: int | None = None) -> None:
        """Close an accounting window every ``period`` ticks (the first at ``first``, default ``period``)."""
        if period <= 0:
            raise ValueError(f"accounting period must be positive, not {period}")
        self._window_period = period
        t = period if first is None else first
        self._push(t, Wake(None, self._window_due))

    def _window_due(self, ev) -> None:
        if self.halted:
            return
        self._charge()
        self._close_window()
        self._push(self.env._now + self._window_period, Wake(None, self._window_due))

    def _close_window(self) -> None:
        """Write the window's ledger as ``cpu`` records and start the next window."""
        self._spend_all()
        ledger = self._ledger
        for vector, ticks in self._folded.items():
            key = (1, "RUPT:" + vector)
            ledger[key] += ticks
        self._folded = defaultdict(int)
        now = self.env._now
        p = self._P(now)
        start = self._window_start
        rows = [(0, "STOLEN", (now - start) - (p - self._window_p)),
                (3, "EXEC", self.exec_ticks - self._window_exec),
                (4, "DUMMYJOB", self.idle_ticks - self._window_idle)]
        rows += [(level, name, ticks) for (level, name), ticks in ledger.items()]
        for level, name, ticks in sorted(rows):
            if ticks:
                self.trace.emit(now, "cpu", name, level, ticks, start, now)
        self._ledger = defaultdict(int)
        self._window_start = now
        self._window_p = p
        self._window_idle = self.idle_ticks
        self._window_exec = self.exec_ticks
