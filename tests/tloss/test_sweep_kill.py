"""A sweep killed with SIGKILL leaves no process behind (issue 12): its process-pool workers (children
of the forkserver, not of the sweep) watch the sweep's pid and end with it, and the fork server and
the resource tracker then end by themselves.  A real ``kill -9`` of a real ``tloss sweep``."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not sys.platform.startswith("linux"),
                                                    reason="reads /proc")]

ROOT = Path(__file__).resolve().parents[2]


def _ppids() -> dict[int, int]:
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            stat = Path(f"/proc/{d}/stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        if fields[0] != "Z":                     # a zombie has ended
            out[int(d)] = int(fields[1])
    return out


def _descendants(pid: int) -> set[int]:
    pp = _ppids()
    found, frontier = set(), {pid}
    while frontier:
        kids = {c for c, p in pp.items() if p in frontier} - found
        found |= kids
        frontier = kids
    return found


def _alive(pids) -> set[int]:
    pp = _ppids()
    return {p for p in pids if p in pp}


def test_kill_9_of_a_sweep_leaves_no_worker(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "TLOSS_DEBUG"}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.Popen([sys.executable, "-m", "tloss.cli", "sweep", "--scenario", "hover-lr-bypassed",
                             "--tloss", "0:60:1", "--jobs", "2", "--out", "sw"], cwd=tmp_path, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    family: set[int] = set()
    try:
        deadline = time.monotonic() + 60
        # the resource tracker, the fork server and two workers (children of the fork server)
        while time.monotonic() < deadline:
            family = _descendants(proc.pid)
            if len(family) >= 4 and (tmp_path / "sw" / "manifest.json").exists():
                break
            time.sleep(0.1)
        assert len(family) >= 4, f"the sweep did not start its workers: {family}"
        assert proc.poll() is None, "the sweep ended before it could be killed"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        deadline = time.monotonic() + 15
        while _alive(family) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = _alive(family)
        assert not left, {p: Path(f"/proc/{p}/cmdline").read_bytes()[:80] for p in left}
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for p in _alive(family):           # only the processes this test started
            try:
                os.kill(p, signal.SIGKILL)
            except OSError:
                pass
