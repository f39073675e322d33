import json
import os
import subprocess
import sys

import pytest

import fake_runner
from tloss import cli
from tloss.timeline import csvfmt


def run_cli(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.startswith("tloss 0.")


@pytest.mark.parametrize("cmd", ["run", "sweep", "timeline", "scenarios", "programs"])
def test_help_has_examples(capsys, cmd):
    with pytest.raises(SystemExit) as e:
        cli.main([cmd, "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "examples:" in out or "example:" in out
    assert f"tloss {cmd}" in out


def test_run_json_is_one_sorted_object(capsys, fake):
    rc, out, err = run_cli(capsys, "run", "--tloss", "25", "--seed", "3", "--json")
    assert rc == 0 and err == ""
    assert out.count("\n") == 1
    obj = json.loads(out)
    assert obj == fake.run(fake.build_config(tloss=25, seed=3))
    assert out.strip() == json.dumps(obj, sort_keys=True, separators=(",", ":"))
    rc, out2, _ = run_cli(capsys, "run", "--tloss", "25", "--seed", "3", "--json")
    assert out2 == out


def test_run_human(capsys, fake):
    rc, out, err = run_cli(capsys, "run", "--tloss", "30")
    assert rc == 0
    assert "P66:" in out and "alarms (" in out and "touchdown" in out and "cpu: busy" in out


@pytest.mark.parametrize("ext", [".csv", ".jsonl", ".json", ".vcd", ".html", ".txt"])
def test_run_trace_file(capsys, fake, tmp_path, ext):
    f = tmp_path / f"tr{ext}"
    rc, out, err = run_cli(capsys, "run", "--tloss", "30", "--json", "--trace", str(f))
    assert rc == 0 and json.loads(out)["tloss_percent"] == 30
    text = f.read_text()
    if ext == ".csv":
        assert csvfmt.read(text)[0][1] == "tloss"
    elif ext == ".jsonl":
        recs = [json.loads(l) for l in text.splitlines() if l.startswith("[")]
        assert recs[0][1] == "tloss" and len(recs) == len(fake.synth_trace(30.0, 0))
    elif ext == ".json":
        assert json.loads(text)["traceEvents"]


@pytest.mark.parametrize("argv, msg", [
    (["run", "--scenario", "nope"], "unknown scenario"),
    (["run", "--program", "nope"], "unknown program"),
    (["run", "--tloss", "150"], "outside"),
    (["run", "--tloss", "abc"], "not a number"),
    (["run", "--tloss", "nan"], "finite"),
    (["run", "--seed", "x"], "not an integer"),
    (["bogus"], "invalid choice"),
    ([], "required"),
    (["sweep", "--jobs", "0"], "at least 1"),
    (["sweep", "--tloss", "5:1"], "below start"),
    (["sweep", "--tloss", "0:200:1"], "outside"),
    (["sweep", "--executor", "ray"], "invalid choice"),
    (["sweep", "--scheduler", "tcp://x:1", "--tloss", "0"], "--executor dask"),
    (["sweep", "--plot", "x.gif", "--tloss", "0"], ".png"),
    (["timeline", "--format", "pdf"], "invalid choice"),
    (["timeline", "--from", "5", "--to", "2"], "must be after"),
    (["timeline", "--from", "-1"], "negative"),
    (["timeline", "-o", "/nonexistent/dir/x.html"], "no directory"),
    (["timeline", "--from", "100"], "not before the end"),
    (["run", "--trace", "/nonexistent/dir/t.jsonl"], "no directory"),
])
def test_bad_input_one_line_exit_2(capsys, fake, argv, msg):
    rc, out, err = run_cli(capsys, *argv)
    assert rc == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("tloss: error:") and msg in err, err
    assert "Traceback" not in err


def test_listings(capsys, fake):
    rc, out, _ = run_cli(capsys, "scenarios")
    assert rc == 0 and out.splitlines()[0].split()[0] == "fake-p66" and len(out.splitlines()) == 2
    rc, out, _ = run_cli(capsys, "programs")
    assert rc == 0 and [l.split()[0] for l in out.splitlines()] == ["LM131R1", "LUMINARY131"]


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_sweep_cli_serial_resume_and_refusal(capsys, fake, tmp_path):
    d = str(tmp_path / "s")
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0:60:10", "--executor", "serial", "--out", d,
                           "--plot", str(tmp_path / "p"))
    assert rc == 0, err
    assert "TLOSS %" in out and "<- first omission" in out and "lock-out:" in out
    assert "first omission:  10 % TLOSS" in out and "first 01466:     20 % TLOSS" in out
    assert "\x1b" not in err and "runs/s" in err  # no live bar when stderr is not a terminal
    assert (tmp_path / "p.png").exists() and (tmp_path / "p.svg").exists()
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0:60:10", "--executor", "serial", "--out", d)
    assert rc == 2 and "--resume" in err and out == ""
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0:50:10", "--executor", "serial", "--out", d, "--resume")
    assert rc == 2 and "configuration changed" in err
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0:60:10", "--executor", "serial", "--out", d,
                           "--resume", "--json")
    assert rc == 0 and json.loads(out)["thresholds"]["lockout"]["first"] == 40.0
    assert "0 runs done, 7 already done" in err


def test_sweep_default_grid(capsys, fake, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, out, err = run_cli(capsys, "sweep", "--executor", "serial")
    assert rc == 0
    (d,) = [p for p in os.listdir(tmp_path) if p.startswith("tloss-sweep-")]
    m = json.load(open(tmp_path / d / "manifest.json"))
    assert m["sweep"]["tloss_grid"] == [str(i) for i in range(61)] and m["status"] == "complete"
    assert len(out.splitlines()) == 61 + 2 + 1 + 1 + 4 + 2 + 3   # + the legend: 4 lines and the 2 alarm codes


def test_progress_bar_goes_to_stderr_only(capsys):
    from tloss.progress import RichProgress

    p = RichProgress(enabled=True)
    p.start(10, 2)
    p.advance(3)
    p.stop()
    out, err = capsys.readouterr()
    assert out == "" and "5/10" in err and "runs/s" in err


@pytest.mark.parametrize("fmt", ["text", "perfetto", "vcd", "csv", "html"])
def test_timeline_formats_to_file_and_stdout(capsys, fake, tmp_path, fmt):
    f = tmp_path / f"tl.{fmt}"
    rc, out, err = run_cli(capsys, "timeline", "--tloss", "30", "--format", fmt, "-o", str(f))
    assert rc == 0 and out == "" and err == ""
    rc, out, err = run_cli(capsys, "timeline", "--tloss", "30", "--format", fmt)
    assert rc == 0 and out == f.read_text()


def test_timeline_window_and_extension(capsys, fake, tmp_path):
    f = tmp_path / "x.json"
    rc, _, _ = run_cli(capsys, "timeline", "--tloss", "30", "--from", "2", "--to", "3", "-o", str(f))
    doc = json.loads(f.read_text())
    xs = [e for e in doc["traceEvents"] if e["ph"] == "X"]
    assert xs and min(e["ts"] for e in xs) >= 2e6 and max(e["ts"] + e["dur"] for e in xs) <= 3e6 + 1e-6


def test_entry_point_errors_are_one_line_without_traceback(tmp_path):
    r = subprocess.run([sys.executable, "-m", "tloss.cli", "sweep", "--tloss", "5:1"],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().count("\n") == 0 and "below start" in r.stderr
    r = subprocess.run([sys.executable, "-m", "tloss.cli", "run", "--tloss"], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr


def test_internal_errors_are_one_line(capsys, monkeypatch, fake):
    import tloss.runner as r

    def boom(config, trace=None):
        raise RuntimeError("kaput\nsecond line")

    monkeypatch.setattr(r, "run", boom)
    rc, out, err = run_cli(capsys, "run")
    assert rc == 1 and out == "" and err.count("\n") == 1 and "kaput" in err


def test_sweep_unwritable_out_is_one_line(capsys, fake, tmp_path):
    f = tmp_path / "f"
    f.write_text("x")
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0", "--out", str(f / "d"), "--executor", "serial")
    assert rc == 2 and out == "" and err.count("\n") == 1 and "cannot create output directory" in err


@pytest.mark.parametrize("ext", [".jsonl", ".csv"])
def test_timeline_from_recorded_trace(capsys, fake, tmp_path, ext):
    pytest.importorskip("executive.tracefile") if ext == ".jsonl" else None
    f = tmp_path / f"t{ext}"
    assert cli.main(["run", "--tloss", "30", "--trace", str(f)]) == 0
    capsys.readouterr()
    rc, out, err = run_cli(capsys, "timeline", "--input", str(f), "--format", "csv")
    assert rc == 0, err
    back = csvfmt.read(out)
    want = fake.synth_trace(30.0, 0)
    assert back == [(t, k, n, tuple(tuple(x) if isinstance(x, list) else x for x in d)) for t, k, n, d in want]
    rc, out, err = run_cli(capsys, "timeline", "--input", str(f), "--tloss", "3")
    assert rc == 2 and "--input" in err


def test_timeline_input_errors(capsys, tmp_path):
    rc, out, err = run_cli(capsys, "timeline", "--input", str(tmp_path / "none.csv"))
    assert rc == 2 and err.count("\n") == 1 and "cannot read" in err
    bad = tmp_path / "bad.csv"
    bad.write_text("tick,kind\n1,nosuchkind\n")
    rc, out, err = run_cli(capsys, "timeline", "--input", str(bad))
    assert rc == 2 and err.count("\n") == 1 and "not a trace CSV" in err


def test_resume_takes_parameters_from_the_manifest(capsys, fake, tmp_path):
    d = str(tmp_path / "s")
    j = tmp_path / "s" / "journal.jsonl"
    rc, _, err = run_cli(capsys, "sweep", "--tloss", "0:30:7.5", "--seeds", "2", "--seed", "5",
                         "--scenario", "fake-hover", "--executor", "serial", "--out", d)
    assert rc == 0, err
    lines = j.read_text().splitlines(keepends=True)
    j.write_text("".join(lines[:3]))  # as if interrupted
    rc, out, err = run_cli(capsys, "sweep", "--out", d, "--resume", "--executor", "serial")
    assert rc == 0, err
    assert "7 runs done, 3 already done" in err and "fake-hover" in out
    rc, out, err = run_cli(capsys, "sweep", "--out", d, "--resume", "--seeds", "3", "--executor", "serial")
    assert rc == 2 and "configuration changed" in err
