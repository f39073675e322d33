"""LM rigid-body attitude model (guidance/plant/rigidbody.py), hand-derived expectations.

Numbers used below: one jet's moment F a = 444.822 N x 1.6764 m; inertias I = TORKJET1 / 1JACC(M) with the
1/ACCS descent fits (spec 13.3, 14.2: at 7000 kg I = 17,467 / 16,498 / 20,213 kg m^2, L = 5.266 ft)."""
from math import cos, degrees, pi, radians, sin, sqrt

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from guidance.plant.rigidbody import (RigidBody, dcm_from_quaternion, engine_lever_m, inertia_tensor,
                                      one_jet_acceleration, quaternion_from_dcm)
from guidance.vec import sm_to_nb

F = 444.822
A = 1.6764
H = 1.4
FA = F * A
M = 7000.0


def close(a, b, tol):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def norm(v):
    return sqrt(sum(x * x for x in v))


def coupling_p(i, aq, ar, t):
    """P rate from Euler's gyroscopic term when Q and R accelerate uniformly from rest:
    I_xx dP/dt = (I_yy - I_zz) Q R = (I_yy - I_zz) aq ar t^2, so P = (I_yy - I_zz) aq ar t^3 / (3 I_xx)."""
    return (i[1][1] - i[2][2]) * aq * ar * t ** 3 / (3.0 * i[0][0])


# ----------------------------------------------------------------- mass properties

def test_fits_reproduce_the_spec_table():
    # spec 14.2 table (landing mass 7000 kg, PDI 15,100 kg), hand-evaluated from A/(M + C) + B
    jp = 0.0059347674 * (pi / 4) * 65536 / (7000 + 0.008721 * 65536) + 0.002989 * pi / 4
    assert one_jet_acceleration(M)[0] == pytest.approx(jp, rel=1e-12)
    assert [round(degrees(a), 2) for a in one_jet_acceleration(M)] == [2.45, 2.59, 2.11]
    i = inertia_tensor(M)
    assert [round(i[k][k], -2) for k in range(3)] == [17500, 16500, 20200]
    assert i[0][1] == i[0][2] == i[1][2] == 0.0
    assert engine_lever_m(M) / 0.3048 == pytest.approx(5.27, abs=0.005)
    i = inertia_tensor(15100.0)
    assert [round(i[k][k], -2) for k in range(3)] == [34100, 33900, 34300]
    assert engine_lever_m(15100.0) / 0.3048 == pytest.approx(2.84, abs=0.005)


def test_plant_one_jet_acceleration_equals_the_dap_fit():
    # one +P jet's moment / I_xx = 1JACC(P) (to the 4e-7 of 100 lbf x 5.5 ft vs 550 ft-lbf)
    rb = RigidBody(mass_kg=8200.0)
    jp, jq, jr = one_jet_acceleration(8200.0)
    i = rb.inertia()
    assert FA / i[0][0] == pytest.approx(jp, rel=1e-6)
    assert FA / i[1][1] == pytest.approx(jq, rel=1e-6)
    assert FA / i[2][2] == pytest.approx(jr, rel=1e-6)


# ----------------------------------------------------------------- jets

def test_p_couple_gives_torque_over_inertia_about_x():
    rb = RigidBody(mass_kg=M)
    ixx = rb.inertia()[0][0]
    rb.set_jets({4, 12})                 # +P couple
    rb.advance(0.1)
    alpha = 2 * FA / ixx
    assert close(rb.rates(), (alpha * 0.1, 0.0, 0.0), 1e-15)
    # from zero gimbal angles a rotation about body X is the outer gimbal: OGA = 1/2 alpha t^2
    assert rb.imu_gimbal_angles()[0] == pytest.approx(0.5 * alpha * 0.01, rel=1e-12)
    assert abs(rb.imu_gimbal_angles()[1]) < 1e-15 and abs(rb.imu_gimbal_angles()[2]) < 1e-15
    rb.set_jets({3, 11})                 # -P couple for the same time: rate back to zero
    rb.advance(0.2)
    assert abs(rb.rates()[0]) < 1e-15


