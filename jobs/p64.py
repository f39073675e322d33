"""P64 on the Executive: the approach-phase guidance pass inside the SERVICER job (LUNLAND ->
GUILDENSTERN -> GUILDRET .. DISPEXIT, Luminary178 LLGE pp.799-812), THROTTLE (the P63/P64 entry),
FINDCDUW -2, the V06N64 display, and the automatic hand-over to P66 (STARTP66 on the first pass after
the phase switch; p64_guidance.md 1, luminary_scheduling.md 4-5).

The guidance itself is guidance.p64 (no scheduling knowledge); this module only decides when each piece
runs and what it costs (executive/data/costs.toml [jobs] P64_*).  The P64 state lives in
``fp.p64`` (a :class:`P64Machine`); ``fp.p64 is None`` means the run starts in P66 as before.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from executive import ops
from executive.clock import ticks_to_seconds
from guidance.findcduw import dcmcl, findcduw, nb2cdusp
from guidance.plant.lm import LM
from guidance.throttle import throttle
from guidance.p64 import P64CEED, P64Erasable, P64Options, apply_config, load_program as p64_program
from guidance.p64 import p64_pass as guidance_pass
from guidance.p64.approach import (erected_frame, frame_azimuth, measured_acceleration, place_in_frame,
                                   site_at_start)
from guidance.p64.core import RootFailure

from .displays import reflash, reflashr, regodsp, regodspr

__all__ = ["P64Machine", "p64_pass", "high_gate", "HIGH_GATE", "ALARM_01406", "NotModelled", "crew_takeover"]


class NotModelled(RuntimeError):
    """The run reached flight-program behaviour this model does not have (the runner reports it as one
    line, like bad input): Luminary 099's automatic P64 -> P65 switch (manifest p64_exit P65START)."""

ALARM_01406 = 0o1406       # ROOTPSRS bad return in TTF/8CL (WHATALM, P63/P64)


@dataclass
class P64Machine:
    """The P64 erasable (guidance.p64.P64Erasable) plus the machine-side bookkeeping."""
    st: object
    handed_over: bool = False          # STARTP66 done: the P66 path owns GUILDENSTERN from now on
    passes: int = 0
    handover_t_s: float | None = None
    last: object = None                # the last P64PassResult
    rows: list = field(default_factory=list)   # per-pass (t_s, tgo, cduxd_deg) for studies
    psi_prev: float | None = None      # guidance-frame azimuth of the previous pass (rad), for p64_yaw
    p63_passes: int = 0                # P63 (braking-phase) passes computed
    last_p63_piptime: int | None = None   # PIPTIME of the last P63 pass computed (FASTCHNG on a restart)

    @property
    def active(self) -> bool:
        return not self.handed_over


def _p64ceed(fp) -> None:
    """PROCEED on the flashing V06N64: P64CEED (REDFLAG set, increments zeroed)."""
    P64CEED(fp.p64.st)


def _guide(m, fp, st):
    """The guidance pass on the navigated state (guidance.p64.p64_pass), or None after TTF/8CL's failure:
    ROOTPSRS gave up (8 iterations) -> WHATALM in P63/P64: alarm 01406 and RATESTOP (p64_guidance.md 2.1),
    and the job ends.  [inference] the pass then ends without new commands (UNFC2, the throttle and the
    window command keep the last pass's values; TTF keeps the last good value)."""
    e = fp.e
    try:
        return guidance_pass(st, np.array(e.R), np.array(e.V), e.PIPTIME, e.MASS,
                             np.array(e.XNBPIP), np.array(e.YNBPIP), np.array(e.GDT_2))
    except RootFailure:
        fp.vehicle.dap_stoprate()
        yield from m.alarm(ALARM_01406)
        yield ops.END_OP
        return None


def _findcduw_2(m, job, fp, cost: str):
    """FINDCDUW -2 (the guidance entry): the thrust and window commands to the DAP in PGNCS auto, at the
    phase's cost (``cost``; FINDCDUW_NOATT in attitude hold, where nothing is loaded).  Returns the
    guidance.findcduw result (its alarms are raised by the caller)."""
    e, pad, vehicle = fp.e, fp.pad, fp.vehicle
    auto = not vehicle.crew["attitude_hold"]
    yield m.w("jobs", cost if auto else "FINDCDUW_NOATT", interp=True)
    res = findcduw(e, pad, e.UNFC2, vehicle.cdus(), vehicle.cdud(), pngcs_auto=auto, engine_on=True)
    if not res.stoprate and auto:
        vehicle.dap_load(res)
        m.trace.emit(m.env.now, "attitude", job.name, job.id)
    return res


