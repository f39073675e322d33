"""The invariant library: each checker passes on real machine traces and catches a deliberately
corrupted one (hand-made records)."""
from __future__ import annotations

import pytest

from executive import invariants as inv
from executive import ops
from executive.invariants import NoDetailError, Violation, check
from executive.stealing import Constant

from conftest import CS, make

TL = Constant("0.1")


def real_trace():
    """A PRIO20 job preempted by a PRIO22 job from a task, an INHINT section, a T5 with a DAP jask,
    T4, a READACCS-like task every 2 s (VARDELAY 200), a sleeping job woken by a task, under 10 %."""
    def low(m, job):
        yield ops.work(20000, 320)
        yield ops.INH_OP
        yield ops.work(500)
        yield ops.REL_OP
        yield ops.prio(0o10)
        yield ops.work(2000, 320)

    def high(m, job):
        yield ops.work(1000)
        yield ops.sleep("K")
        yield ops.work(100)

    def task(m, t):
        yield from m.findvac(0o22, "HIGH")

    def waker(m, t):
        yield from m.jobwake("K")

    def readaccs(m, t):
        while True:
            yield ops.work(143)
            yield ops.vardelay(200)

    def t5(m):
        yield ops.work(256)
        yield ops.JASK_OP
        yield ops.work(1966)

    def t4(m):
        yield ops.work(229)

    m, tr = make(TL, LOW=low, HIGH=high, TASK=task, WAKER=waker, READACCS=readaccs)
    m.vectors.update(T5=t5, T4=t4)
    m.spawn(0o20, "LOW")
    m.schedule_task(10, "TASK")
    m.schedule_task(300, "WAKER")
    m.schedule_task(5, "READACCS")
    m.start_periodic("T5", 102_400, 71_680)
    m.start_periodic("T4", 122_880, 7_680)
    m.run(7 * 1_024_000)
    m.finish()
    return tr.records


@pytest.fixture(scope="module")
def recs():
    return real_trace()


def kinds(recs):
    return {r[1] for r in recs}


def test_real_trace_is_clean_and_exercises_the_checked_kinds(recs):
    assert check(recs, tloss=TL, max_check_gap=(320 + 500 + 209) * 12 + 89 * 12) == []
    assert {"hold", "dispatch", "rupt", "rupt_end", "jask_end", "inhint", "relint", "prio", "sleep",
            "wake", "task_run", "pools", "account"} <= kinds(recs)
    assert any(r[1] == "dispatch" and r[3][2] == "CHANG" for r in recs)
    assert sum(1 for r in recs if r[1] == "task_run" and r[2] == "READACCS") >= 3


def test_summary_only_trace_is_refused():
    def j(m, job):
        yield ops.work(10)
    m, tr = make(detail=False, J=j)
    m.spawn(0o20, "J")
    m.run(10_000)
    m.finish()
    with pytest.raises(NoDetailError):
        check(tr.records)


def names(vs):
    return {v.name for v in vs}


def index(recs, pred):
    return next(i for i, r in enumerate(recs) if pred(r))


def test_time_monotonic_catches_time_going_back(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "dispatch" and r[0] > 0)
    bad.insert(i + 1, (bad[i][0] - 5, "hold", "X", (1, -1)))
    vs = inv.time_monotonic(bad)
    assert len(vs) == 1 and vs[0].tick == bad[i][0] - 5 and vs[0].records[0] == bad[i]


def test_account_balance_catches_lost_ticks(recs):
    bad = list(recs)
    a = bad[-1]
    assert a[1] == "account"
    bad[-1] = (a[0], "account", "CPU", (a[3][0], a[3][1] + 1, a[3][2], a[3][3]))
    vs = inv.account_balance(bad)
    assert [v.name for v in vs] == ["account_balance"] and vs[0].tick == a[0]
    # balanced, but idle disagrees with the model and the DUMMYJOB holds
    bad[-1] = (a[0], "account", "CPU", (a[3][0] - 12, a[3][1] + 12, a[3][2], a[3][3]))
    assert inv.account_balance(bad) == []
    assert len(inv.account_balance(bad, tloss=TL)) == 1
    assert inv.account_balance(recs, tloss=TL) == []
    assert len(inv.account_balance(recs, tloss=Constant("0.2"))) == 2
    assert names(inv.account_balance(bad[:-1])) == {"account_balance"}


