"""The landing radar's workload on the machine (jobs/servicer.py R12, jobs/radar.py, tasks/r10r11.py LRHTASK):
hand-derived from the listings (LM131R1 SERVICER p.867-890, Luminary210 SERVICER p.861, 877-894).

- LM131R1 hover (ABVEL ~ 0 < 6,000 ft/s): every SERVICER pass starts one LRVJOB (VALTCHK/READV, NOVAC
  PRIO32, no VAC) and every 8th R10,R11 pass one LRHJOB; each LRVJOB waitlists RDGIMS 170 ms ahead;
  each SERVICER pass at 40 m (above HLROFF) runs POSUPDAT, LROFF?, the altitude incorporation, VELUPDAT,
  the velocity incorporation and VALTCHK.
- Below HLROFF (12 m): the first pass's LROFF? clears LRINH; later passes skip LROFF? (NOREASON finds LRINH
  clear); V57E (four CHARIN jobs) sets LRINH, so the next pass runs LROFF? again, which clears it again.
- Luminary 210: no LRHJOB or LRVJOB; the R12READ task every 2 s 1.75 s after READACCS; SERVICER spins at
  R12THRU? until the chain's last read (PIPTIME + 2 x 78 + 95 + 3 x 78 ms - 250 ms ~ 0.235 s) and only
  then ends R12.
- HIGATJOB (before high gate, HIGATCHK true on the first pass): FINDVAC PRIO32, asleep holding its core
  set and VAC for the antenna's 10 s drive, no LRHJOB or LRVJOB meanwhile (NOLRREAD), then PRIOCHNG 23.
"""
from __future__ import annotations

import pytest

import guidance.initial
import guidance.plant.lm as plant_lm
from executive.trace import Trace
from guidance.plant.radar import LandingRadar
from tloss import runner

TPS = 1_024_000


def _run(scenario="hover-lr-on", program="LM131R1", duration_s=20.0, detail=True, sets=(), **kw):
    tr = Trace(detail=detail)
    cfg = runner.build_config(scenario, program=program, duration_s=duration_s, sets=[list(s) for s in sets],
                              **kw)
    return runner.run(cfg, tr), list(tr.records)


def _r12(rec):
    return [(t, d[1], d[2], d[3]) for t, k, n, d in rec if k == "r12"]


def test_lm131r1_hover_reads_and_incorporates_every_pass():
    s, rec = _run()
    passes = [t for t, k, n, d in rec if k == "job_new" and n == "SERVICER"]
    lrv = [(t, d) for t, k, n, d in rec if k == "job_new" and n == "LRVJOB"]
    lrh = [(t, d) for t, k, n, d in rec if k == "job_new" and n == "LRHJOB"]
    assert len(passes) == 9                                  # READACCS at 2, 4, ..., 18 s
    assert len(lrv) == len(passes) + 1                       # + the one of the cycle in progress at t = 0
    assert len(lrh) == len(passes) + 1                       # 1.95 s, then each 8th R10,R11 pass
    assert all(d[2] == 0 and d[3] == 0o32 for _, d in lrv + lrh)   # NOVAC PRIO32: no VAC
    rdgims = [t for t, k, n, d in rec if k == "task_sched" and n == "RDGIMS"]
    assert len(rdgims) == len(lrv)
    r12 = _r12(rec)
    assert len(r12) == len(passes)
    full = "LR_GATES,LR_POSUPDAT,LR_LROFF,LR_POS_INCORP,LR_VELUPDAT,LR_VEL_INCORP,LR_VALTCHK,LR_CONTSERV"
    assert all(path == full for _, path, _, _ in r12)
    assert all(abs(dh) < 3.0 and lrinh for _, _, dh, lrinh in r12)   # noise: 0.3 m + 1 % of ~43 m


def test_below_hlroff_the_permit_goes_and_v57_brings_it_back_for_one_pass():
    sets = (("initial.h_m", 12.0), ("crew", [{"t_s": 0.0, "action": "attitude", "value": "hold"},
                                             {"t_s": 4.85, "action": "keys", "value": "V57E"}]))
    s, rec = _run(duration_s=12.0, sets=sets)
    r12 = _r12(rec)
    charin = [t for t, k, n, d in rec if k == "job_new" and n == "CHARIN"]
    assert len(charin) == 4 and 4.85 * TPS <= charin[0] and charin[-1] < 6.5 * TPS   # V, 5, 7, E
    lroff = [("LR_LROFF" in path, lrinh) for t, path, _, lrinh in r12]
    # passes at 2, 4, 6, 8, 10 s: the first clears LRINH; 4 s skips LROFF?; V57's ENTER (6.36 s) comes in
    # the 6 s pass after its NOREASON (that R12 ends ~0.5 s in), so it ends with LRINH set (keyed at 4.85 s:
    # with 1/ACCS charged once in SERVOUT the 6 s pass's R12 ends at 6.45 s, before an ENTER at 6.5 s); the 8 s pass
    # runs LROFF? and clears it again; 10 s skips it
    assert lroff == [(True, False), (False, False), (False, True), (True, False), (False, False)]
    assert not any("LR_POS_INCORP" in path for _, path, _, _ in r12)


