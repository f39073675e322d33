"""The rendezvous-radar CDU time loss as a scenario word ([tloss] rr_cdu, apollo11.md 2.3): two counter
sources (CDUT, CDUS) at machine.toml's 6,400 counts/s each, 1 MCT per count, over the given interval.

Hand-derived: 2 x 6,400 x 12 ticks = 153,600 of every 1,024,000 ticks = 15 % exactly while on.  Switched on
from 4 s to 10 s of a 12-s run, the stolen time is 0.15 x 6 s = 921,600 ticks exactly, all inside [4, 10) s.
At scale 0.867 (Eyles's 13 %): 2 x 5,548.8 x 12 / 1,024,000 = 0.13005; 0.13005 x 6,144,000 = 799,027.2
ticks, and the processor gets floor(A(t)) of the non-stolen integral, so 799,028 ticks are stolen.
"""
from __future__ import annotations

import pytest

from executive.trace import Trace
from tloss import runner
from tloss.errors import InputError
from tloss.models import tloss_percent_label

TPS = 1_024_000


def _cfg(rr, duration=12.0):
    return runner.build_config("hover-lr-bypassed", program="LUMINARY099", duration_s=duration,
                               tloss_model={"rr_cdu": rr})


def test_two_cdu_sources_at_the_spec_rate():
    cfg = _cfg({"start_s": 4.0, "stop_s": 10.0})
    assert cfg["tloss"] == {"sources": [{"rate": 6400.0, "start_s": 4.0, "stop_s": 10.0}] * 2}
    assert tloss_percent_label(cfg["tloss"]) == pytest.approx(15.0)


@pytest.mark.parametrize("rr, stolen", [({"start_s": 4.0, "stop_s": 10.0}, 921_600),
                                        ({"start_s": 4.0, "stop_s": 10.0, "scale": 0.867}, 799_028)])
def test_stolen_time_is_exact_and_inside_the_interval(rr, stolen):
    tr = Trace(detail=False)
    s = runner.run(_cfg(rr), tr)
    assert s["cpu"]["stolen_ticks"] == stolen
    by_window = {}
    for t, k, n, d in tr.records:
        if k == "cpu" and n == "STOLEN":
            by_window[(d[2], d[3])] = d[1]
    assert sum(by_window.values()) == stolen
    assert all(v == 0 for (a, b), v in by_window.items() if b <= 4 * TPS or a >= 10 * TPS)


def test_the_apollo11_scenario_has_it_on_from_the_start():
    cfg = runner.build_config("apollo11-hover-v16n68")
    assert cfg["program"] == "LUMINARY099"
    assert cfg["tloss"]["sources"] == [{"rate": 6400.0, "start_s": 0.0, "stop_s": None}] * 2
    assert runner.build_config("apollo11-hover-v16n68", tloss=5)["tloss"] == {"percent": 5.0}


@pytest.mark.parametrize("rr, message", [({"scale": 1.5}, "scale = 1.5 is out of range"),
                                         ({"start_s": 5.0, "stop_s": 1.0}, "stop_s = 1 is out of range"),
                                         ({"rate": 1}, "unknown key 'rate' in \\[tloss.rr_cdu\\]")])
def test_bad_rr_cdu_tables_are_input_errors(rr, message):
    with pytest.raises(InputError, match=message):
        _cfg(rr)
