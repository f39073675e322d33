"""Small local equivalent of FINDCDUW (the -2 entry used by P63/P64), for the standalone driver only.

guidance.findcduw (owned by the P66/plant helper) did not exist when this was written; the machine
integration must call the real one.  Follows guidance_math.md section 4.2 (F3, F5, F6 without the thrust
filter: thrust offset 0, F7, F8, F9 false-start guard, F10 limits 20 deg per 2 s undocked).
Angles in radians; the DAP is taken as ideal: CDUD reaches the limited command at the end of the 2 s.
"""
from __future__ import annotations

import math

import numpy as np

DAXMAX = math.radians(20.0)
MGALIM = math.radians(70.0)
PARL = 0.93302                      # cos^2 15 deg (DOTSWFMX)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def body_axes(oga: float, iga: float, mga: float) -> np.ndarray:
    """Rows XB, YB, ZB in SM for gimbal angles: R = Rx(OGA) Rz(MGA) Ry(IGA) (passive)."""
    co, so, cm, sm, ci, si = (math.cos(oga), math.sin(oga), math.cos(mga), math.sin(mga),
                              math.cos(iga), math.sin(iga))
    rx = np.array([[1, 0, 0], [0, co, so], [0, -so, co]])
    rz = np.array([[cm, sm, 0], [-sm, cm, 0], [0, 0, 1]])
    ry = np.array([[ci, 0, -si], [0, 1, 0], [si, 0, ci]])
    return rx @ rz @ ry


def commanded_angles(unfc: np.ndarray, unwc: np.ndarray, znb: np.ndarray, ogabias: float = 0.0,
                     flagoodw: bool = True) -> tuple[np.ndarray, bool]:
    """DCMCL + NB2CDUSP: commanded (OGA, IGA, MGA) and the FLAGOODW after the parallel test."""
    x1 = unfc / np.linalg.norm(unfc)
    w = unwc / np.linalg.norm(unwc) if flagoodw else znb
    if np.dot(w, x1) ** 2 >= PARL:
        flagoodw, w = False, znb
    y1 = np.cross(w, x1)
    y1 /= np.linalg.norm(y1)
    z1 = np.cross(x1, y1)
    x = x1                                            # thrust offset 0
    y = np.cross(z1, x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    mga = math.atan2(x[1], math.sqrt(max(0.0, 1 - x[1] ** 2)))
    iga = math.atan2(-x[2], x[0])
    oga = math.atan2(-z[1], y[1]) + ogabias
    return np.array([oga, iga, mga]), flagoodw


def findcduw(unfc, unwc, cdud, znb, ogabias=0.0, xovinflg=True):
    """Returns (new CDUD after the 2-s ramp, commanded angles, FLAGOODW)."""
    cmd, good = commanded_angles(np.asarray(unfc, float), np.asarray(unwc, float), znb, ogabias,
                                 flagoodw=xovinflg)
    cmd[2] = max(-MGALIM, min(MGALIM, cmd[2]))
    dx, dy, dz = (_wrap(cmd[k] - cdud[k]) for k in range(3))
    if abs(dz) > math.radians(45) or abs(dy) > math.radians(45):
        good = False
    smd, cmd_ = math.sin(cdud[2]), math.cos(cdud[2])
    dz_l = max(-DAXMAX, min(DAXMAX, dz))
    day = max(-DAXMAX, min(DAXMAX, cmd_ * dy))
    dy_l = day / cmd_
    datx_u = dx + smd * dy
    datx = max(-DAXMAX, min(DAXMAX, datx_u)) if good else 0.0
    dx_l = datx - smd * dy_l
    new = np.array([cdud[0] + dx_l, cdud[1] + dy_l, cdud[2] + dz_l])
    return new, cmd, good
