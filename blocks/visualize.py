"""Graph diagrams: .dot (Graphviz), .mmd (Mermaid), .png/.svg (matplotlib, no Graphviz needed).

Nodes are grouped by kind (free text) in columns: in the order a domain package prefers
(``prefer_kind_order``), then in order of first appearance; each kind gets a colour of the
palette. Excitatory edges are solid, inhibitory ones (negative weight, or into a port
declared ``inhibitory``) dashed red; delays are written on their edges.
"""

from __future__ import annotations

import io
from pathlib import Path

from .graph import EdgeInst, Graph

PALETTE = ("#9ecae1", "#c6dbef", "#a1d99b", "#e5e5e5", "#fdae6b", "#bcbddc", "#fc9272",
           "#dadaeb", "#fdd0a2", "#c7e9c0", "#fbb4ae", "#decbe4")
_PREFERRED: list[list[str]] = []     # columns of kinds, as domain packages prefer them


def prefer_kind_order(columns: list[list[str]]) -> None:
    """Declare diagram columns: each a list of kinds drawn in the same column, left to right."""
    known = {k for col in _PREFERRED for k in col}
    _PREFERRED.extend([k for k in col if k not in known] for col in columns)


def _columns(graph: Graph) -> dict[str, int]:
    """Kind -> column: preferred columns first, then other kinds in order of appearance."""
    kinds = list(dict.fromkeys(graph.nodes[nid].cls.kind for nid in graph.order))
    out: dict[str, int] = {}
    used = [col for col in _PREFERRED if any(k in kinds for k in col)]
    for i, col in enumerate(used):
        out.update({k: i for k in col if k in kinds})
    for kind in kinds:
        if kind not in out:
            out[kind] = max(out.values(), default=-1) + 1
    return out


def _colors(graph: Graph) -> dict[str, str]:
    order = [k for col in _PREFERRED for k in col]
    order += [k for k in dict.fromkeys(n.cls.kind for n in graph.nodes.values())
              if k not in order]
    return {k: PALETTE[i % len(PALETTE)] for i, k in enumerate(order)}


def inhibitory(graph: Graph, e: EdgeInst) -> bool:
    return e.weight < 0 or graph.nodes[e.dst].cls.inputs[e.dst_port].inhibitory


def _edge_label(graph: Graph, e: EdgeInst) -> str:
    parts = [f"{e.src_port}→{e.dst_port}"]
    if e.weight not in (1.0, -1.0):
        parts.append(f"w={e.weight:g}")
    if e.delay_steps:
        parts.append(f"{e.delay_steps * graph.dt * 1e3:g} ms")
    if e.name:
        parts.append(e.name)
    return ", ".join(parts)


