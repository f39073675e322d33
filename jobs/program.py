"""The flight program on the machine: one revision's jobs, tasks and restart tables, sharing one erasable.

``FlightProgram`` glues the two worlds: it holds the guidance erasable (``e``), the revision's padload
(``pad``) and scheduling features (``feat``, from revisions/manifest.toml), the simulated LM seen through
the LGC's I/O (``vehicle``, a :class:`jobs.vehicle.VehicleIO` that keeps the plant in step with the
machine's clock), the flashing display (``flashing``, tasks/flashing.py), and registers every job, task
and interrupt handler of the descent with the ``executive.machine.Machine``.
The machine never sees guidance; guidance never sees priorities.
"""
from __future__ import annotations

import revisions
from executive.clock import seconds_to_ticks
from executive.data_tables import machine_constants
from guidance import lr
from tasks import crew, dap, periodic, r10r11, readaccs, rodtask
from tasks.flashing import FlashingDisplay
from tasks.pinball import Pinball
from tasks.phases import phase_2_21, phase_3_guidance, phase_5_3, phase_5_4, phase_5_servicer

from . import displays, p63, p66, radar, servicer
from .vehicle import VehicleIO

__all__ = ["FlightProgram", "load_program", "program_names", "phase_5_3", "phase_5_4", "phase_5_servicer",
           "phase_2_21", "phase_3_guidance"]


def load_program(name: str) -> dict:
    """A revision preset as a dict: {'meta': {name, description, padload, source}, 'features': {name: value},
    'sources': {name: source}} (from the manifest; KeyError naming the known revisions)."""
    rev = revisions.get(name)
    return {"meta": {"name": rev.name, "description": rev.description, "padload": rev.name,
                     "source": rev.listing},
            "features": dict(rev.features), "sources": dict(rev.feature_sources)}


def program_names() -> list[str]:
    """The manifest's revisions, sorted by name."""
    return sorted(revisions.names())


