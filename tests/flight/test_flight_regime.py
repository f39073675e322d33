"""Issue 4: the TLOSS regimes of LM131R1 (first silent omission, first 01466, lock-out) and the touchdown
outcome in each; the ramp 0 -> 60 % (tloss-ramp) and constant-TLOSS runs of hover-lr-bypassed.

Measured values (cost table executive/data/costs.toml, seed 1) with the default LM131R1 DAP on the rigid
body (issue 11), hover-lr-bypassed at constant TLOSS in 2 % steps: no omission up to 24 %; first silent
omission 26 %; first 01466 32 %; from 38 % on 31201 restarts (no VAC areas), from 54 % DAP overruns
(BAILOUT 32000); at 58 % and 60 % every pass is lost to 32000 restarts before any lateness test; no level is
a clean lock-out (52 % and 54 % crash: hard landings).  Ramp: first omission at 27.0 %, first 01466 at
33.4 % (the ramp lags the constant levels because a level must last several cycles before SERVICER falls
behind); from 52 % on at most one pass gets through (two omitted, one on time, then 32000 restarts).
With the fixed-cost DAP stand-in (options.attitude = "approximation") the same runs gave 26 / 34 % and a
lock-out (every pass omitted) at 52 %, restarts from 40 %, ramp 28.6 / 35.9 %.
"""
from __future__ import annotations

import pytest

from flight_runs import codes, summary, traced

TPS = 1_024_000
FIRST_OMISSION, FIRST_1466 = 26, 34      # % TLOSS, constant levels, hover-lr-bypassed (1466: 32 while 1/ACCS was charged twice)
OVERRUN_LOOP = 60                         # every 2-s cycle restarts on 32000 before any test (58 before the 1/ACCS fix)
LOCKOUT = 52                              # the ramp: from here on at most one pass gets through


def _hover(p, program="LM131R1", seed=None):
    return summary("hover-lr-bypassed", program=program, tloss=float(p), seed=seed)


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_thresholds_bracketed_at_constant_tloss():
    below, at = _hover(FIRST_OMISSION - 2), _hover(FIRST_OMISSION)
    assert below["p66"]["omissions"] == 0 and below["alarms"] == []
    assert at["p66"]["omissions"] > 0 and "01466" not in codes(at)            # silent omissions only
    below, at = _hover(FIRST_1466 - 2), _hover(FIRST_1466)
    assert below["p66"]["omissions"] > 0 and "01466" not in codes(below)
    assert "01466" in codes(at)
    below, at = _hover(OVERRUN_LOOP - 2), _hover(OVERRUN_LOOP)
    assert below["p66"]["servicer_passes"] > 0
    assert at["p66"]["servicer_passes"] == 0 and at["restarts"] >= 10 and set(codes(at)) == {"32000"}
    assert FIRST_OMISSION <= FIRST_1466 < OVERRUN_LOOP


@pytest.mark.slow
def test_regime_table_lm131r1():
    levels = range(0, 62, 2)
    runs = {p: _hover(p) for p in levels}
    first_om = min(p for p in levels if runs[p]["p66"]["omissions"] > 0)
    first_1466 = min(p for p in levels if "01466" in codes(runs[p]))
    loop = min(p for p in levels if runs[p]["p66"]["servicer_passes"] == 0)
    assert (first_om, first_1466, loop) == (FIRST_OMISSION, FIRST_1466, OVERRUN_LOOP)
    assert first_om <= first_1466 < loop
    for p in levels:
        s = runs[p]
        if p < first_om:       # regime 1: every pass on time, the hover holds
            assert s["p66"]["omissions"] == 0 and s["alarms"] == [] and s["touchdown"] is None
        elif p < first_1466:   # regime 2: silent omissions, no alarm, no restart
            assert s["alarms"] == [] and s["restarts"] == 0
        if p < 38:
            assert s["restarts"] == 0


