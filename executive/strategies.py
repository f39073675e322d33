"""Hypothesis strategies for random machine workloads and TLOSS profiles, for property tests.

A *workload* is plain, printable data (so hypothesis can shrink it and a failure can be replayed):
templates of job and task code, the jobs and tasks present at tick 0, periodic and one-off
interrupts, and restart-group phase entries.  ``run_workload(workload, tloss)`` builds a machine,
runs it for ``workload.until`` ticks and returns the detail trace records; ``check`` from
``executive.invariants`` then tells whether the machine kept its invariants::

    from hypothesis import given, settings
    from executive.invariants import check
    from executive.strategies import workloads, tloss_profiles, run_workload, check_gap_bound

    @settings(max_examples=50, deadline=None)
    @given(w=workloads(), tl=tloss_profiles())
    def test_my_invariants(w, tl):
        recs = run_workload(w, tl)
        assert check(recs, tloss=tl, max_check_gap=check_gap_bound(w)) == []

Job template steps (``Workload.jobs[i]`` is a tuple of steps):

- ``("work", mct, gran_mct)``: ``mct`` MCT of code; ``gran_mct`` > 0 interpretive (a NEWJOB check
  every ``gran_mct`` and at its end), 0 basic (no check);
- ``("chk",)``: an explicit NEWJOB check;
- ``("inh", mct)``: INHINT, ``mct`` MCT, RELINT;
- ``("prio", nn)``: PRIOCHNG to PRIOnn;
- ``("sleep", key)`` / ``("wake", key)``: JOBSLEEP / JOBWAKE;
- ``("novac", prio, j)`` / ``("findvac", prio, j)``: create a job from template ``j`` (then RELINT);
- ``("wait", cs, k)``: WAITLIST task template ``k`` in ``cs`` centiseconds (then RELINT).

Task template steps: ``("work", mct)``, ``("novac"|"findvac", prio, j)``, ``("wake", key)``,
``("wait", cs, k)`` and ``("delay", cs)`` (VARDELAY: the rest of the task runs ``cs`` later).

To keep every run finite, a template only refers to templates of a higher *rank* (jobs and tasks
share one ranking), restart groups only re-create templates that refer to nothing, and interrupt
loads are modest; so every job ends, sleeps or is flushed well before ``until``.

Every strategy checks its arguments when it is called, as hypothesis's own do: a bad argument raises
``hypothesis.errors.InvalidArgument`` at once, not at the first draw.

hypothesis is a runtime dependency of the package (pyproject ``dependencies``), not only a test extra:
these strategies are public API for anyone writing property tests of the machine (README), and a
module whose purpose is to be a hypothesis strategy cannot work without it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from numbers import Real

from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

from . import ops
from . import stealing as models
from .activities import PhaseEntry, PhaseItem
from .clock import TICKS_PER_CS, TICKS_PER_MCT, TICKS_PER_SECOND
from .data_tables import Costs, machine_constants
from .machine import Machine
from .trace import Trace

__all__ = ["Workload", "workloads", "tloss_profiles", "build_machine", "run_workload", "check_gap_bound",
           "PRIOS", "TLOSS_KINDS"]

_COSTS = Costs()                      # the table build_machine's machines run on
_POOLS = machine_constants()["pools"]
_RUPTS = machine_constants()["interrupts"]


def _cost(section: str, name: str) -> int:
    return _COSTS(section, name)


# The worst-case Executive costs in MCT that a stretch of job code without a check can contain, from
# costs.toml: NOVAC and FINDVAC scanning every core set (FINDVAC also every VAC), WAITLIST, JOBWAKE,
# PRIOCHNG without a switch, and the largest switch overhead before a job's own first instruction.
_SETS, _VACS = _POOLS["core_sets"], _POOLS["vac_areas"]
_CALL_MCT = {
    "novac": _cost("executive", "NOVAC_BASE") + _SETS * _cost("executive", "NOVAC_PER_SET"),
    "findvac": (_cost("executive", "FINDVAC_BASE") + _VACS * _cost("executive", "FINDVAC_PER_VAC")
                + _SETS * _cost("executive", "NOVAC_PER_SET")),
    "wait": _cost("waitlist", "WAITLIST"),
    "wake": _cost("executive", "JOBWAKE"),
}
_SWITCH_MCT = max(_cost("executive", k) for k in ("CHANG", "NUCHANG2", "PRIOCHNG_SWITCH", "ENDOFJOB_SWITCH",
                                                   "JOBSLEEP_SWITCH"))
_PRIO_MCT = _cost("executive", "PRIOCHNG")


@dataclass(frozen=True)
class Workload:
    """A random machine workload (see the module docstring for the step vocabulary)."""

    jobs: tuple = ()          # job templates: tuples of steps
    tasks: tuple = ()         # task templates
    rank_job: tuple = ()      # rank of each job template (references go to higher ranks only)
    rank_task: tuple = ()
    spawns: tuple = ()        # jobs present at tick 0: (prio, findvac, template)
    initial: tuple = ()       # tasks on the waitlist at tick 0: (delay_cs, template)
    periodic: tuple = ()      # (vector, period_ticks, first_tick, front_mct, jask_mct); jask 0: none
    requests: tuple = ()      # one-off interrupts: (tick, vector, mct)
    phases: tuple = ()        # restart groups: (group, phase, 'job'|'task', template, prio_or_delay_cs)
    until: int = 3 * TICKS_PER_SECOND

    def describe(self) -> str:
        return (f"{len(self.jobs)} job / {len(self.tasks)} task templates, {len(self.spawns)} jobs and "
                f"{len(self.initial)} tasks at start, {len(self.periodic)} periodic interrupts")


# ------------------------------------------------------------------ running a workload
def _job_fn(steps, names):
    def job(m, j):
        for s in steps:
            k = s[0]
            if k == "work":
                yield ops.work(s[1], s[2])
            elif k == "chk":
                yield ops.CHK_OP
            elif k == "inh":
                yield ops.INH_OP
                yield ops.work(s[1])
                yield ops.REL_OP
            elif k == "prio":
                yield ops.prio(s[1])
            elif k == "sleep":
                yield ops.sleep(s[1])
            elif k == "wake":
                yield from m.jobwake(s[1])
                yield ops.REL_OP
            elif k in ("novac", "findvac"):
                call = m.novac if k == "novac" else m.findvac
                yield from call(s[1], names[0][s[2]])
                yield ops.REL_OP
            elif k == "wait":
                yield from m.waitlist(s[1], names[1][s[2]])
                yield ops.REL_OP
            else:
                raise ValueError(f"unknown job step {s!r}")
    return job


def _task_fn(steps, names):
    def task(m, t):
        for s in steps:
            k = s[0]
            if k == "work":
                yield ops.work(s[1])
            elif k == "wake":
                yield from m.jobwake(s[1])
            elif k in ("novac", "findvac"):
                call = m.novac if k == "novac" else m.findvac
                yield from call(s[1], names[0][s[2]])
            elif k == "wait":
                yield from m.waitlist(s[1], names[1][s[2]])
            elif k == "delay":
                yield ops.vardelay(s[1])
            else:
                raise ValueError(f"unknown task step {s!r}")
    return task


def _rupt_fn(front_mct, jask_mct):
    def handler(m):
        yield ops.work(front_mct)
        if jask_mct:
            yield ops.JASK_OP
            yield ops.work(jask_mct)
    return handler


def build_machine(workload: Workload, tloss, trace: Trace | None = None) -> Machine:
    """A started machine loaded with ``workload`` (not yet run)."""
    tr = trace if trace is not None else Trace(detail=True)
    m = Machine(tloss, tr)
    names = ([f"J{i}" for i in range(len(workload.jobs))], [f"T{i}" for i in range(len(workload.tasks))])
    for i, steps in enumerate(workload.jobs):
        m.entries[names[0][i]] = _job_fn(steps, names)
    for i, steps in enumerate(workload.tasks):
        m.entries[names[1][i]] = _task_fn(steps, names)
    for vector, period, first, front, jask in workload.periodic:
        m.vectors[vector] = _rupt_fn(front, jask)
    for tick, vector, mct in workload.requests:
        m.vectors.setdefault(vector, _rupt_fn(mct, 0))
    for group, phase, what, tmpl, arg in workload.phases:
        if what == "job":
            item = PhaseItem("job", names[0][tmpl], prio=arg, findvac=True)
        else:
            item = PhaseItem("task", names[1][tmpl], delay_cs=arg)
        m.set_phase(group, PhaseEntry(phase, [item]))
        m.tbase[group] = 0
    m.start()
    for prio, findvac, tmpl in workload.spawns:
        m.spawn(prio, names[0][tmpl], findvac=findvac)
    for delay, tmpl in workload.initial:
        m.schedule_task(delay, names[1][tmpl])
    for vector, period, first, front, jask in workload.periodic:
        m.start_periodic(vector, period, first)
    for tick, vector, mct in workload.requests:
        m.at(tick, m.request, vector)
    return m


def run_workload(workload: Workload, tloss, detail: bool = True, trace: Trace | None = None) -> list:
    """Run ``workload`` under ``tloss`` to ``workload.until`` and return the trace records
    (detail tracing on, ending with the ``account`` record)."""
    tr = trace if trace is not None else Trace(detail=detail)
    m = build_machine(workload, tloss, tr)
    m.run(workload.until)
    m.finish()
    return tr.records


def check_gap_bound(workload: Workload) -> int:
    """An upper bound, in processor ticks, on the stretch of any job's code without a NEWJOB check
    (basic work, INHINT sections and Executive calls in a row, at most one check spacing of
    interpretive code, and the largest switch overhead): the ``max_check_gap`` of
    ``invariants.most_urgent`` for this workload."""
    best = 0
    for steps in workload.jobs:
        cur = 0
        for s in steps:
            k = s[0]
            if k == "work":
                if s[2]:
                    # the first check comes one spacing in; the op ends with a check
                    best = max(best, cur + min(s[2], s[1]))
                    cur = 0
                else:
                    cur += s[1]
            elif k == "inh":
                cur += s[1]
            elif k == "chk":
                best = max(best, cur)
                cur = 0
            elif k == "prio":
                best = max(best, cur)
                cur = _PRIO_MCT
            elif k == "sleep":
                best = max(best, cur)
                cur = 0
            else:
                cur += _CALL_MCT[k]
        best = max(best, cur)
    return (best + _SWITCH_MCT) * TICKS_PER_MCT


# ------------------------------------------------------------------ argument checks
def _check_int(name: str, value, least: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidArgument(f"{name}={value!r} must be an integer")
    if value < least:
        raise InvalidArgument(f"{name}={value!r} must be at least {least}")


def _check_bool(name: str, value) -> None:
    if not isinstance(value, bool):
        raise InvalidArgument(f"{name}={value!r} must be True or False")


# ------------------------------------------------------------------ strategies
PRIOS = (0o05, 0o10, 0o20, 0o21, 0o22, 0o23, 0o30, 0o32)
"""The job priorities drawn (PRIOnn as octal numbers): below, at and above the flight program's."""

