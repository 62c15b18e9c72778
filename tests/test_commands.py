"""Descending commands (issue 14): the command blocks against their closed forms, the new
optional inputs at their defaults, experiment A unchanged, and the commanded graph walking."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from helpers import run_block
from runner.cli import main
from runner.commands import gait_over, simulate, speed_over

MODES = ["compiled", "interpreted"]
ROOT = Path(__file__).resolve().parents[1]
COMMANDED = str(ROOT / "graphs" / "commanded.yaml")


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("v", [0.0, 0.06, 0.1234, 0.16, 0.5])
def test_speed_gains_invert_the_affine_speed_map(v, mode):
    p = {"v_ref": 0.1234, "v0": 0.0058, "g_min": 0.2, "g_max": 1.8}
    out = run_block("command.speed_gains", p, {"speed": v}, mode=mode)
    g = min(1.8, max(0.2, (v - 0.0058) / (0.1234 - 0.0058)))
    scaled = run_block("command.speed_gains", p, {"speed": v, "scale": 1.08}, mode=mode)
    assert scaled["stance"][0] == pytest.approx(min(1.8, max(0.2, 1.08 * (v - 0.0058)
                                                             / (0.1234 - 0.0058))), abs=1e-15)
    assert out["stance"][0] == pytest.approx(g, abs=1e-15)
    assert out["swing"][0] == pytest.approx(max(1.0, g), abs=1e-15)
    if v == 0.1234:
        assert out["stance"][0] == 1.0     # the reference speed gives exactly gain 1


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("g", [0.5, 1.0, 1.4])
def test_omega_gain_follows_the_step_period(g, mode):
    """omega scales by T(1) / T(g), T(g) = a / g + b."""
    a, b = 0.463, 0.478
    out = run_block("command.omega_gain", {"ratio": b / a}, {"gain": g}, mode=mode)
    assert out["omega_gain"][0] == pytest.approx((a + b) / (a / g + b), rel=1e-12)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("code,speed", [(0.0, 0.1), (1.0, 0.13), (0.25, 0.14), (-1.0, 0.05),
                                        (1.5, 0.1), (2.0, 0.2), (3.0, 0.1)])
def test_gait_gains_are_piecewise_linear_through_the_gaits(code, speed, mode):
    gaits = {"trot": (1.0, 0.15, 0.0, 0.0, 0.0, 1.0), "walk": (0.0, 0.0, 0.4, 0.0, 0.0, 1.08),
             "pace": (1.0, 0.0, 1.0, 0.3, 1.0, 1.15)}   # load, exc, inh, ipsi, cancel, scale
    p = {"load_trot": 1.0, "load_walk": 0.0, "load_pace": 1.0, "exc_trot": 0.15,
         "inh_walk": 0.4, "inh_pace": 1.0, "ipsi_pace": 0.3, "fade_from": 0.123,
         "fade_to": 0.153, "scale_walk": 1.08, "scale_pace": 1.15}
    out = run_block("command.gait_gains", p, {"gait": code, "speed": speed}, mode=mode)
    c = min(2.0, max(0.0, code))
    lo, hi, f = (("trot", "walk", c) if c <= 1.0 else ("walk", "pace", c - 1.0))
    want = [x + f * (y - x) for x, y in zip(gaits[lo], gaits[hi], strict=True)]
    want[1] *= min(1.0, max(0.0, (0.153 - speed) / 0.03))
    got = [out[k][0] for k in ("load", "diag_exc", "diag_inh", "ipsi_exc", "ipsi_cancel",
                               "scale")]
    assert got == pytest.approx(want, abs=1e-15)


@pytest.mark.parametrize("mode", MODES)
def test_gated_unloading_is_experiment_a_at_gain_1_and_b_at_0(mode):
    pep, load = 0.7, 0.3
    a = run_block("command.gated_unloading", inputs={"pep": pep, "load": load, "gain": 1.0},
                  mode=mode)["y"][0]
    b = run_block("command.gated_unloading", inputs={"pep": pep, "load": load, "gain": 0.0},
                  mode=mode)["y"][0]
    assert a == pep * (1.0 - load)        # bit for bit mu_PEP AND NOT mu_Load
    assert b == pep


@pytest.mark.parametrize("mode", MODES)
def test_hip_rate_gains_scale_eq_5_12(mode):
    """theta_h after n steps = theta0 + n dt (-(alpha gs Psi_st - gamma gw Psi_sw))."""
    p = {"alpha": 45.0, "gamma": 300.0, "theta0": 0.0, "lo": -40.0, "hi": 40.0}
    ins = {"stance": 0.5, "swing": 0.1, "zeta": 0.0, "stance_gain": 0.6, "swing_gain": 1.3}
    cmd = run_block("joint.hip", p, ins, steps=100, mode=mode)["cmd"]
    rate = -(45.0 * 0.6 * 0.5 - 300.0 * 1.3 * 0.1)
    assert cmd[-1] == pytest.approx(99 * 1e-3 * rate, rel=1e-9)


@pytest.mark.parametrize("mode", MODES)
def test_hip_gains_default_to_one_bit_for_bit(mode):
    p = {"alpha": 45.0, "gamma": 300.0}
    ins = {"stance": 0.37, "swing": 0.21, "zeta": 3.3}
    bare = run_block("joint.hip", p, ins, steps=50, mode=mode)["cmd"]
    ones = run_block("joint.hip", p, {**ins, "stance_gain": 1.0, "swing_gain": 1.0}, steps=50,
                     mode=mode)["cmd"]
    assert np.array_equal(bare, ones)


@pytest.mark.parametrize("mode", MODES)
def test_cpg_omega_gain_scales_the_free_rate(mode):
    """With no load phi = omega g t (mod 2 pi); unwired, g = 1 exactly."""
    p = {"omega": 3.0, "sigma": 0.0}
    scaled = run_block("cpg.phase", p, {"grf": 0.0, "omega_gain": 1.5}, steps=200,
                       mode=mode)["phase"]
    bare = run_block("cpg.phase", p, {"grf": 0.0}, steps=200, mode=mode)["phase"]
    ones = run_block("cpg.phase", p, {"grf": 0.0, "omega_gain": 1.0}, steps=200,
                     mode=mode)["phase"]
    assert scaled[-1] == pytest.approx(4.5 * 199e-3, rel=1e-9)
    assert np.array_equal(bare, ones)


# Experiment A's figures (graphs/reflex.yaml, seed 0, clean, 20 s, window 5 s to the end)
# and model 11's, measured before the command inputs existed (commit d7adb98): the new
# inputs' defaults must leave both controllers exactly as they were.
BEFORE = {
    "reflex.yaml": {"speed_mps": 0.1236802260821065,
                    "phase_lag": {"FL-FR": 0.5001077968566648, "FL-HL": 0.47224799754114394,
                                  "FL-HR": 0.9721406655831223},
                    "T_st": [0.7509333333333331, 0.7509999999999999, 0.7650666666666667,
                             0.7651333333333332],
                    "reward": 0.5002928262829687},
    "hybrid/model11.yaml": {"speed_mps": 0.12367603918248726,
                            "phase_lag": {"FL-FR": 0.49996419637363454,
                                          "FL-HL": 0.47138662276901666,
                                          "FL-HR": 0.9718529298543583},
                            "T_st": [0.7496000000000002, 0.7495333333333335, 0.7642666666666666,
                                     0.7644666666666667],
                            "reward": 0.5074202928075613},
}


def _figures(graph: str) -> dict:
    from blocks.profile import profile_of

    run = simulate(graph, duration=20.0)
    from runner.run import RunOptions, prepare

    _, g = prepare(RunOptions(graph=graph))
    plant, profile = profile_of(g)
    traces = dict(run.traces)
    traces.update(profile.standard_traces(run.traces, plant, g.dt, len(run.t)))
    info = {"status": run.status, "reason": "", "seed": 0, "duration_s": 20.0,
            "fall_time_s": None}
    m = profile.metrics(traces, info, (5.0, None))
    return {"speed_mps": m["speed_mps"], "phase_lag": m["phase_lag"],
            "T_st": [m["legs"][leg]["T_st_mean_s"] for leg in ("FL", "FR", "HL", "HR")],
            "reward": m["reward"]}


@pytest.mark.parametrize("graph", sorted(BEFORE))
def test_unmodified_graphs_behave_exactly_as_before(graph):
    assert _figures(str(ROOT / "graphs" / graph)) == BEFORE[graph]


def test_commanded_graph_at_neutral_commands_is_experiment_a_bit_for_bit():
    """Speed v_ref (gain 1), trot, no diagonal coupling: every plant signal of experiment A."""
    a = simulate(str(ROOT / "graphs" / "reflex.yaml"), duration=3.0)
    # schedules as long as the next test's, so both share one compiled structure
    b = simulate(COMMANDED, ["gait_gains.exc_trot=0", "speed.times=[0,8,16]",
                             "speed.values=[0.1234,0.1234,0.1234]", "gait.times=[0,16]",
                             "gait.values=[0,0]"], duration=3.0)
    keys = [k for k in a.traces if k.startswith("plant.")]
    assert len(keys) >= 10
    assert all(np.array_equal(a.traces[k], b.traces[k]) for k in keys)


def test_speed_steps_and_a_gait_switch_are_followed():
    """0.08 m/s trot, 0.14 m/s trot from 8 s, a 0.10 m/s walk from 16 s: one run."""
    run = simulate(COMMANDED, ["speed.times=[0,8,16]", "speed.values=[0.08,0.14,0.10]",
                               "gait.times=[0,16]", "gait.values=[0,1]"], 28.0)
    assert run.status == "completed"
    assert speed_over(run, 4, 8) == pytest.approx(0.08, rel=0.1)
    assert speed_over(run, 12, 16) == pytest.approx(0.14, rel=0.1)
    assert gait_over(run, 11, 16)[0] in ("trot", "walking trot")
    assert gait_over(run, 21, 28)[0] == "lateral-sequence walk"
    assert speed_over(run, 21, 28) == pytest.approx(0.10, rel=0.1)


def test_bad_command_text_is_one_line_exit_2(capsys):
    code = main(["run", COMMANDED, "--duration", "1", "--no-report",
                 "--set", "speed.values=[0.08,0.14]"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert "speed" in err[0] and "values" in err[0] and "Traceback" not in err[0]


def test_commanded_graphs_validate():
    for name in ("commanded.yaml", "hybrid/commanded.yaml"):
        assert main(["validate", str(ROOT / "graphs" / name)]) == 0
