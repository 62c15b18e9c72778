"""Disturbances applied to a resolved graph, so experiments need no edited graph file.

Both act on the edges at the boundary (the plant): ``add_noise`` puts a seeded white
Gaussian ``noise`` node on every wired boundary output (sensors) and in front of every
boundary input (commands), with sd = share x the port's nominal range; ``add_delay`` gives
every edge leaving a boundary node a transport delay (sensors to interneurons).
"""

from __future__ import annotations

from .block import registry
from .loader import Resolved
from .spec import EdgeSpec, NodeSpec


def _boundary_nodes(res: Resolved) -> dict[str, type]:
    types = registry()
    return {nid: types[n.type] for nid, n in res.spec.nodes.items()
            if n.type in types and types[n.type].is_boundary()}


def add_delay(res: Resolved, delay: str | float) -> None:
    boundary = _boundary_nodes(res)
    spec = res.spec
    for i, e in enumerate(spec.edges):
        if e.from_.split(".")[0] in boundary:
            spec.edges[i] = e.model_copy(update={"delay": delay})


def _noise_node(res: Resolved, nid: str, lanes: int, sd: float, where) -> None:
    res.spec.nodes[nid] = NodeSpec(type="noise", lanes=lanes, params={"sd": sd})
    res.node_where[nid] = where


def add_noise(res: Resolved, share: float) -> None:
    """Noise of ``share`` x range on every wired sensor and every command."""
    if share <= 0:
        return
    spec = res.spec
    for bid, cls in _boundary_nodes(res).items():
        where = res.node_where.get(bid, (res.file, None))
        for pname, port in cls.outputs.items():
            src = f"{bid}.{pname}"
            users = [i for i, e in enumerate(spec.edges) if e.from_ == src]
            if not users:
                continue
            nid = f"noise_{bid}_{pname}"
            _noise_node(res, nid, port.lanes or 1, share * (port.range[1] - port.range[0]),
                        where)
            for i in users:
                spec.edges[i] = spec.edges[i].model_copy(update={"from_": f"{nid}.y"})
            spec.edges.append(EdgeSpec(**{"from": src, "to": f"{nid}.u"}))
            res.edge_where.append(where)
            res.edge_key_lines.append({})
        for pname, port in cls.inputs.items():
            dst = f"{bid}.{pname}"
            drivers = [i for i, e in enumerate(spec.edges) if e.to == dst]
            if not drivers:
                continue
            nid = f"noise_{bid}_{pname}"
            _noise_node(res, nid, port.lanes or 1, share * (port.range[1] - port.range[0]),
                        where)
            for i in drivers:
                spec.edges[i] = spec.edges[i].model_copy(update={"to": f"{nid}.u"})
            spec.edges.append(EdgeSpec(**{"from": f"{nid}.y", "to": dst}))
            res.edge_where.append(where)
            res.edge_key_lines.append({})
