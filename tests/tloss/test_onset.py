"""The TLOSS onset ([tloss] onset_s, --phase; issue 14): hand-worked stolen ticks for every model, the
key's validation, and a run whose onset comes after its end is a run without TLOSS."""
from __future__ import annotations

import json
from fractions import Fraction

import pytest

from executive.stealing import Bursts, Profile
from tloss import runner
from tloss.cli import main
from tloss.errors import InputError
from tloss.models import onset_ticks, tloss_model
from tloss.scenario import apply_sets

T_HALF = 512_000          # 0.5 s in ticks (1,024,000 a second)


def test_constant_from_the_onset_first_stolen_tick_is_the_onset():
    """20 % from 0.5 s: no tick stolen in [0, T), so P(T) = T; the fraction takes ticks as early as it
    can, so tick T itself is stolen (P(T + 1) = T), and P(T + 5) = T + floor(5 x 0.8) = T + 4."""
    m = tloss_model({"percent": 20.0, "onset_s": 0.5})
    assert onset_ticks({"percent": 20.0, "onset_s": 0.5}) == T_HALF
    assert isinstance(m, Profile)
    assert [m.P(t) for t in (0, 1, T_HALF - 1, T_HALF)] == [0, 1, T_HALF - 1, T_HALF]
    assert m.P(T_HALF + 1) == T_HALF
    assert m.P(T_HALF + 5) == T_HALF + 4
    # a work of T ticks from 0 ends at exactly T; one of T + 4 ticks at T + 5
    assert m.finish(0, T_HALF) == T_HALF
    assert m.finish(0, T_HALF + 4) == T_HALF + 5
    assert m.fraction_at(T_HALF - 1) == 0 and m.fraction_at(T_HALF) == Fraction(1, 5)


def test_onset_0_is_the_undelayed_model():
    assert type(tloss_model({"percent": 20.0, "onset_s": 0.0})).__name__ == "Constant"
    assert type(tloss_model({"percent": 0.0, "onset_s": 3.0})).__name__ == "Constant"


def test_profile_times_count_from_the_onset():
    """[[2, 10], [12, 30]] from 1 s: 0 before 1 s, the first point's 10 % from 1 s to 3 s (it holds
    before the first point), then 10 -> 30 % over 3 .. 13 s: 20 % at 8 s, 30 % from 13 s."""
    m = tloss_model({"profile": [[2.0, 10.0], [12.0, 30.0]], "onset_s": 1.0})
    s = 1_024_000
    assert m.fraction_at(s - 1) == 0
    assert m.fraction_at(s) == Fraction(1, 10) and m.fraction_at(3 * s - 1) == Fraction(1, 10)
    assert m.fraction_at(8 * s) == Fraction(1, 5)
    assert m.fraction_at(13 * s) == Fraction(3, 10)
    assert m.P(s) == s


def test_sources_start_and_stop_count_from_the_onset():
    """One counter at 6,400 counts/s (6,400 x 12 / 1,024,000 = 7.5 %) for 0..1 s, onset 2 s: stolen only
    in [2 s, 3 s), 1,024,000 x 3/40 = 76,800 ticks of it."""
    m = tloss_model({"sources": [{"rate": 6400.0, "start_s": 0.0, "stop_s": 1.0}], "onset_s": 2.0})
    s = 1_024_000
    assert m.fraction_at(2 * s - 1) == 0 and m.fraction_at(2 * s) == Fraction(3, 40)
    assert m.fraction_at(3 * s) == 0
    assert m.P(2 * s) == 2 * s and m.P(3 * s) == 3 * s - 76_800


def test_bursts_first_block_at_onset_plus_phase():
    """100 MCT (1,200 ticks) every 10 ms, phase 2 ms, onset 3 ms: the first block at 5 ms = 5,120 ticks."""
    m = tloss_model({"bursts": {"mct": 100, "period_ms": 10.0, "phase_ms": 2.0}, "onset_s": 0.003})
    assert isinstance(m, Bursts) and m.phase == 5120
    assert m.P(5120) == 5120 and m.P(5121) == 5120
    assert m.P(5120 + 1200) == 5120 and m.P(5120 + 1201) == 5121


def _cfg(**kw):
    return runner.build_config("hover-lr-bypassed", **kw)


def test_bursts_onset_beyond_the_first_period_is_refused():
    with pytest.raises(InputError, match="within the first period"):
        _cfg(tloss_model={"bursts": {"mct": 100, "period_ms": 10.0}}, onset_s=0.5)


@pytest.mark.parametrize("value,words", [(-1.0, "out of range"), (4000.0, "out of range"),
                                         (True, "must be a number"), ("1", "must be a number")])
def test_onset_validation(value, words):
    with pytest.raises(InputError, match=words):
        _cfg(sets=[["tloss.onset_s", value]])


def test_onset_survives_tloss_constant_and_set_of_another_model():
    assert _cfg(sets=[["tloss.onset_s", 1.5]], tloss=20)["tloss"] == {"percent": 20.0, "onset_s": 1.5}
    raw = apply_sets({"tloss": {"percent": 0.0, "onset_s": 1.5}}, [["tloss.profile", [[0, 0], [10, 20]]]])
    assert raw["tloss"] == {"onset_s": 1.5, "profile": [[0, 0], [10, 20]]}
    assert _cfg(tloss=10, onset_s=0.25)["tloss"] == {"percent": 10.0, "onset_s": 0.25}


