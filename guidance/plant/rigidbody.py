"""The LM's attitude as a rigid body driven by what the DAP commands: 16 RCS jets, the descent engine's
thrust-offset torque from the trim gimbal, and an external disturbance torque.

Model (dap.md 14; constants and sources in guidance/plant/data/rigidbody.toml, jet table in jets.py):
  attitude   quaternion q = (w, x, y, z) rotating body vectors into stable-member (SM) vectors,
             q' = q (x) (0, omega) / 2, renormalised after every step;
  rates      body rates omega = (P, Q, R) about body X, Y, Z, rad/s;
  Euler      I omega' = tau - omega x (I omega), I the full 3x3 tensor at the current mass;
  inertia    I_axis(M) = TORKJET1 (550 ft-lbf) / 1JACC_axis(M), the 1/ACCS descent curve fits
             1JACC = A/(M + C) + B (INERCONA/B/C), so the plant's one-jet acceleration is the DAP's own at
             every mass (spec 14.2, 14.4); products of inertia 0 (estimated), optional INERTIA_SCALE mismatch;
  jets       ideal on/off at the commanded times (the spec gives no rise/tail-off), each jet's force and
             moment r x F from jets.py; jet numbers are the LGC's (spec 8.1);
  DPS        offset torque tau_Q = -T L sin(g_p - g_p,cg), tau_R = -T L sin(g_r - g_r,cg), no P torque,
             L = L,PVT-CG(M) (the 1/ACCS fit), T the thrust given to advance(); g_p, g_r the trim-gimbal
             angles, each driven at +-GIMBAL_RATE (0.2 deg/s) or held, stopping at +-GIMBAL_LIMIT (6 deg);
             g_x,cg are the angles that point the thrust through the centre of mass (scenario data);
  disturb.   tau_d,i(t) = c_i + A_i sin(2 pi t / T_i + phi_i) per body axis (closed-loop validation torque).
Integration: between events the jet torque is constant and the gimbal angle linear in time; advance() splits
at every jet turn-off time, gimbal-limit arrival and its own end time (so 10-ms and 0.625-ms DAP events are
exact), and integrates each piece with classical RK4 in equal steps <= MAX_STEP (rigidbody.toml: 0.1 s, so
a machine run, whose LM plant advances in steps <= 0.1 s, takes one RK4 step per piece; MAX_STEP = 0.01, the
value before issue 14, reproduces the earlier runs bit for bit).  Deterministic: the same calls give
identical floats.  Verified (tests/guidance/plant/test_plant_rigidbody.py): constant torque from rest
matches 1/2 alpha t^2 to 1e-12; torque-free tumbling of an asymmetric body keeps |H| and kinetic energy to
1e-10 relative over 100 s; against a 0.5-ms reference step the attitude differs by < 3e-10 (0.01-s step:
< 1e-12) after a 20-s sequence of jets, gimbal drives and disturbance.

Conventions the DAP side must respect:
  body axes   X = P (yaw in LM usage; up, along the DPS thrust), Y = Q (pitch), Z = R (roll); rates and
              torques are positive right-handed about them; a positive TJ (jet time) means positive rotation.
  jets        +U = 5, 14 gives +Q and +R; +V = 1, 10 gives -Q and +R; +P = 4, 12 or 7, 15 (spec 8.1, 5.1).
              set_channels(ch5, ch6) takes the DAP's channel words directly (bit 1 = least significant).
  trim gimbal drive +1 = channel 12 bit 10 (+pitch bell motion) resp. bit 12 (+roll), -1 = bit 9 / bit 11;
              +drive makes the Q (R) offset acceleration decrease: d alpha/dt = -T L rate cos(.) / I (spec 9.3).
              Physically +pitch moves the nozzle exit towards +Z (thrust tilts to -Z), +roll towards -Y.
              (Listing check: 1/ACCS GIMBLBTS/LOOP3 "positive rotation, negative Q(R)ACCDOT" with bit 10 for Q
              and bit 12 for R; NASSP lm_channels.h calls bit 9 "+pitch vehicle motion", the same thing.)
  CDUs        imu_gimbal_angles() = (OGA, IGA, MGA) = (CDUX, CDUY, CDUZ) for the attitude dcm() through
              guidance.vec.nb_to_cdu (the inverse of sm_to_nb that lm.py uses); cdu_angles() quantises them to
              CDU_LSB exactly as LM.cdus() does (rad, wrapped to [-pi, pi)); cdu_counts() gives the integer
              counts (LSB 360/2^15 deg, two's-complement range -16384..16383).

API (times are absolute plant seconds; SI units):
  RigidBody(params=None, mass_kg=7000.0, cdu_rad=(0, 0, 0), rates_rps=(0, 0, 0), t_s=0.0,
            gimbal_rad=(0, 0))           params overrides rigidbody.toml values by name.
  set_jets(on_jets, until_s=None)       the complete jet state from now: on_jets on; until_s {jet: time} turns
                                        jets off at those times (T6RUPT style), others stay on.
  set_channels(ch5=None, ch6=None)      write channel 5 and/or 6 now (the written channel's pending turn-off
                                        times are dropped, the other channel's jets are untouched).
  set_jet_off_time(jets, t_s)           schedule jets now on to go off at t_s.
  set_gimbal_drive(pitch, roll)         each -1, 0 or +1; set_channel12(word) decodes bits 9-12.
  set_disturbance(constant_nm=, amplitude_nm=, period_s=, phase_rad=)   per-axis body torque.
  advance(t_s, thrust_n=None, mass_kg=None)  integrate to t_s with this (mean) thrust and mass over the
                                        interval (None keeps the previous value); no-op if t_s <= t.
  attitude() quaternion; dcm() rows = body X, Y, Z in SM; rates() (P, Q, R) rad/s;
  imu_gimbal_angles(), cdu_angles(), cdu_counts(); gimbal_angles() trim gimbal (pitch, roll) rad;
  gimbal_drive(); jets_on(); inertia(); one_jet_acceleration(); engine_lever_m();
  offset_torque(), offset_acceleration(); thrust_direction_body(), thrust_direction_sm();
  angular_momentum_sm(); kinetic_energy();
  last_rcs_impulse_sm: RCS impulse (N s, SM axes) of the last advance() (for a translation model); state().
Mass changes between advance() calls change I with the rates held (no jet-damping or mass-flow terms).
"""
from __future__ import annotations

