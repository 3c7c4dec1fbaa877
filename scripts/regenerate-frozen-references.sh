#!/usr/bin/env bash
# Rewrites data/regression/reference-<method>.json from the cases of data/regression/cases.toml
# (tests/regression/test_frozen_references.cpp). Run it only when a number is meant to move,
# and say in the commit which number moved and why.
#   scripts/regenerate-frozen-references.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
[ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "$(nproc)" --target test_frozen_references
AFSIM_UPDATE_REFERENCES=1 "$BUILD/tests/test_frozen_references" --gtest_filter='FrozenReferences.Regenerate'
git --no-pager diff --stat -- data/regression/ || true
