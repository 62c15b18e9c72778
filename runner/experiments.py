"""`blocks experiment reflex`: every reflex-controller experiment of chapter 7 in one command.

Runs experiment A, the start-pose check, D/E/F and C over seeds, B, the liftoff-inhibition
ablations, the obstacle and the ramp, each as an ordinary run folder under OUT, then writes
OUT/summary.md (and summary.json) with the figures beside the thesis's claims.
"""

from __future__ import annotations

import contextlib
import io
import json
import multiprocessing as mp
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from blocks.atomic import write_json, write_text
from oncilla_blocks.analysis import LEGS

from .analyze import analyze_run
from .run import RunOptions, execute

REFLEX = "graphs/reflex.yaml"
NOLOAD = "graphs/reflex_noload.yaml"


@dataclass
class Job:
    name: str
    graph: str = REFLEX
    duration: float = 60.0
    seed: int = 0
    noise: float = 0.0
    delay: str = "0"
    terrain: str | None = None
    sets: list[str] = field(default_factory=list)
    video: bool = False
    window: tuple[float, float | None] | None = None


def _run(args: tuple[Job, str]) -> dict:
    job, out = args
    opts = RunOptions(graph=job.graph, duration=job.duration, seed=job.seed,
                      out=f"{out}/{job.name}", sets=job.sets, noise=job.noise,
                      sensor_delay=job.delay, terrain=job.terrain, video=job.video)
    with contextlib.redirect_stdout(io.StringIO()):
        folder, _ = execute(opts)
        if job.window:
            analyze_run(folder, job.window)
    metrics = json.loads((folder / "metrics.json").read_text())
    with np.load(folder / "traces.npz") as tr:
        x, pitch = tr["trunk_pos"][:, 0], tr["trunk_rpy"][:, 1]
        extra = {"x": x[::100].tolist(), "pitch": pitch[::100].tolist()}
    return {"job": job.__dict__, "metrics": metrics, "series": extra}


def start_poses(n: int) -> list[list[str]]:
    """Seeded random start poses: hips anywhere in +-12 deg, each leg in stance or liftoff."""
    poses = []
    for seed in range(n):
        rng = np.random.default_rng(1000 + seed)
        while True:
            stance = rng.random(4) < 0.5
            if 2 <= stance.sum() <= 3:
                break
        hip = np.round(rng.uniform(-12, 12, 4), 1)
        knee = np.where(stance, 65.0, 75.0)
        lanes = dict(zip(LEGS, stance.astype(float), strict=True))
        poses.append([f"hip0={hip.tolist()}", f"knee0={knee.tolist()}",
                      "in_stance={" + ", ".join(f"{k}: {v}" for k, v in lanes.items()) + "}",
                      "in_swing={" + ", ".join(f"{k}: {1 - v}" for k, v in lanes.items()) + "}"])
    return poses


def jobs(duration: float, seeds: list[int], poses: int) -> list[Job]:
    out = [Job("A", video=True)]
    out += [Job(f"start{i}", duration=8.0, sets=s, window=(3.0, None))
            for i, s in enumerate(start_poses(poses))]
    out.append(Job("start_thesis", duration=8.0, window=(3.0, None)))
    for s in seeds:
        out += [Job(f"D{s}", seed=s, noise=0.05), Job(f"E{s}", seed=s, delay="12ms"),
                Job(f"F{s}", seed=s, noise=0.05, delay="12ms"),
                Job(f"C{s}", graph=NOLOAD, seed=s, noise=0.05, delay="12ms")]
    out.append(Job("B", graph=NOLOAD))
    for edge in ("inh_ipsi", "inh_contra"):
        out += [Job(f"no_{edge}", sets=[f"{edge}.weight=0"]),
                Job(f"no_{edge}_F", sets=[f"{edge}.weight=0"], noise=0.05, delay="12ms")]
    for h in ("0.035", "0.045"):
        for w in ("1", "0"):
            cm = round(float(h) * 100, 1)
            out.append(Job(f"obstacle{cm}_st{w}", duration=30.0, terrain="obstacle",
                           sets=[f"stumbling.w={w}", f"plant.obstacle_height={h}"],
                           video=(h == "0.035" and w == "1")))
            out.append(Job(f"obstacle{cm}_st{w}_F", duration=30.0, terrain="obstacle",
                           noise=0.05, delay="12ms",
                           sets=[f"stumbling.w={w}", f"plant.obstacle_height={h}"]))
    for vr in ("1", "0"):
        for nz in (0.0, 0.05):
            out.append(Job(f"ramp_vr{vr}_n{int(nz * 100)}", terrain="ramp", noise=nz,
                           sets=[f"vestibular.w={vr}"], video=(vr == "1" and nz == 0.0)))
    for j in out:
        if j.duration == 60.0:
            j.duration = duration
    return out


