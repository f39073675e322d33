"""Hand-worked Waitlist timelines: LONGCALL (LONGCYCL chunks), FIXDELAY against VARDELAY.

Every expected tick is derived in the comments from the pinned machine-level costs of
``conftest.PINNED`` (WAITLIST 117, T3RUPT 87, TASKOVER 20, VARDELAY 125, FIXDELAY 131, ADVAN_START 21
MCT) and machine.toml: 1 MCT = 12 ticks, 1 cs = 10,240 ticks, a LONGCALL chunk (LONGCYCL, DPBIT14) is
8,192 cs.  Ticks = MCT x 12.  A task is due at a whole centisecond: (the TIME3 centisecond at which it
is put on the list + its delay) x 10,240, and its first instruction runs T3RUPT = 1,044 ticks later.
No TLOSS.  Only the machine's public methods are used.
"""
from __future__ import annotations

from executive import ops
from executive.data_tables import machine_constants

from conftest import make, recs, ticks

CHUNK_CS = 8192                    # machine.toml [waitlist] longcall_chunk_cs (WAITLIST LONGCYCL)
CS = 10_240                        # ticks per centisecond
ADVAN = 21 * 12                    # 252: a job spawned at tick 0 starts its own code here (NUDIRECT)
WAITLIST = 117 * 12                # 1,404
T3RUPT = 87 * 12                   # 1,044
TASKOVER = 20 * 12                 # 240


def test_chunk_and_costs_are_the_hand_worked_ones():
    assert machine_constants()["waitlist"]["longcall_chunk_cs"] == CHUNK_CS
    assert machine_constants()["clock"]["ticks_per_cs"] == CS


def _longcall(delay_cs, until):
    ran = []

    def final(m, t, tag):
        ran.append((m.now, tag))
        yield ops.work(10)

    def job(m, j):
        yield from m.longcall(delay_cs, "FINAL", "tag")
        yield ops.REL_OP                     # LONGCALL, like WAITLIST, returns INHINTed

    m, tr = make(FINAL=final, JOB=job)
    m.spawn(0o20, "JOB")
    m.run(until)
    m.finish()
    return m, tr, ran


def test_longcall_over_two_chunks_runs_the_task_at_the_exact_centisecond():
    # 20,000 cs = 200 s: more than a WAITLIST may take (16,250 cs), served as 8,192 + 8,192 + 3,616
    m, tr, ran = _longcall(20_000, 205_000_000)
    # the job's LONGCALL charges WAITLIST (1,404) from 252 and lists LONGCYCL at 1,656 (centisecond 0),
    # due at 8,192 cs = 83,886,080 with 20,000 - 8,192 = 11,808 cs still to go
    # LONGCYCL runs at 83,886,080 + T3RUPT = 83,887,124; 11,808 > 8,192: another chunk, listed after its
    # WAITLIST at 83,888,528 (still centisecond 8,192), due at 16,384 cs = 167,772,160 (3,616 cs to go)
    # LONGCYCL runs at 167,773,204; 3,616 <= 8,192: WAITLIST of FINAL itself, listed at 167,774,608
    # (centisecond 16,384), due at 16,384 + 3,616 = 20,000 cs = 204,800,000: exactly the 20,000 cs
    sched = [(r[0], r[2], r[3][1], r[3][2]) for r in recs(tr, "task_sched")]
    assert sched == [
        (1_656, "LONGCYCL", 83_886_080, 8192),
        (83_888_528, "LONGCYCL", 167_772_160, 8192),
        (167_774_608, "FINAL", 204_800_000, 3616),
    ]
    assert sched[0][0] == ADVAN + WAITLIST
    assert sched[1][0] == CHUNK_CS * CS + T3RUPT + WAITLIST
    assert sched[-1][2] == 20_000 * CS
    assert ticks(tr, "task_run", "LONGCYCL") == [83_887_124, 167_773_204]
    # the final task starts T3RUPT after its due tick and gets LONGCALL's arguments
    assert ticks(tr, "task_run", "FINAL") == [204_800_000 + T3RUPT] == [204_801_044]
    assert ran == [(204_801_044, "tag")]
    assert ticks(tr, "task_end", "FINAL") == [204_801_044 + 120]
    # each LONGCYCL interrupt: T3RUPT, its WAITLIST, TASKOVER
    assert ticks(tr, "rupt_end", "T3") == [83_886_080 + T3RUPT + WAITLIST + TASKOVER,
                                           167_772_160 + T3RUPT + WAITLIST + TASKOVER,
                                           204_801_044 + 120 + TASKOVER]
    assert ticks(tr, "job_end", "JOB") == [1_656]
    assert recs(tr, "alarm") == []


