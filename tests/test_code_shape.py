"""The shape the code keeps (README, "Layout": modules with one job): no module over 400
lines, no class over 120, no function over 80 outside the numba kernels, no kernel over 30
arguments (bundles of arrays instead)."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "wcsph_spim"


def _shapes():
    for path in sorted(PACKAGE.rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        yield path, len(source.splitlines()), ast.parse(source)


def _is_kernel(node) -> bool:
    return any("njit" in ast.unparse(d) for d in node.decorator_list)


def test_modules_classes_functions_and_kernels_keep_their_sizes():
    too_long = []
    for path, lines, tree in _shapes():
        name = path.relative_to(PACKAGE.parent)
        if lines > 400:
            too_long.append(f"{name}: {lines} lines (module, 400)")
        for node in ast.walk(tree):
            length = getattr(node, "end_lineno", 0) - getattr(node, "lineno", 0) + 1
            if isinstance(node, ast.ClassDef) and length > 120:
                too_long.append(f"{name}::{node.name}: {length} lines (class, 120)")
            elif isinstance(node, ast.FunctionDef) and _is_kernel(node) and len(node.args.args) > 30:
                too_long.append(f"{name}::{node.name}: {len(node.args.args)} arguments (kernel, 30)")
            elif isinstance(node, ast.FunctionDef) and not _is_kernel(node) and length > 80:
                too_long.append(f"{name}::{node.name}: {length} lines (function, 80)")
    assert not too_long, "\n".join(too_long)
