"""Parameters are runtime values: a new value never recompiles, and gives exactly the run a
fresh build of that value gives."""

from __future__ import annotations

import json

import numpy as np
import pytest

from blocks import Simulator, load
from runner.cli import main

pytestmark = pytest.mark.closed_loop

MODEL11 = "graphs/hybrid/model11.yaml"


def _run(sim: Simulator, seconds: float = 1.0) -> dict[str, np.ndarray]:
    sim.reset(0)
    return sim.run(seconds).traces


@pytest.mark.slow
def test_set_params_reuses_the_compiled_step_and_matches_a_fresh_build():
    sim = Simulator(load(MODEL11, ["share=0.61", "blend_stance.start=0.2"]),
                    record=["plant.*", "blend_stance.psi"])
    sim.prepare()
    step, structure = sim.step_fn, sim.structure
    before = _run(sim)
    sim.set_params(["share=0.62"])
    assert sim.step_fn is step and sim.structure == structure
    after = _run(sim)
    assert sim.compiled_loop          # still the compiled loop, not Python stepping
    assert sim.timing["step_cache"] == "memory"
    fresh = Simulator(load(MODEL11, ["share=0.62", "blend_stance.start=0.2"]),
                      record=["plant.*", "blend_stance.psi"])
    assert fresh.structure == structure
    expected = _run(fresh)
    for key in expected:
        np.testing.assert_array_equal(after[key], expected[key], err_msg=key)
    assert not np.array_equal(before["blend_stance.psi"], after["blend_stance.psi"])


def test_weights_and_noise_levels_are_parameters_too():
    a = Simulator(load("graphs/reflex.yaml", ["inh_ipsi.weight=0.5"]))
    b = Simulator(load("graphs/reflex.yaml", ["inh_ipsi.weight=0.0"]))
    assert a.structure == b.structure and a.step_fn is b.step_fn
    assert not np.array_equal(a.P, b.P)


def test_a_structural_change_is_refused_by_set_params():
    sim = Simulator(load("graphs/reflex.yaml"))
    with pytest.raises(ValueError, match="structure"):
        sim.set_params(["inh_ipsi.delay=0.004"])


def test_a_second_value_does_not_compile(tmp_path):
    for share in ("0.61", "0.62"):
        assert main(["run", MODEL11, "--set", f"share={share}", "--duration", "0.5",
                     "--no-report", "--out", str(tmp_path / share)]) == 0
    first, second = (json.loads((tmp_path / s / "run.json").read_text()) for s in ("0.61",
                                                                                   "0.62"))
    assert first["structure"] == second["structure"]
    assert second["timing"]["step_cache"] in ("hit", "memory")
    assert second["timing"]["loop_cache"] in ("hit", "memory")
    assert second["timing"]["step_compile_s"] < 0.5


@pytest.mark.slow
def test_a_run_too_long_to_record_is_refused_before_it_steps(capsys):
    code = main(["run", "graphs/reflex.yaml", "--duration", "3600", "--record", "*",
                 "--out", "/nonexistent-never-created"])
    err = capsys.readouterr().err
    assert code == 2 and "GiB" in err and "--record" in err and "Traceback" not in err