@pytest.mark.parametrize("pair, sq, sr", [((5, 14), 1, 1), ((6, 13), -1, -1), ((1, 10), -1, 1), ((2, 9), 1, -1)])
def test_uv_pairs_give_q_and_r_accelerations(pair, sq, sr):
    rb = RigidBody(mass_kg=M)
    i = rb.inertia()
    rb.set_jets(set(pair))
    rb.advance(0.05)
    aq, ar = sq * 2 * FA / i[1][1], sr * 2 * FA / i[2][2]
    w = rb.rates()
    assert w[1] == pytest.approx(aq * 0.05, rel=1e-9) and w[2] == pytest.approx(ar * 0.05, rel=1e-9)
    assert w[0] == pytest.approx(coupling_p(i, aq, ar, 0.05), rel=1e-3)     # -5.9e-8 rad/s for +U


def test_pure_pitch_uses_both_pairs():
    # +U and -V together: R moments cancel, Q moment 4 F a (spec 8.3)
    rb = RigidBody(mass_kg=M)
    rb.set_jets({5, 14, 2, 9})
    rb.advance(0.1)
    w = rb.rates()
    assert w[0] == 0.0 and abs(w[2]) < 1e-16
    assert w[1] == pytest.approx(4 * FA / rb.inertia()[1][1] * 0.1, rel=1e-12)


def test_minimum_impulse_off_time_is_exact():
    # a 13.75-ms firing scheduled inside one 0.1-s advance: delta-omega = alpha x 13.75 ms
    rb = RigidBody(mass_kg=M)
    rb.advance(1.0)
    rb.set_jets({5, 14}, until_s={5: 1.01375, 14: 1.01375})
    rb.advance(1.1)
    assert rb.jets_on() == frozenset()
    assert rb.rates()[1] == pytest.approx(2 * FA / rb.inertia()[1][1] * 0.01375, rel=1e-12)


def test_channel_writes_and_t6_style_turn_off():
    rb = RigidBody(mass_kg=M)
    rb.set_channels(ch5=0o204, ch6=0o012)    # +U pair (5, 14); channel 6 bits 2, 4 = jets 3, 11 (-P couple)
    assert rb.jets_on() == {5, 14, 3, 11}
    rb.set_channels(ch5=0)                   # channel 5 rewritten: channel 6 jets untouched
    assert rb.jets_on() == {3, 11}
    rb.set_jet_off_time({3, 11}, 0.025)      # the T6RUPT turn-off of a 25-ms firing
    rb.advance(0.1)
    assert rb.jets_on() == frozenset()
    assert close(rb.rates(), (-2 * FA / rb.inertia()[0][0] * 0.025, 0.0, 0.0), 1e-16)
    rb.set_channels(ch6=0o245)
    assert rb.jets_on() == {7, 8, 15, 16}
    rb.set_jets({1, 2}, until_s={1: 0.15})
    rb.set_channels(ch5=0o003)               # a channel write drops that channel's pending off times
    assert rb.jet_off_times() == {}
    with pytest.raises(ValueError):
        rb.set_jets({17})
    with pytest.raises(ValueError):
        rb.set_jets({1}, until_s={2: 1.0})


