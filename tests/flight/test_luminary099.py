"""Issue 13, first part: LUMINARY099 (Apollo 11) as a revision of the manifest, and the scheduling it does
differently from LM131R1.

Hand-derived expectations (Luminary099 LLGE p.814-819, DISPLAY_INTERFACE_ROUTINES p.1358-1368, EXECUTIVE
p.1106-1107; machine.toml priority words: PRIOnn << 9 | low 9 bits, a NOVAC job's low 9 bits FAKEPRET 0o120,
VAC n's 0o366, 0o442, ...):

- 099's P66 display is REGODSPR: the guidance job starts a NOVAC display job MAKEPLAY at its own PRIO
  (SERVICER 0o20: word 0o20120; the ROD job 0o22: word 0o22120) and ends at that same instant; MAKEPLAY
  raises itself 0o20 -> 0o33 when first dispatched, displays V06N60 and ends.  Nothing sleeps.  So the ROD
  job 1 s later finds VAC 1 free again: FINDVAC gives it VAC 1 (word 0o22366).
- LM131R1's P66 display is REFLASH inside the guidance job: the SERVICER job itself goes to PRIO33 and
  sleeps holding core set and VAC 1, so the ROD job gets VAC 2 (word 0o22442) and its display wakes the
  sleeping SERVICER into ENDOFJOB.
- restart-burst: at t = 10 s LRHJOB holds one core set; LM131R1 also has the V06N60 display job asleep
  (REFLASH), so its 8 extra jobs overflow on the 7th (6 created); 099 has no sleeper and overflows on the
  8th (7 created).  The alarm is 099's OCT 1202 (NEXTCORE), LM131R1's 31202.
"""
from __future__ import annotations

import pytest

import revisions
from executive.data_tables import machine_constants
from executive.trace import Trace
from guidance.padload import decode_octal, load_pad
from tasks.phases import phase_3_guidance
from tloss import runner

from flight_runs import summary, traced

TPS = 1_024_000
HOVERS = ["hover-lr-bypassed", "apollo13-p66", "attitude-hold-rod", "restart-burst", "tloss-ramp"]


def _detail(scenario, program, duration_s):
    tr = Trace(detail=True)
    runner.run(runner.build_config(scenario, program=program, duration_s=duration_s), tr)
    return list(tr.records)


def _window(records, t0, t1, kinds=("job_new", "job_end", "prio", "sleep", "wake", "display")):
    return [(k, n, d) for t, k, n, d in records if t0 * TPS <= t < t1 * TPS and k in kinds]


def test_manifest_entry_states_the_listing():
    r = revisions.get("LUMINARY099")
    f, c = r.features, r.capabilities
    assert (f["prio21"], f["prio23"], f["rodjob_prio"], f["vacrleas"]) == (False, False, 0o22, False)
    assert (f["alarm_table"], f["p66_display"], f["guidance_restart_prio"]) == ("alarms_4digit", "REGODSPR", 0o21)
    assert (c["has_p66hz"], c["crew_holds_attitude"]) == (False, True)
    assert (f["p64_display"], f["p64_exit"]) == ("REFLASHR", "P65START")
    assert r.p64 == "luminary099.toml" and r.shares is None
    assert all("Luminary099" in s or "apollo11.md" in s or "no PRIO23" in s for s in r.feature_sources.values())


def test_alarm_codes_and_guidance_restart_priority_from_the_data():
    codes = machine_constants()["alarms_4digit"]
    assert (codes["no_vac"], codes["no_coreset"], codes["waitlist_full"]) == (0o1201, 0o1202, 0o1203)
    job = phase_3_guidance(revisions.get("LUMINARY099").features["guidance_restart_prio"]).items[0]
    assert (job.name, job.prio, job.findvac) == ("GUIDRESTART", 0o21, True)
    assert phase_3_guidance(revisions.get("LM131R1").features["guidance_restart_prio"]).items[0].prio == 0o20


def test_padload_is_the_flown_apollo11_load():
    pad = load_pad("LUMINARY099")
    assert pad.LOWCRIT == 2124 and pad.HIGHCRIT == 2348          # 04114, 04454 octal
    assert decode_octal("14370", -7, 100.0) == pytest.approx(pad.RODSCALE, rel=1e-6)   # m/cs * 100
    assert not pad.HAS_LATENESS_TEST and not pad.HAS_P66HZ and pad.CREW_HOLDS_ATTITUDE
    assert "TOOFEW" not in pad and "HLROFF" not in pad and "2LATE466" not in pad


@pytest.mark.slow
@pytest.mark.parametrize("scenario", HOVERS)
def test_existing_hover_scenarios_run_on_luminary099(scenario):
    s = summary(scenario, program="LUMINARY099")
    assert s["program"] == "LUMINARY099" and s["sim_end_s"] > 20
    assert all(a["code"] in ("01201", "01202", "01203", "32000") for a in s["alarms"])


