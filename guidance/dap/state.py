"""The DAP's erasable state (LM131R1 E6 DAP block and the unswitched DAP words), as one mutable dataclass.

Units: CDU angles and desired angles are integer CDU counts (two's complement at pi, 2^14 counts = 180 deg)
because the CDU quantisation feeds the rate derivation; jet times TJP/TJU/TJV are signed integer TIME6
counts (0.625 ms) because JTLST, RATELOOP and the 150-ms / 13.75-ms limits work on them; everything else
(rates, errors, offset accelerations, the 1/ACCS parameter block) is SI floats (rad, rad/s, rad/s^2, s).
Axis order of 3-lists is (P, Q, R) for rates and (P, U, V) for jet times (TJP, TJU, TJV are consecutive
in the listing).  Fresh-start and STARTDAP values are sourced on each field (FRESH_START_AND_RESTART
pp.213-225, DAPIDLER_PROGRAM STARTDAP p.1403, spec 3.4 and 13.1).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from math import pi

from .constants import C

__all__ = ["AxisLaw", "AccsBlock", "T6List", "DapState", "POSMAX", "CDU_MODULUS", "cdu_difference",
           "cdu_to_rad", "rad_to_cdu", "startdap", "fresh_start"]

POSMAX = 16383
"""The listing's POSMAX, used for an inactive TIME6 / T6NEXT / T6FURTHA slot."""
CDU_MODULUS = 2 * C.CDU_COUNTS_PER_PI
_RAD_PER_COUNT = pi / C.CDU_COUNTS_PER_PI


def cdu_difference(a: int, b: int) -> int:
    """a - b as the signed 15-bit difference MSU gives for two's-complement CDU angles (counts)."""
    half = C.CDU_COUNTS_PER_PI
    return (a - b + half) % CDU_MODULUS - half


def cdu_to_rad(counts: float) -> float:
    return counts * _RAD_PER_COUNT


def rad_to_cdu(angle: float) -> int:
    """Nearest CDU count of an angle (rad), wrapped into 0 .. 2^15 - 1 as the CDU register holds it."""
    return int(round(angle / _RAD_PER_COUNT)) % CDU_MODULUS


@dataclass
class AxisLaw:
    """One axis's 16 words of the 1/ACCONT block (P: BLOCKTOP-based, U: 1/ANET1, V: 1/ANET1 + 16).

    Index f = 0 firing negative jets, 1 positive; m = 0 min jets, 1 max jets; s = 0 rate positive, 1 not.
    inv_anet[f + 2m] = 1/ANET (s^2/rad); inv_acoast[s] = 1/ACOAST; accfct[f + 2m] = -1/(ANET + ANET^2/ACOAST);
    firedb/coastdb/axisdist[s] in rad; accsw = ACCSWU/ACCSWV (0 or +-1).
    """
    inv_anet: tuple = (0.0, 0.0, 0.0, 0.0)
    inv_acoast: tuple = (0.0, 0.0)
    accfct: tuple = (0.0, 0.0, 0.0, 0.0)
    firedb: tuple = (0.0, 0.0)
    coastdb: tuple = (0.0, 0.0)
    axisdist: tuple = (0.0, 0.0)
    accsw: int = 0


@dataclass
class AccsBlock:
    """What 1/ACCS leaves for the DAP: the TJETLAW parameter block and the coupling/gimbal words."""
    p: AxisLaw = field(default_factory=AxisLaw)
    u: AxisLaw = field(default_factory=AxisLaw)
    v: AxisLaw = field(default_factory=AxisLaw)
    flat: float = 0.0                       # FLAT (rad)
    zone3lim: float = 0.0                   # ZONE3LIM (s)
    coeffq: float = -0.70711                # COEFFQ, COEFFR (ROT-TOUV)
    coeffr: float = 0.70711
    jacc: tuple = (0.0, 0.0, 0.0)           # 1JACC, 1JACCQ, 1JACCR (rad/s^2, one jet)
    jaccu: float = 0.0                      # 1JACCU (rad/s^2, one jet, U and V)
    l_pvt_cg_ft: float = 0.0                # L,PVT-CG (ft)
    accdot: tuple = (0.0, 0.0)              # ACCDOTQ, ACCDOTR (rad/s^3, magnitudes)
    k: tuple = (0.0, 0.0)                   # KQ, KRDAP = 0.3 ACCDOT
    lemmass_kg: float = 0.0
    aos_uv: tuple = (0.0, 0.0)              # AOSU, AOSV (rad/s^2)


