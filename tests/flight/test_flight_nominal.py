"""Issue 4, TLOSS 0 %: the default scenario lands softly with no omission and no alarm; the idle fraction
the model gives; determinism; LUMINARY131 never raises 01466."""
from __future__ import annotations

import json

import pytest

from flight_runs import codes, summary
from tloss import runner

# Measured (cost table executive/data/costs.toml, job_cost_scale 1): the CPU idle fraction at TLOSS 0, with
# the default LM131R1 DAP on the rigid body (issue 11: passes of 1,544-2,384 MCT, GTS/RCS alternating in
# auto, and 1/ACCS every 2 s in SERVICER); the fixed-cost stand-in (options.attitude = "approximation")
# gave 0.1773 and 0.263.
IDLE_APOLLO13_P66 = 0.1404      # 30 s of auto P66 from 40 m with the landing radar in use
IDLE_HOVER = 0.249              # 150 s hover, LR bypassed


def test_default_scenario_at_tloss_0():
    s = summary()                                     # apollo13-p66, LM131R1, TLOSS 0
    assert s["scenario"] == "apollo13-p66" and s["program"] == "LM131R1" and s["tloss_percent"] == 0.0
    p = s["p66"]
    assert p["omissions"] == 0 and s["alarms"] == [] and s["restarts"] == 0
    assert p["servicer_passes"] == 14 and p["throttlings"] == 27     # two throttlings per 2-s cycle
    # margin to 2LATE466: measured 1.10 s with the LM131R1 DAP (1/ACCS in SERVICER, the heavier GTS passes),
    # 1.01 s with the stand-in
    assert p["lateness_s"]["max"] < 1.5 - 0.3
    td = s["touchdown"]
    assert td is not None and abs(td["vz_mps"]) < 2.0 and td["vh_mps"] < 0.5
    assert td["t_s"] == pytest.approx(27.7, abs=0.5)
    assert s["cpu"]["stolen"] == 0.0
    assert s["cpu"]["idle"] == pytest.approx(IDLE_APOLLO13_P66, abs=0.01)
    assert s["cpu"]["busy"] + s["cpu"]["idle"] == pytest.approx(1.0, abs=1e-9)
    assert s["rodcomp_max_concurrency"] == 1


def test_hover_at_tloss_0():
    s = summary("hover-lr-bypassed")
    assert s["p66"]["omissions"] == 0 and s["alarms"] == [] and s["touchdown"] is None
    assert s["p66"]["servicer_passes"] == 74 and s["p66"]["throttlings"] == 148
    assert s["cpu"]["idle"] == pytest.approx(IDLE_HOVER, abs=0.01)
    # idle falls one-for-one with TLOSS while nothing is late (the stolen time comes out of idle)
    s10 = summary("hover-lr-bypassed", tloss=10.0)
    assert s10["cpu"]["idle"] == pytest.approx(IDLE_HOVER - 0.10, abs=0.01)


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_same_config_twice_gives_identical_summary_json():
    for args in (dict(), dict(scenario="tloss-ramp"), dict(scenario="restart-burst", seed=3),
                 dict(scenario="hover-lr-bypassed", program="EARLY-AUTO-P66", tloss=30.0)):
        a = runner.run(runner.build_config(**args))
        b = runner.run(runner.build_config(**args))
        assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


@pytest.mark.parametrize("scenario", ["apollo13-p66", "hover-lr-bypassed"])
@pytest.mark.parametrize("tloss", [0.0, 25.0, 40.0, 55.0])
def test_luminary131_never_raises_01466(scenario, tloss):
    s = summary(scenario, program="LUMINARY131", tloss=tloss)
    assert "01466" not in codes(s)
    assert s["p66"]["omissions"] == 0 and s["p66"]["first_01466_s"] is None


@pytest.mark.slow
def test_luminary131_never_raises_01466_any_tloss():
    for tloss in range(0, 62, 4):
        for scenario in ("apollo13-p66", "hover-lr-bypassed", "attitude-hold-rod"):
            s = summary(scenario, program="LUMINARY131", tloss=float(tloss))
            assert "01466" not in codes(s) and s["p66"]["omissions"] == 0, (scenario, tloss)
