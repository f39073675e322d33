"""The restart-table entries used in descent (spec 1.7, Errata B8, M15, M17): what PHASCHNG records for
groups 2, 3 and 5, and what a restart then re-establishes.

A neutral home read by both the tasks (READACCS, R10,R11) and the jobs (SERVICER, LUNLAND); tasks never
import jobs.
"""
from __future__ import annotations

from executive.activities import PhaseEntry, PhaseItem

__all__ = ["phase_5_3", "phase_5_4", "phase_5_5", "phase_5_servicer", "phase_2_21", "phase_3_guidance", "phase_3_zoom"]


def phase_5_3() -> PhaseEntry:
    """Group 5 phase 3 (LUNLAND PHASCHNG 00035, 'retain only PIPA task'): REREADAC 200 cs after TBASE5."""
    return PhaseEntry(3, [PhaseItem("task", "REREADAC", delay_cs=200)], "A")


def phase_5_4() -> PhaseEntry:
    """Group 5 phase 4 (READACCS MAKEACCS GNUTFAZ5): as 5.3, the 2-s PIPA task after TBASE5
    (estimated: RESTART_TABLES 5.4SPOT not read; the PIPA cycle is what group 5 protects)."""
    return PhaseEntry(4, [PhaseItem("task", "REREADAC", delay_cs=200)], "A")


def phase_5_5() -> PhaseEntry:
    """Group 5 phase 5 (READACCS PIPSDONE: GNUFAZE5, TBASE5 unchanged): 5.5SPOT OCT 77777 -2CADR REDO5.5, the
    rest of READACCS after the PIPA read at once (Luminary099 SERVICER p.858, RESTART_TABLES p.242)."""
    return PhaseEntry(5, [PhaseItem("task", "REDO5.5", delay_cs=0)], "A")


def phase_5_servicer() -> PhaseEntry:
    """OCT 16035 / 20000 / GETABVAL (SERVICER start, type B, Errata B8): REREADAC + a PRIO20 SERVICER."""
    return PhaseEntry(3, [PhaseItem("task", "REREADAC", delay_cs=200),
                          PhaseItem("job", "SERVICER", prio=0o20, findvac=True)], "B")


def phase_2_21() -> PhaseEntry:
    """Group 2 phase 2.21 while the R10,R11 chain runs (SERVICER p.854): R10,R11 25 cs after TBASE2."""
    return PhaseEntry(21, [PhaseItem("task", "R10R11", delay_cs=25)], "A")


def phase_3_guidance(prio: int = 0o20) -> PhaseEntry:
    """LUNLAND OCT 05023 / 20000 (type C): restart the guidance job at PRIO20 (M17); Luminary 099's
    LUNLAND gives OCT 21000, PRIO21 (the manifest's guidance_restart_prio)."""
    return PhaseEntry(2, [PhaseItem("job", "GUIDRESTART", prio=prio, findvac=True)], "C")


def phase_3_zoom(zoomtime_cs: int) -> PhaseEntry:
    """Group 3 from TIG to P63ZOOM (BURN_BABY_BURN p.739-741: 2PHSCHNG groups 4 and 3 at ignition, the ZOOM
    restart point 3.3SPOT): a restart re-creates the P63ZOOM task ZOOMTIME after TBASE3 (= TIG), or in
    10 ms if that is past (group 4 and the ignition's other restart items are not modelled)."""
    return PhaseEntry(3, [PhaseItem("task", "P63ZOOM", delay_cs=int(zoomtime_cs))], "A")
