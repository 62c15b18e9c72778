"""Shared test helpers: tiny graphs written to tmp files, and a fresh numba cache per session."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest
import yaml

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("BLOCKS_CACHE", tempfile.mkdtemp(prefix="blocks-cache-"))

ROOT = Path(__file__).resolve().parents[1]
GRAPHS = ROOT / "graphs"


@pytest.fixture
def graph_file(tmp_path):
    """Write a graph dict as YAML and return its path."""

    def write(data: dict, name: str = "g.yaml") -> Path:
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return write