from math import atan2, ceil, pi, radians, sin, sqrt

from ..vec import sm_to_nb
from .jets import jet_table, load_rigidbody_data, net_force_torque

__all__ = ["RigidBody", "one_jet_acceleration", "inertia_tensor", "engine_lever_m", "quaternion_from_dcm",
           "dcm_from_quaternion"]

FT_M = 0.3048
_TWO16 = 65536.0
_TWO_PI = 2.0 * pi
_COMPLETE = "_complete"


def _params(params: dict | None) -> dict:
    """rigidbody.toml values overridden by params; a dict already built here (it has _COMPLETE) passes as is."""
    if params is not None and params.get(_COMPLETE):
        return params
    p = load_rigidbody_data()
    if params:
        p.update(params)
    p[_COMPLETE] = True
    return p


def _fit_mass(mass_kg: float, p: dict) -> float:
    lo, hi = p["FIT_MASS_RANGE"]
    return min(max(float(mass_kg), lo), hi)


def one_jet_acceleration(mass_kg: float, params: dict | None = None) -> tuple:
    """The DAP's one-jet angular accelerations 1JACC (P, Q, R) in rad/s^2 at this mass: A/(M + C) + B with
    the listing's descent coefficients (A at pi/4 rad/s^2 x 2^16 kg, B at pi/4, C at 2^16 kg)."""
    p = _params(params)
    m = _fit_mass(mass_kg, p)
    out = []
    for key in ("JACC_FIT_P", "JACC_FIT_Q", "JACC_FIT_R"):
        a, b, c = p[key]
        out.append(a * (pi / 4.0) * _TWO16 / (m + c * _TWO16) + b * (pi / 4.0))
    return tuple(out)


def engine_lever_m(mass_kg: float, params: dict | None = None) -> float:
    """L,PVT-CG, the descent-engine pivot to centre-of-mass distance (m): the 1/ACCS fit A/(M + C) + B
    (A at 8 ft x 2^16 kg, B at 8 ft, C at 2^16 kg)."""
    p = _params(params)
    m = _fit_mass(mass_kg, p)
    a, b, c = p["LEVER_FIT"]
    return (a * 8.0 * _TWO16 / (m + c * _TWO16) + b * 8.0) * FT_M


