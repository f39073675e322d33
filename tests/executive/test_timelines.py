"""Hand-worked timelines of the machine core (issue 2), every expected tick derived from the costs.

Costs are the pinned machine-level figures of ``conftest.PINNED`` (the values of costs.toml when these
were worked out): T3RUPT 87, TASKOVER 20, TASKOVER_NEXT 77, CHANG 111, ADVAN_START 21, ENDOFJOB_SWITCH
204, ENDOFJOB_IDLE 40, PRIOCHNG 89 / 209 with switch, JOBSLEEP_IDLE 40, JOBWAKE 131, NOVAC 73 + 14 per
occupied core set, FINDVAC 82 + 2 per VAC in use + 14 per occupied core set, WAITLIST 117, ENEMA 600,
RESTART_GROUP 150, INTERP_CHECK 320 MCT.  1 MCT = 12 ticks, 1 cs = 10,240 ticks; a task due in 10 cs
from tick 0 fires at tick 102,400.  No TLOSS unless a test says so.
"""
from __future__ import annotations

from fractions import Fraction
import math

import pytest

from executive import ops
from executive.data_tables import Costs
from executive.machine import PhaseEntry, PhaseItem
from executive.stealing import Constant, counter_sources

from conftest import CS, MCT, PINNED, make, recs, ticks

T3 = 10 * CS                       # 102,400: a task scheduled at tick 0 with 10 cs
T3RUPT = 87 * MCT                  # 1,044
TASKOVER = 20 * MCT                # 240
ADVAN = 21 * MCT                   # 252


def dispatches(tr):
    return [(r[0], r[2], r[3][2]) for r in recs(tr, "dispatch")]


def test_costs_pinned_match_table():
    """Reports (does not hide) a re-calibration of costs.toml away from the hand-worked figures."""
    c = Costs()
    drift = {k: (v, c.mct[tuple(k.split(".", 1))]) for k, v in PINNED.items()
             if c.mct[tuple(k.split(".", 1))] != v}
    assert not drift, f"costs.toml changed from the pinned hand-timeline costs: {drift}"


# ------------------------------------------------------------------ preemption at a check point
def _low_high(low_body):
    def low(m, job):
        yield from low_body()

    def high(m, job):
        yield ops.work(1000)

    def task(m, t):
        yield ops.work(50)
        yield from m.findvac(0o22, "HIGH")

    m, tr = make(LOW=low, HIGH=high, TASK=task)
    m.spawn(0o20, "LOW")
    m.schedule_task(10, "TASK")
    m.run(400_000)
    acc = m.finish()
    return m, tr, acc


def test_prio20_preempted_at_next_check_point_by_prio22_from_task():
    def body():
        yield ops.work(10000, 320)                       # interpretive: a check every 320 MCT = 3,840 ticks
    m, tr, acc = _low_high(body)
    # LOW placed in set 0 at tick 0 (NUDIRECT), its own code from 21 MCT = 252
    assert dispatches(tr)[0] == (0, "LOW", "DIRECT")
    # T3 at 102,400; the task's first instruction 87 MCT later
    assert ticks(tr, "rupt", "T3") == [T3]
    assert ticks(tr, "task_run", "TASK") == [T3 + T3RUPT] == [103_444]
    # task work 50 MCT, FINDVAC with 1 VAC in use and 1 occupied set: 82 + 2 + 14 = 98 MCT
    new = recs(tr, "job_new", name="HIGH")[0]
    assert new[0] == 103_444 + 50 * MCT + 98 * MCT == 105_220
    assert new[3][1:3] == (1, 2)                         # core set 1, VAC2 (lowest free)
    assert ticks(tr, "rupt_end", "T3") == [105_220 + TASKOVER] == [105_460]
    # LOW had done 102,400 - 252 = 102,148 ticks; next check point at 27 x 3,840 = 103,680: 1,532 later
    assert dispatches(tr)[1] == (105_460 + 1_532, "HIGH", "CHANG") == (106_992, "HIGH", "CHANG")
    # CHANG 111 MCT = 1,332, then HIGH's 1,000 MCT
    assert ticks(tr, "job_end", "HIGH") == [106_992 + 1_332 + 12_000] == [120_324]
    assert dispatches(tr)[2] == (120_324, "LOW", "ENDOFJOB")
    # ENDOFJOB_SWITCH 204 MCT = 2,448, then the rest of LOW: 120,000 - 103,680 = 16,320
    assert ticks(tr, "job_end", "LOW") == [120_324 + 2_448 + 16_320] == [139_092]
    # then ENDOFJOB -> idle 40 MCT; no TLOSS: everything else idle
    assert acc == {"busy": 139_092 + 480, "idle": 400_000 - 139_572, "stolen": 0, "elapsed": 400_000}


