#!/usr/bin/env bash
# Installs the Debian 12 packages afsim needs to build, test and plot. Idempotent: it only
# calls apt-get when a package is missing. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake            # compiler and build system
  ninja-build                      # the build tool of `make` (Makefile, CMAKE_GENERATOR)
  libsundials-dev                  # CVODES: stiff BDF integrator with root finding
  libeigen3-dev                    # Eigen 3: fixed-size linear algebra of the Rosenbrock method
  libceres-dev                     # Ceres Solver: bound-constrained Levenberg-Marquardt of
                                   # afsim calibrate (src/afsim/calibration/, docs/calibration.md)
  libcli11-dev                     # command-line parsing
  libtomlplusplus-dev              # TOML config files
  nlohmann-json3-dev               # summary.json output
  libssl-dev                       # libcrypto: SHA-256 of recorded RR files
  libgtest-dev googletest          # unit and end-to-end tests (GoogleTest/CTest)
  libbenchmark-dev                 # Google Benchmark microbenchmarks
  gnuplot-nox                      # figures of the study
  clang clang-format               # sanitizer/fuzz builds and formatting checks
  clang-14 libclang-rt-14-dev      # /usr/bin/clang++ of `make fuzz` and its libFuzzer/ASan/UBSan
                                   # runtime (only a Recommends of clang-14, so named here)
  lld                              # the linker of `make sanitize` (Makefile SANITIZE_LDFLAGS)
  pybind11-dev                     # the Python module afsim (python/, docs/python.md)
  python3-dev                      # Python.h and the extension suffix for that module
  python3-numpy                    # arrays of the module (beats, traces, RR series)
  python3-pandas                   # DataFrames of afsim.run/study/compare
  python3-matplotlib               # afsim.plot and examples/python/
  python3-pytest                   # the Python tests (tests/python/, CTest label python)
  python3-venv python3-setuptools  # pip install . into a venv (docs/python.md): the venv's pip,
  python3-wheel                    # and the build backend taken from the system
                                   # (--no-build-isolation: nothing from PyPI)
  python3-build                    # python3 -m build --no-isolation --wheel (tests/python/)
  libopenmpi-dev openmpi-bin       # optional MPI: afsim sweep/sensitivity across ranks and
                                   # machines (mpirun; the build works without it)
  emscripten                       # `make web`: the page's WebAssembly module (docs/web.md);
                                   # Debian's 3.1.6 with its system libraries prebuilt
  chromium                         # the page's browser test (tests/web/, headless)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm (emscripten's JavaScript tools, the page's packages, the web tests): Debian's,
# unless a node is already there (a nodesource nodejs ships its own npm and conflicts with
# Debian's npm package).
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then missing+=(nodejs npm); fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The page's packages from the npm registry (web/package.json: uPlot for the plots,
# puppeteer-core for the browser test), exactly as web/package-lock.json pins them; again only
# when the lock file changed since the last install. The build itself never fetches anything.
web="$(dirname "$0")/../web"
if [ ! -f "$web/node_modules/.package-lock.json" ] ||
   [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in web/ (uPlot, puppeteer-core)"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
fi
