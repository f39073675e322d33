"""Reference closed-loop driver: P66 flown with IDEAL timing (every pass exactly on time).

This is the call sequence the Executive replicates (luminary_scheduling.md 5.9 and its Errata "Order of
operations in one on-time LM131R1 P66 pass"), with fixed, small, estimated computation offsets.  Times are
relative to the READACCS of the cycle, t0 = 2k s (k = 1, 2, ...; the run starts at t = 0 with the state
navigated and the PIPAs zeroed, P64 having just ended):

  every 0.1 s at t0 + DAP_PHASE + 0.1 j : DAP pass   lm.dap_pass()         (CDUD += DELCDU, jets)
  t0                 READACCS task      piparead(e, lm.pipa_counts(), t0, lm.cdus()); lm.zero_pipas()
  t0 + T_NAV         SERVICER job       average_g(e, pad); [ideal_r12(e, pad, lm)]; copycycl(e, pad)
                     LUNLAND/GUILDENSTERN: first pass -> startp66(e, pad); RODFLAG clear -> strtp66a(e, pad)
                     (the STOPRATE inside is also applied to the DAP: lm.dap_stoprate())
  t0 + T_P66         P66                lateness_ok(now, e.PIPTIME, pad) (else omit_pass -> no HZ, no ROD)
                                        mpac = p66hz_command(e, pad)          [PRIO20, interpretive]
                                        (PRIOCHNG 21) mpac = p66hz_limit(e, pad, mpac)
  t0 + T_CDUW        P66A/CDUWHZ        out = p66a_cduwhz(e, pad, mpac, lm.cdus(), lm.cdud(), ...)
                                        lm.dap_load(out["cmd"]) ; out["dapidler"] -> lm.dap_idle()
                     P66VERT            RODTASK scheduled for t0 + T_CDUW + 1 s
  t0 + T_ROD         RODCOMP (SERVICER) (PRIOCHNG 23) rodcomp_clicks(e, pad, auto_throttle)
                                        mpac = rodcompa(e, pad, lm.pipa_counts(), now)   [INHINT]
  t0 + T_ROD + T_EQ                     am = rodcomp_equations(e, pad, lm.cdus(), mpac)  [interpretive]
                                        pulses, fc = throttle(e, pad, now, am); lm.thrust_pulses(pulses)
                                        incr_cntthrot(e)                                  (then V06N60)
  t0 + T_CDUW + 1 + (T_ROD - T_CDUW)   ROD job: RODCOMP again (clicks, rodcompa, equations, throttle)

Luminary 131 (no P66HZ): the HZ steps are skipped and the crew holds attitude (attitude hold: the
revision's capability crew_holds_attitude, applied by guidance/initial.py).
``run_p66`` returns the touchdown record and a trace; it is also the harness of the closed-loop tests.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field

from .erasable import Erasable
from .initial import flight_state
from .padload import load_pad
from . import lr
from .servicer import piparead, average_g, copycycl
from .p66 import (startp66, strtp66a, lateness_ok, omit_pass, p66hz_command, p66hz_limit, p66a_cduwhz,
                  rodcomp_clicks, rodcompa, rodcomp_equations, incr_cntthrot)
from .throttle import throttle
from .plant.lm import LM

__all__ = ["run_p66", "ideal_r12", "RunResult", "cs", "DAP_PHASE", "T_NAV", "T_P66", "T_CDUW", "T_ROD", "T_EQ"]

DAP_PHASE = 0.07   # s, READACCS nudges TIME5 so a PAXIS rupt follows ~70 ms later (SERVICER p.853)
T_NAV = 0.20       # s, SERVICER navigation done (estimated)
T_P66 = 0.25       # s, P66 entry / lateness test (estimated)
T_CDUW = 0.30      # s, FINDCDUW output available to the DAP (estimated)
T_ROD = 0.35       # s, RODCOMPA PIPA snapshot of the SERVICER pass (estimated)
T_EQ = 0.05        # s, RODCOMP interpretive part + THROTTLE (Memo 143: vertical channel ~300 ms incl. HZ)


def cs(t_s: float) -> int:
    """Seconds -> integer centiseconds (TIME2/TIME1)."""
    return int(round(t_s * 100.0))


@dataclass
class RunResult:
    touchdown: dict | None
    contact: dict | None
    trace: dict = field(default_factory=dict)
    erasable: Erasable | None = None
    lm: LM | None = None
    alarms: list = field(default_factory=list)


def ideal_r12(e, pad, lm) -> None:
    """R12 with ideal timing (guidance/lr.py, LM131R1's order): the altitude read just before this pass,
    the velocity read of the next VSELECT axis at PIPTIME1 (RDGIMS then: LRVTIME = PIPTIME1, PIPTEM = the
    PIPA reading, the CDUs of PIPTIME1), both stored as LRHJOB/LRVJOB do, then both parts of R12."""
    lr.store_altitude(e, lm.radar("altitude"))
    lr.rdgims(e, e.PIPTIME1, e.CDUTEMP, tuple(round(x) for x in e.DELV))
    lr.store_velocity(e, lm.radar("velocity", lr.next_vselect(e.VSELECT)))
    style = lr.R12Style("LRHTASK", False, "NOREASON" if "HLROFF" in pad else "none")
    _, _, go_on = lr.r12_position_part(e, pad, style, lm.radar_discrete(), None)
    if go_on:
        lr.r12_velocity_part(e, pad, style, None)


def run_p66(init: dict | None = None, revision: str = "LM131R1", pad=None, plant_params: dict | None = None,
            rod_clicks=(), crew_events=(), t_max: float = 200.0, seed: int = 0, use_radar: bool = False,
            record: bool = True, stop_at_touchdown: bool = True) -> RunResult:
    """Fly P66 from ``init`` (see LM) with ideal timing.

    rod_clicks: iterable of (t_s, n) crew ROD clicks (+1 = 1 ft/s less descent rate, -1 = more).
    crew_events: iterable of (t_s, key, value) applied to lm.crew (auto_throttle, attitude_hold,
    engine_arm, manual_thrust_N).  pad: a Pad (default load_pad(revision)).
    """
    pad = pad if pad is not None else load_pad(revision)
    rng = random.Random(seed)
    lm = LM(init, plant_params, rng)
    e = flight_state(pad, lm, unfc2=None if not init or "unfc2" not in init else init["unfc2"])
    clicks = sorted(rod_clicks)
    crew = sorted(crew_events, key=lambda x: x[0])
    tr = {k: [] for k in ("t", "h", "vz", "vh", "vdown", "vy", "tilt", "thrust", "vdgvert", "hdotdisp",
                          "unfc_y", "unfc_z", "afc", "pulses")} if record else None
    t_rod2 = T_CDUW + 1.0 + (T_ROD - T_CDUW)   # RODTASK 1 s after P66VERT, same lead-in as the first pass
    chain = ((0.0, 1, "readaccs"), (T_NAV, 1, "servicer"), (T_P66, 1, "p66"), (T_CDUW, 1, "cduw"),
             (T_ROD, 1, "rodA"), (T_ROD + T_EQ, 1, "rodEq"), (t_rod2, 1, "rodA"), (t_rod2 + T_EQ, 1, "rodEq"))
    first = True
    omitted = False
    mpac = None
    rod_mpac = None
    ci = 0
    wi = 0
    k = 0
    while 2.0 * k < t_max:
        t0 = 2.0 * k
        evs = [(t0 + DAP_PHASE + 0.1 * j, 0, "dap") for j in range(20)]
        if k >= 1:
            evs += [(t0 + dt, p, a) for (dt, p, a) in chain]
        while ci < len(clicks) and clicks[ci][0] < t0 + 2.0:
            evs.append((clicks[ci][0], 2, ("click", clicks[ci][1])))
            ci += 1
        while wi < len(crew) and crew[wi][0] < t0 + 2.0:
            evs.append((crew[wi][0], 2, ("crew", crew[wi][1], crew[wi][2])))
            wi += 1
        evs.sort(key=lambda x: (x[0], x[1]))
        for (t, _p, a) in evs:
            if t > t_max:
                break
            lm.advance(t)
            if lm.touchdown is not None and stop_at_touchdown:
                break
            now = cs(t)
            if a == "dap":
                lm.dap_pass()
            elif isinstance(a, tuple):
                if a[0] == "click":
                    e.RODCOUNT += a[1]
                else:
                    lm.crew[a[1]] = a[2]
            elif a == "readaccs":
                piparead(e, lm.pipa_counts(), now, lm.cdus())
                lm.zero_pipas()
            elif a == "servicer":
                average_g(e, pad)
                if use_radar:
                    ideal_r12(e, pad, lm)
                copycycl(e, pad)
                omitted = False
                mpac = None
                if first:
                    startp66(e, pad)           # includes STRTP66B/STRTP66A and their STOPRATE
                    lm.dap_stoprate()
                    first = False
                elif not e.RODFLAG:
                    strtp66a(e, pad)           # RESTART? -> STRTP66A
                    lm.dap_stoprate()
            elif a == "p66":
                if not lateness_ok(now, e.PIPTIME, pad):
                    omit_pass(e, pad)
                    omitted = True
                elif pad.HAS_P66HZ:
                    mpac = p66hz_limit(e, pad, p66hz_command(e, pad))
            elif a == "cduw":
                if omitted or mpac is None:
                    continue
                out = p66a_cduwhz(e, pad, mpac, lm.cdus(), lm.cdud(), engine_arm=lm.crew["engine_arm"],
                                  pngcs_auto=not lm.crew["attitude_hold"])
                if out["dapidler"]:
                    lm.dap_idle(True)
                elif out["cmd"] is not None:
                    lm.dap_load(out["cmd"])
            elif a == "rodA":
                if omitted:
                    continue
                rodcomp_clicks(e, pad, lm.crew["auto_throttle"])
                rod_mpac = rodcompa(e, pad, lm.pipa_counts(), now, omega_q=lm.w[1])
            elif a == "rodEq":
                if omitted or rod_mpac is None:
                    continue
                am = rodcomp_equations(e, pad, lm.cdus(), rod_mpac)
                pulses, _fc = throttle(e, pad, now, am)
                lm.thrust_pulses(pulses)
                incr_cntthrot(e)
                rod_mpac = None
                if record:
                    st = lm.state()
                    tr["t"].append(t); tr["h"].append(st["h_m"]); tr["vz"].append(st["vz_mps"])
                    tr["vh"].append(st["vh_mps"]); tr["vdown"].append(st["vdown_mps"])
                    tr["vy"].append(st["vy_mps"]); tr["tilt"].append(st["tilt_deg"])
                    tr["thrust"].append(st["thrust_N"]); tr["vdgvert"].append(e.VDGVERT)
                    tr["hdotdisp"].append(e.HDOTDISP); tr["unfc_y"].append(e.UNFC2[1])
                    tr["unfc_z"].append(e.UNFC2[2]); tr["afc"].append(e.AFC); tr["pulses"].append(pulses)
        if lm.touchdown is not None and stop_at_touchdown:
            break
        k += 1
    return RunResult(lm.touchdown, lm.contact, tr or {}, e, lm, list(e.ALARMS))
