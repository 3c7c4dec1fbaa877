#!/bin/sh
# CTest install_consumer (label install; docs/install.md): `cmake --install BUILD --prefix P`
# gives a working P/bin/afsim and a CMake package that examples/cpp finds with find_package; the
# consumer's SV equals what the installed afsim writes for the same case.
#   tests/install/install_and_consume.sh SOURCE_DIR BUILD_DIR
set -eu
src=$1
build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
afsim=$tmp/prefix/bin/afsim
"$afsim" --version
test -f "$tmp/prefix/lib/cmake/afsim/afsimConfig.cmake"
test -f "$tmp/prefix/include/afsim/simulation/run.hpp"
test -f "$tmp/prefix/include/afsim/version.hpp"
# The installed program, from a directory that is not the source tree.
cd "$tmp"
"$afsim" run --hr 90 --beats 200 --seed 1 --out "$tmp/run" --quiet
want=$(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['indexes']['SV']; print('SV %.6g +- %.6g ml' % (s['mean'], s['sd']))" "$tmp/run/summary.json")
# The consumer project, against the installed package only (no path into the build tree).
generator=""
command -v ninja >/dev/null && generator="-GNinja"
cmake -S "$src/examples/cpp" -B "$tmp/consumer" $generator -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/consumer" >/dev/null
got=$("$tmp/consumer/af_stroke_volume" 90)
echo "$got"
echo "afsim run: $want"
case "$got" in
  *"$want") echo "install_consumer: the consumer's SV equals afsim run's" ;;
  *) echo "install_consumer: consumer says '$got', afsim run '$want'" >&2; exit 1 ;;
esac
