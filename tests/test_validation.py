"""Each malformed graph file names its own expected messages in '# expect:' lines."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from blocks import GraphError, load
from blocks.yamlsafe import MAX_BYTES, MAX_DEPTH
from runner.cli import main

MALFORMED = sorted((Path(__file__).parent / "malformed").glob("*.yaml"))


def _expected(path: Path) -> list[str]:
    return re.findall(r"^# expect: (.*)$", path.read_text(), flags=re.M)


def _problems(path: Path) -> list[str]:
    with pytest.raises(GraphError) as info:
        load(path)
    return [f"{Path(p.file).name}:{p.line}: {p.message}" for p in info.value.problems]


@pytest.mark.parametrize("path", MALFORMED, ids=[p.stem for p in MALFORMED])
def test_malformed_file_reports_located_message(path):
    expected = _expected(path)
    assert expected, f"{path.name} has no '# expect:' line"
    problems = _problems(path)
    for want in expected:
        assert any(p.startswith(want) for p in problems), (want, problems)


@pytest.mark.parametrize("path", MALFORMED, ids=[p.stem for p in MALFORMED])
def test_validate_command_exits_nonzero_with_one_line_each(path, capsys):
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err and all(":" in line and "Traceback" not in line for line in err)
    assert len(err) >= len(_expected(path))


def test_validate_demo_and_controller_graphs_exit_zero(capsys):
    # overlays included: loaded by themselves they are the graph their 'fits:' names + them
    graphs = sorted(str(p) for p in (Path(__file__).parents[1] / "graphs").rglob("*.yaml"))
    assert main(["validate", *graphs]) == 0
    assert capsys.readouterr().out.count(": ok") == len(graphs)


def test_deeply_nested_file_is_refused(tmp_path):
    path = tmp_path / "deep.yaml"
    path.write_text("nodes: " + "[" * (MAX_DEPTH + 5) + "]" * (MAX_DEPTH + 5) + "\n")
    problems = _problems(path)
    assert any(f"nesting deeper than {MAX_DEPTH} levels" in p for p in problems)


def test_huge_file_is_refused_before_parsing(tmp_path):
    path = tmp_path / "huge.yaml"
    path.write_text("# " + "x" * (MAX_BYTES + 10) + "\n")
    problems = _problems(path)
    assert any("capped at" in p for p in problems)


def test_extends_cycle_is_reported(tmp_path):
    (tmp_path / "a.yaml").write_text("extends: b.yaml\n")
    (tmp_path / "b.yaml").write_text("extends: a.yaml\n")
    problems = _problems(tmp_path / "a.yaml")
    assert any("'extends' forms a cycle" in p for p in problems)
