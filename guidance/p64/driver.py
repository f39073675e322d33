"""Standalone ideal-timing P64 driver: a point-mass LM flying the guidance's commanded acceleration
from high gate through the P66 hand-over (the first pass with WCHPHASE = 2, FLPASS0 = 0).

Ideal timing: a pass runs at each PIPTIME (every 200 cs) with no computation delay; the thrust
acceleration UNFC/2 (after the AFCCALC limit) is held over the next 2 s in the SM frame, plus central
lunar gravity; the attitude is the local FINDCDUW ramp target (ideal DAP: CDUD reached at the end of
the 2 s, the body follows CDUD).  Mass falls with DPSVEX 2955.89 m/s.

Initial state [estimate, p64_guidance.md 6.2]: tgo ~ 149 s, altitude 2200 m, range 7900 m, hdot -45
m/s, downrange 150 m/s, cross-range +0.31 m/s (right) and the guidance frame turned 4 mrad about the
vertical (M194 source 1), mass 8500 kg.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import core
from .approach import erected_frame, frame_azimuth, place_in_frame, site_at_start
from .cduw import body_axes, commanded_angles, findcduw
from .erasable import P64Erasable, P64Options
from .program import MEMO194_PROGRAM, load_program

DPSVEX = 2955.89


@dataclass
class Redesignation:
    """Clicks counted (COUNT'EM) just before the first pass with tgo <= at_tgo."""
    at_tgo: float
    az: int = 0
    el: int = 0


@dataclass
class RunResult:
    rows: list = field(default_factory=list)     # one dict per P64 pass
    p66_time_s: float | None = None
    yaw_terminus_deg: float | None = None        # CDUXD commanded by the final P64 pass (held in P66)
    yaw_before_final_deg: float | None = None
    final_gain: float | None = None
    final_erected: bool | None = None
    st: P64Erasable | None = None


def _rk_step(r, v, a_thr, dt, n=10):
    h = dt / n
    for _ in range(n):
        def acc(rr):
            return a_thr - core.MU_MOON * rr / np.linalg.norm(rr) ** 3
        k1v, k1r = acc(r), v
        k2v, k2r = acc(r + 0.5 * h * k1r), v + 0.5 * h * k1v
        k3v, k3r = acc(r + 0.5 * h * k2r), v + 0.5 * h * k2v
        k4v, k4r = acc(r + h * k3r), v + h * k3v
        r = r + h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r)
        v = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return r, v


