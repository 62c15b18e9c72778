"""`blocks bench`: time per control step, quoted as ratios from one run.

* no argument: a synthetic graph of ~80 small blocks, interpreted vs compiled;
* ``--plant``: the raw plant (MuJoCo steps per second, real-time factor);
* ``GRAPH``: the closed loop beside its floor, from one run: ``mj_step`` called from a
  Python loop and ``mujoco.rollout`` (MuJoCo stepping in C) replaying the loop's own
  controls, medians of interleaved repeats; and the compile times (empty caches, then hits);
* ``--chain N,N,...``: compile times of gain chains of N nodes, each in an empty cache.
"""

from __future__ import annotations

import time

import numpy as np

from blocks import Simulator, build
from blocks.loader import Resolved
from blocks.spec import EdgeSpec, GraphSpec, NodeSpec


def synthetic_graph(chains: int = 10, length: int = 8):
    """``chains`` x ``length`` blocks: sine -> logistic -> leaky -> gain -> sum ... (~80)."""
    nodes, edges = {}, []
    kinds = ["logistic", "leaky_integrator", "gain", "integrator", "sum", "product"]
    for c in range(chains):
        src = f"src{c}"
        nodes[src] = NodeSpec(type="sine", lanes=4, params={"frequency": 1.0 + c})
        prev = f"{src}.y"
        for k in range(length - 1):
            kind = kinds[k % len(kinds)]
            nid = f"b{c}_{k}"
            nodes[nid] = NodeSpec(type=kind, lanes=4)
            port = "a" if kind == "product" else "u"
            edges.append(EdgeSpec(**{"from": prev, "to": f"{nid}.{port}", "weight": 0.9}))
            if kind == "product":
                edges.append(EdgeSpec(**{"from": f"{src}.y", "to": f"{nid}.b"}))
            prev = f"{nid}.{'y'}"
    res = Resolved(spec=GraphSpec(nodes=nodes, edges=edges), file="<synthetic>")
    return build(res)


def chain_graph(n: int):
    """A chain of ``n`` nodes: a sine, then ``n - 1`` gains, each feeding the next."""
    nodes = {"src": NodeSpec(type="sine", params={"frequency": 1.0})}
    edges, prev = [], "src.y"
    for k in range(n - 1):
        nodes[f"g{k}"] = NodeSpec(type="gain", params={"k": 0.999})
        edges.append(EdgeSpec(**{"from": prev, "to": f"g{k}.u"}))
        prev = f"g{k}.y"
    return build(Resolved(spec=GraphSpec(nodes=nodes, edges=edges), file="<chain>"))


def _time_sim(sim: Simulator, steps: int) -> float:
    sim.reset(0)
    sim.run(min(steps, 1000) * sim.graph.dt)  # warm up (and compile)
    sim.reset(0)
    res = sim.run(steps * sim.graph.dt)
    if res.steps < steps:
        raise SystemExit(f"blocks bench: the run stopped after {res.steps} steps ({res.status}: "
                         f"{res.reason}); bench a graph that runs {steps} steps")
    return res.wall_s / steps * 1e6


def _plant_of(sim: Simulator):
    plants = [b for b in sim.blocks.values() if hasattr(b, "model") and hasattr(b, "data")]
    if not plants:
        raise SystemExit("blocks bench: the graph has no MuJoCo plant to compare with")
    return plants[0]


def _record_controls(sim: Simulator, steps: int) -> np.ndarray:
    """The closed loop's own d.ctrl at every step, stepped from Python (not timed)."""
    plant = _plant_of(sim)
    sim.reset(0)
    plant.begin(steps)
    controls = np.zeros((steps, plant.model.nu))
    rec = np.zeros((1, sim.plan.n_record))
    for k in range(steps):
        for block in sim.blocks.values():
            block.read()
        sim.step_once(k, rec, 0)
        for block in sim.blocks.values():
            block.advance()
        controls[k] = plant.data.ctrl
    return controls


