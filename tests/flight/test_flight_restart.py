"""Issue 4: a restart in P66 is survived (restart-burst: eight extra jobs at 10 s fill the core sets ->
31202 -> software restart): soft touchdown; every job (the sleeping V06N60 display job too) and every task
(RODTASK too) flushed; group 5 rebuilt so READACCS continues every 2 s; the next pass re-initialises
through STRTP66A with RODFLAG clear; CNTTHROT survives."""
from __future__ import annotations

import pytest

import guidance.p66 as g
from flight_runs import traced

TPS = 1_024_000


@pytest.fixture(scope="module")
def burst():
    calls = []
    orig = g.strtp66a

    def spy(e, pad):
        calls.append((e.RODFLAG, e.MODREG, e.CNTTHROT))
        return orig(e, pad)

    g.strtp66a = spy
    try:
        s, rec = traced("restart-burst")
    finally:
        g.strtp66a = orig
    return s, rec, calls


def test_restart_burst_is_survived(burst):
    s, rec, calls = burst
    assert [a["code"] for a in s["alarms"]] == ["31202"] and s["restarts"] == 1
    td = s["touchdown"]
    assert td is not None and abs(td["vz_mps"]) < 2.0 and td["vh_mps"] < 0.5
    assert s["p66"]["omissions"] == 0 and s["rodcomp_max_concurrency"] == 1


def test_restart_flushes_display_and_rod_work(burst):
    s, rec, _ = burst
    t_rst = next(t for t, k, n, d in rec if k == "restart")
    at = [(k, n) for t, k, n, d in rec if t == t_rst]
    flushed = {n for k, n in at if k == "flush"}
    assert {"SERVICER", "EXTRAJOB"} <= flushed
    # the SERVICER flushed is the one asleep on V06N60 (its display was the last one shown)
    sleeping = {d[0] for t, k, n, d in rec if t < t_rst and k == "sleep" and n == "SERVICER"}
    ids = {d[0] for t, k, n, d in rec if t == t_rst and k == "flush" and n == "SERVICER"}
    assert ids <= sleeping
    tasks = {n for k, n in at if k == "task_flush"}
    assert {"RODTASK", "READACCS"} <= tasks
    # no job that existed before the restart does anything afterwards
    before = {d[0] for t, k, n, d in rec if k == "job_new" and t < t_rst}
    assert not [r for r in rec if r[0] > t_rst and r[1] in ("rodcomp", "throttle", "display", "p66_test")
                and r[3][0] in before]
    # group 5 rebuilt: REREADAC first, READACCS every 2 s afterwards
    rebuilt = next(d for t, k, n, d in rec if k == "restart")[0]
    assert 5 in rebuilt
    assert next(n for t, k, n, d in rec if t > t_rst and k == "task_sched") == "REREADAC"
    pips = [d[0] for t, k, n, d in rec if k == "piptime" and t > t_rst]
    assert len(pips) >= 8 and all(b - a == 200 for a, b in zip(pips, pips[1:]))
    assert pips[0] - max(d[0] for t, k, n, d in rec if k == "piptime" and t < t_rst) <= 210


def test_p66_reinitialises_through_strtp66a(burst):
    s, rec, calls = burst
    # STARTP66 -> STRTP66A once at the start (RODFLAG clear, MODREG not yet 66), then once after the
    # restart with MODREG 66 kept and RODFLAG cleared by GOPROG3; CNTTHROT kept (not -TOOFEW)
    assert len(calls) == 2
    assert calls[0][1] == 66                  # STARTP66 set MODREG before calling STRTP66A
    rodflag, modreg, cnt = calls[1]
    assert rodflag is False and modreg == 66 and cnt > 0
    t_rst = next(t for t, k, n, d in rec if k == "restart")
    after = [d for t, k, n, d in rec if k == "p66_test" and t > t_rst]
    assert after and after[0][2] is True
    thr = [t for t, k, n, d in rec if k == "throttle" and t > t_rst]
    assert len(thr) >= 2 * (len(after) - 1)      # both throttlings per cycle resume
