#!/bin/sh
# CTest deb_packages (label install; docs/install.md): `cpack -G DEB` makes the three packages;
# each extracts (dpkg-deb -x) with what it should hold, the program's dependencies come from
# dpkg-shlibdeps, and the extracted afsim runs.
#   tests/install/deb_packages.sh BUILD_DIR VERSION
set -eu
build=$1
version=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$build" && cpack -G DEB -B "$tmp/debs" >/dev/null)
for pkg in afsim afsim-dev python3-afsim; do
  deb=$(ls "$tmp/debs/${pkg}_${version}_"*.deb)
  dpkg-deb -x "$deb" "$tmp/root-$pkg"
  echo "$pkg: $(dpkg-deb -f "$deb" Package Version Depends | tr '\n' ' ')"
done
test "$(dpkg-deb -f "$(ls "$tmp/debs/afsim_${version}_"*.deb)" Depends | grep -c libsundials)" = 1
test -f "$tmp/root-afsim-dev/usr/lib/cmake/afsim/afsimConfig.cmake"
test -f "$tmp/root-afsim-dev/usr/include/afsim/calibration/fit.hpp"
ls "$tmp/root-python3-afsim/usr/lib/python3/dist-packages/afsim/"_afsim*.so >/dev/null
test -f "$tmp/root-python3-afsim/usr/lib/python3/dist-packages/afsim/__init__.py"
afsim=$tmp/root-afsim/usr/bin/afsim
"$afsim" --version | grep -q "afsim $version"
cd "$tmp"
"$afsim" run --hr 75 --beats 20 --out "$tmp/run" --quiet
test -s "$tmp/run/summary.json"
# The module of the package imports and runs with Debian's python3.
PYTHONPATH=$tmp/root-python3-afsim/usr/lib/python3/dist-packages /usr/bin/python3 -c \
  "import afsim; assert afsim.__version__ == '$version'; print('python3-afsim:', afsim.__version__, afsim.run(beats=20).index('SV')['mean'])"
echo "deb_packages: 3 packages extract and run"
