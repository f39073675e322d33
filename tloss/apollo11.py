"""`tloss study apollo11`: the Apollo 11 descent under TLOSS, in variants that switch off one load at a time.

Each run is the scenario (by default ``apollo11-pdi``: Luminary 099 from PDI, the rendezvous-radar CDU
counters on, the landing radar working, V16N68 keyed at the flight's times) with the scenario's TLOSS
model replaced by a constant (``--tloss``'s rule: the RR-CDU counters at 15 % are the constant 15 %),
at every level of the grid, in each variant:

- ``flight``: the scenario as it is;
- ``no-v16n68``: the crew never keys the V16N68 monitor (the ``keys`` actions of V16N68E and KEY REL
  removed; any other keying, V57E for one, stays);
- ``no-radar-updates``: the crew never keys V57E, so the landing radar is read but no reading is
  incorporated (LRINH stays clear);
- ``no-v16n68-no-radar-updates``: both;
- ``radar-bypassed``: ``options.lrbypass`` (no radar read, no radar job at all), keying as flown.

What is measured comes from each run's trace (its summary records: ``alarm``, ``program``, ``cpu``)
and nothing else:

- the alarms: the first one's code, time and program, and all of them (``alarms``);
- the programs and when each began (``phases``);
- the work in P63 before and after the landing radar's velocity reads begin: the mean share of the
  processor taken by jobs, tasks and interrupts (stolen time and the idle loop left out) over the
  guidance cycles wholly inside P63 (the ledger's 2-s windows, tloss.budget.windows), split at the
  first cycle in which the velocity-read job LRVJOB ran; also the mean stolen and idle shares there.

Nothing is tuned: the costs are the cost table's and the TLOSS level is the grid's.
"""
from __future__ import annotations

import copy
import os
from decimal import Decimal

from .budget import windows
from .errors import InputError
from .metrics import level_word

__all__ = ["VARIANTS", "DEFAULT_SCENARIO", "LRV_JOB", "variant_config", "measure", "run_one", "study",
           "table", "plot"]

DEFAULT_SCENARIO = "apollo11-pdi"
LRV_JOB = "LRVJOB"
"""The ledger name of the landing radar's velocity-read job (jobs/radar.py)."""

VARIANTS = {
    "flight": "as the scenario: V16N68 keyed as flown, radar on, V57 as keyed",
    "no-v16n68": "V16N68 never keyed (V16N68E and KEY REL removed)",
    "no-radar-updates": "V57 never keyed: radar read, no reading incorporated",
    "no-v16n68-no-radar-updates": "neither V16N68 nor V57 keyed",
    "radar-bypassed": "landing radar bypassed (options.lrbypass)",
}

_MONITOR_KEYS = ("V16N68E", "KEYREL")
_UPDATE_KEYS = ("V57E",)


def _without_keys(crew: list, keys: tuple) -> list:
    return [ev for ev in crew if not (ev.get("action") == "keys" and ev.get("value") in keys)]


def variant_config(cfg: dict, variant: str) -> dict:
    """The run config of ``variant`` made from a resolved scenario config (a copy; ``cfg`` is untouched)."""
    if variant not in VARIANTS:
        raise InputError(f"unknown variant {variant!r} (known: {', '.join(VARIANTS)})")
    out = copy.deepcopy(cfg)
    crew = out.get("crew") or []
    if variant in ("no-v16n68", "no-v16n68-no-radar-updates"):
        crew = _without_keys(crew, _MONITOR_KEYS)
    if variant in ("no-radar-updates", "no-v16n68-no-radar-updates"):
        crew = _without_keys(crew, _UPDATE_KEYS)
    out["crew"] = crew
    if variant == "radar-bypassed":
        out["options"]["lrbypass"] = True
    return out


def _phase_span(phases: list, name: str):
    """(start, end) seconds of the first stretch of program ``name`` (end None: to the end of the run)."""
    for i, ph in enumerate(phases):
        if ph["program"] == name:
            end = phases[i + 1]["t_s"] if i + 1 < len(phases) else None
            return ph["t_s"], end
    return None


