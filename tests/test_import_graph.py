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


# What the light commands must not load. Each child runs `lgmcts.cli.main` on the example files and prints
# the heavy modules then in sys.modules (the embedding model, MuJoCo, the LLM client, pictures, scipy; and
# pydantic, which the plain scene and goal readers keep out of start-up).
HEAVY = ("torch", "sentence_transformers", "transformers", "mujoco", "cv2", "openai", "httpx", "matplotlib", "PIL",
         "scipy", "pydantic", "pydantic_core", "imageio", "uvicorn", "fastapi", "dask")
_CHILD = """
import contextlib, io, sys
from lgmcts.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(sys.argv[1:])
print(code, ' '.join(m for m in {heavy!r} + ("numpy", "lgmcts.planner") if m in sys.modules))
"""


def _light_command(argv: list[str], tmp_path) -> tuple[int, set[str]]:
    import os
    import subprocess
    import sys

    env = {**os.environ, "PYTHONPATH": str(ROOT.parent) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    out = subprocess.run([sys.executable, "-c", _CHILD.format(heavy=HEAVY), *argv], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    code, _, loaded = out.stdout.strip().splitlines()[-1].partition(" ")
    return int(code), set(loaded.split())


EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"
SCENE_FILE, GOAL_FILE = EXAMPLES / "scenes" / "demo-unstack-relocate.json", EXAMPLES / "goals" / "demo-unstack-relocate.json"


@pytest.mark.skipif(not SCENE_FILE.is_file(), reason="needs the repository's example files")
def test_plan_and_validate_with_a_goal_file_load_none_of_the_heavy_modules(tmp_path):
    plan_file = tmp_path / "plan.json"
    code, loaded = _light_command(["plan", "--scene", str(SCENE_FILE), "--goal", str(GOAL_FILE),
                                   "--plan-file", str(plan_file)], tmp_path)
    assert code == 0 and plan_file.is_file() and loaded == {"numpy", "lgmcts.planner"}
    code, loaded = _light_command(["validate", str(SCENE_FILE), str(GOAL_FILE), str(plan_file)], tmp_path)
    assert code == 0 and loaded == {"numpy", "lgmcts.planner"}


@pytest.mark.skipif(not SCENE_FILE.is_file(), reason="needs the repository's example files")
def test_help_and_schema_load_neither_the_planner_nor_the_heavy_modules(tmp_path):
    code, loaded = _light_command(["--help"], tmp_path)
    assert code == 0 and loaded == set()
    code, loaded = _light_command(["schema", "scene"], tmp_path)
    assert code == 0 and loaded - {"numpy"} <= {"pydantic", "pydantic_core"}  # the schema is the models' own
