"""P66 on the Executive: LUNLAND/GUILDENSTERN, the lateness test, P66HZ, FINDCDUW, P66VERT, RODCOMP
(shared by the SERVICER pass and the ROD job), THROTTLE+3 and CNTTHROT (LM131R1 LLGE pp.794-822,
SERVICER p.890; luminary_scheduling.md 5.9 and its Errata order of operations).

Each guidance step is called at the end of the processor time its listing stretch costs, so that the
erasable cells it writes become visible to interleaved jobs at the right instant.
"""
from __future__ import annotations

from executive import ops
from guidance import p66 as g
from guidance.throttle import throttle
from tasks.phases import phase_3_guidance, phase_5_3

from .displays import dispex66
from .p64 import crew_takeover as p64_crew_takeover, p64_pass as p64_machine_pass

__all__ = ["lunland", "guildenstern", "p66_pass", "rodcomp", "rodjob", "guidrestart", "register",
           "ALARM_01466"]

ALARM_01466 = 0o1466


def lunland(m, job, fp):
    """LUNLAND (LLGE p.794): PHASCHNG 00035, PHASCHNG 05023/20000, then GUILDENSTERN."""
    yield m.w("jobs", "LUNLAND_TO_P66")       # includes both PHASCHNGs and the GUILDENSTERN tests
    m.set_phase(5, phase_5_3())
    m.set_phase(3, phase_3_guidance(fp.feat["guidance_restart_prio"]))
    yield from guildenstern(m, job, fp)


def guildenstern(m, job, fp):
    """GUILDENSTERN (R13) in P66: MODREG 66 -> RESTART? (STRTP66A if RODFLAG clear) -> P66;
    otherwise the automatic entry at the end of P64 (STARTP66), as every scenario here starts."""
    e, pad = fp.e, fp.pad
    if fp.p64 is not None and fp.p64.active:           # P64 (jobs/p64.py) until its STARTP66
        if fp.vehicle.crew["attitude_hold"] and e.RODCOUNT != 0:
            p64_crew_takeover(m, job, fp)                # STABL?/P66NOW?: ROD clicked in ATT HOLD
        elif not (yield from p64_machine_pass(m, job, fp)):
            return
    if e.MODREG != 66:
        yield m.w("jobs", "STARTP66", interp=True)
        g.startp66(e, pad)
        fp.vehicle.dap_stoprate()
        # NEWMODEX 66: the major-mode display job (NOVAC PRIO30)
        yield from m.novac(0o30, "DSPMMJOB")
        yield ops.REL_OP
    elif not e.RODFLAG:
        yield m.w("jobs", "STRTP66A", interp=True)
        g.strtp66a(e, pad)
        fp.vehicle.dap_stoprate()      # STOPRATE: the DAP's copy of the increments and rates
    yield from p66_pass(m, job, fp)


def p66_pass(m, job, fp):
    """P66 (LLGE p.822): PHASCHNG 00003, the 2LATE466 test; omission or P66HZ .. RODCOMP."""
    e, pad = fp.e, fp.pad
    m.set_phase(3, None)
    yield m.w("jobs", "P66_LATENESS", interp=True)
    now_cs = m.time_cs()
    elapsed = now_cs - e.PIPTIME
    ok = g.lateness_ok(now_cs, e.PIPTIME, pad)
    m.trace.emit(m.env.now, "p66_test", job.name, job.id, elapsed, ok)
    if not ok:
        # CLEAR RODFLAG; RSTCTHRT; OMITWALM (ALARM 01466) if the old count <= 0; DISPEX66
        old = g.cntthrot(e)
        code = g.omit_pass(e, pad)
        m.trace.emit(m.env.now, "omission", job.name, job.id, old, code is not None)
        yield m.w("jobs", "OMISSION")
        if code is not None:
            yield from m.alarm(code)
            if pad.OMITWALM_STOPRATE:
                fp.vehicle.dap_stoprate()
        yield from dispex66(m, job, fp)
        return
    if pad.HAS_P66HZ:
        yield m.w("jobs", "P66HZ_COMMAND", interp=True)
        mpac = g.p66hz_command(e, pad)
        if fp.feat["prio21"]:
            yield ops.prio(0o21)
        yield m.w("jobs", "P66HZ_LIMIT", interp=True)
        mpac = g.p66hz_limit(e, pad, mpac)
        vehicle = fp.vehicle
        auto = not vehicle.crew["attitude_hold"]
        yield m.w("jobs", "FINDCDUW" if auto else "FINDCDUW_NOATT", interp=True)
        out = g.p66a_cduwhz(e, pad, mpac, vehicle.cdus(), vehicle.cdud(), engine_arm=vehicle.crew["engine_arm"],
                            pngcs_auto=auto, engine_on=True)
        if out["dapidler"]:
            fp.t5adr = "DAPIDLER"
            vehicle.dap_idle(True)
        elif out["cmd"] is not None and auto:
            vehicle.dap_load(out["cmd"])
            m.trace.emit(m.env.now, "attitude", job.name, job.id)
        for code in out["alarms"]:
            yield from m.alarm(code)
    # P66VERT: TWIDDLE 1SEC RODTASK (returns with INHINT set; RODCOMP's PRIOCHNG releases it)
    yield from m.twiddle(100, "RODTASK")
    yield m.w("jobs", "P66VERT")
    yield from rodcomp(m, job, fp)


def rodcomp(m, job, fp):
    """RODCOMP (LLGE p.811-814): PRIOCHNG 23, INHINT, clicks, RODCOMPA, INTPRET, the ROD equations,
    THROTTLE+3, INCR CNTTHROT, DISPEXIT+3."""
    e, pad, vehicle = fp.e, fp.pad, fp.vehicle
    m.trace.emit(m.env.now, "rodcomp", job.name, job.id, "enter")
    if fp.feat["prio23"]:
        yield ops.prio(0o23)
    yield ops.INH_OP
    yield m.w("jobs", "RODCOMP_CLICKS")
    g.rodcomp_clicks(e, pad, vehicle.crew["auto_throttle"])
    yield m.w("jobs", "RODCOMPA")
    mpac = g.rodcompa(e, pad, vehicle.pipa_counts(), m.time_cs(), omega_q=vehicle.body_rate_q())
    yield ops.REL_OP                          # INTPRET does a RELINT
    yield m.w("jobs", "RODCOMP_EQUATIONS", interp=True)
    ameas = g.rodcomp_equations(e, pad, vehicle.cdus(), mpac)
    m.trace.emit(m.env.now, "rodcomp", job.name, job.id, "throttle")
    yield m.w("jobs", "THROTTLE")
    pulses, fc = throttle(e, pad, m.time_cs(), ameas, p66=True)
    vehicle.thrust_pulses(pulses)
    m.trace.emit(m.env.now, "throttle", job.name, job.id, vehicle.thrust_percent(fc), pulses)
    g.incr_cntthrot(e)
    yield from dispex66(m, job, fp)


def rodjob(m, job, fp):
    """The ROD job RODTASK starts (FINDVAC PRIO22 into RODCOMP): no lateness test, no attitude command."""
    yield from rodcomp(m, job, fp)


def guidrestart(m, job, fp):
    """Group 3's restart job (LUNLAND's PHASCHNG 05023/20000): GUILDENSTERN again (M17)."""
    yield from guildenstern(m, job, fp)


def register(m, fp) -> None:
    m.entries["RODJOB"] = lambda m, job: rodjob(m, job, fp)
    m.entries["GUIDRESTART"] = lambda m, job: guidrestart(m, job, fp)