def test_longcall_of_one_chunk_is_a_plain_waitlist_and_one_more_cs_is_a_longcycl():
    # 8,192 cs: not more than one chunk, so no LONGCYCL: FINAL itself is listed at 1,656, due 8,192 cs
    m, tr, ran = _longcall(CHUNK_CS, 84_000_000)
    assert [(r[0], r[2], r[3][1]) for r in recs(tr, "task_sched")] == [(1_656, "FINAL", 83_886_080)]
    assert ran == [(83_886_080 + T3RUPT, "tag")]
    # 8,193 cs: one LONGCYCL at 8,192 cs, which lists FINAL for the last 1 cs: due 8,193 cs = 83,896,320
    m, tr, ran = _longcall(CHUNK_CS + 1, 84_000_000)
    assert [(r[0], r[2], r[3][1], r[3][2]) for r in recs(tr, "task_sched")] == [
        (1_656, "LONGCYCL", 83_886_080, 8192), (83_888_528, "FINAL", 83_896_320, 1)]
    assert ran == [(83_896_320 + T3RUPT, "tag")] == [(83_897_364, "tag")]


def test_longcall_with_no_positive_delay_is_poodoo_21204():
    for delay in (0, -5):
        m, tr, ran = _longcall(delay, 50_000)
        # LONGCALL inhibits interrupts and finds the delay bad before any WAITLIST cost: POODOO at 252
        assert [(r[0], r[2], r[3][0]) for r in recs(tr, "alarm")] == [(ADVAN, "21204", "POODOO")]
        assert ticks(tr, "restart") == [ADVAN]
        assert recs(tr, "task_sched") == [] and ran == []
        assert ticks(tr, "flush", "JOB") == [ADVAN]


def _delayed(delay_op):
    seen = []

    def task(m, t):
        seen.append(("first", m.now))
        yield ops.work(10)
        yield delay_op(5)
        seen.append(("continued", m.now))        # the same generator resumes: locals survive
        yield ops.work(10)

    m, tr = make(A=task)
    m.schedule_task(10, "A")
    m.run(400_000)
    m.finish()
    return tr, seen


def test_fixdelay_and_vardelay_continue_at_the_next_listed_centisecond():
    # A is due at 10 cs = 102,400 and starts at 103,444; its 10 MCT end at 103,564.  FIXDELAY costs
    # 131 MCT, VARDELAY 125, each including the exit through TASKOVER (20), so the machine charges 111
    # (1,332 ticks) or 105 (1,260) before listing the continuation, then TASKOVER
    tr_f, seen_f = _delayed(ops.fixdelay)
    tr_v, seen_v = _delayed(ops.vardelay)
    sched_f = recs(tr_f, "task_sched", name="A")
    sched_v = recs(tr_v, "task_sched", name="A")
    assert sched_f[1][0] == 103_564 + 1_332 == 104_896
    assert sched_v[1][0] == 103_564 + 1_260 == 104_824
    # both are listed in centisecond 10 (102,400..112,639): due at 10 + 5 = 15 cs = 153,600, not at
    # listing time + 5 cs (156,096 / 156,024)
    assert sched_f[1][3][1:] == sched_v[1][3][1:] == (153_600, 5)
    assert ticks(tr_f, "rupt_end", "T3")[0] == 104_896 + TASKOVER == 105_136
    assert ticks(tr_v, "rupt_end", "T3")[0] == 104_824 + TASKOVER == 105_064
    # the cost difference is FIXDELAY - VARDELAY = 6 MCT = 72 ticks, and only that
    assert ticks(tr_f, "rupt_end", "T3")[0] - ticks(tr_v, "rupt_end", "T3")[0] == 72
    # the continuation: T3 at 153,600, first instruction at 154,644, its 10 MCT, TASKOVER
    # (the first part ends where its continuation is listed)
    for tr, seen, listed in ((tr_f, seen_f, 104_896), (tr_v, seen_v, 104_824)):
        assert ticks(tr, "task_run", "A") == [103_444, 154_644]
        assert seen == [("first", 103_444), ("continued", 154_644)]
        assert ticks(tr, "task_end", "A") == [listed, 154_644 + 120]
        assert ticks(tr, "rupt_end", "T3")[1] == 154_644 + 120 + TASKOVER
