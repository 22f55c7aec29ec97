"""The package reads as layers (docs/architecture.md): no module imports one that imports it
back, directly or through others, so the modules have an order with every import pointing
down; the case schemas sit at the bottom and the command line at the top."""
import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "wecpipe"


def _module(path):
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def import_graph():
    """{module: modules of wecpipe it imports}, function-level imports included (a lazy import
    is still a dependency); a name imported from a package counts as its submodule when it is one."""
    mods = {_module(p): p for p in PKG.rglob("*.py")}
    graph = {m: set() for m in mods}
    for m, path in mods.items():
        pkg = m if path.name == "__init__.py" else m.rsplit(".", 1)[0]
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = pkg.split(".")[:len(pkg.split(".")) - (node.level - 1)]
                    target = ".".join(base + ([node.module] if node.module else []))
                elif node.module and node.module.split(".")[0] == "wecpipe":
                    target = node.module
                else:
                    continue
                for alias in node.names:
                    sub = f"{target}.{alias.name}"
                    dep = sub if sub in mods else target
                    if dep in mods and dep != m:
                        graph[m].add(dep)
            elif isinstance(node, ast.Import):
                graph[m].update(a.name for a in node.names if a.name in mods and a.name != m)
    return graph


def _cycle(graph):
    """A cycle of the graph as a list of modules, or None (depth-first search)."""
    state, stack = {}, []

    def visit(v):
        state[v] = 1
        stack.append(v)
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return stack[stack.index(w):] + [w]
            if w not in state:
                found = visit(w)
                if found:
                    return found
        stack.pop()
        state[v] = 2
        return None
    for v in sorted(graph):
        if v not in state:
            found = visit(v)
            if found:
                return found
    return None


def test_no_module_imports_one_above_it():
    graph = import_graph()
    assert len(graph) > 40 and graph["wecpipe.forced_heave.study"]   # the parser found the package
    # the command group registers its commands by importing them, which import the group back:
    # Click's pattern, inside the cli package only
    for m in graph:
        if m.startswith("wecpipe.cli"):
            graph[m] = {d for d in graph[m] if not d.startswith("wecpipe.cli")}
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))
    # the command line is the top: no module outside it imports it
    assert not [m for m, deps in graph.items() if not m.startswith("wecpipe.cli")
                and any(d.startswith("wecpipe.cli") for d in deps)]
    # the case schemas are the bottom: they import only the field checks, the errors and the
    # drag table they hold
    for m in ("wecpipe.cases", "wecpipe.casefields", "wecpipe.errors"):
        assert graph[m] <= {"wecpipe.casefields", "wecpipe.errors", "wecpipe.models.drag"}, (m, graph[m])
    assert graph["wecpipe.models.drag"] <= {"wecpipe.errors"}
    # the file formats sit below the solver and the experiments that write them
    below_sph = [m for m in graph if m.startswith(("wecpipe.io", "wecpipe.analysis", "wecpipe.plots"))]
    assert not [(m, d) for m in below_sph for d in graph[m]
                if d.startswith(("wecpipe.sph", "wecpipe.forced_heave", "wecpipe.floating", "wecpipe.waves"))]


def test_a_cycle_is_found():
    # the check above can fail: a back edge makes it report the loop
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}
    assert _cycle(graph) == ["a", "b", "c", "a"]
    graph["c"] = set()
    assert _cycle(graph) is None
