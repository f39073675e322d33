"""`tloss sweep --phases N` (issue 14): N onsets evenly spaced over the 2-s cycle, in exact ticks, part
of the sweep's parameters and config hash, resumable; and the regime's per-level phase fractions and
pooled thresholds on a constructed result set."""
from __future__ import annotations

import json
import os
from decimal import Decimal

import pytest

import fake_runner
from tloss import regime, sweep
from tloss.errors import InputError
from tloss.grid import parse_grid


def test_onsets_evenly_spaced_to_the_tick():
    """From the first READACCS (2 s = 2,048,000 ticks) over one 2-s cycle.  N = 4: every 512,000 ticks
    (0.5 s).  N = 3: 2,048,000 + round(2,048,000 / 3) = 2,730,667 and 2,048,000 + round(4,096,000 / 3) =
    3,413,333 ticks, i.e. 2,730,667 / 1,024,000 = 2.6666669921875 s and 3.3333330078125 s exactly.
    --phase 10 puts the first at 10 s."""
    assert sweep.Spec(phases=4).onsets() == ["2", "2.5", "3", "3.5"]
    assert sweep.Spec(phases=3).onsets() == ["2", "2.6666669921875", "3.3333330078125"]
    assert sweep.Spec(phases=2, phase_s=Decimal("10")).onsets() == ["10", "11"]
    assert sweep.Spec(phases=2, phase_s=Decimal("0")).onsets() == ["0", "1"]
    assert sweep.Spec(phases=8).onsets()[1] == "2.25"
    assert sweep.Spec().onsets() == [None]
    assert sweep.Spec(phase_s=Decimal("0.75")).onsets() == ["0.75"]


def _plan(**kw):
    spec = sweep.Spec(grid=parse_grid(kw.pop("grid", "0,20,40")), **kw)
    return sweep.make_plan(spec, build_config=fake_runner.build_config)


def test_plan_runs_every_phase_of_every_level():
    p = _plan(phases=4, seeds=2)
    assert len(p.runs) == 3 * 4 * 2
    assert [r["onset_s"] for r in p.runs[:8:2]] == ["2", "2.5", "3", "3.5"]
    assert {p.configs[r["run_id"]]["onset_s"] for r in p.runs} == {2.0, 2.5, 3.0, 3.5}
    assert p.spec.params()["phases"] == 4 and "phases" not in _plan().spec.params()


def test_config_hash_changes_with_the_phases():
    hashes = {_plan().config_hash, _plan(phases=1).config_hash, _plan(phases=4).config_hash,
              _plan(phases=8).config_hash, _plan(phases=4, phase_s=Decimal("2")).config_hash}
    assert len(hashes) == 5
    assert _plan(phases=4).config_hash == _plan(phases=4).config_hash


def test_bad_phases_refused():
    with pytest.raises(InputError, match="--phases"):
        _plan(phases=0)


@pytest.mark.slow
def test_phase_sweep_resumes_and_refuses_other_phases(tmp_path):
    p = _plan(phases=4)
    out = str(tmp_path / "s")
    first = sweep.run_sweep(p, out, executor="serial", runner="fake_runner:run")
    assert first.ran == 12
    # lose the last 5 journal entries: a resume runs exactly those again
    jpath = os.path.join(out, sweep.JOURNAL)
    lines = open(jpath).read().splitlines(keepends=True)
    open(jpath, "w").write("".join(lines[:-5]))
    again = sweep.run_sweep(_plan(phases=4), out, executor="serial", runner="fake_runner:run", resume=True)
    assert (again.ran, again.skipped) == (5, 7)
    assert [r["onset_s"] for r in again.rows[:4]] == [2.0, 2.5, 3.0, 3.5]
    assert [r["tloss_percent"] for r in again.rows[::4]] == [0.0, 20.0, 40.0]
    ids = [json.loads(x)["run_id"] for x in open(jpath)]
    assert sorted(ids) == sorted(r["run_id"] for r in p.runs)          # each run once
    with pytest.raises(InputError, match="phases 4 -> 8"):
        sweep.run_sweep(_plan(phases=8), out, executor="serial", runner="fake_runner:run", resume=True)
    manifest = json.load(open(os.path.join(out, sweep.MANIFEST)))
    assert manifest["sweep"]["phases"] == 4 and manifest["runs"][1]["onset_s"] == "2.5"


