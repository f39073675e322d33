"""Issue 12, a first hour that goes right: the human summary, --set, scenarios --show, `-` as
stdout/stdin, the sweep's refusals before any run, a refused resume naming what changed, cleanup of a
failed sweep, the touchdown criteria from one place."""
from __future__ import annotations

import io
import json
import os

import pytest

import fake_runner
from tloss import cli, results, sweep
from tloss.errors import InputError
from tloss.grid import parse_grid
from tloss.scenario import apply_sets, builtin_names, parse_set, template


def run_cli(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def summary(**over):
    s = {"scenario": "apollo13-p66", "program": "LM131R1", "tloss_percent": 0.0, "tloss_model": {"percent": 0.0},
         "seed": 1, "sim_end_s": 29.673, "p66": {"servicer_passes": 14, "omissions": 0, "throttlings": 27,
                                                 "lateness_s": {"max": 1.01, "mean": 0.9357142857142857}},
         "alarms": [], "restarts": 0, "rodcomp_max_concurrency": 1,
         "touchdown": {"t_s": 27.673, "vz_mps": -1.311267, "vh_mps": 0.085345, "tilt_deg": 0.776535750395},
         "cpu": {"busy": 0.823, "idle": 0.177, "stolen": 0.0}, "throttle": {"max_step_pct": 0.5902947950676669}}
    s.update(over)
    return s


# --- the human summary -------------------------------------------------------------------------------

def test_human_summary_is_rounded():
    text = cli.human_summary(summary(), lateness_test=True)
    assert "29.7 s simulated" in text
    for raw in ("0.9357142857142857", "0.776535750395", "0.5902947950676669", "29.673"):
        assert raw not in text
    assert "mean 0.94 s" in text and "tilt 0.8 deg" in text and "largest throttle step 0.6 %" in text
    assert "P66: 14 passes, 0 omitted, 27 throttlings" in text


def test_no_pass_says_so_and_no_none():
    s = summary(p66={"servicer_passes": 0, "omissions": 0, "throttlings": 0,
                     "lateness_s": {"max": None, "mean": None}})
    text = cli.human_summary(s, lateness_test=True)
    assert "None" not in text and "P66: no pass ran" in text
    # a touchdown without a P66 pass came on the entry thrust: said, not called plainly soft
    assert "(soft)" in text and "P66 never ran: the LM came down on its entry thrust" in text


def test_program_without_lateness_test_has_no_lateness_tests():
    text = cli.human_summary(summary(program="LUMINARY131"), lateness_test=False)
    assert "lateness test" in text and "LUMINARY131 has no lateness test" in text
    assert "lateness tests" not in text and "mean 0.94" not in text


def test_touchdown_words_follow_the_one_set_of_criteria():
    soft = summary(touchdown={"t_s": 10.0, "vz_mps": -2.9, "vh_mps": 0.1, "tilt_deg": 1.0})
    hard = summary(touchdown={"t_s": 10.0, "vz_mps": -1.83, "vh_mps": 1.5, "tilt_deg": 1.0})
    st, ht = cli.human_summary(soft), cli.human_summary(hard)
    assert "vz -2.90 m/s" in st and "(soft)" in st
    assert "vz -1.83 m/s" in ht and "(hard: |vh| over the limit)" in ht
    assert results.touchdown_criteria_text() in st and results.touchdown_criteria_text() in ht
    # the numbers are the constants', in the README too
    crit = results.touchdown_criteria_text()
    assert crit == "soft: |vz| <= 3.05 m/s, |vh| <= 1.22 m/s, tilt <= 12 deg at touchdown; else hard"
    readme = (os.path.join(os.path.dirname(__file__), "..", "..", "README.md"))
    assert crit in open(readme, encoding="utf-8").read()
    assert results.touchdown_exceeded({"vz_mps": -3.1, "vh_mps": 0, "tilt_deg": 13}) == ["|vz|", "tilt"]


def test_no_touchdown_gives_the_end_state():
    s = summary(touchdown=None, end_state={"t_s": 150.0, "h_m": 586.61, "vz_mps": 11.114, "vh_mps": 0.05,
                                           "tilt_deg": 0.0})
    text = cli.human_summary(s)
    assert "touchdown: none before the end of the run; at 150 s the LM was at 586.6 m, vz 11.11 m/s" in text


def test_alarm_codes_are_explained_and_grouped():
    alarms = [{"code": "31201", "t_s": 115.765564}, {"code": "31201", "t_s": 126.9}, {"code": "32000", "t_s": 141.9},
              {"code": "01466", "t_s": 89.734601}]
    text = cli.human_summary(summary(alarms=alarms))
    assert "31201 x2, first at 115.8 s" in text and "32000 at 141.9 s" in text
    assert "31201: 1201 in its BAILOUT form" in text and "32000: BAILOUT 32000" in text
    assert "01466: a lateness omission with CNTTHROT <= 0" in text
    from tloss.results import ALARM_WORDS

    assert all(len(f"{c}: {w}") <= 100 for c, w in ALARM_WORDS.items())
    assert "89.734601" not in text


def test_tloss_model_in_words():
    assert cli.tloss_words({"percent": 25.0}) == "TLOSS 25 %"
    assert cli.tloss_words({"profile": [[0.0, 0.0], [150.0, 60.0]]}) == \
        "TLOSS profile 0 % -> 60 % over 0-150 s (peak 60 %)"
    text = cli.human_summary(summary(tloss_percent=60.0, tloss_model={"profile": [[0.0, 0.0], [150.0, 60.0]]}))
    assert text.startswith("apollo13-p66 / LM131R1, TLOSS profile 0 % -> 60 %")


def test_real_run_json_keeps_precision_and_adds_the_end_state(capsys):
    rc, out, err = run_cli(capsys, "run", "--json", "--set", "scenario.duration_s=6")
    assert rc == 0, err
    s = json.loads(out)
    assert s["touchdown"] is None and set(s["end_state"]) == {"t_s", "h_m", "vz_mps", "vh_mps", "tilt_deg"}
    assert s["end_state"]["t_s"] == pytest.approx(6.0) and 20 < s["end_state"]["h_m"] < 40
    assert len(repr(s["end_state"]["h_m"])) > 8 and len(repr(s["cpu"]["busy"])) > 8      # not rounded
    rc, out, err = run_cli(capsys, "run", "--set", "scenario.duration_s=6")
    assert f"the LM was at {s['end_state']['h_m']:.1f} m" in out


def test_tloss_replacing_a_profile_is_said(capsys):
    rc, out, err = run_cli(capsys, "run", "--scenario", "tloss-ramp", "--tloss", "5", "--set", "scenario.duration_s=3")
    assert rc == 0
    assert "note: --tloss 5 replaces the scenario's own TLOSS model (TLOSS profile 0 % -> 60 %" in err
    assert out.startswith("tloss-ramp / LM131R1, TLOSS 5 %")
    rc, out, err = run_cli(capsys, "run", "--tloss", "5", "--set", "scenario.duration_s=3")
    assert "note" not in err                                   # a constant replaced by a constant: no note


# --- --set ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("text, want", [
    ("initial.h_m=30", ("initial.h_m", 30)), ("options.lrbypass=true", ("options.lrbypass", True)),
    ("tloss.profile=[[0,0],[60,40]]", ("tloss.profile", [[0, 0], [60, 40]])),
    ("p64.config=A", ("p64.config", "A")), ('scenario.name="x y"', ("scenario.name", "x y")),
    ("tloss.bursts={ mct = 8, period_ms = 10.0 }", ("tloss.bursts", {"mct": 8, "period_ms": 10.0})),
])
def test_parse_set(text, want):
    assert parse_set(text) == want


