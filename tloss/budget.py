"""The CPU budget per 2-s guidance cycle, from a run's trace (its ``cpu`` records) and nothing else.

The machine's ledger (executive.accounting) writes one ``cpu`` record per activity and accounting
window: ``(tick, "cpu", name, (level, ticks, window_start, window_end))``, and the ticks of one
window add up to its length.  The runner closes a window at every nominal READACCS time (every 2 s
from t = 2 s), so each window is one guidance cycle: the first window, from the start of the run to
the first READACCS, is a lead-in, and the last one may be cut short by the end of the run.

- ``windows(records) -> [(start, end, {(level, name): ticks})]``: the ledger windows in time order;
- ``budget(records, meta=None) -> dict``: the budget of one run: for each activity (and each level)
  its mean and its largest share of a full cycle, and the margin left (the idle loop's share: its
  mean and its smallest).  Left out of the statistics, and listed in ``left_out``: the lead-in (the
  window from tick 0, when there are others) and any window shorter than a cycle.  A run with no full cycle is budgeted over all its windows;
- ``table(budgets) -> str``: the human table of one or more budgets (one column per TLOSS level),
  rounded to 0.1 % of a cycle;
- ``plot(budgets, path, title)``: the stacked plot of the mean shares against TLOSS (matplotlib);
- ``summary_lines(cpu) -> [str]``: the short rounded budget of the run summary (``tloss run``).

Shares are fractions of a cycle's ticks (0..1) in JSON, at full precision (means are computed
exactly from the integer ticks and rounded once); a level's share is the sum of its activities'
(``EXEC``, the Executive's overhead, is at job level).
"""
from __future__ import annotations

import os
from fractions import Fraction

from executive.clock import TICKS_PER_SECOND

from .errors import InputError
from .metrics import LEVELS, level_word

__all__ = ["windows", "budget", "table", "plot", "summary_lines", "PLOT_ACTIVITIES"]

PLOT_ACTIVITIES = 9
"""The stacked plot draws the largest activities one by one and the rest as 'other' (per level)."""


def windows(records) -> list[tuple[int, int, dict]]:
    """The ledger's windows ``(start, end, {(level, name): ticks})`` in time order."""
    by: dict[tuple[int, int], dict] = {}
    for rec in records:
        if rec[1] != "cpu":
            continue
        level, ticks, start, end = rec[3][:4]
        w = by.setdefault((start, end), {})
        key = (level, rec[2])
        w[key] = w.get(key, 0) + ticks
    return [(s, e, by[(s, e)]) for s, e in sorted(by)]


def _cycle_length(ws, meta) -> int:
    """The guidance cycle in ticks: the header's READACCS period, else the most common window length."""
    period = ((meta or {}).get("checker") or {}).get("machine", {}).get("readaccs_period_ticks")
    if isinstance(period, int) and period > 0:
        return period
    counts: dict[int, int] = {}
    for s, e, _ in ws:
        counts[e - s] = counts.get(e - s, 0) + 1
    return max(counts, key=lambda n: (counts[n], n)) if counts else 0


def _s(tick: int) -> float:
    return tick / TICKS_PER_SECOND


def budget(records, meta: dict | None = None) -> dict:
    """The CPU budget of one run from its trace records (``meta``: the run's header, optional).

    ``{"scenario", "program", "tloss_percent", "seed"`` (from ``meta``), ``"cycle_s"``, ``"cycles"``
    (how many full cycles the statistics are over), ``"left_out"`` [{start_s, end_s, why}],
    ``"activities"`` [{name, level, mean, max, max_at_s, run}] (largest mean first; ``run`` is the
    share of the whole run), ``"levels"`` {word: {mean, max}}, ``"margin"`` {mean, min, min_at_s}}.
    """
    meta = meta or {}
    ws = windows(records)
    if not ws:
        raise InputError("the trace has no cpu records (no CPU ledger): record it again with this version of tloss")
    cycle = _cycle_length(ws, meta)
    used, left_out = [], []
    for w in ws:
        s, e, _ = w
        if s == 0 and len(ws) > 1:
            left_out.append({"start_s": _s(s), "end_s": _s(e), "why": "lead-in before the first READACCS"})
        elif e - s < cycle:
            left_out.append({"start_s": _s(s), "end_s": _s(e), "why": "shorter than a cycle (end of the run)"})
        else:
            used.append(w)
    if not used:                      # a run shorter than a cycle: budget what there is
        used, left_out = ws, []
    run_total: dict = {}
    for _, _, led in ws:
        for k, t in led.items():
            run_total[k] = run_total.get(k, 0) + t
    run_ticks = sum(run_total.values())
    keys = sorted(run_total, key=lambda k: (k[0], k[1]))
    shares = {k: [] for k in keys}
    level_shares = {w: [] for w in LEVELS}
    for s, e, led in used:
        n = e - s
        for k in keys:
            shares[k].append((Fraction(led.get(k, 0), n), s))
        for w in LEVELS:
            level_shares[w].append(Fraction(sum(t for k, t in led.items() if level_word(k[0]) == w), n))
    acts = []
    for k in keys:
        xs = shares[k]
        top = max(xs, key=lambda x: (x[0], -x[1]))
        acts.append({"name": k[1], "level": level_word(k[0]), "mean": float(sum(x for x, _ in xs) / len(xs)),
                     "max": float(top[0]), "max_at_s": _s(top[1]), "run": run_total[k] / run_ticks})
    acts.sort(key=lambda a: (-a["mean"], -a["max"], a["name"]))
    idle = [(Fraction(sum(t for k, t in led.items() if level_word(k[0]) == "idle"), e - s), s) for s, e, led in used]
    low = min(idle, key=lambda x: (x[0], x[1]))
    return {"scenario": meta.get("scenario"), "program": meta.get("program"),
            "tloss_percent": meta.get("tloss_percent"), "seed": meta.get("seed"),
            "cycle_s": _s(cycle), "cycles": len(used), "left_out": left_out,
            "activities": acts,
            "levels": {w: {"mean": float(sum(v) / len(v)), "max": float(max(v))} for w, v in level_shares.items()},
            "margin": {"mean": float(sum(x for x, _ in idle) / len(idle)), "min": float(low[0]),
                       "min_at_s": _s(low[1])}}