def to_dot(graph: Graph) -> str:
    colors = _colors(graph)
    lines = ["digraph G {", "  rankdir=LR; node [shape=box, style=filled, fontname=Helvetica];"]
    by_kind: dict[str, list[str]] = {}
    for nid, n in graph.nodes.items():
        by_kind.setdefault(n.cls.kind, []).append(nid)
    for kind, ids in by_kind.items():
        lines.append(f'  subgraph "cluster_{kind}" {{ label="{kind}";')
        for nid in ids:
            n = graph.nodes[nid]
            lanes = f" x{n.lanes}" if n.lanes > 1 else ""
            lines.append(f'    "{nid}" [label="{nid}\\n{n.cls.type_name}{lanes}", '
                         f'fillcolor="{colors[kind]}"];')
        lines.append("  }")
    for e in graph.edges:
        style = ', style=dashed, color="#c0392b", arrowhead=tee' if inhibitory(graph, e) else ""
        lines.append(f'  "{e.src}" -> "{e.dst}" [label="{_edge_label(graph, e)}"{style}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def to_mermaid(graph: Graph) -> str:
    lines = ["flowchart LR"]
    for kind in dict.fromkeys(n.cls.kind for n in graph.nodes.values()):
        lines.append(f"  subgraph {kind}")
        lines += [f"    {nid}[\"{nid}<br/>{n.cls.type_name}\"]"
                  for nid, n in graph.nodes.items() if n.cls.kind == kind]
        lines.append("  end")
    for e in graph.edges:
        arrow = "-.->" if inhibitory(graph, e) else "-->"
        lines.append(f"  {e.src} {arrow}|{_edge_label(graph, e)}| {e.dst}")
    return "\n".join(lines) + "\n"


def _layout(graph: Graph) -> dict[str, tuple[float, float]]:
    columns = _columns(graph)
    cols: dict[int, list[str]] = {}
    for nid in graph.order:
        cols.setdefault(columns[graph.nodes[nid].cls.kind], []).append(nid)
    pos = {}
    for col, ids in cols.items():
        for row, nid in enumerate(ids):
            pos[nid] = (col * 3.0, -(row - (len(ids) - 1) / 2.0) * 1.4)
    return pos


def draw(graph: Graph, fmt: str) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    pos = _layout(graph)
    colors = _colors(graph)
    xs = [p[0] for p in pos.values()]
    ys = [p[1] for p in pos.values()]
    fig, ax = plt.subplots(figsize=(2.2 * (max(xs) - min(xs) + 4) / 3 + 2,
                                    0.8 * (max(ys) - min(ys) + 3) + 1))
    half_w, half_h = 0.95, 0.38
    pairs: dict[tuple[str, str], int] = {}
    for e in graph.edges:
        key = (e.src, e.dst)
        k = pairs.get(key, 0)
        pairs[key] = k + 1
        (x0, y0), (x1, y1) = pos[e.src], pos[e.dst]
        inh = inhibitory(graph, e)
        rad = 0.15 + 0.12 * k if e.src != e.dst else 0.0
        start, end = (x0 + half_w, y0), (x1 - half_w, y1)
        if x1 < x0:  # feedback: leave from the bottom, arrive at the bottom, curve below
            rad = -(0.35 + 0.05 * k)
            start, end = (x0, y0 - half_h), (x1, y1 - half_h)
        arrow = FancyArrowPatch(start, end,
                                connectionstyle=f"arc3,rad={rad}",
                                arrowstyle="-[" if inh else "-|>", mutation_scale=9,
                                color="#c0392b" if inh else "#555555",
                                linestyle="--" if inh else "-", lw=0.9, alpha=0.8)
        ax.add_patch(arrow)
        if e.delay_steps:
            ax.text((x0 + x1) / 2, (y0 + y1) / 2 + 0.12,
                    f"{e.delay_steps * graph.dt * 1e3:g} ms", fontsize=6, color="#1f4e79",
                    ha="center")
    for nid, (x, y) in pos.items():
        n = graph.nodes[nid]
        ax.add_patch(FancyBboxPatch((x - half_w, y - half_h), 2 * half_w, 2 * half_h,
                                    boxstyle="round,pad=0.02",
                                    fc=colors[n.cls.kind], ec="#333333",
                                    lw=0.8))
        lanes = f" ×{n.lanes}" if n.lanes > 1 else ""
        ax.text(x, y + 0.09, nid, ha="center", va="center", fontsize=8, weight="bold")
        ax.text(x, y - 0.17, n.cls.type_name + lanes, ha="center", va="center", fontsize=6)
    headings: dict[int, list[str]] = {}
    for kind, col in _columns(graph).items():
        headings.setdefault(col, []).append(kind.replace("_", " "))
    for col, kinds in headings.items():
        ax.text(col * 3.0, max(ys) + 1.0, " / ".join(kinds), ha="center", fontsize=9,
                style="italic", color="#444444")
    ax.plot([], [], color="#555555", label="excitatory")
    ax.plot([], [], color="#c0392b", linestyle="--", label="inhibitory")
    ax.legend(loc="lower right", fontsize=7)
    ax.set_xlim(min(xs) - 1.5, max(xs) + 1.5)
    ax.set_ylim(min(ys) - 2.5, max(ys) + 1.5)  # room for feedback arcs below
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(graph.resolved.spec.description or graph.resolved.file, fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=130, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def write_diagram(graph: Graph, out: Path) -> None:
    from blocks.atomic import write_bytes

    suffix = out.suffix.lower()
    if suffix == ".dot":
        data = to_dot(graph).encode()
    elif suffix == ".mmd":
        data = to_mermaid(graph).encode()
    elif suffix in (".png", ".svg"):
        data = draw(graph, suffix[1:])
    else:
        raise ValueError(f"{out}: the diagram must end in .svg, .png, .dot or .mmd")
    write_bytes(out, data)