def test_one_holder_catches_a_second_holder(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "rupt")
    t = bad[i][0]
    bad.insert(i + 1, (t, "hold", "LOW", (3, 1)))                 # a job holding inside an interrupt
    vs = inv.one_holder(bad)
    assert len(vs) == 1 and vs[0].tick == t and "in progress" in vs[0].message
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "hold" and r[2] == "HIGH")
    bad.insert(i + 1, (bad[i][0], "hold", "DUMMYJOB", (4, -1)))   # idle loop while HIGH runs
    assert names(inv.one_holder(bad)) == {"one_holder"}
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "hold" and r[3][0] == 2)
    bad.insert(i + 1, (bad[i][0], "hold", "LOW", (3, 1)))         # a job while the jask runs
    assert names(inv.one_holder(bad)) == {"one_holder"}


def test_switch_points_catches_a_time_slice(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "dispatch" and r[3][2] == "CHANG")
    d = bad[i]
    bad[i] = (d[0], "dispatch", d[2], d[3][:2] + ("TIMESLICE",))
    vs = inv.switch_points(bad)
    assert len(vs) == 1 and vs[0].tick == d[0] and vs[0].records == (bad[i],)
    # a JOBSLEEP switch with no sleep
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "dispatch" and r[3][2] == "JOBSLEEP")
    j = index(bad, lambda r: r[1] == "sleep" and r[0] == bad[i][0])
    del bad[j]
    assert "switch_points" in names(inv.switch_points(bad))
    # a CHANG back to a less urgent job
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "dispatch" and r[3][2] == "CHANG")
    d = bad[i]
    bad.insert(i + 1, (d[0] + 1, "dispatch", "LOW", (d[3][1], d[3][0], "CHANG")))
    assert any("not strictly more urgent" in v.message for v in inv.switch_points(bad))


def test_most_urgent_catches_a_passed_over_job(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "dispatch" and r[3][2] == "JOBSLEEP")
    t = bad[i][0]
    bad.insert(i, (t, "job_new", "URGENT", (99, 5, 0, 0o30, (0o30 << 9) | 0o120)))
    vs = inv.most_urgent(bad)
    # passed over at the JOBSLEEP switch and again when HIGH is woken (URGENT never runs)
    assert len(vs) == 2 and vs[0].tick == t and "URGENT" in vs[0].message
    assert vs[0].records[1][2] == "URGENT"


def test_most_urgent_bounded_lateness():
    """A basic-code job ignores a more urgent job for its whole 10,000 MCT: beyond any 1,000-MCT gap."""
    def low(m, job):
        yield ops.work(10000)

    def high(m, job):
        yield ops.work(10)

    def task(m, t):
        yield from m.findvac(0o22, "HIGH")

    m, tr = make(LOW=low, HIGH=high, TASK=task)
    m.spawn(0o20, "LOW")
    m.schedule_task(10, "TASK")
    m.run(300_000)
    m.finish()
    assert inv.most_urgent(tr.records) == []
    vs = inv.most_urgent(tr.records, max_check_gap=1000 * 12)
    assert len(vs) == 1 and "past a NEWJOB check" in vs[0].message
    assert inv.most_urgent(tr.records, max_check_gap=10000 * 12) == []


def test_pool_limits_catches_overflow_and_early_alarm(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "job_new")
    t = bad[i][0]
    extra = [(t, "job_new", f"X{k}", (100 + k, k + 1, 0, 0o05, 0o05 << 9)) for k in range(8)]
    bad[i + 1:i + 1] = extra
    vs = inv.pool_limits(bad)
    assert any("9 core sets in use (limit 8)" in v.message for v in vs)
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "job_new")
    bad.insert(i + 1, (bad[i][0], "alarm", "31202", ("BAILOUT", 0o31202, 0, 0o31202)))
    vs = inv.pool_limits(bad)
    assert len(vs) == 1 and "not exhausted" in vs[0].message


