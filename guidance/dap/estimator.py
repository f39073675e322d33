"""The DAP's state estimator, one call per pass in the listing's order (KALMAN_FILTER RATELOOP/ROTORQUE,
P-AXIS_RCS_AUTOPILOT BACKP and WORKTIME, pp.1415-1419, 1462-1463; spec 5).

- RATELOOP credits last pass's jet times (TJV, TJU, TJP): |TJ| >= 162 counts -> 0.1 jet-s and TJ -/+ 160
  kept for the next pass; 0 < |TJ| <= 161 -> TJ x 11/16384 jet-s ("10.24 PLUS") and TJ := 0; times N jets.
- ROTORQUE/BACKP: JETRATER = (U + V) 1JACCR, JETRATEQ = (U - V) 1JACCQ, JETRATE = P 1JACC.
- BACKP: measured rates from the CDU changes (counts) through the M matrix, the trap filter with its dead
  zone (|TRAPED| >= 512 LSB at pi/4: LMTRAP 77001), the Q/R offset-acceleration update at a trap, then the
  prediction OMEGA += JETRATE + AOSTERM.
- WORKTIME: AOS += xACCDOT x CALLCODE (0.1016 s); AOSTERM = 0.1 s x AOS.  DRIFTBIT zeroes them instead.

Rates and TRAPED are SI floats (rad/s); the CDU differences are exact integer counts; N counters are ints.
"""
from __future__ import annotations

from math import cos, sin
from typing import NamedTuple

from .constants import C
from .state import DapState, cdu_difference, cdu_to_rad

__all__ = ["EstimatorResult", "gpmatrix", "rateloop", "backp", "estimate", "TRAP_LIMIT_RADPS"]

TRAP_LIMIT_RADPS = (C.LMTRAP_LSB + 2) * C.RATE_LSB_RADPS
"""BACKP traps when CCS gives |TRAPED| - 1 and adding LMTRAP (-510) stays positive: |TRAPED| >= 512 LSB."""


class EstimatorResult(NamedTuple):
    """Segments of the path taken, and what the pass learnt."""
    path: tuple             # cost segment names
    traps: tuple            # (P, Q, R) True where a trap event corrected the rate
    credits: tuple          # jet-seconds credited this pass (P, U, V), signed
    measured: tuple         # measured body rates (rad/s)


def gpmatrix(cdu) -> tuple:
    """GPMATRIX (T4RUPT DAPT4S, p.190): (M11, M21, M22, M31, M32) from CDUX = OG, CDUZ = MG (counts)."""
    og = cdu_to_rad(cdu[0])
    mg = cdu_to_rad(cdu[2])
    return (sin(mg), cos(mg) * cos(og), sin(og), -cos(mg) * sin(og), cos(og))


def rateloop(state: DapState):
    """RATELOOP: credit last pass's TJV, TJU, TJP.  Returns ((P, U, V) jet-seconds, path segments)."""
    credits = [0.0, 0.0, 0.0]
    path = ["RATELOOP"]
    for axis in (2, 1, 0):
        tj = state.tj[axis]
        if tj == 0:
            continue
        if abs(tj) > C.CREDIT_SMALL_MAX:
            sign = 1 if tj > 0 else -1
            state.tj[axis] = tj - sign * C.CREDIT_LONG_COUNTS
            credit = sign * C.CREDIT_LONG_S
            path.append("RATELOOP_LONG_TJ")
        else:
            credit = tj * C.CREDIT_SMALL_PER_COUNT
            state.tj[axis] = 0
            path.append("RATELOOP_SHORT_TJ")
        credit *= state.no_jets[axis]
        credits[axis] = credit
        state.downtork[2 * axis + (0 if credit > 0 else 1)] += credit
    return tuple(credits), path


_RATE_LIMIT = C.RATE_LIMIT_RADPS
_RAD_PER_COUNT = cdu_to_rad(1)
_PERIOD = C.DAP_PERIOD_S