def test_p66_display_is_a_separate_novac_job_on_099():
    rec = _detail("hover-lr-bypassed", "LUMINARY099", 4.5)
    w = _window(rec, 2.0, 4.0)
    # the SERVICER pass (VAC 1), then its display job at PRIO20 NOVAC, the SERVICER ending at once
    new = [(n, d[2], d[3], d[4]) for k, n, d in w if k == "job_new" and n != "DSPMMJOB"]
    assert new == [("SERVICER", 1, 0o20, 0o20366), ("MAKEPLAY", 0, 0o20, 0o20120),
                   ("RODJOB", 1, 0o22, 0o22366), ("MAKEPLAY", 0, 0o22, 0o22120)]
    order = [(k, n) for k, n, d in w if n in ("SERVICER", "RODJOB", "MAKEPLAY") and k != "job_new"]
    assert order == [("job_end", "SERVICER"), ("prio", "MAKEPLAY"), ("display", "MAKEPLAY"), ("job_end", "MAKEPLAY"),
                     ("job_end", "RODJOB"), ("prio", "MAKEPLAY"), ("display", "MAKEPLAY"), ("job_end", "MAKEPLAY")]
    assert [d[1:] for k, n, d in w if k == "prio"] == [(0o20, 0o33), (0o22, 0o33)]
    ends = {(n, t) for t, k, n, d in rec if k == "job_end"}
    news = {(n, t) for t, k, n, d in rec if k == "job_new" and n == "MAKEPLAY"}
    # REGODSPR returns at once and ENDLLJOB follows: after the MAKEPLAY's creation the guidance job runs
    # no code of its own before it ends (an interrupt held off by its INHINT may come first: with the
    # LM131R1 DAP's 1/ACCS in SERVICER the 2.73-s pass ends just as a DOWNRUPT is due)
    for t_new in sorted(t for _, t in news):
        t_end = min(t for n, t in ends if n in ("SERVICER", "RODJOB") and t >= t_new)
        between = [r for r in rec if t_new <= r[0] <= t_end and r[1] == "hold"]
        assert all(r[2].startswith("RUPT:") or r[2] == "EXEC" for r in between), between
        assert t_end - t_new < 2_000                 # at most one short interrupt (DOWNRUPT: 69 MCT)
    assert not [r for r in rec if r[1] == "sleep"]                     # nobody sleeps in a 099 hover


def test_lm131r1_sleeps_in_reflash_holding_its_vac():
    rec = _detail("hover-lr-bypassed", "LM131R1", 4.5)
    w = _window(rec, 2.0, 4.0)
    new = [(n, d[2], d[4]) for k, n, d in w if k == "job_new" and n != "DSPMMJOB"]
    assert new == [("SERVICER", 1, 0o20366), ("RODJOB", 2, 0o22442)]       # VAC 1 still held by the sleeper
    seq = [(k, n) for k, n, d in w if k in ("sleep", "wake", "job_end") and n != "DSPMMJOB"]
    assert seq == [("sleep", "SERVICER"), ("wake", "SERVICER"), ("sleep", "RODJOB"), ("job_end", "SERVICER")]


def test_restart_burst_fits_one_more_job_on_099_and_alarms_1202():
    # The count is hand-derived for the burst at 10 s finding in the core sets nothing but itself on 099
    # (static R-form displays: no job sleeps between passes) and, on LM131R1, the ROD job asleep in its
    # flashing V06N60 (REFLASH).  The landing radar's jobs (LRHJOB from 9.95 s) and the later end of a
    # SERVICER pass with the whole R12 workload (099's display job still running at 10 s), and the LM131R1
    # DAP's passes, are timing coincidences, not the scheduling difference under test, so the burst is run
    # with LRBYPASS on the fixed-cost DAP stand-in.
    fixed = [["options.attitude", "approximation"], ["options.lrbypass", True]]
    s99, r99 = traced("restart-burst", program="LUMINARY099", duration_s=12.0, sets=fixed)
    s131, r131 = traced("restart-burst", program="LM131R1", duration_s=12.0, sets=fixed)
    assert [a["code"] for a in s99["alarms"]] == ["01202"] and s99["restarts"] == 1
    assert [a["code"] for a in s131["alarms"]] == ["31202"]

    def extra_before_alarm(rec):
        t_alarm = next(t for t, k, n, d in rec if k == "alarm")
        return sum(1 for t, k, n, d in rec if k == "job_new" and n == "EXTRAJOB" and t <= t_alarm)

    assert (extra_before_alarm(r99), extra_before_alarm(r131)) == (8, 7)
