"""Byte-identity check for hot-path work between fixture regenerations.

``tests/test_speed_equivalence.py`` compares against the committed fixtures; while those are stale
(a behaviour change not yet regenerated) a speed change is checked against observations taken at its
base commit instead:

  .venv/bin/python benchmarks/equiv.py --save DIR     # at the base commit
  .venv/bin/python benchmarks/equiv.py --check DIR    # after each change: exit 1 on any difference

The observation per case is the same one the fixtures hold (``observe``: both summaries, the detail
trace's digests, record counts per kind, head and tail).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from test_speed_equivalence import CASES, observe  # noqa: E402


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
