"""The landing-radar read interlock (P20-P25 INITREAD, IMU_MODE_SWITCHING_ROUTINES RADSTALL/MODABORT;
jobs/radar.py), scenario option radar_interlock.

Hand-derived rule: a read takes the radar channel for ALT_READ_MS (LRALT) or VEL_READ_MS (LRVEL); its job
sleeps in RADSTALL with its CADR in RADCADR until the read ends.  A second job that starts a read and
reaches RADSTALL while the first is still asleep there finds RADCADR occupied: BAILOUT 31210 (LM131R1) /
01210 (Luminary 099) at that very instant, a restart that flushes both.  So the 31210 falls at the tick
of the second job's RADSTALL, strictly before the first job's read would have ended (its sleep tick +
500 ms), and with no conflict the interlock changes nothing at all.
"""
from __future__ import annotations

import json

from executive.trace import Trace
from jobs.radar import ALT_READ_MS, VEL_READ_MS
from tloss import runner

TPS = 1_024_000
TPMS = 1_024
LATE = {"sources": [{"rate": 6400, "start_s": 0.0, "stop_s": 30.0},
                    {"rate": 12800, "start_s": 20.0, "stop_s": None}]}   # 12.5 %, 22.5 % from 20 s


def _run(program, interlock, tloss_model=LATE, duration=30.0, scenario="apollo13-p66"):
    # The overlap of the two reads is hand-derived for the fixed-cost DAP stand-in's timing; the LM131R1
    # DAP's extra load (1/ACCS in SERVICER) moves the reads and brings 01466s at 22.5 % first, so these
    # runs keep the stand-in (options.attitude = "approximation").
    tr = Trace(detail=False)
    s = runner.run(runner.build_config(scenario, program=program, duration_s=duration,
                                       tloss_model=tloss_model, radar_interlock=interlock,
                                       sets=[["options.attitude", "approximation"]]), tr)
    return s, list(tr.records)


def test_a_second_reader_in_radstall_is_bailout_31210():
    s, rec = _run("LM131R1", True)
    assert [a["code"] for a in s["alarms"]] == ["31210"] and s["restarts"] == 1
    t_alarm = next(t for t, k, n, d in rec if k == "alarm")
    flushed = {n for t, k, n, d in rec if k == "flush" and t == t_alarm}
    assert {"LRHJOB", "LRVJOB"} <= flushed
    # the LRVJOB asleep in RADSTALL with its 500-ms read still running ...
    v_id = next(d[0] for t, k, n, d in rec if k == "flush" and t == t_alarm and n == "LRVJOB")
    v_sleep = next(t for t, k, n, d in rec if k == "sleep" and d[0] == v_id)
    assert v_sleep < t_alarm < v_sleep + VEL_READ_MS * TPMS
    # ... and the LRHJOB that LRHTASK started at the 8th R10,R11 pass: its RADSTALL is the alarm
    h_id = next(d[0] for t, k, n, d in rec if k == "flush" and t == t_alarm and n == "LRHJOB")
    h_new = next(t for t, k, n, d in rec if k == "job_new" and d[0] == h_id)
    assert v_sleep < h_new < t_alarm
    assert not [r for r in rec if r[1] == "sleep" and r[3][0] == h_id]      # it never slept


def test_without_the_interlock_both_reads_just_finish():
    s, rec = _run("LM131R1", False)
    assert s["alarms"] == [] and s["restarts"] == 0


def test_no_conflict_no_difference():
    """At 0 % TLOSS the reads never overlap (LRVJOB within ~0.3 s of READACCS, LRHJOB at +1.95 s), so the
    summary is byte-identical with the interlock on and off."""
    on, _ = _run("LM131R1", True, {"percent": 0.0})
    off, _ = _run("LM131R1", False, {"percent": 0.0})
    assert json.dumps(on, sort_keys=True) == json.dumps(off, sort_keys=True)


def test_luminary099_gives_01210_and_the_restart_frees_the_radar():
    s, rec = _run("LUMINARY099", True, {"percent": 30.0}, duration=40.0, scenario="attitude-hold-rod")
    codes = [a["code"] for a in s["alarms"]]
    assert codes and set(codes) <= {"01210", "01201", "01202"} and "01210" in codes
    t_first = next(t for t, k, n, d in rec if k == "alarm" and n == "01210")
    # after the restart (every MODECADR cleared) an altitude read completes again: an LRHJOB sleeps and
    # is woken ALT_READ_MS later and ends
    after = [(t, k, d[0]) for t, k, n, d in rec if n == "LRHJOB" and t > t_first and k in ("sleep", "wake")]
    sleeps = {j: t for t, k, j in after if k == "sleep"}
    wakes = {j: t for t, k, j in after if k == "wake"}
    done = [j for j in sleeps if j in wakes]
    assert done
    assert all(wakes[j] - sleeps[j] >= ALT_READ_MS * TPMS for j in done)
