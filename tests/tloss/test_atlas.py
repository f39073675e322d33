"""`tloss study atlas` (tloss/atlas.py, issue 14): planning (revisions, scenarios that exist or not),
small atlases with the stand-in runner and the real one, resume, bad input; on a real `dask scheduler`
with `dask worker` processes started here, one of which is killed in the middle of the study."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from decimal import Decimal
from pathlib import Path

import pytest

from tloss import atlas, regime, sweep
from tloss.cli import main
from tloss.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
FAKE = "fake_runner:run"


def _spec(**kw):
    base = dict(max_tloss=Decimal("40"), step=Decimal("20"), phases=2)
    base.update(kw)
    return atlas.AtlasSpec(**base)


def test_plan_covers_every_revision_and_skips_default_scenarios_not_in_the_tree():
    notes = []
    p = atlas.plan_atlas(atlas.AtlasSpec(max_tloss=Decimal("0.25"), step=Decimal("0.25"), phases=1),
                         note=notes.append)
    import revisions

    have = [s for s in atlas.DEFAULT_SCENARIOS if (ROOT / "tloss" / "scenarios" / f"{s}.toml").exists()]
    missing = [s for s in atlas.DEFAULT_SCENARIOS if s not in have]
    assert sorted({c.revision for c in p.cells}) == sorted(revisions.names())
    assert [c.scenario for c in p.cells[:len(have)]] == have
    assert p.skipped == missing and p.runs == len(revisions.names()) * len(have) * 2
    assert bool(notes) == bool(missing) and all(s in notes[0] for s in missing)


def test_plan_refuses_unknown_names():
    with pytest.raises(InputError, match="no scenario 'hover-lr-on-not-here'"):
        atlas.plan_atlas(_spec(scenarios=["hover-lr-on-not-here"], revisions=["LM131R1"]))
    with pytest.raises(InputError, match="unknown revision 'LM999'"):
        atlas.plan_atlas(_spec(revisions=["LM999"], scenarios=["hover-lr-bypassed"]))
    with pytest.raises(InputError, match="none of the default scenarios"):
        atlas.plan_atlas(_spec(), runner=FAKE)          # the stand-in has none of them


def test_plan_with_the_stand_in_runner():
    p = atlas.plan_atlas(_spec(scenarios=["fake-p66", "fake-hover"]), runner=FAKE)
    assert [(c.revision, c.scenario, c.dir) for c in p.cells] == [
        ("LM131R1", "fake-p66", os.path.join("LM131R1", "fake-p66")),
        ("LM131R1", "fake-hover", os.path.join("LM131R1", "fake-hover")),
        ("LUMINARY131", "fake-p66", os.path.join("LUMINARY131", "fake-p66")),
        ("LUMINARY131", "fake-hover", os.path.join("LUMINARY131", "fake-hover"))]
    assert p.runs == 4 * 3 * 2
    assert p.config_hash != atlas.plan_atlas(_spec(scenarios=["fake-p66", "fake-hover"], phases=4),
                                             runner=FAKE).config_hash


@pytest.mark.parametrize("argv", [
    ["study"], ["study", "atlas", "--scenarios", "nope", "--revisions", "LM131R1"],
    ["study", "atlas", "--step", "0"], ["study", "atlas", "--max-tloss", "100"],
    ["study", "atlas", "--phases", "0"], ["study", "atlas", "--revisions", ","],
    ["study", "atlas", "--resume"], ["study", "atlas", "--scheduler", "tcp://x:1", "--executor", "serial"],
    ["study", "atlas", "--out", "-"]])
def test_bad_input_is_one_line_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("tloss: error:")


@pytest.mark.slow
def test_small_atlas_with_the_stand_in_runner(tmp_path, capsys):
    """2 revisions x 2 scenarios x TLOSS 0, 20, 40 x 2 phases = 24 runs.  The stand-in's planted regime
    (first omission at 10 %, 01466 at 20 %, lock-out from 40 %) gives, on this grid, omission 20/20,
    01466 20/20, restart never, lock-out 40/40 in every cell."""
    out = str(tmp_path / "a")
    argv = ["study", "atlas", "--revisions", "LM131R1,LUMINARY131", "--scenarios", "fake-p66,fake-hover",
            "--max-tloss", "40", "--step", "20", "--phases", "2", "--executor", "serial", "--out", out,
            "--runner", FAKE]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "LUMINARY131  fake-hover       6      0          20/20          20/20            -/-          40/40" in text
    assert "  LUMINARY131  fake-hover  01466 20/20" in text        # first alarms: 01466 only (31202 from 50 %)
    summary = json.load(open(os.path.join(out, "summary.json")))
    assert len(summary) == 4
    assert all(s["first_alarms"] == {"01466": {"any": 20.0, "all": 20.0}} for s in summary)
    assert all(s["pooled"] == {"omission": {"any": 20.0, "all": 20.0}, "01466": {"any": 20.0, "all": 20.0},
                               "restart": {"any": None, "all": None}, "lockout": {"any": 40.0, "all": 40.0}}
               for s in summary)
    for f in ("atlas.json", "atlas.parquet", "summary.txt", "atlas.png", "atlas.svg"):
        assert os.path.exists(os.path.join(out, f)), f
    for f in ("results.parquet", "regime.txt", "regime.json", "regime.png", "manifest.json", "journal.jsonl"):
        assert os.path.exists(os.path.join(out, "LUMINARY131", "fake-p66", f)), f
    import pyarrow.parquet as pq

    t = pq.read_table(os.path.join(out, "atlas.parquet")).to_pylist()
    assert len(t) == 24 and len({r["run_id"] for r in t}) == 24
    assert sorted({r["onset_s"] for r in t}) == [2.0, 3.0]
    # resume: nothing left to run; other parameters are refused, naming what changed
    assert main(["study", "atlas", "--out", out, "--resume", "--executor", "serial", "--runner", FAKE]) == 0
    assert "0 runs done, 24 already done" in capsys.readouterr().err
    assert main(argv + ["--resume"]) == 0                   # the same parameters given again
    capsys.readouterr()
    assert main(["study", "atlas", "--out", out, "--resume", "--phases", "3", "--executor", "serial",
                 "--runner", FAKE]) == 2
    assert "phases 2 -> 3" in capsys.readouterr().err
    assert main(argv) == 2                                  # not without --resume
    assert "already holds an atlas" in capsys.readouterr().err


def test_cell_order_shortest_expected_remaining_time_first():
    """Four cells: A (own runs 2 s each, 3 left: 6 s), B (none done, its scenario's runs elsewhere 0.5 s, 4
    left: 2 s), C (complete: not submitted), D (a scenario never run: no estimate, last).  A fresh atlas
    (no journal at all) keeps the plan's order."""
    from types import SimpleNamespace as NS

    def prep(walls, todo):
        return NS(entries=[{"status": "ok", "wall_s": w} for w in walls], todo=[{"run_id": str(k)} for k in range(todo)])

    cells = [NS(scenario="s1"), NS(scenario="s2"), NS(scenario="s2"), NS(scenario="s3")]
    plan = NS(cells=cells)
    preps = [prep([2.0, 2.0], 3), prep([], 4), prep([0.5, 0.5, 0.5], 0), prep([], 5)]
    assert atlas.cell_order(plan, preps) == [1, 0, 3]
    fresh = [prep([], 3), prep([], 4), prep([], 2), prep([], 5)]
    assert atlas.cell_order(plan, fresh) == [0, 1, 2, 3]


