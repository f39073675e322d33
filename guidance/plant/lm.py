"""The simulated LM flying over the Moon near the landing site (cheap pure-Python plant for P66 studies).

Frames: stable member = platform, inertial, origin at the Moon's centre, X radial up through the landing
site at t = 0, Z downrange along the approach azimuth, Y = Z x X crossrange right (guidance_math.md 0.3).
The Moon spins at OMEGA_MOON about its axis, which in SM coordinates is
omega*(sin lat, -cos lat sin Az, cos lat cos Az) (site latitude lat, approach azimuth Az).

API (times in s, SI units; all deterministic for a given rng):
  LM(init, params=None, rng=None)   init: dict with h_m (nav-base height above the surface), vz_mps (up),
        vy_mps, vx_down_mps (surface-relative, SM axes; 'vh_mps' puts the whole horizontal speed downrange),
        y_m, z_m (offset from the site), mass_kg, cdu_deg (OGA, IGA, MGA), thrust_N (default hover);
        or, for a state far from the site, r_sm_m and v_sm_mps (position and inertial velocity in SM).
        params: dict overriding plant.toml values; rng: random.Random for the sensor noise.
  advance(t_s)         integrate to absolute time t_s (no-op if t_s <= t).
  pipa_counts()        integer PIPA pulses (x, y, z) accumulated since the last zero_pipas().
  zero_pipas()         READACCS zeroing (the sub-pulse residual is kept, as in a real PIPA).
  cdus()               actual gimbal angles (OGA, IGA, MGA) rad, quantised to the CDU LSB.
  cdud()               the DAP's desired gimbal angles (rad).
  thrust_pulses(n)     the LGC's THRUST counter output: n pulses sent at PULSE_RATE from now (slew).
  dap_load(cmd)        FINDCDUW output (guidance.findcduw.FindcduwResult) written into the DAP's cells.
  dap_stoprate()       STOPRATE: increments, rates, lags := 0.
  dap_idle(flag)       T5ADR := DAPIDLER (no jets) when True.
  dap_pass(cmd=None)   one 0.1-s DAP pass (optionally loading cmd first): CDUD += DELCDU, then choose the
                       jet angular acceleration per body axis for the next 0.1 s.
  radar(kind, axis)    landing radar (guidance/plant/radar.py): an LRALT or LRVEL sample from the beam geometry
  touchdown            None or dict(t_s, vz_mps, vh_mps, tilt_deg) at footpad contact.
  contact              None or the same at probe contact (contact light).
  commanded_thrust_pct, thrust_N, mass_kg, crew (dict: auto_throttle, attitude_hold, engine_arm,
  manual_thrust_N), state() -> surface-relative dict for logging.
  nominal_thrust_N (F_NOM, what thrust percentages are of), default_mass_kg (MASS0), body_rate_q (the
  pitch rate now, rad/s): accessors, so that callers need not read the parameter table ``p``.
Attitude models (plant.toml ATT_MODEL, or params["ATT_MODEL"]):

"rigidbody": the LM as a rigid body (guidance/plant/rigidbody.py: quaternion attitude, full inertia tensor
  from the 1/ACCS fits, the 16 RCS jets of jets.py, the DPS offset torque of the trim gimbal, an optional
  disturbance torque), driven by what the DAP writes: ``set_jet_channels(ch5, ch6)`` (channels 5 and 6),
  ``set_channel12(word)`` (trim-gimbal drive bits 9-12), ``set_disturbance(...)``.  The thrust direction is the
  rigid body's (its trim-gimbal angles included); the gimbal angles (CDUs) are its IMU angles; mass and the
  step's mean thrust are handed to it on every step.  The DAP itself is not here: the machine runs it
  (tasks/dap.py, guidance/dap/), so ``dap_pass()`` does nothing in this model, and the DAP's cells
  (CDUD, DELCDU ...) live in the DAP's state, not in the plant.  This is the default of a machine run
  (tloss/scenario.py [options] attitude); a bare ``LM()`` without a DAP keeps the approximation below.

"approximation" (alias "rcs"; the plant.toml default, used by the ideal-timing harnesses guidance/ideal.py and
guidance/memo143.py that have no DAP of their own): a documented approximation of the DAP, guidance_math.md 6.7: per body axis a rate-limited,
acceleration-limited tracker of the ramped CDUD minus the FINDCDUW lag angle: inside the deadband the DAP
nulls the rate error to the commanded rate; outside it flies the time-optimal switching curve
w_des = wD - sign(e) sqrt(2 alpha (|e| - db)); jet on-time modulation is represented by the
average acceleration over the 0.1-s pass, |u| <= alpha = JET_ACCEL_FACTOR * 1JACC(mass).

Optional trim-gimbal approximation, ATT_MODEL = "approximation-gts" (alias "gts"; "approximation" is exactly the model above).  P (yaw) stays the
RCS tracker.  Q and R (pitch, roll) take their angular acceleration mainly from the DPS thrust-offset torque:
  alpha_Q = F L sin(g_q) / I_Q,  alpha_R = F L sin(g_r) / I_R   (plus THRUST_OFFSET_Z / -THRUST_OFFSET_Y),
  I = GTS_TORQUE_PER_JET / 1JACC(mass) (1/ACCS: ACCDOT = T L 1JACC / TORKJET1), L = GTS_LEVER_TABLE(mass);
the trim-gimbal angles g move at +-GTS_RATE (|g| <= GTS_LIMIT), so the angular jerk is +-ACCDOT = F L rate / I,
and the thrust direction tilts with them (body Z by sin g_q, body Y by -sin g_r).  Drive law (TRIM_GIMBAL_
CONTROL_SYSTEM, third-order time-optimal, on every GTS_PASS_PERIOD-th pass, drive held between decisions,
a zero-drive pause on reversal): with e the attitude error, w the rate error, a the offset acceleration and
K = GTS_K_FACTOR * ACCDOT,  d = sgn(w + a|a|/(2K)),
  NEGUSUM = K e + a (d w + a^2/(3K)) + d sqrt(K) (max(0, d w + a^2/(2K)))^(3/2),  drive = -sgn(NEGUSUM).
RCS fires on Q/R only when |e| > GTS_RCS_DEADBAND (DB + FLAT): then the tracker above flies the error back to
that band (jets net of the offset acceleration) while the gimbal is driven to null the offset (TIMEGMBL).
The DAP is given the true offset acceleration (the LGC estimates AOS; not modelled).
"""
from __future__ import annotations

