"""Issue 4: LM131R1 never has two jobs in RODCOMP at once; EARLY-AUTO-P66 (no PRIO21/PRIO23, no 2LATE466)
does under enough TLOSS, and its throttle commands then jump far beyond nominal P66.

Measured max_step_pct (largest change of commanded thrust between consecutive throttlings, % of max):
apollo13-p66 at TLOSS 0: LM131R1 15.5, EARLY-AUTO-P66 14.5 (the descent's own transient);
hover-lr-bypassed at TLOSS 0-24 %: <= 1.2 for every revision (0.51-0.91 since 1/ACCS is charged once);
EARLY-AUTO-P66 hover at 26 %: 2 or more jobs in RODCOMP, 13.6; LM131R1 hover at 26 %: 1.26, with 9 silent
omissions (an omitted pass doubles the time between two throttlings, so up to twice the nominal step).
"""
from __future__ import annotations

import pytest

from flight_runs import codes, summary

NOMINAL_STEP_HOVER = 1.2


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
@pytest.mark.parametrize("p", [0, 20, 26, 30, 34, 40, 46, 50])
def test_lm131r1_rodcomp_exclusive(p):
    for scenario in ("hover-lr-bypassed", "apollo13-p66"):
        assert summary(scenario, tloss=float(p))["rodcomp_max_concurrency"] <= 1, (scenario, p)


@pytest.mark.slow
def test_lm131r1_rodcomp_exclusive_all_levels_and_seeds():
    for seed in (1, 2, 3):
        for p in range(0, 62, 6):
            for scenario in ("hover-lr-bypassed", "apollo13-p66"):
                s = summary(scenario, tloss=float(p), seed=seed)
                assert s["rodcomp_max_concurrency"] <= 1, (scenario, p, seed)
    for p in range(0, 62, 4):
        assert summary("hover-lr-bypassed", program="LUMINARY210", tloss=float(p))["rodcomp_max_concurrency"] <= 1


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_nominal_throttle_steps():
    for prog in ("LM131R1", "EARLY-AUTO-P66", "LUMINARY131", "LUMINARY210"):
        for p in (0, 24):
            s = summary("hover-lr-bypassed", program=prog, tloss=float(p))
            assert s["throttle"]["max_step_pct"] <= NOMINAL_STEP_HOVER, (prog, p)
    # in flight (throttlings before touchdown): the descent at -1.3 m/s needs well under 1 % steps
    # (measured 0.91; 0.6 while SERVOUT charged 1/ACCS twice)
    assert summary("apollo13-p66")["throttle"]["max_step_pct"] == pytest.approx(0.9, abs=0.3)


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_early_auto_p66_interleaves_in_rodcomp_and_throttle_jumps():
    early = summary("hover-lr-bypassed", program="EARLY-AUTO-P66", tloss=26.0)
    r1 = summary("hover-lr-bypassed", program="LM131R1", tloss=26.0)
    assert early["rodcomp_max_concurrency"] >= 2
    assert early["p66"]["omissions"] == 0 and "01466" not in codes(early)     # no 2LATE466 in this build
    # (measured with the default LM131R1 DAP: 13.6 % at 26 % (15.1 while 1/ACCS was charged twice); the
    # fixed-cost stand-in gave more than 40 % already at 26 %)
    assert early["throttle"]["max_step_pct"] > 10 * NOMINAL_STEP_HOVER
    # LM131R1 at 26 % omits 9 passes silently: an omission doubles the interval between two throttlings
    # (measured 1.26)
    assert r1["rodcomp_max_concurrency"] == 1 and r1["throttle"]["max_step_pct"] <= 2 * NOMINAL_STEP_HOVER
    # and it stays so at higher TLOSS (seed-independent; measured at 30 %: 3 jobs in RODCOMP and 26.9 % for
    # both seeds, 50.7 % while 1/ACCS was charged twice)
    for seed in (1, 2):
        s = summary("hover-lr-bypassed", program="EARLY-AUTO-P66", tloss=30.0, seed=seed)
        assert s["rodcomp_max_concurrency"] >= 2 and s["throttle"]["max_step_pct"] > 20 * NOMINAL_STEP_HOVER


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_early_auto_p66_never_omits():
    for p in (20, 30, 40, 50):
        s = summary("hover-lr-bypassed", program="EARLY-AUTO-P66", tloss=float(p))
        assert s["p66"]["omissions"] == 0 and "01466" not in codes(s)
