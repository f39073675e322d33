"""Standalone P64 runs: yaw at P64 terminus, configurations A/B/C, the P66 hand-over."""
import numpy as np

from guidance.p64.driver import predicted_dpsi, run_p64


def test_b_run_hands_over_to_p66_with_final_pass_gain():
    res = run_p64(config="B")
    assert res.p66_time_s is not None
    last = res.rows[-1]
    assert last["switched"] and last["tgo"] < 12.0 and res.rows[-2]["tgo"] >= 12.0
    assert res.final_erected and round(res.final_gain, 6) == 0.246155
    assert all(r["step_y"] == 2.125 for r in res.rows)


def test_yaw_bias_from_truncation_about_2_deg():
    b = run_p64(config="B")
    clean = run_p64(config="B", fixed_index=True, quant_mode="none")
    assert 1.5 < b.yaw_terminus_deg < 3.0           # M194: about 2 deg
    assert abs(clean.yaw_terminus_deg) < 0.3


def test_configs_on_the_final_pass():
    a, b, c = (run_p64(config=x) for x in "ABC")
    fixed = run_p64(config="B", fixed_index=True)
    assert not c.final_erected and a.final_gain > 0.9999
    spur = {k: abs(v.yaw_terminus_deg - fixed.yaw_terminus_deg) for k, v in (("A", a), ("B", b))}
    assert spur["A"] > spur["B"] and spur["A"] < 5.0
    # no final-pass frame rotation in C
    assert c.rows[-1]["dpsi"] == 0.0 and c.rows[-2]["dpsi"] == 0.0


def test_frame_rotation_follows_prediction_except_final_pass():
    b = run_p64(config="B")
    fixed = run_p64(config="B", fixed_index=True)
    for r in b.rows[1:-1]:
        assert abs(r["dpsi"] - predicted_dpsi(r)) < 1e-3
    db = abs(b.rows[-1]["dpsi"] - predicted_dpsi(b.rows[-1]))
    df = abs(fixed.rows[-1]["dpsi"] - predicted_dpsi(fixed.rows[-1]))
    assert db > df and df < 1e-3
