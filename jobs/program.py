"""The flight program on the machine: one revision's jobs, tasks and restart tables, sharing one erasable.

``FlightProgram`` glues the two worlds: it holds the guidance erasable (``e``), the revision's padload
(``pad``) and scheduling features (``feat``), the simulated LM (``lm``) seen through the LGC's I/O, and
registers every job, task and interrupt handler of the descent with the ``executive.machine.Machine``.
The machine never sees guidance; guidance never sees priorities.
"""
from __future__ import annotations

import tomllib
from functools import lru_cache
from pathlib import Path

from executive.machine import PhaseEntry, PhaseItem

PROGRAMS = Path(__file__).parent / "data" / "programs"


@lru_cache(maxsize=None)
def load_program(name: str) -> dict:
    """A revision preset: {'meta': {...}, 'features': {name: value}, 'sources': {name: source}}."""
    path = PROGRAMS / f"{name}.toml"
    if not path.is_file():
        raise KeyError(name)
    with open(path, "rb") as fh:
        raw = tomllib.load(fh)
    feats = {k: v["value"] for k, v in raw["features"].items()}
    srcs = {k: v["source"] for k, v in raw["features"].items()}
    return {"meta": raw["meta"], "features": feats, "sources": srcs}


def program_names() -> list[str]:
    return sorted(p.stem for p in PROGRAMS.glob("*.toml"))


# Restart-table entries used in descent (spec 1.7, Errata B8, M15, M17).
def phase_5_3() -> PhaseEntry:
    """Group 5 phase 3 (LUNLAND PHASCHNG 00035, 'retain only PIPA task'): REREADAC 200 cs after TBASE5."""
    return PhaseEntry(3, [PhaseItem("task", "REREADAC", delay_cs=200)], "A")


def phase_5_4() -> PhaseEntry:
    """Group 5 phase 4 (READACCS MAKEACCS GNUTFAZ5): as 5.3, the 2-s PIPA task after TBASE5
    (estimated: RESTART_TABLES 5.4SPOT not read; the PIPA cycle is what group 5 protects)."""
    return PhaseEntry(4, [PhaseItem("task", "REREADAC", delay_cs=200)], "A")


def phase_5_servicer() -> PhaseEntry:
    """OCT 16035 / 20000 / GETABVAL (SERVICER start, type B, Errata B8): REREADAC + a PRIO20 SERVICER."""
    return PhaseEntry(3, [PhaseItem("task", "REREADAC", delay_cs=200),
                          PhaseItem("job", "SERVICER", prio=0o20, findvac=True)], "B")


def phase_2_21() -> PhaseEntry:
    """Group 2 phase 2.21 while the R10,R11 chain runs (SERVICER p.854): R10,R11 25 cs after TBASE2."""
    return PhaseEntry(21, [PhaseItem("task", "R10R11", delay_cs=25)], "A")


def phase_3_guidance() -> PhaseEntry:
    """LUNLAND OCT 05023 / 20000 (type C): restart the guidance job at PRIO20 (M17)."""
    return PhaseEntry(2, [PhaseItem("job", "GUIDRESTART", prio=0o20, findvac=True)], "C")


class FlightProgram:
    """State of the flight program outside erasable guidance cells: displays, radar, DAP, crew I/O."""

    def __init__(self, m, name: str, pad, e, lm, lrbypass: bool = False, flundisp: bool = False):
        prog = load_program(name)
        self.m = m
        self.name = name
        self.feat = prog["features"]
        self.pad = pad
        self.e = e
        self.lm = lm
        self.lrbypass = lrbypass
        self.flundisp = flundisp
        self.tps = m.TPS
        self.display_job = None        # the job asleep on the flashing V06N60 (REFLASH)
        self.pipctr = -1               # R10,R11 pass counter (PIPCTR); -1: chain not running
        self.t5adr = "PAXIS"           # T5ADR: 'PAXIS' or 'DAPIDLER'
        self.dap_wanted = True         # CHEKBITS would start the DAP (PGNCS, IMU good)
        self.dap_alt = 0
        self.rod_clicks: list[int] = []
        self.proceed_pending = False
        self.touchdown_seen = False
        self.first_pass_done = False
        self.p64 = None                # jobs.p64.P64Machine when the run starts in P64 (high gate)
        from . import servicer, p66, displays, radar
        from tasks import readaccs, r10r11, rodtask, dap, periodic, crew
        for mod in (servicer, p66, displays, radar, readaccs, r10r11, rodtask, dap, periodic, crew):
            mod.register(m, self)
        m.on_restart = self._goprog3

    # the LGC's view of the vehicle: every read first brings the plant up to the machine's time
    def sync(self) -> None:
        self.lm.advance(self.m.env.now / self.tps)

    def pipa_counts(self):
        self.sync()
        return self.lm.pipa_counts()

    def cdus(self):
        self.sync()
        return self.lm.cdus()

    def _goprog3(self, m) -> None:
        """GOPROG3's program part: DIDFLAG and RODFLAG cleared; STARTSB1: T5ADR := DAPIDLER; every job
        (the sleeping display job too) and every task is gone (M16).  PIPCTR is erasable and survives:
        a rebuilt group 2 continues the R10,R11 chain where it was (M15)."""
        self.e.RODFLAG = False
        self.display_job = None
        self.t5adr = "DAPIDLER"
        self.sync()
        self.lm.dap_idle(True)