def measure(summary: dict, records) -> dict:
    """The study's figures of one run from its summary and its trace records (module docstring)."""
    from executive.clock import TICKS_PER_SECOND

    phases = summary.get("phases") or []
    alarms = summary.get("alarms") or []
    first = alarms[0] if alarms else None
    out = {"alarms": [{k: a.get(k) for k in ("code", "t_s", "program")} for a in alarms],
           "first_alarm": None if first is None else {k: first.get(k) for k in ("code", "t_s", "program")},
           "restarts": summary.get("restarts"), "phases": phases, "touchdown": summary.get("touchdown"),
           "lrv_start_s": None, "p63": None}
    ws = windows(records)
    for s, e, led in ws:
        if any(name == LRV_JOB for _, name in led):
            out["lrv_start_s"] = s / TICKS_PER_SECOND
            break
    span = _phase_span(phases, "P63")
    if span is None or not ws:
        return out
    lo = round(span[0] * TICKS_PER_SECOND)
    hi = None if span[1] is None else round(span[1] * TICKS_PER_SECOND)
    cycle = max((e - s for s, e, _ in ws), default=0)
    lrv = None if out["lrv_start_s"] is None else round(out["lrv_start_s"] * TICKS_PER_SECOND)
    groups = {"before_velocity_reads": [], "after_velocity_reads": []}
    for s, e, led in ws:
        if s < lo or (hi is not None and e > hi) or e - s < cycle or s == 0:
            continue
        groups["after_velocity_reads" if lrv is not None and s >= lrv else "before_velocity_reads"].append((e - s, led))
    p63 = {}
    for key, ws_ in groups.items():
        if not ws_:
            p63[key] = None
            continue
        shares = {"work": [], "stolen": [], "idle": []}
        for n, led in ws_:
            by = {"stolen": 0, "idle": 0, "work": 0}
            for (level, _), t in led.items():
                word = level_word(level)
                by[word if word in ("stolen", "idle") else "work"] += t
            for k in shares:
                shares[k].append(by[k] / n)
        p63[key] = {"cycles": len(ws_), **{k: sum(v) / len(v) for k, v in shares.items()}}
    out["p63"] = p63
    return out


def run_one(scenario: str, level: str, variant: str, sets: list | None = None, seed: int | None = None) -> dict:
    """One run of the study: ``{variant, tloss_percent, ...measure()}``."""
    from executive.trace import Trace

    from . import runner

    cfg = runner.build_config(scenario, tloss=float(Decimal(level)), seed=seed, sets=sets)
    cfg = variant_config(cfg, variant)
    trace = Trace(detail=False)
    summary = runner.Run(cfg, trace).execute()
    row = {"variant": variant, "tloss_percent": float(Decimal(level)), "program": summary.get("program")}
    row.update(measure(summary, trace.records))
    return row


def study(scenario: str = DEFAULT_SCENARIO, levels=None, variants=None, sets=None, seed=None,
          jobs: int = 1, progress=None) -> dict:
    """Every variant at every level (``levels``: decimal strings, default 0..25 step 1), in ``jobs``
    processes; rows in the order variant, level, whatever order the runs finish in."""
    levels = [str(x) for x in (levels if levels is not None else range(0, 26))]
    variants = list(variants or VARIANTS)
    for v in variants:
        if v not in VARIANTS:
            raise InputError(f"unknown variant {v!r} (known: {', '.join(VARIANTS)})")
    from . import runner

    runner.build_config(scenario, sets=sets)            # bad input before any run
    work = [(scenario, lv, v, sets, seed) for v in variants for lv in levels]
    if jobs <= 1:
        rows = []
        for i, w in enumerate(work):
            rows.append(run_one(*w))
            if progress:
                progress(i + 1, len(work))
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("forkserver")) as pool:
            futures = [pool.submit(run_one, *w) for w in work]
            rows = []
            for i, f in enumerate(futures):
                rows.append(f.result())
                if progress:
                    progress(i + 1, len(work))
    return {"scenario": scenario, "levels": [float(Decimal(x)) for x in levels], "variants": variants,
            "sets": [list(kv) for kv in (sets or [])], "rows": rows}


def _alarm_words(a) -> str:
    if a is None:
        return "none"
    return f"{a['code']} {a['t_s']:.0f} s {a['program'] or ''}".rstrip()