import random
import tomllib
from bisect import bisect_left
from importlib import resources
from math import sin, cos, sqrt, exp, radians, degrees, acos

from ..vec import add, sub, scale, dot, cross, norm, sm_to_nb, wrap_pi
from .radar import LandingRadar
from .rigidbody import RigidBody

ATT_MODELS = {"rigidbody": "rigidbody", "approximation": "approximation", "rcs": "approximation",
              "approximation-gts": "approximation-gts", "gts": "approximation-gts"}
"""ATT_MODEL names and the model each selects ("rcs" and "gts" are the approximations' former names)."""


def load_plant_params() -> dict:
    """plant.toml as {name: value} (the sources stay in the file)."""
    with resources.files("guidance.plant.data").joinpath("plant.toml").open("rb") as f:
        raw = tomllib.load(f)
    out = {}
    for k, v in raw.items():
        out[k] = v["value"] if "value" in v else v
    return out


_PARAMS = None


def _params():
    global _PARAMS
    if _PARAMS is None:
        _PARAMS = load_plant_params()
    return _PARAMS


class LM:
    """Translational + engine + attitude + sensor model of the LM (see module docstring)."""

    def __init__(self, init: dict | None = None, params: dict | None = None, rng: random.Random | None = None):
        p = dict(_params())
        if params:
            p.update(params)
        self.p = p
        self.rng = rng if rng is not None else random.Random(0)
        init = dict(init or {})
        self.mu = p["MU_MOON"]
        self.rm = p["R_MOON"]
        w = p["OMEGA_MOON"]
        lat, az = radians(p["SITE_LAT"]), radians(p["APPROACH_AZ"])
        self.wm = (w * sin(lat), -w * cos(lat) * sin(az), w * cos(lat) * cos(az))
        self.land = (self.rm, 0.0, 0.0)
        if "r_sm_m" in init:
            # a general state (e.g. ~440 km uprange at PDI): position and inertial velocity in SM
            r = tuple(float(x) for x in init["r_sm_m"])
            self.r = r
            self.v = tuple(float(x) for x in init["v_sm_mps"])
        else:
            h = init.get("h_m", 40.0)
            r = (self.rm + h, init.get("y_m", 0.0), init.get("z_m", 0.0))
            vrel = (init.get("vz_mps", -1.3), init.get("vy_mps", 0.0),
                    init.get("vx_down_mps", init.get("vh_mps", 1.0)))
            self.r = r
            self.v = add(vrel, cross(self.wm, r))
        self.t = 0.0
        self.mass = init.get("mass_kg", p["MASS0"])
        self.pulse_n = p["PULSE_N"]
        self.f_min = p["F_MIN_FRAC"] * p["F_NOM"]
        self.f_stop = p["F_STOP"]
        self.manual_pulses = self.f_min / self.pulse_n
        self.sat_pulses = p["DECA_SAT_PULSES"]
        self.crew = {"auto_throttle": True, "attitude_hold": False, "engine_arm": True,
                     "manual_thrust_N": init.get("manual_thrust_N", self.f_min)}
        # attitude: actual gimbal angles, body rates; DAP cells
        cdu = init.get("cdu_deg", (0.0, 0.0, 0.0))
        self.gim = (radians(cdu[0]), radians(cdu[1]), radians(cdu[2]))
        self.w = (0.0, 0.0, 0.0)
        self.u = (0.0, 0.0, 0.0)
        self.cdud_ = self.gim
        self.delcdu = (0.0, 0.0, 0.0)
        self.omegad = (0.0, 0.0, 0.0)
        self.lag = (0.0, 0.0, 0.0)
        self.idle = False
        self._w_hist = []  # for the optional rate-estimator delay
        # engine
        g = self.mu / dot(r, r)
        f0 = init.get("thrust_N", self.mass * g)
        self.counter = min(max(f0 / self.pulse_n - self.manual_pulses, 0.0), self.sat_pulses - self.manual_pulses)
        self.fc = self._demand()       # commanded thrust after DECA saturation and the stop, N
        self.f = self.fc               # actual thrust, N
        self.pending = 0.0             # THRUST pulses still being emitted (signed)
        # sensors
        self.off = (p["THRUST_OFFSET_Y"], p["THRUST_OFFSET_Z"])
        self.pipa_acc = [0.0, 0.0, 0.0]      # integrated non-gravitational delta-V, pulses (float)
        self.pipa_base = [0, 0, 0]
        self.pipa_bias = tuple(p["PIPA_BIAS"])
        self.cdu_lsb = radians(p["CDU_LSB"])
        self.lr = LandingRadar(p, self.rng, init.get("lr_position", 2))
        self.touchdown = None
        self.contact = None
        self._nbc = None                     # (gim, sm_to_nb(gim)) of the last _thrust_dir, reused by _surface_rel
        self._dir = self._thrust_dir(self.gim)
        self.alpha = self._alpha()
        # longest integration step, s: the controls change only at DAP passes (every 0.1 s) and THRUST
        # pulses (which split steps); within a step the engine lag is exact and the translation second
        # order, so 0.1 s changes touchdown figures by < 0.001 m/s against 0.05 s (estimated: compared)
        self.max_step = 0.1
        self._wl = radians(p["ATT_RATE_LIMIT"])
        self._kpipa = 1.0 / p["PIPA_PULSE"]
        # optional trim-gimbal pitch/roll model (module docstring); "rcs" leaves all of this unused
        model = p.get("ATT_MODEL", "approximation")
        if model not in ATT_MODELS:
            raise ValueError(f"ATT_MODEL must be one of {', '.join(sorted(ATT_MODELS))}, not {model!r}")
        self.att_model = ATT_MODELS[model]
        self._gts = self.att_model == "approximation-gts"
        self._rb = None
        if self.att_model == "rigidbody":
            # RIGIDBODY: overrides of rigidbody.toml values by name (GIMBAL_CG_ANGLES, INERTIA_SCALE ...)
            self._rb = RigidBody(p.get("RIGIDBODY"), mass_kg=self.mass, cdu_rad=self.gim, t_s=0.0)
            self.gim = self._rb.imu_gimbal_angles()
            self.cdud_ = self.gim
            self._dir = self._rb.thrust_direction_sm()
        if self._gts:
            self._off0 = self.off
            self._gd = (0.0, 0.0)          # trim-gimbal angles (g_q, g_r), rad
            self._gn = (0, 0)              # drive direction per axis, -1/0/+1
            self._gpass = 0
            self._g_rate = radians(p["GTS_RATE"])
            self._g_lim = radians(p["GTS_LIMIT"])
            self._gts_geom()

    # ----------------------------------------------------------------- engine
    def _demand(self) -> float:
        if self.crew["auto_throttle"]:
            c = self.manual_pulses + self.counter
            f = c * self.pulse_n
        else:
            f = self.crew["manual_thrust_N"]
        return min(max(f, self.f_min), self.f_stop)

    def thrust_pulses(self, n: int) -> None:
        """Receive n THRUST-counter pulses (emitted at PULSE_RATE from now, added to the pending ones)."""
        self.pending += n

    @property
    def thrust_N(self) -> float:
        return self.f

    @property
    def commanded_thrust_pct(self) -> float:
        return 100.0 * (self.manual_pulses + self.counter + self.pending) * self.pulse_n / self.p["F_NOM"]

    @property
    def mass_kg(self) -> float:
        return self.mass

    @property
    def nominal_thrust_N(self) -> float:
        """The DPS nominal thrust F_NOM (100 %), N: what thrust percentages are of."""
        return self.p["F_NOM"]

    @property
    def default_mass_kg(self) -> float:
        """The plant's default initial mass MASS0 (kg), used when an init gives no mass_kg."""
        return self.p["MASS0"]

    @property
    def body_rate_q(self) -> float:
        """The body pitch (Q) rate now, rad/s."""
        return self.w[1]

    def _isp(self, f):
        p = self.p
        frac = f / p["F_NOM"]
        return p["ISP_MIN"] + (p["ISP_MAX"] - p["ISP_MIN"]) * (frac - 0.1) / 0.9

    # --------------------------------------------------------------- attitude
    def _alpha(self):
        t = self.p["ONEJACC_TABLE"]
        ms = t["mass_kg"]
        k = min(max(bisect_left(ms, self.mass), 1), len(ms) - 1)
        f = min(max((self.mass - ms[k - 1]) / (ms[k] - ms[k - 1]), 0.0), 1.0)
        fac = self.p["JET_ACCEL_FACTOR"]
        return tuple(fac * radians(c[k - 1] + f * (c[k] - c[k - 1])) for c in (t["p_degs2"], t["q_degs2"], t["r_degs2"]))

    def _thrust_dir(self, gim):
        nb = sm_to_nb(gim)
        self._nbc = (gim, nb)
        x, y, z = nb
        oy, oz = self.off
        d = (x[0] + oy * y[0] + oz * z[0], x[1] + oy * y[1] + oz * z[1], x[2] + oy * y[2] + oz * z[2])
        n = norm(d)
        return (d[0] / n, d[1] / n, d[2] / n)

    def cdus(self):
        q = self.cdu_lsb
        g = self.gim
        return (round(g[0] / q) * q, round(g[1] / q) * q, round(g[2] / q) * q)

    def cdud(self):
        return self.cdud_

    def dap_load(self, cmd) -> None:
        if cmd is None:
            return
        if getattr(cmd, "stoprate", False):
            self.dap_stoprate()
            return
        self.delcdu = tuple(cmd.delcdu)
        self.omegad = tuple(cmd.omegad)
        self.lag = tuple(cmd.lag)

    def dap_stoprate(self) -> None:
        self.delcdu = (0.0, 0.0, 0.0)
        self.omegad = (0.0, 0.0, 0.0)
        self.lag = (0.0, 0.0, 0.0)

    def dap_idle(self, flag: bool = True) -> None:
        self.idle = bool(flag)

    def dap_pass(self, cmd=None) -> None:
        """One DAP pass at the current time: CDUD += DELCDU; pick jet accelerations for the next 0.1 s."""
        if cmd is not None:
            self.dap_load(cmd)
        if self._rb is not None:
            return                              # the machine's DAP commands the rigid body (set_jet_channels ...)
        if self.idle or self.touchdown is not None:
            self.u = (0.0, 0.0, 0.0)
            if self._gts:
                self._gn = (0, 0)
            return
        if self.crew["attitude_hold"]:
            # attitude hold with no hand-controller input: hold the current attitude (CDUD := CDU)
            self.cdud_ = self.gim
            tgt_rate = (0.0, 0.0, 0.0)
            lag = (0.0, 0.0, 0.0)
        else:
            d = self.delcdu
            c = self.cdud_
            self.cdud_ = (wrap_pi(c[0] + d[0]), wrap_pi(c[1] + d[1]), wrap_pi(c[2] + d[2]))
            tgt_rate = self.omegad
            lag = self.lag
        g = self.gim
        eg = (wrap_pi(g[0] - self.cdud_[0]), wrap_pi(g[1] - self.cdud_[1]), wrap_pi(g[2] - self.cdud_[2]))
        so, co, sm, cm = sin(g[0]), cos(g[0]), sin(g[2]), cos(g[2])
        eb = (eg[0] + sm * eg[1] + lag[0], cm * co * eg[1] + so * eg[2] + lag[1], -cm * so * eg[1] + co * eg[2] + lag[2])
        w = self._rate_estimate()
        db = radians(self.p["ATT_DEADBAND"])
        T = self.p["DAP_PERIOD"]
        wl = radians(self.p["ATT_RATE_LIMIT"])
        if self._gts:
            self._dap_gts(eb, w, tgt_rate, db, T, wl)
            return
        u = []
        for i in range(3):
            a = self.alpha[i]
            err = eb[i]
            ae = abs(err)
            if ae <= db:
                wdes = tgt_rate[i]
            else:
                s = sqrt(2.0 * a * (ae - db))
                wdes = tgt_rate[i] - (s if err > 0 else -s)
            wdes = min(max(wdes, -wl), wl)
            ui = (wdes - w[i]) / T
            u.append(min(max(ui, -a), a))
        self.u = (u[0], u[1], u[2])

    # ------------------------------------------------- rigid body (ATT_MODEL = "rigidbody")
    @property
    def rigid_body(self):
        """The guidance.plant.rigidbody.RigidBody of the "rigidbody" model (None in the approximations)."""
        return self._rb

    def _need_rb(self, what: str):
        if self._rb is None:
            raise ValueError(f"{what} needs ATT_MODEL = 'rigidbody' (this LM uses {self.att_model!r})")
        return self._rb

    def set_jet_channels(self, ch5: int | None = None, ch6: int | None = None) -> None:
        """The LGC writes channel 5 and/or 6 (RCS jets, bits 1-8) now; no jet fires after touchdown."""
        rb = self._need_rb("set_jet_channels")
        if self.touchdown is not None:
            ch5 = 0 if ch5 is not None else None
            ch6 = 0 if ch6 is not None else None
        rb.set_channels(ch5, ch6)

    def set_channel12(self, word: int) -> None:
        """The LGC writes the trim-gimbal drive bits 9-12 of channel 12 now."""
        self._need_rb("set_channel12").set_channel12(word)

    def set_disturbance(self, **kw) -> None:
        """External body torque (RigidBody.set_disturbance: constant_nm, amplitude_nm, period_s, phase_rad)."""
        self._need_rb("set_disturbance").set_disturbance(**kw)

    def jets_on(self) -> frozenset:
        """The RCS jets now firing (empty in the approximations)."""
        return self._rb.jets_on() if self._rb is not None else frozenset()

    def body_rates(self) -> tuple:
        """Body rates (P, Q, R), rad/s."""
        return self.w

    # ------------------------------------------------- trim gimbal (ATT_MODEL = "approximation-gts")
    def _gts_geom(self):
        """Engine pivot-CG lever L (m) and Q, R inertias (kg m^2) at the current mass."""
        p = self.p
        t = p["GTS_LEVER_TABLE"]
        ms, ls = t["mass_kg"], t["lever_m"]
        k = min(max(bisect_left(ms, self.mass), 1), len(ms) - 1)
        f = min(max((self.mass - ms[k - 1]) / (ms[k] - ms[k - 1]), 0.0), 1.0)
        self._g_lever = ls[k - 1] + f * (ls[k] - ls[k - 1])
        j = self.p["ONEJACC_TABLE"]
        jq = radians(j["q_degs2"][k - 1] + f * (j["q_degs2"][k] - j["q_degs2"][k - 1]))
        jr = radians(j["r_degs2"][k - 1] + f * (j["r_degs2"][k] - j["r_degs2"][k - 1]))
        tj = p["GTS_TORQUE_PER_JET"]
        self._g_inertia = (tj / jq, tj / jr)

    def trim_gimbal_deg(self):
        """Trim-gimbal angles (g_q, g_r) in degrees (0, 0 in the "approximation" model)."""
        if self._rb is not None:
            g = self._rb.gimbal_angles()
            return (degrees(g[0]), degrees(g[1]))
        if not self._gts:
            return (0.0, 0.0)
        return (degrees(self._gd[0]), degrees(self._gd[1]))

    def _aos(self, f):
        """Offset angular accelerations (Q, R) rad/s^2 from the thrust-offset torque at thrust f."""
        oy, oz = self.off
        fl = f * self._g_lever
        iq, ir = self._g_inertia
        return (fl * oz / iq, -fl * oy / ir)

    def _dap_gts(self, eb, w, tgt_rate, db, T, wl):
        p = self.p
        self._gts_geom()
        a0 = self.alpha[0]
        # P axis: the RCS tracker, exactly as in the default model
        err = eb[0]
        ae = abs(err)
        if ae <= db:
            wdes = tgt_rate[0]
        else:
            s = sqrt(2.0 * a0 * (ae - db))
            wdes = tgt_rate[0] - (s if err > 0 else -s)
        wdes = min(max(wdes, -wl), wl)
        u = [min(max((wdes - w[0]) / T, -a0), a0), 0.0, 0.0]
        aos = self._aos(self.f)
        self._gpass += 1
        gts_turn = self._gpass % int(p["GTS_PASS_PERIOD"]) == 0
        dbr = radians(p["GTS_RCS_DEADBAND"])
        kf = p["GTS_K_FACTOR"]
        fl = self.f * self._g_lever * self._g_rate
        gn = list(self._gn)
        for i in (1, 2):
            a = self.alpha[i]
            al = aos[i - 1]
            kt = fl / self._g_inertia[i - 1]           # true angular jerk of a gimbal drive, rad/s^3
            err = eb[i]
            ae = abs(err)
            if ae > dbr:
                # RCS outside the wide band: back to its edge, net of the offset; TIMEGMBL nulls the offset
                s = sqrt(2.0 * a * (ae - dbr))
                wdes = min(max(tgt_rate[i] - (s if err > 0 else -s), -wl), wl)
                u[i] = min(max((wdes - w[i]) / T - al, -a), a)
                gn[i - 1] = (-1 if al > 0 else 1) if abs(al) > 0.5 * kt * T else 0
                continue
            if not gts_turn:
                continue
            K = kf * kt
            if K <= 0.0:
                gn[i - 1] = 0
                continue
            we = w[i] - tgt_rate[i]
            d = 1.0 if we + al * abs(al) / (2.0 * K) >= 0.0 else -1.0
            x = d * we + al * al / (2.0 * K)
            x = x if x > 0.0 else 0.0
            neg = K * err + al * (d * we + al * al / (3.0 * K)) + d * sqrt(K) * x * sqrt(x)
            n = -1 if neg > 0.0 else (1 if neg < 0.0 else 0)
            gn[i - 1] = 0 if n * gn[i - 1] < 0 else n       # zero-drive pause on a reversal
        self._gn = (gn[0], gn[1])
        self.u = (u[0], u[1], u[2])

    def _gts_step(self, h, favg):
        """Move the trim gimbal over the step; return the total body acceleration (jets + offset torque)."""
        gq, gr = self._gd
        nq, nr = self._gn
        r = self._g_rate * h
        lim = self._g_lim
        gq1 = min(max(gq + nq * r, -lim), lim)
        gr1 = min(max(gr + nr * r, -lim), lim)
        self._gd = (gq1, gr1)
        oy0, oz0 = self._off0
        fl = favg * self._g_lever
        iq, ir = self._g_inertia
        aq = fl * (oz0 + sin(0.5 * (gq + gq1))) / iq      # mean over the step (gimbal angle linear in t)
        ar = -fl * (oy0 - sin(0.5 * (gr + gr1))) / ir
        self.off = (oy0 - sin(gr1), oz0 + sin(gq1))
        u = self.u
        return (u[0], u[1] + aq, u[2] + ar)

    def _rate_estimate(self):
        d = self.p["RATE_EST_DELAY"]
        if d <= 0.0:
            return self.w
        self._w_hist.append((self.t, self.w))
        while len(self._w_hist) > 1 and self._w_hist[1][0] <= self.t - d:
            self._w_hist.pop(0)
        return self._w_hist[0][1]

    # ---------------------------------------------------------------- sensors
    def pipa_counts(self):
        a, b = self.pipa_acc, self.pipa_base
        return (int(a[0] // 1.0) - b[0], int(a[1] // 1.0) - b[1], int(a[2] // 1.0) - b[2])

    def zero_pipas(self) -> None:
        a = self.pipa_acc
        self.pipa_base = [int(a[0] // 1.0), int(a[1] // 1.0), int(a[2] // 1.0)]

    def radar(self, kind: str = "altitude", axis: int = 0) -> dict:
        """A landing-radar sample now (guidance/plant/radar.py): ``kind`` "altitude" (LRALT: slant range
        along the altitude beam, {"range_m", "good"}) or "velocity" (LRVEL of antenna ``axis``, VSELECT
        0 Z / 1 Y / 2 X: {"vel_mps", "good", "axis", "doppler"}), from the true state and attitude, noise
        from self.rng."""
        nb = sm_to_nb(self.gim)
        if kind == "altitude":
            return self.lr.altitude(self.t, self.r, nb, self.rm)
        vrel = sub(self.v, cross(self.wm, self.r))
        return self.lr.velocity(self.t, axis, self.r, vrel, nb, self.rm)

    def radar_discrete(self) -> int | None:
        """The LR antenna position discrete now (CHAN33 bits 6/7): 1, 2, or None while it moves."""
        return self.lr.discrete(self.t)

    def radar_reposition(self, target: int = 2) -> None:
        """LRPOS2 (CHAN12): drive the antenna to position ``target``."""
        self.lr.reposition(self.t, target)

    # ------------------------------------------------------------ integration
    def advance(self, t_s: float) -> None:
        """Integrate to absolute time t_s (s).  No-op if t_s <= t or after touchdown."""
        if t_s <= self.t:
            return
        if self.touchdown is not None:
            self.t = t_s
            return
        while self.t < t_s - 1e-12:
            h = min(self.max_step, t_s - self.t)
            if self.pending:
                ts = abs(self.pending) / self.p["PULSE_RATE"]
                if ts < h:
                    h = max(ts, 1e-6)
            self._step(h)
            if self.touchdown is not None:
                self.t = t_s
                return

    def _step(self, h: float) -> None:
        p = self.p
        # --- throttle slew (pending pulses at PULSE_RATE) and DECA saturation
        fc0 = self.fc
        if self.pending:
            n = p["PULSE_RATE"] * h
            dn = self.pending if abs(self.pending) <= n else (n if self.pending > 0 else -n)
            self.pending -= dn
            lo = -self.manual_pulses
            hi = self.sat_pulses - self.manual_pulses
            self.counter = min(max(self.counter + dn, lo), hi)
        # _demand() written out (same operations; max then min as the comparisons they make)
        crew = self.crew
        if crew["auto_throttle"]:
            fc1 = (self.manual_pulses + self.counter) * self.pulse_n
        else:
            fc1 = crew["manual_thrust_N"]
        lo = self.f_min
        if lo > fc1:
            fc1 = lo
        hi = self.f_stop
        if hi < fc1:
            fc1 = hi
        self.fc = fc1
        # --- first-order engine lag, exact for the demand ramping linearly from fc0 to fc1 over the step
        tau = p["ENGINE_TAU"]
        f0 = self.f
        ex = exp(-h / tau)
        sl = (fc1 - fc0) / h
        c0 = f0 - fc0 + sl * tau
        f1 = fc1 - sl * tau + c0 * ex
        favg = 0.5 * (fc0 + fc1) - sl * tau + c0 * tau / h * (1.0 - ex)
        self.f = f1
        d0 = self._dir
        rb = self._rb
        if rb is not None:
            # --- attitude: the rigid body under the jets, the offset torque at this step's mean thrust
            rb.advance(self.t + h, thrust_n=favg, mass_kg=self.mass)
            self.gim = rb.imu_gimbal_angles()
            self.w = rb.rates()
            d1 = rb.thrust_direction_sm()
            self._nbc = None
        else:
            # --- attitude (constant jet acceleration over the step, rate limited)
            w0 = self.w
            u = self._gts_step(h, favg) if self._gts else self.u
            wl = self._wl
            w1 = (min(max(w0[0] + u[0] * h, -wl), wl), min(max(w0[1] + u[1] * h, -wl), wl),
                  min(max(w0[2] + u[2] * h, -wl), wl))
            wm_ = ((w0[0] + w1[0]) * 0.5, (w0[1] + w1[1]) * 0.5, (w0[2] + w1[2]) * 0.5)
            g = self.gim
            so, co, cm = sin(g[0]), cos(g[0]), cos(g[2])
            sm = sin(g[2])
            ydot = (co * wm_[1] - so * wm_[2]) / cm
            zdot = so * wm_[1] + co * wm_[2]
            xdot = wm_[0] - sm * ydot
            gim1 = (wrap_pi(g[0] + xdot * h), wrap_pi(g[1] + ydot * h), wrap_pi(g[2] + zdot * h))
            self.gim = gim1
            self.w = w1
            d1 = self._thrust_dir(gim1)
        self._dir = d1
        # (the tuples of the vector arithmetic below are written out as scalars: the same operations in the
        # same order)
        dm0, dm1, dm2 = d0[0] + d1[0], d0[1] + d1[1], d0[2] + d1[2]      # add, then scale(1 / norm)
        kn = 1.0 / sqrt(dm0 * dm0 + dm1 * dm1 + dm2 * dm2)
        dm0, dm1, dm2 = kn * dm0, kn * dm1, kn * dm2
        # --- translation: constant thrust acceleration, gravity at the mid-point
        m0 = self.mass
        isp_min = p["ISP_MIN"]                                          # _isp(favg) written out
        mdot = favg / ((isp_min + (p["ISP_MAX"] - isp_min) * (favg / p["F_NOM"] - 0.1) / 0.9) * p["G0"])
        m1 = m0 - mdot * h
        at = favg / (0.5 * (m0 + m1))
        self.mass = m1
        r0, r1, r2 = self.r
        v0, v1, v2 = self.v
        x0, x1, x2 = r0 + v0 * 0.5 * h, r1 + v1 * 0.5 * h, r2 + v2 * 0.5 * h      # the mid-point
        rr = x0 * x0 + x1 * x1 + x2 * x2
        k = -self.mu / (rr * sqrt(rr))
        t0, t1, t2 = at * dm0, at * dm1, at * dm2                                    # thrust acceleration
        a0, a1, a2 = t0 + k * x0, t1 + k * x1, t2 + k * x2
        self.r = (r0 + v0 * h + 0.5 * a0 * h * h, r1 + v1 * h + 0.5 * a1 * h * h,
                  r2 + v2 * h + 0.5 * a2 * h * h)
        self.v = (v0 + a0 * h, v1 + a1 * h, v2 + a2 * h)
        # --- PIPAs: non-gravitational delta-V in pulses (plus bias)
        kp = self._kpipa
        b = self.pipa_bias
        acc = self.pipa_acc
        acc[0] += (t0 + b[0]) * h * kp
        acc[1] += (t1 + b[1]) * h * kp
        acc[2] += (t2 + b[2]) * h * kp
        self.t += h
        self._check_contact()

    def _surface_rel(self):
        # norm, scale, sub(v, cross(wm, r)), dot, norm(sub(vrel, scale(vz, up))) written out (same operations)
        r, v = self.r, self.v
        r0, r1, r2 = r
        rn = sqrt(r0 * r0 + r1 * r1 + r2 * r2)
        k = 1.0 / rn
        u0, u1, u2 = k * r0, k * r1, k * r2
        w0, w1, w2 = self.wm
        e0 = v[0] - (w1 * r2 - w2 * r1)
        e1 = v[1] - (w2 * r0 - w0 * r2)
        e2 = v[2] - (w0 * r1 - w1 * r0)
        vz = e0 * u0 + e1 * u1 + e2 * u2
        up = (u0, u1, u2)
        h0, h1, h2 = e0 - vz * u0, e1 - vz * u1, e2 - vz * u2
        vh = sqrt(h0 * h0 + h1 * h1 + h2 * h2)
        c = self._nbc
        g = self.gim
        if c is not None and c[0] is g:
            xb = c[1][0]
        else:                                   # sm_to_nb(g)[0], the body X row alone (same operations)
            cm = cos(g[2])
            xb = (cm * cos(g[1]), sin(g[2]), -cm * sin(g[1]))
        tilt = degrees(acos(max(-1.0, min(1.0, dot(xb, up)))))
        return rn - self.rm, vz, vh, tilt

    def _check_contact(self):
        p = self.p
        # Far above the surface no contact is possible: the surface-relative state is not computed.  Exact:
        # h below is _surface_rel's (same operations), and with |cos|, |sin| <= 1 the foot height ``low``
        # exceeds h - |NB_HEIGHT| - |PAD_RADIUS|, so with the 1-m margin (float error ~1e-12 m) neither
        # test below can hold while h exceeds the clearance.
        r0, r1, r2 = self.r
        clearance = abs(p["NB_HEIGHT"]) + abs(p["PAD_RADIUS"]) + max(p["PROBE_LENGTH"], 0.0) + 1.0
        if sqrt(r0 * r0 + r1 * r1 + r2 * r2) - self.rm > clearance:
            return
        h, vz, vh, tilt = self._surface_rel()
        st = sin(radians(tilt))
        ct = cos(radians(tilt))
        low = h - p["NB_HEIGHT"] * ct - p["PAD_RADIUS"] * st
        first = self.contact is None and low <= p["PROBE_LENGTH"]
        if first or low <= 0.0:
            rec = {"t_s": self.t, "vz_mps": vz, "vh_mps": vh, "tilt_deg": tilt}
            if first:
                self.contact = rec
            if low <= 0.0:
                self.touchdown = rec
                self.u = (0.0, 0.0, 0.0)

    def state(self) -> dict:
        """Surface-relative state for logging: h_m (nav base), vz_mps, vh_mps, tilt_deg, thrust_N, mass_kg."""
        h, vz, vh, tilt = self._surface_rel()
        vrel = sub(self.v, cross(self.wm, self.r))
        return {"t_s": self.t, "h_m": h, "vz_mps": vz, "vh_mps": vh, "vy_mps": vrel[1], "vdown_mps": vrel[2],
                "tilt_deg": tilt, "thrust_N": self.f, "mass_kg": self.mass, "gim": self.gim, "cdud": self.cdud_}
