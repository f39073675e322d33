"""P64Erasable: the landing-guidance erasables one P63/P64 pass reads and writes.

Names follow the listing (Luminary178 ERASABLE_ASSIGNMENTS / LLGE).  Units are SI (m, m/s, s) except
where a name says cs.  LAND is kept on the LGC's fixed-point grid (multiples of 1/8 m after each TTFINCR);
``land_true`` is the unquantised site (truth, for the truncation-error bookkeeping).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .program import MEMO194_PROGRAM, P64Program, load_program


@dataclass
class P64Options:
    """Scenario options.

    config: 'B' (as flown), 'A' (JAPFG*+1 := POSMAX after its last TTF/8 use on the final P64 pass:
            apparent GAINAPPR ~ 1), 'C' (TCGFBRAK := 77776, TCGFAPPR := 00257: no erection on the final
            two P64 passes) -- M194 "SIMULATION RESULTS".
    fix:    M194 "HALVING THE MAXIMUM ... TRUNCATION ERROR": double |LAND| before the multiply by the
            half-unit vector, after TTFINCR and after REDES1 (no VSL1): grid 1/16 m instead of 1/8 m.
    quant_mode: 'm194' (default): the per-pass update of each LAND component is truncated toward zero
            (toward the previous site) to the grid -- calibrated to M194's observed 2.125-m steps.
            'coordinate': the literal bit-level reading -- each LAND coordinate truncated toward zero
            (DP multiply truncation of |LAND| * half-unit vector); gives 2.25-m steps when LAND_y < 0.
    """
    config: str = "B"
    fix: bool = False
    quant_mode: str = "m194"


@dataclass
class P64Erasable:
    prog: P64Program = field(default_factory=lambda: load_program(MEMO194_PROGRAM))   # standalone studies
    opts: P64Options = field(default_factory=P64Options)
    wchphase: int = 1            # -1 IGNALG, 0 BRAKQUAD (P63), 1 APPRQUAD (P64), 2 VERTICAL (P66)
    wchphold: int = 1
    flpass0: int = 0             # pass counter of the phase; 0 -> NEWPHASE on the next pass
    mode: int = 63               # MODREG
    tpip: float = 0.0            # cs, PIPTIME1 of the last pass
    tpipold: float = 0.0         # cs
    ttf: float = -150.0          # s (TTF/8 * 8): time relative to the phase target, negative before it
    land: np.ndarray = field(default_factory=lambda: np.zeros(3))       # m, SM, on the 1/8-m grid
    land_abs: float = 0.0        # /LAND/
    land_true: np.ndarray = field(default_factory=lambda: np.zeros(3))  # m, unquantised truth
    dland: np.ndarray = field(default_factory=lambda: np.zeros(3))      # noun 69 correction
    cg: np.ndarray = field(default_factory=lambda: np.eye(3))           # rows XG, YG, ZG in SM
    wm: np.ndarray = field(default_factory=lambda: np.zeros(3))         # rad/s, lunar rate in SM
    angterm: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rgu: np.ndarray = field(default_factory=lambda: np.zeros(3))
    vgu: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rangedsp: float = 0.0
    lookangl: int = 0            # degrees (LPD angle display)
    ttfdisp: float = 0.0
    tredes: int = 99             # s, N64 R1 (with LOOKANGL)
    redflag: bool = False
    elincr1: float = 0.0         # accumulated clicks (set by COUNT'EM; consumed by REDESIG)
    azincr1: float = 0.0
    unfc2: np.ndarray = field(default_factory=lambda: np.zeros(3))      # m/s^2 (thrust accel cmd)
    afc: float = 0.0             # /AFC/, m/s^2, before limiting
    unwc2: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    ogabias: float = 0.0
    rupt10_enabled: bool = False
    db_deg: float = 5.0
    last_gain: float | None = None    # GAIN used by the last erection (None: no erection)
    last_erected: bool = False
    trunc_err: np.ndarray = field(default_factory=lambda: np.zeros(3))  # applied - exact TTFINCR update
    site_step: np.ndarray = field(default_factory=lambda: np.zeros(3))  # applied TTFINCR update
