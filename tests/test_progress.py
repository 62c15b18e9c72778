"""Progress: a terminal gets a line per phase and a stepping bar; elsewhere a line as each
phase of 2 s or more ends (nothing for short ones, so stderr keeps one line per error);
BLOCKS_PROGRESS=lines a line per phase; the Python API nothing unless asked."""

from __future__ import annotations

import io
import re
import time

import pytest

from blocks.progress import Progress
from runner.cli import main


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_terminal_gets_phase_lines_and_a_bar_that_reaches_the_end(monkeypatch):
    monkeypatch.delenv("BLOCKS_PROGRESS", raising=False)
    stream = _Terminal()
    progress = Progress(stream=stream)
    with progress.phase("compiling"):
        pass
    update, close = progress.steps(2000, 1e-3)
    for done in (512, 1024, 2000):
        update(done)
    close()
    text = stream.getvalue()
    assert text.startswith("blocks run: compiling ...\n")
    shown = re.findall(r"stepping\S*\s+\S*\s*([0-9.]+)/2\.0 s", text)
    assert shown and max(map(float, shown)) >= 1.0, text   # the bar moved with the steps


def test_a_pipe_gets_a_line_per_long_phase_and_lines_mode_one_per_phase(monkeypatch):
    monkeypatch.delenv("BLOCKS_PROGRESS", raising=False)
    quiet = io.StringIO()
    progress = Progress(stream=quiet)
    with progress.phase("compiling"):
        pass
    update, close = progress.steps(10, 1e-3)
    update(10)
    close()
    assert quiet.getvalue() == ""
    monkeypatch.setattr("blocks.progress.LONG_S", 0.05)
    with progress.phase("rendering"):
        time.sleep(0.06)
    assert re.fullmatch(r"blocks run: rendering: 0\.\d s\n", quiet.getvalue()), quiet.getvalue()
    api = io.StringIO()
    with Progress(stream=api, terminal=False).phase("rendering"):
        time.sleep(0.06)
    assert api.getvalue() == ""
    monkeypatch.setenv("BLOCKS_PROGRESS", "lines")
    logged = io.StringIO()
    with Progress(stream=logged).phase("compiling"):
        pass
    assert logged.getvalue().startswith("blocks run: compiling: ") and \
        logged.getvalue().endswith(" s\n")


@pytest.mark.closed_loop
def test_blocks_run_logs_each_phase_with_lines(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("BLOCKS_PROGRESS", "lines")
    assert main(["run", "graphs/reflex.yaml", "--duration", "2", "--out",
                 str(tmp_path / "r")]) == 0
    err = capsys.readouterr().err.splitlines()
    assert [line.split(":")[1].split("(")[0].strip() for line in err] == [
        "preparing the step program and the run loop", "stepping",
        "analysis and the report's figures"]