def test_basic_code_is_not_preempted_without_a_check():
    def body():
        yield ops.work(10000)                            # basic code: no check point inside
    m, tr, acc = _low_high(body)
    # the interrupt took 105,460 - 102,400 = 3,060 ticks from LOW
    assert ticks(tr, "job_end", "LOW") == [ADVAN + 120_000 + 3_060] == [123_312]
    assert dispatches(tr)[1] == (123_312, "HIGH", "ENDOFJOB")
    assert ticks(tr, "job_end", "HIGH") == [123_312 + 2_448 + 12_000]


def test_explicit_check_in_basic_code_switches_there():
    def body():
        yield ops.work(9000)
        yield ops.CHK_OP
        yield ops.work(1000)
    m, tr, acc = _low_high(body)
    assert dispatches(tr)[1] == (ADVAN + 108_000 + 3_060, "HIGH", "CHANG") == (111_312, "HIGH", "CHANG")


# ------------------------------------------------------------------ PRIOCHNG
def _prio_pair(a_prio, new_prio, b_prio, b_findvac=False):
    def a(m, job):
        yield ops.work(100)
        yield ops.prio(new_prio)
        yield ops.work(100)

    def b(m, job):
        yield ops.work(50)

    m, tr = make(A=a, B=b)
    m.spawn(a_prio, "A")
    m.spawn(b_prio, "B", findvac=b_findvac)
    m.run(100_000)
    m.finish()
    return m, tr


def test_priochng_lowering_below_a_waiting_job_hands_over_at_once():
    m, tr = _prio_pair(0o30, 0o10, 0o20)
    # A's own work 252..1,452, then PRIOCHNG: B (PRIO20) is strictly more urgent than PRIO10
    assert recs(tr, "prio")[0][0] == 1_452 and recs(tr, "prio")[0][3][1:] == (0o30, 0o10)
    assert dispatches(tr)[1] == (1_452, "B", "PRIOCHNG")
    # PRIOCHNG with switch 209 MCT = 2,508; B's 50 MCT
    assert ticks(tr, "job_end", "B") == [1_452 + 2_508 + 600] == [4_560]
    assert dispatches(tr)[2] == (4_560, "A", "ENDOFJOB")
    assert ticks(tr, "job_end", "A") == [4_560 + 2_448 + 1_200] == [8_208]


def test_priochng_lowering_but_staying_above_does_not_switch():
    m, tr = _prio_pair(0o30, 0o21, 0o20)
    # PRIOCHNG without switch 89 MCT = 1,068
    assert ticks(tr, "job_end", "A") == [1_452 + 1_068 + 1_200] == [3_720]
    assert dispatches(tr)[1] == (3_720, "B", "ENDOFJOB")


def test_priochng_to_equal_prio_keeps_findvac_job_ahead_of_novac():
    m, tr = _prio_pair(0o30, 0o20, 0o20, b_findvac=False)
    assert ticks(tr, "job_end", "A") == [3_720]           # A's word (PRIO20 | VAC1) > B's (PRIO20 | FAKEPRET)


def test_priochng_to_equal_prio_yields_to_higher_vac():
    m, tr = _prio_pair(0o30, 0o20, 0o20, b_findvac=True)  # B holds VAC2 > A's VAC1
    assert dispatches(tr)[1] == (1_452, "B", "PRIOCHNG")


