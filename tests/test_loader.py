"""Graph files: extends, removal, overrides, --set, lanes and groups, the JSON Schema."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from blocks import GraphError, build, load, resolve
from blocks.loader import resolved_yaml
from blocks.spec import json_schema, parse_duration
from runner.cli import main

BASE = {
    "lanes": {"legs": ["FL", "FR", "HL", "HR"]},
    "groups": {"fore": ["FL", "FR"], "hind": ["HL", "HR"]},
    "maps": {"contralateral": {"FL": "FR", "FR": "FL", "HL": "HR", "HR": "HL"}},
    "constants": {"k": 2.0},
    "nodes": {
        "src": {"type": "constant", "lanes": "legs", "params": {"value": [1, 2, 3, 4]}},
        "g": {"type": "gain", "lanes": "legs", "params": {"k": {"fore": 1.0, "hind": "$k"}}},
        "s": {"type": "sum", "lanes": "legs"},
    },
    "edges": [
        {"from": "src.y", "to": "g.u"},
        {"from": "g.y", "to": "s.u", "name": "direct"},
        {"from": "g.y", "to": "s.u", "map": "contralateral", "name": "crossed", "weight": -1},
    ],
}


def test_per_lane_group_and_constant_params(graph_file):
    g = load(graph_file(BASE))
    assert [p.value for p in g.nodes["src"].params] == [1, 2, 3, 4]
    assert [p.k for p in g.nodes["g"].params] == [1.0, 1.0, 2.0, 2.0]


def test_lane_map_reads_the_mapped_lane(graph_file):
    g = load(graph_file(BASE))
    crossed = next(e for e in g.edges if e.name == "crossed")
    assert crossed.lane_src == [1, 0, 3, 2]


def test_extends_overrides_params_and_removes_nodes_and_edges(graph_file):
    graph_file(BASE, "base.yaml")
    child = graph_file({"extends": "base.yaml",
                        "nodes": {"g": {"params": {"k": 5.0}}},
                        "remove_edges": ["crossed"],
                        "edges": [{"from": "g.y", "to": "s.u", "name": "direct",
                                   "weight": 0.5}]}, "child.yaml")
    g = load(child)
    assert [p.k for p in g.nodes["g"].params] == [5.0] * 4
    assert [e.name for e in g.edges if e.dst == "s"] == ["direct"]
    assert next(e for e in g.edges if e.name == "direct").weight == 0.5


def test_null_node_drops_its_edges(graph_file):
    graph_file(BASE, "base.yaml")
    child = graph_file({"extends": "base.yaml", "nodes": {"s": None}}, "child.yaml")
    g = load(child)
    assert "s" not in g.nodes and all(e.dst != "s" for e in g.edges)


def test_set_overrides_params_edges_and_constants(graph_file):
    path = graph_file(BASE)
    g = load(path, ["g.k=3", "crossed.weight=0", "k=7"])
    assert [p.k for p in g.nodes["g"].params] == [3.0] * 4
    assert next(e for e in g.edges if e.name == "crossed").weight == 0.0
    g = load(path, ["k=7"])
    assert [p.k for p in g.nodes["g"].params] == [1.0, 1.0, 7.0, 7.0]


def test_set_with_a_misspelled_target_suggests_the_near_match(graph_file):
    with pytest.raises(GraphError, match="did you mean 'crossed'"):
        load(graph_file(BASE), ["crosed.weight=0"])


def test_resolved_yaml_loads_back_to_the_same_graph(graph_file, tmp_path):
    res = resolve(graph_file(BASE))
    again = tmp_path / "again.yaml"
    again.write_text(resolved_yaml(res))
    a, b = build(res), load(again)
    assert [(e.label, e.weight, e.lane_src) for e in a.edges] == \
           [(e.label, e.weight, e.lane_src) for e in b.edges]


def test_json_schema_describes_nodes_and_edges(tmp_path):
    schema = json_schema()
    assert {"nodes", "edges", "extends", "constants"} <= set(schema["properties"])
    assert "from" in schema["$defs"]["EdgeSpec"]["properties"]
    out = tmp_path / "schema.json"
    assert main(["schema", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["title"] == "blocks graph file"


@pytest.mark.parametrize("text, seconds", [("12ms", 0.012), ("0.5s", 0.5), (0.25, 0.25),
                                           ("250us", 0.00025)])
def test_parse_duration(text, seconds):
    assert parse_duration(text) == pytest.approx(seconds)


def test_sibling_edges_with_one_pair_and_two_maps_both_survive(graph_file):
    """A derived file may add two edges between the same ports through different maps."""
    graph_file({k: v for k, v in BASE.items() if k != "edges"} | {"edges": BASE["edges"][:1]},
               "base.yaml")
    child = graph_file({"extends": "base.yaml", "maps": {"same": {"FL": "FL", "FR": "FR",
                                                                  "HL": "HL", "HR": "HR"}},
                        "edges": [{"from": "g.y", "to": "s.u", "map": "contralateral",
                                   "name": "a"},
                                  {"from": "g.y", "to": "s.u", "map": "same", "name": "b"}]},
                       "child.yaml")
    g = load(child)
    assert [e.name for e in g.edges if e.dst == "s"] == ["a", "b"]


def test_a_child_overriding_one_base_edge_twice_keeps_the_last(tmp_path):
    """Found by the fuzz test: the second override of the same base edge raised ValueError."""
    from blocks.loader import resolve

    child = tmp_path / "child.yaml"
    child.write_text(f"extends: {Path('graphs/hybrid/model11.yaml').resolve()}\nedges:\n"
                     "  - {from: stance.psi, to: hip.stance, name: drive_stance, weight: 2}\n"
                     "  - {from: stance.psi, to: hip.stance, name: drive_stance, weight: 3}\n")
    edges = [e for e in resolve(child).spec.edges if e.name == "drive_stance"]
    assert len(edges) == 1 and edges[0].weight == 3 and edges[0].from_ == "stance.psi"