def inertia_tensor(mass_kg: float, params: dict | None = None) -> tuple:
    """Full inertia tensor (kg m^2, body axes, rows) at this mass: diagonal TORKJET1 / 1JACC x INERTIA_SCALE,
    products of inertia from PRODUCTS_OF_INERTIA (I_xy, I_xz, I_yz), tensor convention I_ij = -sum m x_i x_j."""
    p = _params(params)
    tj = p["TORKJET1_TORQUE"]
    s = p["INERTIA_SCALE"]
    jp, jq, jr = one_jet_acceleration(mass_kg, p)
    ixy, ixz, iyz = p["PRODUCTS_OF_INERTIA"]
    return ((s[0] * tj / jp, ixy, ixz), (ixy, s[1] * tj / jq, iyz), (ixz, iyz, s[2] * tj / jr))


def _inverse3(m) -> tuple:
    (a, b, c), (d, e, f), (g, h, i) = m
    c00, c01, c02 = e * i - f * h, c * h - b * i, b * f - c * e
    c10, c11, c12 = f * g - d * i, a * i - c * g, c * d - a * f
    c20, c21, c22 = d * h - e * g, b * g - a * h, a * e - b * d
    det = a * c00 + b * c10 + c * c20
    if det <= 0.0:
        raise ValueError("inertia tensor must be positive definite")
    k = 1.0 / det
    return ((k * c00, k * c01, k * c02), (k * c10, k * c11, k * c12), (k * c20, k * c21, k * c22))


def dcm_from_quaternion(q) -> tuple:
    """SM -> body matrix (rows = body X, Y, Z in SM, as guidance.vec.sm_to_nb) of the body->SM quaternion."""
    w, x, y, z = q
    # R (body -> SM) has the body axes as columns; return its transpose
    r00, r01, r02 = 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)
    r10, r11, r12 = 2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)
    r20, r21, r22 = 2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)
    return ((r00, r10, r20), (r01, r11, r21), (r02, r12, r22))