def test_first_alarms_by_hand():
    """Level 10: one run of two raises 31210; level 12: both raise 31210, one also 01466; level 14: one
    01466; a failed run's alarms do not count."""
    rows = [{"status": "ok", "tloss_percent": "10", "alarms": "31210"},
            {"status": "ok", "tloss_percent": "10", "alarms": ""},
            {"status": "failed", "tloss_percent": "10", "alarms": "32000"},
            {"status": "ok", "tloss_percent": "12", "alarms": "31210 01466 01466"},
            {"status": "ok", "tloss_percent": "12", "alarms": "31210"},
            {"status": "ok", "tloss_percent": "14", "alarms": "01466"},
            {"status": "ok", "tloss_percent": "14", "alarms": None}]
    assert regime.first_alarms(rows) == {"31210": {"any": 10.0, "all": 12.0}, "01466": {"any": 12.0, "all": None}}
    assert list(regime.first_alarms(rows)) == ["31210", "01466"]          # by the level they begin at
    assert regime.first_alarms([]) == {}


def test_a_cell_is_tabulated_as_soon_as_its_runs_are_in(tmp_path, monkeypatch, capsys):
    """One scenario, two revisions, run serially: every LUMINARY131 run checks that LM131R1's cell already
    has its regime table and results and that summary.txt is the partial summary of that cell alone;
    at the end summary.txt is the whole atlas's (no PARTIAL line)."""
    out = tmp_path / "a"
    monkeypatch.setenv("FAKE_ATLAS_OUT", str(out))
    argv = ["study", "atlas", "--revisions", "LM131R1,LUMINARY131", "--scenarios", "fake-p66", "--max-tloss", "40",
            "--step", "20", "--phases", "2", "--executor", "serial", "--out", str(out),
            "--runner", "fake_runner:first_cell_tabulated_run"]
    assert main(argv) == 0, capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert [(s["revision"], s["ok"], s["failed"]) for s in summary] == [("LM131R1", 6, 0), ("LUMINARY131", 6, 0)]
    assert not (out / "summary.txt").read_text().startswith("PARTIAL")


