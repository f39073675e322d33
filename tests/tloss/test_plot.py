"""The regime plot (tloss/plot.py, issue 12): what it draws, as numbers (``plot_series``), and that it
writes its files.  Restart and other-alarm bars never coincide, levels without a P66 pass stay on the
plot (marked), the touchdown outcome is drawn, and with several seeds the spread is drawn too."""
from __future__ import annotations

import pytest

from tloss import plot, regime


def row(t, passes=10, om=0, n1466=0, other=0, restarts=0, outcome="soft", seed=0):
    return {"tloss_percent": t, "status": "ok", "replicate": seed, "p66.servicer_passes": passes,
            "p66.omissions": om, "alarm_01466_count": n1466, "alarm_count": n1466 + other,
            "alarms": " ".join(["01466"] * n1466 + ["31201"] * other), "restarts": restarts,
            "touchdown.outcome": outcome, "touchdown.vz_mps": None if outcome == "none" else -1.0,
            "touchdown.vh_mps": None if outcome == "none" else 0.1, "touchdown.tilt_deg": 1.0}


ROWS = [row(0), row(0, seed=1),
        row(10, om=2, seed=0), row(10, om=6, n1466=2, seed=1),          # seeds disagree: a spread
        row(20, om=10, n1466=3, other=2, restarts=2, outcome="hard"), row(20, om=10, other=2, restarts=2, seed=1,
                                                                          outcome="none"),
        row(30, passes=0, other=5, restarts=5), row(30, passes=0, other=5, restarts=5, seed=1)]  # no P66 pass


def test_series():
    ps = plot.plot_series(regime.regime(ROWS), ROWS)
    assert ps["x"] == [0.0, 10.0, 20.0, 30.0] and ps["step"] == 10.0
    assert ps["rate"] == [0.0, 40.0, 100.0, None]
    assert ps["rate_lo"][1] == 20.0 and ps["rate_hi"][1] == 60.0 and ps["several_seeds"]
    assert (10.0, 20.0) in ps["seeds"] and (10.0, 60.0) in ps["seeds"]
    # the level without a P66 pass is kept and marked, not dropped
    assert ps["no_pass"] == [30.0]
    # restarts and other alarms are equal at every level here, yet their bars stand apart
    bars = ps["bars"]
    assert bars["restarts"]["mean"] == bars["other"]["mean"] == [0.0, 0.0, 2.0, 5.0]
    for i in range(4):
        xs = {bars[k]["x"][i] for k in bars}
        assert len(xs) == 3 and max(xs) - min(xs) == pytest.approx(2 * bars["other"]["width"])
    assert bars["a1466"]["lo"][1] == 0 and bars["a1466"]["hi"][1] == 2 and bars["a1466"]["mean"][1] == 1.0
    # the touchdown outcome per level, shares summing to 1; soft with no P66 pass is 'entry'
    o = ps["outcomes"]
    assert [o["soft"][i] for i in range(4)] == [1.0, 1.0, 0.0, 0.0]
    assert o["hard"][2] == 0.5 and o["none"][2] == 0.5 and o["entry"][3] == 1.0
    for i in range(4):
        assert sum(o[k][i] for k in o) == pytest.approx(1.0)


def test_series_without_rows_uses_the_levels():
    ps = plot.plot_series(regime.regime(ROWS))
    assert not ps["several_seeds"] and ps["rate_lo"] == ps["rate"]
    assert ps["outcomes"]["entry"][3] == 1.0 and ps["outcomes"]["hard"][2] == 0.5


@pytest.mark.slow
def test_plot_writes_png_and_svg(tmp_path):
    written = plot.plot_regime(regime.regime(ROWS), str(tmp_path / "r"), title="t", rows=ROWS)
    assert written == [str(tmp_path / "r.png"), str(tmp_path / "r.svg")]
    assert (tmp_path / "r.png").read_bytes()[:4] == b"\x89PNG"
    svg = (tmp_path / "r.svg").read_text()
    assert svg.startswith("<?xml")
    # deterministic SVG
    plot.plot_regime(regime.regime(ROWS), str(tmp_path / "q.svg"), title="t", rows=ROWS)
    assert (tmp_path / "q.svg").read_text() == svg
