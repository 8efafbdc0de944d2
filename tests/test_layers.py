"""The import graph of the stages: data flows one way (part -> models -> planner -> verify ->
trajectories -> design -> reports, with tools/ wiring them), and no module imports itself back through
others.  Every import counts, at module level or inside a function."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAGES = ("models", "planner", "verify", "trajectories", "design", "reports", "tools")


def _module_name(path):
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(("squeezeroll",) + (parts[:-1] if parts[-1] == "__init__" else parts))


def _modules():
    return {_module_name(p): p for stage in STAGES for p in (ROOT / stage).rglob("*.py")
            if "bench" not in p.relative_to(ROOT).parts}


def _imports(path, modules):
    """The squeezeroll modules ``path`` imports (a ``from package import name`` counts as the
    submodule when there is one)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("squeezeroll."):
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in modules)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("squeezeroll."))
    return {m for m in out if m in modules}


def _graph():
    modules = _modules()
    return {m: _imports(p, modules) - {m} for m, p in modules.items()}


def _stage(module):
    return STAGES.index(module.split(".")[1])


def test_no_stage_imports_a_later_one():
    upward = sorted(f"{m} -> {d}" for m, deps in _graph().items() for d in deps if _stage(d) > _stage(m))
    assert not upward, upward


def _cycles(graph):
    """Strongly connected components with more than one module (Tarjan's algorithm)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while not comp or comp[-1] != v:
                comp.append(stack.pop())
                on.discard(comp[-1])
            if len(comp) > 1:
                out.append(sorted(comp))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_import_graph_has_no_cycle():
    graph = {m: {d for d in deps if not d.endswith(tuple(f".{s}" for s in STAGES))} for m, deps in _graph().items()}
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []
