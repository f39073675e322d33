"""Jet selection, minimum impulses, the JTLST list and T6RUPT timing, hand-worked from the listing tables
(P-AXIS TYPEP/JETSALL p.1432, Q,R ALLJETS/TYPEPOLY p.1450, JTLST p.1448, T6JOB p.1396)."""
from guidance.dap import PassInputs, dap_pass, fresh_start, one_over_accs, set_deadband, t6rupt
from guidance.dap.jets import jets_of
from guidance.dap.rcs import dorotat, pjetslec
from guidance.dap.state import POSMAX, DapState
from guidance.dap.t6 import P_INDEX, U_INDEX, V_INDEX, jtlst, pending_events


def test_short_p_firing_is_raised_to_14_ms_and_turned_off_by_t6():
    s = DapState()
    s.tj[0] = -12                                   # a Zone-3 pulse, 7.5 ms
    segs, alarms, on = pjetslec(s, 4)               # AORBSYST clear: couple NUMBERT 4
    assert segs == ["P_SHORT_FIRING", "P_MIN_IMPULSE"] and on and not alarms
    assert s.tj[0] == -22 and s.t6.time6 == 22 and s.t6.index[0] == P_INDEX
    assert jets_of(0, s.channel6) == (3, 11)        # -P, NUMBERT 4: TYPEP 00132 & JETSALL 00252 = 00012
    assert s.no_jets[0] == 2 and not s.paxis_run and s.aorbsyst   # skip P next pass; ALTSYST
    r = t6rupt(s)
    assert r.segments == ("T6RUPT_P",) and r.channel6 == 0 and r.next_counts is None
    assert s.t6.time6 == POSMAX


def test_p_alternates_couples_and_long_firings_need_no_t6():
    s = DapState(aorbsyst=True)
    s.tj[0] = 400                                   # FULLTIME
    segs, _, on = pjetslec(s, 5)
    assert segs == ["P_LONG_FIRING"] and not on and s.t6.time6 == POSMAX
    assert jets_of(0, s.channel6) == (7, 15)        # +P, NUMBERT 5: TYPEP 00245 & 00125 = 00005
    assert s.paxis_run                              # no skip after a long firing


def test_p_failed_jet_falls_back_to_the_next_policy():
    s = DapState()
    s.ch6mask = 0o010                               # channel 6 bit 4: jet 11 failed
    s.tj[0] = -300
    pjetslec(s, 4)                                  # -P: 3,11 (00012), 8,11 (00050), 11,16 (00210) all
    assert jets_of(0, s.channel6) == (3, 16)        # use bit 4; NUMBERT 1: 00226 & 00252 = 00202 (listing order)


def test_uv_minimum_impulse_is_one_jet_chosen_by_loscalar():
    for loscalar, jet in ((0, 5), (1, 14)):          # +U = 5, 14: -X member (00125) or +X member (00252)
        s = DapState()
        s.tj[1] = 12
        segs, _, on = dorotat(s, 1, 4, loscalar)
        assert segs == ["UV_SHORT_FIRING", "UV_MIN_IMPULSE"] and on
        assert jets_of(s.channel5, 0) == (jet,) and s.tj[1] == 22 and s.no_jets[1] == 1
        assert s.skip == [0, 4] and s.t6.index[0] == U_INDEX


def test_uv_long_and_short_pairs_and_the_other_axis_bits():
    s = DapState()
    s.tj[2] = -400                                  # -V long: jets 2, 9
    dorotat(s, 2, 4, 0)
    assert jets_of(s.channel5, 0) == (2, 9) and s.t6.time6 == POSMAX and s.no_jets[2] == 2
    s.tj[1] = 100                                   # +U short: jets 5, 14, V bits kept
    dorotat(s, 1, 4, 0)
    assert jets_of(s.channel5, 0) == (2, 5, 9, 14) and s.t6.time6 == 100
    r = t6rupt(s)                                   # U off, V stays
    assert jets_of(r.channel5, 0) == (2, 9) and r.segments == ("T6RUPT_U",)


def test_uv_failed_jet_leaves_one_jet():
    s = DapState(ch5mask=0o004)                     # jet 5 (channel 5 bit 3) failed
    s.tj[1] = 300
    dorotat(s, 1, 4, 0)                             # +U ALL fails; NUMBERT 3 (B 00231) & 00204 = 00200
    assert jets_of(s.channel5, 0) == (14,) and s.no_jets[1] == 1


def test_jtlst_orders_three_events_and_t6rupt_walks_them():
    s = DapState()
    assert jtlst(s.t6, 100, P_INDEX)                # first: TIME6 = 100
    assert jtlst(s.t6, 50, U_INDEX)                 # earlier: becomes first, P second (delta 50)
    assert not jtlst(s.t6, 200, V_INDEX)            # latest: third (delta 100)
    assert (s.t6.time6, s.t6.t6next, s.t6.t6furtha) == (50, 50, 100)
    assert pending_events(s.t6) == [(50, U_INDEX), (100, P_INDEX), (200, V_INDEX)]
    s.channel5, s.channel6 = 0o377, 0o377
    r1 = t6rupt(s)
    assert r1.index == U_INDEX and r1.next_counts == 50 and r1.segments == ("T6RUPT_REARM_U",)
    r2 = t6rupt(s)
    assert r2.index == P_INDEX and r2.next_counts == 100 and r2.channel6 == 0
    assert s.t6.t6next == POSMAX                    # an empty slot is normalised
    r3 = t6rupt(s)
    assert r3.index == V_INDEX and r3.next_counts is None and r3.channel5 == 0 and r3.segments == ("T6RUPT_V",)


