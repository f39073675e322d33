"""A stand-in for tloss.runner with the documented API: deterministic, instant, and with a
planted regime (first omission at 10 %, first 01466 at 20 %, lock-out from 40 %), plus a
synthetic detailed trace built from the executive.trace schema."""
from __future__ import annotations

import random

from executive.clock import TICKS_PER_CS as CS, TICKS_PER_SECOND as T
from tloss.errors import InputError


def build_config(scenario=None, program=None, tloss=None, seed=None, **overrides):
    scenario = scenario or "fake-p66"
    if scenario not in ("fake-p66", "fake-hover"):
        raise InputError(f"unknown scenario {scenario!r}")
    program = program or "LM131R1"
    if program not in ("LM131R1", "LUMINARY131"):
        raise InputError(f"unknown program {program!r}")
    tloss = 0.0 if tloss is None else float(tloss)
    if not 0 <= tloss < 100:
        raise InputError(f"TLOSS {tloss} outside [0, 100)")
    cfg = {"scenario": scenario, "program": program, "tloss_percent": tloss,
           "seed": 0 if seed is None else int(seed), "duration_s": 20.0}
    cfg.update(overrides)
    return cfg


def scenarios():
    return [("fake-p66", "a fake P66 descent"), ("fake-hover", "a fake hover")]


def programs():
    return [("LM131R1", "Apollo 13"), ("LUMINARY131", "unflown")]


