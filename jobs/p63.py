"""P63 on the Executive (Luminary 099, Apollo 11): the powered descent from PDI -- P63IGN's ignition
phase (AVGEXIT = DSP2CADR: SERVICER ends in the V06N63 display only), P63ZOOM at TIG + ZOOMTIME
(AVGEXIT = LUNLAND, FLATOUT, group 3 off), then the braking-phase passes (WCHPHASE 0: BRAKQUAD,
RGVGCALC, TTF/8CL, QUADGUID/AFCCALC, CGCALC -> EXTLOGIC, EXBRAK, THROTTLE, FINDCDUW -2, P63DISPS),
STARTP64 and the existing P64 pass (jobs/p64.py).

Listing: Luminary099 BURN_BABY_BURN p.739-742 (P63IGN, P63ZOOM, DSP2CADR = P63DISPS -2),
LUNAR_LANDING_GUIDANCE_EQUATIONS p.798-815; apollo11.md 3.1-3.5.  The guidance is guidance.p64 (the
same pass with WCHPHASE 0); its starting state is guidance.p64.braking.  The ignition phase's state is
``fp.p63`` (a :class:`P63State`); ``fp.p63 is None`` for every run that does not start at PDI.
"""
from __future__ import annotations

import copy
import math
import random
from dataclasses import dataclass

import numpy as np

from executive import ops
from executive.clock import ticks_to_seconds
from guidance.findcduw import dcmcl, nb2cdusp
from guidance.p64 import p64_pass as guidance_pass
from guidance.p64.braking import load_pdi_data, pdi_start as braking_start
from guidance.plant.lm import LM
from guidance.p64.program import load_program as p64_program

from .displays import regodsp, regodspr

__all__ = ["P63State", "pdi_start", "dsp2cadr", "p63zoom", "register", "FLATOUT_PULSES"]

FLATOUT_PULSES = 4096     # FLATOUT (Luminary099 THROTTLE_CONTROL_ROUTINES p.796): CAF BIT13 (4096 pulses) to PIFPSET


@dataclass
class P63State:
    """P63IGN/P63ZOOM bookkeeping: whether AVGEXIT is LUNLAND yet, when, and the PDI data used."""
    zoomed: bool = False
    zoom_t_s: float | None = None
    zoomtime_cs: int = 2600
    data: dict | None = None


def pdi_start(p63cfg: dict, rng, program: str, params: dict | None = None):
    """(LM, P64Machine at WCHPHASE 0, P63State) at PDI on revision ``program``: the plant's site is the
    program's P64 data [site] (|RLS|, latitude, approach azimuth), the state the IGNALG throttle-up
    target carried back ZOOMTIME (guidance.p64.braking.pdi_start, data pdi_luminary099.toml with the
    scenario's [p63] overrides), the attitude that of the first guidance command with windows up (EXBRAK's
    UNIT(R): the flight's windows-down start and yaw-around at ~PDI+230 s are not modelled), the thrust the
    ignition 10 %.  ValueError when ``program`` has no P64 data."""
    from .p64 import P64Machine

    prog = p64_program(program)
    site = prog.site
    plant = {"R_MOON": float(site["radius_m"]), "SITE_LAT": float(site["latitude_deg"]),
             "APPROACH_AZ": float(site["approach_azimuth_deg"])}
    plant.update(params or {})
    probe = LM({}, plant)
    p = probe.p
    if not prog.pdi:
        raise ValueError(f"revision {program}'s P64 data name no PDI data (P63 from PDI: Luminary 099 only)")
    data = load_pdi_data(prog.pdi)
    for k, v in (p63cfg or {}).items():
        if k.upper() in data:
            data[k.upper()] = float(v)

    def first_command(st, r, v, mass):
        dry = copy.deepcopy(st)
        dry.tpip = st.tpip - 200.0
        out = guidance_pass(dry, r, v, st.tpip, mass, r / np.linalg.norm(r), st.cg[1])
        return out.unfc2

    start = braking_start(program, probe.wm, probe.rm, p["F_NOM"], p["ISP_MIN"], p["G0"], first_command,
                          data)
    x1 = start.direction
    z1 = start.r / np.linalg.norm(start.r)          # EXBRAK: windows up
    gim = nb2cdusp(*dcmcl(tuple(x1), tuple(z1), 0.0, 0.0))
    init = {"r_sm_m": [float(x) for x in start.r], "v_sm_mps": [float(x) for x in start.v],
            "mass_kg": start.mass_kg, "cdu_deg": [math.degrees(g) for g in gim],
            "thrust_N": data["IGNITION_THRUST_FRACTION"] * p["F_NOM"],
            "lr_position": 1}                      # the landing-radar antenna in position 1 until HIGATJOB
    lm = LM(init, plant, rng if rng is not None else random.Random(0))
    st = start.st
    return lm, P64Machine(st=st), P63State(zoomtime_cs=int(round(data["ZOOMTIME"] * 100)), data=data)


def dsp2cadr(m, job, fp):
    """AVGEXIT = DSP2CADR (P63DISPS -2) before P63ZOOM: SERVICER ends in the V06N63 display alone."""
    yield m.w("jobs", "P63_DSP2CADR")
    if fp.flundisp:
        yield ops.END_OP
        return
    if fp.feat["p64_display"] == "REFLASHR":        # R-forms: a separate display job
        yield from regodspr(m, job, fp, "V06N63", cost="P63_DISPLAY")
        yield ops.END_OP
        return
    yield from regodsp(m, job, fp, "V06N63", cost="P63_DISPLAY")


def p63zoom(m, task, fp):
    """P63ZOOM (BURN_BABY_BURN p.741), TIG + ZOOMTIME: AVGEXIT := LUNLAND, FLATOUT (4096 pulses up to
    the stop, FCOLD := -0 so the first THROTTLE goes to FTP), PHASCHNG group 3 off."""
    yield m.w("tasks", "P63ZOOM")               # incl. its PHASCHNG (type A)
    fp.p63.zoomed = True
    fp.p63.zoom_t_s = ticks_to_seconds(m.env.now)
    # FLATOUT (THROTTLE_CONTROL_ROUTINES p.796): PIFPSET := 4096, FCOLD := PIF := -0, then DOIT: THRUST :=
    # PIF + PIFPSET, TTHROT := TIME1, and FWCOMP with PIF = -0 leaves FWEIGHT zero
    e = fp.e
    fp.vehicle.thrust_pulses(FLATOUT_PULSES)
    e.FCOLD = 0.0
    e.PIF, e.PIFPSET, e.THRUST = 0, FLATOUT_PULSES, FLATOUT_PULSES
    e.TTHROT = int(m.time_cs()) & 0o37777
    e.FWEIGHT = 0.0
    m.trace.emit(m.env.now, "p63_zoom", task.name, task.id)
    m.set_phase(3, None)


def register(m, fp) -> None:
    m.entries["P63ZOOM"] = lambda m, task: p63zoom(m, task, fp)
