"""Stepping a graph: reset(seed), then one control step at a time, in either mode.

Per control step n (t = n * dt): every boundary block ``read()``s its outputs; the controller
step (fused or interpreted) computes all outputs in topological order, updates every state,
writes the boundary inputs, pushes the delay lines and records; every boundary block then
``advance()``s (a plant applies its commands and steps its physics ``substeps`` times).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .compile import compile_step
from .graph import Graph
from .interpret import InterpretedStep
from .plan import make_plan

NOISE_CHUNK = 4096


@dataclass
class RunResult:
    status: str                      # completed, fell, error, interrupted
    reason: str
    steps: int
    dt: float
    traces: dict[str, np.ndarray] = field(default_factory=dict)
    wall_s: float = 0.0

    @property
    def duration_s(self) -> float:
        return self.steps * self.dt


class Simulator:
    def __init__(self, graph: Graph, mode: str = "compiled", record=(), use_numba: bool = True):
        if mode not in ("compiled", "interpreted"):
            raise ValueError(f"mode must be compiled or interpreted, not {mode!r}")
        self.graph = graph
        self.mode = mode
        self.plan = make_plan(graph, record)
        self.blocks = {nid: graph.nodes[nid].cls(graph.nodes[nid].params[0],
                                                  graph.nodes[nid].lanes, graph.dt)
                       for nid in self.plan.boundary}
        if mode == "compiled":
            self.step_fn, self.source, self.backend = compile_step(self.plan, use_numba)
        else:
            self.step_fn, self.source, self.backend = InterpretedStep(self.plan), "", "python"
        self._buffers = tuple(buf for nid in self.plan.boundary
                              for buf in (self.blocks[nid].out_buffer,
                                          self.blocks[nid].in_buffer))
        self.reset(0)

    def reset(self, seed: int) -> None:
        """Initial states, empty delay lines, boundary blocks reset: bit-reproducible runs."""
        self.seed = int(seed)
        self.S = np.array(self.plan.state_init, dtype=np.float64)
        self.rng = np.random.default_rng(self.seed)
        self.W = np.zeros((NOISE_CHUNK, self.plan.n_noise))
        self.n = 0
        for i, block in enumerate(self.blocks.values()):
            block.reset(self.seed + 7919 * i)

    def run(self, duration: float, stop_on_boundary: bool = True) -> RunResult:
        """Step for ``duration`` seconds; Ctrl-C and boundary stops keep what was recorded."""
        dt = self.graph.dt
        steps = int(round(duration / dt))
        rec = np.full((steps, self.plan.n_record), np.nan)
        blocks = list(self.blocks.values())
        step, S, bufs = self.step_fn, self.S, self._buffers
        status, reason, done = "completed", "", 0
        start = time.perf_counter()
        try:
            for k in range(steps):
                n = self.n
                wrow = n % NOISE_CHUNK
                if wrow == 0 and self.plan.n_noise:
                    self.W = self.rng.standard_normal((NOISE_CHUNK, self.plan.n_noise))
                for block in blocks:
                    block.read()
                step(n, n * dt, S, self.W, wrow, rec, k, *bufs)
                done = k + 1
                self.n = n + 1
                for block in blocks:
                    why = block.advance()
                    if why and stop_on_boundary:
                        status, reason = why, block.stop_reason
                if status != "completed":
                    break
        except KeyboardInterrupt:
            status, reason = "interrupted", "stopped by the user (Ctrl-C)"
        except (FloatingPointError, ZeroDivisionError, OverflowError, ValueError) as exc:
            status, reason = "error", f"{type(exc).__name__}: {exc}"
        wall = time.perf_counter() - start
        traces = self._traces(rec[:done])
        for nid, block in self.blocks.items():
            traces.update({f"{nid}.{k}": v for k, v in block.extra_traces().items()})
        return RunResult(status, reason, done, dt, traces, wall)

    def _traces(self, rec: np.ndarray) -> dict[str, np.ndarray]:
        out = {}
        for nid, port in self.plan.record:
            cols = [c for (n, p, _), c in self.plan.record_col.items() if (n, p) == (nid, port)]
            data = rec[:, cols]
            out[f"{nid}.{port}"] = data[:, 0] if len(cols) == 1 else data
        return out

    def close(self) -> None:
        for block in self.blocks.values():
            block.close()
