"""The package's shape: one-way dependencies between subpackages, small modules, a complete map.

Every ``import`` of a fuzzynsb module, at any depth (inside functions and ``TYPE_CHECKING``
blocks too), is read from the source with :mod:`ast`, independently of the import system.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "fuzzynsb"

#: Layers, lowest first: a module may import its own layer and the ones before it.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "io"),
    ("fuzzy",),
    ("formats",),
    ("bounds",),
    ("swarm",),
    ("theory",),
    ("optimize",),
    ("sweep",),
    ("experiments",),
    ("plotting",),
    ("cli",),
)
RANK = {name: i for i, layer in enumerate(LAYERS) for name in layer}
MAX_LINES = 600

#: Modules still over :data:`MAX_LINES` while they are being split (must only shrink).
OVERSIZE: frozenset[str] = frozenset({})
#: Known module import cycles while they are being removed (must only shrink).
CYCLES: frozenset[frozenset[str]] = frozenset()


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _dotted(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text("utf-8"))
    me = _dotted(path).split(".")
    package = me if path.name == "__init__.py" else me[:-1]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("fuzzynsb"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                mod = ".".join([*base, *([node.module] if node.module else [])])
            else:
                mod = node.module or ""
            if mod != "fuzzynsb" and not mod.startswith("fuzzynsb."):
                continue
            pkg_dir = ROOT.joinpath(*mod.split("."))
            for a in node.names:  # `from package import module` imports the module
                sub = pkg_dir / f"{a.name}.py"
                if sub.exists() or (pkg_dir / a.name / "__init__.py").exists():
                    found.add(f"{mod}.{a.name}")
                else:
                    found.add(mod)
    return found


def _layer(dotted: str) -> str | None:
    parts = dotted.split(".")
    return parts[1] if len(parts) > 1 else None


def test_every_module_is_in_a_layer() -> None:
    for path in _modules():
        name = _layer(_dotted(path))
        assert name is None or name in RANK or name == "__main__", f"{path}: no layer for {name}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_go_down_only(path: Path) -> None:
    mine = _layer(_dotted(path))
    if mine is None or mine == "__main__":
        return
    for target in _imports(path):
        theirs = _layer(target)
        if theirs is None or theirs == "__version__":
            continue
        assert RANK[theirs] <= RANK[mine], (
            f"{_dotted(path)} imports {target}: {theirs} is above {mine}"
        )


@pytest.mark.slow
def test_no_import_cycles_between_modules() -> None:
    graph = {_dotted(p): {t for t in _imports(p) if t != _dotted(p)} for p in _modules()}
    known = set(graph)
    state: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if nxt not in known:
                continue
            if state.get(nxt) == 1 and frozenset({node, nxt}) not in CYCLES:
                cycle = [*stack[stack.index(nxt) :], nxt] if nxt in stack else [node, nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt, [*stack, nxt])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_module_size(path: Path) -> None:
    n = len(path.read_text("utf-8").splitlines())
    rel = path.relative_to(ROOT).as_posix()
    if rel in OVERSIZE:
        assert n > MAX_LINES, f"{rel} is small now: take it off OVERSIZE"
        return
    assert n <= MAX_LINES, f"{path.relative_to(ROOT)} has {n} lines (at most {MAX_LINES})"


def test_every_module_is_mapped_and_documented() -> None:
    contributing = (ROOT / "CONTRIBUTING.md").read_text("utf-8")
    api = (ROOT / "docs" / "api.rst").read_text("utf-8")
    for path in _modules():
        rel = path.relative_to(ROOT).as_posix()
        dotted = _dotted(path)
        if path.name == "__main__.py" or dotted == "fuzzynsb":
            continue
        if path.name != "__init__.py":
            assert re.search(rf"\b{re.escape(path.name)}\b", contributing), (
                f"{rel} not in CONTRIBUTING.md"
            )
        assert re.search(rf"^\s+{re.escape(dotted)}$", api, re.M), f"{dotted} not in docs/api.rst"
