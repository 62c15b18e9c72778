"""Kernels are checked when a block registers: each defect is one located line from
`blocks validate`, and a bad plugin leaves graphs that do not use it alone."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from blocks import Simulator, load
from blocks.block import load_plugin
from blocks.compile import numba
from runner.cli import main

HEADER = '''
import math
import numpy as np
from blocks import Block, Port, register


def helper(x):
    return 2.0 * x


@register
class Bad{n}(Block):
    """A block with a kernel defect (test plugin)."""

    type_name = "bad{n}.block"
    inputs = {{"u": Port(unit="*")}}
    outputs = {{"y": Port(unit="*")}}

    @staticmethod
    def output(u):
'''

DEFECTS = {
    "numpy": ("        return np.sin(u)", "calls 'np.sin'"),
    "helper": ("        return helper(u)", "calls 'helper'"),
    "early_return": ("        if u > 0:\n            return u\n        return -u", "returns early"),
    "return_count": ("        return u, u", "returns 2 values, expected 1"),
    "unknown_name": ("        return u * gain", "uses 'gain'"),
    "loop": ("        s = 0.0\n        for k in range(3):\n            s = s + u\n        return s",
             "uses For"),
    # numba refuses these (or computes them otherwise than the interpreted mode)
    "numba_math": ("        return math.fsum(u)", "calls 'math.fsum', which numba cannot"),
    "none_constant": ("        return None", "uses the constant None"),
    "sum_of_truths": ("        return (u > 0.0) + (u > 1.0)", "on two truth values"),
    "negated_truth": ("        return -(u > 0.0)", "negates the truth value"),
    "arity": ("        return max(u)", "calls 'max' with 1 argument(s) (at least 2"),
    "math_arity": ("        return math.atan2(u)", "calls 'math.atan2' with 1 argument(s)"),
}


def _graph(tmp_path, type_name: str):
    path = tmp_path / f"uses_{type_name.split('.')[0]}.yaml"
    path.write_text(textwrap.dedent(f"""\
        nodes:
          src: {{type: constant, params: {{value: 1.0}}}}
          dut: {{type: {type_name}}}
        edges:
          - {{from: src.y, to: dut.u}}
        """))
    return path


@pytest.mark.parametrize("case", sorted(DEFECTS))
def test_each_kernel_defect_is_one_located_line(tmp_path, capsys, case):
    n = sorted(DEFECTS).index(case)
    body, expected = DEFECTS[case]
    plugin = tmp_path / f"bad_plugin_{case}.py"
    plugin.write_text(HEADER.format(n=n) + body + "\n")
    graph = _graph(tmp_path, f"bad{n}.block")
    assert main(["validate", str(graph), "--plugin", str(plugin)]) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    kernel_lines = [line for line in err if line.startswith(f"{plugin}:")]
    assert len(kernel_lines) == 1, err
    line = kernel_lines[0]
    assert expected in line and f"block type 'bad{n}.block'" in line
    lineno = int(line.split(":")[1])
    assert lineno > 15                      # inside the kernel, not the file's header
    assert "Traceback" not in "\n".join(err)
    # the node that uses it is named, at the graph's line
    assert any(line.startswith(f"{graph}:") and "dut" in line for line in err)


def test_a_bad_plugin_does_not_break_unrelated_graphs(tmp_path, capsys):
    plugin = tmp_path / "bad_plugin_unrelated.py"
    plugin.write_text(HEADER.format(n=99) + "        return np.cos(u)\n")
    assert main(["validate", "graphs/reflex.yaml", "--plugin", str(plugin)]) == 0


def test_a_graph_names_the_plugin_it_requires(tmp_path, capsys):
    path = tmp_path / "needs.yaml"
    path.write_text("requires: [my_blocks]\nnodes:\n  a: {type: my_blocks.filter}\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "graph needs plugin my_blocks: pass --plugin my_blocks" in err


def test_unknown_type_lists_the_plugins_loaded(tmp_path, capsys):
    path = tmp_path / "unknown.yaml"
    path.write_text("nodes:\n  a: {type: filter.lowpass}\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "plugins loaded: std, " in err and "--plugin" in err


def test_blocks_plugins_environment_variable(tmp_path, capsys, monkeypatch):
    plugin = tmp_path / "env_blocks.py"
    plugin.write_text(textwrap.dedent('''
        from blocks import Block, Port, register


        @register
        class Twice(Block):
            """y = 2 u (test plugin)."""

            type_name = "env_blocks.twice"
            inputs = {"u": Port(unit="*")}
            outputs = {"y": Port(unit="*")}

            @staticmethod
            def output(u):
                return 2.0 * u
        '''))
    monkeypatch.setenv("BLOCKS_PLUGINS", str(plugin))
    assert main(["validate", str(_graph(tmp_path, "env_blocks.twice"))]) == 0


TRUTHS = '''
import math
from blocks import Block, Port, register


@register
class Truths(Block):
    """Truth values made numbers, and an 'if' block (test plugin)."""

    type_name = "truth_blocks.truths"
    inputs = {"u": Port(unit="*")}
    outputs = {"step": Port(unit="*"), "band": Port(unit="*"), "off": Port(unit="*"),
               "nan": Port(unit="*"), "branch": Port(unit="*")}

    @staticmethod
    def output(u):
        c = u >= 0.5
        inside = c and u < 1.5
        y = 0.0
        if u > 1.0:
            y = 2.0 * u
        else:
            y = -u
        return (float(u >= 0.5), float(inside), float(not c), float(math.isnan(u)), y)
'''


def test_truth_values_and_if_blocks_compile_and_match_their_closed_form(tmp_path):
    """float(a >= b) (numba has no float(bool): the inliner writes 1.0 if c else 0.0) and an
    'if' block (whose inlined lines must all be indented) compile and agree with the
    interpreted mode and the closed forms (beyond the thesis: plain arithmetic)."""
    plugin = tmp_path / "truth_blocks.py"
    plugin.write_text(TRUTHS)
    load_plugin(str(plugin))
    graph = tmp_path / "truths.yaml"
    graph.write_text(textwrap.dedent("""\
        dt: 1ms
        nodes:
          u: {type: schedule, params: {times: [0.0, 0.002, 0.004], values: [0.2, 1.0, 2.0]}}
          dut: {type: truth_blocks.truths}
        edges:
          - {from: u.y, to: dut.u}
        """))
    g = load(graph)
    names = ["step", "band", "off", "nan", "branch"]
    runs = {}
    record = ["u.y", *(f"dut.{n}" for n in names)]
    for mode in ("compiled", "interpreted"):
        runs[mode] = Simulator(g, mode=mode, record=record).run(0.006).traces
    if numba is not None:
        sim = Simulator(g, record=record, backend="numba")
        assert sim.backend == "numba"
        runs["numba"] = sim.run(0.006).traces
    u = runs["compiled"]["u.y"]
    assert set(np.round(u, 9)) >= {0.2, 1.0, 2.0}
    expected = {"step": (u >= 0.5) * 1.0, "band": ((u >= 0.5) & (u < 1.5)) * 1.0,
                "off": (u < 0.5) * 1.0, "nan": np.zeros_like(u),
                "branch": np.where(u > 1.0, 2.0 * u, -u)}
    for n in names:
        for mode, traces in runs.items():
            np.testing.assert_array_equal(traces[f"dut.{n}"], expected[n], err_msg=f"{mode} {n}")


@pytest.mark.skipif(numba is None, reason="numba's own refusal needs numba")
def test_a_kernel_numba_refuses_after_the_checks_is_one_located_line(tmp_path, capsys,
                                                                    monkeypatch):
    """The checker cannot know every signature numba has: math.log with a base passes it
    (Python takes one), numba 0.68 has no log(float64, float64). On the numba backend (no C
    compiler) the run stops with one line at the kernel's file and line naming the block
    type and the node, exit 2."""
    monkeypatch.setenv("BLOCKS_CC", "none")
    plugin = tmp_path / "late_blocks.py"
    plugin.write_text(HEADER.replace("Bad{n}", "Late").replace("bad{n}.block", "late.block")
                      .replace("{{", "{").replace("}}", "}")
                      + "        return math.log(u, 2.0)\n")
    graph = _graph(tmp_path, "late.block")
    assert main(["validate", str(graph), "--plugin", str(plugin)]) == 0
    capsys.readouterr()
    out = tmp_path / "run"
    assert main(["run", str(graph), "--plugin", str(plugin), "--duration", "0.01",
                 "--out", str(out), "--no-report"]) == 2
    err = [line for line in capsys.readouterr().err.splitlines()
           if line.strip() and "Warning" not in line]
    assert len(err) == 1, err
    line = err[0]
    assert line.startswith(f"{plugin}:"), line
    assert int(line.split(":")[1]) == len(plugin.read_text().splitlines())  # the return
    assert "block type 'late.block'" in line and "Late.output" in line and "'dut'" in line
    assert "numba cannot compile it" in line and "log(float64, float64)" in line
