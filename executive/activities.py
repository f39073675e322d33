"""What can hold the processor or wait for it: activities, jobs, waitlist tasks, restart-table entries.

These are the machine's records, shared by the processor, the Executive, the Waitlist and the restart
code.  Flight-program code (jobs/, tasks/) builds ``PhaseEntry`` and ``PhaseItem`` values for its
restart tables from here, without importing the machine.
"""
from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Restart", "Activity", "Job", "Task", "PhaseItem", "PhaseEntry"]


class Restart(Exception):
    """Raised by BAILOUT/POODOO inside code: the current activity is abandoned and ENEMA runs."""

    def __init__(self, code: int, how: str):
        super().__init__(f"{how} {code:05o}")
        self.code = code
        self.how = how


class Activity:
    """Something that can hold the processor: its generator and the state of its current work."""

    __slots__ = ("kind", "name", "gen", "remaining", "check_every", "done", "p_start", "overhead",
                 "inhint", "level", "id", "vector", "no_check_at", "used")

    def __init__(self, kind: str, name: str, gen, level: int):
        self.kind = kind            # 'RUPT', 'JASK', 'JOB', 'IDLE'
        self.name = name
        self.gen = gen              # the code: a generator of operations (executive.ops); None: cost only
        self.remaining = 0          # processor ticks left in the current work operation
        self.check_every = 0        # NEWJOB check-point spacing of that operation (0: basic code)
        self.done = 0               # processor ticks done in that operation
        self.p_start = 0            # P(t) when the current accounting interval began
        self.overhead = 0           # Executive overhead (ticks) to run before the activity's own work
        self.inhint = False
        self.level = level          # 1 interrupt, 2 jask, 3 job, 4 idle
        self.id = -1
        self.vector = None          # interrupt vector (RUPT, JASK)
        self.no_check_at = -1       # a check point at done == no_check_at is not taken (just resumed there)
        self.used = 0               # processor ticks not yet spent in the CPU ledger (executive.accounting)


class Job(Activity):
    """A job in a core set: priority word, VAC, sleep state."""

    __slots__ = ("prio", "word", "vac", "asleep", "wake_key", "entry")

    def __init__(self, jid: int, name: str, prio: int, word: int, vac: int, entry: str):
        super().__init__("JOB", name, None, 3)
        self.id = jid
        self.prio = prio
        self.word = word
        self.vac = vac
        self.asleep = False
        self.wake_key = None
        self.entry = entry


class Task:
    """A Waitlist entry: due tick, name, and the code to run (a function or a continuation)."""

    __slots__ = ("due", "seq", "name", "fn", "args", "gen", "id")

    def __init__(self, due, seq, name, fn, args, gen, tid):
        self.due, self.seq, self.name, self.fn, self.args, self.gen, self.id = due, seq, name, fn, args, gen, tid

    def key(self):
        return (self.due, self.seq)


@dataclass
class PhaseItem:
    """One thing a restart group re-creates: a job (NOVAC/FINDVAC) or a task (delay after TBASE)."""

    what: str                 # 'job' or 'task'
    name: str                 # entry name registered with the machine
    prio: int = 0             # job: PRIO (octal number)
    findvac: bool = True      # job: FINDVAC (True) or NOVAC
    delay_cs: int = 0         # task: delay after the group's TBASE
    args: tuple = ()


@dataclass
class PhaseEntry:
    """A restart group's phase (PHASCHNG): its number and what a restart re-creates from it."""

    phase: int
    items: list = field(default_factory=list)
    kind: str = "A"           # 'A' fixed, 'B' job + fixed, 'C' variable (PHASE_TABLE_MAINTENANCE)
