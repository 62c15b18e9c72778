"""The execution plan shared by both modes: where every value lives and how inputs are formed.

* Signals of fusable nodes are named ``node.port[lane]``; boundary outputs live in their
  block's ``out_buffer``.
* ``S`` (one float64 array) holds every block state and every delay line.
* A delay line of k steps on an edge is a ring of k slots per destination lane: at step n the
  consumer reads slot n % k (written at step n - k) and the source's current value is written
  back to the same slot at the end of the step. Until it fills, it reads the edge's ``init``.
* ``W`` holds one standard normal draw per step for every lane of every block that asks for
  ``randn``; it is drawn from the run's seed in chunks, identically in both modes.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass, field

from .block import Block
from .graph import EdgeInst, Graph, NodeInst

Ref = tuple[str, str, int]  # node, port, lane


@dataclass
class Term:
    """One weighted edge into one lane of an input."""

    src: Ref
    weight: float
    ring: int | None   # S index of this lane's ring base, when delayed
    steps: int


@dataclass
class Plan:
    graph: Graph
    fused: list[str]                    # fusable node ids in output order
    boundary: list[str]                 # boundary node ids
    state_index: dict[Ref, int] = field(default_factory=dict)
    state_init: list[float] = field(default_factory=list)
    out_index: dict[Ref, int] = field(default_factory=dict)   # boundary output -> buffer index
    in_index: dict[Ref, int] = field(default_factory=dict)    # boundary input -> buffer index
    noise_col: dict[tuple[str, int], int] = field(default_factory=dict)
    rings: list[tuple[EdgeInst, int, int]] = field(default_factory=list)  # edge, lane, S base
    record: list[tuple[str, str]] = field(default_factory=list)  # recorded node.port
    record_col: dict[Ref, int] = field(default_factory=dict)
    _ring_base: dict = field(default_factory=dict)  # (edge id, lane) -> S index of its ring

    def inputs_of(self, nid: str, port: str, lane: int) -> list[Term]:
        terms = []
        for e in self.graph.edges:
            if e.dst == nid and e.dst_port == port:
                ring = self._ring_base.get((id(e), lane))
                terms.append(Term((e.src, e.src_port, e.lane_src[lane]), e.weight, ring,
                                  e.delay_steps))
        return terms

    def node(self, nid: str) -> NodeInst:
        return self.graph.nodes[nid]

    @property
    def n_noise(self) -> int:
        return len(self.noise_col)

    @property
    def n_record(self) -> int:
        return len(self.record_col)


def signal_names(graph: Graph) -> list[str]:
    return [f"{nid}.{p}" for nid, n in graph.nodes.items() for p in n.cls.outputs]


def make_plan(graph: Graph, record_patterns: list[str] | tuple[str, ...] = ()) -> Plan:
    fused = [nid for nid in graph.order if not graph.nodes[nid].cls.is_boundary()]
    boundary = [nid for nid in graph.order if graph.nodes[nid].cls.is_boundary()]
    plan = Plan(graph, fused, boundary)
    for nid in fused:
        node = graph.nodes[nid]
        cls: type[Block] = node.cls
        for sname, init in cls.state.items():
            for lane in range(node.lanes):
                value = getattr(node.params[lane], init) if isinstance(init, str) else init
                plan.state_index[(nid, sname, lane)] = len(plan.state_init)
                plan.state_init.append(float(value))
        needs_noise = "randn" in cls.kernel_args("output") + cls.kernel_args("update")
        for lane in range(node.lanes if needs_noise else 0):
            plan.noise_col[(nid, lane)] = len(plan.noise_col)
    for nid in boundary:
        node = graph.nodes[nid]
        for table, ports in ((plan.out_index, node.cls.outputs), (plan.in_index,
                                                                  node.cls.inputs)):
            offset = 0
            for pname, port in ports.items():
                for lane in range(node.port_lanes(port)):
                    table[(nid, pname, lane)] = offset
                    offset += 1
    for e in graph.edges:
        if e.delay_steps:
            for lane in range(len(e.lane_src)):
                base = len(plan.state_init)
                plan.state_init.extend([float(e.init)] * e.delay_steps)
                plan._ring_base[(id(e), lane)] = base
                plan.rings.append((e, lane, base))
    names = signal_names(graph)
    for pattern in record_patterns:
        hits = [n for n in names if fnmatch.fnmatchcase(n, pattern)]
        for name in hits:
            nid, port = name.split(".", 1)
            if (nid, port) in plan.record:
                continue
            plan.record.append((nid, port))
            node = graph.nodes[nid]
            for lane in range(node.port_lanes(node.cls.outputs[port])):
                plan.record_col[(nid, port, lane)] = len(plan.record_col)
    return plan


def unmatched_patterns(graph: Graph, patterns) -> list[str]:
    names = signal_names(graph)
    return [p for p in patterns if not any(fnmatch.fnmatchcase(n, p) for n in names)]
