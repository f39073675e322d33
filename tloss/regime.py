"""The regime table of a TLOSS sweep: per TLOSS level the omission rate, 01466 count, restarts
and touchdown outcome, with the thresholds called out.

Thresholds (over the levels of the grid, successful runs only):

- *first omission*: the lowest level at which some run omitted at least one P66 pass;
- *first 01466*: the lowest level at which some run raised alarm 01466;
- *lock-out*: the lowest level at which every lateness test of every run was an omission
  (omission rate 1; a level with no lateness test at all does not count).

Each threshold also has a *sustained* value: the lowest level from which the condition holds at
every higher level of the grid too (None if it does not hold at the top level); for the two
omission thresholds, levels at which no lateness test was made at all are skipped there.  When the two
differ the behaviour is not monotonic in TLOSS, and the table says so.
"""
from __future__ import annotations

from collections import Counter

from .results import ALARM_WORDS, touchdown_criteria_text, touchdown_exceeded


def _f(x):
    return None if x is None else float(x)


def levels(rows: list[dict]) -> list[dict]:
    """Aggregate flat result rows (see tloss.results) per TLOSS level, in increasing TLOSS."""
    by: dict[float, list[dict]] = {}
    for r in rows:
        by.setdefault(float(r["tloss_percent"]), []).append(r)
    out = []
    for t in sorted(by):
        rs = by[t]
        ok = [r for r in rs if r.get("status") == "ok"]
        passes = sum(int(r.get("p66.servicer_passes") or 0) for r in ok)
        om = sum(int(r.get("p66.omissions") or 0) for r in ok)
        n1466 = sum(int(r.get("alarm_01466_count") or 0) for r in ok)
        other = Counter()
        for r in ok:
            for c in (r.get("alarms") or "").split():
                if c != "01466":
                    other[c] += 1
        outcomes = Counter(r.get("touchdown.outcome") or "none" for r in ok)
        exceeded = Counter(w for r in ok if r.get("touchdown.outcome") == "hard"
                           for w in touchdown_exceeded({k: r.get(f"touchdown.{k}")
                                                        for k in ("vz_mps", "vh_mps", "tilt_deg")}))
        vz = [abs(float(r["touchdown.vz_mps"])) for r in ok if r.get("touchdown.vz_mps") is not None]
        out.append({
            "tloss_percent": t,
            "runs": len(rs),
            "failed": len(rs) - len(ok),
            "passes": passes,
            "omissions": om,
            "omission_rate": (om / passes) if passes else None,
            "runs_with_omission": sum(1 for r in ok if int(r.get("p66.omissions") or 0) > 0),
            "alarm_01466": n1466,
            "runs_with_01466": sum(1 for r in ok if int(r.get("alarm_01466_count") or 0) > 0),
            "other_alarms": dict(sorted(other.items())),
            "restarts": sum(int(r.get("restarts") or 0) for r in ok),
            "touchdown": dict(sorted(outcomes.items())),
            "touchdown_exceeded": dict(sorted(exceeded.items())),
            "max_abs_vz_mps": max(vz) if vz else None,
            "lockout": bool(ok) and passes > 0 and all(
                int(r.get("p66.servicer_passes") or 0) > 0
                and int(r.get("p66.omissions") or 0) >= int(r.get("p66.servicer_passes") or 0)
                for r in ok),
        })
    return out


def _thresh(lv: list[dict], pred, needs_tests: bool) -> dict:
    """First level where pred holds, and the level from which it holds at every higher level.
    With `needs_tests`, levels without a single lateness test (or without a successful run) say
    nothing either way and are skipped for the sustained value."""
    def defined(l):
        return bool(l["runs"] - l["failed"]) and (l["passes"] > 0 or not needs_tests)

    first = next((l["tloss_percent"] for l in lv if defined(l) and pred(l)), None)
    sustained = None
    for l in reversed(lv):
        if not defined(l):
            continue
        if not pred(l):
            break
        sustained = l["tloss_percent"]
    return {"first": first, "sustained": sustained}


def thresholds(lv: list[dict]) -> dict:
    return {
        "first_omission": _thresh(lv, lambda l: l["omissions"] > 0, True),
        "first_01466": _thresh(lv, lambda l: l["alarm_01466"] > 0, False),
        "lockout": _thresh(lv, lambda l: l["lockout"], True),
    }


def regime(rows: list[dict]) -> dict:
    lv = levels(rows)
    return {"levels": lv, "thresholds": thresholds(lv)}


def _pct(x) -> str:
    if x is None:
        return "-"
    s = f"{x:.6f}".rstrip("0").rstrip(".")
    return s


