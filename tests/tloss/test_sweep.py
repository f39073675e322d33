import json
import os

import pyarrow.parquet as pq
import pytest

import fake_runner
from tloss import sweep
from tloss.errors import InputError
from tloss.grid import parse_grid

RUNNER = "fake_runner:run"


def plan(grid="0:60:10", seeds=2, sweep_seed=0, scenario=None):
    spec = sweep.Spec(scenario=scenario, grid=parse_grid(grid), seeds=seeds, sweep_seed=sweep_seed)
    return sweep.make_plan(spec, build_config=fake_runner.build_config)


def journal(d):
    return [json.loads(l) for l in open(os.path.join(d, "journal.jsonl"))]


def test_seeds_derived_stably():
    p = plan()
    seeds = {(r["tloss_percent"], r["replicate"]): r["seed"] for r in p.runs}
    assert seeds[("0", 0)] == seeds[("60", 0)] == sweep.derive_seed(0, 0)  # common random numbers
    assert seeds[("0", 0)] != seeds[("0", 1)]
    assert sweep.derive_seed(0, 0) == 376357994  # sha256-based: the same in every process
    assert plan().config_hash == p.config_hash
    assert plan(sweep_seed=1).config_hash != p.config_hash
    assert len({r["run_id"] for r in p.runs}) == len(p.runs) == 14