def _raise_case(new_prio):
    def a(m, job):
        yield ops.work(10000)                            # basic: B waits with NEWJOB set
        yield ops.prio(new_prio)
        yield ops.work(100)

    def b(m, job):
        yield ops.work(50)

    def task(m, t):
        yield from m.findvac(0o20, "B")

    m, tr = make(A=a, B=b, TASK=task)
    m.spawn(0o10, "A", findvac=False)
    m.schedule_task(10, "TASK")
    m.run(200_000)
    m.finish()
    return m, tr


def test_priochng_raising_never_switches_even_with_a_more_urgent_job_waiting():
    m, tr = _raise_case(0o30)
    # B created at 102,400 + 1,044 + FINDVAC (82 + 0 + 14 = 96 MCT = 1,152) = 104,596
    assert ticks(tr, "job_new", "B") == [104_596]
    # the interrupt took 104,596 + 240 - 102,400 = 2,436 ticks; A's basic work ends at 252 + 120,000 + 2,436
    assert recs(tr, "prio")[0][0] == 122_688
    assert ticks(tr, "job_end", "A") == [122_688 + 1_068 + 1_200] == [124_956]
    assert dispatches(tr)[1] == (124_956, "B", "ENDOFJOB")


def test_priochng_to_below_a_waiting_job_switches_even_when_raising():
    """EJSCAN rule: PRIOCHNG switches whenever a waiting job is strictly more urgent than the new word."""
    m, tr = _raise_case(0o15)
    assert dispatches(tr)[1] == (122_688, "B", "PRIOCHNG")


# ------------------------------------------------------------------ pools and alarms
def test_ninth_core_set_is_refused_with_1202_and_restart():
    def j(m, job):
        yield ops.work(100)

    def task(m, t):
        for _ in range(9):
            yield from m.novac(0o10, "J")

    m, tr = make(J=j, TASK=task)
    m.schedule_task(10, "TASK")
    m.run(300_000)
    # NOVAC with k occupied sets: 73 + 14k MCT; the k-th job (k = 0..7) is created at
    # 103,444 + sum_{i<=k} (73 + 14 i) x 12
    expect = []
    t = T3 + T3RUPT
    for k in range(8):
        t += (73 + 14 * k) * MCT
        expect.append(t)
    assert ticks(tr, "job_new", "J")[:8] == expect and expect[-1] == 115_156
    assert [r[3][1] for r in recs(tr, "job_new")[:8]] == list(range(8))   # sets handed out lowest first
    assert max(r[3][0] for r in recs(tr, "pools")) == 8
    # the 9th: NOVAC scans 8 occupied sets (73 + 112 = 185 MCT), then BAILOUT 31202
    alarm = recs(tr, "alarm")
    assert len(alarm) == 1
    assert alarm[0][0] == 115_156 + 185 * MCT == 117_376
    assert alarm[0][2] == "31202" and alarm[0][3] == ("BAILOUT", 0o31202, 0, 0o31202)
    assert ticks(tr, "restart") == [117_376]
    assert len(recs(tr, "flush")) == 8
    assert m.restarts == 1 and m.prog_light


def test_sixth_vac_is_refused_with_1201():
    def j(m, job):
        yield ops.work(100)

    def task(m, t):
        for _ in range(6):
            yield from m.findvac(0o10, "J")

    m, tr = make(J=j, TASK=task)
    m.schedule_task(10, "TASK")
    m.run(300_000)
    # FINDVAC with k VACs in use and k occupied sets: 82 + 2k + 14k MCT
    t = T3 + T3RUPT
    expect = []
    for k in range(5):
        t += (82 + 16 * k) * MCT
        expect.append(t)
    news = recs(tr, "job_new")
    assert [r[0] for r in news] == expect
    assert [r[3][2] for r in news] == [1, 2, 3, 4, 5]                 # VACs lowest first
    alarm = recs(tr, "alarm")
    assert [(r[0], r[2], r[3][0]) for r in alarm] == [(expect[-1] + 162 * MCT, "31201", "BAILOUT")]
    assert alarm[0][0] == 112_228
    assert ticks(tr, "restart") == [112_228]
    assert len(recs(tr, "flush")) == 5


