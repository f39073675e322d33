"""Byte-identity check for hot-path work between fixture regenerations.

``tests/test_speed_equivalence.py`` compares against the committed fixtures; while those are stale
(a behaviour change not yet regenerated) a speed change is checked against observations taken at its
base commit instead:

  .venv/bin/python benchmarks/equiv.py --save DIR     # at the base commit
  .venv/bin/python benchmarks/equiv.py --check DIR    # after each change: exit 1 on any difference

The observation per case is the one the fixtures hold (``observe``: both summaries, the detail
trace's digests, record counts per kind, head and tail), plus the digest of the records a run with
tracing off keeps (``off_sha256``: the summary kinds, which the fast paths write), over the fixture
cases and a few more scenarios and TLOSS levels (``EXTRA``).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

import hashlib  # noqa: E402

from test_speed_equivalence import CASES, observe as _observe  # noqa: E402

EXTRA = {
    "hover_disturbed_20": dict(scenario="hover-disturbed", tloss=20, duration_s=40.0),
    "hover_bypassed_30": dict(scenario="hover-lr-bypassed", tloss=30, duration_s=40.0),
    "a14_p64_12": dict(scenario="apollo14-p64", tloss=12, duration_s=40.0),
    "hold_rod_0": dict(scenario="attitude-hold-rod", tloss=0, duration_s=40.0),
    "hold_rod_45": dict(scenario="attitude-hold-rod", tloss=45, duration_s=40.0),
}
CASES = dict(CASES, **EXTRA)


def observe(name: str) -> dict:
    from executive.trace import Trace
    from tloss import runner
    import test_speed_equivalence as t
    t.CASES.update(EXTRA)
    got = _observe(name)
    kw = dict(CASES[name])
    cfg = runner.build_config(kw.pop("scenario"), tloss=kw.pop("tloss", None), **kw)
    tr = Trace(detail=False)
    runner.run(cfg, tr)
    h = hashlib.sha256()
    for r in tr.records:
        h.update(repr(r).encode())
        h.update(b"\n")
    got["off_records"] = len(tr.records)
    got["off_sha256"] = h.hexdigest()
    return got


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--save", type=Path)
    g.add_argument("--check", type=Path)
    ap.add_argument("cases", nargs="*", default=sorted(CASES))
    a = ap.parse_args(argv)
    bad = 0
    for name in a.cases:
        got = observe(name)
        if a.save:
            a.save.mkdir(parents=True, exist_ok=True)
            (a.save / f"{name}.json").write_text(json.dumps(got, indent=1, sort_keys=True) + "\n")
            print("saved", name)
            continue
        want = json.loads((a.check / f"{name}.json").read_text())
        diff = [k for k in want if want[k] != got.get(k)]
        print(name, "identical" if not diff else "DIFFERS in " + ", ".join(diff))
        bad += bool(diff)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
