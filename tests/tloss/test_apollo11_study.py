"""`tloss study apollo11` (tloss/apollo11.py): the variants' configs, the figures from a hand-made trace,
one real run per variant, and bad input."""
from __future__ import annotations

import json

import pytest

from tloss import apollo11, runner
from tloss.cli import main
from tloss.errors import InputError

S = 1_024_000          # ticks per second
C = 2 * S              # one guidance cycle


def _cycle(start, work, stolen, lrv=0):
    """The ledger records of one cycle [start, start + C): SERVICER ``work`` ticks at job level (3),
    ``lrv`` of them LRVJOB's, ``stolen`` at level 0 and the rest idle (4)."""
    recs = [(start + C, "cpu", "SERVICER", (3, work - lrv, start, start + C)),
            (start + C, "cpu", "STOLEN", (0, stolen, start, start + C)),
            (start + C, "cpu", "DUMMYJOB", (4, C - work - stolen, start, start + C))]
    if lrv:
        recs.append((start + C, "cpu", "LRVJOB", (3, lrv, start, start + C)))
    return recs


def test_measure_splits_p63_at_the_first_velocity_read_and_leaves_out_p64_and_the_lead_in():
    # P63 from 0 to 10 s: cycles [0,2) lead-in, [2,4) and [4,6) before, [6,8) with LRVJOB and [8,10) after;
    # [10,12) is P64 (left out of the P63 figures)
    recs = [(0, "program", "P63", (-1, 63))]
    recs += _cycle(0, C // 2, 0)
    recs += _cycle(2 * S, C // 2, C // 8)              # work 50 %, stolen 12.5 %
    recs += _cycle(4 * S, 3 * C // 4, C // 8)          # work 75 %
    recs += _cycle(6 * S, 7 * C // 8, C // 8, lrv=C // 16)
    recs += _cycle(8 * S, 5 * C // 8, C // 8, lrv=C // 16)
    recs += [(10 * S, "program", "P64", (7, 64))]
    recs += _cycle(10 * S, C // 4, 0)
    summary = {"phases": [{"program": "P63", "t_s": 0.0}, {"program": "P64", "t_s": 10.0}],
               "alarms": [{"code": "01202", "t_s": 7.0, "program": "P63", "holders": {}},
                          {"code": "01201", "t_s": 11.0, "program": "P64"}], "restarts": 2}
    m = apollo11.measure(summary, recs)
    assert m["lrv_start_s"] == 6.0
    assert m["first_alarm"] == {"code": "01202", "t_s": 7.0, "program": "P63"}
    assert [a["code"] for a in m["alarms"]] == ["01202", "01201"]
    before, after = m["p63"]["before_velocity_reads"], m["p63"]["after_velocity_reads"]
    assert before == {"cycles": 2, "work": 0.625, "stolen": 0.125, "idle": 0.25}
    assert after == {"cycles": 2, "work": 0.75, "stolen": 0.125, "idle": 0.125}


def test_measure_without_p63_or_velocity_reads():
    recs = [(0, "program", "P66", (-1, 66))] + _cycle(0, C // 2, 0) + _cycle(2 * S, C // 2, 0)
    m = apollo11.measure({"phases": [{"program": "P66", "t_s": 0.0}], "alarms": []}, recs)
    assert m["p63"] is None and m["lrv_start_s"] is None and m["first_alarm"] is None
    recs = [(0, "program", "P63", (-1, 63))] + _cycle(0, C // 2, 0) + _cycle(2 * S, C // 4, 0)
    m = apollo11.measure({"phases": [{"program": "P63", "t_s": 0.0}], "alarms": []}, recs)
    assert m["p63"]["after_velocity_reads"] is None and m["p63"]["before_velocity_reads"]["work"] == 0.25


def _keys(cfg):
    return [ev["value"] for ev in cfg["crew"] if ev["action"] == "keys"]


def test_variants_remove_only_their_keys():
    cfg = runner.build_config("apollo11-hover-v16n68")
    cfg["crew"] += [{"t_s": 11.0, "action": "keys", "value": "V57E", "interval_s": 0.5},
                    {"t_s": 12.0, "action": "keys", "value": "KEYREL", "interval_s": 0.5}]
    assert _keys(apollo11.variant_config(cfg, "flight")) == ["V16N68E", "V57E", "KEYREL"]
    assert _keys(apollo11.variant_config(cfg, "no-v16n68")) == ["V57E"]
    assert _keys(apollo11.variant_config(cfg, "no-radar-updates")) == ["V16N68E", "KEYREL"]
    assert _keys(apollo11.variant_config(cfg, "no-v16n68-no-radar-updates")) == []
    by = apollo11.variant_config(cfg, "radar-bypassed")
    assert by["options"]["lrbypass"] is True and _keys(by) == ["V16N68E", "V57E", "KEYREL"]
    assert [ev["action"] for ev in apollo11.variant_config(cfg, "no-v16n68")["crew"]][0] == "attitude"
    assert _keys(cfg) == ["V16N68E", "V57E", "KEYREL"]           # the given config is untouched
    with pytest.raises(InputError, match="unknown variant 'nope'"):
        apollo11.variant_config(cfg, "nope")


def test_the_monitor_variant_changes_the_run():
    """On the 099 hover (V16N68 keyed at 10 s, LR bypassed) at 29 % TLOSS the monitor's jobs are what
    tips the Executive into a 1201 (measured: 01201 at 24.7 s in P66 with the monitor, no alarm in 40 s
    without it); at 22 % neither alarms."""
    sets = [("scenario.duration_s", 40.0)]
    res = apollo11.study("apollo11-hover-v16n68", levels=["22", "29"], variants=["flight", "no-v16n68"], sets=sets)
    rows = {(r["variant"], r["tloss_percent"]): r for r in res["rows"]}
    assert [(r["variant"], r["tloss_percent"]) for r in res["rows"]] == [
        ("flight", 22.0), ("flight", 29.0), ("no-v16n68", 22.0), ("no-v16n68", 29.0)]
    assert rows["flight", 22.0]["first_alarm"] is None and rows["no-v16n68", 22.0]["first_alarm"] is None
    first = rows["flight", 29.0]["first_alarm"]
    assert first["code"] == "01201" and first["program"] == "P66" and 20.0 < first["t_s"] < 30.0
    assert rows["no-v16n68", 29.0]["alarms"] == []
    assert [p["program"] for p in rows["flight", 29.0]["phases"]] == ["P64", "P66"]   # the hover enters P66 at once


def test_cli_json_and_bad_input(capsys):
    assert main(["study", "apollo11", "--scenario", "apollo11-hover-v16n68", "--max-tloss", "10", "--step", "10",
                 "--variants", "flight", "--set", "scenario.duration_s=12", "--jobs", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["levels"] == [0.0, 10.0] and [r["tloss_percent"] for r in out["rows"]] == [0.0, 10.0]
    assert main(["study", "apollo11", "--variants", "flight,nope", "--scenario", "apollo11-hover-v16n68"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown variant 'nope'" in err[0]
    assert main(["study", "apollo11", "--scenario", "no-such-scenario"]) == 2


def test_plot_writes_the_files_and_svg_is_deterministic(tmp_path):
    row = {"variant": "flight", "tloss_percent": 15.0, "first_alarm": {"code": "01202", "t_s": 316.0, "program": "P63"},
           "alarms": [], "lrv_start_s": 336.0,
           "p63": {"before_velocity_reads": {"cycles": 3, "work": 0.8, "stolen": 0.15, "idle": 0.05},
                   "after_velocity_reads": None}}
    res = {"scenario": "x", "levels": [0.0, 15.0], "variants": ["flight"],
           "rows": [dict(row, tloss_percent=0.0, first_alarm=None), row]}
    a = apollo11.plot(res, str(tmp_path / "a"))
    assert a == [str(tmp_path / "a.png"), str(tmp_path / "a.svg")]
    first = (tmp_path / "a.svg").read_bytes()
    apollo11.plot(res, str(tmp_path / "a.svg"))
    assert (tmp_path / "a.svg").read_bytes() == first and (tmp_path / "a.png").stat().st_size > 1000