def run_all(out: Path, duration: float = 60.0, seeds: list[int] | None = None,
            poses: int = 5, workers: int = 2) -> dict[str, dict]:
    todo = jobs(duration, seeds if seeds is not None else [0, 1, 2, 3, 4], poses)
    out.mkdir(parents=True, exist_ok=True)
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers) as pool:
        results = pool.map(_run, [(j, str(out)) for j in todo])
    by_name = {r["job"]["name"]: r for r in results}
    write_json(out / "summary.json", by_name)
    write_text(out / "summary.md", summarize(by_name, out))
    return by_name


# -- the summary ------------------------------------------------------------------------------
def _sd(m: dict, leg: str, key: str = "T_st") -> float:
    return m["legs"][leg][f"{key}_sd_s"] if m.get("legs") else float("nan")


def _row(name: str, m: dict) -> str:
    if not m.get("legs"):
        return (f"| {name} | {m['status']} {m.get('fall_time_s') or ''} | "
                f"{m['speed_mps']:.3f} | n/a | n/a | n/a | n/a |")
    lag = m["phase_lag"]
    tst = " / ".join(f"{m['legs'][leg]['T_st_mean_s']:.3f}±{_sd(m, leg):.3f}" for leg in LEGS)
    tsw = " / ".join(f"{m['legs'][leg]['T_sw_mean_s']:.3f}±{_sd(m, leg, 'T_sw'):.3f}"
                     for leg in LEGS)
    duty = " / ".join(f"{m['legs'][leg]['duty_factor']:.2f}" for leg in LEGS)
    return (f"| {name} | {m['status']}, {m['gait']} | {m['speed_mps']:.3f} | {tst} | {tsw} | "
            f"{duty} | {lag['FL-FR']:.2f} / {lag['FL-HL']:.2f} / {lag['FL-HR']:.2f} |")


HEADER = ("| run | status, gait | v (m/s) | T_st FL/FR/HL/HR (s) | T_sw FL/FR/HL/HR (s) | "
          "duty FL/FR/HL/HR | lag FL-FR / FL-HL / FL-HR |\n|---|---|---|---|---|---|---|")


def _trot(m: dict) -> bool:
    return bool(m.get("gait")) and "trot" in m["gait"]


def _obstacle_stats(r: dict) -> str:
    x = np.array(r["series"]["x"])
    t = np.arange(len(x)) * 0.1
    m = r["metrics"]
    i0 = int(np.argmax(x > 0.3))
    crossed = bool((x > 0.9).any())
    took = f"{t[int(np.argmax(x > 0.9))] - t[i0]:.1f} s" if crossed else "never"
    return f"{m['status']} | {x[-1]:.2f} m | {took}"