def test_single_jet_translation_and_rotation_from_its_lever_arm():
    # jet 1 (B4U, quad 4 at (h, a, a), thrust -X): impulse -F t along X, moment (0, -F a, +F a)
    # (the impulse is the trapezoid rule over the RK4 steps: 0.01-s steps here, for its tilt terms below)
    rb = RigidBody(mass_kg=M, params={"MAX_STEP": 0.01})
    i = rb.inertia()
    t = 0.05
    rb.set_jets({1})
    rb.advance(t)
    aq, ar = -FA / i[1][1], FA / i[2][2]
    w = rb.rates()
    assert w[1] == pytest.approx(aq * t, rel=1e-9) and w[2] == pytest.approx(ar * t, rel=1e-9)
    assert w[0] == pytest.approx(coupling_p(i, aq, ar, t), rel=1e-3)
    imp = rb.last_rcs_impulse_sm
    assert imp[0] == pytest.approx(-F * t, rel=1e-6)          # body X is SM X to 1e-6 over this small turn
    # body X tilts by theta_R = ar t^2 / 2 towards +Y and theta_Q = aq t^2 / 2 towards -Z, so the -F force gets
    # SM components -F ar t^3 / 6 (Y) and +F aq t^3 / 6 (Z) (impulse integrated by the trapezoid rule: 2 %)
    assert imp[1] == pytest.approx(-F * ar * t ** 3 / 6, rel=0.03)
    assert imp[2] == pytest.approx(F * aq * t ** 3 / 6, rel=0.03)
    # one 0.05-s step (the default MAX_STEP): the trapezoid over the end points gives F theta t / 2
    # = 3/2 of the exact F theta t / 3 tilt term (theta = a t^2 / 2), the along-X impulse is unchanged
    rb = RigidBody(mass_kg=M)
    rb.set_jets({1})
    rb.advance(t)
    imp = rb.last_rcs_impulse_sm
    assert imp[0] == pytest.approx(-F * t, rel=1e-6)
    assert imp[1] == pytest.approx(-F * ar * t ** 3 / 4, rel=1e-6)
    assert imp[2] == pytest.approx(F * aq * t ** 3 / 4, rel=1e-6)
    # jet 4 (A4R, thrust -Y at (h, a, a)): moment (F a, 0, -F h)
    rb = RigidBody(mass_kg=M)
    rb.set_jets({4})
    rb.advance(t)
    ap, ar = FA / i[0][0], -F * H / i[2][2]
    w = rb.rates()
    assert w[0] == pytest.approx(ap * t, rel=1e-9) and w[2] == pytest.approx(ar * t, rel=1e-9)
    # I_yy dQ/dt = (I_zz - I_xx) R P  ->  Q = (I_zz - I_xx) ar ap t^3 / (3 I_yy)
    assert w[1] == pytest.approx((i[2][2] - i[0][0]) * ar * ap * t ** 3 / (3 * i[1][1]), rel=1e-3)
    assert rb.last_rcs_impulse_sm[1] == pytest.approx(-F * t, rel=1e-6)


def test_couple_gives_no_translation():
    rb = RigidBody(mass_kg=M)
    rb.set_jets({5, 14})
    rb.advance(0.3)
    assert rb.last_rcs_impulse_sm == (0.0, 0.0, 0.0)


# ----------------------------------------------------------------- torque-free motion

@pytest.mark.parametrize("step, tol_h", [(0.01, 1e-12), (0.1, 1e-9)])    # measured 5.4e-14, 5.6e-10
def test_torque_free_asymmetric_body_conserves_momentum_and_energy(step, tol_h):
    # tumbling at ~0.35 rad/s for 100 s (1,000 or 10,000 RK4 steps): |H| in SM and T stay put
    rb = RigidBody(params={"PRODUCTS_OF_INERTIA": [400.0, -250.0, 300.0], "MAX_STEP": step}, mass_kg=M,
                   cdu_rad=(0.2, -0.1, 0.3), rates_rps=(0.15, -0.25, 0.2))
    h0 = rb.angular_momentum_sm()
    e0 = rb.kinetic_energy()
    rb.advance(100.0)
    h1 = rb.angular_momentum_sm()
    assert norm([a - b for a, b in zip(h1, h0)]) <= tol_h * norm(h0)
    assert abs(rb.kinetic_energy() - e0) <= 1e-11 * e0
    assert rb.rates() != (0.15, -0.25, 0.2)         # the rates did change (intermediate-axis tumbling)


@settings(max_examples=40, deadline=None)
@given(w=st.tuples(*[st.floats(-0.5, 0.5)] * 3), ixy=st.floats(-2000, 2000), duration=st.floats(0.01, 20.0))
def test_momentum_magnitude_conserved_without_torques(w, ixy, duration):
    rb = RigidBody(params={"PRODUCTS_OF_INERTIA": [ixy, 0.0, 0.0]}, mass_kg=9000.0, rates_rps=w)
    h0 = norm(rb.angular_momentum_body())
    rb.advance(duration)
    assert abs(norm(rb.angular_momentum_body()) - h0) <= 1e-10 * h0 + 1e-12


