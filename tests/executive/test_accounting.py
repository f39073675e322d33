"""The CPU ledger (executive.accounting): processor time per activity and window, hand-worked and as a property.

Costs are the pinned figures of ``conftest.PINNED``: T3RUPT 87, TASKOVER 20, ADVAN_START 21,
ENDOFJOB_IDLE 40 MCT; 1 MCT = 12 ticks, 1 cs = 10,240 ticks.
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction

from hypothesis import given, settings

from executive import ops
from executive.stealing import Constant
from executive.strategies import build_machine, tloss_profiles, workloads
from executive.trace import Trace

from conftest import CS, MCT, make, recs


def _ledger(tr):
    """{(level, name): ticks} over the run, and {window: ticks} (each window's sum)."""
    total, windows = defaultdict(int), defaultdict(int)
    for _, _, name, (level, ticks, start, end) in recs(tr, "cpu"):
        total[(level, name)] += ticks
        windows[(start, end)] += ticks
    return dict(total), dict(windows)


def test_one_job_and_one_task_without_tloss():
    """A 1,000-MCT job spawned at 0 and a 50-MCT task due in 10 cs, run 2,000,000 ticks.

    The job: ADVAN_START 21 MCT (Executive) then 1,000 MCT of its own; ENDOFJOB_IDLE 40 MCT
    (Executive) into DUMMYJOB.  The task at 102,400: T3RUPT 87 + TASKOVER 20 = 107 MCT of RUPT:T3
    around 50 MCT of TASK:TICK.  Everything else is DUMMYJOB.
    """
    def job(m, j):
        yield ops.work(1000)

    def tick(m, t):
        yield ops.work(50)

    m, tr = make(JOB=job, TICK=tick)
    m.spawn(0o20, "JOB")
    m.schedule_task(10, "TICK")
    m.run(2_000_000)
    m.finish()
    total, windows = _ledger(tr)
    assert total == {(3, "JOB"): 1000 * MCT, (3, "EXEC"): (21 + 40) * MCT,
                     (1, "RUPT:T3"): (87 + 20) * MCT, (1, "TASK:TICK"): 50 * MCT,
                     (4, "DUMMYJOB"): 2_000_000 - (1000 + 61 + 107 + 50) * MCT}
    assert windows == {(0, 2_000_000): 2_000_000}


def test_windows_split_the_time_exactly_and_stolen_time_is_level_0():
    """Constant 1/4 TLOSS, windows of 20 cs: each window's records add up to 204,800 ticks, of which
    exactly a quarter (51,200) is STOLEN; a job's 30,000 MCT straddle windows and add up."""
    def job(m, j):
        yield ops.work(30_000)

    m, tr = make(tloss=Constant(Fraction(1, 4)), JOB=job)
    m.account_every(20 * CS)
    m.spawn(0o20, "JOB")
    m.run(5 * 20 * CS)
    m.finish()
    total, windows = _ledger(tr)
    assert windows == {(k * 20 * CS, (k + 1) * 20 * CS): 20 * CS for k in range(5)}
    stolen = [r[3][1] for r in recs(tr, "cpu", name="STOLEN")]
    assert stolen == [20 * CS // 4] * 5
    assert total[(3, "JOB")] == 30_000 * MCT


@settings(max_examples=40, deadline=None)
@given(workload=workloads(), tloss=tloss_profiles(max_fraction=0.4))
def test_ledger_adds_up_to_the_account_in_every_window(workload, tloss):
    """For random workloads (restarts included) and TLOSS models: every window's records add up to its
    length, and over the run levels 1-3 are the account's busy time, level 4 its idle, level 0 its stolen."""
    tr = Trace(detail=False)
    m = build_machine(workload, tloss, tr)
    m.account_every(7 * CS + 3)
    m.run(workload.until)
    m.finish()
    total, windows = _ledger(tr)
    for (start, end), ticks in windows.items():
        assert ticks == end - start
    (acc,) = recs(tr, "account")
    busy, idle, stolen, elapsed = acc[3]
    by_level = defaultdict(int)
    for (level, _), ticks in total.items():
        by_level[level] += ticks
    assert by_level[1] + by_level[2] + by_level[3] == busy
    assert by_level[4] == idle
    assert by_level[0] == stolen
