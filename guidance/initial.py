"""The flight state at the start of a run: the erasable as SERVICER would have left it, and the crew's
attitude mode the revision allows (its P66's: a run that starts in P64 is flown as the script says).  One
builder, used by the runner (tloss/runner.py, on the machine) and
by the ideal-timing driver (guidance/ideal.py).

At t = 0 a SERVICER pass has just ended: the state is navigated from the plant's R, V and mass (NORMLIZE-
like), FINDCDUW's cells are initialised (INITCDUW), the thrust command is the hover one unless given, the
PIPAs are zeroed.  A run that starts in P64 at high gate (jobs/p64.py) also takes LAND, the altitude and
the P64 mode and phase from the P64 erasable.
"""
from __future__ import annotations

import math

from .erasable import Erasable
from .findcduw import initcduw
from .lr import initial_state as lr_initial_state
from .servicer import init_state

__all__ = ["flight_state", "attitude_hold"]


def attitude_hold(requested: bool, pad) -> bool:
    """Whether the crew flies attitude (attitude hold): as ``requested``, except that a revision whose P66
    issues no attitude commands (capability ``crew_holds_attitude``, revisions/manifest.toml; e.g. no
    P66HZ) is always flown in attitude hold."""
    return bool(requested) or bool(pad.CREW_HOLDS_ATTITUDE)


def flight_state(pad, lm, unfc2=None, p64=None) -> Erasable:
    """A fresh Erasable for a run starting at t = 0 with the plant ``lm``: navigated state, INITCDUW,
    UNFC/2 = ``unfc2`` (default the hover command (GHZ, 0, 0)), X-axis override allowed; with ``p64`` (a
    guidance.p64.P64Erasable at high gate) LAND, HCALC, MODREG 64, WCHPHASE/WCHPHOLD 1, X-axis override
    inhibited and P64's thrust command if it has one.  Zeroes the PIPAs and, for a start in P66, applies
    ``attitude_hold`` to the crew's switch (both on ``lm``)."""
    e = Erasable()
    init_state(e, pad, lm.r, lm.v, lm.mass, 0, lm.land, lm.wm)
    initcduw(e)
    e.UNFC2 = (pad.GHZ, 0.0, 0.0) if unfc2 is None else tuple(unfc2)
    e.XOVINFLG = False
    if p64 is not None:
        e.LAND = tuple(float(x) for x in p64.land)
        e.HCALC = e.HCALC1 = math.dist(e.R, (0.0, 0.0, 0.0)) - p64.land_abs
        e.MODREG, e.WCHPHASE, e.WCHPHOLD = p64.mode, p64.wchphase, p64.wchphold   # 64, 1 at high gate; 63, 0 at PDI
        e.XOVINFLG = True                     # P63/P64: X-axis override inhibited, window pointing on
        if any(p64.unfc2):
            e.UNFC2 = tuple(float(x) for x in p64.unfc2)
    # a start in P64 or P66 is after HIGATJOB's POSGOOD; a start in P63 (at PDI: WCHPHASE 0) is before
    # high gate, with the antenna in position 1
    lr_initial_state(e, pad, high_gate_passed=p64 is None or p64.wchphase != 0)
    lm.zero_pipas()
    if p64 is None:                           # the capability is P66's; P64 is flown as the script says
        lm.crew["attitude_hold"] = attitude_hold(lm.crew["attitude_hold"], pad)
    return e
