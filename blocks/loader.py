"""Graph files -> one resolved GraphSpec: ``extends``, removals, overrides, ``--set``, constants.

Merge rules for a file that ``extends:`` a base:

* ``dt``, ``description``: replaced when given.
* ``constants``, ``lanes``, ``groups``, ``maps``, ``roles``: merged key by key; ``requires``:
  the union.
* ``nodes``: a new id adds a node; an existing id merges into it (``type``/``lanes`` replaced,
  ``params`` merged key by key); ``id: null`` removes the node and every edge touching it.
* ``remove_edges``: drops base edges, named by ``name`` or as ``'a.x -> b.y'``.
* ``edges``: a named edge replaces the base edge of that name; an unnamed one replaces the
  base edge with the same ``from``/``to``; any other edge is added (so two edges of one file
  may share a from/to pair, e.g. through different lane maps).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from .errors import GraphError, Problem, suggest
from .spec import EdgeSpec, GraphSpec, NodeSpec
from .yamlsafe import LineDict, LineList, load_yaml

Where = tuple[str, int | None]


@dataclass
class Resolved:
    """A graph after extends/overrides, with the file and line every piece came from."""

    spec: GraphSpec
    file: str
    node_where: dict[str, Where] = field(default_factory=dict)
    param_where: dict[tuple[str, str], Where] = field(default_factory=dict)
    edge_where: list[Where] = field(default_factory=list)
    edge_key_lines: list[dict[str, int]] = field(default_factory=list)
    files: list[str] = field(default_factory=list)


def where_edge_key(res: Resolved, i: int, key: str) -> Where:
    """The line of one key of edge i (e.g. its 'map:'), else the edge's own line."""
    file, line = res.edge_where[i] if i < len(res.edge_where) else (res.file, None)
    lines = res.edge_key_lines[i] if i < len(res.edge_key_lines) else {}
    return file, lines.get(key, line)


def edge_key(edge: EdgeSpec) -> str:
    return f"{edge.from_} -> {edge.to}"


def _line_of(raw: Any, loc: tuple) -> int | None:
    """The line of the deepest part of ``loc`` found in a LineDict/LineList tree."""
    line = getattr(raw, "line", None)
    node = raw
    for part in loc:
        if isinstance(node, LineDict) and part in node:
            line = node.key_lines.get(part, line)
            node = node[part]
        elif isinstance(node, LineList) and isinstance(part, int) and part < len(node):
            line = node.item_lines[part]
            node = node[part]
        else:
            break
    return line


_FIELD_NAMES = {
    "graph": list(GraphSpec.model_fields) ,
    "node": list(NodeSpec.model_fields),
    "edge": ["from", *[f for f in EdgeSpec.model_fields if f != "from_"]],
}


def _pydantic_problems(exc: ValidationError, raw: LineDict, file: str) -> list[Problem]:
    problems = []
    for err in exc.errors():
        loc = tuple(err["loc"])
        where = ".".join(str(p) for p in loc)
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            section = ("edge" if loc[:1] == ("edges",) else
                       "node" if loc[:1] == ("nodes",) and len(loc) == 3 else "graph")
            msg = f"unknown key '{loc[-1]}'{suggest(loc[-1], _FIELD_NAMES[section])}"
        elif err["type"] == "missing":
            msg = f"missing required key '{loc[-1]}'"
        # union errors repeat once per member type; one message per location is enough
        if any(p.line == _line_of(raw, loc) and where in p.message for p in problems):
            continue
        problems.append(Problem(file, _line_of(raw, loc), f"{where}: {msg}"))
    return problems


def _load_one(path: Path) -> tuple[GraphSpec, LineDict]:
    raw = load_yaml(path)
    try:
        return GraphSpec.model_validate(dict(raw)), raw
    except ValidationError as exc:
        raise GraphError(_pydantic_problems(exc, raw, str(path))) from None


def _key_lines(raw: LineDict, i: int) -> dict[str, int]:
    item = raw.get("edges", [])[i] if isinstance(raw.get("edges"), LineList) else None
    return dict(item.key_lines) if isinstance(item, LineDict) else {}


def _where_of(raw: LineDict, *loc) -> int | None:
    return _line_of(raw, loc)


def resolve(path: str | Path, sets: list[str] | None = None,
            _chain: tuple[Path, ...] = ()) -> Resolved:
    """Load ``path`` with its ``extends`` chain, then apply ``--set`` overrides."""
    path = Path(path).resolve() if _chain else Path(path)
    real = path.resolve()
    if real in _chain:
        cycle = " -> ".join(str(p) for p in (*_chain, real))
        raise GraphError([Problem(str(path), None, f"'extends' forms a cycle: {cycle}")])
    spec, raw = _load_one(path)
    file = str(path)
    if spec.extends:
        base_path = real.parent / spec.extends
        if not base_path.exists():
            raise GraphError([Problem(file, _where_of(raw, "extends"),
                                      f"extends: no such file '{spec.extends}'")])
        res = resolve(base_path, None, (*_chain, real))
        _overlay(res, spec, raw, file)
    else:
        res = Resolved(spec=spec.model_copy(update={"extends": None}), file=file)
        for nid in spec.nodes:
            res.node_where[nid] = (file, _where_of(raw, "nodes", nid))
            for pname in (spec.nodes[nid].params if spec.nodes[nid] else {}):
                res.param_where[(nid, pname)] = (file, _where_of(raw, "nodes", nid, "params",
                                                                  pname))
        res.edge_where = [(file, _where_of(raw, "edges", i)) for i in range(len(spec.edges))]
        res.edge_key_lines = [_key_lines(raw, i) for i in range(len(spec.edges))]
        problems = [Problem(file, _where_of(raw, "nodes", nid), f"node '{nid}': null removes a "
                                                                "base node, but there is no base")
                    for nid, n in spec.nodes.items() if n is None]
        if spec.remove_edges:
            problems.append(Problem(file, _where_of(raw, "remove_edges"),
                                    "remove_edges needs a base graph ('extends:')"))
        if problems:
            raise GraphError(problems)
        res.spec.nodes = {k: v for k, v in spec.nodes.items() if v is not None}
    res.files.insert(0, file) if not _chain else res.files.append(file)
    res.file = file
    if sets:
        apply_sets(res, sets)
    return res