def _pc(x: float) -> str:
    """A share as a percentage rounded to 0.1 ('<0.1' for a small non-zero share)."""
    if x == 0:
        return "0"
    if x < 0.0005:
        return "<0.1"
    return f"{100 * x:.1f}"


def _level_label(b: dict) -> str:
    t = b.get("tloss_percent")
    return "TLOSS ?" if t is None else f"TLOSS {float(t):g} %"


def table(budgets: list[dict]) -> str:
    """The budgets as a table: one row per activity (largest mean first), one column per budget
    with the mean and (in brackets) the largest share of a 2-s cycle, in percent; then each level's
    mean, and the margin left (the idle share: its mean and its smallest)."""
    if not budgets:
        return ""
    b0 = budgets[0]
    head = " / ".join(str(b0[k]) for k in ("scenario", "program") if b0.get(k)) or "CPU budget"
    seed = f", seed {b0['seed']}" if b0.get("seed") is not None else ""
    lines = [f"CPU budget: {head}{seed}: % of each {b0['cycle_s']:g}-s guidance cycle, mean (largest)"]
    names: dict[tuple[str, str], float] = {}
    for b in budgets:
        for a in b["activities"]:
            key = (a["name"], a["level"])
            names[key] = max(names.get(key, 0.0), a["mean"])
    rows = sorted(names, key=lambda k: (-names[k], k[0]))
    by = [{(a["name"], a["level"]): a for a in b["activities"]} for b in budgets]
    cells = [[_level_label(b) for b in budgets], [f"{b['cycles']} cycles" for b in budgets]]
    labels = [("activity", "level"), ("", "")]
    for k in rows:
        labels.append(k)
        cells.append([f"{_pc(d[k]['mean'])} ({_pc(d[k]['max'])})" if k in d else "-" for d in by])
    labels.append(("", ""))
    cells.append(["" for _ in budgets])
    for w in LEVELS[:-1]:              # the idle level is the margin, below
        labels.append((f"all {w}", ""))
        cells.append([f"{_pc(b['levels'][w]['mean'])} ({_pc(b['levels'][w]['max'])})" for b in budgets])
    labels.append(("margin left", "idle"))
    cells.append([f"{_pc(b['margin']['mean'])} (min {_pc(b['margin']['min'])})" for b in budgets])
    nw = max(len(n) for n, _ in labels)
    lw = max(len(lv) for _, lv in labels)
    cw = [max(len(r[i]) for r in cells) for i in range(len(budgets))]
    for (n, lv), r in zip(labels, cells):
        line = f"{n:<{nw}}  {lv:<{lw}}" + "".join(f"  {c:>{w}}" for c, w in zip(r, cw))
        lines.append(line.rstrip())
    lines.append("EXEC is the Executive's overhead (job level), DUMMYJOB the idle loop, STOLEN the counter "
                 "cycles (TLOSS)")
    notes = {(o["why"], round(o["start_s"], 3), round(o["end_s"], 3)) for b in budgets for o in b["left_out"]}
    if notes:
        lines.append("left out of the cycles: " + "; ".join(
            f"{s:g}-{e:g} s ({why})" for why, s, e in sorted(notes, key=lambda x: (x[1], x[0]))))
    return "\n".join(lines) + "\n"


