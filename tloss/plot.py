"""The sweep plot: P66 omission rate, alarms, restarts and touchdown outcome against TLOSS
(matplotlib, Agg backend; see ``plot_regime``).

The format follows the file name (.png, .svg, .pdf); a name without a suffix writes both a .png
and a .svg.  SVG output is deterministic (fixed hash salt, no date).
"""
from __future__ import annotations

import os

from .atomic import atomic_path
from .errors import InputError

FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def targets(path: str) -> list[tuple[str, str]]:
    root, ext = os.path.splitext(path)
    if not ext:
        return [(path + ".png", "png"), (path + ".svg", "svg")]
    if ext.lower() not in FORMATS:
        raise InputError(f"--plot: {path}: use a .png, .svg or .pdf name (or no suffix for both)")
    return [(path, FORMATS[ext.lower()])]


def _per_run(rows) -> dict[float, list[dict]]:
    """Per TLOSS level, each successful run's own figures (for the spread over seeds)."""
    by: dict[float, list[dict]] = {}
    for r in rows or []:
        if r.get("status") != "ok":
            continue
        passes = int(r.get("p66.servicer_passes") or 0)
        om = int(r.get("p66.omissions") or 0)
        n1466 = int(r.get("alarm_01466_count") or 0)
        outcome = r.get("touchdown.outcome") or "none"
        by.setdefault(float(r["tloss_percent"]), []).append({
            "rate": 100 * om / passes if passes else None, "passes": passes,
            "a1466": n1466, "other": int(r.get("alarm_count") or 0) - n1466,
            "restarts": int(r.get("restarts") or 0),
            "outcome": "entry" if outcome == "soft" and passes == 0 else outcome})
    return by


OUTCOMES = (("soft", "soft touchdown under P66", "tab:green", None),
            ("entry", "touchdown on the entry thrust (P66 never ran)", "tab:olive", "//"),
            ("hard", "hard touchdown", "tab:red", None),
            ("none", "no touchdown in the run", "lightgrey", None))
BARS = (("a1466", "alarm 01466 per run", "tab:blue"), ("other", "other alarms per run", "tab:green"),
        ("restarts", "restarts per run", "tab:purple"))


def plot_series(reg: dict, rows=None) -> dict:
    """What ``plot_regime`` draws, as numbers: ``x`` (the levels), ``step`` (the smallest level
    spacing), ``rate`` / ``rate_lo`` / ``rate_hi`` (omission rate %, mean and min..max over seeds;
    None where no P66 pass ran), ``seeds`` ([(x, rate)] of every run), ``no_pass`` (the levels where
    no P66 pass ran), ``bars`` {key: {"x", "mean", "lo", "hi"}} for 01466, other alarms and restarts
    per run (each series shifted by a third of a bar slot, so no two coincide) and ``outcomes``
    {soft, entry, hard, none: share of runs per level}, ``phases`` (the most onset phases at a level)
    and ``fractions`` {omission, 01466, restart, lockout: share of runs per level showing it, None
    where no run succeeded}: with several phases a fourth panel draws them (the spread over phases)."""
    lv = reg["levels"]
    x = [l["tloss_percent"] for l in lv]
    runs = _per_run(rows)
    n_ok = [max(1, l["runs"] - l["failed"]) for l in lv]
    gaps = [b - a for a, b in zip(x, x[1:]) if b > a]
    step = min(gaps) if gaps else 1.0
    rate = [None if l["omission_rate"] is None else 100 * l["omission_rate"] for l in lv]

    def spread(key, i, mean):
        vals = [r[key] for r in runs.get(x[i], []) if r[key] is not None]
        return (min(vals), max(vals)) if vals else (mean, mean)

    out = {"x": x, "step": step, "rate": rate,
           "phases": max((l.get("phases", 1) for l in lv), default=1),
           "fractions": {key: [(l.get("fractions") or {}).get(key) for l in lv]
                         for key in ("omission", "01466", "restart", "lockout")},
           "rate_lo": [spread("rate", i, rate[i])[0] for i in range(len(x))],
           "rate_hi": [spread("rate", i, rate[i])[1] for i in range(len(x))],
           "seeds": [(t, r["rate"]) for t in x for r in runs.get(t, []) if r["rate"] is not None],
           "several_seeds": any(len(runs.get(t, [])) > 1 for t in x),
           "no_pass": [l["tloss_percent"] for l in lv if l["passes"] == 0 and l["runs"] > l["failed"]],
           "bars": {}, "outcomes": {}}
    means = {"a1466": [l["alarm_01466"] / n for l, n in zip(lv, n_ok)],
             "other": [sum(l["other_alarms"].values()) / n for l, n in zip(lv, n_ok)],
             "restarts": [l["restarts"] / n for l, n in zip(lv, n_ok)]}
    w = step * 0.8 / len(BARS)
    for k, (key, _, _) in enumerate(BARS):
        mean = means[key]
        out["bars"][key] = {"x": [t + (k - 1) * w for t in x], "width": w, "mean": mean,
                            "lo": [spread(key, i, mean[i])[0] for i in range(len(x))],
                            "hi": [spread(key, i, mean[i])[1] for i in range(len(x))]}
    for key, _, _, _ in OUTCOMES:
        share = []
        for i, l in enumerate(lv):
            rs = runs.get(x[i])
            if rs:
                share.append(sum(1 for r in rs if r["outcome"] == key) / len(rs))
            else:        # no rows: the level's outcome counts (soft where no pass ran is 'entry')
                td = l.get("touchdown") or {}
                soft = td.get("soft", 0)
                k = {"soft": 0 if l["passes"] == 0 else soft, "entry": soft if l["passes"] == 0 else 0,
                     "hard": td.get("hard", 0), "none": td.get("none", 0)}[key]
                share.append(k / (sum(td.values()) or 1))
        out["outcomes"][key] = share
    return out


