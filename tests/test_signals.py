"""SIGINT and SIGTERM at any point of a real `blocks run` leave a complete run folder.

Each case starts `python -m runner run graphs/reflex.yaml` as a subprocess and signals it
during the imports (0.5 s), at 3 s, and mid-run (once stepping is under way); the folder then
holds run.json with status "interrupted" and a traces.npz that loads and holds every finished
step. A second signal while the folder is written still leaves valid files. The SIGINT and
SIGTERM runs of one moment go side by side (the machine has two cores).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.closed_loop

ROOT = Path(__file__).resolve().parents[1]
DURATION = 400.0  # long enough that no run ends before its signal (~8 s of stepping)


def _start(out: Path, duration: float = DURATION) -> subprocess.Popen:
    env = {**os.environ, "MUJOCO_GL": "egl"}
    return subprocess.Popen([sys.executable, "-m", "runner", "run", "graphs/reflex.yaml",
                             "--duration", str(duration), "--out", str(out), "--no-report"],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


@pytest.fixture(scope="module")
def warm(tmp_path_factory):
    """One short run first, so the compiled step is cached and 3 s is well into stepping."""
    out = tmp_path_factory.mktemp("warm") / "run"
    proc = _start(out, 0.01)
    assert proc.wait(timeout=120) == 0, proc.stderr.read()


def _check(proc: subprocess.Popen, out: Path) -> int:
    """The folder is complete and consistent; returns how many steps it kept."""
    code = proc.wait(timeout=90)
    stderr = proc.stderr.read()
    assert code == 130, stderr
    assert "Traceback" not in stderr
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted", run
    with np.load(out / "traces.npz") as traces:
        t = traces["t"]
        steps = round(run["duration_s"] / run.get("dt", 1e-3))
        assert len(t) == steps, (len(t), run["duration_s"])
        if steps:
            assert steps < DURATION / 1e-3
            assert traces["foot_force"].shape == (steps, 4)
            assert np.isfinite(traces["foot_force"]).all()  # every kept step is a finished one
    assert not list(out.glob(".*.tmp"))
    return steps


def _wait_for(path: Path, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < end, f"{path} never appeared"
        time.sleep(0.02)


def _both(tmp_path: Path, wait, repeat: int = 0) -> list[int]:
    """Start a SIGINT and a SIGTERM run side by side, ``wait(outs)``, signal, check both."""
    procs = {sig: (_start(tmp_path / f"{sig.name}{repeat}"), tmp_path / f"{sig.name}{repeat}")
             for sig in (signal.SIGINT, signal.SIGTERM)}
    wait([out for _, out in procs.values()])
    for sig, (proc, _) in procs.items():
        proc.send_signal(sig)
    return [_check(proc, out) for proc, out in procs.values()]


@pytest.mark.slow
@pytest.mark.parametrize("seconds", [0.5, 3.0])
def test_sigint_and_sigterm_at_a_fixed_time_leave_a_complete_run_folder(tmp_path, warm,
                                                                         seconds):
    _both(tmp_path, lambda outs: time.sleep(seconds))


@pytest.mark.slow
def test_sigint_and_sigterm_mid_run_keep_every_finished_step(tmp_path, warm):
    """Signalled once stepping is under way (the resolved graph is written just before the
    loop is prepared); a busy machine gets a longer wait."""
    for attempt, delay in enumerate((2.5, 5.0, 10.0)):
        def wait(outs, delay=delay):
            for out in outs:
                _wait_for(out / "graph.resolved.yaml")
            time.sleep(delay)

        steps = _both(tmp_path, wait, attempt)
        if all(steps):
            return
    pytest.fail(f"never signalled mid-run: steps kept {steps}")


@pytest.mark.slow
def test_a_second_signal_while_writing_still_leaves_valid_files(tmp_path, warm):
    out = tmp_path / "run"
    proc = _start(out)
    _wait_for(out / "graph.resolved.yaml")
    time.sleep(3.0)
    proc.send_signal(signal.SIGINT)
    for _ in range(8):  # Ctrl-C pressed again and again while the folder is written
        time.sleep(0.15)
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
    _check(proc, out)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_during_the_c_build_ends_the_run_within_a_second(tmp_path, sig):
    """The C compiler runs as a child process: a signal while it works kills it and ends
    the command at once (exit 130), however long the build would have taken. A stand-in
    compiler that answers --version and then sleeps plays a slow build."""
    marker = tmp_path / "cc.pid"
    cc = tmp_path / "slowcc"
    cc.write_text("#!/bin/sh\n"
                  'if [ "$1" = "--version" ]; then echo slowcc 1.0; exit 0; fi\n'
                  f'echo $$ > {marker}\nexec sleep 60\n')
    cc.chmod(0o755)
    env = {**os.environ, "MUJOCO_GL": "egl", "BLOCKS_CC": str(cc),
           "BLOCKS_CACHE": str(tmp_path / "cache")}
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "runner", "run", "graphs/reflex.yaml",
                             "--duration", "1", "--out", str(out), "--no-report"], cwd=ROOT,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 90
    while not marker.exists() or not marker.read_text().strip():
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline, "the build never started"
        time.sleep(0.05)
    compiler = int(marker.read_text())
    sent = time.monotonic()
    proc.send_signal(sig)
    code = proc.wait(timeout=30)
    took = time.monotonic() - sent
    assert code == 130, proc.stderr.read()
    assert took < 1.0, f"{took:.2f} s from the signal to the exit"
    assert not Path(f"/proc/{compiler}").exists() or \
        "zombie" in Path(f"/proc/{compiler}/status").read_text().lower()
    assert not list((tmp_path / "cache").glob("*.so")), "a half-built library was kept"