def test_a_run_with_its_onset_after_the_end_is_a_run_without_tloss():
    """Except its header (tloss_percent, tloss_model), the summary equals the 0 % run's, and so do the
    detail traces record for record, but for the record of the model's changes."""
    from executive.trace import Trace

    sets = [["scenario.duration_s", 6.0]]
    t0, t1 = Trace(detail=True), Trace(detail=True)
    s0 = runner.run(_cfg(sets=sets, tloss=0), trace=t0)
    s1 = runner.run(_cfg(sets=sets, tloss=40, onset_s=7.0), trace=t1)
    assert s1["tloss_model"] == {"percent": 40.0, "onset_s": 7.0}
    for s in (s0, s1):
        s.pop("tloss_model"), s.pop("tloss_percent")
    assert s0 == s1
    r0 = [r for r in t0.records if r[1] != "tloss"]
    r1 = [r for r in t1.records if r[1] != "tloss"]
    assert r0 == r1 and len(r0) > 1000


def test_the_onset_changes_a_run():
    """30 % from 0 s and from 1 s give different runs (the first second without TLOSS)."""
    sets = [["scenario.duration_s", 6.0]]
    a = runner.run(_cfg(sets=sets, tloss=30))
    b = runner.run(_cfg(sets=sets, tloss=30, onset_s=1.0))
    assert a["cpu"]["stolen"] > b["cpu"]["stolen"] > 0


def test_cli_phase(capsys):
    assert main(["run", "--scenario", "hover-lr-bypassed", "--set", "scenario.duration_s=4", "--tloss", "20",
                 "--phase", "0.5", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["tloss_model"] == {"percent": 20.0, "onset_s": 0.5}
    assert main(["run", "--scenario", "hover-lr-bypassed", "--set", "scenario.duration_s=4", "--tloss", "20",
                 "--phase", "0.5"]) == 0
    assert "TLOSS 20 % from 0.5 s (none before)" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [["run", "--phase", "-1"], ["run", "--phase", "x"],
                                  ["timeline", "--phase", "nan"], ["budget", "--phase", "5000"],
                                  ["sweep", "--phases", "0"], ["run", "--set", "tloss.onset_s=-2"]])
def test_cli_bad_phase_is_one_line_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("tloss: error:")


@pytest.mark.slow
def test_onsets_within_the_first_guidance_cycle_matter_before_it_they_do_not():
    """Why `--phases` spreads the onsets over [2 s, 4 s), the first READACCS-to-READACCS cycle: at 33 %
    on hover-lr-bypassed the onset 2 s and 2.25 s give different P66 histories, while 0 s and 1.5 s give
    the same one (t = 0 ends a SERVICER pass; the work before the first READACCS ends before it
    either way, so the machine and the LM are in the same state at 2 s)."""
    def outcome(onset):
        s = runner.run(_cfg(tloss=33, onset_s=onset))
        return s["p66"], s["alarms"], s["touchdown"]

    assert outcome(0.0) == outcome(1.5)
    assert outcome(2.0) != outcome(2.25)


@pytest.mark.parametrize("model", [{"percent": 30.0}, {"profile": [[0.0, 10.0], [3.0, 40.0]]},
                                   {"sources": [{"rate": 20000.0, "start_s": 0.5, "stop_s": None}]},
                                   {"bursts": {"mct": 100, "period_ms": 10.0, "phase_ms": 3.0}}])
def test_delayed_models_pass_the_invariants_and_rebuild_from_the_header(model):
    """Every delayed model is one the trace header describes (tloss.recording) and the checker
    rebuilds exactly (tloss.check): the run's stolen-time account checks clean."""
    from tloss.check import tloss_from_description
    from tloss.recording import checker_section, run_checked

    onset = 0.004 if "bursts" in model else 2.5
    cfg = _cfg(tloss_model=model, onset_s=onset, sets=[["scenario.duration_s", 4.0]])
    desc = checker_section(cfg)["tloss"]
    rebuilt, built = tloss_from_description(desc), tloss_model(cfg["tloss"])
    assert [rebuilt.P(t) for t in range(0, 4_096_000, 99_991)] == [built.P(t) for t in range(0, 4_096_000, 99_991)]
    summary, violations = run_checked(cfg)
    assert violations == []
    assert summary["tloss_model"]["onset_s"] == onset


def test_with_a_cdu_offset_only_the_percent_starts_at_the_onset():
    """hover-disturbed: the open-loop CDU offset's counter cycles (the disturbance's) are stolen from
    t = 0 whatever the onset; 20 % from 2.5 s is added on top of them: the model with the onset equals
    the one without below the onset, and exceeds the 0 % one by exactly 1/5 from it on."""
    from executive.clock import TICKS_PER_SECOND as S

    cfg0 = _cfg_d(tloss=0)
    cfg = _cfg_d(tloss=20, onset_s=2.5)
    base, late = tloss_model(cfg0["tloss"]), tloss_model(cfg["tloss"])
    ticks = [0, 1, S, 2 * S, int(2.5 * S) - 1, int(2.5 * S), 3 * S, 7 * S + 123, 20 * S]
    assert [late.fraction_at(t) - base.fraction_at(t) for t in ticks] == [0] * 5 + [Fraction(1, 5)] * 4
    assert base.fraction_at(3 * S) > 0                 # the offset is moving: its counter cycles are there
    assert runner.run(cfg)["tloss_model"]["onset_s"] == 2.5


def _cfg_d(**kw):
    return runner.build_config("hover-disturbed", sets=[["scenario.duration_s", 20.0]], **kw)
