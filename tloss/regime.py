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

Onset phases (``tloss sweep --phases N``, issue 14): a level holds one run per phase (and seed).
Per level, ``phases`` is the number of distinct onsets and ``fractions`` the share of the level's
successful runs (phases x seeds) that show each condition: ``omission`` (at least one P66 pass
omitted), ``01466`` (at least one alarm 01466), ``restart`` (at least one software restart) and
``lockout`` (the run made at least one lateness test and every one was an omission).  The *pooled*
thresholds (``thresholds["pooled"]``) are, for each of the four, ``any``: the lowest level at which
some run (some phase) shows it, and ``all``: the lowest level at which every successful run (every
phase) does; a level without a successful run counts for neither.  ``all`` above ``any`` is the band of
TLOSS over which the outcome depends on where in the 2-s cycle the time loss began.
"""
from __future__ import annotations

from collections import Counter

from .results import ALARM_WORDS, touchdown_criteria_text, touchdown_exceeded


def _f(x):
    return None if x is None else float(x)


def _locked_out(r: dict) -> bool:
    passes = int(r.get("p66.servicer_passes") or 0)
    return passes > 0 and int(r.get("p66.omissions") or 0) >= passes


CONDITIONS = {
    "omission": lambda r: int(r.get("p66.omissions") or 0) > 0,
    "01466": lambda r: int(r.get("alarm_01466_count") or 0) > 0,
    "restart": lambda r: int(r.get("restarts") or 0) > 0,
    "lockout": _locked_out,
}
"""What a single run shows, for the per-level fractions and the pooled thresholds."""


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
        shows = {key: sum(1 for r in ok if test(r)) for key, test in CONDITIONS.items()}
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
            "phases": len({r.get("onset_s") for r in rs}),
            "runs_with_restart": shows["restart"],
            "runs_locked_out": shows["lockout"],
            "fractions": {key: (n / len(ok) if ok else None) for key, n in shows.items()},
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


def pooled(lv: list[dict]) -> dict:
    """Per condition, the lowest level at which some run shows it (``any``) and at which every
    successful run does (``all``); None where no level of the grid does."""
    out = {}
    for key in CONDITIONS:
        fr = [(l["tloss_percent"], l["fractions"][key]) for l in lv if l["fractions"][key] is not None]
        out[key] = {"any": next((t for t, f in fr if f > 0), None),
                    "all": next((t for t, f in fr if f == 1), None)}
    return out


def first_alarms(rows: list[dict]) -> dict:
    """Per alarm code raised in some successful run, as ``pooled`` gives per condition: the lowest TLOSS %
    at which some run raised it (``any``) and at which every successful run of a level did (``all``, or
    None), from the rows' ``alarms``; in the order the codes begin.  It says which alarm each kind of
    overload begins with (a restart column alone mixes a 31201, a 31210 and the DAP's 32000)."""
    by_level: dict[float, list[set]] = {}
    for r in rows:
        if r.get("status") != "ok":
            continue
        by_level.setdefault(float(r["tloss_percent"]), []).append(set(str(r.get("alarms") or "").split()))
    out: dict[str, dict] = {}
    for t in sorted(by_level):
        runs = by_level[t]
        for code in set().union(*runs):
            d = out.setdefault(code, {"any": t, "all": None})
            if d["all"] is None and all(code in c for c in runs):
                d["all"] = t
    return dict(sorted(out.items(), key=lambda kv: (kv[1]["any"], kv[0])))


def thresholds(lv: list[dict]) -> dict:
    return {
        "first_omission": _thresh(lv, lambda l: l["omissions"] > 0, True),
        "first_01466": _thresh(lv, lambda l: l["alarm_01466"] > 0, False),
        "lockout": _thresh(lv, lambda l: l["lockout"], True),
        "pooled": pooled(lv),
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
    if max((l["phases"] for l in lv), default=1) > 1:
        lines.append("")
        lines += phase_table(reg)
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


POOLED_LABELS = {"omission": "an omission", "01466": "a 01466", "restart": "a restart", "lockout": "lock-out"}


def phase_table(reg: dict) -> list[str]:
    """The per-level share of phases (runs) showing each condition, and the pooled thresholds."""
    lv, pl = reg["levels"], reg["thresholds"]["pooled"]
    n = max(l["phases"] for l in lv)
    hdr = f"{'TLOSS %':>7} {'phases':>6} {'runs':>4}  {'omission':>8} {'01466':>6} {'restart':>7} {'lock-out':>8}"
    out = [f"share of the runs ({n} TLOSS onset phases over the 2-s cycle, x seeds) showing each:", hdr,
           "-" * len(hdr)]
    for l in lv:
        f = l["fractions"]
        cells = ["-" if f[k] is None else f"{100 * f[k]:.0f}%" for k in CONDITIONS]
        out.append(f"{_pct(l['tloss_percent']):>7} {l['phases']:>6} {l['runs']:>4}  {cells[0]:>8} {cells[1]:>6} "
                   f"{cells[2]:>7} {cells[3]:>8}")
    out.append("pooled thresholds (lowest level at which some phase / every phase shows it):")
    for key, label in POOLED_LABELS.items():
        a, b = pl[key]["any"], pl[key]["all"]
        some = "never" if a is None else f"{_pct(a)} %"
        every = "never" if b is None else f"{_pct(b)} %"
        out.append(f"  {label + ':':<13} some phase {some:<8} every phase {every}")
    return out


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
