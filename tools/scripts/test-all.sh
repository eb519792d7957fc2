#!/usr/bin/env bash
# The whole test suite, as CI runs it:
#   1. Release build (warnings as errors) and every test;
#   2. the same tests under AddressSanitizer + UndefinedBehaviorSanitizer;
#   3. install into a temporary prefix and build a downstream project that
#      does find_package(grft) and links grft::grft, then run it.
# Usage: bash tools/scripts/test-all.sh [--skip-asan]
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
# The DEM tests run 2 OpenMP threads; libgomp's default spin-waiting collapses
# when a runner is shared (a descheduled spinning thread stalls every barrier).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"

echo "== release build and tests"
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release

if [ "${1:-}" != "--skip-asan" ]; then
  echo "== ASan + UBSan build and tests"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan
fi

echo "== downstream find_package(grft) consumer"
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build/release --prefix "$prefix/usr" >/dev/null
cmake -S tests/consumer -B "$prefix/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix/usr" \
      -DGRFT_FITS_DIR="$PWD/fits" >/dev/null
cmake --build "$prefix/consumer"
ctest --test-dir "$prefix/consumer" --output-on-failure
echo "== all test stages passed"
