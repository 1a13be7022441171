"""The package's layout: stages import one way, no import circles, small modules, light start.

These read the source (every import, at module level or deferred into a function, outside
``if TYPE_CHECKING:``) and the modules a fresh interpreter loads; they time nothing
(``benchmarks/bench_startup.py`` does).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "urdf_accuracy"

#: The pipeline's stages, in the order data flows; a module may import its own stage and
#: earlier ones. Top-level private modules (exceptions, units, outputs) come first.
STAGES = [
    "",
    "machine",
    "error_model",
    "kinematics",
    "mapping",
    "workspace",
    "verification",
    "viewer",
    "cli",
]
#: The one import against the flow: the machine's loader composes the machine with the error
#: model laid out from its units (the error model imports nothing of the machine at run time).
COMPOSITION = {("urdf_accuracy.machine._load", "urdf_accuracy.error_model")}
MAX_LINES = 400


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(path: Path, text: str | None = None) -> set[str]:
    """Modules of the package a file imports: at module level or deferred (in a function).

    A deferred import is a dependency as much as one at the top (it runs when the function
    does), so it counts for the circles and the stages. Imports under ``if TYPE_CHECKING:``
    do not: they never run, they only name types for annotations (which ``from __future__
    import annotations`` keeps as strings), so a circle through them is never entered.
    """
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                for stmt in child.orelse:  # ``else:`` of TYPE_CHECKING runs
                    visit_one(stmt)
            else:
                visit_one(child)

    def visit_one(node: ast.AST) -> None:
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join([*base, node.module] if node.module else base)
            else:
                target = node.module or ""
            if target.startswith("urdf_accuracy"):
                out.add(target)
                for alias in node.names:  # ``from . import _x`` imports a submodule
                    candidate = f"{target}.{alias.name}"
                    if _exists(candidate):
                        out.add(candidate)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("urdf_accuracy"))
        visit(node)

    visit(ast.parse(path.read_text() if text is None else text))
    return out


def _exists(module: str) -> bool:
    relative = Path(*module.split(".")[1:])
    root = PACKAGE / relative
    return root.with_suffix(".py").is_file() or (root / "__init__.py").is_file()


def _graph() -> dict[str, set[str]]:
    """``{module: modules its import runs}``: each target and the target's packages, except
    the importer's own packages (they are being initialised already when it runs)."""
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        module = _module_name(path)
        own = {".".join(module.split(".")[:i]) for i in range(1, module.count(".") + 1)}
        edges = set()
        for target in _imports(path):
            parts = target.split(".")
            edges.update(".".join(parts[:i]) for i in range(1, len(parts) + 1))
        graph[module] = edges - own - {module}
    return graph


def _stage(module: str) -> str:
    """The stage of a module: its folder under the package, "" for the top-level helpers."""
    if module == "urdf_accuracy.__main__":
        return "cli"
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in STAGES else ""


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Import circles of a graph, each as its path back to where it started."""
    state: dict[str, int] = {}
    cycles = []

    def dfs(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if nxt not in graph:
                continue
            if state.get(nxt) == 1:
                cycles.append([*stack[stack.index(nxt) :], nxt])
            elif nxt not in state:
                dfs(nxt, [*stack, nxt])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            dfs(node, [node])
    return cycles


def test_no_import_circles():
    cycles = _cycles(_graph())
    assert not cycles, f"import circles: {cycles}"


def test_deferred_imports_count_and_type_checking_ones_do_not():
    source = """
from typing import TYPE_CHECKING
from ._b import x
if TYPE_CHECKING:
    from ._c import C
else:
    from ._d import D
def f():
    from ._e import e
    import urdf_accuracy.mapping._f
    class K:
        def g(self):
            from . import _g
