"""Safe YAML loading that remembers line numbers and refuses hostile files.

No Python tags (SafeLoader), no anchors or aliases (a billion-laughs guard), a size cap and a
nesting cap checked on the event stream before anything is built.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from .errors import GraphError, Problem

MAX_BYTES = 1_000_000
MAX_DEPTH = 32


class LineDict(dict):
    """A mapping that knows the line of each of its keys (1-based)."""

    line: int = 0
    key_lines: dict
    file: str = ""


class LineList(list):
    """A sequence that knows the line of each item."""

    line: int = 0
    item_lines: list
    file: str = ""


class _Loader(yaml.SafeLoader):
    pass


def _construct_mapping(loader: _Loader, node: yaml.MappingNode) -> LineDict:
    out = LineDict()
    out.line = node.start_mark.line + 1
    out.key_lines = {}
    out.file = loader.source_name
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in out:
            raise GraphError([Problem(loader.source_name, key_node.start_mark.line + 1,
                                      f"key '{key}' appears twice")])
        out[key] = loader.construct_object(value_node, deep=True)
        out.key_lines[key] = key_node.start_mark.line + 1
    return out


def _construct_sequence(loader: _Loader, node: yaml.SequenceNode) -> LineList:
    out = LineList(loader.construct_object(child, deep=True) for child in node.value)
    out.line = node.start_mark.line + 1
    out.item_lines = [child.start_mark.line + 1 for child in node.value]
    out.file = loader.source_name
    return out


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


def _check_events(text: str, name: str) -> None:
    depth = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None):
                raise GraphError([Problem(name, event.start_mark.line + 1,
                                          "anchors and aliases (&, *) are not supported; "
                                          "use 'extends:' or 'constants:' to reuse values")])
            if isinstance(event, yaml.CollectionStartEvent):
                depth += 1
                if depth > MAX_DEPTH:
                    raise GraphError([Problem(name, event.start_mark.line + 1,
                                              f"nesting deeper than {MAX_DEPTH} levels")])
            elif isinstance(event, yaml.CollectionEndEvent):
                depth -= 1
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark else None
        problem = getattr(exc, "problem", exc)
        raise GraphError([Problem(name, line, f"not valid YAML: {problem}")]) from None


def load_yaml(path: str | Path) -> LineDict:
    """Parse one YAML mapping file safely, with line numbers on every mapping and list."""
    path = Path(path)
    name = str(path)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise GraphError([Problem(name, None, f"cannot read: {exc.strerror}")]) from None
    if size > MAX_BYTES:
        raise GraphError([Problem(name, None, f"file is {size} bytes; graph files are capped "
                                              f"at {MAX_BYTES} bytes")])
    text = path.read_text(encoding="utf-8")
    _check_events(text, name)
    loader = _Loader(text)
    loader.source_name = name
    try:
        data = loader.get_single_data()
    except yaml.constructor.ConstructorError as exc:
        mark = exc.problem_mark
        raise GraphError([Problem(name, mark.line + 1 if mark else None,
                                  f"unsupported YAML tag: {exc.problem}")]) from None
    finally:
        loader.dispose()
    if data is None:
        data = LineDict()
        data.line, data.key_lines, data.file = 1, {}, name
    if not isinstance(data, LineDict):
        raise GraphError([Problem(name, 1, "a graph file must be a mapping of keys "
                                           "(nodes:, edges:, ...)")])
    return data