def test_serial_sweep_outputs(tmp_path):
    p = plan()
    out = sweep.run_sweep(p, str(tmp_path / "s"), executor="serial", runner=RUNNER)
    d = tmp_path / "s"
    assert out.ran == 14 and out.failed == 0
    m = json.loads((d / "manifest.json").read_text())
    assert m["status"] == "complete" and m["config_hash"] == p.config_hash
    assert [r["seed"] for r in m["runs"]] == [r["seed"] for r in p.runs]
    rows = pq.read_table(d / "results.parquet").to_pylist()
    assert [(r["tloss_percent"], r["replicate"]) for r in rows] == \
        [(float(t), k) for t in range(0, 61, 10) for k in range(2)]
    assert all(r["status"] == "ok" for r in rows)
    csv_lines = (d / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 15
    reg = json.loads((d / "regime.json").read_text())
    assert reg["thresholds"]["first_omission"]["first"] == 10.0
    assert reg["thresholds"]["first_01466"]["first"] == 20.0
    assert reg["thresholds"]["lockout"]["first"] == 40.0
    assert (d / "regime.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in (d / "regime.svg").read_bytes()
    assert not [f for f in os.listdir(d) if f.startswith(".") and f != ".lock"]


def test_existing_dir_needs_resume(tmp_path):
    p = plan(grid="0,10")
    sweep.run_sweep(p, str(tmp_path), executor="serial", runner=RUNNER)
    with pytest.raises(InputError, match="--resume"):
        sweep.run_sweep(p, str(tmp_path), executor="serial", runner=RUNNER)


def test_resume_refuses_changed_config(tmp_path):
    sweep.run_sweep(plan(grid="0,10"), str(tmp_path), executor="serial", runner=RUNNER)
    before = (tmp_path / "manifest.json").read_text()
    with pytest.raises(InputError, match="configuration changed"):
        sweep.run_sweep(plan(grid="0,10,20"), str(tmp_path), executor="serial", resume=True, runner=RUNNER)
    with pytest.raises(InputError, match="configuration changed"):
        sweep.run_sweep(plan(grid="0,10", scenario="fake-hover"), str(tmp_path), executor="serial",
                        resume=True, runner=RUNNER)
    assert (tmp_path / "manifest.json").read_text() == before


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_resume_after_crash_no_redo_no_duplicates(tmp_path):
    p = plan()
    d = tmp_path / "s"
    sweep.run_sweep(p, str(d), executor="serial", runner=RUNNER)
    lines = (d / "journal.jsonl").read_text().splitlines(keepends=True)
    # simulate a crash: 5 complete entries, a torn sixth, no results yet
    (d / "journal.jsonl").write_text("".join(lines[:5]) + lines[5][: len(lines[5]) // 2])
    for f in ("results.parquet", "results.csv", "regime.json"):
        (d / f).unlink()
    done_before = {json.loads(l)["run_id"] for l in lines[:5]}
    out = sweep.run_sweep(p, str(d), executor="serial", resume=True, runner=RUNNER)
    assert out.skipped == 5 and out.ran == 9
    j = journal(d)
    ids = [e["run_id"] for e in j]
    assert len(ids) == len(set(ids)) == 14
    assert set(ids[:5]) == done_before
    rows = pq.read_table(d / "results.parquet").to_pylist()
    assert sorted(r["run_id"] for r in rows) == sorted(r["run_id"] for r in p.runs)
    # resuming a finished sweep runs nothing and changes no result
    data = (d / "results.csv").read_bytes()
    out = sweep.run_sweep(p, str(d), executor="serial", resume=True, runner=RUNNER)
    assert out.ran == 0 and out.skipped == 14 and (d / "results.csv").read_bytes() == data


def test_corrupt_journal_middle_is_refused(tmp_path):
    p = plan(grid="0,10")
    sweep.run_sweep(p, str(tmp_path), executor="serial", runner=RUNNER)
    lines = (tmp_path / "journal.jsonl").read_text().splitlines(keepends=True)
    (tmp_path / "journal.jsonl").write_text("garbage\n" + "".join(lines))
    with pytest.raises(InputError, match="not a journal entry"):
        sweep.run_sweep(p, str(tmp_path), executor="serial", resume=True, runner=RUNNER)


def test_failed_runs_recorded_and_retried(tmp_path, monkeypatch):
    p = plan(grid="0,10", seeds=1)
    rid = p.runs[1]["run_id"]
    p.configs[rid] = dict(p.configs[rid], fail=True)
    out = sweep.run_sweep(p, str(tmp_path), executor="serial", runner=RUNNER)
    assert out.failed == 1
    rows = pq.read_table(tmp_path / "results.parquet").to_pylist()
    bad = next(r for r in rows if r["run_id"] == rid)
    assert bad["status"] == "failed" and "planted failure" in bad["error"] and bad["tloss_percent"] == 10.0
    assert json.loads((tmp_path / "manifest.json").read_text())["status"] == "incomplete"
    p.configs[rid].pop("fail")
    out = sweep.run_sweep(p, str(tmp_path), executor="serial", resume=True, runner=RUNNER)
    assert out.ran == 1 and out.failed == 0
    rows = pq.read_table(tmp_path / "results.parquet").to_pylist()
    assert [r["status"] for r in rows] == ["ok", "ok"]


def test_process_executor_matches_serial(tmp_path):
    p = plan(grid="0:60:5", seeds=1)
    sweep.run_sweep(p, str(tmp_path / "a"), executor="serial", runner=RUNNER)
    sweep.run_sweep(p, str(tmp_path / "b"), executor="process", jobs=2, runner=RUNNER)
    assert (tmp_path / "a" / "results.csv").read_bytes() == (tmp_path / "b" / "results.csv").read_bytes()
    assert (tmp_path / "a" / "regime.json").read_bytes() == (tmp_path / "b" / "regime.json").read_bytes()
    assert (tmp_path / "a" / "regime.svg").read_bytes() == (tmp_path / "b" / "regime.svg").read_bytes()


def test_batch_sizes():
    assert sweep.batch_size(61, 1, "serial") == 1
    assert sweep.batch_size(61, 2, "process") == 4
    assert sweep.batch_size(100000, 2, "dask") == 64
    assert sweep.batch_size(1, 8, "dask") == 1


def test_unwritable_out_dir(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(InputError, match="cannot create"):
        sweep.run_sweep(plan(grid="0"), str(f / "sub"), executor="serial", runner=RUNNER)


@pytest.mark.slow  # distributed retries until its 5 s timeout
def test_unreachable_scheduler_writes_nothing(tmp_path):
    import socket

    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # a port nobody listens on
    d = tmp_path / "s"
    with pytest.raises(InputError, match="cannot reach the Dask scheduler"):
        sweep.run_sweep(plan(grid="0"), str(d), executor="dask", scheduler=f"tcp://127.0.0.1:{port}",
                        runner=RUNNER)
    assert not d.exists()             # not even a folder holding only the lock (issue 12)


def test_model_data_change_changes_the_hash(monkeypatch, tmp_path):
    h0 = plan(grid="0").config_hash
    monkeypatch.setattr(sweep, "fingerprint", lambda kind: "sha256:other-" + kind)
    assert plan(grid="0").config_hash != h0


def test_fingerprints_are_stable_and_cover_data():
    assert sweep.fingerprint("data") == sweep.fingerprint("data") != sweep.fingerprint("code")
    assert sweep.fingerprint("data").startswith("sha256:")


def test_code_change_warns_on_resume(tmp_path, monkeypatch):
    p = plan(grid="0,10")
    sweep.run_sweep(p, str(tmp_path), executor="serial", runner=RUNNER)
    real = sweep.fingerprint
    monkeypatch.setattr(sweep, "fingerprint", lambda kind: "sha256:new" if kind == "code" else real(kind))
    msgs = []
    out = sweep.run_sweep(p, str(tmp_path), executor="serial", resume=True, runner=RUNNER, warn=msgs.append)
    assert out.ran == 0 and len(msgs) == 1 and "code changed" in msgs[0]


def test_no_code_change_warning_where_no_run_was_done(tmp_path, monkeypatch):
    """A directory whose manifest was written but which holds no finished run (an atlas's later cells)
    has nothing that could differ: a resume after a code change runs it without the warning."""
    p = plan(grid="0,10")
    sweep.write_manifest(sweep.prepare(p, str(tmp_path), resume=False))
    real = sweep.fingerprint
    monkeypatch.setattr(sweep, "fingerprint", lambda kind: "sha256:new" if kind == "code" else real(kind))
    msgs = []
    out = sweep.run_sweep(p, str(tmp_path), executor="serial", resume=True, runner=RUNNER, warn=msgs.append)
    assert out.ran == len(p.runs) and msgs == []


def test_two_sweeps_never_share_a_directory(tmp_path):
    fd = sweep._lock(str(tmp_path))
    try:
        with pytest.raises(InputError, match="another tloss sweep"):
            sweep.run_sweep(plan(grid="0"), str(tmp_path), executor="serial", runner=RUNNER)
    finally:
        os.close(fd)
    sweep.run_sweep(plan(grid="0"), str(tmp_path), executor="serial", runner=RUNNER)


def test_nan_in_a_summary_becomes_null(tmp_path):
    out = sweep.run_sweep(plan(grid="0", seeds=1), str(tmp_path), executor="serial", runner="fake_runner:nan_run")
    assert out.failed == 0
    rows = pq.read_table(tmp_path / "results.parquet").to_pylist()
    assert rows[0]["p66.lateness_s.mean"] is None and rows[0]["p66.lateness_s.max"] is not None