# ----------------------------------------------------------------- descent engine and trim gimbal

def test_gimbal_offset_torque_is_f_l_sin_g():
    g = radians(2.0)
    thrust = 11500.0
    rb = RigidBody(mass_kg=M, gimbal_rad=(g, -0.5 * g))
    lever = engine_lever_m(M)
    assert close(rb.offset_torque(thrust), (0.0, -thrust * lever * sin(g), thrust * lever * sin(0.5 * g)), 1e-9)
    rb.advance(0.1, thrust_n=thrust)
    i = rb.inertia()
    aq, ar = -thrust * lever * sin(g) / i[1][1], thrust * lever * sin(0.5 * g) / i[2][2]
    w = rb.rates()
    assert w[1] == pytest.approx(aq * 0.1, rel=1e-9) and w[2] == pytest.approx(ar * 0.1, rel=1e-9)
    assert w[0] == pytest.approx(coupling_p(i, aq, ar, 0.1), rel=1e-3)
    assert close(rb.offset_acceleration(thrust), (0.0, -thrust * lever * sin(g) / i[1][1],
                                                  thrust * lever * sin(0.5 * g) / i[2][2]), 1e-15)


def test_thrust_through_the_cg_gives_no_torque():
    rb = RigidBody(params={"GIMBAL_CG_ANGLES": [1.5, -0.7]}, mass_kg=M, gimbal_rad=(radians(1.5), radians(-0.7)))
    rb.advance(1.0, thrust_n=12000.0)
    assert close(rb.rates(), (0.0, 0.0, 0.0), 1e-18)


def test_gimbal_drives_at_0_2_deg_per_s_and_stops_at_the_limit():
    rb = RigidBody(mass_kg=M)
    rb.set_gimbal_drive(1, -1)
    rb.advance(10.0)
    assert degrees(rb.gimbal_angles()[0]) == pytest.approx(2.0, abs=1e-12)
    assert degrees(rb.gimbal_angles()[1]) == pytest.approx(-2.0, abs=1e-12)
    rb.advance(40.0)                                  # would be 8 deg: stops at 6 deg (reached at t = 30 s)
    assert rb.gimbal_angles() == (radians(6.0), -radians(6.0))
    rb.set_gimbal_drive(-1, 0)
    rb.advance(45.0)
    assert degrees(rb.gimbal_angles()[0]) == pytest.approx(5.0, abs=1e-12)
    assert rb.gimbal_angles()[1] == -radians(6.0)


def test_plus_pitch_drive_makes_q_acceleration_decrease():
    # spec 9.3: channel 12 bit 10 (+pitch bell motion) -> d alpha_Q / dt = -T L delta_dot / I_yy
    thrust = 12000.0
    rb = RigidBody(mass_kg=M)
    rb.set_channel12(1 << 9)                           # bit 10
    assert rb.gimbal_drive() == (1, 0)
    rb.advance(1.0, thrust_n=thrust)
    jerk = thrust * engine_lever_m(M) * radians(0.2) / rb.inertia()[1][1]
    assert rb.offset_acceleration()[1] == pytest.approx(-jerk * 1.0, rel=1e-5)   # sin(0.2 deg) ~ 0.2 deg
    # omega_Q = integral of -jerk t dt = -jerk t^2 / 2 (to the sin-vs-angle 2e-6)
    assert rb.rates()[1] == pytest.approx(-0.5 * jerk, rel=1e-5)
    rb.set_channel12(1 << 11)                          # bit 12: +roll
    assert rb.gimbal_drive() == (0, 1)
    rb.set_channel12((1 << 8) | (1 << 10))             # bits 9, 11: -pitch, -roll
    assert rb.gimbal_drive() == (-1, -1)
    with pytest.raises(ValueError):
        rb.set_channel12((1 << 8) | (1 << 9))


# ----------------------------------------------------------------- disturbance

