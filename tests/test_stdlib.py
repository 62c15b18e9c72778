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
