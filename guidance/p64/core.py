"""P63/P64 landing-guidance pass, translated from the Luminary LUNAR_LANDING_GUIDANCE_EQUATIONS listing.

Page numbers are Luminary178 LLGE (virtualagc @1e84da11, pp. 794-830).  Floating point unless a
comment says "FIXED POINT".  Frames: SM/platform (XP up through the site at the reference time, ZP
downrange, YP right); CG rows XG, YG, ZG in SM (guidance frame, origin LAND).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .erasable import P64Erasable
from .fixedpoint import (WORDMAX, ccs_branch, oc_add, octal_to_word, to_sp_word, ttf8_high_word,
                         truncate_toward_zero)

MOONRATE = 2.6616995e-6          # rad/s (2.6616995E-8 rad/cs, CONTROLLED_CONSTANTS)
MU_MOON = 4.902778e12            # m^3/s^2 (MUM)
HIGHESTF = 43454.6769            # N (HIGHESTF 2DEC 4.34546769 B-12, units of 10^4 N) [inference on units]
PROJMAX = 0.42262                # sin 25 deg (listing: .42262 B-3, compared with PROJ at 1/8 size)
PROJMIN = 0.25882                # sin 15 deg
DEPRCRIT = -0.02                 # 2DEC -.02 B-1 (x of the half-unit vector vs -.01)
P64DB_DEG = 0.3                  # P64DB OCT 00155
ELBIAS = 0.0                     # window-bending LPD bias (E-memory; NASSP 0)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def lunar_rate_sm(lat_deg: float, az_deg: float) -> np.ndarray:
    """WM in SM for a site at latitude lat, approach azimuth az (east of north). [inference, spec 0]"""
    p, a = math.radians(lat_deg), math.radians(az_deg)
    return MOONRATE * np.array([math.sin(p), -math.cos(p) * math.sin(a), math.cos(p) * math.cos(a)])


# --------------------------------------------------------------------------------------------------
# Landing site: TTFINCR and the 1/8-m truncation
# --------------------------------------------------------------------------------------------------

def quantise_land(new_true: np.ndarray, old: np.ndarray, fix: bool, mode: str) -> np.ndarray:
    """FIXED POINT.  VXSC /LAND/ of a half-unit vector gives LAND/2 as a DP at 2^24 m (LSB 1/16 m),
    truncated; VSL1 doubles it, so LAND lands on a 1/8-m grid (TTFINCR p.800, REDES1 p.802).  With the
    M194 fix (|LAND| doubled first, no VSL1) the grid is 1/16 m.

    mode 'm194': the update (new - old) truncated toward zero per component (M194: "The updating is
    truncated to an integer 1/8 m"; 2.125 m steps).  mode 'coordinate': each coordinate truncated toward
    zero (literal sign-magnitude DP truncation) -- the [gap] alternative, see docs/memo194/results.md."""
    q = 1.0 / 16.0 if fix else 1.0 / 8.0
    if mode == "m194":
        d = new_true - old
        return old + np.array([truncate_toward_zero(x + math.copysign(1e-9, x), q) for x in d])
    if mode == "coordinate":
        return np.array([truncate_toward_zero(x + math.copysign(1e-9, x), q) for x in new_true])
    if mode == "none":                 # no truncation (truth runs, not an LGC behaviour)
        return new_true.copy()
    raise ValueError(mode)


def rotate_site(land: np.ndarray, land_abs: float, wm: np.ndarray, dt_s: float) -> np.ndarray:
    """Exact TTFINCR rotation: |LAND| UNIT(LAND - (dt LAND) x WM) (p.800), floating point."""
    return land_abs * unit(land - np.cross(dt_s * land, wm))


def TTFINCR(st: P64Erasable, ttf8tmp: float) -> None:
    """TTF/8 += (TPIP-TPIPOLD)/8; LAND rotated for lunar spin and truncated; TDISPSET; LAND += DLAND
    (noun 69), |LAND| recomputed, DLAND zeroed.  Listing TTFINCR, p.800-801."""
    dt = (st.tpip - st.tpipold) / 100.0
    new_true = rotate_site(st.land, st.land_abs, st.wm, dt)
    st.land_true = rotate_site(st.land_true, np.linalg.norm(st.land_true), st.wm, dt)
    landtemp = quantise_land(new_true, st.land, st.opts.fix, st.opts.quant_mode)
    st.trunc_err = landtemp - new_true
    st.site_step = landtemp - st.land
    st.ttf = ttf8tmp + dt
    TDISPSET(st)
    st.land = landtemp + st.dland
    st.land_true = st.land_true + st.dland
    st.land_abs = float(np.linalg.norm(st.land))      # ABVAL, not re-quantised
    st.dland = np.zeros(3)


def TDISPSET(st: P64Erasable) -> None:
    """TTFDISP and TREDES = clamp(tgo - TCGFAPPR - 4 s, 0, 99) whole seconds ("TREDES BECOMES ZERO TWO
    PASSES BEFORE TCGFAPPR IS REACHED").  FIXED POINT: TCGFAPPR word + TTF/8 high word (8-cs LSB),
    MP TREDESCL (-.08) truncates.  Listing TDISPSET, p.827-828."""
    st.ttfdisp = st.ttf
    a = st.prog.word(st.prog.addr("TCGFAPPR")) + ttf8_high_word(st.ttf)
    secs = math.trunc(-a * to_sp_word(0.08, 0) / 16384.0)          # high word of the MP product
    st.tredes = int(max(0, min(99, secs - 4)))


# --------------------------------------------------------------------------------------------------
# Redesignation
# --------------------------------------------------------------------------------------------------

def COUNTEM(st: P64Erasable, az_clicks: int = 0, el_clicks: int = 0, attitude_hold: bool = False) -> None:
    """One hand-controller deflection each: +AZ (BIT5) AZINCR1 += AZEACH, -AZ (BIT6); +EL (BIT2,
    '-PITCH') ELINCR1 += ELEACH, -EL (BIT1); skipped in attitude hold.  Listing COUNT'EM, p.823-824.
    (PITFALL only runs in P64 with RUPT10 enabled.)"""
    if attitude_hold or st.mode != 64 or not st.rupt10_enabled:
        return
    st.azincr1 += az_clicks * st.prog.azeach
    st.elincr1 += el_clicks * st.prog.eleach


def REDESIG(st: P64Erasable, r: np.ndarray, ynb: np.ndarray) -> None:
    """If REDFLAG and TREDES != 0 (runs even with zero clicks): u' = u + AZINCR YNB - ELINCR (u x YNB),
    u = UNIT(LAND - R); u'_x limited to DEPRCRIT; then REDES1.  Listing REDESIG, p.801-802."""
    if not st.redflag or st.tredes == 0:
        return
    el, az = st.elincr1, st.azincr1
    st.elincr1 = st.azincr1 = 0.0
    u = unit(st.land - r)
    up = u + az * ynb - el * np.cross(u, ynb)
    if not up[0] < DEPRCRIT:          # BMN REDES1 (half-size compare with DEPRCRIT/2)
        up[0] = DEPRCRIT
    REDES1(st, r, up)


def REDES1(st: P64Erasable, r: np.ndarray, up: np.ndarray) -> None:
    """LAND := VSL1(|LAND| UNIT(R + u'(LAND_x - R_x)/u'_x)), the same 1/8-m truncation as TTFINCR.
    Listing REDES1, p.802."""
    new_true = st.land_abs * unit(r + up * (st.land[0] - r[0]) / up[0])
    moved = new_true - st.land
    st.land = quantise_land(new_true, st.land, st.opts.fix, st.opts.quant_mode)
    # the truth site follows the intended (unquantised) redesignation
    if np.linalg.norm(moved) > 1e-6:
        st.land_true = st.land_true + moved


# --------------------------------------------------------------------------------------------------
# State in guidance coordinates, time to go, guidance law
# --------------------------------------------------------------------------------------------------

def RGVGCALC(st: P64Erasable, r: np.ndarray, v: np.ndarray, xnb: np.ndarray) -> None:
    """ANGTERM = V + R x WM; VGU = CG ANGTERM; RGU = CG (R - LAND); RANGEDSP = |RGU|; LOOKANGL =
    ARCSIN(UNIT(R - LAND).XNBPIP) + 1/2 DEG + ELBIAS in whole degrees.  Uses the CG erected on the
    PREVIOUS pass.  Listing RGVGCALC, p.803-804."""
    st.angterm = v + np.cross(r, st.wm)
    st.vgu = st.cg @ st.angterm
    st.rgu = st.cg @ (r - st.land)
    st.rangedsp = float(np.linalg.norm(st.rgu))
    s = float(np.dot(unit(r - st.land), xnb))
    half_revs = math.asin(max(-1.0, min(1.0, s))) / math.pi + 0.00278 + ELBIAS
    st.lookangl = int(math.trunc(half_revs * 180.0))     # MP 180DEGS keeps the high word


class RootFailure(Exception):
    """ROOTPSRS gave up after eight passes (alarm 01406 via WHATALM)."""


def ROOTPSRS(coefs: list[float], x0: float, precroot: float = 2.0 ** -7) -> tuple[float, int]:
    """Klumpp's DP Newton root finder: start at the guess, stop when |dx| <= PRECROOT |x0| (BIT8 =
    2^-7), fail when the iteration counter reaches BIT4 (8).  coefs = [A0, A1, A2, A3].
    Listing ROOTPSRS, p.825-827."""
    crit = abs(precroot * x0)
    der = [k * coefs[k] for k in range(1, len(coefs))]
    x, mode = x0, 0
    while True:
        f = sum(c * x ** k for k, c in enumerate(coefs))
        fp = sum(c * x ** k for k, c in enumerate(der))
        dx = f / fp
        x -= dx
        if mode & 8:
            raise RootFailure(x)
        mode += 1
        if abs(dx) <= crit:
            return x, mode


def TTF8CL(st: P64Erasable, phase: int) -> None:
    """TTF/8 from the cubic 8J x^3 + 6A x^2 + (0.75 VGUz + V*/8) x + 0.375 (RDGz - RGUz) = 0, x = TTF/8,
    starred words read through TARGTDEX (VDG2TTF,1 ...), ROOTPSRS from the last TTF/8, TDISPSET.
    Listing TTF/8CL, p.804-805."""
    p = st.prog
    a3 = 8.0 * p.star("J", phase)
    a2 = p.star("A", phase)
    a1 = 0.75 * st.vgu[2] + p.star("V", phase) / 8.0
    a0 = 0.375 * (p.vec("R", phase)[2] - st.rgu[2])
    x, _ = ROOTPSRS([a0, a1, a2, a3], st.ttf / 8.0)
    st.ttf = 8.0 * x
    TDISPSET(st)


def quad_coefficients(ttf: float, leadtime: float) -> tuple[float, float, float, float]:
    """QUADGUID coefficients (cA, cR, cVD, cV) from rho = max(0, tgo - |LEADTIME|)/tgo."""
    tgo = -ttf
    rho = max(0.0, tgo + leadtime) / tgo            # LEADTIME is negative
    return (6 * rho * rho - 6 * rho + 1, 3 * rho * rho - 2 * rho, 4 * rho * rho - 3 * rho,
            2 * rho * rho - rho)


def QUADGUID(st: P64Erasable, phase: int) -> np.ndarray:
    """ACG = cA ADG + 6(cVD VDG + cV VGU)/TTF + 12 cR (RDG - RGU)/TTF^2 in the guidance frame: the
    quartic's acceleration LEADTIME ahead; targets via TARGTDEX, ZEROMID where the revision has it.
    Listing QUADGUID, p.805-806."""
    p = st.prog
    cA, cR, cVD, cV = quad_coefficients(st.ttf, p.value("LEADTIME"))
    T = st.ttf
    return (cA * p.vec("A", phase) + 6.0 * (cVD * p.vec("V", phase) + cV * st.vgu) / T
            + 12.0 * cR * (p.vec("R", phase) - st.rgu) / (T * T))


def AFCCALC(st: P64Erasable, acg: np.ndarray, gvec: np.ndarray, mass: float) -> None:
    """UNFC/2 = CG^T ACG - GDT/2/GSCALE (thrust acceleration command, SM); /AFC/ = |UNFC/2| stored
    before limiting; the platform-Z component limited to -sqrt((HIGHESTF/MASS)^2 - ax^2 - ay^2).
    Listing AFCCALC1-3, p.807."""
    u = st.cg.T @ acg - gvec
    st.afc = float(np.linalg.norm(u))
    amax2 = (HIGHESTF / mass) ** 2 - u[0] ** 2 - u[1] ** 2
    amax = math.sqrt(amax2) if amax2 > 0 else 0.0
    if u[2] + amax < 0:
        u[2] = -amax
    st.unfc2 = u


def EXTLOGIC(st: P64Erasable) -> bool:
    """Phase switch: if TENDxxxx[WCHPHASE] + TTF/8 > 0 (tgo < TENDxxxx) then WCHPHASE := WCHPHOLD + 1,
    FLPASS0 := 0.  FIXED POINT: SP words, TTF/8 high word, BZMF.  Listing EXTLOGIC, p.807-808."""
    name = ["TENDBRAK", "TENDAPPR"][st.wchphase]
    a = oc_add(st.prog.word(st.prog.addr(name)), ttf8_high_word(st.ttf))
    if a == "-0" or a <= 0:
        return False
    st.wchphase = st.wchphold + 1
    st.flpass0 = 0
    return True


def targtdex(st: P64Erasable, index: int) -> int:
    """TARGTDEX[index]; index 2 reads the word after the table (the ?GUIDSUB EXIT, 77776)."""
    t = st.prog.targtdex
    return t[index] if 0 <= index < len(t) else st.prog.exit_word


def CGCALC(st: P64Erasable, r: np.ndarray) -> bool:
    """Erect CG: XG = UNIT(LAND), YG = UNIT(UNIT(LAND + GAIN (TTF/8) ANGTERM - R) x UNIT(LAND)),
    ZG = XG x YG, inside the TCGF/TCGI window.  FIXED POINT for the window test and the gain word, both
    read through TARGTDEX indexed by WCHPHASE (L178, LM131R1: the M194 mistake) or WCHPHOLD (L210).
    Listing CGCALC, p.808 ("NUMERO MYSTERIOSO"); L210 p.808."""
    p = st.prog
    idx = st.wchphase if p.cgcalc_index == "WCHPHASE" else st.wchphold
    t = targtdex(st, idx)
    hi = ttf8_high_word(st.ttf)
    base = p.addr("TCGFBRAK") + t
    if p.window_test == "L178":
        # DCA: A = c(base), L = c(base+1); AD TTF/8; XCH L; AD TTF/8; CCS A; CCS L
        a_f = oc_add(p.word(base), hi)
        a_i = oc_add(p.word(base + 1), hi)
        b = ccs_branch(a_i)
        erect = (b == 3) or (b == 0 and ccs_branch(a_f) >= 2)
    else:
        # L210: DLOAD* TCGFBRAK,1; DAS (TTF/8, TTF/8); CCS MPAC+1: erect iff TCGI + TTF/8 < 0 or -0
        erect = ccs_branch(oc_add(p.word(base + 1), hi)) >= 2
    st.last_erected = erect
    if not erect:
        st.last_gain = None
        return False
    gain = p.dp(p.addr("GAINBRAK") + t, 0)          # GAINBRAK,1 with X1 = -TARGTDEX[idx]
    st.last_gain = gain
    xg = unit(st.land)
    aim = st.land + gain * st.ttf * st.angterm / 4.0 - r   # (TTF/8) ANGTERM read at 2^24 m = TTF V/4
    yg = unit(np.cross(unit(aim), xg))
    zg = np.cross(xg, yg)
    st.cg = np.vstack([xg, yg, zg])
    return True


# --------------------------------------------------------------------------------------------------
# Window pointing
# --------------------------------------------------------------------------------------------------

def lpd_blend(proj: float) -> tuple[float, float]:
    """(b_Z, b_LOS) = (max(0, PROJMAX - PROJ), max(0, PROJ - PROJMIN)) (the POSMAX overflow trick)."""
    return max(0.0, PROJMAX - proj), max(0.0, proj - PROJMIN)


def EXNORM(st: P64Erasable, r: np.ndarray, xnb: np.ndarray) -> float:
    """UNWC/2 = b_Z ZG + b_LOS UNIT(LAND - R) with PROJ = (UNIT(LAND - R) x XNBPIP).YG (= cos LPD angle
    for a planar approach): line of sight below 65 deg, ZG beyond 75 deg, linear in cos between
    (UNWCLOOP).  Uses the CG erected THIS pass.  OGABIAS := AZBIAS.  Not normalised (LGC scale 1/16
    dropped).  Listing EXNORM/UNWCLOOP, p.809-810.  Returns PROJ."""
    u = unit(st.land - r)
    proj = float(np.dot(np.cross(u, xnb), st.cg[1]))
    bz, bl = lpd_blend(proj)
    st.unwc2 = bz * st.cg[2] + bl * u
    st.ogabias = st.prog.value("AZBIAS")
    return proj


def EXBRAK(st: P64Erasable, r: np.ndarray) -> None:
    """P63 window vector UNWC/2 := UNIT(R).  Listing EXBRAK, p.809."""
    st.unwc2 = unit(r)


# --------------------------------------------------------------------------------------------------
# The pass
# --------------------------------------------------------------------------------------------------

@dataclass
class P64PassResult:
    """What one pass hands to the machine (SERVICER job) and to FINDCDUW."""
    action: str                      # 'GUIDE' (P63/P64 pass ran), 'STARTP66' (next program is P66)
    phase: int                       # WCHPHOLD of this pass (1: P64 outputs)
    unfc2: np.ndarray | None = None  # thrust acceleration command, SM, m/s^2 (UNFC/2, not unit)
    afc: float = 0.0                 # /AFC/ for THROTTLE (m/s^2)
    unwc2: np.ndarray | None = None  # window command for FINDCDUW (-2 entry)
    ogabias: float = 0.0
    phase_switched: bool = False     # EXTLOGIC switched phase this pass (final pass of the phase)
    erected: bool = False
    gain: float | None = None
    display: dict = field(default_factory=dict)
    ttf: float = 0.0
    proj: float | None = None


def p64_pass(st: P64Erasable, r: np.ndarray, v: np.ndarray, time_cs: float, mass: float,
             xnb: np.ndarray, ynb: np.ndarray, gvec: np.ndarray | None = None) -> P64PassResult:
    """One landing-guidance pass (LUNLAND -> GUILDRET ... DISPEXIT), throttle-up assumed (ZOOMBIT set),
    automatic (no attitude hold, RODCOUNT = 0), STEERSW up, no overflow."""
    r = np.asarray(r, float)
    v = np.asarray(v, float)
    if gvec is None:
        gvec = -MU_MOON * r / np.linalg.norm(r) ** 3
    # GUILDRET (p.799)
    st.tpipold = st.tpip
    st.tpip = float(time_cs)
    ttf8tmp = st.ttf
    if st.flpass0 == 0:
        if st.wchphase == 2:                               # NEWPHASE+2 = STARTP66
            return P64PassResult(action="STARTP66", phase=2, ttf=st.ttf)
        if st.wchphase == 1:                               # STARTP64 (p.799)
            st.mode = 64
            ttf8tmp += st.prog.value("DELTTFAP")
            st.rupt10_enabled = True
            st.db_deg = P64DB_DEG
            st.redflag = False
    TTFINCR(st, ttf8tmp)
    phase = st.wchphase
    if phase == 1:                                          # PREGUIDE
        REDESIG(st, r, ynb)
    RGVGCALC(st, r, v, xnb)
    TTF8CL(st, phase)
    acg = QUADGUID(st, phase)
    AFCCALC(st, acg, gvec, mass)
    st.wchphold = st.wchphase
    st.flpass0 += 1
    switched = EXTLOGIC(st)
    if switched and st.opts.config == "A" and st.wchphold == 1:
        # M194 A: JAPFG*+1 := POSMAX after its final use in TTF/8 (the TTF/8CL above).
        st.prog.poke(st.prog.addr("JAPFG*") + 1, WORDMAX)
    erected = CGCALC(st, r)
    proj = None
    if st.wchphold == 1:
        proj = EXNORM(st, r, xnb)
    else:
        EXBRAK(st, r)
    disp = P64DISPS(st, r, v) if st.wchphold == 1 else {"verb_noun": "V06N63"}
    return P64PassResult(action="GUIDE", phase=st.wchphold, unfc2=st.unfc2.copy(), afc=st.afc,
                         unwc2=st.unwc2.copy(), ogabias=st.ogabias, phase_switched=switched,
                         erected=erected, gain=st.last_gain, display=disp, ttf=st.ttf, proj=proj)


def P64DISPS(st: P64Erasable, r: np.ndarray, v: np.ndarray) -> dict:
    """V06N64: TREDES = 0 -> REDFLAG cleared, static; REDFLAG clear -> flashing (PROCEED -> P64CEED);
    else static.  Noun 64 registers [gap: PINBALL noun table not checked]: R1 TREDES/LOOKANGL,
    R2 altitude rate, R3 altitude.  Listing P64DISPS, p.812."""
    if st.tredes == 0:
        st.redflag = False
        flashing = False
    else:
        flashing = not st.redflag
    ur = unit(r)
    return {"verb_noun": "V06N64", "flashing": flashing, "TREDES": st.tredes, "LOOKANGL": st.lookangl,
            "HDOT": float(np.dot(v, ur)), "H": float(np.linalg.norm(r) - st.land_abs),
            "RANGEDSP": st.rangedsp}


def P64CEED(st: P64Erasable) -> None:
    """PROCEED on the flashing V06N64: ELINCR1 = AZINCR1 = 0, REDFLAG set.  Listing P64CEED, p.812."""
    st.elincr1 = st.azincr1 = 0.0
    st.redflag = True


def apply_config(st: P64Erasable) -> None:
    """Load the erasable changes of M194 configuration C (A is applied inside the final pass)."""
    if st.opts.config == "C":
        st.prog.poke("TCGFBRAK", octal_to_word("77776"))
        st.prog.poke("TCGFAPPR", octal_to_word("00257"))