def test_constant_and_sinusoidal_disturbance():
    # one axis at a time (principal axes, so no gyroscopic coupling):
    # omega_R = c t / I_zz;  omega_P = A T / (2 pi I_xx) (1 - cos(2 pi t / T))
    rb = RigidBody(mass_kg=M)
    rb.set_disturbance(constant_nm=(0.0, 0.0, 50.0))
    rb.advance(3.0)
    i = rb.inertia()
    assert close(rb.rates(), (0.0, 0.0, 50.0 * 3.0 / i[2][2]), 1e-15)
    wp = 30.0 * 7.0 / (2 * pi * i[0][0]) * (1 - cos(2 * pi * 3.0 / 7.0))
    for step, tol in ((0.01, 1e-10), (0.1, 1e-7)):          # RK4 on the sinusoid: measured 2.3e-12, 2.3e-8
        rb = RigidBody(mass_kg=M, params={"MAX_STEP": step})
        rb.set_disturbance(amplitude_nm=(30.0, 0.0, 0.0), period_s=(7.0, 0.0, 0.0))
        rb.advance(3.0)
        assert rb.rates()[0] == pytest.approx(wp, rel=tol)
        assert rb.rates()[1:] == (0.0, 0.0)
    with pytest.raises(ValueError):
        rb.set_disturbance(amplitude_nm=(1.0, 0.0, 0.0))


# ----------------------------------------------------------------- CDUs, accuracy, determinism

@pytest.mark.parametrize("axis", [0, 1, 2])
def test_body_rotation_maps_to_its_gimbal_at_zero_angles(axis):
    # body X -> OGA (CDUX), body Y -> IGA (CDUY), body Z -> MGA (CDUZ), positive right-handed
    w = [0.0, 0.0, 0.0]
    w[axis] = 0.1
    rb = RigidBody(mass_kg=M, rates_rps=tuple(w), params={"INERTIA_SCALE": [1.0, 1.0, 1.0]})
    rb.advance(1.0)
    g = rb.imu_gimbal_angles()
    assert g[axis] == pytest.approx(0.1, rel=1e-9)
    assert all(abs(g[k]) < 1e-12 for k in range(3) if k != axis)
    lsb = radians(0.010986328125)
    c = rb.cdu_angles()
    assert c[axis] == round(0.1 / lsb) * lsb
    assert rb.cdu_counts()[axis] == round(0.1 / lsb)


def test_cdu_differences_through_the_dap_m_matrix_give_the_body_rates():
    # BACKP (spec 5.2) with GPMATRIX: P = dX + sin MG dY, Q = cos MG cos OG dY + sin OG dZ,
    # R = -cos MG sin OG dY + cos OG dZ (per unit time): the plant's gimbal order must satisfy it
    w = (0.01, 0.02, -0.015)
    rb = RigidBody(mass_kg=M, cdu_rad=(0.3, -0.4, 0.2), rates_rps=w)
    g0 = rb.imu_gimbal_angles()
    dt = 0.01
    rb.advance(dt)
    g1 = rb.imu_gimbal_angles()
    o, m = 0.5 * (g0[0] + g1[0]), 0.5 * (g0[2] + g1[2])
    dx, dy, dz = ((b - a) / dt for a, b in zip(g0, g1))
    meas = (dx + sin(m) * dy, cos(m) * cos(o) * dy + sin(o) * dz, -cos(m) * sin(o) * dy + cos(o) * dz)
    mean = tuple(0.5 * (a + b) for a, b in zip(w, rb.rates()))     # the rates drift 3e-7 rad/s (gyroscopic)
    assert close(meas, mean, 1e-9)


def test_thrust_direction_follows_the_gimbal_and_attitude():
    g = radians(3.0)
    rb = RigidBody(mass_kg=M, gimbal_rad=(g, 0.0))
    assert close(rb.thrust_direction_body(), (cos(g), 0.0, -sin(g)), 1e-15)     # +pitch bell: thrust to -Z
    rb = RigidBody(mass_kg=M, gimbal_rad=(0.0, g), cdu_rad=(0.0, 0.5, 0.0))
    d = rb.thrust_direction_sm()
    x, y, z = sm_to_nb((0.0, 0.5, 0.0))
    expect = tuple(cos(g) * x[k] + sin(g) * y[k] for k in range(3))           # +roll bell: thrust to +Y
    assert close(d, expect, 1e-15)


