"""The LM131R1 DAP on the machine (tasks/dap.py): costs follow the path, T6RUPT turns jets off at TIME6,
the overrun is BAILOUT 32000, 1/ACCS is SERVICER job work, the validation offset costs its counter cycles."""
from __future__ import annotations

import functools

import pytest

from executive.clock import TICKS_PER_TIME6, TIME6_PHASE
from executive.data_tables import Costs
from executive.trace import Trace
from guidance.plant.disturbance import CduOffset
from tloss import runner

COSTS = Costs()


@functools.lru_cache(maxsize=None)
def _run(scenario, duration_s, tloss=None, detail=False, **options):
    cfg = runner.build_config(scenario, tloss=tloss, duration_s=duration_s)
    cfg["options"].update(options)
    cfg["options"]["attitude"] = "rigidbody"
    tr = Trace(detail=detail)
    r = runner.Run(cfg, tr)
    s = r.execute()
    return s, tuple(tr.records), r


def _of(records, kind):
    return [r for r in records if r[1] == kind]


def test_pass_cost_is_the_sum_of_its_costed_segments():
    """Every dap_pass record's MCT is the [dap] costs of the segments its path names, and the CPU ledger
    (an independent account kept by the processor) charged exactly those passes to RUPT:T5 + JASK:T5."""
    s, recs, _ = _run("hover-disturbed", 10.05)          # the pass at 9.97 s has ended by 10.05 s
    passes = _of(recs, "dap_pass")
    assert len(passes) == 100
    for tick, _, _, (entry, mct, front, gts, path, cdu) in passes:
        segs = path.split(",")
        assert all(("dap", x) in COSTS.mct for x in segs)
        assert mct == sum(COSTS("dap", x) for x in segs)
        assert 0 < front < mct and tick > entry
    # over the whole run (a pass's jask can be preempted across a window's end by READACCS at T3 level)
    ledger = sum(r[3][1] for r in _of(recs, "cpu") if r[2] in ("RUPT:T5", "JASK:T5"))
    assert ledger == sum(p[3][1] for p in passes) * 12


def test_t6rupt_turns_the_jets_off_at_time6():
    """Each T6RUPT was requested on a TIME6 pulse, served no earlier, and wrote the jets at its end."""
    s, recs, _ = _run("hover-disturbed", 20.0)
    t6 = _of(recs, "t6rupt")
    assert t6, "the disturbed hover must fire short jets"
    jets_t6 = {r[0] for r in _of(recs, "jets") if r[2] == "T6"}
    for tick, _, _, (request, axis) in t6:
        assert (request - TIME6_PHASE) % TICKS_PER_TIME6 == 0
        assert tick >= request and axis in ("P", "U", "V")
    assert jets_t6 <= {r[0] for r in t6}
    assert s["dap"]["t6rupts"] == len(t6)


def test_quiet_hover_holds_attitude_without_jets():
    s, recs, r = _run("hover-lr-bypassed", 20.0)
    d = s["dap"]
    assert d["passes"] == 200 and d["rcs_firings"] == 0 and d["t6rupts"] == 0 and d["overruns"] == 0
    assert max(abs(a) for a in r.lm.gim) < 1e-6


def test_disturbed_hover_follows_the_offset_and_stays_bounded():
    """The DAP nulls what it sees (true CDU + offset), so the body moves against the 1.5-deg offset; it must
    not run away (excursion within offset + deadband + a margin of one deadband)."""
    s, recs, r = _run("hover-disturbed", 30.0)
    assert s["dap"]["rcs_firings"] > 0
    assert s["touchdown"] is None and s["restarts"] == 0
    import math
    assert max(abs(math.degrees(a)) for a in r.lm.gim) < 1.5 + 1.0 + 1.0


def test_cdu_offset_counter_cycles_are_stolen_time():
    s, recs, _ = _run("hover-disturbed", 10.0)
    moved = sum(CduOffset(1.5).moves(1000))           # updates 0 .. 999 (10 s)
    assert s["cpu"]["stolen_ticks"] == moved * 12