def test_apply_sets_replaces_the_tloss_model_and_leaves_the_raw_alone():
    raw = {"scenario": {"name": "a"}, "tloss": {"percent": 0.0}}
    out = apply_sets(raw, [("tloss.profile", [[0, 0], [30, 20]]), ("initial.h_m", 12.0)])
    assert out["tloss"] == {"profile": [[0, 0], [30, 20]]} and out["initial"] == {"h_m": 12.0}
    assert raw == {"scenario": {"name": "a"}, "tloss": {"percent": 0.0}}
    with pytest.raises(InputError, match="not a table"):
        apply_sets({"scenario": "x"}, [("scenario.name", "y")])


def test_set_goes_through_validation_like_a_file():
    from tloss import runner

    cfg = runner.build_config("hover-lr-bypassed", sets=[["initial.h_m", 20], ["padload.TAUHZ", 5.0]])
    assert cfg["initial"]["h_m"] == 20.0 and cfg["padload"]["TAUHZ"] == 5.0
    with pytest.raises(InputError, match="unknown padload name"):
        runner.build_config(sets=[["padload.NOPE", 1]])
    with pytest.raises(InputError, match="initial.mass_kg"):
        runner.build_config(sets=[["initial.mass_kg", 10]])


def test_add_set_option_is_on_every_scenario_command():
    for cmd in ("run", "sweep", "timeline"):
        args = cli.build_parser().parse_args([cmd, "--set", "initial.h_m=30", "--set", "seed=3"
                                              if False else "scenario.seed=3"])
        assert args.sets == [("initial.h_m", 30), ("scenario.seed", 3)]


