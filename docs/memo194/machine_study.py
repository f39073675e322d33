"""Memo 194 on the machine: the yaw at P64 terminus as jobs/p64.py computes it (SERVICER every 2 s on the
Executive, THROTTLE, the real FINDCDUW -2, the DAP and the 6-DOF plant), for configurations A, B, C and
the seven redesignation situations of the standalone study (docs/memo194/memo194.py REDES_CASES), against
the standalone ideal-timing driver (guidance/p64/driver.py); and a TLOSS sweep of apollo14-p64 with the
project's sweep engine (`tloss sweep`).

Regenerate:  .venv/bin/python docs/memo194/machine_study.py [outdir]     (default docs/memo194)
Writes machine_results.md and machine_yaw_per_pass.png.  Library functions (used by
tests/test_p64_machine_memo194.py): scenario_text, click_times, machine_run, standalone_run.

Redesignations on the machine: the scenario's crew script gets `lpd_click` events (COUNT'EM between
passes).  The standalone driver counts the clicks just before the first pass whose predecessor had
tgo <= at_tgo + 2 s, so the clicks act on the first pass with tgo <= at_tgo; here the click is placed
0.4 s after that predecessor's p64_pass record (its outputs are ready ~1.07 s after its PIPA read, the
next PIPA read is ~0.93 s later), found on the machine's own run without redesignation.
"""
from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for _p in (ROOT, HERE):
    if str(_p) not in sys.path:
        sys.path.insert(0, str(_p))

from executive.clock import ticks_to_seconds          # noqa: E402
from executive.trace import Trace                      # noqa: E402
from guidance.p64.driver import Redesignation, run_p64  # noqa: E402
from memo194 import REDES_CASES                        # noqa: E402  (docs/memo194/memo194.py)
from tloss import runner                                # noqa: E402

CONFIGS = ("A", "B", "C")
DURATION_S = 150.0          # the hand-over is at ~141 s; touchdown is not needed for the yaw
CLICK_AFTER_S = 0.4


def scenario_text(config: str, clicks=(), duration_s: float = DURATION_S, seed: int = 1,
                  tloss: float = 0.0, p64: dict | None = None, attitude: str = "approximation") -> str:
    """apollo14-p64 as a scenario file with [p64] config (+ other [p64] keys) and lpd_click events
    [(t_s, az, el)].  ``attitude``: the plant's attitude model and DAP ([options] attitude); this study's
    tables (machine_results.md) were made with the "approximation" (the fixed-cost DAP stand-in), before
    the LM131R1 DAP became the default (issue 11: with it the final yaw is A -2.06, B +0.19, C +1.66 deg at
    TLOSS 0, against the standalone +2.56, +2.27, +1.62; tests/test_p64_machine_memo194.py)."""
    extra = [f"{k} = {json.dumps(v)}" for k, v in (p64 or {}).items()]
    lines = ["[scenario]", f'name = "apollo14-p64-m194-{config}"', 'program = "LUMINARY178"',
             f"duration_s = {duration_s}", "after_touchdown_s = 2.0", f"seed = {seed}", "",
             "[options]", f'attitude = "{attitude}"', "",
             "[p64]", f'config = "{config}"'] + extra + ["", "[tloss]", f"percent = {tloss}", "",
             "[[crew]]", "t_s = 3.5", 'action = "proceed"']
    for t, az, el in clicks:
        lines += ["", "[[crew]]", f"t_s = {t:.6f}", 'action = "lpd_click"', f"value = {{ az = {az}, el = {el} }}"]
    return "\n".join(lines) + "\n"


def _run_file(text: str, trace: Trace | None = None):
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "s.toml"
        f.write_text(text)
        tr = trace if trace is not None else Trace(detail=False)
        s = runner.run(runner.build_config(str(f)), tr)
    return s, tr


def _yaw_rows(tr: Trace) -> list[dict]:
    passes = tr.of("p64_pass")
    yaws = tr.of("p64_yaw")
    rows = []
    for p, y in zip(passes, yaws):
        rows.append({"t": ticks_to_seconds(p[0]), "tgo": p[3][1], "switched": p[3][2], "gain": p[3][4],
                     "cduxd": y[3][1], "yaw": y[3][2], "psi_mrad": y[3][3], "dpsi_mrad": y[3][4]})
    return rows


