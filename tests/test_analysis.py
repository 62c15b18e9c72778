"""Gait analysis on synthetic signals with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oncilla_blocks.analysis import (
    AnalysisError,
    Settings,
    analyze,
    contact_from_force,
    disp,
    gait_label,
    leg_stats,
    phase_lags,
    reward,
    stab_harm,
)

DT = 1e-3


def square_contacts(period: float, duty: float, offsets: list[float], seconds: float = 10.0):
    k = np.arange(int(round(seconds / DT)))
    p = int(round(period / DT))
    shift = np.round(np.array(offsets) * p).astype(int)
    return k * DT, ((k[:, None] - shift[None, :]) % p) < int(round(duty * p))


def test_square_waves_give_exact_duty_and_times():
    t, c = square_contacts(0.8, 0.75, [0.0, 0.5, 0.5, 0.0])
    s = leg_stats(c[:, 0], DT)
    assert s.duty_factor == pytest.approx(0.75, abs=1e-3)
    assert s.T_st_mean_s == pytest.approx(0.6, abs=1e-3)
    assert s.T_sw_mean_s == pytest.approx(0.2, abs=1e-3)
    assert s.T_st_sd_s == pytest.approx(0.0, abs=1e-9)
    assert s.stride_s == pytest.approx(0.8, abs=1e-3)


@pytest.mark.parametrize("offsets, label", [
    ([0.0, 0.5, 0.5, 0.0], "walking trot"),
    ([0.0, 0.5, 0.0, 0.5], "pace"),
    ([0.0, 0.5, 0.75, 0.25], "lateral-sequence walk"),
    ([0.0, 0.5, 0.25, 0.75], "diagonal-sequence walk"),
    ([0.0, 0.0, 0.5, 0.5], "bound"),
])
def test_phase_lags_and_gait_labels(offsets, label):
    t, c = square_contacts(0.8, 0.7, offsets)
    lags = phase_lags(c)
    for leg, off in zip(("FR", "HL", "HR"), offsets[1:], strict=True):
        assert (lags[f"FL-{leg}"] - off + 0.5) % 1.0 - 0.5 == pytest.approx(0.0, abs=2e-3)
    assert gait_label(lags, 0.7) == label


def test_a_trot_with_low_duty_is_a_running_trot():
    assert gait_label({"FL-FR": 0.5, "FL-HL": 0.5, "FL-HR": 0.0}, 0.4) == "trot"


def test_contact_filter_removes_blips_and_bridges_short_gaps():
    f = np.zeros(3000)
    f[100:900] = 12.0
    f[500:510] = 0.0          # a 10 ms bounce inside a stance
    f[1500:1510] = 12.0       # a 10 ms blip inside a swing
    c = contact_from_force(f, DT, Settings())[:, 0]
    assert c[100:900].all() and not c[1400:1600].any()


def test_straight_path_scores_higher_disp_than_a_zigzag():
    x = np.linspace(0.0, 1.0, 1001)
    straight = np.column_stack([x, np.zeros_like(x)])
    zigzag = np.column_stack([x, 0.05 * np.abs((x * 20) % 2 - 1)])  # same forward progress
    a, b = disp(straight, 10.0, 0.15), disp(zigzag, 10.0, 0.15)
    assert a == pytest.approx(1.0 ** 3 / (1.0 * 1.0 * 10.0 * 0.15))
    assert b < a


def test_constant_acceleration_gives_the_closed_form_stab():
    """DC removed, a constant acceleration leaves Acc_min 0 and a still body Ang_PP 0."""
    n = 4000
    acc = np.tile([1.5, -0.3, 9.81], (n, 1))
    gyro = np.zeros((n, 3))
    bounds = [(0, 1000), (1000, 2000), (2000, 3000)]
    stab, harm, _ = stab_harm(acc, gyro, bounds)
    assert stab == pytest.approx(1.0)
    ramp = np.zeros((n, 3))
    ramp[:, 0] = np.tile(np.linspace(-2.0, 2.0, 1000), 4)    # per cycle a ramp from -2 to 2
    stab2, _, d = stab_harm(ramp, gyro, bounds)
    assert d["A_min_final"] == pytest.approx(2.0, abs=1e-6)
    assert stab2 == pytest.approx((math.exp(-0.2) + 1.0) / 2.0, abs=1e-6)


def test_harmony_is_one_for_identical_axes_and_drops_as_one_axis_grows():
    n = 2000
    wave = np.sin(np.linspace(0, 8 * np.pi, n))
    bounds = [(0, 500), (500, 1000), (1000, 1500), (1500, 2000)]
    same = np.column_stack([wave, wave, wave])
    _, harm_same, _ = stab_harm(same, same, bounds)
    grown = same.copy()
    grown[:, 2] *= 3.0
    _, harm_grown, _ = stab_harm(grown, grown, bounds)
    assert harm_same == pytest.approx(1.0)
    assert harm_grown == pytest.approx(1.0 / 3.0, rel=1e-6)


def test_weights_must_sum_to_one():
    with pytest.raises(AnalysisError, match="sum to 1"):
        reward(0.5, 0.5, 0.5, Settings(w_disp=0.5, w_stab=0.5, w_harm=0.5))


def test_empty_traces_and_no_cycle_are_clear_errors():
    with pytest.raises(AnalysisError, match="empty or too short"):
        analyze(np.array([]), np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((0, 3)),
                np.zeros((0, 3)))
    t = np.arange(5000) * DT
    with pytest.raises(AnalysisError, match="no complete step cycle"):
        analyze(t, np.full((5000, 4), 12.0), np.zeros((5000, 3)), np.zeros((5000, 3)),
                np.zeros((5000, 3)))


def test_analyze_a_synthetic_trot_end_to_end():
    t, c = square_contacts(0.8, 0.75, [0.0, 0.5, 0.5, 0.0], seconds=20.0)
    force = np.where(c, 12.0, 0.0)
    pos = np.column_stack([0.1 * t, np.zeros_like(t), np.full_like(t, 0.18)])
    acc = np.column_stack([np.sin(2 * np.pi * t / 0.4), np.cos(2 * np.pi * t / 0.4),
                           9.81 + 0.5 * np.sin(2 * np.pi * t / 0.8)])
    gyro = 10.0 * acc
    g, contact = analyze(t, force, pos, acc, gyro)
    assert g.gait == "walking trot" and contact.shape == force.shape
    assert g.speed_mps == pytest.approx(0.1, rel=1e-3)
    assert g.legs["HR"]["duty_factor"] == pytest.approx(0.75, abs=2e-3)
    assert 0.0 < g.stab < 1.0 and 0.0 < g.harm <= 1.0
    assert np.isfinite(g.reward)
