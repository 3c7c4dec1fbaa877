"""pip install . and python3 -m build --wheel (pyproject.toml, setup.py; docs/python.md): in a
virtual environment with the system's site packages, the installed afsim imports from any
directory and gives the build tree's numbers and the CMake project's version; the wheel holds
the extension and the package's .py files; without a Debian package the install names it.

AFSIM_CMAKE_BUILD_DIR points setup.py at this CTest build tree, so nothing is compiled a second
time, and AFSIM_CMAKE_NO_BUILD=1 packages its extension as built: a build there while the other
Python tests import that extension (after a commit, the commit stamp is rewritten) would relink
it under them."""

import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

import afsim

# The interpreter the build tree was configured for (CTest runs the tests with it): the
# extension's ABI suffix is its. Debian's /usr/bin/python3, with numpy and pandas, here.
PYTHON = sys.executable
EXT_NAME = "_afsim" + sysconfig.get_config_var("EXT_SUFFIX")
# Any AF run: 50 beats give a series of stroke volumes that a wrong build would not repeat.
RUN_ARGS = dict(hr=80, beats=50, seed=11)


def clean_env(**extra) -> dict:
    """This environment without CTest's PYTHONPATH (which would import the build tree's afsim
    instead of the installed one), with pip kept off the network and out of ~/.cache."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_CACHE_DIR="1",
               **extra)
    return env


def run(cmd, cwd, env, check=True) -> subprocess.CompletedProcess:
    p = subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=900)
    if check and p.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, cmd))} exited {p.returncode}:\n"
                             f"{p.stdout}\n{p.stderr}")
    return p


def project_version(source_dir: Path) -> str:
    text = (source_dir / "CMakeLists.txt").read_text()
    return re.search(r"^project\(afsim VERSION (\S+)", text, re.MULTILINE).group(1)


def tree_listing(source_dir: Path) -> set:
    """The source tree's top level and python/afsim/: where an in-tree build could leave files
    (build/, the normal CMake build directory, is the CTest tree and is reused on purpose)."""
    return {p.name for p in source_dir.iterdir()} | {
        "python/afsim/" + p.name for p in (source_dir / "python" / "afsim").iterdir()}


@pytest.fixture(scope="module")
def build_dir(afsim_cli) -> Path:
    """The CTest build tree: the afsim program lives at its root."""
    d = afsim_cli.resolve().parent
    assert (d / "CMakeCache.txt").exists(), d
    return d


@pytest.fixture(scope="module")
def venv(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("pip") / ".venv"
    run([PYTHON, "-m", "venv", "--system-site-packages", d], cwd=d.parent, env=clean_env())
    return d


@pytest.fixture(scope="module")
def installed(venv, build_dir, source_dir):
    """pip install of the source tree into the venv, reusing the CTest build tree."""
    before = tree_listing(source_dir)
    run([venv / "bin" / "pip", "install", "--no-build-isolation", "--no-index", source_dir],
        cwd=venv.parent, env=clean_env(AFSIM_CMAKE_BUILD_DIR=str(build_dir), AFSIM_CMAKE_NO_BUILD="1"))
    assert tree_listing(source_dir) == before, "pip install left files in the source tree"
    return venv


def test_installed_module_imports_anywhere_and_runs_as_the_build_tree(installed, tmp_path,
                                                                      build_dir, source_dir):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    script = (
        "import json, importlib.metadata, afsim\n"
        f"r = afsim.run(**{RUN_ARGS!r})\n"
        "print(json.dumps({'file': afsim.__file__, 'version': afsim.__version__,\n"
        "    'dist_version': importlib.metadata.version('afsim'),\n"
        "    'sv': r.beats['SV'].tolist(), 'ef': r.index('EF')['mean']}))\n")
    p = run([installed / "bin" / "python", "-c", script], cwd=elsewhere, env=clean_env())
    got = json.loads(p.stdout)

    package = Path(got["file"]).parent
    assert package.is_relative_to(installed), got["file"]  # the venv's, not the build tree's
    assert (package / EXT_NAME).read_bytes() == \
        (build_dir / "python" / "afsim" / EXT_NAME).read_bytes()  # the CTest build's, not rebuilt
    assert got["version"] == got["dist_version"] == project_version(source_dir) == afsim.__version__

    # The same numbers as the build tree's module in this process, to the last bit (JSON keeps
    # a float's every digit).
    want = afsim.run(**RUN_ARGS)
    assert len(got["sv"]) == RUN_ARGS["beats"]
    assert got["sv"] == want.beats["SV"].tolist()
    assert got["ef"] == want.index("EF")["mean"]


def test_wheel_holds_the_extension_and_the_py_files(build_dir, source_dir, tmp_path):
    before = tree_listing(source_dir)
    run([PYTHON, "-m", "build", "--no-isolation", "--wheel", "--outdir",
         tmp_path / "dist", source_dir],
        cwd=tmp_path, env=clean_env(AFSIM_CMAKE_BUILD_DIR=str(build_dir), AFSIM_CMAKE_NO_BUILD="1"))
    assert tree_listing(source_dir) == before, "python3 -m build left files in the source tree"

    wheels = list((tmp_path / "dist").glob("*.whl"))
    assert len(wheels) == 1, wheels
    version = project_version(source_dir)
    assert wheels[0].name.startswith(f"afsim-{version}-")
    names = set(zipfile.ZipFile(wheels[0]).namelist())
    package_files = {n for n in names if not n.startswith(f"afsim-{version}.dist-info/")}
    py_files = {"afsim/" + p.name for p in (source_dir / "python" / "afsim").glob("*.py")}
    assert package_files == py_files | {"afsim/" + EXT_NAME}


def test_missing_debian_package_is_named(venv, source_dir, tmp_path):
    """A machine without libceres-dev: dpkg-query says it is not installed (a stand-in first on
    PATH; the other packages are asked of the real one) and CMake does not find Ceres (its
    find_package disabled), in a new build directory, so setup.py configures it and fails."""
    real_dpkg_query = shutil.which("dpkg-query")
    assert real_dpkg_query, "dpkg-query not found (setup.py names missing Debian packages with it)"
    fake_bin = tmp_path / "bin"
    fake_bin.mkdir()
    dpkg_query = fake_bin / "dpkg-query"
    dpkg_query.write_text('#!/bin/sh\n'
                          'for last; do :; done\n'
                          'if [ "$last" = libceres-dev ]; then\n'
                          '  echo "dpkg-query: no packages found matching $last" >&2; exit 1\n'
                          'fi\n'
                          f'exec {real_dpkg_query} "$@"\n')
    dpkg_query.chmod(0o755)
    fresh = tmp_path / "fresh-build"
    env = clean_env(AFSIM_CMAKE_BUILD_DIR=str(fresh),
                    AFSIM_CMAKE_ARGS="-DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON",
                    PATH=f"{fake_bin}{os.pathsep}{os.environ['PATH']}")
    before = tree_listing(source_dir)
    p = run([venv / "bin" / "pip", "install", "--no-build-isolation", "--no-index", source_dir],
            cwd=tmp_path, env=env, check=False)
    assert p.returncode != 0
    assert tree_listing(source_dir) == before
    out = p.stdout + p.stderr
    lines = [l.strip() for l in out.splitlines() if "afsim: missing Debian packages: " in l]
    assert len(lines) == 1, out
    missing = lines[0].split("afsim: missing Debian packages: ")[1].split(";")[0].split()
    assert "libceres-dev" in missing
    script = source_dir.resolve() / "scripts" / "install-deps.sh"
    assert f"; run {script} (or apt-get install {' '.join(missing)})" in lines[0]
    # Instead of CMake's error and backtrace, which stay in the log the message names.
    assert "CMake Error" not in out and "Traceback" not in out, out
    assert "Ceres" in (fresh / "cmake-configure.log").read_text()
