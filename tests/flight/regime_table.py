"""Print the issue 4 closing-note tables: `.venv/bin/python tests/flight/regime_table.py [PROGRAM ...]`.

Per revision, hover-lr-bypassed at constant TLOSS 0..60 % in 2 % steps (omissions/tests, 01466 count,
restarts, alarm codes, RODCOMP concurrency, max throttle step), the thresholds (first omission, first
01466, lock-out = every tested pass omitted, no throttling), and apollo13-p66 touchdowns."""
from __future__ import annotations

import sys

from tloss import runner


def row(s):
    q = s["p66"]
    n1466 = sum(a["code"] == "01466" for a in s["alarms"])
    td = s["touchdown"]
    return (q["servicer_passes"], q["omissions"], q["throttlings"], n1466, s["restarts"],
            sorted({a["code"] for a in s["alarms"]}), s["rodcomp_max_concurrency"],
            round(s["throttle"]["max_step_pct"], 1), td and round(td["vz_mps"], 2), round(s["cpu"]["idle"], 3))


def main(progs):
    for prog in progs:
        print(f"\n## {prog}: hover-lr-bypassed\n| TLOSS % | tests | omitted | throttlings | 01466 | restarts |"
              " alarms | RODCOMP max | max step % | touchdown vz | idle |")
        first_om = first_al = lock = None
        for p in range(0, 62, 2):
            r = row(runner.run(runner.build_config("hover-lr-bypassed", program=prog, tloss=p)))
            tests, om, thr, n1466 = r[:4]
            first_om = p if first_om is None and om else first_om
            first_al = p if first_al is None and n1466 else first_al
            lock = p if lock is None and tests and om == tests and thr == 0 else lock
            print("| " + " | ".join(str(x) for x in (p,) + r) + " |")
        print(f"thresholds: first omission {first_om}, first 01466 {first_al}, lock-out {lock}")
        print(f"\n## {prog}: apollo13-p66 touchdowns")
        for p in (0, 10, 20, 25, 30, 35, 40):
            s = runner.run(runner.build_config("apollo13-p66", program=prog, tloss=p))
            print(p, row(s), s["touchdown"])


if __name__ == "__main__":
    main(sys.argv[1:] or ["LM131R1", "EARLY-AUTO-P66", "LUMINARY131", "LUMINARY210"])