def test_an_interrupted_atlas_keeps_the_tables_of_its_complete_cells(tmp_path, monkeypatch, capsys):
    """KeyboardInterrupt at the first LUMINARY131 run: LM131R1's cell has its tables, summary.txt says
    PARTIAL (1 of 2 cells), there is no summary.json; --resume finishes the atlas."""
    import fake_runner

    out = tmp_path / "a"

    def interrupting(config, trace=None):
        if config["program"] == "LUMINARY131":
            raise KeyboardInterrupt
        return fake_runner.run(config, trace)

    monkeypatch.setattr(fake_runner, "interrupting_run", interrupting, raising=False)
    argv = ["study", "atlas", "--revisions", "LM131R1,LUMINARY131", "--scenarios", "fake-p66", "--max-tloss", "40",
            "--step", "20", "--phases", "2", "--executor", "serial", "--out", str(out)]
    assert main(argv + ["--runner", "fake_runner:interrupting_run"]) == 130
    assert "the complete cells' thresholds: " in capsys.readouterr().err
    assert (out / "LM131R1" / "fake-p66" / "regime.txt").exists()
    assert not (out / "LUMINARY131" / "fake-p66" / "regime.txt").exists()
    text = (out / "summary.txt").read_text()
    assert text.startswith("PARTIAL: 1 of 2 cells complete") and "LM131R1" in text
    assert not (out / "summary.json").exists()
    assert main(argv + ["--resume", "--runner", FAKE]) == 0
    assert not (out / "summary.txt").read_text().startswith("PARTIAL")
    assert len(json.loads((out / "summary.json").read_text())) == 2


@pytest.mark.slow
def test_sigterm_stops_an_atlas_as_ctrl_c_does_and_resume_finishes_it(tmp_path):
    """`kill -TERM` of a running atlas (its own local Dask cluster): exit 130 with the interrupt message
    naming --resume, no worker process left, the journals whole; --resume runs the rest, every run once."""
    out = tmp_path / "a"
    args = ["study", "atlas", "--revisions", "LM131R1,LUMINARY131", "--scenarios", "fake-p66,fake-hover",
            "--max-tloss", "50", "--step", "5", "--phases", "4", "--batch", "4", "--jobs", "1", "--out", str(out)]
    proc = subprocess.Popen([sys.executable, "-m", "tloss.cli", *args, "--runner", "fake_runner:slow_run"],
                            env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    journals = [out / r / s / "journal.jsonl" for r in ("LM131R1", "LUMINARY131") for s in ("fake-p66", "fake-hover")]
    deadline = time.monotonic() + 120
    while sum(j.read_text().count("\n") for j in journals if j.exists()) < 8:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the study did not start"
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "interrupted after" in stderr and "--resume" in stderr
    deadline = time.monotonic() + 20
    while True:                                              # its workers end with it (a few seconds)
        left = subprocess.run(["pgrep", "-a", "-s", str(proc.pid)], capture_output=True, text=True).stdout
        if not left or time.monotonic() > deadline:
            break
        time.sleep(0.2)
    assert left == "", f"processes of the stopped study still running: {left}"
    done = [json.loads(x)["run_id"] for j in journals if j.exists() for x in j.read_text().splitlines()]
    assert 8 <= len(done) < 176 and len(set(done)) == len(done)
    r = subprocess.run([sys.executable, "-m", "tloss.cli", *args, "--resume", "--runner", FAKE], env=_env(),
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    ok = [json.loads(x)["run_id"] for j in journals for x in j.read_text().splitlines()
          if json.loads(x)["status"] == "ok"]
    assert len(ok) == len(set(ok)) == 176


# --- a real `dask scheduler` and `dask worker` processes ----------------------------------------

def _env():
    env = {k: v for k, v in os.environ.items() if k != "TLOSS_DEBUG"}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(HERE), env.get("PYTHONPATH", "")])
    return env