def quaternion_from_dcm(c) -> tuple:
    """Body->SM unit quaternion (w, x, y, z) from an SM->body matrix c (rows = body axes in SM); w >= 0."""
    # R = transpose(c): R[i][j] = c[j][i]
    r00, r11, r22 = c[0][0], c[1][1], c[2][2]
    r01, r10 = c[1][0], c[0][1]
    r02, r20 = c[2][0], c[0][2]
    r12, r21 = c[2][1], c[1][2]
    tr = r00 + r11 + r22
    if tr > 0.0:
        s = 2.0 * sqrt(1.0 + tr)
        q = (0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s)
    elif r00 > r11 and r00 > r22:
        s = 2.0 * sqrt(1.0 + r00 - r11 - r22)
        q = ((r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s)
    elif r11 > r22:
        s = 2.0 * sqrt(1.0 + r11 - r00 - r22)
        q = ((r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s)
    else:
        s = 2.0 * sqrt(1.0 + r22 - r00 - r11)
        q = ((r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s)
    if q[0] < 0.0:
        q = (-q[0], -q[1], -q[2], -q[3])
    n = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return (q[0] * n, q[1] * n, q[2] * n, q[3] * n)


def _drive_value(v) -> int:
    if v not in (-1, 0, 1):
        raise ValueError(f"gimbal drive must be -1, 0 or +1, not {v!r}")
    return int(v)


class RigidBody:
    """LM attitude dynamics under RCS jets, DPS trim-gimbal offset torque and a disturbance (module doc)."""

    def __init__(self, params: dict | None = None, mass_kg: float = 7000.0, cdu_rad=(0.0, 0.0, 0.0),
                 rates_rps=(0.0, 0.0, 0.0), t_s: float = 0.0, gimbal_rad=(0.0, 0.0)):
        p = _params(params)
        self.p = p
        self.jets = jet_table(p)
        self.t = float(t_s)
        self._q = quaternion_from_dcm(sm_to_nb(tuple(float(a) for a in cdu_rad)))
        self._dcm_of = None                     # (quaternion, its dcm()) for the attitude last asked about
        self._w = (float(rates_rps[0]), float(rates_rps[1]), float(rates_rps[2]))
        self._on = frozenset()
        self._until = {}
        self._jet_force = (0.0, 0.0, 0.0)
        self._jet_torque = (0.0, 0.0, 0.0)
        self._rate = radians(p["GIMBAL_RATE"])
        self._lim = radians(p["GIMBAL_LIMIT"])
        g = (float(gimbal_rad[0]), float(gimbal_rad[1]))
        if abs(g[0]) > self._lim or abs(g[1]) > self._lim:
            raise ValueError("initial trim-gimbal angles beyond GIMBAL_LIMIT")
        self._gim = [g[0], g[1]]
        cg = p["GIMBAL_CG_ANGLES"]
        self._gim_cg = (radians(cg[0]), radians(cg[1]))
        self._drive = (0, 0)
        self._dist_c = (0.0, 0.0, 0.0)
        self._dist_a = (0.0, 0.0, 0.0)
        self._dist_k = (0.0, 0.0, 0.0)          # 2 pi / period
        self._dist_ph = (0.0, 0.0, 0.0)
        self._dist_sin = False
        self._thrust = 0.0
        self._mass = None
        self._mass_fits()
        self._set_mass(mass_kg)
        self._max_step = float(p["MAX_STEP"])
        self._lsb = radians(p["CDU_LSB"])
        self.last_rcs_impulse_sm = (0.0, 0.0, 0.0)

    # ------------------------------------------------------------------ commands
    def _jets_changed(self) -> None:
        self._jet_force, self._jet_torque = net_force_torque(self._on, self.jets)

    def _check_jets(self, jets) -> frozenset:
        s = frozenset(int(j) for j in jets)
        bad = [j for j in s if j not in self.jets]
        if bad:
            raise ValueError(f"no such RCS jet(s): {sorted(bad)}")
        return s

    def set_jets(self, on_jets, until_s: dict | None = None) -> None:
        """From now, exactly on_jets are on; until_s {jet: absolute time s} turns jets off at those times."""
        on = self._check_jets(on_jets)
        until = {}
        for j, tu in (until_s or {}).items():
            if j not in on:
                raise ValueError(f"jet {j} has an off time but is not in on_jets")
            until[int(j)] = float(tu)
        expired = {j for j, tu in until.items() if tu <= self.t}
        self._on = on - expired
        self._until = {j: tu for j, tu in until.items() if j not in expired}
        self._jets_changed()

    def set_channels(self, ch5: int | None = None, ch6: int | None = None) -> None:
        """Write channel 5 and/or channel 6 (bits 1..8 = jets as spec 8.1) now."""
        on = set(self._on)
        until = dict(self._until)
        for channel, word in ((5, ch5), (6, ch6)):
            if word is None:
                continue
            for j in self.jets.values():
                if j.channel != channel:
                    continue
                until.pop(j.number, None)
                if (int(word) >> (j.bit - 1)) & 1:
                    on.add(j.number)
                else:
                    on.discard(j.number)
        self._on = frozenset(on)
        self._until = until
        self._jets_changed()

    def set_jet_off_time(self, jets, t_s: float) -> None:
        """Schedule these jets (which must be on) to turn off at absolute time t_s (now if t_s <= t)."""
        js = self._check_jets(jets)
        if not js <= self._on:
            raise ValueError(f"jets {sorted(js - self._on)} are not on")
        if t_s <= self.t:
            self._on = self._on - js
            for j in js:
                self._until.pop(j, None)
            self._jets_changed()
            return
        for j in js:
            self._until[j] = float(t_s)

    def set_gimbal_drive(self, pitch: int, roll: int) -> None:
        """Trim-gimbal drive per axis: +1 (channel 12 bit 10 / 12), -1 (bit 9 / 11) or 0 (hold)."""
        self._drive = (_drive_value(pitch), _drive_value(roll))

    def set_channel12(self, word: int) -> None:
        """Decode the trim-gimbal bits 9-12 of a channel-12 word (spec 9.3) into set_gimbal_drive."""
        word = int(word)
        mp, pp, mr, pr = ((word >> 8) & 1, (word >> 9) & 1, (word >> 10) & 1, (word >> 11) & 1)
        if (mp and pp) or (mr and pr):
            raise ValueError(f"channel 12 {word:o}: both drive directions set on one gimbal axis")
        self.set_gimbal_drive(pp - mp, pr - mr)

    def set_disturbance(self, constant_nm=(0.0, 0.0, 0.0), amplitude_nm=(0.0, 0.0, 0.0),
                        period_s=(0.0, 0.0, 0.0), phase_rad=(0.0, 0.0, 0.0)) -> None:
        """External body torque per axis: constant_nm + amplitude_nm sin(2 pi t / period_s + phase_rad)."""
        k = []
        for a, per in zip(amplitude_nm, period_s):
            if a != 0.0 and not per > 0.0:
                raise ValueError("a sinusoidal disturbance needs a positive period")
            k.append(_TWO_PI / per if a != 0.0 else 0.0)
        self._dist_c = tuple(float(c) for c in constant_nm)
        self._dist_a = tuple(float(a) for a in amplitude_nm)
        self._dist_k = tuple(k)
        self._dist_ph = tuple(float(f) for f in phase_rad)
        self._dist_sin = any(a != 0.0 for a in self._dist_a)

    # ----------------------------------------------------------------- mass properties
    def _mass_fits(self) -> None:
        """The mass-independent parts of the 1/ACCS fits, in the operation order of one_jet_acceleration,
        inertia_tensor and engine_lever_m (so _set_mass gives the same floats as those functions)."""
        p = self.p
        fits = []
        for key in ("JACC_FIT_P", "JACC_FIT_Q", "JACC_FIT_R"):
            a, b, c = p[key]
            fits.append((a * (pi / 4.0) * _TWO16, c * _TWO16, b * (pi / 4.0)))
        self._jacc_fits = tuple(fits)
        s = p["INERTIA_SCALE"]
        tj = p["TORKJET1_TORQUE"]
        self._inertia_num = (s[0] * tj, s[1] * tj, s[2] * tj)
        a, b, c = p["LEVER_FIT"]
        self._lever_fit = (a * 8.0 * _TWO16, c * _TWO16, b * 8.0)
        self._fit_range = tuple(p["FIT_MASS_RANGE"])
        self._products = tuple(p["PRODUCTS_OF_INERTIA"])

    def _set_mass(self, mass_kg: float) -> None:
        # inertia_tensor, _inverse3 and engine_lever_m written out with the per-run constants of _mass_fits
        self._mass = float(mass_kg)
        lo, hi = self._fit_range
        m = min(max(self._mass, lo), hi)
        (pa, pc, pb), (qa, qc, qb), (ra, rc, rb) = self._jacc_fits
        sp, sq, sr = self._inertia_num
        ixy, ixz, iyz = self._products
        self._inertia = ((sp / (pa / (m + pc) + pb), ixy, ixz), (ixy, sq / (qa / (m + qc) + qb), iyz),
                         (ixz, iyz, sr / (ra / (m + rc) + rb)))
        self._inv = _inverse3(self._inertia)
        la, lc, lb = self._lever_fit
        self._lever = (la / (m + lc) + lb) * FT_M

    def inertia(self) -> tuple:
        return self._inertia

    def one_jet_acceleration(self) -> tuple:
        return one_jet_acceleration(self._mass, self.p)

    def engine_lever_m(self) -> float:
        return self._lever

    # ------------------------------------------------------------------ integration
    def _gimbal_rates(self) -> tuple:
        out = []
        for i in (0, 1):
            d = self._drive[i]
            g = self._gim[i]
            moving = (d > 0 and g < self._lim) or (d < 0 and g > -self._lim)
            out.append(d * self._rate if moving else 0.0)
        return out[0], out[1]

    def advance(self, t_s: float, thrust_n: float | None = None, mass_kg: float | None = None) -> None:
        """Integrate to absolute time t_s with this thrust (N) and mass (kg) over the interval."""
        if thrust_n is not None:
            self._thrust = float(thrust_n)
        if mass_kg is not None and float(mass_kg) != self._mass:
            self._set_mass(mass_kg)
        imp = [0.0, 0.0, 0.0]
        lim = self._lim
        gim = self._gim
        while self.t < t_s:
            t0 = self.t
            te = float(t_s)
            until = self._until
            if until:
                for tu in until.values():
                    if tu < te:
                        te = tu
            limit_axis = None
            if self._drive == (0, 0):
                rp = rr = 0.0                          # as _gimbal_rates gives for no drive
            else:
                rp, rr = self._gimbal_rates()
                for i, r in ((0, rp), (1, rr)):
                    if r != 0.0:
                        target = lim if r > 0.0 else -lim
                        tl = t0 + (target - gim[i]) / r
                        if tl < te:
                            te = tl
                            limit_axis = i
            self._integrate(t0, te, rp, rr, imp)
            dt = te - t0
            gim[0] = min(max(gim[0] + rp * dt, -lim), lim)
            gim[1] = min(max(gim[1] + rr * dt, -lim), lim)
            if limit_axis is not None:
                gim[limit_axis] = lim if (rp, rr)[limit_axis] > 0.0 else -lim
            self.t = te
            if until:
                expired = [j for j, tu in until.items() if tu <= te]
                if expired:
                    for j in expired:
                        del until[j]
                    self._on = self._on - frozenset(expired)
                    self._jets_changed()
        self.last_rcs_impulse_sm = (imp[0], imp[1], imp[2])

    def _integrate(self, t0: float, te: float, rp: float, rr: float, imp: list) -> None:
        span = te - t0
        if span <= 0.0:
            return
        tjx, tjy, tjz = self._jet_torque
        fx, fy, fz = self._jet_force
        has_force = fx != 0.0 or fy != 0.0 or fz != 0.0
        tl = self._thrust * self._lever
        gp0, gr0 = self._gim
        cgp, cgr = self._gim_cg
        dc = self._dist_c
        # constant part of the torque over this piece
        cx = tjx + dc[0]
        cy = tjy + dc[1]
        cz = tjz + dc[2]
        gimbal_moves = tl != 0.0 and (rp != 0.0 or rr != 0.0)
        if tl != 0.0 and not gimbal_moves:
            cy -= tl * sin(gp0 - cgp)
            cz -= tl * sin(gr0 - cgr)
        varying = gimbal_moves or self._dist_sin
        wx, wy, wz = self._w
        if not varying and cx == 0.0 and cy == 0.0 and cz == 0.0 and wx == 0.0 and wy == 0.0 and wz == 0.0:
            return                                     # at rest, no torque: nothing moves
        da, dk, dph = self._dist_a, self._dist_k, self._dist_ph
        dist_sin = self._dist_sin

        def torque(t):
            x, y, z = cx, cy, cz
            if gimbal_moves:
                dt = t - t0
                y -= tl * sin(gp0 + rp * dt - cgp)
                z -= tl * sin(gr0 + rr * dt - cgr)
            if dist_sin:
                x += da[0] * sin(dk[0] * t + dph[0])
                y += da[1] * sin(dk[1] * t + dph[1])
                z += da[2] * sin(dk[2] * t + dph[2])
            return x, y, z

        (i00, i01, i02), (i10, i11, i12), (i20, i21, i22) = self._inertia
        (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = self._inv

        n = max(1, ceil(span / self._max_step - 1e-9))
        h = span / n
        hh = 0.5 * h
        s = h / 6.0
        q0, q1, q2, q3 = self._q
        ta_x, ta_y, ta_z = tm_x, tm_y, tm_z = tb_x, tb_y, tb_z = cx, cy, cz
        # classical RK4; the derivative q' = q (x) (0, w) / 2, w' = I^-1 (tau - w x I w) written out per stage
        fb = None
        for k in range(n):
            if varying:
                ta = t0 + k * h
                ta_x, ta_y, ta_z = torque(ta)
                tm_x, tm_y, tm_z = torque(ta + 0.5 * h)
                tb_x, tb_y, tb_z = torque(ta + h) if k < n - 1 else torque(te)
            if has_force:
                # the force in SM at the start of the step: the previous step's end value (same quaternion)
                fa = self._rotate_to_sm((q0, q1, q2, q3), fx, fy, fz) if fb is None else fb
            hx = i00 * wx + i01 * wy + i02 * wz
            hy = i10 * wx + i11 * wy + i12 * wz
            hz = i20 * wx + i21 * wy + i22 * wz
            mx = ta_x - (wy * hz - wz * hy)
            my = ta_y - (wz * hx - wx * hz)
            mz = ta_z - (wx * hy - wy * hx)
            d10 = -0.5 * (q1 * wx + q2 * wy + q3 * wz)
            d11 = 0.5 * (q0 * wx + q2 * wz - q3 * wy)
            d12 = 0.5 * (q0 * wy + q3 * wx - q1 * wz)
            d13 = 0.5 * (q0 * wz + q1 * wy - q2 * wx)
            d14 = j00 * mx + j01 * my + j02 * mz
            d15 = j10 * mx + j11 * my + j12 * mz
            d16 = j20 * mx + j21 * my + j22 * mz
            p0 = q0 + hh * d10
            p1 = q1 + hh * d11
            p2 = q2 + hh * d12
            p3 = q3 + hh * d13
            bx = wx + hh * d14
            by = wy + hh * d15
            bz = wz + hh * d16
            hx = i00 * bx + i01 * by + i02 * bz
            hy = i10 * bx + i11 * by + i12 * bz
            hz = i20 * bx + i21 * by + i22 * bz
            mx = tm_x - (by * hz - bz * hy)
            my = tm_y - (bz * hx - bx * hz)
            mz = tm_z - (bx * hy - by * hx)
            d20 = -0.5 * (p1 * bx + p2 * by + p3 * bz)
            d21 = 0.5 * (p0 * bx + p2 * bz - p3 * by)
            d22 = 0.5 * (p0 * by + p3 * bx - p1 * bz)
            d23 = 0.5 * (p0 * bz + p1 * by - p2 * bx)
            d24 = j00 * mx + j01 * my + j02 * mz
            d25 = j10 * mx + j11 * my + j12 * mz
            d26 = j20 * mx + j21 * my + j22 * mz
            p0 = q0 + hh * d20
            p1 = q1 + hh * d21
            p2 = q2 + hh * d22
            p3 = q3 + hh * d23
            bx = wx + hh * d24
            by = wy + hh * d25
            bz = wz + hh * d26
            hx = i00 * bx + i01 * by + i02 * bz
            hy = i10 * bx + i11 * by + i12 * bz
            hz = i20 * bx + i21 * by + i22 * bz
            mx = tm_x - (by * hz - bz * hy)
            my = tm_y - (bz * hx - bx * hz)
            mz = tm_z - (bx * hy - by * hx)
            d30 = -0.5 * (p1 * bx + p2 * by + p3 * bz)
            d31 = 0.5 * (p0 * bx + p2 * bz - p3 * by)
            d32 = 0.5 * (p0 * by + p3 * bx - p1 * bz)
            d33 = 0.5 * (p0 * bz + p1 * by - p2 * bx)
            d34 = j00 * mx + j01 * my + j02 * mz
            d35 = j10 * mx + j11 * my + j12 * mz
            d36 = j20 * mx + j21 * my + j22 * mz
            p0 = q0 + h * d30
            p1 = q1 + h * d31
            p2 = q2 + h * d32
            p3 = q3 + h * d33
            bx = wx + h * d34
            by = wy + h * d35
            bz = wz + h * d36
            hx = i00 * bx + i01 * by + i02 * bz
            hy = i10 * bx + i11 * by + i12 * bz
            hz = i20 * bx + i21 * by + i22 * bz
            mx = tb_x - (by * hz - bz * hy)
            my = tb_y - (bz * hx - bx * hz)
            mz = tb_z - (bx * hy - by * hx)
            d40 = -0.5 * (p1 * bx + p2 * by + p3 * bz)
            d41 = 0.5 * (p0 * bx + p2 * bz - p3 * by)
            d42 = 0.5 * (p0 * by + p3 * bx - p1 * bz)
            d43 = 0.5 * (p0 * bz + p1 * by - p2 * bx)
            d44 = j00 * mx + j01 * my + j02 * mz
            d45 = j10 * mx + j11 * my + j12 * mz
            d46 = j20 * mx + j21 * my + j22 * mz
            q0 += s * (d10 + 2.0 * (d20 + d30) + d40)
            q1 += s * (d11 + 2.0 * (d21 + d31) + d41)
            q2 += s * (d12 + 2.0 * (d22 + d32) + d42)
            q3 += s * (d13 + 2.0 * (d23 + d33) + d43)
            wx += s * (d14 + 2.0 * (d24 + d34) + d44)
            wy += s * (d15 + 2.0 * (d25 + d35) + d45)
            wz += s * (d16 + 2.0 * (d26 + d36) + d46)
            nq = 1.0 / sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
            q0, q1, q2, q3 = q0 * nq, q1 * nq, q2 * nq, q3 * nq
            if has_force:
                fb = self._rotate_to_sm((q0, q1, q2, q3), fx, fy, fz)
                imp[0] += 0.5 * h * (fa[0] + fb[0])
                imp[1] += 0.5 * h * (fa[1] + fb[1])
                imp[2] += 0.5 * h * (fa[2] + fb[2])
        self._q = (q0, q1, q2, q3)
        self._w = (wx, wy, wz)

    @staticmethod
    def _rotate_to_sm(q, x, y, z) -> tuple:
        c = dcm_from_quaternion(q)
        return (c[0][0] * x + c[1][0] * y + c[2][0] * z,
                c[0][1] * x + c[1][1] * y + c[2][1] * z,
                c[0][2] * x + c[1][2] * y + c[2][2] * z)

    # ------------------------------------------------------------------ outputs
    def attitude(self) -> tuple:
        """Unit quaternion (w, x, y, z) rotating body vectors into SM vectors."""
        return self._q

    def dcm(self) -> tuple:
        """SM -> body matrix: rows = body X, Y, Z in SM (the form guidance.vec.sm_to_nb returns)."""
        q = self._q
        c = self._dcm_of
        if c is None or c[0] is not q:
            c = self._dcm_of = (q, dcm_from_quaternion(q))
        return c[1]

    def rates(self) -> tuple:
        """Body rates (P, Q, R) about X, Y, Z, rad/s."""
        return self._w

    def imu_gimbal_angles(self) -> tuple:
        """Exact IMU gimbal angles (OGA, IGA, MGA) = (CDUX, CDUY, CDUZ), rad, each in [-pi, pi)."""
        x, y, z = self.dcm()
        # nb_to_cdu and wrap_pi written out (the same operations)
        x1 = x[1]
        m = atan2(x1, sqrt(max(0.0, 1.0 - x1 * x1)))
        i = atan2(-x[2], x[0])
        o = atan2(-z[1], y[1])
        return ((o + pi) % _TWO_PI - pi, (i + pi) % _TWO_PI - pi, (m + pi) % _TWO_PI - pi)

    def cdu_angles(self) -> tuple:
        """CDU readings (rad): the gimbal angles quantised to CDU_LSB as LM.cdus() does."""
        q = self._lsb
        g = self.imu_gimbal_angles()
        return (round(g[0] / q) * q, round(g[1] / q) * q, round(g[2] / q) * q)

    def cdu_counts(self) -> tuple:
        """CDU registers as signed integer counts (LSB 360/2^15 deg), -16384..16383."""
        q = self._lsb
        out = []
        for g in self.imu_gimbal_angles():
            c = round(g / q)
            out.append((c + 16384) % 32768 - 16384)
        return tuple(out)

    def gimbal_angles(self) -> tuple:
        """Trim-gimbal angles (pitch, roll), rad (sign as the channel-12 drive bits, module doc)."""
        return (self._gim[0], self._gim[1])

    def gimbal_drive(self) -> tuple:
        return self._drive

    def jets_on(self) -> frozenset:
        return self._on

    def jet_off_times(self) -> dict:
        return dict(self._until)

    def offset_torque(self, thrust_n: float | None = None) -> tuple:
        """DPS thrust-offset torque (0, tau_Q, tau_R), N m, at the current gimbal angles."""
        t = self._thrust if thrust_n is None else float(thrust_n)
        tl = t * self._lever
        return (0.0, -tl * sin(self._gim[0] - self._gim_cg[0]), -tl * sin(self._gim[1] - self._gim_cg[1]))

    def offset_acceleration(self, thrust_n: float | None = None) -> tuple:
        """Angular acceleration (P, Q, R) rad/s^2 the offset torque alone gives (I^-1 tau): the AOS truth."""
        tx, ty, tz = self.offset_torque(thrust_n)
        j = self._inv
        return tuple(j[r][0] * tx + j[r][1] * ty + j[r][2] * tz for r in range(3))

    def thrust_direction_body(self) -> tuple:
        """Unit DPS thrust direction in body axes from the trim-gimbal angles: (c, sin g_r, -sin g_p)."""
        sp, sr = sin(self._gim[0]), sin(self._gim[1])
        return (sqrt(max(0.0, 1.0 - sp * sp - sr * sr)), sr, -sp)

    def thrust_direction_sm(self) -> tuple:
        """Unit DPS thrust direction in SM axes (thrust_direction_body rotated by the attitude)."""
        x, y, z = self.thrust_direction_body()
        c = self.dcm()
        return (c[0][0] * x + c[1][0] * y + c[2][0] * z,
                c[0][1] * x + c[1][1] * y + c[2][1] * z,
                c[0][2] * x + c[1][2] * y + c[2][2] * z)

    def angular_momentum_body(self) -> tuple:
        w = self._w
        return tuple(self._inertia[r][0] * w[0] + self._inertia[r][1] * w[1] + self._inertia[r][2] * w[2]
                     for r in range(3))

    def angular_momentum_sm(self) -> tuple:
        hb = self.angular_momentum_body()
        return self._rotate_to_sm(self._q, *hb)

    def kinetic_energy(self) -> float:
        w = self._w
        h = self.angular_momentum_body()
        return 0.5 * (w[0] * h[0] + w[1] * h[1] + w[2] * h[2])

    def state(self) -> dict:
        """Everything that evolves, for logging and determinism checks."""
        return {"t_s": self.t, "q": self._q, "rates": self._w, "gimbal": tuple(self._gim),
                "drive": self._drive, "jets": tuple(sorted(self._on)), "mass_kg": self._mass,
                "thrust_n": self._thrust}