def _overlay(res: Resolved, spec: GraphSpec, raw: LineDict, file: str) -> None:
    base = res.spec
    problems: list[Problem] = []
    fields = spec.model_fields_set
    for name in ("dt", "description"):
        if name in fields:
            setattr(base, name, getattr(spec, name))
    for name in ("constants", "lanes", "groups", "maps", "roles"):
        getattr(base, name).update(getattr(spec, name))
    base.requires += [r for r in spec.requires if r not in base.requires]
    for nid, node in spec.nodes.items():
        line = _where_of(raw, "nodes", nid)
        if node is None:
            if nid not in base.nodes:
                problems.append(Problem(file, line, f"node '{nid}': cannot remove, the base has "
                                                    f"no such node{suggest(nid, base.nodes)}"))
                continue
            del base.nodes[nid]
            keep = [i for i, e in enumerate(base.edges)
                    if e.from_.split(".")[0] != nid and e.to.split(".")[0] != nid]
            base.edges = [base.edges[i] for i in keep]
            res.edge_where = [res.edge_where[i] for i in keep]
            res.edge_key_lines = [res.edge_key_lines[i] for i in keep]
            continue
        if nid in base.nodes:
            old = base.nodes[nid]
            update = {k: getattr(node, k) for k in node.model_fields_set if k != "params"}
            merged = old.model_copy(update=update)
            merged.params = {**old.params, **node.params}
            base.nodes[nid] = merged
        else:
            base.nodes[nid] = node
            res.node_where[nid] = (file, line)
        for pname in node.params:
            res.param_where[(nid, pname)] = (file, _where_of(raw, "nodes", nid, "params", pname))
    for i, ref in enumerate(spec.remove_edges):
        idx = _find_edge(base.edges, ref)
        if idx is None:
            known = [e.name for e in base.edges if e.name] + [edge_key(e) for e in base.edges]
            problems.append(Problem(file, _where_of(raw, "remove_edges", i),
                                    f"remove_edges: no base edge '{ref}'{suggest(ref, known)}"))
            continue
        del base.edges[idx]
        del res.edge_where[idx]
        del res.edge_key_lines[idx]
    inherited = base.edges[:]  # only the base's own edges can be replaced, never siblings
    for i, edge in enumerate(spec.edges):
        where = (file, _where_of(raw, "edges", i))
        if edge.name:
            idx = _find_edge(inherited, edge.name)
        else:
            idx = _find_edge(inherited, edge_key(edge))
        if idx is not None:
            idx = base.edges.index(inherited[idx])
        if idx is None:
            base.edges.append(edge)
            res.edge_where.append(where)
            res.edge_key_lines.append(_key_lines(raw, i))
        else:
            old = base.edges[idx]
            base.edges[idx] = old.model_copy(update={k: getattr(edge, k)
                                                     for k in edge.model_fields_set})
            res.edge_where[idx] = where
            res.edge_key_lines[idx] = _key_lines(raw, i)
    if problems:
        raise GraphError(problems)


def _find_edge(edges: list[EdgeSpec], ref: str | None) -> int | None:
    if ref is None:
        return None
    norm = ref.replace(" ", "")
    for i, e in enumerate(edges):
        if e.name == ref or edge_key(e).replace(" ", "") == norm:
            return i
    return None


def apply_sets(res: Resolved, sets: list[str]) -> None:
    """``--set`` overrides: ``node.param=V``, ``edge_name.weight=V`` (or .delay), ``const=V``."""
    spec = res.spec
    problems = []
    for item in sets:
        where = ("--set", None)
        if "=" not in item:
            problems.append(Problem(*where, f"'{item}': expected KEY=VALUE"))
            continue
        key, text = item.split("=", 1)
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            value = text
        head, _, tail = key.partition(".")
        if not tail:
            if head not in spec.constants:
                problems.append(Problem(*where, f"'{key}': no constant '{head}'"
                                                f"{suggest(head, spec.constants)}; use "
                                                "node.param=VALUE for a parameter"))
                continue
            spec.constants[head] = value
        elif head in spec.nodes:
            spec.nodes[head].params[tail] = value
            res.param_where[(head, tail)] = where
        elif (idx := _find_edge(spec.edges, head)) is not None:
            if tail not in ("weight", "delay"):
                problems.append(Problem(*where, f"'{key}': an edge takes weight or delay"))
                continue
            if isinstance(value, int | float) and not isinstance(value, bool):
                value = float(value)  # the model's own type, as validation would give
            spec.edges[idx] = spec.edges[idx].model_copy(update={tail: value})
        else:
            names = list(spec.nodes) + [e.name for e in spec.edges if e.name]
            problems.append(Problem(*where, f"'{key}': no node or named edge '{head}'"
                                            f"{suggest(head, names)}"))
    if problems:
        raise GraphError(problems)


def resolved_yaml(res: Resolved) -> str:
    """The resolved graph as YAML, as written to a run folder."""
    data = res.spec.model_dump(by_alias=True, exclude={"extends", "remove_edges"},
                               exclude_defaults=False)
    return yaml.safe_dump(data, sort_keys=False)
