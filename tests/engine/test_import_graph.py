"""The project's import graph has no cycle, counting imports inside function bodies too (a late
import only hides a cycle from the interpreter, not from a reader), and the engine imports the
domain packages only inside functions."""
from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

REPO = Path(__file__).resolve().parents[2]
PACKAGES = ("s2s_graph", "nodes", "pipelines", "tests")


def module_names(root: Path, packages: tuple[str, ...]) -> dict[str, Path]:
    """Dotted module name -> file, for every ``.py`` file under *packages* of *root*."""
    names = {}
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            names[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return names


def _imported(node: ast.AST, module: str, is_package: bool) -> list[str]:
    """The dotted names an ``import`` statement of *module* may bind (relative ones resolved)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if not isinstance(node, ast.ImportFrom):
        return []
    base = node.module or ""
    if node.level:
        parts = module.split(".") if is_package else module.split(".")[:-1]
        parts = parts[:len(parts) - node.level + 1]
        base = ".".join([*parts, *([node.module] if node.module else [])])
    return [base, *(f"{base}.{a.name}" for a in node.names)]


def import_graph(root: Path, packages: tuple[str, ...] = PACKAGES, *, top_level_only: bool = False) -> nx.DiGraph:
    """Module -> module it imports, within *packages* (an import of ``a.b.c`` of a function counts
    as an edge to the longest known prefix); *top_level_only* skips imports inside functions."""
    names = module_names(root, packages)
    graph = nx.DiGraph()
    graph.add_nodes_from(names)
    for module, path in names.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        statements = tree.body if top_level_only else ast.walk(tree)
        for node in statements:
            for target in _imported(node, module, path.name == "__init__.py"):
                while target and target not in names:
                    target = target.rpartition(".")[0]
                if target and target != module:
                    graph.add_edge(module, target)
    return graph


def cycles(graph: nx.DiGraph) -> list[list[str]]:
    """The strongly connected components of more than one module, each sorted."""
    return sorted(sorted(c) for c in nx.strongly_connected_components(graph) if len(c) > 1)


def test_the_project_has_no_import_cycle():
    found = cycles(import_graph(REPO))
    assert found == [], f"expected no import cycle, got {len(found)}: {found}"


def test_the_engine_imports_the_domain_packages_only_inside_functions():
    graph = import_graph(REPO, top_level_only=True)
    engine = [m for m in graph if m.split(".")[0] == "s2s_graph"]
    leaks = sorted((m, t) for m in engine for t in graph.successors(m) if t.split(".")[0] in ("nodes", "pipelines"))
    assert leaks == [], f"expected no module-level import of nodes/pipelines in the engine, got {leaks}"


def test_a_cycle_through_a_late_import_is_found(tmp_path):
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("from .b import f\n")
    (package / "b.py").write_text("def f():\n    from pkg import a\n    return a\n")
    (package / "c.py").write_text("import pkg.a\n")
    assert cycles(import_graph(tmp_path, ("pkg",))) == [["pkg.a", "pkg.b"]]
    assert cycles(import_graph(tmp_path, ("pkg",), top_level_only=True)) == []