def run_p64(config: str = "B", fix: bool = False, quant_mode: str = "m194", program: str = MEMO194_PROGRAM,
            azimuth_deg: float = 283.7, redes: list[Redesignation] | None = None,
            vy0: float = 0.31, frame_rot0: float = 0.004, proceed: bool = True,
            r0g=(2200.0, 0.0, -7900.0), v0g=(-45.0, None, 150.0), mass0: float = 8500.0,
            t_ref_s: float = 180.0, fixed_index: bool = False) -> RunResult:
    """fixed_index: CGCALC/INTPRETX indexed with WCHPHOLD (the mistake corrected, M194's patch)."""
    prog = load_program(program)
    if fixed_index:
        prog.cgcalc_index = "WCHPHOLD"
    lat = prog.site["latitude_deg"]
    rls = prog.site["radius_m"]
    st = P64Erasable(prog=prog, opts=P64Options(config=config, fix=fix, quant_mode=quant_mode))
    core.apply_config(st)
    st.wm = core.lunar_rate_sm(lat, azimuth_deg)
    # Site: XP through it at t_ref (about touchdown); at t = 0 it is rotated back by -w t_ref.
    st.land = site_at_start(st.wm, rls, t_ref_s)
    st.land_true = st.land.copy()
    st.land_abs = float(np.linalg.norm(st.land))
    # Initial guidance frame: GAINAPPR = 0 erection at the initial state, turned frame_rot0 about XG.
    st.cg = erected_frame(st.land, frame_rot0)
    vy = vy0 if v0g[1] is None else v0g[1]
    r, v = place_in_frame(st.land, st.cg, st.wm, r0g, (v0g[0], vy, v0g[2]))
    # Already in P64: mode 64, RUPT10 on, TTF from a guess (Newton converges from it).
    st.wchphase = st.wchphold = 1
    st.flpass0 = 1
    st.mode = 64
    st.rupt10_enabled = True
    st.ttf = -150.0
    t_cs = 0.0
    st.tpip = -200.0
    mass = mass0
    # initial attitude: the command for the initial state, unlimited
    cdud = None
    xnb = core.unit(r)
    ynb = st.cg[1]
    res = RunResult(st=st)
    redes = sorted(redes or [], key=lambda x: -x.at_tgo)
    prev_psi = None
    prev_vy = None
    for n in range(200):
        if redes and -st.ttf <= redes[0].at_tgo + 2.0 and n > 0:
            # clicks are counted between passes; they act at the next REDESIG
            while redes and -st.ttf - 2.0 <= redes[0].at_tgo:
                rd = redes.pop(0)
                core.COUNTEM(st, rd.az, rd.el)
        land_before = st.land.copy()
        out = core.p64_pass(st, r, v, t_cs, mass, xnb, ynb)
        if out.action == "STARTP66":
            res.p66_time_s = t_cs / 100.0
            break
        if proceed and out.display.get("flashing") and n >= 1:
            core.P64CEED(st)
        znb = body_axes(*cdud)[2] if cdud is not None else st.cg[2]
        if cdud is None:
            cdud, _, _ = findcduw(out.unfc2, out.unwc2, np.zeros(3), znb, out.ogabias)
            cdud = commanded_angles(out.unfc2, out.unwc2, znb, out.ogabias)[0]
        else:
            cdud, _, _ = findcduw(out.unfc2, out.unwc2, cdud, znb, out.ogabias)
        # bookkeeping
        psi = frame_azimuth(st.cg)                         # frame azimuth, + to the right (SM)
        rel = r - st.land
        rg = st.cg @ rel
        rho_h = math.hypot(rg[1], rg[2])
        vy_g = float(st.vgu[1])
        row = dict(t=t_cs / 100.0, tgo=-st.ttf, step_y=float(st.site_step[1]),
                   err_y=float(st.trunc_err[1]), land_y=float(st.land[1]),
                   site_lag_y=float(st.land[1] - st.land_true[1]), psi=psi,
                   dpsi=None if prev_psi is None else psi - prev_psi, rho_h=rho_h, vy_g=vy_g,
                   vy_g_prev=prev_vy, erected=out.erected, gain=out.gain, switched=out.phase_switched,
                   lookangl=st.lookangl, proj=out.proj, cduxd_deg=math.degrees(cdud[0]),
                   alt=float(np.linalg.norm(r) - st.land_abs), tredes=st.tredes, afc=out.afc,
                   redflag=st.redflag)
        res.rows.append(row)
        prev_psi, prev_vy = psi, vy_g
        if out.phase_switched:
            res.yaw_terminus_deg = math.degrees(cdud[0])
            res.yaw_before_final_deg = res.rows[-2]["cduxd_deg"] if len(res.rows) > 1 else None
            res.final_gain = out.gain
            res.final_erected = out.erected
        # plant over the next 2 s
        a_thr = out.unfc2
        r, v = _rk_step(r, v, a_thr, 2.0)
        mass -= mass * np.linalg.norm(a_thr) / DPSVEX * 2.0
        t_cs += 200.0
        b = body_axes(*cdud)
        xnb, ynb = b[0], b[1]
    return res


def predicted_dpsi(row: dict) -> float | None:
    """M194's prediction of the frame rotation increment: (truncation error - mean cross-range
    velocity * 2 s) / current range (positive = to the right)."""
    if row["vy_g_prev"] is None:
        return None
    return (row["err_y"] - 0.5 * (row["vy_g_prev"] + row["vy_g"]) * 2.0) / row["rho_h"]
