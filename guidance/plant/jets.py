"""The LM's 16 RCS jets: number, LM name, quad, I/O channel bit, position, thrust direction and moments.

Jet numbers are the LGC's (dap.md 8.1): channel 5 carries the X-firing (U/V attitude, +-X translation) jets
1, 2, 5, 6, 9, 10, 13, 14 in bits 1-8; channel 6 carries the horizontal (P attitude, Y/Z translation) jets
7, 3, 15, 11, 12, 8, 4, 16 in bits 1-8.  So a DAP channel word maps straight onto jets with
``jets_from_channels(ch5, ch6)``.  Every value comes from guidance/plant/data/rigidbody.toml (with sources).

Geometry (body axes X = P up, Y = Q right, Z = R forward; origin at the centre of mass): each quad sits at
(h, +-a_y, +-a_z) with a_y = a_z = 5.5 ft and h the quad plane's height above the centre of mass; a jet's
moment is r x F.  The resulting sets, checked in tests/guidance/plant/test_plant_jets.py:

  +U = 5, 14 and -U = 6, 13: torque (0, +-2 F a, +-2 F a), no net force;
  +V = 1, 10 and -V = 2, 9:  torque (0, -+2 F a, +-2 F a), no net force;
  +P = 4, 12 | 7, 15 and -P = 3, 11 | 8, 16: torque (+-2 F a, 0, 0), no net force;
  -X = 1, 5, 9, 13 (the U-firing jets, force -4F along X), +X = 2, 6, 10, 14;
  system A = 2, 5, 10, 13 (+ the A horizontals), system B = 1, 6, 9, 14 (+ the B horizontals).
With F = 100 lbf and a = 5.5 ft, F a = 550 ft-lbf = the listing's TORKJET1 per jet.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources

__all__ = ["Jet", "load_rigidbody_data", "jet_table", "jets_from_channels", "channels_from_jets",
           "net_force_torque", "CHANNEL5", "CHANNEL6"]

CHANNEL5 = 5
CHANNEL6 = 6


@dataclass(frozen=True)
class Jet:
    """One RCS jet: LGC number, LM name (system, quad, firing direction), channel and bit (1..8),
    position relative to the centre of mass (m, body), unit thrust direction (body), thrust (N),
    force (N, body) and moment about the centre of mass (N m, body)."""
    number: int
    name: str
    quad: int
    channel: int
    bit: int
    position_m: tuple
    direction: tuple
    thrust_n: float
    force_n: tuple
    torque_nm: tuple


_DATA = None


def load_rigidbody_data() -> dict:
    """rigidbody.toml as {name: value} (tables without a 'value' stay whole; sources stay in the file).
    Parsed once; each call returns a fresh top-level dict (do not mutate the nested lists)."""
    global _DATA
    if _DATA is None:
        with resources.files("guidance.plant.data").joinpath("rigidbody.toml").open("rb") as f:
            raw = tomllib.load(f)
        _DATA = {k: (v["value"] if "value" in v else v) for k, v in raw.items()}
    return dict(_DATA)


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def jet_table(params: dict | None = None) -> dict[int, Jet]:
    """{number: Jet} for jets 1..16 from rigidbody.toml (params overrides its values by name)."""
    p = load_rigidbody_data()
    if params:
        p.update(params)
    thrust = float(p["RCS_THRUST"])
    ay, az, h = float(p["RCS_ARM_Y"]), float(p["RCS_ARM_Z"]), float(p["RCS_QUAD_HEIGHT"])
    quads = p["RCS_QUADS"]
    qpos = {q: (h, ys * ay, zs * az) for q, ys, zs in zip(quads["quad"], quads["y_sign"], quads["z_sign"])}
    t = p["RCS_JETS"]
    table = {}
    for number, name, quad, channel, bit, d in zip(t["number"], t["name"], t["quad"], t["channel"], t["bit"],
                                                    t["direction"]):
        r = qpos[quad]
        direction = (float(d[0]), float(d[1]), float(d[2]))
        force = (thrust * direction[0], thrust * direction[1], thrust * direction[2])
        table[number] = Jet(number, name, quad, channel, bit, r, direction, thrust, force, _cross(r, force))
    if sorted(table) != list(range(1, 17)):
        raise ValueError("rigidbody.toml RCS_JETS must list jets 1..16 once each")
    seen = {(j.channel, j.bit) for j in table.values()}
    if len(seen) != 16 or {c for c, _ in seen} != {CHANNEL5, CHANNEL6}:
        raise ValueError("rigidbody.toml RCS_JETS: every (channel, bit) must be used once, channels 5 and 6")
    return table


_DEFAULT_TABLE = None


def _default_table() -> dict[int, Jet]:
    global _DEFAULT_TABLE
    if _DEFAULT_TABLE is None:
        _DEFAULT_TABLE = jet_table()
    return _DEFAULT_TABLE


def jets_from_channels(ch5: int, ch6: int, table: dict[int, Jet] | None = None) -> frozenset[int]:
    """The jets commanded on by channel-5 and channel-6 words (bits 1..8; higher bits are ignored)."""
    table = table or _default_table()
    on = []
    for j in table.values():
        word = ch5 if j.channel == CHANNEL5 else ch6
        if (word >> (j.bit - 1)) & 1:
            on.append(j.number)
    return frozenset(on)


def channels_from_jets(jets, table: dict[int, Jet] | None = None) -> tuple[int, int]:
    """(ch5, ch6) words that turn exactly these jets on."""
    table = table or _default_table()
    ch5 = ch6 = 0
    for n in jets:
        j = table[n]
        if j.channel == CHANNEL5:
            ch5 |= 1 << (j.bit - 1)
        else:
            ch6 |= 1 << (j.bit - 1)
    return ch5, ch6


def net_force_torque(jets, table: dict[int, Jet] | None = None) -> tuple[tuple, tuple]:
    """(force N, torque N m) in body axes of these jets firing together (summed in ascending jet order)."""
    table = table or _default_table()
    fx = fy = fz = tx = ty = tz = 0.0
    for n in sorted(jets):
        j = table[n]
        fx += j.force_n[0]
        fy += j.force_n[1]
        fz += j.force_n[2]
        tx += j.torque_nm[0]
        ty += j.torque_nm[1]
        tz += j.torque_nm[2]
    return (fx, fy, fz), (tx, ty, tz)
