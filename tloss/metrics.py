"""Run metrics, computed from the event trace and nothing else (summary record kinds suffice)."""
from __future__ import annotations

TPS = 1_024_000


def summarize(records) -> dict:
    """The P66, alarm, restart, RODCOMP, touchdown, CPU and throttle figures of one run's trace."""
    tests = 0
    omissions = 0
    throttlings = 0
    late = []
    alarms = []
    restarts = 0
    in_rod: set[int] = set()
    rod_max = 0
    touchdown = None
    cpu = None
    fcs = []
    first_omission = first_1466 = None
    for tick, kind, name, data in records:
        if kind == "p66_test":
            tests += 1
            late.append(data[1] / 100.0)
        elif kind == "omission":
            omissions += 1
            if first_omission is None:
                first_omission = tick / TPS
        elif kind == "throttle":
            throttlings += 1
            fcs.append(data[1])
        elif kind == "alarm":
            alarms.append({"code": name, "t_s": round(tick / TPS, 6)})
            if name == "01466" and first_1466 is None:
                first_1466 = tick / TPS
        elif kind == "restart":
            restarts += 1
            in_rod.clear()
        elif kind == "rodcomp":
            if data[1] == "enter":
                in_rod.add(data[0])
                if len(in_rod) > rod_max:
                    rod_max = len(in_rod)
            else:
                in_rod.discard(data[0])
        elif kind in ("flush", "job_end"):
            in_rod.discard(data[0])
        elif kind == "touchdown" and touchdown is None:
            touchdown = {"t_s": round(tick / TPS, 6), "vz_mps": round(data[0], 6), "vh_mps": round(data[1], 6),
                         "tilt_deg": round(data[2], 6)}
        elif kind == "account":
            busy, idle, stolen, elapsed = data
            cpu = {"busy": busy / elapsed if elapsed else 0.0, "idle": idle / elapsed if elapsed else 0.0,
                   "stolen": stolen / elapsed if elapsed else 0.0,
                   "busy_ticks": busy, "idle_ticks": idle, "stolen_ticks": stolen, "elapsed_ticks": elapsed}
    steps = [abs(b - a) for a, b in zip(fcs, fcs[1:])]
    return {
        "p66": {"servicer_passes": tests, "omissions": omissions, "throttlings": throttlings,
                "lateness_s": {"max": max(late) if late else None,
                               "mean": sum(late) / len(late) if late else None},
                "first_omission_s": first_omission, "first_01466_s": first_1466},
        "alarms": alarms,
        "restarts": restarts,
        "rodcomp_max_concurrency": rod_max,
        "touchdown": touchdown,
        "cpu": cpu,
        "throttle": {"max_step_pct": max(steps) if steps else 0.0,
                     "min_pct": min(fcs) if fcs else None, "max_pct": max(fcs) if fcs else None},
    }
