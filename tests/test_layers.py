"""The library's architecture holds: no import circle, no import from a lower layer upwards.

The import graph is read with ``ast`` from every ``geogait/**/*.py``, imports inside
functions included (a lazy import still ties the modules together). The layers, bottom up,
are :data:`LAYERS`; a module may import its own layer and those below. The layer-3
packages are siblings and do not import each other. ``ALLOWED`` lists the edges that break
a rule today, each with its reason; the aim is none.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "geogait"
#: Layer of each top-level part of the package (a module or a subpackage).
LAYERS = {
    "_version": 0, "errors": 0, "tolerances": 0, "_arrays": 0, "_io": 0, "_json": 0,
    "mechanics": 1, "gaits": 2, "design": 3, "mobility": 3, "audit": 3,
    "output": 4, "plotting": 5, "book": 6, "cli": 7, "__main__": 8, "__init__": 8,
}
SIBLINGS = {"design", "mobility", "audit"}
#: Edges (importer, imported) that break a rule today, with the reason. Each is a debt.
ALLOWED = {
}


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports_of(path: Path) -> set[str]:
    """The geogait modules ``path`` imports (resolved to modules, lazy imports included)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("geogait")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if not mod.startswith("geogait"):
                continue
            for alias in node.names:  # `from pkg import module` names a module
                sub = f"{mod}.{alias.name}"
                found.add(sub if sub in MODULES else mod)
    return {m for m in found if m in MODULES and m != name}


MODULES = {module_name(p) for p in PACKAGE.rglob("*.py")}
GRAPH = {module_name(p): imports_of(p) for p in PACKAGE.rglob("*.py")}


def layer(module: str) -> tuple[int, str]:
    parts = module.split(".")
    top = parts[1] if len(parts) > 1 else "__init__"
    return LAYERS[top], top


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def violations(graph) -> list[tuple[str, str]]:
    """Edges that import upwards, or across the layer-3 siblings."""
    bad = []
    for a, targets in graph.items():
        la, ta = layer(a)
        for b in targets:
            lb, tb = layer(b)
            if lb > la or (la == lb == 3 and ta != tb and {ta, tb} <= SIBLINGS):
                bad.append((a, b))
    return sorted(bad)


def test_every_part_of_the_package_has_a_layer():
    assert not {layer(m)[1] for m in MODULES} - set(LAYERS), "add the new part to LAYERS"


def test_the_checks_see_what_they_are_for():
    assert cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == [["a", "b"]]
    assert violations({"geogait.mechanics.se2": {"geogait.gaits.subgaits"}}) == [
        ("geogait.mechanics.se2", "geogait.gaits.subgaits")]
    assert violations({"geogait.design.planning": {"geogait.mobility.metrics"}}) != []
    assert violations({"geogait.gaits.subgaits": {"geogait.mechanics.se2"}}) == []


def test_no_import_from_a_lower_layer_upwards():
    bad = [e for e in violations(GRAPH) if e not in ALLOWED]
    assert not bad, f"imports against the layers (CONTRIBUTING.md, Layout): {bad}"
    assert len([e for e in violations(GRAPH) if layer(e[0])[0] != layer(e[1])[0]]) <= 1


def test_no_import_circle_beyond_the_listed_debts():
    pruned = {a: {b for b in bs if (a, b) not in ALLOWED} for a, bs in GRAPH.items()}
    assert cycles(pruned) == [], "an import circle: break it by moving the shared code down"


@pytest.mark.parametrize("edge", sorted(ALLOWED))
def test_each_listed_debt_still_exists(edge):
    a, b = edge
    assert b in GRAPH[a], f"{a} no longer imports {b}: remove it from ALLOWED"


def test_no_private_name_is_imported_across_modules():
    found = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith(
                    "geogait")):
                found += [f"{module_name(path)}: {a.name}" for a in node.names
                          if a.name.startswith("_") and a.name != "__version__"
                          and not (node.module or "").endswith(a.name)]
    assert len(found) <= len(PRIVATE_DEBT), found
    assert set(found) <= PRIVATE_DEBT, sorted(set(found) - PRIVATE_DEBT)


#: Private names still imported across modules (issue 17 removes them).
PRIVATE_DEBT = set()