def test_initial_attitude_and_quaternion_round_trip():
    cdu = (0.4, -1.1, 0.6)
    rb = RigidBody(cdu_rad=cdu)
    assert close(rb.imu_gimbal_angles(), cdu, 1e-14)
    c = sm_to_nb(cdu)
    assert all(close(r1, r2, 1e-15) for r1, r2 in zip(dcm_from_quaternion(quaternion_from_dcm(c)), c))


def _scripted(step):
    rb = RigidBody(params={"MAX_STEP": step, "PRODUCTS_OF_INERTIA": [300.0, -200.0, 150.0]}, mass_kg=7400.0,
                   cdu_rad=(0.3, -0.2, 0.1), rates_rps=(0.02, -0.03, 0.05))
    rb.set_disturbance(constant_nm=(10.0, -20.0, 5.0), amplitude_nm=(50.0, 80.0, 0.0), period_s=(7.0, 11.0, 0.0))
    t = 0.0
    for k in range(200):
        jets = [{5, 14}, {1, 10}, {4, 12}, set(), {2, 9, 3, 11}][k % 5]
        rb.set_jets(jets, {j: t + 0.01375 + 0.01 * (k % 7) for j in jets})
        rb.set_gimbal_drive([1, 0, -1][k % 3], [0, -1, 1][k % 3])
        t = (k + 1) * 0.1
        rb.advance(t, thrust_n=12000.0, mass_kg=7400.0 - 0.5 * t)
    return rb


def test_accuracy_against_a_fine_step():
    # 20 s of jets (T6-style off times), gimbal drives, products of inertia and a disturbance, advanced in
    # 0.1-s calls as the LM plant does; measured: 0.01 s 1.2e-13 / 3.5e-15, 0.1 s (default) 2.9e-10 / 1.5e-11
    ref = _scripted(0.0005)
    a = _scripted(0.01)
    assert close(a.attitude(), ref.attitude(), 1e-12)
    assert close(a.rates(), ref.rates(), 1e-13)
    b = _scripted(RigidBody().p["MAX_STEP"])
    assert RigidBody().p["MAX_STEP"] == 0.1
    assert close(b.attitude(), ref.attitude(), 1e-9)
    assert close(b.rates(), ref.rates(), 5e-11)


def test_one_rk4_step_per_piece_at_the_default_step():
    # constant torque c about the principal axis Z from a rate w0: w = w0 + (c / I) t and, from zero gimbal
    # angles, the middle gimbal MGA = w0 t + c t^2 / (2 I) (a rotation about body Z is the middle gimbal there)
    rb = RigidBody(mass_kg=M, rates_rps=(0.0, 0.0, 0.01))
    rb.set_disturbance(constant_nm=(0.0, 0.0, 40.0))
    izz = rb.inertia()[2][2]
    for k in range(1, 21):                                 # 2 s in 0.1-s calls: one RK4 step each
        rb.advance(0.1 * k)
    t = rb.t
    assert rb.rates() == pytest.approx((0.0, 0.0, 0.01 + 40.0 / izz * t), abs=1e-16)
    assert rb.imu_gimbal_angles()[2] == pytest.approx(0.01 * t + 40.0 / (2 * izz) * t * t, abs=1e-13)
    # no torque: a principal-axis spin keeps its rate exactly and turns by w t
    rb = RigidBody(mass_kg=M, rates_rps=(0.02, 0.0, 0.0))
    for k in range(1, 51):
        rb.advance(0.1 * k)
    assert rb.rates() == (0.02, 0.0, 0.0)
    assert rb.imu_gimbal_angles()[0] == pytest.approx(0.02 * rb.t, abs=1e-13)
    # a jet pulse inside one 0.1-s call: two pieces (the off time splits the step), the rate change is the
    # pulse's angular impulse 2 F a x 13.75 ms / I_xx, and the angle after it grows at the new rate
    rb = RigidBody(mass_kg=M)
    rb.set_jets({4, 12}, until_s={4: 0.01375, 12: 0.01375})
    rb.advance(0.1)
    alpha = 2 * FA / rb.inertia()[0][0]
    assert rb.rates()[0] == pytest.approx(alpha * 0.01375, rel=1e-13)
    theta = 0.5 * alpha * 0.01375 ** 2 + alpha * 0.01375 * (0.1 - 0.01375)
    assert rb.imu_gimbal_angles()[0] == pytest.approx(theta, rel=1e-12)


