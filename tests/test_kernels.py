"""Kernels are checked when a block registers: each defect is one located line from
`blocks validate`, and a bad plugin leaves graphs that do not use it alone."""

from __future__ import annotations

import textwrap

import pytest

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
