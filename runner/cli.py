"""The `blocks` command: validate, visualize, list, schema, run, analyze, compare, bench,
view, render. User mistakes print one located line each and exit 2, without a traceback."""

from __future__ import annotations

import argparse
import json
import os
import sys

# offscreen rendering needs its GL backend chosen before mujoco is first imported
os.environ.setdefault("MUJOCO_GL", "egl")
from pathlib import Path

from blocks.block import PLUGIN_ENV
from blocks.errors import GraphError
from oncilla_blocks.analysis import AnalysisError

EXIT_USER = 2


def _cmd_validate(args) -> int:
    from blocks import load

    failed = 0
    for path in args.files:
        try:
            load(path)
            print(f"{path}: ok")
        except GraphError as exc:
            failed += 1
            for problem in exc.problems:
                print(problem, file=sys.stderr)
    return EXIT_USER if failed else 0


def _cmd_visualize(args) -> int:
    from blocks import load
    from blocks.visualize import write_diagram

    if Path(args.out).suffix.lower() not in (".svg", ".png", ".dot", ".mmd"):
        print(f"blocks visualize: {args.out}: the diagram must end in .svg, .png, .dot or .mmd",
              file=sys.stderr)
        return EXIT_USER
    graph = load(args.file)
    write_diagram(graph, Path(args.out))
    print(f"wrote {args.out}")
    return 0