def summarize(res: dict[str, dict], out: Path) -> str:
    def m(name: str) -> dict:
        return res[name]["metrics"]

    seeds = sorted(int(k[1:]) for k in res if k.startswith("D") and k[1:].isdigit())
    lines = ["# Reflex controller experiments (measured on our plant)", "",
             f"Command: `blocks experiment reflex --out {out}`. Stance and swing times use the "
             "contact filter of the analysis settings: on above 1 N, off below 0.5 N, stances "
             "and gaps shorter than 30 ms removed; statistics over 5 s to the end.", "",
             "## A, B and the disturbances D (5 % noise), E (12 ms delay), F (both), C (B + both)",
             "", HEADER]
    for name in ["A", "B"] + [f"{c}{s}" for c in "DEFC" for s in seeds]:
        lines.append(_row(name, m(name)))
    lines += ["", "Claims (thesis / issue) and what holds here:", ""]
    a = m("A")
    lines.append(f"- A: no fall {a['status'] == 'completed'}; speed {a['speed_mps']:.3f} m/s "
                 f"(>= 0.10: {a['speed_mps'] >= 0.10}; thesis 0.086); gait {a['gait']}; "
                 f"FL-HR {a['phase_lag']['FL-HR']:.2f}, FL-FR {a['phase_lag']['FL-FR']:.2f}; "
                 "duty " + ", ".join(f"{a['legs'][g]['duty_factor']:.2f}" for g in LEGS))
    for cond, limit_f, limit_h in (("D", 0.03, 0.03), ("E", 0.03, 0.03), ("F", 0.08, 0.03)):
        runs = [m(f"{cond}{s}") for s in seeds]
        falls = sum(r["status"] != "completed" for r in runs)
        trots = sum(_trot(r) for r in runs)
        fore = max(_sd(r, g) for r in runs for g in ("FL", "FR"))
        hind = max(_sd(r, g) for r in runs for g in ("HL", "HR"))
        verdict = "holds" if fore <= limit_f and hind <= limit_h else "does not hold"
        lines.append(f"- {cond}: falls {falls}/{len(runs)}, trots {trots}/{len(runs)}; worst sd "
                     f"of T_st fore {fore:.3f} s (limit {limit_f}), hind {hind:.3f} s "
                     f"(limit {limit_h}): {verdict}")
    cs = [m(f"C{s}") for s in seeds]
    lines.append(f"- B: gait {m('B')['gait']}, speed {m('B')['speed_mps']:.3f} m/s vs A "
                 f"{a['speed_mps']:.3f}. C: falls {sum(r['status'] != 'completed' for r in cs)}"
                 f"/{len(cs)} (the thesis: C falls).")
    starts = [k for k in res if k.startswith("start")]
    ok = [k for k in starts if _trot(m(k))]
    lines += ["", "## The trot emerges by itself (analysis window 3-8 s)", "",
              f"{len(ok)}/{len(starts)} start poses trot within 3 s: " +
              ", ".join(f"{k}: {m(k)['gait']}" for k in sorted(starts)), ""]
    lines += ["## Ablations of the liftoff inhibition", "", HEADER]
    for k in ("no_inh_ipsi", "no_inh_ipsi_F", "no_inh_contra", "no_inh_contra_F", "A", "F0"):
        lines.append(_row(k, m(k)))
    lines += ["", "## Obstacle (across the left legs' path at x = 0.45 m)", "",
              "| run | status | final x | trunk 0.3 -> 0.9 m took |", "|---|---|---|---|"]
    for k in sorted(k for k in res if k.startswith("obstacle")):
        lines.append(f"| {k} | {_obstacle_stats(res[k])} |")
    lines += ["", "## Ramp 10 % up, flat, 10 % down", "",
              "| run | status | final x | mean pitch on the climb | on the descent |",
              "|---|---|---|---|---|"]
    for k in sorted(k for k in res if k.startswith("ramp")):
        x = np.array(res[k]["series"]["x"])
        p = np.array(res[k]["series"]["pitch"])
        up, down = (x > 0.8) & (x < 1.4), (x > 2.5) & (x < 3.1)
        lines.append(f"| {k} | {m(k)['status']} | {x[-1]:.2f} m | "
                     f"{p[up].mean() if up.any() else float('nan'):.2f} deg | "
                     f"{p[down].mean() if down.any() else float('nan'):.2f} deg |")
    _ramp_figure(res, out)
    lines += ["", "![pitch on the ramp](ramp_pitch.png)", ""]
    return "\n".join(lines) + "\n"


def _ramp_figure(res: dict[str, dict], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
    for k in sorted(k for k in res if k.startswith("ramp")):
        x, p = np.array(res[k]["series"]["x"]), np.array(res[k]["series"]["pitch"])
        axes[0 if "_n0" in k else 1].plot(x, p, label=k)
    for ax, title in zip(axes, ("clean", "5 % noise"), strict=True):
        ax.set_ylabel("pitch (deg)")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=8)
        for edge in (0.45, 1.65, 2.15, 3.35):
            ax.axvline(edge, color="grey", lw=0.5)
    axes[1].set_xlabel("trunk x (m): climb 0.45-1.65, top 1.65-2.15, descent 2.15-3.35")
    fig.savefig(out / "ramp_pitch.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
