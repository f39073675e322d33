"""The braking phase's starting state (P63, Luminary 099): the IGNALG throttle-up target of the padload
placed in SM, carried back over ZOOMTIME to PDI at the ignition thrust, and the P63 erasable.

Data: guidance/p64/data/pdi_luminary099.toml (every value with its source).  Guidance level only: numbers
in, numbers out (SM frame, SI units); the machine side is jobs/p63.py.

What IGNALG does on the flight (THE_LUNAR_LANDING p.785-788) -- integrate the state, run ?GUIDSUB's
three guidance passes, correct TIG by DDUM until it converges -- is not flown: the state at throttle-up
is taken to be the target IGNALG aimed at (RGU = (RIGNX, 0, RIGNZ), |VGU| = VIGN horizontal), and TIG is
the scenario's t = 0 (estimated: apollo11.md 7.2 option B, carried back to PDI).
"""
from __future__ import annotations

import math
import tomllib
from importlib import resources

import numpy as np

from .approach import erected_frame
from .core import MU_MOON, TTF8CL, RootFailure
from .erasable import P64Erasable, P64Options
from .program import load_program

__all__ = ["load_pdi_data", "throttle_up_state", "carry_back", "braking_erasable", "PdiStart", "pdi_start"]


def load_pdi_data(name: str = "pdi_luminary099.toml") -> dict:
    """The PDI data file as {NAME: value} (sources stay in the file)."""
    text = resources.files("guidance.p64").joinpath("data").joinpath(name).read_text()
    return {k: v["value"] for k, v in tomllib.loads(text).items()}