def _dask_bin() -> str:
    return str(Path(sys.executable).with_name("dask"))


def _start_cluster(tmp_path, worker_ttl: str | None = None):
    """A `dask scheduler` and two `dask worker` processes (no nanny: a killed worker stays dead); with
    `worker_ttl`, the scheduler's (DASK_DISTRIBUTED__SCHEDULER__WORKER_TTL)."""
    sfile = tmp_path / "scheduler.json"
    logs = open(tmp_path / "dask.log", "wb")
    senv = _env()
    if worker_ttl:
        senv["DASK_DISTRIBUTED__SCHEDULER__WORKER_TTL"] = worker_ttl
    procs = [subprocess.Popen([_dask_bin(), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sfile)], env=senv, stdout=logs, stderr=logs)]
    try:
        deadline = time.monotonic() + 60
        while not sfile.exists() or not sfile.read_text().strip():
            assert time.monotonic() < deadline, "the dask scheduler did not start"
            time.sleep(0.2)
        address = json.loads(sfile.read_text())["address"]
        workers = [subprocess.Popen([_dask_bin(), "worker", address, "--nthreads", "1", "--no-nanny",
                                     "--no-dashboard", "--name", f"w{i}"], env=_env(), stdout=logs, stderr=logs)
                   for i in range(2)]
        procs += workers
        from distributed import Client

        with Client(address, timeout="20s") as c:
            c.wait_for_workers(2, timeout=60)
        yield address, workers
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                try:
                    os.kill(p.pid, signal.SIGCONT)        # a frozen worker must take the SIGTERM
                except ProcessLookupError:
                    pass
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        logs.close()


@pytest.fixture
def dask_cluster(tmp_path):
    yield from _start_cluster(tmp_path)


@pytest.fixture
def dask_cluster_short_ttl(tmp_path):
    yield from _start_cluster(tmp_path, worker_ttl="3s")


def _atlas_cmd(out, address, runner, *extra):
    return [sys.executable, "-m", "tloss.cli", "study", "atlas", "--scheduler", address, "--out", str(out),
            "--runner", runner, *extra]


