"""The sweep plot: P66 omission rate and alarms against TLOSS (matplotlib, Agg backend).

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


def plot_regime(reg: dict, path, title: str = "") -> list[str]:
    """Draw once, save to `path` (a name or a list of names; see ``targets``)."""
    paths = [path] if isinstance(path, str) else list(path)
    all_targets = [t for p in paths for t in targets(p)]
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    lv, th = reg["levels"], reg["thresholds"]
    x = [l["tloss_percent"] for l in lv]
    rate = [float("nan") if l["omission_rate"] is None else 100 * l["omission_rate"] for l in lv]
    n_ok = [max(1, l["runs"] - l["failed"]) for l in lv]
    a1466 = [l["alarm_01466"] / n for l, n in zip(lv, n_ok)]
    other = [sum(l["other_alarms"].values()) / n for l, n in zip(lv, n_ok)]
    restarts = [l["restarts"] / n for l, n in zip(lv, n_ok)]
    with matplotlib.rc_context({"svg.hashsalt": "lgc-tloss", "font.size": 9}):
        fig, ax = plt.subplots(figsize=(8, 4.8), dpi=100)
        ax.plot(x, rate, "o-", color="tab:red", ms=3, label="P66 passes omitted (%)")
        ax.set_xlabel("TLOSS (% of processor time stolen)")
        ax.set_ylabel("omitted passes (%)", color="tab:red")
        ax.set_ylim(-3, 103)
        ax2 = ax.twinx()
        ax2.step(x, a1466, where="mid", color="tab:blue", label="alarm 01466 per run")
        ax2.step(x, other, where="mid", color="tab:green", ls="--", label="other alarms per run")
        ax2.step(x, restarts, where="mid", color="tab:purple", ls=":", label="restarts per run")
        ax2.set_ylabel("alarms / restarts per run")
        ax2.set_ylim(bottom=0)
        styles = {"first_omission": ("first omission", "tab:orange"),
                  "first_01466": ("first 01466", "tab:blue"), "lockout": ("lock-out", "black")}
        for key, (label, color) in styles.items():
            t = th[key]["first"]
            if t is not None:
                ax.axvline(t, color=color, lw=0.8, ls="-.")
                ax.annotate(f"{label}\n{t:g} %", (t, 100), xytext=(3, -4), textcoords="offset points",
                            fontsize=7, va="top", color=color)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4,
                  fontsize=7, frameon=False)
        ax.set_title(title or "P66 omissions and alarms against TLOSS")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        try:
            written = save_figure(fig, all_targets)
        finally:
            plt.close(fig)
    return written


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