@dataclass
class T6List:
    """JTLST's three-slot jet list (T6-RUPT_PROGRAMS, Q,R JTLST p.1448).

    time6: TIME6 (counts until the next T6RUPT, POSMAX inactive); t6next, t6furtha: deltas after it;
    indices: axis index of each slot (0 P, 4 U, 13 V).
    """
    time6: int = POSMAX
    t6next: int = POSMAX
    t6furtha: int = POSMAX
    index: list = field(default_factory=lambda: [0, 0, 0])

    def active(self) -> bool:
        return self.time6 != POSMAX


@dataclass
class DapState:
    """The DAP erasable.  Defaults are STARTDAP's values (spec 3.4) with the fresh-start DB and flags."""
    # --- desired attitude and FINDCDUW interface
    cdud: list = field(default_factory=lambda: [0, 0, 0])        # CDUXD/YD/ZD (counts); STARTDAP: ZATTEROR
    delcdu: list = field(default_factory=lambda: [0, 0, 0])      # DELCDUX/Y/Z: subtracted each pass (counts)
    omegad: list = field(default_factory=lambda: [0.0, 0.0, 0.0])  # OMEGAPD/QD/RD (rad/s)
    lag: list = field(default_factory=lambda: [0.0, 0.0, 0.0])   # DELPEROR/QEROR/REROR (rad)
    # --- estimator
    cdu_old: list = field(default_factory=lambda: [0, 0, 0])     # OLDXFORP, OLDYFORP, OLDZFORQ
    sample: list = field(default_factory=lambda: [0, 0, 0])      # DAPTREG4/5/6: this pass's CDU sample
    omega: list = field(default_factory=lambda: [0.0, 0.0, 0.0])  # OMEGAP/Q/R; STARTDAP 0
    traped: list = field(default_factory=lambda: [0.0, 0.0, 0.0])  # TRAPEDP/Q/R (rate units, rad/s); STARTDAP 0
    ntraps: list = field(default_factory=lambda: [C.NTRAPS_START] * 3)  # NPTRAPS/NQTRAPS/NRTRAPS
    aos: list = field(default_factory=lambda: [0.0, 0.0])        # AOSQ, AOSR (rad/s^2); STARTDAP 0
    alpha: list = field(default_factory=lambda: [0.0, 0.0])      # ALPHAQ, ALPHAR (downlink copies)
    aosterm: list = field(default_factory=lambda: [0.0, 0.0])    # AOSQTERM, AOSRTERM (rad/s per pass)
    jetrate: list = field(default_factory=lambda: [0.0, 0.0, 0.0])  # JETRATE, JETRATEQ, JETRATER (rad/s)
    edot: list = field(default_factory=lambda: [0.0, 0.0, 0.0])  # EDOTP, EDOTQ, EDOTR (rad/s)
    errors: list = field(default_factory=lambda: [0.0, 0.0, 0.0])  # PERROR, QERROR, RERROR (rad)
    m_matrix: tuple = (0.0, 1.0, 0.0, 0.0, 1.0)                  # M11, M21, M22, M31, M32 (GPMATRIX, T4RUPT)
    # --- jets
    tj: list = field(default_factory=lambda: [0, 0, 0])          # TJP, TJU, TJV (TIME6 counts); STARTDAP 0
    no_jets: list = field(default_factory=lambda: [2, 2, 2])     # NO.PJETS/UJETS/VJETS (estimated start: 2)
    skip: list = field(default_factory=lambda: [4, 4])           # SKIPU, SKIPV: 4 run, 0 skip; STARTDAP 4
    paxis_run: bool = True                                       # RCSFLAGS bit 12 (1: run the P law); STARTDAP 1
    aorbsyst: bool = False                                       # FLAGWRD5 AORBSYST (P couple)
    channel5: int = 0
    channel6: int = 0
    nextp: int = 0                                               # NEXTP/U/V: translation codes (0 in AUTO)
    nextu: int = 0
    nextv: int = 0
    ch5mask: int = 0                                             # failed jets (RCSMONIT), 1 = do not use
    ch6mask: int = 0
    t6: T6List = field(default_factory=T6List)
    # --- trim gimbal
    negu: list = field(default_factory=lambda: [0, 0])           # NEGUQ, NEGUR (+1, 0, -1); STARTDAP 0
    accdot_signed: list = field(default_factory=lambda: [0.0, 0.0])  # QACCDOT, RACCDOT (rad/s^3)
    gimbal_timer: list = field(default_factory=lambda: [-1, -1])  # QGIMTIMR, RGIMTIMR (-1 = NEGMAX inactive)
    channel12: int = 0                                           # only bits 9-12 (trim gimbal) are modelled
    callgmbl: bool = False                                       # RCSFLAGS bit 5
    cotroler: int = 0                                            # COTROLER; STARTDAP 0
    ingts: int = 0                                               # INGTS; STARTDAP 0
    allowgts: int = 0                                            # ALLOWGTS; STARTDAP 0
    # --- flags (DAPBOOLS etc.); fresh start BOOLSTRT 21322 sets USEQRJTS and DRIFTBIT
    useqrjts: bool = True
    driftbit: bool = True
    xovinhib: bool = False                                       # DAPBOOLS XOVINHIB (BOOLSTRT: clear); SERVICER
                                                                 # sets it below 30,000 ft, VRTSTART (P66) clears it
    accsokay: bool = False                                       # DAPBOOLS ACCSOKAY (set at the end of 1/ACCS)
    dsplyalt: bool = False                                       # RCSFLAGS bit 4 (NEEDLER on alternate passes)
    db: float = C.MAXDB_RAD                                      # DB (fresh start MAXDB 5 deg)
    block: AccsBlock = field(default_factory=AccsBlock)
    # --- pass bookkeeping
    t5adr: str = "DAPIDLER"                                      # T5ADR: "PAXIS" or "DAPIDLER"
    jask_in_progress: bool = False                               # DAPZRUPT > 0
    idler_job_requested: bool = False                            # RCSFLAGS bit 13
    downtork: list = field(default_factory=lambda: [0.0] * 6)    # DOWNTORK (+/- per axis, jet-s)
    # --- display and U,V working words
    needle_init: int = 0                                         # RCSFLAGS bits 3,2: 4 first, 2 second pass, 0 run
    ak: list = field(default_factory=lambda: [0.0, 0.0, 0.0])    # AK, AK1, AK2 (needle inputs, rad)
    uv_errors: list = field(default_factory=lambda: [0.0, 0.0])  # UERROR, VERROR (rad)
    uv_rates: list = field(default_factory=lambda: [0.0, 0.0])   # OMEGAU, OMEGAV (rate errors, rad/s)
    sensetyp: int = 0                                            # SENSETYP (0 in a DPS burn without translation)
    snuffbit: bool = False                                       # FLAGWRD5 SNUFFBIT (spec open question 5: clear)
    apsflag: bool = False                                        # FLGWRD10 APSFLAG (descent: clear)
    firefct_p: float = 0.0                                       # FIREFCT of the last P TJETLAW call (rad)
    last_zones: dict = field(default_factory=dict)               # axis -> TJETLAW zone of the last call (diagnostic)


