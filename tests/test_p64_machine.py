"""P64 on the machine (jobs/p64.py): high gate -> automatic STARTP66 -> P66 -> touchdown."""
from __future__ import annotations

import numpy as np
import pytest

from executive.trace import Trace
from tloss import runner
from tloss.errors import InputError


def _run(scenario="apollo14-p64", tloss=None, **kw):
    tr = Trace(detail=False)
    cfg = runner.build_config(scenario, tloss=tloss, **kw)
    return runner.run(cfg, tr), tr


@pytest.fixture(scope="module")
def nominal():
    return _run()


def test_hands_over_to_p66_and_lands_softly(nominal):
    s, tr = nominal
    p = s["p64"]
    assert p is not None and p["handover_s"] is not None
    assert p["phase_switch"] is not None
    # the hand-over is the first pass after the phase switch, in the next SERVICER job (the switch is
    # recorded when the final pass's outputs are ready, STARTP66 early in the next job)
    assert 1.0 < p["handover_s"] - p["phase_switch"]["t_s"] < 2.5
    assert 130.0 < p["handover_s"] < 150.0
    assert 8.0 < p["phase_switch"]["tgo_s"] < 14.0          # TENDAPPR ~ 10-12 s before the P64 target
    td = s["touchdown"]
    assert td is not None and td["t_s"] > p["handover_s"]
    assert abs(td["vz_mps"]) < 2.0 and td["vh_mps"] < 1.0 and td["tilt_deg"] < 6.0
    assert s["p66"]["servicer_passes"] > 5 and s["p66"]["omissions"] == 0
    assert not s["alarms"]


def test_p64_pass_every_two_seconds(nominal):
    s, tr = nominal
    p = s["p64"]
    assert 60 <= p["passes"] <= 75                      # p64_guidance.md 6.2: about 69 P64 passes
    assert p["interval_s"]["mean"] == pytest.approx(2.0, abs=0.01)
    assert p["interval_s"]["max"] < 2.1
    assert 0.5 < p["ready_after_piptime_s"]["max"] < 1.9
    passes = tr.of("p64_pass")
    assert len(passes) == p["passes"]
    assert sum(1 for r in passes if r[3][2]) == 1        # exactly one pass switches phase
    assert len(tr.of("p64_handover")) == 1


def test_v06n64_flashes_until_proceed_then_static():
    # no PROCEED: V06N64 flashes (REFLASH, the job sleeps) on every pass until TREDES reaches 0
    cfg = runner.build_config("apollo14-p64", duration_s=150.0)
    cfg["crew"] = []
    tr = Trace(detail=True)
    runner.run(cfg, tr)
    recs = tr.records
    disp = [r for r in recs if r[1] == "display" and r[3][1] == "V06N64"]
    passes = [r for r in recs if r[1] == "p64_pass"]
    assert len(disp) == len(passes)
    sleeps = {r[3][0] for r in recs if r[1] == "sleep"}
    tredes = [r[3][3] for r in passes]
    flashing_jobs = [p[3][0] for p, t in zip(passes, tredes) if t > 0]
    static_jobs = [p[3][0] for p, t in zip(passes, tredes) if t == 0]
    assert flashing_jobs and static_jobs
    assert all(j in sleeps for j in flashing_jobs)       # flashing: asleep on REFLASH
    assert not any(j in sleeps for j in static_jobs)     # TREDES 0: REGODSP, the job just ends
    # with PROCEED at 3.5 s (the scenario) only the first display flashes
    cfg2 = runner.build_config("apollo14-p64", duration_s=150.0)
    tr2 = Trace(detail=True)
    runner.run(cfg2, tr2)
    sleeps2 = {r[3][0] for r in tr2.records if r[1] == "sleep"}
    p2 = [r for r in tr2.records if r[1] == "p64_pass"]
    assert p2[0][3][0] in sleeps2 and not any(r[3][0] in sleeps2 for r in p2[2:])


def _site_and_touchdown(scenario):
    """Summary, trace, the P64 site LAND (SM y, z: the horizontal axes at the site, x being up) as it
    stood at the hand-over, and the LM's position at touchdown (the plant stops moving there)."""
    tr = Trace(detail=False)
    run = runner.Run(runner.build_config(scenario), tr)
    s = run.execute()
    return s, tr, np.array(run.fp.p64.st.land[1:], dtype=float), np.array(run.lm.r[1:], dtype=float)


def test_redesignation_moves_the_touchdown():
    s0, _, site0, td0 = _site_and_touchdown("apollo14-p64")
    s1, tr, site1, td1 = _site_and_touchdown("apollo14-p64-redesig")
    assert s0["touchdown"] is not None and s1["touchdown"] is not None
    assert s1["p64"]["handover_s"] is not None
    assert len([r for r in tr.records if r[1] == "crew" and r[2] == "lpd_click"]) == 3
    # six clicks were applied (2 x AZEACH = 2 deg at 40 s, 3 x ELEACH = 1/2 deg at 70 s, 1 x AZEACH at
    # 100 s); at the slant ranges of P64 (kilometres at 40 s) one 2-deg click alone moves the site by
    # well over 35 m per km, so the site moves by more than 100 m
    assert np.linalg.norm(site1 - site0) > 100.0
    # P64 re-targets the new site and hands P66 about the same approach geometry relative to it, so the
    # touchdown moves with the site (215 m) by about as much (190 m); what differs is P66's own drift, which
    # no site steers: measured 52 m (the redesignated run hands over at 134.6 s instead of 140.6 s and
    # lands 120 m short of its site, the nominal 170 m short of its own; 14.7 m while SERVOUT charged
    # 1/ACCS twice and the hand-over came one pass later)
    assert np.linalg.norm((td1 - site1) - (td0 - site0)) < 60.0
    assert np.linalg.norm(td1 - td0) > 100.0


@pytest.mark.parametrize("config", ["A", "C"])
def test_configurations_run(config, tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(f'[scenario]\nprogram = "LUMINARY178"\nduration_s = 200.0\n[p64]\nconfig = "{config}"\n'
                 '[[crew]]\nt_s = 3.5\naction = "proceed"\n')
    s, _ = _run(str(f))
    assert s["p64"]["handover_s"] is not None and s["touchdown"] is not None


def test_tloss_still_reports_p64_and_p66():
    s, _ = _run(tloss=20)
    assert s["p64"]["passes"] > 50 and s["p64"]["handover_s"] is not None
    assert s["p64"]["ready_after_piptime_s"]["max"] > 1.0
    assert s["p66"]["servicer_passes"] > 0
    assert "lateness_s" in s["p66"]


def test_p64_table_is_strict(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('[scenario]\nprogram = "LUMINARY178"\n[p64]\nconfg = "B"\n')
    with pytest.raises(InputError, match="unknown key 'confg' in \\[p64\\]"):
        runner.build_config(str(f))
    f.write_text('[scenario]\nprogram = "LUMINARY178"\n[p64]\nconfig = "D"\n')
    with pytest.raises(InputError, match="p64.config"):
        runner.build_config(str(f))


def test_p66_only_summary_has_no_p64_key():
    s, _ = _run("apollo13-p66", duration_s=10.0)
    assert s.get("p64") is None
