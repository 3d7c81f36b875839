import ast
from pathlib import Path

import identification

FORBIDDEN = {"oscillators", "multibody", "cosim", "hardware"}


def test_identification_imports_no_other_project_package():
    root = Path(identification.__file__).parent
    offenders = []
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] in FORBIDDEN]
    assert offenders == []


def test_public_api_sorted_and_importable():
    names = identification.__all__
    assert names == sorted(names)
    for name in names:
        assert getattr(identification, name) is not None
