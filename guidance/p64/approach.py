"""Approach-phase quantities around a P64 pass, shared by the standalone driver (driver.py) and the P64
job on the machine (jobs/p64.py): the high-gate geometry (the landing site at the start, the guidance
frame erected there, the LM placed in it), the Memo 194 yaw bookkeeping (the guidance frame's azimuth)
and THROTTLE's measured thrust acceleration.

Guidance level only: numbers in, numbers out (SM frame, SI units).
"""
from __future__ import annotations

import math

import numpy as np

from .fixedpoint import truncate_toward_zero

__all__ = ["LAND_QUANTUM_M", "site_at_start", "erected_frame", "place_in_frame", "frame_azimuth",
           "measured_acceleration"]

LAND_QUANTUM_M = 0.125      # LAND is held on the 1/8-m grid (the DP multiply's truncation, p64_guidance.md 3)


def site_at_start(wm, radius_m: float, t_ref_s: float) -> np.ndarray:
    """LAND at t = 0 on the LGC's grid: the site (radius_m, 0, 0) -- where XP passes through it at
    t_ref_s, about touchdown -- rotated back by the Moon's spin ``wm`` (rad/s, SM) over t_ref_s
    (Rodrigues' rotation), each coordinate truncated toward zero to 1/8 m."""
    wm = np.asarray(wm, dtype=float)
    land0 = np.array([radius_m, 0.0, 0.0])
    ang = -np.linalg.norm(wm) * t_ref_s
    k = wm / np.linalg.norm(wm)
    land_t0 = (land0 * math.cos(ang) + np.cross(k, land0) * math.sin(ang)
               + k * np.dot(k, land0) * (1 - math.cos(ang)))
    return np.array([truncate_toward_zero(x, LAND_QUANTUM_M) for x in land_t0])


def erected_frame(land, frame_rot_rad: float) -> np.ndarray:
    """The guidance frame (rows XG, YG, ZG in SM) as erected with GAINAPPR = 0 at the start -- XG up
    through the site, ZG the SM Z axis made perpendicular to it -- then turned ``frame_rot_rad`` about XG
    toward +Y (right): the initial frame rotation of M194 source 1."""
    land = np.asarray(land, dtype=float)
    xg = land / float(np.linalg.norm(land))
    zg0 = np.array([0.0, 0.0, 1.0]) - xg[2] * xg
    zg0 /= np.linalg.norm(zg0)
    yg0 = np.cross(zg0, xg)
    c, s = math.cos(frame_rot_rad), math.sin(frame_rot_rad)
    zg, yg = c * zg0 + s * yg0, -s * zg0 + c * yg0
    return np.vstack([xg, yg, zg])


def place_in_frame(land, cg, wm, r_g, v_g) -> tuple[np.ndarray, np.ndarray]:
    """(R, V) in SM of a vehicle at ``r_g`` (m: altitude, cross-range, down-range, guidance frame) from
    the site, moving at ``v_g`` (m/s, surface-relative, guidance frame): V includes the Moon's spin."""
    cg = np.asarray(cg)
    r = np.asarray(land, dtype=float) + cg.T @ np.asarray(r_g, dtype=float)
    v = cg.T @ np.asarray(v_g, dtype=float) + np.cross(np.asarray(wm, dtype=float), r)
    return r, v


def frame_azimuth(cg) -> float:
    """The guidance frame's azimuth atan2(ZG_y, ZG_z) in SM, rad (+ right): what Memo 194's yaw follows."""
    zg = cg[2]
    return math.atan2(float(zg[1]), float(zg[2]))


def measured_acceleration(abdelv_pulses: float, pguide_cs: float) -> float:
    """THROTTLE's present thrust acceleration (P63/P64 entry), m/s^2: ABDELV (pulses of 1 cm/s) over the
    PIPA interval PGUIDE (cs), the interval floored at 1 ms."""
    return abdelv_pulses * 0.01 / max(pguide_cs / 100.0, 1e-3)
