import pytest
import json
import os
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq

import fake_runner
from tloss import sweep
from tloss.grid import parse_grid

HERE = os.path.dirname(__file__)
SCRIPT = """
import sys
sys.path.insert(0, {here!r})
import fake_runner
from tloss import sweep
from tloss.grid import parse_grid
p = sweep.make_plan(sweep.Spec(grid=parse_grid("0:60:1")), build_config=fake_runner.build_config)
sweep.run_sweep(p, {out!r}, executor={ex!r}, jobs=2, batch=1, runner="fake_runner:slow_run")
"""


def _kill_midway(tmp_path, ex):
    out = str(tmp_path / "s")
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT.format(here=HERE, out=out, ex=ex)],
                            start_new_session=True)
    j = os.path.join(out, "journal.jsonl")
    deadline = time.time() + 60
    while time.time() < deadline:
        if os.path.exists(j) and open(j).read().count("\n") >= 5:
            break
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return out


def _check_resume(out):
    n_before = open(os.path.join(out, "journal.jsonl")).read().count("\n")
    assert 5 <= n_before < 61
    assert not os.path.exists(os.path.join(out, "results.parquet"))  # nothing looks complete
    assert json.load(open(os.path.join(out, "manifest.json")))["status"] == "running"
    p = sweep.make_plan(sweep.Spec(grid=parse_grid("0:60:1")), build_config=fake_runner.build_config)
    res = sweep.run_sweep(p, out, executor="serial", resume=True, runner="fake_runner:run")
    assert res.skipped + res.ran == 61 and res.ran <= 61 - 5
    ids = [json.loads(l)["run_id"] for l in open(os.path.join(out, "journal.jsonl"))]
    assert len(ids) == len(set(ids)) == 61
    rows = pq.read_table(os.path.join(out, "results.parquet")).to_pylist()
    assert sorted(r["run_id"] for r in rows) == sorted(r["run_id"] for r in p.runs)
    assert json.load(open(os.path.join(out, "manifest.json")))["status"] == "complete"


def test_sigkill_serial_then_resume(tmp_path):
    _check_resume(_kill_midway(tmp_path, "serial"))


def test_sigkill_process_pool_then_resume(tmp_path):
    _check_resume(_kill_midway(tmp_path, "process"))


CLI_SCRIPT = """
import sys
sys.path.insert(0, {here!r})
import fake_runner
import tloss.runner as r
for n in ("build_config", "scenarios", "programs"):
    setattr(r, n, getattr(fake_runner, n))
r.run = fake_runner.slow_run
from tloss import cli
sys.exit(cli.main(["sweep", "--tloss", "0:60:1", "--executor", "serial", "--out", {out!r}]))
"""


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_ctrl_c_exits_130_and_resumes(tmp_path):
    out = str(tmp_path / "s")
    proc = subprocess.Popen([sys.executable, "-c", CLI_SCRIPT.format(here=HERE, out=out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    j = os.path.join(out, "journal.jsonl")
    deadline = time.time() + 60
    while time.time() < deadline and not (os.path.exists(j) and open(j).read().count("\n") >= 5):
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert stdout == "" and "Traceback" not in stderr and "--resume" in stderr
    _check_resume(out)
