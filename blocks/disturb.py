"""Disturbances applied to a resolved graph, so experiments need no edited graph file.

Both act on the edges at the boundary (the plant): ``add_noise`` puts a seeded white
Gaussian ``noise`` node on every wired boundary output (sensors) and in front of every
boundary input (commands), with sd = share x the port's nominal range; ``add_delay`` gives
every edge leaving a boundary node a transport delay (sensors to interneurons).
"""

from __future__ import annotations

from .block import registry
from .errors import UserError
from .loader import Resolved, check_delay
from .spec import EdgeSpec, NodeSpec, is_finite_number


def _boundary_nodes(res: Resolved) -> dict[str, type]:
    types = registry()
    return {nid: types[n.type] for nid, n in res.spec.nodes.items()
            if n.type in types and types[n.type].is_boundary()}


def add_delay(res: Resolved, delay: str | float) -> None:
    """The same transport delay on every edge leaving a boundary node (--sensor-delay); a
    delay that does not fit the graph is blamed on --sensor-delay."""
    try:
        check_delay(delay)
    except ValueError as exc:
        raise UserError(str(exc), "--sensor-delay") from None
    boundary = _boundary_nodes(res)
    spec = res.spec
    for i, e in enumerate(spec.edges):
        if e.from_.split(".")[0] in boundary:
            spec.edges[i] = e.set_key("delay", delay, ("--sensor-delay", None))


def _splice_noise(res: Resolved, bid: str, pname: str, port, share: float,
                  outgoing: bool) -> None:
    """Put a noise node on a boundary port: after an output (sensor) or before an input."""
    spec = res.spec
    end = f"{bid}.{pname}"
    key = "from_" if outgoing else "to"
    wired = [i for i, e in enumerate(spec.edges) if getattr(e, key) == end]
    if not wired:
        return
    nid, n = f"noise_{bid}_{pname}", 2
    while nid in spec.nodes:  # the graph's own node of that name stays as it is
        nid, n = f"noise_{bid}_{pname}_{n}", n + 1
    where = ("--noise", None)
    spec.nodes[nid] = NodeSpec(type="noise", lanes=port.lanes or 1,
                               params={"sd": share * (port.range[1] - port.range[0])})
    res.node_where[nid] = where
    for i in wired:
        spec.edges[i] = spec.edges[i].model_copy(
            update={key: f"{nid}.y" if outgoing else f"{nid}.u"})
    link = {"from": end, "to": f"{nid}.u"} if outgoing else {"from": f"{nid}.y", "to": end}
    spec.edges.append(EdgeSpec(**link).located(where))


def add_noise(res: Resolved, share: float) -> None:
    """Noise of ``share`` x range on every wired sensor and every command."""
    if not (is_finite_number(share) and 0.0 <= share <= 1.0):
        raise UserError(f"a share of each port's range from 0 to 1, got {share!r}", "--noise")
    if share <= 0:
        return
    for bid, cls in _boundary_nodes(res).items():
        for pname, port in cls.outputs.items():
            _splice_noise(res, bid, pname, port, share, outgoing=True)
        for pname, port in cls.inputs.items():
            _splice_noise(res, bid, pname, port, share, outgoing=False)
