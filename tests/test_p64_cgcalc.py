"""CGCALC erection window and the double indexing mistake (M194 source 4), per revision."""
import numpy as np

from guidance.p64 import core
from guidance.p64.erasable import P64Erasable, P64Options
from guidance.p64.fixedpoint import word_to_octal
from guidance.p64.program import load_program


def _state(rev="LUMINARY178", config="B", wchphase=2, wchphold=1, tgo=11.0):
    st = P64Erasable(prog=load_program(rev), opts=P64Options(config=config))
    core.apply_config(st)
    st.wchphase, st.wchphold, st.ttf = wchphase, wchphold, -tgo
    st.land = np.array([1738090.0, 0.0, 0.0])
    st.angterm = np.array([-1.2, 0.5, 2.0])
    return st, np.array([1738090.0 + 32.0, 1.0, -15.0])


def test_japfg_star_words_and_misread_gain():
    p = load_program("LUMINARY178")
    a = p.addr("JAPFG*")
    assert (word_to_octal(p.word(a)), word_to_octal(p.word(a + 1))) == ("00730", "07700")
    hand = 0o7700 / 2 ** 14 + 0o37777 / 2 ** 28          # (JAPFG* low, GAINBRAK high)
    assert abs(hand - 0.2461548) < 1e-7
    assert abs(p.dp(p.addr("GAINBRAK") - 1) - hand) < 1e-12


def test_final_p64_pass_B_erects_with_246155():
    st, r = _state()
    assert core.CGCALC(st, r)
    assert round(st.last_gain, 6) == 0.246155


def test_final_p64_pass_A_gain_near_unity():
    st, r = _state(config="A")
    st.prog.poke(st.prog.addr("JAPFG*") + 1, 0o37777)
    assert core.CGCALC(st, r) and st.last_gain > 0.9999999


def test_config_C_no_erection_final_and_penultimate():
    st, r = _state(config="C")
    assert not core.CGCALC(st, r)                     # A = -1 + TTF/8 < 0
    st, r = _state(config="C", wchphase=1, tgo=13.0)  # penultimate: tgo < TCGFAPPR = 14 s
    assert not core.CGCALC(st, r)
    st, r = _state(config="B", wchphase=1, tgo=13.0)
    assert core.CGCALC(st, r) and st.last_gain == 0.0
    # C leaves P63 erecting (window -0.08 s < tgo < 900 s)
    st, r = _state(config="C", wchphase=0, wchphold=0, tgo=100.0)
    assert core.CGCALC(st, r) and st.last_gain > 0.999


def test_fixed_index_and_lm131r1():
    st, r = _state()
    st.prog.cgcalc_index = "WCHPHOLD"
    assert core.CGCALC(st, r) and st.last_gain == 0.0
    st, r = _state("LM131R1")                          # (GAINBRAK low 37777, TCGFBRAK): both > 0
    assert not core.CGCALC(st, r)


def test_final_p63_pass_uses_appr_set_in_l178():
    st, r = _state(wchphase=1, wchphold=0, tgo=61.0)
    assert core.CGCALC(st, r) and st.last_gain == 0.0  # P64 rules one pass early


def test_l210_window_is_tgo_greater_than_tcgi():
    st, r = _state("LUMINARY210", wchphase=1, wchphold=1, tgo=100.0)
    assert not core.CGCALC(st, r)                      # NASSP TCGIAPPR 200 s: never in P64
    st, r = _state("LUMINARY210", wchphase=1, wchphold=1, tgo=210.0)
    assert core.CGCALC(st, r) and st.last_gain == 0.0
    st, r = _state("LUMINARY210", wchphase=2, wchphold=1, tgo=210.0)
    assert core.CGCALC(st, r) and st.last_gain == 0.0  # WCHPHOLD: no misindexing


def test_erection_geometry_gain_zero_is_los_plane():
    st, r = _state(wchphase=1, tgo=40.0)
    core.CGCALC(st, r)
    los = st.land - r
    assert abs(np.dot(st.cg[1], los)) < 1e-9          # YG normal to the vertical plane of the LOS
    assert abs(np.dot(st.cg[1], st.cg[0])) < 1e-12 and st.cg[2][2] > 0.99