def _outcome(td: dict, exceeded: dict | None = None) -> str:
    """The touchdown cell: 'soft', 'hard:vh' (the criteria broken), or counts 'soft:2 hard:1'."""
    if not td:
        return "-"
    order = ["|vz|", "|vh|", "tilt"]
    why = ",".join(w.strip("|") for w in sorted(exceeded or {}, key=lambda w: order.index(w) if w in order else 9))
    if len(td) == 1:
        k = next(iter(td))
        return f"{k}:{why}" if k == "hard" and why else k
    return " ".join(f"{k}:{v}" for k, v in td.items())


LABELS = {"first_omission": "first omission", "first_01466": "first 01466", "lockout": "lock-out"}


def render(reg: dict, title: str = "") -> str:
    """The regime table as plain text, at most 100 columns wide."""
    lv, th = reg["levels"], reg["thresholds"]
    marks: dict[float, list[str]] = {}
    for key, label in LABELS.items():
        if th[key]["first"] is not None:
            marks.setdefault(th[key]["first"], []).append(label)
    lines = []
    if title:
        lines.append(title)
    hdr = (f"{'TLOSS %':>7} {'runs':>4} {'passes':>6} {'omitted':>7} {'rate':>6} {'01466':>5} "
           f"{'other alarms':<12} {'rstrt':>5} {'touchdown':<12} {'|vz| m/s':>8}  regime")
    lines.append(hdr)
    lines.append("-" * len(hdr))
    for l in lv:
        rate = "-" if l["omission_rate"] is None else f"{100 * l['omission_rate']:5.1f}%"
        other = ",".join(f"{c}x{n}" if n > 1 else c for c, n in l["other_alarms"].items()) or "-"
        if len(other) > 12:
            other = other[:11] + "+"
        td = _outcome(l["touchdown"], l.get("touchdown_exceeded"))
        if l["failed"]:
            td = f"{td} ({l['failed']} failed)" if td != "-" else f"{l['failed']} failed"
        vz = "-" if l["max_abs_vz_mps"] is None else f"{l['max_abs_vz_mps']:.2f}"
        m = marks.get(l["tloss_percent"])
        lines.append(
            f"{_pct(l['tloss_percent']):>7} {l['runs']:>4} {l['passes']:>6} {l['omissions']:>7} "
            f"{rate:>6} {l['alarm_01466']:>5} {other:<12} {l['restarts']:>5} {td:<12} {vz:>8}"
            + (f"  <- {', '.join(m)}" if m else ""))
    lines.append("")
    lines.append("passes: P66 passes (servicer_passes in the JSON), each making the 2LATE466 lateness test where")
    lines.append("the program has one; omitted: passes that failed it; rate = omitted / passes")
    lines.append(f"touchdown {touchdown_criteria_text()}")
    lines.append("(hard:vh names the criteria a hard touchdown broke; |vz| m/s: the largest at the level)")
    codes = sorted({c for l in lv for c in l["other_alarms"]} | ({"01466"} if any(l["alarm_01466"] for l in lv) else set()))
    for c in codes:
        if c in ALARM_WORDS:
            lines.append(f"{c}: {ALARM_WORDS[c]}")
    none = [l["tloss_percent"] for l in lv if l["passes"] == 0 and l["runs"] > l["failed"]]
    if none:
        lines.append(f"no P66 pass ran at: {_ranges(none, [l['tloss_percent'] for l in lv])} % TLOSS "
                     "(a touchdown there came on the entry thrust, not under P66)")
    for key, label in LABELS.items():
        t = th[key]
        if t["first"] is None:
            lines.append(f"{label + ':':<16} not reached in this grid")
            continue
        s = f"{label + ':':<16} {_pct(t['first'])} % TLOSS"
        if t["sustained"] is None:
            s += " (not sustained up to the top of the grid)"
        elif t["sustained"] != t["first"]:
            s += f" (intermittent; sustained from {_pct(t['sustained'])} %)"
        lines.append(s)
    return "\n".join(lines) + "\n"


def _ranges(vals: list[float], grid: list[float]) -> str:
    """'52-60, 64' for values that are runs of consecutive grid levels."""
    idx = [grid.index(v) for v in vals]
    parts, start = [], 0
    for i in range(1, len(idx) + 1):
        if i == len(idx) or idx[i] != idx[i - 1] + 1:
            a, b = vals[start], vals[i - 1]
            parts.append(_pct(a) if a == b else f"{_pct(a)}-{_pct(b)}")
            start = i
    return ", ".join(parts)
