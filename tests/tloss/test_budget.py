"""The CPU budget: the summary's cpu.by_level / cpu.by_activity (tloss.metrics) and `tloss budget`
(tloss.budget), hand-worked on a constructed trace, as properties of real runs, and through the CLI."""
from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

from executive.accounting import LEVEL_NAMES
from executive.trace import Trace
from tloss import budget, cli, metrics, runner

C = 1024            # the cycle of the constructed trace, in ticks


def _cpu(end, start, rows):
    """The ``cpu`` records of one window: rows [(name, level, ticks)]."""
    return [(end, "cpu", name, (level, ticks, start, end)) for name, level, ticks in rows]


def constructed():
    """A lead-in [0, C) of idle only; two full cycles; a half cycle at the end of the run.

    cycle 1 [C, 2C):  STOLEN 256, RUPT:T5 64, JASK:T5 128, SERVICER 384, EXEC 64, DUMMYJOB 128
    cycle 2 [2C, 3C): STOLEN 256, RUPT:T5 64, JASK:T5 128, SERVICER 512, EXEC 64 (no idle at all)
    end [3C, 3.5C):   SERVICER 512
    """
    recs = _cpu(C, 0, [("DUMMYJOB", 4, C)])
    recs += _cpu(2 * C, C, [("STOLEN", 0, 256), ("RUPT:T5", 1, 64), ("JASK:T5", 2, 128), ("SERVICER", 3, 384),
                            ("EXEC", 3, 64), ("DUMMYJOB", 4, 128)])
    recs += _cpu(3 * C, 2 * C, [("STOLEN", 0, 256), ("RUPT:T5", 1, 64), ("JASK:T5", 2, 128), ("SERVICER", 3, 512),
                                ("EXEC", 3, 64)])
    recs += _cpu(3 * C + 512, 3 * C, [("SERVICER", 3, 512)])
    return recs


def test_level_words_are_the_ledgers():
    assert dict(enumerate(metrics.LEVELS)) == LEVEL_NAMES


def test_summary_budget_hand_worked():
    """Over the whole run (3.5 C = 3,584 ticks): stolen 512, interrupt 128, jask 256, job (SERVICER
    1,408 + EXEC 128) 1,536, idle 1,152; EXEC counts at job level."""
    cpu = metrics.summarize(constructed())["cpu"]
    total = 3584
    want = {"stolen": 512, "interrupt": 128, "jask": 256, "job": 1536, "idle": 1152}
    assert cpu["by_level"] == {k: v / total for k, v in want.items()}
    assert [(a["name"], a["level"], a["ticks"]) for a in cpu["by_activity"]] == [
        ("SERVICER", "job", 1408), ("DUMMYJOB", "idle", 1152), ("STOLEN", "stolen", 512),
        ("JASK:T5", "jask", 256), ("RUPT:T5", "interrupt", 128), ("EXEC", "job", 128)]   # ties: level order
    assert sum(Fraction(a["ticks"], total) for a in cpu["by_activity"]) == 1
    assert all(a["share"] == a["ticks"] / total for a in cpu["by_activity"])


def test_cycle_budget_hand_worked():
    """The lead-in and the half cycle are left out: two cycles.  SERVICER 3/8 and 1/2 of a cycle: mean
    7/16, largest 1/2 (in the cycle from 2C); the margin 1/8 then 0: mean 1/16, smallest 0 (from 2C);
    job level (SERVICER + EXEC) 7/16 and 9/16: mean 1/2, largest 9/16."""
    b = budget.budget(constructed(), {"scenario": "made", "program": "LM131R1", "tloss_percent": 25, "seed": 0})
    assert b["cycles"] == 2 and b["cycle_s"] == C / 1_024_000
    assert [o["why"] for o in b["left_out"]] == ["lead-in before the first READACCS",
                                                  "shorter than a cycle (end of the run)"]
    acts = {a["name"]: a for a in b["activities"]}
    assert (acts["SERVICER"]["mean"], acts["SERVICER"]["max"]) == (7 / 16, 1 / 2)
    assert acts["SERVICER"]["max_at_s"] == 2 * C / 1_024_000
    assert acts["SERVICER"]["run"] == 1408 / 3584
    assert (acts["STOLEN"]["mean"], acts["STOLEN"]["max"]) == (1 / 4, 1 / 4)
    assert (acts["DUMMYJOB"]["mean"], acts["DUMMYJOB"]["max"]) == (1 / 16, 1 / 8)
    assert b["margin"] == {"mean": 1 / 16, "min": 0.0, "min_at_s": 2 * C / 1_024_000}
    assert b["levels"]["job"] == {"mean": 1 / 2, "max": 9 / 16}
    assert b["levels"]["interrupt"] == {"mean": 1 / 16, "max": 1 / 16}
    assert [a["name"] for a in b["activities"]] == ["SERVICER", "STOLEN", "JASK:T5", "DUMMYJOB", "EXEC", "RUPT:T5"]
    text = budget.table([b])
    rows = {line.split()[0]: line for line in text.splitlines()[1:] if line.strip()}
    assert rows["SERVICER"].split()[1:] == ["job", "43.8", "(50.0)"]
    assert rows["margin"].split()[2:] == ["idle", "6.2", "(min", "0)"]
    assert "TLOSS 25 %" in text and "2 cycles" in text
    assert "left out of the cycles: 0-0.001 s (lead-in" in text