def _rotate(v: np.ndarray, axis: np.ndarray, ang: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    return v * math.cos(ang) + np.cross(k, v) * math.sin(ang) + k * np.dot(k, v) * (1 - math.cos(ang))


def throttle_up_state(wm, site_radius_m: float, t_land_s: float, t_s: float, rign_x: float, rign_z: float,
                      vign: float):
    """(R, V, LAND, CG) at throttle-up time ``t_s``: LAND the site with XP through it at ``t_land_s``, CG
    erected on it (XG = UNIT(LAND), ZG = SM Z made perpendicular), R = LAND + CG^T (RIGNX, 0, RIGNZ), the
    surface-relative velocity of magnitude VIGN along the local horizontal in the XG-ZG plane, plus WM x R."""
    wm = np.asarray(wm, dtype=float)
    land = _rotate(np.array([site_radius_m, 0.0, 0.0]), wm, -np.linalg.norm(wm) * (t_land_s - t_s))
    cg = erected_frame(land, 0.0)
    r = land + cg.T @ np.array([rign_x, 0.0, rign_z])
    up = r / np.linalg.norm(r)
    h = cg[2] - np.dot(cg[2], up) * up
    h /= np.linalg.norm(h)
    v = vign * h + np.cross(wm, r)
    return r, v, land, cg


def carry_back(r, v, direction, thrust_n: float, mass_end_kg: float, mdot_kg_s: float, duration_s: float,
               steps: int = 260):
    """The point-mass state ``duration_s`` earlier under constant thrust ``thrust_n`` along the fixed
    inertial ``direction`` and lunar central gravity, integrated backwards (RK4); returns (R, V, mass)."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    h = -duration_s / steps
    r, v, m = np.asarray(r, float), np.asarray(v, float), float(mass_end_kg)

    def acc(rr, mm):
        return thrust_n / mm * d - MU_MOON * rr / np.linalg.norm(rr) ** 3

    for _ in range(steps):
        m1, m2 = m, m - mdot_kg_s * h / 2
        m3 = m - mdot_kg_s * h
        k1r, k1v = v, acc(r, m1)
        k2r, k2v = v + 0.5 * h * k1v, acc(r + 0.5 * h * k1r, m2)
        k3r, k3v = v + 0.5 * h * k2v, acc(r + 0.5 * h * k2r, m2)
        k4r, k4v = v + h * k3v, acc(r + h * k3r, m3)
        r = r + h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r)
        v = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        m = m3
    return r, v, m


def braking_erasable(program: str, wm, land, cg, r, v, ttf_guess_s: float) -> P64Erasable:
    """The P63 erasable at throttle-up: WCHPHASE = WCHPHOLD = 0 (BRAKQUAD), MODREG 63, FLPASS0 = 2
    (P63IGN), LAND/|LAND|, WM, CG; TTF/8 from the BRAKQUAD cubic (TTF/8CL's ROOTPSRS) at (R, V), iterated
    from ``ttf_guess_s`` as IGNALG's passes would (ValueError if it does not converge)."""
    st = P64Erasable(prog=load_program(program), opts=P64Options(config="B"))
    st.wm = np.asarray(wm, dtype=float)
    st.land = np.asarray(land, dtype=float).copy()
    st.land_true = st.land.copy()
    st.land_abs = float(np.linalg.norm(st.land))
    st.cg = np.asarray(cg, dtype=float).copy()
    st.wchphase = st.wchphold = 0
    st.flpass0 = 2
    st.mode = 63
    st.rupt10_enabled = False
    st.db_deg = 1.0
    st.ttf = float(ttf_guess_s)
    st.angterm = np.asarray(v) + np.cross(np.asarray(r), st.wm)
    st.vgu = st.cg @ st.angterm
    st.rgu = st.cg @ (np.asarray(r) - st.land)
    last = None
    for _ in range(20):
        try:
            TTF8CL(st, 0)
        except RootFailure:
            pass
        if last is not None and abs(st.ttf - last) < 1e-6:
            break
        last = st.ttf
    else:
        raise ValueError(f"the BRAKQUAD time to go did not converge from {ttf_guess_s} s")
    return st


class PdiStart:
    """Everything a run starting at PDI needs: the state at PDI (r, v, mass), the thrust direction held
    through the ignition phase, the P63 erasable at throttle-up and the data used."""

    def __init__(self, r, v, mass_kg, direction, st, data, throttle_up):
        self.r, self.v, self.mass_kg = r, v, mass_kg
        self.direction = direction
        self.st = st
        self.data = data
        self.throttle_up = throttle_up      # (R, V, mass) at throttle-up, the IGNALG target


def pdi_start(program: str, wm, site_radius_m: float, f_nom_n: float, isp_min_s: float, g0: float,
              thrust_direction, data: dict | None = None) -> PdiStart:
    """The PDI state: the throttle-up target (throttle_up_state) carried back ZOOMTIME at the ignition
    thrust (IGNITION_THRUST_FRACTION of ``f_nom_n``, mass flow at ``isp_min_s``) along
    ``thrust_direction(st, r, v, mass)`` -- the attitude the DAP holds from TIG, the first guidance
    command's direction at throttle-up."""
    d = dict(load_pdi_data() if data is None else data)
    zoom = float(d["ZOOMTIME"])
    r26, v26, land26, cg26 = throttle_up_state(wm, site_radius_m, d["TLAND_AFTER_PDI"], zoom, d["RIGNX"],
                                               d["RIGNZ"], d["VIGN"])
    thrust = d["IGNITION_THRUST_FRACTION"] * f_nom_n
    mdot = thrust / (isp_min_s * g0)
    m26 = d["MASS_PDI"] - mdot * zoom
    st = braking_erasable(program, wm, land26, cg26, r26, v26, d["TTF_GUESS"])
    direction = np.asarray(thrust_direction(st, r26, v26, m26), dtype=float)
    r0, v0, m0 = carry_back(r26, v26, direction, thrust, m26, mdot, zoom)
    # LAND and TTF/8 hold at throttle-up: the first LUNLAND pass (P63ZOOM's, at TIG + ZOOMTIME) finds
    # TPIPOLD = that instant and TTFINCR carries both on from there
    st.tpip = zoom * 100.0
    return PdiStart(r0, v0, m0, direction / np.linalg.norm(direction), st, d, (r26, v26, m26))
