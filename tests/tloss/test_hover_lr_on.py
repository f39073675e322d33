"""hover-lr-on: hover-lr-bypassed with the landing radar working (issue 13).  The two scenarios differ only
in LRBYPASS, so the radar's reads and jobs are the whole difference between their budgets."""
from __future__ import annotations

import tomllib

from executive.trace import Trace
from tloss import runner
from tloss.scenario import BUILTIN


def _table(name):
    return tomllib.loads((BUILTIN / f"{name}.toml").read_text(encoding="utf-8"))


def test_the_two_hovers_differ_only_in_lrbypass():
    on, off = _table("hover-lr-on"), _table("hover-lr-bypassed")
    assert on["options"] == {"lrbypass": False} and off["options"] == {"lrbypass": True}
    for t in ("initial", "tloss", "crew"):
        assert on[t] == off[t]
    assert {k: v for k, v in on["scenario"].items() if k not in ("name", "description")} == \
           {k: v for k, v in off["scenario"].items() if k not in ("name", "description")}


def _activities(name):
    tr = Trace(detail=False)
    s = runner.run(runner.build_config(name, duration_s=12.0), tr)
    return s, {a["name"] for a in s["cpu"]["by_activity"]}


def test_the_radar_jobs_run_only_with_the_radar_on_and_take_processor_time():
    s_on, on = _activities("hover-lr-on")
    s_off, off = _activities("hover-lr-bypassed")
    radar = {"LRVJOB", "LRHJOB"}
    assert radar <= on and not (radar & off)
    # SERVICER's radar logic and the read jobs come out of the idle margin
    assert s_on["cpu"]["by_level"]["idle"] < s_off["cpu"]["by_level"]["idle"]
