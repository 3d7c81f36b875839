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


# cosim: the engine (everything but the driver subpackages) never imports its drivers
COSIM_DRIVERS = ("cosim.learning", "cosim.studies")


def _cosim_imports(path: Path, text: str | None = None) -> set[str]:
    """Absolute module names imported by a file of the cosim package (relative ones resolved).

    ``path`` is the file's path under the repository root; ``text`` its source (default read).
    """
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts[:-1] if rel.name == "__init__" else rel.parts)
    tree = ast.parse(path.read_text() if text is None else text, filename=str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                pkg = parts[: len(parts) - node.level + (rel.name == "__init__")]
                base = ".".join(pkg + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            out.add(base)
            out |= {f"{base}.{a.name}" for a in node.names}
    return out


def _engine_files() -> list[Path]:
    drivers = [ROOT / d.replace(".", "/") for d in COSIM_DRIVERS]
    return [
        p
        for p in sorted((ROOT / "cosim").rglob("*.py"))
        if not any(p.is_relative_to(d) for d in drivers)
    ]


def test_cosim_engine_never_imports_its_drivers():
    from cosim._moved import MOVED

    shims = {ROOT / (old.replace(".", "/") + ".py") for old in MOVED}
    bad = []
    for path in _engine_files():
        if path in shims or path.name == "_moved.py":  # the deprecated aliases point there
            continue
        for name in _cosim_imports(path):
            if any(name == d or name.startswith(d + ".") for d in COSIM_DRIVERS):
                bad.append(f"{path.relative_to(ROOT)} imports {name}")
    assert not bad, "the cosim engine must not import its drivers:\n" + "\n".join(bad)
    assert len(_engine_files()) > 10  # the walk found the engine


def test_the_import_walk_sees_relative_imports_of_drivers():
    """The rule above can fail: a relative import of a driver is seen."""
    fake = ROOT / "cosim" / "adapters" / "probe.py"
    names = _cosim_imports(fake, "from ..learning import evolution\nfrom . import python\n")
    assert "cosim.learning.evolution" in names and "cosim.adapters.python" in names


def test_moved_modules_keep_working_with_a_deprecation_warning():
    import importlib
    import sys
    import warnings

    from cosim._moved import MOVED

    for old, new in MOVED.items():
        sys.modules.pop(old, None)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            mod = importlib.import_module(old)
        assert mod is importlib.import_module(new)
        assert any(
            issubclass(w.category, DeprecationWarning) and new in str(w.message) for w in caught
        ), old


@pytest.mark.parametrize("package", COSIM_DRIVERS)
def test_cosim_driver_packages_declare_their_api(package):
    import importlib

    mod = importlib.import_module(package)
    assert mod.__doc__ and mod.__all__
    for name in mod.__all__:
        assert getattr(mod, name) is not None, f"{package}.{name}"


def test_python_dash_m_on_a_moved_module_still_runs():
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, "-W", "always::DeprecationWarning", "-m", "cosim.paper", "--help"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    assert "cosim.paper moved to cosim.studies.paper" in proc.stderr
    assert "RuntimeWarning" not in proc.stderr