class FlightProgram:
    """State of the flight program outside erasable guidance cells: displays, radar, DAP, crew I/O."""

    def __init__(self, m, name: str, pad, e, lm, lrbypass: bool = False, flundisp: bool = False,
                 attitude: str = "approximation", dap_deadband_deg: float | None = None, cdu_offset=None,
                 dap_phase: str = "P66", radar_interlock: bool = True):
        """``attitude``: "approximation" (the fixed-cost DAP stand-in flying the plant's approximate attitude)
        or "rigidbody" (the LM131R1 DAP, tasks/dap.py, flying an LM with ATT_MODEL = "rigidbody");
        ``dap_deadband_deg`` overrides the program's deadband; ``cdu_offset`` (guidance.plant.disturbance
        .CduOffset) is added to the CDUs the DAP reads; ``dap_phase`` ("P66", "P64" or "P63") the program phase the
        run starts in (its deadband and XOVINHIB); ``radar_interlock``: the radar-read interlock (RADSTALL, BAILOUT
        31210/1210) of jobs/radar.py."""
        self.m = m
        self.name = name
        self.revision = revisions.get(name)
        self.feat = self.revision.features
        self.pad = pad
        self.e = e
        self.lm = lm
        self.vehicle = VehicleIO(lm, m.env)
        self.lrbypass = lrbypass
        self.flundisp = flundisp
        self.radar_interlock = radar_interlock   # RADSTALL's BAILOUT 1210/31210 check (jobs/radar.py)
        self.r12_style = lr.R12Style.of(self.feat)   # which R12 the revision runs (guidance/lr.py)
        self.flashing = FlashingDisplay()   # the job asleep on a flashing display, the crew's PROCEED
        self.pinball = Pinball()            # DSPLOCK, the monitor bits, the NVSUBUSY sleeper (V16N68)
        self.verb_buffer = ""               # the keys of the verb being keyed (CHARIN)
        m.codes = machine_constants()[self.feat["alarm_table"]]   # the revision's BAILOUT codes
        self.pipctr = -1               # R10,R11 pass counter (PIPCTR); -1: chain not running
        self.t5adr = "PAXIS"           # T5ADR: 'PAXIS' or 'DAPIDLER'
        self.dap_wanted = True         # CHEKBITS would start the DAP (PGNCS, IMU good)
        self.dap_alt = 0
        self.rod_clicks: list[int] = []
        self.touchdown_seen = False
        self.first_pass_done = False
        self.p64 = None                # jobs.p64.P64Machine when the run starts in P64 (high gate) or P63
        self.p63 = None                # jobs.p63.P63State when the run starts at PDI (P63IGN .. P63ZOOM)
        self.dap = None                # tasks.dap.Dap: the LM131R1 DAP (attitude = "rigidbody")
        if attitude == "rigidbody":
            self.dap = _lm131r1_dap(m, self, lm, dap_phase, dap_deadband_deg, cdu_offset)
            self.vehicle.dap = self.dap
        elif attitude != "approximation":
            raise ValueError(f"attitude must be 'rigidbody' or 'approximation', not {attitude!r}")
        for mod in (servicer, p63, p66, displays, radar, readaccs, r10r11, rodtask, dap, periodic, crew):
            mod.register(m, self)
        m.on_restart = self._goprog3
        self.newmode(-1)               # the major mode the run starts in (MODREG of the initial state)

    def start_radar(self) -> None:
        """The radar reads of the guidance cycle in progress at t = 0 (a SERVICER pass has just ended, the
        cycle's READACCS at t = 0 is not run): its LRVJOB from that pass's VALTCHK at once, its LRHJOB at
        the 8th R10,R11 pass (1.95 s), or Luminary 210's R12READ task at 1.75 s; so the first pass at 2 s
        has its readings, as every later one does.  Nothing with LRBYPASS set."""
        if self.lrbypass:
            return
        m, e = self.m, self.e
        if self.feat["lr_task"] == "R12READ":
            m.schedule_task(175, "R12READ")
            return
        if lr.valtchk(e, self.pad):
            m.spawn(0o32, "LRVJOB", findvac=False)
        if not e.NOLRREAD and (e.READLR or not self.feat["lr_readlr"]):
            m.at(seconds_to_ticks(1.95), lambda: m.spawn(0o32, "LRHJOB", findvac=False))

    def newmode(self, job_id: int) -> None:
        """NEWMODEX's record: MODREG (the program number on the DSKY) is now the erasable's value."""
        self.m.trace.emit(self.m.env.now, "program", f"P{self.e.MODREG:02d}", job_id, self.e.MODREG)

    def _goprog3(self, m) -> None:
        """GOPROG3's program part: DIDFLAG and RODFLAG cleared; STARTSB1: T5ADR := DAPIDLER; every job
        (the sleeping display job too) and every task is gone (M16).  PIPCTR is erasable and survives:
        a rebuilt group 2 continues the R10,R11 chain where it was (M15)."""
        self.e.RODFLAG = False
        self.flashing.forget()
        self.pinball.restart()         # STARTSB2: DSPLOCK, MONSAVE/MONSAVE1 (the monitor), DSPLIST cleared
        self.radar_device.restart()    # the restart clears every MODECADR (RADCADR too)
        self.verb_buffer = ""
        self.t5adr = "DAPIDLER"
        if self.dap is not None:
            dap.restart(self)
        else:
            self.vehicle.dap_idle(True)


def _lm131r1_dap(m, fp, lm, phase, deadband_deg, cdu_offset):
    """The LM131R1 DAP at the start of the run, on the plant's CDUs, mass and thrust (tasks.dap.initial_state)."""
    from math import radians

    from guidance.dap.state import rad_to_cdu

    if lm.att_model != "rigidbody":
        raise ValueError("the LM131R1 DAP flies the rigid-body plant: LM params ATT_MODEL = 'rigidbody'")
    cdu = [rad_to_cdu(a) for a in lm.cdus()]
    state = dap.initial_state(cdu, lm.mass_kg, lm.thrust_N, phase,
                              None if deadband_deg is None else radians(deadband_deg))
    return dap.Dap(m, fp, state, cdu_offset)