def p64_pass(m, job, fp):
    """One P64 pass on the machine.  Returns True when this pass found the phase switch done
    (action STARTP66): the caller continues into STARTP66/P66 in the same job."""
    e, pad, pm = fp.e, fp.pad, fp.p64
    st = pm.st
    # GUILDRET .. TTFINCR (incl. REDESIG/REDES1 when in P64 with REDFLAG) .. RGVGCALC .. TTF/8CL ..
    # QUADGUID/AFCCALC .. EXTLOGIC/CGCALC .. EXNORM: the costs of the stretches, then the pass itself
    # (its outputs become visible at the end of the interpretive stretch, as the listing stores them).
    if st.wchphase == 2 and st.flpass0 == 0:            # GUILDRET: NEWPHASE+2 = STARTP66
        _exit_modelled(m, fp)
        out = guidance_pass(st, np.array(e.R), np.array(e.V), e.PIPTIME, e.MASS,
                            np.array(e.XNBPIP), np.array(e.YNBPIP), np.array(e.GDT_2))
        assert out.action == "STARTP66"
        _handover(m, job, fp)
        return True
    if st.wchphase == 0:                                # P63 (BRAKQUAD): jobs/p63.py's costs and outputs
        return (yield from _p63_pass(m, job, fp))
    yield m.w("jobs", "P64_TTFINCR", interp=True)
    if st.redflag and st.tredes != 0:
        yield m.w("jobs", "P64_REDESIG", interp=True)
    yield m.w("jobs", "P64_RGVGCALC", interp=True)
    yield m.w("jobs", "P64_TTF8CL", interp=True)
    yield m.w("jobs", "P64_QUADGUID_AFCCALC", interp=True)
    yield m.w("jobs", "P64_EXTLOGIC_CGCALC", interp=True)
    yield m.w("jobs", "P64_EXNORM", interp=True)
    mode_before = st.mode
    out = yield from _guide(m, fp, st)
    if out is None:
        return False
    if out.action == "STARTP66":
        # the pass is computed at the end of its stretches, so under TLOSS (SERVICER jobs overlapping,
        # GUIDRESTART after a restart) another job's pass may have switched phase meanwhile: this one
        # then finds GUILDRET's NEWPHASE+2 and goes to STARTP66 (the hand-over once, by whichever
        # job gets there first; a later one just continues into GUILDENSTERN's P66 path)
        if not pm.handed_over:
            _exit_modelled(m, fp)
            _handover(m, job, fp)
        return True
    pm.last = out
    pm.passes += 1
    if st.mode == 64 and mode_before != 64:
        yield from _startp64(m, job, fp)
    e.UNFC2 = tuple(float(x) for x in out.unfc2)
    e.UNWC2 = tuple(float(x) for x in out.unwc2)
    e.AFC = float(out.afc)
    e.OGABIAS = float(out.ogabias)
    e.WCHPHASE, e.WCHPHOLD = st.wchphase, st.wchphold
    e.REDFLAG = st.redflag
    m.trace.emit(m.env.now, "p64_pass", job.name, job.id, -float(out.ttf), bool(out.phase_switched),
                 int(out.display.get("TREDES", 0)), out.gain)
    # THROTTLE (P63/P64 entry): present thrust from ABDELV (pulses of 1 cm/s over the 2-s PIPA interval)
    yield m.w("jobs", "P64_THROTTLE")
    vehicle = fp.vehicle
    pulses, fc = throttle(e, pad, m.time_cs(), measured_acceleration(e.ABDELV, e.PGUIDE), p66=False)
    vehicle.thrust_pulses(pulses)
    # its own kind: "throttle" stays P66's (CNTTHROT counts, metrics p66.throttlings, rule 01466)
    m.trace.emit(m.env.now, "p64_throttle", job.name, job.id, vehicle.thrust_percent(fc), pulses)
    res = yield from _findcduw_2(m, job, fp, "P64_FINDCDUW")
    pm.rows.append((ticks_to_seconds(m.env.now), -float(out.ttf),
                    math.degrees(res.cphi[0]) if res.cphi else None))
    # Memo 194 yaw: the DAP's CDUXD now (after the load: the ramp starts from it) and this pass's
    # commanded OGA (CPHI, reached 2 s later unless limited); the guidance-frame azimuth
    # atan2(ZG_y, ZG_z) in SM (+ right) and its increment since the previous P64 pass
    psi = frame_azimuth(st.cg)
    dpsi = None if pm.psi_prev is None else 1000.0 * (psi - pm.psi_prev)
    pm.psi_prev = psi
    m.trace.emit(m.env.now, "p64_yaw", job.name, job.id, math.degrees(vehicle.cdud()[0]),
                 math.degrees(res.cphi[0]) if res.cphi else None, 1000.0 * psi, dpsi)
    for code in res.alarms:
        yield from m.alarm(code)
    # P64DISPS: V06N64 flashing (REFLASH) until PROCEED or TREDES = 0, then static (REGODSP)
    if fp.flundisp:
        yield ops.END_OP
        return False
    if fp.feat["p64_display"] == "REFLASHR":        # R-forms: a separate display job, then ENDLLJOB
        if out.display.get("flashing"):
            yield from reflashr(m, job, fp, "V06N64", _p64ceed, cost="P64_DISPLAY")
        else:
            yield from regodspr(m, job, fp, "V06N64", cost="P64_DISPLAY")
        yield ops.END_OP
        return False
    if out.display.get("flashing"):
        yield from reflash(m, job, fp, "V06N64", _p64ceed, cost="P64_DISPLAY")
    else:
        yield from regodsp(m, job, fp, "V06N64", cost="P64_DISPLAY")
    return False


