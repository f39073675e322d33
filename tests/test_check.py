"""`tloss check TRACE` and `tloss run --check` (issue 6: invariants as a product)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from executive.trace import Trace
from executive.tracefile import load_trace_with_header, write_trace
from tloss import runner
from tloss.check import options_from_header
from tloss.recording import checker_section, run_checked, trace_header

ROOT = Path(__file__).resolve().parents[1]


def cli(*argv, cwd=None):
    env = {k: v for k, v in os.environ.items() if k != "TLOSS_DEBUG"}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "tloss.cli", *argv], cwd=cwd, capture_output=True,
                          text=True, env=env, timeout=300)


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A trace recorded by `tloss run --trace` at TLOSS 20 % (omissions and 01466 alarms happen)."""
    d = tmp_path_factory.mktemp("check")
    r = cli("run", "--tloss", "20", "--trace", "good.jsonl", cwd=d)
    assert r.returncode == 0, r.stderr
    header, records = load_trace_with_header(d / "good.jsonl")
    return d, header, records


def _write(d, name, header, records):
    write_trace(records, d / name, header=header)
    return str(d / name)


def test_header_carries_what_check_needs(good):
    _, header, records = good
    assert header["program"] == "LM131R1" and header["tloss_model"] == {"percent": 20.0}
    section = header["checker"]
    assert section["promises"] == {"lateness_test": True, "p66hz": True, "prio21": True, "prio23": True,
                                   "rodcomp_exclusive": True, "vacrleas": False}
    assert section["too_few"] == 3                       # LM131R1 padload TOOFEW
    assert section["machine"] == {"ticks_per_cs": 10_240, "readaccs_period_ticks": 200 * 10_240,
                                  "pools": {"core_sets": 8, "vac_areas": 5, "waitlist_tasks": 9},
                                  "prio_shift": 9, "novac_low9": 0o120}
    assert section["tloss"] == {"model": "constant", "fraction": "1/5"}      # 20 % exactly
    opts = options_from_header(header)
    assert opts["rodcomp_exclusive"] is True and opts["too_few"] == 3
    assert opts["tloss"].P(1_000) == 800 and opts["pools"] == (8, 5, 9)
    assert opts["readaccs_period"] == 2_048_000 and opts["ticks_per_cs"] == 10_240
    assert any(r[1] == "alarm" and r[2] == "01466" for r in records)


def _options(program, **overrides):
    cfg = runner.build_config(program=program, **overrides)
    return options_from_header({"checker": checker_section(cfg)})


def test_revisions_promise_what_their_data_says():
    # revisions without PRIO23 / without the lateness test: not checked for them
    assert _options("EARLY-AUTO-P66")["rodcomp_exclusive"] is False
    assert "too_few" not in _options("EARLY-AUTO-P66")
    assert "too_few" not in _options("LUMINARY131")
    assert _options("LM131R1", padload={"TOOFEW": 5})["too_few"] == 5
    assert checker_section(runner.build_config(program="LUMINARY178"))["promises"]["vacrleas"] is True


def test_tloss_models_round_trip_through_the_header():
    """Profile and bursts models come back from the header exactly (same P(t) at every probe)."""
    from tloss.models import tloss_model

    for tl in ({"profile": [[0.0, 0.0], [10.0, 30.0], [20.0, 12.5]]},
               {"sources": [{"rate": 6400, "start_s": 0.0, "stop_s": 3.0}, {"rate": 12800, "start_s": 2.0,
                                                                           "stop_s": None}]},
               {"bursts": {"mct": 100, "period_ms": 10.0, "phase_ms": 3.0}}):
        cfg = runner.build_config(tloss_model=tl)
        back = options_from_header({"checker": checker_section(cfg)})["tloss"]
        want = tloss_model(cfg["tloss"])
        assert type(back) is type(want)
        probes = [0, 1, 10_239, 3_072_000, 5_000_001, 10_240_000, 20_480_000, 30_000_000]
        assert [back.P(t) for t in probes] == [want.P(t) for t in probes]


def test_check_uses_the_header_not_todays_data(good, monkeypatch):
    """The header, not the padload or program data of today, decides what is checked: with the
    padload changed so the current program would promise another TOOFEW and no lateness test, and the
    program's features changed, the recorded trace is still checked with TOOFEW 3 and RODCOMP
    exclusivity, and still passes; a trace whose header claims TOOFEW 0 fails the 01466 rule."""
    import guidance.padload as padload
    import jobs.program as program

    d, header, records = good
    real_pad, real_program = padload.load_pad, program.load_program

    def other_pad(revision):
        return real_pad(revision).replace(TOOFEW=0, HAS_LATENESS_TEST=False)

    def other_program(name):
        p = real_program(name)
        return {**p, "features": {**p["features"], "rodcomp_exclusive": False}}

    monkeypatch.setattr(padload, "load_pad", other_pad)
    monkeypatch.setattr(program, "load_program", other_program)
    cfg = runner.build_config()
    assert checker_section(cfg)["too_few"] is None          # what a trace recorded now would say
    assert checker_section(cfg)["promises"]["rodcomp_exclusive"] is False
    opts = options_from_header(header)
    assert opts["too_few"] == 3 and opts["rodcomp_exclusive"] is True
    from tloss.check import check_file

    assert check_file(str(d / "good.jsonl"))[1] == []
    lying = {**header, "checker": {**header["checker"], "too_few": 0}}
    lines = _violations(cli("check", _write(d, "toofew0.jsonl", lying, records), cwd=d))
    assert lines and all(ln.startswith("rule_01466 at tick") for ln in lines), lines


