"""The DAP flying the rigid-body plant (guidance/plant/rigidbody.py, built independently from the same jet
numbering and sign conventions): any sign slip in jets, U,V transform, estimator or trim gimbal makes these
diverge.  One pass every 100 ms, T6RUPTs at their TIME6 counts, 1/ACCS every 2 s (SERVICER's), a DPS thrust
whose line misses the centre of mass by (0.3, -0.2) deg of trim-gimbal angle."""
from math import degrees, radians

from guidance.dap import PassInputs, dap_pass, fresh_start, one_over_accs, p42ign, set_deadband, t6rupt
from guidance.plant.rigidbody import RigidBody

T6_S = 0.000625
MASS, THRUST = 7400.0, 11000.0
CG_DEG = (0.3, -0.2)


def fly(useqrjts: bool, seconds: float = 40.0, rates=(0.0, 0.0, 0.0)):
    plant = RigidBody(params={"GIMBAL_CG_ANGLES": list(CG_DEG)}, mass_kg=MASS, rates_rps=rates)
    plant.advance(0.0, thrust_n=THRUST)
    s = fresh_start()
    p42ign(s)
    set_deadband(s, "P64")
    s.xovinhib = True
    one_over_accs(s, MASS, THRUST, useqrjts=useqrjts)
    t, n, t6_due = 0.0, 0, None
    log = []
    while t < seconds - 1e-9:
        n += 1
        t = n * 0.1
        while t6_due is not None and t6_due <= t:            # T6RUPTs before this pass
            plant.advance(t6_due)
            r6 = t6rupt(s)
            plant.set_channels(r6.channel5, r6.channel6)
            t6_due = None if r6.next_counts is None else t6_due + (r6.next_counts + 1) * T6_S
        plant.advance(t)
        if n % 20 == 0:                                      # SERVICER's 1/ACCS
            plant.set_channel12(one_over_accs(s, MASS, THRUST, useqrjts=useqrjts).channel12)
        time6 = None if t6_due is None else max(0, round((t6_due - t) / T6_S) - 1)
        r = dap_pass(s, PassInputs(cdu=tuple(c % 32768 for c in plant.cdu_counts()), time6=time6))
        plant.set_channels(r.jets.channel5, r.jets.channel6)
        plant.set_channel12(r.gimbal.channel12)
        if r.jets.turnon_segment is not None:
            t6_due = t + (r.jets.time6 + 1) * T6_S
        log.append((t, tuple(degrees(e) for e in s.errors), tuple(s.aos), plant.offset_acceleration()[1:],
                    tuple(degrees(g) for g in plant.gimbal_angles()), r.gts))
    return log


def test_trim_gimbal_nulls_the_offset_and_holds_the_attitude():
    log = fly(useqrjts=False)
    assert not any(row[5] for row in log[:19])              # ALLOWGTS stays 0 until the first 1/ACCS that
    assert [row[5] for row in log[30:36]] in ([True, False] * 3, [False, True] * 3)   # finds the DAP on
    bound = 0.3 + 0.8 + 0.1                                  # DB + FLAT (coast deadband with GTS) + margin
    assert max(max(abs(e) for e in row[1]) for row in log if row[0] > 5.0) < bound
    late = [row for row in log if row[0] > 30.0]
    assert max(max(abs(e) for e in row[1][1:]) for row in late) < 0.1       # Q, R errors nulled
    for row in late:                                         # gimbal trimmed onto the centre of mass
        assert abs(row[4][0] - CG_DEG[0]) < 0.1 and abs(row[4][1] - CG_DEG[1]) < 0.1


def test_rcs_alone_estimates_the_offset_acceleration():
    log = fly(useqrjts=True)
    assert not any(row[5] for row in log)
    t, errors, aos, truth, gimbal, _ = log[-1]
    assert gimbal == (0.0, 0.0)                              # gimbal locked out: the offset stays
    assert abs(truth[0]) > 0.004 and abs(truth[1]) > 0.002
    for est, true in zip(aos, truth):                        # AOSQ, AOSR within 10 % of the plant's truth
        assert abs(est - true) < 0.1 * abs(true)
    assert max(max(abs(e) for e in row[1]) for row in log if row[0] > 5.0) < 2 * 0.3


def test_initial_rates_are_damped():
    log = fly(useqrjts=False, rates=(radians(1.0), radians(-0.6), radians(0.8)))
    assert max(max(abs(e) for e in row[1]) for row in log if row[0] > 20.0) < 0.3 + 0.8 + 0.1