def test_sweep_keeps_its_sets_for_resume(capsys, fake, tmp_path):
    d = str(tmp_path / "s")
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0,10", "--executor", "serial", "--out", d,
                           "--set", "initial.h_m=30")
    assert rc == 0, err
    m = json.loads((tmp_path / "s" / "manifest.json").read_text())
    assert m["sweep"]["sets"] == [["initial.h_m", 30]]
    rc, out, err = run_cli(capsys, "sweep", "--out", d, "--resume", "--executor", "serial")
    assert rc == 0, err                                       # the sets come back from the manifest


# --- scenarios --show ----------------------------------------------------------------------------

@pytest.mark.parametrize("name", builtin_names())
def test_show_is_a_template_that_gives_the_same_config(tmp_path, name):
    from tloss import runner

    text = template(name)
    assert text.startswith("#") and "# seed" not in text.split("[scenario]")[0]
    f = tmp_path / "t.toml"
    f.write_text(text)
    a, b = runner.build_config(str(f)), runner.build_config(name)
    a.pop("scenario"), b.pop("scenario")
    assert a == b
    # every key of every table is there, set or commented out with its meaning
    for key in ("duration_s", "h_m", "lrbypass", "percent", "profile", "bursts", "config", "tgo_guess_s"):
        assert f"{key} = " in text


def test_show_cli(capsys):
    rc, out, err = run_cli(capsys, "scenarios", "--show", "hover-lr-bypassed")
    assert rc == 0 and "lrbypass = true" in out and "[[crew]]" in out
    rc, out, err = run_cli(capsys, "scenarios", "--show", "nope")
    assert rc == 2 and "unknown scenario" in err


# --- '-' is stdout (and stdin for inputs) --------------------------------------------------------

