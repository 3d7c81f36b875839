"""Test FMUs built from the C sources in this folder with CMake (gcc when CMake is absent).

The build is cached under pytest's cache folder, keyed by a hash of the sources, so a test
run after the first costs no compilation. Each FMU is zipped with its model description.
"""

import hashlib
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

import cosim.fmu
from cosim.fmu import fmi_headers

HERE = Path(__file__).parent
COSIM_FMU = Path(cosim.fmu.__file__).parent
SOURCES = ["CMakeLists.txt", "typed2.c", "typed2.xml", "typed3.c", "typed3.xml"]
PLATFORM = {"2": "linux64", "3": "x86_64-linux"}


def _key() -> str:
    h = hashlib.sha256()
    for p in [HERE / s for s in SOURCES] + [COSIM_FMU / "fmi3_unsupported.h"]:
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def _build(build: Path) -> None:
    if shutil.which("cmake"):
        subprocess.run(
            ["cmake", "-S", str(HERE), "-B", str(build), f"-DFMI_HEADERS={fmi_headers()}",
             f"-DCOSIM_FMU_DIR={COSIM_FMU}"],
            check=True, capture_output=True,
        )  # fmt: skip
        subprocess.run(["cmake", "--build", str(build)], check=True, capture_output=True)
        return
    for name in ("typed2", "typed3"):
        subprocess.run(
            ["gcc", "-O2", "-shared", "-fPIC", "-I", str(fmi_headers()), "-I", str(COSIM_FMU),
             str(HERE / f"{name}.c"), "-o", str(build / f"{name}.so")],
            check=True, capture_output=True,
        )  # fmt: skip


def _zip(build: Path, name: str, version: str, out: Path) -> Path:
    fmu = out / f"{name}.fmu"
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(HERE / f"{name}.xml", "modelDescription.xml")
        z.write(build / f"{name}.so", f"binaries/{PLATFORM[version]}/{name}.so")
        z.write(HERE / f"{name}.c", f"sources/{name}.c")
    return fmu


@pytest.fixture(scope="session")
def test_fmus(request: pytest.FixtureRequest) -> dict[str, Path]:
    """``{"typed2": path, "typed3": path}`` of the built test FMUs."""
    if shutil.which("gcc") is None:
        pytest.skip("gcc not available")
    cache = getattr(request.config, "cache", None)  # None under -p no:cacheprovider
    base = (
        cache.mkdir("cosim-test-fmus")
        if cache
        else request.getfixturevalue("tmp_path_factory").mktemp("fmus")
    )
    root = Path(base) / _key()
    out = root / "fmus"
    if not (out / "typed3.fmu").exists():
        tmp = root.with_name(root.name + ".tmp")
        shutil.rmtree(tmp, ignore_errors=True)
        (tmp / "build").mkdir(parents=True)
        (tmp / "fmus").mkdir()
        _build(tmp / "build")
        for name, version in (("typed2", "2"), ("typed3", "3")):
            _zip(tmp / "build", name, version, tmp / "fmus")
        shutil.rmtree(root, ignore_errors=True)
        tmp.rename(root)
    return {name: out / f"{name}.fmu" for name in ("typed2", "typed3")}


@pytest.fixture(scope="session")
def xml_fmu(tmp_path_factory):
    """Make an FMU of a model description only (for refusals before any binary loads)."""

    def make(name: str, xml: str) -> Path:
        fmu = tmp_path_factory.mktemp("xml") / f"{name}.fmu"
        with zipfile.ZipFile(fmu, "w") as z:
            z.writestr("modelDescription.xml", xml)
        return fmu

    return make
