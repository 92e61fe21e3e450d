"""The project's import graph: cycles and imports of another module's private names.

Run ``python tests/import_graph.py`` to print the graph's summary (modules,
edges, cycles, private imports); ``tests/test_import_graph.py`` asserts that
there is no cycle and no private import. Only imports between the project's
own modules count (``crane_envs``, ``baselines``, ``agents``); an import inside
a function counts like one at the top (a cycle through a lazy import is still
a cycle of the design). A *private import* is ``from a.b import _name`` (or
``a.b._name``) where ``_name`` is a module-level name of another module; a
private *module* (``baselines._validation``) may be imported by its own
package.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("crane_envs", "baselines", "agents")


def modules() -> dict[str, Path]:
    """Return every project module's dotted name and file."""
    out = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = path
    return out


def _resolve(name: str, known: dict[str, Path]) -> str | None:
    """Return the longest prefix of ``name`` that is a project module."""
    parts = name.split(".")
    while parts:
        candidate = ".".join(parts)
        if candidate in known:
            return candidate
        parts.pop()
    return None


def imports(module: str, path: Path, known: dict[str, Path]) -> Iterator[tuple[str, str | None]]:
    """Yield ``(imported module, name used from it or None)`` for each project import.

    Names are those imported (``from m import name``) and those read as
    attributes of an imported module (``import m as alias; alias.name``).
    """
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    aliases: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                target = _resolve(alias.name, known)
                if target is not None:
                    if alias.asname is not None and target == alias.name:
                        aliases[alias.asname] = target
                    yield target, None
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            for alias in node.names:
                full = f"{base}.{alias.name}"
                if full in known:  # a submodule
                    aliases[alias.asname or alias.name] = full
                    yield full, None
                    continue
                target = _resolve(base, known)
                if target is not None:
                    yield target, alias.name
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id in aliases
        ):
            yield aliases[node.value.id], node.attr


def graph() -> tuple[dict[str, set[str]], list[tuple[str, str, str]]]:
    """Return the edges (module -> imported modules) and the private imports."""
    known = modules()
    edges: dict[str, set[str]] = {m: set() for m in known}
    private = []
    for module, path in known.items():
        for target, name in imports(module, path, known):
            if target == module:
                continue
            edges[module].add(target)
            if name is not None and name.startswith("_") and not name.startswith("__"):
                private.append((module, target, name))
    return edges, sorted(set(private))


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Return the strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    sys.setrecursionlimit(10_000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main() -> int:
    """Print the summary; exit status 1 if there is a cycle or a private import."""
    edges, private = graph()
    found = cycles(edges)
    n_edges = sum(len(v) for v in edges.values())
    print(f"{len(edges)} modules, {n_edges} imports between them")
    print(f"cycles: {len(found)}")
    for c in found:
        print("  " + " <-> ".join(c))
    print(f"imports of another module's private names: {len(private)}")
    for module, target, name in private:
        print(f"  {module} imports {target}.{name}")
    return 1 if found or private else 0


if __name__ == "__main__":
    raise SystemExit(main())