def click_times(nominal_rows: list[dict], redes) -> list[tuple]:
    """lpd_click events (t_s, az, el) for the driver's Redesignation list, on a machine run's rows."""
    out = []
    for rd in redes:
        k = next(i for i, r in enumerate(nominal_rows) if r["tgo"] <= rd.at_tgo + 2.0)
        out.append((nominal_rows[k]["t"] + CLICK_AFTER_S, rd.az, rd.el))
    return out


_NOMINAL: dict = {}


def machine_run(config: str, case: str = "1 none", seed: int = 1, tloss: float = 0.0,
                duration_s: float = DURATION_S, p64: dict | None = None) -> dict:
    """One machine run: {'summary', 'rows' (per P64 pass), 'clicks'}."""
    redes = REDES_CASES[case]
    clicks = []
    if redes:
        key = (config, seed, tloss, duration_s, json.dumps(p64, sort_keys=True))
        if key not in _NOMINAL:
            _NOMINAL[key] = machine_run(config, "1 none", seed, tloss, duration_s, p64)["rows"]
        clicks = click_times(_NOMINAL[key], redes)
    s, tr = _run_file(scenario_text(config, clicks, duration_s, seed, tloss, p64))
    return {"summary": s, "rows": _yaw_rows(tr), "clicks": clicks}


def standalone_run(config: str, case: str = "1 none"):
    return run_p64(config=config, redes=[Redesignation(x.at_tgo, x.az, x.el) for x in REDES_CASES[case]])


def _f(x, fmt="+.2f"):
    return "-" if x is None else format(x, fmt)