def test_ramp_thresholds_and_order():
    s, rec = traced("tloss-ramp")
    pct = lambda tick: 60.0 * tick / TPS / 150.0
    q = s["p66"]
    om_pct = pct(q["first_omission_s"] * TPS)
    al_pct = pct(q["first_01466_s"] * TPS)
    assert om_pct == pytest.approx(28.7, abs=1.5)      # measured 28.65 % (27.0 while 1/ACCS was charged twice)
    assert al_pct == pytest.approx(33.4, abs=1.5)
    tests = [(pct(t), d[2]) for t, k, n, d in rec if k == "p66_test"]
    thr = [pct(t) for t, k, n, d in rec if k == "throttle"]
    # lock-out: from 52 % on at most one pass gets through, and from 57 % no throttling at all
    late = [ok for p, ok in tests if p >= LOCKOUT]
    # (measured: 52.9 % and 53.7 % omitted, 54.7 % on time, 56.9 % omitted, then every cycle restarts on 32000)
    assert late and sum(late) <= 1 and len(late) - sum(late) >= 2
    assert not [p for p in thr if p > 57.0]
    assert om_pct <= al_pct < LOCKOUT
    assert all(ok for p, ok in tests if p < FIRST_OMISSION)


# touchdown outcome per regime on a descending scenario (apollo13-p66, 40 m at -1.3 m/s, landing radar on):
# (TLOSS, omissions, 01466 raised, restarts, touchdown time s or None, soft).
# Re-measured after the load census of issue 13 (1/ACCS charged once in SERVOUT, the display jobs at the
# measured V06N60 pass, a RADARUPT per velocity sample): from 20 % a late SERVICER's LRVJOB is still asleep
# in RADSTALL when LRHTASK's LRHJOB reads: BAILOUT 31210, one restart (none at 40 %, where the omissions
# come first); 25 % lands with vh 1.25 m/s (not soft by this test's 1.1); 40 % now lands softly (vz -0.8,
# vh 1.0).  Before it (the landing radar's whole workload, interlock on): (0 0 - 0 27.9) (10 1 - 0 28.0)
# (20 6 01466 0 27.8) (25 4 01466 2 27.6) (30 2 - 2 28.5) (35 7 01466 1 27.9) (40 5 01466 2 25.4 hard);
# before issue 13 (default LM131R1 DAP): (0 0 - 0 27.7) (10 1 - 0 27.9) (20 6 01466 0 28.1)
# (25 3 01466 0 27.7) (30 3 01466 1 26.8) (35 7 01466 0 27.9) (40 13 01466 0 31.5).
TOUCHDOWN = [(0, 0, False, 0, 27.9, True), (10, 1, False, 0, 28.0, True), (20, 5, True, 1, 28.1, True),
             (25, 5, True, 1, 27.6, False), (30, 2, False, 1, 27.7, True), (35, 7, True, 1, 27.1, True),
             (40, 12, True, 0, 31.4, True)]


@pytest.mark.parametrize("p,omissions,alarm,restarts,t_td,soft", TOUCHDOWN)
def test_touchdown_in_each_regime(p, omissions, alarm, restarts, t_td, soft):
    s = summary("apollo13-p66", tloss=float(p))
    assert s["p66"]["omissions"] == omissions
    assert ("01466" in codes(s)) == alarm
    assert s["restarts"] == restarts
    td = s["touchdown"]
    if t_td is None:
        assert td is None
    else:
        assert td is not None and td["t_s"] == pytest.approx(t_td, abs=0.1)
        assert (abs(td["vz_mps"]) < 2.0 and td["vh_mps"] < 1.1) == soft
    assert s["rodcomp_max_concurrency"] <= 1


def test_hover_touchdown_outcomes():
    # hover: silent-omission regime keeps the LM up to 26 %, from 28 % the omissions bleed altitude and it
    # settles softly; deep in the restart regime (restarts every few cycles) the outcome is chaotic: hard
    # landings (46 %) or a vehicle still airborne at the end, never a controlled descent.
    # (default LM131R1 DAP: soft at 28-36 %, still airborne at 38-50 % in the 31201 restart regime, hard at
    # 52 and 54 %; the stand-in was soft at 28-38 % and hard at 46 %)
    assert _hover(26)["touchdown"] is None
    for p in (28, 30, 34, 36):
        td = _hover(p)["touchdown"]
        assert td is not None and abs(td["vz_mps"]) < 1.0
    assert abs(_hover(52)["touchdown"]["vz_mps"]) > 2.0
    deep = _hover(54)
    assert deep["restarts"] >= 3 and {"31201", "32000"} <= set(codes(deep))