def _replay(sim: Simulator, controls: np.ndarray) -> float:
    """Bare mj_step on the same model, replaying the same controls: the loop's floor."""
    import mujoco

    plant = _plant_of(sim)
    sim.reset(0)
    m, d = plant.model, plant.data
    ctrl, step = d.ctrl, mujoco.mj_step
    with plant.stepping():   # MuJoCo set as the closed loop runs it (profiling timers off)
        t0 = time.perf_counter()
        for u in controls:
            ctrl[:] = u
            step(m, d)
        return (time.perf_counter() - t0) / len(controls) * 1e6


def _rollout(sim: Simulator, controls: np.ndarray) -> float:
    """MuJoCo stepping the same controls in C (``mujoco.rollout``, one thread) from the same
    initial state and warm start: the physical floor of the loop."""
    import mujoco
    import mujoco.rollout

    plant = _plant_of(sim)
    sim.reset(0)
    m, d = plant.model, plant.data
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    x0 = np.zeros(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, x0, spec)
    warmstart = d.qacc_warmstart.copy()[None]
    state = np.zeros((1, len(controls), x0.size))
    sensors = np.zeros((1, len(controls), m.nsensordata))
    with plant.stepping():
        t0 = time.perf_counter()
        mujoco.rollout.rollout(m, d, x0[None], controls[None], initial_warmstart=warmstart,
                               state=state, sensordata=sensors)
        return (time.perf_counter() - t0) / len(controls) * 1e6


_COMPILE_PROBE = """
import sys, time, json
t0 = time.perf_counter()
from blocks import Simulator, load
if sys.argv[1].startswith("chain:"):
    from runner.bench import chain_graph
    graph = chain_graph(int(sys.argv[1][6:]))
else:
    graph = load(sys.argv[1], overlays=sys.argv[2:])
t1 = time.perf_counter()
sim = Simulator(graph)
t2 = time.perf_counter()
timing = sim.prepare()
print(json.dumps({"import_load_s": t1 - t0, "build_s": t2 - t1, **timing}))
"""


def _compile_times(graph_path: str, overlays=()) -> tuple[dict, dict]:
    """Compile the graph's step in a fresh process with an empty cache, then load it from
    that cache in another: (miss, hit) timings."""
    import json
    import os
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory(prefix="blocks-bench-") as cache:
        # numba's own cache (the plant's functions) empty too: a first run after the install
        env = {**os.environ, "BLOCKS_CACHE": cache, "NUMBA_CACHE_DIR": f"{cache}/numba"}
        out = []
        for _ in range(2):
            proc = subprocess.run([sys.executable, "-c", _COMPILE_PROBE, graph_path, *overlays],
                                  env=env, capture_output=True, text=True, check=True)
            out.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    return out[0], out[1]


def _compile_line(what: str, miss: dict, hit: dict) -> str:
    total = miss["step_compile_s"] + miss["loop_compile_s"]
    return (f"{what}: compile {total:.2f} s in an empty cache (step {miss['step_compile_s']:.2f}"
            f" s, cache {miss['step_cache']}; run loop {miss['loop_compile_s']:.2f} s, cache "
            f"{miss['loop_cache']}; graph build {miss['build_s']:.2f} s), then cache-hit load "
            f"{hit['step_compile_s'] + hit['loop_compile_s']:.3f} s (step {hit['step_cache']}, "
            f"loop {hit['loop_cache']})")


def _bench_graph(path: str, steps: int, overlays=(), repeats: int = 5) -> None:
    from blocks import load

    miss, hit = _compile_times(path, overlays)
    print(_compile_line(path, miss, hit), flush=True)
    sim = Simulator(load(path, overlays=overlays), mode="compiled")
    sim.prepare()
    controls = _record_controls(sim, steps)
    # interleaved repeats, their order alternated, medians quoted: one slow repeat (a busy
    # core) does not decide, and each ratio is taken within one repeat, between figures
    # measured seconds apart on the same machine state (this VM drifts by 10-20 % a minute)
    loops, replays, rollouts = [], [], []
    measures = [lambda: _time_sim(sim, steps), lambda: _replay(sim, controls),
                lambda: _rollout(sim, controls)]
    for r in range(repeats):
        order = (0, 1, 2) if r % 2 == 0 else (2, 1, 0)
        got = {k: measures[k]() for k in order}
        loops.append(got[0])
        replays.append(got[1])
        rollouts.append(got[2])
    loop, replay, roll = (float(np.median(v)) for v in (loops, replays, rollouts))
    to_roll = float(np.median(np.array(loops) / np.array(rollouts)))
    to_replay = float(np.median(np.array(loops) / np.array(replays)))
    how = "compiled loop" if sim.compiled_loop else "Python loop"
    print(f"{path}: closed loop {loop:.2f} us/step ({sim.backend}, {how}); mj_step from a "
          f"Python loop replaying its controls {replay:.2f} us/step; mujoco.rollout (C) "
          f"replaying them {roll:.2f} us/step; closed loop / rollout {to_roll:.3f}x, "
          f"closed loop / Python mj_step {to_replay:.3f}x (medians of {repeats} "
          f"interleaved repeats of {steps} steps; ratios within each repeat)")


