"""Long runs (issue 6): a 10-minute simulated descent with the detail trace on, streamed to disk
(``Trace(detail=True, keep=False, sink=TraceSink(path))``), stays within bounded memory, and still gives
the same summary as a run that keeps its records.

Each measurement runs in a fresh subprocess (peak RSS = /proc/self/status VmHWM of that process, so the
test process's own memory does not count).  Scenario: hover-lr-bypassed (auto P66 hover, no touchdown) lengthened to
1, 5 and 10 simulated minutes at TLOSS 20 %.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

SCRIPT = r"""
import json, resource, sys
from executive.trace import Trace


def hwm_kib():
    # VmHWM: this process image's peak RSS. (ru_maxrss is not used: Linux carries it over from the
    # parent across fork + exec, so a large pytest parent would set the floor.)
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss

from executive.tracefile import TraceSink
from tloss import runner
minutes, path, keep = float(sys.argv[1]), sys.argv[2], sys.argv[3] == "keep"
cfg = runner.build_config(scenario="hover-lr-bypassed", tloss=20, duration_s=60 * minutes)
base = hwm_kib()
if keep:
    tr = Trace(detail=True)
    s = runner.run(cfg, tr)
    n = len(tr.records)
else:
    with TraceSink(path, header={"program": cfg["program"], "tloss_model": cfg["tloss"]}) as sink:
        s = runner.run(cfg, Trace(detail=True, keep=False, sink=sink))
    n = sink.count
peak = hwm_kib()
print(json.dumps({"peak_kib": peak, "before_run_kib": base, "records": n, "summary": s}, sort_keys=True))
"""


def measure(tmp_path, minutes, keep=False):
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    path = tmp_path / f"long-{minutes}.jsonl"
    r = subprocess.run([sys.executable, "-c", SCRIPT, str(minutes), str(path), "keep" if keep else "stream"],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    if not keep:
        assert path.exists() and not Path(str(path) + ".part").exists()
    return out


@pytest.mark.slow
def test_streamed_trace_memory_is_bounded(tmp_path):
    m = {mins: measure(tmp_path, mins) for mins in (1, 5, 10)}
    kept = measure(tmp_path, 10, keep=True)
    report = ", ".join(f"{k} min: {v['peak_kib'] / 1024:.1f} MiB peak RSS, {v['records']} records"
                       for k, v in m.items())
    print(f"\nstreamed: {report}; 10 min kept in memory: {kept['peak_kib'] / 1024:.1f} MiB")
    assert m[10]["records"] > 5 * m[1]["records"]
    assert m[10]["summary"]["sim_end_s"] == 600.0
    # bounded: 10 minutes cost no more than 1.5x the 1-minute peak plus 20 MiB
    assert m[10]["peak_kib"] < 1.5 * m[1]["peak_kib"] + 20 * 1024
    # and streaming really saves memory over keeping the records
    assert m[10]["peak_kib"] < kept["peak_kib"]
    # the summary does not depend on whether the records are kept
    assert m[10]["summary"] == kept["summary"]
    from executive.tracefile import load_trace
    assert len(load_trace(tmp_path / "long-10.jsonl")) == m[10]["records"]
