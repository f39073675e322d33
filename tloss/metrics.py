"""Run metrics, computed from the event trace and nothing else (summary record kinds suffice)."""
from __future__ import annotations

TPS = 1_024_000
YAW_LAST_N = 5            # p64.yaw: the last 5 P64 passes (10 s, tgo ~20 s to the phase switch, M194 Fig. 5)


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
    p64_t: list[float] = []
    p64_piptimes: list[float] = []
    p64_tgo: list[float] = []
    p64_switch = None
    p64_handover = None
    p64_fc: list[float] = []
    p64_yaw: list[tuple] = []
    piptime_s = None
    for tick, kind, name, data in records:
        if kind == "piptime":
            piptime_s = data[0] / 100.0
        elif kind == "p64_pass":
            p64_t.append(tick / TPS)
            p64_piptimes.append(piptime_s)
            p64_tgo.append(data[1])
            if data[2] and p64_switch is None:
                p64_switch = {"t_s": round(tick / TPS, 6), "tgo_s": round(data[1], 6)}
        elif kind == "p64_throttle":
            p64_fc.append(data[1])
        elif kind == "p64_yaw":
            p64_yaw.append(data)
        elif kind == "p64_handover" and p64_handover is None:
            p64_handover = tick / TPS
        elif kind == "p66_test":
            tests += 1
            late.append(data[1] / 100.0)
        elif kind == "omission":
            omissions += 1
            if first_omission is None:
                first_omission = tick / TPS
        elif kind == "throttle":
            throttlings += 1
            if touchdown is None:          # in flight: on the surface P66 keeps commanding (engine not stopped)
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
    p64 = None
    if p64_t or p64_handover is not None:
        # pass timing: when each pass's outputs were ready, measured from the PIPA read it used
        ready = [t - pt for t, pt in zip(p64_t, p64_piptimes) if pt is not None]
        gaps = [b - a for a, b in zip(p64_t, p64_t[1:])]
        p64 = {"passes": len(p64_t),
               "interval_s": {"mean": sum(gaps) / len(gaps) if gaps else None,
                              "max": max(gaps) if gaps else None},
               "ready_after_piptime_s": {"mean": sum(ready) / len(ready) if ready else None,
                                         "max": max(ready) if ready else None},
               "first_tgo_s": p64_tgo[0] if p64_tgo else None,
               "phase_switch": p64_switch,
               "handover_s": None if p64_handover is None else round(p64_handover, 6),
               "throttle": {"min_pct": min(p64_fc) if p64_fc else None, "max_pct": max(p64_fc) if p64_fc else None,
                            "max_step_pct": max((abs(b - a) for a, b in zip(p64_fc, p64_fc[1:])), default=0.0)},
               "yaw": _p64_yaw(p64_yaw)}
    out = {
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
    if p64 is not None:
        # only runs that start in P64 carry the key, so P66-only summaries stay byte-identical to the
        # regression fixtures (tests/fixtures/speed); readers use summary.get("p64")
        out["p64"] = p64
    return out


def _p64_yaw(recs) -> dict | None:
    """Memo 194 yaw at P64 terminus from the p64_yaw records (one per P64 pass, the last is the final
    pass, the one that switched phase): commanded OGA (CPHI) of the final pass and of the one before,
    the DAP's CDUXD at the final pass, the largest |CPHI change| between successive passes and the
    largest |guidance-frame rotation increment| over the last YAW_LAST_N passes, and the final one."""
    if not recs:
        return None
    cphi = [d[2] for d in recs]
    dpsi = [d[4] for d in recs]
    last = cphi[-YAW_LAST_N:]
    steps = [abs(b - a) for a, b in zip(last, last[1:]) if a is not None and b is not None]
    dl = [abs(x) for x in dpsi[-YAW_LAST_N:] if x is not None]
    return {"final_deg": cphi[-1], "before_final_deg": cphi[-2] if len(cphi) > 1 else None,
            "cduxd_final_deg": recs[-1][1], "last_n": YAW_LAST_N,
            "max_change_last_n_deg": max(steps) if steps else None,
            "final_dpsi_mrad": dpsi[-1], "max_abs_dpsi_last_n_mrad": max(dl) if dl else None}