def test_old_trace_without_checker_section_is_bad_input(good):
    d, header, records = good
    old = {k: v for k, v in header.items() if k != "checker"}
    r = cli("check", _write(d, "old.jsonl", old, records), cwd=d)
    assert r.returncode == 2 and r.stdout == "" and len(r.stderr.splitlines()) == 1
    assert "recorded by an older version" in r.stderr and "Traceback" not in r.stderr
    broken = {**header, "checker": {**header["checker"], "machine": {}}}
    r = cli("check", _write(d, "broken.jsonl", broken, records), cwd=d)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and "malformed checker section" in r.stderr


def test_check_good_trace_exits_0(good):
    d, _, _ = good
    r = cli("check", "good.jsonl", cwd=d)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "all invariants hold" in r.stdout and r.stderr == ""
    r = cli("check", "-q", "good.jsonl", cwd=d)
    assert r.returncode == 0 and r.stdout == ""


def _violations(r):
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert r.stderr == ""
    return r.stdout.splitlines()[1:]


def test_two_holders_at_once(good):
    """A job and an interrupt holding the processor at once (a job's hold inside an open interrupt),
    and an interrupt taken inside another: reported with the tick."""
    d, header, records = good
    recs = list(records)
    i = next(i for i, r in enumerate(recs) if r[1] == "rupt" and r[0] > 5 * 1_024_000)
    t = recs[i][0]
    job = next(r for r in recs[:i] if r[1] == "dispatch")
    recs.insert(i + 1, (t, "hold", job[2], (3, job[3][0])))
    recs.insert(i + 2, (t, "rupt", "KEY1", ("KEY1",)))
    lines = _violations(cli("check", _write(d, "holders.jsonl", header, recs), cwd=d))
    assert any(ln.startswith("one_holder at tick %d:" % t) and "in progress" in ln for ln in lines), lines
    assert any(ln.startswith("no_nesting at tick %d:" % t) for ln in lines), lines


def test_01466_without_the_rule(good):
    """An omission turned into one that raises no alarm although too few throttlings came before."""
    d, header, records = good
    recs = list(records)
    i = next(i for i, r in enumerate(recs) if r[1] == "omission" and r[3][2])
    t = recs[i][0]
    jid, old, _ = recs[i][3]
    recs[i] = (t, "omission", recs[i][2], (jid, old, False))
    j = next(j for j in range(i + 1, len(recs)) if recs[j][1] == "alarm" and recs[j][2] == "01466")
    del recs[j]
    lines = _violations(cli("check", _write(d, "rule.jsonl", header, recs), cwd=d))
    assert any(ln.startswith("rule_01466 at tick %d:" % t) for ln in lines), lines


def test_tenth_task(good):
    """Ten waitlist tasks at once (the pool has 9) without the 31203 BAILOUT."""
    d, header, records = good
    recs = list(records)
    i = next(i for i, r in enumerate(recs) if r[1] == "task_sched" and r[0] > 3 * 1_024_000)
    t = recs[i][0]
    extra = [(t, "task_sched", f"FAKE{k}", (10_000 + k, t + 5_000_000, 400)) for k in range(9)]
    recs[i + 1:i + 1] = extra
    lines = _violations(cli("check", _write(d, "tasks.jsonl", header, recs), cwd=d))
    assert any(ln.startswith("pool_limits at tick %d:" % t) and "tasks in use (limit 9)" in ln for ln in lines), lines


def test_truncated_trace_is_bad_input(good):
    d, _, _ = good
    lines = (d / "good.jsonl").read_text().splitlines(keepends=True)
    (d / "trunc.jsonl").write_text("".join(lines[:-1]))
    r = cli("check", "trunc.jsonl", cwd=d)
    assert r.returncode == 2 and r.stdout == "" and len(r.stderr.splitlines()) == 1
    assert "truncated" in r.stderr and "Traceback" not in r.stderr


def test_run_check_default_scenario():
    r = cli("run", "--check", "--json")
    assert r.returncode == 0, r.stderr
    json.loads(r.stdout)
    assert r.stderr == ""


@pytest.mark.parametrize("tloss", [25, 40])
def test_run_check_tloss(tloss):
    r = cli("run", "--check", "--tloss", str(tloss))
    assert r.returncode == 0, r.stderr


def test_run_check_and_trace_together(tmp_path):
    r = cli("run", "--check", "--tloss", "30", "--trace", "t.jsonl", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert cli("check", "t.jsonl", cwd=tmp_path).returncode == 0


@pytest.mark.parametrize("scenario,tloss,program", [
    ("hover-lr-bypassed", 40, None), ("attitude-hold-rod", 25, None), ("restart-burst", 40, None),
    ("tloss-ramp", None, None), ("apollo13-p66", 40, "EARLY-AUTO-P66"), ("apollo13-p66", 25, "LUMINARY131"),
])
def test_real_machine_keeps_the_invariants(scenario, tloss, program):
    cfg = runner.build_config(scenario=scenario, tloss=tloss, program=program)
    summary, violations = run_checked(cfg)
    assert violations == [], [str(v) for v in violations[:5]]


def test_vacrleas_revisions_keep_the_invariants():
    cfg = runner.build_config(program="LUMINARY178")
    summary, violations = run_checked(cfg)
    assert violations == [], [str(v) for v in violations[:5]]


def test_run_checked_uses_the_given_trace():
    cfg = runner.build_config(duration_s=8.0)
    tr = Trace(detail=True)
    summary, violations = run_checked(cfg, tr)
    assert violations == [] and tr.records
    assert trace_header(cfg, summary)["tloss_model"] == cfg["tloss"]
    assert trace_header(cfg, summary)["checker"] == checker_section(cfg)
    with pytest.raises(ValueError):
        run_checked(cfg, Trace(detail=False))
