"""pip install . / python3 -m build: the package afsim with its extension built by CMake.

The metadata is pyproject.toml's; this file adds the version (the project() line of the root
CMakeLists.txt, the one place it is written) and a build_ext that runs CMake (docs/python.md):

  - the build directory is build-pip/ (never build/, the normal CMake build), configured with
    the tests and benchmarks off, for this interpreter (so the extension's ABI suffix is its);
  - AFSIM_CMAKE_BUILD_DIR=DIR: an existing build tree (e.g. the CTest one) is only built, not
    reconfigured; an empty or new DIR is configured as build-pip/ would be;
  - AFSIM_CMAKE_NO_BUILD=1 with AFSIM_CMAKE_BUILD_DIR: package that tree's extension as it is,
    without building (the CTest test does this: a build there while other tests import the
    tree's module, e.g. after a commit changed the build's commit stamp, would relink it);
  - AFSIM_CMAKE_ARGS: more configure arguments (split as a shell would), e.g. a launcher;
  - only the target _afsim is built. The .py files come from python/afsim/.

When CMake fails, the Debian packages of scripts/install-deps.sh that are not installed are
named instead of CMake's output (which is kept in the build directory's cmake-STEP.log).
"""

import atexit
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = Path(__file__).resolve().parent


def cmake_project_version() -> str:
    text = (SOURCE / "CMakeLists.txt").read_text()
    m = re.search(r"^project\(afsim\s+VERSION\s+([0-9][0-9.]*)", text, re.MULTILINE)
    if not m:
        sys.exit("afsim: no 'project(afsim VERSION x.y.z' line in CMakeLists.txt")
    return m.group(1)


def debian_packages() -> list:
    """The PACKAGES=( ... ) list of scripts/install-deps.sh, comments left out."""
    text = (SOURCE / "scripts" / "install-deps.sh").read_text()
    body = re.search(r"^PACKAGES=\((.*?)^\)", text, re.MULTILINE | re.DOTALL).group(1)
    return [w for line in body.splitlines() for w in line.split("#", 1)[0].split()]


def missing_debian_packages() -> list:
    """Those not installed, by dpkg-query (the first on PATH, so a test can stand in for it)."""
    def installed(p):
        r = subprocess.run(["dpkg-query", "-W", "-f=${Status}", p], capture_output=True, text=True)
        return r.returncode == 0 and "install ok installed" in r.stdout

    return [p for p in debian_packages() if not installed(p)]


def fail(step: str, log: Path, output: str):
    """Exits naming the missing packages if there are any, else with CMake's output."""
    missing = missing_debian_packages() if shutil.which("dpkg-query") else []
    if missing:
        script = SOURCE / "scripts" / "install-deps.sh"
        sys.exit(f"afsim: missing Debian packages: {' '.join(missing)}; run {script} "
                 f"(or apt-get install {' '.join(missing)}) (CMake's {step} output: {log})")
    sys.stderr.write(output)
    sys.exit(f"afsim: CMake {step} failed in {log.parent} (output above and in {log})")


def cmake(step: str, build_dir: Path, args: list, stream: bool):
    """Runs cmake ARGS. stream: its output is printed as it comes (a build's progress); else
    only if it succeeds (a failed configure's errors give way to the missing packages, if
    any). A failure's output is kept in build_dir/cmake-STEP.log."""
    log = build_dir / f"cmake-{step}.log"
    try:
        p = subprocess.Popen(["cmake", *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True)
    except FileNotFoundError:
        log.write_text("cmake: not found on PATH\n")
        fail(step, log, log.read_text())
    output = []
    for line in p.stdout:
        output.append(line)
        if stream:
            sys.stdout.write(line)
            sys.stdout.flush()
    if p.wait() != 0:
        log.write_text("".join(output))
        fail(step, log, "" if stream else "".join(output))
    if not stream:
        sys.stdout.write("".join(output))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        own = SOURCE / "build-pip"
        build_dir = Path(os.environ.get("AFSIM_CMAKE_BUILD_DIR") or own).resolve()
        build_dir.mkdir(parents=True, exist_ok=True)
        configured = (build_dir / "CMakeCache.txt").exists()
        # A tree configured by someone else (e.g. CTest's) keeps its options; build-pip/ is
        # reconfigured each time, for the interpreter of this install.
        if build_dir == own or not configured:
            # Ninja when there is one, for a new tree (an existing one keeps its generator).
            generator = ["-G", "Ninja"] if shutil.which("ninja") and not configured else []
            cmake("configure", build_dir, [
                "-S", str(SOURCE), "-B", str(build_dir), *generator,
                "-DAFSIM_BUILD_TESTS=OFF", "-DAFSIM_BUILD_BENCH=OFF",
                "-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={sys.executable}",
                *shlex.split(os.environ.get("AFSIM_CMAKE_ARGS", ""))], stream=False)
        reuse_as_built = bool(os.environ.get("AFSIM_CMAKE_BUILD_DIR")) and \
            os.environ.get("AFSIM_CMAKE_NO_BUILD") == "1" and configured
        if not reuse_as_built:
            jobs = str(self.parallel or os.cpu_count() or 1)
            cmake("build", build_dir, ["--build", str(build_dir), "--target", "_afsim", "-j", jobs],
                  stream=True)

        # The extension must be this interpreter's (a reused tree may be another Python's).
        name = "_afsim" + sysconfig.get_config_var("EXT_SUFFIX")
        built = build_dir / "python" / "afsim" / name
        if not built.exists():
            found = sorted(p.name for p in built.parent.glob("_afsim*"))
            sys.exit(f"afsim: {build_dir} has no {name} for {sys.executable} (found: "
                     f"{', '.join(found) or 'none'}); point AFSIM_CMAKE_BUILD_DIR at a build "
                     "tree of this Python, or unset it")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


# setuptools' own staging (build/lib.*, build/bdist.*, afsim.egg-info) goes to a temporary
# directory: build/ is the normal CMake build directory, and the source tree stays clean.
staging = tempfile.mkdtemp(prefix="afsim-setuptools-")
atexit.register(shutil.rmtree, staging, ignore_errors=True)

setup(
    version=cmake_project_version(),
    packages=["afsim"],
    package_dir={"afsim": "python/afsim"},
    ext_modules=[Extension("afsim._afsim", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.path.join(staging, "build")},
             "egg_info": {"egg_base": staging}},
)