def test_tenth_task_is_refused_with_1203():
    def x(m, t):
        yield ops.work(1)

    def job(m, j):
        for _ in range(10):
            yield from m.waitlist(100, "X")
        yield ops.REL_OP

    m, tr = make(X=x, JOB=job)
    m.spawn(0o20, "JOB")
    m.run(100_000)
    # WAITLIST 117 MCT = 1,404 each, from 252 on
    assert ticks(tr, "task_sched", "X") == [ADVAN + 1_404 * k for k in range(1, 10)]
    assert max(r[3][2] for r in recs(tr, "pools")) == 9
    alarm = recs(tr, "alarm")
    assert [(r[0], r[2]) for r in alarm] == [(ADVAN + 1_404 * 10, "31203")] == [(14_292, "31203")]
    assert len(recs(tr, "task_flush")) == 9 and len(recs(tr, "flush")) == 1
    assert ticks(tr, "restart") == [14_292]


def test_zero_delay_is_poodoo_21204_and_restart():
    def job(m, j):
        yield from m.waitlist(0, "X")

    m, tr = make(X=lambda m, t: iter(()), JOB=job)
    m.spawn(0o20, "JOB")
    m.run(50_000)
    assert [(r[0], r[2], r[3][0]) for r in recs(tr, "alarm")] == [(ADVAN + 1_404, "21204", "POODOO")]
    assert ticks(tr, "restart") == [ADVAN + 1_404]


def test_enema_frees_everything_and_rebuilds_only_active_groups():
    def j(m, job):
        yield ops.work(100)

    def sleeper(m, job):
        yield ops.sleep("never")

    def r(m, t):
        yield ops.work(5)

    def task(m, t):
        for _ in range(9):
            yield from m.novac(0o10, "J")

    m, tr = make(J=j, R=r, TASK=task, S=sleeper, Z=r, G3=j, G4=j)
    m.spawn(0o05, "S")                                        # sleeps in set 0 holding VAC1
    m.schedule_task(10, "TASK")
    m.schedule_task(1000, "Z")                                # still on the waitlist at the restart
    m.set_phase(5, PhaseEntry(3, [PhaseItem("task", "R", delay_cs=200)]))
    m.set_phase(2, PhaseEntry(21, [PhaseItem("job", "J", prio=0o20)]))
    m.set_phase(3, PhaseEntry(0, [PhaseItem("job", "G3", prio=0o20)]))      # phase 0: inactive
    m.set_phase(4, PhaseEntry(7, [PhaseItem("job", "G4", prio=0o20)]))
    m.set_phase(4, None)                                                    # cleared again
    m.tbase[5] = 0
    m.run(400_000)
    # S sleeps in set 0; the task's NOVACs start with 1 occupied set: 73 + 14 (k + 1)
    t = T3 + T3RUPT
    for k in range(1, 9):
        t += (73 + 14 * k) * MCT
    t_alarm = t
    assert ticks(tr, "alarm") == [t_alarm]
    rs = recs(tr, "restart")
    assert rs == [(t_alarm, "restart", "31202", ((2, 5),))]
    # everything freed: 8 jobs (the sleeper too) and the Z task
    assert sorted(r[2] for r in recs(tr, "flush")) == ["J"] * 7 + ["S"]
    assert [r[2] for r in recs(tr, "task_flush")] == ["Z"]
    # ENEMA 600 MCT, then group 2 (150 MCT): job J, then group 5 (150 MCT): task R due TBASE5 + 200 cs
    after = [r for r in tr.records if r[0] >= t_alarm and r[1] in ("job_new", "task_sched")]
    assert after[0][0] == t_alarm + 750 * MCT and after[0][1:3] == ("job_new", "J")
    assert after[0][3][1:4] == (0, 1, 0o20)                  # set 0, VAC1 again: all were freed
    assert after[1][0] == t_alarm + 900 * MCT and after[1][1:3] == ("task_sched", "R")
    assert after[1][3][1] == 200 * CS
    assert len(after) == 2                                   # nothing from groups 3 and 4
    assert ticks(tr, "rupt_end", "GOJAM") == [t_alarm + 900 * MCT]
    assert [r[2] for r in recs(tr, "task_run")][-1] != "Z"
    assert all(s is None for s in m.sets) and not any(m.vacs)      # J re-created, ran and ended
    assert [t.name for t in m.tasks] == ["R"]