def regime_counts(tloss: float, passes: int = 10):
    if tloss < 10:
        om = 0
    elif tloss < 40:
        om = max(1, int((tloss - 10) / 30 * passes))
    else:
        om = passes
    a1466 = 0 if tloss < 20 else max(1, om // 3)
    return om, a1466


def run(config, trace=None):
    t = float(config["tloss_percent"])
    if config.get("fail"):
        raise RuntimeError("planted failure")
    passes = 10
    om, a1466 = regime_counts(t, passes)
    alarms = [{"code": "01466", "t_s": 5.0 + i} for i in range(a1466)]
    if t >= 50:
        alarms.append({"code": "31202", "t_s": 15.0})
    td = None if t >= 55 else {"t_s": 19.5, "vz_mps": -0.8 - (t / 10), "vh_mps": 0.1, "tilt_deg": 1.0}
    rnd = random.Random(config["seed"])
    summary = {
        "program": config["program"], "scenario": config["scenario"], "tloss_percent": t,
        "seed": config["seed"], "sim_end_s": 20.0,
        "p66": {"servicer_passes": passes, "omissions": om, "throttlings": 2 * (passes - om),
                "lateness_s": {"max": round(0.1 + t / 100, 6), "mean": round(0.05 + rnd.random() / 100, 6)}},
        "alarms": alarms, "restarts": 1 if t >= 50 else 0,
        "rodcomp_max_concurrency": 1, "touchdown": td,
        "cpu": {"busy": round(0.5 + t / 200, 6), "idle": round(0.5 - t / 100 + t / 200, 6), "stolen": t / 100},
        "throttle": {"max_step_pct": 2.5},
    }
    if trace is not None:
        for rec in synth_trace(t, config["seed"], detail=trace.detail):
            trace.emit(rec[0], rec[1], rec[2], *rec[3])
    return summary


def synth_trace(tloss: float = 20.0, seed: int = 0, detail: bool = True, seconds: int = 6):
    """A plausible detailed trace: T4/T5 interrupts, READACCS every 2 s creating SERVICER, a
    display job that sleeps, P66 tests with omissions and a 01466, PRIOCHNG, pools, a restart."""
    rnd = random.Random(seed)
    recs = []

    def e(tick, kind, name, *data):
        recs.append((tick, kind, name, tuple(data)))

    e(0, "tloss", "TLOSS", tloss / 100)
    e(0, "hold", "DUMMYJOB", 4, -1)
    jid = 0
    cs_used, vac_used, tasks = 0, 0, 1
    e(0, "pools", "pools", cs_used, vac_used, tasks)
    holder = ("DUMMYJOB", 4, -1)
    for sec in range(seconds):
        base = sec * T
        # T5 DAP every 100 ms
        for k in range(10):
            t = base + k * T // 10 + 37
            e(t, "rupt", "T5", "T5")
            e(t, "hold", "RUPT:T5", 1, -1)
            e(t + 300, "rupt_end", "T5", "T5")
            e(t + 300, "hold", "JASK:DAP", 2, -1)
            e(t + 300 + 2000, "hold", holder[0], holder[1], holder[2])
        if sec % 2 == 0:
            t = base + 5000
            e(t, "task_run", "READACCS", 1, t)
            e(t, "hold", "TASK:READACCS", 1, -1)
            e(t + 100, "piptime", "PIPTIME1", (base // CS))
            e(t + 200, "task_sched", "READACCS", 2, t + 2 * T, 200)
            jid += 1
            sj = jid
            cs_used += 1
            vac_used += 1
            e(t + 300, "job_new", "SERVICER", sj, cs_used, vac_used, 0o20, 0o20 << 9)
            e(t + 300, "pools", "pools", cs_used, vac_used, tasks)
            e(t + 600, "task_end", "READACCS", 1)
            e(t + 600, "hold", "EXEC", 3, -1)
            e(t + 700, "dispatch", "SERVICER", sj, -1, "IDLE")
            e(t + 700, "hold", "SERVICER", 3, sj)
            holder = ("SERVICER", 3, sj)
            late = rnd.random() * 100 < tloss * 2
            e(t + 20000, "p66_test", "SERVICER", sj, 180 if late else 40, not late)
            if late:
                alarm = sec >= 4 and tloss >= 20
                e(t + 20100, "omission", "SERVICER", sj, -1 if alarm else 2, alarm)
                if alarm:
                    e(t + 20200, "alarm", "01466", "ALARM", 0o1466, 0, 0)
            else:
                e(t + 21000, "prio", "SERVICER", sj, 0o20, 0o21)
                e(t + 30000, "rodcomp", "SERVICER", sj, "enter")
                e(t + 31000, "prio", "SERVICER", sj, 0o21, 0o23)
                e(t + 40000, "throttle", "SERVICER", sj, 40.0 + sec, 12)
                e(t + 40000, "rodcomp", "SERVICER", sj, "throttle")
            # a display job that sleeps
            jid += 1
            dj = jid
            cs_used += 1
            e(t + 50000, "job_new", "DISPLAY", dj, cs_used, 0, 0o30, 0o30 << 9)
            e(t + 50000, "pools", "pools", cs_used, vac_used, tasks)
            e(t + 60000, "job_end", "SERVICER", sj)
            cs_used -= 1
            vac_used -= 1
            e(t + 60000, "pools", "pools", cs_used, vac_used, tasks)
            e(t + 60000, "hold", "EXEC", 3, -1)
            e(t + 60100, "dispatch", "DISPLAY", dj, sj, "ENDOFJOB")
            e(t + 60100, "hold", "DISPLAY", 3, dj)
            e(t + 65000, "sleep", "DISPLAY", dj)
            e(t + 65000, "hold", "DUMMYJOB", 4, -1)
            holder = ("DUMMYJOB", 4, -1)
            e(t + 900000, "wake", "DISPLAY", dj)
            e(t + 900000, "hold", "DISPLAY", 3, dj)
            e(t + 905000, "job_end", "DISPLAY", dj)
            cs_used -= 1
            e(t + 905000, "pools", "pools", cs_used, vac_used, tasks)
            e(t + 905000, "hold", "DUMMYJOB", 4, -1)
        if sec == 3:
            e(base + 500000, "restart", "ENEMA", (2, 5))
    end = seconds * T
    e(end - 1000, "touchdown", "PAD", -0.9, 0.1, 1.5)
    e(end, "account", "CPU", end // 2, end // 2 - int(end * tloss / 100 / 2), int(end * tloss / 100 / 2), end)
    recs.sort(key=lambda r: r[0])  # stable: keeps emit order within a tick
    if not detail:
        from executive.trace import SUMMARY_KINDS
        recs = [r for r in recs if r[1] in SUMMARY_KINDS]
    return recs


def slow_run(config, trace=None):
    import time

    time.sleep(0.03)
    return run(config, trace)


def nan_run(config, trace=None):
    s = run(config, trace)
    s["p66"]["lateness_s"]["mean"] = float("nan")
    return s


def first_cell_tabulated_run(config, trace=None):
    """run(), which for LUMINARY131's runs checks that LM131R1's cell (the atlas's first, all of whose runs
    came before) already has its tables: the atlas writes a cell's files as soon as its runs are in
    (the atlas directory in $FAKE_ATLAS_OUT)."""
    import os

    if config["program"] == "LUMINARY131":
        first = os.path.join(os.environ["FAKE_ATLAS_OUT"], "LM131R1", config["scenario"])
        for f in ("regime.txt", "regime.json", "results.parquet"):
            if not os.path.exists(os.path.join(first, f)):
                raise RuntimeError(f"{f} of the LM131R1 cell not written yet")
        summary = open(os.path.join(os.environ["FAKE_ATLAS_OUT"], "summary.txt"), encoding="utf-8").read()
        if not summary.startswith("PARTIAL: ") or "LM131R1" not in summary or "LUMINARY131  " in summary:
            raise RuntimeError("summary.txt does not hold the partial summary of LM131R1's cell")
    return run(config, trace)
