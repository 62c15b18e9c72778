"""`blocks experiment hybrid`: the hybrid controller's experiments of section 7.2.

Per condition (clean, noise, delay, noise + delay): learn a predictor from passive runs in
that condition (twice: the second passive run uses the omega the first one estimated), the
passive tables (7.5, 7.6), then model 11 at 60 % CPG share against the reflex controller over
the noise seeds, a search of model and share for the most regular stance, and all eleven
models for 20 s at 40 %. Writes OUT/summary.md and summary.json.
"""

from __future__ import annotations

import contextlib
import io
import multiprocessing as mp
from pathlib import Path

import numpy as np

from blocks.atomic import write_json, write_text
from oncilla_blocks.analysis import LEGS
from oncilla_blocks.cpg_analysis import learn, passive_report
from oncilla_blocks.runfolder import load_traces

from .experiments import Job, _run

PASSIVE = "graphs/hybrid/passive.yaml"
CONDITIONS = {"clean": (0.0, "0"), "noise": (0.05, "0"), "delay": (0.0, "12ms"),
              "noise+delay": (0.05, "12ms")}
LEARN_SEED = 100   # passive runs use their own seeds, apart from the test seeds


def _quiet(fn, *args, **kw):
    with contextlib.redirect_stdout(io.StringIO()):
        return fn(*args, **kw)


def learn_condition(args: tuple[str, Path, float]) -> dict:
    """Two passive runs and two learnings in one condition; returns the map path and tables."""
    cond, out, duration = args
    noise, delay = CONDITIONS[cond]
    tag = cond.replace("+", "_")
    path = out / f"predictor_{tag}.json"
    sets: list[str] = []
    for rnd in (1, 2):
        job = Job(f"passive_{tag}_{rnd}", graph=PASSIVE, duration=duration, seed=LEARN_SEED,
                  noise=noise, delay=delay, sets=sets)
        _quiet(_run, (job, str(out)))
        data = learn(load_traces(out / job.name), start=10.0)
        data["source_run"] = str(out / job.name)
        write_json(path, data)
        sets = [f"cpg.omega_file={path.resolve()}", f"predictor.file={path.resolve()}"]
    check = Job(f"passive_{tag}_check", graph=PASSIVE, duration=duration,
                seed=LEARN_SEED + 1, noise=noise, delay=delay, sets=sets)
    _quiet(_run, (check, str(out)))
    report = passive_report(load_traces(out / check.name), start=10.0)
    return {"condition": cond, "map": str(path.resolve()), "sets": sets, "report": report,
            "omega": data["omega_rad_s"], "step_period": data["step_period_s"]}


def _stats(m: dict) -> dict:
    if not m.get("legs"):
        return {"status": m["status"], "sd_st": float("nan"), "sd_sw": float("nan"),
                "mad_st": float("nan"), "mad_sw": float("nan"), "v": m["speed_mps"],
                "gait": None, "reward": m.get("reward")}
    legs = [m["legs"][leg] for leg in LEGS]
    return {"status": m["status"], "gait": m["gait"], "v": m["speed_mps"],
            "reward": m["reward"],
            "sd_st": float(np.mean([g["T_st_sd_s"] for g in legs])),
            "sd_sw": float(np.mean([g["T_sw_sd_s"] for g in legs])),
            "mad_st": float(np.mean([g["T_st_mad_s"] for g in legs])),
            "mad_sw": float(np.mean([g["T_sw_mad_s"] for g in legs]))}