def summary_lines(cpu: dict | None, top: int = 5) -> list[str]:
    """The short budget of a run summary: the levels and the ``top`` largest activities, rounded."""
    if not cpu or "by_level" not in cpu:
        return []
    lv = cpu["by_level"]
    acts = cpu.get("by_activity") or []
    shown = ", ".join(f"{a['name']} {_pc(a['share'])}" for a in acts[:top])
    more = f" and {len(acts) - top} more" if len(acts) > top else ""
    return ["cpu budget (% of the run): " + ", ".join(f"{w} {_pc(lv.get(w, 0.0))}" for w in LEVELS),
            f"largest: {shown}{more}"]


def check_plot_target(path: str) -> list[tuple[str, str]]:
    """The files ``--plot path`` writes, refused (InputError) before any run if it cannot be written."""
    from .plot import targets

    out = targets(path)
    for target, _ in out:
        d = os.path.dirname(os.path.abspath(target))
        if not os.path.isdir(d):
            raise InputError(f"--plot: directory {d} does not exist")
        if not os.access(d, os.W_OK):
            raise InputError(f"--plot: directory {d} is not writable")
        if os.path.isdir(target):
            raise InputError(f"--plot: {target} is a directory")
    return out


def _plot_groups(budgets: list[dict]):
    """The stacked series, bottom to top: (label, level, [mean share per budget]): the largest
    activities (PLOT_ACTIVITIES of them, stolen time and the margin always), the rest as
    'other <level>', in level order with the margin (idle) on top."""
    big: dict[tuple[str, str], float] = {}
    for b in budgets:
        for a in b["activities"]:
            k = (a["name"], a["level"])
            big[k] = max(big.get(k, 0.0), a["mean"])
    ranked = sorted(big, key=lambda k: (-big[k], k[0]))
    keep = set(ranked[:PLOT_ACTIVITIES]) | {k for k in big if k[1] in ("stolen", "idle")}
    series: dict[tuple[str, str], list[float]] = {}
    for i, b in enumerate(budgets):
        for a in b["activities"]:
            k = (a["name"], a["level"])
            key = k if k in keep else (f"other {a['level']}", a["level"])
            series.setdefault(key, [0.0] * len(budgets))[i] += a["mean"]
    order = {w: i for i, w in enumerate(LEVELS)}
    keys = sorted(series, key=lambda k: (order.get(k[1], 9), k[0].startswith("other "), -max(series[k]), k[0]))
    return [(("margin left (idle)" if lv == "idle" else n), lv, series[(n, lv)]) for n, lv in keys]


def plot(budgets: list[dict], path: str, title: str = "") -> list[str]:
    """The stacked plot of the mean share of each activity against TLOSS, saved to ``path`` (a name
    with .png, .svg or .pdf, or no suffix for both .png and .svg); returns the files written."""
    targets = check_plot_target(path)
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .plot import save_figure

    groups = _plot_groups(budgets)
    x = [float(b["tloss_percent"]) if b.get("tloss_percent") is not None else float(i)
         for i, b in enumerate(budgets)]
    with matplotlib.rc_context({"svg.hashsalt": "lgc-tloss", "font.size": 9}):
        fig, ax = plt.subplots(figsize=(8, 4.8), dpi=100)
        colors = plt.get_cmap("tab20").colors
        ys = [[100 * v for v in g[2]] for g in groups]
        labels = [f"{n} ({lv})" if lv not in ("idle",) and not n.startswith("other") else n
                  for n, lv, _ in groups]
        cols = ["#9e9e9e" if lv == "stolen" else "#e8e8e8" if lv == "idle" else colors[i % len(colors)]
                for i, (_, lv, _) in enumerate(groups)]
        if len(x) > 1:
            ax.stackplot(x, ys, labels=labels, colors=cols, edgecolor="white", linewidth=0.3)
            ax.set_xlim(min(x), max(x))
        else:
            bottom = 0.0
            for y, lab, c in zip(ys, labels, cols):
                ax.bar(x, y, bottom=bottom, label=lab, color=c, width=4, edgecolor="white", linewidth=0.3)
                bottom += y[0]
            ax.set_xticks(x, [f"{x[0]:g}"])
            ax.set_xlim(x[0] - 4, x[0] + 4)
        ax.set_xlabel("TLOSS (% of processor time stolen)")
        ax.set_ylabel("mean share of a 2-s guidance cycle (%)")
        ax.set_ylim(0, 100)
        h, l = ax.get_legend_handles_labels()
        ax.legend(h[::-1], l[::-1], loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7, frameon=False)
        ax.set_title(title or "where each guidance cycle's processor time goes")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        try:
            written = save_figure(fig, targets)
        finally:
            plt.close(fig)
    return written
