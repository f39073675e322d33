"""The LM landing radar as the plant sees it: what the LGC reads when LRALT or LRVEL samples it.

Geometry (guidance/plant/data/plant.toml, LR_*): the antenna is mounted at one of two positions, each a
rotation LR_POS1_DEG / LR_POS2_DEG = (about X, about Y) of the antenna axes from the navigation base, the
same rotation the LGC's SETPOS applies with its padload LRALPHA/LRBETA (guidance/lr.py).  The altitude beam
points along LR_HBEAM_ANT in antenna axes; its slant range is the distance along the beam from the LM to
the spherical Moon (radius R_MOON).  The four velocity beams form a pyramid about the antenna's -X axis,
LR_VBEAM_HALF_ANGLE_DEG off it, one in each (+-Y, +-Z) quadrant; each measures the Doppler velocity (the
surface-relative velocity along the beam), and the radar's electronics resolve the four into the
velocity components along the antenna X, Y and Z axes (the sum, and the two differences, of the four).

Data good: a beam that misses the Moon returns nothing; the altitude is good when its slant range is at
most LR_RANGE_MAX_M, the velocity when every velocity beam's slant range is at most LR_VEL_RANGE_MAX_M and
every Doppler velocity within LR_VEL_DOPPLER_MAX_MPS.  While the antenna moves from one position to the
other (LR_REPOSITION_S) neither position discrete is present and no reading is good.

Noise: Gaussian from the plant's random generator, LR_ALT_SIGMA + LR_ALT_SIGMA_FRAC x range on the range,
LR_VEL_SIGMA on each beam's Doppler velocity: deterministic for a seed, and drawn only when a reading is
taken.
"""
from __future__ import annotations

from math import cos, radians, sin, sqrt

from ..vec import cross, dot, mxv, sm_to_nb, sub, unit, vxm, UNITX, UNITY, UNITZ

__all__ = ["LandingRadar", "slant_range", "antenna_axes_sm", "surface_velocity"]

_QUADRANTS = ((1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0))


def slant_range(r, d, radius: float) -> float | None:
    """Distance along the unit direction ``d`` from ``r`` to the sphere of ``radius`` about the origin
    (the nearer intersection ahead), or None when the ray misses it or starts inside."""
    b = dot(r, d)
    c = dot(r, r) - radius * radius
    disc = b * b - c
    if c < 0.0 or disc < 0.0:
        return None
    s = -b - sqrt(disc)
    return s if s >= 0.0 else None


def antenna_axes_sm(nb_rows, alpha: float, beta: float):
    """The antenna's X, Y, Z axes in SM: antenna -> NB by the SETPOS rotation (alpha about X, beta about Y),
    NB -> SM through the body axes ``nb_rows``."""
    m = sm_to_nb((alpha, beta, 0.0))
    return tuple(vxm(mxv(m, a), nb_rows) for a in (UNITX, UNITY, UNITZ))


class LandingRadar:
    """The radar's antenna position and its readings (one per LM, owned by guidance.plant.lm.LM)."""

    __slots__ = ("p", "rng", "position", "moving_until", "target", "hbeam", "vbeams")

    def __init__(self, p: dict, rng, position: int = 2):
        self.p = p
        self.rng = rng
        self.position = position            # 1 or 2
        self.moving_until: float | None = None
        self.target = position
        self.hbeam = unit(tuple(p["LR_HBEAM_ANT"]))
        g = radians(p["LR_VBEAM_HALF_ANGLE_DEG"])
        k = sin(g) / sqrt(2.0)
        self.vbeams = tuple((-cos(g), sy * k, sz * k) for sy, sz in _QUADRANTS)

    # ---- the antenna drive (LRPOS2 / CHAN33 bits 6 and 7)
    def reposition(self, t_s: float, target: int) -> None:
        """LRPOS2 (or LRPOS1): the antenna starts moving to ``target``; it arrives LR_REPOSITION_S later."""
        if target == self.position and self.moving_until is None:
            return
        self.target = target
        self.moving_until = t_s + self.p["LR_REPOSITION_S"]

    def discrete(self, t_s: float) -> int | None:
        """The position discrete present at ``t_s``: 1, 2, or None while the antenna moves."""
        if self.moving_until is not None:
            if t_s < self.moving_until:
                return None
            self.position, self.moving_until = self.target, None
        return self.position

    def _angles(self):
        d = self.p["LR_POS1_DEG"] if self.position == 1 else self.p["LR_POS2_DEG"]
        return radians(d[0]), radians(d[1])

    # ---- readings
    def altitude(self, t_s: float, r, nb_rows, radius: float) -> dict:
        """An LRALT sample: {"range_m": slant range + noise, "good": bool}."""
        if self.discrete(t_s) is None:
            return {"range_m": 0.0, "good": False}
        ax = antenna_axes_sm(nb_rows, *self._angles())
        d = unit(vxm(self.hbeam, ax))
        s = slant_range(r, d, radius)
        if s is None:
            return {"range_m": 0.0, "good": False}
        p = self.p
        noisy = s + self.rng.gauss(0.0, p["LR_ALT_SIGMA"] + p["LR_ALT_SIGMA_FRAC"] * s)
        return {"range_m": noisy, "good": s <= p["LR_RANGE_MAX_M"]}

    def velocity(self, t_s: float, axis: int, r, v_rel, nb_rows, radius: float) -> dict:
        """An LRVEL sample of antenna axis ``axis`` (VSELECT: 0 Z, 1 Y, 2 X): the four beams' Doppler
        velocities (noise on each) resolved into that axis' component of the surface-relative velocity.
        {"vel_mps", "good", "axis", "doppler" (the four beams)}."""
        if self.discrete(t_s) is None:
            return {"vel_mps": 0.0, "good": False, "axis": axis, "doppler": ()}
        p = self.p
        ax = antenna_axes_sm(nb_rows, *self._angles())
        good = True
        dop = []
        for b in self.vbeams:
            d = vxm(b, ax)
            s = slant_range(r, d, radius)
            if s is None or s > p["LR_VEL_RANGE_MAX_M"]:
                good = False
            dk = dot(v_rel, d) + self.rng.gauss(0.0, p["LR_VEL_SIGMA"])
            if abs(dk) > p["LR_VEL_DOPPLER_MAX_MPS"]:
                good = False
            dop.append(dk)
        g = radians(p["LR_VBEAM_HALF_ANGLE_DEG"])
        k = sin(g) / sqrt(2.0)
        d1, d2, d3, d4 = dop
        comp = (-(d1 + d2 + d3 + d4) / (4.0 * cos(g)),       # X
                (d1 + d2 - d3 - d4) / (4.0 * k),            # Y
                (d1 - d2 + d3 - d4) / (4.0 * k))            # Z
        value = comp[(2, 1, 0)[axis]]
        return {"vel_mps": value, "good": good, "axis": axis, "doppler": tuple(dop)}


def surface_velocity(v, wm, r):
    """The velocity relative to the rotating Moon's surface: v - wm x r."""
    return sub(v, cross(wm, r))

