"""The house holds: arrows run one way between packages, no cycle inside one, no private
module used across packages, and every import inside a function says why it is there."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from gielis import FLOORS  # each package's floor: the one list

ROOT = Path(__file__).resolve().parents[2]

PACKAGES = [p for p in FLOORS if (ROOT / p / "__init__.py").exists()]


def _modules(pkg: str):
    for f in sorted((ROOT / pkg).rglob("*.py")):
        rel = f.relative_to(ROOT / pkg).with_suffix("")
        parts = [p for p in rel.parts if p != "__init__"]
        yield ".".join(["gielis", pkg, *parts]), f


def _imports(tree: ast.AST, modname: str, is_pkg: bool):
    """(target module, node, inside a function) for every import in ``tree``."""
    out = []

    def visit(node, in_func):
        for child in ast.iter_child_nodes(node):
            f = in_func or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
            if isinstance(child, ast.Import):
                out.extend((a.name, child, in_func) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = modname.split(".")
                    base = base[: len(base) - child.level + (1 if is_pkg else 0)]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                out.append((target, child, in_func))
                out.extend((f"{target}.{a.name}", child, in_func) for a in child.names)
            visit(child, f)

    visit(tree, False)
    return out


def _package_of(target: str) -> str | None:
    parts = target.split(".")
    if len(parts) >= 2 and parts[0] == "gielis" and parts[1] in FLOORS:
        return parts[1]
    return None


def _all_imports():
    for pkg in PACKAGES:
        for mod, f in _modules(pkg):
            tree = ast.parse(f.read_text(), str(f))
            yield pkg, mod, f, _imports(tree, mod, f.name == "__init__.py")


def test_arrows_run_one_way():
    bad = set()
    for pkg, _mod, f, imps in _all_imports():
        for target, node, _ in imps:
            other = _package_of(target)
            if other and other != pkg and FLOORS[other] >= FLOORS[pkg]:
                bad.add(f"{f.relative_to(ROOT)}:{node.lineno} ({pkg}) imports {other}")
    assert not bad, "\n".join(sorted(bad))


def test_no_private_module_across_packages():
    bad = set()
    for pkg, _mod, f, imps in _all_imports():
        for target, node, _ in imps:
            other = _package_of(target)
            parts = target.split(".")
            if other and other != pkg and any(p.startswith("_") for p in parts[2:3]):
                bad.add(f"{f.relative_to(ROOT)}:{node.lineno} imports {target}")
    assert not bad, "\n".join(sorted(bad))


def test_no_import_cycle_inside_a_package():
    graph: dict[str, set[str]] = {}
    mods = {mod for pkg in PACKAGES for mod, _ in _modules(pkg)}
    for _, mod, _, imps in _all_imports():
        # `from . import sibling` names the parent package too; the parent is already being
        # imported then, so only the sibling is an arrow
        graph[mod] = {t for t, _, in_func in imps
                      if not in_func and t in mods and t != mod and not mod.startswith(t + ".")}
    state: dict[str, int] = {}
    cycles = []

    def dfs(m, stack):
        state[m] = 1
        for n in graph.get(m, ()):
            if state.get(n) == 1:
                cycles.append(" -> ".join(stack[stack.index(n):] + [n]))
            elif n not in state:
                dfs(n, stack + [n])
        state[m] = 2

    for m in graph:
        if m not in state:
            dfs(m, [m])
    assert not cycles, "\n".join(cycles)


def test_every_function_level_import_says_why():
    bad = []
    for _, _, f, imps in _all_imports():
        lines = f.read_text().splitlines()
        for _, node, in_func in imps:
            if not in_func:
                continue
            here = lines[node.lineno - 1]
            before = lines[node.lineno - 2] if node.lineno > 1 else ""
            if "#" not in here and not before.strip().startswith("#"):
                bad.append(f"{f.relative_to(ROOT)}:{node.lineno}: {here.strip()}")
    bad = sorted(set(bad))
    assert not bad, f"{len(bad)} imports inside functions without a reason:\n" + "\n".join(bad)


@pytest.mark.parametrize("pkg", PACKAGES)
def test_each_package_imports_alone(pkg):
    """Each package imports in a fresh interpreter, loading no package above it."""
    code = (f"import sys, gielis.{pkg}; "
            "print(' '.join(sorted({m.split('.')[1] for m in sys.modules "
            "if m.startswith('gielis.') and m.count('.') >= 1})))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120, cwd="/")
    assert p.returncode == 0, p.stderr
    loaded = set(p.stdout.split())
    above = {o for o in loaded if o in FLOORS and FLOORS[o] > FLOORS[pkg]}
    assert not above, f"importing gielis.{pkg} loads {sorted(above)}"