def test_run_trace_dash_is_stdout_and_check_dash_reads_stdin(capsys, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    rc, out, err = run_cli(capsys, "run", "--tloss", "10", "--set", "scenario.duration_s=4", "--trace", "-")
    assert rc == 0 and not (tmp_path / "-").exists()
    assert json.loads(out.splitlines()[0])["lgc_tloss_trace"] == 1 and "end" in out.splitlines()[-1]
    assert err.startswith("apollo13-p66 / LM131R1, TLOSS 10 %")     # the summary moved to stderr
    monkeypatch.setattr("sys.stdin", io.StringIO(out))
    rc, out2, err2 = run_cli(capsys, "check", "-")
    assert rc == 0 and out2 == "stdin: all invariants hold\n", err2
    monkeypatch.setattr("sys.stdin", io.StringIO(out))
    rc, out3, err3 = run_cli(capsys, "timeline", "--input", "-", "--from", "1", "--to", "2")
    assert rc == 0 and "P66" in out3, err3


def test_timeline_format_from_known_extensions_only():
    assert cli.timeline_format(None, None) == "text" and cli.timeline_format(None, "-") == "text"
    assert cli.timeline_format(None, "x.HTML") == "html" and cli.timeline_format("text", "x.png") == "text"
    for bad in ("out.png", "out", "out.jsonl"):
        with pytest.raises(InputError, match="cannot tell the format"):
            cli.timeline_format(None, bad)


# --- the sweep -----------------------------------------------------------------------------------

def test_sweep_refuses_an_unwritable_plot_before_running(capsys, fake, tmp_path, monkeypatch):
    ran = []
    monkeypatch.setattr(sweep, "run_sweep", lambda *a, **k: ran.append(1))
    rc, out, err = run_cli(capsys, "sweep", "--tloss", "0:60:1", "--out", str(tmp_path / "s"),
                           "--plot", "/nonexistent/x.png")
    assert rc == 2 and "no directory" in err and ran == [] and not (tmp_path / "s").exists()


def test_resume_of_nothing_is_refused(capsys, fake, tmp_path):
    rc, out, err = run_cli(capsys, "sweep", "--out", str(tmp_path / "nosuch"), "--resume")
    assert rc == 2 and "no sweep to finish" in err and not (tmp_path / "nosuch").exists()


def test_refused_resume_names_the_changed_keys(tmp_path):
    p = sweep.make_plan(sweep.Spec(grid=parse_grid("0,10"), seeds=1), build_config=fake_runner.build_config)
    sweep.run_sweep(p, str(tmp_path), executor="serial", runner="fake_runner:run")
    q = sweep.make_plan(sweep.Spec(grid=parse_grid("0,20"), seeds=2, program="LUMINARY131"),
                        build_config=fake_runner.build_config)
    with pytest.raises(InputError) as e:
        sweep.run_sweep(q, str(tmp_path), executor="serial", runner="fake_runner:run", resume=True)
    assert "changed: program (the scenario's) -> LUMINARY131, seeds 1 -> 2, tloss_grid 0,10 -> 0,20" in str(e.value)
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert sweep.config_changes(m, p) == "changed: the runs' configurations (the scenario file, or data it names)"


def test_a_sweep_that_fails_before_writing_leaves_no_folder(tmp_path, monkeypatch):
    def no_scheduler(self):
        raise InputError("cannot reach the Dask scheduler at tcp://nowhere:1")

    monkeypatch.setattr(sweep.Engine, "__enter__", no_scheduler)
    p = sweep.make_plan(sweep.Spec(grid=parse_grid("0"), seeds=1), build_config=fake_runner.build_config)
    with pytest.raises(InputError):
        sweep.run_sweep(p, str(tmp_path / "dk"), executor="dask", runner="fake_runner:run")
    assert not (tmp_path / "dk").exists()
    (tmp_path / "mine").mkdir()                 # a folder the user made stays (without our lock)
    with pytest.raises(InputError):
        sweep.run_sweep(p, str(tmp_path / "mine"), executor="dask", runner="fake_runner:run")
    assert (tmp_path / "mine").is_dir() and os.listdir(tmp_path / "mine") == []


def test_sweep_says_its_constants_replace_a_profile(capsys, tmp_path):
    rc, out, err = run_cli(capsys, "sweep", "--scenario", "tloss-ramp", "--tloss", "0,10", "--executor", "serial",
                           "--set", "scenario.duration_s=2", "--out", str(tmp_path / "s"))
    assert rc == 0, err
    assert "note: every run of the sweep has a constant TLOSS from --tloss, in place of the scenario's own " \
           "TLOSS model (TLOSS profile 0 % -> 60 %" in err
    rc, out, err = run_cli(capsys, "timeline", "--scenario", "tloss-ramp", "--tloss", "10",
                           "--set", "scenario.duration_s=2", "--from", "0.5", "--to", "1")
    assert rc == 0 and "note: --tloss 10 replaces the scenario's own TLOSS model" in err


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_timeline_title_names_a_profile_by_its_points_not_only_its_peak(tmp_path):
    """tloss-ramp's TLOSS climbs from 0 to 60 % over 150 s: at 40 s the title must not say 'TLOSS 60 %'
    as if it were constant."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "tloss.cli", "timeline", "--scenario", "tloss-ramp",
                          "--from", "40", "--to", "41", "--format", "text"],
                         capture_output=True, text=True, cwd=tmp_path, check=True).stdout
    title = out.splitlines()[0]
    assert title == "tloss-ramp / LM131R1, TLOSS profile 0 % -> 60 % over 0-150 s (peak 60 %)"
    html = tmp_path / "t.html"
    subprocess.run([sys.executable, "-m", "tloss.cli", "timeline", "--scenario", "tloss-ramp",
                    "--from", "40", "--to", "41", "-o", str(html)], capture_output=True, text=True,
                   cwd=tmp_path, check=True)
    assert "TLOSS profile 0 % -&gt; 60 %" in html.read_text() or "TLOSS profile 0 % -> 60 %" in html.read_text()
