"""P64 approach-phase guidance and Luminary Memo 194 (yaw divergence at P64 terminus).

Guidance level only (no scheduling).  Translated from Luminary178 LUNAR_LANDING_GUIDANCE_EQUATIONS
(Apollo 14), with LM131R1 and Luminary210 differences as data (guidance/p64/data/*.toml).

Per-pass API for the SERVICER job (one call per 2-s PIPTIME, from SERVOUT/AVGEXIT = LUNLAND, after
throttle-up)::

    from guidance.p64 import P64Erasable, P64Options, load_program, p64_pass, lunar_rate_sm
    st = P64Erasable(prog=load_program("LUMINARY178"), opts=P64Options(config="B"))
    st.wm = lunar_rate_sm(lat_deg, az_deg); st.land = ...; st.land_abs = ...; st.cg = ...
    out = p64_pass(st, r_sm, v_sm, piptime_cs, mass_kg, xnbpip, ynbpip, gvec=None)
    if out.action == "STARTP66":      # first pass after the phase switch: go to STARTP66 (P66 code)
        ...
    else:                             # THROTTLE(out.afc, mass); FINDCDUW -2 (out.unfc2, out.unwc2,
        ...                           #   out.ogabias); V06N64 from out.display (flashing or static)

* ``out.unfc2`` thrust-acceleration command in SM (m/s^2, the listing's UNFC/2, not unit length),
  ``out.afc`` = /AFC/ (before the horizontal limit) for THROTTLE, ``out.unwc2`` window command
  (line of sight / ZG blend), ``out.ogabias`` (AZBIAS).
* ``out.phase_switched``: EXTLOGIC switched phase on this pass (the final P64 pass: its outputs are
  still P64's); the next call returns ``action == "STARTP66"`` without guidance outputs.
* ``out.display``: V06N64 fields (TREDES, LOOKANGL, HDOT, H, flashing).  PROCEED -> ``P64CEED(st)``;
  LPD clicks -> ``COUNTEM(st, az_clicks, el_clicks)``.
* r, v: SERVICER's R, V at PIPTIME (SM, m, m/s); xnbpip/ynbpip: body X/Y axes in SM at PIPTIME.

Modules: core (the listing routines), program (revision data), erasable (state), fixedpoint,
cduw (a small local FINDCDUW equivalent for the standalone driver), driver (ideal-timing point-mass
P64 run), approach (high-gate geometry, frame azimuth, THROTTLE's measured acceleration; shared by the
driver and jobs/p64.py).  The Memo 194 studies and plots are a report: docs/memo194/memo194.py.
"""
from .core import (COUNTEM, P64CEED, P64PassResult, apply_config, lunar_rate_sm, p64_pass)
from .erasable import P64Erasable, P64Options
from .program import P64Program, load_program

__all__ = ["COUNTEM", "P64CEED", "P64PassResult", "apply_config", "lunar_rate_sm", "p64_pass",
           "P64Erasable", "P64Options", "P64Program", "load_program"]
