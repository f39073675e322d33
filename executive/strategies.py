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
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from hypothesis import strategies as st

from . import ops
from . import stealing as models
from .machine import Machine, PhaseEntry, PhaseItem
from .trace import Trace

MCT = 12
CS = 10_240
SECOND = 1_024_000

# worst-case Executive costs in MCT that a stretch of job code without a check can contain
# (costs.toml: FINDVAC 82 + 2 x 5 + 14 x 8, NOVAC 73 + 14 x 8, WAITLIST 117, JOBWAKE 131, PRIOCHNG 89,
#  and the largest switch overhead PRIOCHNG_SWITCH 209 before the job's own first instruction)
_CALL_MCT = {"novac": 73 + 14 * 8, "findvac": 82 + 2 * 5 + 14 * 8, "wait": 117, "wake": 131}
_SWITCH_MCT = 209
_PRIO_MCT = 89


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
    until: int = 3 * SECOND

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
    return (best + _SWITCH_MCT) * MCT


# ------------------------------------------------------------------ strategies
PRIOS = (0o05, 0o10, 0o20, 0o21, 0o22, 0o23, 0o30, 0o32)


@st.composite
def workloads(draw, max_jobs: int = 5, max_tasks: int = 4, max_work_mct: int = 3000,
              interrupts: bool = True, restarts: bool = True, until: int = 3 * SECOND):
    """A random workload: job and task templates that create each other (NOVAC/FINDVAC, WAITLIST,
    VARDELAY), sleep and wake, change priority, hold INHINT; jobs and tasks at tick 0 (enough to
    exhaust the pools sometimes); periodic T4/DOWN/T5 (with a DAP jask) and one-off interrupts; and
    restart groups that re-create a job or task.  Loads stay modest so every run quiesces."""
    nj = draw(st.integers(1, max_jobs))
    nt = draw(st.integers(0, max_tasks))
    n = nj + nt
    ranks = draw(st.permutations(range(n)))
    rank_job, rank_task = tuple(ranks[:nj]), tuple(ranks[nj:])
    keys = ("A", "B")
    prio = st.sampled_from(PRIOS)

    def refs_above(r):
        js = [j for j in range(nj) if rank_job[j] > r]
        ts = [k for k in range(nt) if rank_task[k] > r]
        return js, ts

    jobs = []
    for i in range(nj):
        js, ts = refs_above(rank_job[i])
        choices = [
            st.tuples(st.just("work"), st.integers(1, max_work_mct), st.sampled_from([0, 0, 40, 320])),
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
    spawns = tuple(draw(st.lists(st.tuples(prio, st.booleans(), st.integers(0, nj - 1)), max_size=9)))
    initial = tuple(draw(st.lists(st.tuples(st.integers(1, 100), st.integers(0, nt - 1)), max_size=10))) if nt else ()
    periodic = ()
    requests = ()
    if interrupts:
        per = []
        if draw(st.booleans()):
            per.append(("T4", 122_880, 7_680, draw(st.integers(20, 229)), 0))
        if draw(st.booleans()):
            per.append(("DOWN", 20_480, 5_120, draw(st.integers(20, 69)), 0))
        if draw(st.booleans()):
            # the DAP: inhibited front end, then the jask; occasionally long enough to overrun (32000)
            per.append(("T5", 102_400, draw(st.integers(0, 102_399)), draw(st.integers(50, 256)),
                        draw(st.sampled_from([0, 300, 1966, 3000, 9000]))))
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


@st.composite
def tloss_profiles(draw, max_fraction: float = 0.5, kinds=("constant", "profile", "bursts", "counters"),
                   horizon: int = 3 * SECOND):
    """A random TLOSS model from ``executive.stealing``: a constant fraction, a piecewise-linear profile
    (with steps), discrete bursts, or counter sources switched on and off; stolen fraction at most
    ``max_fraction``."""
    top = int(max_fraction * 1000)
    frac = st.integers(0, top).map(lambda x: Fraction(x, 1000))
    kind = draw(st.sampled_from(kinds))
    if kind == "constant":
        return models.Constant(draw(frac))
    if kind == "profile":
        ts = sorted(draw(st.lists(st.integers(0, horizon), min_size=1, max_size=5)))
        return models.Profile([(t, draw(frac)) for t in ts])
    if kind == "bursts":
        period = draw(st.integers(100, 20_000))
        n = draw(st.integers(0, int(period * max_fraction) // MCT))
        return models.Bursts(n, period, draw(st.integers(0, period - 1)))
    # counters: rates in counts/s, each 1 MCT; total at most max_fraction of 85,333 MCT/s
    cap = int(max_fraction * SECOND / MCT)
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
