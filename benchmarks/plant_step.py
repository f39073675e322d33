"""Accuracy of the rigid body's RK4 step (issue 14): the same machine runs with two MAX_STEP values.

Run: ``.venv/bin/python benchmarks/plant_step.py [--old 0.01] [--new 0.1] [--json]``.

For each case (the benchmark descent of bench.py, hover-disturbed, the three memo143 cases) both runs are
made with the rigid body's MAX_STEP (guidance/plant/data/rigidbody.toml) set to ``--old`` and ``--new``.
Every CDU read of the rigid-body plant (``LM.cdus``: the DAP's T5 sample and the jobs' reads) records the
plant time, the exact gimbal angles and the body rates; reads at the same plant time are paired, and the
largest differences are reported: gimbal angles (rad), rates (rad/s) and CDU counts (the integer the DAP
sees).  Also compared: the detail traces record by record (the kinds of the records that differ) and the
touchdown record's floats, or for memo143 the period and growth per cycle.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from executive.trace import Trace  # noqa: E402
from guidance.plant import jets as plant_data  # noqa: E402
from guidance.plant import lm as plant_lm  # noqa: E402
from tloss import memo143, runner  # noqa: E402

_LSB = math.pi / 16384.0


def _run(case: str, cfg, step: float):
    plant_data.load_rigidbody_data()
    saved = plant_data._DATA["MAX_STEP"]
    plant_data._DATA["MAX_STEP"] = step
    reads = []
    cdus = plant_lm.LM.cdus

    def recording_cdus(self):
        out = cdus(self)
        if self.rigid_body is not None:
            reads.append((self.t, self.gim, self.w))
        return out

    plant_lm.LM.cdus = recording_cdus
    try:
        if cfg is None:
            r = memo143.run_case(case.split(":", 1)[1])
            return {"period_s": r["period_s"], "growth_pct_per_cycle": r["growth_pct_per_cycle"]}, reads, []
        trace = Trace(detail=True)
        s = runner.run(cfg, trace)
        return {"touchdown": s.get("touchdown")}, reads, trace.records
    finally:
        plant_lm.LM.cdus = cdus
        plant_data._DATA["MAX_STEP"] = saved


def compare(case: str, cfg, old: float, new: float) -> dict:
    a, ra, ta = _run(case, cfg, old)
    b, rb, tb = _run(case, cfg, new)
    by_t = {t: (g, w) for t, g, w in rb}
    paired = 0
    dg = dw = 0.0
    dc = 0
    for t, g, w in ra:
        if t in by_t:
            g2, w2 = by_t[t]
            paired += 1
            dg = max(dg, max(abs(x - y) for x, y in zip(g, g2)))
            dw = max(dw, max(abs(x - y) for x, y in zip(w, w2)))
            dc = max(dc, max(abs(round(x / _LSB) - round(y / _LSB)) for x, y in zip(g, g2)))
    kinds: dict = {}
    touchdown = None
    for x, y in zip(ta, tb):
        if x != y:
            kinds[x[1]] = kinds.get(x[1], 0) + 1
            if x[1] == "touchdown":
                touchdown = [abs(p - q) for p, q in zip(x[3], y[3])]
    return {"case": case, "max_step_old": old, "max_step_new": new, "reads": [len(ra), len(rb)], "paired": paired,
            "max_gimbal_diff_rad": dg, "max_rate_diff_radps": dw, "max_cdu_count_diff": dc,
            "trace_records": [len(ta), len(tb)], "differing_record_kinds": kinds if cfg is not None else None,
            "touchdown_record_diff": touchdown, "old": a, "new": b}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", type=float, default=0.01)
    ap.add_argument("--new", type=float, default=0.1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    import bench
    cases = [("bench-descent", bench.descent_config()), ("hover-disturbed", runner.build_config("hover-disturbed"))]
    cases += [("memo143:" + c, None) for c in memo143.CASES]
    for name, cfg in cases:
        r = compare(name, cfg, args.old, args.new)
        if args.json:
            print(json.dumps(r, sort_keys=True))
        else:
            td = r["touchdown_record_diff"]
            print(f"{name:20s} reads paired {r['paired']:5d}  gimbal {r['max_gimbal_diff_rad']:.1e} rad  rates "
                  f"{r['max_rate_diff_radps']:.1e} rad/s  CDU counts {r['max_cdu_count_diff']}  records differing "
                  f"{'n/a' if cfg is None else (r['differing_record_kinds'] or 'none')}"
                  + (f"  touchdown (vz, vh, tilt) {', '.join(f'{x:.1e}' for x in td)}" if td else "")
                  + ("" if cfg is not None else f"  period {r['old']['period_s']:.6f} / {r['new']['period_s']:.6f} s"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
