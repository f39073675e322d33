"""`tloss study memo143` on the machine (tloss/memo143.py): the shape of its answer and Memo 143's finding
that the automatic P66 loop is damped at hover and grows with the thrust held high."""
from __future__ import annotations

import json

import pytest

from tloss import memo143
from tloss.cli import main


def test_oscillation_of_a_known_signal():
    """A sine of period 12 s growing 20 % per cycle: the method gives both back."""
    import math
    t = [0.1 * i for i in range(1000)]
    v = [math.exp(math.log(1.2) * x / 12.0) * math.sin(2 * math.pi * x / 12.0) for x in t]
    o = memo143.oscillation_of(t, v)
    assert o["period_s"] == pytest.approx(12.0, rel=0.03)
    assert o["growth_per_cycle"] == pytest.approx(0.2, abs=0.03)


@pytest.fixture(scope="module")
def cases():
    return {c: memo143.run_case(c) for c in memo143.CASES}


@pytest.mark.slow
def test_damped_at_hover_growing_at_high_thrust(cases):
    h, s, x = cases["hover"], cases["soft-stop"], cases["max-thrust"]
    assert h["k"] == pytest.approx(1.0) and 3.5 < s["k"] < x["k"] < 4.2
    assert h["growth_pct_per_cycle"] < 0
    assert s["growth_pct_per_cycle"] > 0 and x["growth_pct_per_cycle"] > s["growth_pct_per_cycle"]
    for c in (s, x):
        assert 6.0 < c["period_s"] < 20.0


@pytest.mark.slow
def test_cli_json_and_bad_plot_name(capsys, tmp_path):
    assert main(["study", "memo143", "--plot", str(tmp_path / "x.bmp")]) == 2
    assert main(["study", "memo143", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [c["case"] for c in out["cases"]] == ["hover", "soft-stop", "max-thrust"]
    assert set(out["cases"][0]) == {"case", "thrust_n", "k", "period_s", "growth_pct_per_cycle"}
