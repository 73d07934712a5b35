"""The import graph of flutterlab, read from the source (no module is imported).

``python tests/import_graph.py`` prints the counts that the architecture issue asks for:
modules, import edges, levels, cycles, imports inside functions and the longest module.
``tests/test_architecture.py`` uses the same graph to check the layers of ARCHITECTURE.md.
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "flutterlab"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


@dataclass
class Graph:
    modules: dict[str, Path]
    edges: set[tuple[str, str]] = field(default_factory=set)  # imports at module level
    function_imports: list[tuple[str, str, int]] = field(default_factory=list)  # (module, imported, line)

    def successors(self, name):
        return sorted(b for a, b in self.edges if a == name)

    def with_function_imports(self) -> "Graph":
        """The graph as it is at run time: imports inside functions count as edges too."""
        inner = {(a, b) for a, b, _ in self.function_imports if b in self.modules}
        return Graph(self.modules, self.edges | inner, self.function_imports)


def _resolve(importer: str, is_package: bool, node) -> list[str]:
    """Absolute flutterlab module names that one import statement refers to."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    base = node.module or ""
    if node.level:
        package = importer.split(".") if is_package else importer.split(".")[:-1]
        package = package[: len(package) - (node.level - 1)]
        base = ".".join(package + ([base] if base else []))
    # ``from package import name`` imports the submodule package.name when there is one;
    # the package itself only for the names that are not submodules
    return [base] + [f"{base}.{alias.name}" for alias in node.names]


def _targets(importer: str, is_package: bool, node, modules) -> list[str]:
    names = _resolve(importer, is_package, node)
    if isinstance(node, ast.ImportFrom):
        base, submodules = names[0], [n for n in names[1:] if n in modules]
        names = submodules + ([base] if len(submodules) < len(node.names) else [])
    # a module's own packages run before it in any case: not an edge of the graph
    return [t for t in names if t in modules and t != importer and not importer.startswith(t + ".")]


def build(package: Path = PACKAGE) -> Graph:
    modules = {module_name(p): p for p in sorted(package.rglob("*.py"))}
    graph = Graph(modules)
    for name, path in modules.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        is_package = path.name == "__init__.py"
        inside_function = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                inside_function.update(id(n) for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom)))
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            targets = _targets(name, is_package, node, modules)
            if id(node) in inside_function:
                external = getattr(node, "module", None) or node.names[0].name
                graph.function_imports.extend((name, t, node.lineno) for t in targets or [external])
            else:
                graph.edges.update((name, t) for t in targets)
    return graph


def strongly_connected(graph: Graph) -> list[list[str]]:
    """Tarjan's components with more than one module: the import cycles."""
    index, low, stack, on_stack, components = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.successors(v):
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
                components.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in graph.modules:
        if v not in index:
            visit(v)
    return components


def levels(graph: Graph) -> int:
    """Length of the longest import chain (modules on it), cycles collapsed."""
    memo = {}

    def depth(v, seen=()):
        if v in memo:
            return memo[v]
        if v in seen:
            return 0
        d = 1 + max((depth(w, seen + (v,)) for w in graph.successors(v)), default=0)
        memo[v] = d
        return d

    return max(depth(v) for v in graph.modules)


def longest(paths) -> tuple[int, str]:
    return max((len(Path(p).read_text().splitlines()), str(Path(p).relative_to(ROOT))) for p in paths)


def notebook_code_lines(path: Path) -> int:
    """Lines of code in a MyST notebook's ``{code-cell}`` blocks."""
    count, inside = 0, False
    for line in path.read_text().splitlines():
        if line.startswith("```{code-cell}"):
            inside = True
        elif inside and line.startswith("```"):
            inside = False
        elif inside and line.strip() and not line.startswith(":tags:") and not line.startswith("---"):
            count += 1
    return count


def summary() -> dict:
    graph = build()
    cycles = strongly_connected(graph)
    notebooks = sorted((ROOT / "notebooks").glob("[0-9]*.md"))
    top_level = [n for n in graph.modules if n.count(".") == 1 and graph.modules[n].name != "__init__.py"]
    return {
        "modules": len(graph.modules),
        "top-level modules": len(top_level),
        "import edges (module level)": len(graph.edges),
        "levels (longest import chain)": levels(graph),
        "cycles": len(cycles),
        "modules in cycles": sum(map(len, cycles)),
        "cycles, imports inside functions counted": len(strongly_connected(graph.with_function_imports())),
        "imports inside functions": len(graph.function_imports),
        "  of flutterlab modules": sum(t in graph.modules for _, t, _ in graph.function_imports),
        "longest module": "{} lines ({})".format(*longest(graph.modules.values())),
        "longest notebook": "{} lines of code ({})".format(*max((notebook_code_lines(p), p.name) for p in notebooks)),
        "_cycles": cycles,
    }


if __name__ == "__main__":
    facts = summary()
    for key, value in facts.items():
        if not key.startswith("_"):
            print(f"{key}: {value}")
    for cycle in facts["_cycles"]:
        print("cycle:", " <-> ".join(cycle))
    for cycle in strongly_connected(build().with_function_imports()):
        print("cycle with imports inside functions:", " <-> ".join(cycle))
    if "-v" in sys.argv:
        for module, target, line in build().function_imports:
            print(f"  function import: {module}:{line} -> {target}")