def _bench_chains(sizes: list[int]) -> None:
    """Compile time against graph size: each chain in a fresh process and an empty cache."""
    for n in sizes:
        miss, hit = _compile_times(f"chain:{n}")
        print(_compile_line(f"chain of {n} nodes", miss, hit), flush=True)


def _bench_sweep(study: str, repeats: int) -> None:
    """Jobs per second of a study on 1 worker and on 2, alternated ``repeats`` times (this
    machine's speed drifts over minutes, so the ratio of medians of interleaved runs is quoted,
    as for the step benches)."""
    import tempfile

    from blocks.studies.sweep import sweep

    rates: dict[int, list[float]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory(prefix="blocks-bench-sweep-") as tmp:
        for r in range(repeats):
            for workers in ((1, 2) if r % 2 == 0 else (2, 1)):
                start = time.perf_counter()
                _, rows = sweep(study, out=f"{tmp}/{r}_{workers}", workers=workers,
                                progress=False)
                rates[workers].append(len(rows) / (time.perf_counter() - start))
                print(f"  repeat {r + 1}, {workers} worker(s): {rates[workers][-1]:.3f} jobs/s",
                      flush=True)
    one, two = float(np.median(rates[1])), float(np.median(rates[2]))
    print(f"{study}: 1 worker {one:.3f} jobs/s, 2 workers {two:.3f} jobs/s: {two / one:.2f}x "
          f"(medians of {repeats} interleaved repeats)")


def bench(args) -> int:
    steps = args.steps
    if getattr(args, "sweep", None):
        _bench_sweep(args.sweep, args.repeats)
        return 0
    if args.plant:   # the graph's own plant, bare mj_step (a MuJoCo plant has model/data)
        import mujoco

        from blocks import load
        from blocks.errors import UserError

        if not args.graph:
            raise UserError("--plant times a graph's plant: give the graph, e.g. blocks bench "
                            "graphs/reflex.yaml --plant", "--plant")
        graph = load(args.graph, overlays=getattr(args, "overlay", []))
        node = next((n for n in graph.nodes.values() if n.cls.is_boundary()), None)
        plant = node and node.cls(node.params[0], node.lanes, graph.dt)
        if not hasattr(plant, "model"):
            raise UserError("the graph has no MuJoCo plant to time", args.graph)
        plant.reset(0)
        m, d = plant.model, plant.data
        t0 = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(m, d)
        raw = (time.perf_counter() - t0) / steps
        print(f"plant: mj_step {raw * 1e6:.1f} us -> {1 / raw:,.0f} steps/s, "
              f"real-time factor {m.opt.timestep / raw:.0f}x "
              f"(timestep {m.opt.timestep * 1e3:g} ms)")
        return 0
    if getattr(args, "chain", None):
        _bench_chains(args.chain)
        return 0
    if args.graph:
        _bench_graph(args.graph, steps, getattr(args, "overlay", []), max(9, args.repeats))
        return 0
    graph = synthetic_graph()
    n_blocks = len(graph.nodes)
    interp = _time_sim(Simulator(graph, mode="interpreted"), min(steps, 2000))
    comp_sim = Simulator(graph, mode="compiled")
    comp = _time_sim(comp_sim, steps)
    print(f"synthetic graph, {n_blocks} blocks x 4 lanes: interpreted {interp:.1f} us/step, "
          f"compiled ({comp_sim.backend}) {comp:.2f} us/step, speed-up {interp / comp:.0f}x")
    return 0