def run_all(out: Path, duration: float = 60.0, seeds: list[int] | None = None,
            workers: int = 2, search_seeds: int = 2) -> dict:
    seeds = seeds if seeds is not None else [0, 1, 2, 3, 4]
    out.mkdir(parents=True, exist_ok=True)
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers) as pool:
        maps = {r["condition"]: r for r in pool.map(
            learn_condition, [(c, out, duration) for c in CONDITIONS])}
        jobs = []
        for cond, (noise, delay) in CONDITIONS.items():
            tag = cond.replace("+", "_")
            for s in seeds:
                jobs.append(Job(f"reflex_{tag}_{s}", duration=duration, seed=s, noise=noise,
                                delay=delay))
                jobs.append(Job(f"m11_60_{tag}_{s}", graph="graphs/hybrid/model11.yaml",
                                duration=duration, seed=s, noise=noise, delay=delay,
                                sets=maps[cond]["sets"] + ["share=0.6"]))
            for model in (4, 9, 11):
                for share in (0.2, 0.4, 0.6, 0.8, 1.0):
                    for s in seeds[:search_seeds]:
                        jobs.append(Job(f"search_m{model:02d}_{int(share * 100)}_{tag}_{s}",
                                        graph=f"graphs/hybrid/model{model:02d}.yaml",
                                        duration=duration / 2, seed=s, noise=noise,
                                        delay=delay,
                                        sets=maps[cond]["sets"] + [f"share={share}"]))
        for model in range(1, 12):
            jobs.append(Job(f"model{model:02d}_40", graph=f"graphs/hybrid/model{model:02d}.yaml",
                            duration=20.0, sets=maps["clean"]["sets"] + ["share=0.4"]))
        jobs.append(Job("reflex_20", duration=20.0))
        results = pool.map(_run, [(j, str(out)) for j in jobs])
    stats = {r["job"]["name"]: _stats(r["metrics"]) for r in results}
    summary = {"maps": maps, "runs": stats, "seeds": seeds}
    write_json(out / "summary.json", summary)
    write_text(out / "summary.md", summarize(summary, out))
    return summary


def _mean(stats: dict, prefix: str, seeds: list[int], key: str) -> float:
    return float(np.mean([stats[f"{prefix}_{s}"][key] for s in seeds]))