@pytest.mark.slow
def test_atlas_on_a_real_dask_scheduler_matches_the_serial_one(dask_cluster, tmp_path):
    """The real runner (LM131R1 and LUMINARY131, a 4-s hover, TLOSS 0 / 30 at 2 phases): the Dask
    atlas's tables are byte-identical to the serial atlas's."""
    address, _ = dask_cluster
    common = ["--revisions", "LM131R1,LUMINARY131", "--scenarios", "hover-lr-bypassed", "--max-tloss", "30",
              "--step", "30", "--phases", "2", "--set", "scenario.duration_s=4"]
    r = subprocess.run(_atlas_cmd(tmp_path / "d", address, "tloss.runner:run", *common), env=_env(),
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    s = subprocess.run([sys.executable, "-m", "tloss.cli", "study", "atlas", "--executor", "serial", "--out",
                        str(tmp_path / "s"), *common], env=_env(), capture_output=True, text=True, timeout=600)
    assert s.returncode == 0, s.stderr
    assert "8 runs done" in r.stderr
    for cell in ("LM131R1", "LUMINARY131"):
        a = (tmp_path / "d" / cell / "hover-lr-bypassed" / "results.csv").read_bytes()
        b = (tmp_path / "s" / cell / "hover-lr-bypassed" / "results.csv").read_bytes()
        assert a == b and a.count(b"\n") == 5
    assert json.loads((tmp_path / "d" / "summary.json").read_text()) == \
        json.loads((tmp_path / "s" / "summary.json").read_text())


def _stop_a_worker_in_the_middle(address, workers, tmp_path, sig):
    """Send `sig` to one of the two workers once the journals hold some entries; the study must finish
    on the other with every planned run in the results exactly once and ok, and one ok journal entry
    per run."""
    out = tmp_path / "a"
    args = ["--revisions", "LM131R1,LUMINARY131", "--scenarios", "fake-p66,fake-hover", "--max-tloss", "50",
            "--step", "5", "--phases", "4", "--batch", "4"]            # 2 x 2 x 11 x 4 = 176 runs, 30 ms each
    proc = subprocess.Popen(_atlas_cmd(out, address, "fake_runner:slow_run", *args), env=_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    journals = [out / r / s / "journal.jsonl" for r in ("LM131R1", "LUMINARY131") for s in ("fake-p66", "fake-hover")]

    def entries():
        return sum(j.read_text().count("\n") for j in journals if j.exists())

    deadline = time.monotonic() + 120
    while entries() < 20:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the study did not start"
        time.sleep(0.05)
    os.kill(workers[0].pid, sig)
    stopped_at = entries()
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    assert stopped_at < 176
    import pyarrow.parquet as pq

    rows = pq.read_table(out / "atlas.parquet").to_pylist()
    plan = atlas.plan_atlas(atlas.AtlasSpec(revisions=["LM131R1", "LUMINARY131"], scenarios=["fake-p66", "fake-hover"],
                                            max_tloss=Decimal(50), step=Decimal(5), phases=4), runner=FAKE)
    planned = sorted(r["run_id"] for c in plan.cells for r in c.plan.runs)
    assert sorted(r["run_id"] for r in rows) == planned                  # none lost, none twice
    assert all(r["status"] == "ok" for r in rows)
    ok = [json.loads(x)["run_id"] for j in journals for x in j.read_text().splitlines()
          if json.loads(x)["status"] == "ok"]
    assert sorted(ok) == planned
    assert json.loads((out / "atlas.json").read_text())["status"] == "complete"


@pytest.mark.slow
def test_a_worker_killed_in_the_middle_loses_no_run_and_duplicates_none(dask_cluster, tmp_path):
    """kill -9 of one of the two workers in the middle of the study."""
    address, workers = dask_cluster
    _stop_a_worker_in_the_middle(address, workers, tmp_path, signal.SIGKILL)


@pytest.mark.slow
def test_a_frozen_worker_loses_no_run_and_duplicates_none(dask_cluster_short_ttl, tmp_path):
    """SIGSTOP of one of the two workers (frozen: its connection open, no heartbeat, its batch never
    finishing): the scheduler drops it after its worker TTL (3 s here; the local cluster's is 60 s,
    tloss.sweep.LOCAL_CLUSTER_CONFIG) and its batch runs on the other worker, every run exactly once."""
    address, workers = dask_cluster_short_ttl
    _stop_a_worker_in_the_middle(address, workers, tmp_path, signal.SIGSTOP)


def _worker_settings():
    import dask
    return (dask.config.get("distributed.worker.profile.enabled"), dask.config.get("distributed.admin.tick.interval"))


@pytest.mark.slow
def test_the_local_cluster_runs_with_its_own_settings():
    """The local cluster's scheduler drops a worker silent for 60 s (Dask's default is 5 minutes) and its
    worker runs without the statistical profiler: the settings reach the processes, not only this one."""
    with sweep.Engine("dask", 1) as e:
        assert e._cluster.scheduler.worker_ttl == 60
        assert list(e._client.run(_worker_settings).values()) == [(False, "1s")]
