"""The project's import graph: no cycle, no import of another module's private name.

``tests/import_graph.py`` builds the graph (imports inside functions count
like those at the top); ``python tests/import_graph.py`` prints it. The
layering is checked too: crane_envs imports neither baselines nor agents,
baselines does not import agents, and the physics imports no gymnasium.
"""

from __future__ import annotations

from tests.import_graph import cycles, graph


def test_the_graph_sees_the_packages():
    edges, _ = graph()
    assert "baselines.evaluation.runner" in edges
    assert "baselines.reproduction.command" in edges
    assert "baselines.evaluation.rollout" in edges["baselines.evaluation.ray_backend"]


def test_no_import_cycle_anywhere():
    edges, _ = graph()
    assert cycles(edges) == []


def test_no_module_imports_another_modules_private_name():
    _, private = graph()
    assert private == []


def test_imports_only_point_down_the_layers():
    edges, _ = graph()
    layer = {"crane_envs": 0, "baselines": 1, "agents": 2}
    upward = [
        (m, t)
        for m, targets in edges.items()
        for t in targets
        if layer[t.split(".")[0]] > layer[m.split(".")[0]]
    ]
    assert upward == []


def test_the_physics_imports_no_gymnasium():
    import ast
    from pathlib import Path

    physics = Path(__file__).resolve().parent.parent / "crane_envs" / "physics"
    for path in physics.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                names = (
                    [a.name for a in node.names]
                    if isinstance(node, ast.Import)
                    else [node.module or ""]
                )
                assert not any(n.split(".")[0] == "gymnasium" for n in names), path.name


def test_the_cycle_finder_finds_a_cycle():
    edges = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(edges) == [["a", "b", "c"]]
