"""Padload / constants data: every value carries a source, and the octal words decode to the values."""
import math

import pytest

from guidance.padload import load_pad, decode_octal, REVISIONS

# (name, SI scaling exponent of the stored fraction, factor scaled-unit -> SI) -- from the scalings in
# luminary_scheduling.md 6.1 / guidance_math.md 1.2, 2.4.
DECODE = {
    "TAUHZ": (11, 0.01),                 # SP 2^11 cs -> s
    "QHZ": (0, 1.0),
    "AHZLIM": (-4, 1e4),                 # SP 2^-4 m/cs^2 -> m/s^2
    "HLROFF": (24, 1.0),                 # DP 2^24 m
    "2LATE466": (28, 1.0),               # DP 2^28 cs (value kept in cs)
    "DELQFIX": (24, 1.0),
    "RODSCALE": (-7, 100.0),             # SP 2^-7 m/cs -> m/s
    "TAUROD": (9, 0.01),                 # DP 2^9 cs -> s
    "LAG/TAU": (0, 1.0),
    "MINFORCE": (12, 1e4),               # DP 10^4 N at 2^12
    "MAXFORCE": (12, 1e4),
    "LOWCRIT": (14, 1.0),                # SP integer pulses
    "HIGHCRIT": (14, 1.0),
    "TOOFEW": (14, 1.0),
}


@pytest.mark.parametrize("rev", REVISIONS)
def test_every_entry_has_a_source(rev):
    pad = load_pad(rev)
    for n in pad.names():
        assert pad.source(n), f"{rev}:{n} has no source"


@pytest.mark.parametrize("rev", REVISIONS)
def test_octal_words_decode_to_the_values(rev):
    pad = load_pad(rev)
    checked = 0
    for n, (exp, fac) in DECODE.items():
        if n not in pad or "octal" not in pad.entry(n):
            continue
        dec = decode_octal(pad.entry(n)["octal"], exp, fac)
        assert dec == pytest.approx(pad[n], rel=2e-5, abs=1e-9), n
        checked += 1
    assert checked >= 8 if rev != "LUMINARY131" else checked >= 6


def test_hand_decoded_apollo13_values():
    pad = load_pad("LM131R1")
    assert pad.TAUHZ == pytest.approx(5.0)           # 07640 = 4000/16384 * 2048 cs
    assert pad.QHZ == pytest.approx(0.4, abs=1e-4)   # 14632 = 6554/16384
    assert pad.AHZLIM == pytest.approx(15 * 0.038147, rel=1e-4)
    assert pad.LATE466_2 == 150
    assert pad.TOOFEW == 3
    assert pad.RODSCALE == pytest.approx(0.3048, abs=2e-4)   # 1 ft/s per click
    assert pad.LAG_TAU * pad.TAUROD == pytest.approx(0.62, abs=1e-3)
    assert pad.MINFORCE / 4.4482216 == pytest.approx(980.0, abs=0.5)
    assert pad.MAXFORCE / 4.4482216 == pytest.approx(6300.0, abs=0.5)
    assert pad.THROTLAG == 20


def test_revision_differences():
    a13, l131, early, l210 = (load_pad(r) for r in REVISIONS[:4])
    assert l210.THROTLAG == 8 and l210.LAG_TAU == pytest.approx(0.23333, abs=1e-5) and l210.DEIMUBOB
    assert not l131.HAS_P66HZ and not l131.HAS_LATENESS_TEST
    # EARLY-AUTO-P66 shares every LM131R1 value except the PCR 1013 lateness test it predates
    assert a13.HAS_LATENESS_TEST and not early.HAS_LATENESS_TEST
    for n in a13.names():
        if n != "HAS_LATENESS_TEST":
            assert early[n] == a13[n], n
