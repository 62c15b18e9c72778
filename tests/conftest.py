"""Shared test helpers: tiny graphs written to tmp files, the compile cache of the test runs
(.pytest_cache/blocks-cache: compiled code is keyed on its source, so a second session loads
what the first compiled, as a developer's edit loop wants; a fresh clone starts empty),
progress lines off, and the `unit` marker (every test marked neither closed_loop nor fuzz),
which is held to its word: a unit test that builds the MuJoCo plant fails and says to mark
it closed_loop."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

os.environ.setdefault("MUJOCO_GL", "egl")
ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("BLOCKS_CACHE", str(ROOT / ".pytest_cache" / "blocks-cache"))
# off a terminal a phase of 2 s or more logs a line: under load that would be some runs and
# not others; tests/test_progress.py sets it as each of its cases needs
os.environ.setdefault("BLOCKS_PROGRESS", "off")
GRAPHS = ROOT / "graphs"


@pytest.fixture
def graph_file(tmp_path):
    """Write a graph dict as YAML and return its path."""

    def write(data: dict, name: str = "g.yaml") -> Path:
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return write


def pytest_collection_modifyitems(items):
    for item in items:
        if not any(item.get_closest_marker(m) for m in ("closed_loop", "fuzz")):
            item.add_marker(pytest.mark.unit)


@pytest.fixture(autouse=True)
def _unit_tests_build_no_plant(request, monkeypatch):
    if request.node.get_closest_marker("unit") is None:
        return
    import oncilla_blocks.plant as plant

    def refuse(*args, **kwargs):
        raise AssertionError(f"{request.node.nodeid} builds the MuJoCo plant: mark it "
                             "@pytest.mark.closed_loop")

    monkeypatch.setattr(plant, "build_model", refuse)
