"""The hardware package's modules import each other one way, and others use its public API."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _project_imports(path: Path, package: str) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.split(".")[0] == package}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if node.module.split(".")[0] == package:
                out.add(node.module)
    return out


def test_no_import_circle_inside_hardware():
    files = {_module_name(p): p for p in (ROOT / "hardware").rglob("*.py")}
    graph = {m: _project_imports(p, "hardware") & set(files) for m, p in files.items()}
    state: dict[str, int] = {}

    def visit(m, stack):
        state[m] = 1
        for d in graph[m]:
            if state.get(d) == 1:
                raise AssertionError("import circle: " + " -> ".join([*stack, m, d]))
            if d not in state:
                visit(d, [*stack, m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])
    assert "hardware.board.__main__" in graph and "hardware.board.cli" in graph


def test_other_packages_use_public_hardware_modules_only():
    bad = []
    for folder in ("cosim", "examples", "benchmarks"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            for name in _project_imports(path, "hardware"):
                if any(part.startswith("_") for part in name.split(".")):
                    bad.append(f"{path.relative_to(ROOT)} imports {name}")
    assert bad == []