def test_a_header_gives_the_cycle():
    """With the header's READACCS period the cycle is that period, whatever the windows' lengths."""
    b = budget.budget(constructed(), {"checker": {"machine": {"readaccs_period_ticks": 512}}})
    assert b["cycle_s"] == 512 / 1_024_000 and b["cycles"] == 3     # the half cycle is a full one now


def test_no_cpu_records_is_bad_input():
    from tloss.errors import InputError

    with pytest.raises(InputError, match="no cpu records"):
        budget.budget([(0, "tloss", "TLOSS", (0.0,))])


def _real(tloss, duration_s=9.0, scenario="apollo13-p66"):
    cfg = runner.build_config(scenario, tloss=tloss, duration_s=duration_s)
    tr = Trace(detail=False)
    summary = runner.run(cfg, trace=tr)
    return summary, tr.records


@settings(max_examples=25, deadline=None)
@given(tloss=st.floats(min_value=0.0, max_value=60.0, allow_nan=False, exclude_max=True),
       scenario=st.sampled_from(["apollo13-p66", "hover-lr-bypassed", "restart-burst"]))
def test_shares_sum_to_one_on_real_runs(tloss, scenario):
    """Real runs of 9 s (restart-burst restarts at 10 s: 11 s for it) at a random constant TLOSS."""
    summary, records = _real(tloss, 11.0 if scenario == "restart-burst" else 9.0, scenario)
    cpu = summary["cpu"]
    assert sum(cpu["by_level"].values()) == pytest.approx(1.0, abs=1e-12)
    assert sum(a["share"] for a in cpu["by_activity"]) == pytest.approx(1.0, abs=1e-12)
    assert sum(a["ticks"] for a in cpu["by_activity"]) == cpu["elapsed_ticks"]
    # the ledger agrees with the end-of-run account
    assert cpu["by_level"]["stolen"] == cpu["stolen_ticks"] / cpu["elapsed_ticks"]
    assert cpu["by_level"]["idle"] == cpu["idle_ticks"] / cpu["elapsed_ticks"]
    b = budget.budget(records, summary)
    # 9 s: lead-in 0-2 s, cycles from 2, 4, 6 s, 8-9 s left out; 11 s: one cycle more
    assert b["cycles"] == (4 if scenario == "restart-burst" else 3)
    assert sum(a["mean"] for a in b["activities"]) == pytest.approx(1.0, abs=1e-12)
    assert sum(v["mean"] for v in b["levels"].values()) == pytest.approx(1.0, abs=1e-12)
    assert b["margin"]["mean"] == b["levels"]["idle"]["mean"]
    assert all(a["max"] >= a["mean"] >= 0 for a in b["activities"])   # exact means: never above the largest


def test_constant_tloss_is_exactly_its_share_of_every_cycle():
    """25 % stolen: every 2-s cycle (2,048,000 ticks) has exactly 512,000 stolen ticks."""
    _, records = _real(25)
    b = budget.budget(records)
    stolen = next(a for a in b["activities"] if a["name"] == "STOLEN")
    assert stolen["mean"] == stolen["max"] == 0.25


# --- the command line --------------------------------------------------------------------------------