TLOSS_KINDS = ("constant", "profile", "bursts", "counters")
"""The kinds of TLOSS model ``tloss_profiles`` can draw."""

# a DAP jask long enough to overrun its 100-ms period (8,533 MCT) and so meet BAILOUT 32000
_OVERRUN_JASK_MCT = 9000


def workloads(*, max_jobs: int = 5, max_tasks: int = 4, max_work_mct: int = 3000,
              interrupts: bool = True, restarts: bool = True,
              until: int = 3 * TICKS_PER_SECOND) -> st.SearchStrategy[Workload]:
    """A random :class:`Workload`: 1 to ``max_jobs`` job templates and 0 to ``max_tasks`` task
    templates that create each other (NOVAC/FINDVAC, WAITLIST, VARDELAY), sleep and wake, change
    priority and hold INHINT, with work steps of 1 to ``max_work_mct`` MCT; up to 9 jobs and 10 tasks
    at tick 0 (enough to exhaust the core sets, the VAC areas or the Waitlist sometimes: 1201, 1202,
    1203); with ``interrupts``, periodic T4, DOWNRUPT and T5 (the DAP, with a jask that may overrun:
    32000) and up to four one-off KEY1/RADAR interrupts; with ``restarts``, up to two restart groups
    that re-create a job or a task.  The run lasts ``until`` ticks.  Loads stay modest so every run
    quiesces.

    Shrinking goes towards fewer, shorter templates, fewer jobs and tasks at the start, and no
    interrupts or restart groups.  Bad arguments raise ``InvalidArgument`` at once.
    """
    _check_int("max_jobs", max_jobs, 1)
    _check_int("max_tasks", max_tasks, 0)
    _check_int("max_work_mct", max_work_mct, 1)
    _check_bool("interrupts", interrupts)
    _check_bool("restarts", restarts)
    _check_int("until", until, 1)
    return _workloads(max_jobs, max_tasks, max_work_mct, interrupts, restarts, until)