def fresh_start() -> DapState:
    """The DAP erasable after a fresh start: DAP idling (T5ADR = DAPIDLER), DB = MAXDB, USEQRJTS/DRIFTBIT set."""
    return DapState()


def startdap(state: DapState, cdu) -> DapState:
    """STARTDAP (DAPIDLER_PROGRAM p.1403): ZATTEROR, zero the estimator and gimbal words, arm the first pass."""
    state.cdud = list(cdu)
    state.delcdu = [0, 0, 0]
    state.omegad = [0.0, 0.0, 0.0]
    state.lag = [0.0, 0.0, 0.0]
    state.tj = [0, 0, 0]
    state.omega = [0.0, 0.0, 0.0]
    state.traped = [0.0, 0.0, 0.0]
    state.aos = [0.0, 0.0]
    state.alpha = [0.0, 0.0]
    state.aosterm = [0.0, 0.0]
    state.negu = [0, 0]
    state.accdot_signed = [0.0, 0.0]
    state.allowgts = 0
    state.cotroler = 0
    state.ingts = 0
    state.gimbal_timer = [0, 0]
    state.callgmbl = False
    state.cdu_old = list(cdu)
    state.paxis_run = True
    state.skip = [4, 4]
    state.t6 = T6List()
    state.nextp = state.nextu = state.nextv = 0
    state.ntraps = [C.NTRAPS_START] * 3
    state.jask_in_progress = False
    state.t5adr = "PAXIS"
    return state
