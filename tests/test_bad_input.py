"""Bad input through the real command line (issue 6, robustness): every case gives exactly one line on
stderr (``tloss: error: ...``), exit status 2, no traceback, nothing on stdout, and leaves no partial
file that looks complete.

The cases run as subprocesses (``python -m tloss.cli``), several at a time, in one module fixture.
Unwritable outputs are made real without permissions (CI runs as root): a path under a regular FILE.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow      # ~70 subprocesses and a sweep: about 8 s on 2 cores

ROOT = Path(__file__).resolve().parents[1]

S = '[scenario]\nname = "bad"\n'
# name -> scenario file text (bytes for the non-UTF-8 one)
FILES = {
    "malformed.toml": S + "program = \n",
    "top_key.toml": S + "[bogus]\na = 1\n",
    "scenario_key.toml": S + 'colour = "red"\n',
    "initial_key.toml": S + "[initial]\nh_m = 40.0\nwings = 2\n",
    "tloss_key.toml": S + "[tloss]\npercent = 10.0\nextra = 1\n",
    "crew_key.toml": S + '[[crew]]\nt_s = 1.0\naction = "proceed"\nwhen = 3\n',
    "tloss_neg.toml": S + "[tloss]\npercent = -1.0\n",
    "tloss_100.toml": S + "[tloss]\npercent = 100.0\n",
    "tloss_150.toml": S + "[tloss]\npercent = 150.0\n",
    "tloss_nan.toml": S + "[tloss]\npercent = nan\n",
    "tloss_inf.toml": S + "[tloss]\npercent = inf\n",
    "tloss_two.toml": S + "[tloss]\npercent = 10.0\nbursts = { mct = 8, period_ms = 10.0 }\n",
    "duration_nan.toml": S + "duration_s = nan\n",
    "duration_neg.toml": S + "duration_s = -5.0\n",
    "after_neg.toml": S + "after_touchdown_s = -1.0\n",
    "profile_decreasing.toml": S + "[tloss]\nprofile = [[0.0, 0.0], [50.0, 20.0], [40.0, 30.0]]\n",
    "profile_nan.toml": S + "[tloss]\nprofile = [[0.0, nan]]\n",
    "bursts_all.toml": S + "[tloss]\nbursts = { mct = 900, period_ms = 10.0 }\n",
    "crew_after_end.toml": S + 'duration_s = 30.0\n[[crew]]\nt_s = 31.0\naction = "proceed"\n',
    "crew_order.toml": S + ('[[crew]]\nt_s = 10.0\naction = "proceed"\n'
                            '[[crew]]\nt_s = 5.0\naction = "proceed"\n'),
    "crew_action.toml": S + '[[crew]]\nt_s = 1.0\naction = "dance"\n',
    "crew_value.toml": S + '[[crew]]\nt_s = 1.0\naction = "rod_click"\nvalue = 2\n',
    "crew_nan.toml": S + '[[crew]]\nt_s = nan\naction = "proceed"\n',
    "program.toml": S + 'program = "LUMINARY99"\n',
    "no_scenario.toml": "[initial]\nh_m = 40.0\n",
    "scenario_string.toml": 'scenario = "x"\n',
    "seed_neg.toml": S + "seed = -1\n",
    "padload_name.toml": S + "[padload]\nNOPE = 1.0\n",
    "latin1.toml": b"\xff\xfe[scenario]\nname = 'caf\xe9'\n",
}

# (id, argv, a piece of the message, paths (relative) that must not exist afterwards)
CASES = [
    ("unknown scenario", ["run", "--scenario", "nope"], "unknown scenario", []),
    ("unknown program", ["run", "--program", "NOPE"], "unknown program", []),
    ("unknown program in file", ["run", "--scenario", "program.toml"], "unknown program", []),
    ("missing scenario file", ["run", "--scenario", "missing.toml"], "not found", []),
    ("scenario is a directory", ["run", "--scenario", "adir.toml"], "directory", []),
    ("non-UTF-8 scenario", ["run", "--scenario", "latin1.toml"], "UTF-8", []),
    ("malformed TOML", ["run", "--scenario", "malformed.toml"], "malformed TOML", []),
    ("unknown top-level key", ["run", "--scenario", "top_key.toml"], "unknown key 'bogus'", []),
    ("unknown [scenario] key", ["run", "--scenario", "scenario_key.toml"], "unknown key 'colour'", []),
    ("unknown [initial] key", ["run", "--scenario", "initial_key.toml"], "unknown key 'wings'", []),
    ("unknown [tloss] key", ["run", "--scenario", "tloss_key.toml"], "unknown key 'extra'", []),
    ("unknown crew key", ["run", "--scenario", "crew_key.toml"], "unknown key 'when'", []),
    ("no [scenario] table", ["run", "--scenario", "no_scenario.toml"], "missing [scenario]", []),
    ("scenario not a table", ["run", "--scenario", "scenario_string.toml"], "must be a table", []),
    ("file TLOSS -1", ["run", "--scenario", "tloss_neg.toml"], "tloss.percent", []),
    ("file TLOSS 100", ["run", "--scenario", "tloss_100.toml"], "tloss.percent", []),
    ("file TLOSS 150", ["run", "--scenario", "tloss_150.toml"], "tloss.percent", []),
    ("file TLOSS nan", ["run", "--scenario", "tloss_nan.toml"], "finite", []),
    ("file TLOSS inf", ["run", "--scenario", "tloss_inf.toml"], "finite", []),
    ("two TLOSS models", ["run", "--scenario", "tloss_two.toml"], "exactly one", []),
    ("--tloss -1", ["run", "--tloss", "-1"], "outside [0, 100)", []),
    ("--tloss 100", ["run", "--tloss", "100"], "outside [0, 100)", []),
    ("--tloss 150", ["run", "--tloss", "150"], "outside [0, 100)", []),
    ("--tloss nan", ["run", "--tloss", "nan"], "finite", []),
    ("--tloss inf", ["run", "--tloss", "inf"], "finite", []),
    ("--tloss abc", ["run", "--tloss", "abc"], "not a number", []),
    ("--seed -3", ["run", "--seed", "-3"], "--seed", []),
    ("duration NaN", ["run", "--scenario", "duration_nan.toml"], "duration_s", []),
    ("duration negative", ["run", "--scenario", "duration_neg.toml"], "duration_s", []),
    ("after_touchdown negative", ["run", "--scenario", "after_neg.toml"], "after_touchdown_s", []),
    ("profile decreasing times", ["run", "--scenario", "profile_decreasing.toml"], "decrease", []),
    ("profile NaN percent", ["run", "--scenario", "profile_nan.toml"], "finite", []),
    ("bursts steal everything", ["run", "--scenario", "bursts_all.toml"], "100 %", []),
    ("crew event after the end", ["run", "--scenario", "crew_after_end.toml"], "after the end", []),
    ("crew events out of order", ["run", "--scenario", "crew_order.toml"], "time order", []),
    ("bad crew action", ["run", "--scenario", "crew_action.toml"], "unknown crew action", []),
    ("bad crew value", ["run", "--scenario", "crew_value.toml"], "rod_click value", []),
    ("crew time NaN", ["run", "--scenario", "crew_nan.toml"], "finite", []),
    ("negative seed in file", ["run", "--scenario", "seed_neg.toml"], "seed", []),
    ("unknown padload name", ["run", "--scenario", "padload_name.toml"], "unknown padload name", []),
    ("run --trace under a file", ["run", "--trace", "afile/t.jsonl"], "cannot write", ["afile/t.jsonl"]),
    ("run --trace onto a directory", ["run", "--trace", "adir.toml"], "cannot write", []),
    ("run --trace .html under a file", ["run", "--trace", "afile/t.html"], "cannot write", ["afile/t.html"]),
    ("timeline -o under a file", ["timeline", "-o", "afile/t.txt"], "cannot write", ["afile/t.txt"]),
    ("timeline -o onto a directory", ["timeline", "--format", "text", "-o", "adir.toml"], "cannot write", []),
    ("timeline --input truncated", ["timeline", "--input", "truncated.jsonl"], "truncated", []),
    ("sweep --out under a file", ["sweep", "--tloss", "1", "--executor", "serial", "--out", "afile/sw"],
     "output directory", ["afile/sw"]),
    ("sweep --out is a file", ["sweep", "--tloss", "1", "--executor", "serial", "--out", "afile"],
     "output directory", []),
    ("sweep --tloss 0:60:0", ["sweep", "--tloss", "0:60:0", "--out", "g1"], "step", ["g1"]),
    ("sweep --tloss 5:1:1", ["sweep", "--tloss", "5:1:1", "--out", "g2"], "below start", ["g2"]),
    ("sweep --tloss abc", ["sweep", "--tloss", "abc", "--out", "g3"], "not a number", ["g3"]),
    ("sweep --tloss 0:100:10", ["sweep", "--tloss", "0:100:10", "--out", "g4"], "outside [0, 100)", ["g4"]),
    ("sweep --seeds 0", ["sweep", "--seeds", "0", "--out", "g5"], "--seeds", ["g5"]),
    ("sweep --jobs 0", ["sweep", "--jobs", "0", "--out", "g6"], "--jobs", ["g6"]),
    ("sweep unknown scenario", ["sweep", "--scenario", "nope", "--tloss", "1", "--out", "g7"],
     "unknown scenario", ["g7"]),
    # each resume case has its own copy of the finished sweep: the cases run concurrently and a sweep
    # directory admits one sweep at a time (its lock would otherwise answer first)
    ("resume, TLOSS grid changed", ["sweep", "--tloss", "0,20", "--executor", "serial", "--out", "sw1",
                                    "--resume"], "(changed: tloss_grid 0,10 -> 0,20;", []),
    ("resume, seeds changed", ["sweep", "--tloss", "0,10", "--seeds", "2", "--executor", "serial",
                               "--out", "sw2", "--resume"], "changed: seeds 1 -> 2;", []),
    ("resume, program changed", ["sweep", "--tloss", "0,10", "--program", "EARLY-AUTO-P66",
                                 "--executor", "serial", "--out", "sw3", "--resume"],
     "changed: program (the scenario's) -> EARLY-AUTO-P66;", []),
    ("resume, --set added", ["sweep", "--tloss", "0,10", "--set", "initial.h_m=30", "--executor", "serial",
                             "--out", "sw4", "--resume"], 'changed: sets (the scenario\'s) -> [["initial.h_m", 30]]', []),
    ("resume, unreadable manifest", ["sweep", "--tloss", "1", "--executor", "serial", "--out", "badsw",
                                     "--resume"], "manifest", []),
    ("check truncated trace", ["check", "truncated.jsonl"], "truncated", []),
    ("check trace cut mid-line", ["check", "cut.jsonl"], "truncated", []),
    ("check missing trace", ["check", "nothere.jsonl"], "cannot read", []),
    ("check a TOML file", ["check", "top_key.toml"], "not an lgc-tloss trace", []),
    ("check a trace without detail", ["check", "summary_only.jsonl"], "no detail records", []),
    ("check a trace with a malformed checker header", ["check", "badprog.jsonl"], "malformed checker section", []),
    ("check a directory", ["check", "adir.toml"], "cannot read", []),
    ("unknown command", ["fly"], "invalid choice", []),
    # issue 12: the defects of a first hour
    ("timeline --from 1e308", ["timeline", "--from", "1e308"], "beyond any run", []),
    ("timeline --to 1e308", ["timeline", "--to", "1e308"], "beyond any run", []),
    ("timeline --from after the run", ["timeline", "--from", "60", "--to", "70"], "hover-lr-bypassed", []),
    ("timeline -o out.png", ["timeline", "-o", "out.png"], "cannot tell the format", ["out.png"]),
    ("timeline -o without extension", ["timeline", "-o", "timeline-out"], "cannot tell the format",
     ["timeline-out"]),
    ("timeline --input - not a trace", ["timeline", "--input", "-"], "stdin", []),
    ("check - not a trace", ["check", "-"], "stdin: line 1", []),
    ("sweep --plot in a missing directory", ["sweep", "--tloss", "0:60:1", "--out", "g8", "--plot",
                                             "nodir/x.png"], "no directory", ["g8"]),
    ("sweep --plot under a file", ["sweep", "--tloss", "0:60:1", "--out", "g9", "--plot", "afile/x.png"],
     "cannot write", ["g9"]),
    ("sweep --plot -", ["sweep", "--tloss", "1", "--out", "g10", "--plot", "-"], "not stdout", ["g10"]),
    ("sweep --out -", ["sweep", "--tloss", "1", "--out", "-"], "not stdout", ["-"]),
    ("sweep --resume of nothing", ["sweep", "--tloss", "1", "--out", "nosuch", "--resume"], "no sweep to finish",
     ["nosuch"]),
    ("sweep --resume without --out", ["sweep", "--resume"], "--resume needs --out", []),
    ("sweep, Dask scheduler unreachable", ["sweep", "--tloss", "1", "--executor", "dask", "--scheduler",
                                           "tcp://127.0.0.1:9", "--out", "dk"], "cannot reach", ["dk"]),
    ("--set without =", ["run", "--set", "initial.h_m"], "KEY=VALUE", []),
    ("--set unknown table", ["run", "--set", "bogus.x=1"], "unknown table 'bogus'", []),
    ("--set a table itself", ["run", "--set", "initial=3"], "name a key", []),
    ("--set unknown key", ["run", "--set", "initial.wings=2"], "unknown key 'wings'", []),
    ("--set out of range", ["run", "--set", "initial.h_m=-3"], "initial.h_m", []),
    ("--set not a number", ["run", "--set", "scenario.duration_s=soon"], "duration_s must be a number", []),
    ("--set a TLOSS model, checked as in a file", ["run", "--set", "tloss.bursts.mct=8"],
     "tloss.bursts period_ms", []),
    ("--set on a sweep", ["sweep", "--tloss", "1", "--set", "scenario.duration_s=nan", "--out", "g11"],
     "duration_s", ["g11"]),
    ("--set on a timeline", ["timeline", "--set", "tloss.percent=100"], "tloss.percent", []),
    ("--set with --input", ["timeline", "--input", "good.jsonl", "--set", "initial.h_m=3"], "--input", []),
    ("scenarios --show unknown", ["scenarios", "--show", "nope"], "unknown scenario", []),
]

STDIN = {"timeline --input - not a trace": "not a trace\n", "check - not a trace": "{}\n"}
"""Cases that read stdin: what they get (the others get nothing: stdin is /dev/null)."""


def _cli(argv, cwd, stdin=""):
    env = {k: v for k, v in os.environ.items() if k != "TLOSS_DEBUG"}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "tloss.cli", *argv], cwd=cwd, capture_output=True,
                          text=True, env=env, timeout=120, input=stdin)


def _snapshot(d: Path) -> dict:
    """Every file's bytes, except sweep directories' empty .lock files (a lock, not a result)."""
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*"))
            if p.is_file() and p.name != ".lock"}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    for name, text in FILES.items():
        (d / name).write_bytes(text if isinstance(text, bytes) else text.encode())
    (d / "afile").write_text("a regular file\n")
    (d / "adir.toml").mkdir()
    # a good trace, then broken copies
    r = _cli(["run", "--tloss", "20", "--trace", "good.jsonl"], d)
    assert r.returncode == 0, r.stderr
    lines = (d / "good.jsonl").read_text().splitlines(keepends=True)
    (d / "truncated.jsonl").write_text("".join(lines[:-1]))                 # no end line
    (d / "cut.jsonl").write_text("".join(lines[:len(lines) // 2]) + lines[len(lines) // 2][:7])
    head = json.loads(lines[0])
    good_head = dict(head)
    # the checker reads the revision's promises from the header (tloss.check): break one of them
    head["checker"] = dict(head["checker"], machine={"pools": {}})
    (d / "badprog.jsonl").write_text(json.dumps(head) + "\n" + "".join(lines[1:]))
    # a summary-only trace file (recorded without detail)
    from executive.trace import Trace
    from executive.tracefile import write_trace
    from tloss import runner

    tr = Trace(detail=False)
    runner.run(runner.build_config(duration_s=10.0), tr)
    write_trace(tr.records, d / "summary_only.jsonl", header={k: v for k, v in good_head.items()
                                                             if k != "lgc_tloss_trace"})
    # a finished sweep to resume against a changed configuration
    r = _cli(["sweep", "--tloss", "0,10", "--executor", "serial", "--out", "sw"], d)
    assert r.returncode == 0, r.stderr
    import shutil
    for k in (1, 2, 3, 4):
        shutil.copytree(d / "sw", d / f"sw{k}")
    (d / "badsw").mkdir()
    (d / "badsw" / "manifest.json").write_text("{not json\n")
    before = _snapshot(d)
    with ThreadPoolExecutor(max_workers=4) as ex:
        out = dict(zip([c[0] for c in CASES], ex.map(lambda c: _cli(c[1], d, STDIN.get(c[0], "")), CASES)))
    return d, before, out


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_and_exit_2(results, case):
    d, _, out = results
    name, argv, piece, must_not_exist = case
    r = out[name]
    assert r.returncode == 2, (argv, r.returncode, r.stdout, r.stderr)
    assert r.stdout == "", (argv, r.stdout)
    assert "Traceback" not in r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("tloss: error: "), (argv, r.stderr)
    assert piece in lines[0], (argv, lines[0])
    for p in must_not_exist:
        assert not (d / p).exists(), p


def test_the_table_is_big_enough():
    assert len(CASES) >= 25


def test_no_partial_or_changed_files_left(results):
    """Nothing the bad commands touched changed, and no temporary or partial file was left behind."""
    d, before, _ = results
    after = _snapshot(d)
    assert after == before, sorted(set(after) ^ set(before)) or [k for k in after if after[k] != before.get(k)]
    leftovers = [p for p in d.rglob("*") if p.name.endswith((".part", ".tmp")) or p.name.startswith(".trace-")]
    assert leftovers == []
