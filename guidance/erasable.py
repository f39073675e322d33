"""The shared erasable memory of the guidance code.

One :class:`Erasable` object stands for the LGC's erasable cells that SERVICER, P66 and the ROD job share.
Every step function of the guidance reads and writes these fields (never locals carried across steps), so
interleaved jobs interfere exactly as on the real machine.  Job-local quantities (MPAC, the push-down list)
are NOT here: steps that the listing continues in the same job without an erasable store pass them on as
return values (e.g. ``rodcompa`` -> ``rodcomp_equations``).

Units (SI unless noted; vectors are (x, y, z) tuples in stable-member = platform coordinates; the
platform is inertial, X up through the landing site, Z downrange, Y crossrange right):
  times: integer centiseconds like TIME2/TIME1 (PIPTIME, PIPTIME1, PGUIDE, THISTPIP, LASTTPIP, TTHROT).
  PIPA words: integer pulses of 1 cm/s (PIPATMP, TEM, OLDPIPA, DELVROD); DELV is the compensated
  reading in pulses (float, the DP word).  Angles rad.  Thrust words (FC, FP, PIF, FCOLD, FWEIGHT,
  PIFPSET): throttle pulses of 12.532 N.
REFSMMAT is the identity (navigation done directly in SM coordinates), so RN = R, VN = V and RN1 = R1S,
VN1 = V1S (kept as separate cells because COPYCYCL copies them at a separate time).
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields

from .vec import ZERO, UNITX


@dataclass(slots=True)
class Erasable:
    """LGC erasable cells used by SERVICER, P66 (LM131R1 ERASABLE_ASSIGNMENTS names, '/' -> '_')."""

    # --- SERVICER / average-G (SERVICER.agc) ---
    R: tuple = ZERO            # state position at PIPTIME, m (R, SM)
    V: tuple = ZERO            # state velocity at PIPTIME, m/s
    RN: tuple = ZERO           # reference position (= R, REFSMMAT = I)
    VN: tuple = ZERO
    R1S: tuple = ZERO          # new position at PIPTIME1 (MUNRVG output)
    V1S: tuple = ZERO
    RN1: tuple = ZERO          # copy-cycle staging
    VN1: tuple = ZERO
    PIPTIME: int = 0           # cs, time of the state R, V
    PIPTIME1: int = 0          # cs, time of the latest PIPA read (PIPASR)
    PGUIDE: int = 200          # cs, PIPTIME1 - PIPTIME
    GDT_2: tuple = ZERO        # GDT/2: g(R)*1 s at PIPTIME, m/s
    GDT1_2: tuple = ZERO       # GDT1/2: g(R1S)*1 s
    MASS: float = 0.0          # kg, at PIPTIME
    MASS1: float = 0.0         # kg, MASSMON output
    DELV: tuple = ZERO         # PIPA reading of the last READACCS, pulses (compensated, float)
    ABDELV: float = 0.0        # |DELV| pulses
    PIPATMP: tuple = (0, 0, 0) # PIPATMPX..Z, the reading until COPYCYCL zeroes it
    TEM: tuple = (0, 0, 0)     # TEMX..Z = -(PIPASR reading); zeroed by RODCOMPA
    CDUTEMP: tuple = ZERO      # CDUs at PIPTIME1 (rad, OGA IGA MGA)
    XNBPIP: tuple = UNITX      # body axes at PIPTIME (FLESHPOT with CDUSPOT = CDUTEMP)
    YNBPIP: tuple = (0.0, 1.0, 0.0)
    ZNBPIP: tuple = (0.0, 0.0, 1.0)
    UNIT_R: tuple = UNITX      # UNIT/R/
    ABVEL: float = 0.0         # |V1S|
    HCALC: float = 0.0         # m, |R1S| - |LAND|
    HCALC1: float = 0.0        # m, N60 altitude (RODCOMP extrapolation)
    HDOTDISP: float = 0.0      # m/s, N60 altitude rate (two writers: MUNRVG and RODCOMP)
    DELVS: tuple = ZERO        # R1S x WM, lunar-rotation correction (m/s)
    LAND: tuple = ZERO         # landing site, m (only |LAND| used in P66)
    WM: tuple = ZERO           # Moon angular velocity in SM, rad/s
    LRINH: bool = True         # LR update permit (LRINH up = permitted); LROFF? clears it below HLROFF
    SURFFLAG: bool = False     # on the surface: MASSMON bypassed
    STEERSW: bool = True
    ONEJACC: tuple = (0.0407, 0.0410, 0.0342)  # 1JACC P, Q, R per jet, rad/s^2 (1/ACCS)

    # --- R12, the landing radar (SERVICER MUNRETRN .. CONTSERV, LRHJOB/LRVJOB/RDGIMS; guidance/lr.py) ---
    XORFLG: bool = False       # below 30,000 ft (30KCHK done)
    READLR: bool = False       # Luminary 099: LR reading enabled (35KCHK)
    NOLRREAD: bool = False     # LR reading inhibited (during the antenna repositioning)
    NO511FLG: bool = False     # no antenna-position check (PROCEED on alarm 523)
    PSTHIGAT: bool = False     # past high gate (HIGATASK)
    LPOS2FLG: bool = False     # antenna in position 2 (POSGOOD)
    RNGEDBIT: bool = False     # altitude measurement made this cycle
    VELDABIT: bool = False     # velocity measurement made this cycle
    READVEL: bool = False      # velocity reading wanted (VALTCHK)
    VXINH: bool = False        # skip the next X velocity update
    R12RDBIT: bool = True      # Luminary 210: the R12READ readings are through (R12THRU?)
    HFLSHFLG: bool = False     # ALT FAIL lamp bit
    VFLSHFLG: bool = False     # VEL FAIL lamp bit
    HMEAS: float = 0.0         # m, slant range along the altitude beam (LRHJOB)
    MKTIME: int = 0            # cs, PIPTIME1 of the altitude reading
    VMEAS: float = 0.0         # m/s, surface-relative velocity along the VSELECT beam axis (LRVJOB)
    DELTAH: float = 0.0        # m, radar altitude - HCALC (noun 68)
    LRVTIME: int = 0           # cs, RDGIMS time
    LRCDU: tuple = ZERO        # LRXCDU, LRYCDU, LRZCDU at RDGIMS (rad, OGA IGA MGA)
    PIPTEM: tuple = (0, 0, 0)  # PIPA counters at RDGIMS, pulses
    VSELECT: int = 0           # velocity beam axis: 0 Z, 1 Y, 2 X
    STILBADH: int = 0          # good altitude readings still to wait for after bad data
    STILBADV: int = 0
    LRLCTR: int = 0            # altitude tests made / at the last failure (L, R), velocity (M, S)
    LRRCTR: int = 0
    LRMCTR: int = 0
    LRSCTR: int = 0
    LRPOS: int = 2             # the antenna position the beam vectors are for (SETPOS1 / SETPOS2)
    CTR511: int = 4            # Luminary 210 511CTR: passes without one position discrete before alarm 511
    HBEAMNB: tuple = (-1.0, 0.0, 0.0)   # altitude beam in NB (SETPOS)
    VXBEAMNB: tuple = UNITX    # velocity beam axes in NB (SETPOS)
    VYBEAMNB: tuple = (0.0, 1.0, 0.0)
    VZBEAMNB: tuple = (0.0, 0.0, 1.0)

    # --- P66 (LLGE / SERVICER P66 code) ---
    VDGVERT: float = 0.0       # m/s desired altitude rate
    RODCOUNT: int = 0          # ROD clicks (+1 up, -1 down) since last RODCOMP
    RODSCAL1: float = 0.0      # m/s per click
    VBIAS: tuple = ZERO        # m/s, one second's PIPA bias
    OLDPIPA: tuple = (0, 0, 0) # OLDPIPAX..Z PIPA counters at the last RODCOMP, pulses
    DELVROD: tuple = (0, 0, 0) # -(delta-V since the last P66 pass), pulses
    THISTPIP: int = 0          # cs, time of this RODCOMP PIPA snapshot
    LASTTPIP: int = 0          # cs, time of the last one
    VHZC: tuple = ZERO         # commanded horizontal velocity (surface rate), m/s
    UNFC2: tuple = (1.62292, 0.0, 0.0)  # UNFC/2 thrust-acceleration command, m/s^2 (need not be unit)
    UNWC2: tuple = UNITX       # UNWC/2 window command (unused in P66: X override permitted)
    AFC: float = 0.0           # /AFC/ commanded thrust acceleration magnitude, m/s^2
    WCHVERT_POSMAX: bool = False  # WCHVERT: False = -0 (P66 running), True = POSMAX (PROCEED after touchdown)
    WCHPHASE: int = 2
    WCHPHOLD: int = 2
    CNTTHROT: int = -3         # throttlings since the last omission (shares FLPASS0); -0 stored as 0
    CNTTHROT_NEG0: bool = False  # ones'-complement -0 marker for CNTTHROT
    RODFLAG: bool = False
    XOVINFLG: bool = False     # X-axis override inhibited
    REDFLAG: bool = False
    OVFIND: bool = False       # interpretive overflow indicator
    MODREG: int = 64

    # --- THROTTLE (THROTTLE_CONTROL_ROUTINES) ---
    FC: float = 0.0            # pulses, desired thrust
    FCODD: float = 0.0
    FP: float = 0.0            # pulses, present thrust (+FWEIGHT)
    PIF: int = 0               # pulses, FC - FP
    PIFPSET: int = 0
    FCOLD: float = 0.0
    FWEIGHT: float = 0.0
    TTHROT: int = 0            # TIME1 of the last throttling, cs (14-bit)
    THRUST: int = 0            # last word sent to the THRUST counter
    THRDISP: float = 0.0       # N92 commanded thrust, %

    # --- FINDCDUW (FINDCDUW_-_GUIDAP_INTERFACE) ---
    UNFV2: tuple = (0.0, 0.0)  # UNFVY/2, UNFVZ/2: filtered thrust direction offsets in vehicle axes, rad
    OGABIAS: float = 0.0
    FLAGOODW: bool = False
    CPHI: tuple = ZERO         # commanded gimbal angles (N22), rad
    DELCDU: tuple = ZERO       # DELCDUX..Z: gimbal increment per 0.1-s DAP pass, rad (added to CDUD)
    OMEGAD: tuple = ZERO       # OMEGAPD, QD, RD commanded body rates, rad/s
    DELEROR: tuple = ZERO      # DELPEROR, DELQEROR, DELREROR lag angles, rad
    CSMDOCKD: bool = False

    # --- alarm history (FAILREG-like, appended by steps that raise alarms) ---
    ALARMS: list = field(default_factory=list)

    def copy(self) -> "Erasable":
        """Independent copy (for restarts / what-if studies)."""
        new = Erasable()
        for f in fields(self):
            v = getattr(self, f.name)
            setattr(new, f.name, list(v) if isinstance(v, list) else v)
        return new
