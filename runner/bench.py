"""`blocks bench`: time per control step, quoted as ratios from one run.

* no argument: a synthetic graph of ~80 small blocks, interpreted vs compiled;
* ``--plant``: the raw plant (MuJoCo steps per second, real-time factor);
* ``GRAPH``: the closed loop beside the same plant stepped alone with held commands.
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
    res.edge_where = [("<synthetic>", None)] * len(edges)
    return build(res)


def _time_sim(sim: Simulator, steps: int) -> float:
    sim.reset(0)
    sim.run(min(steps, 1000) * sim.graph.dt)  # warm up (and compile)
    sim.reset(0)
    t0 = time.perf_counter()
    sim.run(steps * sim.graph.dt, stop_on_boundary=False)
    return (time.perf_counter() - t0) / steps * 1e6


def _plant_alone(graph, steps: int) -> float:
    """The graph's own plant, read and advanced with held commands: the loop's floor."""
    nid = next(n for n in graph.nodes.values() if n.cls.is_boundary())
    plant = nid.cls(nid.params[0], nid.lanes, graph.dt)
    plant.reset(0)
    plant.in_buffer[:] = np.r_[np.array(plant.params.hip0), np.array(plant.params.knee0)]
    for _ in range(min(steps, 1000)):
        plant.read()
        plant.advance()
    plant.reset(0)
    t0 = time.perf_counter()
    for _ in range(steps):
        plant.read()
        plant.advance()
    return (time.perf_counter() - t0) / steps * 1e6


def bench(args) -> int:
    steps = args.steps
    if args.plant:
        import mujoco

        from oncilla_blocks.plant import OncillaPlant, PlantParams

        plant = OncillaPlant(PlantParams(), 1, 1e-3)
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
    if args.graph:
        from blocks import load

        graph = load(args.graph)
        sim = Simulator(graph, mode="compiled")
        # interleaved repeats, medians quoted: one slow repeat (a busy core) does not decide
        loops, alones = [], []
        for _ in range(3):
            loops.append(_time_sim(sim, steps))
            alones.append(_plant_alone(graph, steps))
        loop, alone = float(np.median(loops)), float(np.median(alones))
        print(f"{args.graph}: closed loop {loop:.1f} us/step ({sim.backend}), plant alone "
              f"{alone:.1f} us/step, ratio {loop / alone:.3f}x (medians of 3)")
        return 0
    graph = synthetic_graph()
    n_blocks = len(graph.nodes)
    interp = _time_sim(Simulator(graph, mode="interpreted"), min(steps, 2000))
    comp_sim = Simulator(graph, mode="compiled")
    comp = _time_sim(comp_sim, steps)
    print(f"synthetic graph, {n_blocks} blocks x 4 lanes: interpreted {interp:.1f} us/step, "
          f"compiled ({comp_sim.backend}) {comp:.2f} us/step, speed-up {interp / comp:.0f}x")
    return 0
