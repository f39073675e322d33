"""Determinism (issue 6, robustness): the same scenario, program, TLOSS and seed give byte-identical JSON
summaries and trace files across separate processes (run with different PYTHONHASHSEEDs, so nothing may
depend on set or dict-of-str iteration order)."""
from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

HEAD = """[scenario]
name = "{name}"
program = "{program}"
duration_s = 40.0
seed = 7
[initial]
h_m = 40.0
vz_mps = -1.0
vh_mps = 0.5
[[crew]]
t_s = 5.0
action = "rod_click"
value = -1
"""
MODELS = {
    "profile": "[tloss]\nprofile = [[0.0, 0.0], [20.0, 35.0], [40.0, 10.0]]\n",
    "bursts": "[tloss]\nbursts = { mct = 300, period_ms = 10.0, phase_ms = 3.0 }\n",
    "sources": "[tloss]\nsources = [{ rate = 20000, start_s = 2.0, stop_s = 30.0 }]\n",
}

CASES = {
    "constant": ["--tloss", "30", "--seed", "5"],
    "constant-restart-burst": ["--scenario", "restart-burst", "--tloss", "20", "--seed", "2"],
    "constant-LUMINARY178": ["--program", "LUMINARY178", "--tloss", "35"],
    "profile": ["--scenario", "profile.toml"],
    "bursts": ["--scenario", "bursts.toml"],
    "sources": ["--scenario", "sources.toml"],
}


def _run(args, cwd, tag, hashseed):
    env = {k: v for k, v in os.environ.items() if k != "TLOSS_DEBUG"}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["PYTHONHASHSEED"] = str(hashseed)
    trace = f"{tag}.jsonl"
    r = subprocess.run([sys.executable, "-m", "tloss.cli", "run", *args, "--json", "--trace", trace],
                       cwd=cwd, capture_output=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr.decode()
    return r.stdout, (Path(cwd) / trace).read_bytes()


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("det")
    for name, model in MODELS.items():
        (d / f"{name}.toml").write_text(HEAD.format(name=name, program="LM131R1") + model)
    jobs = [(name, i) for name in CASES for i in (1, 2)]
    with ThreadPoolExecutor(max_workers=4) as ex:
        res = list(ex.map(lambda j: _run(CASES[j[0]], d, f"{j[0]}-{j[1]}", 11 * j[1] + 1), jobs))
    return dict(zip(jobs, res))


@pytest.mark.parametrize("name", sorted(CASES))
def test_same_bytes_across_processes(outputs, name):
    s1, t1 = outputs[(name, 1)]
    s2, t2 = outputs[(name, 2)]
    assert s1 and t1.count(b"\n") > 1000
    assert s1 == s2, "JSON summaries differ"
    assert t1 == t2, "trace files differ"


def test_the_models_differ(outputs):
    """The cases are really different runs (a determinism test of identical no-ops proves nothing)."""
    summaries = {outputs[(n, 1)][0] for n in CASES}
    assert len(summaries) == len(CASES)