def _limit(x: float) -> float:
    lim = C.RATE_LIMIT_RADPS
    return lim if x > lim else (-lim if x < -lim else x)


def backp(state: DapState, credits, m_matrix):
    """ROTORQUE + BACKP rate derivation, trap filter and AOS update; returns (traps, measured, path)."""
    path = ["ROTORQUE", "BACKP_RATES"]
    block = state.block
    jp, jq, jr = block.jacc
    cp, cu, cv = credits
    jetrate = (cp * jp, (cu - cv) * jq, (cu + cv) * jr)
    state.jetrate = list(jetrate)
    aosterm = (0.0, state.aosterm[0], state.aosterm[1])
    traped = state.traped
    for a in range(3):
        traped[a] -= 0.5 * (jetrate[a] + aosterm[a])
    sample, old = state.sample, state.cdu_old
    dx = cdu_difference(sample[0], old[0])
    dy = cdu_difference(sample[1], old[1])
    dz = cdu_difference(sample[2], old[2])
    state.cdu_old = list(sample)
    m11, m21, m22, m31, m32 = m_matrix
    sums = (dx + m11 * dy, m21 * dy + m22 * dz, m31 * dy + m32 * dz)   # counts per 0.1 s
    measured = []
    omega = state.omega
    lim = _RATE_LIMIT
    for a in range(3):
        s = sums[a]
        # SUBDIVDE: a non-zero high word (|sum| >= 1 count) takes the overflow test (spec 12.4: +3/+4)
        if s >= 1.0:
            path.append("SUBDIVDE_POS")
        elif s <= -1.0:
            path.append("SUBDIVDE_NEG")
        rate = s * _RAD_PER_COUNT / _PERIOD                 # _limit(cdu_to_rad(s) / DAP_PERIOD_S) written out
        rate = lim if rate > lim else (-lim if rate < -lim else rate)
        measured.append(rate)
        x = traped[a] + rate - omega[a]
        traped[a] = lim if x > lim else (-lim if x < -lim else x)
    path.append("BACKP_TRAPS")
    traps = [False, False, False]
    for a in range(3):
        if abs(traped[a]) >= TRAP_LIMIT_RADPS:
            traps[a] = True
            n_old = state.ntraps[a]
            delta = traped[a] / n_old
            traped[a] = 0.0
            omega[a] = _limit(omega[a] + delta)
            state.ntraps[a] = C.LMOMEGAN
            if a > 0:
                state.aos[a - 1] += delta / ((n_old + C.LMKAOSN) * C.DAP_PERIOD_S)
                path.append("TRAP_QR")
            else:
                path.append("TRAP_P")
        state.ntraps[a] += 1
        x = omega[a] + jetrate[a] + aosterm[a]
        omega[a] = lim if x > lim else (-lim if x < -lim else x)
    return tuple(traps), tuple(measured), path


def worktime(state: DapState) -> list:
    """WORKTIME (or the DRIFTBIT zeroing): propagate AOS by the gimbal jerk; AOSTERM for the next pass."""
    if state.driftbit:
        state.alpha = [0.0, 0.0]
        state.aosterm = [0.0, 0.0]
        state.aos = [0.0, 0.0]
        return ["AOS_ZERO_DRIFT"]
    for i in range(2):
        state.aos[i] += state.accdot_signed[i] * C.CALLCODE_S
        state.alpha[i] = state.aos[i]
        state.aosterm[i] = state.aos[i] * C.AOSTERM_FACTOR_S
    return ["WORKTIME"]


def estimate(state: DapState, m_matrix=None) -> EstimatorResult:
    """RATELOOP, ROTORQUE, BACKP and WORKTIME for one pass, on ``state.sample`` (this pass's CDU sample)."""
    if m_matrix is None:
        m_matrix = state.m_matrix
    credits, path = rateloop(state)
    traps, measured, path2 = backp(state, credits, m_matrix)
    path3 = worktime(state)
    return EstimatorResult(tuple(path + path2 + path3), traps, credits, measured)
