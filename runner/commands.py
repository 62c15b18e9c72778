"""Descending commands (issue 14): run a commanded graph, read commanded against measured
speed and the gait per window, and draw the two figures of docs/img/.

    python -m runner.commands figures [--out docs/img]   # the two PNGs (seed 0, clean)
    python -m runner.commands check GRAPH [--set K=V ...] [--duration S] [--seed N]
                                        [--noise X] [--sensor-delay D] [--window S]
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from oncilla_blocks.analysis import (
    LEGS,
    AnalysisError,
    Settings,
    contact_from_force,
    edges,
    gait_label,
    leg_stats,
    phase_lags,
)

# the patterns of the gaits the commands select (lags of FR, HL, HR after FL, in cycles)
PATTERNS = {"trot": {"FL-FR": 0.5, "FL-HL": 0.5, "FL-HR": 0.0},
            "walk": {"FL-FR": 0.5, "FL-HL": 0.75, "FL-HR": 0.25}}
LABELS = {"trot": ("trot", "walking trot"), "walk": ("lateral-sequence walk",)}
GAIT_CODES = {0.0: "trot", 1.0: "walk"}   # the gait schedule's values (commands.GaitGains)


@dataclass
class Run:
    t: np.ndarray
    x: np.ndarray              # trunk x [m]
    contact: np.ndarray        # bool, samples x legs
    speed_cmd: np.ndarray | None
    gait_cmd: np.ndarray | None
    status: str
    dt: float
    traces: dict


def simulate(graph: str, sets: list[str] = (), duration: float = 30.0, seed: int = 0,
             noise: float = 0.0, sensor_delay: str = "0") -> Run:
    """Step a graph in this process (the compiled loop; one simulator per structure, kept by
    the sweep's worker cache), recording what the plant's profile records and the commands."""
    from blocks.profile import profile_of

    from .run import RunOptions, prepare
    from .sweep import _simulator

    _, g = prepare(RunOptions(graph=graph, sets=list(sets), noise=noise,
                              sensor_delay=sensor_delay))
    plant, profile = profile_of(g)
    record = profile.records(g, plant) + [p for p in ("speed.y", "gait.y")
                                          if p.split(".")[0] in g.nodes]
    sim = _simulator(g, record)
    sim.reset(seed)
    r = sim.run(duration)
    t = np.arange(r.steps) * g.dt
    contact = contact_from_force(r.traces[f"{plant}.foot_force"], g.dt, Settings())
    return Run(t, r.traces[f"{plant}.trunk_pos"][:, 0], contact, r.traces.get("speed.y"),
               r.traces.get("gait.y"), r.status, g.dt, dict(r.traces))


def speed_over(run: Run, a: float, b: float) -> float:
    """Mean forward speed between t = a and t = b [m/s]."""
    i, j = np.searchsorted(run.t, [a, b])
    j = min(j, len(run.t) - 1)
    return float((run.x[j] - run.x[i]) / (run.t[j] - run.t[i]))


def moving_speed(run: Run, width: float = 2.0) -> np.ndarray:
    """Forward speed over the last ``width`` seconds at every sample (nan before)."""
    k = int(round(width / run.dt))
    v = np.full(len(run.x), np.nan)
    v[k:] = (run.x[k:] - run.x[:-k]) / (k * run.dt)
    return v


def gait_over(run: Run, a: float, b: float) -> tuple[str, dict[str, float], float]:
    """Hildebrand label, phase lags and mean duty factor between t = a and t = b."""
    w = (run.t >= a) & (run.t < b)
    c = run.contact[w]
    try:
        duty = float(np.mean([leg_stats(c[:, i], run.dt).duty_factor for i in range(4)]))
        lags = phase_lags(c)
    except AnalysisError:
        return "none", {}, float("nan")
    return gait_label(lags, duty), lags, duty


def lag_error(lags: dict[str, float], gait: str) -> float:
    """Largest circular distance of the lags from the gait's pattern [cycles]."""
    if not lags:
        return float("inf")
    return max(abs((lags[k] - v + 0.5) % 1.0 - 0.5) for k, v in PATTERNS[gait].items())


def settle_time(run: Run, t_cmd: float, target: float, tol: float = 0.1,
                width: float = 2.0, hold: float = 5.0) -> float:
    """Seconds after t_cmd until the speed over the last ``width`` s stays within tol of
    target for ``hold`` s (inf if never): the trailing window starts after the command."""
    v = moving_speed(run, width)
    ok = np.abs(v - target) <= tol * target
    t_end = run.t[-1]
    for i in np.where((run.t >= t_cmd + width) & ok)[0]:
        j = np.searchsorted(run.t, min(run.t[i] + hold, t_end))
        if ok[i:j + 1].all():
            return float(run.t[i] - t_cmd)
    return math.inf


def switch_time(run: Run, t_cmd: float, gait: str, width: float = 3.0, step: float = 0.25,
                until: float | None = None) -> float:
    """Seconds after t_cmd until the gait in a sliding window of ``width`` s carries the
    label of ``gait`` and stays so until ``until`` (the next command; inf if never)."""
    end = run.t[-1] if until is None else until
    starts = np.arange(t_cmd, end - width + 1e-9, step)
    good = [gait_over(run, a, a + width)[0] in LABELS[gait] for a in starts]
    for k in range(len(starts)):
        if all(good[k:]):
            return float(starts[k] + width - t_cmd)
    return math.inf


def touchdowns(run: Run) -> list[np.ndarray]:
    return [run.t[edges(run.contact[:, i])[0]] for i in range(4)]


def figure_speed(run: Run, path: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(run.t, run.speed_cmd, "k--", lw=1.2, label="commanded")
    ax.plot(run.t, moving_speed(run, 1.0), lw=1.0, label="measured (1 s window)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("forward speed [m/s]")
    ax.set_title(title, fontsize=9)
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def figure_gait(run: Run, path: Path, title: str, width: float = 3.0) -> None:
    """Stance bars per leg (Hildebrand's footfall diagram), the gait command and the label of
    each window."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 3.6))
    order = ["HL", "FL", "HR", "FR"]          # the lateral sequence reads top to bottom
    for row, leg in enumerate(order):
        c = run.contact[:, LEGS.index(leg)]
        td, lo = edges(c)
        if c[0]:
            td = np.r_[0, td]
        if c[-1]:
            lo = np.r_[lo, len(c) - 1]
        ax.broken_barh([(run.t[a], run.t[b] - run.t[a]) for a, b in zip(td, lo, strict=False)],
                       (row - 0.35, 0.7), color="0.3")
    for a in np.arange(0.0, run.t[-1] - width + 1e-9, width):
        label = gait_over(run, a, a + width)[0]
        short = {"walking trot": "w. trot", "lateral-sequence walk": "LS walk",
                 "diagonal-sequence walk": "DS walk"}.get(label, label)
        ax.text(a + width / 2, 3.75, short, ha="center", fontsize=7)
        ax.axvline(a, color="0.85", lw=0.5)
    if run.gait_cmd is not None:
        switches = np.where(np.diff(run.gait_cmd) != 0)[0] + 1
        for i in switches:
            ax.axvline(run.t[i], color="tab:red", lw=1.5)
            ax.text(run.t[i], -0.95, f"-> {GAIT_CODES.get(float(run.gait_cmd[i]), '?')}",
                    color="tab:red", fontsize=8)
    ax.set_yticks(range(4), order)
    ax.set_ylim(-1.1, 4.1)
    ax.set_xlabel("t [s]  (bars: stance; label: Hildebrand gait of each 3 s window)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m runner.commands")
    sub = p.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("figures")
    f.add_argument("--out", default="docs/img")
    c = sub.add_parser("check")
    c.add_argument("graph")
    c.add_argument("--set", action="append", default=[])
    c.add_argument("--duration", type=float, default=30.0)
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--noise", type=float, default=0.0)
    c.add_argument("--sensor-delay", default="0")
    c.add_argument("--window", type=float, default=5.0)
    a = p.parse_args(argv)
    if a.cmd == "check":
        run = simulate(a.graph, a.set, a.duration, a.seed, a.noise, a.sensor_delay)
        print(f"status {run.status}")
        for s in np.arange(0.0, run.t[-1] - a.window + 1e-9, a.window):
            label, lags, duty = gait_over(run, s, s + a.window)
            cmd = "" if run.speed_cmd is None else \
                f" cmd {float(np.mean(run.speed_cmd[(run.t >= s) & (run.t < s + a.window)])):.3f}"
            lag = " ".join(f"{v:.2f}" for v in lags.values())
            print(f"{s:5.1f}-{s + a.window:5.1f} s  v {speed_over(run, s, s + a.window):.3f}"
                  f"{cmd}  {label:22s} duty {duty:.2f} lags {lag}")
        return 0
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    return figures(out)


def figures(out: Path) -> int:
    raise NotImplementedError


if __name__ == "__main__":
    sys.exit(main())