def _pc(x) -> str:
    return "-" if x is None else f"{100 * x:.1f}"


def table(result: dict) -> str:
    """The study for people: the first alarm per level and variant, then the P63 work before/after the
    velocity reads begin, rounded."""
    variants = result["variants"]
    by = {(r["variant"], r["tloss_percent"]): r for r in result["rows"]}
    width = max(22, max(len(v) for v in variants) + 2)
    lines = [f"Apollo 11 study: {result['scenario']}, constant TLOSS in place of the scenario's own model",
             "", "First alarm (code, time from the start, program; 'none': no alarm in the run):",
             "TLOSS %".ljust(9) + "".join(v.ljust(width) for v in variants)]
    for lv in result["levels"]:
        cells = []
        for v in variants:
            r = by.get((v, lv))
            words = _alarm_words(r["first_alarm"]) if r else "?"
            if r and len(r["alarms"]) > 1:
                words += f" (+{len(r['alarms']) - 1})"
            cells.append(words.ljust(width))
        lines.append(f"{lv:<9g}" + "".join(cells))
    lines += ["", "Work in P63 (jobs, tasks and interrupts; % of each 2-s cycle, mean) before / after the "
              "landing radar's velocity reads begin (their start, s):",
              "TLOSS %".ljust(9) + "".join(v.ljust(width) for v in variants)]
    for lv in result["levels"]:
        cells = []
        for v in variants:
            r = by.get((v, lv))
            p = (r or {}).get("p63") or {}
            b, a = p.get("before_velocity_reads"), p.get("after_velocity_reads")
            words = f"{_pc(b and b['work'])} / {_pc(a and a['work'])}"
            if r and r.get("lrv_start_s") is not None:
                words += f" ({r['lrv_start_s']:.0f})"
            cells.append(words.ljust(width))
        lines.append(f"{lv:<9g}" + "".join(cells))
    lines += ["", "Variants: " + "; ".join(f"{v}: {VARIANTS[v]}" for v in variants)]
    return "\n".join(lines) + "\n"


def plot(result: dict, path) -> list:
    """Two panels against TLOSS, one line per variant: the first alarm's time (no point: no alarm), and
    the work in P63 before (solid) and after (dashed) the velocity reads begin.  matplotlib (Agg), to
    ``path`` (tloss.plot.targets naming); returns the files written."""
    from .plot import save_figure, targets

    all_targets = targets(path)
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    by = {(r["variant"], r["tloss_percent"]): r for r in result["rows"]}
    levels = result["levels"]
    with matplotlib.rc_context({"svg.hashsalt": "lgc-tloss", "font.size": 9}):
        fig, (top, low) = plt.subplots(2, 1, figsize=(8, 7), dpi=100, sharex=True)
        for k, v in enumerate(result["variants"]):
            color = f"C{k}"
            xs, ts = [], []
            for lv in levels:
                a = (by.get((v, lv)) or {}).get("first_alarm")
                if a is not None:
                    xs.append(lv)
                    ts.append(a["t_s"])
            top.plot(xs, ts, "o-", color=color, label=v, markersize=3, linewidth=0.9)
            for key, style in (("before_velocity_reads", "-"), ("after_velocity_reads", "--")):
                ys = []
                for lv in levels:
                    p = ((by.get((v, lv)) or {}).get("p63") or {}).get(key)
                    ys.append(float("nan") if p is None else 100 * p["work"])
                low.plot(levels, ys, style, color=color, linewidth=0.9,
                         label=v if key == "before_velocity_reads" else None)
        top.set_ylabel("first alarm (s from the start)")
        top.set_title(f"{result['scenario']}: the first alarm and the P63 load against TLOSS")
        top.legend(fontsize=7)
        top.grid(alpha=0.3)
        low.set_xlabel("TLOSS (%)")
        low.set_ylabel("work in P63 (% of a 2-s cycle)\nsolid: before, dashed: after LRVJOB starts")
        low.legend(fontsize=7)
        low.grid(alpha=0.3)
        fig.tight_layout()
        try:
            return save_figure(fig, all_targets)
        finally:
            plt.close(fig)


def default_jobs() -> int:
    return os.cpu_count() or 1