def plot_regime(reg: dict, path, title: str = "", rows=None) -> list[str]:
    """Draw once, save to `path` (a name or a list of names; see ``targets``).

    Three panels against TLOSS (four with several onset phases: the second is then ``_phase_panel``,
    the share of phases showing each condition): (1) the P66 omission rate, the mean over seeds with the spread
    (min..max over seeds) shaded and each seed's rate as a dot; levels where no P66 pass ran are
    marked (a grey band and a cross), not left out; the thresholds as vertical lines; (2) alarm 01466,
    other alarms and restarts per run as side-by-side bars (never on top of one another), with the
    min..max over seeds as error bars; (3) the touchdown outcome, the share of runs soft (under P66),
    soft on the entry thrust (P66 never ran), hard or none.  `rows` (tloss.results rows) give the
    per-seed figures; without them the level means of `reg` are drawn."""
    paths = [path] if isinstance(path, str) else list(path)
    all_targets = [t for p in paths for t in targets(p)]
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    th = reg["thresholds"]
    ps = plot_series(reg, rows)
    x, step, no_pass = ps["x"], ps["step"], ps["no_pass"]
    nan = float("nan")
    rate = [nan if v is None else v for v in ps["rate"]]

    with matplotlib.rc_context({"svg.hashsalt": "lgc-tloss", "font.size": 9}):
        if ps["phases"] > 1:
            fig, (ax, axp, ax2, ax3) = plt.subplots(4, 1, figsize=(8, 11.5), dpi=100, sharex=True,
                                                    gridspec_kw={"height_ratios": [3, 2, 2, 1.3]})
            _phase_panel(axp, ps, th)
        else:
            fig, (ax, ax2, ax3) = plt.subplots(3, 1, figsize=(8, 9), dpi=100, sharex=True,
                                               gridspec_kw={"height_ratios": [3, 2, 1.3]})
        # (1) omission rate
        if ps["several_seeds"]:
            lo = [nan if v is None else v for v in ps["rate_lo"]]
            hi = [nan if v is None else v for v in ps["rate_hi"]]
            over = "phases and seeds" if ps["phases"] > 1 else "seeds"
            ax.fill_between(x, lo, hi, color="tab:red", alpha=0.2, lw=0, label=f"spread over {over} (min..max)")
            ax.plot([p[0] for p in ps["seeds"]], [p[1] for p in ps["seeds"]], ".", color="tab:red", ms=2,
                    alpha=0.5, label="one run (a phase and seed)" if ps["phases"] > 1 else "one seed")
        ax.plot(x, rate, "o-", color="tab:red", ms=3, label="P66 passes omitted (%), pooled over "
                + ("phases and seeds" if ps["phases"] > 1 else "seeds"))
        for t in no_pass:
            ax.axvspan(t - step / 2, t + step / 2, color="grey", alpha=0.15, lw=0)
        if no_pass:
            ax.plot(no_pass, [0] * len(no_pass), "x", color="dimgrey", ms=6, label="no P66 pass ran")
        ax.set_ylabel("omitted P66 passes (%)")
        ax.set_ylim(-5, 105)
        styles = {"first_omission": ("first omission", "tab:orange"),
                  "first_01466": ("first 01466", "tab:blue"), "lockout": ("lock-out", "black")}
        for key, (label, color) in styles.items():
            t = th[key]["first"]
            if t is not None:
                for a in (ax, ax2, ax3):
                    a.axvline(t, color=color, lw=0.8, ls="-.")
                ax.annotate(f"{label}\n{t:g} %", (t, 100), xytext=(3, -4), textcoords="offset points",
                            fontsize=7, va="top", color=color)
        ax.legend(loc="center left", fontsize=7, frameon=False)
        ax.set_title(title or "P66 omissions, alarms and touchdowns against TLOSS")
        ax.grid(alpha=0.3)
        # (2) alarms and restarts per run: side-by-side bars
        for key, label, color in BARS:
            b = ps["bars"][key]
            err = None
            if ps["several_seeds"]:
                err = [[m - lo for m, lo in zip(b["mean"], b["lo"])], [hi - m for m, hi in zip(b["mean"], b["hi"])]]
            ax2.bar(b["x"], b["mean"], width=b["width"], color=color, label=label, yerr=err,
                    error_kw={"elinewidth": 0.6, "capsize": 0, "ecolor": "black"})
        ax2.set_ylabel("per run (mean; bars: min..max)")
        ax2.set_ylim(bottom=0)
        ax2.legend(loc="upper left", fontsize=7, frameon=False)
        ax2.grid(alpha=0.3, axis="y")
        # (3) touchdown outcome: share of runs
        bottom = [0.0] * len(x)
        for key, label, color, hatch in OUTCOMES:
            share = ps["outcomes"][key]
            ax3.bar(x, share, width=step * 0.8, bottom=bottom, color=color, hatch=hatch, label=label,
                    edgecolor="white" if hatch is None else "dimgrey", lw=0.3)
            bottom = [b + v for b, v in zip(bottom, share)]
        ax3.set_ylim(0, 1)
        ax3.set_ylabel("share of runs")
        ax3.set_xlabel("TLOSS (% of processor time stolen)")
        ax3.legend(loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=2, fontsize=7, frameon=False)
        fig.tight_layout()
        try:
            written = save_figure(fig, all_targets)
        finally:
            plt.close(fig)
    return written