def test_deterministic():
    a, b = _scripted(0.01), _scripted(0.01)
    assert a.state() == b.state()
    assert a.cdu_angles() == b.cdu_angles()


def test_dap_sign_conventions_close_the_loop():
    # A crude 10-Hz phase-plane autopilot written only in the DAP's conventions (CDU readings, +TJ = positive
    # rotation, +U pair = jets 5, 14 for +Q +R, +V = 1, 10 for -Q +R, +P = 4, 12, trim gimbal drive = -sgn(AOS))
    # must null a 3-deg error against a disturbance torque and a thrust offset; any sign slip diverges.
    rb = RigidBody(params={"GIMBAL_CG_ANGLES": [0.5, -0.4]}, mass_kg=M, cdu_rad=(radians(3.0), radians(-3.0),
                                                                                radians(2.0)))
    rb.set_disturbance(constant_nm=(40.0, -30.0, 25.0))
    thrust = 11500.0
    db = radians(0.3)
    old = rb.cdu_angles()
    t = 0.0
    for k in range(600):
        c = rb.cdu_angles()
        o, m = c[0], c[2]
        e = (c[0] + sin(m) * c[1], cos(m) * cos(o) * c[1] + sin(o) * c[2], -cos(m) * sin(o) * c[1] + cos(o) * c[2])
        d = [b - a for a, b in zip(old, c)]
        w = (10 * (d[0] + sin(m) * d[1]), 10 * (cos(m) * cos(o) * d[1] + sin(o) * d[2]),
             10 * (-cos(m) * sin(o) * d[1] + cos(o) * d[2]))
        old = c
        s = [0 if abs(e[i] + 2.0 * w[i]) <= db else (-1 if e[i] + 2.0 * w[i] > 0 else 1) for i in range(3)]
        jets = set()
        if s[0]:
            jets |= {4, 12} if s[0] > 0 else {3, 11}
        u, v = s[1] + s[2], s[2] - s[1]
        if u:
            jets |= {5, 14} if u > 0 else {6, 13}
        if v:
            jets |= {1, 10} if v > 0 else {2, 9}
        rb.set_jets(jets, {j: t + 0.04 for j in jets})
        aos = rb.offset_acceleration(thrust)
        rb.set_gimbal_drive(*[0 if abs(a) < 1e-4 else (1 if a > 0 else -1) for a in aos[1:]])
        t = (k + 1) * 0.1
        rb.advance(t, thrust_n=thrust)
    g = rb.imu_gimbal_angles()
    assert all(abs(a) < radians(1.0) for a in g)
    assert all(abs(x) < radians(0.5) for x in rb.rates())
    # the gimbal has trimmed the offset: the thrust points near the centre of mass
    assert abs(degrees(rb.gimbal_angles()[0]) - 0.5) < 0.1 and abs(degrees(rb.gimbal_angles()[1]) + 0.4) < 0.1


@settings(max_examples=60, deadline=None)
@given(q=st.tuples(*[st.floats(-1.0, 1.0)] * 4).filter(lambda q: sum(x * x for x in q) > 1e-3))
def test_gimbal_angles_are_exactly_nb_to_cdu_of_the_dcm(q):
    # imu_gimbal_angles writes nb_to_cdu and wrap_pi out: the same floats, bit for bit
    from guidance.vec import nb_to_cdu, wrap_pi
    n = sqrt(sum(x * x for x in q))
    rb = RigidBody(mass_kg=M)
    rb._q = tuple(x / n for x in q)
    assert rb.imu_gimbal_angles() == tuple(wrap_pi(a) for a in nb_to_cdu(*rb.dcm()))