def run_cli(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_budget_table(capsys):
    rc, out, err = run_cli(capsys, "budget", "--scenario", "apollo13-p66", "--tloss", "0,20")
    assert rc == 0 and err == ""
    lines = out.splitlines()
    assert lines[0].startswith("CPU budget: apollo13-p66 / LM131R1, seed 1")
    assert "TLOSS 0 %" in lines[1] and "TLOSS 20 %" in lines[1]
    rows = {l.split()[0]: l for l in lines[2:] if l.strip()}
    assert {"SERVICER", "JASK:T5", "DUMMYJOB", "STOLEN", "EXEC", "margin"} <= set(rows)
    assert rows["STOLEN"].split()[2:] == ["-", "20.0", "(20.0)"]
    assert rows["JASK:T5"].split()[1] == "jask"


def test_budget_json_keeps_full_precision(capsys):
    rc, out, err = run_cli(capsys, "budget", "--scenario", "apollo13-p66", "--tloss", "0:20:10", "--json")
    assert rc == 0 and out.count("\n") == 1
    doc = json.loads(out)
    assert [b["tloss_percent"] for b in doc["budgets"]] == [0.0, 10.0, 20.0]
    b = doc["budgets"][1]
    assert b["scenario"] == "apollo13-p66" and b["cycles"] == 14
    servicer = next(a for a in b["activities"] if a["name"] == "SERVICER")
    assert servicer["level"] == "job" and 0 < servicer["mean"] <= servicer["max"] < 1
    assert len(repr(servicer["mean"])) > 8        # not rounded
    stolen = next(a for a in b["activities"] if a["name"] == "STOLEN")
    assert stolen["mean"] == pytest.approx(0.1, abs=1e-12)


def test_budget_plot(capsys, tmp_path):
    f = tmp_path / "b.svg"
    rc, out, err = run_cli(capsys, "budget", "--scenario", "apollo13-p66", "--tloss", "0,30", "--plot", str(f))
    assert rc == 0 and f.read_text().lstrip().startswith("<?xml")
    assert "SERVICER (job)" in f.read_text() and "margin left (idle)" in f.read_text()
    assert "TLOSS 30 %" in out                    # the table is printed too


@pytest.mark.slow
def test_budget_plot_is_deterministic_and_writes_both_without_a_suffix(capsys, tmp_path):
    f = tmp_path / "b.svg"
    run_cli(capsys, "budget", "--scenario", "apollo13-p66", "--tloss", "0,30", "--plot", str(f))
    first = f.read_bytes()
    rc, _, _ = run_cli(capsys, "budget", "--scenario", "apollo13-p66", "--tloss", "0,30", "--plot", str(f))
    assert f.read_bytes() == first
    png = tmp_path / "b"
    rc, _, _ = run_cli(capsys, "budget", "--scenario", "apollo13-p66", "--plot", str(png))
    assert rc == 0 and (tmp_path / "b.png").read_bytes()[:4] == b"\x89PNG" and (tmp_path / "b.svg").exists()


@pytest.mark.parametrize("argv, words", [
    (["--tloss", "abc"], "--tloss: value 'abc' is not a number"),
    (["--tloss", "0:200:50"], "outside [0, 100)"),
    (["--plot", "/nonexistent/dir/b.png"], "--plot: directory /nonexistent/dir does not exist"),
    (["--plot", "b.gif"], "--plot: b.gif: use a .png, .svg or .pdf name"),
    (["--scenario", "no-such-scenario"], "no-such-scenario"),
    (["--input", "nosuch.jsonl"], "nosuch.jsonl"),
    (["--input", "t.jsonl", "--tloss", "5"], "--input budgets a recorded trace"),
])
def test_budget_bad_input_is_one_line_and_status_2(capsys, monkeypatch, tmp_path, argv, words):
    monkeypatch.chdir(tmp_path)

    def no_run(*a, **k):
        raise AssertionError("bad input must be refused before any run")

    if argv[0] != "--scenario":
        monkeypatch.setattr(runner, "run", no_run)
    rc, out, err = run_cli(capsys, "budget", *argv)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("tloss: error: ") and words in err
    assert list(tmp_path.iterdir()) == []         # no file written, not even a partial one


def test_budget_of_a_recorded_trace(capsys, tmp_path):
    """`--input` budgets a trace file from its cpu records and header: the same as running."""
    t = tmp_path / "t.jsonl"
    assert cli.main(["run", "--tloss", "20", "--trace", str(t)]) == 0
    capsys.readouterr()
    rc, recorded, _ = run_cli(capsys, "budget", "--input", str(t), "--json")
    rc2, ran, _ = run_cli(capsys, "budget", "--tloss", "20", "--json")
    assert rc == rc2 == 0
    a, b = json.loads(recorded)["budgets"][0], json.loads(ran)["budgets"][0]
    assert a["activities"] == b["activities"] and a["margin"] == b["margin"] and a["cycles"] == b["cycles"]


def test_run_summary_shows_a_short_rounded_budget(capsys):
    rc, out, _ = run_cli(capsys, "run", "--tloss", "20")
    lines = out.splitlines()
    assert "cpu budget (% of the run): stolen 20.0, interrupt " in out
    top = next(l for l in lines if l.startswith("largest: "))
    assert top.startswith("largest: SERVICER ") and top.endswith(" more")
    assert all(len(x.split()[-1].split(".")[-1]) == 1 for x in top[9:].split(", ")[:-1])   # 0.1 % steps


def _help_examples(cmd: str) -> list[str]:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[cmd]
    text = sub.format_help()
    lines = text.split("examples:", 1)[1].splitlines()
    return [l.strip() for l in lines if l.strip().startswith("tloss ")]


def test_budget_help_has_examples():
    ex = _help_examples("budget")
    assert len(ex) >= 4 and all(e.startswith("tloss ") for e in ex)


@pytest.mark.slow
def test_every_budget_help_example_runs_as_written(tmp_path):
    """Each example of `tloss budget --help`, run by a shell in an empty folder, exits 0."""
    tloss = " ".join(map(shlex.quote, [sys.executable, "-m", "tloss.cli"])) + " "
    for example in _help_examples("budget"):
        cmd = re.sub(r"(^|&& )tloss ", lambda m: m.group(1) + tloss, example)
        r = subprocess.run(cmd, shell=True, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, (example, r.stderr)
        assert r.stdout.strip()