def test_luminary210_r12read_and_the_r12thru_wait(monkeypatch):
    s, rec = _run(program="LUMINARY210")
    jobs = {n for t, k, n, d in rec if k == "job_new"}
    assert not {"LRHJOB", "LRVJOB"} & jobs
    r12read = [t for t, k, n, d in rec if k == "task_sched" and n == "R12READ"]
    assert len(r12read) >= 9
    piptimes = [t for t, k, n, d in rec if k == "piptime"]
    r12 = _r12(rec)
    assert len(r12) == len(piptimes)
    chain = (5 * 78 + 95 - 250) * TPS // 1000            # 6 reads from PIPTIME - 0.25 s: PIPTIME + 235 ms
    for (t, path, _, _), tp in zip(r12, piptimes):
        assert "LR_VELUPDAT" in path and t > tp + chain
    # in the hover SERVICER reaches VMEASCHK later than 235 ms after PIPTIME: no spin.  With 200-ms
    # velocity samples the chain ends at PIPTIME - 0.25 + 5 x 0.2 + 0.095 = +0.845 s: every pass spins at
    # R12THRU? and ends R12 after that with the velocity part
    monkeypatch.setattr("jobs.radar.R12_VEL_SAMPLE_MS", 200)
    s, rec = _run(program="LUMINARY210")
    r12 = _r12(rec)
    piptimes = [t for t, k, n, d in rec if k == "piptime"]
    for (t, path, _, _), tp in zip(r12, piptimes):
        assert "R12THRU_LOOP" in path
        assert 0.845 < (t - tp) / TPS < 0.845 + 0.2     # + VELUPDAT, its incorporation (~70 ms) and rupts


def test_higatjob_sleeps_with_core_set_and_vac_until_position_2(monkeypatch):
    real = guidance.initial.lr_initial_state

    def before_high_gate(e, pad, high_gate_passed):
        real(e, pad, high_gate_passed=False)

    class Position1(LandingRadar):
        def __init__(self, p, rng, position=1):
            super().__init__(p, rng, 1)

    monkeypatch.setattr(guidance.initial, "lr_initial_state", before_high_gate)
    monkeypatch.setattr(plant_lm, "LandingRadar", Position1)
    monkeypatch.setattr("jobs.servicer._guidance_ttf", lambda fp: -50.0)   # TTF + 62 s > 0
    s, rec = _run(duration_s=20.0)
    new = [(t, d) for t, k, n, d in rec if k == "job_new" and n == "HIGATJOB"]
    assert len(new) == 1
    t0, (jid, _, vac, prio, _) = new[0]
    assert vac and prio == 0o32                                       # FINDVAC PRIO32
    sleep = next(t for t, k, n, d in rec if k == "sleep" and d[0] == jid)
    wake = next(t for t, k, n, d in rec if k == "wake" and d[0] == jid)
    assert (wake - sleep) / TPS == pytest.approx(10.0, abs=0.02)      # LR_REPOSITION_S
    assert next(d for t, k, n, d in rec if k == "prio" and d[0] == jid)[2] == 0o23
    end = next(t for t, k, n, d in rec if k == "job_end" and d[0] == jid)
    between = [n for t, k, n, d in rec if k == "job_new" and sleep < t < wake and n in ("LRHJOB", "LRVJOB")]
    assert between == []                                              # NOLRREAD: no reads meanwhile
    after = [t for t, k, n, d in rec if k == "job_new" and n == "LRVJOB" and t > end]
    assert after                                                      # reading again after POSGOOD
    assert not s["alarms"]


def test_the_interlock_is_on_by_default():
    """Without options.radar_interlock the listing's RADSTALL check is there: the LRVJOB still asleep when
    LRHJOB reads at 25 % TLOSS is BAILOUT 31210 (tests/flight/test_flight_regime.py TOUCHDOWN)."""
    s = runner.run(runner.build_config("apollo13-p66", tloss=25.0))
    assert "31210" in [a["code"] for a in s["alarms"]]
    off = runner.run(runner.build_config("apollo13-p66", tloss=25.0, radar_interlock=False))
    assert "31210" not in [a["code"] for a in off["alarms"]]


def test_v05n09e_and_v57e_cost_their_keys_and_the_enter():
    """V05N09E: seven KEYRUPT1 -> seven CHARIN jobs; the ledger's CHARIN time is 7 x CHARIN 235 +
    V05N09_DISPLAY 1,300 = 2,945 MCT (35,340 ticks).  V57E: 4 x 235 + V57_PERMIT 60 = 1,000 MCT."""
    for keys, n, mct in (("V05N09E", 7, 7 * 235 + 1300), ("V57E", 4, 4 * 235 + 60)):
        sets = (("crew", [{"t_s": 0.0, "action": "attitude", "value": "hold"},
                          {"t_s": 5.0, "action": "keys", "value": keys}]),)
        s, rec = _run(duration_s=10.0, sets=sets, detail=False)
        assert len([1 for t, k, nm, d in rec if k == "job_new" and nm == "CHARIN"]) == n
        ticks = next(a["ticks"] for a in s["cpu"]["by_activity"] if a["name"] == "CHARIN")
        assert ticks == mct * 12, keys
