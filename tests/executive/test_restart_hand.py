"""Hand-worked restart timelines: FASTCHNG rewriting a group's phase, and the public POODOO path.

Every expected tick is derived in the comments from the pinned machine-level costs of
``conftest.PINNED`` plus FASTCHNG: ADVAN_START 21, PHASCHNG_A 78, PHASCHNG_BC 145, FASTCHNG 13,
ALARM 100, ENEMA 600, RESTART_GROUP 150, T3RUPT 87 MCT; 1 MCT = 12 ticks, 1 cs = 10,240 ticks.  No
TLOSS.  Only the machine's public methods are used (phaschng, fastchng, alarm, poodoo, spawn, run).
"""
from __future__ import annotations

from executive import ops
from executive.activities import PhaseEntry, PhaseItem
from executive.data_tables import Costs
from executive.machine import Machine
from executive.stealing import Constant
from executive.trace import Trace

from conftest import PINNED, recs, ticks

COSTS = {**PINNED, "executive.FASTCHNG": 13}
ADVAN = 21 * 12                    # 252
ENEMA = 600 * 12                   # 7,200
GROUP = 150 * 12                   # 1,800: one restart group rebuilt
T3RUPT = 87 * 12                   # 1,044
CS = 10_240


def test_fastchng_cost_is_the_hand_worked_one():
    assert Costs().mct[("executive", "FASTCHNG")] == COSTS["executive.FASTCHNG"]


def _machine(**entries):
    tr = Trace(detail=True)
    m = Machine(Constant(0), tr, costs=Costs(overrides=COSTS))
    m.entries.update(entries)
    m.start()
    return m, tr


def _short(m, j):
    yield ops.work(10)


def test_fastchng_rewrites_the_phase_and_a_restart_rebuilds_from_the_new_entry():
    after = []

    def job(m, j):
        yield from m.phaschng(2, PhaseEntry(1, [PhaseItem("job", "OLD", prio=0o20)]))
        yield from m.fastchng(2, PhaseEntry(2, [PhaseItem("job", "NEW", prio=0o20)]))
        yield ops.work(100)
        yield from m.poodoo(0o1234)            # an arbitrary code: the machine records what it is given
        after.append(m.now)                    # never reached: POODOO does not return

    m, tr = _machine(JOB=job, OLD=_short, NEW=_short)
    m.spawn(0o10, "JOB")
    m.run(100_000)
    m.finish()
    # JOB starts at 252; PHASCHNG type A (78 MCT = 936) sets group 2 to phase 1 at 1,188;
    # FASTCHNG (13 MCT = 156) rewrites it to phase 2 at 1,344; 100 MCT of work to 2,544
    assert [(r[0], r[3]) for r in recs(tr, "phase")] == [(1_188, (2, 1)), (1_344, (2, 2))]
    assert 1_344 - 1_188 == 13 * 12
    # POODOO at 2,544: alarm, restart of group 2, JOB flushed
    assert [(r[0], r[2], r[3][0]) for r in recs(tr, "alarm")] == [(2_544, "01234", "POODOO")]
    assert [(r[0], r[3]) for r in recs(tr, "restart")] == [(2_544, ((2,),))]
    assert ticks(tr, "flush", "JOB") == [2_544]
    # ENEMA 7,200 then group 2's 1,800: NEW (not OLD) is created at 11,544 in set 0 with VAC1
    new = recs(tr, "job_new", name="NEW")
    assert [(r[0], r[3][1:4]) for r in new] == [(2_544 + ENEMA + GROUP, (0, 1, 0o20))] == [(11_544, (0, 1, 0o20))]
    assert recs(tr, "job_new", name="OLD") == []
    assert ticks(tr, "rupt_end", "GOJAM") == [11_544]
    # NEW starts directly (NUDIRECT) when the restart code ends, runs its 10 MCT after ADVAN
    assert ticks(tr, "job_end", "NEW") == [11_544 + ADVAN + 120] == [11_916]
    assert after == [] and m.restarts == 1


def test_fastchng_to_no_entry_leaves_nothing_to_rebuild():
    def job(m, j):
        yield from m.phaschng(2, PhaseEntry(1, [PhaseItem("job", "OLD", prio=0o20)]))
        yield from m.fastchng(2, None)
        yield from m.poodoo(0o1234)

    m, tr = _machine(JOB=job, OLD=_short)
    m.spawn(0o10, "JOB")
    m.run(100_000)
    # 252 + 936 + 156 = 1,344: the restart finds no active group; ENEMA alone, then idle
    assert [(r[0], r[3]) for r in recs(tr, "restart")] == [(1_344, ((),))]
    assert ticks(tr, "rupt_end", "GOJAM") == [1_344 + ENEMA] == [8_544]
    assert recs(tr, "job_new", name="OLD") == []


def test_poodoo_from_a_job_records_the_alarm_restarts_and_rebuilds_the_groups():
    after = []
    ticked = []

    def job(m, j):
        # a type-B phase (PHASCHNG_BC, 145 MCT): a job and a task to re-create
        yield from m.phaschng(3, PhaseEntry(5, [PhaseItem("job", "REBORN", prio=0o25),
                                                PhaseItem("task", "TICK", delay_cs=30)], kind="B"))
        yield from m.alarm(0o1520)             # ALARM returns: the job goes on
        yield ops.work(100)
        yield from m.poodoo(0o1521)
        after.append(m.now)

    def tick(m, t):
        ticked.append(m.now)
        yield ops.work(5)

    m, tr = _machine(JOB=job, REBORN=_short, TICK=tick)
    m.spawn(0o20, "JOB")
    m.run(400_000)
    m.finish()
    # PHASCHNG B: 252 + 145 x 12 = 1,992; ALARM 100 MCT: recorded at 3,192 (FAILREG empty: the code
    # goes in FAILREG and FAILREG+2); 100 MCT of work to 4,392; POODOO there (FAILREG+1 was empty: it
    # takes the code, and FAILREG+2 always does)
    assert ticks(tr, "phase") == [1_992]
    assert [(r[0], r[2], r[3]) for r in recs(tr, "alarm")] == [
        (3_192, "01520", ("ALARM", 0o1520, 0, 0o1520)),
        (4_392, "01521", ("POODOO", 0o1520, 0o1521, 0o1521)),
    ]
    assert m.prog_light and m.restarts == 1
    assert [(r[0], r[3]) for r in recs(tr, "restart")] == [(4_392, ((3,),))]
    assert [r[3][0] for r in recs(tr, "flush")] == [recs(tr, "job_new", name="JOB")[0][3][0]]
    # ENEMA to 11,592, group 3 to 13,392: REBORN in set 0 with VAC1 (everything was freed), and TICK
    # 30 cs after the restart code's centisecond (13,392 is in centisecond 1): due 31 cs = 317,440
    t_rebuilt = 4_392 + ENEMA + GROUP
    assert t_rebuilt == 13_392
    assert [(r[0], r[3][1:4]) for r in recs(tr, "job_new", name="REBORN")] == [(13_392, (0, 1, 0o25))]
    assert [(r[0], r[3][1:]) for r in recs(tr, "task_sched", name="TICK")] == [(13_392, (31 * CS, 30))]
    assert ticks(tr, "rupt_end", "GOJAM") == [13_392]
    assert ticks(tr, "job_end", "REBORN") == [13_392 + ADVAN + 120]
    # the re-created task runs T3RUPT after it is due
    assert ticked == [317_440 + T3RUPT] == [318_484]
    assert after == []
