"""The human run summary (rounded, in plain words): alarms and their holders, the budget and DAP lines."""
from __future__ import annotations

from .common import _g, _num, tloss_words

__all__ = ['HOLDERS_SHOWN', 'human_summary', 'dap_line']


def _alarm_line(alarms: list) -> list[str]:
    from ..results import ALARM_WORDS

    if not alarms:
        return ["alarms: none"]
    by: dict[str, list] = {}
    for a in alarms:
        by.setdefault(str(a.get("code")), []).append(a.get("t_s"))
    parts = []
    for code, ts in by.items():
        when = f"at {_num(ts[0], 1)} s" if len(ts) == 1 else f"x{len(ts)}, first at {_num(ts[0], 1)} s"
        parts.append(f"{code} {when}")
    lines = [f"alarms ({len(alarms)}): " + "; ".join(parts)]
    for code in by:
        if code in ALARM_WORDS:
            lines.append(f"  {code}: {ALARM_WORDS[code]}")
    lines += _holders_lines(alarms)
    return lines


HOLDERS_SHOWN = 5
"""Pool alarms whose holders the human summary lists (the JSON has them all)."""


def _holders_lines(alarms: list) -> list[str]:
    """One line per pool alarm (core sets, VACs, waitlist) with who held the pools, the first few."""
    from ..metrics import holders_words

    pool = [a for a in alarms if a.get("holders")]
    lines = []
    for a in pool[:HOLDERS_SHOWN]:
        prog = f" ({a['program']})" if a.get("program") else ""
        lines.append(f"  {a.get('code')} at {_num(a.get('t_s'), 1)} s{prog}: {holders_words(a['holders'])}")
    if len(pool) > HOLDERS_SHOWN:
        lines.append(f"  ... and {len(pool) - HOLDERS_SHOWN} more pool alarms (holders in --json)")
    return lines


def human_summary(s: dict, lateness_test: bool | None = None) -> str:
    """The summary of `tloss run` for people: rounded numbers, plain words (`--json` keeps them all).
    `lateness_test`: whether the program has the 2LATE466 test (None: not known)."""
    from ..results import touchdown_criteria_text, touchdown_exceeded, touchdown_outcome

    g = s.get
    p66 = g("p66") or {}
    lat = p66.get("lateness_s") or {}
    model = g("tloss_model")
    tl = tloss_words(model) if model is not None else f"TLOSS {_g(g('tloss_percent'))} %"
    lines = [f"{g('scenario')} / {g('program')}, {tl}, seed {g('seed')}: {_num(g('sim_end_s'), 1, strip=True)} s simulated"]
    passes = p66.get("servicer_passes") or 0
    if not passes:
        lines.append("P66: no pass ran")
    else:
        s66 = f"P66: {passes} passes, {p66.get('omissions')} omitted, {p66.get('throttlings')} throttlings"
        if lateness_test is False:
            s66 += f" ({g('program')} has no lateness test: no pass can be omitted)"
        else:
            s66 += (f"; lateness (2LATE466 test, TIME - PIPTIME) max {_num(lat.get('max'))} s, "
                    f"mean {_num(lat.get('mean'))} s")
        lines.append(s66)
    phases = g("phases") or []
    if len(phases) > 1:
        lines.append("programs: " + ", ".join(f"{ph['program']} from {_num(ph['t_s'], 1, strip=True)} s"
                                              for ph in phases))
    p63 = g("p63")
    if p63:
        down, sw = p63.get("throttle_down"), p63.get("phase_switch")
        lines.append(f"P63: {p63.get('passes')} passes from P63ZOOM at {_num(p63.get('zoom_s'), 1)} s; throttle-down "
                     + (f"at {_num(down['t_s'], 1)} s" if down else "none")
                     + "; EXTLOGIC's switch to P64 " + (f"on the pass at {_num(sw['t_s'], 1)} s (tgo {_num(sw['tgo_s'], 1)} s), "
                                                          "P64 from the next" if sw else "none"))
    lines += _alarm_line(g("alarms") or [])
    lines.append(f"restarts: {g('restarts')}; most jobs in RODCOMP at once: {g('rodcomp_max_concurrency')}")
    td = g("touchdown")
    if td:
        outcome = touchdown_outcome(td)
        why = touchdown_exceeded(td)
        word = outcome + (f": {', '.join(why)} over the limit" if why else "")
        lines.append(f"touchdown at {_num(td.get('t_s'), 1)} s: vz {_num(td.get('vz_mps'))} m/s, "
                     f"vh {_num(td.get('vh_mps'))} m/s, tilt {_num(td.get('tilt_deg'), 1)} deg ({word})")
        if not passes and not g("p64"):
            lines.append("  P66 never ran: the LM came down on its entry thrust, not under P66")
        lines.append(f"  ({touchdown_criteria_text()})")
    else:
        end = g("end_state")
        if end:
            lines.append(f"touchdown: none before the end of the run; at {_num(end.get('t_s'), 1, strip=True)} s the LM was at "
                         f"{_num(end.get('h_m'), 1)} m, vz {_num(end.get('vz_mps'))} m/s, "
                         f"vh {_num(end.get('vh_mps'))} m/s")
        else:
            lines.append("touchdown: none before the end of the run")
    cpu = g("cpu") or {}

    def pc(x):
        return "?" if x is None else f"{100 * x:.1f} %"

    lines.append(f"cpu: busy {pc(cpu.get('busy'))}, idle {pc(cpu.get('idle'))}, "
                 f"stolen {pc(cpu.get('stolen'))}; largest throttle step "
                 f"{_num((g('throttle') or {}).get('max_step_pct'), 1)} %")
    lines += _budget_lines(cpu)
    dap = g("dap")
    if dap:
        lines.append(dap_line(dap, g("sim_end_s")))
    return "\n".join(lines) + "\n"


def _budget_lines(cpu) -> list:
    from ..budget import summary_lines

    return summary_lines(cpu)


def _lateness_test(cfg) -> bool | None:
    """Whether the run's program (with its padload overrides) has the 2LATE466 lateness test."""
    try:
        from ..recording import checker_section

        return bool(checker_section(cfg)["promises"]["lateness_test"])
    except Exception:  # a stand-in runner's config, or no such program: not known
        return None


def dap_line(dap: dict, sim_end_s) -> str:
    """The DAP summary in one line: passes and their cost, T6RUPTs and jet firings (per minute), GTS, overruns."""
    minutes = (sim_end_s or 0.0) / 60.0

    def per_min(n):
        return f"{n / minutes:.0f}/min" if minutes > 0 else "?"

    def r(x):
        return "?" if x is None else f"{x:.0f}"

    return (f"DAP: {dap.get('passes')} passes of {r(dap.get('mct_min'))}-{r(dap.get('mct_max'))} MCT "
            f"(mean {r(dap.get('mct_mean'))}), {dap.get('gts_passes')} on the trim gimbal; "
            f"{dap.get('t6rupts')} T6RUPTs ({per_min(dap.get('t6rupts', 0))}), {dap.get('rcs_firings')} jet "
            f"firings ({per_min(dap.get('rcs_firings', 0))}); overruns {dap.get('overruns')}")