@pytest.mark.slow
def test_cli_sweep_phases_resume_takes_phases_from_the_manifest(fake, tmp_path, capsys):
    from tloss.cli import main

    out = str(tmp_path / "s")
    assert main(["sweep", "--tloss", "0,40", "--phases", "2", "--executor", "serial", "--out", out]) == 0
    assert "2 TLOSS levels x 2 phases" in capsys.readouterr().err
    assert main(["sweep", "--out", out, "--resume", "--executor", "serial"]) == 0
    assert "0 runs done, 4 already done" in capsys.readouterr().err
    assert main(["sweep", "--out", out, "--resume", "--phases", "3", "--executor", "serial"]) == 2


# --- the regime's phase fractions on a constructed result set ------------------------------------

def _row(t, onset, passes=10, om=0, a1466=0, restarts=0, status="ok"):
    return {"status": status, "tloss_percent": t, "onset_s": onset, "p66.servicer_passes": passes,
            "p66.omissions": om, "alarm_01466_count": a1466, "restarts": restarts,
            "alarms": " ".join(["01466"] * a1466), "alarm_count": a1466, "touchdown.outcome": "soft"}


ROWS = (
    # 10 %: one phase of 4 omits, none raises 01466
    [_row(10, o, om=1 if o == 0.5 else 0) for o in (0, 0.5, 1, 1.5)]
    # 20 %: every phase omits, 2 of 4 raise 01466, 1 restarts
    + [_row(20, o, om=3, a1466=1 if o in (0, 1) else 0, restarts=1 if o == 1.5 else 0) for o in (0, 0.5, 1, 1.5)]
    # 30 %: every phase omits and raises 01466; 3 of 4 locked out (every test an omission)
    + [_row(30, o, om=10 if o else 6, a1466=2) for o in (0, 0.5, 1, 1.5)]
    # 40 %: one failed run; of the 3 others all are locked out, 2 restart
    + [_row(40, 0, status="failed")] + [_row(40, o, om=10, a1466=2, restarts=1 if o > 0.5 else 0)
                                        for o in (0.5, 1, 1.5)]
)


def test_phase_fractions_per_level():
    """Hand-derived from ROWS: a fraction counts the level's successful runs."""
    lv = regime.levels(ROWS)
    f = {l["tloss_percent"]: l["fractions"] for l in lv}
    assert f[10] == {"omission": 0.25, "01466": 0.0, "restart": 0.0, "lockout": 0.0}
    assert f[20] == {"omission": 1.0, "01466": 0.5, "restart": 0.25, "lockout": 0.0}
    assert f[30] == {"omission": 1.0, "01466": 1.0, "restart": 0.0, "lockout": 0.75}
    assert f[40] == {"omission": 1.0, "01466": 1.0, "restart": 2 / 3, "lockout": 1.0}
    assert [l["phases"] for l in lv] == [4, 4, 4, 4]
    assert lv[2]["runs_locked_out"] == 3 and lv[1]["runs_with_restart"] == 1


def test_pooled_thresholds():
    """some phase (any) / every phase (all): omission 10 / 20, 01466 20 / 30, restart 20 / never,
    lock-out 30 / 40 (the failed run at 40 % counts for neither)."""
    pooled = regime.regime(ROWS)["thresholds"]["pooled"]
    assert pooled == {"omission": {"any": 10.0, "all": 20.0}, "01466": {"any": 20.0, "all": 30.0},
                      "restart": {"any": 20.0, "all": None}, "lockout": {"any": 30.0, "all": 40.0}}


def test_render_shows_the_phase_table_and_json_keeps_full_precision():
    reg = regime.regime(ROWS)
    text = regime.render(reg)
    assert "share of the runs (4 TLOSS onset phases" in text
    assert "  lock-out:     some phase 30 %     every phase 40 %" in text
    assert "     40      4    4      100%   100%     67%     100%" in text
    assert json.loads(json.dumps(reg))["levels"][3]["fractions"]["restart"] == 2 / 3
    assert max(len(x) for x in text.splitlines()) <= 100
    # one run per level: no phase table (the table stays as it was)
    assert "onset phases" not in regime.render(regime.regime([_row(10, None), _row(20, None)]))


def test_plot_series_carries_the_phase_fractions(tmp_path):
    from tloss import plot

    reg = regime.regime(ROWS)
    ps = plot.plot_series(reg, ROWS)
    assert ps["phases"] == 4 and ps["fractions"]["lockout"] == [0.0, 0.0, 0.75, 1.0]
    assert plot.plot_regime(reg, str(tmp_path / "r.png"), rows=ROWS) == [str(tmp_path / "r.png")]
