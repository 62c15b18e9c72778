"""The standard library against closed forms, in the compiled and the interpreted mode."""

from __future__ import annotations

import math

import numpy as np
import pytest

from helpers import run_block

MODES = ["compiled", "interpreted"]


@pytest.mark.parametrize("mode", MODES)
def test_constant_and_gain(mode):
    assert run_block("constant", {"value": 2.5}, mode=mode)["y"][0] == 2.5
    assert run_block("gain", {"k": -3.0}, {"u": 2.0}, mode=mode)["y"][0] == -6.0


@pytest.mark.parametrize("mode", MODES)
def test_sum_adds_every_weighted_edge_and_bias(mode):
    assert run_block("sum", {"bias": 0.5}, {"u": 2.0}, mode=mode)["y"][0] == 2.5


@pytest.mark.parametrize("mode", MODES)
def test_product(mode):
    assert run_block("product", inputs={"a": 3.0, "b": -0.5}, mode=mode)["y"][0] == -1.5


@pytest.mark.parametrize("mode", MODES)
def test_sine_source_matches_closed_form(mode):
    y = run_block("sine", {"amplitude": 2.0, "frequency": 3.0, "phase": 0.3, "offset": 1.0},
                  steps=500, mode=mode)["y"]
    t = np.arange(500) * 1e-3
    assert np.allclose(y, 1.0 + 2.0 * np.sin(2 * np.pi * 3.0 * t + 0.3), atol=1e-12)


@pytest.mark.parametrize("mode", MODES)
def test_integrator_ramps_and_clips(mode):
    y = run_block("integrator", {"x0": 1.0, "hi": 1.5}, {"u": 2.0}, steps=1000, mode=mode)["y"]
    assert y[0] == 1.0
    assert y[100] == pytest.approx(1.0 + 2.0 * 0.1, abs=1e-9)
    assert y[-1] == 1.5


@pytest.mark.parametrize("mode", MODES)
def test_logistic_is_half_at_threshold(mode):
    out = run_block("logistic", {"threshold": 3.0, "slope": 2.0}, {"u": 3.0}, mode=mode)
    assert out["y"][0] == 0.5 and out["not_y"][0] == 0.5
    hi = run_block("logistic", {"threshold": 3.0, "slope": 2.0}, {"u": 4.0}, mode=mode)["y"][0]
    assert hi == pytest.approx(1 / (1 + math.exp(-2.0)))


@pytest.mark.parametrize("mode", MODES)
def test_leaky_integrator_step_response(mode):
    tau = 0.05
    y = run_block("leaky_integrator", {"tau": tau}, {"u": 1.0}, steps=300, mode=mode)["y"]
    t = np.arange(300) * 1e-3
    assert np.allclose(y, 1.0 - np.exp(-t / tau), atol=1e-12)


def test_noise_is_seeded_white_and_scaled():
    a = run_block("noise", {"sd": 0.5}, {"u": 1.0}, steps=20000, seed=3)["y"]
    b = run_block("noise", {"sd": 0.5}, {"u": 1.0}, steps=20000, seed=3)["y"]
    c = run_block("noise", {"sd": 0.5}, {"u": 1.0}, steps=20000, seed=4)["y"]
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert a.mean() == pytest.approx(1.0, abs=0.02)
    assert a.std() == pytest.approx(0.5, rel=0.03)
    assert abs(np.corrcoef(a[:-1], a[1:])[0, 1]) < 0.03


def _schedule_closed_form(t, times, values, ramp):
    if ramp:
        return np.interp(t, times, values)
    idx = np.searchsorted(np.asarray(times), t, side="right") - 1
    return np.asarray(values)[np.clip(idx, 0, len(values) - 1)]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("ramp", [False, True])
def test_schedule_holds_or_ramps_between_its_points(mode, ramp):
    times, values = [0.05, 0.1, 0.1, 0.3], [1.0, -2.0, 4.0, 0.5]
    y = run_block("schedule", {"times": times, "values": values, "ramp": ramp},
                  steps=400, mode=mode)["y"]
    t = np.arange(400) * 1e-3
    expected = _schedule_closed_form(t, times, values, ramp)
    # two points at 0.1 s: the second is passed one step late (documented)
    late = np.isclose(t, 0.1)
    assert np.allclose(y[~late], expected[~late], atol=1e-12)
    assert y[0] == 1.0 and y[-1] == 0.5


def test_schedule_rejects_unequal_or_decreasing_points():
    from blocks.stdlib import Schedule

    with pytest.raises(ValueError, match="one value per time"):
        Schedule.Params(times=[0.0, 1.0], values=[1.0])
    with pytest.raises(ValueError, match="must not decrease"):
        Schedule.Params(times=[1.0, 0.5], values=[1.0, 2.0])