def sweep_table(levels=(0, 10, 20, 30), seeds: int = 3) -> tuple[list[str], list[dict]]:
    """`tloss sweep --scenario apollo14-p64` (the sweep engine, as the CLI runs it) -> per-level table."""
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "sw"
        cmd = [sys.executable, "-c", "import sys; from tloss.cli import main; sys.exit(main())", "sweep", "--scenario", "apollo14-p64", "--tloss",
               ",".join(str(x) for x in levels), "--seeds", str(seeds), "--out", str(out), "--json"]
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True)
        regime = json.loads(p.stdout)
        rows = list(csv.DictReader(open(out / "results.csv")))
    def num(r, k):
        v = r.get(k, "")
        return None if v in ("", None) else float(v)
    def mean(xs):
        xs = [x for x in xs if x is not None]
        return sum(xs) / len(xs) if xs else None
    def mx(xs):
        xs = [x for x in xs if x is not None]
        return max(xs) if xs else None
    lines = ["| TLOSS % | runs | P64 passes | pass interval mean/max (s) | ready after PIPA mean/max (s) | "
             "phase switch (s) | hand-over (s) | final yaw (deg) | P66 passes | omissions | 01466 | "
             "other alarms | restarts | touchdown | max \\|vz\\| (m/s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    table = []
    for lv in regime["levels"]:
        t = lv["tloss_percent"]
        rs = [r for r in rows if float(r["tloss_percent"]) == float(t) and r["status"] == "ok"]
        d = {"tloss": t, "runs": len(rs), "passes": mean([num(r, "p64.passes") for r in rs]),
             "int_mean": mean([num(r, "p64.interval_s.mean") for r in rs]),
             "int_max": mx([num(r, "p64.interval_s.max") for r in rs]),
             "ready_mean": mean([num(r, "p64.ready_after_piptime_s.mean") for r in rs]),
             "ready_max": mx([num(r, "p64.ready_after_piptime_s.max") for r in rs]),
             "switch": mean([num(r, "p64.phase_switch.t_s") for r in rs]),
             "handover": mean([num(r, "p64.handover_s") for r in rs]),
             "n_handover": sum(1 for r in rs if num(r, "p64.handover_s") is not None),
             "yaw": mean([num(r, "p64.yaw.final_deg") for r in rs]),
             "p66_passes": lv["passes"], "omissions": lv["omissions"], "a1466": lv["alarm_01466"],
             "other": lv["other_alarms"], "restarts": lv["restarts"], "touchdown": lv["touchdown"],
             "vz": lv["max_abs_vz_mps"]}
        table.append(d)
        other = ", ".join(f"{k}x{v}" for k, v in sorted(d["other"].items())) or "-"
        td = ", ".join(f"{k} {v}" for k, v in sorted(d["touchdown"].items()))
        ho = "-" if d["handover"] is None else f"{d['handover']:.2f} ({d['n_handover']}/{d['runs']})"
        lines.append(f"| {t:g} | {d['runs']} | {_f(d['passes'], '.1f')} | {_f(d['int_mean'], '.3f')} / "
                     f"{_f(d['int_max'], '.3f')} | {_f(d['ready_mean'], '.3f')} / {_f(d['ready_max'], '.3f')} | "
                     f"{_f(d['switch'], '.2f')} | {ho} | {_f(d['yaw'])} | {d['p66_passes']} | {d['omissions']} | "
                     f"{d['a1466']} | {other} | {d['restarts']} | {td} | {_f(d['vz'], '.2f')} |")
    return lines, table


def main(outdir: str = "docs/memo194") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    od = Path(outdir)
    od.mkdir(parents=True, exist_ok=True)
    mach, alone = {}, {}
    for cfg in CONFIGS:
        for case in REDES_CASES:
            mach[(cfg, case)] = machine_run(cfg, case)
            alone[(cfg, case)] = standalone_run(cfg, case)
    L = ["# Memo 194 on the machine (jobs/p64.py) against the standalone driver", "",
         "Regenerate: `.venv/bin/python docs/memo194/machine_study.py` (this file and "
         "`machine_yaw_per_pass.png`).  Machine: `apollo14-p64` (LUMINARY178, seed 1, TLOSS 0) with "
         "`[p64] config` and `lpd_click` crew events; yaw = the commanded OGA (FINDCDUW CPHI) of each P64 "
         "pass from the `p64_yaw` trace record (summary `p64.yaw`); terminus = the final P64 pass (the one "
         "that switches phase).  Standalone: guidance/p64/driver.py (ideal timing, ideal DAP, point mass).", "",
         "| config | redesignation | machine yaw at terminus (deg) | standalone (deg) | machine - standalone | "
         "machine before final (deg) | final-pass step (deg) | machine - C (deg) | standalone - C (deg) | "
         "final-pass frame rotation (mrad) | final gain |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (cfg, case), r in mach.items():
        y = r["summary"]["p64"]["yaw"]
        a = alone[(cfg, case)]
        yc = mach[("C", case)]["summary"]["p64"]["yaw"]["final_deg"]
        ac = alone[("C", case)].yaw_terminus_deg
        g = r["rows"][-1]["gain"]
        L.append(f"| {cfg} | {case} | {y['final_deg']:+.2f} | {a.yaw_terminus_deg:+.2f} | "
                 f"{y['final_deg'] - a.yaw_terminus_deg:+.2f} | {y['before_final_deg']:+.2f} | "
                 f"{y['final_deg'] - y['before_final_deg']:+.2f} | {y['final_deg'] - yc:+.2f} | "
                 f"{a.yaw_terminus_deg - ac:+.2f} | {y['final_dpsi_mrad']:+.2f} | {_f(g, '.6f')} |")
    L.append("")
    # where the bias comes from: the site truncation switched off / halved / read literally
    L += ["Truncation attribution (machine, no redesignation, seed 1): yaw at terminus (deg), with the "
          "standalone driver's value where it has the same run:", "",
          "| [p64] options | A | B | C | standalone B |", "|---|---|---|---|---|"]
    for opts, sa in (({}, run_p64(config="B")), ({"quant_mode": "none"}, run_p64(config="B", quant_mode="none")),
                     ({"fix": True}, run_p64(config="B", fix=True)),
                     ({"quant_mode": "coordinate"}, run_p64(config="B", quant_mode="coordinate"))):
        ys = [machine_run(c, p64=opts)["summary"]["p64"]["yaw"]["final_deg"] for c in CONFIGS]
        L.append(f"| {json.dumps(opts) if opts else 'as flown (m194 truncation)'} | {ys[0]:+.2f} | {ys[1]:+.2f} | "
                 f"{ys[2]:+.2f} | {sa.yaw_terminus_deg:+.2f} |")
    L.append("")
    # seeds and TLOSS: how much of the machine-standalone difference is the run, not the model
    L += ["Configuration B, no redesignation, by seed and TLOSS (machine):", "",
          "| seed | TLOSS % | yaw at terminus (deg) | before final (deg) | max \\|yaw step\\| last 5 passes (deg) | "
          "final frame rotation (mrad) | phase switch (s) |", "|---|---|---|---|---|---|---|"]
    for seed, tl in [(1, 0), (2, 0), (3, 0), (4, 0), (5, 0), (1, 10), (1, 20)]:
        r = machine_run("B", seed=seed, tloss=tl)
        p = r["summary"]["p64"]
        y = p["yaw"]
        L.append(f"| {seed} | {tl} | {y['final_deg']:+.2f} | {y['before_final_deg']:+.2f} | "
                 f"{y['max_change_last_n_deg']:.2f} | {y['final_dpsi_mrad']:+.2f} | {p['phase_switch']['t_s']:.2f} |")
    L.append("")
    # per-pass frame rotation, last 8 passes of B
    rb = mach[("B", "1 none")]["rows"]
    ab = alone[("B", "1 none")].rows
    L += ["Configuration B, no redesignation, last 8 P64 passes:", "",
          "| machine t (s) | machine tgo (s) | machine yaw (deg) | machine dpsi (mrad) | standalone tgo (s) | "
          "standalone yaw (deg) | standalone dpsi (mrad) |", "|---|---|---|---|---|---|---|"]
    for m_, s_ in zip(rb[-8:], ab[-8:]):
        L.append(f"| {m_['t']:.2f} | {m_['tgo']:.1f} | {m_['yaw']:+.2f} | {m_['dpsi_mrad']:+.2f} | "
                 f"{s_['tgo']:.1f} | {s_['cduxd_deg']:+.2f} | {1e3 * s_['dpsi']:+.2f} |")
    L.append("")
    sl, _ = sweep_table()
    L += ["TLOSS sweep (`tloss sweep --scenario apollo14-p64 --tloss 0,10,20,30 --seeds 3`), per level; "
          "P64 columns are means over the runs (max for the maxima), P66 columns from the sweep's regime "
          "table:", ""] + sl + [""]
    (od / "machine_results.md").write_text("\n".join(L) + "\n")
    print("\n".join(L))
    # plot: yaw per pass, A/B/C, machine vs standalone (no redesignation, and -4 AZ at TTF -20)
    fig, axs = plt.subplots(1, 2, figsize=(13, 5))
    colors = {"A": "tab:red", "B": "tab:blue", "C": "tab:green"}
    for ax, case in zip(axs, ("1 none", "3 -4 AZ at TTF -20")):
        for cfg in CONFIGS:
            rm = mach[(cfg, case)]["rows"]
            ra = alone[(cfg, case)].rows
            ax.plot([r["tgo"] for r in rm], [r["yaw"] for r in rm], ".-", color=colors[cfg], ms=4,
                    label=f"{cfg} machine")
            ax.plot([r["tgo"] for r in ra], [r["cduxd_deg"] for r in ra], "x--", color=colors[cfg], ms=4,
                    lw=0.8, label=f"{cfg} standalone")
        ax.set_xlim(40, 8)
        ax.set_xlabel("tgo of the pass (s)")
        ax.set_ylabel("commanded yaw CDUXD/CPHI OGA (deg, + nose left)")
        ax.set_title(f"yaw per P64 pass, {case}")
        ax.grid(alpha=0.3)
    axs[0].set_ylim(-1, 4)
    axs[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(od / "machine_yaw_per_pass.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main(*sys.argv[1:])
