"""The import graph, read from the source (every import, also those inside functions): no cycles
inside the planner and bench packages, and no package imports one of a higher layer."""

import ast
import pathlib

import pytest

import lgmcts

ROOT = pathlib.Path(lgmcts.__file__).parent
# bottom to top; a package may import its own layer and the layers below it (docs/architecture.md)
LAYERS = (("errors", "jsonfile", "outputs"), ("scene",), ("goals",), ("patterns",), ("freespace",), ("search",),
          ("planner",), ("language", "physics", "perception", "robot"))


def _module(path: pathlib.Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module(p): p for p in ROOT.rglob("*.py")}
KNOWN_UPWARD = {  # (module, imported): why it is still there; remove an entry when it is fixed
    ("lgmcts.perception.io", "lgmcts.viz.scene_plot"): "a debug overlay picture, imported when one is asked for",
}


def _imports(name: str) -> set[str]:
    """lgmcts modules that module ``name`` imports (anywhere in it, except under TYPE_CHECKING)."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for b in node.body for n in ast.walk(b))
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module in MODULES:
                out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in MODULES)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name in MODULES)
    return out - {name}


def _cycles(package: str) -> list[list[str]]:
    """Strongly connected components (more than one module) of the package's own import graph."""
    mods = [m for m in MODULES if m.startswith(package + ".") and MODULES[m].name != "__init__.py"]
    graph = {m: {d for d in _imports(m) if d in mods} for m in mods}
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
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


@pytest.mark.parametrize("package", ["lgmcts.bench", "lgmcts.planner", "lgmcts.search", "lgmcts.patterns"])
def test_no_import_cycles_inside_the_package(package):
    assert _cycles(package) == []


def test_the_suite_types_and_the_generators_do_not_import_each_other():
    generators = {"lgmcts.bench.elgr", "lgmcts.bench.elgr_v2", "lgmcts.bench.clutter", "lgmcts.bench.structformer"}
    assert not _imports("lgmcts.bench.suite") & (generators | {"lgmcts.bench.registry"})
    for g in generators:
        assert "lgmcts.bench.registry" not in _imports(g), g
    assert generators <= _imports("lgmcts.bench.registry")


def _layer(module: str) -> int | None:
    top = module.split(".")[1] if "." in module else None
    for k, names in enumerate(LAYERS):
        if top in names:
            return k
    return None


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _layer(m) is not None))
def test_nothing_low_imports_anything_high(module):
    here = _layer(module)
    higher = sorted(d for d in _imports(module) if ((_layer(d) is None and d != "lgmcts") or (_layer(d) or 0) > here)
                    and (module, d) not in KNOWN_UPWARD)
    assert higher == [], f"{module} (layer {here}) imports {higher}"
