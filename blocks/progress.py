"""Progress of a long run: on a terminal, a line as each phase starts (compile, analysis,
video) and a tqdm bar with rate and ETA while it steps; elsewhere (a log, CI, a pipe) one
line as each phase that took 2 s or more ends, so a short run or a failed one keeps stderr
for its error, one line; ``BLOCKS_PROGRESS=lines`` a line for every phase, ``off`` none,
``bar`` the terminal's. The run's ``time:`` line gives every phase's duration either way.
``Progress(terminal=False)`` (the Python API) shows only what BLOCKS_PROGRESS asks for."""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Callable, Iterator

LONG_S = 2.0   # off a terminal, a phase at least this long gets its line


class Progress:
    def __init__(self, label: str = "blocks run", stream=None, terminal: bool | None = None):
        """``terminal``: whether to draw for a terminal (default: whether ``stream`` is one;
        False for a caller that wants only what BLOCKS_PROGRESS asks for)."""
        self.label = label
        self.stream = stream or sys.stderr
        wanted = os.environ.get("BLOCKS_PROGRESS", "")
        tty = (hasattr(self.stream, "isatty") and self.stream.isatty() if terminal is None
               else terminal)
        self.mode = (wanted if wanted in ("off", "lines", "bar") else
                     "bar" if tty else "off" if terminal is False else "long")

    def _say(self, text: str) -> None:
        print(f"{self.label}: {text}", file=self.stream, flush=True)

    @contextlib.contextmanager
    def phase(self, text: str) -> Iterator[None]:
        start = time.perf_counter()
        if self.mode == "bar":
            self._say(f"{text} ...")
        yield
        self._ended(text, start)

    def _ended(self, text: str, start: float) -> None:
        seconds = time.perf_counter() - start
        if self.mode == "lines" or (self.mode == "long" and seconds >= LONG_S):
            self._say(f"{text}: {seconds:.1f} s")

    def steps(self, total: int, dt: float) -> tuple[Callable[[int], None], Callable[[], None]]:
        """(update(steps done), close()) for the stepping: a bar in simulated seconds."""
        if self.mode != "bar" or total <= 0:
            start = time.perf_counter()
            return (lambda done: None), (lambda: self._ended("stepping", start))
        from tqdm import tqdm

        # a refresh per chunk of 4096 steps: a few a second, cheap
        bar = tqdm(total=round(total * dt, 3), unit="s sim", file=self.stream,
                   desc=f"{self.label}: stepping", leave=False, mininterval=0, miniters=1,
                   bar_format="{desc} {bar} {n:.1f}/{total:.1f} s [{elapsed}<{remaining}, "
                              "{rate_fmt}]")

        def update(done: int) -> None:
            bar.update(round(done * dt, 3) - bar.n)

        return update, bar.close