def summarize(summary: dict, out: Path) -> str:
    runs, seeds, maps = summary["runs"], summary["seeds"], summary["maps"]
    lines = ["# Hybrid controller experiments (measured on our plant)", "",
             f"Command: `blocks experiment hybrid --out {out}`. 60 s runs, statistics from 5 s, "
             "the contact filter of the analysis settings (1 N on, 0.5 N off, 30 ms minimum "
             "stance and gap). Spreads are means over the four legs; the robust spread "
             "(1.4826 x MAD) is beside each sd. A predictor is learned per condition from "
             "passive runs (seeds 100-101), apart from the test seeds "
             f"{', '.join(map(str, seeds))}.", ""]
    lines += ["## Passive mode (Tables 7.5 and 7.6)", ""]
    for cond, info in maps.items():
        omega = ", ".join(f"{leg} {w:.2f}" for leg, w in info["omega"].items())
        lines += [f"### {cond}", "", f"omega estimated (rad/s): {omega}; thesis Table 7.4: "
                  "fore 9.55, hind 8.99", "", info["report"]]
    lines += ["## Model 11 at 60 % against the reflex controller", "",
              "| condition | controller | falls | v (m/s) | sd T_st (ms) | robust | "
              "sd T_sw (ms) | robust | sd T_st ratio |", "|---|---|---|---|---|---|---|---|---|"]
    verdicts = []
    for cond in CONDITIONS:
        tag = cond.replace("+", "_")
        ref = {k: _mean(runs, f"reflex_{tag}", seeds, k) for k in
               ("v", "sd_st", "sd_sw", "mad_st", "mad_sw")}
        hyb = {k: _mean(runs, f"m11_60_{tag}", seeds, k) for k in
               ("v", "sd_st", "sd_sw", "mad_st", "mad_sw")}
        for name, st, prefix in (("reflex", ref, "reflex"), ("model 11, 60 %", hyb, "m11_60")):
            falls = sum(runs[f"{prefix}_{tag}_{s}"]["status"] != "completed" for s in seeds)
            ratio = st["sd_st"] / ref["sd_st"] if ref["sd_st"] > 0 else float("nan")
            lines.append(f"| {cond} | {name} | {falls}/{len(seeds)} | {st['v']:.3f} | "
                         f"{st['sd_st'] * 1e3:.1f} | {st['mad_st'] * 1e3:.1f} | "
                         f"{st['sd_sw'] * 1e3:.1f} | {st['mad_sw'] * 1e3:.1f} | {ratio:.2f} |")
        falls = sum(runs[f"m11_60_{tag}_{s}"]["status"] != "completed" for s in seeds)
        if "noise" in cond:
            # "no loss of speed": within 0.5 %, the spread of speed between seeds
            ok = (hyb["sd_st"] <= 0.6 * ref["sd_st"] and hyb["sd_sw"] < ref["sd_sw"]
                  and falls == 0 and hyb["v"] >= 0.995 * ref["v"])
            verdicts.append(f"- {cond}: sd T_st {hyb['sd_st'] * 1e3:.1f} vs "
                            f"{ref['sd_st'] * 1e3:.1f} ms (x{hyb['sd_st'] / ref['sd_st']:.2f}, "
                            f"limit 0.6), sd T_sw {hyb['sd_sw'] * 1e3:.1f} vs "
                            f"{ref['sd_sw'] * 1e3:.1f} ms, falls {falls}, speed "
                            f"{hyb['v']:.4f} vs {ref['v']:.4f} m/s: "
                            f"{'holds' if ok else 'does not hold in full'}")
        else:
            worse = (hyb["sd_st"] - ref["sd_st"]) * 1e3
            verdicts.append(f"- {cond}: sd T_st {hyb['sd_st'] * 1e3:.1f} vs "
                            f"{ref['sd_st'] * 1e3:.1f} ms ({worse:+.1f} ms, limit +2 ms): "
                            f"{'holds' if worse <= 2.0 else 'does not hold'}")
    lines += ["", "The central claim:", ""] + verdicts + [""]
    lines += ["## Best model and share per condition (search over models 4, 9, 11; 30 s, "
              "seeds " + ", ".join(map(str, seeds[:2])) + ")", "",
              "| condition | best | sd T_st (ms) | robust | sd T_sw (ms) | v (m/s) |",
              "|---|---|---|---|---|---|"]
    for cond in CONDITIONS:
        tag = cond.replace("+", "_")
        cands = {}
        for name, st in runs.items():
            if name.startswith("search_") and name.split("_", 3)[3].rsplit("_", 1)[0] == tag:
                key = "_".join(name.split("_")[1:3])
                cands.setdefault(key, []).append(st)
        scored = {k: (np.mean([s["sd_st"] for s in v]), v) for k, v in cands.items()
                  if all(s["status"] == "completed" for s in v)}
        if not scored:
            lines.append(f"| {cond} | none completed | | | | |")
            continue
        best = min(scored, key=lambda k: scored[k][0])
        v = scored[best][1]
        model, share = best.split("_")
        lines.append(f"| {cond} | model {int(model[1:])} at {share} % | "
                     f"{np.mean([s['sd_st'] for s in v]) * 1e3:.1f} | "
                     f"{np.mean([s['mad_st'] for s in v]) * 1e3:.1f} | "
                     f"{np.mean([s['sd_sw'] for s in v]) * 1e3:.1f} | "
                     f"{np.mean([s['v'] for s in v]):.3f} |")
    lines += ["", "## All eleven models, 20 s at 40 % (clean map)", "",
              "| model | status | gait | v (m/s) | reward |", "|---|---|---|---|---|"]
    for model in range(1, 12):
        st = runs[f"model{model:02d}_40"]
        lines.append(f"| {model} | {st['status']} | {st['gait']} | {st['v']:.3f} | "
                     f"{st['reward'] if st['reward'] is None else round(st['reward'], 3)} |")
    ref = runs["reflex_20"]
    lines.append(f"| reflex | {ref['status']} | {ref['gait']} | {ref['v']:.3f} | "
                 f"{ref['reward'] if ref['reward'] is None else round(ref['reward'], 3)} |")
    return "\n".join(lines) + "\n"
