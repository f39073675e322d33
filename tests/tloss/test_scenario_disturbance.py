"""Scenario words of the DAP validation (issue 11): options.attitude, options.dap_deadband_deg, [disturbance]."""
from __future__ import annotations

import pytest

from executive.stealing import Constant, Profile
from guidance.plant.disturbance import CduOffset
from tloss import runner
from tloss.errors import InputError
from tloss.models import tloss_model


def _cfg(**tables):
    raw = {"scenario": {"name": "t", "duration_s": 10.0}, "tloss": {"percent": 0.0}}
    raw.update(tables)
    from tloss.scenario import validate
    from jobs.program import program_names
    return validate(raw, program_names(), set())


def test_hover_disturbed_builtin():
    c = runner.build_config("hover-disturbed")
    assert "attitude" not in c["options"] and c["options"]["dap_deadband_deg"] == 1.0      # rigidbody: the default
    assert c["disturbance"]["cdu_offset"] == {"amplitude_deg": 1.5, "periods_s": [7.0, 11.0, 13.0],
                                              "update_ms": 10.0}
    m = tloss_model(c["tloss"])
    assert isinstance(m, Profile)
    # the counter cycles the offset's CDU counts cost: 1 MCT = 12 ticks per count moved
    moved = sum(CduOffset(1.5).moves(15000))       # cells 0 .. 14999 end at 150 s
    assert 150 * 1_024_000 - m.P(150 * 1_024_000) == moved * 12


def test_default_config_unchanged():
    """The default attitude (rigidbody) leaves no key in the config; only the approximation is named."""
    c = runner.build_config("hover-lr-bypassed")
    assert "attitude" not in c["options"] and "disturbance" not in c
    assert isinstance(tloss_model(c["tloss"]), Constant)
    assert _cfg(options={"attitude": "approximation"})["options"]["attitude"] == "approximation"


@pytest.mark.parametrize("tables, words", [
    ({"options": {"attitude": "magic"}}, "options.attitude"),
    ({"options": {"attitude": "approximation", "dap_deadband_deg": 1.0}}, "needs options.attitude"),
    ({"options": {"dap_deadband_deg": 0.0}}, "out of range"),
    ({"options": {"attitude": "approximation"}, "disturbance": {"torque": {}}}, "needs options.attitude"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {}}, "needs cdu_offset and/or torque"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {"cdu_offset": {}}}, "needs amplitude_deg"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {"cdu_offset": {"amplitude_deg": 1, "periods_s": [7, 11]}}},
     "three numbers"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {"cdu_offset": {"amplitude_deg": 1, "update_ms": 2.5}}},
     "whole number of milliseconds"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {"cdu_offset": {"amplitude_deg": 1}},
      "tloss": {"profile": [[0.0, 1.0]]}}, "constant percent"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {"torque": {"period_s": [0, 1, 1]}}}, "out of range"),
    ({"options": {"attitude": "rigidbody"}, "disturbance": {"wind": 1}}, "unknown key"),
])
def test_bad_words_are_one_line_input_errors(tables, words):
    with pytest.raises(InputError) as e:
        _cfg(**tables)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_cdu_offset_hand_worked():
    o = CduOffset(1.5)
    assert o.counts(0) == (0, 0, 0)
    # k = 175 (1.75 s): 1.5 deg = 136.53 counts; sin(2 pi 1.75 / 7) = 1 -> 137 on X
    assert o.counts(175)[0] == 137
    assert o.moved(1) == sum(abs(c) for c in o.counts(1))
    assert o.moves(5) == [o.moved(k) for k in range(5)]