def test_pool_limits_accepts_real_exhaustion():
    def j(m, job):
        yield ops.work(10)

    def task(m, t):
        for _ in range(6):
            yield from m.findvac(0o10, "J")

    m, tr = make(J=j, TASK=task)
    m.schedule_task(10, "TASK")
    m.run(300_000)
    m.finish()
    assert any(r[1] == "alarm" and r[2] == "31201" for r in tr.records)
    assert inv.pool_limits(tr.records) == []
    assert inv.pool_limits(tr.records, pools=(8, 6, 9)) != []


def test_readaccs_period_catches_a_late_readaccs(recs):
    bad = list(recs)
    runs = [i for i, r in enumerate(bad) if r[1] == "task_run" and r[2] == "READACCS"]
    r = bad[runs[2]]
    bad[runs[2]] = (r[0], r[1], r[2], (r[3][0], r[3][1] + CS))
    vs = inv.readaccs_period(bad)
    assert len(vs) == 1 and vs[0].tick == r[0]
    # a restart starts a new chain: the interval across it is not checked
    bad.insert(runs[2], (r[0] - 1, "restart", "31202", ((5,),)))
    assert len(inv.readaccs_period(bad)) == 0 or all(v.tick > r[0] for v in inv.readaccs_period(bad))


def test_readaccs_period_catches_a_wrong_delay(recs):
    """A 201-cs re-scheduling, consistent in its task_sched and task_run, is still caught."""
    bad = list(recs)
    runs = [i for i, r in enumerate(bad) if r[1] == "task_run" and r[2] == "READACCS"]
    r = bad[runs[2]]
    si = max(i for i in range(runs[2]) if bad[i][1] == "task_sched" and bad[i][3][0] == r[3][0])
    s = bad[si]
    bad[si] = (s[0], s[1], s[2], (s[3][0], s[3][1] + CS, 201))
    bad[runs[2]] = (r[0], r[1], r[2], (r[3][0], r[3][1] + CS))
    vs = inv.readaccs_period(bad)
    assert len(vs) == 1 and vs[0].tick == r[0] and "201-cs" in vs[0].message


def test_readaccs_period_follows_time3_when_readaccs_ends_late():
    """WAITLIST counts the delay from the current TIME3 centisecond: at TLOSS 40 % READACCS ends more
    than 1 cs after its due time, its successor moves by that whole centisecond, and that is right."""
    from tloss import runner
    from executive.trace import Trace

    cfg = runner.build_config(tloss=40, duration_s=12.0)
    tr = Trace(detail=True)
    runner.run(cfg, tr)
    dues = [r[3][1] for r in tr.records if r[1] == "task_run" and r[2] == "READACCS"]
    gaps = {b - a for a, b in zip(dues, dues[1:])}
    assert any(g > inv.READACCS_PERIOD for g in gaps) and min(gaps) >= inv.READACCS_PERIOD
    assert inv.readaccs_period(tr.records) == []


def test_rodcomp_exclusive_catches_two_jobs_inside():
    ok = [(0, "rodcomp", "SERVICER", (1, "enter")), (5, "rodcomp", "SERVICER", (1, "throttle")),
          (6, "rodcomp", "RODJOB", (2, "enter")), (9, "rodcomp", "RODJOB", (2, "throttle"))]
    assert inv.rodcomp_exclusive(ok) == []
    bad = [ok[0], (3, "rodcomp", "RODJOB", (2, "enter")), ok[1], (9, "rodcomp", "RODJOB", (2, "throttle"))]
    vs = inv.rodcomp_exclusive(bad)
    assert len(vs) == 1 and vs[0].tick == 3 and vs[0].records == (ok[0], bad[1])
    # a flushed job leaves RODCOMP
    assert inv.rodcomp_exclusive([ok[0], (2, "flush", "SERVICER", (1,)), bad[1]]) == []
    # only checked when asked for
    assert "rodcomp_exclusive" not in names(check(bad, require_detail=False, require_account=False))
    assert "rodcomp_exclusive" in names(check(bad, require_detail=False, require_account=False,
                                              rodcomp_exclusive=True))


