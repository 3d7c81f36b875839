"""The package tree states the architecture: dependencies point one way (SPEC section 1)."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("loco_io", "oscillators", "multibody", "cosim", "identification", "hardware")
FOUNDATION = {"loco_io"}  # imports no project package; every package may import it
ALLOWED = {
    "loco_io": set(),
    "oscillators": FOUNDATION,
    "multibody": FOUNDATION,
    "identification": FOUNDATION,
    "hardware": FOUNDATION | {"identification"},
    "cosim": FOUNDATION | {"oscillators", "multibody", "identification", "hardware"},
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


@pytest.mark.parametrize("package", PACKAGES)
def test_dependency_direction(package):
    bad = []
    for path in sorted((ROOT / package).rglob("*.py")):
        used = _imports(path) & set(PACKAGES) - {package}
        if used - ALLOWED[package]:
            bad.append(f"{path.relative_to(ROOT)} imports {sorted(used - ALLOWED[package])}")
    assert not bad, "imports against the architecture:\n" + "\n".join(bad)


@pytest.mark.parametrize("package", PACKAGES)
def test_public_api_is_declared(package):
    mod = __import__(package)
    assert mod.__doc__, f"{package} needs a docstring saying what it holds"
    names = getattr(mod, "__all__", None)
    assert names, f"{package}.__all__ must list the public API"
    assert len(set(names)) == len(names), f"{package}.__all__ lists a name twice"
    for name in names:
        assert hasattr(mod, name), f"{package}.__all__ names missing {name!r}"