def test_overrun_is_bailout_32000_and_the_dap_restarts_through_dapidler():
    """At 70 % TLOSS a ~1,900-MCT pass with T4RUPT and DOWNRUPT beside it can outlast 100 ms: the next
    T5RUPT finds the jask running (PAXIS CCS DAPZRUPT -> BAILOUT OCT 32000, P-AXIS_RCS_AUTOPILOT p.1413);
    after the restart the DAP idles until 1/ACCSET (PRIO 27) has run, then passes resume."""
    s, recs, _ = _run("hover-lr-bypassed", 6.0, tloss=70)
    codes = [a["code"] for a in s["alarms"]]
    assert "32000" in codes and s["restarts"] >= 1
    assert s["dap"]["overruns"] >= 1
    first = next(r[0] for r in recs if r[1] == "alarm" and r[2] == "32000")
    bail = next(r[0] for r in recs if r[1] == "dap_bailout")
    assert bail == first
    assert any(r[1] == "dap_pass" and r[0] > first for r in recs)          # the DAP came back
    assert any(r[1] == "job_new" and r[2] == "1/ACCSET" and r[0] > first for r in recs)


def test_one_over_accs_runs_in_servicer():
    """1/ACCS is SERVICER job work: with it, the SERVICER job's processor time in each 2-s window differs from
    the approximation's (same guidance, 1/ACCS at its fixed cost_model 7.2 share SERVOUT_ACCS) by exactly one
    costed 1/ACCS path less that share (1/ACCS is charged once, not twice)."""
    s, recs, _ = _run("hover-lr-bypassed", 10.0)
    tr = Trace()
    cfg = runner.build_config("hover-lr-bypassed", duration_s=10.0)
    cfg["options"]["attitude"] = "approximation"
    runner.run(cfg, tr)

    def serv(rs):
        return {r[3][2]: r[3][1] for r in rs if r[1] == "cpu" and r[2] == "SERVICER"}

    new, old = serv(recs), serv(tr.records)
    assert set(new) == set(old) and len(new) >= 4
    c = functools.partial(COSTS, "dap")
    paths = {c("ONE_OVER_ACCS") + c(x) for x in ("TIMEGMBL", "ONE_OVER_ACCS_DOWNGTS", "ONE_OVER_ACCS_INGTS")}
    share = COSTS("jobs", "SERVOUT_ACCS")
    for w0 in new:
        assert (new[w0] - old[w0]) // 12 + share in paths and (new[w0] - old[w0]) % 12 == 0


def test_detail_trace_of_the_disturbed_hover_keeps_the_invariants():
    """The scheduling invariants (executive/invariants.py) hold with T6RUPTs, the DAP's jask and the CDU
    counter train in the stolen-time model (rebuilt by the checker from the trace header)."""
    from tloss.recording import run_checked

    summary, violations = run_checked(runner.build_config("hover-disturbed", duration_s=10.0))
    assert summary["dap"]["t6rupts"] > 0
    assert violations == [], "\n".join(map(str, violations[:5]))


def test_closed_loop_disturbance_torque_is_flown_against():
    """[disturbance] torque: a steady 300 N m about Q (0.6 deg/s^2 at 7.4 t, a quarter of one jet pair)
    on the quiet hover: the DAP fires against it and holds the attitude in a limit cycle near its coast
    deadband (DB 0.3 deg + FLAT 0.8 deg with GTS allowed; measured peak 1.78 deg over 40 s)."""
    import math

    from tloss.scenario import validate
    from jobs.program import program_names

    raw = {"scenario": {"name": "t", "duration_s": 20.0},
           "initial": {"h_m": 40.0, "vz_mps": 0.0, "vh_mps": 0.0}, "options": {"lrbypass": True},
           "disturbance": {"torque": {"constant_nm": [0.0, 300.0, 0.0]}},
           "crew": [{"t_s": 0.0, "action": "attitude", "value": "hold"}]}
    cfg = validate(raw, program_names(), set())
    cfg["scenario"] = "t"
    r = runner.Run(cfg)
    s = r.execute()
    assert s["dap"]["rcs_firings"] > 0
    assert max(abs(math.degrees(a)) for a in r.lm.gim) < 0.3 + 0.8 + 1.0