def _startp64(m, job, fp):
    """STARTP64's machine side (LLGE p.802): NEWMODEX 64 (the program record and the major-mode display
    job, NOVAC PRIO30), the DAP's deadband P64DB (tasks/dap.py: STARTP64 just stores DB)."""
    fp.e.MODREG = 64
    fp.newmode(job.id)
    if fp.dap is not None:
        from guidance import dap as gdap
        gdap.set_deadband(fp.dap.state, "P64")
    yield from m.novac(0o30, "DSPMMJOB")
    yield ops.REL_OP


def _p63_pass(m, job, fp):
    """One P63 pass (Luminary099 LLGE p.801-815, WCHPHASE 0): TTFINCR, RGVGCALC (no REDESIG), TTF/8CL,
    QUADGUID/AFCCALC, CGCALC -> EXTLOGIC, EXBRAK, THROTTLE, FINDCDUW -2, DISPEXIT (group 3 killed) and
    P63DISPS (V06N63 by REGODSPR on 099).  A group-3 restart (GUIDRESTART at PRIO21) of a pass whose
    outputs were already computed resumes after them (FASTCHNG moved the restart point past AFCCALC
    and EXTLOGIC: the pass is not computed twice).  Returns False (no P66 hand-over from P63)."""
    e, pad, pm = fp.e, fp.pad, fp.p64
    st = pm.st
    resumed = (job.name == "GUIDRESTART" and pm.last_p63_piptime == e.PIPTIME and pm.last is not None)
    if resumed:
        out = pm.last
    else:
        yield m.w("jobs", "P63_TTFINCR", interp=True)
        yield m.w("jobs", "P63_RGVGCALC", interp=True)
        yield m.w("jobs", "P63_TTF8CL", interp=True)
        yield m.w("jobs", "P63_QUADGUID_AFCCALC", interp=True)
        yield m.w("jobs", "P63_CGCALC_EXTLOGIC", interp=True)
        out = yield from _guide(m, fp, st)
        if out is None:
            return False
        pm.last = out
        pm.last_p63_piptime = e.PIPTIME
        pm.p63_passes += 1
        e.UNFC2 = tuple(float(x) for x in out.unfc2)
        e.UNWC2 = tuple(float(x) for x in out.unwc2)
        e.AFC = float(out.afc)
        e.WCHPHASE, e.WCHPHOLD = st.wchphase, st.wchphold
        m.trace.emit(m.env.now, "p63_pass", job.name, job.id, -float(out.ttf), bool(out.phase_switched),
                     st.wchphase)
    # EXBRAK, STEER?, THROTTLE
    yield m.w("jobs", "P63_EXBRAK_THROTTLE")
    vehicle = fp.vehicle
    pulses, fc = throttle(e, pad, m.time_cs(), measured_acceleration(e.ABDELV, e.PGUIDE), p66=False)
    vehicle.thrust_pulses(pulses)
    m.trace.emit(m.env.now, "p63_throttle", job.name, job.id, vehicle.thrust_percent(fc), pulses,
                 bool(e.FCOLD > pad.HIGHCRIT))
    res = yield from _findcduw_2(m, job, fp, "P63_FINDCDUW")
    for code in res.alarms:
        yield from m.alarm(code)
    # DISPEXIT: group 3 killed ("displays will be restored by next guidance cycle"), then P63DISPS
    m.set_phase(3, None)
    if fp.flundisp:
        yield ops.END_OP
        return False
    if fp.feat["p64_display"] == "REFLASHR":        # R-forms: a separate display job, then ENDLLJOB
        yield from regodspr(m, job, fp, "V06N63", cost="P63_DISPLAY")
        yield ops.END_OP
        return False
    yield from regodsp(m, job, fp, "V06N63", cost="P63_DISPLAY")
    return False


