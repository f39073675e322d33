"""The benchmark descent's parts by process CPU time (issue 14): bench.py's ``shares`` wrappers, timed with
``time.process_time`` instead of the wall clock, which swings by +-30 % on a shared machine.

Run: ``.venv/bin/python benchmarks/parts_cpu.py [--runs N]``.  Each run is one descent with the wrappers
around ``guidance.dap.dap_pass`` (the DAP's pass) and ``guidance.plant.lm.LM.advance`` (the plant, outermost
calls only), whose fractions of that run's CPU are applied to one more descent without wrappers; the rest is
the Executive, the interrupt, job and task code and SimPy.  Prints one JSON object: the medians over the runs
of each part in bare-callback-event equivalents per simulated second (bench.py's unit, the bare event's CPU
time measured in the same process).  For A/B runs alternate it between two worktrees.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import bench  # noqa: E402
from tloss import runner  # noqa: E402


def parts(cfg) -> dict:
    """CPU seconds of one descent, split into dap, plant and rest (see the module doc)."""
    clock = time.process_time
    dap_s, plant_s, wrapped = bench.timed_parts(cfg, clock)
    dap, plant = dap_s / wrapped, plant_s / wrapped
    c = clock()
    s = runner.run(cfg)
    whole = clock() - c
    return {"whole": whole, "dap": dap * whole, "plant": plant * whole, "rest": (1.0 - dap - plant) * whole,
            "sim_s": s["sim_end_s"]}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args(argv)
    cfg = bench.descent_config()
    runner.run(cfg)                                           # warm caches (tables, imports)
    _, n = bench.best(bench.bare_callbacks, 3, "cb")
    cb = bench.CPU["cb"] / n
    rs = [parts(cfg) for _ in range(a.runs)]
    sim_s = rs[0]["sim_s"]
    out = {k: statistics.median(r[k] for r in rs) / sim_s / cb for k in ("whole", "dap", "plant", "rest")}
    print(json.dumps({"bare_callback_event_cpu_us": cb * 1e6, "runs": a.runs,
                      "bare_equiv_per_sim_s": out}, indent=1))


if __name__ == "__main__":
    main()