def test_jtlst_middle_insertion():
    s = DapState()
    jtlst(s.t6, 40, P_INDEX)
    jtlst(s.t6, 200, V_INDEX)
    jtlst(s.t6, 120, U_INDEX)                       # between: delta 80 after P, V's delta becomes 80
    assert pending_events(s.t6) == [(40, P_INDEX), (120, U_INDEX), (200, V_INDEX)]


def test_pass_reports_the_t6_program_for_the_plant():
    s = fresh_start()
    s.driftbit = False
    set_deadband(s, "P64")                          # 0.3 deg, GTS locked out: FLAT = 0
    one_over_accs(s, 7400.0, 11000.0, useqrjts=True)
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))          # DAPIDLER -> STARTDAP
    s.cdud = [0, 0, 60]                             # 0.66 deg R error: U and V fire short, P quiet
    r = dap_pass(s, PassInputs(cdu=(0, 0, 0)))
    assert r.kind == "PAXIS" and r.jets.time6 is not None
    assert r.jets.turnon_segment is not None and r.segments[r.jets.turnon_segment] == "UV_SHORT_FIRING"
    assert [e[0] for e in r.jets.events] == sorted(e[0] for e in r.jets.events)
    assert r.jets.events[-1][1:] == (0, 0)          # after the last T6RUPT all jets are off
    assert all(22 <= e[0] <= 240 for e in r.jets.events)
    # the writes: P (jets off), then V, then U, each at its own segment, the last one the final words
    idx = [w[0] for w in r.jets.writes]
    assert [r.segments[i] for i in idx] == ["P_JETSOFF", "UV_SHORT_FIRING", "UV_SHORT_FIRING"]
    assert r.jets.writes[-1][1:] == (r.jets.channel5, r.jets.channel6)
    assert jets_of(r.jets.writes[1][1], 0) == (1, 10)          # +V first (V before U), then +U added
    assert jets_of(r.jets.channel5, 0) == (1, 5, 10, 14)       # +R error correction: +U and +V


def test_dap_jet_numbering_matches_the_plant():
    """dap.toml's channel-bit -> jet tables and the plant's jet table (guidance/plant) agree jet by jet, and
    the rotation pairs push the way RATELOOP assumes (+U: +Q +R, +V: -Q +R, +P: +P)."""
    from guidance.dap.jets import ALLJETS, CHANNEL5_JETS, CHANNEL6_JETS, JETSALL, channel_words_of
    from guidance.plant.jets import jet_table, net_force_torque
    table = jet_table()
    for jet in table.values():
        bits = CHANNEL5_JETS if jet.channel == 5 else CHANNEL6_JETS
        assert bits[jet.bit - 1] == jet.number
    signs = {}
    for name, ch5, ch6 in (("-U", ALLJETS[0], 0), ("-V", ALLJETS[1], 0), ("+U", ALLJETS[2], 0),
                           ("+V", ALLJETS[3], 0), ("-P", 0, JETSALL[0] & 0o132), ("+P", 0, JETSALL[1] & 0o132)):
        on = jets_of(ch5, ch6)
        assert channel_words_of(on) == (ch5, ch6)
        _, torque = net_force_torque(frozenset(on), table)
        signs[name] = tuple((t > 1e-6) - (t < -1e-6) for t in torque)
    assert signs == {"+U": (0, 1, 1), "-U": (0, -1, -1), "+V": (0, -1, 1), "-V": (0, 1, -1),
                     "+P": (1, 0, 0), "-P": (-1, 0, 0)}


def test_skip_logic_and_a_pending_t6rupt_at_the_next_pass():
    """A short firing skips its axis on the next pass (SKIPPAXS / SKIPU,V = 0); a T6RUPT still pending at
    that pass keeps its place in the list (TIME6 as it reads then), so JTLST puts new events around it."""
    s = fresh_start()
    s.driftbit = False
    set_deadband(s, "P64")
    one_over_accs(s, 7400.0, 11000.0, useqrjts=True)
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))
    s.cdud = [30, 0, 60]                            # P and R errors: P, U and V short firings
    r1 = dap_pass(s, PassInputs(cdu=(0, 0, 0)))
    assert r1.segments.count("UV_SHORT_FIRING") == 2 and "P_SHORT_FIRING" in r1.segments
    assert not s.paxis_run and s.skip == [0, 0]
    r2 = dap_pass(s, PassInputs(cdu=(0, 0, 0), time6=5))   # the first turn-off 6 counts away
    assert "SKIPPAXS" in r2.segments and r2.segments.count("UV_SKIPPED") == 2
    assert s.paxis_run and s.skip == [4, 4] and s.t6.time6 == 5