"""
    found = _imports(PACKAGE / "mapping" / "_a.py", source)
    names = {m.rpartition(".")[2] for m in found}
    assert {"_b", "_d", "_e", "_f"} <= names
    assert "_c" not in names
    graph = {"a": {"b"}, "b": {"a"}, "c": set()}
    assert _cycles(graph) == [["a", "b", "a"]]


def test_stages_import_only_earlier_stages():
    graph = _graph()
    wrong = []
    for module, targets in graph.items():
        for target in targets:
            if not target.startswith("urdf_accuracy."):
                continue
            a, b = _stage(module), _stage(target)
            if STAGES.index(b) > STAGES.index(a):
                if (module, ".".join(target.split(".")[:2])) not in COMPOSITION:
                    wrong.append(f"{module} -> {target}")
    assert not wrong, "imports against the pipeline's flow:\n" + "\n".join(sorted(wrong))


def test_stages_use_each_others_public_names_only():
    graph = _graph()
    private = [
        f"{module} -> {target}"
        for module, targets in graph.items()
        for target in targets
        if len(target.split(".")) > 2
        and target.split(".")[-1].startswith("_")
        and _stage(target) not in ("", _stage(module))
    ]
    assert not private, "reaches into another stage's private module:\n" + "\n".join(private)


def test_modules_are_small():
    big = {
        str(p.relative_to(PACKAGE)): n
        for p in PACKAGE.rglob("*.py")
        if (n := len(p.read_text().splitlines())) > MAX_LINES
    }
    assert not big, f"modules over {MAX_LINES} lines: {big}"


def _loaded_after(code: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", f"import sys\n{code}\nprint(' '.join(sys.modules))"],
        capture_output=True,
        text=True,
        check=True,
    )
    return set(out.stdout.split())


HEAVY = ("numpy", "pinocchio", "scipy", "pymoo", "matplotlib", "meshcat", "yourdfpy", "trimesh")


@pytest.mark.parametrize(
    ("code", "absent"),
    [
        ("import urdf_accuracy", HEAVY),
        ("import urdf_accuracy.cli as c; c.build_parser(set()).format_help()", HEAVY),
        (
            "import urdf_accuracy.cli as c; c.main(['info', 'robots/vmc_3axis.urdf'])",
            ("pymoo", "matplotlib", "meshcat", "yourdfpy", "trimesh"),
        ),
        # yourdfpy (and trimesh) are the viewer's: never on the map or screw path.
        (
            "import urdf_accuracy.cli as c; c.main(['screw', 'robots/vmc_3axis.urdf', "
            "'--errors', 'robots/vmc_3axis_errors.toml'])",
            ("yourdfpy", "trimesh", "meshcat"),
        ),
        # the tolerance formulation's map: none of the catalogue's API, enumeration and
        # bill of parts, nor the reader of result files (mapping's names load on first use),
        # nor the other formulations, the catalogue's reading, errors files, measured tables
        # or one pose's analysis (the stages' names and the registry's classes load on use)
        (
            "import urdf_accuracy.cli as c; c.main(['map', 'robots/vmc_3axis.urdf', "
            "'--target', '20um', '--pop', '16', '--gen', '3'])",
            (
                "yourdfpy",
                "trimesh",
                "meshcat",
                "urdf_accuracy.mapping._catalogue_api",
                "urdf_accuracy.mapping._catalogue_exact",
                "urdf_accuracy.mapping._catalogue_result",
                "urdf_accuracy.mapping._result_file",
                "urdf_accuracy.mapping._paper",
                "urdf_accuracy.mapping._catalogue",
                "urdf_accuracy.error_model._catalogue",
                "urdf_accuracy.error_model._catalogue_model",
                "urdf_accuracy.error_model._vectors",
                "urdf_accuracy.error_model._tables",
                "urdf_accuracy.kinematics._analysis",
                "urdf_accuracy.kinematics._screw",
            ),
        ),
        ("import urdf_accuracy.mapping", HEAVY),
    ],
)
def test_start_up_imports_only_what_is_used(code, absent):
    loaded = _loaded_after(f"import os; os.chdir({str(PACKAGE.parent)!r})\n{code}")
    assert not [m for m in absent if m in loaded]


def test_public_face():
    import urdf_accuracy as ua

    assert ua.__all__ == sorted(ua.__all__, key=lambda n: (not n[0].isupper(), n.lower()))
    assert 20 <= len(ua.__all__) <= 35
    for name in ua.__all__:
        assert getattr(ua, name) is not None
    assert all(not n.endswith(("Error", "Warning")) or n == "UrdfAccuracyError" for n in ua.__all__)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = ua.nope


def test_the_mapping_packages_names_load_on_first_use():
    import urdf_accuracy.mapping as mapping

    assert sorted(mapping.__all__) == sorted(mapping._NAMES) == mapping.__dir__()
    for name in mapping.__all__:
        value = getattr(mapping, name)
        assert value is not None and value is getattr(mapping, name)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = mapping.nope


def test_a_run_builds_the_parser_of_its_subcommand_only():
    import argparse

    from urdf_accuracy.cli import COMMANDS, build_parser

    def choices(parser: argparse.ArgumentParser) -> set[str]:
        action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        return set(action.choices)

    assert choices(build_parser({"info"})) == {"info"}
    assert choices(build_parser(set())) == set(COMMANDS)  # --help lists every subcommand
