"""RCS jet table (guidance/plant/jets.py): numbering and channel bits exactly as dap.md 8.1, and the forces and
moments each jet's lever arm gives (hand-derived from r x F with F = 100 lbf, arms 5.5 ft, quad height h)."""
import pytest

from guidance.plant.jets import channels_from_jets, jet_table, jets_from_channels, net_force_torque

F = 444.822            # N, 100 lbf (rigidbody.toml RCS_THRUST)
A = 1.6764             # m, 5.5 ft (RCS_ARM_Y = RCS_ARM_Z)
H = 1.4                # m, RCS_QUAD_HEIGHT
FA = F * A             # one jet's moment about its axis, 745.7 N m = 550 ft-lbf

# dap.md 8.1, copied by hand: channel bit 1..8 -> jet
CH5 = {1: 1, 2: 2, 3: 5, 4: 6, 5: 9, 6: 10, 7: 13, 8: 14}
CH6 = {1: 7, 2: 3, 3: 15, 4: 11, 5: 12, 6: 8, 7: 4, 8: 16}


def close(a, b, tol=1e-9):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def test_channel_bits_are_spec_8_1():
    t = jet_table()
    for bit, jet in CH5.items():
        assert (t[jet].channel, t[jet].bit) == (5, bit)
        assert jets_from_channels(1 << (bit - 1), 0) == {jet}
    for bit, jet in CH6.items():
        assert (t[jet].channel, t[jet].bit) == (6, bit)
        assert jets_from_channels(0, 1 << (bit - 1)) == {jet}


def test_spec_octal_words_decode_to_the_rotation_pairs():
    # ALLJETS (spec 8.1): -U = 110, -V = 022, +U = 204, +V = 041 (octal, channel 5)
    assert jets_from_channels(0o110, 0) == {6, 13}
    assert jets_from_channels(0o022, 0) == {2, 9}
    assert jets_from_channels(0o204, 0) == {5, 14}
    assert jets_from_channels(0o041, 0) == {1, 10}
    # TYPEP (channel 6): 00132 -> +P 4, 12 / -P 3, 11;  00245 -> 7, 15 / 8, 16
    assert jets_from_channels(0, 0o132) == {3, 4, 11, 12}
    assert jets_from_channels(0, 0o245) == {7, 8, 15, 16}
    assert jets_from_channels(0o177777, 0o177777) == set(range(1, 17))   # bits above 8 ignored


def test_channels_round_trip():
    for jets in ({5, 14}, {1, 10, 4, 12}, set(range(1, 17)), set()):
        assert jets_from_channels(*channels_from_jets(jets)) == jets


@pytest.mark.parametrize("pair, torque", [
    ((5, 14), (0.0, 2 * FA, 2 * FA)),     # +U: +Q, +R (RATELOOP)
    ((6, 13), (0.0, -2 * FA, -2 * FA)),   # -U
    ((1, 10), (0.0, -2 * FA, 2 * FA)),    # +V: -Q, +R
    ((2, 9), (0.0, 2 * FA, -2 * FA)),     # -V
    ((4, 12), (2 * FA, 0.0, 0.0)),        # +P couples
    ((7, 15), (2 * FA, 0.0, 0.0)),
    ((3, 11), (-2 * FA, 0.0, 0.0)),       # -P couples
    ((8, 16), (-2 * FA, 0.0, 0.0)),
])
def test_rotation_pairs_are_pure_couples(pair, torque):
    force, tau = net_force_torque(pair)
    assert close(force, (0.0, 0.0, 0.0))
    assert close(tau, torque, 1e-6)


def test_translation_sets():
    force, tau = net_force_torque({1, 5, 9, 13})      # -X set: the four up-firing jets
    assert close(force, (-4 * F, 0.0, 0.0)) and close(tau, (0.0, 0.0, 0.0))
    force, tau = net_force_torque({2, 6, 10, 14})     # +X set (ullage)
    assert close(force, (4 * F, 0.0, 0.0)) and close(tau, (0.0, 0.0, 0.0))


def test_systems_a_and_b_sets():
    t = jet_table()
    assert {n for n in (2, 5, 10, 13)} == {n for n, j in t.items() if j.name.startswith("A") and j.channel == 5}
    assert {n for n in (1, 6, 9, 14)} == {n for n, j in t.items() if j.name.startswith("B") and j.channel == 5}


def test_single_x_jet_lever_arm():
    # jet 1 = B4U at quad 4 (h, +a, +a), thrust -X: tau = r x F = (0, -aF, +aF)
    j = jet_table()[1]
    assert j.name == "B4U" and close(j.position_m, (H, A, A))
    assert close(j.force_n, (-F, 0.0, 0.0))
    assert close(j.torque_nm, (0.0, -FA, FA), 1e-6)


def test_single_horizontal_jet_lever_arm():
    # jet 4 = A4R at quad 4 (h, +a, +a), thrust -Y: tau = (a F, 0, -h F): +P plus an R moment from the height
    j = jet_table()[4]
    assert j.name == "A4R"
    assert close(j.force_n, (0.0, -F, 0.0))
    assert close(j.torque_nm, (FA, 0.0, -H * F), 1e-6)
    # jet 7 = B3A at quad 3 (h, +a, -a), thrust +Z: tau = (a F, -h F, 0)
    j = jet_table()[7]
    assert close(j.torque_nm, (FA, -H * F, 0.0), 1e-6)


def test_bad_table_rejected():
    with pytest.raises(ValueError):
        jet_table({"RCS_JETS": {"number": [1], "name": ["x"], "quad": [1], "channel": [5], "bit": [1],
                                "direction": [[1, 0, 0]]}})