def _exit_modelled(m, fp) -> None:
    """The approach phase's end: STARTP66 is modelled; Luminary 099's P65START is not (NotModelled)."""
    if fp.feat["p64_exit"] != "STARTP66":
        raise NotModelled(f"{fp.name} switches from P64 to {fp.feat['p64_exit']} at "
                          f"{ticks_to_seconds(m.env.now):.1f} s: P65 is not modelled (end the scenario "
                          f"earlier, or take P66 in attitude hold with a ROD click)")


def crew_takeover(m, job, fp) -> None:
    """GUILDENSTERN in P64 (LLGE p.800-801 STABL?/P66NOW?): attitude hold and the ROD switch clicked ->
    STARTP66; the P64 state is handed to P66 as at the automatic switch."""
    _handover(m, job, fp)


def _handover(m, job, fp) -> None:
    """STARTP66 from P64: carry the landing site (|LAND| is what P66 uses) and the P64 thrust command
    into the P66 erasable; GUILDENSTERN then runs its STARTP66 branch (MODREG != 66)."""
    e, pm = fp.e, fp.p64
    st = pm.st
    e.LAND = tuple(float(x) for x in st.land)
    e.WM = tuple(float(x) for x in st.wm)
    e.WCHPHASE = e.WCHPHOLD = 2
    e.XOVINFLG = False
    if fp.dap is not None:
        fp.dap.state.xovinhib = False           # P66: XOVINHIB clear, the state logic goes through DETENTCK
    pm.handed_over = True
    pm.handover_t_s = ticks_to_seconds(m.env.now)
    m.trace.emit(m.env.now, "p64_handover", job.name, job.id, pm.passes)


# --------------------------------------------------------------------------------------------------
# High-gate initial state (the P64 driver's scenario, p64_guidance.md 6.2 [estimate])
# --------------------------------------------------------------------------------------------------

HIGH_GATE = {"alt_m": 2200.0, "range_m": 7900.0, "hdot_mps": -45.0, "vdown_mps": 150.0, "vy_mps": 0.31,
             "frame_rot_mrad": 4.0, "mass_kg": 8500.0, "tgo_guess_s": 150.0, "t_ref_s": 180.0}


def high_gate(p64cfg: dict, rng, program: str, params: dict | None = None):
    """(LM, P64Machine) at high gate on revision ``program``'s P64 data: as guidance.p64.driver.run_p64 --
    the site rotated back by OMEGA t_ref (XP through the site at about touchdown), guidance frame erected
    with GAINAPPR 0 and turned frame_rot about XG (M194 source 1), the LM placed in that frame, already in
    P64 (MODREG 64, RUPT10 on, REDFLAG clear), attitude and thrust those of the first pass's commands.
    ValueError when ``program`` has no P64 data."""
    hg = dict(HIGH_GATE)
    hg.update({k: v for k, v in p64cfg.items() if k in HIGH_GATE})
    probe = LM({}, params)
    wm = np.array(probe.wm)
    st = P64Erasable(prog=p64_program(program),
                     opts=P64Options(config=p64cfg.get("config", "B"), fix=p64cfg.get("fix", False),
                                     quant_mode=p64cfg.get("quant_mode", "m194")))
    apply_config(st)
    st.wm = wm
    st.land = site_at_start(wm, probe.rm, hg["t_ref_s"])
    st.land_true = st.land.copy()
    st.land_abs = float(np.linalg.norm(st.land))
    st.cg = erected_frame(st.land, hg["frame_rot_mrad"] / 1000.0)
    r, v = place_in_frame(st.land, st.cg, wm, (hg["alt_m"], 0.0, -hg["range_m"]),
                          (hg["hdot_mps"], hg["vy_mps"], hg["vdown_mps"]))
    st.wchphase = st.wchphold = 1
    st.flpass0 = 1
    st.mode = 64
    st.rupt10_enabled = True
    st.ttf = -hg["tgo_guess_s"]
    st.tpip = 0.0
    # the first pass's commands on a scratch copy give the initial attitude and thrust
    dry = copy.deepcopy(st)
    dry.tpip = -200.0
    out = guidance_pass(dry, r, v, 0.0, hg["mass_kg"], r / np.linalg.norm(r), st.cg[1])
    x1 = out.unfc2 / np.linalg.norm(out.unfc2)
    z1 = out.unwc2 / np.linalg.norm(out.unwc2)
    gim = nb2cdusp(*dcmcl(tuple(x1), tuple(z1), 0.0, 0.0))
    init = {"h_m": hg["alt_m"], "mass_kg": hg["mass_kg"], "cdu_deg": [math.degrees(g) for g in gim],
            "thrust_N": hg["mass_kg"] * float(np.linalg.norm(out.unfc2))}
    lm = LM(init, params, rng)
    lm.r = tuple(float(x) for x in r)
    lm.v = tuple(float(x) for x in v)
    return lm, P64Machine(st=st)