def _cmd_list(args) -> int:
    from blocks.block import registry

    for name, cls in sorted(registry().items()):
        if args.type and args.type != name:
            continue
        doc = (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""
        print(f"{name}  [{cls.kind}]  {doc}")
        for title, ports in (("in", cls.inputs), ("out", cls.outputs)):
            for pname, p in ports.items():
                extra = " (synapse: sums edges)" if p.summing else ""
                lanes = f" x{p.lanes}" if p.lanes else ""
                print(f"    {title:3} {pname}{lanes} [{p.unit}] range {p.range}{extra}")
        for pname, f in cls.Params.model_fields.items():
            print(f"    param {pname} = {f.default!r}  {f.description or ''}")
    return 0


def _cmd_schema(args) -> int:
    from blocks.spec import json_schema

    text = json.dumps(json_schema(), indent=2)
    if args.out:
        from blocks.atomic import write_text

        write_text(args.out, text + "\n")
    else:
        print(text)
    return 0


def _cmd_run(args) -> int:
    from .run import RunOptions, execute

    opts = RunOptions(graph=args.graph, duration=args.duration, seed=args.seed, out=args.out,
                      sets=args.set or [], record=args.record or [], noise=args.noise,
                      sensor_delay=args.sensor_delay, terrain=args.terrain, mode=args.mode,
                      video=args.video, report=not args.no_report)
    out, run = execute(opts)
    print(f"{run['status']}: {run['duration_s']:.2f} s simulated in {run['wall_s']:.2f} s "
          f"({run['backend']}) -> {out}")
    tm = run.get("timing", {})
    phases = [(k[:-2].replace("_", " "), v) for k, v in tm.items() if k.endswith("_s")]
    print("  time: " + ", ".join(f"{k} {v:.2f} s" for k, v in phases)
          + f" (step cache {tm.get('step_cache')}, loop cache {tm.get('loop_cache')})")
    if run["reason"]:
        print(f"  {run['reason']}")
    metrics_path = out / "metrics.json"
    if metrics_path.exists():
        m = json.loads(metrics_path.read_text())
        print(f"  distance {m['distance_m']:.3f} m, speed {m['speed_mps']:.3f} m/s, "
              f"gait {m.get('gait')}, reward {m.get('reward')}")
    return 0 if run["status"] in ("completed", "fell") else 1


def _cmd_analyze(args) -> int:
    from .analyze import analyze_run

    window = None
    if args.window:
        a, _, b = args.window.partition(":")
        window = (float(a or 0.0), float(b) if b else None)
    m = analyze_run(args.run_dir, window)
    print(json.dumps({k: m[k] for k in ("status", "speed_mps", "gait", "disp", "stab", "harm",
                                        "reward")}, indent=1))
    return 0


def _cmd_compare(args) -> int:
    from oncilla_blocks.thesis import TABLES, table_7_2

    from .analyze import compare

    thesis = None
    if args.thesis:
        if args.thesis not in TABLES:
            print(f"--thesis: unknown table '{args.thesis}'; choose from "
                  f"{', '.join(TABLES)}", file=sys.stderr)
            return EXIT_USER
        thesis = table_7_2(TABLES[args.thesis])
    print(compare([Path(d) for d in args.run_dirs], thesis,
                  Path(args.out) if args.out else None), end="")
    return 0


def _cmd_bench(args) -> int:
    from .bench import bench

    return bench(args)


def _cmd_experiment(args) -> int:
    from . import experiments, hybrid_experiments

    seeds = [int(s) for s in args.seeds.split(",")] if args.seeds else None
    module = experiments if args.name == "reflex" else hybrid_experiments
    out = args.out or f"runs/experiments/{args.name}"
    args.out = out
    module.run_all(Path(out), duration=args.duration, seeds=seeds, workers=args.workers)
    print(Path(args.out, "summary.md").read_text())
    return 0


def _cmd_learn_predictor(args) -> int:
    from blocks.atomic import write_json
    from oncilla_blocks.cpg_analysis import THESIS_OMEGA, learn
    from oncilla_blocks.runfolder import load_traces

    data = learn(load_traces(args.run_dir), start=args.start, bins=args.bins,
                 smooth=args.smooth, margin=args.margin, load_ratio=args.load_ratio)
    data["source_run"] = str(args.run_dir)
    write_json(args.output, data)
    from oncilla_blocks.report import phase_map

    figure = phase_map(data, Path(args.output).with_suffix(".png"))
    print(f"wrote {args.output} and {figure} ({args.bins} bins, smoothing {args.smooth}; sigma "
          f"{data['sigma']:.3f}, Table 7.4: 0.35)")
    print(f"leg  step period (s)  omega (rad/s, x{args.margin:g})  thesis omega (Table 7.4)")
    for (leg, omega), thesis in zip(data["omega_rad_s"].items(), THESIS_OMEGA, strict=True):
        print(f"{leg}   {data['step_period_s'][leg]:.3f}            {omega:.3f}"
              f"                {thesis:.3f}")
    print("in-sample correlation of the map with the reflex motoneurons:")
    for leg, per in data["in_sample_correlation"].items():
        print(f"  {leg}: " + ", ".join(f"{m} {v:.3f}" for m, v in per.items()))
    return 0


def _cmd_cpg_report(args) -> int:
    from oncilla_blocks.cpg_analysis import passive_report
    from oncilla_blocks.runfolder import load_traces

    print(passive_report(load_traces(args.run_dir), start=args.start), end="")
    return 0


def _cmd_render(args) -> int:
    from oncilla_blocks.render import render_run

    path = render_run(Path(args.run_dir), Path(args.output), fps=args.fps)
    print(f"wrote {path}")
    return 0


def _cmd_view(args) -> int:
    from oncilla_blocks.render import view

    return view(args.target)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="blocks", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("validate", help="check graph files; one line per problem")
    s.add_argument("files", nargs="+")
    s.set_defaults(fn=_cmd_validate)

    s = sub.add_parser("visualize", help="draw a graph (.svg, .png, .dot, .mmd)")
    s.add_argument("file")
    s.add_argument("-o", "--out", required=True)
    s.set_defaults(fn=_cmd_visualize)

    s = sub.add_parser("list", help="block types with their ports and parameters")
    s.add_argument("type", nargs="?")
    s.set_defaults(fn=_cmd_list)

    s = sub.add_parser("schema", help="JSON Schema of the graph file format")
    s.add_argument("-o", "--out")
    s.set_defaults(fn=_cmd_schema)

    s = sub.add_parser("run", help="step a graph and write a run folder")
    s.add_argument("graph")
    s.add_argument("--duration", type=float, default=10.0, help="seconds (default 10)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--out", help="run folder (default runs/GRAPH-TIME)")
    s.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="node.param=V, edge_name.weight=V or constant=V; repeatable")
    s.add_argument("--record", action="append", metavar="PATTERN",
                   help="signals to record, e.g. 'psi.*' or '*.psi'; repeatable")
    s.add_argument("--noise", type=float, default=0.0,
                   help="white noise on sensors and commands, as a share of each range")
    s.add_argument("--sensor-delay", default="0", help="delay from sensors, e.g. 12ms")
    s.add_argument("--terrain", choices=("flat", "ramp", "obstacle"))
    s.add_argument("--mode", choices=("compiled", "interpreted"), default="compiled")
    s.add_argument("--video", action="store_true", help="also render walk.mp4")
    s.add_argument("--no-report", action="store_true",
                   help="metrics only: skip the report's figures (faster)")
    s.set_defaults(fn=_cmd_run)

    s = sub.add_parser("analyze", help="recompute metrics and figures of a run folder")
    s.add_argument("run_dir")
    s.add_argument("--window", help="analysis window A:B in seconds")
    s.set_defaults(fn=_cmd_analyze)

    s = sub.add_parser("compare", help="side-by-side table of runs")
    s.add_argument("run_dirs", nargs="+")
    s.add_argument("--thesis", help="add a thesis column, e.g. 7.2A")
    s.add_argument("-o", "--out", help="also write the table (markdown) here")
    s.set_defaults(fn=_cmd_compare)

    s = sub.add_parser("bench", help="microseconds per step: modes, plant, closed loop")
    s.add_argument("graph", nargs="?")
    s.add_argument("--plant", action="store_true", help="the raw plant alone")
    s.add_argument("--steps", type=int, default=20000)
    s.set_defaults(fn=_cmd_bench)

    s = sub.add_parser("experiment", help="run a chapter-7 experiment set and summarise it")
    s.add_argument("name", choices=("reflex", "hybrid"))
    s.add_argument("--out", help="default runs/experiments/NAME")
    s.add_argument("--duration", type=float, default=60.0, help="flat-ground runs (s)")
    s.add_argument("--seeds", help="comma-separated noise seeds (default 0,1,2,3,4)")
    s.add_argument("--workers", type=int, default=2)
    s.set_defaults(fn=_cmd_experiment)

    s = sub.add_parser("learn-predictor", help="learn the CPG's motoneuron map from a "
                                               "passive run (records cpg.phase, *.psi, mu_gc.mu)")
    s.add_argument("run_dir")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--start", type=float, default=10.0, help="ignore the run before (s)")
    s.add_argument("--bins", type=int, default=64)
    s.add_argument("--smooth", type=int, default=1, help="circular moving average (bins)")
    s.add_argument("--margin", type=float, default=1.1,
                   help="omega = margin x 2 pi / step period (default 1.1, FEASIBILITY.md)")
    s.add_argument("--load-ratio", type=float, default=0.95,
                   help="sigma = ratio x omega / mean stance GRF (default 0.95)")
    s.set_defaults(fn=_cmd_learn_predictor)

    s = sub.add_parser("cpg-report", help="Tables 7.5 and 7.6 from a passive run")
    s.add_argument("run_dir")
    s.add_argument("--start", type=float, default=10.0)
    s.set_defaults(fn=_cmd_cpg_report)

    s = sub.add_parser("render", help="replay a run folder offscreen into a video")
    s.add_argument("run_dir")
    s.add_argument("-o", "--output", default="walk.mp4")
    s.add_argument("--fps", type=int, default=30)
    s.set_defaults(fn=_cmd_render)

    s = sub.add_parser("view", help="MuJoCo's interactive viewer on a model or a run")
    s.add_argument("target", nargs="?", default="flat")
    s.set_defaults(fn=_cmd_view)
    for s in sub.choices.values():   # every command may load graphs, so every one takes plugins
        s.add_argument("--plugin", action="append", default=[], metavar="MODULE_OR_FILE",
                       help="block module to load: a module on sys.path or a .py file; "
                            f"repeatable (also ${PLUGIN_ENV}, {os.pathsep}-separated)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        from blocks.block import load_plugins

        load_plugins(args.plugin)
        return args.fn(args)
    except GraphError as exc:
        for problem in exc.problems:
            print(problem, file=sys.stderr)
        return EXIT_USER
    except (FileNotFoundError, AnalysisError) as exc:
        print(f"blocks {args.command}: {exc}", file=sys.stderr)
        return EXIT_USER