PHASE_LINES = (("omission", "an omission", "tab:red", "o-"), ("01466", "a 01466", "tab:blue", "s-"),
               ("restart", "a restart", "tab:purple", "^-"), ("lockout", "lock-out", "black", "x-"))


def _phase_panel(ax, ps, th) -> None:
    """The spread over onset phases: per level, the share of runs (phases x seeds) that show an
    omission, a 01466, a restart and lock-out; the pooled thresholds (some phase / every phase)
    as the ends of a bar under each line."""
    x = ps["x"]
    nan = float("nan")
    pooled = th.get("pooled") or {}
    for k, (key, label, color, style) in enumerate(PHASE_LINES):
        share = [nan if v is None else 100 * v for v in ps["fractions"][key]]
        band = pooled.get(key) or {}
        a, b = band.get("any"), band.get("all")
        words = ("" if a is None else f": some phase {a:g} %, every phase "
                 + ("never" if b is None else f"{b:g} %"))
        ax.plot(x, share, style, color=color, ms=3, lw=1, label=f"{label}{words}")
        if a is not None:
            y = -4 - 3 * k
            ax.plot([a, b if b is not None else x[-1]], [y, y], color=color, lw=2,
                    ls="-" if b is not None else ":")
    ax.set_ylabel(f"share of runs (%)\n({ps['phases']} onset phases)")
    ax.set_ylim(-18, 105)
    ax.legend(loc="center left", fontsize=7, frameon=False)
    ax.grid(alpha=0.3)


def save_figure(fig, all_targets) -> list[str]:
    """Save a matplotlib figure to every ``(path, format)`` of ``all_targets`` (see ``targets``),
    each atomically, without dates (SVG and PDF output is deterministic); returns the paths."""
    written = []
    for target, kind in all_targets:
        d = os.path.dirname(os.path.abspath(target))
        if not os.path.isdir(d):
            raise InputError(f"--plot: directory {d} does not exist")
        meta = {"Date": None} if kind == "svg" else ({"CreationDate": None} if kind == "pdf" else {})
        with atomic_path(target) as tmp:
            with open(tmp, "wb") as f:
                fig.savefig(f, format=kind, metadata=meta)
        written.append(target)
    return written