def test_restart_task_already_past_is_due_in_one_cs():
    def r(m, t):
        yield ops.work(5)

    def job(m, j):
        yield from m.bailout(0o31203)

    m, tr = make(R=r, JOB=job)
    m.set_phase(5, PhaseEntry(3, [PhaseItem("task", "R", delay_cs=1)]))
    m.tbase[5] = 0
    m.at(5 * CS, m.spawn, 0o20, "JOB")
    m.run(2 * T3)
    t_r = ticks(tr, "restart")[0]
    assert t_r == 5 * CS + ADVAN
    sched = recs(tr, "task_sched", name="R")[0]
    # TBASE5 + 1 cs is long past: "IN 10 MS" -> 1 cs after the restart code's current centisecond
    assert sched[3][2] == 1
    assert sched[3][1] == (sched[0] // CS + 1) * CS


# ------------------------------------------------------------------ TLOSS
@pytest.mark.parametrize("f,w", [("0.15", 1000), ("0.13", 12345), ("0.5", 1), ("0.999", 7), ("0", 500)])
def test_constant_tloss_stretches_a_job_to_w_over_one_minus_f(f, w):
    def j(m, job):
        yield ops.work(w)

    m, tr = make(Constant(f), J=j)
    m.spawn(0o20, "J")
    m.run(math.ceil((21 + w + 40) * 12 / (1 - Fraction(f))) + 1)      # past ENDOFJOB -> idle
    acc = m.finish()
    F = Fraction(f)
    # ADVAN 21 MCT, then W MCT: (21 + W) x 12 processor ticks from tick 0
    assert ticks(tr, "job_end") == [math.ceil((21 + w) * 12 / (1 - F))]
    assert Constant(f).finish(0, w * 12) == math.ceil(w * 12 / (1 - F))
    assert acc["busy"] + acc["idle"] + acc["stolen"] == acc["elapsed"]
    assert acc["busy"] == (21 + w + 40) * 12


def test_two_radar_cdus_are_exactly_15_percent():
    model = counter_sources([(6400, 0, None), (6400, 0, None)])
    assert model.fraction_at(0) == Fraction(3, 20) == Fraction(12800) / Fraction(1_024_000, 12)
    assert Fraction(1_024_000, 12) == Fraction(256_000, 3)      # 85,333.33 MCT/s
    one = counter_sources([(12800, 0, None)])
    assert one.fraction_at(5_000_000) == Fraction(3, 20)
    # over one second exactly 15 % of the ticks are stolen: 153,600
    assert 1_024_000 - model.P(1_024_000) == 153_600
    # switched on and off: 7.5 % then 15 % in [1 s, 2 s), 7.5 % after
    sw = counter_sources([(6400, 0, None), (6400, 1_024_000, 2_048_000)])
    assert [sw.fraction_at(t) for t in (0, 1_024_000, 2_047_999, 2_048_000)] == \
        [Fraction(3, 40), Fraction(3, 20), Fraction(3, 20), Fraction(3, 40)]
    assert 3 * 1_024_000 - sw.P(3 * 1_024_000) == 76_800 * 3 + 76_800


# ------------------------------------------------------------------ tie rules and allocation order
def _ties(first, second, x_findvac=False, x_prio=0o10):
    """X (basic, PRIO10) runs; a task creates two PRIO20 jobs; X reaches a check point."""
    def x(m, job):
        yield ops.work(20000)
        yield ops.CHK_OP
        yield ops.work(100)

    def y(m, job):
        yield ops.work(10)

    def task(m, t):
        for name, fv in (first, second):
            if fv:
                yield from m.findvac(0o20, name, fn=y)
            else:
                yield from m.novac(0o20, name, fn=y)

    m, tr = make(X=x, TASK=task)
    m.spawn(x_prio, "X", findvac=x_findvac)
    m.schedule_task(10, "TASK")
    m.run(600_000)
    return m, tr, [d[1] for d in dispatches(tr)]


def test_tie_findvac_outranks_novac_either_order():
    assert _ties(("N", False), ("F", True))[2] == ["X", "F", "N", "X"]
    assert _ties(("F", True), ("N", False))[2] == ["X", "F", "N", "X"]


def test_tie_higher_vac_outranks_lower():
    m, tr, order = _ties(("F1", True), ("F2", True), x_findvac=True)
    vacs = {r[2]: r[3][2] for r in recs(tr, "job_new")}
    assert vacs == {"X": 1, "F1": 2, "F2": 3}
    assert order == ["X", "F2", "F1", "X"]


def test_tie_exactly_equal_words_leave_incumbent_and_lowest_set_first():
    m, tr, order = _ties(("N1", False), ("N2", False), x_prio=0o20)
    # X is NOVAC PRIO20 too: every word equal; X is never displaced; EJSCAN then takes set 1 before set 2
    assert order == ["X", "N1", "N2"]
    sets = {r[2]: r[3][1] for r in recs(tr, "job_new")}
    assert sets == {"X": 0, "N1": 1, "N2": 2}
    assert [r[1] for r in recs(tr, "dispatch")].count("dispatch") == 3
    assert dispatches(tr)[1][2] == "ENDOFJOB"


def test_freed_core_set_and_vac_are_reused_lowest_first():
    def a(m, job):
        yield ops.work(10)

    def b(m, job):
        yield ops.work(20000)

    def task(m, t):
        yield from m.findvac(0o05, "C", fn=a)

    m, tr = make(A=a, B=b, TASK=task)
    m.spawn(0o20, "A")                 # set 0, VAC1
    m.spawn(0o10, "B")                 # set 1, VAC2; runs after A (moved into set 0 by CHANJOB)
    m.schedule_task(10, "TASK")
    m.run(400_000)
    new = {r[2]: r[3][1:3] for r in recs(tr, "job_new")}
    assert new["A"] == (0, 1) and new["B"] == (1, 2)
    assert new["C"] == (1, 1)          # set 1 free again after the swap, VAC1 released by A


# ------------------------------------------------------------------ JOBSLEEP / JOBWAKE / idle
def test_jobsleep_keeps_core_set_and_vac_and_jobwake_resumes():
    def a(m, job):
        yield ops.work(100)
        yield ops.sleep("K")
        yield ops.work(100)

    def b(m, job):
        yield ops.work(10)

    def task(m, t):
        yield from m.findvac(0o10, "B")
        got = yield from m.jobwake("K")
        assert got is not None and got.name == "A"
        none = yield from m.jobwake("nobody")
        assert none is None

    m, tr = make(A=a, B=b, TASK=task)
    m.spawn(0o20, "A")
    m.run(50_000)
    # A sleeps at 252 + 1,200; keeps set 0 and VAC1
    assert ticks(tr, "sleep", "A") == [1_452]
    assert m.sets[0] is not None and m.sets[0].name == "A" and m.sets[0].asleep and m.vacs[1]
    m.schedule_task(10, "TASK")        # due at 51,200 cs boundary: (50,000 // 10,240 + 10) cs
    due = (50_000 // CS + 10) * CS
    m.run(300_000)
    # T3RUPT; FINDVAC with 1 VAC in use, 1 occupied set: 98 MCT -> B in set 1 with VAC2
    b_new = recs(tr, "job_new", name="B")[0]
    assert b_new[0] == due + T3RUPT + 98 * MCT and b_new[3][1:3] == (1, 2)
    # JOBWAKE 131 MCT; the failed JOBWAKE another 131; TASKOVER
    assert ticks(tr, "wake", "A") == [b_new[0] + 131 * MCT]
    t_end = b_new[0] + 2 * 131 * MCT + TASKOVER
    assert ticks(tr, "rupt_end", "T3") == [t_end]
    # A (word PRIO20|VAC1) outranks B (PRIO10): NUDIRECT, ADVAN 21 MCT, then its last 100 MCT
    assert dispatches(tr)[1] == (t_end, "A", "DIRECT")
    assert ticks(tr, "job_end", "A") == [t_end + ADVAN + 1_200]
    assert dispatches(tr)[2] == (t_end + ADVAN + 1_200, "B", "ENDOFJOB")


def test_jobsleep_switches_to_a_waiting_job():
    def a(m, job):
        yield ops.work(100)
        yield ops.sleep("K")

    def b(m, job):
        yield ops.work(10)

    m, tr = make(A=a, B=b)
    m.spawn(0o20, "A")
    m.spawn(0o10, "B")
    m.run(50_000)
    assert dispatches(tr)[1] == (1_452, "B", "JOBSLEEP")
    assert ticks(tr, "job_end", "B") == [1_452 + 203 * MCT + 120]


def test_dummyjob_idle_time_is_counted():
    def j(m, job):
        yield ops.work(1000)

    m, tr = make(Constant("0.25"), J=j)
    m.spawn(0o20, "J")
    m.run(1_024_000)
    acc = m.finish()
    assert ticks(tr, "job_end") == [math.ceil(12_252 * Fraction(4, 3))] == [16_336]
    assert acc["stolen"] == 256_000
    assert acc["busy"] == (21 + 1000 + 40) * MCT == 12_732
    assert acc["idle"] == 768_000 - 12_732
    assert m.idle_ticks == acc["idle"]


# ------------------------------------------------------------------ interrupts
def test_interrupt_waits_for_relint():
    def j(m, job):
        yield ops.INH_OP
        yield ops.work(1000)
        yield ops.REL_OP
        yield ops.work(100)

    def t4(m):
        yield ops.work(10)

    m, tr = make(J=j)
    m.vectors["T4"] = t4
    m.spawn(0o20, "J")
    m.at(5_000, m.request, "T4")
    m.run(50_000)
    assert ticks(tr, "inhint") == [ADVAN] and ticks(tr, "relint") == [ADVAN + 12_000]
    assert ticks(tr, "rupt", "T4") == [12_252]
    assert ticks(tr, "rupt_end", "T4") == [12_372]
    assert ticks(tr, "job_end", "J") == [12_372 + 1_200]


def test_interrupts_do_not_nest_and_go_in_hardware_order():
    def long(m):
        yield ops.work(1000)

    def short(m):
        yield ops.work(10)

    m, tr = make()
    m.vectors.update(T4=long, T5=short, DOWN=short)
    m.at(1_000, m.request, "T4")
    m.at(2_000, m.request, "DOWN")
    m.at(3_000, m.request, "T5")
    m.at(4_000, m.request, "T5")             # already pending: not queued twice
    m.run(50_000)
    seq = [(r[0], r[1], r[2]) for r in recs(tr, "rupt", "rupt_end")]
    assert seq == [(1_000, "rupt", "T4"), (13_000, "rupt_end", "T4"),
                   (13_000, "rupt", "T5"), (13_120, "rupt_end", "T5"),
                   (13_120, "rupt", "DOWN"), (13_240, "rupt_end", "DOWN")]


def test_taskover_runs_an_already_due_task_in_the_same_interrupt():
    def w10(m, t):
        yield ops.work(10)

    m, tr = make(A=w10, B=w10)
    m.schedule_task(10, "A")
    m.schedule_task(10, "B")
    m.run(300_000)
    assert ticks(tr, "rupt", "T3") == [T3]                     # one interrupt for both
    assert ticks(tr, "task_run", "A") == [103_444] and ticks(tr, "task_end", "A") == [103_564]
    # TASKOVER with RUPTAGN: 77 MCT to the next task
    assert ticks(tr, "task_run", "B") == [103_564 + 924] == [104_488]
    assert ticks(tr, "rupt_end", "T3") == [104_608 + TASKOVER] == [104_848]


def test_a_task_falling_due_during_another_gets_its_own_interrupt():
    def w1000(m, t):
        yield ops.work(1000)

    def w10(m, t):
        yield ops.work(10)

    m, tr = make(A=w1000, B=w10)
    m.schedule_task(10, "A")
    m.schedule_task(11, "B")                                   # due at 112,640, while A runs
    m.run(300_000)
    assert ticks(tr, "task_end", "A") == [103_444 + 12_000]
    # RUPTAGN was not set when A was dispatched: TASKOVER resumes, then TIME3's interrupt is taken
    assert ticks(tr, "rupt", "T3") == [T3, 115_684]
    assert ticks(tr, "task_run", "B") == [115_684 + T3RUPT]
    assert ticks(tr, "rupt_end", "T3") == [115_684, 115_684 + T3RUPT + 120 + TASKOVER]


def test_vardelay_continues_the_task_later():
    def a(m, t):
        yield ops.work(10)
        yield ops.vardelay(5)
        yield ops.work(10)

    m, tr = make(A=a)
    m.schedule_task(10, "A")
    m.run(400_000)
    # the continuation is scheduled at the VARDELAY (its 125 MCT less TASKOVER's 20 first)
    s = recs(tr, "task_sched", "A")
    assert len(s) == 2
    assert s[1][0] == T3 + T3RUPT + 120 + 105 * MCT
    assert s[1][3][1] == (s[1][0] // CS + 5) * CS
    assert ticks(tr, "task_run", "A") == [T3 + T3RUPT, s[1][3][1] + T3RUPT]


def test_dap_jask_runs_ahead_of_jobs_and_is_interruptible():
    def t5(m):
        yield ops.work(256)
        yield ops.JASK_OP
        yield ops.work(2000)

    def t4(m):
        yield ops.work(100)

    def j(m, job):
        yield ops.work(3000, 320)

    m, tr = make(J=j)
    m.vectors.update(T5=t5, T4=t4)
    m.spawn(0o20, "J")
    m.at(10_000, m.request, "T5")
    m.at(15_000, m.request, "T4")
    m.run(200_000)
    assert ticks(tr, "rupt", "T5") == [10_000]
    assert ticks(tr, "rupt_end", "T5") == [10_000 + 256 * MCT] == [13_072]   # front end, inhibited
    assert ticks(tr, "rupt", "T4") == [15_000]                                  # interrupts the jask
    holds = [(r[0], r[2]) for r in recs(tr, "hold")]
    assert (13_072, "JASK:T5") in holds and (16_200, "JASK:T5") in holds
    # jask 24,000 ticks + T4's 1,200 -> 38,272; only then the job
    assert (38_272, "J") in holds
    # J did 10,000 - 252 = 9,748 ticks before the T5; 36,000 in all
    assert ticks(tr, "job_end", "J") == [38_272 + 36_000 - 9_748]


@pytest.mark.parametrize("jask_mct,bail", [(9000, True), (8000, False)])
def test_t5_arriving_while_the_dap_still_runs_is_bailout_32000(jask_mct, bail):
    def t5(m):
        yield ops.work(256)
        yield ops.JASK_OP
        yield ops.work(jask_mct)

    m, tr = make()
    m.vectors["T5"] = t5
    m.start_periodic("T5", 102_400, 0)
    m.run(150_000)
    if bail:
        # jask 3,072 .. 3,072 + 108,000: still running at the next T5 (102,400)
        assert ticks(tr, "dap_bailout") == [102_400]
        assert [(r[0], r[2]) for r in recs(tr, "alarm")] == [(102_400, "32000")]
        assert ticks(tr, "restart") == [102_400]
    else:
        assert recs(tr, "alarm") == [] and recs(tr, "dap_bailout") == []
        assert ticks(tr, "rupt", "T5") == [0, 102_400]


def test_ninth_spawned_job_is_1202_and_restart_not_an_exception():
    def j(m, job):
        yield ops.work(10)

    m, tr = make(J=j)
    got = [m.spawn(0o10, "J", findvac=False) for _ in range(9)]
    assert got[-1] is None and all(g is not None for g in got[:8])
    assert [(r[0], r[2]) for r in recs(tr, "alarm")] == [(0, "31202")]
    assert ticks(tr, "restart") == [0] and len(recs(tr, "flush")) == 8
    assert m.schedule_task(0, "J") is None                      # delay 0 from outside: POODOO 21204
    assert [r[2] for r in recs(tr, "alarm")] == ["31202", "21204"]


def test_tloss_changes_are_recorded_at_their_ticks():
    from executive.stealing import Profile
    m, tr = make(Profile([(0, 0), (5_000, "0.1"), (5_000, "0.3")]))
    m.run(10_000)
    m.finish()
    assert [(r[0], r[3][0]) for r in recs(tr, "tloss")] == [(0, 0.0), (5_000, 0.1), (5_000, 0.3)]
    assert [r[0] for r in tr.records] == sorted(r[0] for r in tr.records)