def _p66(*events):
    """Hand-made P66 records: 't' throttle, 'o+'/'o-' omission with/without alarm, 'a' 01466,
    'p' lateness test, 'r' restart."""
    out = []
    t = 0
    cnt = -3
    for e in events:
        t += 10
        if e == "p":
            out.append((t, "p66_test", "SERVICER", (1, 20, True)))
        elif e == "t":
            out.append((t, "throttle", "SERVICER", (1, 50.0, 3)))
            cnt += 1
        elif e in ("o+", "o-"):
            out.append((t, "p66_test", "SERVICER", (1, 160, False)))
            out.append((t, "omission", "SERVICER", (1, cnt, e == "o+")))
            cnt = -3
        elif e == "a":
            out.append((t, "alarm", "01466", ("ALARM", 0o1466, 0, 0o1466)))
        elif e == "r":
            out.append((t, "restart", "31202", ((5,),)))
    return out


def test_rule_01466():
    # TOOFEW 3: an omission after <= 3 throttlings raises 01466, after 4 not
    assert inv.rule_01466(_p66("p", "t", "t", "t", "o+", "a", "p", "t", "t", "t", "t", "o-"), too_few=3) == []
    # a restart does not reset CNTTHROT
    assert inv.rule_01466(_p66("p", "t", "t", "r", "t", "t", "o-"), too_few=3) == []
    bad = _p66("p", "t", "t", "r", "t", "t", "o+", "a")
    vs = inv.rule_01466(bad, too_few=3)
    assert len(vs) == 1 and "after 4 throttlings" in vs[0].message and vs[0].tick == 70
    # an old CNTTHROT that does not match the count
    om = [(10, "p66_test", "S", (1, 20, True)), (20, "throttle", "S", (1, 50.0, 3)),
          (30, "omission", "S", (1, -1, True)), (31, "alarm", "01466", ("ALARM", 0o1466, 0, 0o1466))]
    vs = inv.rule_01466(om, too_few=3)
    assert len(vs) == 1 and "old CNTTHROT -1" in vs[0].message
    # the omission says 01466 but no alarm follows; an 01466 with no omission
    assert len(inv.rule_01466(_p66("p", "o+", "p"), too_few=3)) == 1
    assert len(inv.rule_01466(_p66("p", "t", "a"), too_few=3)) == 1
    # missing alarm after 4 throttlings would be 01466 with TOOFEW 4
    assert len(inv.rule_01466(_p66("p", "t", "t", "t", "t", "o-"), too_few=4)) >= 1
    assert inv.rule_01466(_p66("p", "o+"), too_few=None) == []


def test_no_nesting_catches_a_nested_interrupt(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "rupt" and r[2] == "T4")
    t = bad[i][0]
    bad.insert(i + 1, (t + 1, "rupt", "DOWN", ("DOWN",)))
    vs = inv.no_nesting(bad)
    assert vs and vs[0].tick == t + 1 and vs[0].records[0] == bad[i]
    assert inv.no_nesting(recs) == []


def test_inhint_exclusive_catches_an_interrupt_under_inhint(recs):
    bad = list(recs)
    i = index(bad, lambda r: r[1] == "inhint")
    t = bad[i][0]
    bad.insert(i + 1, (t + 1, "rupt", "T4", ("T4",)))
    vs = inv.inhint_exclusive(bad)
    assert len(vs) == 1 and vs[0].tick == t + 1 and vs[0].records[0] == bad[i]
    assert inv.inhint_exclusive(recs) == []


def test_check_api(recs):
    bad = list(recs)
    bad.append((bad[-1][0] - 1, "hold", "X", (1, -1)))
    vs = check(bad, only=["time_monotonic"])
    assert vs == [Violation("time_monotonic", bad[-1][0], vs[0].message)]
    assert str(vs[0]).startswith("time_monotonic at tick ")
    with pytest.raises(KeyError):
        check(recs, only=["nope"])
    assert inv.format_violations(vs) == str(vs[0])
    # JSON-style records (lists) are accepted
    as_lists = [[r[0], r[1], r[2], list(r[3])] for r in recs]
    assert check(as_lists, tloss=TL) == []