@st.composite
def _workloads(draw, max_jobs, max_tasks, max_work_mct, interrupts, restarts, until):
    nj = draw(st.integers(1, max_jobs))
    nt = draw(st.integers(0, max_tasks))
    n = nj + nt
    ranks = draw(st.permutations(range(n)))
    rank_job, rank_task = tuple(ranks[:nj]), tuple(ranks[nj:])
    keys = ("A", "B")
    prio = st.sampled_from(PRIOS)
    gran = _cost("executive", "INTERP_CHECK")

    def refs_above(r):
        js = [j for j in range(nj) if rank_job[j] > r]
        ts = [k for k in range(nt) if rank_task[k] > r]
        return js, ts

    jobs = []
    for i in range(nj):
        js, ts = refs_above(rank_job[i])
        choices = [
            # basic code (twice as likely), dense check points, and the Executive's own spacing
            st.tuples(st.just("work"), st.integers(1, max_work_mct), st.sampled_from([0, 0, 40, gran])),
            st.tuples(st.just("chk")),
            st.tuples(st.just("inh"), st.integers(1, 300)),
            st.tuples(st.just("prio"), prio),
            st.tuples(st.just("sleep"), st.sampled_from(keys)),
            st.tuples(st.just("wake"), st.sampled_from(keys)),
        ]
        if js:
            choices.append(st.tuples(st.sampled_from(["novac", "findvac"]), prio, st.sampled_from(js)))
        if ts:
            choices.append(st.tuples(st.just("wait"), st.integers(1, 60), st.sampled_from(ts)))
        jobs.append(tuple(draw(st.lists(st.one_of(choices), min_size=1, max_size=6))))
    tasks = []
    for k in range(nt):
        js, ts = refs_above(rank_task[k])
        choices = [
            st.tuples(st.just("work"), st.integers(1, 120)),
            st.tuples(st.just("wake"), st.sampled_from(keys)),
            st.tuples(st.just("delay"), st.integers(1, 50)),
        ]
        if js:
            choices.append(st.tuples(st.sampled_from(["novac", "findvac"]), prio, st.sampled_from(js)))
        if ts:
            choices.append(st.tuples(st.just("wait"), st.integers(1, 60), st.sampled_from(ts)))
        tasks.append(tuple(draw(st.lists(st.one_of(choices), min_size=1, max_size=4))))
    # one more than the core sets and one more than the Waitlist's tasks: each pool can be exhausted
    spawns = tuple(draw(st.lists(st.tuples(prio, st.booleans(), st.integers(0, nj - 1)), max_size=_SETS + 1)))
    initial = tuple(draw(st.lists(st.tuples(st.integers(1, 100), st.integers(0, nt - 1)),
                                  max_size=_POOLS["waitlist_tasks"] + 1))) if nt else ()
    periodic = ()
    requests = ()
    if interrupts:
        per = []
        t4, down, t5 = _RUPTS["T4"], _RUPTS["DOWN"], _RUPTS["T5"]
        # handlers up to their table cost (T4RUPT, DOWNRUPT, the T5 front end, a DAP pass)
        if draw(st.booleans()):
            per.append(("T4", t4["period"], t4["phase"], draw(st.integers(20, _cost("interrupts", "T4RUPT"))), 0))
        if draw(st.booleans()):
            per.append(("DOWN", down["period"], down["phase"],
                        draw(st.integers(20, _cost("interrupts", "DOWNRUPT"))), 0))
        if draw(st.booleans()):
            # the DAP: inhibited front end, then the jask; occasionally long enough to overrun (32000)
            per.append(("T5", t5["period"], draw(st.integers(0, t5["period"] - 1)),
                        draw(st.integers(50, _cost("interrupts", "T5_FRONT"))),
                        draw(st.sampled_from([0, 300, _cost("interrupts", "DAP_PASS_A"), 3000, _OVERRUN_JASK_MCT]))))
        periodic = tuple(per)
        requests = tuple(draw(st.lists(st.tuples(st.integers(0, until // 2), st.sampled_from(["KEY1", "RADAR"]),
                                                 st.integers(10, 200)), max_size=4)))
    phases = ()
    if restarts:
        leaves_j = [j for j in range(nj) if not any(s[0] in ("novac", "findvac", "wait") for s in jobs[j])]
        leaves_t = [k for k in range(nt) if not any(s[0] in ("novac", "findvac", "wait") for s in tasks[k])]
        ph = []
        for g in draw(st.lists(st.integers(1, 6), max_size=2, unique=True)):
            opts = [("job", j) for j in leaves_j] + [("task", k) for k in leaves_t]
            if not opts:
                break
            what, tmpl = draw(st.sampled_from(opts))
            arg = draw(prio) if what == "job" else draw(st.integers(1, 300))
            ph.append((g, draw(st.integers(1, 40)), what, tmpl, arg))
        phases = tuple(ph)
    return Workload(tuple(jobs), tuple(tasks), rank_job, rank_task, spawns, initial, periodic, requests,
                    phases, until)


def tloss_profiles(*, max_fraction: float = 0.5, kinds=TLOSS_KINDS,
                   horizon: int = 3 * TICKS_PER_SECOND) -> st.SearchStrategy:
    """A random TLOSS model from ``executive.stealing`` of one of ``kinds`` (a non-empty tuple of
    distinct names from ``TLOSS_KINDS``): a constant fraction, a piecewise-linear profile (with steps)
    over ``horizon`` ticks, discrete bursts, or counter sources switched on and off within
    ``horizon``; the stolen fraction is at most ``max_fraction``, a number in [0, 1) (1 would stop
    the processor).

    Shrinking goes towards the first kind in ``kinds`` and no TLOSS.  Bad arguments raise
    ``InvalidArgument`` at once.
    """
    if isinstance(max_fraction, bool) or not isinstance(max_fraction, Real) \
            or not (0 <= max_fraction < 1):
        raise InvalidArgument(f"max_fraction={max_fraction!r} must be a number in [0, 1)")
    if not isinstance(kinds, tuple) or not kinds:
        raise InvalidArgument(f"kinds={kinds!r} must be a non-empty tuple of names from {TLOSS_KINDS}")
    bad = [k for k in kinds if k not in TLOSS_KINDS]
    if bad:
        raise InvalidArgument(f"kinds={kinds!r}: unknown kind(s) {bad}; choose from {TLOSS_KINDS}")
    if len(set(kinds)) != len(kinds):
        raise InvalidArgument(f"kinds={kinds!r} names a kind twice")
    _check_int("horizon", horizon, 1)
    return _tloss_profiles(Fraction(str(max_fraction)), kinds, horizon)   # 0.3 means 3/10 exactly


@st.composite
def _tloss_profiles(draw, max_fraction: Fraction, kinds, horizon):
    top = math.floor(max_fraction * 1000)
    frac = st.integers(0, top).map(lambda x: Fraction(x, 1000))
    kind = draw(st.sampled_from(kinds))
    if kind == "constant":
        return models.Constant(draw(frac))
    if kind == "profile":
        ts = sorted(draw(st.lists(st.integers(0, horizon), min_size=1, max_size=5)))
        return models.Profile([(t, draw(frac)) for t in ts])
    if kind == "bursts":
        period = draw(st.integers(100, 20_000))
        n = draw(st.integers(0, math.floor(period * max_fraction) // TICKS_PER_MCT))
        return models.Bursts(n, period, draw(st.integers(0, period - 1)))
    # counters: rates in counts/s, each one MCT; total at most max_fraction of the MCT in a second
    cap = math.floor(max_fraction * TICKS_PER_SECOND / TICKS_PER_MCT)
    srcs = []
    left = cap
    for _ in range(draw(st.integers(1, 3))):
        if left <= 0:
            break
        rate = draw(st.integers(0, left))
        left -= rate
        start = draw(st.integers(0, horizon))
        stop = draw(st.one_of(st.none(), st.integers(start + 1, horizon + 1)))
        srcs.append((rate, start, stop))
    return models.counter_sources(srcs)
